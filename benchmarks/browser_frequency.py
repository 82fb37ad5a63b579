"""Benchmark: the design studio's frequency-domain update in the browser (``frequency.js``) against python-control.

Run from the repository root: ``.venv/bin/python benchmarks/browser_frequency.py``.

One update, as the studio does it on every drag: ``frequencyGrid`` (400 points), ``loopMargins``,
``freqResp`` on the grid with the crossovers merged in, and ``nyquistCount``. Loops: the course's
plants (the robot as published and corrected, the propeller) with a PID, a lead, a lag and a
filtered PID, and seeded random loops of order 6 to 8 (stable and unstable, some with a pole at 0).
In headless Chromium (``frequency.js`` imported from a loopback HTTP server) each loop's update is
timed with ``performance.now()``, ``WARMUP`` updates then ``REPEATS`` timed; the median and 95th
percentile over all loops' timings are printed. In Python the same work with python-control
(``control.frequency_response`` on the same 400 points, ``control.stability_margins(returnall=True)``,
``control.nyquist_response(...).count``) is timed with ``time.perf_counter``, ``PY_REPEATS`` times
a loop. Printed: per group of loops the JS median and p95 (ms), the Python median and the ratio
Python / JS, and the last line the JS median of all against the aim (3 ms, the frequency share of
the studio's 8 ms update).
"""

from __future__ import annotations

import functools
import json
import statistics
import sys
import tempfile
import threading
import time
import warnings
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

import control
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))

from coursekit.views import explorer_web as ew  # noqa: E402

WARMUP, REPEATS, PY_REPEATS = 20, 60, 5
AIM_MS = 3.0
CHROMIUM = "/usr/bin/chromium"
PAGE = """<!doctype html><html lang="en"><head><meta charset="utf-8"><link rel="icon" href="data:,">
<title>frequency benchmark</title></head><body><script type="module">
import * as f from "./frequency.js";
window.f = f;
</script></body></html>"""
TIME_JS = """([loops, warmup, repeats]) => {
  const f = window.f;
  const one = (c) => {
    const w = f.frequencyGrid(c.num, c.den, 400);
    const mg = f.loopMargins(c.num, c.den);
    const extra = [mg.wgc, mg.wpc_upper, mg.wpc_lower].filter((v) => Number.isFinite(v) && v > 0);
    const b = f.freqResp(c.num, c.den, [...w, ...extra].sort((a, b) => a - b));
    const n = f.nyquistCount(c.num, c.den);
    return [b.mag.length, n.curve.length, n.N];
  };
  return JSON.stringify(loops.map((c) => {
    for (let i = 0; i < warmup; i++) one(c);
    const ms = [];
    let last = null;
    for (let i = 0; i < repeats; i++) { const t0 = performance.now(); last = one(c); ms.push(performance.now() - t0); }
    return { ms, points: last[1], N: last[2] };
  }));
}"""


class _Quiet(SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args: Any) -> None:  # noqa: A002
        pass


def loops() -> dict[str, list[dict[str, Any]]]:
    from test_studio_frequency import _course_loops

    rng = np.random.default_rng(3)
    rand = []
    for i in range(12):
        order = 6 + i % 3
        poles = list(rng.normal(-1.0, 2.0, size=order - 2)) + [complex(-0.3, 4.0), complex(-0.3, -4.0)]
        if i % 4 == 0:
            poles[0] = 0.0
        zeros = list(rng.normal(-1.0, 3.0, size=order - 3))
        k = float(10 ** rng.uniform(-0.5, 1.5))
        rand.append({"id": f"random-{i}", "num": list(k * np.real(np.poly(zeros))), "den": list(np.real(np.poly(poles)))})
    return {"course loops (order 2-4)": _course_loops(), "random loops (order 6-8)": rand}


def time_python(case: dict[str, Any]) -> float:
    L = control.tf(case["num"], case["den"])
    w = control.freqplot._default_frequency_range(L, number_of_samples=400, feature_periphery_decades=2)
    times = []
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        for _ in range(PY_REPEATS):
            t0 = time.perf_counter()
            control.frequency_response(L, w)
            control.stability_margins(L, returnall=True)
            control.nyquist_response(L).count  # noqa: B018
            times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> int:
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        print("playwright is not installed (pip install playwright)", file=sys.stderr)
        return 2
    if not Path(CHROMIUM).is_file():
        print(f"Chromium not found at {CHROMIUM} (apt-get install chromium)", file=sys.stderr)
        return 2
    groups = loops()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        site = Path(tmp)
        for name in ("numerics.js", "frequency.js"):
            (site / name).write_bytes((ew.EXPLORER_JS.parent / name).read_bytes())
        (site / "index.html").write_text(PAGE, encoding="utf-8")
        server = ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(_Quiet, directory=str(site)))
        threading.Thread(target=server.serve_forever, daemon=True).start()
        url = f"http://127.0.0.1:{server.server_address[1]}/index.html"
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=CHROMIUM, headless=True, args=[
                "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking"])
            page = browser.new_page()
            page.goto(url)
            page.wait_for_function("window.f !== undefined")
            for group, cases in groups.items():
                js = json.loads(page.evaluate(TIME_JS, [cases, WARMUP, REPEATS]))
                ms = [v for r in js for v in r["ms"]]
                py = [time_python(c) * 1e3 for c in cases]
                rows.append((group, len(cases), statistics.median(ms), float(np.percentile(ms, 95)),
                             statistics.median(py), statistics.median(r["points"] for r in js), ms))
            browser.close()
        server.shutdown()
        server.server_close()
    print(f"studio frequency update (frequencyGrid 400 + loopMargins + freqResp + nyquistCount); "
          f"JS: {REPEATS} timed after {WARMUP} per loop, Python (python-control {control.__version__}): median of {PY_REPEATS}")
    print(f"{'loops':<26} {'n':>3} {'JS median ms':>13} {'JS p95 ms':>10} {'Python ms':>10} {'Python/JS':>10} {'Nyquist pts':>12}")
    for group, n, med, p95, py, pts, _ in rows:
        print(f"{group:<26} {n:>3} {med:13.3f} {p95:10.3f} {py:10.2f} {py / med:9.0f}x {pts:12.0f}")
    every = [v for r in rows for v in r[-1]]
    med = statistics.median(every)
    print(f"all loops: JS median {med:.3f} ms, p95 {float(np.percentile(every, 95)):.3f} ms "
          f"({'meets' if med <= AIM_MS else 'MISSES'} the aim of {AIM_MS:g} ms median)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
