"""The browser root-locus explorer (``coursekit.views.explorer_web``): its plant data, its Python
reference, and the JavaScript module itself in headless Chromium.

Python side (no browser): every plant dict carries the model's own transfer function and the
exact starting design; :func:`~coursekit.views.explorer_web.reference` is
:func:`coursekit.design.explorer.update` plus the sampled loop of :mod:`coursekit.sim`, and
refuses bad input with a :class:`ValueError` naming the parameter.

Browser side (``@pytest.mark.browser``): a standalone harness page in ``tmp_path`` (the
module as every host loads it, :func:`~coursekit.views.explorer_web.bundle`, the plant JSON and axe-core, served by a loopback HTTP server; no book build) and

* **agreement**: for each plant version, a grid of at least 100 positions (PD zero, PI zero,
  gain, sample time; a zero on each plant pole, zeros at the origin, a zero below the design
  pole and, on the propeller, the design pole on a plant pole; negative gains and ``K = 0``):
  ``compute()`` in the page against ``reference()`` in Python. Closed-loop and hidden poles
  match as sets to 1e-6 (relative, floor 1), metrics to 1e-3 (relative; NaN and infinity
  must match; a closed-loop pole at infinity, where the characteristic polynomial loses its
  leading coefficient, must match too), the stability verdicts (continuous and sampled) are equal, nothing throws;
* **bad input**: ``abc`` typed as a zero, a sample time of 0, a gain of 0 each show a clear
  message in the page, and the explorer still updates afterwards; Python setting a bad trait
  does not break it either;
* **dragging**: a zero dragged with the mouse (1280 px) and with touch (390 px, the panels
  stacked, nothing overlapping, nothing wider than the screen), a closed-loop pole dragged
  along its branch sets the gain; screenshots in ``_build/screenshots/explorer_*.png``;
* **accessibility**: axe-core reports no serious or critical violation, at both widths;
* **issue 24, item 5**: a refused value ('1e400', a sample time longer than the response or
  <= 0, an empty box) is named with its allowed range next to its field and never reaches the
  model; a decimal comma is accepted in every field; markers on one another (the robot's PI
  zero, hidden closed-loop pole, open-loop pole and plant zero at s = 0) are nested rings of
  different sizes with a legend note, the design-pole star is drawn above the closed-loop
  squares (and is black on the canvas), the PD and PI labels overlap no marker (bounding boxes
  in the page); at 390 px buttons are >= 40 px tall and slider thumbs >= 24 px (measured in the
  range inputs' shadow tree through CDP); a response that returns to 0 gets no overshoot
  percentage but a sentence and its peak.

Needs Chromium at ``/usr/bin/chromium`` and the ``playwright`` package; without them the
browser tests are skipped, except when the ``CI`` environment variable is set (a failure).

This file is over 500 lines because it holds the Python and the browser tests of one module,
with the grid, the comparison and the harness page they share.
"""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from conftest import browser_pages, serve_directory, missing_browser as _missing  # tests/conftest.py
from coursekit.design import explorer
from coursekit.numerics import siso_polynomials
from coursekit.sim.poles import loop_poles
from coursekit.views import explorer_web as ew

ROOT = Path(__file__).resolve().parent.parent
SCREENSHOTS = ROOT / "_build" / "screenshots"
AXE = ROOT / "node_modules" / "axe-core" / "axe.min.js"
TIMEOUT_MS = 120_000   # a deadline for each condition waited for, generous for a busy machine
POLE_RTOL, METRIC_RTOL = 1e-6, 1e-3
METRICS = ("overshoot_pct", "settling_time", "steady_state_error", "final_value", "zeta_min",
           "sigma_max")
VERDICTS = ("stable", "io_stable", "poles_in_region")
PLANT_KEYS = {"id", "plant", "label", "title", "num", "den", "defaults", "ranges", "source"}


def _defaults(plant: dict[str, Any]) -> dict[str, float]:
    return {k: plant["defaults"][k] for k in ew.PARAMS}


# =========================================================================== Python side


@pytest.mark.parametrize("model", explorer.models(), ids=repr)
def test_plant_data_has_the_model_s_transfer_function_and_exact_defaults(model: Any) -> None:
    d = ew.plant_data(model)
    assert set(d) == PLANT_KEYS
    num, den = siso_polynomials(model.tf)
    assert d["num"] == [float(c) for c in num] and d["den"] == [float(c) for c in den]
    start = explorer.default_ranges(model)
    for name in ("pd_zero", "pi_zero", "gain", "overshoot_pct", "settling_time"):
        assert d["defaults"][name] == getattr(start, name).value  # exact, not on a slider step
        r = d["ranges"][name]
        assert r["min"] <= d["defaults"][name] <= r["max"] and r["step"] > 0
    assert d["defaults"]["sample_time"] == model.sample_time
    assert d["defaults"]["t_final"] == start.t_final
    r = d["ranges"]["sample_time"]
    assert 0 < r["min"] < d["defaults"]["sample_time"] < r["max"] <= d["defaults"]["t_final"]
    assert len(d["label"]) <= 24, "the label must fit on a button"
    json.dumps(d, allow_nan=False)  # plain JSON, no NaN


