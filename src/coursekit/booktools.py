"""Build the book from notebooks executed once: ``python -m coursekit.booktools build|execute|status``.

Each executable document is executed once, in parallel, and the book is built from
those outputs (``make book`` used to execute every notebook inside Sphinx, one after
another, and ``make test`` did it a second time for nbval).

**Executed copies.** ``_build/executed/<path>.ipynb`` holds an executed copy of each
notebook and of each MyST-NB text notebook (a ``.md`` page whose front matter says
``file_format: mystnb``, such as ``book/errata.md``), with a record beside it
(``<path>.ipynb.json``): the SHA-256 of the source file and the *environment key*
(:func:`environment_key`: the imported ``coursekit`` package and ``requirements.lock``).
A copy is *fresh* when both still match: editing the notebook, the package or the lock
makes it stale. nbval writes them (the top-level ``conftest.py``: a notebook whose
every cell passed, with nbval's fresh outputs; a failing one is removed, its record
saying so), and :func:`execute_documents` (nbclient) executes the missing and stale
ones, one kernel per core.

**The build** (:func:`build`): stale or missing copies are executed first (a failing
notebook stops the build, with its traceback); the sources are staged in
``_build/stage/``: every file Sphinx would read from the repository (``_config.yml``'s
``exclude_patterns`` applied, so a page missing from ``_toc.yml`` still fails the
build), each ``.ipynb`` replaced by its executed copy. Text notebooks stay ``.md``;
their executed copies go into a jupyter-cache made for this build, from which
MyST-NB's ``cache`` mode takes their outputs. The staged ``_config.yml`` differs from
the repository's only in its execution settings (the staged ``.ipynb`` files are
excluded from execution); Then,
in this process, ``jupyter-book build <stage> -n -W --keep-going --all --path-output
<output>``: the HTML lands in ``<output>/_build/html``, and every warning, a cell's
stderr output included, is an error. Meanwhile, :func:`build_wheel` builds the ``coursekit``
wheel in a subprocess (on the core Sphinx leaves free); it is copied into
``_build/html/_static/wheels/`` (the students page links it) once the build has passed.

``python -m coursekit.booktools build [--root DIR] [--output DIR] [--jobs N]``
``python -m coursekit.booktools execute [--root DIR] [--jobs N] [--force] [PATH ...]``
``python -m coursekit.booktools status [--root DIR]``
``python -m coursekit.booktools hints [--root DIR]`` (rewrite the scheduling hints, :data:`HINTS_FILE`)

Exit status: 0 on success; 1 when a document fails to execute or the build fails.

This module is over 500 lines because it is the one build driver (executed copies, parallel
execution, staging, the Sphinx run and the shipped wheel), whose parts share its records.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import copy
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

__all__ = ["ExecutionResult", "build", "environment_key", "executable_documents",
           "execute_documents", "executed_path", "expected_seconds", "is_fresh", "read_hints",
           "read_record", "remove_executed", "build_wheel", "ship_wheel", "stage", "write_executed",
           "write_hints"]

EXECUTED_DIR = Path("_build") / "executed"
STAGE_DIR = Path("_build") / "stage"
STAGE_CACHE_DIR = Path("_build") / "stage-jupyter-cache"
DOCUMENT_SUFFIXES = (".md", ".ipynb", ".rst")
#: Paths Sphinx must never see in the staged book, whatever _config.yml says.
ALWAYS_EXCLUDED = ("_build", "_build/**")
DEFAULT_TIMEOUT = 300
WHEELS_DIR = Path("_static") / "wheels"   # inside the built HTML
#: Scheduling hints, committed: the seconds each executable document took when last measured
#: (``python -m coursekit.booktools hints`` rewrites it from the last run's records). Only the
#: order of the work depends on it (longest first, so that no core idles at the end); on a
#: fresh clone there are no records yet, and the number of cells is a poor guess.
HINTS_FILE = Path("notebooks") / "execution_seconds.json"


# ---------------------------------------------------------------------- configuration
def load_config(root: Path) -> dict[str, Any]:
    import yaml

    return yaml.safe_load((root / "_config.yml").read_text(encoding="utf-8")) or {}


def _exclude_matcher(config: dict[str, Any]) -> Any:
    from sphinx.util.matching import Matcher

    return Matcher([*config.get("exclude_patterns", []), *ALWAYS_EXCLUDED])


def _front_matter_is_notebook(path: Path) -> bool:
    from myst_nb.core.read import is_myst_markdown_notebook

    return is_myst_markdown_notebook(path.read_text(encoding="utf-8", errors="replace"))


def _walk(root: Path, config: dict[str, Any]) -> list[str]:
    """Every file under ``root`` that Sphinx could read (exclusions applied), sorted.

    Folders whose name starts with a dot are skipped unless they hold a document.
    """
    excluded = _exclude_matcher(config)
    found: list[str] = []
    for dirpath, dirnames, filenames in os.walk(root):
        rel_dir = Path(dirpath).relative_to(root)
        keep = []
        for d in sorted(dirnames):
            rel = (rel_dir / d).as_posix()
            if excluded(rel) or excluded(rel + "/"):
                continue
            if d.startswith(".") and not any(
                    f.endswith(DOCUMENT_SUFFIXES) for _, _, fs in os.walk(Path(dirpath) / d) for f in fs):
                continue
            keep.append(d)
        dirnames[:] = keep
        for f in sorted(filenames):
            rel = (rel_dir / f).as_posix()
            if not excluded(rel):
                found.append(rel)
    return sorted(found)


def executable_documents(root: Path, config: dict[str, Any] | None = None) -> list[str]:
    """The book's notebooks and MyST-NB text notebooks, as paths relative to ``root``."""
    config = load_config(root) if config is None else config
    docs = []
    for rel in _walk(root, config):
        if rel.endswith(".ipynb") or (rel.endswith(".md") and _front_matter_is_notebook(root / rel)):
            docs.append(rel)
    return docs


