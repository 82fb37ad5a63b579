"""Accessibility of the built book (issue 12, item 10): axe-core on every page, alt text.

* **axe-core** (``node_modules/axe-core/axe.min.js``, installed by ``npm ci`` from
  ``package.json``; the helpers are in ``tests/axe_check.py``) runs on every page of the
  built book (those ``_toc.yml`` lists, ``genindex.html``, ``search.html`` and any other
  page in the build) inside ``tests/test_browser.py``'s visit of the page, once it has
  loaded and MathJax has typeset it, with its default rules (WCAG 2.0/2.1/2.2 A and AA,
  and best practices): one page load serves every check. A violation of impact
  *serious* or *critical* is a problem of the page, reported with the rule id, its
  impact and the CSS targets of the nodes (and axe's help link). Moderate and minor
  ones are not failures. Here, the checker is shown to fail on known violations.
* **Alt text**: every ``<img>`` in a page's content (``article.bd-article``) has an
  ``alt`` that is not empty and is not a file name or path. MyST-NB gives a notebook
  figure without ``mystnb.image.alt`` metadata the image's own path as its alt
  (``../_images/<sha256>.png``), which axe accepts but a screen reader reads out as
  a string of hex digits. This is a separate test, so its result reads on its own.

The fixes for what the course's tools write (the theme's search button, MyST-NB's
collapsed-cell toggle, docutils' citation list, link contrast in exercise boxes) are in
:mod:`coursekit.sphinx_a11y`; the first tests here show the checkers fail on a small
page with those very violations, and pass on the same markup once fixed.

Uses the server, page list and Chromium of ``tests/test_browser.py`` and
``tests/conftest.py``. The axe tests (marked ``browser``) are skipped without Chromium or
Playwright (or axe-core), except when the ``CI`` environment variable is set, where that
is a failure; the alt-text test reads the built HTML and needs no browser (marked
``book`` only); the checkers' own tests without a browser are unmarked.
"""

from __future__ import annotations

import re
from html.parser import HTMLParser
from pathlib import PurePosixPath
from typing import Any

import pytest

from axe_check import failing, report, require_axe, run_axe
from coursekit.sphinx_a11y import fix_body
from test_browser import (  # noqa: F401  (site is a fixture)
    GENERATED_PAGES,
    VIEWPORT,
    Site,
    built_pages,
    site,
)

# ---------------------------------------------------------------------- alt text

_IMAGE_SUFFIX = re.compile(r"\.(png|jpe?g|gif|svg|webp|bmp|tiff?)$", re.IGNORECASE)
_HEX_NAME = re.compile(r"^[0-9a-f]{16,}$", re.IGNORECASE)


def alt_problem(alt: str | None, src: str = "") -> str | None:
    """Why ``alt`` is not alt text for an image shown from ``src`` (``None`` if it is)."""
    if alt is None:
        return "has no alt attribute"
    text = alt.strip()
    if not text:
        return "has an empty alt"
    name = PurePosixPath(text.replace("\\", "/")).name
    if not any(c.isspace() for c in text) and (
            "/" in text or "\\" in text or _IMAGE_SUFFIX.search(text)
            or _HEX_NAME.match(PurePosixPath(name).stem)):
        return "has a file name or path as its alt (MyST-NB's default for a figure)"
    if src and (text == src or name == PurePosixPath(src.split("?", 1)[0]).name):
        return "has its own file name as its alt"
    return None


class _ContentImages(HTMLParser):
    """The ``<img>`` tags inside ``<article class="bd-article">`` (the page's content)."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.depth = 0  # how many <article> tags are open, counted from bd-article
        self.images: list[dict[str, str | None]] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        attr = dict(attrs)
        if tag == "article" and (self.depth or "bd-article" in (attr.get("class") or "").split()):
            self.depth += 1
        elif tag == "img" and self.depth:
            self.images.append(attr)

    handle_startendtag = handle_starttag

    def handle_endtag(self, tag: str) -> None:
        if tag == "article" and self.depth:
            self.depth -= 1


def content_images(html: str) -> list[dict[str, str | None]]:
    parser = _ContentImages()
    parser.feed(html)
    parser.close()
    return parser.images


def alt_problems(html: str) -> list[str]:
    """One line per content image of ``html`` whose alt text is missing or a file name."""
    found = []
    for img in content_images(html):
        src = img.get("src") or ""
        why = alt_problem(img.get("alt"), src)
        if why:
            alt = img.get("alt")
            found.append(f"{src}: {why}" + (f" (alt={alt!r})" if alt and alt != src else ""))
    return found


# ---------------------------------------------- the checkers fail on known violations

#: Markup as the course's tools write it: the theme's search button, MyST-NB's toggle
#: of a collapsed code cell and docutils' citation list.
KNOWN_BAD = """<!DOCTYPE html><html lang="en"><head><title>t</title></head><body><main>
<h1>Known violations</h1>
<button class="btn search-button-field" title="Search" aria-label="Search">
 <span>Search</span> <span><kbd>Ctrl</kbd>+<kbd>K</kbd></span></button>
