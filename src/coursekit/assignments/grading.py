"""Grading a folder of submissions with otter-grader, without Docker, into one CSV.

Each submission is graded by ``otter run`` (otter's own grading, in a Jupyter kernel of this
environment) against its chapter's ``autograder.zip``, in a worker process of its own (forked
from one warm process per batch, :mod:`coursekit.assignments.zygote`, which has imported otter):

- every cell gets ``cell_timeout`` seconds (an alarm raised in the kernel, cell by cell: a cell that
  loops is stopped with a TimeoutError and the rest of the notebook still runs and is graded);
- the whole submission gets ``time_limit`` seconds: past that its worker and kernel are killed and
  each of its exercises gets 0, ``notebook timed out`` (a loop that escapes the cell alarm);
- a cell that raises is graded as otter grades it: the notebook goes on, and an exercise whose
  answer it did not set gets 0.

Nothing a submission does stops the batch. :func:`grade_folder` writes one CSV row per (student,
exercise): ``student, chapter, exercise, points, max_points, status``, where status is one of
``right``, ``wrong``, ``no answer`` (still None), ``not defined``, ``raised <Error>``,
``cell timed out``, ``notebook timed out``, ``not graded: <why>``.

A submission is a notebook (or otter's export zip) anywhere under the folder: in
``SUBMISSIONS/<student>/...ipynb`` the student is the folder's name, in ``SUBMISSIONS/<name>.ipynb``
the file's stem. Its chapter is the otter assignment name in its metadata (``ch05``).
"""

from __future__ import annotations

import csv
import json
import os
import re
import subprocess
import tempfile
import zipfile
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from coursekit.assignments.build import POINTS, autograder_zip
from coursekit.assignments.kernel import kernel_env, skip_slow_imports
from coursekit.assignments.source import answer_variable
from coursekit.assignments.zygote import Zygote

__all__ = ["Row", "grade_submission", "grade_folder", "write_csv", "FIELDS"]

FIELDS = ("student", "chapter", "exercise", "points", "max_points", "status")



@dataclass(frozen=True)
class Row:
    """One CSV row: a student's grade on one exercise."""

    student: str
    chapter: str
    exercise: str
    points: float
    max_points: float
    status: str


def _read_notebook(path: Path) -> dict:
    if path.suffix == ".zip":
        with zipfile.ZipFile(path) as z:
            names = [n for n in z.namelist() if n.endswith(".ipynb") and not n.startswith("__MACOSX")]
            if len(names) != 1:
                raise ValueError(f"the zip holds {len(names)} notebooks, not one")
            return json.loads(z.read(names[0]).decode("utf-8"))
    return json.loads(path.read_text(encoding="utf-8"))


def _chapter_of(nb: dict, path: Path) -> str | None:
    name = nb.get("metadata", {}).get("otter", {}).get("assignment_name")
    if isinstance(name, str) and re.fullmatch(r"ch\d\d", name):
        return name
    m = re.search(r"ch(\d\d)", path.name)
    return f"ch{m.group(1)}" if m else None


def _exercise_ids(assignments: Path, chapter: str) -> list[str]:
    index = json.loads((Path(assignments) / "index.json").read_text(encoding="utf-8"))
    return [e["id"] for e in index[chapter]["exercises"]]


def _status(question: dict, errors: dict[str, str]) -> str:
    if question["score"] >= question["possible"]:
        return "right"
    if question.get("error"):
        return question["error"]
    message = " ".join(question.get("messages", []))
    if "NameError" in message:
        return errors.get(question["variable"]) or "not defined"
    word = re.search(r"AssertionError: (wrong|no answer)", message)
    err = errors.get(question["variable"])
    if err and (word is None or word.group(1) == "no answer"):
        return err
    return word.group(1) if word else "wrong"


def _rows(student: str, chapter: str, ids: list[str], status_points: dict[str, tuple[float, str]]) -> list[Row]:
    return [Row(student, chapter, i, status_points[i][0], float(POINTS), status_points[i][1]) for i in ids]


