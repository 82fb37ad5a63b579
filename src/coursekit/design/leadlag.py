"""The lead-lag compensator and its design by pole placement (teles2019 Sections 2.3 and 3.9).

Bad input raises :class:`ValueError` naming the parameter.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import control
import numpy as np
import sympy as sp

from coursekit import validators
from coursekit.design.loops import s, second_order_coefficients, target_coefficients, target_poles

__all__ = ["LeadLag", "lead_lag_pole_placement"]


@dataclass(frozen=True)
class LeadLag:
    """``C(s) = K (s + z1)(s + z2) / ((s + p1)(s + p2))`` (teles2019 Section 2.3).

    ``zeros = (z1, z2)`` and ``poles = (p1, p2)`` are the numbers in the factors,
    as the report writes them: the controller's zeros are at ``-z1, -z2``.
    Complex ``z1, z2`` (a conjugate pair) are allowed.
    """

    gain: float
    zeros: tuple[complex, complex]
    poles: tuple[float, float]

    def transfer_function(self) -> control.TransferFunction:
        num = self.gain * np.real(np.poly([-z for z in self.zeros]))
        den = np.real(np.poly([-p for p in self.poles]))
        return control.tf(num, den)

    @property
    def static_gain(self) -> float:
        """``C(0) = K z1 z2 / (p1 p2)``."""
        return float(np.real(self.gain * self.zeros[0] * self.zeros[1] / (self.poles[0] * self.poles[1])))


def lead_lag_pole_placement(plant: object, poles: Sequence[complex], lag_pole: float) -> LeadLag:
    """The lead-lag ``K (s+z1)(s+z2)/((s+p1)(s+p2))`` giving the closed loop four ``poles``.

    ``p1 = lag_pole`` is chosen (as teles2019 chose 0.6); the unknowns ``K``,
    ``n1 = K(z1+z2)``, ``n0 = K z1 z2`` and ``p2`` enter the characteristic
    polynomial ``(s^2+a1 s+a0)(s+p1)(s+p2) + b0 (K s^2 + n1 s + n0)`` linearly, so
    the four coefficient equations have one solution (SymPy). ``z1, z2`` are the
    roots' negatives, possibly a complex pair.
    """
    b0, a1, a0 = second_order_coefficients(plant)
    p = target_poles("poles", poles, 4)
    p1 = validators.real("lag_pole", lag_pole)
    q = target_coefficients(p)
    Kk, n1, n0, p2 = sp.symbols("K n_1 n_0 p_2")
    char = sp.expand((s**2 + a1 * s + a0) * (s + p1) * (s + p2) + b0 * (Kk * s**2 + n1 * s + n0))
    coeffs = sp.Poly(char, s).all_coeffs()
    eqs = [sp.Eq(cf, float(qq)) for cf, qq in zip(coeffs[1:], q[1:])]
    sol = sp.linsolve(eqs, [Kk, n1, n0, p2])
    if not sol:
        raise ValueError("poles: no lead-lag of this form places these poles")
    (values,) = sol
    if any(val.free_symbols for val in values):
        raise ValueError("poles: the lead-lag equations do not determine the controller")
    v = {k: float(val) for k, val in zip((Kk, n1, n0, p2), values)}
    if v[Kk] == 0.0:
        raise ValueError("poles: the solution has K = 0")
    zr = np.roots([1.0, v[n1] / v[Kk], v[n0] / v[Kk]])
    zs = tuple(complex(-z) if abs(z.imag) > 1e-12 else complex(-z.real) for z in zr)
    return LeadLag(v[Kk], (zs[0], zs[1]), (p1, v[p2]))
