"""coursekit.design.specs: overshoot and settling time -> damping, natural frequency, design pole.

Expected values are computed here by hand from the closed-form formulas, and the
formulas are checked against simulated ideal second-order step responses.
"""

from __future__ import annotations

import math

import control
import numpy as np
import pytest

from coursekit import metrics
from coursekit.design import specs


def hand_zeta(os_pct: float) -> float:
    x = math.log(os_pct / 100.0)
    return -x / math.sqrt(math.pi**2 + x**2)


def test_damping_ratio_thesis_value():
    # cintra2021 Eq. (67): 0.591
    assert specs.damping_ratio(10) == pytest.approx(0.5911550337988976, rel=1e-12)
    assert specs.damping_ratio(10) == pytest.approx(hand_zeta(10), rel=1e-14)


@pytest.mark.parametrize("os_pct", [0.01, 1.0, 4.321391826377226, 10.0, 25.0, 50.0, 99.0])
def test_damping_ratio_inverts_overshoot(os_pct):
    z = specs.damping_ratio(os_pct)
    assert 0 < z < 1
    assert specs.overshoot_from_damping(z) == pytest.approx(os_pct, rel=1e-10)


def test_damping_ratio_of_4_32_percent_is_one_over_root_two():
    assert specs.damping_ratio(100 * math.exp(-math.pi)) == pytest.approx(1 / math.sqrt(2), rel=1e-12)


def test_damping_ratio_decreases_with_overshoot():
    zs = [specs.damping_ratio(o) for o in (1, 5, 10, 20, 40, 80)]
    assert all(a > b for a, b in zip(zs, zs[1:]))


def test_natural_frequency_criteria():
    z = specs.damping_ratio(10)
    assert specs.natural_frequency(z, 0.5) == pytest.approx(4 / (0.5 * z), rel=1e-14)  # Eq. (68)
    assert specs.natural_frequency(z, 0.5) == pytest.approx(13.533, abs=5e-4)
    exact = -math.log(0.02 * math.sqrt(1 - z * z)) / (z * 0.5)
    assert specs.natural_frequency(z, 0.5, "2%-envelope-exact") == pytest.approx(exact, rel=1e-14)
    assert specs.natural_frequency(z, 0.5, "5%") == pytest.approx(3 / (0.5 * z), rel=1e-14)


@pytest.mark.parametrize("criterion", specs.SETTLING_CRITERIA)
def test_settling_time_estimate_inverts_natural_frequency(criterion):
    z = 0.4
    wn = specs.natural_frequency(z, 1.7, criterion)
    assert specs.settling_time_estimate(z, wn, criterion) == pytest.approx(1.7, rel=1e-13)


@pytest.mark.parametrize("os_pct", [2.0, 10.0, 30.0])
def test_exact_envelope_bounds_the_simulated_settling_time(os_pct):
    """The response enters the 2 % band no later than its envelope does."""
    z = specs.damping_ratio(os_pct)
    wn = specs.natural_frequency(z, 1.0, "2%-envelope-exact")
    T = control.tf([wn**2], [1, 2 * z * wn, wn**2])
    t = np.linspace(0, 3, 30001)
    y = control.step_response(T, t).outputs
    ts = metrics.settling_time(t, y, 1.0)
    assert ts <= 1.0 + 1e-3
    assert metrics.overshoot_pct(t, y, 1.0) == pytest.approx(os_pct, rel=1e-3)


def test_design_pole_thesis():
    # cintra2021 Eq. (69): -8 + j10.915
    p = specs.design_pole(10, 0.5)
    assert p.real == pytest.approx(-8.0, abs=1e-12)
    assert p.imag == pytest.approx(10.915, abs=5e-4)
    z = hand_zeta(10)
    wn = 4 / (0.5 * z)
    assert p == pytest.approx(complex(-z * wn, wn * math.sqrt(1 - z * z)), abs=1e-12)


def test_design_pole_is_a_root_of_the_second_order_polynomial():
    p = specs.design_pole(20, 2.0, "2%-envelope-exact")
    z = specs.damping_ratio(20)
    wn = specs.natural_frequency(z, 2.0, "2%-envelope-exact")
    roots = np.roots([1, 2 * z * wn, wn**2])
    assert min(abs(roots - p)) < 1e-12
    assert p.imag > 0


def test_design_pole_real_part_is_minus_four_over_ts():
    for os_pct in (1, 10, 60):
        assert specs.design_pole(os_pct, 0.8).real == pytest.approx(-4 / 0.8, rel=1e-13)


@pytest.mark.parametrize("bad", [0, 100, -5, 150, math.nan, math.inf, True, "10", None, 1j])
def test_overshoot_validation_names_the_parameter(bad):
    with pytest.raises(ValueError, match="overshoot_pct"):
        specs.damping_ratio(bad)
    with pytest.raises(ValueError, match="overshoot_pct"):
        specs.design_pole(bad, 0.5)


@pytest.mark.parametrize("bad", [0, -0.5, math.nan, math.inf, -math.inf, False, "0.5"])
def test_settling_time_validation_names_the_parameter(bad):
    with pytest.raises(ValueError, match="settling_time"):
        specs.design_pole(10, bad)
    with pytest.raises(ValueError, match="settling_time"):
        specs.natural_frequency(0.5, bad)


@pytest.mark.parametrize("bad", [0, 1, 1.5, -0.2, math.nan, True])
def test_damping_ratio_validation_names_the_parameter(bad):
    with pytest.raises(ValueError, match="damping_ratio"):
        specs.natural_frequency(bad, 1.0)
    with pytest.raises(ValueError, match="damping_ratio"):
        specs.overshoot_from_damping(bad)


def test_bad_criterion_and_natural_frequency():
    with pytest.raises(ValueError, match="criterion"):
        specs.natural_frequency(0.5, 1.0, "3%")
    with pytest.raises(ValueError, match="criterion"):
        specs.design_pole(10, 1.0, criterion="2 %")
    with pytest.raises(ValueError, match="natural_frequency"):
        specs.settling_time_estimate(0.5, -1.0)
    with pytest.raises(ValueError, match="natural_frequency"):
        specs.settling_time_estimate(0.5, math.nan)
