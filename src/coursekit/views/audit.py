"""Audit tables: evaluated claims as text (what nbval compares) and HTML (the book).

Each chapter ends with ``audit_table(prefix=...)`` of its own claims; the errata
page shows :func:`errata` (every claim whose recomputation differs from the
published value) and :func:`source_summaries`; ``python -m coursekit audit``
prints :meth:`AuditTable.to_text`. All of them read the one course registry,
:func:`coursekit.claimsets.registry.default_registry`, unless given another.
"""

from __future__ import annotations

import html
from collections.abc import Sequence

from coursekit.claims import SOURCES, VERDICTS, ClaimResult, Registry
from coursekit.claimsets.registry import default_registry
from coursekit.views.tables import format_value

__all__ = ["AuditTable", "audit_table", "errata", "source_summaries"]

_COLUMNS = ("id", "where", "quantity", "published", "recomputed", "unit", "verdict", "cause")

#: What each column holds, shown above every audit table's rows.
COLUMN_LEGEND = (
    "Each row is one statement of a source (or of the course). published: the value as the source "
    "prints it; recomputed: the course's own computation of it; a list names each of its values "
    "(a set of poles or roots is listed as it is), and a bound or a check shows the limit it was "
    "held to. verdict: reproduced (the two agree within the tolerance), differs (the cause and the "
    "note say why) or not-checkable (the source gives nothing to recompute it from)."
)

#: What a row's computed verdict can be: a contract verdict, or "error" when the
#: recomputation raised.
_COMPUTED_VERDICTS = (*VERDICTS, "error")


class AuditTable:
    """Evaluated claims, shown as text (plain repr) and HTML (in the book).

    The HTML is a collapsed ``<details class="audit-dropdown">`` whose summary line
    counts the verdicts (:meth:`dropdown_title`), around the table itself; with
    ``dropdown=False`` (the errata page, where the table is the content) only the table.
    """

    def __init__(self, results: Sequence[ClaimResult], *, dropdown: bool = True) -> None:
        self.results = list(results)
        self.dropdown = dropdown

    @property
    def all_agree(self) -> bool:
        return all(r.agrees for r in self.results)

    @property
    def disagreements(self) -> list[ClaimResult]:
        return [r for r in self.results if not r.agrees]

    def counts(self) -> dict[str, int]:
        out = {v: 0 for v in _COMPUTED_VERDICTS}
        for r in self.results:
            out[r.computed_verdict] += 1
        return {k: v for k, v in out.items() if v or k != "error"}

    def rows(self) -> list[dict[str, str]]:
        rows = []
        for r in self.results:
            c = r.claim
            verdict = r.computed_verdict if r.agrees else f"{r.computed_verdict} (asserted {c.verdict})"
            rows.append({
                "id": c.id,
                "where": f"{c.source} {c.where}",
                "quantity": c.quantity,
                "published": format_value(c.published, digits=6, labels=c.labels),
                "recomputed": format_value(r.recomputed, labels=c.labels),
                "unit": c.unit,
                "verdict": verdict,
                "cause": c.cause or "",
                "note": c.note if r.error is None else f"{c.note} [recompute failed: {r.error}]",
            })
        return rows

    def summary(self) -> str:
        counts = ", ".join(f"{n} {v}" for v, n in self.counts().items())
        state = "all verdicts agree with the text" if self.all_agree else (
            f"{len(self.disagreements)} verdict(s) DISAGREE with the text")
        return f"{len(self.results)} claims: {counts}; {state}"

    def to_text(self, columns: Sequence[str] = _COLUMNS, max_width: int = 40) -> str:
        rows = self.rows()

        def cut(s: str) -> str:
            return s if len(s) <= max_width else s[: max_width - 1] + "…"

        cells = [[row[c] if c == "id" else cut(row[c]) for c in columns] for row in rows]
        widths = [max([len(h)] + [len(r[i]) for r in cells]) for i, h in enumerate(columns)]
        line = lambda vals: "  ".join(v.ljust(w) for v, w in zip(vals, widths)).rstrip()  # noqa: E731
        out = [line(list(columns)), line(["-" * w for w in widths])]
        out += [line(r) for r in cells]
        out.append("")
        out.append(self.summary())
        return "\n".join(out)

    def __repr__(self) -> str:
        return self.to_text()

    def _repr_html_(self) -> str:
        head = "".join(f"<th>{html.escape(h)}</th>" for h in (*_COLUMNS, "note"))
        body = []
        for row, r in zip(self.rows(), self.results):
            cls = f"verdict-{r.computed_verdict}" + ("" if r.agrees else " verdict-disagrees")
            tds = "".join(
                f"<td><code>{html.escape(row[c])}</code></td>" if c == "id"
                else f"<td>{html.escape(row[c])}</td>"
                for c in (*_COLUMNS, "note")
            )
            body.append(f'<tr class="{cls}">{tds}</tr>')
        table = (
            f'<div class="audit-table"><p class="audit-legend">{html.escape(COLUMN_LEGEND)}</p>'
            '<table class="table">'
            f"<thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"
            f"<p><em>{html.escape(self.summary())}</em></p></div>"
        )
        # Collapsed, so that a chapter ends with its teaching, not its bookkeeping;
        # open when a verdict disagrees with the text, which a reader must see.
        if not self.dropdown:
            return table
        opened = "" if self.all_agree else " open"
        return (f'<details class="audit-dropdown"{opened}><summary>{html.escape(self.dropdown_title())}'
                f"</summary>{table}</details>")

    def dropdown_title(self) -> str:
        """The one line a chapter's collapsed audit shows: ``Audit: N claims (R reproduced, ...)``."""
        counts = self.counts()
        parts = [f"{counts['reproduced']} reproduced", f"{counts['differs']} differ",
                 f"{counts['not-checkable']} not checkable"]
        if counts.get("error"):
            parts.append(f"{counts['error']} failed to recompute")
        title = f"Audit: {len(self.results)} claims ({', '.join(parts)})"
        if not self.all_agree:
            title += f", {len(self.disagreements)} verdict(s) DISAGREE with the text"
        return title