# ---------------------------------------------------------------------- executed copies
def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


#: Modules of the package that no notebook runs (the build tools and the command line):
#: editing them does not make executed copies stale.
_TOOL_MODULES = frozenset({"booktools.py", "printbook.py", "sphinx_offline.py", "sphinx_a11y.py", "__main__.py",
                           "sphinx_templates/layout.html"})


@lru_cache(maxsize=None)
def _environment_key(package_dir: Path, lock: Path | None) -> str:
    digest = hashlib.sha256()
    for path in sorted(package_dir.rglob("*")):
        rel = path.relative_to(package_dir).as_posix()
        if rel in _TOOL_MODULES or rel.startswith(("sphinx_templates/", "print_templates/", "slides/", "assignments/")):
            continue
        if path.is_file() and "__pycache__" not in path.parts and path.suffix != ".pyc":
            digest.update(path.relative_to(package_dir).as_posix().encode() + b"\0")
            digest.update(path.read_bytes() + b"\0")
    if lock is not None and lock.is_file():
        digest.update(b"requirements.lock\0" + lock.read_bytes())
    return digest.hexdigest()


def environment_key(root: Path) -> str:
    """SHA-256 of what a notebook's outputs depend on besides the notebook itself: every
    file of the imported ``coursekit`` package (but the build tools and the command line,
    which no notebook runs) and ``root/requirements.lock``."""
    import coursekit

    return _environment_key(Path(coursekit.__file__).resolve().parent, (root / "requirements.lock").resolve())


def executed_path(root: Path, rel: str) -> Path:
    """``_build/executed/<rel>`` with the suffix ``.ipynb`` (``book/errata.md`` ->
    ``_build/executed/book/errata.ipynb``)."""
    return (root / EXECUTED_DIR / rel).with_suffix(".ipynb")


def _record_path(root: Path, rel: str) -> Path:
    path = executed_path(root, rel)
    return path.with_name(path.name + ".json")


