"""``glue`` for the chapters: MyST-NB's when it is installed, a plain stand-in when it is not.

A chapter stores the numbers its prose shows with ``glue(name, value, display=False)``; the book
build (MyST-NB) reads them back into the text. A student who downloads one chapter installs the
course's wheel and JupyterLab only (``book/students.md``), which bring no MyST-NB, and a chapter
that imported ``myst_nb`` stopped at its first cell. The chapters import :func:`glue` from here
instead: with MyST-NB installed (the book build, ``make lab``, CI) it *is* ``myst_nb.glue``, so
the stored outputs are the same; without it, a value glued with ``display=True`` is displayed and
one glued with ``display=False`` is not, which is all a reader of the live notebook sees of a
glue anyway. ``tests/test_student_install.py`` runs every chapter in a fresh environment made as
the students' page says.
"""

from __future__ import annotations

from typing import Any

__all__ = ["glue", "HAS_MYST_NB"]

try:
    from myst_nb import glue as _myst_glue
except ImportError:  # a student's install: the course's wheel and JupyterLab, no MyST-NB
    _myst_glue = None

#: Whether glued values are recorded for the book (MyST-NB installed).
HAS_MYST_NB = _myst_glue is not None


def glue(name: str, variable: Any, display: bool = True) -> None:
    """Record ``variable`` under ``name`` for the book (MyST-NB's ``glue``), or, without MyST-NB,
    display it when ``display`` is true."""
    if not isinstance(name, str) or not name:
        raise ValueError(f"name must be a non-empty string, got {name!r}")
    if _myst_glue is not None:
        _myst_glue(name, variable, display=display)
        return
    if display:
        from IPython.display import display as show

        show(variable)
