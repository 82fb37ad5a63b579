"""Command line: ``python -m coursekit audit [--json] [--source KEY] [--prefix ID]``, and
``python -m coursekit robot PORT ...`` (the robot's host tool, :mod:`coursekit.robot`).

Exit status of ``audit``: 0 when every computed verdict is the one the book asserts,
1 when any differs (the disagreements are listed on stderr), 2 for bad usage.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence

from coursekit import __version__
from coursekit import robot as robot_tool
from coursekit.claims import SOURCES
from coursekit.claimsets.registry import default_registry
from coursekit.views.audit import audit_table


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m coursekit", description="The course's command line: the audit "
                                     "of the sources' published numbers, and the robot's host tool.")
    parser.add_argument("--version", action="version", version=f"coursekit {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    audit = sub.add_parser("audit", help="recompute every published claim and compare verdicts")
    audit.add_argument("--json", action="store_true", help="print a JSON list with the contract's fields")
    audit.add_argument("--source", choices=SOURCES, help="only claims from this source")
    audit.add_argument("--prefix", help="only claims whose id starts with this dotted prefix")
    robot = sub.add_parser("robot", help="talk to the robot's serial link (python -m coursekit robot --help)",
                           add_help=False)
    robot.add_argument("rest", nargs=argparse.REMAINDER)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["robot"]:
        return robot_tool.main(argv[1:])
    args = _parser().parse_args(argv)
    if args.command == "audit":
        return _audit(args)
    return 2  # pragma: no cover - argparse rejects unknown commands first


def _audit(args: argparse.Namespace) -> int:
    try:
        table = audit_table(source=args.source, prefix=args.prefix, registry=default_registry())
    except ValueError as exc:
        print(f"python -m coursekit audit: {exc}", file=sys.stderr)
        return 2
    if not table.results:
        print(f"no claims match source={args.source!r} prefix={args.prefix!r}", file=sys.stderr)
        return 2
    if args.json:
        json.dump([r.as_dict() for r in table.results], sys.stdout, indent=2, ensure_ascii=False)
        sys.stdout.write("\n")
    else:
        print(table.to_text())
    for r in table.disagreements:
        detail = f" ({r.error})" if r.error else ""
        print(
            f"DISAGREES: {r.claim.id}: the book asserts {r.claim.verdict!r} but the computation "
            f"gives {r.computed_verdict!r}{detail}",
            file=sys.stderr,
        )
    return 0 if table.all_agree else 1


def _entry() -> int:
    try:
        return main()
    except BrokenPipeError:  # `python -m coursekit audit | head`
        import os

        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0


if __name__ == "__main__":
    sys.exit(_entry())
