"""Test-run hooks for the whole repository: nbval's executed notebooks, and the test order.

**Executed notebooks.** nbval runs every notebook once in ``make test``. Its cell item
keeps the fresh outputs of each cell it ran (``IPyNbCell.test_outputs``). When every
code cell of a notebook passed (outputs compared, no error), the hook below writes the
stored notebook with those fresh outputs and a fresh kernel's execution counts to
``_build/executed/<path>.ipynb``, with a record of the source notebook's SHA-256 and of
the environment key (:mod:`coursekit.booktools`). A notebook with a failing cell (an
error, a differing output, a timeout) is not written: any older copy is removed and its
record says it failed in this run. The book build (the ``built_book`` fixture of
``tests/conftest.py``, and ``make book``) uses those copies, so no notebook is executed
twice. ``--nbval-lax`` runs (outputs not compared) write nothing.

**Order.** The notebooks run first, longest first, then the long test files that need no
book (:data:`LEAD_FILES`), then one book test file (:data:`FIRST_BOOK_FILE`: the worker that
takes it builds the book), then a few longer test files that need no book
(:data:`FILL_FILES`: they keep the other worker busy while the book builds), then the files
with a test that needs the book (one whose fixtures include ``built_book``), the longest
first (:data:`LONG_BOOK_FILES`), and last the other tests that need no book: short ones, so
that the two workers end together (a long file last kept one worker alone for 28 s). With pytest-xdist (``make test``: ``-n auto
--dist loadfile``, a file's tests on one worker, each notebook's cells in order on one kernel)
both cores stay busy while the book waits for the notebooks it is built from, and while it
builds; the browser checks of the pages are two files (``tests/test_browser.py`` and
``tests/test_browser_pages.py``, half the pages each) so that both workers share them.

These hooks are here, at the top of the repository, because pytest applies a conftest's
hooks only to the tests under its own folder: ``tests/conftest.py`` never sees the items
of ``notebooks/``. Copies are written for notebooks under the folder of this file (the
book's root); the test of the hook copies this file into a temporary book.
"""

from __future__ import annotations

import copy
import hashlib
import json
import os
import time
import uuid
import warnings
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

BOOK_ROOT = Path(__file__).resolve().parent
#: One id for the whole test run, the same in every pytest-xdist worker (they inherit the
#: environment of the controller, which sets it first).
TEST_RUN = os.environ.setdefault("COURSEKIT_TEST_RUN", uuid.uuid4().hex)


def _log_figures() -> None:
    """nbval's kernels (started by the workers, which inherit this environment) log every figure
    they show into ``_build/figures/`` (:mod:`coursekit.views.figure_log`): the browser tests
    check each figure on the pages against its record."""
    from coursekit.views.figure_log import kernel_environment

    os.environ.update(kernel_environment(BOOK_ROOT / "_build"))


_log_figures()


@dataclass
class _NotebookRun:
    """What nbval produced for one notebook so far in this session."""

    source_sha256: str
    started: float
    outputs: dict[int, Any]       # cell number -> fresh outputs (None: skipped, keep stored)
    failed: bool = False
    done: bool = False


_NOTEBOOK_RUNS: dict[str, _NotebookRun] = {}


def _is_nbval_cell(item: pytest.Item) -> bool:
    return type(item).__name__ == "IPyNbCell" and hasattr(item, "test_outputs")


def _book_relative(item: pytest.Item) -> str | None:
    path = Path(str(item.parent.fspath)).resolve()
    try:
        return path.relative_to(BOOK_ROOT).as_posix()
    except ValueError:
        return None


def _executed_notebook(item: pytest.Item, run: _NotebookRun) -> Any:
    """The stored notebook with nbval's fresh outputs and the execution counts of a
    fresh kernel (nbval executes without history, so it reports none itself)."""
    nb = copy.deepcopy(item.parent.nb)
    count = 0
    for number, cell in enumerate(c for c in nb.cells if c.cell_type == "code"):
        fresh = run.outputs[number]
        if fresh is not None:
            cell.outputs = fresh
        if not cell.source.strip():
            cell.execution_count = None
            continue
        count += 1
        cell.execution_count = count
        for out in cell.outputs:
            if out.get("output_type") == "execute_result":
                out["execution_count"] = count
    return nb


