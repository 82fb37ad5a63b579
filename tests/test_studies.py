"""coursekit.studies: every number of chapter 6, recomputed another way.

The independent routes: python-control's ``sample_system(..., 'zoh')`` and
``feedback`` for the sampled loop; hand-written characteristic polynomials for
the continuous loop; ``coursekit.simulate``'s matrix-exponential versions for
the fast radius scan; and the thesis's printed equations where they apply.
"""

from __future__ import annotations

import math

import control
import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from coursekit import studies as S  # noqa: E402
from coursekit.design.pid import PID, pid_coefficients  # noqa: E402
from coursekit.plants import PROPELLER, ROBOT  # noqa: E402
from coursekit.metrics import settling_time, settling_time_peak_error, step_metrics  # noqa: E402
from coursekit.sim.poles import loop_poles_radius_over_sample_times, max_stable_sample_time  # noqa: E402

VERSIONS = ("published", "sign-corrected", "hardware-input", "corrected")


@pytest.fixture(scope="module")
def plants() -> dict[str, control.TransferFunction]:
    return {v: S._twip_plant(v) for v in VERSIONS}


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
    st = S.twip_thesis_loop(version, T)
    assert _same_multiset(st.poles, _control_poles(plants[version], S.THESIS_PID, T))
    # the pinned pole is the integrator at z = 1, cancelled by the plant's zero there
    assert st.fixed.sum() == 1 and abs(st.poles[st.fixed][0] - 1.0) < 1e-9
    assert st.radius == pytest.approx(max(abs(p) for p, f in zip(st.poles, st.fixed) if not f))


def test_thesis_loop_at_5ms_values(plants) -> None:
    pub = S.twip_thesis_loop("published")
    cor = S.twip_thesis_loop("corrected")
    assert pub.radius == pytest.approx(1.6278, abs=5e-4)
    assert cor.radius == pytest.approx(1.0881, abs=5e-4)
    assert not pub.stable and not cor.stable
    assert math.isinf(pub.metrics.settling_time) and math.isinf(pub.metrics.overshoot_pct)
    assert pub.metrics == S.LoopMetrics.unstable()
    assert pub.coefficients == pytest.approx(pid_coefficients(*S.THESIS_PID, 0.005))


def test_error_sign_negates_the_gains(plants) -> None:
    neg = S.twip_thesis_loop("corrected", 0.01, error_sign=-1)
    direct = S.discrete_pid_study(plants["corrected"], [-g for g in S.THESIS_PID], 0.01, 1.0)
    assert _same_multiset(neg.poles, direct.poles)
    np.testing.assert_allclose(neg.response.y, direct.response.y)


def test_stable_loop_metrics_against_control_simulation() -> None:
    G = PROPELLER.transfer_function("printed")
    T = 0.02
    st = S.discrete_pid_study(G, S.PROPELLER_PID, T, 30.0)
    C = PID(*S.PROPELLER_PID, sample_time=T).discrete_transfer_function()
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
    kp, ki, kd = S.THESIS_PID
    by_hand = np.roots([1 + b * kd, b * kp, b * ki - a])
    cont = S.continuous_loop(plants["published"], S.THESIS_PID)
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
        kp, ki, kd = S.THESIS_PID
        stable_rmy = all(c < 0 for c in (1 + b * kd, b * kp, b * ki - a))
        assert S.continuous_loop(G, S.THESIS_PID).stable is stable_rmy
        assert stable_rmy is (v == "published")
        assert S.continuous_loop(G, S.THESIS_PID, error_sign=-1).stable is False  # K_i < a/|b|


def test_lag_destabilizes_eq89(plants) -> None:
    b, _ = _b_a(plants["published"])
    kd = S.THESIS_PID[2]
    for tau in (1e-4, 1e-3, 1e-2):
        poles = S.continuous_poles_with_lag(plants["published"], S.THESIS_PID, tau)
        assert np.max(poles.real) > 0
    fast = np.max(S.continuous_poles_with_lag(plants["published"], S.THESIS_PID, 1e-4).real)
    assert fast == pytest.approx(-(1 + b * kd) / 1e-4, rel=0.01)


