"""How long `make book` and `make test` take, against executing every notebook once.

Usage (from the repository root)::

    .venv/bin/python benchmarks/build_time.py [--worktree] [--uncached-baseline] [--load N] [--keep DIR]

In one run, in a fresh copy of the repository (``git clone`` of the committed state; with
``--worktree``, the working tree's tracked and untracked-but-not-ignored files instead),
with the repository's ``.venv`` and ``node_modules`` linked in so that nothing is
installed (``make -o`` keeps make from reinstalling them; ``PYTHONPATH`` points at the
copy's ``src`` so its kernels import the copy's coursekit):

1. **baseline**: every ``notebooks/*.ipynb`` executed once, one after another, each with
   ``jupyter nbconvert --to notebook --execute`` (what ``make execute`` runs, into a
   scratch folder instead of in place), from a clean ``_build`` (so the SymPy disk cache
   starts empty and fills as the notebooks run, as it would for a new user);
2. **make book**, clean: ``_build`` removed first;
3. **make test**, clean: ``_build`` removed first (as CI runs it, in a fresh clone).

With ``--load N``, ``N`` CPU-bound processes (``benchmarks/loadgen.py``) run beside all three
steps, baseline included, so that the ratios are those of a busy machine; they stop when
the benchmark ends.

With ``--uncached-baseline`` the baseline is also run with ``COURSEKIT_NO_CACHE=1``, to
show what the SymPy disk cache saves (for information; the ratios use the cached one).

It prints the times, then, as its last two lines::

    make test / baseline = X.XX (aim <= 1.5)
    make book / baseline = X.XX (aim <= 0.6)

Exit status: 0 when every step succeeded (whether or not the aims are met), 1 when a
step failed (its log's tail is printed).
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
AIM_TEST, AIM_BOOK = 1.5, 0.6


@dataclass
class Step:
    name: str
    seconds: float
    ok: bool
    log: str = ""


def fresh_copy(dest: Path, worktree: bool) -> Path:
    if worktree:
        files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=REPO,
                               capture_output=True, check=True).stdout.decode().split("\0")
        for rel in filter(None, files):
            src = REPO / rel
            if src.is_file():
                (dest / rel).parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(src, dest / rel)
    else:
        subprocess.run(["git", "clone", "--quiet", str(REPO), str(dest)], check=True)
    (dest / ".venv").symlink_to(REPO / ".venv", target_is_directory=True)
    if (REPO / "node_modules").is_dir():
        (dest / "node_modules").symlink_to(REPO / "node_modules", target_is_directory=True)
    return dest


def environment(copy: Path, **extra: str) -> dict[str, str]:
    env = dict(os.environ, MPLBACKEND="Agg", PYDEVD_DISABLE_FILE_VALIDATION="1",
               PYTHONPATH=os.pathsep.join([str(copy / "src"), *filter(None, [os.environ.get("PYTHONPATH")])]))
    for name in ("COURSEKIT_CACHE_DIR", "COURSEKIT_NO_CACHE", "COURSEKIT_BOOK_OUTPUT",
                 "COURSEKIT_REUSE_BUILD", "COURSEKIT_TEST_RUN"):
        env.pop(name, None)
    seeds = REPO.parent / "shared" / "seeds"       # as CI has them beside its clone
    if "COURSEKIT_SEEDS" not in os.environ and seeds.is_dir():
        env["COURSEKIT_SEEDS"] = str(seeds)
    env.update(extra)
    return env


def clean(copy: Path) -> None:
    shutil.rmtree(copy / "_build", ignore_errors=True)


def run(name: str, cmd: list[str], cwd: Path, env: dict[str, str], log: Path) -> Step:
    print(f"{name}: {' '.join(cmd)}", flush=True)
    with log.open("w", encoding="utf-8") as stream:
        start = time.perf_counter()
        proc = subprocess.run(cmd, cwd=cwd, env=env, stdout=stream, stderr=subprocess.STDOUT)
        seconds = time.perf_counter() - start
    step = Step(name, seconds, proc.returncode == 0, log.read_text(encoding="utf-8", errors="replace"))
    print(f"  {seconds:7.2f} s  {'ok' if step.ok else f'FAILED (exit {proc.returncode})'}", flush=True)
    return step


def baseline(copy: Path, scratch: Path, env: dict[str, str], logs: Path, label: str) -> tuple[Step, list[Step]]:
    """Every notebook once, one after another, with nbconvert; from a clean _build."""
    clean(copy)
    jupyter = str(copy / ".venv" / "bin" / "jupyter")
    steps = []
    for nb in sorted((copy / "notebooks").glob("*.ipynb")):
        cmd = [jupyter, "nbconvert", "--to", "notebook", "--execute",
               f"--ExecutePreprocessor.timeout={NOTEBOOK_TIMEOUT}", "--output-dir", str(scratch),
               str(nb.relative_to(copy))]
        steps.append(run(f"  {label} {nb.name}", cmd, copy, env, logs / f"{label}-{nb.stem}.log"))
    total = Step(label, sum(s.seconds for s in steps), all(s.ok for s in steps))
    return total, steps


def report_failure(step: Step) -> None:
    print(f"\n{step.name} FAILED; the last {LOG_TAIL_LINES} lines of its log:", file=sys.stderr)
    print("\n".join(step.log.splitlines()[-LOG_TAIL_LINES:]), file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--worktree", action="store_true",
                        help="copy the working tree (tracked and untracked, not ignored) "
                             "instead of cloning the committed state")
    parser.add_argument("--uncached-baseline", action="store_true",
                        help="also time the baseline with the SymPy disk cache off")
    parser.add_argument("--load", type=int, default=0, metavar="N",
                        help="run N CPU-bound processes beside every step (default 0: a quiet machine)")
    parser.add_argument("--keep", type=Path, default=None,
                        help="do the work in this folder and keep it (default: a temporary one)")
    args = parser.parse_args(argv)

    work = Path(tempfile.mkdtemp(prefix="coursekit-build-time-")) if args.keep is None else args.keep
    work.mkdir(parents=True, exist_ok=True)
    copy, scratch, logs = work / "repo", work / "baseline-out", work / "logs"
    shutil.rmtree(copy, ignore_errors=True)
    scratch.mkdir(exist_ok=True)
    logs.mkdir(exist_ok=True)
    make = ["make", "-o", ".venv/.installed", "-o", "node_modules/.package-lock.json"]
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from loadgen import cpu_load

    load = cpu_load(args.load, 4 * 3600.0)
    load.__enter__()
    try:
        fresh_copy(copy, args.worktree)
        print(f"fresh copy of {REPO} in {copy} ({'working tree' if args.worktree else 'git clone'}); "
              f"{os.cpu_count()} cores; {args.load} CPU-bound process(es) beside it", flush=True)
        env = environment(copy)
        base, per_notebook = baseline(copy, scratch, env, logs, "baseline")
        uncached = None
        if args.uncached_baseline:
            uncached, _ = baseline(copy, scratch, environment(copy, COURSEKIT_NO_CACHE="1"), logs,
                                   "baseline-uncached")
        clean(copy)
        book = run("make book (clean)", [*make, "book"], copy, env, logs / "make-book.log")
        if book.ok and "The book is built:" not in book.log:
            book.ok = False
        clean(copy)
        test = run("make test (clean)", [*make, "test"], copy, env, logs / "make-test.log")
    finally:
        load.__exit__(None, None, None)
        if args.keep is None:
            shutil.rmtree(work, ignore_errors=True)

    failed = [s for s in [*per_notebook, book, test] if not s.ok]
    for step in failed:
        report_failure(step)
    width = max(len(s.name.strip()) for s in per_notebook)
    print()
    print(f"{'step':<{max(width, 32)}}  {'seconds':>8}")
    for s in per_notebook:
        print(f"{s.name.strip():<{max(width, 32)}}  {s.seconds:8.2f}")
    rows = [("baseline: every notebook once, in order", base.seconds)]
    if uncached is not None:
        rows.append(("baseline without the SymPy disk cache", uncached.seconds))
    rows += [("make book (clean)", book.seconds), ("make test (clean)", test.seconds)]
    for name, seconds in rows:
        print(f"{name:<{max(width, 32)}}  {seconds:8.2f}")
    if failed:
        print(f"FAILED: {', '.join(s.name.strip() for s in failed)}")
    print(f"make test / baseline = {test.seconds / base.seconds:.2f} (aim <= {AIM_TEST})")
    print(f"make book / baseline = {book.seconds / base.seconds:.2f} (aim <= {AIM_BOOK})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
