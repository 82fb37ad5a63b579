"""Small display helpers: tables that read well as text (nbval) and as HTML (book).

A :class:`Table` has a plain-text ``repr`` (what nbval compares, so it uses a
fixed number of significant figures) and an HTML representation (what the
rendered book shows).
"""

from __future__ import annotations

import html
from collections.abc import Sequence

from coursekit.claims import format_value
from coursekit.params import PropellerPendulumParams, TwoWheeledPendulumParams, describe

__all__ = ["Table", "derived_table", "parameter_table"]


class Table:
    """Rows of strings under named columns, with an optional caption."""

    def __init__(self, columns: Sequence[str], rows: Sequence[Sequence[object]], caption: str = "") -> None:
        if not columns:
            raise ValueError("columns must not be empty")
        self.columns = [str(c) for c in columns]
        self.rows = []
        for i, row in enumerate(rows):
            if len(row) != len(self.columns):
                raise ValueError(
                    f"rows[{i}] has {len(row)} cells but there are {len(self.columns)} columns"
                )
            self.rows.append([c if isinstance(c, str) else format_value(c) for c in row])
        self.caption = caption

    def to_text(self) -> str:
        widths = [max([len(h)] + [len(r[i]) for r in self.rows]) for i, h in enumerate(self.columns)]

        def line(vals: Sequence[str]) -> str:
            return "  ".join(v.ljust(w) for v, w in zip(vals, widths)).rstrip()

        out = [self.caption] if self.caption else []
        out += [line(self.columns), line(["-" * w for w in widths])]
        out += [line(r) for r in self.rows]
        return "\n".join(out)

    def __repr__(self) -> str:
        return self.to_text()

    def _repr_html_(self) -> str:
        cap = f"<caption>{html.escape(self.caption)}</caption>" if self.caption else ""
        head = "".join(f"<th>{html.escape(c)}</th>" for c in self.columns)
        body = "".join(
            "<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>" for r in self.rows
        )
        return f'<table class="table">{cap}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>'


def parameter_table(params: TwoWheeledPendulumParams | PropellerPendulumParams, source: str) -> Table:
    """The measured (given) parameters of a plant, with units and provenance."""
    rows = [
        [r.symbol, format_value(r.value, digits=6), r.unit, r.term, f"{source} {r.where}", f"params.{r.name}"]
        for r in describe(params)
    ]
    return Table(["symbol", "value", "unit", "what it is", "where", "code"], rows,
                 caption=f"Given parameters ({type(params).__name__})")


def derived_table(params: TwoWheeledPendulumParams | PropellerPendulumParams) -> Table:
    """Quantities derived from the given ones, each with the formula used."""
    rows = [[name, format_value(v, digits=5), unit, formula]
            for name, (v, unit, formula) in params.derived().items()]
    return Table(["quantity", "value", "unit", "formula"], rows,
                 caption=f"Derived quantities ({type(params).__name__})")
