"""The browser design studio (``coursekit.views.explorer_web.studio``, ``studio.js``): its state, its
Python reference, and the page in headless Chromium.

Python side: every plant starts from the explorer's PID as a compensator and the requirements of
:func:`~coursekit.views.explorer_web.studio.default_requirements`, whose frequency-domain bounds are
checked against python-control on the ideal second-order loop; :func:`reference` refuses bad input
naming the field; the sampled loop with a Tustin compensator agrees with a simulation of the
difference equations written out here.

Browser side (``@pytest.mark.browser``, a harness page serving the bundle as every host loads it):

* **agreement** on a grid per plant (PID, filtered PID, lead, lag, lead-lag, complex pairs, a
  compensator of six poles and zeros, a zero on a plant pole, a zero at the origin, negative gain,
  K = 0, other sample times): closed-loop and hidden poles as sets (1e-6), step metrics (1e-3),
  stability verdicts, margins against ``control.stability_margins`` (through
  :func:`coursekit.design.frequency.loop_margins`), the encirclement count Z against the closed
  loop's right-half-plane poles, the sampled loop's radius and verdict, each requirement's verdict;
* **bad input in the page**: '1e400' as the gain, T = 0, a loop made improper, a pole dragged onto
  a zero: a message or a flag in the page, and the studio updates again afterwards;
* **direct manipulation**: a compensator zero dragged on the locus, a closed-loop pole dragged
  (the gain), the Bode magnitude dragged up (the gain times the factor the drag's dB give);
* **layout**: 1280 px and 390 px, nothing wider than the page, buttons at least 44 px tall,
  the four panels' canvases not overlapping; screenshots in ``_build/screenshots/studio-*.png``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import control
import numpy as np
import pytest

from conftest import browser_pages, screenshot_element, serve_directory  # tests/conftest.py
from coursekit.design.compensator import Compensator
from coursekit.views.explorer_web import studio
from coursekit.views.explorer_web import plant_by_id

ROOT = Path(__file__).resolve().parent.parent
SCREENSHOTS = ROOT / "_build" / "screenshots"
TIMEOUT_MS = 120_000
POLE_RTOL, METRIC_RTOL = 1e-6, 1e-3


# =========================================================================== Python side


def test_every_plant_starts_from_the_explorer_s_pid_and_its_requirements() -> None:
    state = studio.studio_state()
    assert len(state["plants"]) >= 3
    for p in state["plants"]:
        d = p["defaults"]
        comp = Compensator.from_json(p["studio"]["compensator"])
        want = control.tf([d["gain"], d["gain"] * (d["pd_zero"] + d["pi_zero"]), d["gain"] * d["pd_zero"] * d["pi_zero"]], [1, 0])
        got = comp.tf
        assert np.allclose(np.polydiv(got.num[0][0], got.den[0][0])[0], np.polydiv(want.num[0][0], want.den[0][0])[0])
        req = p["studio"]["requirements"]
        assert req == studio.default_requirements(d["overshoot_pct"], d["settling_time"], d["sample_time"])


@pytest.mark.parametrize("zeta", [0.2, 0.45, 0.591, 0.8])
def test_the_second_order_margin_is_python_control_s_on_the_ideal_loop(zeta: float) -> None:
    wn = 7.0
    loop = control.tf([wn**2], [1, 2 * zeta * wn, 0])
    gm, pm, sm, wpc, wgc, wms = control.stability_margins(loop)
    want_pm, ratio = studio.second_order_margin(zeta)
    assert want_pm == pytest.approx(pm, rel=1e-9)
    assert wn * ratio == pytest.approx(wgc, rel=1e-9)
    # and the ideal closed loop has the damping asked
    cl = control.feedback(loop, 1)
    assert control.damp(cl, doprint=False)[1][0] == pytest.approx(zeta, rel=1e-9)


def test_default_requirements_follow_the_rule_of_the_docstring() -> None:
    req = studio.default_requirements(10.0, 0.5, 0.005)
    assert req["wc_max"] == pytest.approx(2 * math.pi / 0.005 / studio.SAMPLES_PER_CROSSOVER)
    assert 50 < req["pm_min_deg"] < 65           # zeta = 0.59: about 58.6 degrees
    with pytest.raises(ValueError, match="sample_time"):
        studio.default_requirements(10.0, 0.5, 0.0)


def _state(plant: dict[str, Any], **kw: Any) -> dict[str, Any]:
    s = {"compensator": plant["studio"]["compensator"], "requirements": dict(plant["studio"]["requirements"]),
         "sample_time": plant["defaults"]["sample_time"]}
    s.update(kw)
    return s


@pytest.mark.parametrize(("change", "name"), [
    ({"sample_time": 0.0}, "sample_time"),
    ({"sample_time": 1e3}, "sample_time"),
    ({"requirements": {"overshoot_pct": 100.0, "settling_time": 1.0}}, "overshoot_pct"),
    ({"requirements": {"overshoot_pct": 10.0, "settling_time": 1.0, "wc_min": 5.0, "wc_max": 2.0}}, "wc_min"),
    ({"compensator": {"gain": 1.0, "zeros": [[-1.0, 0.0], [-2.0, 0.0], [-3.0, 0.0]], "poles": []}}, "improper"),
    ({"compensator": {"gain": float("nan"), "zeros": [], "poles": []}}, "gain"),
])
def test_reference_refuses_bad_input_naming_it(change: dict[str, Any], name: str) -> None:
    plant = studio.studio_plants()[0]
    with pytest.raises(ValueError, match=name):
        studio.reference(plant, _state(plant, **change))


def test_the_sampled_tustin_loop_is_the_difference_equations() -> None:
    """Plant by zero-order hold, compensator by Tustin, the loop run sample by sample here."""
    plant = studio.studio_plants()[-1]
    G = control.tf(plant["num"], plant["den"])
    comp = Compensator(4.0, (complex(-2.0, 0.0), complex(-1.0, 0.0)), (complex(0.0, 0.0), complex(-20.0, 0.0)))
    T, t_final = 0.02, 3.0
    got = studio.sampled_compensator_loop(G, comp, T, t_final)
    gz = control.sample_system(G, T, "zoh")
    cz = control.sample_system(comp.tf, T, "tustin")
    a, b = np.asarray(gz.num[0][0], float), np.asarray(gz.den[0][0], float)
    c, d = np.asarray(cz.num[0][0], float), np.asarray(cz.den[0][0], float)
    a, c = np.concatenate([np.zeros(len(b) - len(a)), a]) / b[0], np.concatenate([np.zeros(len(d) - len(c)), c]) / d[0]
    b, d = b / b[0], d / d[0]
    n = len(got["t"])
    y, u, e = np.zeros(n + 1), np.zeros(n + 1), np.zeros(n + 1)
    for k in range(n):
        y[k] = sum(a[i] * u[k - i] for i in range(1, len(a)) if k - i >= 0) - sum(b[i] * y[k - i] for i in range(1, len(b)) if k - i >= 0)
        e[k] = 1.0 - y[k]
        u[k] = sum(c[i] * e[k - i] for i in range(len(c)) if k - i >= 0) - sum(d[i] * u[k - i] for i in range(1, len(d)) if k - i >= 0)
    assert np.allclose(got["y"], y[:n], rtol=1e-7, atol=1e-9)
    assert got["stable"] == bool(got["radius"] < 1)


# =========================================================================== the grid


def compensators(plant: dict[str, Any]) -> list[tuple[str, dict[str, Any]]]:
    """Compensators for ``plant``: the start and its variants, then the other shapes."""
    start = Compensator.from_json(plant["studio"]["compensator"])
    k = start.gain
    poles = np.roots(plant["den"])
    scale = float(max(1.0, *np.abs(poles)))
    out: list[tuple[str, Compensator]] = [("start", start)]
    out += [(f"start x{f}", Compensator(k * f, start.zeros, start.poles)) for f in (0.1, 0.5, 2.0, 10.0, -1.0)]
    out.append(("K = 0", Compensator(0.0, start.zeros, start.poles)))
    out.append(("zero at origin", Compensator(k, (0j, start.zeros[0]), start.poles)))
    real = [p for p in poles if abs(p.imag) < 1e-12]
    if real:
        out.append(("zero on a plant pole", Compensator(k, (complex(real[0].real, 0), start.zeros[1]), start.poles)))
    f = 20.0 * scale
    out.append(("filtered PID", Compensator(k * f, start.zeros, (0j, complex(-f, 0)))))
    out.append(("lead", Compensator(k * 10, (complex(-0.5 * scale, 0),), (complex(-5 * scale, 0),))))
    out.append(("lag", Compensator(k, (complex(-0.1 * scale, 0),), (complex(-0.01 * scale, 0),))))
    out.append(("lead-lag", Compensator(k * 10, (complex(-0.5 * scale, 0), complex(-0.1 * scale, 0)),
                                        (complex(-5 * scale, 0), complex(-0.01 * scale, 0)))))
    out.append(("zero pair", Compensator(k, (complex(-scale, 0.7 * scale),), (0j,))))
    out.append(("six roots", Compensator(k * 30, (complex(-scale, 0.5 * scale), complex(-0.3 * scale, 0)),
                                         (0j, complex(-8 * scale, 3 * scale), complex(-12 * scale, 0)))))
    return [(name, c.to_json()) for name, c in out]


def grid(plant: dict[str, Any]) -> list[tuple[str, dict[str, Any]]]:
    T = plant["defaults"]["sample_time"]
    out = [(name, _state(plant, compensator=c)) for name, c in compensators(plant)]
    out.append(("T x 2", _state(plant, sample_time=2 * T)))
    out.append(("T / 2, lead", _state(plant, sample_time=T / 2, compensator=compensators(plant)[-4][1])))
    out.append(("no bounds", _state(plant, requirements={**plant["studio"]["requirements"], "pm_min_deg": None,
                                                         "wc_min": None, "wc_max": None})))
    return out


def _same(a: Any, b: Any, rtol: float, atol: float = 1e-9) -> bool:
    if a is None or b is None:
        return a is b
    a, b = float(a), float(b)
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    if math.isinf(a) or math.isinf(b):
        return a == b
    return math.isclose(a, b, rel_tol=rtol, abs_tol=atol)


def _poles_match(js: list[list[float]], py: list[list[float]], rtol: float) -> str | None:
    finite_js = [complex(*p) for p in js if all(map(math.isfinite, p))]
    finite_py = [complex(*p) for p in py if all(map(math.isfinite, p))]
    if len(finite_js) != len(finite_py):
        return f"{len(finite_js)} finite poles in JS, {len(finite_py)} in Python"
    free = list(finite_js)
    for p in finite_py:
        hits = [i for i, z in enumerate(free) if abs(z - p) <= rtol * max(1.0, abs(p))]
        if not hits:
            return f"Python pole {p} has no JS match in {free}"
        free.pop(hits[0])
    return None


def compare(js: dict[str, Any], py: dict[str, Any]) -> list[str]:
    problems = []
    for key in ("closed_loop_poles", "hidden_poles"):
        why = _poles_match(js[key], py[key], POLE_RTOL)
        if why:
            problems.append(f"{key}: {why}")
    for key in ("overshoot_pct", "settling_time", "steady_state_error", "final_value"):
        if not _same(js[key], py[key], METRIC_RTOL, 1e-6):
            problems.append(f"{key}: JS {js[key]} vs Python {py[key]}")
    for key in ("stable", "io_stable", "poles_in_region"):
        if js[key] != py[key]:
            problems.append(f"{key}: JS {js[key]} vs Python {py[key]}")
    if (js["margins"] is None) != (py["margins"] is None):
        problems.append(f"margins: JS {js['margins']} vs Python {py['margins']}")
    elif js["margins"] is not None:
        for key in ("gm_upper", "gm_lower", "pm_deg", "wgc"):
            if not _same(js["margins"][key], py["margins"][key], 1e-5, 1e-7):
                problems.append(f"margins.{key}: JS {js['margins'][key]} vs Python {py['margins'][key]}")
        if js["nyquist"]["Z"] != py["nyquist"]["Z"] and not py["nyquist"].get("through_minus_one"):
            problems.append(f"nyquist Z: JS {js['nyquist']} vs Python {py['nyquist']}")
    s, ps = js["sampled"], py["sampled"]
    if s["method"] != ps["method"] or s["stable"] != ps["stable"] or not _same(s["radius"], ps["radius"], 1e-6):
        problems.append(f"sampled: JS {s['method']} {s['stable']} |z| {s['radius']} vs Python {ps['method']} {ps['stable']} |z| {ps['radius']}")
    elif s["stable"]:
        ys, yp = np.asarray(s["y"], float), np.asarray(ps["y"], float)
        if ys.shape != yp.shape or not np.allclose(ys, yp, rtol=1e-6, atol=1e-8):
            problems.append("sampled step response differs")
    holds = {c["name"]: c["holds"] for c in js["checks"]}
    if holds != py["checks"]:
        problems.append(f"checks: JS {holds} vs Python {py['checks']}")
    return problems


def test_compare_catches_each_kind_of_difference() -> None:
    plant = studio.studio_plants()[-1]
    py = studio.reference(plant, _state(plant))
    js = json.loads(json.dumps({**py, "checks": [{"name": k, "holds": v} for k, v in py["checks"].items()]}))
    js["sampled"]["y"] = py["sampled"]["y"]
    assert compare(js, py) == []
    bad = json.loads(json.dumps(js))
    bad["margins"]["gm_lower"] = 0.0 if py["margins"]["gm_lower"] else 0.5
    assert any("gm_lower" in p for p in compare(bad, py))
    bad = json.loads(json.dumps(js))
    bad["closed_loop_poles"][0][0] *= 1 + 1e-5
    assert any("closed_loop_poles" in p for p in compare(bad, py))
    bad = json.loads(json.dumps(js))
    bad["checks"][0]["holds"] = not bad["checks"][0]["holds"]
    assert any("checks" in p for p in compare(bad, py))


# =========================================================================== the browser harness

HARNESS = """<!doctype html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<link rel="icon" href="data:,"><title>Design studio (test harness)</title>
<style>body{margin:8px;font-family:system-ui,sans-serif}</style></head>
<body><main><h1>Design studio</h1>
<div id="st"><script type="application/json">__STATE__</script></div></main>
<script type="module">
import * as studio from "./studio.js";
const el = document.getElementById("st");
window.harness = { studio, el, cleanup: studio.mountStudioStatic(el) };
</script></body></html>
"""

COMPUTE_JS = """([plant, states]) => states.map((s) => {
  try {
    const r = window.harness.studio.studioCompute(plant, s);
    return { closed_loop_poles: r.closed_loop_poles, hidden_poles: r.hidden_poles,
      overshoot_pct: r.overshoot_pct, settling_time: r.settling_time, steady_state_error: r.steady_state_error,
      final_value: r.final_value, stable: r.stable, io_stable: r.io_stable, poles_in_region: r.poles_in_region,
      margins: r.margins, nyquist: r.nyquist && { P: r.nyquist.P, N: r.nyquist.N, Z: r.nyquist.Z },
      sampled: { method: r.sampled.method, stable: r.sampled.stable, radius: r.sampled.radius, y: r.sampled.y },
      checks: r.checks.map((c) => ({ name: c.name, holds: c.holds })) };
  } catch (err) { return { error: String(err && err.stack || err) }; }
})"""




@pytest.fixture(scope="module")
def harness_url(tmp_path_factory: pytest.TempPathFactory):
    site = tmp_path_factory.mktemp("studio_web")
    (site / "studio.js").write_text(studio.bundle(), encoding="utf-8")
    state = json.dumps(studio.studio_state(), allow_nan=False).replace("</", "<\\/")
    (site / "index.html").write_text(HARNESS.replace("__STATE__", state), encoding="utf-8")
    with serve_directory(site, name="studio-web-http") as base_url:
        yield base_url + "index.html"


@pytest.fixture()
def open_page(chromium: Any, harness_url: str):
    """``open_page(width, touch=False)``: a fresh page on the harness; page errors fail the test."""
    with browser_pages(chromium, TIMEOUT_MS) as pages:
        yield lambda width=1280, height=900, touch=False: pages.open(
            harness_url, width=width, height=height, touch=touch, scale=2 if touch else 1,
            ready="window.harness && window.harness.el.coursekitStudio && window.harness.el.coursekitStudio.result()")


def _api(page: Any, expr: str) -> Any:
    return page.evaluate(f"(() => {{ const api = window.harness.el.coursekitStudio; return {expr}; }})()")


def _settle(page: Any) -> None:
    page.evaluate("() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)))")


def _wait_gain(page: Any, condition: str) -> None:
    page.wait_for_function(f"(() => {{ const g = window.harness.el.coursekitStudio.result().gain; return {condition}; }})()")


# =========================================================================== browser tests


@pytest.mark.browser
@pytest.mark.parametrize("plant", studio.studio_plants(), ids=lambda p: p["id"])
def test_javascript_agrees_with_python_on_the_grid(open_page: Any, plant: dict[str, Any]) -> None:
    page = open_page()
    cases = grid(plant)
    results = page.evaluate(COMPUTE_JS, [plant, [s for _, s in cases]])
    failures = []
    for (name, state), js in zip(cases, results):
        if "error" in js:
            failures.append(f"{name}: studioCompute threw {js['error']}")
            continue
        problems = compare(js, studio.reference(plant, state))
        if problems:
            failures.append(f"{name}: " + "; ".join(problems))
    assert not failures, f"{len(failures)} of {len(cases)} states differ:\n" + "\n".join(failures)


@pytest.mark.browser
def test_bad_input_is_reported_in_the_page_and_the_studio_keeps_working(open_page: Any) -> None:
    page = open_page()
    gain0 = _api(page, "api.result().gain")
    box = page.locator("input[id$='-gain']")
    box.fill("1e400")
    page.wait_for_function("document.querySelector('.cks-msg').textContent.includes('not a finite number')")
    assert _api(page, "api.result().gain") == gain0
    box.fill("2,5")                                   # a decimal comma is a number
    _wait_gain(page, "g === 2.5")
    ts = page.locator("input[id$='-sample_time']")
    ts.fill("0")
    page.wait_for_function("document.querySelector('.cks-msg').textContent.includes('Sample time')")
    ts.fill("0,01")
    page.wait_for_function("window.harness.el.coursekitStudio.state().sample_time === 0.01")
    # two more zeros on a PID make the loop improper: the page says so and keeps the last design
    page.get_by_role("button", name="Add a real zero").click()
    page.get_by_role("button", name="Add a real zero").click()
    page.wait_for_function("document.querySelector('.cks-msg').textContent.includes('improper')")
    page.get_by_role("button", name="Remove the selected root").click()
    page.get_by_role("button", name="Add a real pole").click()
    page.wait_for_function("document.querySelector('.cks-msg').textContent === ''")
    # a pole typed onto a zero: the flag names the cancellation
    z = _api(page, "api.state().compensator.zeros[0]")
    page.locator("input[id$='-root_re']").fill(repr(z[0]))
    page.wait_for_function("[...document.querySelectorAll('.cks-flags li')].some((li) => li.textContent.includes('cancel'))")
    assert _api(page, "api.result().checks.length") >= 6


@pytest.mark.browser
def test_dragging_a_zero_a_closed_loop_pole_and_the_bode_magnitude(open_page: Any) -> None:
    page = open_page()
    fr = _api(page, "(() => { const f = api.frames().locus; return {handles: f.handles, L: f.L, T: f.T}; })()")
    zero = next(h for h in fr["handles"] if h["kind"] == "zero" and h["upper"])
    start = _api(page, f"api.toClient('locus', {zero['x']}, {zero['y']})")
    before = _api(page, "api.state().compensator.zeros")
    page.mouse.move(start["x"], start["y"])
    page.mouse.down()
    page.mouse.move(start["x"] - 30, start["y"], steps=5)
    page.mouse.up()
    page.wait_for_function(f"JSON.stringify(window.harness.el.coursekitStudio.state().compensator.zeros) !== {json.dumps(json.dumps(before))}")
    after = _api(page, "api.state().compensator.zeros")
    moved = [i for i, (a, b) in enumerate(zip(after, before)) if a != b]
    assert len(moved) == 1 and after[moved[0]][0] < before[moved[0]][0]   # dragged to the left
    assert _api(page, "api.selected() !== null")
    # the Bode magnitude dragged up by 40 px: the gain grows by the factor the frame gives
    g0 = _api(page, "api.result().gain")
    bf = _api(page, "(() => { const f = api.frames().bode; return {x: f.mag.x0 + 0.5 * (f.mag.x1 - f.mag.x0), y: f.mag.y0 + 0.5 * (f.mag.y1 - f.mag.y0)}; })()")
    p = _api(page, f"api.toClient('bode', {bf['x']}, {bf['y']})")
    page.mouse.move(p["x"], p["y"])
    page.mouse.down()
    page.mouse.move(p["x"], p["y"] - 40, steps=4)
    page.mouse.up()
    _wait_gain(page, f"Math.abs(g) > {abs(g0)} * 1.01")
    assert _api(page, f"Math.sign(api.result().gain) === Math.sign({g0})")


@pytest.mark.browser
@pytest.mark.parametrize("width", [1280, 390])
def test_layout_at_desktop_and_phone_widths(open_page: Any, width: int) -> None:
    page = open_page(width=width, height=900, touch=width < 600)
    _settle(page)
    over = page.evaluate("""() => { const W = document.documentElement.clientWidth; const bad = [];
      for (const e of document.querySelectorAll('.cks *')) { const r = e.getBoundingClientRect();
        if (r.width && (r.right > W + 1 || r.left < -1)) bad.push(e.tagName + '.' + e.className + ' ' + r.left + '-' + r.right); }
      return bad; }""")
    assert not over, over[:10]
    small = page.evaluate("() => [...document.querySelectorAll('.cks button')].filter((b) => b.getBoundingClientRect().height < 44).map((b) => b.textContent)")
    assert not small, small
    cut = page.evaluate("() => [...document.querySelectorAll('.cks input[type=text]')].filter((e) => e.scrollWidth > e.clientWidth + 1).map((e) => e.value)")
    assert not cut, f"number boxes too narrow for their numbers: {cut}"
    boxes = page.evaluate("() => [...document.querySelectorAll('.cks canvas')].map((c) => { const r = c.getBoundingClientRect(); return [r.left, r.top, r.right, r.bottom]; })")
    assert len(boxes) == 4
    for i, a in enumerate(boxes):
        for b in boxes[i + 1:]:
            assert min(a[2], b[2]) <= max(a[0], b[0]) or min(a[3], b[3]) <= max(a[1], b[1]), (a, b)
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SCREENSHOTS / f"studio-{width}.png"), full_page=True)


# =========================================================================== the chapters' studios


def _stored_state(notebook: str, call: str) -> dict[str, Any]:
    """The JSON of the studio embed a chapter's cell stores (the cell whose source is ``call``)."""
    import re

    cells = json.loads((ROOT / "notebooks" / notebook).read_text(encoding="utf-8"))["cells"]
    cell = next(c for c in cells if c["cell_type"] == "code" and "".join(c["source"]).strip() == call)
    html = "".join(cell["outputs"][0]["data"]["text/html"])
    text = re.search(r'<script type="application/json">(.*?)</script>', html, re.S).group(1)
    return json.loads(text)


