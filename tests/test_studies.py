"""coursekit.studies (chapter 6, and the endings of chapters 4 and 10): every number recomputed another way,
and chapter 6's figures: the data they draw, against direct computations.

The independent routes: python-control's ``sample_system(..., 'zoh')`` and
``feedback`` for the sampled loop; hand-written characteristic polynomials for
the continuous loop; ``coursekit.sim.poles``' linear-grid scan for the stability
limit; and the thesis's printed equations where they apply.
"""

from __future__ import annotations

import math

import control
import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from coursekit.design.pid import PID, pid_coefficients  # noqa: E402
from coursekit.metrics import settling_time, settling_time_peak_error, step_metrics  # noqa: E402
from coursekit.plants import PROPELLER, ROBOT  # noqa: E402
from coursekit.sim.poles import max_stable_sample_time  # noqa: E402
from coursekit.sources import cintra2021, teles2019  # noqa: E402
from coursekit.studies.discrete_pid import (  # noqa: E402
    PROPELLER_PID,
    PROPELLER_REQUIREMENTS,
    THESIS_PID,
    TWIP_REQUIREMENTS,
    LoopMetrics,
    appendix_ix_loop,
    continuous_loop,
    derivation_steps,
    discrete_pid_study,
    thesis_design_unrounded,
    twip_thesis_loop,
)
from coursekit.studies.firmware import (  # noqa: E402
    FIRMWARE,
    FIRMWARE_PULSES_PER_SPEED_UNIT,
    FULL_STEPS_PER_REV,
    FirmwareSettings,
    firmware_loop_scale,
    firmware_study,
)
from coursekit.studies.open_closed_loop import twip_discrete_summary  # noqa: E402
from coursekit.studies.propeller_tuning import designs, propeller_discrete_designs  # noqa: E402
from coursekit.studies.sample_time import (  # noqa: E402
    RULE_OF_THUMB_RATIO,
    STUDY_SAMPLE_TIMES,
    continuous_poles_with_lag,
    propeller_rate_choice,
    propeller_study,
    radius_over_sample_times,
    rule_of_thumb_sample_time,
    settling_time_curve,
    small_sample_time_limit,
    stability_limit,
    twip_sample_time_study,
)
from coursekit.views.figures.discrete_pid import (  # noqa: E402
    derivation_markdown,
    figure_discrete_vs_continuous,
    figure_growth,
    figure_propeller,
    figure_radius,
    propeller_discrete_designs_table,
    twip_discrete_summary_table,
)

VERSIONS = ("published", "sign-corrected", "hardware-input", "corrected")


@pytest.fixture(scope="module")
def plants() -> dict[str, control.TransferFunction]:
    return {v: ROBOT.transfer_function(v) for v in VERSIONS}


def _b_a(G: control.TransferFunction) -> tuple[float, float]:
    """``b`` and ``a`` of ``G(s) = b s / (s^2 - a)``."""
    num, den = np.asarray(G.num[0][0], float), np.asarray(G.den[0][0], float)
    assert den[0] == pytest.approx(1.0) and den[1] == pytest.approx(0.0, abs=1e-12)
    return float(num[0]), float(-den[2])


def _control_poles(G: control.TransferFunction, gains, T: float) -> np.ndarray:
    """Closed-loop poles from python-control alone: ZOH plant, PID as a z transfer function."""
    C = PID(*gains, sample_time=T).discrete_transfer_function()
    Gd = control.sample_system(G, T, "zoh")
    return np.asarray(control.poles(control.feedback(C * Gd, 1)), dtype=complex)


def _same_multiset(a, b, tol: float = 1e-6) -> bool:
    a, b = list(np.asarray(a, complex)), list(np.asarray(b, complex))
    if len(a) != len(b):
        return False
    for x in a:
        j = int(np.argmin([abs(x - y) for y in b]))
        if abs(x - b[j]) > tol:
            return False
        b.pop(j)
    return True


# ---------------------------------------------------------------- one loop
@pytest.mark.parametrize("version", ["published", "corrected"])
@pytest.mark.parametrize("T", [0.005, 0.02])
def test_discrete_poles_match_python_control(plants, version: str, T: float) -> None:
    st = twip_thesis_loop(version, T)
    assert _same_multiset(st.poles, _control_poles(plants[version], THESIS_PID, T))
    # the pinned pole is the integrator at z = 1, cancelled by the plant's zero there
    assert st.fixed.sum() == 1 and abs(st.poles[st.fixed][0] - 1.0) < 1e-9
    assert st.radius == pytest.approx(max(abs(p) for p, f in zip(st.poles, st.fixed) if not f))


