"""Stability of a loop: the Routh array, the ultimate gain, the proportional loop (teles2019 Section 3.3).

Ziegler and Nichols's ultimate-gain method needs the proportional gain ``K_cr``
that puts the loop on the stability boundary and the period ``P_cr`` of the
oscillation there (:func:`ultimate_gain`); their tuning rules are in
:mod:`coursekit.design.ziegler_nichols`. The Routh array (:func:`routh_array`)
shows why teles2019's plant has no such gain; :func:`proportional_loop` gives the
damping and period the loop does have for any gain.

Bad input raises :class:`ValueError` naming the parameter.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import sympy as sp

from coursekit import validators
from coursekit.design.loops import s, second_order_coefficients, tf_polynomials

__all__ = [
    "UltimateGain",
    "proportional_characteristic_polynomial",
    "proportional_loop",
    "routh_array",
    "ultimate_gain",
]


def routh_array(coefficients: Sequence[object]) -> list[list[sp.Expr]]:
    """The Routh array of a polynomial (highest power first); entries may be symbolic.

    Returns the rows ``s^n, s^(n-1), ..., s^0``; the first column decides
    stability (no sign change: no root in the right half-plane). A zero in the
    first column is left as it is (the epsilon rule is not applied): the caller
    sees it, which is what a lesson on marginal stability needs.
    """
    coeffs = [sp.sympify(cf) for cf in coefficients]
    if len(coeffs) < 2:
        raise ValueError(f"coefficients must have at least two entries, got {len(coeffs)}")
    if coeffs[0] == 0:
        raise ValueError("coefficients must start with a nonzero leading coefficient")
    n = len(coeffs) - 1
    width = n // 2 + 1
    rows = [coeffs[0::2] + [sp.Integer(0)] * (width - len(coeffs[0::2])),
            coeffs[1::2] + [sp.Integer(0)] * (width - len(coeffs[1::2]))]
    for _ in range(n - 1):
        above, prev = rows[-2], rows[-1]
        if prev[0] == 0:
            rows.append([sp.Integer(0)] * width)
            continue
        new = [sp.simplify((prev[0] * above[j + 1] - above[0] * prev[j + 1]) / prev[0])
               for j in range(width - 1)] + [sp.Integer(0)]
        rows.append(new)
    return rows


@dataclass(frozen=True)
class UltimateGain:
    """The proportional gain ``k_cr`` that puts the loop on the stability boundary,
    with the oscillation's frequency ``omega`` (rad/s) and period ``p_cr = 2 pi / omega`` (s)."""

    k_cr: float
    omega: float

    @property
    def p_cr(self) -> float:
        return 2.0 * math.pi / self.omega


def proportional_characteristic_polynomial(plant: object) -> sp.Poly:
    """``den(s) + K num(s)``: the closed-loop characteristic polynomial under ``u = K e`` (symbol ``K``)."""
    num, den = tf_polynomials("plant", plant)
    Ksym = sp.Symbol("K", real=True)
    d = sum(sp.Float(float(c)) * s**i for i, c in enumerate(den[::-1]))
    n = sum(sp.Float(float(c)) * s**i for i, c in enumerate(num[::-1]))
    return sp.Poly(sp.expand(d + Ksym * n), s)


def ultimate_gain(plant: object, tol: float = 1e-9) -> UltimateGain | None:
    """The smallest positive gain making ``den(s) + K num(s)`` have roots ``+/- j omega``, ``omega > 0``.

    ``None`` if no finite positive gain does: then Ziegler and Nichols's
    ultimate-gain method does not apply to the plant. Method: with
    ``s = j omega``, ``D(j omega) + K N(j omega) = 0`` needs ``K = -D/N`` real and
    positive; ``Im(D conj(N)) = 0`` is a polynomial in ``omega`` alone, whose
    positive roots are the only candidates. For ``b0/(s^2 + a1 s + a0)`` with
    ``a1 > 0`` it is ``-a1 b0 omega = 0``: only ``omega = 0``, so no ultimate
    gain (the Routh array's first column, ``1, a1, a0 + b0 K``, never changes
    sign for ``K > 0``).
    """
    num, den = tf_polynomials("plant", plant)
    w = sp.Symbol("omega", real=True)
    D = sp.expand(sum(sp.Float(float(c)) * (sp.I * w) ** i for i, c in enumerate(den[::-1])))
    N = sp.expand(sum(sp.Float(float(c)) * (sp.I * w) ** i for i, c in enumerate(num[::-1])))
    cross = sp.expand(sp.im(D * sp.conjugate(N)))
    best: UltimateGain | None = None
    if cross == 0:
        candidates: list[float] = []
    else:
        coeffs = [complex(c) for c in sp.Poly(cross, w).all_coeffs()]
        candidates = [r.real for r in np.roots(np.real(coeffs))
                      if abs(r.imag) <= tol * max(1.0, abs(r)) and r.real > tol]
    for omega in sorted(candidates):
        Dv = complex(D.subs(w, omega))
        Nv = complex(N.subs(w, omega))
        if abs(Nv) == 0.0:
            continue
        k = -Dv / Nv
        if abs(k.imag) > 1e-6 * max(1.0, abs(k)) or k.real <= 0.0:
            continue
        if best is None or k.real < best.k_cr:
            best = UltimateGain(float(k.real), float(omega))
    return best


def proportional_loop(plant: object, gain: float) -> tuple[float, float]:
    """``(damping ratio, oscillation period)`` of ``b0/(s^2+a1 s+a0)`` under ``u = gain * e``.

    Closed loop ``s^2 + a1 s + (a0 + b0 gain)``. The period is ``inf`` when the
    loop does not oscillate.
    """
    b0, a1, a0 = second_order_coefficients(plant)
    k = validators.real("gain", gain)
    w2 = a0 + b0 * k
    if w2 <= 0:
        raise ValueError(f"gain: the loop is unstable or non-oscillatory for gain = {k}")
    zeta = a1 / (2.0 * math.sqrt(w2))
    if zeta >= 1.0:
        return zeta, math.inf
    wd = math.sqrt(w2) * math.sqrt(1.0 - zeta**2)
    return zeta, 2.0 * math.pi / wd
