"""Every figure the chapters show, measured as it is drawn: text sizes and collisions (issue 22).

A figure in the book is a PNG that the notebook's inline backend made from a matplotlib figure.
The browser shows it at a width of its own (the page's column, or the PNG's natural width if
that is narrower), so a 10 pt label in a figure 10 inches wide is 5 CSS px on a phone. And a
label that runs into a box, an arrow or another label is as unreadable as a small one. Neither
can be judged from the PNG, so this module measures the figure object itself:

- :func:`measure` (:mod:`coursekit.views.figure_measure`) draws a figure once and walks what was *drawn* (not what exists: the tick
  labels of a hidden axis exist but are not drawn), with each artist's role (a data line, a
  legend's handle, an axis's grid line, a text's background box). It returns a
  :class:`FigureRecord`: the PNG's natural size, the smallest font in pixels of the PNG, and
  the collisions (:data:`RULES`).
- :func:`load_ipython_extension` makes a kernel write one record per figure it displays, named
  by the SHA-256 of the PNG it sent, into the folder of ``$COURSEKIT_FIGURE_LOG``.
  :func:`kernel_environment` gives the environment that loads it in every kernel started from it
  (nbval's in ``make test``, the book build's), through an IPython profile of its own.
- The browser tests (``tests/test_browser.py``) find the record of every figure on every page
  from the image's bytes, and check the smallest text at the width the image is shown at, at
  1280 and 390 px: :func:`smallest_text_css_px`.

Checked by ``tests/test_figure_log.py`` on figures made to fail each rule.
"""

from __future__ import annotations

import hashlib
import json
import os
import traceback
from io import BytesIO
from pathlib import Path
from typing import Any

from coursekit.views.figure_measure import (COLUMN_CSS_PX, MIN_ACTION_FRACTION, MIN_CSS_PX, RULES, Collision,
                                            FigureRecord, TimeAxis, figure_problems, measure, problems_of,
                                            smallest_text_css_px)

__all__ = [
    "COLUMN_CSS_PX", "LOG_ENV", "MIN_ACTION_FRACTION", "MIN_CSS_PX", "RULES", "Collision", "FigureRecord", "TimeAxis",
    "figure_problems", "kernel_environment", "load_ipython_extension", "main", "measure", "notebook_figures",
    "png_sha256", "problems_of", "read_record", "report", "smallest_text_css_px",
]

#: The environment variable that names the folder a kernel writes its records to.
LOG_ENV = "COURSEKIT_FIGURE_LOG"


# ----------------------------------------------------------------------------- the kernel's log
def png_sha256(png: bytes) -> str:
    return hashlib.sha256(png).hexdigest()


def read_record(directory: Path, png: bytes) -> FigureRecord | None:
    """The record a kernel wrote for the figure whose PNG is ``png``, if any."""
    path = Path(directory) / f"{png_sha256(png)}.json"
    return FigureRecord.from_json(path.read_text()) if path.exists() else None


def _write(directory: Path, png: bytes, fig: Any) -> None:
    record = measure(fig)
    record.png_sha256 = png_sha256(png)
    directory.mkdir(parents=True, exist_ok=True)
    target = directory / f"{record.png_sha256}.json"
    tmp = target.with_suffix(f".{os.getpid()}.tmp")
    tmp.write_text(record.to_json())
    tmp.replace(target)