def test_thesis_loop_at_5ms_values(plants) -> None:
    pub = twip_thesis_loop("published")
    cor = twip_thesis_loop("corrected")
    assert pub.radius == pytest.approx(1.6278, abs=5e-4)
    assert cor.radius == pytest.approx(1.0881, abs=5e-4)
    assert not pub.stable and not cor.stable
    assert math.isinf(pub.metrics.settling_time) and math.isinf(pub.metrics.overshoot_pct)
    assert pub.metrics == LoopMetrics.unstable()
    assert pub.coefficients == pytest.approx(pid_coefficients(*THESIS_PID, 0.005))


def test_error_sign_negates_the_gains(plants) -> None:
    neg = twip_thesis_loop("corrected", 0.01, error_sign=-1)
    direct = discrete_pid_study(plants["corrected"], [-g for g in THESIS_PID], 0.01, 1.0)
    assert _same_multiset(neg.poles, direct.poles)
    np.testing.assert_allclose(neg.response.y, direct.response.y)


def test_stable_loop_metrics_against_control_simulation() -> None:
    G = PROPELLER.transfer_function("printed")
    T = 0.02
    st = discrete_pid_study(G, PROPELLER_PID, T, 30.0)
    C = PID(*PROPELLER_PID, sample_time=T).discrete_transfer_function()
    closed = control.feedback(C * control.sample_system(G, T, "zoh"), 1)
    t = np.arange(st.response.t.size) * T
    y = np.asarray(control.forced_response(closed, T=t, U=np.ones_like(t)).outputs).reshape(-1)
    np.testing.assert_allclose(st.response.y, y, atol=1e-9)
    m = step_metrics(t, y, 1.0)
    assert st.stable
    assert st.metrics.overshoot_pct == pytest.approx(m.overshoot_pct, abs=1e-6)
    assert st.metrics.settling_time == pytest.approx(m.settling_time, abs=1e-6)
    assert st.metrics.overshoot_pct == pytest.approx(3.4636, abs=1e-3)
    assert st.metrics.settling_time == pytest.approx(3.7158, abs=1e-3)


# ---------------------------------------------------------------- the continuous loop
def test_continuous_loop_matches_eq89(plants) -> None:
    b, a = _b_a(plants["published"])
    kp, ki, kd = THESIS_PID
    by_hand = np.roots([1 + b * kd, b * kp, b * ki - a])
    cont = continuous_loop(plants["published"], THESIS_PID)
    assert _same_multiset(cont.poles, by_hand)
    # Eq. (89): s^2 + 16.16 s + 182.4 (printed to the digits shown)
    monic = np.poly(cont.poles).real
    assert monic[1] == pytest.approx(16.16, abs=0.005)
    assert monic[2] == pytest.approx(182.4, abs=0.05)
    assert cont.stable
    dc = float(np.real(control.dcgain(cont.closed_loop)))
    assert dc == pytest.approx(-b * ki / (-b * ki + a), rel=1e-9)
    assert dc == pytest.approx(2.9772 * 5.3277 * 0.1 / 182.4, rel=2e-3)  # Eq. (89) at s = 0
    assert cont.y[0] == pytest.approx(b * kd / (1 + b * kd), rel=1e-6)  # the initial jump


def test_continuous_loop_sign_analysis(plants) -> None:
    for v, G in plants.items():
        b, a = _b_a(G)
        kp, ki, kd = THESIS_PID
        stable_rmy = all(c < 0 for c in (1 + b * kd, b * kp, b * ki - a))
        assert continuous_loop(G, THESIS_PID).stable is stable_rmy
        assert stable_rmy is (v == "published")
        assert continuous_loop(G, THESIS_PID, error_sign=-1).stable is False  # K_i < a/|b|


def test_lag_destabilizes_eq89(plants) -> None:
    b, _ = _b_a(plants["published"])
    kd = THESIS_PID[2]
    for tau in (1e-4, 1e-3, 1e-2):
        poles = continuous_poles_with_lag(plants["published"], THESIS_PID, tau)
        assert np.max(poles.real) > 0
    fast = np.max(continuous_poles_with_lag(plants["published"], THESIS_PID, 1e-4).real)
    assert fast == pytest.approx(-(1 + b * kd) / 1e-4, rel=0.01)


# ---------------------------------------------------------------- sample times
def _control_radius(G: control.TransferFunction, gains, T: float, pinned: bool) -> float:
    """Largest |pole| from python-control alone, without the integrator pinned at z = 1 (``pinned``)."""
    poles = _control_poles(G, gains, T)
    return max(abs(p) for p in poles if not (pinned and abs(p - 1.0) < 1e-7))


