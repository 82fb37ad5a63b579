"""The digital twin's views: figures and table (views.figures.twin), the animation (views.twin_animation)
and the live explorer's pure callbacks and widget (views.twin_widget)."""

from __future__ import annotations

import importlib
import json
import re
from html.parser import HTMLParser

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from coursekit.sim import twin  # noqa: E402
from coursekit.sources import cintra2021 as src  # noqa: E402
from coursekit.studies import twin as st  # noqa: E402
from coursekit.views import twin_animation as anim  # noqa: E402
from coursekit.views.figure_log import figure_problems, measure  # noqa: E402
from coursekit.views import twin_widget as tw  # noqa: E402
from coursekit.views.figures import twin as tv  # noqa: E402

SPEED_LIMIT = float(src.APPENDIX_XI_SPEED_LIMIT.value)
STOP = float(src.APPENDIX_XI_STOP_ANGLE.value)


def _run(duration: float = 3.0, **hw: object) -> twin.TwinRun:
    return twin.run(twin.Scenario(duration=duration, initial_tilt=src.FIG43_RELEASE_ANGLE.value),
                    twin.Hardware(**hw))


@pytest.fixture(scope="module")
def runs() -> dict[str, twin.TwinRun]:
    return {"balanced": _run(microstep=4), "not credible": _run(microstep=1),
            "not upright": _run(microstep=16), "fell": _run(2.0, microstep=4, wiring_sign=1)}


@pytest.fixture(scope="module")
def modes() -> list[twin.TwinRun]:
    return [_run(2.0, microstep=m) for m in twin.MICROSTEPS]


@pytest.fixture(scope="module")
def settles_early() -> twin.TwinRun:
    return st.release(4)                              # chapter 7's 6 s release: settled within 0.2 s


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def test_fixture_runs_have_the_verdicts_the_tests_rely_on(runs):
    assert runs["balanced"].balanced
    assert runs["not credible"].upright and not runs["not credible"].credible
    assert not runs["not upright"].upright and not runs["not upright"].fell
    assert runs["fell"].fell


# ------------------------------------------------------------------ figures


def _hlines(ax) -> set[float]:
    """y of the horizontal lines drawn across the axes (axhline)."""
    out = set()
    for ln in ax.lines:
        x, y = ln.get_xdata(), ln.get_ydata()
        if len(y) == 2 and y[0] == y[1] and tuple(x) == (0, 1):
            out.add(float(y[0]))
    return out


def _line(ax, label: str):
    found = [ln for ln in ax.lines if ln.get_label() == label]
    assert found, f"no line {label!r} in {[ln.get_label() for ln in ax.lines]}"
    return found[0]


def test_run_figure_panels_lines_and_labels(runs):
    r = runs["balanced"]
    fig = tv.run_figure(r)
    axes = fig.axes
    assert len(axes) == 5                              # four panels and the RPM axis twinned on (c)
    a, b, c, d, rpm = axes
    assert {ax.get_shared_x_axes().joined(a, ax) for ax in (b, c, d)} == {True}
    for ax in axes:
        assert ax.get_ylabel().strip() and "(" in ax.get_ylabel(), "each y axis names its unit"
    assert d.get_xlabel() == "time (s)"
    np.testing.assert_allclose(_line(a, "true tilt").get_ydata(), r.tilt)
    np.testing.assert_allclose(_line(a, "estimate (currentAngle)").get_ydata(), r.estimate)
    np.testing.assert_allclose(_line(a, "target (targetAngle)").get_ydata(), r.target)
    assert not ({STOP, -STOP} & _hlines(a)), "the stop angle is drawn only when it is reached"
    np.testing.assert_allclose(_line(b, "controlOutput").get_ydata(), r.command)
    np.testing.assert_allclose(_line(b, "speedMotor1 (limited)").get_ydata(), r.motor_speed[:, 0])
    assert {SPEED_LIMIT, -SPEED_LIMIT} <= _hlines(b)
    np.testing.assert_allclose(_line(c, "STEP rate, motor 1").get_ydata(), r.step_rate[:, 0])
    np.testing.assert_allclose(_line(rpm, "|wheel speed| (right)").get_ydata(), r.loads["rpm"])
    ratio = r.loads["torque"] / r.loads["available_torque"]
    np.testing.assert_allclose(_line(d, "torque needed / available").get_ydata(), ratio)
    assert 1.0 in _hlines(d)
    shaded = [p for p in d.patches if np.isfinite(p.get_x())]
    assert len(shaded) == len(tv._spans(tv.driving(r), r.t)) >= 1
    assert fig._suptitle.get_text().endswith(": balanced")


