"""The firmware twin in the browser (``coursekit.views.twin_web``): its config, and ``twin.js`` in headless
Chromium against :func:`coursekit.sim.twin.run`.

Python side (no browser): :func:`~coursekit.views.twin_web.config` is plain JSON, refuses what
``sim.twin.run`` refuses, carries every law of :mod:`coursekit.sim.laws` with its own numbers
and the IMU's noise as the draws :class:`~coursekit.sim.imu.ImuModel` makes;
:func:`~coursekit.views.twin_web.reference` is the Python run with the JavaScript's keys.

Browser side (``@pytest.mark.browser``): one page that imports ``twin.js`` (served from
``tmp_path`` by a loopback HTTP server) runs

* **the grid**: every design of :data:`coursekit.studies.balancing.DESIGNS` (with its law and
  options, :func:`~coursekit.studies.balancing.law_for`, ``options_for``) x initial tilts 0, 3
  and 8 deg x micro-steps 8 and 16 x no push / a 2 N push for 0.1 s at 0.5 s, 3 s each (60
  scenarios), plus :data:`EXTRAS`: the listing's own cascade as printed (``FirmwareOptions()``),
  the Bluetooth commands driving the 32-bit ``angulo`` ramp, the speed loop switched off, a fall
  followed after it (``continue_after_fall``), the ideal timer, the other wiring, full and
  quarter steps, a start-up rate, and the IMU's noise and bias (the draws passed in); and 24
  seeded random scenarios (any design and mode, tilt, rate, push, noise);
* **tolerances**: the JavaScript does the Python mirror's arithmetic operation for operation in
  IEEE doubles (32-bit floats through ``Math.fround`` where the mirror uses ``numpy.float32``),
  so the runs are expected to be identical, and on this machine they are bit for bit. What may
  differ on another machine is the last bit of ``sin``, ``cos`` and ``atan2`` (V8's fdlibm
  against the C library's); one ulp moves a tilt by about 1e-15 deg, and only moves it further
  if it flips an IMU reading's rounding or a step count, which a stable loop then carries as a
  difference of a few LSB. So: integer records (the IMU's 16-bit readings, the step counters,
  ``balancing``) equal; float records within 1e-9 (absolute, in their units: deg, deg/s, m,
  speed units; plus 1e-12 relative), far above one ulp, far below one IMU LSB (0.0035 deg);
  the same number of ticks, the same fall or no fall, the same engage and stop times to the
  tick;
* **mutants**: a wrong law gain (kp 1 % off), a wrong firmware gain, and four mutants of the
  module (the ramps in doubles instead of 32 bits, pulses rounded instead of truncated, the
  estimator's prior without its input term, the cascade's ground speed without the tilt rate) each make the
  comparison fail on the grid, so it can fail; the half-to-even rounding is checked directly
  against Python's ``round`` (a reading exactly halfway is too rare for a grid to meet);
* **bad input**: a negative duration, an unknown law, a micro-step mode the A4988 does not have,
  a non-finite gain, an unknown serial command, a push past the end, missing noise draws: each
  throws an Error naming the parameter.

Needs Chromium at ``/usr/bin/chromium`` and the ``playwright`` package; without them the
browser tests are skipped, except when the ``CI`` environment variable is set (a failure).
"""

from __future__ import annotations

import json
import re
from typing import Any

import numpy as np
import pytest

from conftest import browser_pages, serve_directory  # tests/conftest.py
from coursekit.sim import twin
from coursekit.sim.firmware import FirmwareOptions
from coursekit.sim.imu import ImuModel
from coursekit.sim.laws import CascadeLaw, PIDLaw, StateFeedbackLaw, Units
from coursekit.studies import balancing as bl
from coursekit.views import twin_web as tw

TIMEOUT_MS = 120_000
ATOL, RTOL = 1e-9, 1e-12
INTEGER_KEYS = ("balancing", "imu_raw", "steps")
FLOAT_KEYS = ("t", "tilt", "rate", "estimate", "target", "command", "motor_speed", "step_rate", "wheel_rate",
              "x", "accel", "push_force", "tilt_acc")
PUSH = twin.Push(0.5, 0.1, 2.0)
TILTS = (0.0, 3.0, 8.0)
MICROSTEPS = (8, 16)
DURATION = 3.0


