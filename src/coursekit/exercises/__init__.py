"""Checked answers for the chapters' coding exercises.

A coding exercise asks the student to write or change code (move a zero until a
requirement holds, redo a derivation step with another parameter, find the sample
time at which a loop goes unstable) and to hand the number they found to the checker::

    from coursekit.exercises import check_answer
    check_answer("ch5.ex2", my_answer)

:func:`check_answer` says right or wrong, and when wrong gives the exercise's hint
and, for a number, whether the answer is too large or too small. It never raises on a
student's value: ``None`` (not answered yet), a string, a NaN or a list of the wrong
length each get a sentence saying what is wrong. Only an unknown exercise id raises
:class:`ValueError` (naming ``exercise_id`` and listing the known ones).

Every expected answer is **computed** by the package when first asked for (cached),
never typed: each chapter's module (``ch01`` ... ``ch12``) lists its
:class:`Exercise` entries, each with an ``answer`` function calling the same code
the chapter uses. ``tests/test_exercises.py`` checks every exercise with its right
answer and with wrong ones.
"""

from __future__ import annotations

import cmath
import math
import numbers
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from importlib import import_module
from typing import Any

__all__ = ["Exercise", "Check", "check_answer", "exercises", "exercise", "expected"]

#: The chapters' exercise modules, in book order.
CHAPTERS = ("ch01", "ch02", "ch03", "ch04", "ch05", "ch06", "ch07", "ch08", "ch09", "ch10", "ch11",
            "ch12")

#: What a coding exercise asks the student to do (for the course's counts).
KINDS = ("compute", "change-parameter", "derive", "design", "find-limit")

Answer = float | complex | bool | tuple[float, ...]


@dataclass(frozen=True)
class Exercise:
    """One checked coding exercise.

    ``id``: ``"chN.exM"``, as the notebook's exercise cell calls it. ``question``: one
    line. ``answer``: computes the expected value (a real number, a complex number, a
    bool or a tuple of real numbers) with the package. ``rel_tol`` / ``abs_tol``: how
    close a number must be (``math.isclose``; element-wise for tuples, a complex
    number by its distance). ``unit``: shown with the value. ``hint``: one sentence for
    a wrong answer. ``kind``: one of :data:`KINDS`. ``unordered``: a tuple answer may
    come in any order (the roots of a polynomial). ``mistakes``: computes the wrong answers a
    student is likely to give (a sign error, the published value where it is wrong, a value
    printed elsewhere in the chapter, the result of the obvious call on the wrong system),
    each under a few words saying where it comes from; ``tests/test_exercises.py`` checks
    that the checker rejects every one.
    """

    id: str
    question: str
    answer: Callable[[], Answer]
    hint: str
    kind: str = "compute"
    rel_tol: float = 1e-3
    abs_tol: float = 0.0
    unit: str = ""
    unordered: bool = False
    mistakes: Callable[[], dict[str, Answer]] | None = None
    _cache: list[Answer] = field(default_factory=list, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"kind must be one of {KINDS}, got {self.kind!r}")
        if not (self.rel_tol >= 0.0 and self.abs_tol >= 0.0) or self.rel_tol == self.abs_tol == 0.0:
            raise ValueError("rel_tol and abs_tol must be non-negative and not both 0")

    def expected(self) -> Answer:
        """The right answer, computed once."""
        if not self._cache:
            self._cache.append(self.answer())
        return self._cache[0]

    def wrong_answers(self) -> dict[str, Answer]:
        """The likely wrong answers, by where each comes from (empty if none are listed)."""
        return {} if self.mistakes is None else dict(self.mistakes())


@dataclass(frozen=True)
class Check:
    """The checker's verdict: ``right`` and the ``message`` shown (also its repr)."""

    exercise_id: str
    right: bool
    message: str

    def __bool__(self) -> bool:
        return self.right

    def __repr__(self) -> str:
        return self.message

    def _repr_markdown_(self) -> str:
        return ("**Right.** " if self.right else "**Not yet.** ") + self.message.split(": ", 1)[-1]


def exercises() -> dict[str, Exercise]:
    """Every exercise by id, in book order."""
    out: dict[str, Exercise] = {}
    for name in CHAPTERS:
        for ex in import_module(f"{__name__}.{name}").EXERCISES:
            if ex.id in out:
                raise ValueError(f"exercise id {ex.id!r} is defined twice")
            if not ex.id.startswith(f"ch{int(name[2:])}."):
                raise ValueError(f"exercise id {ex.id!r} is not chapter {int(name[2:])}'s")
            out[ex.id] = ex
    return out