def test_run_figure_marks_the_stop_angle_and_the_fall(runs):
    r = runs["fell"]
    fig = tv.run_figure(r, title="a custom title")
    a = fig.axes[0]
    assert {STOP, -STOP} <= _hlines(a)
    assert any(ln.get_label() == "on the floor" for ln in a.lines)
    assert fig._suptitle.get_text() == "a custom title"


def test_run_figure_shows_imu_full_scale_and_both_motors_when_they_differ(runs):
    fig = tv.run_figure(runs["not credible"])        # full step: the IMU saturates
    labels = [ln.get_label() for ln in fig.axes[3].lines]
    assert "IMU at full scale" in labels
    r = runs["balanced"]                               # setSpeedMotor1 tests tspeed: motor 2's rate differs
    assert not np.allclose(r.step_rate[:, 0], r.step_rate[:, 1])
    assert "STEP rate, motor 2" in [ln.get_label() for ln in tv.run_figure(r).axes[2].lines]


def test_run_figure_refuses_what_is_not_a_run():
    with pytest.raises(ValueError, match="run must be a TwinRun"):
        tv.run_figure({"t": [0.0]})
    with pytest.raises(ValueError, match="title"):
        tv.run_figure(_run(0.1), title=3)


def test_compare_figure_overlays_one_line_per_run(modes):
    labels = [f"1/{m}" for m in twin.MICROSTEPS]
    fig = tv.compare_figure(modes, labels)
    (ax,) = fig.axes
    data = [ln for ln in ax.lines if ln.get_label().startswith("1/")]
    assert len(data) == len(modes)
    for ln, r, lab in zip(data, modes, labels):
        assert ln.get_label() == f"{lab}: {tv.verdict(r)}"
        np.testing.assert_allclose(ln.get_ydata(), r.tilt)
    assert ax.get_xlabel() == "time (s)" and ax.get_ylabel() == "true tilt (deg)"
    fig = tv.compare_figure(modes, labels, quantity="motor_speed")
    assert {SPEED_LIMIT, -SPEED_LIMIT} <= _hlines(fig.axes[0])
    fig = tv.compare_figure(modes[:2], labels[:2], quantity="friction")
    assert modes[0].hardware.friction in _hlines(fig.axes[0])
    for q in tv.QUANTITIES:
        assert tv.compare_figure(modes[:1], labels[:1], quantity=q).axes[0].get_ylabel().endswith(")")


def test_compare_figure_refuses_bad_input(modes):
    with pytest.raises(ValueError, match="quantity must be one of"):
        tv.compare_figure(modes, quantity="speed")
    with pytest.raises(ValueError, match="one label per run"):
        tv.compare_figure(modes, ["a"])
    with pytest.raises(ValueError, match="runs must not be empty"):
        tv.compare_figure([])


def test_run_figure_is_legible_on_a_phone_without_collisions(settles_early, runs):
    """Chapter 7's runs (issue 22): 4.8 in wide, 10 pt, legends below the panels, no collisions."""
    for r, title in ((settles_early, "Released from 3 deg, 1/4 step, speed loop off"),
                     (st.push(4, 0.23), "A push of 0.23 N s at 2 s, 1/4 step"),
                     (st.stop_run(), "A push too large: the estimate passes 40 deg, the firmware stops the motors"),
                     (runs["not credible"], None)):
        fig = tv.run_figure(r, title=title)
        record = measure(fig)
        assert figure_problems(record) == [], (title, figure_problems(record))
        assert record.natural_px[0] <= 550
        plt.close(fig)


