"""teles2019's tuning methods (coursekit.design.*) and chapter 10's study, against python-control
and closed-form results; the figures' drawn data against direct computations."""

from __future__ import annotations

import math

import control
import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
import sympy as sp  # noqa: E402

from coursekit.design.frequency import margins, pid_frequency_response  # noqa: E402
from coursekit.design.leadlag import LeadLag, lead_lag_pole_placement  # noqa: E402
from coursekit.design.loops import second_order_coefficients, unity_feedback  # noqa: E402
from coursekit.design.pole_placement import (  # noqa: E402
    Kd_s,
    Kp_s,
    design_poles,
    pid_pole_cancellation,
    pid_pole_placement,
    pid_pole_placement_equations,
    polynomial_latex,
)
from coursekit.design.stability import (  # noqa: E402
    proportional_characteristic_polynomial,
    proportional_loop,
    routh_array,
    ultimate_gain,
)
from coursekit.design.state_feedback import (  # noqa: E402
    StateFeedbackLaw,
    ackermann,
    companion_form,
    controllability_matrix,
    integral_loop,
    reference_gain,
    state_feedback_integral,
    state_feedback_loop,
)
from coursekit.design.ziegler_nichols import ziegler_nichols  # noqa: E402
from coursekit.plants import PROPELLER  # noqa: E402
from coursekit.studies.propeller_tuning import (  # noqa: E402
    REPORT_LEAD_LAG,
    REPORT_PP_PID,
    REPORT_STATE_GAIN,
    REPORT_ZN_PI,
    closed_loop_for,
    closed_loop_metrics,
    designs,
    disturbance_loop,
    step_samples,
)
from coursekit.views.figures.propeller import (  # noqa: E402
    bode_figure,
    damping_variants_table,
    method_table,
    proportional_sweep_figure,
    robustness_table,
    step_figure,
)

G = PROPELLER.transfer_function("printed")
B0, A1, A0 = 1.3088, 0.632, 9.998


def closed_loop_poles(controller, plant=G) -> np.ndarray:
    return np.sort_complex(control.poles(unity_feedback(controller, plant)))


def test_second_order_coefficients() -> None:
    assert second_order_coefficients(G) == pytest.approx((B0, A1, A0))
    assert second_order_coefficients(control.tf([2.0], [2.0, 1.0, 4.0])) == pytest.approx((1.0, 0.5, 2.0))
    with pytest.raises(ValueError, match="plant"):
        second_order_coefficients(control.tf([1.0], [1.0, 1.0]))
    with pytest.raises(ValueError, match="plant"):
        second_order_coefficients("G")


# ---------------------------------------------------------------- Ziegler-Nichols
def test_routh_array_numeric_and_symbolic() -> None:
    rows = routh_array([1, 6, 11, 6])  # (s+1)(s+2)(s+3)
    assert [float(r[0]) for r in rows] == pytest.approx([1, 6, 10, 6])
    K = sp.Symbol("K")
    rows = routh_array([1, 3, 3, 1 + K])  # (s+1)^3 + K
    assert sp.simplify(rows[2][0] - (8 - K) / 3) == 0  # marginal at K = 8
    rows = routh_array([1, A1, A0 + B0 * K])
    assert [sp.simplify(r[0]) for r in rows] == [1, sp.Float(A1), sp.Float(A0) + sp.Float(B0) * K]
    with pytest.raises(ValueError, match="coefficients"):
        routh_array([1])
    with pytest.raises(ValueError, match="coefficients"):
        routh_array([0, 1, 2])


def test_ultimate_gain_of_the_plant_does_not_exist() -> None:
    assert ultimate_gain(G) is None
    gm, _, wcg, _ = control.margin(G)
    assert math.isinf(gm) and math.isnan(wcg)  # python-control agrees: no phase crossover


