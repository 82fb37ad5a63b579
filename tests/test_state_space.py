"""Chapter 8 (state space, pole placement and LQR): the study, its formulas, claims, exercises and figures.

Every hand computation of :mod:`coursekit.studies.state_space` is checked against python-control
(``place``, ``acker``, ``lqr``, ``dlqr``, ``forced_response``) or a direct computation, and bad input
raises ValueError naming the parameter.
"""

from __future__ import annotations

import math

import control
import numpy as np
import pytest
import sympy as sp

from coursekit.design import lqr
from coursekit.models import formulas
from coursekit.models import formulas_statespace as fs
from coursekit.plants import PROPELLER
from coursekit.studies import state_space as st


@pytest.fixture(scope="module")
def prop() -> control.StateSpace:
    return st.propeller_system()


# ----------------------------------------------------------------------- the models
def test_the_propeller_model_is_the_identified_transfer_function(prop) -> None:
    num, den = (np.asarray(c[0][0], dtype=float) for c in control.tfdata(PROPELLER.transfer_function("identified")))
    a1, a0 = den[1] / den[0], den[2] / den[0]
    b0 = num[-1] / den[0]
    assert prop.A == pytest.approx(np.array([[0.0, 1.0], [-a0, -a1]]), rel=1e-12)
    assert prop.B.reshape(-1) == pytest.approx([0.0, b0], rel=1e-12)
    assert prop.state_labels == ["angle", "angular_rate"]
    check = st.transfer_function_check()
    assert check.gap < 1e-12 and check.round_trip_gap < 1e-12
    assert check.denominator == pytest.approx((1.0, a1, a0), rel=1e-12)


def test_the_robot_model_has_four_states_and_the_falling_pole() -> None:
    robot = st.robot_system()
    assert robot.nstates == 4 and robot.ninputs == 1
    assert float(np.max(control.poles(robot).real)) == pytest.approx(math.sqrt(robot.A[1, 0]), rel=1e-12)


# ----------------------------------------------------------------------- controllability
def test_controllability_ranks_and_the_uncontrollable_pair(prop) -> None:
    Mc = st.controllability_by_hand(prop)
    assert Mc == pytest.approx(control.ctrb(prop.A, prop.B))
    assert np.linalg.det(Mc) == pytest.approx(-prop.B[1, 0] ** 2, rel=1e-12)
    robot = st.robot_system()
    assert np.linalg.matrix_rank(st.controllability_by_hand(robot)) == 4
    assert sp.factor(st.propeller_controllability_symbolic().det()) == -sp.Symbol("K", positive=True) ** 2 / sp.Symbol("J", positive=True) ** 2
    two = st.two_pendulums()
    assert np.linalg.matrix_rank(control.ctrb(two.A, two.B)) == 2
    assert lqr.uncontrollable_directions(two) == ("angle_2 - angle_1", "rate_2 - rate_1")
    with pytest.raises(ValueError, match="uncontrollable|not controllable"):
        lqr.place_gains(two, [-1, -2, -3, -4])


def test_controllability_by_hand_refuses_bad_input(prop) -> None:
    with pytest.raises(ValueError, match="sys"):
        st.controllability_by_hand(np.eye(2))
    two_inputs = control.ss(prop.A, np.hstack([prop.B, prop.B]), prop.C, np.zeros((1, 2)))
    with pytest.raises(ValueError, match="sys"):
        st.controllability_by_hand(two_inputs)


