"""Benchmark: the firmware twin in the browser (``coursekit.views.twin_web``'s ``twin.js``) against ``sim.twin.run``.

Run from the repository root: ``.venv/bin/python benchmarks/browser_twin.py``.

Scenario, for each design of :data:`coursekit.studies.balancing.DESIGNS` (its law and options,
in 1/8 steps, the recommended mode): a 10 s run released from 5 deg with a 2 N push for 0.1 s
at 5 s (2000 ticks of the 5 ms loop; the thesis PID falls within the first second, so its run
is short). In headless Chromium (a page that imports ``twin.js``, served from a temporary
folder by a loopback HTTP server): ``run(config)`` timed with ``performance.now()`` around the
call, ``WARMUP`` runs then ``REPEATS`` timed (the median is reported: the check of the config,
every tick and the per-tick records included, the transfer of the result to Python not).
In Python, :func:`coursekit.sim.twin.run` on the same scenario timed with
``time.perf_counter``, ``PY_REPEATS`` times (the first run of each design, which builds the
law's design, is not timed).

Printed per design: the JS median (ms), its ratio to real time (simulated seconds per second
of computation; the aim is >= 100x), the Python median and the ratio Python / JS; and whether the
two runs agree (the same IMU readings and tilt to 1e-9 deg, as ``tests/test_twin_web.py`` checks).
The last line is the smallest ratio to real time against the aim.

**Chapter 7's explorer** (:mod:`coursekit.views.twin_web_widget`, the static embed on a page of its
own): ``EXPLORER_CHANGES`` typed changes of the stability ``Kp`` (the page's default state: the
listing in 1/4 step, a 5 s release), each followed until the page has rerun and redrawn; printed:
the median and 95th percentile of the page's own update time (the state checked, the config built,
``twin.js``'s run, the verdict and the three canvases drawn), and the ratio of the median
:func:`coursekit.views.twin_web.state.state_run` of the same states in Python to it.
"""

from __future__ import annotations

import functools
import json
import statistics
import sys
import tempfile
import threading
import time
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

import numpy as np

from coursekit.sim import twin
from coursekit.studies import balancing as bl
from coursekit.views import twin_web as tw

DURATION = 10.0
MICROSTEP = 8
WARMUP, REPEATS, PY_REPEATS = 5, 30, 5
EXPLORER_CHANGES = 30
AIM_REAL_TIME = 100.0
CHROMIUM = "/usr/bin/chromium"
PAGE = """<!doctype html><html lang="en"><head><meta charset="utf-8"><link rel="icon" href="data:,">
<title>twin benchmark</title></head><body><script type="module">
import * as twin from "./twin.js";
window.twin = twin;
</script></body></html>"""
TIME_JS = """([config, warmup, repeats]) => {
  for (let i = 0; i < warmup; i++) window.twin.run(config);
  const ms = [];
  let last = null;
  for (let i = 0; i < repeats; i++) {
    const t0 = performance.now();
    last = window.twin.run(config);
    ms.push(performance.now() - t0);
  }
  return JSON.stringify({ ms, tilt: last.tilt, imu_raw: last.imu_raw, n: last.n });
}"""


class _Quiet(SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args: Any) -> None:  # noqa: A002
        pass


def scenario() -> twin.Scenario:
    return twin.Scenario(DURATION, 5.0, push=twin.Push(5.0, 0.1, 2.0), name="10 s release and push")


def time_python(design: str) -> tuple[float, twin.TwinRun]:
    """Median seconds of ``sim.twin.run`` for ``design`` (after one untimed run), and the run."""
    hw, options = twin.Hardware(microstep=MICROSTEP), bl.options_for(design)
    result = twin.run(scenario(), hw, options, law=bl.law_for(design, MICROSTEP))
    times = []
    for _ in range(PY_REPEATS):
        law = bl.law_for(design, MICROSTEP)
        t0 = time.perf_counter()
        result = twin.run(scenario(), hw, options, law=law)
        times.append(time.perf_counter() - t0)
    return statistics.median(times), result


_CHANGE_JS = """async ([values]) => {
  const api = document.querySelector("div.ck-twin").coursekitTwin;
  const box = document.querySelector("div.ck-twin input[type=text][aria-labelledby$='-gain:kp-l']");
  const ms = [];
  for (const v of values) {
    const before = api.timings.length;
    box.value = String(v);
    box.dispatchEvent(new Event("change"));
    while (api.timings.length === before) await new Promise((r) => requestAnimationFrame(r));
    ms.push(api.timings[api.timings.length - 1].update_ms);
  }
  return ms;
}"""