def test_radius_scan_matches_python_control(plants) -> None:
    Ts = np.geomspace(1e-4, 0.1, 9)
    for v in ("published", "corrected"):
        for sign in (1, -1):
            fast = radius_over_sample_times(plants[v], THESIS_PID, Ts, error_sign=sign)
            direct = [_control_radius(plants[v], [sign * g for g in THESIS_PID], T, pinned=True) for T in Ts]
            np.testing.assert_allclose(fast, direct, rtol=1e-6)
    G = PROPELLER.transfer_function("printed")
    Tp = np.geomspace(1e-3, 1.0, 9)
    np.testing.assert_allclose(radius_over_sample_times(G, PROPELLER_PID, Tp),
                               [_control_radius(G, PROPELLER_PID, T, pinned=False) for T in Tp], rtol=1e-6)


def test_small_sample_time_limit(plants) -> None:
    for v, G in plants.items():
        b, _ = _b_a(G)
        lim = small_sample_time_limit(G, THESIS_PID)
        assert lim.high_frequency_gain == pytest.approx(b)
        assert lim.fast_pole == pytest.approx(-b * THESIS_PID[2])
        assert not lim.stable_as_t_to_0
        # the limit is approached: radius at 10 us is the fast pole (published) or ~1 (others)
        r = radius_over_sample_times(G, THESIS_PID, [1e-5])[0]
        expected = lim.fast_pole if v == "published" else 1.0
        assert r == pytest.approx(expected, abs=2e-3)
    assert small_sample_time_limit(plants["published"], THESIS_PID).fast_pole == pytest.approx(
        0.8401 * 1.7924, abs=2e-4)
    prop = small_sample_time_limit(PROPELLER.transfer_function("printed"), PROPELLER_PID)
    assert prop.fast_pole == 0.0 and prop.stable_as_t_to_0  # relative degree 2


def test_no_sample_time_stabilizes_any_version(plants) -> None:
    for v in VERSIONS:
        st = twip_sample_time_study(v)
        assert st.limit.limit is None and not st.limit.any_stable
        assert st.limit.statement == "unstable for every sample time from 10 µs to 100 ms"
        assert np.all(st.radii > 1.0) and st.limit.min_radius > 1.0
        assert np.all(np.diff(st.radii) > 0)  # longer periods only make it worse
        assert st.sample_times == STUDY_SAMPLE_TIMES
    assert max_stable_sample_time(plants["published"], THESIS_PID, n_grid=60).limit is None


def test_study_radii_at_the_study_times(plants) -> None:
    st = twip_sample_time_study("published")
    for lp in st.loops:
        assert lp.radius == pytest.approx(
            max(abs(p) for p in _control_poles(plants["published"], THESIS_PID, lp.sample_time)
                if abs(p - 1.0) > 1e-7), rel=1e-8)


def test_propeller_stability_limit_matches_simulate() -> None:
    G = PROPELLER.transfer_function("printed")
    lim = stability_limit(G, PROPELLER_PID, t_min=1e-4, t_max=1.0)
    ref = max_stable_sample_time(G, PROPELLER_PID, 1e-4, 1.0, n_grid=400)
    assert lim.limit == pytest.approx(ref.limit, rel=1e-7)
    assert lim.limit == pytest.approx(0.32181, abs=1e-4)
    assert len(lim.stable_intervals) == 1
    assert radius_over_sample_times(G, PROPELLER_PID, [lim.limit * 0.999])[0] < 1.0
    assert radius_over_sample_times(G, PROPELLER_PID, [lim.limit * 1.001])[0] > 1.0
    assert lim.statement.startswith("stable only for sample times from 100 µs to 321.8 ms")


def test_rule_of_thumb() -> None:
    assert rule_of_thumb_sample_time(0.5) == pytest.approx(0.5 / 15)
    assert rule_of_thumb_sample_time(4.0) == pytest.approx(4.0 / 15)
    assert RULE_OF_THUMB_RATIO == 15.0


def test_published_numbers_come_from_the_sources() -> None:
    assert THESIS_PID == (9.7289, 0.9549, 1.7924)  # Eqs. (86)-(88)
    assert PROPELLER_PID == (0.591, 25.208, 2.521)  # teles2019 Section 3.6
    assert (TWIP_REQUIREMENTS.settling_time, TWIP_REQUIREMENTS.overshoot_pct,
            TWIP_REQUIREMENTS.steady_state_error_pct, TWIP_REQUIREMENTS.where) == (0.5, 10.0, 2.0, "Section 5.3")
    assert (PROPELLER_REQUIREMENTS.settling_time, PROPELLER_REQUIREMENTS.overshoot_pct,
            PROPELLER_REQUIREMENTS.where) == (4.0, 40.0, "Abstract")
    assert THESIS_PID == cintra2021.EQS86_88_PID_GAINS.value
    assert PROPELLER_PID == teles2019.SECTION_3_6_PID_GAINS.value


