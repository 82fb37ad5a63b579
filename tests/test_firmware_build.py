"""Taking the firmware to the robot (issue 11, item 9): board builds, the printed listing's fixes, software in the loop.

* The course's firmware (:mod:`coursekit.views.firmware_source`) for a PID law, a
  state-feedback law and the listing's own cascade builds for the ATmega32U4 with
  the Arduino AVR core, and fits the Pro Micro (flash and static RAM printed).
* The thesis's listing, read from its text at test time, builds with
  ``PRINTED_FIXES`` and not without any one of them; without ``-fpermissive`` it
  needs ``STRICT_FIXES`` too; what it occupies is the claim set's record.
* Software in the loop: the control routine compiled for this machine (double
  precision) is fed, tick by tick, the IMU readings and step counts of twin runs,
  and gives the Python mirror's controlOutput, motor speeds (to 1e-9 relative),
  timer periods and directions (exactly).

The AVR tests skip when avr-gcc or the Arduino core is missing (``.ci/run``
installs them), the printed-listing tests when the thesis's text is not beside
the repository (``../shared/seeds``) or in ``$COURSEKIT_SEEDS``. Builds are cached
in one temporary folder per session.
"""

from __future__ import annotations

import math
import os
import re
import tomllib
from fnmatch import fnmatch
from pathlib import Path

import numpy as np
import pytest

from coursekit.studies import balancing as bl

from coursekit.claimsets import firmware_build as claimset
from coursekit.sim.firmware import Firmware, FirmwareOptions
from coursekit.sim.laws import CascadeLaw, PIDLaw, StateFeedbackLaw, Units
from coursekit.sim.twin import Hardware, Scenario, run
from coursekit.sources import cintra2021 as src
from coursekit.views import firmware_build as fb
from coursekit.views.firmware_source import render_firmware, template

ROOT = Path(__file__).resolve().parents[1]
AVR_MISSING = fb.toolchain_missing()
HOST_MISSING = fb.host_compiler_missing()
SEED = fb.find_seed()
# Without the toolchains these tests skip with the reason, except in CI (the environment variable CI set),
# where .ci/run installs them: there a missing toolchain is a failure, not a skip.
_IN_CI = bool(os.environ.get("CI"))
needs_avr = pytest.mark.skipif(AVR_MISSING is not None and not _IN_CI, reason=f"board build: {AVR_MISSING}")
needs_host = pytest.mark.skipif(HOST_MISSING is not None and not _IN_CI, reason=f"host build: {HOST_MISSING}")
needs_seed = pytest.mark.skipif(SEED is None, reason=f"the thesis's text {fb.SEED_NAME} is neither in "
                                                     "../shared/seeds beside the repository nor in $COURSEKIT_SEEDS")

MICROSTEP = 8
T = Hardware().loop_period
# A made-up state feedback for the four-state model at 5 ms (A, B rounded from the corrected robot). Its
# wheel-rate gain keeps the firmware's own loop (command -> limited speed -> wheel rate -> command) contracting
# when the body does not close it, as in the replay below: with the LQR's gains that loop grows by about 1.2 per
# tick without the body, and numpy's BLAS, whose summation order no C loop reproduces, parts from the C++ by one
# ulp that grows to O(1) within 200 ticks.
SF_A = [[1.000526, 0.005001, 0.0, 0.0], [0.210545, 1.000526, 0.0, 0.0], [0.0, 0.0, 1.0, 0.005], [0.0, 0.0, 0.0, 1.0]]
SF_B = [-4.84e-06, -0.00193461, 1.25e-05, 0.005]
SF_C = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]]
SF_K = [-1500.0, -200.0, -50.0, 10.0]
SF_L = [[0.6, 0.0, 0.0], [0.0, 0.6, 0.0], [0.0, 0.0, 0.6], [0.0, 0.0, 0.0]]


def pid_law() -> PIDLaw:
    return PIDLaw(-40, -200, -2, 0.01, Units(MICROSTEP), 0.005)


def state_feedback_law() -> StateFeedbackLaw:
    return StateFeedbackLaw(SF_A, SF_B, SF_C, SF_K, SF_L, Units(MICROSTEP), 0.005)


def cascade_law() -> CascadeLaw:
    return CascadeLaw(pid_law(), 0.05, 0.01, src.TABLE3_WHEEL_RADIUS.value, 0.1, 0.2)


LAWS = {"pid": pid_law, "state_feedback": state_feedback_law, "listing": lambda: None}


@pytest.fixture(scope="session")
def build_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("firmware")


