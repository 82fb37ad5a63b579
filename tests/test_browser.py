"""Open every page of the built book in headless Chromium and check what a reader sees.

For each page listed in ``_toc.yml`` (plus ``genindex.html`` and ``search.html``)
the test loads the page from a local HTTP server and fails if

* the browser console logs an error, a script throws, a request fails or gets an
  HTTP status >= 400, or the page tries to reach any other host (the book must
  work offline, so such requests are blocked and reported);
* a math element (``div.math`` / ``span.math``) was not typeset by MathJax, or
  MathJax reports a TeX error in it, or MathJax was loaded from anywhere but the
  book's own ``_static/mathjax/`` folder;
* an image did not load;
* an internal link points to a file missing from the build, or to an anchor
  (``#id``) missing from its target page;
* axe-core (``tests/axe_check.py``, injected once the page has settled) finds a
  violation of impact serious or critical (the accessibility check of
  ``tests/test_accessibility.py``, run in the same visit so that each page loads once);
* the page weighs too much: every byte it loads, shared assets included (theme,
  MathJax, the explorer's module, fonts), over 5 MB, either as transferred (the test
  server compresses text like a static web host) or as decoded on disk; the explorer page
  (``notebooks/05_root_locus_design.html``), chapter 7's twin explorer page and the design studio's
  pages (chapters 10 and 12, :data:`INTERACTIVE_PAGES`) over 3 MB transferred, or over 3 MB of their
  own (the HTML and the files outside ``_static/`` it loads), or without their module
  (``_static/coursekit-explorer.js``, ``coursekit-twin.js``, ``coursekit-studio.js``, shipped once per site).

Each page's weight is recorded, and ``tests/conftest.py`` prints the table at the end
of the run.

Each content page is saved as a screenshot of its first screen in
``_build/screenshots/`` (``book/intro.html`` -> ``book__intro.png``), drawn at 3/4 scale
(the 1280 px wide layout as a 960 px wide image). With ``COURSEKIT_FULL_SCREENSHOTS=1`` the
screenshot is of the whole page instead, for a reviewer who wants to read every page as an
image: the pages are up to 36,000 px tall, and drawing one whole costs about 1.8 s against
0.1 s for the first screen, a tenth of ``make test``'s browser time, so it is not the default.
``index.html`` (a redirect written by Jupyter Book) is checked to land on the
root page, and any built page not in ``_toc.yml`` is checked too.

Needs Chromium at ``/usr/bin/chromium`` (``apt-get install chromium``) and the
``playwright`` Python package; without them the tests are skipped, except when
the ``CI`` environment variable is set, where that is a failure.
"""

from __future__ import annotations

import functools
import os
import shutil
from dataclasses import dataclass, field
from html.parser import HTMLParser
from pathlib import Path, PurePosixPath
from typing import Any
from urllib.parse import unquote, urljoin, urlsplit

import pytest
import yaml

ROOT = Path(__file__).resolve().parent.parent

from axe_check import axe_if_installed, failing, run_axe  # noqa: E402
from conftest import CHROMIUM_ARGS, CHROMIUM_PATH, Chromium, serve_directory  # noqa: E402,F401
VIEWPORT = {"width": 1280, "height": 900}
#: A phone (issue 22): every page is checked again at this size, and screenshotted.
PHONE = {"width": 390, "height": 844}
#: The smallest text a page may show, CSS px (issue 22).
MIN_TEXT_PX = 9.0
#: Where the kernels of the test run and of the book build log the figures they show.
FIGURE_LOG = ROOT / "_build" / "figures"
SCREENSHOT_SCALE = 0.75   # device pixels per CSS pixel: the layout is the same
#: A deadline for each condition a page step waits for (loaded, typeset, images decoded): the
#: step returns as soon as its condition holds, so this only bounds how long a broken page
#: takes to be reported, and it is generous, for a machine busy with other work.
TIMEOUT_MS = 120_000
MATHJAX_START_TIMEOUT_MS = TIMEOUT_MS

#: Folders of the HTML output that hold assets, not pages.
NON_PAGE_DIRS = {"_static", "_sources", "_images", "_downloads"}
#: Pages Sphinx generates: checked in the browser, but not screenshotted.
GENERATED_PAGES = ["genindex.html", "search.html"]
#: Jupyter Book writes this as a ``<meta http-equiv="Refresh">`` to the root page.
REDIRECT_PAGE = "index.html"
MATHJAX_DIR = "_static/mathjax/"
MATHJAX_ENTRY = MATHJAX_DIR + "tex-chtml.js"

pytestmark = pytest.mark.browser