def test_chapter_10_s_studio_holds_its_redesign_and_shows_its_margins() -> None:
    from coursekit.studies import balancing as bl

    design, _check = bl.rootlocus_design()
    redesign = Compensator.from_filtered_pid(design.pid)
    stored = _stored_state("10_balancing.ipynb", 'design_studio("robot-corrected", controller=REDESIGN)')
    assert stored["plant_id"] == "robot-corrected"
    got = Compensator.from_json(stored["compensator"])
    assert got.gain == pytest.approx(redesign.gain, rel=1e-9)
    assert np.allclose(sorted(np.real(got.zeros + got.poles)), sorted(np.real(redesign.zeros + redesign.poles)), rtol=1e-9)
    seen = studio.reference(*studio.state_of(studio.studio_state("robot-corrected", controller=redesign)))
    table = bl.margins("root-locus redesign", None)          # the chapter's margins table
    assert seen["margins"]["gm_lower"] == pytest.approx(table.lower_gain_margin, rel=1e-6)
    assert seen["margins"]["pm_deg"] == pytest.approx(table.phase_margin, rel=1e-6)
    assert seen["margins"]["wgc"] == pytest.approx(table.crossover, rel=1e-6)
    assert math.isinf(seen["margins"]["gm_upper"]) == math.isinf(table.upper_gain_margin)
    count = bl.nyquist_count("root-locus redesign")
    assert (seen["nyquist"]["P"], seen["nyquist"]["N"]) == (count.open_loop_unstable, count.encirclements)


