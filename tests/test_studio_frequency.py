"""The design studio's frequency domain: ``frequency.js`` and ``freqviews.js``, and their Python reference.

Python side: :func:`coursekit.design.frequency.loop_margins` and
:func:`~coursekit.design.frequency.nyquist_count` on the course's plants (the robot as published and
corrected, the propeller) with PID, lead, lag and filtered-PID compensators: every crossover they list
is one (``Im L = 0`` with ``Re L < 0``, or ``|L| = 1``, evaluated directly) and every sign change of
those on a dense grid is listed; chapter 10's lower gain margins of the corrected robot come out; the
encirclement count agrees with the closed-loop poles; bad input raises ValueError naming ``loop``.

Browser side (``@pytest.mark.browser``, headless Chromium, the modules imported one by one from a
served copy of the folder): on :data:`CASES` (plants x compensators x gains, seeded random loops up
to order 8, and degenerate ones: a pole at 0, a double integrator, a pole pair on the axis, a loop
through -1, a zero on the axis), ``frequencyGrid`` is python-control's default range, ``freqResp``
is ``control.frequency_response`` (magnitude rtol 1e-9, phase mod 360 within 1e-7 deg),
``loopMargins`` is ``control.stability_margins(returnall=True)`` as :func:`loop_margins` maps it,
``nyquistCount``'s Z is the number of closed-loop right-half-plane poles and its N python-control's
``nyquist_response(...).count`` where that is defined. Two mutants of ``frequency.js`` (the lower
gain margin dropped, the detours to the left) fail the same comparison. Both panels drawn at 390 and
1280 px keep -1, the crossover and the margins' markers inside their plots, with no label on another.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path
from typing import Any

import control
import numpy as np
import pytest

from conftest import browser_pages, serve_directory  # tests/conftest.py
from coursekit.design import frequency as fr
from coursekit.views import explorer_web as ew

FOLDER = ew.EXPLORER_JS.parent
MODULES = ["numerics.js", "canvas.js", "views.js", "frequency.js", "freqviews.js"]
TIMEOUT_MS = 180_000
PAGE = """<!doctype html><html lang="en"><head><meta charset="utf-8"><link rel="icon" href="data:,">
<title>studio frequency</title></head><body><main><h1>studio frequency</h1></main>
<script>window.load = (name) => import(new URL(name, location.href).href);</script></body></html>"""
#: Mutants of frequency.js that the comparison must catch: (name, text replaced, replacement).
MUTANTS = [
    ("no_lower", "if (c.gain_margin < 1 && c.gain_margin > gmLo) { gmLo = c.gain_margin; wLo = c.w; }", ""),
    ("detour_left", "const sr = kind === \"axis\" ? 0 : r * Math.cos(t)", "const sr = kind === \"axis\" ? 0 : -r * Math.cos(t)"),
]


# =========================================================================== the loops


def _plants() -> list[tuple[str, list[float], list[float]]]:
    return [(p["id"], [float(c) for c in p["num"]], [float(c) for c in p["den"]]) for p in ew.plants_data()]


def _compensators(pid_zeros: tuple[float, float], scale: float) -> list[tuple[str, list[float], list[float]]]:
    """PID, lead, lag and filtered PID, their corners at the plant's scale (unit gain)."""
    z1, z2 = pid_zeros
    tau = 1.0 / (20.0 * scale)
    return [("pid", list(np.polymul([1.0, z1], [1.0, z2])), [1.0, 0.0]),
            ("lead", [1.0, 0.5 * scale], [1.0, 5.0 * scale]),
            ("lag", [1.0, 0.2 * scale], [1.0, 0.02 * scale]),
            ("fpid", list(np.polymul([1.0, z1], [1.0, z2])), [tau, 1.0, 0.0])]


def _course_loops() -> list[dict[str, Any]]:
    out = []
    for pid, num, den in _plants():
        d = next(p for p in ew.plants_data() if p["id"] == pid)["defaults"]
        scale = math.sqrt(abs(den[-1])) if den[-1] else 1.0
        for cid, cn, cd in _compensators((d["pd_zero"], d["pi_zero"]), scale):
            ln, ld = np.polymul(cn, num), np.polymul(cd, den)
            # gains of both signs around the one that puts |L| = 1 at the plant's scale
            g1 = abs(np.polyval(ld, 1j * scale) / np.polyval(ln, 1j * scale))
            for k in (-3.0 * g1, -g1, 0.3 * g1, 3.0 * g1):
                out.append({"id": f"{pid}-{cid}-{k / g1:+.1f}", "num": list(k * ln), "den": list(ld)})
    return out


