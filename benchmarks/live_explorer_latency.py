"""Benchmark: the live root-locus explorer in JupyterLab, from key press or drag to redraw.

Run from the repository root: ``.venv/bin/python benchmarks/live_explorer_latency.py``
(options: ``--samples N``, ``--headed``). Needs Chromium at ``/usr/bin/chromium`` and
the ``playwright`` package.

What it does:

1. starts JupyterLab (``.venv/bin/jupyter lab --no-browser``) on a free local port with a
   random token, on a temporary copy of ``notebooks/05_root_locus_design.ipynb`` (the
   notebook itself is never touched: Lab autosaves);
2. opens the copy in headless Chromium, runs its first code cell (the imports) and its
   first explorer cell (``root_locus_explorer(...)``, that is
   :func:`coursekit.views.explorer_widget.explorer`): in Lab the live widget,
   :class:`coursekit.views.explorer_widget.RootLocusExplorer`;
3. **explorer, keys**: focuses the explorer's first slider (the PD zero) and presses the
   arrow keys (right and left in turn) ``N`` times; **explorer, slider drag**: drags that
   slider's thumb with the mouse, ``N`` moves; **explorer, s-plane drag**: drags the PD
   zero's handle on the root-locus canvas, ``N`` moves (the handle's place from the
   explorer's page API, ``el.coursekitExplorer.toClient``);
4. **baseline, kernel round trip**: adds a cell with an ipywidgets ``FloatSlider`` whose
   ``observe`` callback (in the kernel) writes the value into a ``Label``, and presses
   the arrow keys on it ``N`` times: the least any kernel-driven explorer (the previous
   ipywidgets one) needs per move, before computing or drawing anything.

Latency of one move: from the input event (``keydown`` / ``pointermove``, captured by
the page at the document, ``performance.now()``) to the last redraw it caused in the
explorer's (or the label's) output area: the last canvas draw call (``fill``, ``stroke``,
``fillText``, ``drawImage``, ...) or DOM mutation there, once nothing more happened for
:data:`QUIET_MS`. "to next frame" adds the wait for the next animation frame after
that draw, when the browser shows it. Printed: median and 95th percentile of each, and
last the ratio of the baseline's median to the explorer's (how many times faster a move
is without the kernel).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import secrets
import shutil
import socket
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOK = ROOT / "notebooks" / "05_root_locus_design.ipynb"
JUPYTER = ROOT / ".venv" / "bin" / "jupyter"
CHROMIUM = "/usr/bin/chromium"
SAMPLES = 60
QUIET_MS = 80          # a move's redraw is over when nothing is drawn for this long
MOVE_TIMEOUT_MS = 5000   # a move with no redraw by then counts as not redrawn (the benchmark's figure)
#: How long a Lab step may take before the step is reported as failed (a deadline for a
#: condition, never a wait: every step returns as soon as its condition holds).
STEP_DEADLINE_MS = 180_000
BASELINE_CELL = """\
import ipywidgets as widgets
_bench_slider = widgets.FloatSlider(value=0.0, min=-1000.0, max=1000.0, step=1.0, description="baseline")
_bench_label = widgets.Label("0.0")
_bench_slider.observe(lambda change: setattr(_bench_label, "value", str(change["new"])), names="value")
widgets.VBox([_bench_slider, _bench_label])"""

# In the page: timestamps of the input events and of every redraw inside a marked element,
# and of the first animation frame after each redraw.
_PROBE = r"""
() => {
  if (window.__ckProbe) return;
  const probe = window.__ckProbe = {t0: null, draws: [], frame: null, root: null, armed: false, pending: false};
  const record = (node) => {
    if (probe.t0 === null || !probe.root || !node || !probe.root.contains(node)) return;
    probe.draws.push(performance.now());
    if (!probe.pending) {
      probe.pending = true;
      requestAnimationFrame(() => { probe.pending = false; probe.frame = performance.now(); });
    }
  };
  const proto = CanvasRenderingContext2D.prototype;
  for (const name of ["fill", "stroke", "fillRect", "strokeRect", "clearRect", "fillText", "drawImage",
                      "putImageData"]) {
    const original = proto[name];
    proto[name] = function (...args) { record(this.canvas); return original.apply(this, args); };
  }
  new MutationObserver((records) => { for (const r of records) record(r.target); })
    .observe(document.body, {subtree: true, childList: true, attributes: true, characterData: true});
  const start = () => { if (probe.armed) { probe.armed = false; probe.t0 = performance.now(); } };
  for (const type of ["keydown", "pointermove", "mousemove", "pointerdown"]) document.addEventListener(type, start, true);
}
"""

_ARM = r"""
(selector) => {
  const p = window.__ckProbe;
  p.root = document.querySelector(selector);
  p.t0 = null; p.draws = []; p.frame = null; p.armed = true;
  return !!p.root;
}
"""

# Resolves when the move's redraw is over: [input -> last draw, input -> next frame] in ms, or null.
_RESULT = r"""
([quiet, timeout]) => new Promise((resolve) => {
  const p = window.__ckProbe, begun = performance.now();
  const check = () => {
    const now = performance.now();
    const last = p.draws.length ? p.draws[p.draws.length - 1] : null;
    if (p.t0 !== null && last !== null && now - last >= quiet && !p.pending) {
      resolve([last - p.t0, p.frame !== null && p.frame >= last ? p.frame - p.t0 : null]);
    } else if (now - begun > timeout) {
      resolve(null);
    } else {
      setTimeout(check, 5);
    }
  };
  check();
})
"""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@contextlib.contextmanager
def jupyter_lab(notebook: Path = NOTEBOOK) -> Iterator[tuple[str, str]]:
    """JupyterLab on a temporary copy of ``notebook``; yields ``(base_url, notebook_name)``."""
    tmp = Path(tempfile.mkdtemp(prefix="ck-lab-"))
    work = tmp / "notebooks"
    work.mkdir()
    shutil.copy2(notebook, work / notebook.name)
    port, token = free_port(), secrets.token_hex(16)
    env = {**os.environ, "COURSEKIT_LIVE_WIDGETS": "1", "MPLBACKEND": "Agg",
           "JUPYTER_CONFIG_DIR": str(tmp / "config"), "JUPYTER_RUNTIME_DIR": str(tmp / "runtime"),
           "JUPYTERLAB_WORKSPACES_DIR": str(tmp / "workspaces"),
           "PYTHONPATH": os.pathsep.join(filter(None, [str(ROOT / "src"), os.environ.get("PYTHONPATH")]))}
    cmd = [str(JUPYTER), "lab", "--no-browser", f"--ServerApp.port={port}", "--ServerApp.ip=127.0.0.1",
           f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={work}", "--allow-root",
           "--ServerApp.port_retries=0", "--LabApp.expose_app_in_browser=True"]
    # no "get notified about Jupyter news?" pop-up over the notebook (nor its request)
    news = tmp / "config" / "lab" / "user-settings" / "@jupyterlab" / "apputils-extension"
    news.mkdir(parents=True)
    (news / "notification.jupyterlab-settings").write_text('{"fetchNews": "false"}')
    log = open(tmp / "lab.log", "w")
    proc = subprocess.Popen(cmd, cwd=work, env=env, stdout=log, stderr=subprocess.STDOUT)
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + STEP_DEADLINE_MS / 1000
        while True:
            if proc.poll() is not None:
                raise RuntimeError(f"JupyterLab exited ({proc.returncode}): {(tmp / 'lab.log').read_text()[-2000:]}")
            try:
                with urllib.request.urlopen(f"{base}/api/status?token={token}", timeout=2):
                    break
            except OSError:
                if time.monotonic() > deadline:
                    raise RuntimeError(f"JupyterLab did not start within {STEP_DEADLINE_MS / 1000:.0f} s") from None
                time.sleep(0.5)
        yield f"{base}/lab/tree/{notebook.name}?token={token}", notebook.name
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        log.close()
        shutil.rmtree(tmp, ignore_errors=True)


_RUN_CELLS = r"""
async (pattern) => {
  const app = window.jupyterapp;
  const panel = app.shell.currentWidget;
  await panel.sessionContext.ready;
  const nb = panel.content;
  const cells = nb.widgets;
  const code = cells.map((c, i) => [c, i]).filter(([c]) => c.model.type === "code");
  const target = code.find(([c]) => new RegExp(pattern).test(c.model.sharedModel.getSource()));
  if (!target) throw new Error("no code cell matches " + pattern);
  for (const [cell, i] of [code[0], target]) {
    nb.activeCellIndex = i;
    await app.commands.execute("notebook:run-cell");
  }
  return target[1];
}
"""

_ADD_CELL = r"""
async ([source]) => {
  const app = window.jupyterapp;
  const nb = app.shell.currentWidget.content;
  const n = nb.model.cells.length;
  nb.model.sharedModel.insertCell(n, {cell_type: "code", source});
  nb.activeCellIndex = n;
  await app.commands.execute("notebook:run-cell");
  return n;
}
"""

# JupyterLab 4 renders a notebook's cells lazily (windowing): the widget of cell ``index``
# may have no DOM yet, or none in the page, right after it was inserted or run. This
# predicate scrolls the notebook to the cell until its output area is in the document, then
# marks it ``data-bench=mark`` and returns true; page.wait_for_function repeats it until then.
_MARK_OUTPUT = r"""
([index, mark]) => {
  const nb = window.jupyterapp.shell.currentWidget.content;
  const cell = nb.widgets[index];
  const area = cell && cell.node.isConnected
    && cell.node.querySelector(".jp-Cell-outputArea, .jp-OutputArea");
  if (area) {
    area.setAttribute("data-bench", mark);
    return true;
  }
  if (cell && typeof nb.scrollToItem === "function") nb.scrollToItem(index, "center");
  return false;
}
"""

def mark_output(page: Any, index: int, mark: str) -> None:
    """Wait until cell ``index``'s output area is in the page, and mark it ``data-bench=mark``."""
    page.wait_for_function(_MARK_OUTPUT, arg=[index, mark], timeout=STEP_DEADLINE_MS)


