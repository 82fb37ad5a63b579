"""Chapter 7's twin explorer: the state (coursekit.views.twin_web.state), its page (twin_explorer.js
and the modules it imports) and its two hosts (coursekit.views.twin_web_widget).

Python side: the page's JSON builds, for the default state and for every law and micro-step mode,
exactly the config :func:`~coursekit.views.twin_web.state.state_config` writes (the page's rule,
written out here in Python); bad states are refused naming the field; the widget's traits start
at the default state, round-trip through the frontend's state, refuse a bad value leaving
everything as it was, and its run is ``sim.twin.run`` of its state; the static embed carries the
JSON and imports the module from ``_static/``; the module types no published number;
``sphinx_offline`` writes both bundles.

Browser side (``@pytest.mark.browser``): the static embed on a served page (no kernel) is moved
like a student moves it (typing a gain with a decimal comma, dragging a slider, choosing a law
and a micro-step mode, typing a push, switching the noise on); after each move the test waits
until the page has run the new state (a condition, never a time), then checks that the page's
config is ``state_config`` of that state and its run is ``sim.twin.run``'s within the tolerances
of ``tests/test_twin_web.py`` (same ticks, fall, engage and stop times); the verdict line gives
the run's events; bad input is reported next to its field while the last run stays; screenshots
at 1280 and 390 px, every control inside the viewport, none overlapping another, each at least
44 px tall. The live widget is driven in JupyterLab on a copy of chapter 7: Python sets a trait
and the page follows; a value typed in the page reaches Python.
"""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from coursekit import sphinx_offline
from coursekit.sim import twin
from coursekit.views import embed, live, twin_web
from coursekit.views import twin_web_widget as tww
from coursekit.views.twin_web import state as ts
from conftest import BrowserPages, browser_pages  # tests/conftest.py

ROOT = Path(__file__).resolve().parent.parent
TIMEOUT_MS = 60_000


def like_page(data: dict[str, Any], state: dict[str, Any]) -> dict[str, Any]:
    """The page's rule (twin_state.js's configFor) written in Python: the template, the law's options and
    law config for the mode, the gains at their paths (the digits a law keeps), the noise's draws."""
    s = ts.check_state(state)
    law = next(entry for entry in data["laws"] if entry["id"] == s["law"])
    cfg = copy.deepcopy(data["template"])
    cfg["scenario"].update(duration=s["duration"], initial_tilt=s["initial_tilt"],
                           push={"start": s["push_start"], "duration": s["push_duration"], "force": s["push_force"]}
                           if s["push_force"] != 0 else None)
    cfg["hardware"].update(microstep=s["microstep"], wiring_sign=s["wiring_sign"])
    cfg["options"] = copy.deepcopy(law["options"])
    cfg["law"] = copy.deepcopy(law["law"][str(s["microstep"])])
    for g in law["gains"]:
        node = cfg
        for key in g["path"][:-1]:
            node = node[key]
        v = s["gains"][g["name"]]
        node[g["path"][-1]] = float(f"{v:.{g['digits']}g}") if g["digits"] else v
    n = round(s["duration"] / cfg["hardware"]["loop_period"])
    cfg["imu"].update(noise=s["noise"], draws=data["draws"][: 3 * (n + 1)] if s["noise"] else None)
    return cfg


# =========================================================================== the state, in Python


def test_the_json_is_what_config_gives_for_the_default_state() -> None:
    start = ts.static_state()
    text = json.dumps(start, allow_nan=False)
    assert json.loads(text) == start
    data = start.pop("data")
    assert start.pop("message") == ""
    assert start == ts.default_state() == ts.check_state({})
    want = twin_web.config(twin.Scenario(5.0, 3.0), twin.Hardware(microstep=4), twin_web.state.st.CONFIGS["stability"])
    assert like_page(data, start) == ts.state_config(start) == want
    assert [law["id"] for law in data["laws"]] == list(ts.LAW_IDS)
    assert data["microsteps"] == list(twin.MICROSTEPS)
    assert len(data["draws"]) == 3 * (round(ts.DURATION_MAX / twin.Hardware().loop_period) + 1)


