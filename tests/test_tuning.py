"""coursekit.design.tuning against python-control and closed-form results."""

from __future__ import annotations

import math

import control
import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
import sympy as sp  # noqa: E402

from coursekit.design import tuning as tu  # noqa: E402
from coursekit.lti import propeller_plant  # noqa: E402

G = propeller_plant("printed")
B0, A1, A0 = 1.3088, 0.632, 9.998


def closed_loop_poles(controller, plant=G) -> np.ndarray:
    return np.sort_complex(control.poles(tu.unity_feedback(controller, plant)))


def test_second_order_coefficients() -> None:
    assert tu.second_order_coefficients(G) == pytest.approx((B0, A1, A0))
    assert tu.second_order_coefficients(control.tf([2.0], [2.0, 1.0, 4.0])) == pytest.approx((1.0, 0.5, 2.0))
    with pytest.raises(ValueError, match="plant"):
        tu.second_order_coefficients(control.tf([1.0], [1.0, 1.0]))
    with pytest.raises(ValueError, match="plant"):
        tu.second_order_coefficients("G")


# ---------------------------------------------------------------- Ziegler-Nichols
def test_routh_array_numeric_and_symbolic() -> None:
    rows = tu.routh_array([1, 6, 11, 6])  # (s+1)(s+2)(s+3)
    assert [float(r[0]) for r in rows] == pytest.approx([1, 6, 10, 6])
    K = sp.Symbol("K")
    rows = tu.routh_array([1, 3, 3, 1 + K])  # (s+1)^3 + K
    assert sp.simplify(rows[2][0] - (8 - K) / 3) == 0  # marginal at K = 8
    rows = tu.routh_array([1, A1, A0 + B0 * K])
    assert [sp.simplify(r[0]) for r in rows] == [1, sp.Float(A1), sp.Float(A0) + sp.Float(B0) * K]
    with pytest.raises(ValueError, match="coefficients"):
        tu.routh_array([1])
    with pytest.raises(ValueError, match="coefficients"):
        tu.routh_array([0, 1, 2])


def test_ultimate_gain_of_the_plant_does_not_exist() -> None:
    assert tu.ultimate_gain(G) is None
    gm, _, wcg, _ = control.margin(G)
    assert math.isinf(gm) and math.isnan(wcg)  # python-control agrees: no phase crossover


@pytest.mark.parametrize("plant", [
    control.tf([1.0], [1.0, 3.0, 3.0, 1.0]),                      # 1/(s+1)^3: Kcr = 8, w = sqrt(3)
    control.tf([2.0], np.polymul([1.0, 0.5], [1.0, 2.0, 5.0])),
    control.tf([1.0, 3.0], np.polymul(np.polymul([1.0, 1.0], [1.0, 2.0]), [1.0, 0.5, 4.0])),
])
def test_ultimate_gain_matches_the_gain_margin(plant) -> None:
    ug = tu.ultimate_gain(plant)
    gm, _, wcg, _ = control.margin(plant)
    assert ug is not None
    assert ug.k_cr == pytest.approx(gm, rel=1e-6)
    assert ug.omega == pytest.approx(wcg, rel=1e-6)
    assert ug.p_cr == pytest.approx(2 * math.pi / wcg, rel=1e-6)
    poles = control.poles(control.feedback(ug.k_cr * plant, 1))
    assert np.min(np.abs(poles - 1j * ug.omega)) < 1e-6


def test_third_order_example_closed_form() -> None:
    ug = tu.ultimate_gain(control.tf([1.0], [1.0, 3.0, 3.0, 1.0]))
    assert ug.k_cr == pytest.approx(8.0) and ug.omega == pytest.approx(math.sqrt(3.0))


def test_proportional_loop_period_never_exceeds_the_open_loop_period() -> None:
    z0, p0 = tu.proportional_loop(G, 0.0)
    assert z0 == pytest.approx(A1 / (2 * math.sqrt(A0)))
    periods = [tu.proportional_loop(G, k)[1] for k in np.linspace(0.0, 100.0, 201)]
    assert max(periods) == pytest.approx(p0)
    z17, p17 = tu.proportional_loop(G, 17.0)
    wn = math.sqrt(A0 + B0 * 17)
    assert z17 == pytest.approx(A1 / (2 * wn))
    assert p17 == pytest.approx(2 * math.pi / (wn * math.sqrt(1 - z17**2)))
    with pytest.raises(ValueError, match="gain"):
        tu.proportional_loop(G, -100.0)