def grid() -> list[tuple[str, tuple[Any, ...]]]:
    """``(name, run arguments)`` of the designs grid: DESIGNS x TILTS x MICROSTEPS x push."""
    out = []
    for design in bl.DESIGNS:
        for tilt in TILTS:
            for m in MICROSTEPS:
                for push in (None, PUSH):
                    name = f"{design}, {tilt:g} deg, 1/{m}{', push' if push else ''}"
                    out.append((name, (twin.Scenario(DURATION, tilt, push=push), twin.Hardware(microstep=m),
                                       bl.options_for(design), bl.law_for(design, m))))
    return out


_CASCADE8 = bl.law_for("cascade", 8)
#: Scenarios beyond the designs grid, for the firmware's other branches.
EXTRAS: list[tuple[str, tuple[Any, ...], dict[str, Any]]] = [
    ("listing's cascade as printed, 3 deg", (twin.Scenario(3.0, 3.0), twin.Hardware(microstep=8),
                                             FirmwareOptions(), None), {}),
    ("listing's cascade, commands f T b T l t H", (twin.Scenario(4.0, 2.0, commands=(
        (0.5, "f"), (1.2, "T"), (1.5, "b"), (2.2, "T"), (2.5, "l"), (3.0, "t"), (3.2, "H"))),
        twin.Hardware(microstep=16), FirmwareOptions(), None), {}),
    ("angulo ramp driven by commands (32-bit sums)", (twin.Scenario(6.0, 1.0, commands=(
        (0.5, "f"), (2.0, "T"), (3.0, "b"), (4.5, "T"))), twin.Hardware(microstep=8),
        bl.options_for("firmware gains"), None), {}),
    ("angle ramp made a step, gains changed by X, Z, x", (twin.Scenario(3.0, 2.0, commands=(
        (0.2, "X"), (0.4, "Z"), (0.6, "x"), (0.8, "f"), (1.5, "S"), (1.6, "O"), (2.0, "U"), (2.1, "T")),
        angle_ramp=(5.0, 5.0, 5.0)), twin.Hardware(microstep=4), bl.options_for("firmware gains"), None), {}),
    ("thesis PID falls, followed after the fall", (twin.Scenario(2.0, 5.0), twin.Hardware(microstep=8),
                                                   bl.options_for("thesis PID"), bl.law_for("thesis PID", 8)),
     {"continue_after_fall": True}),
    ("exact timer, cascade law", (twin.Scenario(3.0, 4.0), twin.Hardware(microstep=8),
                                  bl.options_for("cascade").with_(exact_timer=True), _CASCADE8), {}),
    ("wiring +1 with the listing (falls)", (twin.Scenario(2.0, 3.0), twin.Hardware(microstep=8, wiring_sign=1),
                                            FirmwareOptions(), None), {}),
    ("full steps, LQR", (twin.Scenario(3.0, 3.0), twin.Hardware(microstep=1), bl.options_for("LQR"),
                         bl.law_for("LQR", 1)), {}),
    ("quarter steps, root-locus, start-up rate", (twin.Scenario(3.0, 2.0, initial_rate=-20.0),
                                                  twin.Hardware(microstep=4), bl.options_for("root-locus redesign"),
                                                  bl.law_for("root-locus redesign", 4)), {}),
    ("noise and bias, cascade, push", (twin.Scenario(3.0, 3.0, push=PUSH),
                                       twin.Hardware(microstep=8, noise=True, bias=True, seed=3),
                                       bl.options_for("cascade"), _CASCADE8), {}),
    ("noise, LQR", (twin.Scenario(3.0, 0.0), twin.Hardware(microstep=16, noise=True, seed=5),
                    bl.options_for("LQR"), bl.law_for("LQR", 16)), {}),
    ("bias only, listing's stability PID, IMU higher", (twin.Scenario(3.0, 3.0),
                                                        twin.Hardware(microstep=8, bias=True, seed=2, imu_height=0.1),
                                                        bl.options_for("firmware gains"), None), {}),
    ("motor 1's direction from the command (wraps)", (twin.Scenario(3.0, 6.0), twin.Hardware(microstep=16),
                                                      bl.options_for("cascade").with_(motor1_direction="tspeed"),
                                                      bl.law_for("cascade", 16)), {}),
]