@pytest.mark.parametrize("plant", [
    control.tf([1.0], [1.0, 3.0, 3.0, 1.0]),                      # 1/(s+1)^3: Kcr = 8, w = sqrt(3)
    control.tf([2.0], np.polymul([1.0, 0.5], [1.0, 2.0, 5.0])),
    control.tf([1.0, 3.0], np.polymul(np.polymul([1.0, 1.0], [1.0, 2.0]), [1.0, 0.5, 4.0])),
])
def test_ultimate_gain_matches_the_gain_margin(plant) -> None:
    ug = ultimate_gain(plant)
    gm, _, wcg, _ = control.margin(plant)
    assert ug is not None
    assert ug.k_cr == pytest.approx(gm, rel=1e-6)
    assert ug.omega == pytest.approx(wcg, rel=1e-6)
    assert ug.p_cr == pytest.approx(2 * math.pi / wcg, rel=1e-6)
    poles = control.poles(control.feedback(ug.k_cr * plant, 1))
    assert np.min(np.abs(poles - 1j * ug.omega)) < 1e-6


def test_third_order_example_closed_form() -> None:
    ug = ultimate_gain(control.tf([1.0], [1.0, 3.0, 3.0, 1.0]))
    assert ug.k_cr == pytest.approx(8.0) and ug.omega == pytest.approx(math.sqrt(3.0))


def test_proportional_loop_period_never_exceeds_the_open_loop_period() -> None:
    z0, p0 = proportional_loop(G, 0.0)
    assert z0 == pytest.approx(A1 / (2 * math.sqrt(A0)))
    periods = [proportional_loop(G, k)[1] for k in np.linspace(0.0, 100.0, 201)]
    assert max(periods) == pytest.approx(p0)
    z17, p17 = proportional_loop(G, 17.0)
    wn = math.sqrt(A0 + B0 * 17)
    assert z17 == pytest.approx(A1 / (2 * wn))
    assert p17 == pytest.approx(2 * math.pi / (wn * math.sqrt(1 - z17**2)))
    with pytest.raises(ValueError, match="gain"):
        proportional_loop(G, -100.0)


def test_ziegler_nichols_tables() -> None:
    for kind, (a, b, c) in {"P": (0.5, math.inf, 0.0), "PI": (0.45, 1 / 1.2, 0.0),
                            "PID": (0.6, 0.5, 0.125)}.items():
        zn = ziegler_nichols(10.0, 2.0, kind)
        assert (zn.kp, zn.ti, zn.td) == pytest.approx((10 * a, 2 * b, 2 * c))
    pi = ziegler_nichols(17.0, 9.0, "PI")
    assert (pi.kp, pi.ti) == pytest.approx((7.65, 7.5))
    assert pi.pid.as_tuple() == pytest.approx((7.65, 1.02, 0.0))
    assert ziegler_nichols(17.0, 9.0, "P").pid.ki == 0.0
    pid = ziegler_nichols(10.0, 2.0, "PID").pid
    assert pid.as_tuple() == pytest.approx((6.0, 6.0, 1.5))


@pytest.mark.parametrize("args, name", [((0.0, 1.0), "k_cr"), ((1.0, -1.0), "p_cr"),
                                        ((float("nan"), 1.0), "k_cr"), ((1.0, 1.0, "PD"), "kind")])
def test_ziegler_nichols_bad_input(args, name) -> None:
    with pytest.raises(ValueError, match=name):
        ziegler_nichols(*args)


# ---------------------------------------------------------------- pole placement PID
def test_pid_pole_placement_puts_the_poles_on_the_targets() -> None:
    targets = [complex(-2, 2.5), complex(-2, -2.5), -7.0]
    pid = pid_pole_placement(G, targets)
    assert np.allclose(closed_loop_poles(pid), np.sort_complex(targets))
    # closed form
    q = np.real(np.poly(targets))
    assert pid.kd == pytest.approx((q[1] - A1) / B0)
    assert pid.kp == pytest.approx((q[2] - A0) / B0)
    assert pid.ki == pytest.approx(q[3] / B0)


def test_pid_pole_placement_with_the_reports_target_cancels_the_plant() -> None:
    pid = pid_pole_placement(G, [-3.3, *np.roots([1, A1, A0])])
    assert (pid.kd, pid.kp, pid.ki) == pytest.approx((3.3 / B0, 3.3 * A1 / B0, 3.3 * A0 / B0))
    assert np.allclose(np.sort_complex(pid.zeros), np.sort_complex(np.roots([1, A1, A0])))