# ---------------------------------------------------------------- the firmware
def test_firmware_is_the_one_pid_with_the_firmware_options() -> None:
    # H2 checked this expression against dPID::updatePID (Apêndice XIII)
    assert FIRMWARE.pid == PID(12, 1, 2, sample_time=0.005, coefficient_sample_time=1.0, u_min=-300, u_max=300,
                               max_change_per_sample=10)
    assert FIRMWARE.loop_period == 5000e-6  # sampleTime = 5000 µs, exactly the float of 5000e-6
    assert FIRMWARE.output_limit == 300.0 and FIRMWARE.max_change_per_period == 10.0
    assert (FIRMWARE.engage_angle, FIRMWARE.angle_ramp_step, FIRMWARE.angle_ramp_limit) == (5.0, 0.05, 5.0)
    assert FIRMWARE_PULSES_PER_SPEED_UNIT == 25.0 and FULL_STEPS_PER_REV == 200.0


def test_firmware_coefficients_and_equivalent_gains() -> None:
    fw = FIRMWARE
    assert fw.coefficients == pytest.approx((14.5, -15.5, 2.0))
    kp, ki, kd = fw.equivalent_gains()
    assert (kp, ki, kd) == pytest.approx((12.0, 200.0, 0.01))
    assert pid_coefficients(kp, ki, kd, 0.005) == pytest.approx(fw.coefficients)
    assert fw.equivalent_gains(0.01) == pytest.approx((12.0, 100.0, 0.02))
    assert fw.angle_ramp_rate == pytest.approx(10.0)


def test_firmware_loop_scale() -> None:
    # degrees -> radians, speed unit -> 25 pulses/s, 200 m pulses per wheel revolution
    for m in (1, 2, 4, 8, 16):
        assert firmware_loop_scale(m) == pytest.approx(math.degrees(1.0) * 25 * 2 * math.pi / (200 * m))
    assert firmware_loop_scale(1) == pytest.approx(45.0)
    assert firmware_loop_scale(16) == pytest.approx(2.8125)


def test_firmware_study(plants) -> None:
    cases = firmware_study()
    assert len(cases) == 4 * 5 * 2
    assert not any(c.stable for c in cases if c.error_sign == 1)
    unstable_ymr = [(c.version, c.microstep) for c in cases if c.error_sign == -1 and not c.stable]
    assert unstable_ymr == [("published", 1)]
    # recompute one case with python-control
    c = next(c for c in cases if c.version == "corrected" and c.microstep == 16 and c.error_sign == -1)
    poles = _control_poles(plants["corrected"], [-g for g in c.gains], 0.005)
    assert max(abs(p) for p in poles if abs(p - 1) > 1e-7) == pytest.approx(c.radius, rel=1e-8)
    # the conditions of exercise ex-dpid-sign: K_i > a/|b|, K_d < 1/|b|
    b, a = _b_a(plants["corrected"])
    assert c.gains[1] > a / -b and c.gains[2] < 1 / -b
    b_pub, a_pub = _b_a(plants["published"])
    assert a_pub / -b_pub == pytest.approx(a / -b, rel=1e-9)  # a/|b| is the same for every version


# ---------------------------------------------------------------- Apêndice IX
def test_appendix_ix_loop(plants) -> None:
    app = appendix_ix_loop()
    assert _same_multiset(app.cancelled, [1.0, -1.0], tol=1e-6)
    assert _same_multiset(app.others, app.continuous_images, tol=1e-8)
    cont = continuous_loop(plants["published"], THESIS_PID)
    s_poles = 2 / 0.005 * (app.others - 1) / (app.others + 1)  # inverse Tustin
    assert _same_multiset(s_poles, cont.poles, tol=1e-6)
    b, a = _b_a(plants["published"])
    ki = THESIS_PID[1]
    assert app.final_value == pytest.approx(-b * ki / (-b * ki + a), rel=1e-6)
    # MATLAB R2021a stepinfo: |y - y_final| below 2 % of its peak, computed by hand here
    err = np.abs(app.y - app.final_value)
    last_out = np.flatnonzero(err > 0.02 * err.max())[-1]
    assert app.t[last_out] < app.settling_time <= app.t[last_out + 1]
    assert app.settling_time == pytest.approx(0.3733, abs=1e-3)
    assert app.y[0] == pytest.approx(2.897, abs=1e-3)


def test_appendix_ix_matches_simulate_tustin_loop() -> None:
    from coursekit.sim.loops import tustin_loop

    app = appendix_ix_loop(t_final=0.5)
    ref = tustin_loop(ROBOT.transfer_function("published"), THESIS_PID, 0.005, 0.5)
    np.testing.assert_allclose(app.y, ref.y, atol=1e-9)