def test_plants_data_lists_every_model_once() -> None:
    data = ew.plants_data()
    assert [p["id"] for p in data] == [f"{m.plant.key}-{m.version}" for m in explorer.models()]
    assert len({p["id"] for p in data}) == len(data) >= 3
    state = ew.static_state()
    assert state["plant_id"] == data[0]["id"] and state["message"] == ""
    assert {k: state[k] for k in ew.PARAMS} == _defaults(data[0])
    with pytest.raises(ValueError, match="plant_id"):
        ew.static_state("no-such-plant")


@pytest.mark.parametrize("plant", ew.plants_data(), ids=lambda p: p["id"])
def test_reference_is_the_python_update(plant: dict[str, Any]) -> None:
    model = next(m for m in explorer.models() if f"{m.plant.key}-{m.version}" == plant["id"])
    params = {**_defaults(plant), "pd_zero": plant["defaults"]["pd_zero"] * 1.1, "gain": -0.7}
    ref = ew.reference(plant, params)
    st = explorer.update(model, params["pd_zero"], params["pi_zero"], params["gain"],
                         params["overshoot_pct"], params["settling_time"],
                         t_final=plant["defaults"]["t_final"])
    got = np.array([complex(*p) for p in ref["closed_loop_poles"]])
    np.testing.assert_allclose(np.sort_complex(got), np.sort_complex(st.closed_loop_poles), rtol=1e-12)
    for key, value in (("overshoot_pct", st.overshoot_pct_measured),
                       ("settling_time", st.settling_time_measured),
                       ("steady_state_error", st.steady_state_error), ("final_value", st.final_value),
                       ("angle_deficiency_deg", st.angle_deficiency_deg)):
        assert _same(ref[key], value, 1e-12), key
    assert (ref["stable"], ref["io_stable"]) == (st.stable, st.io_stable)
    assert ref["locus"]["gains"][1] < 0 and len(ref["locus"]["branches"]) == st.locus.shape[1]
    radius = float(loop_poles(model.tf, st.pid_gains, params["sample_time"]).radius[0])
    assert ref["sampled"]["radius"] == pytest.approx(radius, rel=1e-12)
    assert ref["sampled"]["stable"] == (radius < 1.0)
    assert ref["sampled"]["t"][1] == pytest.approx(params["sample_time"])


@pytest.mark.parametrize(("change", "name"), [
    ({"pd_zero": "abc"}, "pd_zero"), ({"pi_zero": math.nan}, "pi_zero"),
    ({"gain": math.inf}, "gain"), ({"sample_time": 0.0}, "sample_time"),
    ({"sample_time": -0.01}, "sample_time"), ({"sample_time": 100.0}, "sample_time"),
    ({"overshoot_pct": 150.0}, "overshoot_pct"), ({"settling_time": 0.0}, "settling_time"),
])
def test_reference_refuses_bad_input_naming_the_parameter(change: dict[str, Any], name: str) -> None:
    plant = ew.plants_data()[0]
    with pytest.raises(ValueError, match=name):
        ew.reference(plant, {**_defaults(plant), **change})


def test_reference_refuses_a_missing_parameter() -> None:
    plant = ew.plants_data()[0]
    params = _defaults(plant)
    del params["gain"]
    with pytest.raises(ValueError, match="gain"):
        ew.reference(plant, params)


def test_the_module_holds_no_published_number() -> None:
    js = ew.bundle()   # every module of the explorer
    for plant in ew.plants_data():
        for value in [*plant["num"], *plant["den"], *plant["defaults"].values()]:
            text = repr(float(value)).rstrip("0").rstrip(".")
            if len(text.replace("-", "").replace(".", "").lstrip("0")) >= 3:
                assert text not in js, f"{text} (from {plant['id']}) is typed in the explorer's modules"


# =========================================================================== the grid