def test_pid_pole_placement_symbolic_equations() -> None:
    eqs = pid_pole_placement_equations(B0, A1, A0, (3.932, 12.0836, 32.993))
    sol = eqs.solution
    assert float(sol[Kd_s]) == pytest.approx((3.932 - A1) / B0)
    assert float(sol[Kp_s]) == pytest.approx((12.0836 - A0) / B0)
    assert len(eqs.equations) == 3
    with pytest.raises(ValueError, match="target"):
        pid_pole_placement_equations(B0, A1, A0, (1.0, 2.0))


@pytest.mark.parametrize("poles", [[-1.0, -2.0], [complex(-1, 1), -2.0, -3.0], [-1.0, float("nan"), -2.0]])
def test_pid_pole_placement_bad_poles(poles) -> None:
    with pytest.raises(ValueError, match="poles"):
        pid_pole_placement(G, poles)


def test_pid_pole_cancellation_gives_a_first_order_loop() -> None:
    pid = pid_pole_cancellation(G, 2.0)
    T = unity_feedback(pid, G)
    t = np.linspace(0.0, 5.0, 501)
    y = step_samples(T, t)
    assert np.allclose(y, 1.0 - np.exp(-2.0 * t), atol=1e-8)
    with pytest.raises(ValueError, match="closed_loop_pole"):
        pid_pole_cancellation(G, 0.0)


def test_design_poles_inverts_the_overshoot_formula() -> None:
    p, q = design_poles(10.0, 2.0)
    assert p == q.conjugate() and p.real == pytest.approx(-2.0)
    zeta = -p.real / abs(p)
    assert 100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)) == pytest.approx(10.0)
    for bad, name in (((0.0, 1.0), "overshoot_pct"), ((100.0, 1.0), "overshoot_pct"), ((10.0, -1.0), "settling")):
        with pytest.raises(ValueError, match=name):
            design_poles(*bad)


# ---------------------------------------------------------------- frequency response
def test_margins_match_python_control() -> None:
    m = margins(G)
    assert math.isinf(m.gain_margin) and math.isinf(m.phase_margin)
    assert not m.has_gain_crossover and not m.has_phase_crossover
    wpk = math.sqrt(A0 - A1**2 / 2)  # resonance of b0/(s^2 + a1 s + a0)
    assert m.peak_frequency == pytest.approx(wpk, rel=2e-3)
    assert m.peak_gain == pytest.approx(B0 / (A1 * math.sqrt(A0 - A1**2 / 4)), rel=1e-4)
    m10 = margins(10 * G)
    gm, pm, wcg, wcp = control.margin(10 * G)
    assert (m10.phase_margin, m10.gain_crossover) == pytest.approx((pm, wcp))
    assert m10.has_gain_crossover


def test_pid_frequency_response_hits_the_asked_margin() -> None:
    pid = pid_frequency_response(G, 8.0, 60.0)
    L = pid.transfer_function() * G
    _, pm, _, wcp = control.margin(L)
    assert pm == pytest.approx(60.0, abs=1e-6) and wcp == pytest.approx(8.0, rel=1e-6)
    assert pid.ki * 4 * (pid.kd / pid.kp) == pytest.approx(pid.kp)  # Ti = 4 Td
    with pytest.raises(ValueError, match="crossover"):
        pid_frequency_response(G, 1.0, 80.0)  # below resonance: would need > 90 degrees
    with pytest.raises(ValueError, match="phase_margin"):
        pid_frequency_response(G, 8.0, 120.0)


# ---------------------------------------------------------------- lead-lag
def test_lead_lag_pole_placement() -> None:
    targets = [complex(-2, 2.73), complex(-2, -2.73), -10.0, -12.0]
    ll = lead_lag_pole_placement(G, targets, 0.6)
    assert ll.poles[0] == 0.6
    assert np.allclose(closed_loop_poles(ll), np.sort_complex(targets), atol=1e-8)
    # static error of a unit step: a0 p1 p2 / Q(0)
    q0 = float(np.real(np.poly(targets))[-1])
    T = unity_feedback(ll, G)
    assert 1 - control.dcgain(T) == pytest.approx(A0 * 0.6 * ll.poles[1] / q0)
    with pytest.raises(ValueError, match="poles"):
        lead_lag_pole_placement(G, targets[:3], 0.6)
    with pytest.raises(ValueError, match="lag_pole"):
        lead_lag_pole_placement(G, targets, float("inf"))


