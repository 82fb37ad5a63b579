"""A disk cache for the slow SymPy derivations, shared by every process of a run.

The derivations of :mod:`coursekit.models.twip`, :mod:`~coursekit.models.twip_lagrange`
and :mod:`~coursekit.models.propeller` take seconds, and they run again in every
notebook kernel, every test process and every ``python -m coursekit audit``.
:func:`disk_cached` stores a function's result as a pickle the first time it is
computed and reads it back after that, in any process.

**The key** is the function's module and name, its arguments (bound to its
signature, defaults applied, each with its type), the Python and SymPy versions,
and a fingerprint of the *source files the function depends on*: the file of the
module that defines it and, transitively, every ``coursekit`` module that file
imports (with their packages' ``__init__`` files), read with :mod:`ast`
(:func:`source_fingerprint`). Editing any of those files changes the key, so an
edit never reads a stale result; old entries are simply no longer looked up.

**Where**: ``$COURSEKIT_CACHE_DIR`` if set; else, when coursekit runs from a source
checkout (the repository's ``src/``), ``<repository>/_build/cache/sympy`` (so
``make clean`` empties it and git ignores it); else the user cache folder
(``$XDG_CACHE_HOME/coursekit/sympy``, by default ``~/.cache/coursekit/sympy``).
``COURSEKIT_NO_CACHE=1`` turns the cache off: every call computes, nothing is
read or written.

Writes go to a temporary file that is renamed into place, so parallel kernels and
test workers can share one folder; an entry that cannot be read back (truncated,
or pickled by an incompatible SymPy) is ignored and recomputed. The cache only
holds what this code wrote there itself: do not point ``COURSEKIT_CACHE_DIR`` at a
folder others can write to, since unpickling runs code.

Put :func:`functools.lru_cache` *outside* ``disk_cached`` where a function was
memoised in memory before, so that repeated calls in one process still return
the same object.
"""

from __future__ import annotations

import ast
import functools
import hashlib
import inspect
import os
import pickle
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

__all__ = ["cache_dir", "disk_cached", "source_fingerprint"]

#: Bump to orphan every existing entry (a change of the key or of the file layout).
CACHE_FORMAT = 1

_PACKAGE_DIR = Path(__file__).resolve().parents[1]          # .../coursekit
_PACKAGE = _PACKAGE_DIR.name

F = TypeVar("F", bound=Callable[..., Any])


def cache_dir() -> Path | None:
    """The cache folder, or ``None`` when ``COURSEKIT_NO_CACHE`` is set (not ``0``)."""
    if os.environ.get("COURSEKIT_NO_CACHE", "").strip() not in ("", "0"):
        return None
    configured = os.environ.get("COURSEKIT_CACHE_DIR", "").strip()
    if configured:
        return Path(configured)
    repo = _PACKAGE_DIR.parents[1]                          # src/coursekit -> repository
    if (_PACKAGE_DIR.parent.name == "src" and (repo / "pyproject.toml").is_file()
            and (repo / "_toc.yml").is_file()):
        return repo / "_build" / "cache" / "sympy"
    base = os.environ.get("XDG_CACHE_HOME", "").strip() or str(Path.home() / ".cache")
    return Path(base) / "coursekit" / "sympy"


# ----------------------------------------------------------------------- fingerprint
def _module_file(name: str) -> Path | None:
    parts = name.split(".")
    if parts[0] != _PACKAGE:
        return None
    base = _PACKAGE_DIR.joinpath(*parts[1:])
    if base.with_suffix(".py").is_file():
        return base.with_suffix(".py")
    if (base / "__init__.py").is_file():
        return base / "__init__.py"
    return None


@functools.lru_cache(maxsize=None)
def _imported_modules(path: Path, module: str) -> frozenset[str]:
    """The coursekit modules ``path`` (the file of ``module``) imports, anywhere in it."""
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_bytes(), filename=str(path))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                name = ".".join(base + ([node.module] if node.module else []))
            else:
                name = node.module or ""
            names.add(name)
            # ``from coursekit import params`` imports the module coursekit.params
            names.update(f"{name}.{alias.name}" for alias in node.names)
    return frozenset(n for n in names if n == _PACKAGE or n.startswith(_PACKAGE + "."))


@functools.lru_cache(maxsize=None)
def source_fingerprint(module: str) -> str:
    """SHA-256 of the source of ``module`` and of every coursekit module it imports,
    transitively (with the ``__init__`` of each package on the way)."""
    files: dict[str, Path] = {}
    todo = [module, __name__]
    while todo:
        name = todo.pop()
        parts = name.split(".")
        for i in range(1, len(parts) + 1):          # the packages above it run first
            prefix = ".".join(parts[:i])
            if prefix in files:
                continue
            path = _module_file(prefix)
            if path is None:                         # ``from pkg import some_function``
                continue
            files[prefix] = path
            todo.extend(_imported_modules(path, prefix))
    digest = hashlib.sha256()
    for name in sorted(files):
        digest.update(name.encode() + b"\0" + files[name].read_bytes() + b"\0")
    return digest.hexdigest()


@functools.lru_cache(maxsize=1)
def _versions() -> str:
    import sympy

    return f"python {sys.version_info[0]}.{sys.version_info[1]}; sympy {sympy.__version__}"


# ----------------------------------------------------------------------- the cache
def _key(func: Callable[..., Any], signature: inspect.Signature, args: tuple, kwargs: dict,
         fingerprint: str | None = None) -> str:
    bound = signature.bind(*args, **kwargs)
    bound.apply_defaults()
    arguments = [(k, type(v).__qualname__, repr(v)) for k, v in bound.arguments.items()]
    return repr((CACHE_FORMAT, func.__module__, func.__qualname__, arguments,
                 fingerprint or source_fingerprint(func.__module__), _versions()))


def _write(path: Path, payload: tuple[str, Any]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            pickle.dump(payload, fh, protocol=pickle.HIGHEST_PROTOCOL)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def disk_cached(func: F) -> F:
    """Cache ``func``'s results on disk, keyed as the module docstring says.

    The result must pickle (SymPy expressions, equations, matrices, dataclasses of
    them do). ``wrapper.uncached`` is the original function.
    """
    signature = inspect.signature(func)
    short = f"{func.__module__.rpartition('.')[2]}.{func.__qualname__}"
    # The fingerprint of the source as it is imported now, not at the first call: a process that
    # imported the old code and called after an edit would otherwise store the old code's result
    # under the new code's key (found when a kernel that started before an edit wrote a stale
    # crossover that every later run then read).
    fingerprint = source_fingerprint(func.__module__) if cache_dir() is not None else None

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        directory = cache_dir()
        if directory is None:
            return func(*args, **kwargs)
        key = _key(func, signature, args, kwargs, fingerprint)
        path = directory / f"{short}-{hashlib.sha256(key.encode()).hexdigest()[:40]}.pickle"
        try:
            with open(path, "rb") as fh:
                stored_key, value = pickle.load(fh)
            if stored_key == key:
                return value
        except FileNotFoundError:
            pass
        except Exception:  # noqa: BLE001 - a truncated or incompatible entry: recompute it
            pass
        value = func(*args, **kwargs)
        try:
            _write(path, (key, value))
        except (OSError, pickle.PicklingError, TypeError, AttributeError):
            pass  # a read-only or full disk, or an unpicklable value: the result still stands
        return value

    wrapper.uncached = func  # type: ignore[attr-defined]
    return wrapper  # type: ignore[return-value]