def test_ziegler_nichols_tables() -> None:
    for kind, (a, b, c) in {"P": (0.5, math.inf, 0.0), "PI": (0.45, 1 / 1.2, 0.0),
                            "PID": (0.6, 0.5, 0.125)}.items():
        zn = tu.ziegler_nichols(10.0, 2.0, kind)
        assert (zn.kp, zn.ti, zn.td) == pytest.approx((10 * a, 2 * b, 2 * c))
    pi = tu.ziegler_nichols(17.0, 9.0, "PI")
    assert (pi.kp, pi.ti) == pytest.approx((7.65, 7.5))
    assert pi.pid.as_tuple() == pytest.approx((7.65, 1.02, 0.0))
    assert tu.ziegler_nichols(17.0, 9.0, "P").pid.ki == 0.0
    pid = tu.ziegler_nichols(10.0, 2.0, "PID").pid
    assert pid.as_tuple() == pytest.approx((6.0, 6.0, 1.5))


@pytest.mark.parametrize("args, name", [((0.0, 1.0), "k_cr"), ((1.0, -1.0), "p_cr"),
                                        ((float("nan"), 1.0), "k_cr"), ((1.0, 1.0, "PD"), "kind")])
def test_ziegler_nichols_bad_input(args, name) -> None:
    with pytest.raises(ValueError, match=name):
        tu.ziegler_nichols(*args)


# ---------------------------------------------------------------- pole placement PID
def test_pid_pole_placement_puts_the_poles_on_the_targets() -> None:
    targets = [complex(-2, 2.5), complex(-2, -2.5), -7.0]
    pid = tu.pid_pole_placement(G, targets)
    assert np.allclose(closed_loop_poles(pid), np.sort_complex(targets))
    # closed form
    q = np.real(np.poly(targets))
    assert pid.kd == pytest.approx((q[1] - A1) / B0)
    assert pid.kp == pytest.approx((q[2] - A0) / B0)
    assert pid.ki == pytest.approx(q[3] / B0)


def test_pid_pole_placement_with_the_reports_target_cancels_the_plant() -> None:
    pid = tu.pid_pole_placement(G, [-3.3, *np.roots([1, A1, A0])])
    assert (pid.kd, pid.kp, pid.ki) == pytest.approx((3.3 / B0, 3.3 * A1 / B0, 3.3 * A0 / B0))
    assert np.allclose(np.sort_complex(pid.zeros), np.sort_complex(np.roots([1, A1, A0])))


def test_pid_pole_placement_symbolic_equations() -> None:
    eqs = tu.pid_pole_placement_equations(B0, A1, A0, (3.932, 12.0836, 32.993))
    sol = eqs.solution
    assert float(sol[tu.Kd_s]) == pytest.approx((3.932 - A1) / B0)
    assert float(sol[tu.Kp_s]) == pytest.approx((12.0836 - A0) / B0)
    assert len(eqs.equations) == 3
    with pytest.raises(ValueError, match="target"):
        tu.pid_pole_placement_equations(B0, A1, A0, (1.0, 2.0))


@pytest.mark.parametrize("poles", [[-1.0, -2.0], [complex(-1, 1), -2.0, -3.0], [-1.0, float("nan"), -2.0]])
def test_pid_pole_placement_bad_poles(poles) -> None:
    with pytest.raises(ValueError, match="poles"):
        tu.pid_pole_placement(G, poles)


def test_pid_pole_cancellation_gives_a_first_order_loop() -> None:
    pid = tu.pid_pole_cancellation(G, 2.0)
    T = tu.unity_feedback(pid, G)
    t = np.linspace(0.0, 5.0, 501)
    y = tu.step_samples(T, t)
    assert np.allclose(y, 1.0 - np.exp(-2.0 * t), atol=1e-8)
    with pytest.raises(ValueError, match="closed_loop_pole"):
        tu.pid_pole_cancellation(G, 0.0)


