"""PID by pole placement (teles2019 Section 3.6) and by pole cancellation (Section 3.7).

With ``C(s) = Kp + Ki/s + Kd s`` around ``G(s) = b0 / (s^2 + a1 s + a0)`` the
closed loop's characteristic polynomial is
``s^3 + (a1 + b0 Kd) s^2 + (a0 + b0 Kp) s + b0 Ki``; matching it with a chosen
monic cubic gives the three gains (:func:`pid_pole_placement_equations` shows
the SymPy steps, :func:`pid_pole_placement` solves them for numbers).
:func:`design_poles` turns an overshoot and a settling time into the dominant
pair to aim at.

Bad input raises :class:`ValueError` naming the parameter.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from coursekit import validators
from coursekit.design.loops import s, second_order_coefficients, target_coefficients, target_poles
from coursekit.design.pid import PID

__all__ = [
    "Kd_s",
    "Ki_s",
    "Kp_s",
    "PolePlacementEquations",
    "design_poles",
    "pid_pole_cancellation",
    "pid_pole_placement",
    "pid_pole_placement_equations",
    "polynomial_latex",
]

#: The gains as SymPy symbols (the unknowns of :func:`pid_pole_placement_equations`).
Kp_s, Ki_s, Kd_s = sp.symbols("K_p K_i K_d", real=True)


@dataclass(frozen=True)
class PolePlacementEquations:
    """The symbolic steps of a PID pole placement, for a notebook to show."""

    characteristic: sp.Expr
    target: sp.Expr
    equations: tuple[sp.Eq, ...]
    solution: dict[sp.Symbol, sp.Expr]


def pid_pole_placement_equations(b0: object, a1: object, a0: object,
                                 target: Sequence[object]) -> PolePlacementEquations:
    """Match ``s(s^2 + a1 s + a0) + b0 (Kd s^2 + Kp s + Ki)`` with a monic cubic, in SymPy.

    ``b0, a1, a0`` and the target coefficients ``(q2, q1, q0)`` may be numbers
    or symbols; the equations are solved with :func:`sympy.solve`.
    """
    b0_, a1_, a0_ = (sp.nsimplify(x) if isinstance(x, (int, float)) else sp.sympify(x) for x in (b0, a1, a0))
    if len(target) != 3:
        raise ValueError(f"target must be (q2, q1, q0), got {len(target)} entries")
    q = [sp.sympify(x) for x in target]
    char = sp.expand(s * (s**2 + a1_ * s + a0_) + b0_ * (Kd_s * s**2 + Kp_s * s + Ki_s))
    tgt = s**3 + q[0] * s**2 + q[1] * s + q[2]
    cp = sp.Poly(char, s).all_coeffs()
    tp = sp.Poly(tgt, s).all_coeffs()
    eqs = tuple(sp.Eq(a, b) for a, b in zip(cp[1:], tp[1:]))
    sol = sp.solve(eqs, [Kp_s, Ki_s, Kd_s], dict=True)
    if not sol:
        raise ValueError("target: the pole-placement equations have no solution")
    return PolePlacementEquations(char, tgt, eqs, sol[0])


def polynomial_latex(expr: sp.Expr, var: sp.Symbol = s) -> str:
    """LaTeX of a polynomial in ``var`` with its terms in descending powers, coefficients grouped."""
    poly = sp.Poly(sp.expand(expr), var)
    parts = []
    for (k,), coef in sorted(poly.terms(), key=lambda t: -t[0][0]):
        c = sp.factor_terms(coef)
        ctex = sp.latex(c)
        if isinstance(c, sp.Add):
            ctex = rf"\left({ctex}\right)"
        power = "" if k == 0 else (sp.latex(var) if k == 1 else f"{sp.latex(var)}^{{{k}}}")
        if k and c.is_number and float(c) == 1.0:
            term = power
        elif not k:
            term = ctex
        else:
            term = f"{ctex}\\,{power}"
        parts.append(term)
    return " + ".join(parts).replace("+ -", "- ")


def pid_pole_placement(plant: object, poles: Sequence[complex]) -> PID:
    """The PID that gives the unity-feedback loop the three closed-loop ``poles``.

    The closed loop's characteristic polynomial
    ``s^3 + (a1 + b0 Kd) s^2 + (a0 + b0 Kp) s + b0 Ki`` is matched with
    ``prod(s - p)`` and solved symbolically (:func:`pid_pole_placement_equations`).
    """
    b0, a1, a0 = second_order_coefficients(plant)
    p = target_poles("poles", poles, 3)
    q = target_coefficients(p)
    vals = {sp.Symbol("b0"): b0, sp.Symbol("a1"): a1, sp.Symbol("a0"): a0,
            sp.Symbol("q2"): q[1], sp.Symbol("q1"): q[2], sp.Symbol("q0"): q[3]}
    g = {k: float(v.subs(vals)) for k, v in _generic_pid_solution().items()}
    return PID(g[Kp_s], g[Ki_s], g[Kd_s])


@lru_cache(maxsize=1)
def _generic_pid_solution() -> dict[sp.Symbol, sp.Expr]:
    """The pole-placement PID gains in terms of ``b0, a1, a0, q2, q1, q0`` (solved once)."""
    return pid_pole_placement_equations(sp.Symbol("b0"), sp.Symbol("a1"), sp.Symbol("a0"),
                                        sp.symbols("q2 q1 q0")).solution


def pid_pole_cancellation(plant: object, closed_loop_pole: float) -> PID:
    """The PID whose zeros cancel both plant poles, leaving a first-order loop.

    ``C(s) = Kd (s^2 + a1 s + a0)/s`` makes ``C G = b0 Kd / s`` and the closed
    loop ``lambda / (s + lambda)`` with ``lambda = b0 Kd``. ``closed_loop_pole``
    is ``lambda > 0`` (the closed-loop pole is at ``-lambda``).
    """
    b0, a1, a0 = second_order_coefficients(plant)
    lam = validators.positive("closed_loop_pole", closed_loop_pole)
    kd = lam / b0
    return PID(kd * a1, kd * a0, kd)


def design_poles(overshoot_pct: float, settling_time: float) -> tuple[complex, complex]:
    """The dominant pole pair for a percent overshoot and a 2 % settling time.

    ``zeta = -ln(OS) / sqrt(pi^2 + ln(OS)^2)``, ``sigma = 4 / t_s`` (the usual
    envelope estimate), ``omega_d = sigma sqrt(1 - zeta^2) / zeta``.
    """
    # This duplicates coursekit.design.specs.design_pole on purpose: calling it instead
    # changes the last bit of the result (-1.999999... against -2.0) and so chapter 12's
    # stored outputs; the arithmetic below is the one those outputs were computed with.
    os_ = validators.positive("overshoot_pct", overshoot_pct)
    if os_ >= 100.0:
        raise ValueError(f"overshoot_pct must be below 100, got {os_}")
    ts = validators.positive("settling_time", settling_time)
    lnos = math.log(os_ / 100.0)
    zeta = -lnos / math.sqrt(math.pi**2 + lnos**2)
    sigma = 4.0 / ts
    wd = sigma * math.sqrt(1.0 - zeta**2) / zeta
    return complex(-sigma, wd), complex(-sigma, -wd)
