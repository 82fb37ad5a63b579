"""`make pdf`: the whole course as one PDF (:mod:`coursekit.printbook`), read back with
Debian's poppler-utils (pdfinfo, pdftotext, pdfimages).

The PDF is printed once for this module from the built book (the ``built_book`` fixture;
``COURSEKIT_REUSE_BUILD=1`` reuses ``_build/html``). Without Chromium, Playwright or
poppler-utils the tests skip, except under ``CI``, where that is a failure.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from dataclasses import dataclass, field
from html.parser import HTMLParser
from pathlib import Path
from typing import Any

import pytest
import yaml
from conftest import serve_directory, missing_browser as _missing  # tests/conftest.py

from coursekit import printbook

ROOT = Path(__file__).resolve().parents[1]
POPPLER = ("pdfinfo", "pdftotext", "pdfimages", "pdfunite")
#: What a page shows when MyST or TeX was not rendered.
RAW_MARKUP = ("{glue", "{doc}", "{ref}", "{numref}", "{eq}", "```{", "$$", "\\frac", "\\begin{", "\\(", "\\[")




def _norm(text: str) -> str:
    return " ".join(text.split())


def _run(*args: str) -> str:
    return subprocess.run(args, check=True, capture_output=True, text=True).stdout


# ------------------------------------------------------------------ the built book, read directly

class _PageText(HTMLParser):
    """A built page's visible text, its code listings and its first <h1>."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.text: list[str] = []
        self.code: list[str] = []
        self.h1: list[str] | None = None
        self._skip = 0
        self._pre = 0
        self._in_h1 = False
        self._headerlink = 0

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        if tag in ("script", "style"):
            self._skip += 1
        elif tag == "pre":
            self._pre += 1
            self.code.append("")
        elif tag == "h1" and self.h1 is None:
            self.h1, self._in_h1 = [], True
        elif tag == "a" and "headerlink" in (a.get("class") or ""):
            self._headerlink += 1

    def handle_endtag(self, tag: str) -> None:
        if tag in ("script", "style"):
            self._skip -= 1
        elif tag == "pre":
            self._pre -= 1
        elif tag == "h1":
            self._in_h1 = False
        elif tag == "a" and self._headerlink:
            self._headerlink -= 1

    def handle_data(self, data: str) -> None:
        if self._skip:
            return
        self.text.append(data)
        if self._pre:
            self.code[-1] += data
        if self._in_h1 and self.h1 is not None and not self._headerlink:
            self.h1.append(data)


@dataclass
class BuiltPage:
    docname: str
    title: str
    text: str            # visible text, whitespace collapsed
    code: list[str]      # code listings, whitespace collapsed
    images: int          # <img> elements
    explorers: list[dict[str, Any]]   # each root-locus explorer's embedded state
    twins: int
    studios: list[dict[str, Any]] = field(default_factory=list)   # each design studio's embedded state
    twin_explorers: int = 0           # chapter 7's browser twin explorers


def _read_page(html_dir: Path, docname: str) -> BuiltPage:
    source = (html_dir / f"{docname}.html").read_text(encoding="utf-8")
    parser = _PageText()
    parser.feed(source)
    states = [json.loads(m) for m in re.findall(
        r'<div class="ck-explorer"[^>]*>\s*<script type="application/json">(.*?)</script>', source, re.S)]
    studios = [json.loads(m) for m in re.findall(
        r'<div class="ck-studio"[^>]*>\s*<script type="application/json">(.*?)</script>', source, re.S)]
    return BuiltPage(docname, _norm("".join(parser.h1 or [])), _norm(" ".join(parser.text)),
                     [_norm(c) for c in parser.code], len(re.findall(r"<img\b", source)), states,
                     len(re.findall(r'class="coursekit-twin-animation"', source)), studios,
                     len(re.findall(r'<div class="ck-twin"', source)))


def _toc_docnames() -> list[str]:
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text(encoding="utf-8"))
    names = [toc["root"]]
    for part in toc.get("parts", []):
        names += [c["file"] for c in part.get("chapters", [])]
    return names


# ------------------------------------------------------------------ the PDF, printed once

@dataclass
class BookPdf:
    result: printbook.PrintResult
    pages: list[str]            # pdftotext of every page, whitespace collapsed
    built: list[BuiltPage]      # the book's pages in the order of _toc.yml
    html_dir: Path


@pytest.fixture(scope="module")
def book_pdf(built_book: Any, chromium: Any, tmp_path_factory: pytest.TempPathFactory) -> BookPdf:
    if chromium.missing:
        _missing(chromium.missing)
    absent = [t for t in POPPLER if shutil.which(t) is None]
    if absent:
        _missing(f"{', '.join(absent)} not found: install Debian's poppler-utils")
    if getattr(built_book, "returncode", 0) not in (0, None):
        pytest.fail("the book did not build, so there is nothing to print")
    output = tmp_path_factory.mktemp("pdf") / "coursekit.pdf"
    result = printbook.print_book(ROOT, built_book.html_dir, output, browser=chromium.browser)
    text = _run("pdftotext", "-enc", "UTF-8", str(output), "-")
    pages = [_norm(p) for p in text.split("\f")]
    if pages and not pages[-1]:
        pages.pop()
    built = [_read_page(built_book.html_dir, d) for d in _toc_docnames()]
    return BookPdf(result, pages, built, built_book.html_dir)