def grid(plant: dict[str, Any], n_random: int = 104, seed: int = 13) -> list[dict[str, float]]:
    """At least 100 positions on ``plant``: the degenerate ones first, then seeded random ones."""
    d = _defaults(plant)
    poles = np.roots(plant["den"])
    pole = complex(explorer.specs.design_pole(d["overshoot_pct"], d["settling_time"]))
    positions: list[dict[str, float]] = []

    def add(**kw: float) -> None:
        positions.append({**d, **kw})

    add()
    for p in poles:
        if abs(p.imag) < 1e-12:  # a zero exactly on a real plant pole
            add(pd_zero=-float(p.real))
            add(pi_zero=-float(p.real))
            add(pd_zero=-float(p.real), gain=-d["gain"])
        else:  # complex plant poles: the design pole on one of them
            zeta = -p.real / abs(p)
            os_ = 100.0 * math.exp(-zeta * math.pi / math.sqrt(1.0 - zeta * zeta))
            add(overshoot_pct=os_, settling_time=4.0 / -p.real)
    add(pi_zero=0.0)                         # a zero at the origin
    add(pd_zero=0.0)
    add(pd_zero=0.0, pi_zero=0.0)
    add(pd_zero=-pole.real)                  # a zero right below the design pole
    add(pi_zero=-pole.real, gain=2.0 * d["gain"])
    add(pd_zero=d["pi_zero"])                # the two zeros on one another
    add(gain=0.0)
    add(gain=0.0, pi_zero=0.0)
    add(gain=-d["gain"])
    for k in (1e-3, 0.3, 3.0, 30.0):
        add(gain=k * d["gain"])
    k_inf = -1.0 / plant["num"][0]           # the characteristic polynomial's leading coefficient
    if 1.0 + k_inf * plant["num"][0] == 0.0 and len(plant["num"]) == len(plant["den"]) - 1:
        add(gain=k_inf)                      # vanishes exactly: a closed-loop pole at infinity
    add(sample_time=2.0 * d["sample_time"])
    add(sample_time=0.5 * d["sample_time"], gain=-0.5 * d["gain"])
    rng = np.random.default_rng(seed)
    r = plant["ranges"]
    while len(positions) < 16 + n_random:
        add(pd_zero=float(rng.uniform(r["pd_zero"]["min"], r["pd_zero"]["max"])),
            pi_zero=float(rng.uniform(r["pi_zero"]["min"], r["pi_zero"]["max"])),
            gain=float(rng.choice([-1.0, 1.0, 1.0]) * rng.uniform(0.0, r["gain"]["max"])),
            sample_time=float(rng.uniform(r["sample_time"]["min"], r["sample_time"]["max"])))
    return positions


def test_the_grid_has_at_least_100_positions_with_the_degenerate_ones() -> None:
    for plant in ew.plants_data():
        g = grid(plant)
        assert len(g) >= 100
        assert any(p["gain"] == 0.0 for p in g) and any(p["gain"] < 0 for p in g)
        assert any(p["pi_zero"] == 0.0 for p in g)
        refs = [ew.reference(plant, p) for p in g[:8]]
        assert any(r["hidden_poles"] for r in refs), "a zero on a plant pole cancels it"


# =========================================================================== comparisons


def _same(a: Any, b: Any, rtol: float, atol: float = 1e-9) -> bool:
    if a is None or b is None:
        return a is b
    a, b = float(a), float(b)
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    if math.isinf(a) or math.isinf(b):
        return a == b
    return math.isclose(a, b, rel_tol=rtol, abs_tol=atol)


def _same_angle(a: Any, b: Any, rtol: float) -> bool:
    if _same(a, b, rtol):
        return True
    return abs(float(a) - float(b)) > 359.0 and _same(abs(float(a)), abs(float(b)), rtol)


def _poles_match(js: list[list[float]], py: list[list[float]], rtol: float) -> str | None:
    """None if ``js`` and ``py`` are the same set of points (tolerance ``rtol * max(1, |p|)``)."""
    if len(js) != len(py):
        return f"{len(js)} poles in JS, {len(py)} in Python"
    free = [complex(*p) for p in js]
    for p in (complex(*q) for q in py):
        if not math.isfinite(abs(p)):
            hits = [i for i, z in enumerate(free) if not math.isfinite(abs(z))]
        else:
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
    for key in METRICS:
        if not _same(js[key], py[key], METRIC_RTOL, 1e-6):
            problems.append(f"{key}: JS {js[key]} vs Python {py[key]}")
    if not _same_angle(js["angle_deficiency_deg"], py["angle_deficiency_deg"], METRIC_RTOL):
        problems.append(f"angle_deficiency_deg: JS {js['angle_deficiency_deg']} vs "
                        f"Python {py['angle_deficiency_deg']}")
    for key in VERDICTS:
        if js[key] != py[key]:
            problems.append(f"{key}: JS {js[key]} vs Python {py[key]}")
    if js["sampled_stable"] != py["sampled"]["stable"]:
        problems.append(f"sampled stable: JS {js['sampled_stable']} (|z| {js['radius']}) vs "
                        f"Python {py['sampled']['stable']} (|z| {py['sampled']['radius']})")
    if not _same(js["radius"], py["sampled"]["radius"], POLE_RTOL):
        problems.append(f"sampled radius: JS {js['radius']} vs Python {py['sampled']['radius']}")
    return problems


def test_compare_catches_each_kind_of_difference() -> None:
    plant = ew.plants_data()[-1]
    py = ew.reference(plant, _defaults(plant))
    js = {k: py[k] for k in ("closed_loop_poles", "hidden_poles", *METRICS, "angle_deficiency_deg",
                             *VERDICTS)}
    js.update(sampled_stable=py["sampled"]["stable"], radius=py["sampled"]["radius"])
    assert compare(js, py) == []
    shifted = [[re * (1 + 1e-5), im] for re, im in py["closed_loop_poles"]]
    assert any("closed_loop_poles" in p for p in compare({**js, "closed_loop_poles": shifted}, py))
    assert any("overshoot_pct" in p for p in compare({**js, "overshoot_pct": py["overshoot_pct"] * 1.002}, py))
    assert any("settling_time" in p for p in compare({**js, "settling_time": math.inf}, py))
    assert any("stable" in p for p in compare({**js, "stable": not py["stable"]}, py))
    assert any("sampled" in p for p in compare({**js, "sampled_stable": not py["sampled"]["stable"]}, py))
    assert compare({**js, "angle_deficiency_deg": -180.0}, {**py, "angle_deficiency_deg": 180.0}) == []