@pytest.mark.parametrize("law_id", ts.LAW_IDS)
@pytest.mark.parametrize("microstep", (1, 8, 16))
def test_every_law_and_mode_builds_state_config(law_id: str, microstep: int) -> None:
    data = ts.explorer_data()
    gains = {k: 0.9 * v + 0.123456789012345 for k, v in ts.gains_of(law_id).items()}
    state = {"law": law_id, "gains": gains, "microstep": microstep, "noise": microstep == 16, "wiring_sign": 1,
             "push_force": -2.0, "push_start": 0.5, "push_duration": 0.2, "duration": 2.0, "initial_tilt": -4.0}
    assert like_page(data, state) == ts.state_config(state)


def test_the_gains_are_the_designs_and_reach_the_run() -> None:
    from coursekit.studies import balancing as bl

    assert ts.gains_of("listing") == dict(zip(("kp", "ki", "kd"), twin_web.state.st.CONFIGS["stability"].stability_gains))
    cascade = bl.law_for("cascade", 8)
    assert ts.gains_of("cascade") == {"kp": cascade.inner.kp, "ki": cascade.inner.ki, "kd": cascade.inner.kd,
                                      "outer_kp": cascade.outer_kp, "outer_ki": cascade.outer_ki}
    lqr = bl.law_for("LQR", 8)
    assert list(ts.gains_of("lqr").values()) == list(lqr.K)
    _, _, options, law = ts.state_arguments({"law": "cascade", "gains": {"outer_ki": 0.25}})
    assert law.outer_ki == 0.25 and law.inner.kp == cascade.inner.kp and options == bl.options_for("cascade")
    _, _, options, law = ts.state_arguments({"law": "listing-cascade", "gains": {"kp": 7.0, "speed_ki": 0.01}})
    assert law is None and options.stability_gains == (7.0, 1.0, 2.0) and options.speed_gains[1] == 0.01
    assert options.speed_status
    # a gain changes the run: the page has something to show
    a, b = ts.state_run({}), ts.state_run({"gains": {"kp": 6.0}})
    assert not np.array_equal(a.tilt, b.tilt)


@pytest.mark.parametrize(("state", "field"), [
    ({"law": "pid"}, "law"), ({"gains": {"kp": math.nan}}, "gains.kp"), ({"gains": {"kp": "12"}}, "gains.kp"),
    ({"gains": {"kp": math.inf}}, "gains.kp"), ({"gains": {"speed_kp": 1.0}}, "gains"), ({"microstep": 3}, "microstep"),
    ({"microstep": True}, "microstep"), ({"wiring_sign": 0}, "wiring_sign"), ({"noise": 1}, "noise"),
    ({"initial_tilt": 80.0}, "initial_tilt"), ({"push_start": -0.1}, "push_start"), ({"push_duration": 0.0}, "push_duration"),
    ({"push_force": 1.0, "push_start": 4.95}, "push_start + push_duration"), ({"duration": 0.001}, "duration"),
    ({"duration": 10.5}, "duration"), ({"duration": float("1e400")}, "duration"), ({"colour": 1}, "unknown keys"),
])
def test_bad_states_are_refused_naming_the_field(state: dict[str, Any], field: str) -> None:
    with pytest.raises(ValueError, match=field.replace("+", r"\+")):
        ts.check_state(state)
    with pytest.raises(ValueError, match=field.replace("+", r"\+")):
        tww.twin_explorer_html(**state)


def test_edges_that_are_allowed() -> None:
    assert ts.check_state({"push_force": 2.0, "push_start": 4.9, "push_duration": 0.1})["push_start"] == 4.9
    assert ts.check_state({"push_force": 0.0, "push_start": 9.0})["push_start"] == 9.0    # no push, nothing ends late
    assert ts.check_state({"duration": ts.DURATION_MAX})["duration"] == ts.DURATION_MAX
    assert ts.check_state({"gains": {"kp": -3.0}})["gains"]["kp"] == -3.0   # the firmware's setPID clamps it
    assert ts.check_state({"law": "lqr"})["gains"] == ts.gains_of("lqr")


# =========================================================================== the widget and the embed


def _frontend(w: Any) -> dict[str, Any]:
    return json.loads(json.dumps(w.get_state()))