def _random_loops(n: int, seed: int = 11) -> list[dict[str, Any]]:
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        order = int(rng.integers(1, 9))
        poles: list[complex] = []
        while len(poles) < order:
            if order - len(poles) >= 2 and rng.random() < 0.5:
                re_, im = rng.normal(-0.5, 1.0) * 3, abs(rng.normal(0, 4)) + 0.1
                poles += [complex(re_, im), complex(re_, -im)]
            else:
                poles.append(complex(rng.normal(-1.0, 2.0), 0))
        nz = int(rng.integers(0, order + 1))
        zeros = [complex(rng.normal(-1, 3), 0) for _ in range(nz)]
        k = float(rng.choice([-1, 1]) * 10 ** rng.uniform(-1, 1.5))
        out.append({"id": f"random-{i}", "num": list(k * np.real(np.poly(zeros))) if zeros else [k],
                    "den": list(np.real(np.poly(poles)))})
    return out


DEGENERATE = [
    {"id": "integrator", "num": [2.0, 1.0], "den": [1.0, 3.0, 0.0]},
    {"id": "double-integrator-lead", "num": [4.0, 2.0], "den": [0.1, 1.0, 0.0, 0.0]},
    {"id": "double-integrator-bare", "num": [1.0], "den": [1.0, 0.0, 0.0]},
    {"id": "axis-pair", "num": [3.0, 1.0], "den": [1.0, 0.5, 4.0, 2.0]},
    {"id": "axis-pair-and-origin", "num": [1.0, 1.0], "den": [1.0, 0.0, 2.0, 0.0]},
    {"id": "through-minus-one", "num": [8.0], "den": [1.0, 3.0, 3.0, 1.0]},
    {"id": "axis-zero", "num": [1.0, 0.0, 0.5], "den": [1.0, 1.0, 1.0]},
    {"id": "axis-zero-unstable", "num": [2.0, 0.0, 2.0], "den": [1.0, 2.0, -1.0, 0.5]},
    {"id": "unstable-first-order", "num": [3.0], "den": [1.0, -1.0]},
    {"id": "biproper", "num": [2.0, 1.0], "den": [1.0, 3.0]},
    {"id": "integrator-cancels-zero", "num": [-2.0, -4.0, 0.0], "den": [1.0, 0.0, -9.0, 0.0]},
]

CASES = _course_loops() + _random_loops(24) + DEGENERATE


# =========================================================================== Python side


def _L(num: list[float], den: list[float]) -> complex:
    return lambda w: np.polyval(num, 1j * w) / np.polyval(den, 1j * w)  # type: ignore[return-value]


@pytest.mark.parametrize("case", _course_loops(), ids=lambda c: c["id"])
def test_the_reference_lists_every_crossover_of_the_course_loops(case: dict[str, Any]) -> None:
    num, den, _ = fr.reduced_loop((case["num"], case["den"]))
    L = _L(num, den)
    m = fr.loop_margins((case["num"], case["den"]))
    for c in m["phase_crossovers"]:
        v = L(c["w"])
        assert abs(v.imag) <= 1e-7 * abs(v) and v.real < 0, c
        assert c["gain_margin"] == pytest.approx(1 / abs(v), rel=1e-9)
    for c in m["gain_crossovers"]:
        v = L(c["w"])
        assert abs(v) == pytest.approx(1.0, rel=1e-9)
        assert c["phase_margin_deg"] == pytest.approx((math.degrees(np.angle(v)) % 360) - 180, abs=1e-9)
    # every sign change on a dense grid is listed
    w = np.geomspace(1e-4, 1e4, 200_001)
    v = L(w)
    gain_changes = w[1:][np.diff(np.sign(np.abs(v) - 1)) != 0]
    phase_changes = w[1:][(np.diff(np.sign(v.imag)) != 0) & (v.real[1:] < 0) & (np.abs(v[1:]) < 1e6)]
    listed_gain = [c["w"] for c in m["gain_crossovers"]]
    listed_phase = [c["w"] for c in m["phase_crossovers"] if c["w"] > 0]
    for wc in gain_changes:
        assert any(abs(wc - x) <= 1e-3 * wc for x in listed_gain), (wc, listed_gain)
    for wc in phase_changes:
        assert any(abs(wc - x) <= 1e-3 * wc for x in listed_phase), (wc, listed_phase)
    if num[-1] != 0 and den[-1] != 0 and num[-1] / den[-1] < 0:      # L(0) < 0: a crossing at w = 0
        assert m["phase_crossovers"][0]["w"] == 0.0
    # the margins are the extremes of the lists
    gms = [c["gain_margin"] for c in m["phase_crossovers"]]
    assert m["gm_upper"] == min([g for g in gms if g > 1], default=math.inf)
    assert m["gm_lower"] == max([g for g in gms if g < 1], default=0.0)
    n = fr.nyquist_count((case["num"], case["den"]))
    if n["defined"]:
        assert n["agree"], n