def grade_submission(path: Path, student: str, assignments: Path, *, cell_timeout: float = 120.0,
                     time_limit: float = 900.0, zygote: Zygote | None = None) -> list[Row]:
    """Grade one submission (see the module); never raises for what the submission does.

    ``zygote``: the warm process to fork the worker from (:func:`grade_folder` shares one across
    its batch); by default one of its own."""
    if zygote is None:
        with Zygote() as own:
            return grade_submission(path, student, assignments, cell_timeout=cell_timeout,
                                    time_limit=time_limit, zygote=own)
    path, assignments = Path(path).resolve(), Path(assignments).resolve()   # the worker runs elsewhere
    try:
        nb = _read_notebook(path)
    except (OSError, ValueError, zipfile.BadZipFile) as e:
        return [Row(student, "", "", 0.0, 0.0, f"not graded: unreadable ({type(e).__name__})")]
    chapter = _chapter_of(nb, path)
    ag = autograder_zip(assignments, int(chapter[2:])) if chapter else None
    if ag is None or not ag.exists():
        return [Row(student, chapter or "", "", 0.0, 0.0, "not graded: no autograder for its chapter")]
    ids = _exercise_ids(assignments, chapter)
    with tempfile.TemporaryDirectory(prefix="coursekit-grade-") as tmp:
        sub = Path(tmp) / "submission.ipynb"
        sub.write_text(json.dumps(nb), encoding="utf-8")
        env = kernel_env(Path(tmp), cell_timeout)
        out = Path(tmp) / "result.json"
        worker = zygote.start("coursekit.assignments.grading:_worker", [str(ag), str(sub), str(out)],
                              cwd=Path(tmp), env=env, log=Path(tmp) / "worker.log")
        try:
            returncode = worker.wait(timeout=time_limit)
        except subprocess.TimeoutExpired:
            worker.kill()
            worker.wait()
            return _rows(student, chapter, ids, {i: (0.0, "notebook timed out") for i in ids})
        finally:
            worker.kill()                   # the worker's session (its kernel ends with it)
        if returncode != 0 or not out.exists():
            log = (Path(tmp) / "worker.log").read_text(encoding="utf-8", errors="replace")
            last = log.strip().splitlines()[-1:] or ["no output"]
            return _rows(student, chapter, ids, {i: (0.0, f"not graded: {last[0][:80]}") for i in ids})
        result = json.loads(out.read_text(encoding="utf-8"))
    found: dict[str, tuple[float, str]] = {}
    for i in ids:
        q = result["questions"].get(i.replace(".", "_"))
        if q is None:
            found[i] = (0.0, "not graded: no test")
            continue
        q["variable"] = answer_variable(i)
        found[i] = (float(q["score"]), _status(q, result["errors"]))
    return _rows(student, chapter, ids, found)


def _submissions(folder: Path) -> list[tuple[str, Path]]:
    folder = Path(folder)
    out = []
    for p in sorted(folder.rglob("*")):
        if p.suffix not in (".ipynb", ".zip") or ".ipynb_checkpoints" in p.parts or not p.is_file():
            continue
        rel = p.relative_to(folder)
        out.append((rel.parts[0] if len(rel.parts) > 1 else p.stem, p))
    return out


def grade_folder(submissions: Path, assignments: Path, *, cell_timeout: float = 120.0,
                 time_limit: float = 900.0, jobs: int = 2) -> list[Row]:
    """Grade every submission under ``submissions`` (``jobs`` at a time), in a stable order."""
    subs = _submissions(submissions)
    with Zygote() as zygote, ThreadPoolExecutor(max(1, jobs)) as pool:
        graded = pool.map(lambda s: grade_submission(s[1], s[0], assignments, cell_timeout=cell_timeout,
                                                     time_limit=time_limit, zygote=zygote), subs)
        rows = [r for rs in graded for r in rs]
    return sorted(rows, key=lambda r: (r.student, r.chapter, _exercise_key(r.exercise)))


def _exercise_key(exercise_id: str) -> tuple[int, ...]:
    return tuple(int(n) for n in re.findall(r"\d+", exercise_id))


def write_csv(rows: list[Row], path: Path) -> Path:
    """Write the rows as CSV (header :data:`FIELDS`)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(FIELDS)
        for r in rows:
            w.writerow([r.student, r.chapter, r.exercise, f"{r.points:g}", f"{r.max_points:g}", r.status])
    return path


# ---------------------------------------------------------------- the worker (one submission)

def _cell_errors(notebook: dict | None) -> dict[str, str]:
    """Per answer variable, the error of a cell that sets it (``raised X`` / ``cell timed out``)."""
    out: dict[str, str] = {}
    for cell in (notebook or {}).get("cells", []):
        if cell.get("cell_type") != "code":
            continue
        src = cell["source"] if isinstance(cell["source"], str) else "".join(cell["source"])
        errs = [o for o in cell.get("outputs", []) if o.get("output_type") == "error"]
        if not errs:
            continue
        e = errs[0]
        word = ("cell timed out" if e.get("ename") == "TimeoutError" and "coursekit grading" in e.get("evalue", "")
                else f"raised {e.get('ename', 'an error')}")
        for var in re.findall(r"^[ \t]*(answer_ch\d+_ex\d+)\s*=", src, re.M):
            out.setdefault(var, word)
    return out


def _worker(autograder: str, submission: str, out: str) -> None:
    import contextlib
    import io

    skip_slow_imports()
    import otter.run

    with contextlib.redirect_stdout(io.StringIO()):
        results = otter.run.main(submission, autograder=autograder, output_dir=None, no_logo=True)
    questions = {}
    for name, tf in results.results.items():
        messages = [r.message or "" for r in tf.test_case_results if not r.passed]
        questions[name] = {"score": tf.score, "possible": tf.possible, "messages": messages,
                           "error": ""}
    if results.has_catastrophic_failure():
        for q in questions.values():
            q["error"] = "not graded: " + str(results.catastrophic_error).splitlines()[0][:80]
    nb = results.notebook
    errors = _cell_errors(json.loads(json.dumps(nb)) if nb is not None else None)
    Path(out).write_text(json.dumps({"questions": questions, "errors": errors}), encoding="utf-8")