def test_widget_starts_at_the_default_state_with_the_bundle() -> None:
    w = tww.TwinExplorer()
    assert w.state() == ts.default_state()
    front = _frontend(w)
    assert front["_esm"] == twin_web.bundle()
    assert front["data"] == json.loads(json.dumps(ts.explorer_data()))
    assert {k: front[k] for k in ts.STATE_KEYS} == json.loads(json.dumps(ts.default_state()))


def test_widget_traits_round_trip_and_run() -> None:
    w = tww.TwinExplorer(law="cascade", microstep=8)
    assert w.gains == ts.gains_of("cascade")
    w.initial_tilt = 5.0
    w.update(push_force=2.0, push_start=6.0, push_duration=0.1, duration=8.0)
    front = _frontend(w)
    assert (front["initial_tilt"], front["push_start"], front["duration"]) == (5.0, 6.0, 8.0)
    # what the page sends back after a student's moves (all the traits at once)
    w.set_state({"law": "lqr", "gains": ts.gains_of("lqr"), "microstep": 16, "noise": True})
    assert (w.law, w.microstep, w.noise) == ("lqr", 16, True)
    ref = twin_web.reference(ts.state_run(w.state()))
    assert w.reference() == ref and w.config() == ts.state_config(w.state())
    assert isinstance(w.run(), twin.TwinRun) and w.describe()
    w.law = "listing"                             # from Python: the gains follow the law
    assert w.gains == ts.gains_of("listing")
    w.gains = {"kp": 9.0, "ki": 1.0, "kd": 2.0}
    w.law = "thesis-pid"                          # the same gain names: still the new law's own gains
    assert w.gains == ts.gains_of("thesis-pid")
    w.update(law="root-locus", gains={"kp": -40.0})
    assert w.gains == {**ts.gains_of("root-locus"), "kp": -40.0}
    w.set_state({"law": "listing", "gains": {"kp": 3.0, "ki": 1.0, "kd": 2.0}})   # the page's law and gains
    assert w.gains == {"kp": 3.0, "ki": 1.0, "kd": 2.0}
    w.reset()
    assert w.state() == ts.default_state()


@pytest.mark.parametrize(("name", "bad", "words"), [
    ("microstep", 3, "microstep"), ("initial_tilt", 85.0, "initial_tilt"), ("duration", 20.0, "duration"),
    ("gains", {"kp": math.nan}, "gains.kp"), ("law", "fuzzy", "law"), ("push_duration", -1.0, "push_duration"),
])
def test_widget_refuses_a_bad_value_and_keeps_its_state(name: str, bad: Any, words: str) -> None:
    w = tww.TwinExplorer()
    before = w.state()
    with pytest.raises(ValueError, match=words):
        setattr(w, name, bad)
    assert w.state() == before
    with pytest.raises(ValueError, match=words):
        tww.TwinExplorer(**{name: bad})


def test_widget_refuses_a_push_past_the_end_from_the_page() -> None:
    w = tww.TwinExplorer()
    before = w.state()
    with pytest.raises(ValueError, match="push"):
        w.set_state({"push_force": 2.0, "push_start": 4.95})
    assert w.state() == before
    with pytest.raises(ValueError, match="push"):
        w.update(push_force=2.0, push_start=4.95)
    assert w.state() == before