# ---------------------------------------------------------------- the unrounded design
def test_thesis_design_unrounded_matches_printed_chain() -> None:
    d = thesis_design_unrounded()
    assert d.zeta == pytest.approx(0.591, abs=5e-4)            # Eq. (67)
    assert d.omega_n == pytest.approx(13.533, abs=5e-4)        # Eq. (68)
    assert d.design_pole.real == pytest.approx(-8.0, abs=1e-9)  # Eq. (69)
    assert d.design_pole.imag == pytest.approx(10.915, abs=5e-4)
    assert d.pd_zero == pytest.approx(5.3277, abs=5e-5)        # Eq. (74)
    assert d.gain == pytest.approx(1.7924, abs=5e-5)           # Eq. (82)
    assert d.gains == pytest.approx(THESIS_PID, abs=5e-4)    # Eqs. (86)-(88)
    G = ROBOT.transfer_function("published")
    pd_part = complex((d.design_pole + d.pd_zero) * G(d.design_pole))
    assert abs(pd_part.imag) < 1e-9 * abs(pd_part)  # the angle condition holds exactly for the PD zero
    loop = complex((d.kd * d.design_pole**2 + d.kp * d.design_pole + d.ki) / d.design_pole
                   * G(d.design_pole))
    # the PI zero is fixed at 0.1 (Apêndice X), so the design pole is a closed-loop pole only nearly
    assert loop == pytest.approx(-1.0, abs=0.01)


# ---------------------------------------------------------------- the propeller
def test_propeller_rate_choice() -> None:
    ch = propeller_rate_choice()
    G = PROPELLER.transfer_function("printed")
    kp, ki, kd = PROPELLER_PID
    closed = control.feedback(control.tf([kd, kp, ki], [1, 0]) * G, 1)
    t = np.linspace(0, 30, 30001)
    y = np.asarray(control.step_response(closed, t).outputs).reshape(-1)
    m = step_metrics(t, y, 1.0)
    assert ch.rise_time == pytest.approx(m.rise_time, abs=1e-6)
    assert ch.settling_time == pytest.approx(m.settling_time, abs=1e-6)
    # -3 dB bandwidth by bisection on |T(jw)|
    lo, hi = 0.1, 100.0
    for _ in range(80):
        mid = math.sqrt(lo * hi)
        if abs(complex(closed(1j * mid))) > 10 ** (-3 / 20) * abs(control.dcgain(closed)):
            lo = mid
        else:
            hi = mid
    assert ch.bandwidth == pytest.approx(lo, rel=1e-3)
    assert ch.rise_time_bound == pytest.approx(ch.rise_time / 20)
    assert ch.bandwidth_bound == pytest.approx(2 * math.pi / (20 * ch.bandwidth))
    assert ch.chosen == 0.02
    assert ch.rule_of_thumb == pytest.approx(4.0 / 15)
    assert ch.rule_of_thumb_actual == pytest.approx(m.settling_time / 15)
    assert ch.rule_of_thumb_actual > 0.3218  # beyond the stability limit (exercise ex-dpid-rule)


def test_propeller_study_and_settling_curve() -> None:
    st = propeller_study((0.005, 0.01, 0.02))
    settle = [lp.metrics.settling_time for lp in st.loops]
    assert settle[0] > 4.0 and settle[1] > 4.0 and settle[2] <= 4.0  # the note of prop.s36.discrete.settling
    assert all(lp.metrics.overshoot_pct < 40 for lp in st.loops)
    T, ts, os_ = settling_time_curve(PROPELLER.transfer_function("printed"), PROPELLER_PID, [0.02, 0.2667], 30.0)
    assert ts[0] == pytest.approx(settle[2])
    assert os_[1] == pytest.approx(36.05, abs=0.05) and ts[1] > 4.0


def test_requirements_met_by() -> None:
    ok = LoopMetrics(10.0, 0.5, 0.1, 1.99, True)
    assert TWIP_REQUIREMENTS.met_by(ok) == {"settling_time": True, "overshoot_pct": True,
                                               "steady_state_error_pct": True}
    edge = LoopMetrics(40.0, 4.0, 0.1, 2.0, True)
    assert TWIP_REQUIREMENTS.met_by(edge)["steady_state_error_pct"] is False  # strictly below 2 %
    assert PROPELLER_REQUIREMENTS.met_by(edge) == {"settling_time": True, "overshoot_pct": False}
    assert not any(TWIP_REQUIREMENTS.met_by(LoopMetrics.unstable()).values())


# ---------------------------------------------------------------- metrics helper
def test_settling_time_peak_error() -> None:
    t = np.linspace(0, 5, 5001)
    y = 1 - np.exp(-t)
    # error exp(-t) falls below 2 % of its peak (1) at t = ln 50
    assert settling_time_peak_error(t, y, 1.0) == pytest.approx(math.log(50), abs=1e-3)
    # for a response from 0 to 1 it is the usual 2 % settling time
    assert settling_time_peak_error(t, y, 1.0) == pytest.approx(settling_time(t, y, 1.0), abs=1e-9)
    assert settling_time_peak_error(t, np.ones_like(t)) == 0.0
    with pytest.raises(ValueError, match="threshold"):
        settling_time_peak_error(t, y, 1.0, threshold=0.0)
    with pytest.raises(ValueError, match="final_value"):
        settling_time_peak_error(t, y, float("nan"))


