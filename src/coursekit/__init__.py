"""coursekit: the package behind the pendulum-control course.

Layers, highest first; each imports only the layers below it (import-linter
contracts in ``pyproject.toml`` enforce it, ``make test`` runs them):

``views`` (tables, audit tables, figures, explorers) > ``claimsets`` (each
chapter's claims) > ``claims`` (the audit core: imports nothing of the course) >
``studies`` (each chapter's data) > ``sim`` (sampled-data loops) > ``design``
(specs, root locus, the one PID type, tuning methods, the explorer's update) >
``plants`` (the Plant interface: robot, propeller) > ``models`` (SymPy) >
``params`` > ``sources`` (every published number, typed once) > ``metrics`` >
``numerics`` (batched roots, ZOH, step response) > ``validators``.

Notebooks start with :func:`expect_version`, so that a notebook written for one
version of the package fails clearly, not obscurely, on an incompatible one.
"""

from __future__ import annotations

import re
from importlib.metadata import PackageNotFoundError, version as _dist_version

try:
    __version__ = _dist_version("coursekit")
except PackageNotFoundError:  # running from a source tree without installing
    __version__ = "0.0.0+unknown"

__all__ = ["__version__", "expect_version", "parse_version"]


def parse_version(text: str) -> tuple[int, ...]:
    """``"0.1.0"`` -> ``(0, 1, 0)``; local and pre-release parts are dropped."""
    if not isinstance(text, str) or not text.strip():
        raise ValueError(f"version must be a non-empty string like '0.1', got {text!r}")
    core = text.split("+", 1)[0]
    parts = []
    for piece in core.split("."):
        m = re.match(r"\d+", piece)
        if m is None:
            break
        parts.append(int(m.group()))
        if m.end() != len(piece):  # "0rc1": a pre-release tail ends the release part
            break
    if not parts:
        raise ValueError(f"version must start with a number, got {text!r}")
    return tuple(parts)


def expect_version(minimum: str, below: str | None = None) -> str:
    """Check that the installed coursekit is ``>= minimum`` (and ``< below``).

    Returns the installed version; raises :class:`RuntimeError` with the
    command to fix it otherwise.
    """
    def padded(v: tuple[int, ...]) -> tuple[int, ...]:
        return v + (0,) * (6 - len(v))

    have = padded(parse_version(__version__))
    want = padded(parse_version(minimum))
    if have < want or (below is not None and have >= padded(parse_version(below))):
        span = f">= {minimum}" + (f", < {below}" if below else "")
        raise RuntimeError(
            f"this notebook needs coursekit {span}, but {__version__} is installed; "
            "run `make book` (or `pip install -e .`) from the repository root"
        )
    return __version__