def _finish_notebook(item: pytest.Item, rel: str, run: _NotebookRun) -> None:
    from coursekit import booktools

    run.done = True
    if run.failed:
        booktools.remove_executed(BOOK_ROOT, rel, failed_in=TEST_RUN)
        return
    try:
        booktools.write_executed(BOOK_ROOT, rel, _executed_notebook(item, run), executed_by="nbval",
                                 seconds=time.perf_counter() - run.started,
                                 source_sha256=run.source_sha256)
    except Exception as exc:  # noqa: BLE001 - the book build then executes it itself
        booktools.remove_executed(BOOK_ROOT, rel)
        warnings.warn(f"could not write the executed copy of {rel}: {type(exc).__name__}: {exc}",
                      stacklevel=1)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo) -> Iterator[None]:
    """Collect each nbval cell's fresh outputs; write the notebook when all passed."""
    outcome = yield
    if not _is_nbval_cell(item) or item.config.option.nbval_lax:
        return
    rel = _book_relative(item)
    if rel is None:
        return
    report = outcome.get_result()
    run = _NOTEBOOK_RUNS.get(rel)
    if run is None:
        source = Path(str(item.parent.fspath))
        run = _NOTEBOOK_RUNS[rel] = _NotebookRun(
            hashlib.sha256(source.read_bytes()).hexdigest(), time.perf_counter(), {})
    if run.done:
        return
    if report.failed or hasattr(report, "wasxfail"):    # an error, a diff, a timeout's xfail
        run.failed = True
    elif report.when == "call":
        run.outputs[item.cell_num] = (None if report.skipped or item.test_outputs is None
                                      else copy.deepcopy(item.test_outputs))
    elif report.when == "setup" and report.skipped:
        run.outputs[item.cell_num] = None              # skipped before it ran: keep stored
    n_cells = sum(1 for c in item.parent.nb.cells if c.cell_type == "code")
    if run.failed or (report.when == "teardown" and len(run.outputs) == n_cells):
        _finish_notebook(item, rel, run)


# ----------------------------------------------------------------------------- order
def _expected_seconds(path: Path) -> float:
    """How long nbval will take on a notebook (:func:`coursekit.booktools.expected_seconds`)."""
    from coursekit import booktools

    resolved = path.resolve()
    if not resolved.is_relative_to(BOOK_ROOT):
        return 0.0
    return booktools.expected_seconds(BOOK_ROOT, resolved.relative_to(BOOK_ROOT).as_posix())


#: Long test files that need no built book (the explorer's browser test builds its own page):
#: they run right after the notebooks, while the book waits for the last notebook.
LEAD_FILES = ("test_notebooks.py", "test_cli.py", "test_explorer_web.py", "test_firmware_pil.py", "test_assignments.py",
              "test_robot_host.py")
#: The book test file that goes first: whichever worker takes it builds the book, while the other
#: goes on with the tests that need no book.
FIRST_BOOK_FILE = "test_book_build.py"


#: The book's long test files, longest first (about 40, 35, 28 and 10 s on a quiet machine).
LONG_BOOK_FILES = ("test_student_install.py", "test_pdf.py", "test_browser.py", "test_browser_pages.py", "test_explorer_widget.py",
                   "test_accessibility.py", "test_slides.py")
#: Files of tests that need no book and take a few seconds each (about 30 s in all): they run
#: while one worker builds the book (12 to 20 s), before the book's long files; the other tests
#: that need no book, short ones, run last and even out the two workers' ends.
FILL_FILES = ("test_firmware_build.py", "test_tuning.py", "test_twip_lagrange.py", "test_twin_batch.py",
              "test_studies.py")