def test_explorer_is_static_without_a_kernel_and_live_with_one(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(live.LIVE_ENV, "0")
    static = tww.twin_explorer(law="cascade")
    assert isinstance(static, tww.StaticTwinExplorer) and "cascade" in repr(static)
    html = static._repr_html_()
    assert html == tww.twin_explorer_html(law="cascade")
    assert 'class="ck-twin"' in html and f'import("{tww.STATIC_URL}")' in html and "mountStatic" in html
    embedded = json.loads(html.split('<script type="application/json">')[1].split("</script>")[0])
    assert embedded == json.loads(json.dumps(ts.static_state(law="cascade")))
    monkeypatch.setenv(live.LIVE_ENV, "1")
    widget = tww.twin_explorer(law="cascade")
    assert isinstance(widget, tww.TwinExplorer) and widget.law == "cascade"


def test_no_published_number_is_typed_in_the_javascript() -> None:
    from test_explorer_widget import _js_hits

    assert _js_hits(twin_web.bundle()) == []
    assert _js_hits(embed.mount_script("twin", "x.js", what="The twin explorer")) == []
    assert _js_hits("const kp = 9.7289;")      # the thesis's Kp, typed: found


def test_sphinx_offline_writes_every_bundle(tmp_path: Path) -> None:
    written = sphinx_offline.copy_bundles(tmp_path)
    assert [p.name for p in written] == [name for name, _ in sphinx_offline.BUNDLES]
    assert (tmp_path / sphinx_offline.TWIN_STATIC).read_text(encoding="utf-8") == twin_web.bundle() == tww.TwinExplorer._esm
    assert tww.STATIC_URL == "../_static/" + sphinx_offline.TWIN_STATIC
    assert sphinx_offline.TWIN_JS == twin_web.TWIN_EXPLORER_JS.resolve()
    assert (tmp_path / sphinx_offline.EXPLORER_STATIC).is_file()
    with pytest.raises(RuntimeError, match="missing"):
        sphinx_offline.copy_bundle(tmp_path, "x.js", tmp_path / "none.js")


# =========================================================================== in a browser, no kernel

_API = "document.querySelector('div.ck-twin').coursekitTwin"




@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory):
    from conftest import serve_directory
    from coursekit.views import explorer_web

    root = tmp_path_factory.mktemp("twin_explorer")
    (root / "coursekit-twin.js").write_text(twin_web.bundle(), encoding="utf-8")
    (root / "coursekit-explorer.js").write_text(explorer_web.bundle(), encoding="utf-8")
    (root / "index.html").write_text(
        '<!doctype html><html lang="en"><head><meta charset="utf-8"><link rel="icon" href="data:,">'
        '<meta name="viewport" content="width=device-width,initial-scale=1"><title>twin explorer (test)</title>'
        '</head><body style="margin:8px">' + tww.twin_explorer_html(url="./coursekit-twin.js") + "</body></html>",
        encoding="utf-8")
    with serve_directory(root, name="twin-explorer-http") as base:
        yield base + "index.html"


def _open(pages: BrowserPages, site: str, width: int) -> Any:
    """The twin explorer's test page at ``width`` (a phone's touch screen below 600 px), drawn."""
    page = pages.open(site, width=width, touch=width < 600,
                      ready="() => !!document.querySelector('div.ck-twin')?.coursekitTwin?.result()")
    assert page.locator(".ck-twin-fallback").count() == 0
    return page


@pytest.fixture(scope="module")
def page(chromium: Any, site: str):
    with browser_pages(chromium, TIMEOUT_MS) as pages:
        yield _open(pages, site, 1280)


def _ran(page: Any) -> dict[str, Any]:
    """The state the page ran last, its config and its run (one JSON text back)."""
    return json.loads(page.evaluate(f"() => JSON.stringify({{state: {_API}.ranState(), config: {_API}.config(), "
                                    f"res: {_API}.result(), verdict: {_API}.verdict(), errors: {_API}.errors(), "
                                    f"message: {_API}.message()}})"))


def _wait_ran(page: Any, condition: str) -> dict[str, Any]:
    """Wait until the state the page ran satisfies ``condition`` (JS over ``s``), then read it."""
    page.wait_for_function(f"() => {{ const s = {_API}.ranState(); return !!s && ({condition}); }}")
    return _ran(page)


def _agrees(shown: dict[str, Any]) -> dict[str, Any]:
    """The page's config is state_config of its state and its run is sim.twin.run's (test_twin_web's tolerances)."""
    from test_twin_web import compare

    state = shown["state"]
    assert shown["config"] == ts.state_config(state)
    ref = twin_web.reference(ts.state_run(state))
    problems = compare(shown["res"], ref)
    assert not problems, (state, problems)
    return ref


def _field(page: Any, key: str) -> Any:
    """The number box of a control (its label's id ends with the key)."""
    return page.locator(f"div.ck-twin input[type=text][aria-labelledby$='-{key}-l']")


def _ferr(page: Any, key: str) -> str:
    return page.locator(f"div.ck-twin p.ckt-ferr[id$='-{key}-e']").inner_text()