def random_scenarios(count: int = 24, seed: int = 0) -> list[tuple[str, tuple[Any, ...], dict[str, Any]]]:
    """``count`` seeded random scenarios: any design and micro-step mode, tilt within +-15 deg (engage
    angle widened to 20 deg), a start-up rate, a push of either sign in the first 2 s, noise and bias."""
    rng = np.random.default_rng(seed)
    out = []
    for i in range(count):
        design, m = bl.DESIGNS[int(rng.integers(len(bl.DESIGNS)))], int(rng.choice(twin.MICROSTEPS))
        tilt, rate = float(rng.uniform(-15.0, 15.0)), float(rng.uniform(-30.0, 30.0))
        push = twin.Push(float(rng.uniform(0.0, 2.0)), 0.1, float(rng.uniform(-4.0, 4.0))) if rng.random() < 0.6 else None
        noisy = bool(rng.random() < 0.3)
        out.append((f"random {i}: {design}, {tilt:.2f} deg, {rate:.1f} deg/s, 1/{m}{', push' if push else ''}"
                    f"{', noise' if noisy else ''}",
                    (twin.Scenario(DURATION, tilt, rate, push=push),
                     twin.Hardware(microstep=m, noise=noisy, bias=noisy, seed=i),
                     bl.options_for(design).with_(engage_angle=20.0), bl.law_for(design, m)), {}))
    return out


def cases() -> list[tuple[str, dict[str, Any], dict[str, Any]]]:
    """``(name, config, reference)`` of the grid, the extras and the random scenarios (the Python runs, done once)."""
    out = []
    for name, args, kw in [(n, a, {}) for n, a in grid()] + EXTRAS + random_scenarios():
        cfg = tw.config(*args[:3], law=args[3], **kw)      # before the run, which changes the law's state
        out.append((name, cfg, tw.reference(twin.run(*args[:3], law=args[3], **kw))))
    return out


def compare(js: dict[str, Any], py: dict[str, Any]) -> list[str]:
    """What differs between a JavaScript run and the Python run, beyond the tolerances (empty if nothing)."""
    if "error" in js:
        return [f"run threw {js['error']}"]
    found = [f"{k}: {js[k]!r} != {py[k]!r}" for k in ("n", "fell", "engage_time", "stop_time") if js[k] != py[k]]
    n = min(js["n"], py["n"])
    for k in INTEGER_KEYS:
        a, b = np.asarray(js[k][:n]), np.asarray(py[k][:n])
        if a.shape != b.shape or not np.array_equal(a, b):
            bad = np.flatnonzero(np.any((a != b).reshape(len(a), -1), axis=1)) if a.shape == b.shape else [0]
            found.append(f"{k} differs first at tick {bad[0]}")
    for k in FLOAT_KEYS:
        a, b = np.asarray(js[k][:n], dtype=float), np.asarray(py[k][:n], dtype=float)
        if a.shape != b.shape or not np.allclose(a, b, rtol=RTOL, atol=ATOL, equal_nan=True):
            found.append(f"{k} differs by up to {np.nanmax(np.abs(a - b)) if a.shape == b.shape else 'shape'}")
    return found


def worst(js: dict[str, Any], py: dict[str, Any]) -> float:
    n = min(js["n"], py["n"])
    return float(np.max(np.abs(np.asarray(js["tilt"][:n]) - np.asarray(py["tilt"][:n])), initial=0.0))


# =========================================================================== Python side


def test_config_is_plain_json_with_the_run_s_numbers() -> None:
    law, options = bl.recommended()
    cfg = tw.config(twin.Scenario(2.0, 3.0, push=PUSH), twin.Hardware(microstep=8), options, law)
    text = json.dumps(cfg, allow_nan=False)
    assert json.loads(text) == cfg
    assert cfg["law"]["type"] == "cascade" and cfg["law"]["inner"]["kp"] == law.inner.kp
    assert cfg["law"]["inner"]["units"] == {"microstep": 8, "wiring_sign": -1}
    assert cfg["options"]["engage_angle"] == bl.COURSE_ENGAGE_ANGLE
    assert cfg["scenario"]["push"] == {"start": 0.5, "duration": 0.1, "force": 2.0}
    assert cfg["constants"]["speed_limit"] == 300.0 and cfg["constants"]["fallen"] == twin.FALLEN
    assert cfg["imu"]["draws"] is None and cfg["imu"]["bias_lsb"] == [0.0, 0.0, 0.0]
    assert "Math.fround" in tw.source() and tw.TWIN_JS.suffix == ".js"