def run_cell(page: Any, source: str, mark: str) -> int:
    """Add a code cell at the end of the notebook and run it; once its output area is in the
    page it gets ``data-bench=mark``. Returns the cell's index."""
    index = int(page.evaluate(_ADD_CELL, [source]))
    mark_output(page, index, mark)
    return index


def open_explorer(browser: Any, url: str, *, pattern: str = r"^\s*root_locus_explorer\(",
                  viewport: dict[str, int] | None = None) -> Any:
    """A page with notebook 05 open in Lab, its imports and first explorer cell run."""
    page = browser.new_page(viewport=viewport or {"width": 1280, "height": 1000})
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page._ck_errors = errors  # type: ignore[attr-defined]
    page.goto(url, wait_until="domcontentloaded", timeout=STEP_DEADLINE_MS)
    page.wait_for_function("() => window.jupyterapp && window.jupyterapp.shell.currentWidget"
                           " && window.jupyterapp.shell.currentWidget.sessionContext",
                           timeout=STEP_DEADLINE_MS)
    index = int(page.evaluate(_RUN_CELLS, pattern))
    mark_output(page, index, "explorer")
    page.wait_for_selector("[data-bench=explorer] input[type=range]", timeout=STEP_DEADLINE_MS,
                           state="attached")
    page.evaluate(_PROBE)
    return page


