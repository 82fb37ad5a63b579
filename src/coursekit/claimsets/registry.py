"""The course's registry: every chapter's claims, built once on first use.

:func:`default_registry` is what the chapters' audit tables, the errata page
(:mod:`coursekit.views.audit`) and ``python -m coursekit audit`` read. It sits
above the claims core (:mod:`coursekit.claims`), which knows nothing of the
chapters.
"""

from __future__ import annotations

from functools import lru_cache

from coursekit.claims import Registry
from coursekit.claimsets import all_claims

__all__ = ["default_registry"]


@lru_cache(maxsize=1)
def default_registry() -> Registry:
    """All of the course's claims, from every module in :mod:`coursekit.claimsets`."""
    return Registry(all_claims())