#: Budgets in bytes (issue 14): every page, all it loads; the explorer page.
PAGE_BUDGET_BYTES = 5_000_000
EXPLORER_PAGE = "notebooks/05_root_locus_design.html"
#: Every page with a browser module, and the module it must load (each held to the explorer page's budgets):
#: chapter 5's explorer, chapter 7's twin explorer, the design studio of chapters 10 and 12.
INTERACTIVE_PAGES = {EXPLORER_PAGE: "_static/coursekit-explorer.js",
                     "notebooks/07_firmware_twin.html": "_static/coursekit-twin.js",
                     "notebooks/10_balancing.html": "_static/coursekit-studio.js",
                     "notebooks/12_propeller_tuning.html": "_static/coursekit-studio.js"}
EXPLORER_BUDGET_BYTES = 3_000_000
EXPLORER_OWN_BUDGET_BYTES = 3_000_000
EXPLORER_MODULE = "_static/coursekit-explorer.js"
#: Where the site's shared assets live (loaded by every page, cached by the browser).
SHARED_PREFIXES = ("_static/", "searchindex.js")


# --------------------------------------------------------------------------- pages


def _docname_to_html(docname: str) -> str:
    path = PurePosixPath(docname.strip().lstrip("./"))
    if path.suffix in {".md", ".ipynb", ".rst", ".myst", ".py"}:
        path = path.with_suffix("")
    return f"{path}.html"


def toc_pages(root: Path = ROOT) -> list[str]:
    """The HTML pages ``_toc.yml`` promises, root page first, e.g. ``book/intro.html``.

    ``glob:`` and ``url:`` entries are not expanded here; pages they produce are
    still found by :func:`test_pages_not_in_toc`, which walks the build.
    """
    toc = yaml.safe_load((root / "_toc.yml").read_text(encoding="utf-8"))
    docnames: list[str] = [toc["root"]]

    def walk(node: Any) -> None:
        if isinstance(node, dict):
            if isinstance(node.get("file"), str):
                docnames.append(node["file"])
            for key, value in node.items():
                if key != "file":
                    walk(value)
        elif isinstance(node, list):
            for item in node:
                walk(item)

    walk({key: value for key, value in toc.items() if key != "root"})
    return list(dict.fromkeys(_docname_to_html(name) for name in docnames))


def built_pages(html_dir: Path) -> list[str]:
    """Every HTML page in the build (assets folders, genindex and search left out)."""
    pages = []
    for path in sorted(html_dir.rglob("*.html")):
        rel = path.relative_to(html_dir)
        if NON_PAGE_DIRS.intersection(rel.parts[:-1]):
            continue
        if rel.as_posix() in GENERATED_PAGES:
            continue
        pages.append(rel.as_posix())
    return pages


def screenshot_name(rel: str) -> str:
    stem = rel[: -len(".html")] if rel.endswith(".html") else rel
    return stem.replace("/", "__") + ".png"


TOC_PAGES = toc_pages()


# ----------------------------------------------------------------- static anchors


class _IdCollector(HTMLParser):
    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.ids: set[str] = set()

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        for name, value in attrs:
            if value is not None and (name == "id" or (name == "name" and tag == "a")):
                self.ids.add(value)


@functools.lru_cache(maxsize=None)
def _ids_in(path: Path) -> frozenset[str]:
    parser = _IdCollector()
    parser.feed(path.read_text(encoding="utf-8", errors="replace"))
    parser.close()
    return frozenset(parser.ids)


# ------------------------------------------------------------------------ fixtures


@dataclass
class Site:
    html_dir: Path
    base_url: str | None        # "http://127.0.0.1:PORT/", or None if nothing to serve
    problem: str | None         # why the build cannot be browsed, if it cannot

    def url(self, rel: str) -> str:
        assert self.base_url is not None
        return self.base_url + rel

    def require(self) -> None:
        if self.problem:
            pytest.fail(self.problem, pytrace=False)


def _build_problem(built_book: Any) -> str | None:
    index = built_book.html_dir / "index.html"
    if built_book.returncode in (0, None) and index.is_file():
        return None
    why = (f"the book build failed (exit code {built_book.returncode})"
           if built_book.returncode not in (0, None)
           else f"the book build wrote no {index}")
    log = built_book.log[:3000] if built_book.log else "(no log)"
    return (f"cannot check the book in a browser: {why}. "
            f"See the build log (first 3000 characters):\n{log}")