<details class="hide above-input"><summary aria-label="Toggle hidden content">
<p class="collapsed">Show code cell source</p></summary><pre>x = 1</pre></details>
<div role="list" class="citation-list">
<div class="citation" id="id2" role="doc-biblioentry"><span class="label">1</span>
<p>A. Author. <em>A book</em>. 2021.</p></div></div>
</main></body></html>"""


def test_fix_body_rewrites_the_known_markup() -> None:
    fixed = fix_body(KNOWN_BAD)
    assert 'role="doc-biblioentry"' not in fixed and fixed.count('role="listitem"') == 1
    assert "<summary>" in fixed and "Toggle hidden content" not in fixed
    assert fix_body(fixed) == fixed


def test_alt_checker() -> None:
    bad = ["../_images/5a32f03a782437871a62f1842592c3fe9399d3f186f5b2ad3857cfa0da09663c.png",
           "figure.png", "_build/jupyter_execute/fig", "", "   ", None,
           "5a32f03a782437871a62f1842592c3fe"]
    for alt in bad:
        assert alt_problem(alt, "../_images/x.png") is not None, alt
    assert alt_problem("x.png", "../_images/x.png") is not None
    good = ["Root locus of the robot's loop: two branches cross into the right half-plane.",
            "Step response"]
    for alt in good:
        assert alt_problem(alt, "../_images/x.png") is None, alt
    page = ('<nav><img src="logo.png" alt="logo.png"></nav><article class="bd-article">'
            '<img src="../_images/a.png" alt="../_images/a.png"/><img src="b.png" '
            'alt="A step response settling in 2 s."><article><img src="c.png"></article>'
            '</article><img src="d.png">')
    problems = alt_problems(page)
    assert len(problems) == 2, problems
    assert "a.png" in problems[0] and "c.png" in problems[1]


@pytest.mark.browser
def test_axe_fails_on_known_violations_and_passes_once_fixed(chromium: Any) -> None:
    """The axe check reports the serious and critical violations of ``KNOWN_BAD`` (so the
    page tests can fail), and none once :func:`fix_body` and the search-button template
    have fixed that markup."""
    browser = chromium.require()
    axe_source = require_axe()
    context = browser.new_context(viewport=VIEWPORT)
    try:
        page = context.new_page()
        page.set_content(KNOWN_BAD)
        before = failing(run_axe(page, axe_source))
        found = {(v.rule, v.impact) for v in before}
        assert ("aria-required-children", "critical") in found, report({"KNOWN_BAD": before})
        assert ("label-content-name-mismatch", "serious") in found, report({"KNOWN_BAD": before})
        mismatch = next(v for v in before if v.rule == "label-content-name-mismatch")
        assert len(mismatch.targets) == 2  # the button and the summary
        text = report({"KNOWN_BAD": before})
        assert "aria-required-children (critical) on KNOWN_BAD" in text and ".citation-list" in text

        fixed = fix_body(KNOWN_BAD).replace(' aria-label="Search"', "")  # as the template does
        page.set_content(fixed)
        after = failing(run_axe(page, axe_source))
        assert not after, report({"fixed": after})
    finally:
        context.close()


# ---------------------------------------------------------------- the built book


@pytest.mark.book
def test_images_have_alt_text(site: Site) -> None:
    """Every image in the content of every page has alt text that is not a file name."""
    site.require()
    pages = built_pages(site.html_dir) + GENERATED_PAGES
    lines = []
    count = 0
    for rel in pages:
        path = site.html_dir / rel
        if not path.is_file():
            continue
        html = path.read_text(encoding="utf-8", errors="replace")
        count += len(content_images(html))
        problems = alt_problems(html)
        if problems:
            lines.append(f"{rel}: {len(problems)} image(s) without alt text")
            lines.extend(f"  {p}" for p in problems)
    if lines:
        pytest.fail(f"{sum(1 for ln in lines if ln.startswith('  '))} of {count} content "
                    f"images have no real alt text (set the code cell's metadata "
                    f"mystnb.image.alt, or :alt: on a glue:figure):\n" + "\n".join(lines),
                    pytrace=False)
