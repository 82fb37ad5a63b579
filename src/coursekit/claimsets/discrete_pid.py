"""Claims of the discrete_pid chapter(s) (being written)."""

from __future__ import annotations

from coursekit.claims import Claim


def claims() -> list[Claim]:
    return []
