"""Displayed formulas of chapter 9 (estimating the tilt: observers, the complementary and Kalman filters).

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

s = sp.Symbol("s")
z = sp.Symbol("z")
tau, T = sp.symbols("tau T", positive=True)
alpha = sp.Symbol("alpha", positive=True)
sigma_a, sigma_g = sp.symbols("sigma_a sigma_g", positive=True)
tau_K = sp.Symbol("tau_K", positive=True)
a = sp.Symbol("a", positive=True)
chi0, dC0 = sp.symbols("chi_0 d_C0")


def _displayed_complementary_split() -> tuple[sp.Expr, sp.Expr]:
    return 1 / (tau * s + 1), tau * s / (tau * s + 1)


def _derived_complementary_split() -> tuple[sp.Expr, sp.Expr]:
    # the gyro's angle is the rate's integral 1/s; what the filter passes of it is tau/(tau s + 1),
    # so of the angle it passes s * tau/(tau s + 1); the accelerometer's path is what is left of one
    low = 1 / (tau * s + 1)
    return low, sp.cancel(s * (tau / (tau * s + 1)))


def _displayed_complementary_alpha() -> sp.Eq:
    return sp.Eq(alpha, tau / (tau + T))


def _derived_complementary_alpha() -> sp.Eq:
    # backward Euler s -> (1 - 1/z)/T in F = 1/(tau s + 1); the firmware's accelerometer path is
    # (1 - alpha)/(1 - alpha/z): match the pole
    F = sp.cancel((1 / (tau * s + 1)).subs(s, (1 - 1 / z) / T))
    den = sp.Poly(sp.denom(F), z)
    root = sp.solve(den.as_expr(), z)[0]
    return sp.Eq(alpha, sp.simplify(root))


def _displayed_kalman_tau() -> sp.Eq:
    return sp.Eq(tau_K, sigma_a / sigma_g)


def _derived_kalman_tau() -> sp.Eq:
    # scalar DARE of theta_k = theta_{k-1} + T w_k: P^2 = q (P + r), q = (T sigma_g)^2, r = sigma_a^2;
    # L = P/(P + r), alpha = 1 - L, tau = alpha T/(1 - alpha) = T r / P; its limit as T -> 0
    q, r = (T * sigma_g) ** 2, sigma_a**2
    P = (q + sp.sqrt(q**2 + 4 * q * r)) / 2
    return sp.Eq(tau_K, sp.limit(T * r / P, T, 0))


def _displayed_tilt_loop_constant_term() -> sp.Eq:
    return sp.Eq(chi0, -a * dC0)


def _derived_tilt_loop_constant_term() -> sp.Eq:
    # chi = d_G d_C + n_G n_C with G = b s/(s^2 - a) and any controller n_C/d_C (degree 3 here), at s = 0
    b = sp.Symbol("b")
    nC = sum(sp.Symbol(f"n{k}") * s**k for k in range(4))
    dC = sum(sp.Symbol(f"d{k}") * s**k for k in range(4))
    chi = (s**2 - a) * dC + b * s * nC
    return sp.Eq(chi0, sp.expand(chi.subs(s, 0)).subs(sp.Symbol("d0"), dC0))


FORMULAS: dict[str, tuple[Callable[[], object], Callable[[], object]]] = {
    "complementary_split": (_displayed_complementary_split, _derived_complementary_split),
    "complementary_alpha": (_displayed_complementary_alpha, _derived_complementary_alpha),
    "kalman_tau": (_displayed_kalman_tau, _derived_kalman_tau),
    "tilt_loop_constant_term": (_displayed_tilt_loop_constant_term, _derived_tilt_loop_constant_term),
}


def _split_latex(f: object) -> str:
    low, high = f  # type: ignore[misc]
    return (rf"F(s) = {sp.latex(low)}, \qquad 1 - F(s) = {sp.latex(high)}, \qquad "
            r"F(s) + \bigl(1 - F(s)\bigr) = 1")


LATEX: dict[str, Callable[[object], str]] = {
    "complementary_split": _split_latex,
    "complementary_alpha": lambda f: sp.latex(f),
    "kalman_tau": lambda f: sp.latex(f) + r"\quad (T \to 0)",
    "tilt_loop_constant_term": lambda f: r"\chi(0) = d_G(0)\,d_C(0) + n_G(0)\,n_C(0) = -a\,d_C(0)",
}
PAGES: dict[str, tuple[str, str]] = {
    "complementary_split": ("Chapter 9, sec-est-split",
                            "the gyro's integral 1/s times tau/(tau s + 1), with F = 1/(tau s + 1)"),
    "complementary_alpha": ("Chapter 9, sec-est-split",
                            "the backward-Euler image of F(s), its pole matched to the firmware's weight"),
    "kalman_tau": ("Chapter 9, sec-est-kalman",
                   "the scalar discrete Riccati equation of the tilt, tau = T r / P, in the limit T -> 0"),
    "tilt_loop_constant_term": ("Chapter 9, sec-est-parity",
                                "d_G d_C + n_G n_C at s = 0 with G = b s/(s^2 - a) and a general controller"),
}