def test_law_config_covers_every_law() -> None:
    units = Units(16)
    pid = PIDLaw(-1.0, -2.0, -0.1, 0.01, units, 0.005, reference=0.02)
    assert tw.law_config(None) is None
    assert tw.law_config(pid) == {"type": "pid", "kp": -1.0, "ki": -2.0, "kd": -0.1, "tau": 0.01,
                                  "sample_time": 0.005, "reference": 0.02,
                                  "units": {"microstep": 16, "wiring_sign": -1}}
    cas = tw.law_config(CascadeLaw(pid, 0.1, 0.2, 0.05, 0.5, 0.2, speed_reference=0.3))
    assert cas["type"] == "cascade" and cas["inner"]["kp"] == -1.0 and cas["speed_reference"] == 0.3
    lqr = bl.law_for("LQR", 8)
    assert isinstance(lqr, StateFeedbackLaw)
    sf = tw.law_config(lqr)
    assert sf["type"] == "state-feedback" and np.array_equal(sf["L"], lqr.L) and np.array_equal(sf["K"], lqr.K)
    assert {t for t in tw.LAW_TYPES} == {"pid", "cascade", "state-feedback"}
    with pytest.raises(ValueError, match="law"):
        tw.law_config(object())


@pytest.mark.parametrize(("args", "name"), [
    (("not a scenario",), "scenario"), ((twin.Scenario(1.0), "hw"), "hardware"),
    ((twin.Scenario(1.0), twin.Hardware(), {"kp": 1}), "options"),
])
def test_config_refuses_bad_arguments_naming_them(args: tuple[Any, ...], name: str) -> None:
    with pytest.raises(ValueError, match=name):
        tw.config(*args)


def test_noise_draws_are_the_imu_model_s() -> None:
    hw = twin.Hardware(noise=True, bias=True, seed=7)
    cfg = tw.config(twin.Scenario(0.02), hw)
    draws = np.asarray(cfg["imu"]["draws"]).reshape(-1, 3)
    assert draws.shape == (5, 3)          # setup() and four ticks
    imu = ImuModel(cfg["imu"]["height"], hw.loop_period, cfg["body"]["g"], True, True, 7)
    assert list(imu.bias_lsb) == cfg["imu"]["bias_lsb"]
    imu.reset(0.0, 0.0, 0.0)
    for row in draws:
        r = imu.read()
        want = [b + s * d for b, s, d in zip(imu.bias_lsb, (imu.accel_sigma, imu.accel_sigma, imu.gyro_sigma), row)]
        assert [r.ay, r.az, r.gx] == [int(round(w)) for w in want]


def test_reference_has_the_output_keys_and_events() -> None:
    ref = tw.reference(twin.run(twin.Scenario(1.0, 50.0), twin.Hardware(), FirmwareOptions()))
    assert tuple(ref) == tw.OUTPUT_KEYS
    assert ref["engage_time"] is None and ref["stop_time"] is None and ref["n"] == len(ref["t"])
    assert tw.events(np.array([0, 0, 1, 1, 0, 1], bool), np.arange(6) * 0.5) == (1.0, 2.0)
    assert tw.events(np.array([1, 1], bool), np.arange(2.0)) == (0.0, None)


# =========================================================================== the browser page

PAGE = """<!doctype html><html lang="en"><head><meta charset="utf-8"><link rel="icon" href="data:,">
<title>twin.js (test harness)</title></head><body>
<script type="module">
import * as twin from "./twin.js";
window.twinModules = { real: twin };
window.twinReady = true;
</script></body></html>"""

RUN_JS = """async ([mod, configs]) => {
  const twin = window.twinModules[mod] ?? (window.twinModules[mod] = await import(`./${mod}.js`));
  // one JSON text back (much faster through the protocol than nested arrays; NaN comes back as null)
  return JSON.stringify(configs.map((c) => {
    try { return twin.run(c); } catch (e) { return { error: String(e && e.message) }; }
  }));
}"""




