"""The load check: ``make test`` on a fresh clone while other work keeps both cores busy.

Usage (from the repository root)::

    .venv/bin/python benchmarks/under_load.py [--runs 3] [--hogs 2] [--worktree] [--keep DIR]

Each run makes a fresh copy of the repository (``git clone`` of the committed state, or with
``--worktree`` the working tree's files; ``.venv`` and ``node_modules`` linked in, as
``benchmarks/build_time.py`` does), starts ``--hogs`` CPU-bound processes beside it
(:func:`loadgen.cpu_load`: each spins one core and ends by itself after ``--max-seconds``;
the script stops them as soon as the run ends), and runs ``make test`` there with ``CI=true``
(as ``.ci/run`` does: a missing browser or toolchain is a failure, not a skip). Nothing is
retried and no test is rerun: a run passes only if ``make test`` exits 0.

It prints one line per run (pass or fail, its time, pytest's closing line, how many of the
load's processes were still busy at the end) and, last::

    under load: N/N runs passed; times A s, B s, C s

Exit status: 0 when every run passed, 1 otherwise (the failing run's log tail is printed).
"""

from __future__ import annotations

import argparse
import re
import shutil
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import build_time  # noqa: E402  (benchmarks/build_time.py: fresh_copy, environment, run)
from loadgen import busy, cpu_load  # noqa: E402

_CLOSING = re.compile(r"^=+ (.*\d+ (passed|failed).*) =+$", re.M)


def closing_line(log: str) -> str:
    found = _CLOSING.findall(log)
    return found[-1][0] if found else "(no pytest closing line)"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=3, help="runs in a row (default 3)")
    parser.add_argument("--hogs", type=int, default=2, help="CPU-bound processes beside it (default 2)")
    parser.add_argument("--max-seconds", type=float, default=1800.0,
                        help="each load process ends by itself after this long (default 1800)")
    parser.add_argument("--worktree", action="store_true",
                        help="copy the working tree instead of cloning the committed state")
    parser.add_argument("--keep", type=Path, default=None, help="work in this folder and keep it")
    args = parser.parse_args(argv)
    if args.runs < 1:
        parser.error(f"--runs must be >= 1, got {args.runs}")
    if args.hogs < 0:
        parser.error(f"--hogs must be >= 0, got {args.hogs}")

    work = Path(tempfile.mkdtemp(prefix="coursekit-under-load-")) if args.keep is None else args.keep
    work.mkdir(parents=True, exist_ok=True)
    make = ["make", "-o", ".venv/.installed", "-o", "node_modules/.package-lock.json", "test"]
    results: list[build_time.Step] = []
    try:
        for k in range(1, args.runs + 1):
            copy = work / f"repo-{k}"
            shutil.rmtree(copy, ignore_errors=True)
            copy.mkdir(parents=True)
            build_time.fresh_copy(copy, args.worktree)
            env = build_time.environment(copy, CI="true")
            with cpu_load(args.hogs, args.max_seconds) as hogs:
                step = build_time.run(f"run {k}: make test beside {args.hogs} busy processes", make,
                                      copy, env, work / f"run-{k}.log")
                still = busy(hogs)
            results.append(step)
            print(f"  run {k}: {'passed' if step.ok else 'FAILED'} in {step.seconds:.0f} s; "
                  f"{closing_line(step.log)}; load processes still busy at the end: {still}/{args.hogs}",
                  flush=True)
            if not step.ok:
                build_time.report_failure(step)
            if args.keep is None:
                shutil.rmtree(copy, ignore_errors=True)
    finally:
        if args.keep is None:
            shutil.rmtree(work, ignore_errors=True)
    passed = sum(s.ok for s in results)
    print(f"under load: {passed}/{len(results)} runs passed; times "
          + ", ".join(f"{s.seconds:.0f} s" for s in results))
    return 0 if passed == len(results) else 1


if __name__ == "__main__":
    sys.exit(main())