def exercise(exercise_id: str) -> Exercise:
    """The exercise ``exercise_id``; ValueError naming it (and the known ids) if unknown."""
    known = exercises()
    if not isinstance(exercise_id, str) or exercise_id not in known:
        raise ValueError(f"exercise_id: no exercise {exercise_id!r}; the exercises are "
                         + ", ".join(known))
    return known[exercise_id]


def expected(exercise_id: str) -> Answer:
    """The right answer of ``exercise_id`` (for instructors and tests)."""
    return exercise(exercise_id).expected()


def _fmt(x: Any, unit: str = "") -> str:
    if isinstance(x, complex):
        return f"{x.real:.6g} {'+' if x.imag >= 0 else '-'} {abs(x.imag):.6g}j{unit}"
    if isinstance(x, tuple):
        return "(" + ", ".join(_fmt(v) for v in x) + ")" + unit
    if isinstance(x, float):
        return f"{x:.6g}{unit}"
    return f"{x}{unit}"


def _as_number(value: Any) -> complex | float | None:
    if isinstance(value, bool) or not isinstance(value, numbers.Number):
        try:  # numpy scalars and 0-d arrays
            value = value.item()  # type: ignore[union-attr]
        except (AttributeError, ValueError):
            return None
        if isinstance(value, bool) or not isinstance(value, numbers.Number):
            return None
    if isinstance(value, numbers.Real):
        return float(value)
    return complex(value)


def _close(got: complex | float, want: complex | float, ex: Exercise) -> bool:
    if isinstance(want, complex) or isinstance(got, complex):
        return abs(complex(got) - complex(want)) <= max(ex.rel_tol * abs(complex(want)), ex.abs_tol)
    return math.isclose(float(got), float(want), rel_tol=ex.rel_tol, abs_tol=ex.abs_tol)


def _wrong(ex: Exercise, what: str) -> Check:
    return Check(ex.id, False, f"{ex.id}, not yet: {what} Hint: {ex.hint}")


def check_answer(exercise_id: str, value: Any) -> Check:
    """Check a student's ``value`` for ``exercise_id``: right, or wrong with a hint."""
    ex = exercise(exercise_id)
    want = ex.expected()
    if value is None:
        return Check(ex.id, False, f"{ex.id}: no answer yet. {ex.question}")
    if isinstance(want, bool):
        if not isinstance(value, bool):
            return _wrong(ex, f"the answer is True or False, got {value!r}.")
        if value == want:
            return Check(ex.id, True, f"{ex.id}, right: {value}.")
        return _wrong(ex, f"{value} is not it.")
    if isinstance(want, tuple):
        if isinstance(value, (str, bytes)) or not isinstance(value, Sequence) and not hasattr(value, "__len__"):
            return _wrong(ex, f"the answer is {len(want)} numbers, got {value!r}.")
        items = [_as_number(v) for v in list(value)]
        if len(items) != len(want):
            return _wrong(ex, f"the answer is {len(want)} numbers, got {len(items)}.")
        if any(v is None or not cmath.isfinite(v) for v in items):
            return _wrong(ex, "every entry must be a finite number.")
        got = [v for v in items if v is not None]
        if ex.unordered:
            key = lambda z: (complex(z).real, complex(z).imag)  # noqa: E731
            got, want_l = sorted(got, key=key), sorted(want, key=key)
        else:
            want_l = list(want)
        if all(_close(g, w, ex) for g, w in zip(got, want_l)):
            return Check(ex.id, True, f"{ex.id}, right: {_fmt(tuple(got), ex.unit)}.")
        return _wrong(ex, f"{_fmt(tuple(got), ex.unit)} is not it.")
    got1 = _as_number(value)
    if got1 is None:
        return _wrong(ex, f"the answer is a number, got {value!r}.")
    if not cmath.isfinite(got1):
        return _wrong(ex, f"the answer is a finite number, got {_fmt(got1)}.")
    if _close(got1, want, ex):
        return Check(ex.id, True, f"{ex.id}, right: {_fmt(got1, ex.unit)}.")
    side = ""
    if not isinstance(want, complex) and not isinstance(got1, complex):
        side = " It is too large." if got1 > want else " It is too small."
    return _wrong(ex, f"{_fmt(got1, ex.unit)} is not it.{side}")