# ---------------------------------------------------------------- sample times
def test_fast_radius_scan_matches_simulate(plants) -> None:
    Ts = np.geomspace(1e-5, 0.1, 25)
    for v in ("published", "corrected"):
        for sign in (1, -1):
            fast = S.radius_over_sample_times(plants[v], S.THESIS_PID, Ts, error_sign=sign)
            slow = loop_poles_radius_over_sample_times(plants[v], [sign * g for g in S.THESIS_PID], Ts)
            np.testing.assert_allclose(fast, slow, rtol=1e-7)
    G = PROPELLER.transfer_function("printed")
    Tp = np.geomspace(1e-4, 1.0, 25)
    np.testing.assert_allclose(S.radius_over_sample_times(G, S.PROPELLER_PID, Tp),
                               loop_poles_radius_over_sample_times(G, S.PROPELLER_PID, Tp), rtol=1e-7)


def test_small_sample_time_limit(plants) -> None:
    for v, G in plants.items():
        b, _ = _b_a(G)
        lim = S.small_sample_time_limit(G, S.THESIS_PID)
        assert lim.high_frequency_gain == pytest.approx(b)
        assert lim.fast_pole == pytest.approx(-b * S.THESIS_PID[2])
        assert not lim.stable_as_t_to_0
        # the limit is approached: radius at 10 us is the fast pole (published) or ~1 (others)
        r = S.radius_over_sample_times(G, S.THESIS_PID, [1e-5])[0]
        expected = lim.fast_pole if v == "published" else 1.0
        assert r == pytest.approx(expected, abs=2e-3)
    assert S.small_sample_time_limit(plants["published"], S.THESIS_PID).fast_pole == pytest.approx(
        0.8401 * 1.7924, abs=2e-4)
    prop = S.small_sample_time_limit(PROPELLER.transfer_function("printed"), S.PROPELLER_PID)
    assert prop.fast_pole == 0.0 and prop.stable_as_t_to_0  # relative degree 2


def test_no_sample_time_stabilizes_any_version(plants) -> None:
    for v in VERSIONS:
        st = S.twip_sample_time_study(v)
        assert st.limit.limit is None and not st.limit.any_stable
        assert st.limit.statement == "unstable for every sample time from 10 µs to 100 ms"
        assert np.all(st.radii > 1.0) and st.limit.min_radius > 1.0
        assert np.all(np.diff(st.radii) > 0)  # longer periods only make it worse
        assert st.sample_times == S.STUDY_SAMPLE_TIMES
    assert max_stable_sample_time(plants["published"], S.THESIS_PID, n_grid=60).limit is None


def test_study_radii_at_the_study_times(plants) -> None:
    st = S.twip_sample_time_study("published")
    for lp in st.loops:
        assert lp.radius == pytest.approx(
            max(abs(p) for p in _control_poles(plants["published"], S.THESIS_PID, lp.sample_time)
                if abs(p - 1.0) > 1e-7), rel=1e-8)


def test_propeller_stability_limit_matches_simulate() -> None:
    G = PROPELLER.transfer_function("printed")
    lim = S.stability_limit(G, S.PROPELLER_PID, t_min=1e-4, t_max=1.0)
    ref = max_stable_sample_time(G, S.PROPELLER_PID, 1e-4, 1.0, n_grid=400)
    assert lim.limit == pytest.approx(ref.limit, rel=1e-7)
    assert lim.limit == pytest.approx(0.32181, abs=1e-4)
    assert len(lim.stable_intervals) == 1
    assert S.radius_over_sample_times(G, S.PROPELLER_PID, [lim.limit * 0.999])[0] < 1.0
    assert S.radius_over_sample_times(G, S.PROPELLER_PID, [lim.limit * 1.001])[0] > 1.0
    assert lim.statement.startswith("stable only for sample times from 100 µs to 321.8 ms")


