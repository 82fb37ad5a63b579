"""The book builds, executed, with `-n -W --keep-going` and zero warnings; the
configuration does what the course promises (offline MathJax, orphans fail)."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest
import yaml

from conftest import ROOT, BookBuild, book_build_command

pytestmark = pytest.mark.book


def _toc_pages() -> list[str]:
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    pages = [toc["root"]]
    for part in toc.get("parts", []):
        for chapter in part.get("chapters", []):
            pages.append(chapter["file"])
            pages += [s["file"] for s in chapter.get("sections", [])]
    return pages


def test_strict_build_passes_with_zero_warnings(built_book: BookBuild) -> None:
    if built_book.reused:
        pytest.skip("COURSEKIT_REUSE_BUILD=1: no fresh build log to check")
    assert built_book.returncode == 0, built_book.log[-6000:]
    warnings = [line for line in built_book.log.splitlines()
                if re.search(r"\b(WARNING|ERROR|CRITICAL)\b", line) and "[IPKernelApp]" not in line]
    assert warnings == [], "\n".join(warnings[:40])
    assert "build succeeded" in built_book.log


def test_every_toc_page_is_built(built_book: BookBuild) -> None:
    for page in _toc_pages():
        assert (built_book.html_dir / f"{page}.html").is_file(), page
    assert (built_book.html_dir / "index.html").is_file()


def test_every_notebook_and_page_is_in_the_toc() -> None:
    pages = set(_toc_pages())
    sources = {str(p.relative_to(ROOT).with_suffix(""))
               for folder in ("book", "notebooks")
               for p in (ROOT / folder).rglob("*")
               if p.suffix in {".md", ".ipynb"} and ".ipynb_checkpoints" not in p.parts}
    assert sources - pages == set(), "pages missing from _toc.yml"
    assert pages - sources == set(), "_toc.yml entries without a file"


def test_mathjax_is_served_locally(built_book: BookBuild) -> None:
    html = (built_book.html_dir / "book" / "intro.html").read_text()
    scripts = re.findall(r'<script[^>]+src="([^"]*mathjax[^"]*)"', html, flags=re.I)
    assert scripts, "no MathJax script tag on the intro page"
    assert all(not s.startswith(("http:", "https:", "//")) for s in scripts), scripts
    assert (built_book.html_dir / "_static" / "mathjax" / "tex-chtml.js").is_file()
    fonts = list((built_book.html_dir / "_static" / "mathjax" / "output" / "chtml" / "fonts").rglob("*.woff"))
    assert len(fonts) > 10


def test_no_page_loads_anything_from_the_internet(built_book: BookBuild) -> None:
    offenders = []
    for page in built_book.html_dir.rglob("*.html"):
        text = page.read_text(errors="replace")
        for m in re.finditer(r'<(?:script|link|img)\b[^>]*(?:src|href)="((?:https?:)?//[^"]+)"', text):
            offenders.append(f"{page.relative_to(built_book.html_dir)}: {m.group(1)}")
    assert offenders == []


def test_download_notebook_button_on_chapter_pages(built_book: BookBuild) -> None:
    html = (built_book.html_dir / "notebooks" / "01_two_plants.html").read_text()
    assert "01_two_plants.ipynb" in html and "_sources" in html
    assert (built_book.html_dir / "_sources" / "notebooks" / "01_two_plants.ipynb").is_file()


def test_exercise_solutions_are_dropdowns(built_book: BookBuild) -> None:
    html = (built_book.html_dir / "notebooks" / "01_two_plants.html").read_text()
    assert html.count('class="solution') >= 3 or html.count("solution dropdown") >= 3
    assert "dropdown" in html


def test_bibliography_lists_all_sources(built_book: BookBuild) -> None:
    html = (built_book.html_dir / "book" / "bibliography.html").read_text()
    for needle in ("Cintra", "Teles", "Ogata", "Nise", "Dorf", "Murray"):
        assert needle in html, needle


def _notebook(*sources: str) -> str:
    return json.dumps({
        "nbformat": 4, "nbformat_minor": 5,
        "metadata": {"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}},
        "cells": [{"cell_type": "markdown", "id": "title", "metadata": {}, "source": "# A chapter"}]
                 + [{"cell_type": "code", "id": f"c{i}", "metadata": {}, "execution_count": None,
                     "source": src, "outputs": []} for i, src in enumerate(sources)],
    })


def _small_book(root: Path, notebook: str) -> Path:
    """The course's own _config.yml with a small toc: an intro page and one notebook, whose
    executed copy does not exist yet (so the build driver must execute it first)."""
    (root / "book").mkdir(parents=True)
    (root / "notebooks").mkdir()
    shutil.copy(ROOT / "_config.yml", root / "_config.yml")
    shutil.copy(ROOT / "book" / "references.bib", root / "book" / "references.bib")
    (root / "_toc.yml").write_text("format: jb-book\nroot: book/intro\n"
                                   "chapters:\n  - file: notebooks/chapter\n")
    (root / "book" / "intro.md").write_text("# Intro\n\nThe root page.\n")
    (root / "notebooks" / "chapter.ipynb").write_text(notebook)
    return root


def _driver(root: Path) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run(book_build_command(root, root), cwd=root, env=env,
                          capture_output=True, text=True, timeout=600)


@pytest.fixture(scope="module")
def orphan_and_stderr_build(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str, int]:
    """One build through `make book`'s driver of a book with two faults: a page missing
    from the toc, and a notebook whose executed copy (as nbval would have written it)
    holds a cell's stderr output."""
    import nbformat

    from coursekit import booktools

    root = _small_book(tmp_path_factory.mktemp("faulty-book"),
                       _notebook("import sys\nprint('a warning', file=sys.stderr)", "print('done')"))
    (root / "book" / "orphan.md").write_text("# Orphan\n\nNot in the toc.\n")
    nb = nbformat.reads((root / "notebooks" / "chapter.ipynb").read_text(), as_version=4)
    for count, (cell, out) in enumerate(zip(nb.cells[1:], [("stderr", "a warning\n"), ("stdout", "done\n")]), 1):
        cell.execution_count = count
        cell.outputs = [nbformat.v4.new_output("stream", name=out[0], text=out[1])]
    booktools.write_executed(root, "notebooks/chapter.ipynb", nb, executed_by="the test", seconds=0.0)
    proc = _driver(root)
    return root, proc.stdout + proc.stderr, proc.returncode


