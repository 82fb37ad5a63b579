"""The book builds, executed, with `-n -W --keep-going` and zero warnings; the
configuration does what the course promises (offline MathJax, orphans fail)."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from conftest import ROOT, BookBuild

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


def test_a_page_missing_from_the_toc_fails_the_build(tmp_path: Path) -> None:
    """Same configuration, execution off, a two-page book with one orphan page."""
    config = yaml.safe_load((ROOT / "_config.yml").read_text())
    config["execute"]["execute_notebooks"] = "off"
    config.pop("bibtex_bibfiles", None)
    config["sphinx"]["extra_extensions"] = [e for e in config["sphinx"]["extra_extensions"]
                                            if e != "coursekit.sphinx_offline"]
    (tmp_path / "_config.yml").write_text(yaml.safe_dump(config))
    (tmp_path / "_toc.yml").write_text("format: jb-book\nroot: intro\n")
    (tmp_path / "intro.md").write_text("# Intro\n\nThe only page in the toc.\n")
    (tmp_path / "orphan.md").write_text("# Orphan\n\nNot in the toc.\n")
    jb = shutil.which("jupyter-book", path=str(Path(sys.executable).parent)) or "jupyter-book"
    proc = subprocess.run([jb, "build", str(tmp_path), "-n", "-W", "--keep-going"],
                          capture_output=True, text=True, timeout=600)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0, out[-3000:]
    assert "orphan" in out and "toctree" in out, out[-3000:]
