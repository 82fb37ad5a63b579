"""Benchmark: the browser root-locus explorer, one update while a zero is dragged, in headless Chromium.

Run from the repository root: ``.venv/bin/python benchmarks/browser_explorer.py``.

Scenario, for each plant version the explorer offers (robot as published and corrected,
propeller): a page (1280 x 900) with the explorer of ``coursekit.views.explorer_web``
(the one module of ``bundle()``, as every host loads it, and the plant data of
``static_state()``, served from a temporary folder by a loopback HTTP server), the plant
chosen with its button, then ``N_DRAGS`` scripted
drags of the PD zero with the mouse: one press on the zero, ``N_DRAGS`` moves of the
pointer sweeping it back and forth over a range around its starting place, each move
followed by the next animation frame, then the release.

* **JS update**: what the explorer itself records for each move: ``performance.now()``
  around its update (``compute()`` of the new position plus the redraw of both canvases,
  the status line and the labels), run in the ``requestAnimationFrame`` callback the drag
  handler schedules; and the **drag latency**, from the pointer event's time stamp to the
  end of that update (what a reader waits for).
* **JS compute**: ``compute()`` alone, on the same positions, in the same page.
* **Python update**: the Python pure update function on the same positions:
  :func:`coursekit.design.explorer.update` plus the sampled loop
  (:func:`coursekit.views.explorer_web.sampled_loop`), timed with ``time.perf_counter``
  (and ``explorer.update`` alone, for reference). No drawing: the JS figure includes the redraw.

The drag latency includes the wait for the next frame: Chrome delivers pointer moves
aligned to animation frames, so it is about one frame (16.7 ms at 60 Hz) plus the update.
"JS compute alone" runs the positions back to back, so garbage-collection pauses fall
inside it (its p95); during a drag they fall between frames.

Medians and 95th percentiles in ms; aims: JS update median <= 8 ms and p95 <= 16 ms.
Then the ratio of the medians, Python update / JS update; then, unless ``--explorer-only`` is
given, the design studio's cases (``benchmarks/browser_studio.py``: all four views per move, the PID
and a compensator of six poles and zeros per plant version, the same aims).
"""

from __future__ import annotations

import functools
import json
import shutil
import statistics
import sys
import tempfile
import threading
import time
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

import numpy as np

from coursekit.design import explorer
from coursekit.views import explorer_web as ew

N_DRAGS = 200
WARMUP_MOVES = 30
SWEEP_PX = 60                  # the zero sweeps +/- this many pixels around where it starts
AIM_MEDIAN_MS, AIM_P95_MS = 8.0, 16.0
CHROMIUM = "/usr/bin/chromium"
PAGE = """<!doctype html><html lang="en"><head><meta charset="utf-8"><link rel="icon" href="data:,">
<title>explorer benchmark</title></head><body><div id="ex"><script type="application/json">__STATE__</script></div>
<script type="module">
import * as explorer from "./explorer.js";
const el = document.getElementById("ex");
window.bench = { explorer, el, stop: explorer.mountStatic(el) };
</script></body></html>"""


class _Quiet(SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args: Any) -> None:  # noqa: A002
        pass


def percentile(values: list[float], q: float) -> float:
    return float(np.percentile(np.asarray(values, dtype=float), q))


def summary(values: list[float]) -> str:
    return f"median {statistics.median(values):6.2f} ms, p95 {percentile(values, 95):6.2f} ms"


def drag_pd_zero(page: Any) -> list[dict[str, Any]]:
    """Press on the PD zero, move it N_DRAGS times (one frame each), release; the explorer's records."""
    api = "window.bench.el.coursekitExplorer"
    z = page.evaluate(f"{api}.toClient(-{api}.params().pd_zero, 0)")
    page.mouse.move(z["x"], z["y"])
    page.mouse.down()
    frame = "() => new Promise((r) => requestAnimationFrame(() => r()))"
    for i in range(WARMUP_MOVES):
        page.mouse.move(z["x"] + SWEEP_PX * np.sin(i / 5.0), z["y"])
        page.evaluate(frame)
    page.evaluate(f"{api}.timings.length = 0")
    for i in range(N_DRAGS):
        page.mouse.move(z["x"] + SWEEP_PX * np.sin(2 * np.pi * i / 67.0 + 0.3), z["y"] + (i % 3) - 1)
        page.evaluate(frame)
    page.mouse.up()
    page.evaluate(frame)
    return [t for t in page.evaluate(f"{api}.timings") if t["drag"] == "pd_zero"]


