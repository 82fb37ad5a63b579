"""The chapters' reveal.js decks (``make slides``, :mod:`coursekit.slides`): they build, and they work offline.

One build of every deck per session (into a temporary folder), from the executed notebooks the
session leaves (the ``built_book`` fixture orders this file after nbval and the book build, as
the PDF's test is; with ``COURSEKIT_REUSE_BUILD=1`` the executed copies already there are used).
Then, for each chapter:

* the deck's HTML loads nothing from another host (no ``http(s)://`` script, stylesheet or
  image URL) and shows no raw MyST (:func:`coursekit.slides.leftover_myst` on its text);
* headless Chromium opens it from ``file://`` with every http(s) request aborted and recorded
  (any is a failure), and with no console error or uncaught exception; reveal.js is ready
  (``Reveal.isReady()``, waited for, never a fixed sleep) with as many slides as the build
  counted; MathJax has typeset every formula (no ``$`` left in the slides' text, at least one
  ``mjx-container``, no TeX error) in decks with math; at least one figure has loaded
  (``naturalWidth > 0``), and the slides' visible text has no raw MyST either.

A screenshot of the first figure's slide of chapter 5 is saved as
``_build/screenshots/slides-ch05.png``.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from coursekit import slides
from conftest import Chromium  # noqa: F401  (the fixture's type)

ROOT = Path(__file__).resolve().parent.parent
SCREENSHOT = ROOT / "_build" / "screenshots" / "slides-ch05.png"
TIMEOUT_MS = 120_000
CHAPTERS = slides.chapters(ROOT)
VIEWPORT = {"width": 1280, "height": 800}


@pytest.fixture(scope="session")
def decks(built_book, tmp_path_factory) -> dict[str, slides.Deck]:  # noqa: ARG001 (orders the build)
    out = tmp_path_factory.mktemp("slides")
    return {d.rel: d for d in slides.build_all(ROOT, out)}


def test_every_chapter_has_a_deck_and_the_index_lists_it(decks: dict[str, slides.Deck]) -> None:
    assert sorted(decks) == CHAPTERS and len(CHAPTERS) >= 12
    index = (next(iter(decks.values())).path.parent / "index.html").read_text(encoding="utf-8")
    for deck in decks.values():
        assert f'href="{deck.path.name}"' in index
        assert deck.slides >= 5, f"{deck.rel}: only {deck.slides} slides"


@pytest.mark.parametrize("rel", CHAPTERS)
def test_deck_html_is_offline_and_has_no_raw_myst(decks: dict[str, slides.Deck], rel: str) -> None:
    text = decks[rel].path.read_text(encoding="utf-8")
    remote = re.findall(r'<(?:script|link|img|iframe)\b[^>]*\b(?:src|href)="(https?:[^"]*)"', text)
    assert not remote, f"{rel}: the deck loads from another host: {remote}"
    visible = re.sub(r"<script.*?</script>|<style.*?</style>|<[^>]+>", "\n", text, flags=re.S)
    assert not slides.leftover_myst(visible), slides.leftover_myst(visible)
    for raw in ("{glue", "{ref}", "{doc}", "{numref}", "{term}", "{cite", ":::"):
        assert raw not in visible, f"{rel}: raw MyST {raw!r} on a slide"


_MYST_SAMPLE = """(sec-a)=
## A heading with {glue:text}`x:.2f`

See {ref}`sec-a`, {ref}`the text <sec-a>`, {doc}`05_root_locus_design`, {term}`gain <gain margin>`,
{cite:t}`cintra2021`, {cite:p}`teles2019` and {eq}`eq-a`.

```{glue:math} m
:label: eq-a
```

:::{exercise}
:label: ex-a
Do it: {glue:text}`s`.
:::