def test_run_figure_time_axis_follows_the_action(settles_early, runs):
    fig = tv.run_figure(settles_early, title="released")
    d = fig.axes[3]
    assert d.get_xlim() == (0.0, 0.4)                 # settled at 0.145 s: 2.5 times that, rounded up
    head = fig._suptitle.get_text().replace("\n", " ")
    assert head.startswith("released (first 0.4 s of 6 s shown; after it the tilt stays between")
    late = settles_early.tilt[settles_early.t > 0.4]
    assert f"{late.min():.2g} and {late.max():.2g} deg)" in head
    fig = tv.run_figure(settles_early, t_max=2.0)
    assert fig.axes[3].get_xlim() == (0.0, 2.0)
    assert "first 2 s of 6 s shown" in fig._suptitle.get_text().replace("\n", " ")
    whole = runs["not upright"]                       # moves to its end: shown whole, nothing said
    fig = tv.run_figure(whole)
    assert fig.axes[3].get_xlim() == (0.0, float(whole.t[-1])) and "shown" not in fig._suptitle.get_text()
    with pytest.raises(ValueError, match="t_max"):
        tv.run_figure(whole, t_max=-1.0)
    t = np.linspace(0.0, 6.0, 601)
    assert tv.time_view(t, np.exp(-t / 0.1)) == 1.0     # settled at 0.39 s: 2.5 x 0.39, rounded up
    assert tv.time_view(t, np.sin(t)) == 6.0
    assert tv.time_view(t, np.zeros_like(t)) == 6.0


def test_compare_figure_is_legible_on_a_phone_and_shows_the_action(modes, runs):
    """Chapter 7's five release modes and its set-point runs; chapter 10's push (issue 22)."""
    release = [st.release(m) for m in twin.MICROSTEPS]
    labels = [("full" if m == 1 else f"1/{m}") + " step" for m in twin.MICROSTEPS]
    for fig in (tv.compare_figure(release, labels, quantity="tilt"),
                tv.compare_figure([st.setpoint_program(4, "step"), st.setpoint_program(4, "ramp")],
                                  ["steps (Fig. 45)", "ramps (Fig. 46)"], quantity="tilt"),
                tv.compare_figure(modes, quantity="motor_speed", title="the five modes' motor speed")):
        record = measure(fig)
        assert figure_problems(record) == [], figure_problems(record)
        assert fig.legends and not fig.axes[0].get_legend(), "the legend is below the axes"
        plt.close(fig)
    fig = tv.compare_figure(release, labels)
    ax = fig.axes[0]
    assert ax.get_xlim() == (0.0, 1.5) and ax.get_title().startswith("(first 1.5 s of 6 s shown")
    assert [ln.get_label() for ln in ax.lines][:5] == [f"{lab}: {tv.verdict(r)}" for r, lab in zip(release, labels)]
    assert tv.compare_figure(release, labels, t_max=6.0).axes[0].get_xlim() == (0.0, 5.995)
    fig = tv.compare_figure([release[2], runs["fell"]], ["1/4 step", "wired backwards"])   # runs of two lengths
    assert fig.axes[0].get_xlim()[1] < 1.0 and figure_problems(measure(fig)) == []


