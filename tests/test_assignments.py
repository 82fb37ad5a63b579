"""Assignments that grade themselves (coursekit.assignments, otter-grader): built for three chapters,
graded from made-up submissions, scores asserted per exercise.

One module fixture builds chapters 1, 4 and 8 (``otter assign``; 8's answers are tuples) and grades
a folder of submissions with ``otter run``, no Docker, three at a time: per chapter a correct
one (the answers the package computes), one with a sign error and one with the published value where
it is wrong (both from ``Exercise.mistakes()``; a right answer where an exercise lists no such mistake),
one whose first answer cell raises, one whose last answer cell never ends (stopped by the cell time
limit, the rest graded), an empty one (the notebook as handed out); and once a notebook that turns the
cell alarm off and never ends (killed at the submission's time limit) and a file that is not a notebook.

The cells that never end wait for their limits, which cannot be short (a legitimate cell must
always fit in one): chapter 1's spins on the processor, as a student's endless loop does, and the
others sleep in a loop (:data:`FOREVER`), which the cell alarm stops the same way (the handler
raises in the kernel's main thread, between two bytecodes or out of the interrupted sleep) and
SIGKILL ends the same way, without taking a core from the other tests for 15 to 60 s. Since those
workers mostly wait, three submissions are graded at a time.
"""

from __future__ import annotations

import csv
import json
import os
import re
import zipfile
from pathlib import Path

import pytest

from coursekit.assignments import build, checks, grading, source
from coursekit.exercises import exercise, exercises

CHAPTERS = (1, 4, 8)
CELL_TIMEOUT = 15.0     # a legitimate cell takes at most ~3 s on a loaded machine
TIME_LIMIT = 60.0      # a whole legitimate submission ~10 s
#: A cell that never ends, on the processor (``spin``) or asleep (``sleep``; see the module).
FOREVER = {"spin": "while True:\n    pass", "sleep": "import time\nwhile True:\n    time.sleep(1)"}
#: Which never-ending cell each chapter's "loops" submission has.
LOOPS = {1: "spin", 4: "sleep", 8: "sleep"}
JOBS = 3
SIGN = re.compile(r"sign|upside down")
PUBLISHED = re.compile(r"published|as printed|as the report prints")


def _literal(value) -> str:
    if isinstance(value, tuple):
        return "(" + ", ".join(repr(float(v)) for v in value) + ")"
    return repr(value)


def _mistake(ex_id: str, pattern: re.Pattern[str]):
    """The exercise's listed mistake matching ``pattern`` (None if it lists none)."""
    for where, value in exercise(ex_id).wrong_answers().items():
        if pattern.search(where):
            return value
    return None


def _ids(chapter: int) -> list[str]:
    return [i for i in exercises() if i.startswith(f"ch{chapter}.")]


def _submission(student_nb: dict, answers: dict[str, str]) -> dict:
    """The student notebook with ``answer_... = None`` lines replaced by ``answers[id]`` (code)."""
    nb = json.loads(json.dumps(student_nb))
    for cell in nb["cells"]:
        src = "".join(cell["source"])
        for ex_id, code in answers.items():
            src = re.sub(rf"^{source.answer_variable(ex_id)} = None.*$", lambda _m: code, src, flags=re.M)
        cell["source"] = src
    return nb