_BOARD_BUILDS: dict[str, fb.BuildReport] = {}


def board_build(name: str, build_dir: Path) -> fb.BuildReport:
    if name not in _BOARD_BUILDS:
        _BOARD_BUILDS[name] = fb.build_for_board(render_firmware(LAWS[name]()), build_dir / name,
                                                 cache_dir=build_dir / "objects")
    return _BOARD_BUILDS[name]


# ------------------------------------------------------------------------------ the rendered source
def test_rendered_source_takes_its_numbers_from_the_sources_and_the_law() -> None:
    law = pid_law()
    fw = render_firmware(law, FirmwareOptions(speed_status=False))
    assert set(fw.files) == {"coursekit_balance.ino", "control.h", "control.cpp"}
    c = fw.constants
    assert float(c["CK_MAX_SPEED"]) == src.APPENDIX_XI_SPEED_LIMIT.value
    assert float(c["CK_MAX_ACCEL"]) == src.APPENDIX_XI_MAX_ACCEL.value
    assert float(c["CK_ENGAGE_ANGLE"]) == src.APPENDIX_XI_ENGAGE_ANGLE.value
    assert float(c["CK_STOP_ANGLE"]) == src.APPENDIX_XI_STOP_ANGLE.value
    assert float(c["CK_TIMER_HZ"]) == src.APPENDIX_XI_TIMER.value[1]
    assert c["CK_SPEED_STATUS"] == "false"
    for name in ("kp", "ki", "kd", "tau"):       # repr: the C++ constant is the same double
        assert float(c[f"CK_PID_{name.upper()}"]) == getattr(law, name)
    assert float(c["CK_RATE_PER_UNIT"]) == law.units.rate_per_unit
    board = fw.files["coursekit_balance.ino"]
    assert f"#define CK_SAMPLE_TIME_US {src.APPENDIX_XI_SAMPLE_TIME.value}UL" in board
    for pin in src.APPENDIX_XI_PINOUT.value:
        assert f"PORT{pin[1]}" in board and f"_BIT {pin[2:]}" in board
    listing = render_firmware(None).constants
    assert [float(listing[f"CK_STABILITY_{k}"]) for k in ("KP", "KI", "KD")] == list(
        src.APPENDIX_XI_STABILITY_GAINS.value)
    assert float(listing["CK_TA_PRINTED"]) == src.APPENDIX_XIII_TA.value
    sf = render_firmware(state_feedback_law()).constants
    assert sf["CK_SF_K[4]"] == "{" + ", ".join(repr(k) for k in SF_K) + "}"


def test_render_refuses_what_it_cannot_run() -> None:
    with pytest.raises(ValueError, match="law"):
        render_firmware(object())
    with pytest.raises(ValueError, match="options"):
        render_firmware(None, options={"speed_status": False})  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="sketch"):
        render_firmware(None, sketch="not a name")
    three = StateFeedbackLaw(np.eye(3), np.ones(3), np.eye(3), np.ones(3), np.eye(3), Units(8), 0.005)
    with pytest.raises(ValueError, match="four states"):
        render_firmware(three)


#: The only numbers the templates may type: indices and counts (the 14-byte burst of the MPU-6050 and the byte
#: offsets 2-5 and 8-9 of ay, az and gx in it, 6 offset registers, 8-bit shifts, 3 measured states), the halves
#: and twos of Tustin's rule and of the means, zero, one, and microseconds to seconds.
_STRUCTURAL = {"0", "1", "2", "3", "4", "5", "6", "8", "9", "14", "0.0f", "0.5", "1.0", "2.0", "1.0e-6"}


def test_templates_hold_no_published_number_and_ship_with_the_package() -> None:
    folder = ROOT / "src" / "coursekit" / "views" / "firmware_templates"
    names = sorted(p.name for p in folder.iterdir())
    for name in names:
        text = re.sub(r"//[^\n]*", "", template(name))
        numbers = set(re.findall(r"(?<![\w.])\d+(?:\.\d*)?(?:e-?\d+)?f?(?![\w.])", text))
        assert numbers <= _STRUCTURAL, f"{name} types numbers: {sorted(numbers - _STRUCTURAL)}"
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    patterns = config["tool"]["setuptools"]["package-data"]["coursekit"]
    assert all(any(fnmatch(f"views/firmware_templates/{n}", p) for p in patterns) for n in names)


