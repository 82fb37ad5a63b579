"""coursekit.views.explorer_widget: the one root-locus explorer, as a live widget and as a static embed.

* the widget's synced traits start at each plant version's defaults from
  :func:`coursekit.views.explorer_web.plants_data`, round-trip through the widget's
  state (what the frontend receives and sends back), and bad values raise a
  ``ValueError`` naming the parameter;
* :func:`~coursekit.views.explorer_widget.explorer` returns the static embed without a
  live kernel and the widget with one (``COURSEKIT_LIVE_WIDGETS``);
* the static HTML carries exactly the plant data of ``plants_data()`` in its JSON child,
  imports the module from the book's ``_static/``, and neither its inline script nor the
  module types a published number;
* :mod:`coursekit.sphinx_offline` ships the module once;
* (browser) in JupyterLab the explorer cell of chapter 5 renders the widget from the same
  module and a slider move from the page reaches Python; in the built book every explorer
  of chapter 5 mounts from ``_static/coursekit-explorer.js``.
"""

from __future__ import annotations

import json
import math
import re
from html.parser import HTMLParser
from pathlib import Path
from typing import Any

import pytest

from coursekit import sphinx_offline
from coursekit.views import explorer_web, live
from coursekit.views import explorer_widget as ew

ROOT = Path(__file__).resolve().parent.parent
PLANTS = explorer_web.plants_data()
IDS = [p["id"] for p in PLANTS]


def _widget_state(w: Any) -> dict[str, Any]:
    """The traits as the frontend receives them (ipywidgets' JSON state)."""
    return json.loads(json.dumps(w.get_state()))


# --------------------------------------------------------------------------- the widget


def test_plants_are_the_three_versions_with_their_defaults():
    assert len(PLANTS) >= 3 and len(set(IDS)) == len(IDS)
    for p in PLANTS:
        assert set(ew.PARAMS) | {"t_final"} <= set(p["defaults"]), p["id"]


@pytest.mark.parametrize("plant_id", IDS)
def test_widget_starts_at_the_plant_defaults(plant_id):
    w = ew.RootLocusExplorer(plant_id)
    plant = next(p for p in PLANTS if p["id"] == plant_id)
    assert w.plant_id == plant_id and w.plant == plant
    for k in ew.PARAMS:
        assert getattr(w, k) == pytest.approx(plant["defaults"][k], rel=1e-15), k
    state = _widget_state(w)
    assert state["plants"] == json.loads(json.dumps(PLANTS))
    assert state["_esm"] == explorer_web.bundle()  # the module itself, as one file
    kd = plant["defaults"]["gain"]
    a, b = plant["defaults"]["pd_zero"], plant["defaults"]["pi_zero"]
    assert w.pid_gains() == pytest.approx((kd * (a + b), kd * a * b, kd), rel=1e-12)
    assert w.params() == {k: plant["defaults"][k] for k in ew.PARAMS}
    assert w.update_kwargs()["t_final"] == plant["defaults"]["t_final"]
    assert "sample_time" not in w.update_kwargs()


def test_default_plant_is_the_first():
    assert ew.RootLocusExplorer().plant_id == IDS[0]


def test_traits_round_trip_through_the_frontend_state():
    w = ew.RootLocusExplorer(IDS[0])
    w.pd_zero, w.pi_zero, w.gain, w.sample_time = 4.25, 0.3, 2.5, 0.01
    w.plant_id = IDS[1]
    state = _widget_state(w)
    assert (state["pd_zero"], state["pi_zero"], state["gain"], state["sample_time"]) == (4.25, 0.3, 2.5, 0.01)
    assert state["plant_id"] == IDS[1]
    # what the page sends back after a drag lands in Python
    other = ew.RootLocusExplorer(IDS[0])
    other.set_state({"pd_zero": 6.5, "gain": -1.25, "sample_time": 0.02, "plant_id": IDS[2],
                     "message": "dragged"})
    assert (other.pd_zero, other.gain, other.sample_time, other.plant_id, other.message) == (
        6.5, -1.25, 0.02, IDS[2], "dragged")
    assert other.params()["pd_zero"] == 6.5
    # a cell continues from there
    again = ew.RootLocusExplorer(other.plant_id, **other.params())
    assert {k: getattr(again, k) for k in ew.PARAMS} == {k: getattr(other, k) for k in ew.PARAMS}