def test_a_page_missing_from_the_toc_fails_the_build(orphan_and_stderr_build) -> None:
    """The staged build still reads every page of the repository, not only the toc's."""
    _, out, code = orphan_and_stderr_build
    assert code != 0, out[-3000:]
    assert re.search(r"orphan\.md.*toctree|toctree.*orphan", out), out[-3000:]


def test_stderr_output_of_a_cell_fails_the_build(orphan_and_stderr_build) -> None:
    """The driver built from the fresh executed copy without executing the notebook again,
    and the stderr output in it is a warning of the build, so an error under -W."""
    root, out, code = orphan_and_stderr_build
    from coursekit import booktools

    assert booktools.read_record(root, "notebooks/chapter.ipynb")["executed_by"] == "the test"
    assert "executing 1 document" not in out
    assert code != 0, out[-3000:]
    # MyST-NB counts every cell: the title is cell 1, the noisy code cell is cell 2
    assert re.search(r"chapter\.ipynb.*stderr was found in the cell outputs of cell 2", out), out[-3000:]


def test_a_failing_notebook_fails_the_build_loudly(tmp_path: Path) -> None:
    """The driver executes a notebook whose executed copy is missing; one whose cell raises
    is not built around: the driver stops before Sphinx, names the notebook and shows the
    error, and leaves no executed copy of it."""
    from coursekit import booktools

    root = _small_book(tmp_path, _notebook("x = 1", "raise ValueError('the model is wrong')"))
    proc = _driver(root)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 1, out[-3000:]
    assert "executing 1 document(s)" in out
    assert "notebooks/chapter.ipynb FAILED to execute" in out and "the model is wrong" in out, out[-3000:]
    assert "jupyter-book build" not in out
    assert not booktools.executed_path(root, "notebooks/chapter.ipynb").exists()
