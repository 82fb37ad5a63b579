"""Displayed formulas, glued: what a chapter shows is the expression the package checks.

:func:`formula` gives the LaTeX of one of the course's formulas
(:mod:`coursekit.models.formulas`, each checked against its derivation by a claim
``course.formula.<name>``) as an IPython ``Math`` object, which ``glue`` stores and the
``{glue:math}`` directive displays. :func:`printed_formula` does the same for a formula a source
prints, from the published expression of its claim (``twip.eq62``), so the page shows what the
audit compares.
"""

from __future__ import annotations

from collections.abc import Mapping

import sympy as sp
from IPython.display import Math

from coursekit.claimsets.registry import default_registry
from coursekit.models import formulas

__all__ = ["formula", "printed_formula"]


def formula(name: str) -> Math:
    """The course's formula ``name`` (one of :data:`coursekit.models.formulas.FORMULAS`)."""
    return Math(formulas.latex(name))


def printed_formula(claim_id: str, lhs: str, rename: Mapping[str, str] | None = None) -> Math:
    """``lhs = <the published expression of claim_id>``, with its symbols renamed (``{"m": "m_p"}``)."""
    claim = default_registry().get(claim_id)
    if not isinstance(claim.published, str):
        raise ValueError(f"claim_id: {claim_id!r} publishes {claim.published!r}, not an expression")
    expr = sp.sympify(claim.published)
    subs = {sp.Symbol(k): sp.Symbol(v, positive=True) for k, v in (rename or {}).items()}
    if any(sp.Symbol(k) not in expr.free_symbols for k in (rename or {})):
        raise ValueError(f"rename: {sorted(rename or {})} are not all symbols of {claim.published!r}")
    return Math(f"{lhs} = {sp.latex(expr.subs(subs))}")