def test_rule_of_thumb() -> None:
    assert S.rule_of_thumb_sample_time(0.5) == pytest.approx(0.5 / 15)
    assert S.rule_of_thumb_sample_time(4.0) == pytest.approx(4.0 / 15)


# ---------------------------------------------------------------- the firmware
def test_firmware_coefficients_and_equivalent_gains() -> None:
    fw = S.FIRMWARE
    assert fw.coefficients == pytest.approx((14.5, -15.5, 2.0))
    kp, ki, kd = fw.equivalent_gains()
    assert (kp, ki, kd) == pytest.approx((12.0, 200.0, 0.01))
    assert pid_coefficients(kp, ki, kd, 0.005) == pytest.approx(fw.coefficients)
    assert fw.equivalent_gains(0.01) == pytest.approx((12.0, 100.0, 0.02))
    assert fw.angle_ramp_rate == pytest.approx(10.0)


def test_firmware_loop_scale() -> None:
    # degrees -> radians, speed unit -> 25 pulses/s, 200 m pulses per wheel revolution
    for m in (1, 2, 4, 8, 16):
        assert S.firmware_loop_scale(m) == pytest.approx(math.degrees(1.0) * 25 * 2 * math.pi / (200 * m))
    assert S.firmware_loop_scale(1) == pytest.approx(45.0)
    assert S.firmware_loop_scale(16) == pytest.approx(2.8125)


def test_firmware_study(plants) -> None:
    cases = S.firmware_study()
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
    app = S.appendix_ix_loop()
    assert _same_multiset(app.cancelled, [1.0, -1.0], tol=1e-6)
    assert _same_multiset(app.others, app.continuous_images, tol=1e-8)
    cont = S.continuous_loop(plants["published"], S.THESIS_PID)
    s_poles = 2 / 0.005 * (app.others - 1) / (app.others + 1)  # inverse Tustin
    assert _same_multiset(s_poles, cont.poles, tol=1e-6)
    b, a = _b_a(plants["published"])
    ki = S.THESIS_PID[1]
    assert app.final_value == pytest.approx(-b * ki / (-b * ki + a), rel=1e-6)
    # MATLAB R2021a stepinfo: |y - y_final| below 2 % of its peak, computed by hand here
    err = np.abs(app.y - app.final_value)
    last_out = np.flatnonzero(err > 0.02 * err.max())[-1]
    assert app.t[last_out] < app.settling_time <= app.t[last_out + 1]
    assert app.settling_time == pytest.approx(0.3733, abs=1e-3)
    assert app.y[0] == pytest.approx(2.897, abs=1e-3)


def test_appendix_ix_matches_simulate_tustin_loop() -> None:
    from coursekit.sim.loops import tustin_loop

    app = S.appendix_ix_loop(t_final=0.5)
    ref = tustin_loop(ROBOT.transfer_function("published"), S.THESIS_PID, 0.005, 0.5)
    np.testing.assert_allclose(app.y, ref.y, atol=1e-9)


# ---------------------------------------------------------------- the unrounded design
def test_thesis_design_unrounded_matches_printed_chain() -> None:
    d = S.thesis_design_unrounded()
    assert d.zeta == pytest.approx(0.591, abs=5e-4)            # Eq. (67)
    assert d.omega_n == pytest.approx(13.533, abs=5e-4)        # Eq. (68)
    assert d.design_pole.real == pytest.approx(-8.0, abs=1e-9)  # Eq. (69)
    assert d.design_pole.imag == pytest.approx(10.915, abs=5e-4)
    assert d.pd_zero == pytest.approx(5.3277, abs=5e-5)        # Eq. (74)
    assert d.gain == pytest.approx(1.7924, abs=5e-5)           # Eq. (82)
    assert d.gains == pytest.approx(S.THESIS_PID, abs=5e-4)    # Eqs. (86)-(88)
    G = ROBOT.transfer_function("published")
    pd_part = complex((d.design_pole + d.pd_zero) * G(d.design_pole))
    assert abs(pd_part.imag) < 1e-9 * abs(pd_part)  # the angle condition holds exactly for the PD zero
    loop = complex((d.kd * d.design_pole**2 + d.kp * d.design_pole + d.ki) / d.design_pole
                   * G(d.design_pole))
    # the PI zero is fixed at 0.1 (Apêndice X), so the design pole is a closed-loop pole only nearly
    assert loop == pytest.approx(-1.0, abs=0.01)


