"""Displayed formulas of chapter 8 (state space, pole placement and LQR).

Same contract as :mod:`coursekit.models.formulas` (which merges this module's tables into its own):

* ``FORMULAS``: name -> (displayed, derived), two functions returning SymPy objects; ``displayed``
  is what the page shows, ``derived`` an independent derivation it must equal symbolically;
* ``LATEX``: name -> function of the displayed object returning its LaTeX (optional; SymPy's
  ``latex`` otherwise);
* ``PAGES``: name -> (where it is shown, what the derivation is), for the claim
  ``course.formula.<name>`` (:mod:`coursekit.claimsets.course`).

This module must not import :mod:`coursekit.models.formulas`.
"""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

from coursekit.models import propeller as pm

#: The state-feedback gains on the propeller's angle and rate, ``u = -(k_1 theta + k_2 theta')``.
k_1, k_2 = sp.symbols("k_1 k_2", real=True)
#: The matrices of the Riccati equation as non-commuting symbols (their transposes are symbols too).
A, B, P, Q, R = sp.symbols("A B P Q R", commutative=False)
A_T, B_T = sp.symbols(r"A^{\top} B^{\top}", commutative=False)


# ----------------------------------------------------------------- the propeller's closed loop
def _displayed_state_feedback_polynomial() -> sp.Expr:
    """``s^2 + (c/J + K k_2/J) s + (m g L/J + K k_1/J)``, as the reader reads it."""
    J, c, K, m, g, L, s = pm.J, pm.c, pm.K, pm.m, pm.g, pm.L, pm.s
    return s**2 + (c / J + K * k_2 / J) * s + (m * g * L / J + K * k_1 / J)


def _derived_state_feedback_polynomial() -> sp.Expr:
    """``det(sI - A + B K)`` with the Jacobians of the propeller's equation of motion."""
    A_, B_, _, _ = pm.state_space(0)
    return sp.expand((pm.s * sp.eye(2) - A_ + B_ * sp.Matrix([[k_1, k_2]])).det())


def _latex_polynomial(expr: object) -> str:
    poly = sp.Poly(sp.expand(expr), pm.s)  # type: ignore[arg-type]
    terms = []
    for (k,), coeff in sorted(poly.terms(), key=lambda t: -t[0][0]):
        c = sp.factor_terms(coeff)
        body = "" if c == 1 and k else sp.latex(c)
        if isinstance(c, sp.Add):
            body = rf"\left({body}\right)"
        v = "" if k == 0 else ("s" if k == 1 else f"s^{{{k}}}")
        terms.append(rf"{body}\,{v}" if v and body else (body or v))
    return r"\det(sI - A + BK) = " + " + ".join(terms).replace("+ -", "- ")


# ----------------------------------------------------------------- the Riccati equation
def _displayed_continuous_riccati() -> sp.Eq:
    """``A'P + P A - P B R^-1 B'P + Q = 0``."""
    return sp.Eq(A_T * P + P * A - P * B * R**-1 * B_T * P + Q, 0)


def _derived_continuous_riccati() -> sp.Eq:
    """The cost of ``u = -K x`` is ``x0' P x0`` with ``(A - BK)'P + P(A - BK) + Q + K'RK = 0``
    (the Lyapunov equation of the closed loop); with the optimal ``K = R^-1 B'P`` (``P`` and
    ``R`` symmetric, so ``K' = P B R^-1``) it becomes the Riccati equation."""
    K = R**-1 * B_T * P
    K_T = P * B * R**-1
    lyapunov = (A_T - K_T * B_T) * P + P * (A - B * K) + Q + K_T * R * K
    return sp.Eq(sp.expand(lyapunov), 0)


FORMULAS: dict[str, tuple[Callable[[], object], Callable[[], object]]] = {
    "state_feedback_polynomial": (_displayed_state_feedback_polynomial, _derived_state_feedback_polynomial),
    "continuous_riccati": (_displayed_continuous_riccati, _derived_continuous_riccati),
}
LATEX: dict[str, Callable[[object], str]] = {
    "state_feedback_polynomial": _latex_polynomial,
}
PAGES: dict[str, tuple[str, str]] = {
    "state_feedback_polynomial": ("Chapter 8, eq-ss-char-poly",
                                  "det(sI - A + B K) with A and B the Jacobians of the propeller's equation "
                                  "of motion"),
    "continuous_riccati": ("Chapter 8, eq-ss-riccati",
                           "the closed loop's Lyapunov equation (A - BK)'P + P(A - BK) + Q + K'RK = 0 with "
                           "K = R^-1 B'P"),
}
