"""The checks an assignment's tests call, in the student's kernel.

:func:`check_format` is the public test (``grader.check`` in the student's notebook): it says
whether an answer has the right form (a number, True or False, so many numbers), never whether
it is right. :func:`grade` is the hidden test: it passes when :func:`coursekit.exercises.check_answer`
accepts the answer (the answer and tolerances of the :class:`~coursekit.exercises.Exercise`,
computed by the package) and fails with one word otherwise (``wrong``, ``no answer``), never
with the checker's hint or the side the answer lies on.
"""

from __future__ import annotations

import numbers
from typing import Any

from coursekit.exercises import check_answer, exercise

__all__ = ["check_format", "grade", "verdict"]


def _is_number(value: Any) -> bool:
    if isinstance(value, bool):
        return False
    if isinstance(value, numbers.Number):
        return True
    try:
        return isinstance(value.item(), numbers.Number) and not isinstance(value.item(), bool)
    except (AttributeError, ValueError):
        return False


def form_problem(exercise_id: str, value: Any) -> str:
    """What is wrong with the answer's form ("" when it has the right form)."""
    want = exercise(exercise_id).expected()
    if value is None:
        return "no answer yet: replace None with what your code finds"
    if isinstance(want, bool):
        return "" if isinstance(value, bool) else f"the answer is True or False, got {type(value).__name__}"
    if isinstance(want, tuple):
        try:
            items = list(value)
        except TypeError:
            return f"the answer is {len(want)} numbers, got {type(value).__name__}"
        if len(items) != len(want) or not all(_is_number(v) for v in items):
            return f"the answer is {len(want)} numbers"
        return ""
    return "" if _is_number(value) else f"the answer is a number, got {type(value).__name__}"


def check_format(exercise_id: str, value: Any) -> None:
    """The public test: AssertionError saying what is wrong with the answer's form."""
    problem = form_problem(exercise_id, value)
    assert not problem, f"{exercise_id}: {problem}"


def verdict(exercise_id: str, value: Any) -> str:
    """``right``, ``no answer`` or ``wrong``."""
    if value is None:
        return "no answer"
    return "right" if check_answer(exercise_id, value).right else "wrong"


def grade(exercise_id: str, value: Any) -> None:
    """The hidden test: passes when the answer is right; AssertionError("wrong" / "no answer") otherwise."""
    word = verdict(exercise_id, value)
    if word != "right":
        raise AssertionError(word)
