"""How much of the book build is notebook execution, and how much is Jupyter Book?

Usage::

    python benchmarks/build_time.py [--output DIR]

In one run this

1. does a clean, executed build of the book, timing its wall time::

       jupyter-book build <repo> --all -n -W --keep-going --path-output DIR

   (``DIR/_build`` is removed first; without ``--output`` a temporary folder is
   used and deleted afterwards);
2. executes every ``notebooks/*.ipynb`` on its own with nbclient, timing each, and
   every MyST-NB text notebook ``book/*.md`` (front matter ``file_format: mystnb``),
   read with jupytext, or with MyST-NB's own reader if jupytext is not installed;
3. prints a table of the notebook times, the build time, the sum of the notebook
   times, and as its last line ``build overhead ratio: X.XX`` (build time divided
   by that sum).

The build time includes kernel start-up and execution of every notebook, so the
ratio is >= 1 and the part above 1 is what Sphinx and Jupyter Book add.

Exit status: 1 if the build fails (nothing else is timed then), 2 if the build
passed but a notebook failed when run on its own, 0 otherwise.
``MPLBACKEND=Agg`` is set for the build and the kernels, as in ``make book``.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
NOTEBOOK_TIMEOUT = 300  # seconds per cell, as execute.timeout in _config.yml
LOG_TAIL_LINES = 60


@dataclass
class Timing:
    name: str
    seconds: float
    ok: bool = True
    note: str = ""


def jupyter_book_command(output: Path) -> list[str]:
    exe = Path(sys.executable).with_name("jupyter-book")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "jupyter_book"]
    return cmd + ["build", str(REPO), "--all", "-n", "-W", "--keep-going",
                  "--path-output", str(output)]


def clean_build(output: Path) -> tuple[float, int, Path]:
    """Remove ``output/_build`` and build the book there; return (seconds, rc, log)."""
    build_dir = output / "_build"
    if build_dir.exists():
        shutil.rmtree(build_dir)
    output.mkdir(parents=True, exist_ok=True)
    log = output / "build_time.log"
    cmd = jupyter_book_command(output)
    print("building:", " ".join(cmd), flush=True)
    with log.open("w", encoding="utf-8") as stream:
        start = time.perf_counter()
        proc = subprocess.run(cmd, cwd=REPO, env=os.environ.copy(), stdout=stream,
                              stderr=subprocess.STDOUT, text=True)
        seconds = time.perf_counter() - start
    return seconds, proc.returncode, log


def front_matter(text: str) -> dict:
    """The YAML front matter of a Markdown file ({} if it has none)."""
    import yaml

    lines = text.splitlines()
    if not lines or lines[0].strip() != "---":
        return {}
    for end, line in enumerate(lines[1:], start=1):
        if line.strip() == "---":
            data = yaml.safe_load("\n".join(lines[1:end]))
            return data if isinstance(data, dict) else {}
    return {}


def text_notebook_reader():
    """(name, function path -> NotebookNode) for MyST text notebooks, or None."""
    try:
        import jupytext
    except ImportError:
        pass
    else:
        return "jupytext", lambda path: jupytext.read(path, fmt="md:myst")
    try:
        from myst_nb.core.read import read_myst_markdown_notebook
    except ImportError:
        return None
    return ("myst_nb reader (jupytext not installed)",
            lambda path: read_myst_markdown_notebook(path.read_text(encoding="utf-8"),
                                                     path=path))


def execute(nb, name: str, workdir: Path) -> Timing:
    from nbclient import NotebookClient

    client = NotebookClient(nb, timeout=NOTEBOOK_TIMEOUT, kernel_name="python3",
                            resources={"metadata": {"path": str(workdir)}})
    start = time.perf_counter()
    try:
        client.execute()
    except Exception as exc:  # CellExecutionError, DeadKernelError, timeouts
        first = str(exc).strip().splitlines()
        return Timing(name, time.perf_counter() - start, ok=False,
                      note=f"FAILED: {type(exc).__name__}: {first[0] if first else ''}"[:200])
    return Timing(name, time.perf_counter() - start)


def time_notebooks() -> tuple[list[Timing], list[str]]:
    import nbformat

    timings: list[Timing] = []
    notes: list[str] = []
    for path in sorted((REPO / "notebooks").glob("*.ipynb")):
        rel = path.relative_to(REPO).as_posix()
        print(f"executing {rel} ...", flush=True)
        timings.append(execute(nbformat.read(path, as_version=4), rel, path.parent))

    text_nbs = [p for p in sorted((REPO / "book").glob("*.md"))
                if front_matter(p.read_text(encoding="utf-8")).get("file_format") == "mystnb"]
    if text_nbs:
        reader = text_notebook_reader()
        if reader is None:
            notes.append("skipped MyST-NB text notebooks (install jupytext to time them): "
                         + ", ".join(p.relative_to(REPO).as_posix() for p in text_nbs))
        else:
            reader_name, read = reader
            notes.append(f"MyST-NB text notebooks read with {reader_name}")
            for path in text_nbs:
                rel = path.relative_to(REPO).as_posix()
                print(f"executing {rel} ...", flush=True)
                timings.append(execute(read(path), rel, path.parent))
    return timings, notes


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--output", type=Path, default=None,
                        help="folder to build into (its _build/ is removed first); "
                             "default: a temporary folder, deleted afterwards")
    args = parser.parse_args(argv)

    os.environ["MPLBACKEND"] = "Agg"  # inherited by the build and by nbclient's kernels
    os.environ.setdefault("PYDEVD_DISABLE_FILE_VALIDATION", "1")

    temporary = args.output is None
    output = (Path(tempfile.mkdtemp(prefix="coursekit-build-time-")) if temporary
              else args.output.resolve())
    try:
        build_seconds, rc, log = clean_build(output)
        if rc != 0:
            lines = log.read_text(encoding="utf-8", errors="replace").splitlines()
            print("\n".join(lines[-LOG_TAIL_LINES:]), file=sys.stderr)
            print(f"\nthe book build FAILED (exit code {rc}) after {build_seconds:.2f} s; "
                  f"full log: {log}" + (" (deleted with the temporary folder)" if temporary
                                        else ""), file=sys.stderr)
            return 1
        print(f"build finished in {build_seconds:.2f} s", flush=True)

        timings, notes = time_notebooks()
    finally:
        if temporary:
            shutil.rmtree(output, ignore_errors=True)

    total = sum(t.seconds for t in timings)
    width = max([len("sum of notebook times")] + [len(t.name) for t in timings])
    print()
    for note in notes:
        print(note)
    print(f"{'notebook':<{width}}  {'seconds':>8}")
    print(f"{'-' * width}  {'-' * 8}")
    for t in timings:
        print(f"{t.name:<{width}}  {t.seconds:8.2f}" + (f"  {t.note}" if t.note else ""))
    print(f"{'-' * width}  {'-' * 8}")
    print(f"{'sum of notebook times':<{width}}  {total:8.2f}")
    print(f"{'clean executed build':<{width}}  {build_seconds:8.2f}")
    failed = [t.name for t in timings if not t.ok]
    if failed:
        print(f"notebooks that failed on their own: {', '.join(failed)}")
    ratio = f"{build_seconds / total:.2f}" if total > 0 else "n/a (no notebook was timed)"
    print(f"build overhead ratio: {ratio}")
    return 2 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