def test_design_poles_inverts_the_overshoot_formula() -> None:
    p, q = tu.design_poles(10.0, 2.0)
    assert p == q.conjugate() and p.real == pytest.approx(-2.0)
    zeta = -p.real / abs(p)
    assert 100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)) == pytest.approx(10.0)
    for bad, name in (((0.0, 1.0), "overshoot_pct"), ((100.0, 1.0), "overshoot_pct"), ((10.0, -1.0), "settling")):
        with pytest.raises(ValueError, match=name):
            tu.design_poles(*bad)


# ---------------------------------------------------------------- frequency response
def test_margins_match_python_control() -> None:
    m = tu.margins(G)
    assert math.isinf(m.gain_margin) and math.isinf(m.phase_margin)
    assert not m.has_gain_crossover and not m.has_phase_crossover
    wpk = math.sqrt(A0 - A1**2 / 2)  # resonance of b0/(s^2 + a1 s + a0)
    assert m.peak_frequency == pytest.approx(wpk, rel=2e-3)
    assert m.peak_gain == pytest.approx(B0 / (A1 * math.sqrt(A0 - A1**2 / 4)), rel=1e-4)
    m10 = tu.margins(10 * G)
    gm, pm, wcg, wcp = control.margin(10 * G)
    assert (m10.phase_margin, m10.gain_crossover) == pytest.approx((pm, wcp))
    assert m10.has_gain_crossover


def test_pid_frequency_response_hits_the_asked_margin() -> None:
    pid = tu.pid_frequency_response(G, 8.0, 60.0)
    L = pid.transfer_function() * G
    _, pm, _, wcp = control.margin(L)
    assert pm == pytest.approx(60.0, abs=1e-6) and wcp == pytest.approx(8.0, rel=1e-6)
    assert pid.ki * 4 * (pid.kd / pid.kp) == pytest.approx(pid.kp)  # Ti = 4 Td
    with pytest.raises(ValueError, match="crossover"):
        tu.pid_frequency_response(G, 1.0, 80.0)  # below resonance: would need > 90 degrees
    with pytest.raises(ValueError, match="phase_margin"):
        tu.pid_frequency_response(G, 8.0, 120.0)


# ---------------------------------------------------------------- lead-lag
def test_lead_lag_pole_placement() -> None:
    targets = [complex(-2, 2.73), complex(-2, -2.73), -10.0, -12.0]
    ll = tu.lead_lag_pole_placement(G, targets, 0.6)
    assert ll.poles[0] == 0.6
    assert np.allclose(closed_loop_poles(ll), np.sort_complex(targets), atol=1e-8)
    # static error of a unit step: a0 p1 p2 / Q(0)
    q0 = float(np.real(np.poly(targets))[-1])
    T = tu.unity_feedback(ll, G)
    assert 1 - control.dcgain(T) == pytest.approx(A0 * 0.6 * ll.poles[1] / q0)
    with pytest.raises(ValueError, match="poles"):
        tu.lead_lag_pole_placement(G, targets[:3], 0.6)
    with pytest.raises(ValueError, match="lag_pole"):
        tu.lead_lag_pole_placement(G, targets, float("inf"))


def test_lead_lag_transfer_function_and_static_gain() -> None:
    ll = tu.LeadLag(10.0, (9.0, 4.0), (0.6, 10.0))
    C = ll.transfer_function()
    assert control.dcgain(C) == pytest.approx(10 * 36 / 6) == pytest.approx(ll.static_gain)


# ---------------------------------------------------------------- state feedback
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_ackermann_matches_acker_and_place(seed) -> None:
    rng = np.random.default_rng(seed)
    n = 3
    A = rng.normal(size=(n, n))
    B = rng.normal(size=(n, 1))
    poles = [-1.0, -2.0, -3.5]
    K = tu.ackermann(A, B, poles)
    assert np.allclose(K, np.asarray(control.acker(A, B, poles)).reshape(-1))
    assert np.allclose(K, np.asarray(control.place(A, B, poles)).reshape(-1))
    assert np.allclose(np.sort(np.linalg.eigvals(A - B @ K.reshape(1, -1)).real), sorted(poles))


