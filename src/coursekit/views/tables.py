"""Small display helpers: tables that read well as text (nbval) and as HTML (book).

A :class:`Table` has a plain-text ``repr`` (what nbval compares, so it uses a
fixed number of significant figures) and an HTML representation (what the
rendered book shows).
"""

from __future__ import annotations

import html
from collections.abc import Sequence
from numbers import Complex, Real
from typing import Any

from coursekit.params import PropellerPendulumParams, TwoWheeledPendulumParams, describe

__all__ = ["Table", "derived_table", "format_value", "parameter_table"]


def format_value(x: Any, digits: int = 4, labels: Sequence[str] = ()) -> str:
    """Short, stable text for a value: ``digits`` significant figures. A list with as many
    ``labels`` as entries is printed as ``name = value`` pairs."""
    if labels and hasattr(x, "tolist"):
        x = x.tolist()
    if labels and isinstance(x, (list, tuple)) and len(x) == len(labels):
        return "; ".join(f"{name} = {format_value(v, digits)}" for name, v in zip(labels, x))
    if x is None:
        return "—"
    if isinstance(x, bool):
        return str(x)
    if isinstance(x, str):
        return x
    if isinstance(x, Real):
        v = float(x)
        if v == 0:
            return "0"
        return f"{v:.{digits}g}"
    if isinstance(x, Complex):
        re_, im = format_value(x.real, digits), format_value(abs(x.imag), digits)
        sign = "-" if x.imag < 0 else "+"
        return f"{re_} {sign} {im}j"
    if hasattr(x, "tolist"):
        return format_value(x.tolist(), digits)
    if isinstance(x, (list, tuple)):
        return "[" + ", ".join(format_value(i, digits) for i in x) + "]"
    return str(x)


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


class Markdown:
    """Markdown text (with $...$ math) that shows as itself in a notebook and the book,
    and as the same text under nbval."""

    def __init__(self, text: str) -> None:
        self.text = text

    def _repr_markdown_(self) -> str:
        return self.text

    def __repr__(self) -> str:
        return self.text


def equation_report(numbers: Sequence[int], show_ours: str = "when-different") -> Markdown:
    """Each printed equation of cintra2021 Chapter 4 beside the course's derivation.

    ``show_ours``: ``"when-different"`` (default) shows the course's form only
    where the printed one is not correct; ``"always"`` shows both every time.
    """
    import sympy as sp

    from coursekit.models import twip

    if show_ours not in ("when-different", "always"):
        raise ValueError(f"show_ours must be 'when-different' or 'always', got {show_ours!r}")
    special = {
        38: (r"\sum T = I\,\ddot{\theta}_p",
             "Euler's law of rotation about the centre of mass (the thesis writes $I$ for $J_p$)"),
        45: (r"\cos\theta_p \approx 1", None),
        46: (r"\sin\theta_p \approx \theta_p", None),
        47: (r"\dot{\theta}_p^2 \approx 0", None),
    }
    blocks = []
    for n in numbers:
        if n in special or n in (50, 51, 52, 53, 54):
            c = twip.check(n)
            if n in special:
                tex, what = special[n]
                what = what or ("the first-order Taylor term at the upright position agrees"
                                if c.correct else "**disagrees** with the first-order Taylor term")
            else:
                sym = {50: twip.A_, 51: twip.B_, 52: twip.C_, 53: twip.D_, 54: twip.E_}[n]
                tex = twip.latex(sp.Eq(sym, twip.COMPACT_DEFINITIONS[sym]))
                what = "a definition"
            blocks.append("\n".join([f"**Eq. ({n})**, {what}.", "", "$$", tex, "$$"]))
            continue
        if n not in twip.STEPS:
            raise ValueError(f"numbers must be equations of Chapter 4 (5 to 61), got {n!r}")
        c = twip.check(n)
        if c.principle:
            status = "first principle: matches the course's free-body diagram" if c.correct \
                else "first principle: **does not** match the course's physics"
        else:
            status = "follows from the printed steps before it" if c.follows \
                else "**does not follow** from the printed steps before it"
            if c.follows and not c.correct:
                status += ", but inherits an earlier error"
        lines = [f"**Eq. ({n})**, {status}.", "", "$$", twip.latex(c.printed), "$$"]
        if show_ours == "always" or not c.correct:
            lines += ["", "Course's derivation:" if c.correct else "Correct form (course's derivation):",
                      "", "$$", twip.latex(c.derived), "$$"]
        blocks.append("\n".join(lines))
    return Markdown("\n\n".join(blocks))
