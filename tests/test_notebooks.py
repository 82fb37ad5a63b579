"""Notebooks are committed executed, top to bottom, and nbval catches stale outputs."""

from __future__ import annotations

import json
import re
import os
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


def _stale_copy(tmp_path: Path) -> Path:
    """A copy of chapter 1 with one stored text output changed."""
    src = ROOT / "notebooks" / "01_two_plants.ipynb"
    nb = json.loads(src.read_text())
    for cell in nb["cells"]:
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if "text/plain" in data and "J_p" in "".join(data["text/plain"]):
                text = "".join(data["text/plain"])
                data["text/plain"] = text.replace("0.0039118", "0.0041234")
                data.pop("text/html", None)
                assert "0.0041234" in data["text/plain"]
                dest = tmp_path / "stale.ipynb"
                dest.write_text(json.dumps(nb))
                return dest
    raise AssertionError("no J_p table output found to make stale")


def test_nbval_fails_on_stale_outputs(tmp_path: Path) -> None:
    stale = _stale_copy(tmp_path)
    env = dict(os.environ, MPLBACKEND="Agg")
    proc = subprocess.run(
        [sys.executable, "-m", "pytest", "-p", "no:cacheprovider", "-o", "addopts=",
         "--nbval", "--nbval-current-env",
         "--nbval-sanitize-with", str(ROOT / "tests" / "sanitize.cfg"),
         "--rootdir", str(tmp_path), str(stale), "-q"],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600,
    )
    assert proc.returncode == 1, proc.stdout[-3000:]
    # exactly the one cell whose stored output was edited fails
    assert "1 failed" in proc.stdout, proc.stdout[-3000:]


# Stored outputs must hold on any machine: nbval compares every text output of a cell
# that is not tagged to skip it, and the last bit of a binary float differs between
# machines' numerical libraries. A base64 float array (plotly's "bdata", a typed array)
# in a compared output is a failing test on someone else's machine.
_NBVAL_SKIPS = {"nbval-ignore-output", "nbval-skip"}
_BINARY_FLOATS = (
    re.compile(r'"bdata"\s*:'),                       # plotly typed arrays
    re.compile(r'"dtype"\s*:\s*"f[48]"'),            # typed-array descriptors
    re.compile(r"[A-Za-z0-9+/]{64,}={0,2}"),          # any long base64 run
)


def compared_text_outputs(nb: dict) -> list[tuple[int, str, str]]:
    """``(cell index, mime type, text)`` of every output nbval compares."""
    out = []
    for i, cell in enumerate(nb["cells"]):
        if cell["cell_type"] != "code":
            continue
        if _NBVAL_SKIPS & set(cell.get("metadata", {}).get("tags", [])):
            continue
        for o in cell.get("outputs", []):
            items = dict(o.get("data", {}))
            if o.get("output_type") == "stream":
                items["stream"] = o.get("text", "")
            for mime, value in items.items():
                if mime.startswith("image/"):
                    continue  # nbval skips images
                text = "".join(value) if isinstance(value, list) else json.dumps(value)
                out.append((i, mime, text))
    return out


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_no_binary_floats_in_compared_outputs(path: Path) -> None:
    nb = json.loads(path.read_text())
    bad = [(i, mime, pat.pattern) for i, mime, text in compared_text_outputs(nb)
           for pat in _BINARY_FLOATS if pat.search(text)]
    assert bad == [], (f"{path.name}: outputs that nbval compares carry binary floats "
                       f"(round them before encoding, or tag the cell nbval-ignore-output and "
                       f"unit-test its data): {bad}")


def test_binary_float_check_can_fail() -> None:
    nb = {"cells": [{"cell_type": "code", "metadata": {}, "outputs": [
        {"output_type": "display_data", "data": {"text/html": ['{"x": {"dtype": "f8", "bdata": "AAAA"}}']}}]}]}
    assert compared_text_outputs(nb) and any(p.search(compared_text_outputs(nb)[0][2]) for p in _BINARY_FLOATS)
    nb["cells"][0]["metadata"]["tags"] = ["nbval-ignore-output"]
    assert compared_text_outputs(nb) == []
