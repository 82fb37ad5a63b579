"""The audit spine: every number the course takes from a source, recomputed.

A :class:`Claim` records one equation, table value or reported number of a
source: where the source prints it, what it is, the published value, how to
recompute it independently, and the verdict the book's prose asserts. Evaluating
a claim runs the recomputation and derives a verdict from the numbers:

``reproduced``
    the independent computation agrees with the published value within the
    claim's tolerance;
``differs``
    it does not; the claim's ``cause`` and ``note`` say why;
``not-checkable``
    the source gives too little to recompute it (the claim has no
    ``recompute`` function), for example a measured mass.

If the computed verdict is not the asserted one, the prose has drifted from the
numbers: :func:`audit` reports it and ``python -m coursekit audit`` exits 1.

Comparison rule (documented once, used everywhere): a published number ``p``
agrees with a recomputed number ``r`` when ``|p - r| <= abs + rel * |r|``
(:class:`Tolerance`). Sequences agree element by element and must have the same
length; complex numbers compare by modulus of the difference; strings and
booleans must be equal. A claim may pass its own ``compare`` function instead,
for example to test that a symbolic difference simplifies to zero.
"""

from __future__ import annotations

import html
import math
import re
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from numbers import Complex, Real
from typing import Any, Literal, get_args

__all__ = [
    "CAUSES",
    "SOURCES",
    "VERDICTS",
    "AuditTable",
    "Cause",
    "Claim",
    "ClaimResult",
    "Registry",
    "Tolerance",
    "Verdict",
    "default_registry",
    "values_agree",
]

Verdict = Literal["reproduced", "differs", "not-checkable"]
Cause = Literal["arithmetic", "typo", "sign", "model", "method", "inconsistent-data"]
Source = Literal["cintra2021", "teles2019"]

VERDICTS: tuple[str, ...] = get_args(Verdict)
CAUSES: tuple[str, ...] = get_args(Cause)
SOURCES: tuple[str, ...] = get_args(Source)

#: The contract's JSON fields, in order.
FIELDS: tuple[str, ...] = (
    "id", "source", "where", "quantity", "published", "recomputed",
    "unit", "tolerance", "verdict", "cause", "note",
)

_ID_RE = re.compile(r"^[a-z0-9][a-z0-9_\-]*(\.[a-z0-9][a-z0-9_\-]*)+$")


def _check_tol_part(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, Real):
        raise ValueError(f"tolerance {name} must be a real number, got {value!r}")
    v = float(value)
    if math.isnan(v) or math.isinf(v) or v < 0:
        raise ValueError(f"tolerance {name} must be finite and >= 0, got {v}")
    return v


@dataclass(frozen=True)
class Tolerance:
    """Agreement band: ``|published - recomputed| <= abs + rel * |recomputed|``."""

    rel: float = 0.0
    abs: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "rel", _check_tol_part("rel", self.rel))
        object.__setattr__(self, "abs", _check_tol_part("abs", self.abs))

    def allows(self, published: complex, recomputed: complex) -> bool:
        """Whether two numbers agree within this tolerance (NaN never agrees)."""
        p, r = complex(published), complex(recomputed)
        if any(math.isnan(x) for x in (p.real, p.imag, r.real, r.imag)):
            return False
        return abs(p - r) <= self.abs + self.rel * abs(r)

    def as_dict(self) -> dict[str, float]:
        return {"rel": self.rel, "abs": self.abs}

    def __str__(self) -> str:
        parts = []
        if self.rel:
            parts.append(f"{self.rel * 100:g} %")
        if self.abs or not parts:
            parts.append(f"±{self.abs:g}")
        return " + ".join(parts)


def _is_number(x: object) -> bool:
    return isinstance(x, Complex) and not isinstance(x, bool)


def values_agree(published: Any, recomputed: Any, tolerance: Tolerance | None) -> bool:
    """Default comparison of a published and a recomputed value (see module doc)."""
    if isinstance(published, str) or isinstance(recomputed, str):
        return isinstance(published, str) and isinstance(recomputed, str) and published == recomputed
    if isinstance(published, bool) or isinstance(recomputed, bool):
        return bool(published) == bool(recomputed) and type(published) is type(recomputed)
    if _is_number(published) and _is_number(recomputed):
        return (tolerance or Tolerance()).allows(published, recomputed)
    if isinstance(published, Sequence) and isinstance(recomputed, Sequence):
        return len(published) == len(recomputed) and all(
            values_agree(p, r, tolerance) for p, r in zip(published, recomputed)
        )
    # numpy arrays and other iterables: compare as lists
    if hasattr(published, "tolist") or hasattr(recomputed, "tolist"):
        p = published.tolist() if hasattr(published, "tolist") else published
        r = recomputed.tolist() if hasattr(recomputed, "tolist") else recomputed
        return values_agree(p, r, tolerance)
    return False


