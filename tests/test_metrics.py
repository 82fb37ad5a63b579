"""Tests of coursekit.metrics, against control.step_info and closed forms."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest

from coursekit.metrics import (
    overshoot_pct,
    peak,
    rise_time,
    settling_time,
    steady_state_error,
    step_metrics,
)

SECOND_ORDER = [(0.2, 1.0), (0.5, 5.0), (0.7, 2.0), (1.0, 3.0), (2.0, 1.0)]  # (zeta, wn)


def _second_order(zeta: float, wn: float, gain: float = 1.0, dt: float | None = None):
    sys = control.tf([gain * wn**2], [1.0, 2.0 * zeta * wn, wn**2])
    t_end = 12.0 / (zeta * wn) if zeta < 1 else 15.0 * zeta / wn
    dt = dt or t_end / 6000
    t = np.arange(0.0, t_end, dt)
    y = control.step_response(sys, T=t).outputs
    return sys, t, y, dt


@pytest.mark.parametrize("zeta, wn", SECOND_ORDER)
def test_agrees_with_step_info(zeta, wn):
    """Same data, same definitions; tolerances from the sampling.

    Overshoot: both take the largest sample, so they agree to rounding.
    Settling time: ours interpolates the band crossing inside the last sample
    interval outside the band, step_info reports the next sample: |diff| <= dt.
    Rise time: step_info takes the first samples at or past 10 % and 90 %, we
    interpolate both crossings: each differs by less than dt, so |diff| <= dt.
    """
    sys, t, y, dt = _second_order(zeta, wn)
    info = control.step_info(y, T=t, yfinal=1.0, SettlingTimeThreshold=0.02)
    m = step_metrics(t, y, 1.0)
    assert m.overshoot_pct == pytest.approx(info["Overshoot"], abs=1e-9)
    assert abs(m.settling_time - info["SettlingTime"]) <= dt
    assert m.settling_time <= info["SettlingTime"]
    assert abs(m.rise_time - info["RiseTime"]) <= dt
    assert m.peak_value == pytest.approx(info["Peak"], abs=1e-12)
    assert m.peak_time == pytest.approx(info["PeakTime"], abs=1e-12)
    # the same through the LTI path of step_info
    info_sys = control.step_info(sys, T=t)
    assert m.overshoot_pct == pytest.approx(info_sys["Overshoot"], abs=1e-6)


@pytest.mark.parametrize("zeta, wn", [(0.2, 1.0), (0.5, 5.0), (0.7, 2.0)])
def test_against_closed_forms(zeta, wn):
    _sys, t, y, dt = _second_order(zeta, wn)
    wd = wn * math.sqrt(1 - zeta**2)
    assert overshoot_pct(t, y, 1.0) == pytest.approx(100 * math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2)),
                                                     abs=1e-3)
    p = peak(t, y, 1.0)
    assert abs(p.time - math.pi / wd) <= dt


def test_settling_time_closed_form_first_order():
    # y = 1 - exp(-t/tau): leaves the 2 % band for good at tau ln 50
    tau = 0.4
    t = np.linspace(0.0, 5.0, 5001)
    y = 1.0 - np.exp(-t / tau)
    assert settling_time(t, y, 1.0) == pytest.approx(tau * math.log(50.0), abs=1e-5)
    assert rise_time(t, y, 1.0) == pytest.approx(tau * math.log(9.0), abs=1e-5)
    assert overshoot_pct(t, y, 1.0) == 0.0


def test_nonunit_and_negative_steps():
    sys, t, y, dt = _second_order(0.4, 3.0, gain=2.5)
    info = control.step_info(sys, T=t)
    m = step_metrics(t, y, 2.5)
    assert m.overshoot_pct == pytest.approx(info["Overshoot"], abs=1e-6)
    assert abs(m.settling_time - info["SettlingTime"]) <= dt
    neg = step_metrics(t, -y, -2.5)
    assert neg.overshoot_pct == pytest.approx(m.overshoot_pct)
    assert neg.settling_time == pytest.approx(m.settling_time)
    assert neg.rise_time == pytest.approx(m.rise_time)
    assert neg.peak_value == pytest.approx(-m.peak_value)
    # a step from 1 to 3.5 is the same shape shifted
    shifted = step_metrics(t, 1.0 + y, 3.5, initial=1.0)
    assert shifted.overshoot_pct == pytest.approx(m.overshoot_pct)
    assert shifted.settling_time == pytest.approx(m.settling_time)


def test_metrics_are_relative_to_the_reference_not_the_final_value():
    # final value 0.8 for reference 1: never enters the 2 % band around 1
    t = np.linspace(0.0, 10.0, 1001)
    y = 0.8 * (1.0 - np.exp(-t))
    assert settling_time(t, y, 1.0) == math.inf
    assert steady_state_error(t, y, 1.0) == pytest.approx(0.2, abs=1e-3)
    assert overshoot_pct(t, y, 1.0) == 0.0
    assert rise_time(t, y, 1.0) == math.inf  # never reaches 90 % of the reference
    # relative to its own final value it rises in ln 9 (10 % -> 90 % of 0.8)
    assert rise_time(t, y, 0.8) == pytest.approx(math.log(9.0), abs=1e-3)


def test_never_settles_returns_inf():
    t = np.linspace(0.0, 20.0, 2001)
    assert settling_time(t, 1.0 + 0.5 * np.sin(t), 1.0) == math.inf
    assert settling_time(t, np.exp(0.2 * t), 1.0) == math.inf
    assert rise_time(t, 0.5 * np.ones_like(t), 1.0) == math.inf


def test_always_inside_the_band_settles_at_the_start():
    t = np.linspace(0.0, 1.0, 11)
    assert settling_time(t, np.full(t.size, 1.01), 1.0) == 0.0


def test_zero_reference_is_a_value_error_not_a_nan():
    t = np.linspace(0.0, 5.0, 501)
    y = np.exp(-t) * np.sin(5 * t)  # a regulation transient
    for fn in (overshoot_pct, rise_time, settling_time, step_metrics):
        with pytest.raises(ValueError, match="reference"):
            fn(t, y, 0.0)
    # absolute measures work
    assert settling_time(t, y, 0.0, band=0.05) == pytest.approx(
        t[np.flatnonzero(np.abs(y) > 0.05)[-1]], abs=t[1] - t[0])
    p = peak(t, y, 0.0)
    assert p.value == pytest.approx(np.max(np.abs(y)), rel=1e-12) or p.value == pytest.approx(-np.max(np.abs(y)))
    assert steady_state_error(t, y, 0.0) == pytest.approx(0.0, abs=1e-2)


def test_steady_state_error_uses_the_last_five_percent():
    t = np.arange(100.0)
    y = np.zeros(100)
    y[-5:] = 0.9
    y[-6] = 100.0  # outside the tail
    assert steady_state_error(t, y, 1.0) == pytest.approx(0.1)
    assert steady_state_error(t[:3], y[:3], 1.0) == pytest.approx(1.0)  # at least one sample


@pytest.mark.parametrize("fn", [overshoot_pct, rise_time, settling_time, steady_state_error, step_metrics])
def test_bad_arrays(fn):
    t = np.linspace(0.0, 1.0, 11)
    y = np.linspace(0.0, 1.0, 11)
    y_nan = y.copy()
    y_nan[3] = math.nan
    t_nan = t.copy()
    t_nan[2] = math.nan
    with pytest.raises(ValueError, match="y"):
        fn(t, y_nan, 1.0)
    with pytest.raises(ValueError, match="t"):
        fn(t_nan, y, 1.0)
    with pytest.raises(ValueError, match="empty"):
        fn([], [], 1.0)
    with pytest.raises(ValueError, match="same length"):
        fn(t, y[:-1], 1.0)
    with pytest.raises(ValueError, match="increasing"):
        fn(t[::-1], y, 1.0)
    with pytest.raises(ValueError, match="reference"):
        fn(t, y, math.nan)


def test_peak_without_reference_is_step_info_peak():
    t = np.linspace(0.0, 1.0, 101)
    y = -2.0 * np.sin(3 * t)
    p = peak(t, y)
    info = control.step_info(y, T=t, yfinal=-1.0)
    assert abs(p.value) == pytest.approx(info["Peak"]) and p.time == pytest.approx(info["PeakTime"])
