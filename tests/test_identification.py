"""Chapter 1's identification lab (coursekit.studies.identification): the swing test and the
propeller's step recover their parameters, the hand methods agree with library fits, bad input
is refused with the parameter's name."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import curve_fit
from scipy.signal import find_peaks

from coursekit.models import formulas
from coursekit.params import PropellerPendulumParams, TwoWheeledPendulumParams
from coursekit.studies import identification as idn


# ---------------------------------------------------------------- the formulas
def test_damping_from_decrement_inverts_the_decrement_of_a_damped_oscillation() -> None:
    for zeta in (0.001, 0.0130, 0.1137, 0.5, 0.9):
        delta = 2 * math.pi * zeta / math.sqrt(1 - zeta**2)
        assert idn.damping_from_decrement(delta) == pytest.approx(zeta, rel=1e-12)
    # the displayed SymPy formula gives the same number
    rhs = formulas.displayed("damping_from_decrement").rhs
    (d,) = rhs.free_symbols
    assert float(rhs.subs(d, 0.7)) == pytest.approx(idn.damping_from_decrement(0.7), rel=1e-12)


def test_first_peak_is_a_half_period_decrement_and_matches_the_overshoot_formula() -> None:
    zeta = 0.1137
    fraction = math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2))
    assert idn.damping_from_first_peak(fraction) == pytest.approx(zeta, rel=1e-12)
    f = formulas.displayed("damping_from_overshoot")
    (os_,) = f.rhs.free_symbols
    assert float(f.rhs.subs(os_, 100 * fraction)) == pytest.approx(zeta, rel=1e-12)


def test_inertia_from_swing_inverts_the_hanging_period() -> None:
    p = TwoWheeledPendulumParams(chassis_inertia="uniform-rectangle")
    assert idn.inertia_from_swing(p.hanging_period, 0.0, p.m_p, p.l, p.g) == pytest.approx(p.J_p, rel=1e-12)
    # a damped period is longer by 1/sqrt(1 - zeta^2); undoing it gives the same J_p
    zeta = 0.2
    Td = p.hanging_period / math.sqrt(1 - zeta**2)
    assert idn.inertia_from_swing(Td, zeta, p.m_p, p.l, p.g) == pytest.approx(p.J_p, rel=1e-12)
    rhs = formulas.displayed("swing_period_inertia").rhs
    values = {s: {"T_0": p.hanging_period, "m_p": p.m_p, "l": p.l, "g": p.g}[s.name] for s in rhs.free_symbols}
    assert float(rhs.subs(values)) == pytest.approx(p.J_p, rel=1e-12)


def test_the_formulas_agree_with_their_derivations() -> None:
    assert formulas.agrees("damping_from_decrement")
    assert formulas.agrees("swing_period_inertia")


@pytest.mark.parametrize("call, name", [
    (lambda: idn.damping_from_decrement(0.0), "delta"),
    (lambda: idn.damping_from_decrement(-0.1), "delta"),
    (lambda: idn.damping_from_decrement(float("nan")), "delta"),
    (lambda: idn.damping_from_first_peak(1.0), "fraction"),
    (lambda: idn.damping_from_first_peak(0.0), "fraction"),
    (lambda: idn.inertia_from_swing(0.0, 0.01, 1, 1, 1), "period"),
    (lambda: idn.inertia_from_swing(1.0, 1.0, 1, 1, 1), "zeta"),
    (lambda: idn.inertia_from_swing(1.0, -0.1, 1, 1, 1), "zeta"),
    (lambda: idn.inertia_from_swing(1.0, 0.1, 0, 1, 1), "m_p"),
    (lambda: idn.log_decrement([1.0]), "heights"),
    (lambda: idn.log_decrement([1.0, -0.5]), "heights"),
    (lambda: idn.swing_trajectory(release_deg=95.0), "release_deg"),
    (lambda: idn.swing_trajectory(friction=-1.0), "friction"),
    (lambda: idn.swing_trajectory(period=0.0), "period"),
    (lambda: idn.step_record(volts=0.0), "volts"),
    (lambda: idn.step_record(noise_deg=-1.0), "noise_deg"),
    (lambda: idn.refined_peaks([0, 1, 2, 3, 4], [0, 1, 0, 1, 0], half_window=0), "half_window"),
    (lambda: idn.rising_zero_crossings([0, 1, 2], [0, 1, 2]), "t and y"),
    (lambda: idn.rising_zero_crossings([0, 1, 1, 2, 3], [0, 1, 2, 3, 4]), "t must increase"),
    (lambda: idn.swing_lab(seeds=(0,)), "seeds"),
    (lambda: idn.step_lab(seeds=(0,)), "seeds"),
    (lambda: idn.step_lab().mean("Zeta"), "name"),
    (lambda: idn.swing_lab().std("period_s"), "name"),
])
def test_bad_input_names_the_parameter(call, name) -> None:
    with pytest.raises(ValueError, match=name):
        call()


# ---------------------------------------------------------------- reading a record
def test_zero_crossings_and_decrement_on_an_exact_damped_oscillation() -> None:
    zeta, wn = 0.05, 2 * math.pi
    wd = wn * math.sqrt(1 - zeta**2)
    t = np.arange(0.0, 10.0, 0.005)
    y = np.exp(-zeta * wn * t) * np.sin(wd * t)
    crossings = idn.rising_zero_crossings(t, y)
    assert np.diff(crossings) == pytest.approx(2 * math.pi / wd, rel=1e-5)
    _, heights = idn.refined_peaks(t, y)
    assert idn.log_decrement(heights) == pytest.approx(2 * math.pi * zeta / math.sqrt(1 - zeta**2), rel=1e-4)


def test_refined_peaks_agree_with_scipy_find_peaks_and_keep_the_decrement() -> None:
    t = np.arange(0.3, 6.0, 0.05)                      # coarse: 20 samples a period
    y = np.exp(-0.2 * t) * np.cos(2 * math.pi * (t - 0.013))
    times, heights = idn.refined_peaks(t, y)
    k, _ = find_peaks(y)
    assert len(times) == len(k) == 5
    assert np.max(np.abs(times - t[k])) <= 0.025 + 1e-9            # within half a sample of scipy's
    true_times = np.arange(1, 6) + 0.013 - math.atan(0.2 / (2 * math.pi)) / (2 * math.pi)   # where y' = 0
    exact = np.exp(-0.2 * true_times) * np.cos(2 * math.pi * (true_times - 0.013))
    # a parabola over +-3 samples of a coarse record flattens every peak by the same fraction,
    # which the ratio of successive peaks does not see
    assert heights / exact == pytest.approx(np.full(5, heights[0] / exact[0]), rel=1e-4)
    assert heights / exact == pytest.approx(np.ones(5), rel=5e-3)
    assert idn.log_decrement(heights) == pytest.approx(0.2, rel=1e-4)


def test_peaks_below_min_height_and_too_close_are_dropped() -> None:
    t = np.linspace(0.0, 4.0, 801)
    y = np.sin(2 * math.pi * t) * np.where(t < 2.0, 1.0, 0.01)
    times, _ = idn.refined_peaks(t, y, min_height=0.1)
    assert len(times) == 2


# ---------------------------------------------------------------- the swing test
def test_swing_trajectory_conserves_energy_without_friction() -> None:
    p = TwoWheeledPendulumParams(chassis_inertia="uniform-rectangle")
    t, th, w = idn.swing_trajectory(p, friction=0.0, duration=3.0)
    energy = 0.5 * p.J_about_axle * w**2 - p.m_p * p.g * p.l * np.cos(th)
    assert np.ptp(energy) < 1e-9 * abs(energy[0])
    assert t[1] - t[0] == pytest.approx(0.005)


def test_noiseless_small_swing_recovers_j_p() -> None:
    for chassis in ("uniform-rectangle", "eq62-as-printed"):
        p = TwoWheeledPendulumParams(chassis_inertia=chassis)
        t, _, w = idn.swing_trajectory(p, release_deg=0.5)
        est = idn.identify_swing(t, w, p)
        assert est.J_p == pytest.approx(p.J_p, rel=2e-4)
        assert est.zeta == pytest.approx(idn.SWING_FRICTION / (2 * math.sqrt(p.J_about_axle * p.m_p * p.g * p.l)),
                                         rel=2e-3)


def test_swing_lab_numbers() -> None:
    lab = idn.swing_lab()
    assert len(lab.estimates) == len(idn.SEEDS)
    # biased by the large release (period grows with amplitude), by more than the noise's spread
    bias = lab.mean("J_p") - lab.J_p_true
    assert 0.001 < bias / lab.J_p_true < 0.005
    assert lab.std("J_p") < 0.01 * bias
    assert lab.noiseless.J_p - lab.J_p_true == pytest.approx(bias, rel=0.05)
    # a 1-degree release nearly removes it (the error goes as the square of the amplitude)
    assert abs(lab.small_swing.J_p - lab.J_p_true) < 0.02 * bias
    # the thesis's value is far outside
    assert lab.J_p_thesis > lab.mean("J_p") + 1000 * lab.std("J_p")
    assert lab.mean("zeta") == pytest.approx(lab.true_zeta, rel=1e-3)
    assert lab.J_p_shift_with_l() > 0


def test_swing_estimate_agrees_with_a_least_squares_fit() -> None:
    lab = idn.swing_lab()

    def model(t, A, s, w, ph, o):
        return A * np.exp(-s * t) * np.cos(w * t + ph) + o

    (A, s, w, ph, o), _ = curve_fit(model, lab.t, lab.reading, p0=[1.5, 0.1, 9.8, 0.0, 0.0])
    assert 2 * math.pi / w == pytest.approx(lab.estimates[0].period, rel=5e-4)
    assert s / math.hypot(w, s) == pytest.approx(lab.estimates[0].zeta, rel=5e-3)


def test_gyro_record_is_the_rate_with_small_noise() -> None:
    p = TwoWheeledPendulumParams(chassis_inertia="uniform-rectangle")
    t, _, w = idn.swing_trajectory(p, duration=2.0)
    clean = idn.gyro_record(t, w, noise=False)
    noisy = idn.gyro_record(t, w, seed=3)
    assert np.std(noisy - clean) == pytest.approx(math.radians(0.005 * math.sqrt(math.pi / 2 * 10)), rel=0.3)
    # the filter lags the true rate by about its time constant (13.4 ms), no more
    lag = np.argmax(np.correlate(clean, w, "full")) - (len(w) - 1)
    assert 1 <= lag <= 4


# ---------------------------------------------------------------- the propeller's step
def test_noiseless_step_recovers_the_identified_parameters() -> None:
    q = PropellerPendulumParams()
    t, y = idn.step_record(q, seed=None)
    est = idn.identify_step(t, y, q)
    assert est.zeta == pytest.approx(q.zeta, rel=2e-3)
    assert est.omega_n == pytest.approx(q.omega_n, rel=1e-4)
    assert est.J == pytest.approx(q.J, rel=1e-3)
    assert est.c == pytest.approx(q.c, rel=3e-3)
    assert est.K == pytest.approx(q.K, rel=2e-3)
    assert est.zeta_first_peak == pytest.approx(q.zeta, rel=5e-3)
    assert est.first_peak_time == pytest.approx(math.pi / (q.omega_n * math.sqrt(1 - q.zeta**2)), abs=0.01)


def test_step_record_matches_the_analytic_response() -> None:
    q = PropellerPendulumParams()
    t, y = idn.step_record(q, seed=None, duration=5.0)
    s, wd = q.zeta * q.omega_n, q.omega_n * math.sqrt(1 - q.zeta**2)
    yf = q.K / (q.m * q.g * q.L)
    exact = yf * (1 - np.exp(-s * t) * (np.cos(wd * t) + s / wd * np.sin(wd * t)))
    assert np.max(np.abs(y - exact)) < 1e-6


def test_step_lab_spreads_and_the_report() -> None:
    lab = idn.step_lab()
    q = lab.truth
    for name, truth, rel in (("zeta", q.zeta, 0.03), ("omega_n", q.omega_n, 0.01), ("J", q.J, 0.02),
                             ("c", q.c, 0.04), ("K", q.K, 0.003)):
        assert lab.mean(name) == pytest.approx(truth, rel=rel), name
        assert lab.std(name) > 0
    # the report's printed c lies within one spread; the identified zeta too
    assert abs(lab.report["c"] - lab.mean("c")) < lab.std("c")
    assert abs(lab.report["zeta"] - lab.mean("zeta")) < lab.std("zeta")
    # the first peak alone scatters less than three peaks here
    assert lab.std("zeta_first_peak") < lab.std("zeta")


def test_identify_step_refuses_a_record_without_ringing() -> None:
    t = np.linspace(0.0, 10.0, 501)
    with pytest.raises(ValueError, match="peaks"):
        idn.identify_step(t, 1.0 - np.exp(-t))


# ---------------------------------------------------------------- the figure
def test_identification_figure_is_legible_and_clear() -> None:
    """Chapter 1's figure, built as the chapter builds it: one column at the book's width, every
    text legible on a phone, no collisions (coursekit.views.figure_log)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from coursekit.views.figure_log import figure_problems, measure
    from coursekit.views.figures import style
    from coursekit.views.figures.identification import identification_figure

    fig = identification_figure(idn.swing_lab(), idn.step_lab())
    try:
        assert fig.get_figwidth() == pytest.approx(style.WIDTH_IN)
        record = measure(fig)
        assert figure_problems(record) == []
        assert record.min_font_px >= style.MIN_FONT_PT * fig.dpi / 72 - 1e-9
    finally:
        plt.close(fig)
