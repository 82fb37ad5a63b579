"""A second reader of the course's prose (issue 20, item 5): a number a computation can give is glued.

Every number of two or more significant digits in a markdown cell of ``notebooks/*.ipynb`` or
in ``book/*.md`` must be one of:

* glued (``{glue:text}`name:fmt```: the role is removed before scanning);
* a number a source prints (any :class:`coursekit.sources.Published` value of cintra2021 or
  teles2019, in its own unit, or in ms for a time in s, in g for a mass in kg, or in % for a
  fraction, as printed or rounded to the digits typed), since the audit gives each of them a verdict;
* the angle condition's 180 and 360 degrees, the 180/π of a conversion, and a Python version;
* a label: an equation, table, section, figure, appendix or listing number, a year, an
  exercise id or label, a directive's argument, a heading's number, a part number (MPU-6050), a
  subscript (``s_{1,2}``);
* or listed in ``tests/typed_numbers.json``, the known backlog of typed numbers, by page.

The backlog may only shrink: the test fails on a typed number that is not in it (a new one)
and on a listed one that is no longer typed (take it off the list). Numbers of one
significant digit (``1/8 step``, ``s = -1``, ``5 ms``) are not scanned: they are the
parameters of a question more often than its results. Code, inline code, math roles and MyST
references are not prose and are not scanned; inline math (``$...$``) is, because a reader
reads it as a statement.

The second half (:func:`unnamed_hidden_poles`): in the robot's chapters, whose PID loops all
cancel the plant's zero at ``s = 0`` with the integrator's pole, a sentence that calls such a
loop stable must say what is left out, in the same paragraph: the hidden pole (or the
cancellation, the drift, ``z = 1``, ``s = 0``), "as seen from the tilt", or a reference to the
section that explains it (``sec-dpid-hidden-pole``).
"""

from __future__ import annotations

import json
import math
import re
from collections import Counter
from pathlib import Path

import pytest

from conftest import ROOT

BACKLOG_FILE = ROOT / "tests" / "typed_numbers.json"
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
PAGES = sorted((ROOT / "book").glob("*.md"))

_NOT_PROSE = [
    re.compile(r"```.*?```", re.S),                               # code blocks
    re.compile(r"\{[a-z:]+\}`[^`]*`"),                             # roles: glue, ref, eq, numref, cite, doc
    re.compile(r"`[^`]*`"),                                        # inline code
    re.compile(r"^:[a-z_-]+:.*$", re.M),                           # directive options
    re.compile(r"^\(.*\)=\s*$", re.M),                             # labels
    re.compile(r"^#.*$", re.M),                                    # headings (their numbers are labels)
    re.compile(r"https?://\S+"),
    re.compile(r"!\[[^\]]*\]\([^)]*\)"),
    re.compile(r"\b(?:Eqs?|Equations?)\.?\s*\(\d+[a-z]?\)(?:\s*(?:-|–|to|and|,)\s*\(\d+[a-z]?\))*"),
    re.compile(r"\((\d+)\)(?:\s*(?:-|–|to|and|,)\s*\(\d+\))*"),    # bare equation numbers
    re.compile(r"\b(?:Tables?|Sections?|Figs?\.?|Figures?|Appendi(?:x|ces)|Listings?|Chapters?|Items?|Exercises?|"
               r"Steps?|Lines?)\s+[\dIVX]+(?:\.\d+)*(?:\s*(?:-|–|\band\b|\bto\b)\s*\d+(?:\.\d+)*)*", re.I),
    re.compile(r"\b(?:19|20)\d\d\b"),
    re.compile(r"\bch\d+\.ex\d+\b"),
    re.compile(r"\bPython\s+\d+\.\d+"),
    re.compile(r"-?\b(?:180|360)\s*(?:°|\^\\circ|deg|\(\\mathrm\{mod\}|\\pmod|\(mod)"),   # the angle condition's constants
    re.compile(r"\b180\s*/\s*\\pi|\\pi\s*/\s*180"),                       # degrees per radian
    re.compile(r"\bMPU-\d+"),                                                 # a part number
    re.compile(r"_\{[\d,]+\}"),                                              # subscripts: s_{1,2}
    re.compile(r"^:::\{[a-z-]+\}.*$", re.M),                                  # a directive's line: its argument is a label
    re.compile(r"\bex-[a-z0-9-]+"),                                           # exercise labels
]
_NUMBER = re.compile(r"(?<![\w.])-?\d+(?:[.,]\d+)?(?![\w.]*\d)")