@pytest.fixture(scope="session")
def site(built_book: Any):
    """Serve ``built_book.html_dir`` on 127.0.0.1 for the whole session."""
    problem = _build_problem(built_book)
    html_dir = built_book.html_dir
    if not html_dir.is_dir():
        yield Site(html_dir, None, problem or f"{html_dir} does not exist")
        return
    with serve_directory(html_dir) as base_url:
        yield Site(html_dir, base_url, problem)


# ----------------------------------------------------------------------- the check


@dataclass
class PageReport:
    rel: str
    problems: list[str] = field(default_factory=list)
    #: every resource the page loaded (the page itself first): path -> (transferred, decoded)
    resources: dict[str, tuple[int, int]] = field(default_factory=dict)

    def add(self, kind: str, detail: str) -> None:
        self.problems.append(f"[{kind}] {detail}")

    def weight(self) -> dict[str, Any]:
        """Bytes transferred (compressed, with headers) and decoded, in total, for the
        page's own files and for the shared assets."""
        def total(keys: list[str], i: int) -> int:
            return sum(self.resources[k][i] for k in keys)

        shared = [k for k in self.resources if k.startswith(SHARED_PREFIXES)]
        own = [k for k in self.resources if k not in shared]
        return {"page": self.rel, "requests": len(self.resources),
                "transferred": total(list(self.resources), 0), "decoded": total(list(self.resources), 1),
                "own_decoded": total(own, 1), "shared_decoded": total(shared, 1),
                "largest": sorted(((v[1], k) for k, v in self.resources.items()), reverse=True)[:3]}


def _weigh(responses: list[Any], base: str, report: PageReport) -> None:
    for response in responses:
        url = response.url.split("#", 1)[0].split("?", 1)[0]
        if not url.startswith(base) or response.status >= 300:
            continue
        try:
            sizes = response.request.sizes()
            decoded = len(response.body())
        except Exception as exc:  # noqa: BLE001 - a response the browser dropped
            report.add("weight", f"could not measure {url}: {exc}")
            continue
        transferred = sizes["responseBodySize"] + sizes["responseHeadersSize"]
        report.resources[url[len(base):] or "index.html"] = (transferred, decoded)


def _check_weight(report: PageReport) -> None:
    w = report.weight()
    mb = lambda n: f"{n / 1e6:.2f} MB"  # noqa: E731
    largest = ", ".join(f"{k} {mb(n)}" for n, k in w["largest"])
    if w["transferred"] > PAGE_BUDGET_BYTES or w["decoded"] > PAGE_BUDGET_BYTES:
        report.add("weight", f"the page loads {mb(w['transferred'])} transferred, {mb(w['decoded'])} "
                             f"decoded, over the {mb(PAGE_BUDGET_BYTES)} budget (largest: {largest})")
    if report.rel in INTERACTIVE_PAGES:
        module = INTERACTIVE_PAGES[report.rel]
        if w["transferred"] > EXPLORER_BUDGET_BYTES:
            report.add("weight", f"the interactive page loads {mb(w['transferred'])} transferred, over "
                                 f"its {mb(EXPLORER_BUDGET_BYTES)} budget (largest: {largest})")
        if w["own_decoded"] > EXPLORER_OWN_BUDGET_BYTES:
            report.add("weight", f"the interactive page's own files are {mb(w['own_decoded'])}, over "
                                 f"{mb(EXPLORER_OWN_BUDGET_BYTES)}")
        if module not in report.resources:
            report.add("weight", f"the interactive page did not load {module} "
                                 f"({mb(w['transferred'])} transferred in {w['requests']} requests)")


_MATH_JS = r"""
() => {
  const items = [];
  const md = window.MathJax && MathJax.startup && MathJax.startup.document;
  if (md && md.math) { for (const item of md.math) items.push(item); }
  const sourceOf = (el) => {
    for (const item of items) {
      if (item.typesetRoot && el.contains(item.typesetRoot)) return item.math;
    }
    const copy = el.cloneNode(true);
    copy.querySelectorAll('.eqno').forEach(n => n.remove());
    return copy.textContent;
  };
  const els = Array.from(document.querySelectorAll('div.math, span.math'))
    .filter(el => !el.parentElement || !el.parentElement.closest('div.math, span.math'));
  return {
    elements: els.map((el, i) => {
      const err = el.querySelector('mjx-merror, merror, [data-mjx-error]');
      // MathJax's `noundefined` extension shows an unknown macro as red text, not an error.
      const undefinedMacros = Array.from(
          el.querySelectorAll('mtext[mathcolor="red"], mjx-mtext[style*="color: red"]'))
        .map(t => t.textContent).filter(t => t.startsWith('\\'));
      return {
        index: i,
        tag: el.tagName.toLowerCase(),
        id: el.id || (el.closest('[id]') ? el.closest('[id]').id : ''),
        typeset: el.querySelector('mjx-container') !== null,
        error: err ? (err.getAttribute('data-mjx-error') || err.textContent || 'TeX error') : null,
        undefinedMacros: Array.from(new Set(undefinedMacros)),
        source: (sourceOf(el) || '').trim().slice(0, 160),
      };
    }),
    strayErrors: Array.from(document.querySelectorAll('mjx-merror'))
      .filter(e => !e.closest('div.math, span.math'))
      .map(e => e.getAttribute('data-mjx-error') || e.textContent),
    scripts: Array.from(document.scripts).map(s => s.src).filter(s => /mathjax/i.test(s)),
    resources: performance.getEntriesByType('resource').map(r => r.name)
      .filter(n => /mathjax/i.test(n)),
    hasMathJax: !!(window.MathJax && MathJax.startup),
  };
}
"""