@dataclass(frozen=True)
class Claim:
    """One published equation or number, and how to check it (module doc)."""

    id: str
    source: str
    where: str
    quantity: str
    published: Any
    unit: str
    verdict: str
    note: str
    recompute: Callable[[], Any] | None = None
    tolerance: Tolerance | None = None
    cause: str | None = None
    compare: Callable[[Any, Any], bool] | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.id, str) or not _ID_RE.fullmatch(self.id):
            raise ValueError(
                f"id must be a dotted lower-case name like 'twip.table3.m_p', got {self.id!r}"
            )
        if self.source not in SOURCES:
            raise ValueError(f"source must be one of {SOURCES}, got {self.source!r}")
        for name in ("where", "quantity", "note"):
            value = getattr(self, name)
            if not isinstance(value, str) or not value.strip():
                raise ValueError(f"{name} must be a non-empty string (claim {self.id})")
        if not isinstance(self.unit, str):
            raise ValueError(f"unit must be a string, '' for dimensionless (claim {self.id})")
        if self.verdict not in VERDICTS:
            raise ValueError(f"verdict must be one of {VERDICTS}, got {self.verdict!r} (claim {self.id})")
        if self.verdict == "differs":
            if self.cause not in CAUSES:
                raise ValueError(
                    f"cause must be one of {CAUSES} when verdict is 'differs', "
                    f"got {self.cause!r} (claim {self.id})"
                )
        elif self.cause is not None:
            raise ValueError(
                f"cause must be None unless verdict is 'differs', got {self.cause!r} (claim {self.id})"
            )
        if self.recompute is not None and not callable(self.recompute):
            raise ValueError(f"recompute must be callable or None (claim {self.id})")
        if self.verdict != "not-checkable" and self.recompute is None:
            raise ValueError(
                f"recompute is required for a claim asserted {self.verdict!r} (claim {self.id})"
            )
        if self.tolerance is not None and not isinstance(self.tolerance, Tolerance):
            raise ValueError(f"tolerance must be a Tolerance or None (claim {self.id})")
        if (
            self.recompute is not None
            and self.compare is None
            and self.tolerance is None
            and _contains_number(self.published)
        ):
            raise ValueError(
                f"tolerance is required for a numeric claim with a recompute function (claim {self.id})"
            )
        if self.compare is not None and not callable(self.compare):
            raise ValueError(f"compare must be callable or None (claim {self.id})")

    def evaluate(self) -> ClaimResult:
        """Recompute and compare; never raises for a failing recomputation."""
        if self.recompute is None:
            return ClaimResult(self, None, "not-checkable")
        try:
            recomputed = self.recompute()
            compare = self.compare or (lambda p, r: values_agree(p, r, self.tolerance))
            ok = bool(compare(self.published, recomputed))
        except Exception as exc:  # reported, not swallowed: verdict "error"
            return ClaimResult(self, None, "error", error=f"{type(exc).__name__}: {exc}")
        return ClaimResult(self, recomputed, "reproduced" if ok else "differs")


def _contains_number(x: Any) -> bool:
    if _is_number(x):
        return True
    if hasattr(x, "tolist"):
        return _contains_number(x.tolist())
    if isinstance(x, (list, tuple)):
        return any(_contains_number(i) for i in x)
    return False


@dataclass(frozen=True)
class ClaimResult:
    """A claim together with what the recomputation gave."""

    claim: Claim
    recomputed: Any
    computed_verdict: str
    error: str | None = None

    @property
    def agrees(self) -> bool:
        """Whether the computed verdict is the one the book asserts."""
        return self.computed_verdict == self.claim.verdict

    def as_dict(self) -> dict[str, Any]:
        """The contract's JSON object; ``verdict`` is the computed verdict."""
        c = self.claim
        return {
            "id": c.id,
            "source": c.source,
            "where": c.where,
            "quantity": c.quantity,
            "published": to_jsonable(c.published),
            "recomputed": to_jsonable(self.recomputed),
            "unit": c.unit,
            "tolerance": c.tolerance.as_dict() if c.tolerance else None,
            "verdict": self.computed_verdict,
            "cause": c.cause,
            "note": c.note if self.error is None else f"{c.note} [recompute failed: {self.error}]",
        }


