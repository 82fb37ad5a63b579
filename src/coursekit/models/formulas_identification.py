"""Displayed formulas of chapter 1's identification lab (swing test, logarithmic decrement).

Same contract as :mod:`coursekit.models.formulas` (which merges this module's tables into its own):

* ``FORMULAS``: name -> (displayed, derived), two functions returning SymPy objects; ``displayed``
  is what the page shows, ``derived`` an independent derivation it must equal symbolically;
* ``LATEX``: name -> function of the displayed object returning its LaTeX (optional; SymPy's
  ``latex`` otherwise);
* ``PAGES``: name -> (where it is shown, what the derivation is), for the claim
  ``course.formula.<name>`` (:mod:`coursekit.claimsets.course`).

``damping_from_decrement``
    ``zeta = delta / sqrt(4 pi^2 + delta^2)``; derived by taking the logarithm of the ratio of a
    damped oscillation ``A e^(-zeta omega_n t) cos(omega_d t + phi)`` one damped period apart
    (``delta = 2 pi zeta / sqrt(1 - zeta^2)``) and solving it for ``zeta``.
``swing_period_inertia``
    ``J_p = m_p g l T_0^2 / (4 pi^2) - m_p l^2``; derived from the Lagrangian of the chassis hung by
    its axle (kinetic energy ``(J_p + m_p l^2) theta'^2 / 2``, potential ``-m_p g l cos theta``),
    its equation of motion's first Taylor term about ``theta = 0``, and ``T_0 = 2 pi / omega``.

This module must not import :mod:`coursekit.models.formulas`.
"""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

zeta, delta = sp.symbols("zeta delta", positive=True)
omega_n, A, t, phi = sp.symbols("omega_n A t phi", positive=True)
J_p, m_p, g, l, T_0 = sp.symbols("J_p m_p g l T_0", positive=True)


def _displayed_damping_from_decrement() -> sp.Eq:
    return sp.Eq(zeta, delta / sp.sqrt(4 * sp.pi**2 + delta**2))


def _derived_damping_from_decrement() -> sp.Eq:
    z = sp.Symbol("z", positive=True)
    omega_d = omega_n * sp.sqrt(1 - z**2)
    x = lambda time: A * sp.exp(-z * omega_n * time) * sp.cos(omega_d * time + phi)  # noqa: E731
    period = 2 * sp.pi / omega_d
    ratio = sp.simplify(x(t) / x(t + period))          # the cosine repeats; the envelope does not
    if ratio.has(sp.cos) or ratio.has(t):
        raise ValueError(f"the ratio of peaks one period apart should be a constant, got {ratio}")
    decrement = sp.simplify(sp.expand_log(sp.log(ratio), force=True))
    solutions = [s for s in sp.solve(sp.Eq(delta, decrement), z) if s.is_positive is not False]
    if len(solutions) != 1:
        raise ValueError(f"expected one damping ratio for a decrement, got {solutions}")
    return sp.Eq(zeta, solutions[0])


def _displayed_swing_period_inertia() -> sp.Eq:
    return sp.Eq(J_p, m_p * g * l * T_0**2 / (4 * sp.pi**2) - m_p * l**2)


def _derived_swing_period_inertia() -> sp.Eq:
    time = sp.Symbol("t", real=True)
    th = sp.Function("theta")(time)
    lagrangian = (J_p + m_p * l**2) * th.diff(time) ** 2 / 2 + m_p * g * l * sp.cos(th)
    eom = sp.diff(lagrangian.diff(th.diff(time)), time) - lagrangian.diff(th)
    e = sp.Symbol("e")
    linear = sp.series(eom.subs(th, e * th), e, 0, 2).removeO().subs(e, 1).doit()
    acc, angle = th.diff(time, 2), th
    stiffness = sp.expand(linear).coeff(angle)
    inertia = sp.expand(linear).coeff(acc)
    omega = sp.sqrt(stiffness / inertia)
    (solution,) = sp.solve(sp.Eq(T_0, 2 * sp.pi / omega), J_p)
    return sp.Eq(J_p, sp.expand(solution))


FORMULAS: dict[str, tuple[Callable[[], object], Callable[[], object]]] = {
    "damping_from_decrement": (_displayed_damping_from_decrement, _derived_damping_from_decrement),
    "swing_period_inertia": (_displayed_swing_period_inertia, _derived_swing_period_inertia),
}
LATEX: dict[str, Callable[[object], str]] = {}
PAGES: dict[str, tuple[str, str]] = {
    "damping_from_decrement": ("Chapter 1, eq-id-decrement",
                               "the logarithm of a damped oscillation's ratio one damped period apart, "
                               "solved for zeta"),
    "swing_period_inertia": ("Chapter 1, eq-id-swing",
                             "the Lagrangian of the chassis hung by its axle, its small-angle equation and "
                             "T_0 = 2 pi / omega, solved for J_p"),
}