def test_a_cell_continues_from_the_position_on_screen():
    import numpy as np

    from coursekit.design import explorer

    w = ew.RootLocusExplorer("robot-corrected")
    w.set_state({"pd_zero": 4.0, "gain": 3.5})                   # as after a drag
    model = next(m for m in explorer.models() if f"{m.plant.key}-{m.version}" == "robot-corrected")
    state = explorer.update(model, **w.update_kwargs())
    assert state.pd_zero == 4.0 and state.gain == 3.5
    ref = w.reference()
    poles = np.array([complex(*p) for p in ref["closed_loop_poles"]])
    assert np.allclose(np.sort_complex(poles), np.sort_complex(state.closed_loop_poles), rtol=1e-12)
    assert ref["pid_gains"] == pytest.approx(list(w.pid_gains()), rel=1e-12)
    assert ref["sampled"]["sample_time"] == w.sample_time


def test_reset_returns_to_the_starting_design():
    w = ew.RootLocusExplorer(IDS[0], pd_zero=1.0, gain=9.0)
    assert (w.pd_zero, w.gain) == (1.0, 9.0)
    w.reset(IDS[1])
    assert w.plant_id == IDS[1]
    assert {k: getattr(w, k) for k in ew.PARAMS} == {k: PLANTS[1]["defaults"][k] for k in ew.PARAMS}


@pytest.mark.parametrize(("name", "bad"), [
    ("pd_zero", math.nan), ("pi_zero", math.inf), ("pd_zero", "5,3"), ("gain", math.nan),
    ("sample_time", 0.0), ("sample_time", -0.005), ("settling_time", 0.0), ("overshoot_pct", 0.0),
    ("overshoot_pct", 100.0),
])
def test_bad_values_raise_naming_the_parameter(name, bad):
    w = ew.RootLocusExplorer(IDS[0])
    before = getattr(w, name)
    with pytest.raises(ValueError, match=name):
        setattr(w, name, bad)
    assert getattr(w, name) == before  # nothing changed
    with pytest.raises(ValueError, match=name):
        ew.RootLocusExplorer(IDS[0], **{name: bad})
    with pytest.raises(ValueError, match=name):
        ew.explorer_html(IDS[0], **{name: bad})


def test_a_zero_or_negative_gain_is_a_position_not_an_error():
    w = ew.RootLocusExplorer(IDS[0])
    w.gain = 0.0
    assert w.pid_gains() == (0.0, 0.0, 0.0)
    w.gain = -2.0
    assert w.pid_gains()[2] == -2.0


def test_bad_plant_and_names_raise():
    with pytest.raises(ValueError, match="plant_id"):
        ew.RootLocusExplorer("robot as printed")
    w = ew.RootLocusExplorer(IDS[0])
    with pytest.raises(ValueError, match="plant_id"):
        w.plant_id = "nope"
    assert w.plant_id == IDS[0]
    with pytest.raises(ValueError, match="values must be among"):
        ew.RootLocusExplorer(IDS[0], kp=1.0)
    with pytest.raises(ValueError, match="values must be among"):
        ew.explorer(IDS[0], t_final=3.0)


# --------------------------------------------------------------------------- live or static


def test_explorer_is_static_without_a_live_kernel_and_the_widget_with_one(monkeypatch):
    monkeypatch.setenv(live.LIVE_ENV, "0")
    static = ew.explorer(IDS[1], gain=2.0)
    assert isinstance(static, ew.StaticExplorer)
    assert static._repr_html_() == ew.explorer_html(IDS[1], gain=2.0)
    assert IDS[1] in repr(static)
    monkeypatch.setenv(live.LIVE_ENV, "1")
    widget = ew.explorer(IDS[1], gain=2.0)
    assert isinstance(widget, ew.RootLocusExplorer) and widget.gain == 2.0 and widget.plant_id == IDS[1]
    bundle = widget._repr_mimebundle_()
    data = bundle[0] if isinstance(bundle, tuple) else bundle
    assert "application/vnd.jupyter.widget-view+json" in data