# =========================================================================== the browser harness

HARNESS = """<!doctype html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<link rel="icon" href="data:,">
<title>Root-locus explorer (test harness)</title>
<style>body{margin:8px;font-family:system-ui,sans-serif}</style></head>
<body><main><h1>Root-locus explorer</h1>
<div id="ex"><script type="application/json">__STATE__</script></div>
</main>
<script type="module">
import * as explorer from "./explorer.js";
const el = document.getElementById("ex");
const model = explorer.staticModel(JSON.parse(el.querySelector("script").textContent));
window.harness = { explorer, model, el, cleanup: explorer.mount(el, model) };
</script></body></html>
"""

#: What a page returns for one position (the fields compared, not the whole locus).
COMPUTE_JS = """([plant, positions]) => positions.map((p) => {
  try {
    const r = window.harness.explorer.compute(plant, p);
    return { closed_loop_poles: r.closed_loop_poles, hidden_poles: r.hidden_poles,
      overshoot_pct: r.overshoot_pct, settling_time: r.settling_time,
      steady_state_error: r.steady_state_error, final_value: r.final_value,
      zeta_min: r.zeta_min, sigma_max: r.sigma_max, angle_deficiency_deg: r.angle_deficiency_deg,
      stable: r.stable, io_stable: r.io_stable, poles_in_region: r.poles_in_region,
      sampled_stable: r.sampled.stable, radius: r.sampled.radius, n_gains: r.locus.gains.length };
  } catch (err) { return { error: String(err && err.stack || err) }; }
})"""




@pytest.fixture(scope="module")
def harness_url(tmp_path_factory: pytest.TempPathFactory):
    site = tmp_path_factory.mktemp("explorer_web")
    (site / "explorer.js").write_text(ew.bundle(), encoding="utf-8")  # the one module the hosts load
    if AXE.is_file():
        shutil.copy(AXE, site / "axe.min.js")
    state = json.dumps(ew.static_state()).replace("</", "<\\/")
    (site / "index.html").write_text(HARNESS.replace("__STATE__", state), encoding="utf-8")
    with serve_directory(site, name="explorer-web-http") as base_url:
        yield base_url + "index.html"


@pytest.fixture()
def open_page(chromium: Any, harness_url: str):
    """``open_page(width, touch=False)``: a fresh page on the harness; page errors fail the test."""
    with browser_pages(chromium, TIMEOUT_MS) as pages:
        yield lambda width=1280, height=900, touch=False: pages.open(
            harness_url, width=width, height=height, touch=touch, scale=2 if touch else 1,
            ready="window.harness && window.harness.el.coursekitExplorer.result()")


def _api(page: Any, expr: str) -> Any:
    return page.evaluate(f"(() => {{ const api = window.harness.el.coursekitExplorer; return {expr}; }})()")


def _settle(page: Any) -> None:
    """Wait for the explorer's pending animation frame (its update) to run."""
    page.evaluate("() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)))")


def _message(page: Any) -> str:
    return page.locator(".ckx-msg").inner_text()


# =========================================================================== browser tests


@pytest.mark.browser
@pytest.mark.parametrize("plant", ew.plants_data(), ids=lambda p: p["id"])
def test_javascript_agrees_with_python_on_the_grid(open_page: Any, plant: dict[str, Any]) -> None:
    page = open_page()
    positions = grid(plant)
    results = page.evaluate(COMPUTE_JS, [plant, positions])
    failures = []
    for pos, js in zip(positions, results):
        if "error" in js:
            failures.append(f"{pos}: compute threw {js['error']}")
            continue
        assert js["n_gains"] >= 100
        problems = compare(js, ew.reference(plant, pos))
        if problems:
            failures.append(f"{pos}: " + "; ".join(problems))
    assert not failures, f"{len(failures)} of {len(positions)} positions differ:\n" + "\n".join(failures[:20])


@pytest.mark.browser
def test_compute_throws_naming_the_parameter(open_page: Any) -> None:
    page = open_page()
    plant = ew.plants_data()[0]
    cases = [("pd_zero", "abc"), ("pi_zero", None), ("gain", "Infinity"), ("sample_time", 0.0),
             ("sample_time", -1.0), ("overshoot_pct", 0.0), ("settling_time", -1.0)]
    messages = page.evaluate("""([plant, base, cases]) => cases.map(([name, value]) => {
        const p = { ...base, [name]: value === "Infinity" ? Infinity : value };
        try { window.harness.explorer.compute(plant, p); return null; }
        catch (err) { return err.message; }
    })""", [plant, _defaults(plant), cases])
    for (name, _value), msg in zip(cases, messages):
        assert msg is not None and name in msg, (name, msg)
    ok = page.evaluate("([plant, base]) => window.harness.explorer.compute(plant, {...base, gain: 0}).flags",
                       [plant, _defaults(plant)])
    assert any("K = 0" in f for f in ok)