def _pages_of(pdf: BookPdf, chapter: printbook.Chapter) -> list[str]:
    return pdf.pages[chapter.first_page - 1: chapter.first_page - 1 + chapter.pages]


# ------------------------------------------------------------------ tests

@pytest.mark.browser
def test_the_pdf_has_every_page_of_the_book(book_pdf: BookPdf) -> None:
    r = book_pdf.result
    info = _run("pdfinfo", str(r.path))
    pages = int(re.search(r"^Pages:\s+(\d+)", info, re.M).group(1))
    assert pages == r.pages == len(book_pdf.pages)
    chapters = len(book_pdf.built)
    # every chapter has its narrative, figures, exercises and audit table: several pages each
    assert pages > 4 * chapters, f"{pages} pages for {chapters} chapters"
    assert [c.docname for c in r.chapters] == [b.docname for b in book_pdf.built]
    assert all(c.pages >= 1 for c in r.chapters)
    assert r.contents_pages + sum(c.pages for c in r.chapters) == pages
    assert 0.5e6 < r.size_bytes < 200e6, f"{r.size_bytes / 1e6:.1f} MB"
    assert re.search(r"^Page size:.*\(A4\)", info, re.M), info


@pytest.mark.browser
def test_the_contents_page_lists_every_chapter_at_its_page(book_pdf: BookPdf) -> None:
    r = book_pdf.result
    contents = _norm(_run("pdftotext", "-layout", "-enc", "UTF-8", "-f", "1", "-l", str(r.contents_pages),
                          str(r.path), "-"))
    assert "Contents" in contents
    for built, chapter in zip(book_pdf.built, r.chapters, strict=True):
        assert built.title, f"{built.docname} has no heading"
        match = re.search(re.escape(built.title) + r" (\d+)\b", contents)
        assert match, f"{built.title!r} is not on the contents page"
        page = int(match.group(1))
        assert page == chapter.first_page
        # the page the contents give starts that chapter: its heading is at the top
        assert built.title in book_pdf.pages[page - 1][: len(built.title) + 200], \
            f"page {page} does not start {built.title!r}"
        # and the running footer's page numbers follow the PDF's
        assert re.search(rf"\b{page}$", book_pdf.pages[page - 1]), f"page {page} is not numbered {page}"
    for part in ("Getting started", "The two-wheeled inverted pendulum", "The propeller pendulum", "Reference"):
        assert part in contents


@pytest.mark.browser
def test_no_page_shows_raw_myst_or_tex(book_pdf: BookPdf) -> None:
    """A markup string may only appear where the book shows code (a cell's source)."""
    code = " \n ".join(c for b in book_pdf.built for c in b.code)
    raw_pages = _run("pdftotext", "-enc", "UTF-8", str(book_pdf.result.path), "-").split("\f")
    bad = []
    for number, page in enumerate(raw_pages, start=1):
        for line in page.splitlines():
            for mark in RAW_MARKUP:
                if mark in line and _norm(line) not in code:
                    bad.append(f"page {number}: {mark!r} in {line.strip()[:120]!r}")
    assert not bad, "\n".join(bad[:30])


@pytest.mark.browser
def test_the_figures_are_printed_on_their_chapters_pages(book_pdf: BookPdf) -> None:
    listing = _run("pdfimages", "-list", str(book_pdf.result.path)).splitlines()[2:]
    per_page: dict[int, int] = {}
    for row in listing:
        fields = row.split()
        if fields and fields[2] == "image":
            per_page[int(fields[0])] = per_page.get(int(fields[0]), 0) + 1
    for built, chapter in zip(book_pdf.built, book_pdf.result.chapters, strict=True):
        printed = sum(per_page.get(p, 0) for p in range(chapter.first_page, chapter.first_page + chapter.pages))
        # each <img> of the page, and each explorer's two panels as still images
        expected = built.images + 2 * len(built.explorers)
        assert printed >= expected, f"{built.docname}: {printed} images printed, {expected} in the book"
    assert sum(b.images for b in book_pdf.built) > 30