def test_chapter_12_s_studio_holds_the_placed_lead_lag_and_the_report_s_limit() -> None:
    from coursekit.design.stability import ultimate_gain
    from coursekit.design.leadlag import LeadLag
    from coursekit.studies.propeller_tuning import REPORT_LEAD_LAG

    stored = _stored_state("12_propeller_tuning.ipynb", 'design_studio("propeller-printed", controller=PLACED)')
    assert stored["plant_id"] == "propeller-printed"
    G = control.tf(*[plant_by_id(stored["plants"], "propeller-printed")[k] for k in ("num", "den")])
    placed = Compensator.from_json(stored["compensator"])
    seen = studio.reference(*studio.state_of(studio.studio_state("propeller-printed", controller=placed)))
    cl = control.feedback(placed.tf * G, 1).poles()
    assert _poles_match(seen["closed_loop_poles"], [[z.real, z.imag] for z in cl], 1e-6) is None
    printed = studio.reference(*studio.state_of(studio.studio_state(
        "propeller-printed", controller=Compensator.from_lead_lag(REPORT_LEAD_LAG))))
    shape = LeadLag(1.0, REPORT_LEAD_LAG.zeros, REPORT_LEAD_LAG.poles).transfer_function() * G
    k_max = ultimate_gain(shape).k_cr
    assert printed["margins"]["gm_lower"] * REPORT_LEAD_LAG.gain == pytest.approx(k_max, rel=1e-6)
    assert printed["nyquist"]["Z"] == int(np.sum(control.feedback(Compensator.from_lead_lag(REPORT_LEAD_LAG).tf * G, 1).poles().real > 0)) == 2


