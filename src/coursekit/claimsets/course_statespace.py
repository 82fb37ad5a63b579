"""The course's own statements (source ``course2026``) of chapter 8 (state space, pole placement and LQR).

Same contract as :mod:`coursekit.claimsets.course`: each number, word or law the chapter states
about a result is a claim recomputed independently of the code that produced what the page shows.
"""

from __future__ import annotations

from coursekit.claims import Claim

_COURSE = "course2026"


def claims() -> list[Claim]:
    return []
