"""Displayed formulas of chapter 10's frequency-domain foundations (sensitivity functions, Bode's integral, the crossover window).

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

FORMULAS: dict[str, tuple[Callable[[], object], Callable[[], object]]] = {}
LATEX: dict[str, Callable[[object], str]] = {}
PAGES: dict[str, tuple[str, str]] = {}