# ----------------------------------------------------------------------- pole placement
def test_pole_placement_three_ways_agree_and_put_the_poles_where_asked(prop) -> None:
    pp = st.pole_placement()
    assert pp.K_hand == pytest.approx(pp.K_ackermann, rel=1e-10)
    assert pp.K_hand == pytest.approx(pp.K_place, rel=1e-10)
    assert pp.K_hand == pytest.approx(np.atleast_2d(control.acker(prop.A, prop.B, list(pp.poles)))[0], rel=1e-10)
    assert sorted(pp.closed_loop_poles, key=lambda p: p.imag) == pytest.approx(list(pp.poles), abs=1e-9)
    zeta = -pp.poles[0].real / abs(pp.poles[0])
    assert 100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)) == pytest.approx(st.OVERSHOOT_PCT, rel=1e-9)
    assert -pp.poles[0].real == pytest.approx(4.0 / st.SETTLING_TIME, rel=1e-12)
    cl = control.ss(prop.A - prop.B @ np.array([pp.K_hand]), prop.B * pp.nbar, prop.C, 0)
    assert float(control.dcgain(cl)) == pytest.approx(1.0, rel=1e-12)
    # the hand formulas k1 = (q0 - a0)/b0, k2 = (q1 - a1)/b0
    a0, a1, b0 = -prop.A[1, 0], -prop.A[1, 1], prop.B[1, 0]
    assert pp.K_hand == pytest.approx(((pp.target[1] - a0) / b0, (pp.target[0] - a1) / b0), rel=1e-12)


def test_a_faster_requirement_needs_larger_gains() -> None:
    slow, fast = st.pole_placement(10.0, 2.0), st.pole_placement(10.0, 1.0)
    assert fast.K_hand[0] > slow.K_hand[0] and fast.K_hand[1] > slow.K_hand[1]


@pytest.mark.parametrize("kwargs, name", [({"overshoot_pct": 0.0}, "overshoot_pct"),
                                          ({"overshoot_pct": 150.0}, "overshoot_pct"),
                                          ({"settling_time": -1.0}, "settling_time")])
def test_pole_placement_refuses_bad_requirements(kwargs, name) -> None:
    with pytest.raises(ValueError, match=name):
        st.pole_placement(**kwargs)


# ----------------------------------------------------------------------- LQR
def test_bryson_weights() -> None:
    Q, R = st.bryson_weights()
    m = st.PROPELLER_MAXIMA
    assert np.diag(Q) == pytest.approx([1 / m["angle"] ** 2, 1 / m["angular_rate"] ** 2])
    assert R[0, 0] == pytest.approx(1 / m["voltage"] ** 2)
    with pytest.raises(ValueError, match="maxima"):
        st.bryson_weights({"angle": 1.0})
    with pytest.raises(ValueError, match="maxima"):
        st.bryson_weights(dict(m, voltage=-1.0))


@pytest.mark.parametrize("r_factor", [1.0, 16.0, 0.01])
def test_the_riccati_equation_by_hand_gives_control_lqr(prop, r_factor) -> None:
    Q, R = st.bryson_weights()
    sol = st.riccati_by_hand(Q, R * r_factor)
    K, P, _ = control.lqr(prop.A, prop.B, Q, R * r_factor)
    assert sol.K == pytest.approx(K[0], rel=1e-8)
    assert sol.P == pytest.approx(P, rel=1e-8)
    assert sol.residual < 1e-9 * np.max(np.abs(P))
    assert sum(bool(np.all(np.linalg.eigvalsh(M) > 0)) for M in sol.solutions) == 1
    assert len(sol.solutions) >= 2          # the equation has other real roots; only one is the cost


def test_riccati_by_hand_refuses_bad_weights() -> None:
    with pytest.raises(ValueError, match="Q"):
        st.riccati_by_hand(-np.eye(2), np.eye(1))
    with pytest.raises(ValueError, match="Q"):
        st.riccati_by_hand(np.eye(3), np.eye(1))
    with pytest.raises(ValueError, match="R"):
        st.riccati_by_hand(np.eye(2), np.zeros((1, 1)))


def test_the_r_sweep_runs_from_cheap_to_expensive_control() -> None:
    poles = st.r_sweep()
    assert poles.shape == (len(st.R_FACTORS), 2)
    slow = poles.real.max(axis=1)
    assert np.all(np.diff(np.abs(poles).max(axis=1)) < 1e-9)   # a dearer input, a slower loop:
    assert np.all(np.diff(poles.real.mean(axis=1)) > 0)        # the poles' centroid moves right
    open_loop = control.poles(PROPELLER.transfer_function("identified"))
    assert abs(poles[-1, 0] - max(open_loop, key=lambda p: p.imag)) < 0.02
    m = st.PROPELLER_MAXIMA
    assert slow[0] == pytest.approx(-m["angular_rate"] / m["angle"], rel=0.01)
    assert poles.real.min() < 10 * slow[0]
    with pytest.raises(ValueError, match="factors"):
        st.r_sweep([])
    with pytest.raises(ValueError, match="r_factor"):
        st.propeller_lqr(0.0)