_MATHJAX_DONE_JS = """
async (timeoutMs) => {
  if (!(window.MathJax && MathJax.startup)) return 'done';
  const timeout = new Promise(done => setTimeout(() => done(`timed out after ${timeoutMs} ms`),
                                                 timeoutMs));
  const finished = MathJax.startup.promise.then(() => 'done', err => `rejected: ${err}`);
  return Promise.race([finished, timeout]);
}
"""

_IMAGES_JS = """
async (timeoutMs) => {
  const imgs = Array.from(document.images);
  for (const img of imgs) { if (img.loading === 'lazy') img.loading = 'eager'; }
  await Promise.all(imgs.map(img => img.complete ? null : new Promise(done => {
    img.addEventListener('load', done, {once: true});
    img.addEventListener('error', done, {once: true});
    setTimeout(done, timeoutMs);
  })));
  return imgs.filter(img => !(img.complete && img.naturalWidth > 0))
    .map(img => ({src: img.currentSrc || img.src, attr: img.getAttribute('src') || '',
                  alt: img.alt || ''}));
}
"""

# A matplotlib figure shown as its text repr means the kernel had no inline backend
# (for example MPLBACKEND=Agg in the build's environment), so the plot is missing.
# A code cell whose shown source calls plt.show() but whose output has no image lost
# its plot the same way (with a non-inline backend plt.show() prints nothing at all).
_FIGURE_TEXT_JS = r"""
() => ({
  asText: Array.from(document.querySelectorAll('.cell_output pre, div.output pre'))
    .map(pre => pre.textContent.trim())
    .filter(t => /^<Figure size [\d.]+x[\d.]+ with \d+ Axes>$/m.test(t))
    .map(t => t.slice(0, 200)),
  showWithoutImage: Array.from(document.querySelectorAll('div.cell'))
    .filter(cell => {
      const input = cell.querySelector('.cell_input');
      return input && /\bplt\.show\(\s*\)/.test(input.textContent)
        && !cell.querySelector('.cell_output img, .cell_output svg, .cell_output canvas');
    })
    .map(cell => {
      const lines = cell.querySelector('.cell_input').textContent.trim().split('\n');
      return (cell.id ? `#${cell.id}: ` : '') + lines.slice(0, 2).join(' | ').slice(0, 160);
    }),
})
"""

_LINKS_JS = """
() => ({
  links: Array.from(document.querySelectorAll('a[href]'))
    .map(a => ({href: a.href, attr: a.getAttribute('href')})),
  ids: Array.from(document.querySelectorAll('[id], a[name]')).map(e => e.id || e.name),
})
"""


