"""Benchmark: the browser design studio, one update of its four views while a zero is dragged.

Run from the repository root: ``.venv/bin/python benchmarks/browser_studio.py``.

Scenario, for each plant version (robot as published and corrected, propeller) and two
compensators (the explorer's PID, and a compensator of six poles and zeros: a zero pair, a real
zero, a pole at 0, a pole pair and a real pole): a page (1280 x 900) with the studio of
``coursekit.views.explorer_web.studio`` (its one module, ``bundle()``, and ``studio_state()``,
served from a temporary folder), the plant chosen with its button and the compensator set through
the page's model, then ``N_DRAGS`` scripted mouse moves of the first compensator zero, one
animation frame each.

* **JS update**: what the studio records per move, ``performance.now()`` around its update:
  ``studioCompute`` (locus, closed loop, Bode, margins, Nyquist, continuous and sampled step,
  requirement checks) and the redraw of the four canvases and the status lists (the drawing's
  share, the update less its ``compute_ms``, is printed too);
* **Python**: :func:`coursekit.views.explorer_web.studio.reference` on the same states (python-control
  and coursekit; no drawing), for the ratio.

Medians and 95th percentiles in ms; aims (issue 24): median <= 8 ms, p95 <= 16 ms per plant
version, with either compensator. Since a shared machine's load changes the times, each case also prints
``studioCompute`` against the explorer's ``compute`` (its PID, the baseline the explorer's benchmark
holds to the same aims), timed interleaved in the same page; the last lines are the median of that ratio
and the ratio of the medians, Python / JS.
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

from coursekit.design.compensator import Compensator
from coursekit.views import explorer_web as ew
from coursekit.views.explorer_web import studio

N_DRAGS = 150
WARMUP_MOVES = 20
SWEEP_PX = 40
AIM_MEDIAN_MS, AIM_P95_MS = 8.0, 16.0
CHROMIUM = "/usr/bin/chromium"
PAGE = """<!doctype html><html lang="en"><head><meta charset="utf-8"><link rel="icon" href="data:,">
<title>studio benchmark</title></head><body><div id="st"><script type="application/json">__STATE__</script></div>
<script type="module">
import * as studio from "./studio.js";
import * as explorer from "./explorer.js";
const el = document.getElementById("st");
window.bench = { studio, explorer, el, stop: studio.mountStudioStatic(el) };
</script></body></html>"""


class _Quiet(SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args: Any) -> None:  # noqa: A002
        pass


def summary(values: list[float]) -> str:
    return f"median {statistics.median(values):6.2f} ms, p95 {float(np.percentile(values, 95)):6.2f} ms"


def six_roots(plant: dict[str, Any]) -> dict[str, Any]:
    """A compensator of six poles and zeros (pairs counted twice) scaled to the plant's poles."""
    start = Compensator.from_json(plant["studio"]["compensator"])
    s = float(max(1.0, *np.abs(np.roots(plant["den"]))))
    return Compensator(start.gain * 30, (complex(-s, 0.5 * s), complex(-0.3 * s, 0)),
                       (0j, complex(-8 * s, 3 * s), complex(-12 * s, 0))).to_json()


#: Median times (ms) of the explorer's compute (its PID at the plant's start) and of studioCompute on one
#: state, interleaved so that both see the same load.
BASELINE_JS = """([plant, params, state]) => {
  const e = window.bench.explorer.compute, s = window.bench.studio.studioCompute, te = [], ts = [];
  for (let i = 0; i < 10; i++) { e(plant, params); s(plant, state); }
  for (let i = 0; i < 40; i++) {
    let t0 = performance.now(); e(plant, params); te.push(performance.now() - t0);
    t0 = performance.now(); s(plant, state); ts.push(performance.now() - t0);
  }
  const med = (a) => a.sort((x, y) => x - y)[a.length >> 1];
  return { explorer: med(te), studio: med(ts) };
}"""


def drag_first_zero(page: Any) -> list[dict[str, Any]]:
    api = "window.bench.el.coursekitStudio"
    h = page.evaluate(f"{api}.frames().locus.handles.find((h) => h.kind === 'zero' && h.upper)")
    z = page.evaluate(f"{api}.toClient('locus', {h['x']}, {h['y']})")
    page.mouse.move(z["x"], z["y"])
    page.mouse.down()
    frame = "() => new Promise((r) => requestAnimationFrame(() => r()))"
    for i in range(WARMUP_MOVES):
        page.mouse.move(z["x"] + SWEEP_PX * np.sin(i / 5.0), z["y"])
        page.evaluate(frame)
    page.evaluate(f"{api}.timings.length = 0")
    states = []
    for i in range(N_DRAGS):
        page.mouse.move(z["x"] + SWEEP_PX * np.sin(2 * np.pi * i / 53.0 + 0.3), z["y"])
        page.evaluate(frame)
        if i % 10 == 0:
            states.append(page.evaluate(f"JSON.parse(JSON.stringify({api}.state()))"))
    page.mouse.up()
    page.evaluate(frame)
    return [t for t in page.evaluate(f"{api}.timings") if t["drag"] in ("zero", "pole")], states