@needs_seed
def test_the_course_firmware_is_not_the_listing() -> None:
    """The course cites the listing and writes its own code: no line of 30 characters or more in common."""
    files, _ = fb.printed_listing(SEED.read_text(encoding="utf-8"))
    printed = {line.strip() for text in files.values() for line in text.splitlines() if len(line.strip()) >= 30}
    ours = {line.strip() for law in LAWS.values() for text in render_firmware(law()).files.values()
            for line in text.splitlines()}
    assert not printed & ours


# ------------------------------------------------------------------------------ the board builds
@needs_avr
@pytest.mark.parametrize("name", sorted(LAWS))
def test_course_firmware_builds_and_fits_the_pro_micro(name: str, build_dir: Path) -> None:
    report = board_build(name, build_dir)
    assert report.ok, report.log
    print(f"\n{name}: {report.summary()}")
    assert 0 < report.flash <= report.flash_limit and 0 < report.ram <= report.ram_limit
    assert report.flash_limit == min(30 * 1024, 28 * 1024) and report.ram_limit == 2 * 1024
    assert report.fits and report.hex is not None and report.hex.stat().st_size > report.flash


@needs_avr
@needs_seed
def test_printed_firmware_builds_with_its_fixes(build_dir: Path) -> None:
    report = fb.build_printed_firmware(SEED, build_dir / "printed", cache_dir=build_dir / "objects")
    assert report.ok, report.log
    print(f"\nprinted (fixes {', '.join(claimset.fixes_needed())}): {report.summary()}")
    assert report.fits
    record, tol = claimset.PRINTED_BUILD, claimset.PRINTED_BUILD_TOLERANCE
    assert math.isclose(report.flash, record["flash"], rel_tol=tol), (report.flash, record)
    assert math.isclose(report.ram, record["ram"], rel_tol=tol), (report.ram, record)
    assert "clean-up page_fences: 38" in report.notes and any(n.startswith("clean-up trailing") for n in report.notes)


@needs_avr
@needs_seed
@pytest.mark.parametrize("fix", claimset.PRINTED_FIXES, ids=lambda f: f.id)
def test_each_printed_fix_is_needed(fix: claimset.TextEdit, build_dir: Path) -> None:
    rest = tuple(f for f in claimset.PRINTED_FIXES if f is not fix)
    report = fb.build_printed_firmware(SEED, build_dir / f"without-{fix.id}", fixes=rest,
                                       cache_dir=build_dir / "objects")
    assert not report.ok and report.errors(), f"builds without {fix.id}"


@needs_avr
@needs_seed
def test_iso_cxx_needs_the_char_fix_too(build_dir: Path) -> None:
    strict = fb.build_printed_firmware(SEED, build_dir / "iso", permissive=False, cache_dir=build_dir / "objects")
    assert not strict.ok and any("const char*" in e for e in strict.errors())
    fixed = fb.build_printed_firmware(SEED, build_dir / "iso-fixed", fixes=claimset.PRINTED_FIXES
                                      + claimset.STRICT_FIXES, permissive=False, cache_dir=build_dir / "objects")
    assert fixed.ok, fixed.log


@needs_seed
def test_fixes_land_where_they_say() -> None:
    files, counts = fb.printed_listing(SEED.read_text(encoding="utf-8"))
    assert set(files) == {name for _numeral, name in fb.LISTING_FILES} and all(counts.values())
    for fix in claimset.PRINTED_FIXES + claimset.STRICT_FIXES:
        assert fix.occurrences(files[fix.file]) == fix.count, fix.id
        assert fix.claim in {"twip.build.printed"} | {f"twip.twin.code.{k}" for k in (
            "declarations", "eeprom_names", "stop_block", "wire_calls", "char_literal")}
    fixed = fb.apply_fixes(files, claimset.PRINTED_FIXES)
    assert "beginTransaction" not in fixed["mpu6050.cpp"] and "EEProm" not in fixed[claimset.MAIN]
    with pytest.raises(ValueError, match="expects"):
        fb.apply_fixes(fixed, claimset.PRINTED_FIXES[:1])


def test_ino_to_cpp_declares_functions_before_use() -> None:
    cpp = fb.ino_to_cpp("x.ino", "int a = 0;\nvoid loop() { f(2); }\n// g()\nfloat f(float dt) {\n  return dt;\n}\n"
                                 "ISR(TIMER1_COMPA_vect) {\n}\n")
    assert cpp.index("float f(float dt);") < cpp.index("void loop() {")
    assert "ISR(TIMER1_COMPA_vect);" not in cpp and '#line 2 "x.ino"' in cpp