# ---------------------------------------------------------------- display
def test_derivation_markdown_is_the_derivation() -> None:
    text = derivation_markdown().text
    assert text.count("$$") == 2 * 8
    assert r"C = \frac{a + b z^{-1} + c z^{-2}}{1 - z^{-1}}" in text
    assert r"a e{\left(k \right)} + b e{\left(k - 1 \right)} + c e{\left(k - 2 \right)} + u{\left(k - 1 \right)}" in text
    assert r"c = \frac{K_{d}}{T}" in text


def test_derivation_steps_are_eqs_90_to_101() -> None:
    import sympy as sp

    d = derivation_steps()
    Kp, Ki, Kd = sp.symbols("K_p K_i K_d", real=True)
    T = sp.Symbol("T", positive=True)
    z, zi = sp.Symbol("z"), sp.Symbol("z^{-1}")
    a, b, c = d.coefficients
    assert sp.simplify(a - (Kp + Ki * T / 2 + Kd / T)) == 0                 # Eq. (94)
    assert sp.simplify(b - (-Kp + Ki * T / 2 - 2 * Kd / T)) == 0            # Eq. (95)
    assert sp.simplify(c - Kd / T) == 0                                      # Eq. (96)
    assert sp.simplify(d.term_by_term - (Kp + Ki * T * (z + 1) / (2 * (z - 1)) + Kd * (z - 1) / (T * z))) == 0
    A, B, C = sp.symbols("a b c")
    assert sp.simplify(d.controller_z_inverse - (A + B * zi + C * zi**2) / (1 - zi)) == 0  # Eq. (97)
    assert sp.expand(d.denominator - (z**2 - z)) == 0


def _lines(ax):
    return [(np.asarray(ln.get_xdata(), float), np.asarray(ln.get_ydata(), float), ln.get_label())
            for ln in ax.lines]


def test_figure_radius_draws_the_scan_and_the_study_points(plants) -> None:
    pub = twip_sample_time_study("published", (0.005, 0.01))
    fig = figure_radius({"published": pub}, title="x")
    try:
        ax, = fig.axes
        (gx, gy, name), (px, py, _), (hx, hy, _) = _lines(ax)
        assert name == "published" and ax.get_title() == "x" and ax.get_xscale() == "log"
        np.testing.assert_allclose(gx, pub.limit.grid * 1e3)
        np.testing.assert_allclose(gy, radius_over_sample_times(plants["published"], THESIS_PID, gx / 1e3))
        # the scan against python-control at a few of its points
        for j in (0, 700, 1400, 1999):
            assert gy[j] == pytest.approx(_control_radius(plants["published"], THESIS_PID, gx[j] / 1e3, True),
                                          rel=1e-6)
        np.testing.assert_allclose(px, [5.0, 10.0])
        np.testing.assert_allclose(py, [_control_radius(plants["published"], THESIS_PID, T, True)
                                        for T in (0.005, 0.01)], rtol=1e-8)
        np.testing.assert_allclose(hy, [1.0, 1.0])  # the unit circle
        assert [t.get_text() for t in ax.texts] == [" unit circle"]
    finally:
        plt.close(fig)
    with pytest.raises(ValueError, match="studies"):
        figure_radius({})


def test_figure_growth_draws_the_sampled_responses(plants) -> None:
    pub = twip_sample_time_study("published", (0.005, 0.01))
    fig = figure_growth({"published": pub}, t_show=0.25)
    try:
        ax, = fig.axes
        assert ax.get_yscale() == "log" and ax.get_title() == "published"
        for (x, y, label), T in zip(_lines(ax), (0.005, 0.01)):
            C = PID(*THESIS_PID, sample_time=T).discrete_transfer_function()
            closed = control.feedback(C * control.sample_system(plants["published"], T, "zoh"), 1)
            t = np.arange(int(round(1.0 / T)) + 1) * T
            y_ref = np.abs(np.asarray(control.forced_response(closed, T=t, U=np.ones_like(t)).outputs).reshape(-1))
            keep = (t <= 0.25) & (y_ref > 0)
            np.testing.assert_allclose(x, t[keep], atol=1e-12)
            np.testing.assert_allclose(y, y_ref[keep], rtol=1e-6)
            r = _control_radius(plants["published"], THESIS_PID, T, True)
            assert label == f"T = {T * 1e3:g} ms, |z| = {r:.3f}"
        assert fig._suptitle.get_text() == "Unit step in the tilt reference, thesis PID, ZOH"
    finally:
        plt.close(fig)