def _measure(page: Any, selector: str, move: Any) -> tuple[float, float | None] | None:
    if not page.evaluate(_ARM, selector):
        raise RuntimeError(f"nothing matches {selector}")
    move()
    got = page.evaluate(_RESULT, [QUIET_MS, MOVE_TIMEOUT_MS])
    return None if got is None else (float(got[0]), None if got[1] is None else float(got[1]))


def key_moves(page: Any, root: str, handle: str, n: int) -> list[tuple[float, float | None] | None]:
    """``n`` arrow-key presses on the element ``handle`` inside ``root``."""
    page.locator(f"{root} {handle}").first.focus()
    keys = ["ArrowRight", "ArrowLeft"]
    return [_measure(page, root, lambda i=i: page.keyboard.press(keys[i % 2])) for i in range(n)]


def drag_moves(page: Any, root: str, handle: str, n: int) -> list[tuple[float, float | None] | None]:
    """``n`` mouse moves while dragging the thumb of the range input ``handle`` inside ``root``."""
    box = page.locator(f"{root} {handle}").first.bounding_box()
    if box is None:
        raise RuntimeError(f"{root} {handle} is not visible")
    value = page.locator(f"{root} {handle}").first.evaluate(
        "(el) => (Number(el.value) - Number(el.min)) / (Number(el.max) - Number(el.min))")
    y = box["y"] + box["height"] / 2
    x = box["x"] + 8 + (box["width"] - 16) * float(value)
    page.mouse.move(x, y)
    page.mouse.down()
    out = []
    step = max(2.0, (box["width"] - 16) / (4 * n))
    for i in range(n):
        x += step if (i // 10) % 2 == 0 else -step
        out.append(_measure(page, root, lambda x=x: page.mouse.move(x, y)))
    page.mouse.up()
    return out


# The explorer's own record of its updates (compute + draw of one frame), from its page API.
_OWN_TIMINGS = r"""
(root) => {
  const host = [...document.querySelectorAll(root + " *")].find((el) => el.coursekitExplorer);
  if (!host) return null;
  const ms = host.coursekitExplorer.timings.map((t) => t.update_ms).sort((a, b) => a - b);
  const q = (f) => ms[Math.min(ms.length - 1, Math.round(f * (ms.length - 1)))];
  return {n: ms.length, median_ms: q(0.5), p95_ms: q(0.95)};
}
"""


_ZERO_AT = r"""
(root) => {
  const host = [...document.querySelectorAll(root + " *")].find((el) => el.coursekitExplorer);
  const api = host.coursekitExplorer;
  const r = api.locusCanvas.getBoundingClientRect();
  return {...api.toClient(-api.params().pd_zero, 0), left: r.left, right: r.right};
}
"""


def drag_zero_moves(page: Any, root: str, n: int) -> list[tuple[float, float | None] | None]:
    """``n`` pointer moves dragging the PD zero's handle along the real axis of the s-plane."""
    at = page.evaluate(_ZERO_AT, root)
    x, y = float(at["x"]), float(at["y"])
    page.mouse.move(x, y)
    page.mouse.down()
    out = []
    step = max(1.0, (float(at["right"]) - float(at["left"])) / (8 * n))
    for i in range(n):
        x += step if (i // 10) % 2 == 0 else -step
        out.append(_measure(page, root, lambda x=x: page.mouse.move(x, y)))
    page.mouse.up()
    return out


def summary(name: str, results: list[tuple[float, float | None] | None]) -> dict[str, Any]:
    done = [r for r in results if r is not None]
    draw = sorted(r[0] for r in done)
    frame = sorted(r[1] for r in done if r[1] is not None)

    def p95(xs: list[float]) -> float:
        return xs[min(len(xs) - 1, int(round(0.95 * (len(xs) - 1))))] if xs else float("nan")

    return {"name": name, "moves": len(results), "redrawn": len(done),
            "median_ms": statistics.median(draw) if draw else float("nan"), "p95_ms": p95(draw),
            "frame_median_ms": statistics.median(frame) if frame else float("nan"),
            "frame_p95_ms": p95(frame)}


def run(samples: int = SAMPLES, headed: bool = False) -> dict[str, Any]:
    from playwright.sync_api import sync_playwright

    with jupyter_lab() as (url, _name), sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, headless=not headed,
                                     args=["--no-sandbox", "--disable-gpu"])
        try:
            page = open_explorer(browser, url)
            root, slider = "[data-bench=explorer]", "input[type=range]"
            keys = summary("explorer, arrow keys", key_moves(page, root, slider, samples))
            drag = summary("explorer, slider drag", drag_moves(page, root, slider, samples))
            plane = summary("explorer, PD zero dragged on the s-plane", drag_zero_moves(page, root, samples))
            own = page.evaluate(_OWN_TIMINGS, root)
            run_cell(page, BASELINE_CELL, "baseline")
            page.wait_for_selector("[data-bench=baseline] .noUi-handle", timeout=STEP_DEADLINE_MS)
            base = summary("baseline, ipywidgets slider -> kernel -> label",
                           key_moves(page, "[data-bench=baseline]", ".noUi-handle", samples))
            errors = list(page._ck_errors)  # type: ignore[attr-defined]
        finally:
            browser.close()
    return {"rows": [keys, drag, plane, base], "own": own, "page_errors": errors}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--samples", type=int, default=SAMPLES)
    ap.add_argument("--headed", action="store_true")
    ap.add_argument("--json", action="store_true", help="print the figures as JSON too")
    args = ap.parse_args(argv)
    out = run(args.samples, args.headed)
    for r in out["rows"]:
        print(f"{r['name']:<48} {r['redrawn']:>3}/{r['moves']} redrawn  input->redraw median "
              f"{r['median_ms']:6.1f} ms, p95 {r['p95_ms']:6.1f} ms;  to next frame median "
              f"{r['frame_median_ms']:6.1f} ms, p95 {r['frame_p95_ms']:6.1f} ms")
    own = out["own"]
    if own:
        print(f"{'explorer, its own update (compute + draw)':<48} {own['n']:>3} frames        median "
              f"{own['median_ms']:6.1f} ms, p95 {own['p95_ms']:6.1f} ms")
    if out["page_errors"]:
        print("page errors:", *out["page_errors"], sep="\n  ")
    if args.json:
        print(json.dumps(out))
    keys, base = out["rows"][0], out["rows"][-1]
    print(f"ratio, median kernel round trip / median explorer move (keys): "
          f"{base['median_ms'] / keys['median_ms']:.1f}x")
    return 0 if all(r["redrawn"] == r["moves"] for r in out["rows"]) and not out["page_errors"] else 1


if __name__ == "__main__":
    sys.exit(main())
