"""The audit spine: every number the course takes from a source, recomputed.

The claims core holds the claim and tolerance types and the verdict logic
(:mod:`coursekit.claims.core`) and the :class:`Registry`
(:mod:`coursekit.claims.registry`); import them from here::

    from coursekit.claims import Claim, Tolerance

It imports nothing else of :mod:`coursekit` (an import-linter contract in
``pyproject.toml`` and ``tests/test_architecture.py`` enforce it). Everything
that knows about the course sits above it: each chapter's claims in
:mod:`coursekit.claimsets` (and the course's registry,
:func:`coursekit.claimsets.registry.default_registry`), the audit tables and
the errata page in :mod:`coursekit.views.audit`, the ``python -m coursekit
audit`` command in :mod:`coursekit.__main__`.
"""

from __future__ import annotations

from coursekit.claims.core import (
    CAUSES,
    FIELDS,
    SOURCES,
    VERDICTS,
    Cause,
    Claim,
    ClaimResult,
    Tolerance,
    Verdict,
    register_source,
    registered_sources,
    to_jsonable,
    values_agree,
)
from coursekit.claims.registry import Registry

__all__ = [
    "CAUSES",
    "FIELDS",
    "SOURCES",
    "VERDICTS",
    "Cause",
    "Claim",
    "ClaimResult",
    "Registry",
    "Tolerance",
    "Verdict",
    "register_source",
    "registered_sources",
    "to_jsonable",
    "values_agree",
]