def time_explorer(browser: Any, site: Path, url: str) -> tuple[float, float, float]:
    """Chapter 7's explorer: (median, p95) of the page's update (ms) over typed Kp changes, and the
    median Python ``state_run`` of the same states (ms)."""
    from coursekit.views.twin_web import state as ts
    from coursekit.views.twin_web_widget import twin_explorer_html

    (site / "coursekit-twin.js").write_text(tw.bundle(), encoding="utf-8")
    (site / "explorer.html").write_text('<!doctype html><html lang="en"><head><meta charset="utf-8">'
                                        '<link rel="icon" href="data:,"><title>twin explorer benchmark</title></head>'
                                        "<body>" + twin_explorer_html(url="./coursekit-twin.js") + "</body></html>",
                                        encoding="utf-8")
    kp = ts.default_state()["gains"]["kp"]
    values = [kp * (0.8 + 0.4 * i / EXPLORER_CHANGES) for i in range(EXPLORER_CHANGES)]
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    page.goto(url)
    page.wait_for_function("() => !!document.querySelector('div.ck-twin')?.coursekitTwin?.result()")
    page.evaluate(_CHANGE_JS, [values[:5]])                       # warm-up
    ms = page.evaluate(_CHANGE_JS, [values])
    page.close()
    py = []
    for v in values:
        t0 = time.perf_counter()
        ts.state_run({"gains": {"kp": v}})
        py.append(time.perf_counter() - t0)
    return statistics.median(ms), float(np.percentile(ms, 95)), 1e3 * statistics.median(py)


def main() -> int:
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        print("playwright is not installed (pip install playwright)", file=sys.stderr)
        return 2
    if not Path(CHROMIUM).is_file():
        print(f"Chromium not found at {CHROMIUM} (apt-get install chromium)", file=sys.stderr)
        return 2
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        site = Path(tmp)
        (site / "twin.js").write_text(tw.source(), encoding="utf-8")
        (site / "index.html").write_text(PAGE, encoding="utf-8")
        server = ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(_Quiet, directory=str(site)))
        threading.Thread(target=server.serve_forever, daemon=True).start()
        url = f"http://127.0.0.1:{server.server_address[1]}/index.html"
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=CHROMIUM, headless=True, args=[
                "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking"])
            page = browser.new_page()
            page.goto(url)
            page.wait_for_function("window.twin !== undefined")
            for design in bl.DESIGNS:
                py_s, ref = time_python(design)
                cfg = tw.config(scenario(), twin.Hardware(microstep=MICROSTEP), bl.options_for(design),
                                bl.law_for(design, MICROSTEP))
                js = json.loads(page.evaluate(TIME_JS, [cfg, WARMUP, REPEATS]))
                n = len(ref.t)
                same = (js["n"] == n and np.array_equal(np.asarray(js["imu_raw"]), ref.imu_raw)
                        and np.allclose(js["tilt"], ref.tilt, rtol=0, atol=1e-9))
                rows.append((design, n, statistics.median(js["ms"]), float(np.percentile(js["ms"], 95)),
                             py_s * 1e3, same))
            explorer = time_explorer(browser, site, url.rsplit("/", 1)[0] + "/explorer.html")
            browser.close()
        server.shutdown()
        server.server_close()
    print(f"browser twin, {DURATION:g} s scenario (release from 5 deg, 2 N push at 5 s), 1/{MICROSTEP} steps; "
          f"JS: median of {REPEATS} runs after {WARMUP}, Python: median of {PY_REPEATS}")
    print(f"{'design':<20} {'ticks':>5} {'JS ms':>8} {'JS p95':>8} {'x real time':>12} {'Python ms':>10} "
          f"{'Python/JS':>10}  agree")
    worst = float("inf")
    for design, n, js_ms, js_p95, py_ms, same in rows:
        simulated = n * twin.Hardware().loop_period
        ratio = simulated / (js_ms / 1e3) if js_ms > 0 else float("inf")
        worst = min(worst, ratio)
        print(f"{design:<20} {n:>5} {js_ms:8.2f} {js_p95:8.2f} {ratio:11.0f}x {py_ms:10.1f} {py_ms / js_ms:9.1f}x  "
              f"{'yes' if same else 'NO'}")
    verdict = "meets" if worst >= AIM_REAL_TIME else "MISSES"
    print(f"smallest ratio to real time: {worst:.0f}x ({verdict} the aim of {AIM_REAL_TIME:.0f}x)")
    page_ms, page_p95, py_ms = explorer
    print(f"chapter 7's explorer, {EXPLORER_CHANGES} typed Kp changes (5 s release, 1/4 step): page update median "
          f"{page_ms:.1f} ms (p95 {page_p95:.1f} ms: check, config, run, verdict, three canvases); Python state_run "
          f"median {py_ms:.1f} ms; Python/page {py_ms / page_ms:.1f}x")
    return 0 if all(r[-1] for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