def test_chapter_10_lower_gain_margins_come_out() -> None:
    from coursekit.studies import balancing as bl

    for design in ("root-locus redesign", "firmware gains"):
        L = bl.loop_at_input(design)
        m = fr.loop_margins(L)
        assert m["gm_lower"] == pytest.approx(bl.margins(design, None).lower_gain_margin, rel=1e-9)
        assert m["wpc_lower"] == 0.0 and 0 < m["gm_lower"] < 1 and m["gm_upper"] == math.inf
        n = fr.nyquist_count(L)
        assert (n["P"], n["N"], n["Z"], n["Z_poles"], n["hidden_at_origin"]) == (1, -1, 0, 0, 1)
    n = fr.nyquist_count(bl.loop_at_input("thesis PID"))
    assert n["agree"] and n["Z"] == 1


def test_the_references_on_degenerate_loops() -> None:
    m = fr.loop_margins(([3.0, 1.0], [1.0, 0.0, 2.0]))   # python-control lists GM ~1e-16 at the axis pole
    assert m["phase_crossovers"] == [] and m["gm_lower"] == 0.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        raw = control.stability_margins(control.tf([3.0, 1.0], [1.0, 0.0, 2.0]), returnall=True)
    assert len(raw[0]) == 1 and raw[0][0] < 1e-12
    n = fr.nyquist_count(([8.0], [1.0, 3.0, 3.0, 1.0]))
    assert n["through_minus_one"] and not n["defined"]
    assert fr.nyquist_count(([1.0], [1.0, 0.0, 0.0]))["through_minus_one"]
    num, den, k = fr.reduced_loop(([-2.0, -4.0, 0.0], [1.0, 0.0, -9.0, 0.0]))
    assert k == 1 and list(num) == [-2.0, -4.0] and list(den) == [1.0, 0.0, -9.0]


@pytest.mark.parametrize(("loop", "words"), [
    (([1.0, 2.0, 3.0], [1.0, 1.0]), "loop"),
    (([math.nan], [1.0, 1.0]), "loop"),
    (([], [1.0, 1.0]), "loop"),
    ("not a loop", "loop"),
])
def test_bad_loops_raise_naming_the_parameter(loop: Any, words: str) -> None:
    with pytest.raises(ValueError, match=words):
        fr.loop_margins(loop)
    with pytest.raises(ValueError, match=words):
        fr.nyquist_count(loop)


# =========================================================================== the browser




@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory):
    folder = tmp_path_factory.mktemp("studio_frequency")
    for name in MODULES:
        (folder / name).write_bytes((FOLDER / name).read_bytes())
    source = (FOLDER / "frequency.js").read_text(encoding="utf-8")
    for name, old, new in MUTANTS:
        assert source.count(old) == 1, name
        (folder / f"frequency_{name}.js").write_text(source.replace(old, new), encoding="utf-8")
    (folder / "index.html").write_text(PAGE, encoding="utf-8")
    with serve_directory(folder, name="studio-frequency-http") as base_url:
        yield base_url


@pytest.fixture()
def page(chromium: Any, site: str):
    with browser_pages(chromium, TIMEOUT_MS) as pages:
        yield pages.open(site + "index.html")


def _call(page: Any, module: str, body: str, arg: Any = None) -> Any:
    return page.evaluate(f"async ([name, arg]) => {{ const m = await window.load(name); {body} }}", [module, arg])


RUN = """return arg.map((c) => {
  const w = m.frequencyGrid(c.num, c.den, 200);
  const mg = m.loopMargins(c.num, c.den);
  const nq = m.nyquistCount(c.num, c.den);
  const b = m.freqResp(c.num, c.den, w);
  const nan = (v) => (Number.isFinite(v) ? v : String(v));
  return { w, mag: b.mag, phase: b.phase_deg, margins: JSON.parse(JSON.stringify(mg, (k, v) => (typeof v === "number" ? nan(v) : v))),
           P: nq.P, N: nan(nq.N), Z: nan(nq.Z), through: nq.through_minus_one, radius: nq.radius };
});"""


