"""The course's registry: every chapter's claims, built once on first use.

:func:`default_registry` is what the chapters' audit tables, the errata page
(:mod:`coursekit.views.audit`) and ``python -m coursekit audit`` read. It sits
above the claims core (:mod:`coursekit.claims`), which knows nothing of the
chapters.

**Evaluated once, shared.** Recomputing all the claims takes tens of seconds, and
every chapter's kernel, the errata page, the command line and the test workers
evaluate them. The registry keeps each result in a :class:`DiskResultStore`: a
claim's recomputed value and computed verdict, stored the first time any process
computes it and read back by every process after that. An entry's key is the claim's
id together with :func:`results_key`: the fingerprint of the source of
:mod:`coursekit.claimsets.registry` and of every ``coursekit`` module it imports,
transitively (:func:`coursekit.models.diskcache.source_fingerprint`: every module a
claim is computed from), and the versions of Python, NumPy, SciPy, SymPy and
python-control. Editing any of those files, or changing a library, changes the key,
so a stored result is never one that the current code would not compute. A claim
whose recomputation raised is not stored. The store lives beside the SymPy cache
(``<cache>/claims``, see :func:`coursekit.models.diskcache.cache_dir`), and
``COURSEKIT_NO_CACHE=1`` turns both off.
"""

from __future__ import annotations

import hashlib
import os
import pickle
import sys
import tempfile
from functools import lru_cache
from pathlib import Path
from typing import Any

from coursekit.claims import Claim, ClaimResult, Registry
from coursekit.claimsets import all_claims
from coursekit.models.diskcache import cache_dir, source_fingerprint

__all__ = ["DiskResultStore", "default_registry", "results_key"]


@lru_cache(maxsize=1)
def results_key() -> str:
    """What every stored result depends on: the code's fingerprint and the libraries' versions."""
    import control
    import numpy
    import scipy
    import sympy

    versions = (f"python {sys.version_info[0]}.{sys.version_info[1]}; numpy {numpy.__version__}; "
                f"scipy {scipy.__version__}; sympy {sympy.__version__}; control {control.__version__}")
    return f"{source_fingerprint(__name__)}; {versions}"


class DiskResultStore:
    """Claim results on disk, one file per claim, under ``directory/<key hash>/``.

    Kept in memory too, so a process reads each entry once. Writes go to a temporary
    file renamed into place, so parallel kernels and test workers share the folder; an
    entry that cannot be read back is computed again.
    """

    def __init__(self, directory: Path, key: str) -> None:
        self.key = key
        self.directory = Path(directory) / hashlib.sha256(key.encode()).hexdigest()[:32]
        self._memory: dict[str, tuple[Any, str]] = {}

    def _path(self, claim_id: str) -> Path:
        return self.directory / f"{claim_id}.pickle"

    def load(self, claim: Claim) -> ClaimResult | None:
        entry = self._memory.get(claim.id)
        if entry is None:
            try:
                with open(self._path(claim.id), "rb") as fh:
                    stored_key, stored_id, recomputed, verdict = pickle.load(fh)
            except FileNotFoundError:
                return None
            except Exception:  # noqa: BLE001 - a truncated or incompatible entry: compute it again
                return None
            if stored_key != self.key or stored_id != claim.id:
                return None
            entry = self._memory[claim.id] = (recomputed, verdict)
        return ClaimResult(claim, entry[0], entry[1])

    def save(self, result: ClaimResult) -> None:
        if result.error is not None or result.computed_verdict == "error":
            return
        self._memory[result.claim.id] = (result.recomputed, result.computed_verdict)
        payload = (self.key, result.claim.id, result.recomputed, result.computed_verdict)
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(prefix=result.claim.id + ".", suffix=".tmp", dir=self.directory)
            try:
                with os.fdopen(fd, "wb") as fh:
                    pickle.dump(payload, fh, protocol=pickle.HIGHEST_PROTOCOL)
                os.replace(tmp, self._path(result.claim.id))
            except BaseException:
                Path(tmp).unlink(missing_ok=True)
                raise
        except (OSError, pickle.PicklingError, TypeError, AttributeError):
            pass  # a read-only or full disk, or an unpicklable value: the result still stands


def _store() -> DiskResultStore | None:
    directory = cache_dir()
    return None if directory is None else DiskResultStore(directory / "claims", results_key())


@lru_cache(maxsize=1)
def default_registry() -> Registry:
    """All of the course's claims, from every module in :mod:`coursekit.claimsets`, with the
    shared store of their results (none when ``COURSEKIT_NO_CACHE`` is set)."""
    return Registry(all_claims(), store=_store())
