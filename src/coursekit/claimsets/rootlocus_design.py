"""Claims of the rootlocus_design chapter(s) (being written)."""

from __future__ import annotations

from coursekit.claims import Claim


def claims() -> list[Claim]:
    return []