def _num(v: Any) -> float:
    return float(v) if not isinstance(v, str) else {"NaN": math.nan, "Infinity": math.inf, "-Infinity": -math.inf}[v]


def _close(a: float, b: float, rtol: float) -> bool:
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    if math.isinf(a) or math.isinf(b):
        return a == b
    return abs(a - b) <= rtol * max(abs(a), abs(b), 1e-300) or abs(a - b) <= 1e-12


def _problems(case: dict[str, Any], js: dict[str, Any]) -> list[str]:
    """How ``js`` (one RUN result) differs from python-control on ``case``; empty if it does not."""
    out = []
    num, den, _ = fr.reduced_loop((case["num"], case["den"]))
    L = control.tf(num, den)
    wpy = control.freqplot._default_frequency_range(L, number_of_samples=200, feature_periphery_decades=2)
    if not np.allclose(js["w"], wpy, rtol=1e-12, atol=0):
        out.append("frequencyGrid differs from python-control's default range")
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        resp = control.frequency_response(L, np.asarray(js["w"]))
    mag = np.asarray([_num(v) for v in js["mag"]])
    if not np.allclose(mag, np.abs(resp.complex).ravel(), rtol=1e-9, atol=0):
        out.append("freqResp magnitude")
    dphase = (np.asarray([_num(v) for v in js["phase"]]) - np.degrees(np.angle(resp.complex.ravel()))) % 360
    if np.max(np.minimum(dphase, 360 - dphase)) > 1e-7:
        out.append(f"freqResp phase mod 360 off by {np.max(np.minimum(dphase, 360 - dphase)):.3g} deg")
    ref = fr.loop_margins((case["num"], case["den"]))
    jm = js["margins"]
    marginal = any(abs(c["gain_margin"] - 1) < 1e-9 for c in ref["phase_crossovers"])
    for key, sub in (("phase_crossovers", "gain_margin"), ("gain_crossovers", "phase_margin_deg")):
        a, b = jm[key], ref[key]
        if len(a) != len(b):
            out.append(f"{key}: {len(a)} in JS, {len(b)} in python-control")
            continue
        for x, y in zip(a, b):
            if not _close(_num(x["w"]), y["w"], 1e-7):
                out.append(f"{key} w {x['w']} != {y['w']}")
            tol = 1e-6 if sub == "gain_margin" else None
            if tol and not _close(_num(x[sub]), y[sub], tol):
                out.append(f"{key} {sub} {x[sub]} != {y[sub]}")
            if not tol and abs(_num(x[sub]) - y[sub]) > 1e-6 and abs(abs(_num(x[sub]) - y[sub]) - 360) > 1e-6:
                out.append(f"{key} {sub} {x[sub]} != {y[sub]}")
    if not marginal:
        for key in ("gm_upper", "wpc_upper", "gm_lower", "wpc_lower"):
            if not _close(_num(jm[key]), ref[key], 1e-6):
                out.append(f"{key} {jm[key]} != {ref[key]}")
    if not _close(_num(jm["wgc"]), ref["wgc"], 1e-7):
        out.append(f"wgc {jm['wgc']} != {ref['wgc']}")
    ny = fr.nyquist_count((case["num"], case["den"]))
    if js["through"] != ny["through_minus_one"]:
        out.append(f"through -1: JS {js['through']}, Python {ny['through_minus_one']}")
    elif not js["through"]:
        if _num(js["Z"]) != ny["Z_poles"]:
            out.append(f"Z = {js['Z']} but {ny['Z_poles']} closed-loop poles in the right half-plane")
        if ny["defined"] and ny["P"] == js["P"] and _num(js["N"]) != ny["N"]:
            out.append(f"N = {js['N']}, python-control counts {ny['N']}")
    return out


@pytest.mark.browser
def test_frequency_js_against_python_control_on_the_grid_of_loops(page: Any) -> None:
    assert len(CASES) >= 60
    results = _call(page, "frequency.js", RUN, CASES)
    problems = {c["id"]: p for c, js in zip(CASES, results) if (p := _problems(c, js))}
    assert problems == {}
    # the count was checked against python-control on most loops, and the grid has every kind
    checked = sum(1 for c, js in zip(CASES, results) if (ny := fr.nyquist_count((c["num"], c["den"])))["defined"]
                  and ny["P"] == js["P"])
    assert checked >= 0.8 * len(CASES)
    by_id = {c["id"]: js for c, js in zip(CASES, results)}
    assert by_id["through-minus-one"]["through"] and by_id["through-minus-one"]["N"] == "NaN"
    assert sum(_num(js["margins"]["gm_lower"]) > 0 for js in results) >= 5     # lower gain margins exist
    assert sum(js["P"] > 0 for js in results) >= 10                            # open-loop unstable loops