def _plan(chapter: int) -> dict[str, dict[str, tuple[str, tuple[int, str]]]]:
    """Per student, per exercise: (the answer cell's code, (expected points, expected status))."""
    ids = _ids(chapter)
    var = source.answer_variable
    right = {i: (f"{var(i)} = {_literal(exercise(i).expected())}", (1, "right")) for i in ids}

    def with_mistake(pattern):
        out = dict(right)
        for i in ids:
            wrong = _mistake(i, pattern)
            if wrong is not None:
                out[i] = (f"{var(i)} = {_literal(wrong)}", (0, "wrong"))
        return out

    first, last = ids[0], ids[-1]
    return {
        "correct": right,
        "sign": with_mistake(SIGN),
        "published": with_mistake(PUBLISHED),
        "raises": {**right, first: (f"{var(first)} = 1 / 0", (0, "raised ZeroDivisionError"))},
        "loops": {**right, last: (f"{var(last)} = None\n{FOREVER[LOOPS[chapter]]}", (0, "cell timed out"))},
        "empty": {i: ("", (0, "no answer")) for i in ids},
    }


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp("assignments")
    here = os.getcwd()
    os.chdir(out.parent)                # relative paths, as `make assignments` gives them
    try:
        build.build_all(Path(out.name), list(CHAPTERS), jobs=2)   # otter checks every solution earns full marks
    finally:
        os.chdir(here)
    return out


@pytest.fixture(scope="module")
def graded(built, tmp_path_factory):
    subs = tmp_path_factory.mktemp("submissions")
    expected: dict[tuple[str, str], tuple[int, str]] = {}
    for ch in CHAPTERS:
        nb = json.loads(build.student_notebook(built, ch).read_text(encoding="utf-8"))
        for student, plan in _plan(ch).items():
            folder = subs / f"{student}-ch{ch}"
            folder.mkdir()
            answers = {i: code for i, (code, _) in plan.items() if code}
            (folder / f"assignment_ch{ch:02d}.ipynb").write_text(json.dumps(_submission(nb, answers)))
            expected.update({(folder.name, i): want for i, (_, want) in plan.items()})
    # once: a loop that turns the cell alarm off (killed at the time limit), and a file that is no notebook
    nb4 = json.loads(build.student_notebook(built, 4).read_text(encoding="utf-8"))
    evasive = "import signal\nsignal.signal(signal.SIGALRM, signal.SIG_IGN)\n" + FOREVER["sleep"]
    (subs / "evasive-ch4.ipynb").write_text(json.dumps(_submission(nb4, {"ch4.ex1": evasive})))
    expected.update({("evasive-ch4", i): (0, "notebook timed out") for i in _ids(4)})
    (subs / "garbage.ipynb").write_text("{ this is not a notebook")
    here = os.getcwd()
    os.chdir(subs.parent)
    try:
        rows = grading.grade_folder(Path(subs.name), Path(built.name), cell_timeout=CELL_TIMEOUT,
                                    time_limit=TIME_LIMIT, jobs=JOBS)
    finally:
        os.chdir(here)
    csv_path = grading.write_csv(rows, built / "grades.csv")
    print(csv_path.read_text())
    return csv_path, expected


def test_every_submission_gets_its_scores_exactly(graded):
    csv_path, expected = graded
    with csv_path.open(newline="") as f:
        reader = csv.DictReader(f)
        assert tuple(reader.fieldnames) == grading.FIELDS
        rows = list(reader)
    got = {(r["student"], r["exercise"]): (int(float(r["points"])), r["status"]) for r in rows
           if r["student"] != "garbage"}
    assert got == expected
    assert all(r["max_points"] == "1" for r in rows if r["student"] != "garbage")
    assert {r["chapter"] for r in rows if r["student"].startswith("correct-ch8")} == {"ch08"}
    (bad,) = [r for r in rows if r["student"] == "garbage"]
    assert bad["status"].startswith("not graded: unreadable") and bad["points"] == "0"
    # the made-up mistakes are there at all: each kind is wrong somewhere
    for kind in ("sign", "published"):
        assert any(s.startswith(kind) and st == "wrong" for (s, _), (_, st) in expected.items()), kind


