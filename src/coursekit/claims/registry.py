"""The :class:`Registry`: an ordered collection of claims with unique ids.

A registry selects claims (by source and by dotted id prefix) and evaluates
them. It knows nothing of chapters: the course's own registry is assembled
above it, in :func:`coursekit.claimsets.registry.default_registry`, and its
audit tables are drawn by :mod:`coursekit.views.audit`.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from typing import Protocol

from coursekit.claims.core import Claim, ClaimResult, check_source


class ResultStore(Protocol):
    """Where a registry keeps what it evaluated, to read it back instead of recomputing.

    ``load(claim)`` returns the stored :class:`ClaimResult` of ``claim`` or ``None``;
    ``save(result)`` stores one. A store decides what it keeps and for how long (the
    course's, :mod:`coursekit.claimsets.registry`, keys its entries by the source of
    every module the claims are computed from).
    """

    def load(self, claim: Claim) -> ClaimResult | None: ...

    def save(self, result: ClaimResult) -> None: ...


class Registry:
    """An ordered collection of claims with unique ids.

    ``store``: an optional :class:`ResultStore`; :meth:`evaluate` then reads a claim's
    result from it when it has one and saves each result it computes.
    """

    def __init__(self, claims: Iterable[Claim] = (), *, store: ResultStore | None = None) -> None:
        self._claims: dict[str, Claim] = {}
        self._store = store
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

    def __iter__(self) -> Iterator[Claim]:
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
        if source is not None:
            check_source(source)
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
        """Evaluate the selected claims (see :meth:`select`), in registry order."""
        out = []
        for c in self.select(source=source, prefix=prefix):
            result = self._store.load(c) if self._store is not None else None
            if result is None:
                result = c.evaluate()
                if self._store is not None:
                    self._store.save(result)
            out.append(result)
        return out