def test_lead_lag_transfer_function_and_static_gain() -> None:
    ll = LeadLag(10.0, (9.0, 4.0), (0.6, 10.0))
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
    K = ackermann(A, B, poles)
    assert np.allclose(K, np.asarray(control.acker(A, B, poles)).reshape(-1))
    assert np.allclose(K, np.asarray(control.place(A, B, poles)).reshape(-1))
    assert np.allclose(np.sort(np.linalg.eigvals(A - B @ K.reshape(1, -1)).real), sorted(poles))


def test_ackermann_on_the_plant_closed_form() -> None:
    A, B, C = companion_form(G)
    targets = [complex(-2, 3), complex(-2, -3)]
    K = ackermann(A, B, targets)
    assert K == pytest.approx([(13.0 - A0) / B0, (4.0 - A1) / B0])
    assert controllability_matrix(A, B) == pytest.approx(np.array([[0, B0], [B0, -A1 * B0]]))


def test_ackermann_rejects_uncontrollable_pairs() -> None:
    with pytest.raises(ValueError, match="controllable"):
        ackermann(np.diag([-1.0, -2.0]), np.array([[1.0], [0.0]]), [-3.0, -4.0])
    with pytest.raises(ValueError, match="A must be square"):
        ackermann(np.ones((2, 3)), np.ones((2, 1)), [-1.0, -2.0])
    with pytest.raises(ValueError, match="B must have"):
        ackermann(np.eye(2), np.ones((3, 1)), [-1.0, -2.0])


def test_reference_gain_gives_unit_dc_gain() -> None:
    A, B, C = companion_form(G)
    K = ackermann(A, B, design_poles(10.0, 2.0))
    nbar = reference_gain(A, B, C, K)
    assert nbar == pytest.approx((A0 + B0 * K[0]) / B0)
    assert control.dcgain(state_feedback_loop(A, B, C, K, nbar)) == pytest.approx(1.0)
    # the report's regulator without Nbar: final value b0 / (a0 + b0 k1)
    T = state_feedback_loop(A, B, C, REPORT_STATE_GAIN)
    assert control.dcgain(T) == pytest.approx(B0 / (A0 + B0 * 183.24))


def test_state_feedback_integral_places_three_poles_and_tracks() -> None:
    A, B, C = companion_form(G)
    targets = [*design_poles(10.0, 2.0), -10.0]
    K, ki = state_feedback_integral(A, B, C, targets)
    T = integral_loop(A, B, C, K, ki)
    assert np.allclose(np.sort_complex(control.poles(T)), np.sort_complex(targets))
    assert control.dcgain(T) == pytest.approx(1.0)
    # the same gains as the pole-placement PID (PID with derivative on the measurement)
    pid = pid_pole_placement(G, targets)
    assert (K[0], K[1], ki) == pytest.approx((pid.kp, pid.kd, pid.ki))


# ---------------------------------------------------------------- metrics
def test_step_samples_match_control_step_response() -> None:
    for T in (unity_feedback(REPORT_PP_PID, G), unity_feedback(REPORT_ZN_PI, G),
              state_feedback_loop(*companion_form(G), REPORT_STATE_GAIN)):
        t = np.linspace(0.0, 10.0, 2001)
        ref = np.asarray(control.step_response(T, t).outputs).reshape(-1)
        assert np.allclose(step_samples(T, t), ref, atol=1e-9)


def test_closed_loop_metrics_second_order_closed_form() -> None:
    wn, zeta = 3.0, 0.3
    T = control.tf([wn**2], [1.0, 2 * zeta * wn, wn**2])
    m = closed_loop_metrics(T)
    assert m.stable and m.final_value == pytest.approx(1.0)
    assert m.overshoot_pct == pytest.approx(100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)), rel=1e-5)
    info = control.step_info(T, T=np.linspace(0, 30, 300001))
    assert m.settling_time == pytest.approx(info["SettlingTime"], abs=2e-4)
    assert m.meets()


def test_closed_loop_metrics_of_an_unstable_loop() -> None:
    m = closed_loop_metrics(unity_feedback(REPORT_LEAD_LAG, G))
    assert not m.stable and math.isnan(m.overshoot_pct) and math.isinf(m.settling_time)
    assert not m.meets() and not m.tracks_reference
    with pytest.raises(ValueError, match="closed_loop"):
        closed_loop_metrics(3.0)


