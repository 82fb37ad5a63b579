"""Assignments that grade themselves: each chapter's checked exercises as an otter-grader assignment.

``make assignments`` (``python -m coursekit.assignments build``) builds, for every chapter, into
``_build/assignments/chNN/``: ``student/assignment_chNN.ipynb`` (the exercises' statements and
starter cells, the chapter's code they build on, no solutions and no hidden tests),
``autograder.zip`` (otter's autograder: hidden tests that grade each answer with
:func:`coursekit.exercises.check_answer`, so with the answers and tolerances the package
computes) and ``master/`` (the otter-assign source, with solutions). ``python -m
coursekit.assignments grade SUBMISSIONS --out grades.csv`` grades a folder of handed-in notebooks
with ``otter run`` (no Docker), each cell and each submission with a time limit, into one CSV row
per student and exercise.

- :mod:`~coursekit.assignments.source`: reads a chapter's notebook (never changed);
- :mod:`~coursekit.assignments.build`: writes the otter master notebook, runs ``otter assign``;
- :mod:`~coursekit.assignments.checks`: the tests' checks, run in the student's kernel;
- :mod:`~coursekit.assignments.grading`: grades submissions, writes the CSV.
- :mod:`~coursekit.assignments.zygote`: the warm process the workers of both are forked from.

otter-grader is in the ``instructor`` extra (``pip install -e .[instructor]``; the lock has it).
"""

from __future__ import annotations

__all__ = ["build_all", "build_chapter", "grade_folder", "write_csv"]


def __getattr__(name: str):     # otter and the notebooks are read only when asked for
    if name in ("build_all", "build_chapter"):
        from coursekit.assignments import build

        return getattr(build, name)
    if name in ("grade_folder", "write_csv"):
        from coursekit.assignments import grading

        return getattr(grading, name)
    raise AttributeError(name)
