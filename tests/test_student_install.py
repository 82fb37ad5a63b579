"""A student's install, word for word, runs every chapter as the book lets them download it (issue 22).

``book/students.md`` tells a student to make a virtual environment, install the wheel the site
ships and JupyterLab, and open a downloaded chapter. This test does exactly that, from the built
book: it takes the wheel from ``_static/wheels/`` and each chapter's ``.ipynb`` from
``_sources/notebooks/`` (what the download button gives), makes a fresh virtual environment
outside the repository, runs the page's own ``python -m venv`` and ``pip install`` lines (with the
environment's ``bin/`` first on ``PATH``, which is what ``source .venv/bin/activate`` does), and
executes every chapter there with ``jupyter nbconvert --execute``, two at a time, without the
thesis's text (``COURSEKIT_SEEDS`` unset) and without the repository on the path.

It is the test that caught chapters importing MyST-NB, which the wheel does not bring
(:mod:`coursekit.views.glue`). It installs about a hundred packages and runs every notebook a
second time, so it doubles the notebooks' cost: it runs under CI (``CI`` set, as ``.ci/run``
sets it) or with ``COURSEKIT_STUDENT_INSTALL=1``, and is skipped, saying so, otherwise.
"""

from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parent.parent
STUDENTS_PAGE = ROOT / "book" / "students.md"
#: How long one chapter may take in the student's environment (a bound, not a wait).
CHAPTER_TIMEOUT_S = 1800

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


def test_the_students_page_gives_a_venv_and_an_install() -> None:
    venv, install = students_commands()
    assert venv[:3] == ["python", "-m", "venv"]
    assert install[:2] == ["pip", "install"]
    assert any(a.endswith(".whl") for a in install) and "jupyterlab" in install


def _chapters(html_dir: Path) -> list[Path]:
    sources = sorted((html_dir / "_sources" / "notebooks").glob("*.ipynb"))
    assert sources, f"no downloadable chapters under {html_dir / '_sources' / 'notebooks'}"
    return sources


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
           if k not in ("COURSEKIT_SEEDS", "PYTHONPATH", "VIRTUAL_ENV", "PYTHONHOME")}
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

    def run(nb: Path) -> tuple[str, int, str]:
        cmd = [str(bindir / "jupyter"), "nbconvert", "--to", "notebook", "--execute",
               f"--ExecutePreprocessor.timeout={CHAPTER_TIMEOUT_S}", "--output-dir", str(home / "ran"), nb.name]
        r = subprocess.run(cmd, cwd=home, env=env, capture_output=True, text=True, timeout=2 * CHAPTER_TIMEOUT_S)
        return nb.name, r.returncode, r.stderr[-4000:]

    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(run, chapters))
    failed = [f"{name}: exit {rc}\n{err}" for name, rc, err in results if rc != 0]
    assert not failed, "chapters that do not run after the students' install:\n" + "\n\n".join(failed)
    assert len(list((home / "ran").glob("*.ipynb"))) == len(chapters)
