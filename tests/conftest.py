"""Shared fixtures: the repository root and one strict, executed build of the book.

The build runs once per test session (``jupyter-book build . -n -W --keep-going
--all``): ``tests/test_book_build.py`` asserts it passed with zero warnings, and
the browser tests read its HTML.

Environment variables (for developers; CI sets neither):

``COURSEKIT_BOOK_OUTPUT``
    parent folder of the ``_build`` folder to build into (default: the
    repository root, so ``make test`` leaves the built book in ``_build/html``).
``COURSEKIT_REUSE_BUILD=1``
    if ``_build/html/index.html`` already exists there, use it instead of
    rebuilding (the build test is then skipped: it has no fresh log to check).
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@dataclass
class BookBuild:
    output: Path          # the folder that holds _build/
    html_dir: Path        # output/_build/html
    returncode: int | None
    log: str
    seconds: float
    reused: bool

    @property
    def screenshots_dir(self) -> Path:
        return self.output / "_build" / "screenshots"


def jupyter_book_command(output: Path) -> list[str]:
    exe = Path(sys.executable).with_name("jupyter-book")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "jupyter_book"]
    cmd += ["build", str(ROOT), "-n", "-W", "--keep-going", "--all"]
    if output.resolve() != ROOT:
        cmd += ["--path-output", str(output)]
    return cmd


def build_book(output: Path) -> BookBuild:
    env = dict(os.environ, MPLBACKEND="Agg", PYDEVD_DISABLE_FILE_VALIDATION="1")
    start = time.perf_counter()
    proc = subprocess.run(
        jupyter_book_command(output), cwd=ROOT, env=env,
        capture_output=True, text=True, timeout=1800,
    )
    seconds = time.perf_counter() - start
    return BookBuild(output, output / "_build" / "html", proc.returncode,
                     proc.stdout + "\n" + proc.stderr, seconds, reused=False)


@pytest.fixture(scope="session")
def repo_root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def built_book() -> BookBuild:
    output = Path(os.environ.get("COURSEKIT_BOOK_OUTPUT", ROOT)).resolve()
    html_dir = output / "_build" / "html"
    if os.environ.get("COURSEKIT_REUSE_BUILD") == "1" and (html_dir / "index.html").is_file():
        return BookBuild(output, html_dir, None, "", 0.0, reused=True)
    return build_book(output)