def _check_math(page: Any, site: Site, report: PageReport) -> None:
    # Sphinx loads tex-chtml.js with `defer` after an inline `window.MathJax = {config}`,
    # so by the load event MathJax.startup exists, unless the script failed to load.
    try:
        page.wait_for_function(
            "() => !window.MathJax || (window.MathJax.startup && window.MathJax.startup.promise)",
            timeout=MATHJAX_START_TIMEOUT_MS)
    except Exception as exc:  # playwright TimeoutError
        report.add("mathjax", f"MathJax never started (did tex-chtml.js load?): {exc}")
    else:
        outcome = page.evaluate(_MATHJAX_DONE_JS, TIMEOUT_MS)
        if outcome != "done":
            report.add("mathjax", f"MathJax did not finish typesetting: {outcome}")
    info = page.evaluate(_MATH_JS)
    elements = info["elements"]
    for el in elements:
        where = f"{el['tag']}.math #{el['index'] + 1}" + (f" (in #{el['id']})" if el["id"] else "")
        if not el["typeset"]:
            report.add("math", f"{where} was not typeset by MathJax: {el['source']!r}")
        if el["error"]:
            report.add("math", f"{where}: TeX error {el['error']!r} in {el['source']!r}")
        for macro in el["undefinedMacros"]:
            report.add("math", f"{where}: undefined TeX macro {macro} (shown in red) "
                               f"in {el['source']!r}")
    for err in info["strayErrors"]:
        report.add("math", f"MathJax error outside a .math element: {err!r}")
    if not elements:
        return
    local = site.url(MATHJAX_DIR)
    # Sphinx appends a cache-busting "?v=<hash>" to local scripts
    if site.url(MATHJAX_ENTRY) not in [u.split("?", 1)[0] for u in info["scripts"]]:
        report.add("mathjax", f"page has math but no <script src=...{MATHJAX_ENTRY}>; "
                              f"MathJax scripts: {info['scripts']}")
    for url in dict.fromkeys(info["scripts"] + info["resources"]):
        if not url.startswith(local):
            report.add("mathjax", f"MathJax file loaded from outside the book's "
                                  f"{MATHJAX_DIR}: {url}")
    if not info["hasMathJax"]:
        report.add("mathjax", "page has math but window.MathJax.startup does not exist")


def _check_images(page: Any, report: PageReport) -> None:
    for img in page.evaluate(_IMAGES_JS, TIMEOUT_MS):
        report.add("image", f"image did not load: {img['src']} (src={img['attr']!r}, "
                            f"alt={img['alt']!r})")


def _check_figures(page: Any, report: PageReport) -> None:
    found = page.evaluate(_FIGURE_TEXT_JS)
    hint = "was the kernel's matplotlib backend non-inline, e.g. MPLBACKEND=Agg in the build?"
    for text in found["asText"]:
        report.add("figure", f"a notebook output shows a matplotlib figure as text, not as "
                             f"an image ({text!r}): {hint}")
    for cell in found["showWithoutImage"]:
        report.add("figure", f"a code cell calls plt.show() but its output has no image "
                             f"({cell!r}): {hint}")


def _target_file(site: Site, path: str) -> tuple[str, Path]:
    rel = unquote(path).lstrip("/")
    target = site.html_dir / rel
    if rel == "" or rel.endswith("/") or target.is_dir():
        rel = (rel.rstrip("/") + "/index.html").lstrip("/")
        target = site.html_dir / rel
    return rel, target


def _check_links(page: Any, site: Site, report: PageReport, page_url: str) -> None:
    data = page.evaluate(_LINKS_JS)
    live_ids = set(data["ids"])
    origin = urlsplit(site.url(""))
    here = urlsplit(page_url)
    html_root = site.html_dir.resolve()
    seen: set[str] = set()
    for link in data["links"]:
        url = urljoin(page_url, link["href"])
        parts = urlsplit(url)
        if (parts.scheme, parts.netloc) != (origin.scheme, origin.netloc):
            continue  # external, mailto:, javascript:, data: ...
        if url in seen:
            continue
        seen.add(url)
        rel, target = _target_file(site, parts.path)
        resolved = target.resolve()
        if html_root not in resolved.parents and resolved != html_root:
            report.add("link", f"href={link['attr']!r} points outside the book: {url}")
            continue
        if not target.is_file():
            report.add("link", f"href={link['attr']!r} -> /{rel}: no such file in the build")
            continue
        fragment = unquote(parts.fragment)
        if not fragment or not rel.endswith(".html"):
            continue
        ids = set(_ids_in(target))
        if parts.path == here.path:
            ids |= live_ids  # ids added by scripts on this very page count too
        if fragment not in ids:
            report.add("anchor", f"href={link['attr']!r} -> /{rel}#{fragment}: "
                                 f"no id={fragment!r} in {rel}")


def _check_axe(page: Any, axe_source: str, report: PageReport) -> None:
    """axe-core's serious and critical violations on the page (tests/axe_check.py)."""
    for v in failing(run_axe(page, axe_source)):
        report.add("axe", "\n".join(v.lines(report.rel)))


#: Whole-page screenshots (``COURSEKIT_FULL_SCREENSHOTS=1``) instead of the first screen's.
FULL_SCREENSHOTS = os.environ.get("COURSEKIT_FULL_SCREENSHOTS", "") == "1"