def test_the_student_notebook_has_no_solution_and_no_answer(built):
    for ch in CHAPTERS:
        path = build.student_notebook(built, ch)
        nb = json.loads(path.read_text(encoding="utf-8"))
        text = "\n".join("".join(c["source"]) for c in nb["cells"]) + json.dumps(nb["metadata"], indent=0)
        src = source.read_chapter(ch)
        given = {ln.strip() for code in src.context for ln in code.splitlines()}
        for e in src.exercises:
            ours = given | {ln.strip() for ln in e.starter.splitlines()}
            lines = [ln.strip() for ln in e.solution.splitlines()
                     if ln.strip() and not ln.strip().startswith("#") and ln.strip() not in ours]
            assert lines, e.exercise.id
            leaked = [ln for ln in lines if ln in text]
            assert not leaked, f"{path.name}: solution lines of {e.exercise.id}: {leaked}"
            assert f"{e.variable} = None" in text
            want = e.exercise.expected()
            for x in (want if isinstance(want, tuple) else (want,)):
                if isinstance(x, float) and not x.is_integer():
                    for shown in {f"{x:.{n}g}" for n in (4, 5, 6)} | {repr(x)}:
                        if sum(c.isdigit() for c in shown) >= 4:      # "2" is everywhere; "1.999" is not
                            assert shown not in text, f"{path.name}: {e.exercise.id}'s answer {shown}"
        for word in ("BEGIN SOLUTION", "check_answer", "grade(", '"hidden": true'):
            assert word not in text, f"{path.name}: {word!r}"
        tests = nb["metadata"]["otter"]["tests"]
        assert sorted(tests) == sorted(i.replace(".", "_") for i in _ids(ch))
        assert not any(case["hidden"] for t in tests.values() for s in t["suites"] for case in s["cases"])


def test_the_autograder_grades_every_exercise_with_the_package(built):
    for ch in CHAPTERS:
        with zipfile.ZipFile(build.autograder_zip(built, ch)) as z:
            names = set(z.namelist())
            for i in _ids(ch):
                test = z.read(f"tests/{i.replace('.', '_')}.py").decode()
                assert f"grade('{i}', {source.answer_variable(i)})" in test
                assert "'hidden': True" in test and "'points': [0, 1]" in test
        assert "otter_config.json" in names
    index = json.loads((built / "index.json").read_text())
    assert [e["id"] for e in index["ch08"]["exercises"]] == _ids(8)


def test_the_checks_say_what_is_wrong_without_the_answer():
    want = exercise("ch8.ex2").expected()
    assert checks.verdict("ch8.ex2", want) == "right"
    assert checks.verdict("ch8.ex2", None) == "no answer"
    assert checks.verdict("ch8.ex2", tuple(-w for w in want)) == "wrong"
    assert checks.form_problem("ch8.ex2", 1.0) == "the answer is 2 numbers, got float"
    assert checks.form_problem("ch8.ex2", (1.0, "x")) == "the answer is 2 numbers"
    assert checks.form_problem("ch4.ex1", "12") == "the answer is a number, got str"
    assert checks.form_problem("ch4.ex1", 12) == ""
    with pytest.raises(AssertionError, match="^wrong$"):
        checks.grade("ch4.ex1", 12.0)
    with pytest.raises(AssertionError, match="no answer yet"):
        checks.check_format("ch4.ex1", None)


def test_the_context_keeps_only_what_the_exercises_use():
    cells = ["import numpy as np\nimport math\nx = 1\nplot(x)", "y = np.sqrt(x)\nz = 3\nd = {}\nd['k'] = y",
             "x = 2\nglue('x', x)"]
    assert source.context_statements(cells, {"d"}) == ["import numpy as np\nx = 1", "y = np.sqrt(x)\nd = {}\nd['k'] = y"]
    assert source.context_statements(cells, {"x"}) == ["x = 2"]
    assert source.context_statements(cells, {"nothing"}) == []
    loop = ["plants = {}\nfor v in ('a', 'b'):\n    plants[v] = v * 2\nother = 1"]
    assert source.context_statements(loop, {"plants"}) == ["plants = {}\nfor v in ('a', 'b'):\n    plants[v] = v * 2"]