@pytest.mark.browser
def test_each_explorer_prints_its_starting_numbers(book_pdf: BookPdf) -> None:
    explorers = [(b, s) for b in book_pdf.built for s in b.explorers]
    assert len(explorers) >= 3
    for built, chapter in zip(book_pdf.built, book_pdf.result.chapters, strict=True):
        text = " ".join(_pages_of(book_pdf, chapter))
        lines = re.findall(r"Printed at its starting design \(the plant above\): (.*?) In the HTML book", text)
        assert len(lines) == len(built.explorers), built.docname
        for line, state in zip(lines, built.explorers, strict=True):
            for label, value in (("PD zero z_PD", state["pd_zero"]), ("PI zero z_PI", state["pi_zero"]),
                                 ("gain K", state["gain"])):
                shown = float(re.search(re.escape(label) + r" = (-?[\d.e+-]+)", line).group(1))
                assert shown == pytest.approx(value, rel=1e-6), (label, line)
            shown = float(re.search(r"sample time T = ([\d.]+) ms", line).group(1))
            assert shown == pytest.approx(1e3 * state["sample_time"], rel=1e-6)
            assert f"overshoot at most {state['overshoot_pct']:g} %" in line
        twins = re.findall(r"Printed at its first frame: t = 0 s", text)
        assert len(twins) == built.twins, built.docname
        studios = re.findall(r"Printed at its starting compensator \(the plant above\): (.*?) In the HTML book", text)
        assert len(studios) == len(built.studios), built.docname
        for line, state in zip(studios, built.studios, strict=True):
            shown = float(re.search(r"gain K = (-?[\d.e+-]+)", line).group(1))
            assert shown == pytest.approx(state["compensator"]["gain"], rel=1e-5), line
            assert f"sample time T = {1e3 * state['sample_time']:g} ms" in line, line
        assert len(re.findall(r"Printed as it starts: .*? In the HTML book, change the law", text)) == built.twin_explorers


@pytest.mark.browser
def test_no_explorer_control_is_printed(book_pdf: BookPdf, chromium: Any) -> None:
    """The texts of the explorers' controls, as the HTML book shows them, are not in the PDF
    (more often than the book's own prose has them)."""
    browser = chromium.require()
    wanted = [b for b in book_pdf.built if b.explorers or b.twins or b.studios]
    assert wanted
    page = browser.new_page()
    controls: set[str] = set()
    try:
        with serve_directory(book_pdf.html_dir, name="pdf-controls-http") as base:
            for built in wanted:
                page.goto(base + f"{built.docname}.html")
                page.wait_for_function("""() => [...document.querySelectorAll("div.ck-explorer")].every(
                    (el) => el.coursekitExplorer && el.coursekitExplorer.result())
                    && [...document.querySelectorAll("div.ck-studio")].every((el) => el.coursekitStudio?.result())""")
                texts = page.evaluate("""() => [...document.querySelectorAll(
                    ".ck-explorer button, .ck-explorer .ckx-lab, .coursekit-twin-animation button, .ck-studio button")]
                    .map((e) => e.textContent.trim())""")
                controls.update(_norm(t) for t in texts if len(t.strip()) >= 4)
    finally:
        page.close()
    assert {"Starting design", "Plant and version:"} <= controls, controls
    assert any("play" in c for c in controls), controls
    assert {"Add a real zero", "Remove the selected root"} <= controls, controls   # the studio's
    prose = " ".join(b.text for b in book_pdf.built)
    printed = " ".join(book_pdf.pages)
    for text in sorted(controls):
        assert printed.count(text) <= prose.count(text), \
            f"{text!r}: {printed.count(text)} times in the PDF, {prose.count(text)} in the book's text"
    for fallback in ("The root-locus explorer starts here", "The design studio starts here", "could not start", "Show code cell source",
                     "Click to show", "Click to hide", "scroll sideways for more columns"):
        assert fallback not in printed


def test_print_book_refuses_a_missing_book(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="html_dir"):
        printbook.print_book(ROOT, tmp_path / "nothing", tmp_path / "out.pdf")


def test_print_book_refuses_an_output_that_is_not_a_pdf(tmp_path: Path) -> None:
    html_dir = tmp_path / "html"
    html_dir.mkdir()
    (html_dir / "index.html").write_text("<html></html>", encoding="utf-8")
    with pytest.raises(ValueError, match="output"):
        printbook.print_book(ROOT, html_dir, tmp_path / "out.ps")


def test_chapters_follow_the_toc_and_name_a_missing_page(tmp_path: Path) -> None:
    (tmp_path / "index.html").write_text("<html></html>", encoding="utf-8")
    with pytest.raises(ValueError, match="html_dir"):
        printbook.chapters(ROOT, tmp_path)
    for docname in _toc_docnames():
        target = tmp_path / f"{docname}.html"
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(f'<title>x</title><h1>Title of {docname}<a class="headerlink" href="#">#</a></h1>',
                          encoding="utf-8")
    found = printbook.chapters(ROOT, tmp_path)
    assert [c.docname for c in found] == _toc_docnames()
    assert found[1].title == f"Title of {found[1].docname}"
    assert found[0].part is None and found[1].part == "Getting started"