# ---------------------------------------------------------------- the propeller
def test_propeller_rate_choice() -> None:
    ch = S.propeller_rate_choice()
    G = PROPELLER.transfer_function("printed")
    kp, ki, kd = S.PROPELLER_PID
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
    st = S.propeller_study((0.005, 0.01, 0.02))
    settle = [lp.metrics.settling_time for lp in st.loops]
    assert settle[0] > 4.0 and settle[1] > 4.0 and settle[2] <= 4.0  # the note of prop.s36.discrete.settling
    assert all(lp.metrics.overshoot_pct < 40 for lp in st.loops)
    T, ts, os_ = S.settling_time_curve(PROPELLER.transfer_function("printed"), S.PROPELLER_PID, [0.02, 0.2667], 30.0)
    assert ts[0] == pytest.approx(settle[2])
    assert os_[1] == pytest.approx(36.05, abs=0.05) and ts[1] > 4.0


def test_requirements_met_by() -> None:
    ok = S.LoopMetrics(10.0, 0.5, 0.1, 1.99, True)
    assert S.TWIP_REQUIREMENTS.met_by(ok) == {"settling_time": True, "overshoot_pct": True,
                                               "steady_state_error_pct": True}
    edge = S.LoopMetrics(40.0, 4.0, 0.1, 2.0, True)
    assert S.TWIP_REQUIREMENTS.met_by(edge)["steady_state_error_pct"] is False  # strictly below 2 %
    assert S.PROPELLER_REQUIREMENTS.met_by(edge) == {"settling_time": True, "overshoot_pct": False}
    assert not any(S.TWIP_REQUIREMENTS.met_by(S.LoopMetrics.unstable()).values())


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
    text = S.derivation_markdown().text
    assert text.count("$$") == 2 * 8
    assert r"C = \frac{a + b z^{-1} + c z^{-2}}{1 - z^{-1}}" in text
    assert r"a e{\left(k \right)} + b e{\left(k - 1 \right)} + c e{\left(k - 2 \right)} + u{\left(k - 1 \right)}" in text
    assert r"c = \frac{K_{d}}{T}" in text


def test_figures_draw() -> None:
    pub = S.twip_sample_time_study("published", (0.005, 0.01))
    cont = S.continuous_loop(S._twip_plant("published"), S.THESIS_PID)
    figs = [S.figure_radius({"published": pub}, title="x"), S.figure_growth({"published": pub}),
            S.figure_discrete_vs_continuous(cont, pub.loops[0], tustin=S.appendix_ix_loop())]
    pst = S.propeller_study((0.02,))
    curve = S.settling_time_curve(PROPELLER.transfer_function("printed"), S.PROPELLER_PID, [0.01, 0.02], 10.0)
    pc = S.continuous_loop(PROPELLER.transfer_function("printed"), S.PROPELLER_PID, t_final=10.0)
    figs.append(S.figure_propeller(pst, curve, pc, 0.02))
    for f in figs:
        assert f.axes
        plt.close(f)
    with pytest.raises(ValueError, match="studies"):
        S.figure_radius({})