@pytest.mark.browser
def test_bad_input_shows_a_message_and_the_explorer_keeps_working(open_page: Any) -> None:
    page = open_page()
    pd_box = page.get_by_role("textbox", name="PD zero z_PD (zero at s = −z_PD)")
    before = _api(page, "api.params().pd_zero")
    pd_box.fill("abc")
    _settle(page)
    assert "is not a number" in _message(page) and "PD zero" in _message(page)
    assert pd_box.get_attribute("aria-invalid") == "true"
    assert _api(page, "api.params().pd_zero") == before
    gain_box = page.get_by_role("textbox", name="Gain K (= K_d)")
    gain_box.fill("2.5")
    _settle(page)
    assert _api(page, "api.result().gain") == 2.5, "the explorer still updates"
    pd_box.fill("4.75")
    _settle(page)
    assert _message(page) == "" and _api(page, "api.result().pd_zero") == 4.75

    t_box = page.get_by_role("textbox", name="Sample time T (s)")
    t_box.fill("0")
    _settle(page)
    assert "Sample time" in _message(page) and "positive" in _message(page)
    t_box.fill("0.01")
    _settle(page)
    assert _message(page) == "" and _api(page, "api.result().sampled.sample_time") == 0.01

    gain_box.fill("0")
    _settle(page)
    assert "K = 0" in _message(page) and _api(page, "api.result().gain") == 0
    gain_box.fill("1.5")
    _settle(page)
    assert _message(page) == "" and _api(page, "api.result().gain") == 1.5

    # Python (the model) setting a bad value: a message, then back to work
    page.evaluate("() => window.harness.model.set('sample_time', 0)")
    _settle(page)
    assert "sample_time must be positive" in _message(page)
    assert page.evaluate("() => window.harness.model.get('message')") == _message(page)
    page.evaluate("() => window.harness.model.set('sample_time', 0.02)")
    _settle(page)
    assert _message(page) == "" and _api(page, "api.result().sampled.sample_time") == 0.02


@pytest.mark.browser
def test_traits_follow_the_ui_and_the_ui_follows_the_traits(open_page: Any) -> None:
    page = open_page()
    plants = ew.plants_data()
    assert page.locator(".ckx-controls input[type=text]").first.input_value() == \
        repr(plants[0]["defaults"]["pd_zero"]), "the starting value is shown exactly"
    page.get_by_role("textbox", name="PI zero z_PI (zero at s = −z_PI)").press("ArrowUp")
    step = plants[0]["ranges"]["pi_zero"]["step"]
    assert page.evaluate("() => window.harness.model.get('pi_zero')") == \
        pytest.approx(plants[0]["defaults"]["pi_zero"] + step, abs=1e-12)
    page.evaluate("() => window.harness.model.set('gain', 2.25)")
    _settle(page)
    assert _api(page, "api.result().gain") == 2.25
    assert page.get_by_role("textbox", name="Gain K (= K_d)").input_value() == "2.25"
    other = plants[-1]
    page.get_by_role("button", name=other["label"]).click()
    _settle(page)
    assert page.evaluate("() => window.harness.model.get('plant_id')") == other["id"]
    assert _api(page, "api.params()") == {**_defaults(other)}
    assert page.get_by_role("button", name=other["label"]).get_attribute("aria-pressed") == "true"
    # the view contains every closed-loop pole (the propeller's complex pair included)
    inside = _api(page, "api.result().closed_loop_poles.every(([re, im]) => "
                        "re >= api.view().x0 && re <= api.view().x1 && Math.abs(im) <= api.view().y1)")
    assert inside
    # mountStatic on a second element, from its JSON
    n = page.evaluate("""(state) => { const el = document.createElement('div');
        const s = document.createElement('script'); s.type = 'application/json';
        s.textContent = JSON.stringify(state); el.append(s); document.body.append(el);
        const stop = window.harness.explorer.mountStatic(el);
        const ok = el.querySelectorAll('canvas').length; stop(); return [ok, el.querySelectorAll('canvas').length]; }""",
                      ew.static_state(other["id"]))
    assert n == [2, 0]


def _drag_zero_mouse(page: Any, name: str, dx: float) -> None:
    z = _api(page, f"api.toClient(-api.params().{name}, 0)")
    page.mouse.move(z["x"], z["y"])
    page.mouse.down()
    for i in range(1, 11):
        page.mouse.move(z["x"] + dx * i / 10, z["y"] + (3 if i % 2 else -3))
    page.mouse.up()
    _settle(page)


