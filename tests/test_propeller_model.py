"""coursekit.models.propeller: the propeller pendulum's model (teles2019 Sections 3.1-3.2).

Expected values are written here by hand from the report's literals
(m = 0.018 kg, L = 0.282 m, g = 9.81, omega_n = 3.1621, zeta = 0.1137, K = 0.00651).
"""

from __future__ import annotations

import math

import control
import numpy as np
import pytest
import sympy as sp

from coursekit.plants import PROPELLER
from coursekit.models import propeller as pm
from coursekit.params import PropellerPendulumParams

M, LL, G0, WN, ZETA, KV = 0.018, 0.282, 9.81, 3.1621, 0.1137, 0.00651
J_HAND = M * G0 * LL / WN**2
C_HAND = 2 * ZETA * WN * J_HAND


def test_equation_of_motion_is_eulers_law_with_three_torques() -> None:
    eq = pm.equation_of_motion()
    th = pm.theta
    expected = pm.K * pm.V - pm.c * th.diff(pm.t) - pm.m * pm.g * pm.L * sp.sin(th)
    assert sp.simplify(eq.lhs - pm.J * th.diff(pm.t, 2)) == 0
    assert sp.simplify(eq.rhs - expected) == 0


def test_linearization_about_rest_is_the_reports_model() -> None:
    eq = pm.linearize(0)
    d = pm.dtheta
    residual = sp.expand(eq.lhs - eq.rhs)
    expected = pm.J * d.diff(pm.t, 2) + pm.c * d.diff(pm.t) + pm.m * pm.g * pm.L * d - pm.K * pm.dV
    assert sp.simplify(residual - expected) == 0


def test_linearization_about_an_operating_angle_has_cosine_stiffness() -> None:
    eq = pm.linearize(pm.theta0)
    stiffness = sp.expand(eq.lhs).coeff(pm.dtheta)
    assert sp.simplify(stiffness - pm.m * pm.g * pm.L * sp.cos(pm.theta0)) == 0
    assert sp.simplify(pm.equilibrium_voltage(pm.theta0) - pm.m * pm.g * pm.L * sp.sin(pm.theta0) / pm.K) == 0


def test_transfer_function_and_state_space_agree() -> None:
    tf = pm.transfer_function()
    assert sp.simplify(tf - pm.K / (pm.J * pm.s**2 + pm.c * pm.s + pm.m * pm.g * pm.L)) == 0
    A, B, C, D = pm.state_space()
    assert A == sp.Matrix([[0, 1], [-pm.m * pm.g * pm.L / pm.J, -pm.c / pm.J]])
    assert B == sp.Matrix([[0], [pm.K / pm.J]])
    assert C == sp.Matrix([[1, 0]]) and D == sp.Matrix([[0]])
    assert sp.simplify(pm.state_space_transfer_function() - tf) == 0
    # returned matrices are copies: mutating one does not poison the cache
    A[0, 0] = 99
    assert pm.state_space()[0][0, 0] == 0


def test_standard_form_matching_solves_for_j_c_and_static_gain() -> None:
    sol = pm.standard_form_matching()
    assert sp.simplify(sol[pm.J] - pm.m * pm.g * pm.L / pm.omega_n**2) == 0
    assert sp.simplify(sol[pm.c] - 2 * pm.zeta * pm.omega_n * sol[pm.J]) == 0
    assert sp.simplify(sol[pm.K_m] - pm.K / (pm.m * pm.g * pm.L)) == 0


def test_printed_equations_all_agree_except_the_taylor_step() -> None:
    checks = pm.check_printed_equations()
    wrong = {k for k, c in checks.items() if not c.agrees}
    assert wrong == {"Eq. (2) step"}
    assert {"Eq. (2)", "Eq. (5)", "Eq. (6)", "Eq. (7)", "Eq. (8)", "A", "B", "C", "D", "Eq. (2.1)"} <= set(checks)


def test_linear_model_numbers_match_hand_values_and_lti() -> None:
    lm = pm.linear_model(0.0)
    assert lm.a0 == pytest.approx(WN**2, rel=1e-12)
    assert lm.a1 == pytest.approx(2 * ZETA * WN, rel=1e-12)
    assert lm.b0 == pytest.approx(KV / J_HAND, rel=1e-12)
    assert lm.damping_ratio == pytest.approx(ZETA, rel=1e-12)
    assert lm.natural_frequency == pytest.approx(WN, rel=1e-12)
    assert lm.V0 == 0.0
    G = PROPELLER.transfer_function("identified")
    assert np.allclose(np.sort_complex(control.poles(G)), np.sort_complex(lm.poles))
    assert control.dcgain(G) == pytest.approx(lm.b0 / lm.a0)
    ss_from_model = control.ss(lm.A, lm.B, lm.C, lm.D)
    assert control.dcgain(ss_from_model) == pytest.approx(control.dcgain(G))