def _significant_digits(token: str) -> int:
    """``0.090`` has 2, ``6050`` has 3, ``500`` has 1 (a whole number's trailing zeros are not counted)."""
    digits = token.lstrip("-")
    if "." in digits or "," in digits:
        return len(digits.replace(".", "").replace(",", "").lstrip("0"))
    return len(digits.lstrip("0").rstrip("0"))


def _source_values() -> list[float]:
    from coursekit.sources import Published, cintra2021, teles2019

    def flat(v):
        if isinstance(v, (tuple, list)):
            for x in v:
                yield from flat(x)
        elif isinstance(v, complex):
            yield v.real
            yield v.imag
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            yield float(v)

    out: list[float] = []
    for module in (cintra2021, teles2019):
        for obj in vars(module).values():
            if isinstance(obj, Published):
                units = obj.unit if isinstance(obj.unit, tuple) else None
                for k, x in enumerate(flat(obj.value)):
                    unit = units[k] if units is not None and k < len(units) else obj.unit
                    scales = ([1.0] + ([1000.0] if unit in ("s", "kg") else [])   # ms, g
                              + ([100.0] if unit == "" else []))
                    out += [s * x for s in scales] + [-s * x for s in scales]
    return out


def typed_numbers(text: str, source_values: list[float]) -> list[str]:
    """The numbers of ``text``'s prose that are typed: not glued, not a source's, not a label."""
    for pattern in _NOT_PROSE:
        text = pattern.sub(" ", text)
    out = []
    for token in _NUMBER.findall(text):
        if _significant_digits(token) < 2:
            continue
        x = float(token.replace(",", "."))
        decimals = len(re.split(r"[.,]", token)[1]) if re.search(r"[.,]", token) else 0
        if any(math.isclose(x, round(v, decimals), rel_tol=1e-9, abs_tol=1e-12) for v in source_values):
            continue                                                # a source's value, as printed or rounded
        out.append(token)
    return out


def _markdown(path: Path) -> list[str]:
    if path.suffix == ".md":
        return [path.read_text(encoding="utf-8")]
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    return ["".join(c["source"]) for c in cells if c["cell_type"] == "markdown"]


def page_inventory() -> dict[str, list[str]]:
    values = _source_values()
    inventory = {}
    for path in [*NOTEBOOKS, *PAGES]:
        found = sorted(t for text in _markdown(path) for t in typed_numbers(text, values))
        if found:
            inventory[str(path.relative_to(ROOT))] = found
    return inventory


def test_the_scanner_skips_glue_labels_and_source_values_and_finds_a_typed_number():
    values = _source_values()
    text = ("The pole is {glue:text}`ol_pole:.4f` rad/s (Eq. (64), Table 3, Section 5.3, 2021); Table 3's l is "
            "0.045 m, and the loop settles in 0.42 s.")
    assert typed_numbers(text, values) == ["0.42"]
    assert typed_numbers("a gain of 6050 pulses", values) == ["6050"]
    assert typed_numbers("1/8 step and s = -1", values) == []


def test_typed_numbers_in_prose_are_only_the_known_backlog_and_it_only_shrinks():
    backlog = json.loads(BACKLOG_FILE.read_text(encoding="utf-8"))
    now = page_inventory()
    new, gone = {}, {}
    for page in sorted(set(now) | set(backlog)):
        have, listed = Counter(now.get(page, [])), Counter(backlog.get(page, []))
        if have - listed:
            new[page] = sorted((have - listed).elements())
        if listed - have:
            gone[page] = sorted((listed - have).elements())
    assert not new, ("numbers typed in prose: glue them (a computation gives them) or, if a source prints them, "
                     f"make them a Published value: {new}")
    assert not gone, f"no longer typed, take them off tests/typed_numbers.json: {gone}"


