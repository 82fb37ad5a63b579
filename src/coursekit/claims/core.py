"""Claim, tolerance and result types, and the verdict logic.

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
numbers: the audit table (:mod:`coursekit.views.audit`) reports it and
``python -m coursekit audit`` exits 1.

Comparison rule (documented once, used everywhere): a published number ``p``
agrees with a recomputed number ``r`` when ``|p - r| <= abs + rel * |r|``
(:class:`Tolerance`). Sequences agree element by element and must have the same
length; complex numbers compare by modulus of the difference; strings and
booleans must be equal. A claim may pass its own ``compare`` function instead,
for example to test that a symbolic difference simplifies to zero.

A claim names its source by key. The book's two sources are :data:`SOURCES`;
:func:`register_source` adds another key (a plant defined in a test, a new
report), so that a claim on it needs no edit here.

This module imports nothing else of :mod:`coursekit`, on purpose, so that the
claims core depends on no computation it checks: its one small input check (a
tolerance part is a finite real >= 0) is written here rather than taken from
:mod:`coursekit.validators`.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from numbers import Complex, Real
from typing import Any, Literal, get_args

Verdict = Literal["reproduced", "differs", "not-checkable"]
Cause = Literal["arithmetic", "typo", "sign", "model", "method", "inconsistent-data"]
Source = Literal["cintra2021", "teles2019", "course2026"]

VERDICTS: tuple[str, ...] = get_args(Verdict)
CAUSES: tuple[str, ...] = get_args(Cause)
#: The book's sources (the audit command's ``--source`` choices): the two reports, and the course
#: itself for the statements it makes on its own (``course2026``).
SOURCES: tuple[str, ...] = get_args(Source)

#: The contract's JSON fields, in order.
FIELDS: tuple[str, ...] = (
    "id", "source", "where", "quantity", "published", "recomputed",
    "unit", "tolerance", "verdict", "cause", "note",
)

_ID_RE = re.compile(r"^[a-z0-9][a-z0-9_\-]*(\.[a-z0-9][a-z0-9_\-]*)+$")

#: A source key: the first author's name and the year, as in the bibliography.
_SOURCE_KEY_RE = re.compile(r"^[a-z]+[0-9]{4}[a-z]?$")

#: Every source key a claim may name, with its citation (the book's sources first).
_CITATIONS: dict[str, str] = {
    "cintra2021": "Cintra (2021), Modelagem e controle de um pêndulo invertido sobre duas rodas, "
                  "undergraduate thesis, UFT",
    "teles2019": "Teles, Cardoso, Santos and Farias (2019), Controle de posição de um sistema "
                 "pêndulo-hélice, course report, UFAM",
    "course2026": "this course itself: the formulas, margins, verdict words and physical laws its own "
                  "prose and exercises state",
}


def register_source(key: str, citation: str) -> str:
    """Let claims name one more source; returns ``key``.

    ``key`` is a lower-case name followed by a four-digit year and an optional
    letter (``"smith2024"``, ``"smith2024b"``); ``citation`` says what it is.
    Registering the same key again with the same citation does nothing; with a
    different citation it raises :class:`ValueError`. The book's own sources
    (:data:`SOURCES`) are registered from the start.
    """
    if not isinstance(key, str) or not _SOURCE_KEY_RE.fullmatch(key):
        raise ValueError(
            f"source key must be a lower-case name and a year like 'smith2024', got {key!r}"
        )
    if not isinstance(citation, str) or not citation.strip():
        raise ValueError(f"citation must be a non-empty string (source {key!r})")
    known = _CITATIONS.get(key)
    if known is not None and known != citation:
        raise ValueError(f"source {key!r} is already registered as {known!r}")
    _CITATIONS[key] = citation
    return key


def registered_sources() -> dict[str, str]:
    """Every source key a claim may name, mapped to its citation."""
    return dict(_CITATIONS)


def check_source(source: object) -> str:
    """``source`` if it is a registered source key, else :class:`ValueError`."""
    if not isinstance(source, str) or source not in _CITATIONS:
        raise ValueError(
            f"source must be one of {tuple(_CITATIONS)} (add a key with register_source), "
            f"got {source!r}"
        )
    return source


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
    #: Names of the entries when ``published`` (or the recomputed value) is a list of numbers, in
    #: order ("m_p", "m_r"): the audit tables print each value with its name.
    labels: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not isinstance(self.id, str) or not _ID_RE.fullmatch(self.id):
            raise ValueError(
                f"id must be a dotted lower-case name like 'twip.table3.m_p', got {self.id!r}"
            )
        check_source(self.source)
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
        if not isinstance(self.labels, tuple) or not all(isinstance(x, str) and x.strip() for x in self.labels):
            raise ValueError(f"labels must be a tuple of non-empty strings (claim {self.id})")
        if (self.labels and isinstance(self.published, (list, tuple))
                and len(self.published) != len(self.labels)):
            raise ValueError(f"labels has {len(self.labels)} names for {len(self.published)} published "
                             f"values (claim {self.id})")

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