def test_polynomial_latex_orders_by_power() -> None:
    text = polynomial_latex(proportional_characteristic_polynomial(G).as_expr())
    assert text.startswith("s^{2} + 0.632")
    sym = pid_pole_placement_equations(*sp.symbols("b_0 a_1 a_0"), sp.symbols("q_2 q_1 q_0"))
    assert polynomial_latex(sym.characteristic).startswith("s^{3} + \\left(")


# ---------------------------------------------------------------- the comparison
def test_designs_and_method_table() -> None:
    ds = designs()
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
    table = method_table()
    assert len(table.rows) == 17 and "meets" in table.columns
    assert any(r[3] == "unstable" for r in table.rows)
    assert by  # keys are well formed


def _lines(ax):
    return [(ln.get_label(), np.asarray(ln.get_xdata(), dtype=float), np.asarray(ln.get_ydata(), dtype=float))
            for ln in ax.get_lines()]


def test_step_figure_draws_the_step_responses_and_the_requirement() -> None:
    import matplotlib.pyplot as plt

    loops = {"report PP": unity_feedback(REPORT_PP_PID, G), "report ZN": unity_feedback(REPORT_ZN_PI, G)}
    fig = step_figure(loops, t_final=5.0)
    (ax,) = fig.axes
    lines = _lines(ax)
    t = np.linspace(0.0, 5.0, 4001)
    for (label, x, y), (name, T) in zip(lines, loops.items()):
        assert label == name
        assert np.array_equal(x, t)
        ref = np.asarray(control.step_response(T, t).outputs, dtype=float).reshape(-1)
        assert np.allclose(y, ref, atol=1e-9)
    # reference at 1, overshoot limit at 1.4, settling deadline at 4 s
    assert np.all(lines[2][2] == 1.0)
    assert lines[3][0].startswith("overshoot limit") and np.allclose(lines[3][2], 1.4)
    assert lines[4][0].startswith("settling deadline") and np.allclose(lines[4][1], 4.0)
    assert len(lines) == 5
    plt.close(fig)
    fig = step_figure({"open loop": G}, t_final=15.0, requirement=None, reference=None, ylim=(-0.5, 2.5))
    (ax,) = fig.axes
    assert len(ax.get_lines()) == 1 and ax.get_ylim() == (-0.5, 2.5)
    y = _lines(ax)[0][2]
    assert y[-1] == pytest.approx(B0 / A0, rel=0.02)  # settles near the DC gain
    plt.close(fig)
    with pytest.raises(ValueError, match="loops"):
        step_figure({})
    with pytest.raises(ValueError, match="t_final"):
        step_figure(loops, t_final=0.0)


def test_bode_figure_draws_magnitude_and_phase() -> None:
    import matplotlib.pyplot as plt

    fig = bode_figure({"G": G, "10 G": 10 * G}, w_min=0.1, w_max=100.0)
    ax_m, ax_p = fig.axes
    w = np.logspace(-1, 2, 2000)
    for k, scale in enumerate((1.0, 10.0)):
        resp = control.frequency_response(scale * G, w)
        _, xm, ym = _lines(ax_m)[k]
        _, xp, yp = _lines(ax_p)[k]
        assert np.allclose(xm, w) and np.allclose(xp, w)
        assert np.allclose(ym, 20 * np.log10(np.asarray(resp.magnitude).reshape(-1)), atol=1e-9)
        assert np.allclose(yp, np.degrees(np.unwrap(np.asarray(resp.phase).reshape(-1))), atol=1e-9)
    # |G| peaks at the resonance; 10 G's peak is 20 dB higher
    assert np.max(_lines(ax_m)[1][2]) - np.max(_lines(ax_m)[0][2]) == pytest.approx(20.0)
    assert np.all(_lines(ax_m)[2][2] == 0.0) and np.all(_lines(ax_p)[2][2] == -180.0)
    plt.close(fig)
    with pytest.raises(ValueError, match="w_min"):
        bode_figure({"G": G}, w_min=10.0, w_max=1.0)
    with pytest.raises(ValueError, match="systems"):
        bode_figure({})


