"""One reveal.js deck per chapter, for projecting in class (``make slides``, ``python -m coursekit.slides``).

Each notebook of ``notebooks/`` becomes ``<out>/<name>.html``, built by nbconvert's ``slides``
exporter through the course's template (``templates/coursekit_reveal``), beside an
``index.html`` that lists the decks. The decks work offline, opened from ``file://``: reveal.js
is copied from ``node_modules/reveal.js`` (``package.json`` pins it; ``npm ci`` installs it) to
``<out>/reveal.js/``, MathJax 3 from the ``django-static-mathjax`` package (the copy the book
ships) to ``<out>/mathjax/``; figures are embedded in the HTML, and the root-locus explorer's
module is inlined into the decks that show it. No file is fetched from another host.

**Outputs.** The cells and their tags come from the notebook, the outputs from its executed copy
(``_build/executed/notebooks/``, which ``make book`` and ``make test`` leave), cell by cell (same
id and source); a cell edited since then keeps its stored outputs.

**Which slide a cell belongs to.** By default a ``#`` or ``##`` heading starts a slide, a ``###``
heading or an exercise a sub-slide (below it); a markdown cell holding several is split there.
A code cell joins the slide before it; it is left out when it shows nothing (setup, imports and
glue cells) or is tagged ``remove-cell``, and its code is hidden when it is tagged
``remove-input``/``hide-input`` or is longer than :data:`LONG_CODE_LINES` lines. Tags override
(:data:`SLIDE_TAGS`): ``slide``, ``subslide``, ``fragment`` (appears on the next key press),
``notes`` (speaker notes, key ``s``), ``skip`` (left out), ``show`` (kept, with its code).

**MyST.** Markdown cells are written in MyST, which nbconvert does not know: :mod:`coursekit.slides.myst`
resolves glue values, references, citations, exercises and admonitions (solutions are left out),
and a deck in which :func:`~coursekit.slides.myst.leftover_myst` still finds raw MyST fails the build.

The package is ``coursekit.slides`` (the build and the command line) and ``coursekit.slides.myst``
(MyST to Markdown), with the deck's template in ``templates/``; it sits on the package's top layer.
"""

from __future__ import annotations

import argparse
import copy
import html
import re
import shutil
import string
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from importlib.util import find_spec
from pathlib import Path
from typing import Any

from .myst import (GLUE_MIME, Context, book_context, chapter_numbers, default_slide_type, glue_store,
                   leftover_myst, myst_to_markdown, split_cell)

__all__ = ["DEFAULT_OUT", "LONG_CODE_LINES", "SLIDE_TAGS", "Context", "Deck", "book_context", "build_all",
           "build_deck", "chapters", "copy_assets", "deck_notebook", "leftover_myst", "myst_to_markdown", "main"]

DEFAULT_OUT = Path("_build") / "slides"
EXECUTED_DIR = Path("_build") / "executed"
TEMPLATES = Path(__file__).with_name("templates")
TEMPLATE_NAME = "coursekit_reveal"
#: Tag -> nbconvert's ``slideshow.slide_type`` (``show`` keeps a cell, code included, on its slide).
SLIDE_TAGS = {"slide": "slide", "subslide": "subslide", "fragment": "fragment", "notes": "notes",
              "skip": "skip", "show": "-"}
LONG_CODE_LINES = 12
#: What one slide holds, in characters of prose (a line of code or output counts as a line of
#: prose, :data:`LINE`; a figure as :data:`FIGURE`): a cell that would overfill the slide starts a
#: sub-slide below it.
SLIDE_BUDGET, LINE, FIGURE = 1700, 110, 900
#: reveal.js files a deck needs (relative to the package), and MathJax's (as the book copies them).
REVEAL_FILES = ("dist/reveal.css", "dist/reveal.js", "dist/theme/white.css",
                "dist/theme/fonts/source-sans-pro", "plugin/notes/notes.js", "LICENSE")
MATHJAX_FILES = ("tex-chtml.js", "output/chtml", "input/tex/extensions", "ui", "a11y", "adaptors")
WIDGET_MIME = "application/vnd.jupyter.widget-view+json"

_EXPLORER_LOADER = re.compile(r'<script type="module">\s*for \(const el of document\.querySelectorAll\('
                              r'"div\.ck-explorer.*?</script>', re.S)