# =========================================================================== the widget and the embed


def test_the_widget_s_controller_round_trips_and_bad_values_name_their_field() -> None:
    from coursekit.views.studio_widget import DesignStudio

    w = DesignStudio("robot-corrected")
    start = Compensator.from_json(w.plant["studio"]["compensator"])
    assert Compensator.from_json(w.compensator) == start
    state = json.loads(json.dumps(w.get_state()))                 # what the page receives
    assert state["compensator"] == start.to_json() and state["plant_id"] == "robot-corrected"
    lead = control.tf([30.0, 90.0], [1.0, 40.0])                    # 30 (s + 3)/(s + 40)
    w.set_controller(lead)
    c = w.controller()
    assert np.allclose(c.num[0][0], lead.num[0][0]) and np.allclose(c.den[0][0], lead.den[0][0])
    assert w.reference()["gain"] == pytest.approx(30.0)
    with pytest.raises(ValueError, match="gain"):
        w.compensator = {"gain": float("inf"), "zeros": [], "poles": []}
    with pytest.raises(ValueError, match="sample_time"):
        w.sample_time = 0.0
    with pytest.raises(ValueError, match="wc_min"):
        w.requirements = {**w.requirements, "wc_min": 50.0, "wc_max": 5.0}
    with pytest.raises(ValueError, match="controller"):
        w.set_controller("PID")
    w.reset()
    assert Compensator.from_json(w.compensator) == start