def read_record(root: Path, rel: str) -> dict[str, Any] | None:
    try:
        return json.loads(_record_path(root, rel).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def is_fresh(root: Path, rel: str) -> bool:
    """Whether the executed copy of ``rel`` exists and was executed from the current
    source file in the current environment."""
    record = read_record(root, rel)
    return bool(record and executed_path(root, rel).is_file()
                and record.get("source_sha256") == _sha256(root / rel)
                and record.get("environment") == environment_key(root))


def _atomic_write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_executed(root: Path, rel: str, nb: Any, *, executed_by: str, seconds: float,
                   source_sha256: str | None = None) -> Path:
    """Write the executed notebook ``nb`` of source ``rel`` and its record.

    ``source_sha256`` is the hash of the source as it was when it was executed (by
    default the file's current hash).
    """
    import nbformat

    nbformat.validate(nb)
    path = executed_path(root, rel)
    _record_path(root, rel).unlink(missing_ok=True)  # no record of an older copy survives
    _atomic_write(path, nbformat.writes(nb))
    record = {
        "source": rel,
        "source_sha256": source_sha256 or _sha256(root / rel),
        "environment": environment_key(root),
        "executed_by": executed_by,
        "seconds": round(seconds, 3),
        "written": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    }
    _atomic_write(_record_path(root, rel), json.dumps(record, indent=1) + "\n")
    return path


def remove_executed(root: Path, rel: str, *, failed_in: str | None = None) -> None:
    """Remove the executed copy of ``rel`` and its record, if any. With ``failed_in``
    (a test run's id), leave a record that the document failed in that run."""
    _record_path(root, rel).unlink(missing_ok=True)
    executed_path(root, rel).unlink(missing_ok=True)
    if failed_in:
        record = {"source": rel, "source_sha256": _sha256(root / rel), "failed_in": failed_in}
        _atomic_write(_record_path(root, rel), json.dumps(record, indent=1) + "\n")


# ---------------------------------------------------------------------- execution
@dataclass
class ExecutionResult:
    document: str
    seconds: float
    error: str | None = None     # None: executed and written

    ok = property(lambda self: self.error is None)


def _read_document(root: Path, rel: str) -> Any:
    import nbformat

    path = root / rel
    if rel.endswith(".ipynb"):
        return nbformat.read(path, as_version=4)
    from myst_nb.core.read import read_myst_markdown_notebook

    return read_myst_markdown_notebook(path.read_text(encoding="utf-8"), add_source_map=True,
                                       path=str(path))


def _execute_one(root: Path, rel: str, timeout: int) -> ExecutionResult:
    from nbclient import NotebookClient

    source_sha = _sha256(root / rel)
    nb = _read_document(root, rel)
    kernel = (nb.metadata.get("kernelspec") or {}).get("name") or "python3"
    client = NotebookClient(nb, timeout=timeout, kernel_name=kernel, allow_errors=False,
                            record_timing=False,  # no timestamps in cell metadata
                            resources={"metadata": {"path": str((root / rel).parent)}})
    start = time.perf_counter()
    try:
        client.execute()
    except Exception as exc:  # CellExecutionError (with the traceback), DeadKernelError, timeouts
        remove_executed(root, rel)
        return ExecutionResult(rel, time.perf_counter() - start, f"{type(exc).__name__}: {exc}")
    seconds = time.perf_counter() - start
    write_executed(root, rel, nb, executed_by="coursekit.booktools (nbclient)", seconds=seconds,
                   source_sha256=source_sha)
    return ExecutionResult(rel, seconds)


def read_hints(root: Path) -> dict[str, float]:
    """:data:`HINTS_FILE`: the seconds each document took when last measured ({} without it)."""
    try:
        data = json.loads((Path(root) / HINTS_FILE).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return {k: float(v) for k, v in data.items() if isinstance(v, (int, float))} if isinstance(data, dict) else {}


def write_hints(root: Path) -> Path:
    """Write :data:`HINTS_FILE` from the executed copies' records (each document's last time,
    to the second; a document with no record keeps its old hint). Returns its path."""
    root = Path(root).resolve()
    hints = read_hints(root)
    for rel in executable_documents(root):
        record = read_record(root, rel) or {}
        if isinstance(record.get("seconds"), (int, float)):
            hints[rel] = max(1.0, round(float(record["seconds"])))
    docs = set(executable_documents(root))
    path = root / HINTS_FILE
    _atomic_write(path, json.dumps({k: hints[k] for k in sorted(hints) if k in docs}, indent=1) + "\n")
    return path


def expected_seconds(root: Path, rel: str) -> float:
    """For ordering the work, longest first: the time recorded in this checkout, else the
    committed hint (:data:`HINTS_FILE`), else a guess from the number of cells."""
    record = read_record(root, rel)
    if record and isinstance(record.get("seconds"), (int, float)):
        return float(record["seconds"])
    hint = read_hints(root).get(rel)
    if hint is not None:
        return hint
    try:
        return float(len(_read_document(root, rel).cells)) / 4
    except Exception:  # noqa: BLE001 - unreadable: it will fail loudly when executed
        return 0.0


def _prepare_environment() -> None:
    os.environ.setdefault("MPLBACKEND", "Agg")
    os.environ.setdefault("PYDEVD_DISABLE_FILE_VALIDATION", "1")
    # jsonschema imports rfc3987-syntax when it is installed (jupyter-events pulls it in),
    # which compiles 39 grammars at import: ~1.6 s for the IRI format checks, which
    # neither nbformat nor Jupyter Book's configuration uses. Skip that import here.
    sys.modules.setdefault("rfc3987_syntax", None)  # type: ignore[assignment]


def _import_jupyter_book() -> None:
    import jupyter_book.cli.main  # noqa: F401
    import sphinx.builders.html  # noqa: F401


def execute_documents(root: Path, documents: Iterable[str] | None = None, *, jobs: int | None = None,
                      force: bool = False, timeout: int | None = None, log: Any = print,
                      then_build: bool = False) -> list[ExecutionResult]:
    """Execute the stale or missing documents (all of them with ``force``) in parallel.

    ``documents``: paths relative to ``root`` (default: :func:`executable_documents`).
    Returns one result per executed document (fresh ones are skipped). With
    ``then_build``, Jupyter Book is imported while the last document runs, on the core
    the others have left free.
    """
    _prepare_environment()
    root = Path(root).resolve()
    from coursekit.views.figure_log import kernel_environment

    os.environ.update(kernel_environment(root / "_build"))   # each kernel logs the figures it shows
    config = load_config(root)
    docs = list(documents) if documents is not None else executable_documents(root, config)
    todo = [d for d in docs if force or not is_fresh(root, d)]
    if not todo:
        return []
    timeout = timeout or int((config.get("execute") or {}).get("timeout") or DEFAULT_TIMEOUT)
    jobs = max(1, min(jobs or os.cpu_count() or 1, len(todo)))
    todo.sort(key=lambda d: -expected_seconds(root, d))
    log(f"executing {len(todo)} document(s) on {jobs} core(s): {', '.join(todo)}")
    results: list[ExecutionResult] = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = {pool.submit(_execute_one, root, d, timeout): d for d in todo}
        for done, future in enumerate(concurrent.futures.as_completed(futures), start=1):
            if then_build and len(todo) - done == jobs - 1:  # a core is free from now on
                threading.Thread(target=_import_jupyter_book, daemon=True).start()
            result = future.result()
            results.append(result)
            status = "ok" if result.ok else "FAILED"
            log(f"  {status:6s} {result.document} ({result.seconds:.1f} s)")
    return sorted(results, key=lambda r: todo.index(r.document))


# ---------------------------------------------------------------------- staging and build
def stage(root: Path, stage_dir: Path, cache_dir: Path) -> Path:
    """Copy the book's sources into ``stage_dir`` with executed notebooks (see the module
    docstring) and write its ``_config.yml``; return ``stage_dir``.

    Every executable document must have a fresh executed copy (:func:`is_fresh`).
    """
    import yaml

    root = Path(root).resolve()
    config = load_config(root)
    files = _walk(root, config)
    docs = set(executable_documents(root, config))
    stale = [d for d in sorted(docs) if not is_fresh(root, d)]
    if stale:
        raise RuntimeError(f"no fresh executed copy of: {', '.join(stale)}")
    if stage_dir.exists():
        shutil.rmtree(stage_dir)
    if cache_dir.exists():
        shutil.rmtree(cache_dir)
    staged_notebooks: list[str] = []
    text_notebooks: list[str] = []
    for rel in files:
        target = stage_dir / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        if rel in docs and rel.endswith(".ipynb"):
            shutil.copyfile(executed_path(root, rel), target)
            staged_notebooks.append(rel)
        else:
            shutil.copy2(root / rel, target)
            if rel in docs:
                text_notebooks.append(rel)
    for name in ("_config.yml", "_toc.yml"):
        shutil.copy2(root / name, stage_dir / name)

    staged = copy.deepcopy(config)
    execute = staged.setdefault("execute", {})
    execute["exclude_patterns"] = [*execute.get("exclude_patterns", []), *staged_notebooks]
    if text_notebooks:
        _fill_jupyter_cache(root, stage_dir, cache_dir, text_notebooks)
        execute["execute_notebooks"] = "cache"
        execute["cache"] = str(cache_dir)
    else:
        execute["execute_notebooks"] = "off"
    header = (f"# Staged by coursekit.booktools from {root / '_config.yml'}: only the execution\n"
              "# settings differ. Do not edit: it is rewritten every build.\n")
    (stage_dir / "_config.yml").write_text(header + yaml.safe_dump(staged, sort_keys=False),
                                           encoding="utf-8")
    return stage_dir


def _fill_jupyter_cache(root: Path, stage_dir: Path, cache_dir: Path, text_notebooks: list[str]) -> None:
    """Put the executed copies of the text notebooks into a new jupyter-cache."""
    import nbformat
    from jupyter_cache import get_cache
    from jupyter_cache.base import CacheBundleIn

    cache = get_cache(str(cache_dir))
    for rel in text_notebooks:
        nb = nbformat.read(executed_path(root, rel), as_version=4)
        # jupyter-cache matches on the code cells and the kernelspec; nbclient rewrote the
        # kernelspec's display name from the running kernel, so put the source's back.
        source = _read_document(stage_dir, rel)
        nb.metadata["kernelspec"] = source.metadata.get("kernelspec", nb.metadata.get("kernelspec"))
        record = read_record(root, rel) or {}
        cache.cache_notebook_bundle(
            CacheBundleIn(nb, str(stage_dir / rel), data={"execution_seconds": record.get("seconds")}),
            check_validity=False, overwrite=True)
        try:
            cache.match_cache_notebook(source)
        except KeyError:
            print(f"coursekit.booktools: note: the build will execute {rel} again "
                  "(its executed copy does not match it in jupyter-cache)", flush=True)


def run_jupyter_book(source: Path, output: Path) -> int:
    """``jupyter-book build SOURCE -n -W --keep-going --all --path-output OUTPUT``, in this
    process (the same click command as the ``jupyter-book`` script); its exit status."""
    _prepare_environment()
    from jupyter_book.cli.main import main as jupyter_book

    args = ["build", str(source), "-n", "-W", "--keep-going", "--all", "--path-output", str(output)]
    print("jupyter-book " + " ".join(args), flush=True)
    try:
        jupyter_book.main(args=args, prog_name="jupyter-book", standalone_mode=False)
    except SystemExit as exc:
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    except Exception as exc:  # noqa: BLE001 - jupyter-book raises RuntimeError on a failed build
        print(f"jupyter-book build failed: {exc}", file=sys.stderr, flush=True)
        return 1
    return 0


def build(root: Path, output: Path | None = None, *, jobs: int | None = None) -> int:
    """Execute what is stale, stage, build; the exit status (0 when the book is built)."""
    _prepare_environment()
    root = Path(root).resolve()
    output = Path(output).resolve() if output is not None else root
    start = time.perf_counter()
    results = execute_documents(root, jobs=jobs, then_build=True)
    failed = [r for r in results if not r.ok]
    for r in failed:
        print(f"\n{r.document} FAILED to execute; the book is not built:\n{r.error}",
              file=sys.stderr, flush=True)
    if failed:
        return 1
    executed = time.perf_counter()
    staged = stage(root, output / STAGE_DIR, output / STAGE_CACHE_DIR)
    # The wheel builds in a subprocess while Sphinx runs here (one core each).
    with tempfile.TemporaryDirectory(prefix="coursekit-dist-") as dist, \
            concurrent.futures.ThreadPoolExecutor(max_workers=1) as pool:
        wheel = pool.submit(build_wheel, root, Path(dist))
        code = run_jupyter_book(staged, output)
        try:
            built = wheel.result()
            if code == 0:
                print(f"coursekit.booktools: shipped {_install_wheel(built, output / '_build' / 'html')}",
                      flush=True)
        except (OSError, ValueError, subprocess.CalledProcessError) as exc:
            print(f"coursekit.booktools: the coursekit wheel was not built: {exc}", file=sys.stderr, flush=True)
            code = 1
    end = time.perf_counter()
    print(f"coursekit.booktools: executed {len(results)} document(s) in {executed - start:.1f} s, "
          f"staged and built in {end - executed:.1f} s (exit status {code})", flush=True)
    return code


def build_wheel(root: Path, dest: Path) -> Path:
    """Build the ``coursekit`` wheel of ``root`` (``pip wheel --no-deps``, from a copy of its
    ``pyproject.toml``, ``README.md`` and ``src/``, so no build folder lands in the repository)
    into the folder ``dest``; its path."""
    root, dest = Path(root).resolve(), Path(dest)
    with tempfile.TemporaryDirectory(prefix="coursekit-wheel-") as tmp:
        project = Path(tmp) / "project"
        project.mkdir()
        for name in ("pyproject.toml", "README.md", *(p.name for p in root.glob("LICEN[CS]E*"))):
            shutil.copy2(root / name, project / name)
        shutil.copytree(root / "src", project / "src",
                        ignore=shutil.ignore_patterns("__pycache__", "*.pyc", "*.egg-info"))
        subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps",
                        "-w", str(Path(tmp) / "dist"), str(project)], check=True)
        (wheel,) = (Path(tmp) / "dist").glob("coursekit-*-py3-none-any.whl")
        dest.mkdir(parents=True, exist_ok=True)
        return Path(shutil.copy2(wheel, dest / wheel.name))


