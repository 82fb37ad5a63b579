"""The coding exercises' checker (coursekit.exercises): every exercise accepts its
computed answer, refuses wrong ones with a hint, and is asked in its chapter's notebook."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest

from coursekit.exercises import CHAPTERS, KINDS, Exercise, check_answer, exercises, expected

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"
ALL = exercises()
#: The exercises whose answer is not one real number, and those whose answer is a small whole number
#: found by a scan. Typed here, not computed, so that collecting the tests computes no answer (every
#: pytest worker collects them all); test_the_answer_kinds_are_as_listed checks both lists.
TUPLE_ANSWERS = frozenset({"ch12.ex2", "ch8.ex1", "ch8.ex2"})
WHOLE_NUMBER_ANSWERS = frozenset({"ch7.ex1", "ch9.ex3", "ch10.ex3"})


def _wrong_value(want):
    if isinstance(want, bool):
        return not want
    if isinstance(want, tuple):
        return tuple(w * 1.5 + 1.0 for w in want)
    return want * 1.5 + (1.0 if want == 0 else 0.0)


def _notebook(chapter: int) -> str:
    (path,) = NOTEBOOKS.glob(f"{chapter:02d}_*.ipynb")
    nb = json.loads(path.read_text(encoding="utf-8"))
    return "\n".join("".join(c["source"]) for c in nb["cells"])


@pytest.mark.parametrize("chapter", [int(c[2:]) for c in CHAPTERS])
def test_every_chapter_has_two_coding_exercises_asked_in_its_notebook(chapter):
    ids = [i for i in ALL if i.startswith(f"ch{chapter}.")]
    assert len(ids) >= 2, f"chapter {chapter} has {len(ids)} checked exercises"
    text = _notebook(chapter)
    for i in ids:
        assert re.search(rf"check_answer\(\s*[\"']{re.escape(i)}[\"']", text), f"{i} not asked in its notebook"


@pytest.mark.parametrize("exercise_id", list(ALL))
def test_right_answer_is_right_and_wrong_answer_is_wrong(exercise_id):
    ex = ALL[exercise_id]
    assert ex.kind in KINDS
    want = expected(exercise_id)
    right = check_answer(exercise_id, want)
    assert right.right and "right" in right.message, right.message
    wrong = check_answer(exercise_id, _wrong_value(want))
    assert not wrong.right and ex.hint in wrong.message, wrong.message
    assert not check_answer(exercise_id, None).right
    assert "not yet" in check_answer(exercise_id, "twelve").message


def test_the_answer_kinds_are_as_listed():
    assert {i for i, e in ALL.items() if not isinstance(e.expected(), float)} == TUPLE_ANSWERS
    assert {i for i, e in ALL.items() if isinstance(e.expected(), float) and e.expected().is_integer()
            and abs(e.expected()) < 100} == WHOLE_NUMBER_ANSWERS


@pytest.mark.parametrize("exercise_id", [i for i in ALL if i not in TUPLE_ANSWERS])
def test_a_number_within_tolerance_is_right_and_says_too_large_or_small(exercise_id):
    ex = ALL[exercise_id]
    want = ex.expected()
    near = want * (1 + ex.rel_tol / 4) if want else ex.abs_tol / 4
    assert check_answer(exercise_id, near).right
    far = want + max(abs(want) * 10 * ex.rel_tol, 10 * ex.abs_tol, 1e-9)
    assert "too large" in check_answer(exercise_id, far).message
    assert not check_answer(exercise_id, math.nan).right


def test_unknown_id_names_the_parameter():
    with pytest.raises(ValueError, match="exercise_id"):
        check_answer("ch99.ex1", 1.0)


def test_exercise_refuses_bad_kind_and_tolerance():
    with pytest.raises(ValueError, match="kind"):
        Exercise("ch1.ex9", "q", lambda: 1.0, "h", kind="essay")
    with pytest.raises(ValueError, match="rel_tol"):
        Exercise("ch1.ex9", "q", lambda: 1.0, "h", rel_tol=0.0)


def test_checker_on_a_made_up_exercise():
    ex = Exercise("ch1.ex9", "How much is 2 + 2?", lambda: 4.0, "Add them.", rel_tol=1e-6)
    import coursekit.exercises as module
    ALL_WITH = {**ALL, ex.id: ex}
    orig = module.exercises
    module.exercises = lambda: ALL_WITH
    try:
        assert check_answer("ch1.ex9", 4).right
        assert "too small" in check_answer("ch1.ex9", 3.9).message
        assert "too large" in check_answer("ch1.ex9", 4.1).message
        assert not check_answer("ch1.ex9", [4.0]).right
        assert not check_answer("ch1.ex9", True).right
    finally:
        module.exercises = orig


# --------------------------------------------------------------------------
# Issue 20, item 3: the checkers reject the likely wrong answers, and no exercise is
# answered by copying a number its chapter prints.
# --------------------------------------------------------------------------
@pytest.mark.parametrize("exercise_id", list(ALL))
def test_the_checker_rejects_each_likely_wrong_answer(exercise_id):
    """At least three likely wrong answers per exercise (Exercise.mistakes), each rejected with the hint."""
    ex = ALL[exercise_id]
    wrong = ex.wrong_answers()
    assert len(wrong) >= 3, f"{exercise_id} lists {len(wrong)} likely wrong answers"
    accepted = {what: value for what, value in wrong.items() if check_answer(exercise_id, value).right}
    assert not accepted, f"{exercise_id} accepts likely wrong answers: {accepted}"
    for value in wrong.values():
        assert ex.hint in check_answer(exercise_id, value).message


_NUMBER = re.compile(r"(?<![\w.])-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")
_GLUE_REF = re.compile(r"\{glue(?::[a-z]+)?\}`([^`:]+)")
_HIDDEN = {"remove-cell", "remove-input"}


def _significant_digits(token: str) -> int:
    mantissa = re.split(r"[eE]", token.lstrip("-"))[0]
    return len(mantissa.replace(".", "").lstrip("0"))


_SCRIPT = re.compile(r"<(script|style)\b.*?</\1>", re.S | re.I)


def printed_numbers(chapter: int) -> list[float]:
    """Every number of three or more significant digits a reader of the chapter sees outside the
    exercises' solutions: markdown, shown code, outputs, and glued values used outside a solution."""
    (path,) = NOTEBOOKS.glob(f"{chapter:02d}_*.ipynb")
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    solution = [c for c in cells if c["cell_type"] == "markdown"
                and "".join(c["source"]).lstrip().startswith(":::{solution}")]
    glued_outside = {n for c in cells if c["cell_type"] == "markdown" and c not in solution
                     for n in _GLUE_REF.findall("".join(c["source"]))}
    texts: list[str] = []
    for c in cells:
        if c in solution:
            continue
        tags = set(c.get("metadata", {}).get("tags", []))
        if c["cell_type"] == "markdown" or not tags & _HIDDEN:
            texts.append("".join(c["source"]))
        for out in c.get("outputs", []):
            name = out.get("metadata", {}).get("scrapbook", {}).get("name")
            if name is not None and name not in glued_outside:
                continue
            if "text" in out:
                texts.append("".join(out["text"]))
            for kind, value in out.get("data", {}).items():
                if "text/" in kind:
                    text = "".join(value) if isinstance(value, list) else value
                    if kind == "text/html":   # a script's data (an explorer's JSON) is not read by the reader
                        text = _SCRIPT.sub(" ", text)
                    texts.append(text)
    return [float(t) for text in texts for t in _NUMBER.findall(text) if _significant_digits(t) >= 3]