def test_the_static_embed_carries_the_state_and_imports_the_shipped_module(tmp_path: Path) -> None:
    from coursekit import sphinx_offline
    from coursekit.views import studio_widget

    html = studio_widget.studio_html("propeller-printed")
    assert 'class="ck-studio"' in html and "../_static/coursekit-studio.js" in html
    assert (sphinx_offline.STUDIO_STATIC, sphinx_offline.STUDIO_JS) in sphinx_offline.BUNDLES
    assert studio_widget.STATIC_URL == "../_static/" + sphinx_offline.STUDIO_STATIC
    written = sphinx_offline.copy_bundles(tmp_path)
    assert (tmp_path / "coursekit-studio.js").read_text(encoding="utf-8") == studio.bundle()
    assert tmp_path / "coursekit-studio.js" in written
    assert repr(studio_widget.design_studio("robot-published")).startswith("design studio on robot-published")


@pytest.mark.browser
def test_book_pages_mount_every_studio(chromium: Any, built_book: Any) -> None:
    """The built chapters 10 and 12: every ``div.ck-studio`` mounts from the shipped module, at 1280 and 390 px."""
    html_dir = built_book.html_dir
    assert (html_dir / "_static" / "coursekit-studio.js").is_file()
    with serve_directory(html_dir, name="book-http-studio") as base, browser_pages(chromium, TIMEOUT_MS) as pages:
        for rel in ("notebooks/10_balancing.html", "notebooks/12_propeller_tuning.html"):
            for width, touch in ((1280, False), (390, True)):
                scripts: list[str] = []
                page = pages.open(base + rel, width=width, touch=touch, console=False, scripts=scripts)
                n = page.locator("div.ck-studio").count()
                assert n == 1, rel
                page.wait_for_function("() => document.querySelector('div.ck-studio[data-ck-mounted]')"
                                       " && !document.querySelector('.ck-studio-fallback')"
                                       " && document.querySelector('div.ck-studio').coursekitStudio?.result()")
                assert pages.errors == [], pages.errors
                assert sum(u.endswith("/_static/coursekit-studio.js") for u in scripts) == 1
                wide = page.evaluate("() => { const W = document.documentElement.clientWidth;"
                                     " return [...document.querySelectorAll('.cks *')].filter((e) => e.getBoundingClientRect().right > W + 1).length; }")
                assert wide == 0, (rel, width)
                el = page.locator("div.ck-studio").first
                el.scroll_into_view_if_needed()
                SCREENSHOTS.mkdir(parents=True, exist_ok=True)
                screenshot_element(el, SCREENSHOTS / f"studio-{rel.split('/')[1][:2]}-book-{width}.png")


