"""The formulas the course displays in its prose, as SymPy, each with the derivation it must equal.

A chapter does not type a displayed formula: it glues the LaTeX of one of these
(:func:`latex`), so the page shows the expression the package holds. Each formula is written
in the form a reader reads (:func:`displayed`) and is checked against an independent
derivation (:func:`derived`) by a claim of the course's own source
(:mod:`coursekit.claimsets.course`):

``chassis_rectangle``
    ``J_p = m_p (L^2 + H^2)/12``; derived by integrating ``(u^2 + v^2) dm`` over the plate
    (:func:`coursekit.models.inertia.rectangle_inertia`).
``propeller_torque_balance``
    ``J theta'' + c theta' + m g L theta = K V``; derived as the first Taylor term of the
    nonlinear equation of motion about ``theta = 0`` (:func:`coursekit.models.propeller.linearize`).
``propeller_matching``
    ``J = m g L / omega_n^2`` and ``c = 2 zeta omega_n J``; derived by matching the transfer
    function with the standard second-order form coefficient by coefficient.
``damping_from_overshoot``
    ``zeta = -ln(OS/100) / sqrt(pi^2 + ln^2(OS/100))``; derived by solving
    ``OS/100 = exp(-pi zeta / sqrt(1 - zeta^2))`` for ``zeta``.
``pid_characteristic_polynomial``
    ``(1 + b K_d) s^2 + b K_p s + (b K_i - a)``; derived as the numerator of
    ``1 + C(s) G(s)`` for ``C = K_p + K_i/s + K_d s`` and ``G = b s/(s^2 - a)``, once the factor ``s``
    that the integrator and the plant's zero share is divided out.
``fast_sampled_pole``
    ``1 + b K_d / z = 0``, so ``z -> -b K_d`` as ``T -> 0``; derived by solving the fast part of
    the sampled loop for ``z``.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import lru_cache

import sympy as sp

from coursekit.models import (
    formulas_estimation,
    formulas_firmware,
    formulas_frequency,
    formulas_identification,
    formulas_requirements,
    formulas_statespace,
    inertia,
)
from coursekit.models import propeller as pm

__all__ = ["FORMULAS", "agrees", "derived", "displayed", "latex"]

m_p, L, H = sp.symbols("m_p L H", positive=True)
J_p = sp.Symbol("J_p", positive=True)
OS = sp.Symbol("OS", positive=True)
zeta = sp.Symbol("zeta", positive=True)
b, a = sp.symbols("b a", real=True)
K_p, K_i, K_d = sp.symbols("K_p K_i K_d", real=True)
s, z = sp.symbols("s z")


# -------------------------------------------------------------------- as the reader reads them
def _displayed_chassis_rectangle() -> sp.Eq:
    return sp.Eq(J_p, m_p * (L**2 + H**2) / 12)


def _displayed_propeller_torque_balance() -> sp.Eq:
    th = pm.theta
    return sp.Eq(pm.J * th.diff(pm.t, 2) + pm.c * th.diff(pm.t) + pm.m * pm.g * pm.L * th, pm.K * pm.V)


def _displayed_propeller_matching() -> tuple[sp.Eq, sp.Eq]:
    return (sp.Eq(pm.J, pm.m * pm.g * pm.L / pm.omega_n**2), sp.Eq(pm.c, 2 * pm.zeta * pm.omega_n * pm.J))


def _displayed_damping_from_overshoot() -> sp.Eq:
    r = OS / 100
    return sp.Eq(zeta, -sp.log(r) / sp.sqrt(sp.pi**2 + sp.log(r) ** 2))


def _displayed_pid_characteristic_polynomial() -> sp.Expr:
    return (1 + b * K_d) * s**2 + b * K_p * s + (b * K_i - a)


def _displayed_fast_sampled_pole() -> tuple[sp.Eq, sp.Expr]:
    return sp.Eq(1 + b * K_d / z, 0), -b * K_d


# -------------------------------------------------------------------- derived independently
def _derived_chassis_rectangle() -> sp.Eq:
    return sp.Eq(J_p, inertia.rectangle_inertia().subs({inertia.m: m_p, inertia.L: L, inertia.H: H}))


def _derived_propeller_torque_balance() -> sp.Eq:
    eq = pm.linearize(0)
    back = {pm.dtheta: pm.theta, pm.dV: pm.V}
    return sp.Eq(eq.lhs.subs(back).doit(), eq.rhs.subs(back))


def _derived_propeller_matching() -> tuple[sp.Eq, sp.Eq]:
    sol = pm.standard_form_matching()
    return (sp.Eq(pm.J, sol[pm.J]), sp.Eq(pm.c, sp.simplify(sol[pm.c] / sol[pm.J]) * pm.J))


def _derived_damping_from_overshoot() -> sp.Eq:
    solutions = sp.solve(sp.Eq(OS / 100, sp.exp(-sp.pi * zeta / sp.sqrt(1 - zeta**2))), zeta)
    if len(solutions) != 1:
        raise ValueError(f"expected one damping ratio for an overshoot, got {solutions}")
    return sp.Eq(zeta, solutions[0])


def _derived_pid_characteristic_polynomial() -> sp.Expr:
    # C = (K_d s^2 + K_p s + K_i)/s and G = b s/(s^2 - a), multiplied without cancelling, as a
    # block diagram connects them: the characteristic polynomial is den_C den_G + num_C num_G
    num_c, den_c = K_d * s**2 + K_p * s + K_i, s
    num_g, den_g = b * s, s**2 - a
    char = sp.expand(den_c * den_g + num_c * num_g)
    quotient, remainder = sp.div(char, s, s)                  # the shared factor s
    if remainder != 0:
        raise ValueError("the numerator of 1 + C G should have the factor s")
    return sp.expand(quotient)


def _derived_fast_sampled_pole() -> tuple[sp.Eq, sp.Expr]:
    # at high frequency the held plant b s/(s^2 - a) ~ b/s is b T/(z - 1), the derivative term is
    # (K_d/T)(z - 1)/z: their product is b K_d / z, whatever T is
    T = sp.Symbol("T", positive=True)
    loop = (b * T / (z - 1)) * (K_d / T) * (z - 1) / z
    equation = sp.Eq(sp.simplify(1 + loop), 0)
    (pole,) = sp.solve(equation, z)
    return equation, pole


#: name -> (displayed, derived)
FORMULAS: dict[str, tuple[Callable[[], object], Callable[[], object]]] = {
    "chassis_rectangle": (_displayed_chassis_rectangle, _derived_chassis_rectangle),
    "propeller_torque_balance": (_displayed_propeller_torque_balance, _derived_propeller_torque_balance),
    "propeller_matching": (_displayed_propeller_matching, _derived_propeller_matching),
    "damping_from_overshoot": (_displayed_damping_from_overshoot, _derived_damping_from_overshoot),
    "pid_characteristic_polynomial": (_displayed_pid_characteristic_polynomial,
                                      _derived_pid_characteristic_polynomial),
    "fast_sampled_pole": (_displayed_fast_sampled_pole, _derived_fast_sampled_pole),
}
#: The chapters' own formula modules (each: FORMULAS, LATEX, PAGES); merged here.
TOPICS = (formulas_identification, formulas_requirements, formulas_firmware, formulas_statespace,
          formulas_estimation, formulas_frequency)
_TOPIC_LATEX: dict[str, Callable[[object], str]] = {}
for _topic in TOPICS:
    if set(_topic.FORMULAS) & set(FORMULAS):
        raise ValueError(f"{_topic.__name__}: formula names {sorted(set(_topic.FORMULAS) & set(FORMULAS))} "
                         "are taken")
    FORMULAS.update(_topic.FORMULAS)
    _TOPIC_LATEX.update(_topic.LATEX)


def _lookup(name: str) -> tuple[Callable[[], object], Callable[[], object]]:
    try:
        return FORMULAS[name]
    except KeyError:
        raise ValueError(f"name must be one of {sorted(FORMULAS)}, got {name!r}") from None


def displayed(name: str) -> object:
    """The formula ``name`` as the chapter displays it (an equation, an expression or a tuple of them)."""
    return _lookup(name)[0]()


@lru_cache(maxsize=None)
def derived(name: str) -> object:
    """The formula ``name`` derived independently (see the module doc)."""
    return _lookup(name)[1]()


def _same(x: object, y: object) -> bool:
    if isinstance(x, tuple) and isinstance(y, tuple):
        return len(x) == len(y) and all(_same(p, q) for p, q in zip(x, y))
    if isinstance(x, sp.Eq) and isinstance(y, sp.Eq):
        return sp.simplify((x.lhs - x.rhs) - (y.lhs - y.rhs)) == 0 and sp.simplify(x.lhs - y.lhs) == 0
    if isinstance(x, sp.Basic) and isinstance(y, sp.Basic):
        return sp.simplify(sp.expand(x - y)) == 0
    return False


def agrees(name: str) -> bool:
    """Whether the displayed formula ``name`` equals its derivation (symbolically)."""
    return _same(displayed(name), derived(name))


# -------------------------------------------------------------------- LaTeX, in the reader's order
def _poly_latex(expr: sp.Expr, var: sp.Symbol) -> str:
    terms = []
    for power, coeff in sorted(sp.Poly(expr, var).as_dict().items(), reverse=True):
        (k,) = power
        c = sp.factor_terms(coeff)
        body = sp.latex(c, order="none")
        if isinstance(c, sp.Add):
            body = rf"\left({body}\right)"
        v = "" if k == 0 else (sp.latex(var) if k == 1 else f"{sp.latex(var)}^{{{k}}}")
        terms.append(rf"{body}\,{v}" if v else body)
    return " + ".join(terms).replace("+ -", "- ")


def latex(name: str) -> str:
    """LaTeX of the displayed formula ``name``, printed by SymPy from :func:`displayed` (so the page
    shows the expression the claim checks; SymPy chooses the order of factors)."""
    f = displayed(name)
    if name in _TOPIC_LATEX:
        return _TOPIC_LATEX[name](f)
    if name == "propeller_torque_balance":
        return pm.latex(f)
    if name == "propeller_matching":
        return r", \qquad ".join(pm.latex(e) for e in f)
    if name == "pid_characteristic_polynomial":
        return _poly_latex(f, s)
    if name == "fast_sampled_pole":
        equation, pole = f
        return (sp.latex(equation) + r" \quad\Longrightarrow\quad z \to " + sp.latex(pole)
                + r" \quad (T \to 0)")
    return sp.latex(f, ln_notation=True)
