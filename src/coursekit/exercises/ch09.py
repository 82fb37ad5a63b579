"""Chapter 9's checked coding exercises (see :mod:`coursekit.exercises`)."""

from __future__ import annotations

from coursekit.exercises import Exercise

#: Chapter 9's exercises, in the order the chapter asks them.
EXERCISES: list[Exercise] = []
