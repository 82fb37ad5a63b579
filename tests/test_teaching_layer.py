"""The chapters read as a course, not as an audit report (issue 12).

Every chapter notebook ends its teaching with a "What to remember" section, keeps its audit
out of the way (the audit cell's code hidden, its table in a collapsed dropdown that counts
the verdicts), keeps claim ids out of its prose (the audit table has them), and tells a
reader without the course package how to install it.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from conftest import ROOT
from coursekit.claims import Registry
from coursekit.views.audit import audit_table

NOTEBOOKS = sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))

#: A claim id in backticks, as prose used to cite them (`twip.eq41`, `prop.s36.discrete.*`).
CLAIM_ID = re.compile(r"`(?:twip|prop)\.[a-z0-9_.*]+`")
HEADING = re.compile(r"^(#{1,6})\s+(.*)$", re.M)


def _cells(path: Path) -> list[dict]:
    return json.loads(path.read_text())["cells"]


def _source(cell: dict) -> str:
    return "".join(cell["source"])


def prose_outside_exercises(cells: list[dict]) -> list[str]:
    """The markdown text of a notebook, without what sits under an "Exercises" heading
    (up to the next heading of the same or a higher level)."""
    kept, skip_level = [], None
    for cell in cells:
        if cell["cell_type"] != "markdown":
            continue
        text, pos, out = _source(cell), 0, []
        for m in HEADING.finditer(text):
            if skip_level is None:
                out.append(text[pos:m.start()])
            level = len(m.group(1))
            if skip_level is not None and level <= skip_level:
                skip_level = None
            if skip_level is None and m.group(2).strip().lower() == "exercises":
                skip_level = level
            pos = m.start()
        if skip_level is None:
            out.append(text[pos:])
        kept.append("".join(out))
    return kept


def test_there_are_twelve_chapters() -> None:
    assert len(NOTEBOOKS) == 12, [p.name for p in NOTEBOOKS]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_chapter_has_takeaways_before_the_exercises(path: Path) -> None:
    text = "\n".join(_source(c) for c in _cells(path) if c["cell_type"] == "markdown")
    assert "## What to remember" in text, f"{path.name}: no 'What to remember' section"
    remember = text.index("## What to remember")
    assert remember < text.index("## Exercises"), f"{path.name}: takeaways after the exercises"
    section = text[remember:text.index("## Exercises")]
    bullets = [line for line in section.splitlines() if line.startswith("- ")]
    assert 3 <= len(bullets) <= 5, f"{path.name}: {len(bullets)} takeaways"
    assert "{doc}`" in section, f"{path.name}: no pointer to the next chapter"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_audit_cell_hides_its_code(path: Path) -> None:
    code = [c for c in _cells(path) if c["cell_type"] == "code"]
    audit = [c for c in code if "audit_table(" in _source(c)]
    assert audit, f"{path.name}: no audit_table cell"
    assert "remove-input" in audit[-1]["metadata"].get("tags", []), path.name
    html = [o["data"]["text/html"] for o in audit[-1].get("outputs", []) if "text/html" in o.get("data", {})]
    assert html and "".join(html[0]).startswith('<details class="audit-dropdown"'), path.name


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_no_claim_ids_in_prose(path: Path) -> None:
    found = [m for text in prose_outside_exercises(_cells(path)) for m in CLAIM_ID.findall(text)]
    assert found == [], f"{path.name}: claim ids in the prose (say it in words): {found}"


def test_prose_filter_can_fail() -> None:
    cells = [{"cell_type": "markdown", "source": "## A\n\nSee `twip.eq41`.\n\n## Exercises\n\n`prop.s31.c`\n"},
             {"cell_type": "markdown", "source": "### Hint\n`prop.eq9`\n\n## Audit\n\n(`prop.s36.discrete.*`)"}]
    found = [m for text in prose_outside_exercises(cells) for m in CLAIM_ID.findall(text)]
    assert found == ["`twip.eq41`", "`prop.s36.discrete.*`"]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_first_code_cell_explains_a_missing_package(path: Path) -> None:
    first = next(_source(c) for c in _cells(path) if c["cell_type"] == "code")
    assert "except ImportError" in first and "pip install coursekit-" in first, path.name
    assert first.index("import coursekit") < first.index("expect_version"), path.name


def test_audit_html_is_a_dropdown_with_the_counts() -> None:
    table = audit_table(prefix="prop.s31")
    counts = {v: sum(r.computed_verdict == v for r in table.results)
              for v in ("reproduced", "differs", "not-checkable")}
    assert sum(counts.values()) == len(table.results) >= 3
    assert counts["differs"] >= 1     # the report's friction coefficient c
    html = table._repr_html_()
    assert html.startswith('<details class="audit-dropdown"><summary>')
    assert (f"<summary>Audit: {len(table.results)} claims ({counts['reproduced']} reproduced, "
            f"{counts['differs']} differ, {counts['not-checkable']} not checkable)</summary>") in html
    assert html.endswith("</details>") and '<div class="audit-table">' in html


def test_disagreeing_audit_opens_and_errata_is_not_collapsed() -> None:
    from test_claims import make_claim

    from coursekit.views.audit import errata

    drift = Registry([make_claim(id="t.drift", published=2.0, recompute=lambda: 2.5)])
    html = audit_table(registry=drift)._repr_html_()
    assert html.startswith('<details class="audit-dropdown" open>')
    assert "1 verdict(s) DISAGREE" in html.split("</summary>")[0]
    assert errata()._repr_html_().startswith('<div class="audit-table">')


# ------------------------------------------------------------------ the chapter shape (issue 12)

def _course_counts():
    import importlib.util

    spec = importlib.util.spec_from_file_location("course_counts", ROOT / "benchmarks" / "course_counts.py")
    module = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    spec.loader.exec_module(module)
    return module


COUNTS = _course_counts()
#: The chapters that derive a model: their derivation steps are visible SymPy cells.
MODEL_CHAPTERS = ("02_twip_newton_euler.ipynb", "03_twip_linearization.ipynb", "11_propeller_model.ipynb")
#: What a derivation cell's package check looks like (the notebook shows, the package checks).
PACKAGE_CHECK = re.compile(r"^\s*assert |check_step\(|equivalent\(", re.M)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_chapter_opens_with_learning_objectives(path: Path) -> None:
    first = _source(_cells(path)[0])
    assert "What you will be able" in first, f"{path.name}: no learning objectives in the first cell"
    objectives = first[first.index("What you will be able"):]
    assert sum(line.lstrip().startswith("- ") for line in objectives.splitlines()) >= 2, path.name


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_chapter_shows_a_drawing_of_the_package(path: Path) -> None:
    counts = COUNTS.notebook_counts(json.loads(path.read_text()))
    assert counts["drawings"] >= 1, f"{path.name}: no diagram or sketch drawn by coursekit.views.figures"


@pytest.mark.parametrize("name", MODEL_CHAPTERS)
def test_model_chapter_shows_its_derivation_in_sympy_cells_checked_by_the_package(name: str) -> None:
    code = [_source(c) for c in _cells(ROOT / "notebooks" / name) if c["cell_type"] == "code"]
    sympy_cells = [c for c in code if COUNTS.SYMPY.search(c)]
    assert len(sympy_cells) >= 5, f"{name}: {len(sympy_cells)} SymPy cells"
    checked = [c for c in sympy_cells if PACKAGE_CHECK.search(c)]
    assert len(checked) >= 5, f"{name}: only {len(checked)} SymPy cells check their step against the package"
    assert max(len(c.splitlines()) for c in checked) <= 30, f"{name}: a derivation cell is too long to read"


def test_course_counts_counts_what_it_says() -> None:
    nb = {"cells": [
        {"cell_type": "markdown", "source": ["One two three {glue:text}`x:.2f` `twip.eq41`.\n:::{exercise}\n"]},
        {"cell_type": "code", "source": ["from coursekit.views.figures.block_diagrams import continuous_loop\n"
                                         "import sympy as sp\nfig = continuous_loop()\ncheck_answer(\"ch1.ex1\", 2)"],
         "outputs": [{"data": {"image/png": "iVBOR", "text/plain": "<Figure>"}}]},
        {"cell_type": "code", "source": ["state_feedback_loop(1)"],
         "outputs": [{"data": {"image/png": "iVBOR"}}]},
    ]}
    c = COUNTS.notebook_counts(nb)
    assert (c["glued_numbers"], c["inline_claim_ids"], c["exercises"], c["coding_exercises"]) == (1, 1, 1, 1)
    assert (c["drawings"], c["figures"], c["sympy_cells"]) == (1, 2, 1)  # state_feedback_loop not imported
