"""``python -m coursekit.assignments build|grade``: build the chapters' assignments, grade submissions."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from coursekit.exercises import CHAPTERS


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m coursekit.assignments", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True)
    b = sub.add_parser("build", help="build the assignments (student notebooks, autograder zips)")
    b.add_argument("--out", type=Path, default=Path("_build/assignments"))
    b.add_argument("--chapters", type=int, nargs="*", help="chapter numbers (default: all)")
    b.add_argument("--jobs", type=int, default=2)
    b.add_argument("--no-run-tests", action="store_true",
                   help="skip otter's check that every solution earns full marks")
    g = sub.add_parser("grade", help="grade a folder of submissions into a CSV")
    g.add_argument("submissions", type=Path)
    g.add_argument("--out", type=Path, default=Path("grades.csv"))
    g.add_argument("--assignments", type=Path, default=Path("_build/assignments"))
    g.add_argument("--cell-timeout", type=float, default=120.0, help="seconds for any one cell")
    g.add_argument("--time-limit", type=float, default=900.0, help="seconds for a whole submission")
    g.add_argument("--jobs", type=int, default=2)
    a = p.parse_args(argv)
    t0 = time.monotonic()
    if a.command == "build":
        from coursekit.assignments.build import build_all, student_notebook

        chapters = a.chapters or [int(c[2:]) for c in CHAPTERS]
        try:
            build_all(a.out, chapters, jobs=a.jobs, run_tests=not a.no_run_tests)
        except RuntimeError as e:
            print(e, file=sys.stderr)
            return 1
        for ch in chapters:
            print(f"chapter {ch:2d}: {student_notebook(a.out, ch)}")
        print(f"{len(chapters)} assignments built in {a.out}/ ({time.monotonic() - t0:.0f} s)")
        return 0
    from coursekit.assignments.grading import grade_folder, write_csv

    if not (a.assignments / "index.json").exists():
        print(f"no assignments in {a.assignments}/: run `make assignments` first", file=sys.stderr)
        return 2
    rows = grade_folder(a.submissions, a.assignments, cell_timeout=a.cell_timeout,
                        time_limit=a.time_limit, jobs=a.jobs)
    write_csv(rows, a.out)
    students = len({r.student for r in rows})
    print(f"{students} students, {len(rows)} rows: {a.out} ({time.monotonic() - t0:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