def check_page(browser: Any, site: Site, rel: str, *, screenshot_dir: Path | None,
               expect_url: str | None = None, axe_source: str | None = None) -> PageReport:
    """Load ``rel`` in a fresh browser context and run every check on it (axe-core's too,
    given its source)."""
    report = PageReport(rel)
    base = site.url("")
    context = browser.new_context(viewport=VIEWPORT, device_scale_factor=SCREENSHOT_SCALE)
    blocked: set[str] = set()

    def route(route: Any) -> None:
        url = route.request.url
        if url.startswith(base) or url.startswith("data:") or url.startswith("blob:"):
            route.continue_()
        else:
            blocked.add(url)
            report.add("offline", f"page tried to load a resource from another host "
                                  f"(blocked): {url}")
            route.abort()

    context.route("**/*", route)
    page = context.new_page()
    page.set_default_timeout(TIMEOUT_MS)

    def on_console(msg: Any) -> None:
        if msg.type == "error":
            loc = msg.location or {}
            where = loc.get("url", "")
            if where in blocked:
                return  # "Failed to load resource" for a request already reported
            if loc.get("lineNumber") is not None and where:
                where += f":{loc['lineNumber']}"
            report.add("console", f"{msg.text}" + (f" (at {where})" if where else ""))

    def on_request_failed(request: Any) -> None:
        if request.url in blocked:
            return
        report.add("request", f"request failed ({request.failure}): {request.url}")

    responses: list[Any] = []

    def on_response(response: Any) -> None:
        responses.append(response)
        if response.status >= 400:
            report.add("http", f"HTTP {response.status} for {response.url}")

    page.on("console", on_console)
    page.on("pageerror", lambda exc: report.add("pageerror", f"uncaught {exc}"))
    page.on("requestfailed", on_request_failed)
    page.on("response", on_response)
    try:
        page.goto(site.url(rel), wait_until="load")
        if expect_url is not None:
            page.wait_for_url(expect_url, wait_until="load")
        _check_math(page, site, report)
        page.evaluate("() => document.fonts.ready.then(() => true)")
        _check_images(page, report)
        _check_figures(page, report)
        _check_links(page, site, report, page.url)
        if axe_source is not None:
            _check_axe(page, axe_source, report)
        if screenshot_dir is not None:
            screenshot_dir.mkdir(parents=True, exist_ok=True)
            page.screenshot(path=str(screenshot_dir / screenshot_name(rel)), full_page=FULL_SCREENSHOTS)
        if expect_url is None:  # a redirect's first document is gone once it navigates
            _weigh(responses, base, report)
            _check_layout(page, report, VIEWPORT["width"])
            _check_figure_text(page, site, report, VIEWPORT["width"])
            page.set_viewport_size(PHONE)
            _check_layout(page, report, PHONE["width"])
            _check_figure_text(page, site, report, PHONE["width"])
            if screenshot_dir is not None:
                page.evaluate("() => window.scrollTo(0, 0)")
                page.screenshot(path=str(screenshot_dir / screenshot_name(rel).replace(".png", "__phone.png")),
                                full_page=FULL_SCREENSHOTS)
    except Exception as exc:  # a timeout or a crashed page: report it with the rest
        report.add("browser", f"{type(exc).__name__}: {exc}")
    finally:
        context.close()
    return report


_LAYOUT_JS = """(minPx) => {
  const root = document.documentElement;
  const out = {width: root.clientWidth, scrollWidth: root.scrollWidth, unmarked: [], small: []};
  for (const table of document.querySelectorAll("article table")) {
    const r = table.getBoundingClientRect();
    if (r.width === 0) continue;
    let box = table.parentElement;
    while (box && box.tagName !== "ARTICLE" && !["auto", "scroll"].includes(getComputedStyle(box).overflowX)) {
      box = box.parentElement;
    }
    const scrolls = box && box.tagName !== "ARTICLE" && box.scrollWidth > box.clientWidth + 1;
    if (scrolls && !box.classList.contains("%(cls)s")) {
      out.unmarked.push((table.querySelector("th, td") || table).textContent.trim().slice(0, 40));
    }
  }
  const walker = document.createTreeWalker(document.querySelector("article") || document.body, NodeFilter.SHOW_TEXT);
  while (walker.nextNode()) {
    const node = walker.currentNode;
    if (!node.textContent.trim()) continue;
    const el = node.parentElement;
    if (!el || el.getClientRects().length === 0) continue;
    const size = parseFloat(getComputedStyle(el).fontSize);
    if (size < minPx) out.small.push(size.toFixed(1) + " px: " + node.textContent.trim().slice(0, 30));
  }
  out.small = out.small.slice(0, 5);
  out.targets = [];
  for (const el of document.querySelectorAll(".ckx button, .ckx input")) {
    const r = el.getBoundingClientRect();
    if (r.width === 0) continue;
    const label = el.textContent.trim() || el.getAttribute("aria-labelledby") || el.type;
    if (r.height < 40) out.targets.push(`${label} is ${r.height.toFixed(0)} px tall`);
    if (el.type === "text" && parseFloat(getComputedStyle(el).fontSize) < 16) out.targets.push(`${label}: input text under 16 px`);
  }
  return out;
}""" % {"cls": "coursekit-scrolls"}