def test_credibility_table_one_row_per_run_with_the_verdicts(runs):
    rs, labels = list(runs.values()), list(runs)
    table = tv.credibility_table(rs, labels)
    assert len(table.rows) == len(rs)
    col = {name: i for i, name in enumerate(table.columns)}
    yes = {True: "yes", False: "no"}
    for row, r, lab in zip(table.rows, rs, labels):
        assert row[0] == lab
        assert row[col["balanced"]] == yes[r.balanced]
        assert row[col["upright"]] == yes[r.upright]
        assert row[col["credible"]] == yes[r.credible]
        assert row[col["limits exceeded"]] == (", ".join(r.limits_exceeded()) or "none")
        assert float(row[col["peak torque needed / available"]]) == pytest.approx(r.torque_ratio, rel=5e-3)
        assert float(row[col["max |tilt| (deg)"]]) == pytest.approx(np.max(np.abs(r.tilt)), rel=5e-3)
        drift = float(row[col["final drift (m)"]].split()[0])
        assert drift == pytest.approx(r.position[-1] - r.position[0], rel=5e-3, abs=1e-4)
    nc = table.rows[labels.index("not credible")]
    assert nc[col["limits exceeded"]] == "torque, friction, imu-range"
    assert "(fell)" in table.rows[labels.index("fell")][col["final drift (m)"]]
    assert "<table" in table._repr_html_() and "balanced" in repr(table)


# ------------------------------------------------------------------ the animation


class _Parsed(HTMLParser):
    """Tags (checked to nest properly), ids, attributes and script bodies of a snippet."""

    VOID = {"input", "br", "img", "meta", "hr", "link"}

    def __init__(self) -> None:
        super().__init__()
        self.stack: list[str] = []
        self.errors: list[str] = []
        self.ids: list[str] = []
        self.tags: list[tuple[str, dict]] = []
        self.scripts: list[tuple[dict, str]] = []
        self._script: dict | None = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.tags.append((tag, a))
        if "id" in a:
            self.ids.append(a["id"])
        if tag == "script":
            self._script = a
        if tag not in self.VOID:
            self.stack.append(tag)

    def handle_startendtag(self, tag, attrs):
        a = dict(attrs)
        self.tags.append((tag, a))
        if "id" in a:
            self.ids.append(a["id"])

    def handle_endtag(self, tag):
        if not self.stack or self.stack[-1] != tag:
            self.errors.append(f"</{tag}> closes {self.stack[-1:]}")
        else:
            self.stack.pop()

    def handle_data(self, data):
        if self._script is not None:
            self.scripts.append((self._script, data))
            self._script = None


def _parse(html: str) -> _Parsed:
    p = _Parsed()
    p.feed(html)
    p.close()
    assert not p.errors and not p.stack, (p.errors, p.stack)
    return p


@pytest.fixture(scope="module")
def ten_seconds() -> twin.TwinRun:
    return _run(10.0, microstep=4)


def test_animation_embeds_the_run_to_the_rounding(runs):
    r = runs["fell"]
    every = 3
    html = anim.animation_html(r, every=every)
    p = _parse(html)
    (data,) = [json.loads(body) for attrs, body in p.scripts if attrs.get("type") == "application/json"]
    idx = list(range(0, len(r.t), every))
    if idx[-1] != len(r.t) - 1:
        idx.append(len(r.t) - 1)                       # the last tick is always kept
    assert len(data["t"]) == len(idx)
    for key, values in (("t", r.t), ("tilt", r.tilt), ("x", r.position)):
        half = 0.5 * 10.0 ** -anim.DECIMALS[key] + 1e-12
        np.testing.assert_allclose(data[key], values[idx], rtol=0, atol=half)
    assert data["on"] == [int(v) for v in tv.driving(r)[idx]]
    assert data["R"] == twin.corrected_params().R
    assert data == {**data, **{k: v for k, v in anim.animation_data(r, every).items() if k != "index"}}