@pytest.mark.browser
def test_drag_zeros_and_a_pole_with_the_mouse(open_page: Any) -> None:
    page = open_page()
    p0 = _api(page, "api.params()")
    _drag_zero_mouse(page, "pd_zero", -40)
    p1 = _api(page, "api.params()")
    assert p1["pd_zero"] > p0["pd_zero"] + 0.1, "dragging the PD zero left raises z_PD"
    assert p1["pi_zero"] == p0["pi_zero"] and p1["gain"] == p0["gain"]
    assert _api(page, "api.result().pd_zero") == p1["pd_zero"]
    assert page.evaluate("() => window.harness.model.get('pd_zero')") == p1["pd_zero"]
    _drag_zero_mouse(page, "pi_zero", 25)
    assert _api(page, "api.params().pi_zero") < p0["pi_zero"]
    # a closed-loop pole dragged along its branch sets the gain
    pole = _api(page, "api.result().closed_loop_poles.filter(([re, im]) => im > 0.5)[0]")
    start = _api(page, f"api.toClient({pole[0]}, {pole[1]})")
    page.mouse.move(start["x"], start["y"])
    page.mouse.down()
    for i in range(1, 9):
        page.mouse.move(start["x"] - 4 * i, start["y"] - 6 * i)
    page.mouse.up()
    _settle(page)
    gain = _api(page, "api.params().gain")
    assert gain != p1["gain"] and _api(page, "api.result().gain") == gain
    assert _message(page) == ""
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    page.locator("#ex").screenshot(path=str(SCREENSHOTS / "explorer_desktop.png"))
    timings = _api(page, "api.timings.map((t) => t.update_ms)")
    assert len(timings) > 10


def _boxes(page: Any) -> list[dict[str, Any]]:
    return page.evaluate("""() => [...document.querySelectorAll(
        '.ckx-top button, .ckx-lab, .ckx-controls input, .ckx-panel figcaption, .ckx canvas, .ckx-status, .ckx-msg')]
        .map((e) => { const r = e.getBoundingClientRect();
            return { what: e.className || e.tagName, text: (e.textContent || e.getAttribute('aria-labelledby') || '').slice(0, 30),
                     x0: r.left, x1: r.right, y0: r.top, y1: r.bottom }; })""")


@pytest.mark.browser
def test_phone_width_touch_drag_and_layout(open_page: Any) -> None:
    page = open_page(390, 844, touch=True)
    width = page.evaluate("() => document.documentElement.scrollWidth")
    assert width <= 390, f"the page is {width} px wide at 390 px"
    boxes = _boxes(page)
    for b in boxes:
        assert b["x0"] >= 0 and b["x1"] <= 390 + 0.5, b
    for i, a in enumerate(boxes):
        for b in boxes[i + 1:]:
            overlap_x = min(a["x1"], b["x1"]) - max(a["x0"], b["x0"])
            overlap_y = min(a["y1"], b["y1"]) - max(a["y0"], b["y0"])
            assert not (overlap_x > 1 and overlap_y > 1), f"{a} overlaps {b}"
    cut = page.evaluate("() => [...document.querySelectorAll('.ckx input[type=text]')].filter((e) => e.scrollWidth > e.clientWidth + 1).map((e) => e.value)")
    assert not cut, f"number boxes too narrow for their numbers: {cut}"
    locus, step = page.locator("canvas.ckx-locus").bounding_box(), page.locator("canvas.ckx-step").bounding_box()
    assert step["y"] >= locus["y"] + locus["height"], "the panels stack below 600 px"

    before = _api(page, "api.params().pd_zero")
    z = _api(page, "api.toClient(-api.params().pd_zero, 0)")
    cdp = page.context.new_cdp_session(page)

    def touch(kind: str, x: float, y: float) -> None:
        points = [] if kind == "touchEnd" else [{"x": x, "y": y, "id": 1}]
        cdp.send("Input.dispatchTouchEvent", {"type": kind, "touchPoints": points})

    touch("touchStart", z["x"], z["y"])
    for i in range(1, 9):
        touch("touchMove", z["x"] - 5 * i, z["y"])
    touch("touchEnd", 0, 0)
    _settle(page)
    after = _api(page, "api.params().pd_zero")
    assert after > before + 0.1, (before, after)
    assert _api(page, "api.result().pd_zero") == after
    assert page.get_by_role("textbox", name="PD zero z_PD (zero at s = −z_PD)").input_value() != repr(before)
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SCREENSHOTS / "explorer_390.png"), full_page=True)


@pytest.mark.browser
@pytest.mark.parametrize("width", [1280, 390])
def test_axe_finds_no_serious_violation(open_page: Any, width: int) -> None:
    if not AXE.is_file():
        _missing(f"{AXE} is missing (npm install)")
    page = open_page(width, 900, touch=width < 600)
    page.add_script_tag(url="axe.min.js")
    page.wait_for_function("window.axe !== undefined")
    result = page.evaluate("() => axe.run(document, { resultTypes: ['violations'] })")
    bad = [(v["id"], v["impact"], v["help"], [n["target"] for n in v["nodes"]][:3])
           for v in result["violations"] if v["impact"] in ("serious", "critical")]
    assert not bad, bad
    labels = page.evaluate("""() => [...document.querySelectorAll('.ckx input, .ckx button')].map((e) => {
        const ids = (e.getAttribute('aria-labelledby') || '').split(' ').filter(Boolean);
        const visible = ids.length ? ids.map((i) => document.getElementById(i).textContent).join(' ') : e.textContent;
        return [visible.trim(), e.labels && e.labels.length ? 'label' : 'ok'];
    })""")
    assert all(v for v, _ in labels), "every control has a visible label"
    canvas = page.locator("canvas.ckx-locus")
    assert canvas.get_attribute("role") == "img" and "Closed-loop poles at K" in canvas.get_attribute("aria-label")


