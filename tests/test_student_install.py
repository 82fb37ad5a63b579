"""A student's install, word for word, runs every chapter as the book lets them download it (issue 22).

``book/students.md`` tells a student to make a virtual environment, install the wheel the site
ships and JupyterLab, and open a downloaded chapter. This test does exactly that, from the built
book: it takes the wheel from ``_static/wheels/`` and each chapter's ``.ipynb`` from
``_sources/notebooks/`` (what the download button gives), makes a fresh virtual environment
outside the repository, runs the page's own ``python -m venv`` and ``pip install`` lines (with the
environment's ``bin/`` first on ``PATH``, which is what ``source .venv/bin/activate`` does), and
executes every chapter there, each top to bottom in a fresh kernel of that environment, two at
a time, without the thesis's text (``COURSEKIT_SEEDS`` unset) and without the repository on the
path, and with an empty SymPy cache (``COURSEKIT_CACHE_DIR`` in the student's folder: a new student's
``~/.cache/coursekit`` is empty, this machine's is not), so the derivations run as on a new machine.

It is the test that caught chapters importing MyST-NB, which the wheel does not bring
(:mod:`coursekit.views.glue`), and chapter 10's host tool needing pyserial. It installs about a
hundred packages and runs every notebook a second time: it runs under CI (``CI`` set, as
``.ci/run`` sets it) or with ``COURSEKIT_STUDENT_INSTALL=1``, and is skipped, saying so, otherwise.

The chapters run in one driver process of the student's environment (:data:`DRIVER`: nbclient,
what ``jupyter nbconvert --execute`` runs inside) rather than one ``jupyter nbconvert`` process per
chapter: each chapter still gets a kernel of its own, started fresh from the student's
environment, in the student's folder, but nbconvert's and nbformat's imports are paid once, not
twelve times, and the driver skips the import of ``rfc3987_syntax`` (jsonschema compiles its IRI
grammars at import, about 2.4 s, for formats no notebook uses). The kernels are not touched.
(``pip install --no-compile`` was tried and is slower: pip's compiling of the hundred packages
saves each kernel compiling what it imports, every time where ``PYTHONDONTWRITEBYTECODE`` is set.)
"""

from __future__ import annotations

import json
import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parent.parent
STUDENTS_PAGE = ROOT / "book" / "students.md"
#: How long one cell may take in the student's environment (a bound, not a wait).
CHAPTER_TIMEOUT_S = 1800

#: The driver, run by the student's Python in the student's folder: ``python DRIVER OUT TIMEOUT
#: NB...`` executes each notebook with nbclient (the notebook's own kernel, its folder as the
#: working directory), two at a time, writes the executed ones into ``OUT`` and prints one JSON
#: object: per notebook, "" or its error, and its seconds.
DRIVER = """\
import asyncio, json, sys, time
sys.modules.setdefault("rfc3987_syntax", None)   # jsonschema's IRI grammars: this process only
import nbformat
from nbclient import NotebookClient

out, timeout, names = sys.argv[1], float(sys.argv[2]), sys.argv[3:]


async def run(name, slots):
    async with slots:
        start = time.perf_counter()
        nb = nbformat.read(name, as_version=4)
        client = NotebookClient(nb, timeout=timeout, resources={"metadata": {"path": "."}})
        try:
            await client.async_execute()
        except Exception as exc:
            return name, f"{type(exc).__name__}: {exc}"[-4000:], time.perf_counter() - start
        nbformat.write(nb, f"{out}/{name}")
        return name, "", time.perf_counter() - start


async def main():
    slots = asyncio.Semaphore(2)
    return await asyncio.gather(*(run(n, slots) for n in names))


results = asyncio.run(main())
print(json.dumps({name: {"error": err, "seconds": round(s, 1)} for name, err, s in results}))
"""

pytestmark = pytest.mark.book


def students_commands(page: Path = STUDENTS_PAGE) -> list[list[str]]:
    """The shell commands of the students' page's install block, in order: the ``python -m venv``
    and ``pip install`` lines (activation and ``jupyter lab`` are what this test does itself)."""
    text = page.read_text(encoding="utf-8")
    blocks = re.findall(r"```bash\n(.*?)```", text, re.S)
    if not blocks:
        raise ValueError(f"page: {page} has no ```bash block")
    commands = []
    for line in blocks[0].splitlines():
        line = line.split("#", 1)[0].strip()
        if line.startswith(("python -m venv", "pip install")):
            commands.append(shlex.split(line))
    if [c[0] for c in commands] != ["python", "pip"]:
        raise ValueError(f"page: expected a 'python -m venv' line then a 'pip install' line, got {commands}")
    return commands


def _chapters(html_dir: Path) -> list[Path]:
    sources = sorted((html_dir / "_sources" / "notebooks").glob("*.ipynb"))
    assert sources, f"no downloadable chapters under {html_dir / '_sources' / 'notebooks'}"
    return sources


def _longest_first(chapters: list[Path]) -> list[Path]:
    """The chapters, the longest to execute first (the times nbval recorded, else the committed
    hints: :func:`coursekit.booktools.expected_seconds`), so that the two kernels end together."""
    from coursekit import booktools

    return sorted(chapters, key=lambda nb: -booktools.expected_seconds(ROOT, f"notebooks/{nb.name}"))