def _is_book_test(item: pytest.Item) -> bool:
    """Whether the test needs the built book (its fixtures include ``built_book``)."""
    return "built_book" in getattr(item, "fixturenames", ())


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(session: pytest.Session, config: pytest.Config,
                                  items: list[pytest.Item]) -> None:
    """The order of the module docstring (each notebook's cells keep theirs)."""
    notebooks = [i for i in items if _is_nbval_cell(i)]
    expected = {f: _expected_seconds(Path(f)) for f in {str(i.fspath) for i in notebooks}}
    notebooks.sort(key=lambda i: -expected[str(i.fspath)])    # stable: cells keep their order
    others = [i for i in items if not _is_nbval_cell(i)]
    name = lambda i: Path(str(i.fspath)).name  # noqa: E731
    lead = [i for i in others if name(i) in LEAD_FILES]
    # a file with any test that needs the book goes with the book tests, whole (--dist loadfile
    # places a file where its first test is)
    book_files = {name(i) for i in others if name(i) not in LEAD_FILES and _is_book_test(i)}
    book = [i for i in others if name(i) in book_files]
    rest = [i for i in others if name(i) not in LEAD_FILES and name(i) not in book_files]
    # without FIRST_BOOK_FILE in the run (one file run on its own), the first book file goes first,
    # whole: book[:1] kept its first test and dropped the rest of the file
    first = FIRST_BOOK_FILE if any(name(i) == FIRST_BOOK_FILE for i in book) else (name(book[0]) if book else None)
    first_book = [i for i in book if name(i) == first]
    first_names = {name(i) for i in first_book}
    book = [i for i in book if name(i) not in first_names]
    # the longest book files first, so that the two workers end together (stable: the others keep
    # their order after them)
    book.sort(key=lambda i: LONG_BOOK_FILES.index(name(i)) if name(i) in LONG_BOOK_FILES else len(LONG_BOOK_FILES))
    fill = [i for i in rest if name(i) in FILL_FILES]
    tail = [i for i in rest if name(i) not in FILL_FILES]
    items[:] = notebooks + lead + first_book + fill + book + tail


def pytest_configure(config: pytest.Config) -> None:
    # pytest-xdist would otherwise reorder the groups by their number of tests
    if hasattr(config.option, "loadscopereorder"):
        config.option.loadscopereorder = False


# ----------------------------------------------------------------------------- cost
#: Seconds spent per test file (setup, call and teardown of its tests, on whichever worker).
_FILE_SECONDS: dict[str, float] = {}
SLOWEST_FILES = int(os.environ.get("COURSEKIT_SLOWEST_FILES", "5"))


def pytest_runtest_logreport(report: pytest.TestReport) -> None:
    path = report.nodeid.split("::", 1)[0]
    _FILE_SECONDS[path] = _FILE_SECONDS.get(path, 0.0) + float(report.duration or 0.0)


def book_waits(root: Path, run: str) -> list[dict[str, Any]]:
    """The waits for the book recorded in this run (``tests/conftest.py``'s ``built_book``)."""
    out = []
    for path in sorted((root / "_build" / "book-waits").glob("*.json")):
        try:
            record = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        if record.get("run") == run:
            out.append(record)
    return out


def pytest_terminal_summary(terminalreporter: Any) -> None:
    """What the run cost: its slowest test files, and the time spent waiting on the book."""
    if not _FILE_SECONDS:
        return
    write = terminalreporter.write_line
    terminalreporter.section("what this run cost")
    total = sum(_FILE_SECONDS.values())
    write(f"the {SLOWEST_FILES} slowest test files (seconds on a worker, of {total:.0f} s in all):")
    for path, seconds in sorted(_FILE_SECONDS.items(), key=lambda kv: -kv[1])[:SLOWEST_FILES]:
        write(f"  {seconds:8.1f} s  {path}")
    waits = book_waits(BOOK_ROOT, TEST_RUN)
    if not waits:
        write("waiting on the book build: no test needed the book in this run")
        return
    for w in waits:
        write(f"waiting on the book build ({w['worker']}): {w['nbval_wait_seconds']:.1f} s for nbval's "
              f"notebooks, then {w['book_wait_seconds']:.1f} s for the build "
              f"(the build itself took {w['build_seconds']:.1f} s)")
