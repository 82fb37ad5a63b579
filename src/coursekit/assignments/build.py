"""Building a chapter's assignment with otter-grader's ``otter assign``.

:func:`master_notebook` writes, from :func:`~coursekit.assignments.source.read_chapter`, an
otter-assign master notebook: the assignment's config, a setup cell importing coursekit, the
chapter's code the exercises build on, and per exercise a question block (the statement, a
solution cell whose prompt is the chapter's starter cell, a public test of the answer's form and
a hidden test that grades it with :func:`coursekit.assignments.checks.grade`). :func:`build_chapter`
runs ``otter assign`` on it (in a worker forked from :mod:`coursekit.assignments.zygote`; its
output goes to ``chNN/otter-assign.log``), which runs the hidden tests against the solutions (the
build fails unless every solution scores full marks) and writes ``student/`` (the notebook to hand
out: solutions and hidden tests removed) and ``autograder/`` (the autograder zip ``otter run``
grades with), and copies the zip to ``autograder.zip``.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import coursekit
from coursekit.assignments.kernel import kernel_env, skip_slow_imports
from coursekit.assignments.source import NOTEBOOKS, ChapterSource, read_chapter
from coursekit.assignments.zygote import Zygote
from coursekit.exercises import CHAPTERS

__all__ = ["master_notebook", "build_chapter", "build_all", "student_notebook", "autograder_zip",
           "POINTS"]

#: Points per exercise (all of them on the hidden test; the public form check is worth 0).
POINTS = 1

_INSTRUCTIONS = """\
Answer each exercise in its code cell: write the code, and put what it finds in the variable
`{example}` (each exercise has its own, named in its cell). `grader.check(...)` after each exercise
only checks that the answer has the right form (a number, True or False, so many numbers); whether it
is right is graded later, by hidden tests. Run the notebook top to bottom before handing it in
(*Restart Kernel and Run All*): it is graded by running it again, each cell with a time limit.

The notebook needs the course package and otter-grader: open it in a clone of the course's
repository (`make lab`; its environment has both), or install the course's wheel and
`pip install otter-grader`.
"""


def _raw(text: str) -> dict:
    return {"cell_type": "raw", "metadata": {}, "source": text}


def _md(text: str) -> dict:
    return {"cell_type": "markdown", "metadata": {}, "source": text}


def _code(text: str) -> dict:
    return {"cell_type": "code", "metadata": {}, "source": text, "outputs": [], "execution_count": None}


def _version_guard(src: ChapterSource) -> str:
    text = src.notebook.read_text(encoding="utf-8")
    m = re.search(r'expect_version\(\\?"([\d.]+)\\?"\)', text)
    version = m.group(1) if m else ".".join(coursekit.__version__.split(".")[:2])
    return ("%matplotlib inline\n"
            "import coursekit  # the course package: run this notebook in a clone of the course's repository\n"
            f'_ = coursekit.expect_version("{version}")')


def assignment_name(chapter: int) -> str:
    """The otter assignment name of a chapter, ``ch05`` (submissions are matched to it)."""
    return f"ch{chapter:02d}"


def master_notebook(src: ChapterSource) -> dict:
    """The otter-assign master notebook (nbformat 4, as a dict) of a chapter's assignment."""
    name = assignment_name(src.chapter)
    config = {
        "name": name,
        "init_cell": True,
        "check_all_cell": False,
        "export_cell": False,
        "run_tests": True,
        "tests": {"files": False, "ok_format": True},
        "generate": {"pdf": False, "show_hidden": False, "show_stdout": False},
    }
    ids = ", ".join(e.exercise.id for e in src.exercises)
    cells = [
        _raw("# ASSIGNMENT CONFIG\n" + json.dumps(config, indent=1)),
        _md(f"# Assignment {src.chapter}: the exercises of chapter *{src.title}*\n\n"
            f"Exercises {ids}, {POINTS} point each.\n\n"
            + _INSTRUCTIONS.format(example=src.exercises[0].variable)),
        _code(_version_guard(src)),
        _md("## What the chapter computed before its exercises\n\nThe exercises build on these "
            "statements of the chapter's code (only those they use). Run them first."),
        *[_code(c) for c in src.context],
        _md("## Exercises"),
    ]
    for n, e in enumerate(src.exercises, 1):
        ex = e.exercise
        prompt = '""" # BEGIN PROMPT\n' + e.starter + '\n"""  # END PROMPT\n'
        cells += [
            _raw(f"# BEGIN QUESTION\nname: {ex.id.replace('.', '_')}\npoints: [0, {POINTS}]"),
            _md(f"### Exercise {n} ({ex.id}, {POINTS} point)\n\n{e.statement}\n\n"
                f"Put your answer in `{e.variable}`" + (f" (in {ex.unit.strip()})" if ex.unit.strip() else "")
                + "."),
            _raw("# BEGIN SOLUTION"),
            _code(prompt + "# BEGIN SOLUTION NO PROMPT\n" + e.solution + "\n# END SOLUTION"),
            _raw("# END SOLUTION"),
            _raw("# BEGIN TESTS"),
            _code("from coursekit.assignments.checks import check_format\n"
                  f'check_format("{ex.id}", {e.variable})'),
            _code('""" # BEGIN TEST CONFIG\nhidden: true\n"""  # END TEST CONFIG\n'
                  "from coursekit.assignments.checks import grade\n"
                  f'grade("{ex.id}", {e.variable})'),
            _raw("# END TESTS"),
            _raw("# END QUESTION"),
        ]
    meta = json.loads(src.notebook.read_text(encoding="utf-8"))["metadata"]
    return {"cells": cells, "metadata": {"kernelspec": meta.get("kernelspec", {
        "display_name": "Python 3", "language": "python", "name": "python3"}),
        "language_info": {"name": "python"}}, "nbformat": 4, "nbformat_minor": 5}