def test_live_kernel_guess(monkeypatch):
    monkeypatch.delenv(live.LIVE_ENV, raising=False)
    monkeypatch.delenv("JPY_SESSION_NAME", raising=False)
    assert not live.live_kernel()                     # a plain Python process
    monkeypatch.setenv("JPY_SESSION_NAME", "notebooks/05_root_locus_design.ipynb")
    monkeypatch.setattr(live, "_parent_command", lambda: "python -m jupyter nbconvert --execute")
    assert not live.live_kernel()  # nbconvert sets JPY_SESSION_NAME too, but has no frontend
    monkeypatch.setattr(live, "_parent_command", lambda: "/usr/bin/python3 .venv/bin/jupyter-lab")
    assert live.live_kernel()
    monkeypatch.setenv(live.LIVE_ENV, "0")
    assert not live.live_kernel()
    monkeypatch.setenv(live.LIVE_ENV, "1")
    assert live.live_kernel()


# --------------------------------------------------------------------------- the static embed


class _Parts(HTMLParser):
    """The explorer divs, their JSON children and the inline scripts of an HTML fragment."""

    def __init__(self) -> None:
        super().__init__()
        self.divs: list[dict[str, str | None]] = []
        self.scripts: list[tuple[str | None, str]] = []
        self._script: str | None = None
        self._buf: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        if tag == "div" and "ck-explorer" in (a.get("class") or "").split():
            self.divs.append(a)
        if tag == "script":
            self._script, self._buf = a.get("type"), []

    def handle_data(self, data: str) -> None:
        if self._script is not None:
            self._buf.append(data)

    def handle_endtag(self, tag: str) -> None:
        if tag == "script" and self._script is not None:
            self.scripts.append((self._script, "".join(self._buf)))
            self._script = None


def _parts(fragment: str) -> _Parts:
    p = _Parts()
    p.feed(fragment)
    return p


@pytest.mark.parametrize("plant_id", IDS)
def test_static_html_carries_the_plant_data(plant_id):
    fragment = ew.explorer_html(plant_id)
    parts = _parts(fragment)
    assert len(parts.divs) == 1 and parts.divs[0]["data-plant"] == plant_id
    assert parts.divs[0]["aria-label"]
    (kind_json, text), (kind_module, module) = parts.scripts
    assert (kind_json, kind_module) == ("application/json", "module")
    data = json.loads(text)
    assert data["plants"] == json.loads(json.dumps(PLANTS))      # every version, as coursekit gives it
    assert data["plant_id"] == plant_id
    defaults = next(p for p in PLANTS if p["id"] == plant_id)["defaults"]
    assert {k: data[k] for k in ew.PARAMS} == {k: defaults[k] for k in ew.PARAMS}
    assert f'import("{ew.STATIC_URL}")' in module and "mountStatic" in module
    assert "</" not in text and "<!--" not in text                # cannot end its script early
    assert ew.explorer_html(plant_id) == fragment                   # the same bytes every run


def test_static_values_and_url():
    data = json.loads(_parts(ew.explorer_html(IDS[0], pd_zero=2.0, sample_time=0.02,
                                              url="/x.js")).scripts[0][1])
    assert (data["pd_zero"], data["sample_time"]) == (2.0, 0.02)
    assert data["pi_zero"] == PLANTS[0]["defaults"]["pi_zero"]
    assert 'import("/x.js")' in ew.explorer_html(IDS[0], url="/x.js")


def test_script_json_escapes_markup():
    from coursekit.views import embed

    text = embed.script_json({"label": "</script><!-- & -->"})
    assert "<" not in text and ">" not in text and "&" not in text
    assert json.loads(text) == {"label": "</script><!-- & -->"}
    with pytest.raises(ValueError):
        embed.script_json({"x": float("nan")})       # no NaN in the page's JSON


def test_the_mount_script_mounts_each_kind_with_its_export_and_refuses_bad_input():
    from coursekit.views import embed

    text = embed.mount_script("studio", "../_static/s.js", what="The design studio", mount="mountStudioStatic")
    assert 'querySelectorAll("div.ck-studio:not([data-ck-mounted])")' in text and 'import("../_static/s.js")' in text
    assert "m.mountStudioStatic(el)" in text and '"The design studio could not start: "' in text
    assert "m.mountStatic(el)" in embed.mount_script("twin", "x.js", what="The twin explorer")
    for bad in ({"kind": "ck-x"}, {"mount": "a.b"}, {"url": 'x.js"); alert(1); ("'}):
        args = {"kind": "x", "url": "x.js", "mount": "mountStatic", **bad}
        with pytest.raises(ValueError, match=next(iter(bad))):
            embed.mount_script(args["kind"], args["url"], what="X", mount=args["mount"])


