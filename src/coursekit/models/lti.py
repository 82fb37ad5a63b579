"""From SymPy rational functions to python-control systems.

:func:`to_transfer_function` turns a rational function of ``s`` with numeric
values for its symbols into a :class:`control.TransferFunction`, with the
denominator made monic so that printed coefficients compare directly with the
sources' normalised forms. The plants (:mod:`coursekit.plants`) build their
linear models with it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import control
import numpy as np
import sympy as sp

__all__ = ["coefficients", "time_constant", "to_transfer_function", "unstable_pole"]


def coefficients(expr: sp.Expr, s: sp.Symbol, values: Mapping[sp.Symbol, float] | None = None,
                 monic: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Numerator and denominator coefficients (highest power first)."""
    expr = sp.together(sp.sympify(expr).subs(values or {}))
    num, den = sp.fraction(expr)
    free = (num.free_symbols | den.free_symbols) - {s}
    if free:
        raise ValueError(f"values must give a number for every symbol; missing {sorted(map(str, free))}")
    num_c = np.array([float(c) for c in sp.Poly(sp.expand(num), s).all_coeffs()], dtype=float)
    den_c = np.array([float(c) for c in sp.Poly(sp.expand(den), s).all_coeffs()], dtype=float)
    if not np.all(np.isfinite(num_c)) or not np.all(np.isfinite(den_c)):
        raise ValueError("transfer function coefficients are not finite")
    if den_c[0] == 0:
        raise ValueError("denominator's leading coefficient is zero")
    if monic:
        lead = den_c[0]
        num_c, den_c = num_c / lead, den_c / lead
    return num_c, den_c


def to_transfer_function(expr: sp.Expr, s: sp.Symbol,
                         values: Mapping[sp.Symbol, float] | None = None,
                         monic: bool = True) -> control.TransferFunction:
    """A :class:`control.TransferFunction` from a SymPy rational function of ``s``."""
    num, den = coefficients(expr, s, values, monic=monic)
    return control.tf(num, den)


def unstable_pole(sys: control.TransferFunction) -> float:
    """The largest real part among the poles (positive: unstable)."""
    poles = control.poles(sys)
    if len(poles) == 0:
        raise ValueError("sys has no poles")
    return float(max(p.real for p in poles))


def time_constant(sys: control.TransferFunction) -> float:
    """``1 / (largest pole real part)``: how fast the unstable mode grows (s)."""
    sigma = unstable_pole(sys)
    return math.inf if sigma <= 0 else 1.0 / sigma