:::{solution} ex-a
:class: dropdown
The answer.
:::
"""


def test_myst_to_markdown_resolves_roles_and_directives() -> None:
    ctx = slides.book_context(ROOT)
    ctx.glue = {"x": {"text/plain": "3.14159"}, "s": {"text/plain": "'a string'"},
                "m": {"text/latex": "$\\displaystyle a = b$", "text/plain": "<Math>"}}
    ctx.numbers = {"eq-a": "1", "ex-a": "Exercise 1"}
    ctx.labels["sec-a"] = "A heading"
    out = slides.myst_to_markdown(_MYST_SAMPLE, ctx)
    assert "## A heading with 3.14" in out
    assert "See A heading, the text, 5\\. Root-locus PID design" in out   # no list
    assert "gain," in out and "Cintra (2021)" in out and "(Teles et al., 2019)" in out and "(1)" in out
    assert "$$\na = b \\tag{1}\n$$" in out
    assert "Exercise 1" in out and "Do it: a string." in out
    assert "The answer" not in out                     # solutions are left out
    assert not slides.leftover_myst(out)


def test_heading_default_and_tags(tmp_path: Path) -> None:
    """An untagged notebook gets its slides from its headings; tags override; setup cells go."""
    import nbformat

    nb = nbformat.v4.new_notebook()
    out = nbformat.v4.new_output("execute_result", {"text/plain": "14"}, execution_count=1)
    nb.cells = [
        nbformat.v4.new_markdown_cell("# Title\n\nIntro.\n\n## First\n\nText."),
        nbformat.v4.new_code_cell("import numpy as np"),                        # no output: left out
        nbformat.v4.new_code_cell("1 + 1", outputs=[nbformat.v4.new_output(
            "execute_result", {"text/plain": "2"}, execution_count=1)]),
        nbformat.v4.new_markdown_cell("### Below"),
        nbformat.v4.new_markdown_cell("Said aloud.", metadata={"tags": ["notes"]}),
        nbformat.v4.new_markdown_cell("Gone.", metadata={"tags": ["skip"]}),
        nbformat.v4.new_markdown_cell("Step.", metadata={"tags": ["fragment"]}),
        nbformat.v4.new_code_cell("\n".join(f"x{i} = {i}" for i in range(15)) + "\nx14", outputs=[out]),
        nbformat.v4.new_code_cell("\n".join(f"y{i} = {i}" for i in range(15)) + "\ny14", outputs=[out],
                                  metadata={"tags": ["show"]}),
        nbformat.v4.new_code_cell("hidden = 1\nhidden", outputs=[out], metadata={"tags": ["remove-cell"]}),
        nbformat.v4.new_code_cell("z = 1\nz", outputs=[out], metadata={"tags": ["remove-input", "subslide"]}),
    ]
    for i, cell in enumerate(nb.cells):
        cell["id"] = f"c{i}"
    (tmp_path / "notebooks").mkdir()
    (tmp_path / "_build" / "executed" / "notebooks").mkdir(parents=True)
    for where in ("notebooks", "_build/executed/notebooks"):
        nbformat.write(nb, tmp_path / where / "x.ipynb")
    deck, stale = slides.deck_notebook(tmp_path, "notebooks/x.ipynb")
    kinds = [(c.cell_type, c.metadata["slideshow"]["slide_type"], c.source.splitlines()[0]) for c in deck.cells]
    assert kinds == [("markdown", "slide", "# Title"), ("markdown", "slide", "## First"),
                     ("code", "-", "1 + 1"), ("markdown", "subslide", "### Below"),
                     ("markdown", "notes", "Said aloud."), ("markdown", "fragment", "Step."),
                     ("code", "-", "x0 = 0"), ("code", "subslide", "y0 = 0"), ("code", "subslide", "z = 1")]
    # (the code shown whole fills a slide of its own: a sub-slide)
    hidden = [bool(c.metadata.get("transient", {}).get("remove_source")) for c in deck.cells if c.cell_type == "code"]
    assert hidden == [False, True, False, True]    # long code hidden unless tagged show; remove-input
    assert stale == []


def test_missing_executed_copy_says_run_make_book(tmp_path: Path) -> None:
    (tmp_path / "notebooks").mkdir()
    (tmp_path / "notebooks" / "x.ipynb").write_text("{}", encoding="utf-8")
    with pytest.raises(FileNotFoundError, match="run `make book` first"):
        slides.build_all(tmp_path, tmp_path / "out")


@pytest.mark.browser
@pytest.mark.parametrize("rel", CHAPTERS)
def test_deck_opens_offline_in_chromium(decks: dict[str, slides.Deck], chromium: Chromium, rel: str) -> None:
    deck = decks[rel]
    browser = chromium.require()
    context = browser.new_context(viewport=VIEWPORT)
    blocked: list[str] = []
    errors: list[str] = []

    def block(route) -> None:  # noqa: ANN001
        blocked.append(route.request.url)
        route.abort()

    context.route(re.compile(r"^https?://"), block)
    page = context.new_page()
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    try:
        page.goto(deck.path.as_uri(), wait_until="load", timeout=TIMEOUT_MS)
        page.wait_for_function("() => window.Reveal && Reveal.isReady()", timeout=TIMEOUT_MS)
        has_math = page.evaluate("() => /\\$|\\\\\\(|\\\\\\[/.test(document.querySelector('.slides').textContent)")
        if has_math:
            page.wait_for_function("() => document.body.dataset.mathjax === 'done'", timeout=TIMEOUT_MS)
        state = page.evaluate("""() => {
            const slides = document.querySelector('.slides');
            const imgs = [...slides.querySelectorAll('img')];
            return {total: Reveal.getTotalSlides(),
                    math: slides.querySelectorAll('mjx-container').length,
                    texErrors: slides.querySelectorAll('mjx-merror').length,
                    figures: imgs.filter(i => i.complete && i.naturalWidth > 0).length,
                    text: slides.innerText,
                    prose: (() => { const c = slides.cloneNode(true);
                                    c.querySelectorAll('pre, code, script, style, .jp-InputArea').forEach(e => e.remove());
                                    return c.textContent; })()};
        }""")
        assert not blocked, f"{rel}: the deck tried to reach the network: {blocked}"
        assert not errors, f"{rel}: console errors: {errors}"
        assert state["total"] == deck.slides
        assert state["figures"] >= 1, f"{rel}: no figure loaded"
        assert state["texErrors"] == 0
        if has_math:
            assert state["math"] > 0, f"{rel}: MathJax typeset nothing"
            leftover = [m for m in re.findall(r".{0,30}\$.{0,30}", state["prose"])]
            assert not leftover, f"{rel}: untypeset math: {leftover[:5]}"
        assert not slides.leftover_myst(state["text"]), slides.leftover_myst(state["text"])
        if rel.startswith("notebooks/05_"):
            _screenshot_first_figure(page)
    finally:
        context.close()


def _screenshot_first_figure(page) -> None:  # noqa: ANN001
    """The first slide that shows a figure and a formula (not in its speaker notes) and fits on
    the screen without scrolling, else the one with the largest figure that fits."""
    candidates = page.evaluate("""() => {
        const shown = (s, sel) => [...s.querySelectorAll(sel)].some(e => !e.closest('aside.notes'));
        const sections = [...document.querySelectorAll('.slides section:not(.stack)')];
        const both = sections.filter(s => shown(s, 'img') && shown(s, 'mjx-container'));
        const area = s => Math.max(...[...s.querySelectorAll('img')].map(i => i.naturalWidth * i.naturalHeight));
        const figures = sections.filter(s => shown(s, 'img')).sort((a, b) => area(b) - area(a));
        return [...both, ...figures].map(s => Reveal.getIndices(s));
    }""")
    for index in candidates:
        page.evaluate("i => Reveal.slide(i.h, i.v)", index)
        page.wait_for_function("i => { const s = Reveal.getIndices(); return s.h === i.h && (s.v || 0) === (i.v || 0)"
                               " && [...Reveal.getCurrentSlide().querySelectorAll('img')].every(m => m.complete); }",
                               arg=index)
        if page.evaluate("() => { const s = Reveal.getCurrentSlide(); return s.scrollHeight <= s.clientHeight + 2; }"):
            break
    SCREENSHOT.parent.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SCREENSHOT))


def test_tags_in_a_chapter_reach_its_deck(decks: dict[str, slides.Deck]) -> None:
    """Chapter 5 tags the paragraph under its loop diagram ``notes``: a speaker note, not on the slide."""
    text = decks["notebooks/05_root_locus_design.ipynb"].path.read_text(encoding="utf-8")
    notes = re.findall(r'<aside class="notes">(.*?)</aside>', text, re.S)
    assert any("The design works on this loop" in n for n in notes)