_JS_NUMBER = re.compile(r"(?<![\w.$])(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?(?![\w.])")


def _js_hits(source: str) -> list[tuple[str, list[str]]]:
    """Numeric literals of a script equal to a distinctive published number (tests/test_sources.py's
    index). Only literals of three or more significant digits count, as for numeric strings there:
    two-digit numbers (0.45 of a star's radius, 0.95 of a balancing rule) are layout and numerics
    constants everywhere, while every plant coefficient and design value the sources print that the
    explorer uses (5.3277, 0.8401, 91.4209, 1.3088, 9.998 ...) has at least three. The explicit
    exceptions of tests/test_sources.py (ALLOWED) apply as to a module under views/."""
    from test_sources import _allowed, _key, _significant_digits, published_index

    index = published_index()
    return [(m.group(0), index[_key(float(m.group(0)))]) for m in _JS_NUMBER.finditer(source)
            if _significant_digits(m.group(0)) >= 3 and _key(float(m.group(0))) in index
            and _allowed(float(m.group(0)), "views/explorer_web/explorer.js") is None]


def test_no_published_number_is_typed_in_the_javascript():
    module = _parts(ew.explorer_html(IDS[0])).scripts[1][1]
    assert _js_hits(module) == []
    assert _js_hits(explorer_web.bundle()) == []
    # the check can fail: a published number typed in a script is found
    published = PLANTS[0]["defaults"]["pd_zero"]
    assert _js_hits(f"const z = {published!r};")


def test_sphinx_offline_ships_the_module_once(tmp_path):
    target = sphinx_offline.copy_explorer(tmp_path / "_static")
    assert target == tmp_path / "_static" / "coursekit-explorer.js"
    assert target.read_text(encoding="utf-8") == explorer_web.bundle() == ew.RootLocusExplorer._esm
    assert ew.ESM_PATH == sphinx_offline.EXPLORER_JS == explorer_web.EXPLORER_JS.resolve()
    assert ew.STATIC_URL == "../_static/" + sphinx_offline.EXPLORER_STATIC
    with pytest.raises(RuntimeError, match="missing"):
        sphinx_offline.copy_explorer(tmp_path, tmp_path / "none.js")


def test_the_package_data_ships_the_module():
    text = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    assert '"views/explorer_web/*.js"' in text
    assert "plotly" not in text


# --------------------------------------------------------------------------- in a browser


def _browser(chromium: Any) -> Any:
    return chromium.require()


_FIND_WIDGET = """\
import gc
from coursekit.views.explorer_widget import RootLocusExplorer
w = [o for o in gc.get_objects() if isinstance(o, RootLocusExplorer)][-1]
print(f"pd_zero={w.pd_zero!r} plant={w.plant_id}")"""


_API = ("(sel) => [...document.querySelectorAll(sel + ' *')].find((e) => e.coursekitExplorer)"
        ".coursekitExplorer")


