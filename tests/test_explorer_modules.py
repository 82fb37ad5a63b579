"""The explorer's ES modules (``coursekit/views/explorer_web/*.js``) one by one, and their bundle.

Python side (no browser): :mod:`coursekit.views.explorer_web.jsmodules` finds the modules in
dependency order from the entry ``explorer.js``; the bundle has no import line, exports only the
entry's names, declares no top-level name twice, and each module uses another's name only if it
imports it (:func:`~coursekit.views.explorer_web.jsmodules.problems`, which is shown to catch each
kind of mistake on small modules of its own); every module has a header comment and stays under
600 lines; every host (the book's ``_static`` copy, the widget's ``_esm``, the slides, the tests)
gets the same text from :func:`coursekit.views.explorer_web.bundle`.

Browser side (``@pytest.mark.browser``, headless Chromium): the bundle parses and runs as one
module, imported from a URL and inline (as the slide decks use it); each module is imported on
its own from a served folder of the source files, with exactly the exports Python reads from its
text, and checked against Python:

* ``numerics.js``: roots against ``numpy.roots``, polynomial products and ``poly`` against numpy,
  the matrix exponential against ``scipy.linalg.expm``, the zero-order-hold map against
  python-control's ``c2d``, the step response against ``control.step_response``, the
  characteristic polynomial against ``numpy.poly``, the metrics against :mod:`coursekit.metrics`;
* ``loop.js``: ``compute`` against :func:`~coursekit.views.explorer_web.reference` on 20
  positions per plant, the sampled loop against :func:`~coursekit.views.explorer_web.sampled_loop`,
  the angle deficiency against :func:`coursekit.design.rootlocus.angle_deficiency`, the design
  pole against :func:`coursekit.design.specs.design_pole`;
* ``views.js``: drawn on canvases of its own page, the locus frame holds every pole and zero
  Python computes, one marker each, and the step range holds the response;
* ``ui.js``: a typed value is accepted exactly when :func:`~coursekit.views.explorer_web.check_param`
  accepts it (decimal commas included), and ``mountStatic`` mounts on ``static_state()``.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import control
import numpy as np
import pytest
import scipy.linalg

from conftest import browser_pages, serve_directory  # tests/conftest.py
from coursekit import metrics, sphinx_offline
from coursekit.design import rootlocus, specs
from coursekit.views import explorer_web as ew
from coursekit.views.explorer_web import jsmodules
from test_explorer_web import compare, grid

FOLDER = ew.EXPLORER_JS.parent
ORDER = ["numerics.js", "loop.js", "model.js", "canvas.js", "views.js", "ui.js", "explorer.js"]
ENTRY_EXPORTS = ["checkTyped", "compute", "default", "mount", "mountStatic", "overshootText", "staticModel"]
MAX_JS_LINES = 600
TIMEOUT_MS = 120_000
PAGE = """<!doctype html><html lang="en"><head><meta charset="utf-8"><link rel="icon" href="data:,">
<title>explorer modules</title></head><body><main><h1>explorer modules</h1></main>
<script>window.load = (name) => import(new URL(name, location.href).href);</script></body></html>"""


def _write(folder: Path, files: dict[str, str]) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    for name, text in files.items():
        (folder / name).write_text(text, encoding="utf-8")
    return folder / "main.js"


# =========================================================================== Python side


def test_the_modules_are_found_in_dependency_order() -> None:
    mods = jsmodules.modules(ew.EXPLORER_JS)
    assert [m.name for m in mods] == ORDER
    studio_mods = [m.name for m in jsmodules.modules(FOLDER / "studio.js")]
    assert sorted(p.name for p in FOLDER.glob("*.js")) == sorted(set(ORDER) | set(studio_mods)), \
        "every module is reached from an entry (the explorer's or the design studio's)"
    assert jsmodules.problems(FOLDER / "studio.js") == []
    for i, m in enumerate(mods):
        before = {x.name for x in mods[:i]}
        assert {target for _, target in m.imports} <= before, m.name
    assert jsmodules.problems(ew.EXPLORER_JS) == []


def test_the_bundle_is_one_module_with_the_entry_s_exports_and_no_duplicate_name() -> None:
    text = ew.bundle()
    assert not re.search(r"^\s*import\b", text, re.M), "no import is left"
    exports = re.findall(r"^export\b.*$", text, re.M)
    assert exports == ["export { compute, overshootText, checkTyped, mount, staticModel, mountStatic };",
                       "export default { render({ model, el }) { return mount(el, model); } };"]
    names = re.findall(r"^(?:async\s+)?(?:function\*?|const|let|var|class)\s+([A-Za-z_$][\w$]*)", text, re.M)
    assert len(names) == len(set(names)) > 60
    declared = [n for m in jsmodules.modules(ew.EXPLORER_JS) for n in m.declared]
    assert sorted(names) == sorted(declared)
    # in dependency order, each module's text once, marked with its name
    starts = [text.index(f"= {name}\n") for name in ORDER]
    assert starts == sorted(starts)
    for m in jsmodules.modules(ew.EXPLORER_JS)[:-1]:   # each module's first function, once
        first = next(line for line in m.text.splitlines() if line.startswith(("function ", "export function ")))
        assert text.count(first.removeprefix("export ") + "\n") == 1, first
    assert ew.bundle() is ew.bundle(), "built once while the files do not change"


def test_every_module_has_a_header_and_stays_small() -> None:
    for name in ORDER:
        lines = (FOLDER / name).read_text(encoding="utf-8").splitlines()
        assert len(lines) < MAX_JS_LINES, f"{name} has {len(lines)} lines"
        head = [line for line in lines[:4] if line.startswith("// ")]
        assert len(head) >= 3 and "coursekit" in head[0], f"{name} opens without a header comment"


def test_every_host_gets_the_same_bundle(tmp_path: Path) -> None:
    from coursekit.views import explorer_widget

    text = ew.bundle()
    assert sphinx_offline.copy_explorer(tmp_path / "_static").read_text(encoding="utf-8") == text
    assert explorer_widget.RootLocusExplorer._esm == text   # anywidget sends it as the instance's _esm trait
    slides_src = Path(__import__("coursekit.slides", fromlist=["x"]).__file__).read_text(encoding="utf-8")
    assert "module = bundle() + (" in slides_src and "EXPLORER_JS" not in slides_src
    with pytest.raises(RuntimeError, match="missing"):
        sphinx_offline.copy_explorer(tmp_path, tmp_path / "none.js")
    broken = _write(tmp_path / "broken", {"main.js": 'import { nothing } from "./a.js";\nexport { nothing };\n',
                                          "a.js": "export const something = 1;\n"})
    with pytest.raises(RuntimeError, match="does not export"):
        sphinx_offline.copy_explorer(tmp_path / "out", broken)


def test_no_published_number_is_typed_in_any_module() -> None:
    from test_explorer_widget import _js_hits  # the literal check of tests/test_sources.py's index

    assert _js_hits(ew.bundle()) == []


def test_the_package_data_pattern_covers_every_module() -> None:
    text = (Path(__file__).resolve().parent.parent / "pyproject.toml").read_text(encoding="utf-8")
    assert '"views/explorer_web/*.js"' in text
    assert all((FOLDER / name).parent == FOLDER for name in ORDER)


def test_identifiers_skip_strings_comments_regexes_properties_and_keys() -> None:
    src = ('const a = "h(x)" + \'h\'; // h\n/* h */ o.h; o?.h; ({ h: 1, k: 2 });\n'
           "const b = `text h ${h(1) + `${g}`} h`; const r = /h[/]h/.test(s); c ? f : d; x / h / 2;")
    got = jsmodules.identifiers(src)
    assert got.count("h") == 2 and "g" in got and "f" in got and "k" not in got
    assert jsmodules.identifiers("a = { b, c: d }") == ["a", "b", "d"]


@pytest.mark.parametrize(("files", "words"), [
    ({"main.js": 'import { f } from "./a.js";\nexport { f };\n', "a.js": "function f() {}\n"},
     "main.js imports f from a.js, which does not export it"),
    ({"main.js": 'import { f } from "./a.js";\nexport { f };\nfunction g() { return k(); }\n',
      "a.js": "export function f() {}\nexport function k() {}\n"},
     "main.js uses k of a.js without importing it"),
    ({"main.js": 'import { f, k } from "./a.js";\nexport { f };\n',
      "a.js": "export function f() {}\nexport function k() {}\n"},
     "main.js imports k but does not use it"),
    ({"main.js": 'import { f } from "./a.js";\nexport { f };\nconst x = 1;\n', "a.js": "export function f() {}\nconst x = 2;\n"},
     "x is declared at the top level of both a.js and main.js"),
    ({"main.js": 'import { f as g } from "./a.js";\nexport { g };\n', "a.js": "export function f() {}\n"},
     "imports f as g"),
    ({"main.js": 'import { f } from "./a.js";\nexport { f };\n', "a.js": "export function f() {}\nexport default 1;\n"},
     "only the entry module may have an export list or a default export"),
    ({"main.js": 'import * as a from "./a.js";\nexport { a };\n', "a.js": "export function f() {}\n"},
     "an import must read"),
    ({"main.js": 'import { f } from "./a.js";\nexport { f };\n',
      "a.js": 'import { g } from "./main.js";\nexport function f() { return g; }\n'},
     "import cycle"),
    ({"main.js": 'import { f } from "./nowhere.js";\nexport { f };\n'}, "not in"),
    ({"main.js": 'import { f } from "./a.js";\nexport { f };\nfunction q() { const k = 1; return k; }\n',
      "a.js": "export function f() {}\nfunction k() {}\n"},
     "a local of that name shadows it"),
])
def test_problems_names_each_kind_of_mistake(tmp_path: Path, files: dict[str, str], words: str) -> None:
    entry = _write(tmp_path, files)
    with pytest.raises(ValueError, match=re.escape(words)):
        jsmodules.bundle(entry)


def test_a_clean_set_bundles_in_order(tmp_path: Path) -> None:
    entry = _write(tmp_path, {
        "main.js": '// main\nimport { twice } from "./b.js";\nimport { one } from "./a.js";\n'
                   "export { twice };\nexport default { run() { return twice(one); } };\n",
        "a.js": "// a\nexport const one = 1;\n",
        "b.js": '// b\nimport { one } from "./a.js";\nexport function twice(x) { return 2 * x + one - one; }\n'})
    text = jsmodules.bundle(entry)
    assert [line for line in text.splitlines() if line.startswith("// ====")] == [
        f"// {'=' * 66} {n}" for n in ("a.js", "b.js", "main.js")]
    assert "const one = 1;" in text and "export const" not in text and "import" not in text.split("\n", 3)[3]


def test_a_module_of_a_sibling_folder_is_bundled_once_under_its_path(tmp_path: Path) -> None:
    # chapter 7's twin explorer imports the explorer's canvas.js and model.js this way
    shared = _write(tmp_path / "shared", {"a.js": '// a\nimport { one } from "./c.js";\nexport const two = one + one;\n',
                                          "c.js": "// c\nexport const one = 1;\n"}).parent
    entry = _write(tmp_path / "app", {
        "main.js": '// main\nimport { two } from "../shared/a.js";\nimport { three } from "./b.js";\nexport { two, three };\n',
        "b.js": '// b\nimport { one } from "../shared/c.js";\nexport const three = one + 2;\n'})
    text = jsmodules.bundle(entry)
    assert [line for line in text.splitlines() if line.startswith("// ====")] == [
        f"// {'=' * 66} {n}" for n in ("../shared/c.js", "../shared/a.js", "b.js", "main.js")]
    assert text.count("const one = 1;") == 1
    (shared / "c.js").write_text("// c\nexport const one = 10;\n", encoding="utf-8")   # the stamp sees the sibling
    assert "const one = 10;" in jsmodules.bundle(entry)
    for bad in ('"../../shared/a.js"', '"../shared/deeper/a.js"', '"/shared/a.js"'):
        (entry.parent / "main.js").write_text(f"import {{ two }} from {bad};\nexport {{ two }};\n", encoding="utf-8")
        with pytest.raises(ValueError, match="an import must read"):
            jsmodules.bundle(entry)
    (entry.parent / "main.js").write_text('import { two } from "../elsewhere/a.js";\nexport { two };\n', encoding="utf-8")
    with pytest.raises(ValueError, match=re.escape("main.js imports ../elsewhere/a.js, which is not in")):
        jsmodules.bundle(entry)


def test_the_twin_explorer_shares_the_explorer_s_canvas_and_model_modules() -> None:
    from coursekit.views import twin_web

    names = [m.name for m in jsmodules.modules(twin_web.TWIN_EXPLORER_JS)]
    assert "../explorer_web/canvas.js" in names and "../explorer_web/model.js" in names
    twin_folder = twin_web.TWIN_EXPLORER_JS.parent
    for p in twin_folder.glob("*.js"):   # no copy of the shared helpers left in the twin's own modules
        text = p.read_text(encoding="utf-8")
        assert not re.search(r"^(?:export )?function (?:prepare|setupCanvas|niceStep|ticks|tickLabel|staticModel)\(",
                             text, re.M), p.name


# =========================================================================== the browser




@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory):
    """The source modules as they are, the bundle, and an empty page, served over loopback HTTP."""
    folder = tmp_path_factory.mktemp("explorer_modules")
    for name in ORDER:
        (folder / name).write_bytes((FOLDER / name).read_bytes())
    (folder / "bundle.js").write_text(ew.bundle(), encoding="utf-8")
    (folder / "index.html").write_text(PAGE, encoding="utf-8")
    with serve_directory(folder, name="explorer-modules-http") as base_url:
        yield base_url


@pytest.fixture()
def page(chromium: Any, site: str):
    with browser_pages(chromium, TIMEOUT_MS) as pages:
        yield pages.open(site + "index.html")


def _call(page: Any, module: str, body: str, arg: Any = None) -> Any:
    """Run ``body`` (a function body with ``m``, the module, and ``arg``) in the page."""
    return page.evaluate(f"async ([name, arg]) => {{ const m = await window.load(name); {body} }}", [module, arg])


def _complex(pairs: list[list[float]]) -> np.ndarray:
    return np.array([complex(re_, im) for re_, im in pairs])


def _same_set(js: list[list[float]], py: np.ndarray, rtol: float) -> bool:
    free = list(_complex(js))
    for p in np.ravel(py):
        hits = [i for i, z in enumerate(free) if abs(z - p) <= rtol * max(1.0, abs(p))]
        if not hits:
            return False
        free.pop(hits[0])
    return not free


@pytest.mark.browser
def test_the_bundle_runs_as_one_module_from_a_url_and_inline(page: Any) -> None:
    assert _call(page, "bundle.js", "return Object.keys(m).sort();") == ENTRY_EXPORTS
    inline = ew.bundle() + "\nwindow.inlineOk = typeof mountStatic === 'function' && typeof compute === 'function';\n"
    page.add_script_tag(content=inline, type="module")
    page.wait_for_function("window.inlineOk === true")


@pytest.mark.browser
@pytest.mark.parametrize("name", ORDER)
def test_each_module_loads_on_its_own_with_the_exports_python_reads(page: Any, name: str) -> None:
    keys = _call(page, name, "return Object.keys(m).sort();")
    module = next(m for m in jsmodules.modules(ew.EXPLORER_JS) if m.name == name)
    assert keys == sorted(module.exported)


@pytest.mark.browser
def test_numerics_against_numpy_scipy_and_python_control(page: Any) -> None:
    polys = [[1.0, -6.0, 11.0, -6.0], [2.0, 0.0, 0.0, 1.0, 5.0], [1.0, 3.0, 2.0, 0.0, 0.0],
             [1.0, 0.2, 25.0, 1.0, 7.5], [0.5, -1.0, 4.0]]
    got = _call(page, "numerics.js", "return arg.map((p) => m.roots(p));", polys)
    for p, r in zip(polys, got):
        assert _same_set(r, np.roots(p), 1e-9), (p, r)
    assert _call(page, "numerics.js", "return m.characteristicRoots([0, 1, 2]);") == [[-2.0, 0.0], [math.inf, 0.0]]
    prods = _call(page, "numerics.js", "return [m.polymul([1, 2, 3], [4, -1]), m.polyFromRoots([[-1, 2], [-1, -2], [3, 0]])];")
    np.testing.assert_allclose(prods[0], np.polymul([1, 2, 3], [4, -1]))
    np.testing.assert_allclose(prods[1], np.real(np.poly([-1 + 2j, -1 - 2j, 3])), atol=1e-12)

    rng = np.random.default_rng(5)
    mats = [rng.normal(size=(n, n)) * s for n, s in ((2, 1.0), (3, 4.0), (4, 0.1), (5, 2.0))]
    expms = _call(page, "numerics.js", "return arg.map(([M, n]) => Array.from(m.expm(Float64Array.from(M), n)));",
                  [[M.ravel().tolist(), M.shape[0]] for M in mats])
    for M, E in zip(mats, expms):
        np.testing.assert_allclose(np.reshape(E, M.shape), scipy.linalg.expm(M), rtol=1e-9, atol=1e-12)
    charpolys = _call(page, "numerics.js", "return arg.map(([M, n]) => m.charpoly(Float64Array.from(M), n));",
                      [[M.ravel().tolist(), M.shape[0]] for M in mats])
    for M, c in zip(mats, charpolys):
        np.testing.assert_allclose(c, np.poly(M), rtol=1e-8, atol=1e-9)

    num, den, T = [2.0, 1.0], [1.0, 3.0, 2.5, 0.4], 0.05
    zoh = _call(page, "numerics.js", """const c = m.canonical(arg[0], arg[1]);
        const [Ad, Bd] = m.zoh(c.A, c.B, c.n, arg[2]);
        return { A: Array.from(c.A), B: Array.from(c.B), C: Array.from(c.C), Ad: Array.from(Ad), Bd: Array.from(Bd) };""",
                [num, den, T])
    n = len(den) - 1
    sysd = control.c2d(control.ss(np.reshape(zoh["A"], (n, n)), np.reshape(zoh["B"], (n, 1)),
                                  np.reshape(zoh["C"], (1, n)), 0.0), T, "zoh")
    np.testing.assert_allclose(np.reshape(zoh["Ad"], (n, n)), sysd.A, rtol=1e-10, atol=1e-13)
    np.testing.assert_allclose(zoh["Bd"], np.ravel(sysd.B), rtol=1e-10, atol=1e-13)
    canonical = control.ss(np.reshape(zoh["A"], (n, n)), np.reshape(zoh["B"], (n, 1)), np.reshape(zoh["C"], (1, n)), 0.0)
    for s in (0.7j, 0.3 + 2.0j, 5.0):   # the canonical form is num/den
        assert complex(canonical(s)) == pytest.approx(complex(control.tf(num, den)(s)), rel=1e-12)

    t = np.linspace(0.0, 12.0, 401)
    y = _call(page, "numerics.js", "return m.stepResponse(arg[0], arg[1], arg[2]);", [num, den, t.tolist()])
    np.testing.assert_allclose(y, control.step_response(control.tf(num, den), T=t).outputs, rtol=1e-8, atol=1e-10)
    got = _call(page, "numerics.js",
                "return [m.overshootPct(arg[1], 1), m.settlingTime(arg[0], arg[1], 1), m.steadyStateError(arg[1], 1)];",
                [t.tolist(), y])
    assert got[0] == pytest.approx(metrics.overshoot_pct(t, y, 1.0), rel=1e-12)
    assert got[1] == pytest.approx(metrics.settling_time(t, y, 1.0), rel=1e-12)
    assert got[2] == pytest.approx(metrics.steady_state_error(t, y, 1.0), rel=1e-12, abs=1e-15)


@pytest.mark.browser
@pytest.mark.parametrize("plant", ew.plants_data(), ids=lambda p: p["id"])
def test_loop_against_python(page: Any, plant: dict[str, Any]) -> None:
    positions = grid(plant, n_random=4)[:20]
    results = _call(page, "loop.js", """return arg[1].map((p) => { const r = m.compute(arg[0], p);
        return { ...r, sampled_stable: r.sampled.stable, radius: r.sampled.radius }; });""", [plant, positions])
    for pos, js in zip(positions, results):
        js = {k: (math.inf if v is None and k == "settling_time" else v) for k, v in js.items()}
        py = ew.reference(plant, pos)
        assert compare(js, py) == [], pos
    d = plant["defaults"]
    pid = list(ew.reference(plant, d)["pid_gains"])
    sampled = _call(page, "loop.js", "return m.sampledLoop(arg[0].num, arg[0].den, arg[1], arg[2], arg[3]);",
                    [plant, pid, d["sample_time"], d["t_final"]])
    py = ew.sampled_loop(control.tf(plant["num"], plant["den"]), pid, d["sample_time"], d["t_final"])
    assert sampled["radius"] == pytest.approx(py["radius"], rel=1e-8)
    assert sampled["stable"] == py["stable"] and len(sampled["y"]) == len(py["y"])
    if py["stable"]:
        np.testing.assert_allclose(sampled["y"], py["y"], rtol=1e-7, atol=1e-9)
    zeta, pole = _call(page, "loop.js", "return m.designPole(arg[0], arg[1]);", [d["overshoot_pct"], d["settling_time"]])
    assert complex(*pole) == pytest.approx(specs.design_pole(d["overshoot_pct"], d["settling_time"]), rel=1e-12)
    loop = control.tf(np.polymul(np.polymul([1.0, d["pd_zero"]], [1.0, d["pi_zero"]]), plant["num"]),
                      np.polymul([1.0, 0.0], plant["den"]))
    for sign in (1, -1):
        zeros, poles = [[z.real, z.imag] for z in loop.zeros()], [[p.real, p.imag] for p in loop.poles()]
        rules = sign * (1 if loop.num[0][0][0] * loop.den[0][0][0] > 0 else -1)
        js = _call(page, "loop.js", "return m.angleDeficiency(...arg);", [zeros, poles, pole, rules])
        py_angle = rootlocus.angle_deficiency(loop, complex(*pole), rules)
        both_at_180 = abs(abs(js) - 180.0) < 1e-9 and abs(abs(py_angle) - 180.0) < 1e-9  # -180 is 180
        assert js == pytest.approx(py_angle, abs=1e-9) or both_at_180, (sign, js, py_angle)


@pytest.mark.browser
@pytest.mark.parametrize("plant", ew.plants_data(), ids=lambda p: p["id"])
def test_views_draw_every_pole_and_zero_python_computes(page: Any, plant: dict[str, Any]) -> None:
    params = {k: plant["defaults"][k] for k in ew.PARAMS}
    drawn = _call(page, "views.js", """const loop = await window.load("loop.js"), canvas = await window.load("canvas.js");
        const res = loop.compute(arg[0], arg[1]);
        const make = () => { const c = document.createElement("canvas");
            c.style.cssText = "width:500px;height:300px;display:block"; document.body.append(c); return c; };
        const out = m.drawLocusPanel(make(), res, null, false);
        const range = m.drawStepPanel(make(), res, null);
        return { view: out.view, markers: out.frame.markers.map((k) => k.kind), labels: out.frame.labels.length,
                 note: out.note, range, ticks: canvas.ticks(-1, 1, 4) };""", [plant, params])
    py = ew.reference(plant, params)
    points = [*py["open_loop_poles"], *py["open_loop_zeros"], *py["closed_loop_poles"], py["design_pole"]]
    v = drawn["view"]
    for re_, im in points:
        assert v["x0"] <= re_ <= v["x1"] and v["y0"] <= im <= v["y1"], (re_, im, v)
    assert drawn["markers"].count("open-loop pole") == len(py["open_loop_poles"])
    assert sum(k.startswith("closed-loop pole") for k in drawn["markers"]) == len(py["closed_loop_poles"])
    assert drawn["markers"].count("closed-loop pole (hidden)") == len(py["hidden_poles"])
    assert drawn["markers"].count("design pole") == 2 and drawn["labels"] == 2
    finite = [y for y in py["y"] if math.isfinite(y)]
    if py["io_stable"]:
        assert drawn["range"]["y0"] <= min(finite + [0.0]) and drawn["range"]["y1"] >= max(finite + [1.0])
    assert drawn["ticks"] == [-1.0, -0.5, 0.0, 0.5, 1.0]


@pytest.mark.browser
def test_ui_accepts_typed_values_exactly_when_python_does(page: Any) -> None:
    plant = ew.plants_data()[0]
    t_final = plant["defaults"]["t_final"]
    texts = ["5,3", "-1,5", "0,01", "1e400", "1.5e2", "9", "0", "-0,01", "100", "12,5", ",75", "abc", "5,,3", "−2"]
    cases = [(name, text) for name in ew.PARAMS for text in texts]
    got = _call(page, "ui.js", "return arg[0].map(([n, t]) => m.checkTyped(n, t, arg[1], arg[2]));",
                [cases, t_final, plant])
    for (name, text), js in zip(cases, got):
        value = float(text.replace(",", ".", 1).replace("−", "-")) if re.fullmatch(
            r"[-−+]?(\d+[.,]?\d*|[.,]\d+)(e[-+]?\d+)?", text) else None
        try:
            expected = ew.check_param(name, value, t_final) if value is not None else None
        except ValueError:
            expected = None
        assert js.get("value") == expected, (name, text, js)
        if expected is None:
            assert "allowed" in js["error"], (name, text, js)
    mounted = _call(page, "ui.js", """const el = document.createElement("div");
        const s = document.createElement("script"); s.type = "application/json"; s.textContent = JSON.stringify(arg);
        el.append(s); document.body.append(el); const stop = m.mountStatic(el);
        const n = el.querySelectorAll("canvas").length; const r = el.coursekitExplorer.result();
        const out = [n, r.closed_loop_poles.length, m.PARAM_NAMES.length]; stop(); return out;""", ew.static_state())
    ref = ew.reference(plant, {k: plant["defaults"][k] for k in ew.PARAMS})
    assert mounted == [2, len(ref["closed_loop_poles"]), len(ew.PARAMS)]


@pytest.mark.browser
def test_the_shared_page_helper_fails_on_an_error_in_the_page(chromium: Any) -> None:
    # tests/conftest.py's browser_pages, which every browser test file's page comes from
    broken = "data:text/html,<title>x</title><script>throw new Error('boom in the page')</script>"
    with pytest.raises(AssertionError, match="boom in the page"):
        with browser_pages(chromium, TIMEOUT_MS) as pages:
            pages.open(broken, ready="document.readyState === 'complete'")
    with pytest.raises(AssertionError, match="console error: said in the console"):
        with browser_pages(chromium, TIMEOUT_MS) as pages:
            pages.open("data:text/html,<title>x</title><script>console.error('said in the console')</script>",
                       ready="document.readyState === 'complete'")
    with browser_pages(chromium, TIMEOUT_MS) as pages:   # console=False: only the uncaught errors count
        pages.open("data:text/html,<title>x</title><script>console.error('said')</script>", console=False,
                   ready="document.readyState === 'complete'")
