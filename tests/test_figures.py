"""Every figure of the book, as the kernel that drew it measured it (:mod:`coursekit.views.figure_log`):
legible at the column of a 1280 px screen and of a 390 px phone, no text over a text, a box outline,
an arrow or a line, no legend over the data, and time axes that show where the response changes
(issue 22, items 2-4).

The kernels of ``make test`` (nbval's, started under the environment that the top-level
``conftest.py`` sets) and of the book build log every figure they show into ``_build/figures``; the
record of a figure is found from the bytes of its PNG in the executed notebook, so a figure that no
kernel logged fails here rather than passing unchecked. ``tests/test_browser.py`` checks the same
records at the width each image is really shown at; ``tests/test_figure_log.py`` checks each rule on
figures made to break it.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from conftest import ROOT, BookBuild
from coursekit import booktools
from coursekit.views.figure_log import notebook_figures, report

pytestmark = pytest.mark.book

LOG = ROOT / "_build" / "figures"
DOCUMENTS = booktools.executable_documents(ROOT)


@pytest.mark.parametrize("rel", DOCUMENTS)
def test_every_figure_of_the_chapter_is_legible_and_clear(rel: str, built_book: BookBuild) -> None:
    executed = booktools.executed_path(ROOT, rel)
    if not executed.is_file():
        pytest.fail(f"no executed copy of {rel} ({executed}): the book build executes every notebook")
    problems = {k: v for k, v in report([executed], LOG).items() if v}
    assert problems == {}, "\n".join(f"{k}:\n  " + "\n  ".join(v) for k, v in problems.items())


def test_the_book_has_figures_to_check(built_book: BookBuild) -> None:
    """The check above would pass on notebooks with no figures at all: the book has dozens."""
    n = sum(len(notebook_figures(booktools.executed_path(ROOT, rel))) for rel in DOCUMENTS
            if booktools.executed_path(ROOT, rel).is_file())
    assert n >= 50, n
    assert DOCUMENTS and all((ROOT / d).is_file() for d in DOCUMENTS)
    assert Path(LOG).is_dir()