if __name__ == "__main__":  # pragma: no cover - regenerate the backlog: python tests/test_second_reader.py
    BACKLOG_FILE.write_text(json.dumps(page_inventory(), indent=1, ensure_ascii=False) + "\n", encoding="utf-8")


# ---------------------------------------------------------------- stability words and hidden poles
#: The chapters whose loops are the robot's PID loops (the integrator cancels the plant's zero).
ROBOT_LOOP_CHAPTERS = sorted((ROOT / "notebooks").glob("0[4-8]_*.ipynb"))
_POSITIVE = re.compile(r"(?<![Uu]n)(?<!not )(?<!never )\b(?:is|are|stays|remains|becomes) (?:\*{1,2})?stable\b")
_NEGATED = re.compile(r"\b(?:No|no|none|not|never|Nothing)\b[^.]*$")
_OTHER_LOOPS = re.compile(r"propeller|report|teles2019|LQR|state feedback|state-feedback", re.I)
_NAMED = re.compile(r"hidden|as seen from the tilt|cancel|z = 1|s = 0|drift|sec-dpid-hidden-pole")


def unnamed_hidden_poles(text: str) -> list[str]:
    """The sentences of ``text`` that call a loop stable in a paragraph that does not say which pole
    it leaves out (see the module doc). Paragraphs about the propeller or a state-feedback loop,
    which hide no pole, are skipped."""
    out = []
    for para in re.split(r"\n\s*\n", text):
        if _OTHER_LOOPS.search(para) or _NAMED.search(para):
            continue
        for m in _POSITIVE.finditer(para):
            start = max(para.rfind(". ", 0, m.start()), para.rfind("\n-", 0, m.start()), 0)
            if not _NEGATED.search(para[start:m.start()]):
                out.append(" ".join(para[start:m.end() + 40].split()))
    return out


def test_the_hidden_pole_check_finds_an_unnamed_stable_loop():
    assert unnamed_hidden_poles("The PID loop is stable, with poles at -8 +- j10.9.") != []
    assert unnamed_hidden_poles("The loop is stable as seen from the tilt.") == []
    assert unnamed_hidden_poles("No version is stable at 5 ms.") == []
    assert unnamed_hidden_poles("The loop is unstable.") == []
    assert unnamed_hidden_poles("The propeller loop is stable.") == []
    assert unnamed_hidden_poles("The loop is stable.\n\nIts pole at s = 0 is hidden.") != []


@pytest.mark.parametrize("path", ROBOT_LOOP_CHAPTERS, ids=lambda p: p.name)
def test_every_stable_robot_loop_says_what_it_leaves_out(path):
    found = [s for text in _markdown(path) for s in unnamed_hidden_poles(text)]
    assert found == [], f"{path.name}: a loop called stable without naming its hidden pole: {found}"


# ---------------------------------------------------------------- displayed formulas
def test_no_display_formula_is_typed():
    """A displayed formula is glued (``{glue:math}``) from :mod:`coursekit.views.formulas`, whose
    expressions the claims ``course.formula.*`` check against their derivations; none is typed as
    ``$$ ... $$`` (``tests/test_formulas.py`` checks the glue)."""
    typed = {}
    for path in [*NOTEBOOKS, *PAGES]:
        for text in _markdown(path):
            prose = re.sub(r"```.*?```", " ", text, flags=re.S)
            if "$$" in prose or "```{math}" in text:
                typed.setdefault(str(path.relative_to(ROOT)), 0)
                typed[str(path.relative_to(ROOT))] += prose.count("$$") // 2 + text.count("```{math}")
    assert typed == {}