def python_update_ms(plant: dict[str, Any], positions: list[dict[str, float]]) -> tuple[list[float], list[float]]:
    """Per position: explorer.update + the sampled loop, and explorer.update alone (ms)."""
    model = next(m for m in explorer.models() if f"{m.plant.key}-{m.version}" == plant["id"])
    t_final = plant["defaults"]["t_final"]
    out, alone = [], []
    for p in positions[:3]:  # warm-up
        explorer.update(model, p["pd_zero"], p["pi_zero"], p["gain"], p["overshoot_pct"],
                        p["settling_time"], t_final=t_final)
    for p in positions:
        t0 = time.perf_counter()
        st = explorer.update(model, p["pd_zero"], p["pi_zero"], p["gain"], p["overshoot_pct"],
                             p["settling_time"], t_final=t_final)
        t1 = time.perf_counter()
        ew.sampled_loop(model.tf, st.pid_gains, p["sample_time"], t_final)
        out.append(1e3 * (time.perf_counter() - t0))
        alone.append(1e3 * (t1 - t0))
    return out, alone


def main() -> int:
    from playwright.sync_api import sync_playwright

    site = Path(tempfile.mkdtemp(prefix="explorer-bench-"))
    (site / "explorer.js").write_text(ew.bundle(), encoding="utf-8")  # the module the hosts load
    (site / "index.html").write_text(
        PAGE.replace("__STATE__", json.dumps(ew.static_state()).replace("</", "<\\/")), encoding="utf-8")
    server = ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(_Quiet, directory=str(site)))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    url = f"http://127.0.0.1:{server.server_address[1]}/index.html"
    all_js, all_py, all_latency = [], [], []
    try:
        with sync_playwright() as pw:
            exe = CHROMIUM if Path(CHROMIUM).is_file() else None
            browser = pw.chromium.launch(executable_path=exe, headless=True,
                                         args=["--no-sandbox", "--disable-gpu"])
            page = browser.new_page(viewport={"width": 1280, "height": 900})
            errors: list[str] = []
            page.on("pageerror", lambda exc: errors.append(str(exc)))
            page.goto(url)
            page.wait_for_function("window.bench && window.bench.el.coursekitExplorer.result()")
            print(f"headless Chromium {browser.version}; {N_DRAGS} scripted drags of the PD zero per plant "
                  f"(mouse, one animation frame per move)")
            for plant in ew.plants_data():
                page.get_by_role("button", name=plant["label"]).click()
                page.evaluate("() => new Promise((r) => requestAnimationFrame(() => r()))")
                records = drag_pd_zero(page)
                if len(records) < N_DRAGS * 0.9:
                    print(f"only {len(records)} updates recorded for {N_DRAGS} moves")
                    return 1
                js = [r["update_ms"] for r in records]
                latency = [r["latency_ms"] for r in records]
                positions = [{**r["params"]} for r in records]
                compute_ms = page.evaluate("""([plant, positions]) => positions.map((p) => {
                    const t0 = performance.now(); window.bench.explorer.compute(plant, p);
                    return performance.now() - t0; })""", [plant, positions])
                py, py_alone = python_update_ms(plant, positions)
                zeros = [p["pd_zero"] for p in positions]
                print(f"{plant['id']:<18} PD zero {min(zeros):.3f} .. {max(zeros):.3f}, {len(records)} updates")
                print(f"  JS update (compute + redraw): {summary(js)}")
                print(f"  JS drag latency (event -> drawn): {summary(latency)}")
                print(f"  JS compute alone:             {summary(compute_ms)}")
                print(f"  Python update (explorer.update + sampled loop): {summary(py)}")
                print(f"  Python explorer.update alone: {summary(py_alone)}")
                all_js += js
                all_py += py
                all_latency += latency
            browser.close()
            if errors:
                print(f"page errors: {errors}")
                return 1
    finally:
        server.shutdown()
        shutil.rmtree(site, ignore_errors=True)
    med, p95 = statistics.median(all_js), percentile(all_js, 95)
    ok = med <= AIM_MEDIAN_MS and p95 <= AIM_P95_MS
    print(f"all plants: JS update {summary(all_js)} (aim median <= {AIM_MEDIAN_MS:g} ms, p95 <= "
          f"{AIM_P95_MS:g} ms: {'met' if ok else 'NOT met'}); drag latency {summary(all_latency)}; "
          f"Python update {summary(all_py)}")
    print(f"ratio python/js (median update) = {statistics.median(all_py) / med:.2f}")
    return 0


def main_with_studio(argv: list[str]) -> int:
    """The explorer's cases, then (unless ``--explorer-only``) the design studio's four views with the
    PID and with a six-root compensator per plant version (``benchmarks/browser_studio.py``, the same aims)."""
    status = main()
    if "--explorer-only" in argv or status != 0:
        return status
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import browser_studio

    print("\nthe design studio (benchmarks/browser_studio.py):")
    return browser_studio.main()


if __name__ == "__main__":
    sys.exit(main_with_studio(sys.argv[1:]))
