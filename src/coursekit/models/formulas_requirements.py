"""Displayed formulas of chapter 5's worked design from requirements.

Same contract as :mod:`coursekit.models.formulas` (which merges this module's tables into its own):

* ``FORMULAS``: name -> (displayed, derived), two functions returning SymPy objects; ``displayed``
  is what the page shows, ``derived`` an independent derivation it must equal symbolically;
* ``LATEX``: name -> function of the displayed object returning its LaTeX (optional; SymPy's
  ``latex`` otherwise);
* ``PAGES``: name -> (where it is shown, what the derivation is), for the claim
  ``course.formula.<name>`` (:mod:`coursekit.claimsets.course`).

``double_zero_location``
    ``z = sigma_d + omega_d / tan(theta_z / 2)``: where a double zero ``(s + z)^2`` must sit so that
    each of its two zeros adds half of the angle ``theta_z`` at ``P_d = -sigma_d + j omega_d``;
    derived by solving ``tan(theta_z / 2) = omega_d / (z - sigma_d)`` (the angle of the vector from
    ``-z`` to ``P_d``) for ``z``.

This module must not import :mod:`coursekit.models.formulas`.
"""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

z, sigma_d, omega_d, theta_z = sp.symbols("z sigma_d omega_d theta_z", positive=True)


def _displayed_double_zero_location() -> sp.Eq:
    return sp.Eq(z, sigma_d + omega_d / sp.tan(theta_z / 2))


def _derived_double_zero_location() -> sp.Eq:
    (solution,) = sp.solve(sp.Eq(sp.tan(theta_z / 2), omega_d / (z - sigma_d)), z)
    return sp.Eq(z, solution)


FORMULAS: dict[str, tuple[Callable[[], object], Callable[[], object]]] = {
    "double_zero_location": (_displayed_double_zero_location, _derived_double_zero_location),
}
LATEX: dict[str, Callable[[object], str]] = {}
PAGES: dict[str, tuple[str, str]] = {
    "double_zero_location": ("Chapter 5, eq-rl-double-zero",
                             "solving tan(theta_z/2) = omega_d/(z - sigma_d) for z"),
}
