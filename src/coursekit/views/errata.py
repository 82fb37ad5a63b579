"""The errata page ranked by consequence: what a differing claim changes, most first.

:func:`ranked_errata` evaluates the registry once (by default the course's,
:func:`coursekit.claimsets.registry.default_registry`) and sorts every claim whose
*computed* verdict is ``differs`` into the groups of :data:`GROUPS`, in this order:

``plant``
    causes ``model``, ``sign`` and ``method``: the plant's equations or the
    verdict on a design change;
``number``
    causes ``arithmetic`` and ``inconsistent-data``: a number changes, the
    method and the model stand;
``typo``
    cause ``typo``: what is printed is not what the surrounding work uses.

A differing claim without a cause (the prose still asserts another verdict, which
``python -m coursekit audit`` reports) goes first, into ``plant``, marked as such:
an unexplained difference is the one to look at first. Within a group, claims are
ordered by cause (in the order above), then in registry order (chapter order).

Each claim is one line of Markdown: source, the source's label, the quantity, and
the first sentence of the claim's note. :meth:`RankedErrata.section` gives one
group (the errata page puts each under its own heading); the object itself shows
all groups, as bold lines in place of headings.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

from coursekit.claims import ClaimResult, Registry
from coursekit.claimsets.registry import default_registry
from coursekit.views.tables import Markdown

__all__ = ["GROUPS", "ErrataGroup", "RankedErrata", "consequence_rank", "first_sentence",
           "ranked_errata"]


@dataclass(frozen=True)
class ErrataGroup:
    key: str
    heading: str
    causes: tuple[str, ...]
    what: str
    counted: str    # "12 claims <counted>"


#: The groups, most consequential first; every cause of the claims contract is in one.
GROUPS: tuple[ErrataGroup, ...] = (
    ErrataGroup("plant", "What changes the plant or the verdict on a design",
                ("model", "sign", "method"),
                "a model, a sign or a method that changes the plant's equations or whether a "
                "design meets its requirement", "change the plant or the verdict on a design"),
    ErrataGroup("number", "What changes a number", ("arithmetic", "inconsistent-data"),
                "an arithmetic slip or two numbers of the source that cannot both hold: a "
                "value changes, the method stands", "change a number"),
    ErrataGroup("typo", "Typos", ("typo",),
                "a printed symbol, digit or reference that the surrounding work does not use",
                "are typos"),
)

_CAUSE_ORDER = [c for g in GROUPS for c in g.causes]
_GROUP_KEYS = tuple(g.key for g in GROUPS)


def consequence_rank(cause: str | None) -> tuple[int, int]:
    """Sort key of a differing claim's cause: ``(group index, cause index)``; lower is
    more consequential. ``None`` (no cause assigned) ranks first."""
    if cause is None:
        return (0, -1)
    if cause not in _CAUSE_ORDER:
        raise ValueError(f"cause must be one of {tuple(_CAUSE_ORDER)} or None, got {cause!r}")
    group = next(i for i, g in enumerate(GROUPS) if cause in g.causes)
    return (group, _CAUSE_ORDER.index(cause))


# A sentence ends at . ! or ? after a letter, digit, %, ) or quote, before a capital:
# "Eq. (6)" and "Figs. 45-46" do not end one.
_SENTENCE_END = re.compile(r"(?<=[A-Za-z0-9%)'\]][.!?])\s+(?=[A-Z])")
_MARKDOWN_SPECIAL = re.compile(r"([\\`*_\[\]<>$\{\}|~#])")


def first_sentence(text: str) -> str:
    """The first sentence of ``text`` (all of it when it has one sentence)."""
    text = " ".join(str(text).split())
    return _SENTENCE_END.split(text, maxsplit=1)[0]


def _escape(text: str) -> str:
    return _MARKDOWN_SPECIAL.sub(r"\\\1", text)


class RankedErrata:
    """Differing claims sorted by consequence (see the module docstring)."""

    def __init__(self, results: Sequence[ClaimResult]) -> None:
        differing = [(i, r) for i, r in enumerate(results) if r.computed_verdict == "differs"]
        differing.sort(key=lambda ir: (consequence_rank(ir[1].claim.cause), ir[0]))
        self.results = [r for _, r in differing]

    def group(self, key: str) -> list[ClaimResult]:
        """The differing claims of group ``key`` (one of :data:`GROUPS`' keys), in order."""
        if key not in _GROUP_KEYS:
            raise ValueError(f"key must be one of {_GROUP_KEYS}, got {key!r}")
        index = _GROUP_KEYS.index(key)
        return [r for r in self.results if consequence_rank(r.claim.cause)[0] == index]

    def counts(self) -> dict[str, int]:
        return {key: len(self.group(key)) for key in _GROUP_KEYS}

    @staticmethod
    def line(result: ClaimResult) -> str:
        """One claim as a Markdown list item."""
        c = result.claim
        cause = c.cause or "cause not yet assigned"
        return (f"- **{_escape(c.source)}, {_escape(c.where)}**, {_escape(c.quantity)} "
                f"({cause}): {_escape(first_sentence(c.note))}")

    def section(self, key: str) -> Markdown:
        """One group as a Markdown list (or a sentence saying it is empty)."""
        rows = self.group(key)
        if not rows:
            return Markdown("No differing claim falls in this group.")
        return Markdown("\n".join(self.line(r) for r in rows))

    def summary(self) -> str:
        n = self.counts()
        parts = ", ".join(f"{n[g.key]} {g.counted}" for g in GROUPS)
        return f"{len(self.results)} claims differ: {parts}."

    def to_markdown(self) -> str:
        blocks = [self.summary()]
        for g in GROUPS:
            blocks += [f"**{g.heading}** ({g.what})", self.section(g.key).text]
        return "\n\n".join(blocks)

    def _repr_markdown_(self) -> str:
        return self.to_markdown()

    def __repr__(self) -> str:
        return self.to_markdown()


def ranked_errata(*, registry: Registry | None = None) -> RankedErrata:
    """Every claim whose recomputation differs, ranked by consequence (the errata page)."""
    reg = default_registry() if registry is None else registry
    return RankedErrata(reg.evaluate())