def _install_wheel(wheel: Path, html_dir: Path) -> Path:
    target = Path(html_dir) / WHEELS_DIR
    target.mkdir(parents=True, exist_ok=True)
    for old in target.glob("coursekit-*.whl"):
        old.unlink()
    return Path(shutil.copy2(wheel, target / wheel.name))


def ship_wheel(root: Path, html_dir: Path) -> Path:
    """:func:`build_wheel` into ``html_dir/_static/wheels/``, replacing any older one; its path."""
    with tempfile.TemporaryDirectory(prefix="coursekit-dist-") as dist:
        return _install_wheel(build_wheel(root, Path(dist)), html_dir)


# ---------------------------------------------------------------------- command line
def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m coursekit.booktools",
                                     description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    for name, text in (("build", "execute what is stale, then build the book strictly"),
                       ("execute", "execute the stale or missing documents (in parallel)"),
                       ("status", "list each executable document: fresh, stale or missing"),
                       ("hints", f"rewrite {HINTS_FILE} from the last run's times")):
        p = sub.add_parser(name, help=text)
        p.add_argument("--root", type=Path, default=Path.cwd(),
                       help="the book's root, holding _config.yml and _toc.yml (default: .)")
        if name in ("build", "execute"):
            p.add_argument("--jobs", type=int, default=None,
                           help="documents executed at once (default: the number of cores)")
        if name == "build":
            p.add_argument("--output", type=Path, default=None,
                           help="the folder that gets _build/html (default: the root)")
        if name == "execute":
            p.add_argument("--force", action="store_true", help="execute even the fresh ones")
            p.add_argument("documents", nargs="*", help="paths relative to the root (default: all)")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    root = args.root.resolve()
    if args.command == "build":
        return build(root, args.output, jobs=args.jobs)
    if args.command == "execute":
        results = execute_documents(root, args.documents or None, jobs=args.jobs, force=args.force)
        for r in results:
            if not r.ok:
                print(f"\n{r.document} FAILED:\n{r.error}", file=sys.stderr)
        if not results:
            print("every executed copy is fresh")
        return 0 if all(r.ok for r in results) else 1
    if args.command == "hints":
        print(f"wrote {write_hints(root)}")
        return 0
    for rel in executable_documents(root):
        state = "fresh" if is_fresh(root, rel) else "stale" if executed_path(root, rel).is_file() else "missing"
        print(f"{state:8s} {rel}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