def test_figure_discrete_vs_continuous_draws_the_three_loops(plants) -> None:
    cont = continuous_loop(plants["published"], THESIS_PID)
    disc = twip_thesis_loop("published", 0.005)
    app = appendix_ix_loop()
    fig = figure_discrete_vs_continuous(cont, disc, tustin=app)
    try:
        ax, az = fig.axes
        kp, ki, kd = THESIS_PID
        # the continuous loop by hand: C G / (1 + C G) with C = (kd s^2 + kp s + ki)/s
        closed = control.feedback(control.tf([kd, kp, ki], [1, 0]) * plants["published"], 1)
        (cx, cy, clabel), (tx, ty, tlabel), (zx, zy, zlabel), (mx, my, _), (_, hy, _) = _lines(ax)
        assert clabel == "continuous loop (Eq. (89))"
        np.testing.assert_allclose(cy, np.asarray(control.step_response(closed, cx).outputs).reshape(-1),
                                   rtol=1e-6, atol=1e-9)
        assert tlabel == "Apêndice IX: plant and PID mapped with Tustin"
        np.testing.assert_allclose(ty, app.y)
        assert zlabel == "ZOH plant, discrete PID, T = 5 ms"
        np.testing.assert_allclose(zx, np.arange(201) * 0.005, atol=1e-12)
        np.testing.assert_array_equal(my, zy)
        np.testing.assert_allclose(hy, [1.0, 1.0])
        assert ax.get_ylim() == (-2, 4) and ax.get_xlim() == (0.0, 1.0) and az.get_xlim() == (0.0, 0.05)
        assert az.get_title() == "first 50 ms"
        assert all(x <= 0.05 for x in _lines(az)[0][0])
    finally:
        plt.close(fig)


def test_figure_propeller_draws_the_responses_and_the_settling_curve() -> None:
    G = PROPELLER.transfer_function("printed")
    pst = propeller_study((0.02,))
    curve = settling_time_curve(G, PROPELLER_PID, [0.01, 0.02], 10.0)
    pc = continuous_loop(G, PROPELLER_PID, t_final=10.0)
    fig = figure_propeller(pst, curve, pc, 0.02)
    try:
        ax1, ax2 = fig.axes
        (cx, cy, _), (sx, sy, slabel), _ = _lines(ax1)
        assert slabel == "T = 20 ms"
        np.testing.assert_allclose(cy, pc.y)
        C = PID(*PROPELLER_PID, sample_time=0.02).discrete_transfer_function()
        closed = control.feedback(C * control.sample_system(G, 0.02, "zoh"), 1)
        y = np.asarray(control.forced_response(closed, T=sx, U=np.ones_like(sx)).outputs).reshape(-1)
        np.testing.assert_allclose(sy, y, atol=1e-9)
        (Tx, tsy, _), (_, cont_ts, _), (_, req, rlabel), (chosen, _, vlabel) = _lines(ax2)
        np.testing.assert_allclose(Tx, [10.0, 20.0])
        for T, ts in zip((0.01, 0.02), tsy):  # settling time of each sampled loop, python-control route
            C = PID(*PROPELLER_PID, sample_time=T).discrete_transfer_function()
            cl = control.feedback(C * control.sample_system(G, T, "zoh"), 1)
            t = np.arange(int(round(10.0 / T)) + 1) * T
            yy = np.asarray(control.forced_response(cl, T=t, U=np.ones_like(t)).outputs).reshape(-1)
            assert ts == pytest.approx(settling_time(t, yy, 1.0), abs=1e-6)
        np.testing.assert_allclose(cont_ts, [pc.metrics.settling_time] * 2)
        np.testing.assert_allclose(req, [4.0, 4.0])
        assert rlabel == "requirement 4 s" and vlabel == "chosen T = 20 ms"
        np.testing.assert_allclose(chosen, [20.0, 20.0])
    finally:
        plt.close(fig)