def test_animation_is_self_contained_accessible_and_small(ten_seconds):
    html = anim.animation_html(ten_seconds)
    assert "http" not in html and not re.search(r"<script[^>]*\bsrc\s*=", html) and "src=" not in html
    p = _parse(html)
    (uid,) = [a["id"] for tag, a in p.tags if a.get("class") == "coursekit-twin-animation"]
    for part in ("svg", "title", "desc", "world", "robot", "chassis", "wheel", "cap", "play", "slider", "data"):
        assert f"{uid}-{part}" in p.ids, part
    assert len(p.ids) == len(set(p.ids))
    root = dict(p.tags[0][1])
    assert "side view" in root["aria-label"] and "10.0 s" in root["aria-label"]
    svg = [a for tag, a in p.tags if tag == "svg"][0]
    assert svg["role"] == "img" and svg["aria-labelledby"] == f"{uid}-title {uid}-desc"
    slider = [a for tag, a in p.tags if tag == "input"][0]
    n = len(ten_seconds.t)
    assert int(slider["max"]) == len(range(0, n, 4)) + (1 if (n - 1) % 4 else 0) - 1
    size = len(html.encode("utf-8"))
    assert 5_000 < size < 60_000, size
    rect = [a for tag, a in p.tags if tag == "rect"][0]   # drawn to scale: H / L as in the params
    prm = twin.corrected_params()
    assert float(rect["height"]) / float(rect["width"]) == pytest.approx(prm.H / prm.L, rel=0.01)


def test_animation_ids_differ_between_calls_and_depend_on_nothing_random(runs):
    r = runs["balanced"]
    a, b = anim.animation_html(r), anim.animation_html(r)
    ida = re.search(r'id="(ck-twin-[0-9a-f]{8}-\d+)"', a).group(1)
    idb = re.search(r'id="(ck-twin-[0-9a-f]{8}-\d+)"', b).group(1)
    assert ida != idb
    assert ida.rsplit("-", 1)[0] == idb.rsplit("-", 1)[0]          # the same data hash
    assert a.replace(ida, "ID") == b.replace(idb, "ID")             # and otherwise the same HTML
    other = anim.animation_html(runs["fell"])
    assert re.search(r'id="(ck-twin-[0-9a-f]{8})', other).group(1) != ida.rsplit("-", 1)[0]


def test_animation_refuses_bad_input(runs):
    with pytest.raises(ValueError, match="every"):
        anim.animation_html(runs["balanced"], every=0)
    with pytest.raises(ValueError, match="width"):
        anim.animation_html(runs["balanced"], width=10)
    with pytest.raises(ValueError, match="run must be a TwinRun"):
        anim.animation_html("run")


def test_animation_plays_in_chromium(chromium, runs, ten_seconds, tmp_path):
    browser = chromium.require()
    page = browser.new_page(viewport={"width": 600, "height": 560})
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    requests: list[str] = []
    page.on("request", lambda req: requests.append(req.url))
    try:
        page.set_content("<!doctype html><meta charset='utf-8'><body>" + anim.animation_html(ten_seconds)
                         + anim.animation_html(runs["fell"]) + "</body>")
        ids = page.eval_on_selector_all(".coursekit-twin-animation", "els => els.map(e => e.id)")
        assert len(ids) == 2
        frames = lambda: page.eval_on_selector_all(  # noqa: E731
            ".coursekit-twin-animation", "els => els.map(e => [+e.dataset.frame, +(e.dataset.time || 0)])")
        assert frames() == [[0, 0.0], [0, 0.0]]
        # Play, and note the page's clock at the click (the same task as the animation's start).
        clicked = page.evaluate("(id) => { const t = performance.now();"
                                " document.getElementById(id + '-play').click(); return t; }", ids[0])
        shown = ("([id, w]) => { const e = document.getElementById(id);"   # the play clock of the frame shown
                 " return [+(e.dataset.clock || 0), (performance.now() - w) / 1000]; }")
        page.wait_for_function("(id) => +(document.getElementById(id).dataset.clock || 0) >= 0.5",
                               arg=ids[0])
        t_run, elapsed = page.evaluate(shown, [ids[0], clicked])
        assert frames()[1][0] == 0, "the other animation does not move"
        # On the play clock (real time while the robot moves, FAST times faster while it stands
        # still), however busy the machine: never ahead of the clock, and each frame drawn shows
        # the run at the clock's time of its drawing, less one sample.
        assert t_run <= elapsed + 1e-3, f"{t_run} s of the run shown after {elapsed} s"
        step = float(np.max(np.diff(anim.animation_data(ten_seconds)["play"])))
        page.wait_for_function("([id, t]) => +document.getElementById(id).dataset.clock > t",
                               arg=[ids[0], t_run])
        t_next, _ = page.evaluate(shown, [ids[0], clicked])
        assert t_next >= elapsed - step - 1e-3, f"{t_next} s of the run shown after {elapsed} s"
        page.click(f"#{ids[0]}-play")                  # pause
        paused = frames()[0]
        page.evaluate("() => new Promise(done => { let k = 0; const f = () => (++k < 5 ?"
                      " requestAnimationFrame(f) : done()); requestAnimationFrame(f); })")
        assert frames()[0] == paused, "five frames after the pause it has not moved"
        page.fill(f"#{ids[1]}-slider", "5")            # the slider moves the other one
        page.dispatch_event(f"#{ids[1]}-slider", "input")
        assert frames()[1][0] == 5
        assert "tilt" in page.text_content(f"#{ids[1]}-cap")
        page.screenshot(path=str(tmp_path / "anim.png"))
    finally:
        page.close()
    assert not errors
    assert all(u.startswith(("about:", "data:")) for u in requests), requests