def test_the_starter_answers_in_its_own_variable():
    starter = 'Pd = None\nmy_answer = None  # replace None\ncheck_answer("ch5.ex1", my_answer)'
    assert source._rename_answer(starter, "ch5.ex1") == "Pd = None\nanswer_ch5_ex1 = None  # replace None"
    solution = 'z = f(1)\ncheck_answer("ch5.ex1", z + 1)\nshow(z)'
    assert source._rename_answer(solution, "ch5.ex1") == "z = f(1)\nanswer_ch5_ex1 = z + 1\nshow(z)"
    own = 'my_zeta = None  # replace None\ncheck_answer("ch11.ex2", my_zeta)'
    assert source.checked_name(own, "ch11.ex2") == "my_zeta"
    assert source._rename_answer("my_zeta = c / 2\nprint(my_zeta, obj.my_zeta)", "ch11.ex2", "my_zeta") == \
        "answer_ch11_ex2 = c / 2\nprint(answer_ch11_ex2, obj.my_zeta)"


def test_grading_without_built_assignments_says_what_to_run(tmp_path, capsys):
    from coursekit.assignments.__main__ import main

    assert main(["grade", str(tmp_path), "--assignments", str(tmp_path / "none")]) == 2
    assert "make assignments" in capsys.readouterr().err


# ---------------------------------------------------------------- the zygote the workers are forked from
_REPORT = """\
import json, os, subprocess, sys
child = subprocess.Popen(["sleep", "600"]) if os.environ.get("SPAWN") else None
json.dump({"cwd": os.getcwd(), "env": dict(os.environ), "pid": os.getpid(), "sid": os.getsid(0),
           "grandchild": child.pid if child else None}, open("report.json", "w"))
print("hello from the worker")
if os.environ.get("RAISE"):
    raise ValueError("the worker's own error")
if child:
    child.wait()
"""


def _forked(tmp_path, env):
    from coursekit.assignments.zygote import Zygote

    (tmp_path / "report.py").write_text(_REPORT)
    zygote = Zygote(preload=())
    worker = zygote.start("runpy:run_path", ["report.py"], cwd=tmp_path, env=env, log=tmp_path / "log.txt")
    return zygote, worker


def test_a_forked_worker_has_its_folder_its_environment_its_session_and_its_log(tmp_path):
    env = {"PATH": os.environ["PATH"], "ONLY": "this"}
    zygote, worker = _forked(tmp_path, env)
    with zygote:
        assert worker.wait(timeout=300) == 0
    report = json.loads((tmp_path / "report.json").read_text())
    assert report["cwd"] == str(tmp_path)
    assert report["env"] == env
    assert report["pid"] == worker.pid == report["sid"] != os.getsid(0)
    assert (tmp_path / "log.txt").read_text() == "hello from the worker\n"


def test_a_forked_worker_that_raises_exits_1_with_its_traceback(tmp_path):
    zygote, worker = _forked(tmp_path, {"PATH": os.environ["PATH"], "RAISE": "1"})
    with zygote:
        assert worker.wait(timeout=300) == 1
    log = (tmp_path / "log.txt").read_text()
    assert "hello from the worker" in log and log.strip().splitlines()[-1] == "ValueError: the worker's own error"


def test_killing_a_forked_worker_kills_its_session(tmp_path):
    import subprocess
    import time

    zygote, worker = _forked(tmp_path, {"PATH": os.environ["PATH"], "SPAWN": "1"})
    with zygote:
        deadline = time.monotonic() + 300
        while not (tmp_path / "report.json").exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        grandchild = json.loads((tmp_path / "report.json").read_text())["grandchild"]
        with pytest.raises(subprocess.TimeoutExpired):
            worker.wait(timeout=0.2)            # it waits on its `sleep 600`: still running
        worker.kill()
        assert worker.wait(timeout=300) == -9

        def alive(pid: int) -> bool:
            try:
                return Path(f"/proc/{pid}/stat").read_text().split(") ")[1][0] != "Z"
            except (OSError, IndexError):
                return False

        while alive(grandchild) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not alive(grandchild), "the worker's own child outlived the kill of its session"