def _check_layout(page: Any, report: PageReport, width: int) -> None:
    """At the page's present width (every dropdown open): the page is no wider than the viewport,
    every table wider than its box sits in a box marked as scrolling (the cue a reader sees,
    :mod:`coursekit.sphinx_layout`), no text is under :data:`MIN_TEXT_PX`, and the explorer's
    buttons and inputs are at least 40 px tall, with 16 px input text (a tap does not zoom)."""
    loaded = page.evaluate("() => !!document.querySelector('script[src*=\"coursekit-layout.js\"]') || "
                           "document.documentElement.dataset.coursekitLayout !== undefined")
    if not loaded:
        report.add("layout", "the page does not load _static/coursekit-layout.js (coursekit.sphinx_layout)")
        return
    page.evaluate("() => document.querySelectorAll('article details').forEach(d => { d.open = true; })")
    page.evaluate("() => window.dispatchEvent(new Event('resize'))")
    page.wait_for_function("w => document.documentElement.dataset.coursekitLayout === String(w)", arg=width)
    found = page.evaluate(_LAYOUT_JS, MIN_TEXT_PX)
    if found["scrollWidth"] > found["width"] + 1:
        report.add("layout", f"at {width} px the page is {found['scrollWidth']} px wide")
    for head in found["unmarked"]:
        report.add("layout", f"at {width} px a table scrolls with no cue: {head!r}")
    for small in found["small"]:
        report.add("layout", f"at {width} px text under {MIN_TEXT_PX:g} px: {small}")
    for target in found["targets"]:  # the explorer's controls, for a finger (and no zoom on a tap)
        report.add("layout", f"at {width} px an explorer control is too small to tap: {target}")


_OUTPUT_IMAGES_JS = """() => [...document.querySelectorAll("article .cell_output img")].map(img => ({
  src: img.currentSrc || img.src, alt: img.alt.slice(0, 50), shown: img.getBoundingClientRect().width,
  natural: img.naturalWidth}))"""


def _check_figure_text(page: Any, site: Site, report: PageReport, width: int) -> None:
    """Each figure a notebook output shows, at the width it is shown at now: its smallest text (from
    the record its kernel wrote, :mod:`coursekit.views.figure_log`) is at least :data:`MIN_TEXT_PX`.
    Run after :func:`_check_layout`, which opens every dropdown."""
    from coursekit.views.figure_log import read_record

    for img in page.evaluate(_OUTPUT_IMAGES_JS):
        rel, target = _target_file(site, urlsplit(img["src"]).path)
        if not target.is_file() or not img["natural"]:
            continue                                    # reported by _check_images
        record = read_record(FIGURE_LOG, target.read_bytes())
        if record is None:
            report.add("figure", f"no kernel logged the figure {rel} (in {FIGURE_LOG}): its text cannot be checked")
            continue
        px = record.min_font_px * img["shown"] / img["natural"]
        if img["shown"] and px < MIN_TEXT_PX:
            report.add("figure", f"at {width} px the figure {rel} ({img['alt']!r}...) is shown {img['shown']:.0f} px wide "
                                 f"({img['natural']} px natural): its text {record.min_font_text[:30]!r} "
                                 f"is {px:.1f} CSS px, under {MIN_TEXT_PX:g}")


def _fail_if_problems(reports: list[PageReport]) -> None:
    bad = [r for r in reports if r.problems]
    if bad:
        lines = []
        for r in bad:
            lines.append(f"{r.rel}: {len(r.problems)} problem(s)")
            lines.extend(f"  {p}" for p in r.problems)
        pytest.fail("\n".join(lines), pytrace=False)


# --------------------------------------------------------------------------- tests


#: Every page the browser checks, in two halves: this file checks ``PAGES[0::2]`` and
#: ``tests/test_browser_pages.py`` ``PAGES[1::2]``, so that two pytest-xdist workers share them
#: (``--dist loadfile`` keeps a file on one worker; one file alone was the run's longest chain).
PAGES = TOC_PAGES + GENERATED_PAGES