def _lab_bench() -> Any:
    """``benchmarks/live_explorer_latency.py``: its JupyterLab and notebook helpers."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("live_explorer_latency",
                                                  ROOT / "benchmarks" / "live_explorer_latency.py")
    assert spec and spec.loader
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    return bench


@pytest.mark.browser
def test_lab_runs_the_same_module_live(chromium):
    """A smoke test of JupyterLab on a copy of chapter 5: the explorer cell shows the widget, a
    key press and a drag on the s-plane move its PD zero, Python reads where the zero was dragged
    to, and a value set in Python moves the page. Every step waits for the state it needs (the
    cell's output area in the page, the widget mounted, a parameter changed), never for a time;
    a refused value typed in the page ('1e400' as the gain) leaves Python's trait as it was;
    how fast a move redraws is measured by the benchmark, not here."""
    browser = _browser(chromium)
    bench = _lab_bench()
    deadline = bench.STEP_DEADLINE_MS
    root = "[data-bench=explorer]"
    param = f"([sel, name]) => ({_API})(sel).params()[name]"
    changed = f"([sel, name, old]) => ({_API})(sel).params()[name] !== old"
    with bench.jupyter_lab() as (url, _name):
        page = bench.open_explorer(browser, url)
        try:
            page.wait_for_function(f"(sel) => !!({_API})(sel)", arg=root, timeout=deadline)
            assert page.evaluate(f"(sel) => ({_API})(sel).plant().id", root) == "robot-published"
            # a key press on the PD zero's slider moves the zero
            before = page.evaluate(param, [root, "pd_zero"])
            page.locator(f"{root} input[type=range]").first.focus()
            page.keyboard.press("ArrowRight")
            page.wait_for_function(changed, arg=[root, "pd_zero", before], timeout=deadline)
            # a drag of the zero's handle on the s-plane moves it again
            start = page.evaluate(param, [root, "pd_zero"])
            at = page.evaluate(bench._ZERO_AT, root)
            page.mouse.move(float(at["x"]), float(at["y"]))
            page.mouse.down()
            page.mouse.move(float(at["x"]) - 12.0, float(at["y"]), steps=3)
            page.wait_for_function(changed, arg=[root, "pd_zero", start], timeout=deadline)
            page.mouse.up()
            # the drag's last moves may still be queued for an animation frame: wait until two
            # frames in a row see the same zero (polling is per frame), then read it
            page.wait_for_function(f"""([sel]) => {{
                const v = ({_API})(sel).params().pd_zero, last = window.__ckLastZero;
                window.__ckLastZero = v;
                return last === v;
            }}""", arg=[root], timeout=deadline)
            dragged = page.evaluate(param, [root, "pd_zero"])
            assert abs(dragged - start) > 1e-3                       # the zero moved on the s-plane
            # Python reads the dragged value (the page's state reaches the kernel before the cell)
            bench.run_cell(page, _FIND_WIDGET, "python")
            out = page.locator("[data-bench=python] .jp-OutputArea-output").first
            out.wait_for(timeout=deadline)
            page.wait_for_function("() => /plant=/.test(document.querySelector("
                                   "'[data-bench=python] .jp-OutputArea-output').innerText)",
                                   timeout=deadline)
            text = out.inner_text()
            assert text.startswith("pd_zero=") and "plant=robot-published" in text, text
            assert float(text.split()[0].split("=")[1]) == pytest.approx(dragged, rel=1e-12)
            bench.run_cell(page, "w.gain = 2.5", "set-gain")          # Python moves the page
            page.wait_for_function(f"(sel) => ({_API})(sel).params().gain === 2.5", arg=root,
                                   timeout=deadline)
            # a refused value typed in the page reaches no trait: Python keeps the last good one
            box = page.locator(f"{root} input[type=text]").nth(2)            # the gain's box
            box.fill("1e400")
            page.wait_for_function(f"(sel) => document.querySelectorAll(sel + ' input[type=text]')[2]"
                                   ".getAttribute('aria-invalid') === 'true'", arg=root, timeout=deadline)
            assert "not a finite number" in page.locator(f"{root} .ckx-ferr").nth(2).inner_text()
            bench.run_cell(page, "print(f'gain={w.gain!r}')", "read-gain")
            page.wait_for_function("() => /gain=/.test(document.querySelector("
                                   "'[data-bench=read-gain] .jp-OutputArea-output')?.innerText || '')",
                                   timeout=deadline)
            text = page.locator("[data-bench=read-gain] .jp-OutputArea-output").first.inner_text()
            assert text.strip() == "gain=2.5", text
            assert page._ck_errors == []
            assert page.locator(f"{root} .ck-explorer-fallback").count() == 0   # the widget, not the embed
            page.locator(root).screenshot(path=str(_screenshot_dir() / "05_explorer_lab.png"))
            _studio_round_trip(bench, page, deadline)
        finally:
            page.close()


_STUDIO_API = ("(sel) => [...document.querySelectorAll(sel + ' *')].find((e) => e.coursekitStudio)"
               "?.coursekitStudio")


def _studio_round_trip(bench: Any, page: Any, deadline: float) -> None:
    """The design studio in the same Lab session: the widget renders the studio's module, a
    controller set from Python reaches the page, a gain typed in the page (a decimal comma)
    reaches Python, and ``controller()`` is that design as a transfer function."""
    root = "[data-bench=studio]"
    bench.run_cell(page, "from coursekit.views.studio_widget import DesignStudio\n"
                         "import control\nstudio_w = DesignStudio('robot-corrected')\nstudio_w", "studio")
    page.wait_for_function(f"(sel) => !!({_STUDIO_API})(sel)?.result()", arg=root, timeout=deadline)
    bench.run_cell(page, "studio_w.set_controller(control.tf([-2.0, -20.0], [1.0, 0.0]))", "studio-set")
    page.wait_for_function(f"""(sel) => {{ const s = ({_STUDIO_API})(sel).state().compensator;
        return s.gain === -2 && s.zeros.length === 1 && Math.abs(s.zeros[0][0] + 10) < 1e-12; }}""",
                           arg=root, timeout=deadline)
    page.wait_for_function(f"(sel) => ({_STUDIO_API})(sel).result().gain === -2", arg=root, timeout=deadline)
    page.locator(f"{root} input[id$='-gain']").fill("-3,5")
    page.wait_for_function(f"(sel) => ({_STUDIO_API})(sel).result().gain === -3.5", arg=root, timeout=deadline)
    bench.run_cell(page, "c = studio_w.controller()\nprint(f'gain={studio_w.compensator[\"gain\"]!r} "
                         "num={c.num[0][0].tolist()} den={c.den[0][0].tolist()}')", "studio-read")
    page.wait_for_function("() => /gain=/.test(document.querySelector("
                           "'[data-bench=studio-read] .jp-OutputArea-output')?.innerText || '')", timeout=deadline)
    text = page.locator("[data-bench=studio-read] .jp-OutputArea-output").first.inner_text().strip()
    assert text == "gain=-3.5 num=[-3.5, -35.0] den=[1.0, 0.0]", text
    assert page.locator(f"{root} .ck-studio-fallback").count() == 0
    assert page._ck_errors == []
    page.locator(root).screenshot(path=str(_screenshot_dir() / "studio_lab.png"))


def _screenshot_dir() -> Path:
    d = ROOT / "_build" / "screenshots"
    d.mkdir(parents=True, exist_ok=True)
    return d


@pytest.mark.browser
def test_book_page_mounts_every_explorer(chromium, built_book):
    """The built chapter 5: every ``div.ck-explorer`` mounts from the shipped module, also at 390 px."""
    from conftest import browser_pages, screenshot_element, serve_directory

    page_rel = "notebooks/05_root_locus_design.html"
    html_dir = built_book.html_dir
    assert (html_dir / "_static" / "coursekit-explorer.js").is_file()
    with serve_directory(html_dir, name="book-http-explorer") as base, browser_pages(chromium, 30_000) as pages:
        for name, (width, height), touch in (("desktop", (1280, 900), False), ("phone", (390, 844), True)):
            scripts: list[str] = []
            page = pages.open(base + page_rel, width=width, height=height, touch=touch, console=False, scripts=scripts)
            n = page.locator("div.ck-explorer").count()
            assert n >= 1
            page.wait_for_function("(n) => document.querySelectorAll('div.ck-explorer[data-ck-mounted]').length"
                                   " === n && !document.querySelector('.ck-explorer-fallback')", arg=n)
            assert pages.errors == [], pages.errors
            assert sum(u.endswith("/_static/coursekit-explorer.js") for u in scripts) == 1
            first = page.locator("div.ck-explorer").first
            first.scroll_into_view_if_needed()
            screenshot_element(first, _screenshot_dir() / f"05_explorer_book_{name}.png")



@pytest.mark.parametrize(("name", "bad", "words"), [
    ("gain", float("1e400"), "finite"), ("sample_time", 9.0, "t_final"),
    ("sample_time", "1e400", "finite"),
])
def test_python_refuses_what_the_page_refuses(name, bad, words):
    w = ew.RootLocusExplorer(IDS[0])
    before = getattr(w, name)
    with pytest.raises(ValueError, match=f"{name}.*{words}|{words}.*{name}"):
        setattr(w, name, bad)
    assert getattr(w, name) == before
    with pytest.raises(ValueError, match=name):
        ew.RootLocusExplorer(IDS[0], **{name: bad})
    with pytest.raises(ValueError, match=name):
        ew.explorer_html(IDS[0], **{name: bad})
    w.sample_time = PLANTS[0]["defaults"]["t_final"]  # the longest allowed
    assert w.sample_time == PLANTS[0]["defaults"]["t_final"]