#: Mutants of twin.js: (name, pattern, replacement, the scenarios they are run on: a word of their
#: names); each must make some of those runs differ.
MUTANTS = [
    ("ramps in doubles", r"Math\.fround\(v ([-+]) r\.(dec|inc)\)", r"(v \1 r.\2)", "ramp"),
    ("pulses rounded, not truncated", r"const whole = Math\.trunc\(phase\[m\]\);",
     "const whole = Math.round(phase[m]);", "LQR"),
    ("estimator's prior without B u", r" \+ B\[i\] \* law\.u\)", ")", "LQR"),
    ("cascade's ground speed without the tilt rate", r"c\.radius \* \(u\.wheelRate\(fw\) \+ u\.tiltRate\(fw\)\)",
     "c.radius * u.wheelRate(fw)", "cascade"),
]


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory):
    root = tmp_path_factory.mktemp("twin_web")
    text = tw.source()
    (root / "twin.js").write_text(text, encoding="utf-8")
    for i, (name, pattern, repl, _) in enumerate(MUTANTS):
        mutant, count = re.subn(pattern, repl, text)
        assert count >= 1 and mutant != text, name
        (root / f"mutant{i}.js").write_text(mutant, encoding="utf-8")
    (root / "index.html").write_text(PAGE, encoding="utf-8")
    with serve_directory(root, name="twin-web-http") as base_url:
        yield base_url + "index.html"


@pytest.fixture(scope="module")
def page(chromium: Any, site: str):
    with browser_pages(chromium, TIMEOUT_MS) as pages:
        yield pages.open(site, ready="window.twinReady === true")


@pytest.fixture(scope="module")
def all_cases() -> list[tuple[str, dict[str, Any], dict[str, Any]]]:
    return cases()


def _run(page: Any, configs: list[dict[str, Any]], module: str = "real") -> list[dict[str, Any]]:
    return json.loads(page.evaluate(RUN_JS, [module, configs]))


# =========================================================================== browser tests


@pytest.mark.browser
def test_javascript_twin_agrees_with_sim_twin_on_the_grid(page: Any, all_cases: list, record_property: Any) -> None:
    assert len(all_cases) == len(grid()) + len(EXTRAS) + 24 >= 24 + len(EXTRAS)
    results = _run(page, [c for _, c, _ in all_cases])
    failures, worst_tilt = [], 0.0
    for (name, _, py), js in zip(all_cases, results):
        problems = compare(js, py)
        if problems:
            failures.append(f"{name}: " + "; ".join(problems))
        else:
            worst_tilt = max(worst_tilt, worst(js, py))
    record_property("twin_web_worst_tilt_deg", worst_tilt)
    assert not failures, f"{len(failures)} of {len(all_cases)} scenarios differ:\n" + "\n".join(failures)
    # the grid exercises what it claims to: falls and not, stops, pushes, every law type
    refs = [py for _, _, py in all_cases]
    assert any(r["fell"] for r in refs) and any(not r["fell"] for r in refs)
    assert any(r["stop_time"] is not None for r in refs) and all(r["engage_time"] is not None for r in refs)
    assert {c["law"]["type"] if c["law"] else None for _, c, _ in all_cases} == {None, *tw.LAW_TYPES}
    assert any(max(abs(f) for f in r["push_force"]) > 0 for r in refs)


@pytest.mark.browser
def test_a_wrong_gain_makes_the_comparison_fail(page: Any, all_cases: list) -> None:
    moving = [(n, c, p) for n, c, p in all_cases
              if not p["fell"] and c["law"] is not None and c["scenario"]["initial_tilt"] != 0]
    chosen = [next(x for x in moving if x[1]["law"]["type"] == kind) for kind in tw.LAW_TYPES]
    wrong = []
    for _, c, _ in chosen:
        c = json.loads(json.dumps(c))
        law = c["law"]["inner"] if c["law"]["type"] == "cascade" else c["law"]
        if "kp" in law:
            law["kp"] *= 1.01
        else:
            law["K"][0] *= 1.01
        wrong.append(c)
    for (name, _, py), js in zip(chosen, _run(page, wrong)):
        assert compare(js, py), f"{name}: a 1 % wrong gain went unnoticed"
    listing = next((c, p) for n, c, p in all_cases
                   if c["law"] is None and not p["fell"] and c["scenario"]["initial_tilt"] != 0)
    bad = json.loads(json.dumps(listing[0]))
    bad["options"]["stability_gains"][0] += 0.5
    assert compare(_run(page, [bad])[0], listing[1]), "a wrong firmware gain went unnoticed"


@pytest.mark.browser
@pytest.mark.parametrize("index", range(len(MUTANTS)), ids=[m[0] for m in MUTANTS])
def test_a_mutant_of_the_twin_fails_the_comparison(page: Any, all_cases: list, index: int) -> None:
    name, *_, word = MUTANTS[index]
    some = [case for case in all_cases if word in case[0]]
    assert some, word
    results = _run(page, [c for _, c, _ in some], module=f"mutant{index}")
    assert any(compare(js, py) for (_, _, py), js in zip(some, results)), \
        f"mutant {name!r} passed all {len(some)} scenarios with {word!r}"