def audit_table(source: str | None = None, prefix: str | Sequence[str] | None = None,
                verdicts: Sequence[str] | None = None, *,
                registry: Registry | None = None) -> AuditTable:
    """The evaluated claims of a chapter (by id ``prefix``) or a ``source``.

    ``source`` and ``prefix`` select as :meth:`Registry.select` does;
    ``verdicts``, if given, keeps only the rows whose *computed* verdict is one
    of them (``"reproduced"``, ``"differs"``, ``"not-checkable"`` or
    ``"error"``). ``registry`` defaults to the course's registry.
    """
    if verdicts is not None:
        if isinstance(verdicts, str):
            raise ValueError(f"verdicts must be a list of verdicts, not the string {verdicts!r}")
        unknown = [v for v in verdicts if v not in _COMPUTED_VERDICTS]
        if unknown:
            raise ValueError(f"verdicts must be among {_COMPUTED_VERDICTS}, got {unknown!r}")
    reg = default_registry() if registry is None else registry
    results = reg.evaluate(source=source, prefix=prefix)
    if verdicts is not None:
        results = [r for r in results if r.computed_verdict in verdicts]
    return AuditTable(results)


def errata(*, registry: Registry | None = None) -> AuditTable:
    """Every claim whose recomputation differs from the published value (the errata page,
    shown open: there the table is the page's content, not a chapter's bookkeeping)."""
    return AuditTable(audit_table(verdicts=["differs"], registry=registry).results, dropdown=False)


def source_summaries(*, registry: Registry | None = None) -> str:
    """One line per book source: its key and the summary of its audit table."""
    return "\n".join(
        f"{source}: {audit_table(source=source, registry=registry).summary()}" for source in SOURCES
    )