# =========================================================================== issue 24, item 5


def _field(page: Any, label: str) -> Any:
    return page.get_by_role("textbox", name=label)


@pytest.mark.browser
def test_refused_values_name_the_field_and_range_and_reach_no_model(open_page: Any) -> None:
    page = open_page()
    t_final = ew.plants_data()[0]["defaults"]["t_final"]
    cases = [("Gain K (= K_d)", "gain", "1e400", "finite"),
             ("Sample time T (s)", "sample_time", "9", f"at most the response's length, {t_final:g} s"),
             ("Sample time T (s)", "sample_time", "-0,01", "positive"),
             ("Sample time T (s)", "sample_time", "", "is empty"),
             ("PD zero z_PD (zero at s = −z_PD)", "pd_zero", "", "is empty"),
             ("Maximum overshoot (%)", "overshoot_pct", "100", "between 0 and 100")]
    for label, name, text, words in cases:
        before = page.evaluate(f"() => window.harness.model.get('{name}')")
        box = _field(page, label)
        box.fill(text)
        _settle(page)
        err = page.locator(f"#{box.get_attribute('aria-describedby')}")
        said = err.inner_text()
        assert label.split(" (")[0] in said and words in said and "allowed" in said, (text, said)
        assert box.get_attribute("aria-invalid") == "true"
        # shown next to the field: the message sits right below its box
        bb, eb = box.bounding_box(), err.bounding_box()
        assert 0 <= eb["y"] - (bb["y"] + bb["height"]) < 20, (bb, eb)
        assert page.evaluate(f"() => window.harness.model.get('{name}')") == before, "nothing sent"
        assert _api(page, f"api.params().{name}") == before
        box.fill(repr(before))
        _settle(page)
        assert err.inner_text() == "" and box.get_attribute("aria-invalid") == "false"


@pytest.mark.browser
def test_a_decimal_comma_is_accepted_in_every_numeric_field(open_page: Any) -> None:
    page = open_page()
    values = {"PD zero z_PD (zero at s = −z_PD)": ("pd_zero", "5,3", 5.3),
              "PI zero z_PI (zero at s = −z_PI)": ("pi_zero", "0,25", 0.25),
              "Gain K (= K_d)": ("gain", "-1,5", -1.5),
              "Sample time T (s)": ("sample_time", "0,01", 0.01),
              "Maximum overshoot (%)": ("overshoot_pct", "12,5", 12.5),
              "Settling time, 2 % (s)": ("settling_time", ",75", 0.75)}
    for label, (name, text, value) in values.items():
        _field(page, label).fill(text)
        _settle(page)
        assert page.evaluate(f"() => window.harness.model.get('{name}')") == value, label
        assert _api(page, f"api.result().{name if name in ('pd_zero', 'pi_zero', 'gain') else 'flags'}") \
            is not None
    assert _message(page) == ""
    assert _api(page, "api.result().sampled.sample_time") == 0.01
    checked = page.evaluate("() => ['5,3', '1.5e2', '1,5e-1', '5,,3', '5.3,1', 'abc'].map("
                            "(t) => window.harness.explorer.checkTyped('gain', t, 2).value ?? null)")
    assert checked == [5.3, 150.0, 0.15, None, None, None]


def _overlap(a: dict[str, float], b: dict[str, float]) -> float:
    return max(0.0, min(a["x1"], b["x1"]) - max(a["x0"], b["x0"])) * \
        max(0.0, min(a["y1"], b["y1"]) - max(a["y0"], b["y0"]))