@pytest.mark.browser
@pytest.mark.parametrize("mutant", [m[0] for m in MUTANTS])
def test_the_comparison_catches_a_mutant(page: Any, mutant: str) -> None:
    results = _call(page, f"frequency_{mutant}.js", RUN, CASES)
    failing = [c["id"] for c, js in zip(CASES, results) if _problems(c, js)]
    assert len(failing) >= 3, failing


@pytest.mark.browser
def test_exact_poles_on_the_grid_and_the_phase_branch(page: Any) -> None:
    got = _call(page, "frequency.js", """const a = m.freqResp([1], [1, 0, 1], [0.5, 1, 2]);
        const b = m.freqResp([1], [1, 0, 0], [0, 1]); const c = m.freqResp([1, 0, 1], [1, 2, 3, 1], [1]);
        const d = m.freqResp([1], [1, -1], [1e-3, 1e3]);
        return [a.mag.map(String), a.phase_deg, b.mag.map(String), b.phase_deg, c.mag, d.phase_deg];""")
    assert got[0] == ["1.3333333333333333", "Infinity", "0.3333333333333333"]
    assert got[1][0] == pytest.approx(0.0) and got[1][2] == pytest.approx(-180.0)   # the phase drops 180 deg past the pole
    assert got[2][0] == "Infinity" and got[3] == pytest.approx([-180.0, -180.0])
    assert got[4] == [0.0]
    assert got[5] == pytest.approx([-180.0 + math.degrees(1e-3), -90.0 - math.degrees(1e-3)], abs=1e-6)


@pytest.mark.browser
@pytest.mark.parametrize(("call", "words"), [
    ("m.loopMargins([1, 2, 3], [1, 1])", "proper"),
    ("m.loopMargins([1, NaN], [1, 1])", "num[1]"),
    ("m.nyquistCount([1], [1, Infinity])", "den[1]"),
    ("m.freqResp([], [1, 1], [1])", "num must be a non-empty"),
    ("m.frequencyGrid([0, 0], [1, 1])", "num must not be all zeros"),
    ("m.freqResp([1], [1, 1], [1, -2])", "w[1]"),
    ("m.nyquistCount([1], [1, 0], { radius: -1 })", "opts.radius"),
    ("m.frequencyGrid([1], [1, 1], 1)", "n must be"),
])
def test_bad_input_throws_naming_the_parameter(page: Any, call: str, words: str) -> None:
    msg = _call(page, "frequency.js", f"try {{ {call}; return null; }} catch (e) {{ return e.message; }}")
    assert msg is not None and words in msg, msg


DRAW = """const f = await window.load("frequency.js");
const out = [];
for (const width of [390, 1280]) for (const c of arg) {
  const mk = (h) => { const cv = document.createElement("canvas"); cv.style.cssText = `width:${width}px;height:${h}px;display:block`; document.body.append(cv); return cv; };
  const w = f.frequencyGrid(c.num, c.den, 300), mg = f.loopMargins(c.num, c.den);
  const grid = [...w, ...[mg.wgc, mg.wpc_upper, mg.wpc_lower].filter((v) => Number.isFinite(v) && v > 0)].sort((a, b) => a - b);
  const bode = f.freqResp(c.num, c.den, grid), nyq = f.nyquistCount(c.num, c.den);
  const bo = m.drawBodePanel(mk(Math.round(width * 0.75)), bode, mg, { pm_min_deg: 45, wc_min: 1, wc_max: 30 }, null);
  const ny = m.drawNyquistPanel(mk(Math.round(width * 0.7)), nyq, null);
  const up = m.gainFromMagDrag(bo.frame, bo.frame.Ymag(0), bo.frame.Ymag(20));
  out.push({ id: c.id, width, bode: { mag: bo.frame.mag, phase: bo.frame.phase, labels: bo.frame.labels, markers: bo.frame.markers },
    nyq: { rect: ny.frame.rect, labels: ny.frame.labels, markers: ny.frame.markers, mode: ny.view.mode, arrows: ny.frame.arrows },
    up, margins: { wgc: mg.wgc, up: mg.gm_upper, lo: mg.gm_lower }, N: nyq.N, P: nyq.P, Z: nyq.Z, through: nyq.through_minus_one });
  document.body.innerHTML = "";
}
return out;"""