def test_animation_plays_still_parts_fast_and_moving_parts_in_real_time(settles_early, runs):
    # Settles early: real time for the swing and HOLD after it, the rest FAST times faster.
    d = anim.animation_data(settles_early)
    t, play, speed = np.array(d["t"]), np.array(d["play"]), np.array(d["speed"])
    assert play[0] == 0.0 and np.all(np.diff(play) > 0), "every frame is shown, in order"
    settled = tv.action_end(settles_early.t, settles_early.tilt)
    assert settled < 0.3
    real = t[1:][speed[1:] == 1]
    assert real.max() < settled + anim.HOLD + 0.1 and np.all(speed[1:][t[1:] > 1.0] == anim.FAST)
    assert play[-1] == pytest.approx(real.max() + (t[-1] - real.max()) / anim.FAST, abs=0.02)
    assert play[-1] < 0.2 * t[-1]                     # about 1 s for the 6 s run
    # Falls: real time through the fall, fast while it lies on the floor.
    fall = st.stop_run()
    d = anim.animation_data(fall)
    t, play, speed = np.array(d["t"]), np.array(d["play"]), np.array(d["speed"])
    prm = twin.corrected_params()
    top_speed = (np.abs(np.diff(fall.position)) + (prm.l + prm.H / 2) * np.abs(np.diff(np.radians(fall.tilt))))
    top_speed /= np.diff(fall.t)
    lands = fall.t[np.flatnonzero(top_speed >= anim.STILL_SPEED)[-1] + 1]   # the last motion, on the floor
    assert 2.0 < lands < t[-1] - 1.0 and fall.fell
    assert np.all(speed[(t > 2.0) & (t <= lands)] == 1), "the fall plays in real time"
    assert np.all(speed[t > lands + anim.HOLD + 0.05] == anim.FAST), "lying still plays fast"
    assert play[-1] < 0.5 * t[-1]
    # Moves for the whole run: real time, whole.
    whole = runs["not upright"]
    d = anim.animation_data(whole)
    assert set(d["speed"]) == {1} and d["play"][-1] == pytest.approx(d["t"][-1], abs=1e-3)
    html = anim.animation_html(settles_early)
    assert f"{anim.FAST} times faster while it stands still" in html
    assert "times faster" not in anim.animation_html(whole)