def test_printed_numbers_finds_a_glued_value_and_skips_a_solution():
    import control

    from coursekit.plants import ROBOT

    eq64_pole = float(max(control.poles(ROBOT.transfer_function("published")).real))
    numbers = printed_numbers(4)
    assert any(math.isclose(n, eq64_pole, rel_tol=1e-9) for n in numbers)   # glued as ol_pole
    assert not any(check_answer("ch4.ex1", n).right for n in numbers)


# A small whole number found by a scan (ch7.ex1's gain 3) is not copied from a page: the same digits stand
# for other things there (a 3-degree release). Its wrong answers are tested instead.
@pytest.mark.parametrize("exercise_id", [i for i in ALL if i not in WHOLE_NUMBER_ANSWERS])
def test_no_exercise_is_answered_by_a_number_its_chapter_prints(exercise_id):
    ex = ALL[exercise_id]
    want = ex.expected()
    numbers = printed_numbers(int(exercise_id[2:].split(".")[0]))
    if isinstance(want, tuple):
        found = [any(math.isclose(n, w, rel_tol=ex.rel_tol, abs_tol=ex.abs_tol) for n in numbers) for w in want]
        assert not all(found), f"{exercise_id}: every entry of {want} is printed in its chapter"
        return
    copied = [n for n in numbers if check_answer(exercise_id, n).right]
    assert not copied, f"{exercise_id} is answered by {copied[:3]}, printed in its chapter"


def test_an_integer_answer_accepts_only_that_integer():
    assert check_answer("ch7.ex1", expected("ch7.ex1")).right
    assert not check_answer("ch7.ex1", expected("ch7.ex1") - 0.4).right


def test_the_fastest_fall_exercise_says_what_is_held_fixed():
    question = ALL["ch3.ex2"].question
    assert "J_p" in question and "stays" in question and "own centre of mass" in question
