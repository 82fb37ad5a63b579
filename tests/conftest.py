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

import contextlib
import functools
import os
import shutil
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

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


# --------------------------------------------------------------- headless Chromium
CHROMIUM_PATH = "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
]

@dataclass
class Chromium:
    browser: Any = None
    missing: str | None = None  # set when Chromium or Playwright is absent

    def require(self) -> Any:
        if self.missing:
            if os.environ.get("CI"):
                pytest.fail(f"{self.missing} (CI is set, so this is a failure, not a skip)",
                            pytrace=False)
            pytest.skip(self.missing)
        return self.browser


def _find_chromium() -> str | None:
    if Path(CHROMIUM_PATH).is_file():
        return CHROMIUM_PATH
    return shutil.which("chromium")


@pytest.fixture(scope="session")
def chromium():
    """One headless Chromium for the session (or the reason there is none)."""
    hint = ("install it with `apt-get install chromium` (the Debian package; "
            "`playwright install` needs the internet) and `pip install playwright`")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        yield Chromium(missing=f"the playwright Python package is not importable: {hint}")
        return
    executable = _find_chromium()
    if executable is None:
        yield Chromium(missing=f"Chromium not found at {CHROMIUM_PATH} or on PATH: {hint}")
        return
    playwright = sync_playwright().start()
    try:
        browser = playwright.chromium.launch(
            executable_path=executable, headless=True, args=CHROMIUM_ARGS)
        try:
            yield Chromium(browser=browser)
        finally:
            browser.close()
    finally:
        playwright.stop()


# --------------------------------------------------------------- loopback HTTP server
class _QuietHandler(SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args: Any) -> None:  # noqa: A002
        pass


@contextlib.contextmanager
def serve_directory(directory: Path, name: str = "book-http") -> Iterator[str]:
    """Serve ``directory`` on 127.0.0.1 (a free port) in a thread; yields the base URL."""
    handler = functools.partial(_QuietHandler, directory=str(directory))
    server = ThreadingHTTPServer(("127.0.0.1", 0), handler)
    server.daemon_threads = True
    thread = threading.Thread(target=server.serve_forever, name=name, daemon=True)
    thread.start()
    try:
        host, port = server.server_address[:2]
        yield f"http://{host}:{port}/"
    finally:
        server.shutdown()
        server.server_close()
        thread.join(timeout=10)
