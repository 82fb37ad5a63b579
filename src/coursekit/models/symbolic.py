"""Helpers for checking printed equations against derived ones, exactly.

Two equations are *equivalent* when one is a nonzero constant multiple of the
other after moving everything to one side: ``lhs1 - rhs1 = k (lhs2 - rhs2)``
with ``k`` free of the unknowns (time, state functions, forces). That is how a
printed equation that was merely rearranged or scaled is recognised, without
ever comparing by eye; a wrong sign or a missing term makes the ratio depend on
the unknowns (or the difference fail to vanish) and the check fails.
"""

from __future__ import annotations

from collections.abc import Iterable

import sympy as sp

__all__ = ["equivalent", "laplace_of_equation", "residual", "scale_factor"]


def _pythagoras(expr: sp.Expr) -> sp.Expr:
    """Replace every ``sin(u)**2`` by ``1 - cos(u)**2`` and expand: a normal form
    under which trigonometric polynomials that are equal compare equal."""
    expr = sp.expand(expr)
    subs = {sp.sin(a.args[0]) ** 2: 1 - sp.cos(a.args[0]) ** 2 for a in expr.atoms(sp.sin)}
    if not subs:
        return expr
    # higher even powers reduce too, because expand() after subs repeats the rule
    for _ in range(4):
        new = sp.expand(expr.subs(subs))
        if new == expr:
            break
        expr = new
    return expr


def residual(eq: sp.Eq | sp.Expr) -> sp.Expr:
    """``lhs - rhs`` of an equation (an expression is returned unchanged), in the
    normal form of :func:`_pythagoras`."""
    if isinstance(eq, sp.Equality):
        return _pythagoras(eq.lhs - eq.rhs)
    return _pythagoras(eq)


def scale_factor(a: sp.Eq | sp.Expr, b: sp.Eq | sp.Expr,
                 unknowns: Iterable[sp.Basic]) -> sp.Expr | None:
    """The constant ``k`` with ``residual(a) == k * residual(b)``, or ``None``.

    ``unknowns`` are the symbols and functions that ``k`` must not depend on.
    """
    ra, rb = residual(a), residual(b)
    if ra == 0 or rb == 0:
        return sp.Integer(1) if ra == rb else None
    # quick exact paths: the same residual, or the same with sides swapped
    if sp.expand(ra - rb) == 0:
        return sp.Integer(1)
    if sp.expand(ra + rb) == 0:
        return sp.Integer(-1)
    unknown_set = tuple(unknowns)
    k = sp.cancel(ra / rb)
    if k.has(*unknown_set) or k == 0:
        return None
    if sp.expand(sp.cancel(ra - k * rb)) != 0:
        return None
    return k


def equivalent(a: sp.Eq | sp.Expr, b: sp.Eq | sp.Expr, unknowns: Iterable[sp.Basic]) -> bool:
    """Whether two equations say the same thing (see the module docstring)."""
    return scale_factor(a, b, unknowns) is not None


def laplace_of_equation(eq: sp.Eq, t: sp.Symbol, s: sp.Symbol,
                        functions: dict[sp.Function, sp.Symbol]) -> sp.Eq:
    """Laplace transform of a linear ODE with zero initial conditions.

    ``functions`` maps each time function ``f(t)`` to the symbol of its
    transform ``F``. Uses :func:`sympy.laplace_transform` on every term and then
    sets the initial values ``f(0)``, ``f'(0)`` to zero.
    """
    sides = []
    for side in (eq.lhs, eq.rhs):
        transformed = sp.laplace_transform(sp.expand(side), t, s, noconds=True)
        for f, F in functions.items():
            transformed = transformed.subs(sp.LaplaceTransform(f, t, s), F)
        sides.append(transformed)
    out = sp.Eq(*sides)
    zero_ics = {}
    for f in functions:
        zero_ics[f.subs(t, 0)] = 0
        for order in (1, 2, 3):
            zero_ics[sp.Subs(sp.Derivative(f, (t, order)), t, 0)] = 0
            zero_ics[f.diff(t, order).subs(t, 0)] = 0
    out = sp.Eq(sp.expand(out.lhs.subs(zero_ics)), sp.expand(out.rhs.subs(zero_ics)))
    leftovers = [a for a in out.atoms(sp.LaplaceTransform)]
    if leftovers:
        raise ValueError(f"equation has terms that are not linear in the known functions: {leftovers}")
    return out