def to_jsonable(x: Any) -> Any:
    """Plain JSON types: complex -> {"re", "im"}, arrays -> lists, others -> str."""
    if x is None or isinstance(x, (bool, str)):
        return x
    if isinstance(x, Real):
        v = float(x)
        if isinstance(x, int) and not isinstance(x, bool) and float(x).is_integer():
            return int(x)
        return v if math.isfinite(v) else str(v)
    if isinstance(x, Complex):
        return {"re": to_jsonable(float(x.real)), "im": to_jsonable(float(x.imag))}
    if hasattr(x, "tolist"):
        return to_jsonable(x.tolist())
    if isinstance(x, dict):
        return {str(k): to_jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [to_jsonable(i) for i in x]
    return str(x)


def format_value(x: Any, digits: int = 4) -> str:
    """Short, stable text for a value: ``digits`` significant figures."""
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


class Registry:
    """An ordered collection of claims with unique ids."""

    def __init__(self, claims: Iterable[Claim] = ()) -> None:
        self._claims: dict[str, Claim] = {}
        for c in claims:
            self.add(c)

    def add(self, claim: Claim) -> Claim:
        if not isinstance(claim, Claim):
            raise ValueError(f"claim must be a Claim, got {type(claim).__name__}")
        if claim.id in self._claims:
            raise ValueError(f"duplicate claim id {claim.id!r}")
        self._claims[claim.id] = claim
        return claim

    def __len__(self) -> int:
        return len(self._claims)

    def __iter__(self):  # type: ignore[no-untyped-def]
        return iter(self._claims.values())

    def __contains__(self, claim_id: object) -> bool:
        return claim_id in self._claims

    def get(self, claim_id: str) -> Claim:
        try:
            return self._claims[claim_id]
        except KeyError:
            raise KeyError(f"no claim with id {claim_id!r}") from None

    def select(self, source: str | None = None,
               prefix: str | Sequence[str] | None = None) -> list[Claim]:
        """Claims of one source and/or whose id starts with ``prefix``.

        A prefix matches whole dotted segments: ``"twip.table3"`` matches
        ``"twip.table3.g"`` but not ``"twip.table30.x"``. Several prefixes may be
        given as a tuple or list; a claim matching any of them is selected.
        """
        if source is not None and source not in SOURCES:
            raise ValueError(f"source must be one of {SOURCES}, got {source!r}")
        prefixes: tuple[str, ...] | None
        if prefix is None:
            prefixes = None
        elif isinstance(prefix, str):
            prefixes = (prefix,)
        else:
            prefixes = tuple(prefix)
        if prefixes is not None:
            for p in prefixes:
                if not isinstance(p, str) or not p.strip(".").strip():
                    raise ValueError(f"prefix must be a non-empty dotted name, got {p!r}")
        out = []
        for c in self:
            if source is not None and c.source != source:
                continue
            if prefixes is not None and not any(
                c.id == p.rstrip(".") or c.id.startswith(p.rstrip(".") + ".") for p in prefixes
            ):
                continue
            out.append(c)
        return out

    def evaluate(self, source: str | None = None,
                 prefix: str | Sequence[str] | None = None) -> list[ClaimResult]:
        return [c.evaluate() for c in self.select(source=source, prefix=prefix)]

    def table(self, source: str | None = None, prefix: str | Sequence[str] | None = None,
              verdicts: Sequence[str] | None = None) -> AuditTable:
        """An :class:`AuditTable` for a chapter (by id prefix) or a source."""
        results = self.evaluate(source=source, prefix=prefix)
        if verdicts is not None:
            results = [r for r in results if r.computed_verdict in verdicts]
        return AuditTable(results)


_COLUMNS = ("id", "where", "quantity", "published", "recomputed", "unit", "verdict", "cause")


class AuditTable:
    """Evaluated claims, shown as text (plain repr) and HTML (in the book)."""

    def __init__(self, results: Sequence[ClaimResult]) -> None:
        self.results = list(results)

    @property
    def all_agree(self) -> bool:
        return all(r.agrees for r in self.results)

    @property
    def disagreements(self) -> list[ClaimResult]:
        return [r for r in self.results if not r.agrees]

    def counts(self) -> dict[str, int]:
        out = {v: 0 for v in (*VERDICTS, "error")}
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
                "published": format_value(c.published, digits=6),
                "recomputed": format_value(r.recomputed),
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
        return (
            '<div class="audit-table"><table class="table">'
            f"<thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"
            f"<p><em>{html.escape(self.summary())}</em></p></div>"
        )


@lru_cache(maxsize=1)
def default_registry() -> Registry:
    """All of the course's claims, from every module in :mod:`coursekit.claimsets`."""
    from coursekit.claimsets import all_claims

    return Registry(all_claims())