# ------------------------------------------------------------------------------ software in the loop
SIL_CASES = {
    "listing, speed loop off": (lambda: None, FirmwareOptions(speed_status=False), Scenario(2.0, 3.0)),
    "listing as printed": (lambda: None, FirmwareOptions(), Scenario(2.0, 3.0)),
    "PIDLaw": (pid_law, FirmwareOptions(speed_status=False), Scenario(2.0, 3.0)),
    "StateFeedbackLaw": (state_feedback_law, FirmwareOptions(speed_status=False), Scenario(2.0, 3.0)),
    "CascadeLaw": (cascade_law, FirmwareOptions(speed_status=False), Scenario(2.0, 3.0)),
    "the recommended design (cascade)": (lambda: bl.recommended()[0], bl.recommended()[1], Scenario(2.0, 5.0)),
    "PIDLaw of the wrong sign, falls and stops": (
        lambda: PIDLaw(40, 0, 0, 0.01, Units(MICROSTEP), 0.005), FirmwareOptions(speed_status=False),
        Scenario(1.5, 3.0)),
}


@needs_host
@pytest.mark.parametrize("case", sorted(SIL_CASES))
def test_host_routine_matches_the_mirror_tick_by_tick(case: str, build_dir: Path) -> None:
    make_law, options, scenario = SIL_CASES[case]
    hardware = Hardware(microstep=MICROSTEP)
    twin = run(scenario, hardware, options, law=make_law(), continue_after_fall=True)
    host = fb.build_for_host(render_firmware(make_law(), options), build_dir / "host")
    mirror = Firmware(options, make_law())
    ay0, az0, _ = (int(v) for v in twin.imu_raw[0])
    mirror.setup(ay0, az0)
    host.setup(ay0, az0)
    floats, wrong_way, stops = [], 0, 0
    for k, (ay, az, gx) in enumerate(twin.imu_raw.astype(int)):
        steps = tuple(int(s) for s in twin.steps[k - 1]) if k else (0, 0)
        mirror.steps = list(steps)                 # what the interrupts counted, as the twin did
        mirror.loop(ay, az, gx, hardware.loop_period)
        assert mirror.control_output == twin.command[k] and tuple(mirror.speed_motor) == tuple(twin.motor_speed[k])
        tick = host.loop(ay, az, gx, hardware.loop_period, steps)
        assert tick.ocr == tuple(mirror.ocr) and tick.direction == tuple(mirror.dir), k
        assert tick.steps == tuple(mirror.steps) and tick.balancing == mirror.balancing, k
        floats.append(((mirror.control_output, *mirror.speed_motor, mirror.current_angle, mirror.target_angle),
                       (tick.control_output, *tick.speed_motor, tick.current_angle, tick.target_angle)))
        wrong_way += any(d != 0 and d != np.sign(s) for d, s in zip(tick.direction, tick.speed_motor))
        stops += not tick.balancing
    py, cc = (np.array(a) for a in zip(*floats))
    np.testing.assert_allclose(cc, py, rtol=1e-9, atol=1e-12)
    worst = float(np.max(np.abs(cc - py) / np.maximum(np.abs(py), 1e-300)))
    print(f"\n{case}: {len(py)} ticks, worst relative difference {worst:.1e}; "
          f"{int(np.sum(twin.balancing))} balancing; {wrong_way} with a motor stepping against its speed")
    assert twin.balancing.any() and len(py) == round(scenario.duration / T)
    if "falls" in case:
        assert twin.fell and stops > 0


@needs_avr
def test_the_recommended_design_builds_and_fits_the_pro_micro(build_dir: Path) -> None:
    law, options = bl.recommended()
    report = fb.build_for_board(render_firmware(law, options), build_dir / "recommended",
                                cache_dir=build_dir / "objects")
    assert report.ok, report.log
    print(f"\nrecommended {bl.RECOMMENDED}: {report.summary()}")
    assert report.fits and 0 < report.flash <= report.flash_limit and 0 < report.ram <= report.ram_limit


# ------------------------------------------------------------------------------ the claims
def test_claims_agree_with_their_verdicts() -> None:
    results = {c.id: c.evaluate() for c in claimset.claims()}
    assert set(results) == {"twip.build.printed", "twip.build.flash"}
    assert all(r.agrees for r in results.values()), {k: (r.computed_verdict, r.error) for k, r in results.items()}
    assert results["twip.build.printed"].recomputed == tuple(f.id for f in claimset.PRINTED_FIXES)
    flash, bootloader, _sram, _eeprom = src.TABLE5_MEMORY.value
    assert results["twip.build.flash"].claim.published == flash - bootloader
    assert 0 < results["twip.build.flash"].recomputed < flash - bootloader