@pytest.mark.browser
@pytest.mark.parametrize("width", [1280, 390])
def test_stacked_markers_labels_and_the_star_can_all_be_seen(open_page: Any, width: int) -> None:
    page = open_page(width, 900, touch=width < 600)
    covered = 0  # star and square pairs drawn on one another
    for plant in ew.plants_data():
        page.get_by_role("button", name=plant["label"]).click()
        _settle(page)
        drawn = _api(page, "api.drawn()")
        markers, labels = drawn["markers"], drawn["labels"]
        res = _api(page, "api.result()")
        n_expected = (len(res["open_loop_poles"]) + len(res["closed_loop_poles"]) + 2 + 2
                      + len(res["open_loop_zeros"]) - sum(
                          1 for z in res["open_loop_zeros"]
                          if min(abs(complex(*z) - complex(-res[k], 0)) for k in ("pd_zero", "pi_zero"))
                          <= 1e-6 * max(1.0, abs(complex(*z)))))
        assert len(markers) == n_expected, plant["id"]
        for label in labels:  # the PD and PI labels overlap no marker and each other
            for m in markers:
                assert _overlap(label, m) == 0.0, (plant["id"], label, m)
        assert _overlap(labels[0], labels[1]) == 0.0
        # markers on one another are nested rings of different sizes, and the page says so
        for m in markers:
            same = [o for o in markers if o is not m and abs((o["x0"] + o["x1"]) - (m["x0"] + m["x1"])) < 10
                    and abs((o["y0"] + o["y1"]) - (m["y0"] + m["y1"])) < 10]
            for o in same:
                assert abs((o["x1"] - o["x0"]) - (m["x1"] - m["x0"])) >= 4, (plant["id"], m, o)
        note = page.locator(".ckx-stack").inner_text()
        if plant["plant"] == "robot":  # the PI zero, hidden closed-loop pole, open-loop pole, plant zero at 0
            stack = [m for m in markers if m["stacked"] >= 4]
            kinds = {m["kind"] for m in stack}
            assert {"PI zero", "closed-loop pole (hidden)", "open-loop pole", "plant zero"} <= kinds, kinds
            assert "4 at s ≈ 0" in note and "closed-loop pole (hidden)" in note, note
        # the design-pole star is drawn above every closed-loop square, and is black on the canvas
        stars = [m for m in markers if m["kind"] == "design pole"]
        squares = [m for m in markers if m["shape"] == "sq"]
        under = [(s, q) for s in stars for q in squares if _overlap(s, q) > 0]
        assert all(s["z"] > q["z"] for s, q in under), (plant["id"], under)
        covered += len(under)
        canvas = page.locator("canvas.ckx-locus").bounding_box()
        px = page.evaluate("""([x, y]) => { const c = window.harness.el.coursekitExplorer.locusCanvas;
            const k = c.width / c.clientWidth; return [...c.getContext('2d').getImageData(Math.round(x * k),
            Math.round(y * k), 1, 1).data]; }""",
                           [(stars[0]["x0"] + stars[0]["x1"]) / 2 - canvas["x"],
                            (stars[0]["y0"] + stars[0]["y1"]) / 2 - canvas["y"]])
        assert max(px[:3]) < 60 and px[3] > 200, (plant["id"], px)
    assert covered >= 1, "at the starting designs a closed-loop square lies under the design pole"


@pytest.mark.browser
def test_phone_buttons_and_slider_thumbs_are_big_enough(open_page: Any) -> None:
    page = open_page(390, 844, touch=True)
    heights = page.evaluate("() => [...document.querySelectorAll('.ckx button, .ckx input')]"
                            ".map((b) => b.getBoundingClientRect().height)")
    assert len(heights) >= 3 + 12 and min(heights) >= 40, heights  # 3 plants, 6 sliders, 6 boxes
    # the thumb lives in the range input's user-agent shadow tree: measure it through CDP
    cdp = page.context.new_cdp_session(page)
    doc = cdp.send("DOM.getDocument", {"depth": -1, "pierce": True})
    thumbs: list[int] = []

    def walk(node: dict[str, Any]) -> None:
        attrs = node.get("attributes", [])
        if "-webkit-slider-thumb" in attrs or ("id" in attrs and attrs[attrs.index("id") + 1] == "thumb"):
            thumbs.append(node["nodeId"])
        for child in node.get("children", []) + node.get("shadowRoots", []):
            walk(child)

    walk(doc["root"])
    n_sliders = page.locator(".ckx input[type=range]").count()
    assert len(thumbs) >= n_sliders == 6
    for node_id in thumbs:
        quad = cdp.send("DOM.getBoxModel", {"nodeId": node_id})["model"]["border"]
        w, h = quad[2] - quad[0], quad[5] - quad[1]
        assert w >= 24 and h >= 24, (w, h)


def _g3(x: float) -> str:
    """``x`` as the page writes it with 3 significant digits (fmt(x, 3))."""
    return f"{float(f'{x:.3g}'):g}"


@pytest.mark.browser
def test_overshoot_is_not_a_percentage_when_the_response_returns_to_0(open_page: Any) -> None:
    page = open_page()
    status = page.locator(".ckx-status").inner_text()  # the robot's starting design: y ends near 0
    ref = ew.reference(ew.plants_data()[0], _defaults(ew.plants_data()[0]))
    assert abs(ref["final_value"]) < 0.05 and ref["overshoot_pct"] > 150
    peak = max(ref["y"], key=abs)
    assert "the response returns to 0" in status and "overshoot is not defined" in status
    assert f"peak {_g3(peak)}" in status, status
    assert f"{_g3(ref['overshoot_pct'])} %" not in status
    assert "overshoot is not defined" in page.locator("canvas.ckx-step").get_attribute("aria-label")
    prop = ew.plants_data()[-1]
    page.get_by_role("button", name=prop["label"]).click()
    _settle(page)
    status = page.locator(".ckx-status").inner_text()
    ref = ew.reference(prop, _defaults(prop))
    assert f"overshoot {_g3(ref['overshoot_pct'])} %" in status, status
    assert "not defined" not in status
    texts = page.evaluate("""() => [{ overshoot_pct: 20, final_value: 0.049, y: [0, 1.2, -0.3, 0.049] },
        { overshoot_pct: 20, final_value: 0.051, y: [0, 1.2, 1] },
        { overshoot_pct: NaN, final_value: NaN, y: [] }].map(window.harness.explorer.overshootText)""")
    assert "not defined; peak 1.2" in texts[0] and texts[1] == "overshoot 20 %" and texts[2] == "overshoot n/a"
