"""Shared fixtures: the repository root and one strict build of the book.

nbval's executed notebooks are written by the hook in the repository's top-level
``conftest.py`` (a hook in this file would only see the tests under ``tests/``).

**The book build** runs once per test session (the ``built_book`` fixture): it first
waits until nbval has finished the notebooks it runs in this session (the top-level
``conftest.py`` runs them first), then ``python -m coursekit.booktools build``
executes any document whose executed copy (``_build/executed/``) is still missing or
stale, stages the sources with the executed copies and runs
``jupyter-book build <stage> -n -W --keep-going --all``. ``tests/test_book_build.py``
asserts it passed with zero warnings, and the browser tests read its HTML. Under
pytest-xdist the first worker to need it builds it; the others wait for that build
and read its log.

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
import gzip
import io
import json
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


def book_build_command(output: Path, root: Path = ROOT) -> list[str]:
    """``python -m coursekit.booktools build`` for ``root``, into ``output/_build/html``."""
    cmd = [sys.executable, "-m", "coursekit.booktools", "build", "--root", str(root)]
    if output.resolve() != root.resolve():
        cmd += ["--output", str(output)]
    return cmd


def build_book(output: Path) -> BookBuild:
    env = dict(os.environ, MPLBACKEND="Agg", PYDEVD_DISABLE_FILE_VALIDATION="1")
    start = time.perf_counter()
    proc = subprocess.run(
        book_build_command(output), cwd=ROOT, env=env,
        capture_output=True, text=True, timeout=1800,
    )
    seconds = time.perf_counter() - start
    return BookBuild(output, output / "_build" / "html", proc.returncode,
                     proc.stdout + "\n" + proc.stderr, seconds, reused=False)


def _build_once_per_run(output: Path) -> BookBuild:
    """Under pytest-xdist, one build for all the workers of this run (a file lock; the
    others read the first one's result); otherwise just :func:`build_book`."""
    run = os.environ.get("PYTEST_XDIST_TESTRUNUID")
    if not run:
        return build_book(output)
    import fcntl

    folder = output / "_build"
    folder.mkdir(parents=True, exist_ok=True)
    result = folder / "book-build-result.json"
    with open(folder / ".book-build.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            try:
                data = json.loads(result.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                data = {}
            if data.get("run") == run:
                return BookBuild(output, output / "_build" / "html", data["returncode"],
                                 data["log"], data["seconds"], reused=False)
            build = build_book(output)
            result.write_text(json.dumps({"run": run, "returncode": build.returncode,
                                          "log": build.log, "seconds": build.seconds}),
                              encoding="utf-8")
            return build
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


@pytest.fixture(scope="session")
def repo_root() -> Path:
    return ROOT


#: How long the book build waits for nbval to finish this run's notebooks.
NBVAL_WAIT_SECONDS = 1200


def _wait_for_nbval(session: pytest.Session) -> None:
    """Wait until nbval has finished every notebook it runs in this session (on any
    pytest-xdist worker): each one's executed copy is fresh, or its record says it failed
    in this run. Without that, the build would execute the pending ones a second time."""
    from coursekit import booktools

    run = os.environ.get("COURSEKIT_TEST_RUN")
    pending = set()
    for item in session.items:
        if type(item).__name__ == "IPyNbCell":
            path = Path(str(item.fspath)).resolve()
            if path.is_relative_to(ROOT):
                pending.add(path.relative_to(ROOT).as_posix())
    deadline = time.monotonic() + NBVAL_WAIT_SECONDS
    while pending and time.monotonic() < deadline:
        pending = {rel for rel in pending if not booktools.is_fresh(ROOT, rel)
                   and (booktools.read_record(ROOT, rel) or {}).get("failed_in") != run}
        if pending:
            time.sleep(0.5)


#: Where each process that needed the book records how long it waited for it (read by the
#: summary at the end of the run, ``conftest.py``'s ``pytest_terminal_summary``).
BOOK_WAITS_DIR = ROOT / "_build" / "book-waits"


def _record_book_wait(nbval_wait: float, book_wait: float, build: BookBuild) -> None:
    run = os.environ.get("COURSEKIT_TEST_RUN", "")
    worker = os.environ.get("PYTEST_XDIST_WORKER", "main")
    BOOK_WAITS_DIR.mkdir(parents=True, exist_ok=True)
    record = {"run": run, "worker": worker, "nbval_wait_seconds": round(nbval_wait, 2),
              "book_wait_seconds": round(book_wait, 2), "build_seconds": round(build.seconds, 2)}
    (BOOK_WAITS_DIR / f"{worker}.json").write_text(json.dumps(record), encoding="utf-8")


@pytest.fixture(scope="session")
def built_book(request: pytest.FixtureRequest) -> BookBuild:
    output = Path(os.environ.get("COURSEKIT_BOOK_OUTPUT", ROOT)).resolve()
    html_dir = output / "_build" / "html"
    if os.environ.get("COURSEKIT_REUSE_BUILD") == "1" and (html_dir / "index.html").is_file():
        return BookBuild(output, html_dir, None, "", 0.0, reused=True)
    start = time.perf_counter()
    _wait_for_nbval(request.session)
    waited = time.perf_counter()
    build = _build_once_per_run(output)
    _record_book_wait(waited - start, time.perf_counter() - waited, build)
    return build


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



class BrowserPages:
    """Pages of the session's Chromium, each in a context of its own, that record what goes wrong in
    them: an uncaught exception (``pageerror``) and, unless ``console=False``, a console error.

    Made by :func:`browser_pages`, which closes them and fails the test on what they recorded."""

    def __init__(self, chromium: Chromium, timeout_ms: float) -> None:
        self.chromium, self.timeout_ms = chromium, timeout_ms
        self.contexts: list[Any] = []
        self.errors: list[str] = []

    def open(self, url: str, *, width: int = 1280, height: int = 900, touch: bool = False,
             scale: float | None = None, ready: str | None = None, console: bool = True,
             scripts: list[str] | None = None) -> Any:
        """A fresh page on ``url`` at ``width`` x ``height`` (``touch``: a phone's touch screen, with
        ``scale`` its device pixel ratio), once the JavaScript condition ``ready`` holds; the URL of
        every ``.js`` file the page requests is appended to ``scripts`` if given."""
        options: dict[str, Any] = {"viewport": {"width": width, "height": height}}
        if touch:
            options.update(has_touch=True, is_mobile=True)
        if scale is not None:
            options["device_scale_factor"] = scale
        ctx = self.chromium.browser.new_context(**options)
        self.contexts.append(ctx)
        page = ctx.new_page()
        page.set_default_timeout(self.timeout_ms)
        page.on("pageerror", lambda exc: self.errors.append(f"page error: {exc}"))
        if console:
            page.on("console", lambda m: self.errors.append(f"console {m.type}: {m.text}")
                    if m.type == "error" else None)
        if scripts is not None:
            page.on("request", lambda r: scripts.append(r.url) if r.url.endswith(".js") else None)
        page.goto(url)
        if ready is not None:
            page.wait_for_function(ready)
        return page

    def close(self) -> None:
        for ctx in self.contexts:
            ctx.close()
        self.contexts.clear()


@contextlib.contextmanager
def browser_pages(chromium: Chromium, timeout_ms: float) -> Iterator[BrowserPages]:
    """The browser test files' pages: skips (or, under CI, fails) when Chromium is missing, yields a
    :class:`BrowserPages`, and at the end closes its pages and fails if any recorded an error."""
    if chromium.missing:
        missing_browser(chromium.missing)
    pages = BrowserPages(chromium, timeout_ms)
    try:
        yield pages
    finally:
        pages.close()
    assert not pages.errors, pages.errors



#: Hides, for a screenshot, every fixed or sticky element that is neither inside the element shot nor
#: around it (the theme's header, its skip link): an element taller than the viewport is shot in
#: scrolled pieces, and the header would be drawn over the middle of it. Returns the hidden elements.
_HIDE_CHROME = """(target) => {
  const hidden = [];
  for (const e of document.body.querySelectorAll('*')) {
    if (e.contains(target) || target.contains(e)) continue;
    const pos = getComputedStyle(e).position;
    if (pos === 'fixed' || pos === 'sticky') { hidden.push([e, e.style.visibility]); e.style.visibility = 'hidden'; }
  }
  window.__ckHidden = hidden;
  return hidden.length;
}"""
_SHOW_CHROME = "() => { for (const [e, v] of window.__ckHidden || []) e.style.visibility = v; window.__ckHidden = []; }"


def screenshot_element(locator: Any, path: Path) -> int:
    """A screenshot of ``locator``'s element in a book page, without the page's fixed header over it;
    returns how many fixed or sticky elements were hidden for it."""
    hidden = locator.evaluate(_HIDE_CHROME)
    try:
        locator.screenshot(path=str(path))
    finally:
        locator.page.evaluate(_SHOW_CHROME)
    return hidden


# --------------------------------------------------------------- loopback HTTP server
#: What a static host (GitHub Pages, Read the Docs, nginx with gzip on) compresses.
COMPRESSED_SUFFIXES = frozenset({".html", ".js", ".css", ".json", ".svg", ".txt", ".map", ".xml"})


@functools.lru_cache(maxsize=512)
def _gzipped(path: str, mtime_ns: int, size: int) -> bytes:
    return gzip.compress(Path(path).read_bytes(), compresslevel=6, mtime=0)


class _QuietHandler(SimpleHTTPRequestHandler):
    """Serves files like a static web host: text assets gzip-compressed when the
    browser accepts it (so the bytes a page transfers are those a reader downloads),
    fonts and images as they are. No request log."""

    def log_message(self, format: str, *args: Any) -> None:  # noqa: A002
        pass

    def send_head(self):  # type: ignore[no-untyped-def]
        path = self.translate_path(self.path)
        accepts = "gzip" in self.headers.get("Accept-Encoding", "")
        if not (accepts and os.path.isfile(path) and Path(path).suffix in COMPRESSED_SUFFIXES):
            return super().send_head()
        stat = os.stat(path)
        body = _gzipped(path, stat.st_mtime_ns, stat.st_size)
        self.send_response(200)
        self.send_header("Content-Type", self.guess_type(path))
        self.send_header("Content-Encoding", "gzip")
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Last-Modified", self.date_time_string(int(stat.st_mtime)))
        self.send_header("Vary", "Accept-Encoding")
        self.end_headers()
        return io.BytesIO(body)


def missing_browser(reason: str) -> None:
    """Skip a browser test that cannot run here (no Chromium, no playwright), or fail it under CI.

    The browser test files call this when the ``chromium`` fixture reports what is missing, so a
    machine without a browser skips them and CI, which must run them, fails loudly instead.
    """
    if os.environ.get("CI"):
        pytest.fail(f"{reason} (CI is set, so this is a failure, not a skip)", pytrace=False)
    pytest.skip(reason)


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


# --------------------------------------------------------------- page weights, at the end
def pytest_terminal_summary(terminalreporter: Any) -> None:
    """The weight of every page the browser tests loaded (``record_property("page_weight")``
    of ``tests/test_browser.py``; under pytest-xdist the reports carry it here)."""
    rows = []
    for outcome in ("passed", "failed"):
        for report in terminalreporter.stats.get(outcome, []):
            for name, value in getattr(report, "user_properties", ()):
                if name == "page_weight":
                    rows.append(value)
    if not rows:
        return
    mb = lambda n: f"{n / 1e6:6.2f}"  # noqa: E731
    width = max(len(r["page"]) for r in rows)
    write = terminalreporter.write_line
    terminalreporter.section("page weights (MB): every byte a first visit loads, shared assets included")
    write(f"{'page':<{width}}  {'transferred':>11}  {'decoded':>7}  {'own':>6}  {'shared':>6}  requests")
    for r in sorted(rows, key=lambda r: r["page"]):
        write(f"{r['page']:<{width}}  {mb(r['transferred']):>11}  {mb(r['decoded']):>7}  "
              f"{mb(r['own_decoded'])}  {mb(r['shared_decoded'])}  {r['requests']:>8}")
    write("transferred: as sent by a static host that gzips text (the test server does); decoded: "
          "the files' own size; own: the page and files outside _static/; shared: _static/ and "
          "the search index, cached after the first page")