def main() -> int:
    from playwright.sync_api import sync_playwright

    site = Path(tempfile.mkdtemp(prefix="studio-bench-"))
    (site / "studio.js").write_text(studio.bundle(), encoding="utf-8")
    (site / "explorer.js").write_text(ew.bundle(), encoding="utf-8")   # the baseline, in the same page
    (site / "index.html").write_text(
        PAGE.replace("__STATE__", json.dumps(studio.studio_state()).replace("</", "<\\/")), encoding="utf-8")
    server = ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(_Quiet, directory=str(site)))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    url = f"http://127.0.0.1:{server.server_address[1]}/index.html"
    all_js, all_py, worst, ratios = [], [], [], []
    try:
        with sync_playwright() as pw:
            exe = CHROMIUM if Path(CHROMIUM).is_file() else None
            browser = pw.chromium.launch(executable_path=exe, headless=True, args=["--no-sandbox", "--disable-gpu"])
            page = browser.new_page(viewport={"width": 1280, "height": 900})
            errors: list[str] = []
            page.on("pageerror", lambda exc: errors.append(str(exc)))
            page.goto(url)
            page.wait_for_function("window.bench && window.bench.el.coursekitStudio.result()")
            print(f"headless Chromium {browser.version}; {N_DRAGS} scripted drags of a compensator zero per case")
            for plant in studio.studio_plants():
                page.get_by_role("button", name=plant["label"]).click()
                for name, comp in (("PID", plant["studio"]["compensator"]), ("six roots", six_roots(plant))):
                    page.evaluate("""(c) => new Promise((r) => { window.bench.stop(); const el = window.bench.el;
                        const s = JSON.parse(el.querySelector('script').textContent);
                        s.plant_id = %s; s.compensator = c; s.requirements = null;
                        el.querySelector('script').textContent = JSON.stringify(s);
                        window.bench.stop = window.bench.studio.mountStudioStatic(el); requestAnimationFrame(() => r()); })"""
                                  % json.dumps(plant["id"]), comp)
                    records, states = drag_first_zero(page)
                    if len(records) < N_DRAGS * 0.9:
                        print(f"only {len(records)} updates recorded for {N_DRAGS} moves")
                        return 1
                    js = [r["update_ms"] for r in records]
                    drawing = statistics.median(r["update_ms"] - r["compute_ms"] for r in records)
                    base = page.evaluate(BASELINE_JS, [plant, {**{k: plant["defaults"][k] for k in ew.PARAMS}},
                                                       {"compensator": comp, "requirements": plant["studio"]["requirements"],
                                                        "sample_time": plant["defaults"]["sample_time"]}])
                    ratios.append(base["studio"] / base["explorer"])
                    py = []
                    for s in states:
                        t0 = time.perf_counter()
                        studio.reference(plant, s)
                        py.append(1e3 * (time.perf_counter() - t0))
                    met = statistics.median(js) <= AIM_MEDIAN_MS and float(np.percentile(js, 95)) <= AIM_P95_MS
                    worst.append(met)
                    print(f"{plant['id']:<18} {name:<9} JS update (compute + 4 views): {summary(js)} "
                          f"[{'met' if met else 'NOT met'}], of which drawing median {drawing:.2f} ms; Python reference {summary(py)}; studioCompute "
                          f"{base['studio']:.2f} ms = {ratios[-1]:.2f} x the explorer's compute ({base['explorer']:.2f} ms, its PID)")
                    all_js += js
                    all_py += py
            browser.close()
            if errors:
                print(f"page errors: {errors}")
                return 1
    finally:
        server.shutdown()
        shutil.rmtree(site, ignore_errors=True)
    print(f"all cases: JS update {summary(all_js)} (aim median <= {AIM_MEDIAN_MS:g} ms, p95 <= {AIM_P95_MS:g} ms "
          f"per case: {'met in every case' if all(worst) else 'NOT met in every case'})")
    print(f"ratio studioCompute / the explorer's compute (same page, same run; median over cases) = "
          f"{statistics.median(ratios):.2f}")
    print(f"ratio python/js (median update) = {statistics.median(all_py) / statistics.median(all_js):.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
