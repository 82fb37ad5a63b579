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


@pytest.mark.parametrize("exercise_id", [i for i, e in ALL.items()
                                         if isinstance(e.expected(), float)])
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
