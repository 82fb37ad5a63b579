"""The teaching layer's counts (issue 12): what a student gets, chapter by chapter.

    .venv/bin/python benchmarks/course_counts.py            # the working tree
    .venv/bin/python benchmarks/course_counts.py --rev REV  # the notebooks at a git revision

Counted from the stored notebooks (sources and their stored outputs), not from a build:

* words: prose words of the markdown cells (fenced code, MyST directive lines and
  roles' targets left out);
* figures: image outputs stored in code cells (PNG/SVG/JPEG), plus ``{glue:figure}``
  directives, plus inline ``<svg`` or ``<img`` in stored HTML outputs;
* drawings: code cells that use the package's drawings (``views.figures.block_diagrams``,
  ``mechanics_robot``, ``mechanics_propeller``) and store an image;
* explorers: code cells that show an explorer (a call whose name contains
  ``explorer`` or ``animation``);
* exercises: ``:::{exercise}`` blocks; coding exercises: distinct ``check_answer("...")``
  ids in code cells;
* glued numbers: ``{glue:text}`` / ``{glue}`` roles in the prose;
* inline claim ids: backticked claim ids in the prose (tests/test_teaching_layer.py's pattern);
* SymPy cells: code cells that call SymPy (``sp.`` / ``sympy.`` / ``from sympy``).
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CLAIM_ID = re.compile(r"`(?:twip|prop)\.[a-z0-9_.*]+`")
FENCE = re.compile(r"```.*?```", re.S)
ROLE = re.compile(r"\{[a-z:-]+\}`[^`]*`")
WORD = re.compile(r"[A-Za-zÀ-ÿ][A-Za-zÀ-ÿ'’-]*|\d+(?:\.\d+)?")
DRAWING_MODULES = r"(?:block_diagrams|mechanics_robot|mechanics_propeller)"
FROM_IMPORT = re.compile(r"from coursekit\.views\.figures\." + DRAWING_MODULES + r" import (?:\(([^)]*)\)|([^\n]+))")
MODULE_ALIAS = re.compile(r"(?:from coursekit\.views\.figures import |import coursekit\.views\.figures\.)"
                          + DRAWING_MODULES + r"(?: as (\w+))?")


def _drawing_pattern(sources: list[str]) -> re.Pattern[str] | None:
    """Calls of what a notebook imports from the package's drawing modules."""
    text = "\n".join(sources)
    names = {n.strip().split(" as ")[-1] for m in FROM_IMPORT.finditer(text)
             for n in (m.group(1) or m.group(2)).split(",")}
    names.discard("")
    alts = [rf"\b{re.escape(n)}\(" for n in sorted(names)]
    alts += [rf"\b{re.escape(m.group(1))}\.\w+\(" for m in MODULE_ALIAS.finditer(text) if m.group(1)]
    return re.compile("|".join(alts)) if alts else None
EXPLORER = re.compile(r"\b\w*(?:explorer|animation)\w*\(")
SYMPY = re.compile(r"\bsp\.|\bsympy\.|from sympy|import sympy")
CHECK = re.compile(r"check_answer\(\s*[\"']([^\"']+)[\"']")
KEYS = ("words", "figures", "drawings", "explorers", "exercises", "coding_exercises",
        "glued_numbers", "inline_claim_ids", "sympy_cells")


def _prose_words(md: str) -> int:
    text = FENCE.sub(" ", md)
    lines = [ln for ln in text.splitlines() if not ln.lstrip().startswith((":::", "```", ":label:", ":class:",
                                                                          ":name:", ":alt:", ":width:"))]
    text = ROLE.sub(" x ", "\n".join(lines))
    text = re.sub(r"\$\$.*?\$\$|\$[^$]*\$", " ", text, flags=re.S)
    return len(WORD.findall(text))


def notebook_counts(nb: dict) -> dict[str, int]:
    c = dict.fromkeys(KEYS, 0)
    checks: set[str] = set()
    drawing = _drawing_pattern(["".join(x["source"]) for x in nb["cells"] if x["cell_type"] == "code"])
    for cell in nb["cells"]:
        src = "".join(cell["source"])
        if cell["cell_type"] == "markdown":
            c["words"] += _prose_words(src)
            c["figures"] += src.count("{glue:figure}")
            c["exercises"] += src.count(":::{exercise}")
            c["glued_numbers"] += len(re.findall(r"\{glue(?::text)?\}`", src))
            c["inline_claim_ids"] += len(CLAIM_ID.findall(src))
            continue
        if cell["cell_type"] != "code":
            continue
        code = "\n".join(ln for ln in src.splitlines() if not ln.lstrip().startswith("#"))
        images = [o for o in cell.get("outputs", []) if any(
            k in o.get("data", {}) for k in ("image/png", "image/svg+xml", "image/jpeg"))]
        c["drawings"] += bool(drawing and drawing.search(code)) and bool(images)
        c["explorers"] += bool(EXPLORER.search(code))
        c["sympy_cells"] += bool(SYMPY.search(code))
        checks.update(CHECK.findall(code))
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if any(k in data for k in ("image/png", "image/svg+xml", "image/jpeg")):
                c["figures"] += 1
            elif "text/html" in data:
                html = "".join(data["text/html"])
                c["figures"] += html.count("<svg") + html.count("<img")
    c["coding_exercises"] = len(checks)
    return c


def _notebooks(rev: str | None) -> dict[str, dict]:
    if rev is None:
        return {p.name: json.loads(p.read_text(encoding="utf-8"))
                for p in sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))}
    names = subprocess.run(["git", "ls-tree", "--name-only", rev, "notebooks/"], cwd=ROOT, check=True,
                           capture_output=True, text=True).stdout.split()
    return {Path(n).name: json.loads(subprocess.run(["git", "show", f"{rev}:{n}"], cwd=ROOT, check=True,
                                                    capture_output=True, text=True).stdout)
            for n in sorted(names) if re.match(r"\d\d_.*\.ipynb$", Path(n).name)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rev", help="count the notebooks at this git revision instead of the working tree")
    args = ap.parse_args()
    rows = {name: notebook_counts(nb) for name, nb in _notebooks(args.rev).items()}
    short = ("words", "figs", "draw", "expl", "exer", "code-ex", "glued", "ids", "sympy")
    print(f"{'notebook':32s}" + "".join(f"{s:>8s}" for s in short))
    total = dict.fromkeys(KEYS, 0)
    for name, c in rows.items():
        print(f"{name:32s}" + "".join(f"{c[k]:8d}" for k in KEYS))
        for k in KEYS:
            total[k] += c[k]
    print(f"{'total':32s}" + "".join(f"{total[k]:8d}" for k in KEYS))


if __name__ == "__main__":
    main()
