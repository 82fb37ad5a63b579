"""The sources' figures against their own code: one row per figure (issue 20, item 4).

:func:`figure_checks` lists :data:`coursekit.claimsets.source_figures.FIGURES` with
the computed verdict of every claim that checks each figure, read from the course's registry
(the same results as the chapters' audit tables). The errata page shows it.
"""

from __future__ import annotations

from coursekit.claims import Registry
from coursekit.claimsets.registry import default_registry
from coursekit.claimsets.source_figures import FIGURES
from coursekit.views.tables import Markdown

__all__ = ["figure_checks", "figure_verdicts"]

#: Longest quotation shown in the table's "the text says" column (the whole is in the source module).
QUOTE_CHARS = 140


def _short(text: str) -> str:
    return text if len(text) <= QUOTE_CHARS else text[: QUOTE_CHARS - 1].rstrip() + "…"


def figure_verdicts(*, registry: Registry | None = None) -> dict[str, dict[str, str]]:
    """For each figure (``"cintra2021 Fig. 20"``), its claims' computed verdicts by claim id."""
    reg = default_registry() if registry is None else registry
    ids = tuple({i: None for f in FIGURES for i in f.claim_ids})
    found = {r.claim.id: r.computed_verdict for r in reg.evaluate(prefix=ids) if r.claim.id in ids} if ids else {}
    out: dict[str, dict[str, str]] = {}
    for f in FIGURES:
        missing = [i for i in f.claim_ids if i not in found]
        if missing:
            raise KeyError(f"figure {f.source} {f.where}: no claim with id {missing[0]!r}")
        out[f"{f.source} {f.where}"] = {i: found[i] for i in f.claim_ids}
    return out


def figure_checks(*, registry: Registry | None = None) -> Markdown:
    """Every figure of both sources, as a list that reads on a narrow page: one item per figure with
    a command or a statement to check (what draws it, what the text says, each check's verdict),
    then one line for the figures with nothing to check."""
    verdicts = figure_verdicts(registry=registry)
    items, nothing = [], {}
    for f in FIGURES:
        checks = verdicts[f"{f.source} {f.where}"]
        if not checks:
            nothing.setdefault(f.source, []).append(f.where)
            continue
        drawn = f"{f.listing}, `{f.command}`" if f.command else f.listing
        said = f" The text: *{_short(f.text)}*" if f.text else ""
        shown = "; ".join(f"`{i}` {v}" for i, v in checks.items())
        items.append(f"- **{f.source} {f.where}**: {drawn}.{said} Checks: {shown}.")
    tail = "; ".join(f"{source} {', '.join(wheres)}" for source, wheres in nothing.items())
    return Markdown("\n".join(items) + f"\n\nDiagrams and photographs, with nothing to check: {tail}.")