@pytest.mark.browser
def test_moves_like_a_student_and_the_page_runs_sim_twin(page: Any) -> None:
    ref = _agrees(_ran(page))                                   # the starting run
    assert _ran(page)["verdict"].startswith("Balances") and not ref["fell"]
    # a gain typed with a decimal comma
    box = _field(page, "gain:kp")
    box.fill("5,3")
    box.press("Enter")
    _agrees(_wait_ran(page, "s.gains.kp === 5.3"))
    # the same gain's slider, dragged with the mouse
    slider = page.locator("div.ck-twin input[type=range][aria-labelledby$='-gain:kp-l']")
    bb = slider.bounding_box()
    page.mouse.click(bb["x"] + 0.8 * bb["width"], bb["y"] + bb["height"] / 2)
    shown = _wait_ran(page, "s.gains.kp > 20")
    _agrees(shown)
    assert float(box.input_value()) == pytest.approx(shown["state"]["gains"]["kp"], rel=5e-7)   # 7 digits shown
    # the recommended cascade, in 1/8 step, pushed
    page.select_option("div.ck-twin select", "cascade")
    _agrees(_wait_ran(page, "s.law === 'cascade'"))
    page.locator("div.ck-twin button[data-microstep='8']").click()
    _agrees(_wait_ran(page, "s.law === 'cascade' && s.microstep === 8"))
    for key, text in (("push_start", "1"), ("push_duration", "0,2"), ("push_force", "3")):
        _field(page, key).fill(text)
        _field(page, key).press("Enter")
    shown = _wait_ran(page, "s.push_force === 3 && s.push_start === 1 && s.push_duration === 0.2")
    ref = _agrees(shown)
    assert max(abs(f) for f in ref["push_force"]) == 3.0
    # the LQR with the IMU's noise (the draws Python's generator makes)
    page.select_option("div.ck-twin select", "lqr")
    page.locator("div.ck-twin .ckt-check input").check()
    _agrees(_wait_ran(page, "s.law === 'lqr' && s.noise === true"))
    # the thesis's designed PID falls: the verdict says when, from the run
    page.select_option("div.ck-twin select", "thesis-pid")
    shown = _wait_ran(page, "s.law === 'thesis-pid'")
    ref = _agrees(shown)
    assert ref["fell"] and f"Falls at t = {ref['t'][-1]:.2f} s" in shown["verdict"] or \
        f"it falls at t = {ref['t'][-1]:.2f} s" in shown["verdict"]
    # the listing with the other wiring: the firmware stops it (the estimate passes the stop angle)
    page.select_option("div.ck-twin select", "listing")
    page.locator("div.ck-twin .ckt-check input").uncheck()
    page.locator("div.ck-twin button[data-wiring='1']").click()
    shown = _wait_ran(page, "s.law === 'listing' && s.wiring_sign === 1 && !s.noise")
    ref = _agrees(shown)
    assert ref["stop_time"] is not None and f"Stopped by the firmware at t = {ref['stop_time']:.2f} s" in shown["verdict"]
    assert ref["engage_time"] == shown["res"]["engage_time"]


@pytest.mark.browser
def test_bad_input_is_reported_next_to_its_field_and_the_last_run_stays(page: Any) -> None:
    page.locator("div.ck-twin button[data-wiring='-1']").click()
    page.select_option("div.ck-twin select", "listing")
    good = _wait_ran(page, "s.law === 'listing' && s.wiring_sign === -1")
    cases = [("gain:kd", "abc", "not a number"), ("gain:kd", "1e400", "not a finite number"), ("gain:kd", "", "empty"),
             ("duration", "11", "duration must be"), ("push_duration", "0", "push_duration must be")]
    for key, text, words in cases:
        _field(page, key).fill(text)
        _field(page, key).press("Enter")
        page.wait_for_function(f"() => ({_API}.errors()[{json.dumps(key)}] || '').length > 0")
        assert words in _ferr(page, key), (key, _ferr(page, key))
        assert _field(page, key).get_attribute("aria-invalid") == "true"
        now = _ran(page)
        assert now["state"] == good["state"] and now["res"]["tilt"] == good["res"]["tilt"]
        assert "last valid run" in now["message"]
        _field(page, key).fill("2" if key == "gain:kd" else "5" if key == "duration" else "0,1")
        _field(page, key).press("Enter")
        page.wait_for_function(f"() => !{_API}.errors()[{json.dumps(key)}]")
    # a push that would end after the run: refused at the field that made it so, accepted once the run is longer
    _field(page, "push_force").fill("1")
    _field(page, "push_force").press("Enter")
    _wait_ran(page, "s.push_force === 1")
    _field(page, "push_start").fill("4,95")
    _field(page, "push_start").press("Enter")
    page.wait_for_function(f"() => !!{_API}.errors()['push_start']")
    assert "push would end at 5.05 s" in _ferr(page, "push_start")
    assert _ran(page)["state"]["push_start"] != 4.95
    _field(page, "duration").fill("6")
    _field(page, "duration").press("Enter")
    shown = _wait_ran(page, "s.duration === 6 && s.push_start === 4.95")
    assert not shown["errors"] and shown["message"] == ""
    _agrees(shown)