def student_notebook(out: Path, chapter: int) -> Path:
    """Where :func:`build_chapter` puts the chapter's student notebook."""
    return Path(out) / assignment_name(chapter) / "student" / f"assignment_{assignment_name(chapter)}.ipynb"


def autograder_zip(out: Path, chapter: int) -> Path:
    """Where :func:`build_chapter` puts the chapter's autograder zip."""
    return Path(out) / assignment_name(chapter) / "autograder.zip"


def build_chapter(chapter: int, out: Path, *, run_tests: bool = True, notebooks: Path = NOTEBOOKS,
                  timeout: float = 900.0, zygote: Zygote | None = None) -> Path:
    """Build one chapter's assignment into ``out/chNN/`` (see the module); returns that folder.

    ``otter assign`` runs in a worker forked from ``zygote`` (:mod:`coursekit.assignments.zygote`;
    :func:`build_all` shares one; by default one of its own). RuntimeError (with otter's output) if
    it fails, for example when a solution no longer earns full marks (``run_tests``), or takes
    more than ``timeout`` seconds."""
    if zygote is None:
        with Zygote() as own:
            return build_chapter(chapter, out, run_tests=run_tests, notebooks=notebooks, timeout=timeout,
                                 zygote=own)
    src = read_chapter(chapter, notebooks)
    out = Path(out).resolve()          # otter assign runs in the chapter's folder
    here = out / assignment_name(chapter)
    shutil.rmtree(here, ignore_errors=True)
    (here / "master").mkdir(parents=True)
    master = here / "master" / student_notebook(out, chapter).name
    master.write_text(json.dumps(master_notebook(src), indent=1) + "\n", encoding="utf-8")
    log = here / "otter-assign.log"
    worker = zygote.start("coursekit.assignments.build:_assign", [str(master), str(here), str(run_tests)],
                          cwd=here, env=kernel_env(here / "master"), log=log)
    try:
        returncode = worker.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        returncode = None
    finally:
        worker.kill()                  # its session, if anything of it is left
    zips = sorted((here / "autograder").glob("*.zip"))
    if returncode != 0 or not zips or not student_notebook(out, chapter).exists():
        why = f"timed out after {timeout:g} s" if returncode is None else f"exit {returncode}"
        text = log.read_text(encoding="utf-8", errors="replace") if log.exists() else ""
        raise RuntimeError(f"otter assign failed for chapter {chapter} ({why}):\n{text[-8000:]}")
    shutil.copyfile(zips[-1], autograder_zip(out, chapter))
    return here


def build_all(out: Path, chapters: list[int] | None = None, *, jobs: int = 2, run_tests: bool = True,
              notebooks: Path = NOTEBOOKS) -> list[Path]:
    """Build every chapter's assignment (``chapters``: all by default), ``jobs`` at a time, and write
    ``out/index.json`` (per chapter: its exercises, their answer variables and points)."""
    chapters = chapters or [int(c[2:]) for c in CHAPTERS]
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    with Zygote() as zygote, ThreadPoolExecutor(max(1, jobs)) as pool:
        futures = {ch: pool.submit(build_chapter, ch, out, run_tests=run_tests, notebooks=notebooks,
                                   zygote=zygote)
                   for ch in chapters}
    failed = {ch: f.exception() for ch, f in futures.items() if f.exception() is not None}
    if failed:
        raise RuntimeError(f"the assignments of chapters {sorted(failed)} failed:\n\n"
                           + "\n\n".join(str(e) for e in failed.values()))
    dirs = [f.result() for f in futures.values()]
    path = out / "index.json"
    index = json.loads(path.read_text(encoding="utf-8")) if path.exists() else {}
    for ch in chapters:
        src = read_chapter(ch, notebooks)
        index[assignment_name(ch)] = {
            "title": src.title,
            "student_notebook": str(student_notebook(out, ch).relative_to(out)),
            "autograder": str(autograder_zip(out, ch).relative_to(out)),
            "exercises": [{"id": e.exercise.id, "variable": e.variable, "points": POINTS} for e in src.exercises],
        }
    path.write_text(json.dumps(dict(sorted(index.items())), indent=1) + "\n", encoding="utf-8")
    return dirs


def _assign(master: str, result: str, run_tests: str) -> None:
    """``otter assign`` (the worker :func:`build_chapter` runs), without the slow import."""
    skip_slow_imports()
    import otter.assign

    otter.assign.main(master, result, no_pdfs=True, no_run_tests=run_tests != "True")