def test_animation_button_says_what_a_click_does_after_any_scrub(chromium, runs):
    browser = chromium.require()
    page = browser.new_page(viewport={"width": 600, "height": 560})
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    try:
        page.set_content("<!doctype html><meta charset='utf-8'><body>" + anim.animation_html(runs["fell"])
                         + "</body>")
        uid = page.eval_on_selector(".coursekit-twin-animation", "e => e.id")
        last = int(page.get_attribute(f"#{uid}-slider", "max"))
        state = lambda: (page.text_content(f"#{uid}-play"),  # noqa: E731
                         page.eval_on_selector(f"#{uid}", "e => e.dataset.state"))
        until = ("([id, s]) => document.getElementById(id).dataset.state === s"
                 " && document.getElementById(id + '-play').textContent.endsWith(s)")

        def scrub(k: int) -> None:
            page.fill(f"#{uid}-slider", str(k))
            page.dispatch_event(f"#{uid}-slider", "input")

        assert state() == ("\u25b6 play", "play")
        page.click(f"#{uid}-play")
        page.wait_for_function(until, arg=[uid, "replay"])          # played to the end
        assert page.eval_on_selector(f"#{uid}", "e => +e.dataset.frame") == last
        scrub(2)                                                     # back from the end: play, not replay
        assert state() == ("\u25b6 play", "play")
        scrub(last)
        assert state() == ("\u25b6 replay", "replay")
        scrub(0)
        assert state() == ("\u25b6 play", "play")
        # Clicks and scrubs within one task, so that no frame of the animation runs in between.
        act = ("([id, steps]) => { const b = document.getElementById(id + '-play'),"
               " s = document.getElementById(id + '-slider'), out = [];"
               " for (const k of steps) { if (k === 'click') b.click();"
               " else { s.value = k; s.dispatchEvent(new Event('input')); }"
               " out.push([b.textContent, document.getElementById(id).dataset.state]); } return out; }")
        assert page.evaluate(act, [uid, ["click", "3", "click", str(last), "1", "click", "click"]]) == [
            ["\u275a\u275a pause", "pause"],          # playing
            ["\u275a\u275a pause", "pause"],          # a scrub while playing goes on playing
            ["\u25b6 play", "play"],                   # paused
            ["\u25b6 replay", "replay"],               # scrubbed to the end
            ["\u25b6 play", "play"],                   # and back
            ["\u275a\u275a pause", "pause"],
            ["\u25b6 play", "play"]]
        page.evaluate(act, [uid, [str(last), "click"]])              # replay from the end
        page.wait_for_function(until, arg=[uid, "replay"])
        assert page.eval_on_selector(f"#{uid}", "e => +e.dataset.frame") == last
    finally:
        page.close()
    assert not errors


# ------------------------------------------------------------------ the live explorer


def test_rerun_defaults_are_the_listing_as_printed():
    r = tw.rerun({"duration": 0.5})
    assert r.options.stability_gains == tuple(float(g) for g in src.APPENDIX_XI_STABILITY_GAINS.value)
    assert r.options.speed_status is True
    assert (r.hardware.microstep, r.hardware.wiring_sign) == (twin.Hardware().microstep, twin.Hardware().wiring_sign)
    assert r.scenario.initial_tilt == src.FIG43_RELEASE_ANGLE.value and r.scenario.push is None
    assert r.t[-1] == pytest.approx(0.5 - r.hardware.loop_period)


def test_rerun_passes_every_control_through():
    r = tw.rerun({"kp": 10.0, "ki": 0.5, "kd": 1.5, "microstep": 8, "wiring_sign": -1, "speed_loop": False,
                  "noise": True, "push_force": 1.5, "push_start": 0.2, "push_duration": 0.1,
                  "initial_tilt": 2.0, "duration": 1.0})
    assert r.options.stability_gains == (10.0, 0.5, 1.5) and r.options.speed_status is False
    assert r.hardware.microstep == 8 and r.hardware.noise is True
    assert r.scenario.push == twin.Push(0.2, 0.1, 1.5) and r.scenario.initial_tilt == 2.0
    assert r.push_force.max() == pytest.approx(1.5)