def test_linear_model_at_45_degrees() -> None:
    a = math.pi / 4
    lm = pm.linear_model(a)
    assert lm.a0 == pytest.approx(WN**2 * math.cos(a), rel=1e-12)
    assert lm.V0 == pytest.approx(M * G0 * LL * math.sin(a) / KV, rel=1e-12)


@pytest.mark.parametrize("bad", [-0.1, math.pi / 2, 2.0, float("nan")])
def test_linear_model_rejects_bad_angles(bad: float) -> None:
    with pytest.raises(ValueError, match="operating_angle"):
        pm.linear_model(bad)


def test_nonlinear_simulation_settles_at_the_arcsine_angle() -> None:
    p = PropellerPendulumParams()
    v = p.gravity_stiffness * (math.pi / 4) / p.K  # the voltage the linear model says holds 45 degrees
    t, th = pm.simulate_nonlinear(v, t_final=60.0, n=601)
    assert t[-1] == pytest.approx(60.0)
    assert th[-1] == pytest.approx(math.asin(math.pi / 4), abs=1e-4)
    # small voltage: the linear model's static gain
    t, th = pm.simulate_nonlinear(0.01, t_final=60.0, n=601)
    assert th[-1] == pytest.approx(0.01 * p.static_gain, rel=1e-4)


@pytest.mark.parametrize("kwargs, name", [
    ({"voltage": float("nan")}, "voltage"),
    ({"voltage": 1.0, "t_final": 0.0}, "t_final"),
    ({"voltage": 1.0, "n": 1}, "n"),
    ({"voltage": 1.0, "initial_angle": float("inf")}, "initial_angle"),
])
def test_simulate_nonlinear_rejects_bad_input(kwargs: dict, name: str) -> None:
    with pytest.raises(ValueError, match=name):
        pm.simulate_nonlinear(**kwargs)


def test_small_angle_error_and_limit() -> None:
    assert pm.small_angle_error(math.radians(60)) == pytest.approx((math.pi / 3 - math.sin(math.pi / 3))
                                                                  / math.sin(math.pi / 3))
    lim = pm.small_angle_limit(0.10)
    assert pm.small_angle_error(lim) == pytest.approx(0.10, abs=1e-9)
    assert 40 < math.degrees(lim) < 45
    with pytest.raises(ValueError, match="angle"):
        pm.small_angle_error(0.0)
    with pytest.raises(ValueError, match="tolerance"):
        pm.small_angle_limit(-1.0)


def test_numeric_values_cover_every_symbol() -> None:
    vals = pm.numeric_values()
    assert vals[pm.J] == pytest.approx(J_HAND)
    assert vals[pm.c] == pytest.approx(C_HAND)
    num = pm.transfer_function().subs(vals)
    assert not (num.free_symbols - {pm.s})


def test_latex_uses_dot_notation() -> None:
    text = pm.latex(pm.equation_of_motion())
    assert r"\ddot{\theta}" in text and r"\dot{\theta}" in text


def test_linear_vs_nonlinear_final_angles() -> None:
    cmp = pm.linear_vs_nonlinear(math.pi / 4, t_final=80.0, n=801)
    assert cmp.final_linear == pytest.approx(math.pi / 4, abs=1e-5)
    assert cmp.final_nonlinear == pytest.approx(math.asin(math.pi / 4), abs=1e-4)
    with pytest.raises(ValueError, match="target_angle"):
        pm.linear_vs_nonlinear(1.2)


# -- chapters 11 and 12's figures, legible on a phone, no collisions (issue 22) -------------------
def _problems(fig):
    from coursekit.views.figure_log import problems_of

    assert fig.get_size_inches()[0] <= 4.8                           # one column
    return problems_of(fig)