def test_proportional_sweep_figure_draws_damping_and_period() -> None:
    import matplotlib.pyplot as plt

    ks = np.linspace(0, 40, 41)
    fig = proportional_sweep_figure(G, ks, report_gain=17, report_period=9)
    ax_z, ax_p = fig.axes
    zeta = _lines(ax_z)[0][2]
    period = _lines(ax_p)[0][2]
    for k, z_, p_ in zip(ks, zeta, period):
        root = np.roots([1.0, A1, A0 + B0 * k])  # closed-loop poles under u = k e
        assert z_ == pytest.approx(-root[0].real / abs(root[0]), rel=1e-4)
        assert p_ == pytest.approx(2 * math.pi / abs(root[0].imag), rel=1e-4)
    assert np.all(np.diff(zeta) < 0) and np.all(np.diff(period) < 0)
    labels = {ln[0]: ln for ln in _lines(ax_p)}
    assert np.allclose(labels["report's $K_{cr}$ = 17"][1], 17.0)
    assert np.allclose(labels["report's $P_{cr}$ = 9 s"][2], 9.0)
    assert ax_z.get_ylim()[0] == 0.0 and ax_p.get_ylim()[0] == 0.0
    plt.close(fig)
    with pytest.raises(ValueError, match="gains"):
        proportional_sweep_figure(G, [1.0])


def test_closed_loop_for_and_robustness() -> None:
    law = StateFeedbackLaw((1.0, 2.0), 3.0)
    T = closed_loop_for(law, G)
    A, B, C = companion_form(G)
    assert np.allclose(np.asarray(T.A), A - B @ np.array([[1.0, 2.0]]))
    with pytest.raises(ValueError, match="law"):
        closed_loop_for("PID", G)
    table = robustness_table()
    assert [r[-1] for r in table.rows].count("yes") == len(table.rows) - 1
    variants = damping_variants_table()
    assert [r[1] for r in variants.rows] == ["0.7191", "0.632", "0.7008", "0.7"]


def test_disturbance_loop_keeps_the_cancelled_poles() -> None:
    Td = disturbance_loop(pid_pole_cancellation(G, 2.0), G)
    poles = control.poles(Td)
    assert np.min(np.abs(poles - complex(-0.316, 3.1461))) < 1e-3
    assert control.dcgain(Td) == pytest.approx(0.0, abs=1e-9)  # the integrator rejects a constant torque


def test_damping_variants_against_the_second_order_formulas() -> None:
    from coursekit.studies.propeller_tuning import damping_variants

    b0, a0, variants = damping_variants()
    assert (b0, a0) == (B0, A0)
    table = damping_variants_table()
    assert len(variants) == len(table.rows) == 4
    for v, row in zip(variants, table.rows):
        zeta = v.a1 / (2 * math.sqrt(A0))
        assert v.zeta == pytest.approx(zeta)
        assert v.pole == pytest.approx(complex(-v.a1 / 2, math.sqrt(A0 - v.a1**2 / 4)))
        assert v.open_loop.overshoot_pct == pytest.approx(100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)),
                                                          rel=1e-4)
        assert row[0] == v.where and row[4] == f"{v.open_loop.overshoot_pct:.3g}"


def test_robustness_rows_are_the_course_designs_on_the_identified_plant() -> None:
    from coursekit.studies.propeller_tuning import robustness

    cases = robustness()
    table = robustness_table()
    assert [c.method for c in cases] == [r[0] for r in table.rows]
    G_id = PROPELLER.transfer_function("identified")
    course = [d for d in designs() if d.by == "course" and d.law is not None]
    assert len(course) == len(cases)
    for d, c in zip(course, cases):
        T = closed_loop_for(d.law, G_id)
        assert c.identified.poles == pytest.approx(tuple(complex(p) for p in control.poles(T)))
        # python-control's metrics on a grid of 0.5 ms, long enough to see the response settle
        horizon = max(10.0, 2.5 * c.identified.settling_time)
        info = control.step_info(T, T=np.linspace(0.0, horizon, int(round(horizon / 5e-4)) + 1))
        assert c.identified.overshoot_pct == pytest.approx(info["Overshoot"], abs=1e-3)
        assert c.identified.settling_time == pytest.approx(info["SettlingTime"], abs=2e-3)