_PIXEL = """([panel, x, y]) => { const c = window.harness.el.coursekitStudio.canvases[panel];
  const d = window.devicePixelRatio || 1, p = c.getContext('2d').getImageData(Math.round(x * d), Math.round(y * d), 1, 1).data;
  return [p[0], p[1], p[2]]; }"""


@pytest.mark.browser
def test_the_requirements_are_drawn_in_the_nyquist_and_step_views(open_page: Any) -> None:
    """The phase-margin requirement's arc on the unit circle, and the step's overshoot ceiling, are
    on the canvases where the frames say, and go when the bound is taken away."""
    page = open_page()
    pm = _api(page, "api.state().requirements.pm_min_deg")
    a = math.pi - math.radians(pm) / 2                      # half-way along the arc, off -1
    xy = _api(page, f"api.frames().nyquist.toPx([{math.cos(a)}, {math.sin(a)}])")
    r, g, b = page.evaluate(_PIXEL, ["nyquist", xy[0], xy[1]])
    assert r > g + 10 and r > b + 10, (r, g, b)                # the requirement's red (its arc and wedge)
    box = page.locator("input[id$='-pm_min_deg']")
    box.fill("")                                              # no phase-margin bound
    page.wait_for_function("window.harness.el.coursekitStudio.state().requirements.pm_min_deg === null")
    _settle(page)
    page.wait_for_function("!window.harness.el.coursekitStudio.result().checks.some((c) => c.name === 'phase margin')")
    xy = _api(page, f"api.frames().nyquist.toPx([{math.cos(a)}, {math.sin(a)}])")
    r, g, b = page.evaluate(_PIXEL, ["nyquist", xy[0], xy[1]])
    assert abs(r - g) <= 10 and abs(r - b) <= 10, (r, g, b)     # no red there without the bound
    f = _api(page, "(() => { const f = api.frames().step; return {x: (f.L + f.w - f.R) / 2, y: f.ceiling_y - 4, T: f.T}; })()")
    if f["y"] > f["T"] + 2:                                   # just above the ceiling: outside the envelope
        r, g, b = page.evaluate(_PIXEL, ["step", f["x"], f["y"]])
        assert r > g and r > b, (r, g, b)
