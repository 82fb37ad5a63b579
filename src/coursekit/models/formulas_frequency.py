"""Displayed formulas of chapter 10's frequency-domain foundations (sensitivity functions, Bode's integral, the crossover window).

Same contract as :mod:`coursekit.models.formulas` (which merges this module's tables into its own):

* ``FORMULAS``: name -> (displayed, derived), two functions returning SymPy objects; ``displayed``
  is what the page shows, ``derived`` an independent derivation it must equal symbolically;
* ``LATEX``: name -> function of the displayed object returning its LaTeX (optional; SymPy's
  ``latex`` otherwise);
* ``PAGES``: name -> (where it is shown, what the derivation is), for the claim
  ``course.formula.<name>`` (:mod:`coursekit.claimsets.course`).

``four_sensitivities``
    ``S = 1/(1 + C G)``, ``T = C G/(1 + C G)``, ``PS = G/(1 + C G)``, ``CS = C/(1 + C G)``; derived by
    solving the loop's equations ``y = G (u + d)``, ``u = C (r - y - n)`` for the transfer functions
    from the reference, the load disturbance ``d`` and the sensor noise ``n``.
``bode_sensitivity_integral``
    ``int_0^inf ln|S(jw)| dw = pi sum Re p_k`` over the open loop's right-half-plane poles (relative
    degree >= 2). The check is on its right-hand side for a sample loop of relative degree 3 with two
    unstable poles, ``k/((s - p_1)(s - p_2)(s + q))``: ``int_0^inf ln|(jw - r)/(jw - r')| dw``
    is ``(pi/2)(|Re r| - |Re r'|)``, so the integral is ``pi/2`` times the sum of ``|Re|`` of the open
    loop's poles less that of the closed loop's (all in the left half-plane), and the second is read
    from the coefficient of ``s^2`` (Vieta), which ``k`` does not change because the relative degree is 3.

This module must not import :mod:`coursekit.models.formulas`.
"""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

C, G = sp.symbols("C G")
S_, T_, PS_, CS_ = sp.symbols("S T PS CS")
p_1, p_2, q, k = sp.symbols("p_1 p_2 q k", positive=True)
_s = sp.Symbol("s")


def _displayed_four_sensitivities() -> tuple[sp.Eq, ...]:
    L = C * G
    return (sp.Eq(S_, 1 / (1 + L)), sp.Eq(T_, L / (1 + L)), sp.Eq(PS_, G / (1 + L)), sp.Eq(CS_, C / (1 + L)))


def _derived_four_sensitivities() -> tuple[sp.Eq, ...]:
    r, d, n, y, u, e = sp.symbols("r d n y u e")
    sol = sp.solve([sp.Eq(y, G * (u + d)), sp.Eq(u, C * e), sp.Eq(e, r - y - n)], [y, u, e], dict=True)[0]
    S = sp.diff(sol[e], r)                  # reference -> error
    T = sp.diff(sol[y], r)                  # reference -> tilt (and -T: noise -> tilt)
    PS = sp.diff(sol[y], d)                 # load disturbance -> tilt
    CS = -sp.diff(sol[u], n)                # sensor noise -> command, sign aside
    return (sp.Eq(S_, S), sp.Eq(T_, T), sp.Eq(PS_, PS), sp.Eq(CS_, CS))


def _latex_four_sensitivities(eqs: tuple[sp.Eq, ...]) -> str:
    return r",\qquad ".join(sp.latex(e) for e in eqs)


def _displayed_bode_sensitivity_integral() -> sp.Expr:
    """``pi sum Re p_k`` on the sample loop's right-half-plane poles ``p_1``, ``p_2``."""
    return sp.pi * (p_1 + p_2)


def _derived_bode_sensitivity_integral() -> sp.Expr:
    open_den = sp.expand((_s - p_1) * (_s - p_2) * (_s + q))
    closed = sp.Poly(open_den + k, _s)                  # 1 + L = 0 with L = k / open_den
    # the closed loop's poles, all in the left half-plane: sum of |Re| = -(sum of roots) = a_2 / a_3
    closed_abs_re = closed.coeff_monomial(_s**2) / closed.coeff_monomial(_s**3)
    open_abs_re = p_1 + p_2 + q
    return sp.pi / 2 * (open_abs_re - closed_abs_re)


def _latex_bode_sensitivity_integral(rhs: sp.Expr) -> str:
    return (r"\int_0^\infty \ln\lvert S(j\omega)\rvert\,d\omega = \pi \sum_{\operatorname{Re} p_k > 0}"
            r" \operatorname{Re} p_k \qquad \left(\text{e.g. } " + sp.latex(rhs)
            + r" \text{ for } L = \frac{k}{(s - p_1)(s - p_2)(s + q)}\right)")


FORMULAS: dict[str, tuple[Callable[[], object], Callable[[], object]]] = {
    "four_sensitivities": (_displayed_four_sensitivities, _derived_four_sensitivities),
    "bode_sensitivity_integral": (_displayed_bode_sensitivity_integral, _derived_bode_sensitivity_integral),
}
LATEX: dict[str, Callable[[object], str]] = {
    "four_sensitivities": _latex_four_sensitivities,
    "bode_sensitivity_integral": _latex_bode_sensitivity_integral,
}
PAGES: dict[str, tuple[str, str]] = {
    "four_sensitivities": ("Chapter 10, sec-bal-sensitivity",
                           "solving y = G (u + d), u = C (r - y - n) for the reference, the load disturbance "
                           "and the sensor noise"),
    "bode_sensitivity_integral": ("Chapter 10, sec-bal-waterbed",
                                  "summing |Re| of the open loop's poles less the closed loop's (Vieta) for "
                                  "k/((s - p_1)(s - p_2)(s + q))"),
}