# ---------------------------------------------------------------- bad inputs
@pytest.mark.parametrize("call, name", [
    (lambda: twip_thesis_loop("nonsense"), "version"),
    (lambda: twip_thesis_loop("published", 0.0), "sample_time"),
    (lambda: twip_thesis_loop("published", -0.005), "sample_time"),
    (lambda: twip_thesis_loop("published", float("nan")), "sample_time"),
    (lambda: twip_thesis_loop("published", error_sign=0), "error_sign"),
    (lambda: twip_thesis_loop("published", error_sign=True), "error_sign"),
    (lambda: twip_thesis_loop("published", gains=(1.0, 2.0)), "gains"),
    (lambda: twip_thesis_loop("published", gains=(1.0, float("nan"), 2.0)), "ki"),
    (lambda: twip_thesis_loop("published", t_final=0.0), "t_final"),
    (lambda: twip_sample_time_study("published", ()), "sample_times"),
    (lambda: twip_sample_time_study("published", (0.005, -1.0)), "sample_times"),
    (lambda: stability_limit(ROBOT.transfer_function("published"), THESIS_PID, t_min=0.1, t_max=0.01), "t_min"),
    (lambda: stability_limit(ROBOT.transfer_function("published"), THESIS_PID, n_grid=1), "n_grid"),
    (lambda: radius_over_sample_times(ROBOT.transfer_function("published"), THESIS_PID, []), "sample_times"),
    (lambda: small_sample_time_limit("not a plant", THESIS_PID), "plant"),
    (lambda: continuous_loop(ROBOT.transfer_function("published"), THESIS_PID, n_points=1), "n_points"),
    (lambda: continuous_poles_with_lag(ROBOT.transfer_function("published"), THESIS_PID, 0.0), "lag"),
    (lambda: firmware_loop_scale(3), "microstep"),
    (lambda: firmware_study(versions=("x",)), "version"),
    (lambda: firmware_study(error_signs=(2,)), "error_sign"),
    (lambda: firmware_study(firmware="12, 1, 2"), "firmware"),
    (lambda: FirmwareSettings(PID(12, 1, 2, sample_time=0.005, coefficient_sample_time=0.0), 5.0, 0.05, 5.0),
     "coefficient_sample_time"),
    (lambda: FirmwareSettings(PID(12, 1, 2), 5.0, 0.05, 5.0), "pid"),
    (lambda: FirmwareSettings("12, 1, 2", 5.0, 0.05, 5.0), "pid"),
    (lambda: FirmwareSettings(FIRMWARE.pid, -5.0, 0.05, 5.0), "engage_angle"),
    (lambda: FIRMWARE.equivalent_gains(-1.0), "sample_time"),
    (lambda: appendix_ix_loop(sample_time=0.0), "sample_time"),
    (lambda: appendix_ix_loop("x"), "version"),
    (lambda: thesis_design_unrounded(overshoot_pct=-10.0), "overshoot_pct"),
    (lambda: propeller_rate_choice(samples_per_rise=0), "samples_per_rise"),
    (lambda: propeller_rate_choice(candidates=(1.0,)), "candidates"),
    (lambda: rule_of_thumb_sample_time(0.0), "settling_time"),
])
def test_bad_inputs_raise_naming_the_parameter(call, name: str) -> None:
    with pytest.raises(ValueError, match=name):
        call()


# ---------------------------------------------------------------- chapter endings
def test_twip_discrete_summary_matches_python_control(plants):
    summary = twip_discrete_summary(0.005)
    assert list(summary) == list(ROBOT.versions)
    for version, st in summary.items():
        assert st.radius == pytest.approx(_control_radius(plants[version], THESIS_PID, 0.005, True), rel=1e-8)
        assert st.stable is (st.radius < 1)
    assert not any(st.stable for st in summary.values())  # chapter 6: no version is stable at 5 ms
    table = twip_discrete_summary_table(0.005)
    assert table.rows == [[v, f"{st.radius:.3f}", "no"] for v, st in summary.items()]
    assert table.caption == "Thesis PID (Eqs. (86)-(88)), zero-order hold, T = 5 ms"


def test_propeller_discrete_designs_agree_with_python_control():
    G = PROPELLER.transfer_function("printed")
    report, course = propeller_discrete_designs(0.02)
    assert report.gains == PROPELLER_PID
    law = next(d for d in designs() if d.by == "course" and "third pole" in d.controller).law
    assert course.gains == (law.kp, law.ki, law.kd)
    for d in (report, course):
        C = PID(*d.gains, sample_time=0.02).discrete_transfer_function()
        closed = control.feedback(C * control.sample_system(G, 0.02, "zoh"), 1)
        t = np.arange(1501) * 0.02
        y = np.asarray(control.forced_response(closed, T=t, U=np.ones_like(t)).outputs).reshape(-1)
        m = step_metrics(t, y, 1.0)
        assert d.study.stable
        assert d.study.metrics.overshoot_pct == pytest.approx(m.overshoot_pct, abs=1e-6)
        assert d.study.metrics.settling_time == pytest.approx(m.settling_time, abs=1e-6)
        assert d.meets is (m.overshoot_pct < 40 and m.settling_time <= 4.0)
    table = propeller_discrete_designs_table(0.02)
    assert [r[0] for r in table.rows] == [report.name, course.name]
    assert float(table.rows[0][3]) == pytest.approx(report.study.metrics.overshoot_pct, abs=0.006)
    assert float(table.rows[0][4]) == pytest.approx(report.study.metrics.settling_time, abs=0.006)
    assert table.caption == "Discrete PID on G(s) as printed, zero-order hold, T = 20 ms"
    with pytest.raises(ValueError, match="sample_time"):
        propeller_discrete_designs(0.0)
