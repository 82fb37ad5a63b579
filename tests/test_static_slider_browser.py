"""The static root-locus explorer works in the built book: headless Chromium moves its slider.

Opens ``notebooks/05_root_locus_design.html`` from a local HTTP server (the book built once
per session by the ``built_book`` fixture of ``tests/conftest.py``) and checks that

* the page loads without console errors, failed requests or requests to other hosts;
* plotly.js is loaded once, from the book's own ``_static/plotly/``, and every figure drew;
* moving the first figure's slider (a click on one of its steps) changes the plotted
  root locus, the step response and the title, and the new data is the precomputed frame;
* (the page's weight, shared assets included, is checked and reported with every other
  page's by ``tests/test_browser.py``).

Screenshots before and after are saved in ``_build/screenshots/`` (``05_slider_before.png``,
``05_slider_after.png``). Needs Chromium at ``/usr/bin/chromium`` and the ``playwright``
package; without them the test is skipped, except when the ``CI`` environment variable is
set, where that is a failure.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import pytest

from conftest import CHROMIUM_ARGS, CHROMIUM_PATH, serve_directory  # noqa: F401

pytestmark = pytest.mark.browser

PAGE = "notebooks/05_root_locus_design.html"
TIMEOUT_MS = 20_000


@pytest.fixture(scope="module")
def server(built_book: Any):
    html_dir = built_book.html_dir
    if built_book.returncode not in (0, None) or not (html_dir / "index.html").is_file():
        pytest.fail(f"the book build failed (exit code {built_book.returncode}); log:\n"
                    f"{built_book.log[:3000]}", pytrace=False)
    if not (html_dir / PAGE).is_file():
        pytest.fail(f"{PAGE} is not in the build ({html_dir}): is the chapter in _toc.yml?",
                    pytrace=False)
    with serve_directory(html_dir, name="book-http-05") as base_url:
        yield base_url


def _missing(reason: str) -> None:
    if os.environ.get("CI"):
        pytest.fail(f"{reason} (CI is set, so this is a failure, not a skip)", pytrace=False)
    pytest.skip(reason)


@pytest.fixture(scope="module")
def browser(chromium: Any):
    """The session's one headless Chromium (tests/conftest.py): two Playwright sync
    drivers cannot run in one thread."""
    if chromium.missing:
        _missing(chromium.missing)
    return chromium.browser


class _Watch:
    """Console errors, failed requests and off-site requests of one page."""

    def __init__(self, context: Any, page: Any, base: str) -> None:
        self.problems: list[str] = []
        self.blocked: set[str] = set()

        def route(r: Any) -> None:
            url = r.request.url
            if url.startswith(base) or url.startswith(("data:", "blob:")):
                r.continue_()
            else:
                self.blocked.add(url)
                self.problems.append(f"request to another host (blocked): {url}")
                r.abort()

        def console(msg: Any) -> None:
            if msg.type == "error" and (msg.location or {}).get("url", "") not in self.blocked:
                where = (msg.location or {}).get("url", "")
                if where.endswith("/favicon.ico"):  # the browser asks for it; the book has none
                    return
                self.problems.append(f"console error: {msg.text} ({where})")

        def response(resp: Any) -> None:
            if resp.status >= 400 and not resp.url.endswith("/favicon.ico"):
                self.problems.append(f"HTTP {resp.status} for {resp.url}")

        context.route("**/*", route)
        page.on("console", console)
        page.on("pageerror", lambda exc: self.problems.append(f"uncaught {exc}"))
        page.on("requestfailed", lambda req: req.url in self.blocked or self.problems.append(
            f"request failed ({req.failure}): {req.url}"))
        page.on("response", response)


_STATE_JS = """
(i) => {
  const gd = document.querySelectorAll('.plotly-graph-div')[i];
  const sum = (a) => { let s = 0; for (const v of a) { if (Number.isFinite(v)) s += v; } return s; };
  const f = gd._fullData;
  return {
    n: f.length,
    locusX: sum(f[1].x), locusY: sum(f[1].y), stepY: sum(f[7].y),
    locusLen: f[1].x.length,
    title: gd.layout.title.text,
    active: gd.layout.sliders[0].active,
    frames: (gd._transitionData && gd._transitionData._frames || []).length,
  };
}
"""

_FRAME_JS = """
([i, k]) => {
  const gd = document.querySelectorAll('.plotly-graph-div')[i];
  const fr = gd._transitionData._frames[k];
  const locus = fr.data[fr.traces.indexOf(1)];
  const arr = (v) => (v && v.bdata) ? Array.from(new Float32Array(
      Uint8Array.from(atob(v.bdata), c => c.charCodeAt(0)).buffer)) : Array.from(v);
  let s = 0; for (const v of arr(locus.x)) { if (Number.isFinite(v)) s += v; }
  return {name: fr.name, locusX: s, title: fr.layout.title.text};
}
"""

def _open(browser: Any, base: str, rel: str) -> tuple[Any, Any, _Watch]:
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    page = context.new_page()
    page.set_default_timeout(TIMEOUT_MS)
    watch = _Watch(context, page, base)
    page.goto(base + rel, wait_until="load")
    page.wait_for_function(
        "() => { const d = document.querySelectorAll('.plotly-graph-div');"
        " return d.length === 0 || Array.from(d).every(g => g._fullLayout); }")
    return context, page, watch


def test_static_slider_moves_the_figure(browser: Any, server: str, built_book: Any) -> None:
    context, page, watch = _open(browser, server, PAGE)
    shots = built_book.screenshots_dir
    shots.mkdir(parents=True, exist_ok=True)
    try:
        n_figures = page.evaluate("() => document.querySelectorAll('.plotly-graph-div').length")
        assert n_figures >= 4, f"expected the static explorers on the page, found {n_figures}"
        scripts = page.evaluate(
            "() => Array.from(document.scripts).map(s => s.src).filter(s => /plotly/i.test(s))")
        assert len(scripts) == 1 and "/_static/plotly/" in scripts[0], scripts
        assert page.evaluate("() => typeof window.Plotly === 'object' && !!Plotly.animate")
        for i in range(n_figures):
            s = page.evaluate(_STATE_JS, i)
            assert s["n"] == 8 and s["frames"] >= 2 and s["locusLen"] > 100, (i, s)

        fig = page.locator(".plotly-graph-div").first
        fig.scroll_into_view_if_needed()
        page.wait_for_timeout(300)
        fig.screenshot(path=str(shots / "05_slider_before.png"))
        before = page.evaluate(_STATE_JS, 0)

        # click the first step of the slider (a zero in the right half-plane), as a reader would
        rail = fig.locator("rect.slider-rail-rect")
        assert rail.count() == 1, "no slider drawn"
        box = rail.first.bounding_box()
        assert box is not None
        page.mouse.click(box["x"] + 2, box["y"] + box["height"] / 2)
        page.wait_for_function(f"(i) => document.querySelectorAll('.plotly-graph-div')[i]"
                               f".layout.sliders[0].active !== {before['active']}", arg=0)
        page.wait_for_timeout(300)
        after = page.evaluate(_STATE_JS, 0)
        fig.screenshot(path=str(shots / "05_slider_after.png"))

        assert after["active"] == 0
        assert after["locusX"] != before["locusX"] or after["locusY"] != before["locusY"], \
            "the root locus did not change"
        assert after["stepY"] != before["stepY"], "the step response did not change"
        assert after["title"] != before["title"], "the title (the numbers) did not change"
        frame = page.evaluate(_FRAME_JS, [0, 0])
        assert abs(frame["locusX"] - after["locusX"]) <= 1e-3 * max(1.0, abs(after["locusX"])), \
            "the plotted locus is not the precomputed frame"
        assert after["title"] == frame["title"]
        assert not watch.problems, "\n".join(watch.problems)
    finally:
        context.close()