def test_the_robots_discrete_lqr_is_control_dlqr_and_stable() -> None:
    d = st.robot_lqr()
    sysd = control.sample_system(st.robot_system(), st.ROBOT_SAMPLE_TIME, method="zoh")
    K, _, _ = control.dlqr(sysd.A, sysd.B, d.Q, d.R)
    assert d.K == pytest.approx(K, rel=1e-9)
    assert np.all(np.abs(d.poles) < 1.0)
    assert d.riccati_residual() < 1e-9


# ----------------------------------------------------------------------- formulas
def test_the_chapters_formulas_agree_with_their_derivations() -> None:
    for name in fs.FORMULAS:
        assert formulas.agrees(name), name
    assert formulas.latex("continuous_riccati") == r"A^{\top} P + P A - P B R^{-1} B^{\top} P + Q = 0"
    assert sp.simplify(formulas.displayed("state_feedback_polynomial") - st.characteristic_polynomial()) == 0


def test_a_wrong_riccati_equation_does_not_agree() -> None:
    wrong = sp.Eq(fs.A_T * fs.P + fs.P * fs.A + fs.P * fs.B * fs.R**-1 * fs.B_T * fs.P + fs.Q, 0)
    derived = formulas.derived("continuous_riccati")
    assert sp.simplify((wrong.lhs - wrong.rhs) - (derived.lhs - derived.rhs)) != 0


# ----------------------------------------------------------------------- the sampled loop
def test_the_sampled_recursion_is_control_forced_response(prop) -> None:
    pp = st.pole_placement()
    T = st.PROPELLER_SAMPLE_TIME
    run = st.sampled_state_feedback(prop, pp.K_hand, T, 2.0, nbar=pp.nbar, reference=1.0)
    sysd = control.sample_system(prop, T, method="zoh")
    K = np.array([pp.K_hand])
    cl = control.ss(sysd.A - sysd.B @ K, sysd.B * pp.nbar, sysd.C, 0, T)
    resp = control.forced_response(cl, run.t, np.ones_like(run.t))
    assert run.y == pytest.approx(np.asarray(resp.outputs).reshape(-1), abs=1e-12)
    assert run.u == pytest.approx(pp.nbar - run.x @ K[0], abs=1e-12)


def test_sampled_state_feedback_refuses_bad_input(prop) -> None:
    with pytest.raises(ValueError, match="K"):
        st.sampled_state_feedback(prop, [1.0], 0.02, 1.0)
    with pytest.raises(ValueError, match="sample_time"):
        st.sampled_state_feedback(prop, [1.0, 1.0], 0.0, 1.0)
    with pytest.raises(ValueError, match="t_final"):
        st.sampled_state_feedback(prop, [1.0, 1.0], 0.02, 0.01)
    with pytest.raises(ValueError, match="initial_state"):
        st.sampled_state_feedback(prop, [1.0, 1.0], 0.02, 1.0, initial_state=[1.0])
    with pytest.raises(ValueError, match="sys"):
        st.sampled_state_feedback(control.sample_system(prop, 0.02), [1.0, 1.0], 0.02, 1.0)


def test_the_discrete_design_matches_the_continuous_one_at_the_samples() -> None:
    loops = st.propeller_loops()
    t, y = loops.continuous
    d = loops.discrete
    assert d.y == pytest.approx(np.interp(d.t, t, y), abs=2e-3)       # interpolation of a fine grid
    assert abs(loops.metrics["discrete"].overshoot_pct - st.OVERSHOOT_PCT) < 0.05
    assert abs(loops.z_poles[0]) < 1.0
    assert np.abs(loops.z_poles) == pytest.approx(np.abs(np.exp(np.array(st.pole_placement().poles) * loops.sample_time)))
    assert loops.emulated_final == pytest.approx(1.0, abs=1e-12)
    assert loops.metrics["emulated"].overshoot_pct < st.OVERSHOOT_PCT