def test_every_downloaded_chapter_runs_after_the_students_install(built_book: Any, tmp_path: Path) -> None:
    if not (os.environ.get("CI") or os.environ.get("COURSEKIT_STUDENT_INSTALL") == "1"):
        pytest.skip("the student's install runs every chapter a second time: set CI or "
                    "COURSEKIT_STUDENT_INSTALL=1 to run it")
    assert built_book.returncode in (0, None), "the book did not build"
    html = built_book.html_dir
    wheels = sorted((html / "_static" / "wheels").glob("coursekit-*.whl"))
    assert len(wheels) == 1, wheels
    home = tmp_path / "student"
    home.mkdir()
    shutil.copy(wheels[0], home / wheels[0].name)
    chapters = _chapters(html)
    for nb in chapters:
        shutil.copy(nb, home / nb.name)
    venv_cmd, install_cmd = students_commands()
    python = shutil.which("python3") or sys.executable
    env = {k: v for k, v in os.environ.items()
           if k not in ("COURSEKIT_SEEDS", "PYTHONPATH", "VIRTUAL_ENV", "PYTHONHOME", "COURSEKIT_NO_CACHE")}
    # a new student's SymPy cache is empty: not this machine's ~/.cache/coursekit, which earlier runs filled
    cache = home / "cache" / "coursekit" / "sympy"
    env["COURSEKIT_CACHE_DIR"] = str(cache)
    # the students' page says `python`: this machine's Python 3, not the test's own venv
    subprocess.run([python, *venv_cmd[1:]], cwd=home, env=env, check=True, timeout=600)
    venv_dir = home / venv_cmd[-1]
    bindir = venv_dir / "bin"
    env.update(PATH=f"{bindir}{os.pathsep}{env.get('PATH', '')}", VIRTUAL_ENV=str(venv_dir), MPLBACKEND="Agg")
    install = [str(bindir / "pip"), *install_cmd[1:]]
    done = subprocess.run(install, cwd=home, env=env, capture_output=True, text=True, timeout=1800)
    assert done.returncode == 0, f"{' '.join(install_cmd)} failed:\n{done.stdout[-3000:]}\n{done.stderr[-3000:]}"
    where = subprocess.run([str(bindir / "python"), "-c", "import coursekit, sys; print(coursekit.__file__)"],
                           cwd=home, env=env, capture_output=True, text=True, check=True).stdout.strip()
    assert str(venv_dir) in where, f"coursekit comes from {where}, not from the student's environment"

    (home / "ran").mkdir()
    (home / "run_chapters.py").write_text(DRIVER, encoding="utf-8")
    cmd = [str(bindir / "python"), "run_chapters.py", str(home / "ran"), str(CHAPTER_TIMEOUT_S),
           *(nb.name for nb in _longest_first(chapters))]
    ran = subprocess.run(cmd, cwd=home, env=env, capture_output=True, text=True,
                         timeout=len(chapters) * CHAPTER_TIMEOUT_S)
    assert ran.returncode == 0, f"the chapters' driver failed (exit {ran.returncode}):\n{ran.stderr[-4000:]}"
    results = json.loads(ran.stdout.strip().splitlines()[-1])
    print("seconds per chapter in the student's environment:",
          {name: r["seconds"] for name, r in results.items()})
    assert sorted(results) == sorted(nb.name for nb in chapters)
    failed = [f"{name}: {r['error']}" for name, r in results.items() if r["error"]]
    assert not failed, "chapters that do not run after the students' install:\n" + "\n\n".join(failed)
    assert len(list((home / "ran").glob("*.ipynb"))) == len(chapters)
    assert any(cache.rglob("*")), f"the chapters ran without filling the student's SymPy cache at {cache}"


# The long test above comes first in this file: under ``--dist loadfile`` a worker is given its next
# file when two of its tests are left, so with the two short tests after it no other file waits
# behind it on its worker.


def test_the_students_page_gives_a_venv_and_an_install() -> None:
    venv, install = students_commands()
    assert venv[:3] == ["python", "-m", "venv"]
    assert install[:2] == ["pip", "install"]
    assert any(a.endswith(".whl") for a in install) and "jupyterlab" in install


def test_the_driver_reports_a_chapter_that_fails(tmp_path: Path) -> None:
    """The driver above, in this environment, on two small notebooks: the one whose cell raises
    is reported with its error (and not written), the other runs in its own kernel and is written."""
    import nbformat

    def notebook(*sources: str) -> str:
        nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in sources])
        nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
        return nbformat.writes(nb)

    (tmp_path / "good.ipynb").write_text(notebook("x = 6 * 7", "assert 'y' not in dir()\nprint(x)"))
    (tmp_path / "bad.ipynb").write_text(notebook("y = 1", "import no_such_module_for_students"))
    (tmp_path / "ran").mkdir()
    (tmp_path / "run_chapters.py").write_text(DRIVER, encoding="utf-8")
    ran = subprocess.run([sys.executable, "run_chapters.py", "ran", "120", "bad.ipynb", "good.ipynb"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert ran.returncode == 0, ran.stderr[-3000:]
    results = json.loads(ran.stdout.strip().splitlines()[-1])
    assert "ModuleNotFoundError" in results["bad.ipynb"]["error"]
    assert "no_such_module_for_students" in results["bad.ipynb"]["error"]
    assert results["good.ipynb"]["error"] == ""
    assert [p.name for p in (tmp_path / "ran").iterdir()] == ["good.ipynb"]
    good = nbformat.read(tmp_path / "ran" / "good.ipynb", as_version=4)
    assert good.cells[1].outputs[0]["text"] == "42\n"