def check_one_page(rel: str, site: Site, chromium: Chromium, built_book: Any,
                   record_property: Any) -> None:
    """No errors, math typeset, images loaded, links and anchors resolve, no serious or
    critical axe-core violation, weight within budget; screenshot."""
    site.require()
    browser = chromium.require()
    assert (site.html_dir / rel).is_file(), (
        f"{rel} is listed in _toc.yml but is not in the build ({site.html_dir})")
    shots = None if rel in GENERATED_PAGES else built_book.screenshots_dir
    report = check_page(browser, site, rel, screenshot_dir=shots, axe_source=axe_if_installed())
    if report.resources:
        record_property("page_weight", report.weight())
        _check_weight(report)
    else:
        report.add("weight", "no response was measured")
    _fail_if_problems([report])


@pytest.mark.parametrize("rel", PAGES[0::2])
def test_page(rel: str, site: Site, chromium: Chromium, built_book: Any,
              record_property: Any) -> None:
    """:func:`check_one_page` on the first half of the pages."""
    check_one_page(rel, site, chromium, built_book, record_property)


def test_the_two_halves_check_every_page_once() -> None:
    import test_browser_pages

    halves = PAGES[0::2] + test_browser_pages.SECOND_HALF
    assert sorted(halves) == sorted(PAGES) and len(halves) == len(set(halves))


def test_pages_not_in_toc(site: Site, chromium: Chromium, built_book: Any) -> None:
    """Any other page found in the build (an orphan, a glob entry) gets the same checks."""
    site.require()
    browser = chromium.require()
    listed = set(TOC_PAGES) | {REDIRECT_PAGE}
    extra = [rel for rel in built_pages(site.html_dir) if rel not in listed]
    axe = axe_if_installed() if extra else None
    reports = [check_page(browser, site, rel, screenshot_dir=built_book.screenshots_dir, axe_source=axe)
               for rel in extra]
    for report in reports:
        _check_weight(report)
    _fail_if_problems(reports)


# --------------------------------------------------------------------------- the phone layout

_LAYOUT_PAGE = """<!doctype html><html><head><meta name="viewport" content="width=device-width">
<style>{css}</style><script>{js}</script></head><body><article>
<p>The loop is drawn by <code class="docutils literal notranslate"><span class="pre">{name}</span></code>.</p>
<div class="cell_output"><div class="output text_html"><table><tr>{cells}</tr></table></div></div>
{extra}</article></body></html>"""


def _layout_problems(chromium: Chromium, tmp_path: Path, *, css: str, js: str, extra: str = "") -> list[str]:
    name = "coursekit.views.figures.block_diagrams.continuous_loop_with_a_long_name"
    cells = "".join(f"<td>column{i}_{'x' * 30}</td>" for i in range(8))
    (tmp_path / "page.html").write_text(_LAYOUT_PAGE.format(css=css, js=js, name=name, cells=cells, extra=extra))
    browser = chromium.require()
    report = PageReport("page.html")
    with serve_directory(tmp_path, name="layout-http") as base:
        context = browser.new_context(viewport=PHONE)
        try:
            page = context.new_page()
            page.set_default_timeout(TIMEOUT_MS)
            page.goto(base + "page.html", wait_until="load")
            if not js:  # without the course's script nothing marks the page: mark it by hand
                page.evaluate("() => { document.documentElement.dataset.coursekitLayout = String(innerWidth); }")
            _check_layout(page, report, PHONE["width"])
        finally:
            context.close()
    return report.problems


def test_the_phone_layout_check_fails_on_overflow_and_an_unmarked_table(chromium: Chromium, tmp_path: Path) -> None:
    """Issue 22: without the course's stylesheet and script, a long inline code name makes the
    page wider than the phone, and a wide table scrolls with no cue; tiny text is caught too."""
    theme_only = "article div.cell_output div.output { overflow-x: auto; }"  # what MyST-NB's CSS does
    problems = _layout_problems(chromium, tmp_path, css=theme_only, js="",
                                extra='<p style="font-size:7px">a caption too small to read</p>')
    text = "\n".join(problems)
    assert "the page is" in text and "px wide" in text, text
    assert "a table scrolls with no cue" in text, text
    assert "text under 9 px: 7.0 px" in text, text


def test_the_course_layout_fits_a_phone(chromium: Chromium, tmp_path: Path) -> None:
    """With :mod:`coursekit.sphinx_layout`'s stylesheet and script the same page fits 390 px,
    and the wide table's box is marked (so the reader sees the cue)."""
    from coursekit import sphinx_layout

    assert _layout_problems(chromium, tmp_path, css=sphinx_layout.CSS, js=sphinx_layout.JS) == []
