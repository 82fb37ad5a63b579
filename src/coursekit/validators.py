"""Every small input check of the package, in one place.

Each function takes the *name* of the parameter first, so the error a student
sees names what they passed: ``ValueError("sample_time must be positive, got
0.0")``, never a silent NaN later. Booleans are refused wherever a number is
expected (``True`` is an ``int`` in Python, but never a mass or a gain). NumPy
scalars are accepted like Python numbers.

This is the lowest layer of :mod:`coursekit`: it imports nothing else of the
package.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from numbers import Complex, Real
from typing import Any

import numpy as np

__all__ = [
    "choice",
    "complex_point",
    "finite_number",
    "gain",
    "gain_triple",
    "integer",
    "limits",
    "nonnegative",
    "positive",
    "real",
    "real_or_nan",
    "sample_time",
    "sample_times",
    "sign",
]

_REALS = (Real, np.floating, np.integer)


def real_or_nan(name: str, value: object) -> float:
    """``value`` as a float; it must be a real number and not NaN (infinity allowed)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, _REALS):
        raise ValueError(f"{name} must be a real number, got {type(value).__name__} {value!r}")
    v = float(value)  # type: ignore[arg-type]
    if math.isnan(v):
        raise ValueError(f"{name} must be a number, got NaN")
    return v


def real(name: str, value: object) -> float:
    """``value`` as a float; it must be a finite real number (any sign)."""
    v = real_or_nan(name, value)
    if math.isinf(v):
        raise ValueError(f"{name} must be finite, got {v}")
    return v


def finite_number(name: str, value: object) -> float:
    """Like :func:`real`, but anything ``float()`` accepts (a 0-d array, a string of digits) is taken."""
    if isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be a number, got a bool")
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a number, got {value!r}") from exc
    if math.isnan(v):
        raise ValueError(f"{name} must be a number, got NaN")
    if math.isinf(v):
        raise ValueError(f"{name} must be finite, got {v}")
    return v


def positive(name: str, value: object) -> float:
    """A finite real number ``> 0`` (a mass, a length, a time)."""
    v = real(name, value)
    if v <= 0.0:
        raise ValueError(f"{name} must be positive, got {v}")
    return v


def nonnegative(name: str, value: object) -> float:
    """A finite real number ``>= 0``."""
    v = real(name, value)
    if v < 0.0:
        raise ValueError(f"{name} must be >= 0, got {v}")
    return v


def sample_time(value: object, name: str = "sample_time") -> float:
    """A sample time in seconds: finite and ``> 0`` (zero, negative, NaN and inf are refused)."""
    return positive(name, value)


def sample_times(values: object, name: str = "sample_times") -> tuple[float, ...]:
    """A non-empty sequence of sample times."""
    try:
        arr = np.asarray(values, dtype=float).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a sequence of sample times: {exc}") from exc
    if arr.size == 0:
        raise ValueError(f"{name} must not be empty")
    return tuple(sample_time(float(v), name) for v in arr)


def gain(value: object, name: str) -> float:
    """A controller gain: finite, any sign (a plant with negative gain may need negative gains)."""
    return real(name, value)


def gain_triple(gains: object, name: str = "gains") -> tuple[float, float, float]:
    """Three gains ``(kp, ki, kd)``, each finite."""
    try:
        arr = np.asarray(gains, dtype=float).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be three numbers (kp, ki, kd): {exc}") from exc
    if arr.size != 3:
        raise ValueError(f"{name} must be three numbers (kp, ki, kd), got {arr.size}")
    kp, ki, kd = (gain(float(v), n) for v, n in zip(arr, ("kp", "ki", "kd")))
    return kp, ki, kd


def limits(lower: object, upper: object, names: tuple[str, str] = ("u_min", "u_max")) -> tuple[float, float]:
    """A pair ``lower < upper``; either may be infinite (no limit on that side)."""
    lo = real_or_nan(names[0], lower)
    hi = real_or_nan(names[1], upper)
    if lo == math.inf:
        raise ValueError(f"{names[0]} must be below +inf")
    if hi == -math.inf:
        raise ValueError(f"{names[1]} must be above -inf")
    if not lo < hi:
        raise ValueError(f"{names[0]} must be less than {names[1]}, got {names[0]}={lo}, {names[1]}={hi}")
    return lo, hi


def complex_point(name: str, value: object) -> complex:
    """A finite complex number (a point of the s-plane)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (Complex, np.number)):
        raise ValueError(f"{name} must be a complex number, got {value!r}")
    p = complex(value)  # type: ignore[arg-type]
    if math.isnan(p.real) or math.isnan(p.imag):
        raise ValueError(f"{name} must be a number, got NaN ({p})")
    if math.isinf(p.real) or math.isinf(p.imag):
        raise ValueError(f"{name} must be finite, got {p}")
    return p


def sign(name: str, value: object, meaning: str = "") -> int:
    """``+1`` or ``-1`` (``meaning`` is added to the error, e.g. ``"(e = r - y) or -1 (e = y - r)"``)."""
    if (isinstance(value, (bool, np.bool_)) or not isinstance(value, _REALS)
            or float(value) not in (1.0, -1.0)):  # type: ignore[arg-type]
        what = meaning or "+1 or -1"
        raise ValueError(f"{name} must be {what}, got {value!r}")
    return int(value)  # type: ignore[arg-type]


def integer(name: str, value: object, minimum: int | None = None) -> int:
    """A Python or NumPy integer (not a bool), ``>= minimum`` if given."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name} must be an integer, got {type(value).__name__} {value!r}")
    v = int(value)
    if minimum is not None and v < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {v}")
    return v


def choice(name: str, value: Any, options: Sequence[Any]) -> Any:
    """``value`` if it is one of ``options``; the error lists them."""
    try:
        ok = value in options
    except TypeError:
        ok = False
    if isinstance(value, bool) and not any(isinstance(o, bool) for o in options):
        ok = False
    if not ok:
        raise ValueError(f"{name} must be one of {tuple(options)}, got {value!r}")
    return value