@pytest.mark.browser
def test_typed_numbers_are_read_as_the_chapter_5_explorer_reads_them(page: Any) -> None:
    texts = ["5,3", "5.3", "-2", "\u22122,5", "1e3", "1E-2", ".5", ",5", "5,", "1e400", "abc", "", "1,2,3", "+4", "--1"]
    got = page.evaluate("""async (texts) => {
      const twin = await import("./coursekit-twin.js"), ex = await import("./coursekit-explorer.js");
      const ui = await import("./coursekit-explorer.js");
      return texts.map((t) => [String(twin.parseTyped(t)), String(ex.checkTyped ? null : null)]);
    }""", texts)
    ours = [g[0] for g in got]
    explorer = page.evaluate("""async (texts) => {
      const ex = await import("./coursekit-explorer.js");
      return texts.map((t) => { const r = ex.checkTyped("gain", t, Infinity); return "value" in r ? String(r.value) : r.error; });
    }""", texts)
    for text, mine, theirs in zip(texts, ours, explorer):
        if mine in ("NaN", "Infinity"):
            assert "value" not in theirs and not theirs.replace(".", "").replace("-", "").isdigit(), text
        else:
            assert float(mine) == float(theirs), text
    assert ours[0] == "5.3" and ours[3] == "-2.5" and ours[9] == "Infinity" and ours[10] == "NaN"


def _layout_problems(page: Any, width: int) -> list[str]:
    boxes = page.evaluate("""() => [...document.querySelectorAll(
        'div.ck-twin button, div.ck-twin select, div.ck-twin input[type=text], div.ck-twin input[type=range], div.ck-twin .ckt-check')]
      .map((e) => { const r = e.getBoundingClientRect();
        return {what: e.tagName + (e.getAttribute('aria-labelledby') || e.textContent || '').slice(0, 40),
                x0: r.left, x1: r.right, y0: r.top + scrollY, y1: r.bottom + scrollY}; })""")
    found = []
    doc = page.evaluate("() => document.documentElement.scrollWidth")
    if doc > width:
        found.append(f"the page scrolls sideways: {doc} px wide at {width} px")
    for b in boxes:
        if b["x0"] < -0.5 or b["x1"] > width + 0.5:
            found.append(f"{b['what']} overflows the viewport: {b['x0']:.0f}..{b['x1']:.0f}")
        if b["y1"] - b["y0"] < 43.5:
            found.append(f"{b['what']} is {b['y1'] - b['y0']:.0f} px tall (touch targets need 44)")
    for i, a in enumerate(boxes):
        for b in boxes[i + 1:]:
            if min(a["x1"], b["x1"]) - max(a["x0"], b["x0"]) > 0.5 and min(a["y1"], b["y1"]) - max(a["y0"], b["y0"]) > 0.5:
                found.append(f"{a['what']} overlaps {b['what']}")
    # a number box shows its whole number (its text is no wider than the box)
    cut = page.evaluate("""() => [...document.querySelectorAll('div.ck-twin input[type=text]')]
      .filter((e) => e.scrollWidth > e.clientWidth + 1).map((e) => e.value)""")
    found += [f"the number box showing {v} is too narrow for it" for v in cut]
    return found