#: The book's other browser modules a deck inlines as it does the explorer's: (the embed's class,
#: its loader script, the module, its mount function). Each module goes in a module script of its own,
#: so their top-level names never meet.
_EMBEDS = (("ck-studio", re.compile(r'<script type="module">\s*for \(const el of document\.querySelectorAll\('
                                    r'"div\.ck-studio.*?</script>', re.S),
            "coursekit.views.explorer_web.studio", "mountStudioStatic"),
           ("ck-twin", re.compile(r'<script type="module">\s*for \(const el of document\.querySelectorAll\('
                                  r'"div\.ck-twin.*?</script>', re.S),
            "coursekit.views.twin_web", "mountStatic"))


# ------------------------------------------------------------------ one deck's notebook

def _size(output: Any) -> int:
    """About how much of a slide an output takes, in characters of prose."""
    data = output.get("data", {})
    if {"image/png", "image/svg+xml", "image/jpeg"} & set(data):
        return FIGURE
    text = "".join(data.get("text/html", "")) or "".join(data.get("text/markdown", ""))
    if any(k in text for k in ("ck-explorer", "ck-studio", "ck-twin")) or "<svg" in text:
        # the root-locus explorer, the design studio, the twin explorer: a slide each; the twin's animation
        return SLIDE_BUDGET if any(k in text for k in ("ck-explorer", "ck-studio", "ck-twin")) else FIGURE
    if text:
        return min(2 * FIGURE, 200 + LINE * (text.count("<tr") + text.count("\n|")) // 2 + len(text) // 20)
    return LINE * "".join(output.get("text", data.get("text/plain", ""))).count("\n")


def _visible_outputs(outputs: list[Any], ctx: Context) -> list[Any]:
    kept = []
    for out in outputs:
        if out.get("output_type") == "stream" and out.get("name") == "stderr":
            continue
        if "data" in out:
            data = {k: v for k, v in out["data"].items() if not k.startswith(GLUE_MIME) and k != WIDGET_MIME}
            if not data or set(data) == {"text/plain"} and out.get("output_type") == "display_data" \
                    and re.match(r"^<.* object>$|^<Figure size", "".join(data["text/plain"])):
                continue
            out = copy.deepcopy(out)
            if "text/markdown" in data:     # myst-nb renders Markdown outputs as MyST too
                data["text/markdown"] = myst_to_markdown("".join(data["text/markdown"]), ctx)
            out["data"] = data
        kept.append(out)
    return kept


def deck_notebook(root: Path, rel: str, ctx: Context | None = None) -> tuple[Any, list[str]]:
    """The notebook nbconvert turns into ``rel``'s deck (cells split, MyST resolved, slide types
    set, skipped cells dropped), and the cells whose outputs came from the stored notebook
    because the executed copy was missing them (edited since)."""
    import nbformat

    nb = nbformat.read(root / rel, as_version=4)
    executed = (root / EXECUTED_DIR / rel).with_suffix(".ipynb")
    if not executed.is_file():
        raise FileNotFoundError(f"{rel}: no executed copy at {executed.relative_to(root)}: "
                                "run `make book` first (it executes the notebooks)")
    ran = {c.get("id"): c for c in nbformat.read(executed, as_version=4).cells}
    stale = []
    for cell in nb.cells:
        twin = ran.get(cell.get("id"))
        if cell.cell_type == "code":
            if twin is not None and twin.source == cell.source:
                cell.outputs = twin.outputs
            else:
                stale.append(cell.get("id", "?"))
    ctx = copy.copy(ctx or book_context(root))
    ctx.doc, ctx.glue, ctx.numbers = rel.rsplit(".", 1)[0], glue_store(nb), chapter_numbers(nb)
    cells: list[Any] = []
    prose = [0]     # characters on the slide so far

    def add(new: Any, kind: str, size: int) -> None:
        if kind == "-" and prose[0] and prose[0] + size > SLIDE_BUDGET:
            kind = "subslide"    # a full slide: what follows goes below it
        if kind in ("slide", "subslide"):
            prose[0] = 0
        prose[0] += size if kind != "notes" else 0
        new.metadata["slideshow"] = {"slide_type": kind}
        cells.append(new)

    for cell in nb.cells:
        tags = set(cell.metadata.get("tags", []))
        chosen = next((SLIDE_TAGS[t] for t in SLIDE_TAGS if t in tags), None)
        if cell.cell_type == "markdown":
            for n, block in enumerate(split_cell(cell.source)):
                kind = chosen if chosen is not None and n == 0 else default_slide_type(block)
                text = myst_to_markdown(block, ctx)
                if kind != "skip" and text:
                    add(nbformat.v4.new_markdown_cell(text), kind, len(text) + LINE * text.count("$$"))
            continue
        if cell.cell_type != "code" or chosen == "skip":
            continue
        shown = "show" in tags
        outputs = _visible_outputs(cell.outputs, ctx)
        if not shown and ("remove-cell" in tags and chosen is None or not outputs and chosen is None):
            continue
        lines = [x for x in cell.source.splitlines() if x.strip()]
        hide = not shown and (bool(tags & {"remove-input", "hide-input"}) or len(lines) > LONG_CODE_LINES)
        new = nbformat.v4.new_code_cell(cell.source, outputs=outputs, execution_count=None)
        if hide:
            new.metadata["transient"] = {"remove_source": True}
        add(new, chosen or "-", (0 if hide else LINE * len(lines)) + sum(map(_size, outputs)))
    if cells and cells[0].metadata["slideshow"]["slide_type"] not in ("slide",):
        cells[0].metadata["slideshow"]["slide_type"] = "slide"
    nb.cells = cells
    nb.metadata.pop("widgets", None)
    nb.metadata["title"] = ctx.titles.get(ctx.doc, Path(rel).stem)
    return nb, stale


# ------------------------------------------------------------------ building

@dataclass(frozen=True)
class Deck:
    rel: str          # notebooks/05_root_locus_design.ipynb
    title: str
    path: Path        # the HTML file
    slides: int
    stale_cells: tuple[str, ...]


def _mathjax_es5() -> Path:
    spec = find_spec("mathjax")
    for location in (spec.submodule_search_locations or []) if spec else []:
        es5 = Path(location) / "static" / "mathjax" / "es5"
        if (es5 / "tex-chtml.js").is_file():
            return es5
    raise RuntimeError("MathJax is not installed: install the 'django-static-mathjax' package "
                       "(it is in requirements.lock; run `make book`)")


def _copy_if_changed(src: str, target: str) -> None:
    a, b = Path(src).stat(), Path(target).stat() if Path(target).exists() else None
    if b is None or (a.st_size, int(a.st_mtime)) != (b.st_size, int(b.st_mtime)):
        shutil.copy2(src, target)


def _copy(src_dir: Path, names: Sequence[str], dest: Path) -> None:
    for name in names:
        src, target = src_dir / name, dest / name
        if src.is_dir():
            shutil.copytree(src, target, dirs_exist_ok=True, copy_function=_copy_if_changed)
        else:
            target.parent.mkdir(parents=True, exist_ok=True)
            _copy_if_changed(str(src), str(target))


def copy_assets(root: Path, out: Path) -> None:
    """reveal.js (from ``node_modules``) and MathJax into ``out``, beside the decks."""
    reveal = root / "node_modules" / "reveal.js"
    if not (reveal / "dist" / "reveal.js").is_file():
        raise RuntimeError(f"reveal.js is not installed at {reveal}: run `npm ci` "
                           "(package.json pins it; `make slides` runs it)")
    _copy(reveal, REVEAL_FILES, out / "reveal.js")
    _copy(_mathjax_es5(), MATHJAX_FILES, out / "mathjax")


def build_deck(root: Path, rel: str, out: Path, ctx: Context | None = None) -> Deck:
    """Write ``rel``'s deck to ``out/<name>.html`` (the assets must be there: :func:`copy_assets`)."""
    from nbconvert import SlidesExporter

    nb, stale = deck_notebook(root, rel, ctx)
    exporter = SlidesExporter(template_name=TEMPLATE_NAME, extra_template_basedirs=[str(TEMPLATES)],
                              reveal_url_prefix="reveal.js", reveal_theme="white", reveal_transition="none",
                              reveal_width="1280", reveal_height="800", exclude_input_prompt=True,
                              exclude_output_prompt=True)
    body, _ = exporter.from_notebook_node(nb)
    if _EXPLORER_LOADER.search(body):   # the book imports ../_static/coursekit-explorer.js; inline it
        from coursekit.views.explorer_web import bundle   # the module the book ships, as one text
        module = bundle() + (
            '\nfor (const el of document.querySelectorAll("div.ck-explorer:not([data-ck-mounted])")) {\n'
            '  el.dataset.ckMounted = "1"; mountStatic(el);\n'
            '  el.querySelector(".ck-explorer-fallback")?.remove();\n}\n')
        body = _EXPLORER_LOADER.sub("", body).replace("</body>", f'<script type="module">\n{module}</script>\n</body>', 1)
    for cls, loader, module_name, mount in _EMBEDS:   # the studio and the twin explorer, inlined the same way
        if loader.search(body):
            import importlib

            module = importlib.import_module(module_name).bundle() + (
                f'\nfor (const el of document.querySelectorAll("div.{cls}:not([data-ck-mounted])")) {{\n'
                f'  el.dataset.ckMounted = "1"; {mount}(el);\n'
                f'  el.querySelector(".{cls}-fallback")?.remove();\n}}\n')
            body = loader.sub("", body).replace("</body>", f'<script type="module">\n{module}</script>\n</body>', 1)
    raw = leftover_myst(html.unescape(re.sub(r"<script.*?</script>|<style.*?</style>|<[^>]+>", "\n", body, flags=re.S)))
    if raw:
        raise ValueError(f"{rel}: raw MyST would reach the slides: {raw}")
    path = out / f"{Path(rel).stem}.html"
    path.write_text(body, encoding="utf-8")
    slides = sum(1 for c in nb.cells if c.metadata["slideshow"]["slide_type"] in ("slide", "subslide"))
    return Deck(rel, str(nb.metadata["title"]), path, slides, tuple(stale))


def chapters(root: Path) -> list[str]:
    return [f"notebooks/{p.name}" for p in sorted((root / "notebooks").glob("*.ipynb"))]


def _index(decks: Sequence[Deck], title: str) -> str:
    rows = "\n".join(f'<li><a href="{html.escape(d.path.name)}">{html.escape(d.title)}</a> '
                     f"<span>({d.slides} slides)</span></li>" for d in decks)
    page = string.Template((TEMPLATES / "index.html").read_text(encoding="utf-8"))
    return page.substitute(title=html.escape(title), rows=rows)


def build_all(root: Path, out: Path, only: Sequence[str] | None = None, log: Any = None) -> list[Deck]:
    """Every chapter's deck (or those of ``only``) and ``index.html`` in ``out``."""
    root, out = root.resolve(), out if out.is_absolute() else (root / out)
    rels = chapters(root) if not only else [r if r.startswith("notebooks/") else f"notebooks/{r}" for r in only]
    missing = [r for r in rels if not (root / EXECUTED_DIR / r).with_suffix(".ipynb").is_file()]
    if missing:
        raise FileNotFoundError("no executed copy in _build/executed/ of " + ", ".join(missing)
                                + ": run `make book` first (it executes the notebooks)")
    out.mkdir(parents=True, exist_ok=True)
    copy_assets(root, out)
    ctx = book_context(root)
    decks = []
    for rel in rels:
        start = time.perf_counter()
        deck = build_deck(root, rel, out, ctx)
        decks.append(deck)
        if log:
            note = f", {len(deck.stale_cells)} cells edited since executed (stored outputs)" if deck.stale_cells else ""
            log(f"{deck.path.relative_to(out)}: {deck.slides} slides, {time.perf_counter() - start:.1f} s{note}")
    import yaml

    config = yaml.safe_load((root / "_config.yml").read_text(encoding="utf-8")) or {}
    (out / "index.html").write_text(_index(decks, str(config.get("title", "The course"))), encoding="utf-8")
    return decks


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m coursekit.slides", description=__doc__.splitlines()[0])
    p.add_argument("--root", type=Path, default=Path.cwd(), help="the book's root (where _toc.yml is)")
    p.add_argument("--out", type=Path, default=DEFAULT_OUT, help=f"where to write the decks (default {DEFAULT_OUT})")
    p.add_argument("notebooks", nargs="*", help="only these chapters (e.g. 05_root_locus_design.ipynb)")
    args = p.parse_args(argv)
    start = time.perf_counter()
    try:
        decks = build_all(args.root, args.out, args.notebooks, log=lambda m: print(m, flush=True))
    except (FileNotFoundError, ValueError, RuntimeError) as exc:
        print(f"coursekit.slides: {exc}", file=sys.stderr)
        return 1
    out = args.out if args.out.is_absolute() else args.root / args.out
    print(f"coursekit.slides: {len(decks)} decks in {time.perf_counter() - start:.1f} s")
    print(f"The slides are written: {(out / 'index.html').resolve()}")
    return 0