def test_ackermann_on_the_plant_closed_form() -> None:
    A, B, C = tu.companion_form(G)
    targets = [complex(-2, 3), complex(-2, -3)]
    K = tu.ackermann(A, B, targets)
    assert K == pytest.approx([(13.0 - A0) / B0, (4.0 - A1) / B0])
    assert tu.controllability_matrix(A, B) == pytest.approx(np.array([[0, B0], [B0, -A1 * B0]]))


def test_ackermann_rejects_uncontrollable_pairs() -> None:
    with pytest.raises(ValueError, match="controllable"):
        tu.ackermann(np.diag([-1.0, -2.0]), np.array([[1.0], [0.0]]), [-3.0, -4.0])
    with pytest.raises(ValueError, match="A must be square"):
        tu.ackermann(np.ones((2, 3)), np.ones((2, 1)), [-1.0, -2.0])
    with pytest.raises(ValueError, match="B must have"):
        tu.ackermann(np.eye(2), np.ones((3, 1)), [-1.0, -2.0])


def test_reference_gain_gives_unit_dc_gain() -> None:
    A, B, C = tu.companion_form(G)
    K = tu.ackermann(A, B, tu.design_poles(10.0, 2.0))
    nbar = tu.reference_gain(A, B, C, K)
    assert nbar == pytest.approx((A0 + B0 * K[0]) / B0)
    assert control.dcgain(tu.state_feedback_loop(A, B, C, K, nbar)) == pytest.approx(1.0)
    # the report's regulator without Nbar: final value b0 / (a0 + b0 k1)
    T = tu.state_feedback_loop(A, B, C, tu.REPORT_STATE_GAIN)
    assert control.dcgain(T) == pytest.approx(B0 / (A0 + B0 * 183.24))


def test_state_feedback_integral_places_three_poles_and_tracks() -> None:
    A, B, C = tu.companion_form(G)
    targets = [*tu.design_poles(10.0, 2.0), -10.0]
    K, ki = tu.state_feedback_integral(A, B, C, targets)
    T = tu.integral_loop(A, B, C, K, ki)
    assert np.allclose(np.sort_complex(control.poles(T)), np.sort_complex(targets))
    assert control.dcgain(T) == pytest.approx(1.0)
    # the same gains as the pole-placement PID (PID with derivative on the measurement)
    pid = tu.pid_pole_placement(G, targets)
    assert (K[0], K[1], ki) == pytest.approx((pid.kp, pid.kd, pid.ki))


# ---------------------------------------------------------------- metrics
def test_step_samples_match_control_step_response() -> None:
    for T in (tu.unity_feedback(tu.REPORT_PP_PID, G), tu.unity_feedback(tu.REPORT_ZN_PI, G),
              tu.state_feedback_loop(*tu.companion_form(G), tu.REPORT_STATE_GAIN)):
        t = np.linspace(0.0, 10.0, 2001)
        ref = np.asarray(control.step_response(T, t).outputs).reshape(-1)
        assert np.allclose(tu.step_samples(T, t), ref, atol=1e-9)


def test_closed_loop_metrics_second_order_closed_form() -> None:
    wn, zeta = 3.0, 0.3
    T = control.tf([wn**2], [1.0, 2 * zeta * wn, wn**2])
    m = tu.closed_loop_metrics(T)
    assert m.stable and m.final_value == pytest.approx(1.0)
    assert m.overshoot_pct == pytest.approx(100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)), rel=1e-5)
    info = control.step_info(T, T=np.linspace(0, 30, 300001))
    assert m.settling_time == pytest.approx(info["SettlingTime"], abs=2e-4)
    assert m.meets()


def test_closed_loop_metrics_of_an_unstable_loop() -> None:
    m = tu.closed_loop_metrics(tu.unity_feedback(tu.REPORT_LEAD_LAG, G))
    assert not m.stable and math.isnan(m.overshoot_pct) and math.isinf(m.settling_time)
    assert not m.meets() and not m.tracks_reference
    with pytest.raises(ValueError, match="closed_loop"):
        tu.closed_loop_metrics(3.0)


