"""Notebooks are committed executed, top to bottom, and nbval catches stale outputs."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT

NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))


def test_there_are_chapter_notebooks() -> None:
    assert NOTEBOOKS, "no notebooks in notebooks/"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_committed_executed_in_order(path: Path) -> None:
    nb = json.loads(path.read_text())
    code = [c for c in nb["cells"] if c["cell_type"] == "code" and "".join(c["source"]).strip()]
    counts = [c["execution_count"] for c in code]
    assert None not in counts, f"{path.name}: some code cells were never run"
    assert counts == list(range(1, len(code) + 1)), f"{path.name}: not run top to bottom in a fresh kernel"
    assert nb["metadata"]["kernelspec"]["name"] == "python3"
    errors = [o for c in code for o in c.get("outputs", []) if o.get("output_type") == "error"]
    assert errors == []
    streams = [o for c in code for o in c.get("outputs", [])
               if o.get("output_type") == "stream" and o.get("name") == "stderr"]
    assert streams == [], f"{path.name}: stderr output in a stored cell"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_starts_with_version_guard(path: Path) -> None:
    nb = json.loads(path.read_text())
    first_code = next(c for c in nb["cells"] if c["cell_type"] == "code")
    assert "expect_version" in "".join(first_code["source"])


def _stale_copy(dest: Path) -> int:
    """Chapter 1 up to its J_p table, with one stored text output of that table changed;
    returns the number of code cells kept."""
    nb = json.loads((ROOT / "notebooks" / "01_two_plants.ipynb").read_text())
    for i, cell in enumerate(nb["cells"]):
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if "text/plain" in data and "J_p" in "".join(data["text/plain"]):
                text = "".join(data["text/plain"])
                data["text/plain"] = text.replace("0.0039118", "0.0041234")
                data.pop("text/html", None)
                assert "0.0041234" in data["text/plain"]
                nb["cells"] = nb["cells"][: i + 1]      # the stale cell is the last one run
                dest.write_text(json.dumps(nb))
                return sum(c["cell_type"] == "code" for c in nb["cells"])
    raise AssertionError("no J_p table output found to make stale")


def _good_notebook(dest: Path) -> None:
    """Two cells that pass nbval; the second one's stored output is not compared, and
    differs from what it prints, so its executed copy must show the fresh output."""
    nb = {"nbformat": 4, "nbformat_minor": 5,
          "metadata": {"kernelspec": {"name": "python3", "display_name": "Python 3",
                                      "language": "python"}},
          "cells": [
              {"cell_type": "code", "id": "a1", "metadata": {}, "execution_count": 1,
               "source": "x = 6 * 7\nx",
               "outputs": [{"output_type": "execute_result", "execution_count": 1,
                            "metadata": {}, "data": {"text/plain": "42"}}]},
              {"cell_type": "markdown", "id": "m1", "metadata": {}, "source": "Between."},
              {"cell_type": "code", "id": "a2", "metadata": {"tags": ["nbval-ignore-output"]},
               "execution_count": 2, "source": "print('fresh', x + 1)",
               "outputs": [{"output_type": "stream", "name": "stdout", "text": "stored\n"}]},
          ]}
    dest.write_text(json.dumps(nb))


def test_nbval_fails_on_stale_outputs_and_keeps_only_passing_notebooks(tmp_path: Path) -> None:
    """A stale stored output fails nbval (exactly that cell), and the hook of the top-level
    conftest.py writes executed copies only of the notebooks that passed: the stale one's
    old copy is removed, the good one's copy has the fresh outputs and the source's hash."""
    from coursekit import booktools

    book = tmp_path / "book"
    (book / "notebooks").mkdir(parents=True)
    shutil.copy(ROOT / "conftest.py", book / "conftest.py")      # the hook, for this book
    n_stale = _stale_copy(book / "notebooks" / "stale.ipynb")
    _good_notebook(book / "notebooks" / "good.ipynb")
    old = booktools.executed_path(book, "notebooks/stale.ipynb")
    old.parent.mkdir(parents=True)
    old.write_text("{}")
    old.with_name(old.name + ".json").write_text("{}")

    env = dict(os.environ, MPLBACKEND="Agg")
    proc = subprocess.run(
        [sys.executable, "-m", "pytest", "-p", "no:cacheprovider", "-p", "no:xdist", "-o", "addopts=",
         "--nbval", "--nbval-current-env",
         "--nbval-sanitize-with", str(ROOT / "tests" / "sanitize.cfg"),
         "--rootdir", str(book), str(book / "notebooks"), "-q"],
        cwd=book, env=env, capture_output=True, text=True, timeout=600,
    )
    assert proc.returncode == 1, proc.stdout[-3000:]
    # exactly the one cell whose stored output was edited fails
    assert f"1 failed, {n_stale - 1 + 2} passed" in proc.stdout, proc.stdout[-3000:]
    assert f"stale.ipynb::Cell {n_stale - 1}" in proc.stdout, proc.stdout[-3000:]   # the last code cell kept

    assert not old.exists()                                   # the old copy is gone,
    failed = booktools.read_record(book, "notebooks/stale.ipynb")  # and the record says why
    assert failed["failed_in"] == os.environ["COURSEKIT_TEST_RUN"] and "environment" not in failed
    assert not booktools.is_fresh(book, "notebooks/stale.ipynb")
    assert booktools.is_fresh(book, "notebooks/good.ipynb")
    record = booktools.read_record(book, "notebooks/good.ipynb")
    assert record["executed_by"] == "nbval"
    executed = json.loads(booktools.executed_path(book, "notebooks/good.ipynb").read_text())
    code = [c for c in executed["cells"] if c["cell_type"] == "code"]
    assert [c["execution_count"] for c in code] == [1, 2]
    assert "".join(code[0]["outputs"][0]["data"]["text/plain"]) == "42"
    assert code[0]["outputs"][0]["execution_count"] == 1
    assert [(o["output_type"], o["name"], "".join(o["text"])) for o in code[1]["outputs"]] == [
        ("stream", "stdout", "fresh 43\n")]
    assert "".join(executed["cells"][1]["source"]) == "Between."     # the markdown is kept


def test_errata_page_executes_and_is_kept_for_the_build() -> None:
    """The MyST-NB page book/errata.md runs without errors or stderr (here, in parallel with
    the notebooks, so that the book build finds its executed copy fresh)."""
    from coursekit import booktools

    results = booktools.execute_documents(ROOT, ["book/errata.md"], jobs=1, log=lambda *_: None)
    assert all(r.ok for r in results), [r.error for r in results]
    assert booktools.is_fresh(ROOT, "book/errata.md")
    nb = json.loads(booktools.executed_path(ROOT, "book/errata.md").read_text())
    outputs = [o for c in nb["cells"] if c["cell_type"] == "code" for o in c["outputs"]]
    assert outputs and all(o["output_type"] != "error" for o in outputs)
    assert not [o for o in outputs if o.get("name") == "stderr"], "stderr output on the errata page"


# Stored outputs must hold on any machine: the last bit of a binary float differs between
# machines' numerical libraries, so no stored text output may carry a base64 float array
# (a "bdata" typed array, as plotly wrote them), whether or not nbval compares its cell. The
# explorer cells of chapter 5 are committed without outputs (they are tagged
# nbval-ignore-output; the book is built from the notebooks nbval executes, and
# tests/test_explorer_web.py checks the explorer's JavaScript against Python).
_BINARY_FLOATS = (
    re.compile(r'"bdata"\s*:'),                       # typed arrays (plotly's format)
    re.compile(r'"dtype"\s*:\s*"f[48]"'),            # typed-array descriptors
    re.compile(r"[A-Za-z0-9+/]{64,}={0,2}"),          # any long base64 run
)


def stored_text_outputs(nb: dict) -> list[tuple[int, str, str]]:
    """``(cell index, mime type, text)`` of every stored output that is not an image."""
    out = []
    for i, cell in enumerate(nb["cells"]):
        if cell["cell_type"] != "code":
            continue
        for o in cell.get("outputs", []):
            items = dict(o.get("data", {}))
            if o.get("output_type") == "stream":
                items["stream"] = o.get("text", "")
            for mime, value in items.items():
                if mime.startswith("image/"):
                    continue  # images are binary by nature, and nbval skips them
                text = "".join(value) if isinstance(value, list) else json.dumps(value)
                out.append((i, mime, text))
    return out


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_no_binary_floats_in_stored_outputs(path: Path) -> None:
    nb = json.loads(path.read_text())
    bad = [(i, mime, pat.pattern) for i, mime, text in stored_text_outputs(nb)
           for pat in _BINARY_FLOATS if pat.search(text)]
    assert bad == [], (f"{path.name}: stored outputs carry binary floats (round them before "
                       f"encoding as decimal text, or commit the cell without outputs and "
                       f"unit-test its data): {bad}")


def test_binary_float_check_can_fail() -> None:
    nb = {"cells": [{"cell_type": "code", "metadata": {"tags": ["nbval-ignore-output"]}, "outputs": [
        {"output_type": "display_data", "data": {"text/html": ['{"x": {"dtype": "f8", "bdata": "AAAA"}}']}}]}]}
    texts = stored_text_outputs(nb)
    assert texts and any(p.search(texts[0][2]) for p in _BINARY_FLOATS)
    nb["cells"][0]["outputs"] = [{"output_type": "stream", "name": "stdout", "text": "0.125\n"}]
    assert not any(p.search(t) for _, _, t in stored_text_outputs(nb) for p in _BINARY_FLOATS)