def load_ipython_extension(ip: Any) -> None:
    """Log every figure this kernel displays as PNG (``%load_ext coursekit.views.figure_log``).

    IPython's inline backend renders a figure with ``canvas.print_figure(BytesIO, format="png",
    bbox_inches="tight")``; the wrapper measures the figure right after and writes the record
    under the PNG's SHA-256. A figure that cannot be measured writes the error instead, so that
    the test reports it rather than a missing record."""
    from matplotlib.backend_bases import FigureCanvasBase

    directory = os.environ.get(LOG_ENV)
    if not directory or getattr(FigureCanvasBase.print_figure, "_coursekit_log", False):
        return
    original = FigureCanvasBase.print_figure

    def print_figure(self: Any, filename: Any, *args: Any, **kwargs: Any) -> Any:
        result = original(self, filename, *args, **kwargs)
        if isinstance(filename, BytesIO) and kwargs.get("format") == "png" \
                and kwargs.get("bbox_inches") == "tight":
            png = filename.getvalue()
            try:
                _write(Path(directory), png, self.figure)
            except Exception:  # noqa: BLE001 - recorded for the test, never breaks the notebook
                Path(directory).mkdir(parents=True, exist_ok=True)
                (Path(directory) / f"{png_sha256(png)}.error").write_text(traceback.format_exc())
        return result

    print_figure._coursekit_log = True  # type: ignore[attr-defined]
    FigureCanvasBase.print_figure = print_figure  # type: ignore[method-assign]


def kernel_environment(build_dir: Path) -> dict[str, str]:
    """Environment variables under which every IPython kernel started loads this extension and
    logs its figures into ``build_dir/figures``: an IPython profile of its own in
    ``build_dir/ipython`` (the user's own profile is not touched)."""
    build_dir = Path(build_dir).resolve()
    profile = build_dir / "ipython" / "profile_default"
    profile.mkdir(parents=True, exist_ok=True)
    config = profile / "ipython_kernel_config.py"
    text = ("# written by coursekit.views.figure_log.kernel_environment\n"
            "c.InteractiveShellApp.extensions = ['coursekit.views.figure_log']\n")
    if not config.exists() or config.read_text() != text:
        config.write_text(text)
    return {"IPYTHONDIR": str(build_dir / "ipython"), LOG_ENV: str(build_dir / "figures")}


# ----------------------------------------------------------------------------- the notebooks' figures
def notebook_figures(notebook: Path) -> list[tuple[str, bytes]]:
    """Every PNG a notebook's outputs hold, with the id of the cell that made it."""
    import base64

    data = json.loads(Path(notebook).read_text(encoding="utf-8"))
    out = []
    for cell in data.get("cells", []):
        for output in cell.get("outputs", []):
            png = output.get("data", {}).get("image/png")
            if png:
                out.append((cell.get("id", "?"), base64.b64decode(png)))
    return out


def report(notebooks: list[Path], directory: Path) -> dict[str, list[str]]:
    """For each figure of the executed ``notebooks`` (``"<notebook> cell <id>"``), its problems:
    the rules' (:func:`figure_problems`), or that no kernel logged it (or could not measure it)."""
    out: dict[str, list[str]] = {}
    for nb in notebooks:
        for n, (cell, png) in enumerate(notebook_figures(nb), start=1):
            key = f"{Path(nb).name} cell {cell} (figure {n})"
            record = read_record(directory, png)
            error = Path(directory) / f"{png_sha256(png)}.error"
            if record is None:
                out[key] = [f"could not be measured: {error.read_text()[-400:]}" if error.exists() else
                            f"no record in {directory} (was the notebook executed with {LOG_ENV} set?)"]
            else:
                out[key] = figure_problems(record)
    return out


def main(argv: list[str] | None = None) -> int:
    """``python -m coursekit.views.figure_log [NOTEBOOK ...]``: the problems of every figure of the
    executed notebooks (default: ``_build/executed/notebooks/*.ipynb``), from ``_build/figures``."""
    import argparse

    parser = argparse.ArgumentParser(description=main.__doc__)
    parser.add_argument("notebooks", nargs="*", type=Path)
    parser.add_argument("--log", type=Path, default=Path("_build/figures"))
    parser.add_argument("--all", action="store_true", help="list the figures without problems too")
    args = parser.parse_args(argv)
    notebooks = args.notebooks or sorted(Path("_build/executed/notebooks").glob("*.ipynb"))
    bad = 0
    for key, problems in report(notebooks, args.log).items():
        if problems or args.all:
            print(key + (":" if problems else ": ok"))
            for p in problems:
                print("   ", p)
        bad += bool(problems)
    print(f"{bad} figure(s) with problems")
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