@pytest.mark.browser
@pytest.mark.parametrize("width", (1280, 390))
def test_layout_at_1280_and_390_px(chromium: Any, site: str, width: int) -> None:
    with browser_pages(chromium, TIMEOUT_MS) as pages:
        pg = _open(pages, site, width)
        pg.select_option("div.ck-twin select", "cascade")     # the law with the most gains
        _wait_ran(pg, "s.law === 'cascade'")
        pg.evaluate(f"() => {{ const n = {_API}.result().n; const s = document.querySelector('div.ck-twin input[aria-label=\"time in the run\"]');"
                    " s.value = String(Math.round(n / 8)); s.dispatchEvent(new Event('input')); }")
        pg.wait_for_function(f"() => {_API}.cursor() > 0")
        assert _layout_problems(pg, width) == []
        out = ROOT / "_build" / "screenshots"
        out.mkdir(parents=True, exist_ok=True)
        pg.locator("div.ck-twin").screenshot(path=str(out / f"twin-explorer-{width}.png"))


# =========================================================================== the live widget, in JupyterLab

_LAB_API = ("() => [...document.querySelectorAll('[data-bench=explorer] *')].find((e) => e.coursekitTwin)"
            "?.coursekitTwin")
_FIND = """\
import gc
from coursekit.views.twin_web_widget import TwinExplorer
w = [o for o in gc.get_objects() if isinstance(o, TwinExplorer)][-1]
w.microstep = 8"""


@pytest.mark.browser
def test_lab_runs_the_same_module_live(chromium: Any) -> None:
    """JupyterLab on a copy of chapter 7: the explorer cell shows the widget (the bundle as its _esm);
    Python sets a trait and the page reruns with it; a gain typed in the page reaches Python, whose
    run of the state equals the page's; a refused value typed in the page reaches no trait."""
    from test_explorer_widget import _lab_bench
    from test_twin_web import compare

    browser = chromium.require()
    bench = _lab_bench()
    deadline = bench.STEP_DEADLINE_MS
    api = f"({_LAB_API})()"
    with bench.jupyter_lab(ROOT / "notebooks" / "07_firmware_twin.ipynb") as (url, _name):
        page = bench.open_explorer(browser, url, pattern=r"twin_explorer\(\)")
        try:
            page.wait_for_function(f"() => !!{api}?.result()", timeout=deadline)
            assert page.evaluate(f"() => {api}.ranState().microstep") == ts.default_state()["microstep"]
            bench.run_cell(page, _FIND, "python")                           # Python moves the page
            page.wait_for_function(f"() => {api}.ranState().microstep === 8", timeout=deadline)
            box = page.locator("[data-bench=explorer] input[type=text][aria-labelledby$='-gain:kp-l']")
            box.fill("7,5")
            box.press("Enter")
            page.wait_for_function(f"() => {api}.ranState().gains.kp === 7.5", timeout=deadline)
            bench.run_cell(page, "import json\nprint('STATE=' + json.dumps(w.state()))\n"
                                 "print('REF=' + json.dumps(w.reference()))", "read")
            page.wait_for_function("() => /REF=/.test(document.querySelector('[data-bench=read] "
                                   ".jp-OutputArea-output')?.innerText || '')", timeout=deadline)
            text = page.locator("[data-bench=read] .jp-OutputArea-output").first.inner_text()
            lines = {ln.split("=", 1)[0]: json.loads(ln.split("=", 1)[1]) for ln in text.splitlines() if "=" in ln}
            shown = json.loads(page.evaluate(f"() => JSON.stringify({{s: {api}.ranState(), r: {api}.result()}})"))
            assert lines["STATE"] == shown["s"] and lines["STATE"]["gains"]["kp"] == 7.5
            assert compare(shown["r"], lines["REF"]) == []
            box.fill("1e400")                                  # refused in the page, Python keeps 7.5
            box.press("Enter")
            page.wait_for_function(f"() => !!{api}.errors()['gain:kp']", timeout=deadline)
            bench.run_cell(page, "print(f'kp={w.gains[\"kp\"]!r}')", "kp")
            page.wait_for_function("() => /kp=/.test(document.querySelector('[data-bench=kp] "
                                   ".jp-OutputArea-output')?.innerText || '')", timeout=deadline)
            assert page.locator("[data-bench=kp] .jp-OutputArea-output").first.inner_text().strip() == "kp=7.5"
            assert page.locator("[data-bench=explorer] .ck-twin-fallback").count() == 0
            assert page._ck_errors == []
        finally:
            page.close()