# ---------------------------------------------------------------- bad inputs
@pytest.mark.parametrize("call, name", [
    (lambda: S.twip_thesis_loop("nonsense"), "version"),
    (lambda: S.twip_thesis_loop("published", 0.0), "sample_time"),
    (lambda: S.twip_thesis_loop("published", -0.005), "sample_time"),
    (lambda: S.twip_thesis_loop("published", float("nan")), "sample_time"),
    (lambda: S.twip_thesis_loop("published", error_sign=0), "error_sign"),
    (lambda: S.twip_thesis_loop("published", error_sign=True), "error_sign"),
    (lambda: S.twip_thesis_loop("published", gains=(1.0, 2.0)), "gains"),
    (lambda: S.twip_thesis_loop("published", gains=(1.0, float("nan"), 2.0)), "ki"),
    (lambda: S.twip_thesis_loop("published", t_final=0.0), "t_final"),
    (lambda: S.twip_sample_time_study("published", ()), "sample_times"),
    (lambda: S.twip_sample_time_study("published", (0.005, -1.0)), "sample_times"),
    (lambda: S.stability_limit(S._twip_plant("published"), S.THESIS_PID, t_min=0.1, t_max=0.01), "t_min"),
    (lambda: S.stability_limit(S._twip_plant("published"), S.THESIS_PID, n_grid=1), "n_grid"),
    (lambda: S.radius_over_sample_times(S._twip_plant("published"), S.THESIS_PID, []), "sample_times"),
    (lambda: S.small_sample_time_limit("not a plant", S.THESIS_PID), "plant"),
    (lambda: S.continuous_loop(S._twip_plant("published"), S.THESIS_PID, n_points=1), "n_points"),
    (lambda: S.continuous_poles_with_lag(S._twip_plant("published"), S.THESIS_PID, 0.0), "lag"),
    (lambda: S.firmware_loop_scale(3), "microstep"),
    (lambda: S.firmware_study(versions=("x",)), "version"),
    (lambda: S.firmware_study(error_signs=(2,)), "error_sign"),
    (lambda: S.firmware_study(firmware="12, 1, 2"), "firmware"),
    (lambda: S.FirmwarePID(ta_used=0.0), "ta_used"),
    (lambda: S.FirmwarePID(kd=float("inf")), "kd"),
    (lambda: S.FIRMWARE.equivalent_gains(-1.0), "sample_time"),
    (lambda: S.appendix_ix_loop(sample_time=0.0), "sample_time"),
    (lambda: S.appendix_ix_loop("x"), "version"),
    (lambda: S.thesis_design_unrounded(overshoot_pct=-10.0), "overshoot_pct"),
    (lambda: S.propeller_rate_choice(samples_per_rise=0), "samples_per_rise"),
    (lambda: S.propeller_rate_choice(candidates=(1.0,)), "candidates"),
    (lambda: S.rule_of_thumb_sample_time(0.0), "settling_time"),
])
def test_bad_inputs_raise_naming_the_parameter(call, name: str) -> None:
    with pytest.raises(ValueError, match=name):
        call()


# ---------------------------------------------------------------- chapter endings
def test_twip_discrete_summary_matches_loop_poles():
    from coursekit.sim.poles import loop_poles

    table = S.twip_discrete_summary(0.005)
    assert [r[0] for r in table.rows] == list(S.TWIP_VERSIONS)
    for version, radius, stable in table.rows:
        lp = loop_poles(ROBOT.transfer_function(version), S.THESIS_PID, 0.005)
        assert float(radius) == pytest.approx(float(lp.radius[0]), abs=6e-4)
        assert stable == ("yes" if lp.radius[0] < 1 else "no")
    assert all(row[2] == "no" for row in table.rows)  # chapter 6: no version is stable at 5 ms


def test_propeller_discrete_designs_rows_agree_with_direct_study():
    table = S.propeller_discrete_designs(0.02)
    report = table.rows[0]
    st = S.discrete_pid_study(PROPELLER.transfer_function("printed"), S.PROPELLER_PID, 0.02, 30.0)
    assert report[2] == ("yes" if st.stable else "no")
    assert float(report[3]) == pytest.approx(st.metrics.overshoot_pct, abs=0.006)
    assert float(report[4]) == pytest.approx(st.metrics.settling_time, abs=0.006)
    assert len(table.rows) == 2
    with pytest.raises(ValueError, match="sample_time"):
        S.propeller_discrete_designs(0.0)