def test_polynomial_latex_orders_by_power() -> None:
    text = tu.polynomial_latex(tu.proportional_characteristic_polynomial(G).as_expr())
    assert text.startswith("s^{2} + 0.632")
    sym = tu.pid_pole_placement_equations(*sp.symbols("b_0 a_1 a_0"), sp.symbols("q_2 q_1 q_0"))
    assert tu.polynomial_latex(sym.characteristic).startswith("s^{3} + \\left(")


def test_pid_dataclass() -> None:
    pid = tu.PID(1.0, 2.0, 3.0)
    C = pid.transfer_function()
    assert np.allclose(np.squeeze(C.num), [3.0, 1.0, 2.0])
    assert tu.PID(2.0, 0.0, 0.0).transfer_function().num[0][0][0] == 2.0
    with pytest.raises(ValueError, match="kd"):
        tu.PID(1.0, 1.0, float("inf"))


# ---------------------------------------------------------------- the comparison
def test_designs_and_method_table() -> None:
    ds = tu.designs()
    by = {(d.method, d.by, d.controller.split(":")[0]): d for d in ds}
    assert len(ds) == 17
    report = [d for d in ds if d.by == "teles2019" and d.closed_loop is not None]
    verdicts = {d.method: d.metrics().meets() for d in report}
    assert verdicts == {"Ziegler-Nichols (ultimate gain)": False, "PID by pole placement": False,
                        "Lead-lag by pole placement": False, "State feedback": False}
    course = [d for d in ds if d.by == "course" and d.closed_loop is not None]
    meets = {d.controller: d.metrics().meets() for d in course}
    assert sum(meets.values()) == len(meets) - 1  # all but ZN with the report's Kcr, Pcr
    assert not meets[next(k for k in meets if k.startswith("Kcr"))]
    table = tu.method_table()
    assert len(table.rows) == 17 and "meets" in table.columns
    assert any(r[3] == "unstable" for r in table.rows)
    assert by  # keys are well formed


def test_figures_draw() -> None:
    import matplotlib.pyplot as plt

    fig = tu.step_figure({"report PP": tu.unity_feedback(tu.REPORT_PP_PID, G)}, t_final=5.0)
    assert len(fig.axes) == 1
    fig2 = tu.bode_figure({"G": G, "10 G": 10 * G})
    assert len(fig2.axes) == 2
    fig3 = tu.proportional_sweep_figure(G, np.linspace(0, 40, 41), report_gain=17, report_period=9)
    assert len(fig3.axes) == 2
    for f in (fig, fig2, fig3):
        plt.close(f)
    with pytest.raises(ValueError, match="loops"):
        tu.step_figure({})
    with pytest.raises(ValueError, match="w_min"):
        tu.bode_figure({"G": G}, w_min=10.0, w_max=1.0)


def test_closed_loop_for_and_robustness() -> None:
    law = tu.StateFeedbackLaw((1.0, 2.0), 3.0)
    T = tu.closed_loop_for(law, G)
    A, B, C = tu.companion_form(G)
    assert np.allclose(np.asarray(T.A), A - B @ np.array([[1.0, 2.0]]))
    with pytest.raises(ValueError, match="law"):
        tu.closed_loop_for("PID", G)
    table = tu.robustness_table()
    assert [r[-1] for r in table.rows].count("yes") == len(table.rows) - 1
    variants = tu.damping_variants_table()
    assert [r[1] for r in variants.rows] == ["0.7191", "0.632", "0.7008", "0.7"]


def test_disturbance_loop_keeps_the_cancelled_poles() -> None:
    Td = tu.disturbance_loop(tu.pid_pole_cancellation(G, 2.0), G)
    poles = control.poles(Td)
    assert np.min(np.abs(poles - complex(-0.316, 3.1461))) < 1e-3
    assert control.dcgain(Td) == pytest.approx(0.0, abs=1e-9)  # the integrator rejects a constant torque