def _overlap(a: dict[str, float], b: dict[str, float]) -> float:
    return max(0.0, min(a["x1"], b["x1"]) - max(a["x0"], b["x0"])) * max(0.0, min(a["y1"], b["y1"]) - max(a["y0"], b["y0"]))


def _inside(b: dict[str, float], r: dict[str, float]) -> bool:
    return b["x0"] >= r["x0"] - 0.5 and b["x1"] <= r["x1"] + 0.5 and b["y0"] >= r["y0"] - 0.5 and b["y1"] <= r["y1"] + 0.5


@pytest.mark.browser
def test_both_panels_at_phone_and_desktop_width(page: Any) -> None:
    from coursekit.studies import balancing as bl

    redesign = bl.loop_at_input("root-locus redesign")
    chosen = [next(c for c in CASES if c["id"] == i) for i in (
        "propeller-printed-lead-+3.0", "robot-corrected-pid--3.0", "through-minus-one", "double-integrator-lead",
        "axis-pair", "unstable-first-order")]
    chosen.append({"id": "chapter-10-redesign", "num": [float(c) for c in redesign.num[0][0]],
                   "den": [float(c) for c in redesign.den[0][0]]})
    drawn = _call(page, "freqviews.js", DRAW, chosen)
    assert len(drawn) == 2 * len(chosen)
    for d in drawn:
        where = (d["id"], d["width"])
        b, n = d["bode"], d["nyq"]
        rects = {"mag": b["mag"], "phase": b["phase"]}
        kinds = [m["kind"] for m in b["markers"]]
        if math.isfinite(d["margins"]["wgc"]):
            assert "gain crossover" in kinds and "phase margin" in kinds, where
        if d["margins"]["lo"] > 0:
            assert "lower gain margin" in kinds, where
        for m in b["markers"]:
            assert _inside(m, rects[m["plot"]]), (where, m)
        for lab in b["labels"]:
            assert _inside(lab, rects[lab["plot"]]), (where, lab)
        for i, a in enumerate(b["labels"]):
            for c in b["labels"][i + 1:]:
                assert _overlap(a, c) == 0, (where, a["text"], c["text"])
        texts = " ".join(lab["text"] for lab in b["labels"])
        if math.isfinite(d["margins"]["wgc"]):
            assert "PM" in texts and "ωc" in texts, where
        if d["margins"]["lo"] > 0:
            assert "GM↓" in texts or "lower GM" in texts, where
        assert d["up"] == pytest.approx(10.0, rel=1e-9), where          # 20 dB up is ten times the gain
        minus_one = next(m for m in n["markers"] if m["kind"] == "-1")
        assert _inside(minus_one, n["rect"]), where
        for lab in n["labels"]:
            assert _inside(lab, n["rect"]), (where, lab)
        assert _overlap(n["labels"][0], n["labels"][1]) == 0, where
        criterion = n["labels"][-1]["text"]
        if d["through"]:
            assert "passes through −1" in criterion and "undefined" in criterion, where
        else:
            n_text = f"−{-d['N']}" if d["N"] < 0 else str(d["N"])
            assert criterion.startswith(f"P = {d['P']}, N = {n_text}, Z = N + P = {d['Z']}: "), (where, criterion)
            assert criterion.endswith("stable") == (d["Z"] == 0), (where, criterion)
        assert n["arrows"] >= 2, where
    redesign_drawn = [d for d in drawn if d["id"] == "chapter-10-redesign"]
    assert all(d["nyq"]["labels"][-1]["text"].startswith("P = 1, N = −1, Z = N + P = 0: stable") for d in redesign_drawn)


def test_the_modules_bundle_with_the_explorer_s(tmp_path: Path) -> None:
    from coursekit.views.explorer_web import jsmodules

    for name in MODULES:
        (tmp_path / name).write_bytes((FOLDER / name).read_bytes())
    (tmp_path / "main.js").write_text(
        '// main\nimport { nyquistCount } from "./frequency.js";\nimport { drawNyquistPanel } from "./freqviews.js";\n'
        "export { nyquistCount, drawNyquistPanel };\n", encoding="utf-8")
    assert jsmodules.problems(tmp_path / "main.js") == []
    for name in ("frequency.js", "freqviews.js"):
        lines = (FOLDER / name).read_text(encoding="utf-8").splitlines()
        assert len(lines) < 600 and lines[0].startswith("// coursekit"), name