def _chapter12_step_calls():
    """step_figure's calls in chapter 12 (and chapter 11's open-loop variants), with their data."""
    from coursekit.design.leadlag import lead_lag_pole_placement
    from coursekit.design.loops import unity_feedback
    from coursekit.design.pole_placement import design_poles, pid_pole_cancellation, pid_pole_placement
    from coursekit.design.state_feedback import (ackermann, companion_form, integral_loop, reference_gain,
                                                 state_feedback_integral, state_feedback_loop)
    from coursekit.design.ziegler_nichols import ziegler_nichols
    from coursekit.studies.propeller_tuning import (DESIGN_OVERSHOOT_PCT, DESIGN_SETTLING_TIME, FAR_POLE_FACTOR,
                                                    REPORT_LEAD_LAG, REPORT_PP_PID, REPORT_STATE_GAIN,
                                                    REPORT_ZN_PI, disturbance_loop)

    G = PROPELLER.transfer_function("printed")
    zn = ziegler_nichols(17.0, 9.0, "PI")
    pair = design_poles(DESIGN_OVERSHOOT_PCT, DESIGN_SETTLING_TIME)
    far = FAR_POLE_FACTOR * pair[0].real
    spec = pid_pole_placement(G, [*pair, far])
    ll = lead_lag_pole_placement(G, [*pair, far, 1.2 * far], REPORT_LEAD_LAG.poles[0])
    A, B, C = companion_form(G)
    K = ackermann(A, B, pair)
    K_i, k_i = state_feedback_integral(A, B, C, [*pair, far])
    return {
        "variants": (dict(loops={"G(s) as printed (a1 = 0.632)": G,
                                 "identified plant (a1 = 0.719)": PROPELLER.transfer_function("identified")},
                          t_final=15.0, requirement=None, reference=None, ylabel="angle (rad) for a 1 V step")),
        "ziegler-nichols": dict(loops={"report's PI, as printed": unity_feedback(REPORT_ZN_PI, G),
                                       f"Kp = {zn.kp:.2f}, Ti = {zn.ti:.2f} s, standard form":
                                           unity_feedback(zn.pid, G)}, t_final=60.0),
        "pole placement": dict(loops={"report's gains": unity_feedback(REPORT_PP_PID, G),
                                      "target from the requirement": unity_feedback(spec, G)}, t_final=8.0),
        "disturbance": dict(loops={"pole cancellation": disturbance_loop(pid_pole_cancellation(G, -pair[0].real), G),
                                   "pole placement, target from the requirement": disturbance_loop(spec, G)},
                            t_final=12.0, requirement=None, reference=0.0,
                            ylabel="angle (rad) after a 1 V input disturbance"),
        "lead-lag": dict(loops={"report's lead-lag (unstable)": unity_feedback(REPORT_LEAD_LAG, G),
                                "lead-lag by pole placement": unity_feedback(ll, G)}, t_final=4.0, ylim=(-0.5, 2.5)),
        "state feedback": dict(loops={
            "report's K, with Nbar added (shape only)":
                state_feedback_loop(A, B, C, REPORT_STATE_GAIN, reference_gain(A, B, C, REPORT_STATE_GAIN)),
            "poles from the requirement, Nbar": state_feedback_loop(A, B, C, K, reference_gain(A, B, C, K)),
            "poles from the requirement, integral action": integral_loop(A, B, C, K_i, k_i)}, t_final=5.0),
    }


@pytest.mark.parametrize("case", ["variants", "ziegler-nichols", "pole placement", "disturbance", "lead-lag",
                                  "state feedback"])
def test_step_figure_reads_on_a_phone(case):
    from coursekit.views.figures.propeller import step_figure

    assert _problems(step_figure(**_chapter12_step_calls()[case])) == []


def test_step_figure_leaves_out_only_what_its_ylim_hides():
    """The unstable lead-lag leaves the view: the samples far outside it are blanked, those inside
    (and the first one past each edge) are the step response's."""
    from coursekit.design.loops import unity_feedback
    from coursekit.studies.propeller_tuning import REPORT_LEAD_LAG, step_samples
    from coursekit.views.figures.propeller import step_figure

    import matplotlib.pyplot as plt

    T = unity_feedback(REPORT_LEAD_LAG, PROPELLER.transfer_function("printed"))
    fig = step_figure({"unstable": T}, t_final=4.0, requirement=None, ylim=(-0.5, 2.5))
    line = fig.axes[0].get_lines()[0]
    x, y = (np.asarray(v, dtype=float) for v in line.get_data())
    ref = step_samples(T, x)
    inside = (ref >= -0.5) & (ref <= 2.5)
    assert np.isnan(y).any() and np.array_equal(y[inside], ref[inside])
    beside_inside = np.zeros_like(inside)
    beside_inside[1:] |= inside[:-1]
    beside_inside[:-1] |= inside[1:]
    near_edge = ~inside & beside_inside
    assert np.array_equal(y[near_edge], ref[near_edge])
    plt.close(fig)


def test_bode_figure_reads_on_a_phone():
    from coursekit.design.frequency import pid_frequency_response
    from coursekit.studies.propeller_tuning import FR_CROSSOVER, FR_PHASE_MARGIN
    from coursekit.views.figures.propeller import bode_figure

    G = PROPELLER.transfer_function("printed")
    fr = pid_frequency_response(G, FR_CROSSOVER, FR_PHASE_MARGIN)
    assert _problems(bode_figure({"G(s)": G, "10 G(s)": 10 * G, "PID x G(s)": fr.transfer_function() * G})) == []


def test_proportional_sweep_figure_reads_on_a_phone():
    from coursekit.views.figures.propeller import proportional_sweep_figure

    fig = proportional_sweep_figure(PROPELLER.transfer_function("printed"), np.linspace(0.0, 60.0, 301), 17, 9)
    assert _problems(fig) == []