def _with(cfg: dict[str, Any], path: str, value: Any) -> dict[str, Any]:
    cfg = json.loads(json.dumps(cfg))
    *head, last = path.split(".")
    node = cfg
    for key in head:
        node = node[int(key)] if isinstance(node, list) else node[key]
    if isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value
    return cfg


@pytest.mark.browser
def test_bad_input_throws_naming_the_parameter(page: Any) -> None:
    law, options = bl.recommended()
    base = tw.config(twin.Scenario(1.0, 3.0), twin.Hardware(microstep=8), options, law)
    noisy = tw.config(twin.Scenario(1.0, 3.0), twin.Hardware(microstep=8, noise=True), options, law)
    cases = [
        (_with(base, "scenario.duration", -1.0), "scenario.duration"),
        (_with(base, "scenario.duration", 0.001), "scenario.duration"),
        (_with(base, "law.type", "fuzzy"), "law.type"),
        (_with(base, "law.inner.tau", 0.0), "law.inner.tau"),
        (_with(base, "hardware.microstep", 3), "hardware.microstep"),
        (_with(base, "options.stability_gains.0", "12"), "options.stability_gains[0]"),
        (_with(base, "options.stop_angle", 5.0), "options.stop_angle"),
        (_with(base, "scenario.initial_tilt", 85.0), "scenario.initial_tilt"),
        (_with(base, "scenario.commands", [[0.1, "Q"]]), "scenario.commands[0][1]"),
        (_with(base, "scenario.push", {"start": 0.95, "duration": 0.1, "force": 1.0}), "scenario.push"),
        (_with(noisy, "imu.draws", [0.0, 1.0]), "imu.draws"),
        (_with(base, "body", None), "body"),
    ]
    results = _run(page, [c for c, _ in cases])
    for (_, name), js in zip(cases, results):
        assert "error" in js and name in js["error"], (name, js.get("error"))
    inf_gain = page.evaluate("(c) => { c.law.inner.kp = Infinity; try { window.twinModules.real.run(c); return null; }"
                             " catch (e) { return e.message; } }", base)
    assert inf_gain and "law.inner.kp" in inf_gain and "finite" in inf_gain
    assert "error" not in _run(page, [base])[0], "a good config still runs after the bad ones"


@pytest.mark.browser
def test_noise_without_python_s_draws_is_seeded(page: Any) -> None:
    cfg = tw.config(twin.Scenario(2.0, 0.0), twin.Hardware(microstep=8, noise=True), *bl.recommended()[::-1])
    own = _with(_with(cfg, "imu.draws", None), "imu.seed", 4)
    a, b, c = _run(page, [own, own, _with(own, "imu.seed", 5)])
    assert a["imu_raw"] == b["imu_raw"] and a["imu_raw"] != c["imu_raw"]
    assert not a["fell"]
    # released at 50 deg, beyond the engage angle: the motors never run, so the body falls the same
    # way with and without noise and the readings differ by the noise alone
    falling = _with(_with(own, "scenario.initial_tilt", 50.0), "scenario.duration", 0.5)
    noisy, quiet = _run(page, [falling, _with(falling, "imu.noise", False)])
    assert noisy["engage_time"] is None and noisy["n"] == quiet["n"] > 20
    diff = np.asarray(noisy["imu_raw"], dtype=float) - np.asarray(quiet["imu_raw"], dtype=float)
    sigma = np.array([cfg["imu"]["accel_sigma"], cfg["imu"]["accel_sigma"], cfg["imu"]["gyro_sigma"]])
    ratio = np.std(diff, axis=0) / sigma
    assert np.all((ratio > 0.5) & (ratio < 2.0)), ratio


@pytest.mark.browser
def test_rounding_is_python_s(page: Any) -> None:
    values = [0.5, 1.5, 2.5, -0.5, -1.5, -2.5, -3.5, 3.4999999999999996, 0.49999999999999994, 16383.5, -32768.5,
              1e15 + 0.5, 7.0, -7.0]
    got = page.evaluate("(v) => v.map(window.twinModules.real.roundHalfEven)", values)
    assert got == [round(v) for v in values]
