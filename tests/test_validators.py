"""coursekit.validators: every check names the parameter, refuses bools, NaN and (where asked) inf."""

from __future__ import annotations

import math

import numpy as np
import pytest

from coursekit import validators as v


@pytest.mark.parametrize("fn", [v.real, v.positive, v.nonnegative, v.finite_number])
@pytest.mark.parametrize("bad", [True, math.nan, math.inf, -math.inf])
def test_number_checks_refuse_bools_nan_inf(fn, bad):
    with pytest.raises(ValueError, match="mass"):
        fn("mass", bad)


def test_real_accepts_numpy_scalars_and_returns_float():
    assert v.real("x", np.float32(0.5)) == 0.5 and type(v.real("x", np.int64(3))) is float
    with pytest.raises(ValueError, match="x must be a real number"):
        v.real("x", "1.0")
    assert v.finite_number("x", "1.5") == 1.5          # float() accepts it
    assert v.real_or_nan("x", math.inf) == math.inf


@pytest.mark.parametrize("fn, value, message", [
    (v.positive, 0.0, "must be positive"),
    (v.positive, -1.0, "must be positive"),
    (v.nonnegative, -1e-12, "must be >= 0"),
])
def test_sign_restrictions(fn, value, message):
    with pytest.raises(ValueError, match=message):
        fn("length", value)
    assert v.nonnegative("length", 0.0) == 0.0


def test_sample_times():
    assert v.sample_time(0.005) == 0.005
    for bad in (0.0, -0.001, math.nan, math.inf):
        with pytest.raises(ValueError, match="sample_time"):
            v.sample_time(bad)
    assert v.sample_times([0.01, 0.02]) == (0.01, 0.02)
    with pytest.raises(ValueError, match="must not be empty"):
        v.sample_times([])
    with pytest.raises(ValueError, match="sample_times"):
        v.sample_times([0.01, 0.0])


def test_gains():
    assert v.gain(-3.0, "kp") == -3.0
    assert v.gain_triple((1, -2, 0.5)) == (1.0, -2.0, 0.5)
    with pytest.raises(ValueError, match="three numbers"):
        v.gain_triple((1, 2))
    with pytest.raises(ValueError, match="kd"):
        v.gain_triple((1, 2, math.nan))


def test_limits():
    assert v.limits(-math.inf, 3.0) == (-math.inf, 3.0)
    with pytest.raises(ValueError, match="u_min must be less than u_max"):
        v.limits(2.0, 2.0)
    with pytest.raises(ValueError, match="u_min must be below"):
        v.limits(math.inf, math.inf)
    with pytest.raises(ValueError, match="u_max must be above"):
        v.limits(-math.inf, -math.inf)


def test_complex_point_sign_integer_choice():
    assert v.complex_point("s", -8 + 10.9j) == complex(-8, 10.9)
    for bad in (complex(math.nan, 0), complex(0, math.inf), True, "1j"):
        with pytest.raises(ValueError, match="s must be"):
            v.complex_point("s", bad)
    assert v.sign("gain_sign", -1) == -1
    for bad in (0, 2, True, 1.5):
        with pytest.raises(ValueError, match="gain_sign must be"):
            v.sign("gain_sign", bad)
    assert v.integer("n", np.int32(4), minimum=2) == 4
    for bad in (1, 2.0, True):
        with pytest.raises(ValueError, match="n must be an integer"):
            v.integer("n", bad, minimum=2)
    assert v.choice("version", "corrected", ("published", "corrected")) == "corrected"
    with pytest.raises(ValueError, match="version must be one of"):
        v.choice("version", "bogus", ("published", "corrected"))
    with pytest.raises(ValueError, match="version must be one of"):
        v.choice("version", ["unhashable"], ("published",))