@pytest.mark.parametrize("state, match", [
    ({"kp": "abc"}, "kp must be a number"),
    ({"kd": float("nan")}, "kd must be a number"),
    ({"push_force": 1.0, "push_start": 1.5, "push_duration": 1.0, "duration": 2.0}, "push must end within the run"),
    ({"microstep": 3}, "microstep must be one of"),
    ({"wiring_sign": 0}, "wiring_sign"),
    ({"speed_loop": "yes"}, "speed_loop must be True or False"),
    ({"duration": 0}, "duration must be positive"),
    ({"initial_tilt": 85.0}, "initial_tilt"),
    ({"gain": 1.0}, "unknown keys"),
])
def test_rerun_refuses_bad_input_and_evaluate_says_why(state, match):
    with pytest.raises(ValueError, match=match):
        tw.rerun(state)
    r, message = tw.evaluate(state)
    assert r is None and message.startswith("Cannot run the twin:") and re.search(match, message)


def test_describe_gives_each_verdict_in_one_line(runs):
    lines = {k: tw.describe(r) for k, r in runs.items()}
    assert all("\n" not in s for s in lines.values())
    assert lines["balanced"].startswith("Balanced: upright") and "% of the motors' torque" in lines["balanced"]
    assert lines["not credible"].startswith("Upright in the model") \
        and "not credible: exceeds the hardware's torque, friction, imu-range" in lines["not credible"]
    assert lines["not upright"].startswith("Not settled after 3.0 s")
    assert lines["fell"].startswith(f"Fell over at t = {runs['fell'].t[-1]:.2f} s")
    never = tw.describe(tw.rerun({"initial_tilt": 8.0, "duration": 1.0}))
    assert never.startswith("Never balanced")
    r, text = tw.evaluate({"microstep": 4, "duration": 3.0})
    assert text == tw.describe(r) == lines["balanced"]


def test_widget_reruns_on_a_change_and_shows_bad_input_as_a_message():
    box = tw.twin_explorer(duration=2.0)
    c, msg, out = box._coursekit_controls, box._coursekit_message, box._coursekit_output
    kp, ki, kd = src.APPENDIX_XI_STABILITY_GAINS.value
    assert (c["kp"].value, c["ki"].value, c["kd"].value) == (kp, ki, kd)
    assert [v for _, v in c["microstep"].options] == list(twin.MICROSTEPS)
    first_png = out.outputs[0]["data"]["image/png"]
    first_msg = msg.value
    assert tw.describe(tw.rerun(box._coursekit_state())) in out.outputs[0]["data"]["text/plain"]
    c["microstep"].value = 4
    assert out.outputs[0]["data"]["image/png"] != first_png and msg.value != first_msg
    assert "Balanced" in msg.value
    assert box._coursekit_state()["microstep"] == 4
    c["push_force"].value = 2.0
    c["push_start"].value = 1.5
    c["push_duration"].value = 0.8                    # ends at 2.3 s, after the 2 s run
    assert "Cannot run the twin" in msg.value and "push must end within the run" in msg.value
    assert "image/png" not in out.outputs[0]["data"]
    c["duration"].value = 3.0                          # now it fits
    assert "image/png" in out.outputs[0]["data"] and "Cannot run" not in msg.value


def test_widget_refuses_bad_start_values_and_the_book_gets_a_note(monkeypatch, capsys):
    with pytest.raises(ValueError, match="kp must be a number"):
        tw.twin_explorer(kp="x")
    monkeypatch.setenv("COURSEKIT_LIVE_WIDGETS", "0")
    assert tw.live_twin_explorer() is None
    assert "needs a running Jupyter kernel" in capsys.readouterr().out


def test_importing_the_views_runs_no_twin(monkeypatch):
    def boom(*_a, **_k):
        raise AssertionError("the twin ran at import")

    monkeypatch.setattr(twin, "run", boom)
    try:
        for mod in (tv, anim, tw):
            importlib.reload(mod)
    finally:
        monkeypatch.undo()
        for mod in (tv, anim, tw):
            importlib.reload(mod)