def test_the_robot_comes_back_upright_and_in_place() -> None:
    rel = st.robot_release()
    d = st.robot_lqr()
    x0 = np.array([math.radians(rel.tilt_deg), 0, 0, 0])
    assert rel.peak_acceleration == pytest.approx(abs(float(d.K[0] @ x0)), rel=1e-12)
    assert abs(rel.run.x[-1]).max() < 1e-6
    assert 0.5 < rel.settling_time < 3.0
    assert rel.radius < 1.0
    with pytest.raises(ValueError, match="tilt_deg"):
        st.robot_release(float("nan"))


# ----------------------------------------------------------------------- claims and exercises
def test_the_chapters_claims_reproduce_and_can_fail() -> None:
    from dataclasses import replace

    from coursekit.claimsets import course_statespace

    claims = course_statespace.claims()
    assert len(claims) >= 15 and all(c.id.startswith("course.ch8.") for c in claims)
    results = [c.evaluate() for c in claims]
    assert [r.claim.id for r in results if r.computed_verdict != "reproduced"] == []
    gain = next(c for c in claims if c.id == "course.ch8.lqr.gain")
    assert replace(gain, published=[p * 1.01 for p in gain.published]).evaluate().computed_verdict == "differs"


def test_the_exercises_are_the_study_with_other_numbers() -> None:
    from coursekit.exercises import check_answer, expected

    prop = st.propeller_system()
    Q, R = st.bryson_weights()
    K, _, _ = control.lqr(prop.A, prop.B, Q, 16 * R)
    assert check_answer("ch8.ex1", tuple(K[0])).right
    placed = control.place(prop.A, prop.B, list(st.design_poles(st.OVERSHOOT_PCT, 1.0)))
    assert check_answer("ch8.ex2", tuple(placed[0])).right
    assert not check_answer("ch8.ex2", expected("ch8.ex1")).right


# ----------------------------------------------------------------------- figures
def _texts(fig) -> list:
    return [t for ax in fig.axes for t in (*ax.texts, ax.title, ax.xaxis.label, ax.yaxis.label,
                                           *ax.get_xticklabels(), *ax.get_yticklabels())
            if t.get_text()] + [t for leg in fig.legends for t in leg.get_texts()]


def test_the_figures_draw_with_readable_text() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from coursekit.views.figures import state_space as fig_ss

    m = st.PROPELLER_MAXIMA
    figs = [fig_ss.r_sweep_figure(np.array(st.R_FACTORS), st.r_sweep(),
                                  control.poles(PROPELLER.transfer_function("identified")),
                                  st.propeller_lqr().poles, -m["angular_rate"] / m["angle"]),
            fig_ss.propeller_loops_figure(st.propeller_loops(), st.OVERSHOOT_PCT, st.SETTLING_TIME),
            fig_ss.robot_release_figure(st.robot_release())]
    for fig in figs:
        texts = _texts(fig)
        assert texts and min(t.get_fontsize() for t in texts) >= 9
        plt.close(fig)
    with pytest.raises(ValueError, match="poles"):
        fig_ss.r_sweep_figure(np.ones(3), np.ones((2, 2)), np.ones(2), np.ones(2), -1.0)


def test_the_figures_are_legible_and_clear_on_a_phone() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from coursekit.views.figure_log import figure_problems, measure
    from coursekit.views.figures import state_space as fig_ss

    m = st.PROPELLER_MAXIMA
    figs = {"r_sweep_figure": fig_ss.r_sweep_figure(np.array(st.R_FACTORS), st.r_sweep(),
                                                    control.poles(PROPELLER.transfer_function("identified")),
                                                    st.propeller_lqr().poles, -m["angular_rate"] / m["angle"]),
            "propeller_loops_figure": fig_ss.propeller_loops_figure(st.propeller_loops(), st.OVERSHOOT_PCT,
                                                                    st.SETTLING_TIME),
            "robot_release_figure": fig_ss.robot_release_figure(st.robot_release())}
    for name, fig in figs.items():
        assert figure_problems(measure(fig)) == [], name
        plt.close(fig)
