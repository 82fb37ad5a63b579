"""Processor in the loop (:mod:`coursekit.views.firmware_pil`, issue 23 items 1 and 2): the exact
firmware image of the recommended design runs on simavr's ATmega32U4 against the twin's body, balances
from 5 degrees and follows the Python twin; and every board-code mutant (a motor's DIR polarity,
swapped, mis-read or mis-scaled sensor bytes, a wrong axis, a wrong timer prescaler or compare value,
the law's sign, a missed engage check) fails the same check.

Needs simavr and libsimavr-dev (Debian) besides the AVR toolchain: skipped without them, except under
CI, where ``.ci/run`` installs them and a missing one fails.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from coursekit.sim.twin import Hardware, Scenario
from coursekit.sim.twin import run as twin_run
from coursekit.sources import cintra2021
from coursekit.studies import balancing as bl
from coursekit.views import firmware_build as fb
from coursekit.views import firmware_pil as pil
from coursekit.views.firmware_source import _MPU_RESET_MS, FAILSAFE, render_firmware

_IN_CI = bool(os.environ.get("CI"))
_MISSING = pil.simavr_missing() or fb.toolchain_missing()
pytestmark = pytest.mark.skipif(_MISSING is not None and not _IN_CI, reason=f"PIL: {_MISSING}")

HARDWARE = Hardware(microstep=bl.RECOMMENDED[1])
#: The release the issue asks for: 5 degrees, held still until setup() reads the sensor.
RELEASE = Scenario(3.0, 5.0)
#: A mutant's run: long enough for every wrong image to show (the slowest, a timer compare value
#: that turns the robot, turns it past 2 degrees within 1.5 s).
SHORT = Scenario(2.0, 5.0)
#: Held at 20 degrees, beyond the engage angle (10) and inside the stop angle (40).
LEANING = Scenario(1.0, 20.0)
#: A board calibrated beforehand (the twin's IMU has no bias here): the runs need not wait out the
#: gyro's calibration at power-on, which the calibration tests below run.
CALIBRATED = pil.calibrated_eeprom(HARDWARE)


@pytest.fixture(scope="module")
def work(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("pil")


@pytest.fixture(scope="module")
def exe(work: Path) -> Path:
    return pil.build_harness(work / "harness")


@pytest.fixture(scope="module")
def design():
    """The recommended design's options and source. A balance law holds state that a twin run
    changes (the cascade moves its inner PID's reference), so every twin run below gets a fresh
    law from :func:`fresh_law`, and the source is rendered from one that never ran."""
    law, options = bl.recommended()
    return None, options, render_firmware(law, options)


def fresh_law():
    return bl.recommended()[0]


@pytest.fixture(scope="module")
def image(design, work: Path) -> Path:
    report = fb.build_for_board(design[2], work / "recommended", cache_dir=work / "objects")
    assert report.ok, report.log
    return report.elf


@pytest.fixture(scope="module")
def twin(design):
    _, options, _ = design
    return twin_run(RELEASE, HARDWARE, options, law=fresh_law())


@pytest.fixture(scope="module")
def released(image: Path, exe: Path) -> pil.PilRun:
    return pil.run(image, RELEASE, HARDWARE, exe=exe, eeprom=CALIBRATED)


def test_the_image_boots_and_configures_the_sensor(released: pil.PilRun) -> None:
    regs = released.registers
    assert regs[0x6B] == 0x01, "PWR_MGMT_1: awake, clocked from the X gyro"
    assert regs[0x1B] == 0x00 and regs[0x1C] == 0x00, "±250 deg/s and ±2 g, the scales control.cpp divides by"
    assert regs[0x1A] == 5, "CONFIG: DLPF_CFG 5 (10 Hz), the twin's IMU model"
    assert pil.full_scale_divisors(regs) == (1, 1)
    # setup() is done after the reset delay, the wait for the gyro's start-up and the wait for the
    # robot to be still (it is held), then one read per period
    boot = (_MPU_RESET_MS + FAILSAFE["STARTUP_MS"] + FAILSAFE["STILL_MS"]) / 1000
    assert boot < released.setup_cycle / pil.CLOCK_HZ < boot + 0.015
    period = np.median(released.period)
    assert period == pytest.approx(HARDWARE.loop_period * pil.CLOCK_HZ, rel=0.005)
    assert np.all(released.ignored == 0) and released.samples[-1].naks == 0


def test_the_recommended_image_balances_from_5_degrees_and_follows_the_twin(released: pil.PilRun, twin) -> None:
    c = pil.compare(released, twin)
    print(f"\nPIL against the twin over {c.ticks} ticks: worst {c.worst_deg:.3f} deg, rms {c.rms_deg:.4f} deg; "
          f"heading at the end {released.heading[-1]:.3f} deg")
    assert c.ok, c.problems
    assert twin.upright and released.upright
    assert released.balancing[5:].all() and abs(released.tilt[-1]) < 0.5
    # the mutants below differ from the twin by 1.8 degrees or more, or fall


def test_the_image_does_not_engage_beyond_the_engage_angle(image: Path, exe: Path) -> None:
    r = pil.run(image, LEANING, HARDWARE, exe=exe, eeprom=CALIBRATED)
    assert not r.balancing.any() and not r.enabled.any()
    assert float(np.max(np.abs(r.wheel))) == 0.0
    assert r.fell                                             # nothing holds it: it falls over


@dataclass(frozen=True)
class Mutant:
    file: str            # "ino" (the board file) or a file name of the sketch
    old: str
    new: str
    scenario: Scenario = SHORT
    more: tuple[tuple[str, ...], ...] = ()      # further edits: (old, new) of the same file, or (file, old, new)


MUTANTS = {
    "motor 1 DIR polarity": Mutant("ino", "if (dir > 0) CK_LOW(CK_DIR1_PORT, CK_DIR1_BIT);",
                                   "if (dir > 0) CK_HIGH(CK_DIR1_PORT, CK_DIR1_BIT);"),
    "motor 2 DIR polarity": Mutant("ino", "if (dir > 0) CK_HIGH(CK_DIR2_PORT, CK_DIR2_BIT);",
                                   "if (dir > 0) CK_LOW(CK_DIR2_PORT, CK_DIR2_BIT);"),
    "gx from the gyro-Y bytes": Mutant("ino", "*gx = (int16_t)((b[8] << 8) | b[9]);",
                                       "*gx = (int16_t)((b[10] << 8) | b[11]);"),
    "gx's bytes swapped": Mutant("ino", "*gx = (int16_t)((b[8] << 8) | b[9]);", "*gx = (int16_t)((b[9] << 8) | b[8]);"),
    "ay and az swapped": Mutant("ino", "*ay = (int16_t)((b[2] << 8) | b[3]);\n    *az = (int16_t)((b[4] << 8) | b[5]);",
                                "*ay = (int16_t)((b[4] << 8) | b[5]);\n    *az = (int16_t)((b[2] << 8) | b[3]);"),
    "ay from the X axis": Mutant("ino", "*ay = (int16_t)((b[2] << 8) | b[3]);", "*ay = (int16_t)((b[0] << 8) | b[1]);"),
    "gyro at ±500 deg/s": Mutant("ino", "ck_mpu_write(CK_MPU_GYRO_CONFIG, CK_MPU_GYRO_FS_SEL);",
                                 "ck_mpu_write(CK_MPU_GYRO_CONFIG, (1 << 3));"),
    "timer 1 prescaler 64": Mutant("ino", "TCCR1B = (1 << WGM12) | CK_TIMER1_CLOCK_SELECT;",
                                   "TCCR1B = (1 << WGM12) | (1 << CS11) | (1 << CS10);"),
    "timer 3 compare value halved": Mutant("ino", "OCR3A = ck_ocr[1];", "OCR3A = ck_ocr[1] / 2;"),
    "the law's sign": Mutant("control.cpp", "ck_control_output = ck_law_update(dt);",
                             "ck_control_output = -ck_law_update(dt);"),
    # the engage angle is checked twice: by the control routine, and by the board's arming (still
    # near upright), which a missed check must miss too to matter
    "no engage check": Mutant("control.cpp", "fabs(ck_current_angle) < CK_ENGAGE_ANGLE && ", "", LEANING,
                              more=(("ino", "ck_engage_allowed = ck_still(gx, atan2((real_t)ay, (real_t)az) * RAD_TO_DEG);",
                                     "ck_engage_allowed = true;"),)),
}


def _mutate(files: dict[str, str], sketch: str, m: Mutant) -> dict[str, str]:
    files = dict(files)
    for edit in ((m.file, m.old, m.new), *((m.file, *e) if len(e) == 2 else e for e in m.more)):
        file, old, new = edit
        name = f"{sketch}.ino" if file == "ino" else file
        assert files[name].count(old) == 1, f"the mutant's text is not (once) in {name}: {old!r}"
        files[name] = files[name].replace(old, new)
    return files


def _judge(r: pil.PilRun, twin_of_scenario, scenario: Scenario) -> tuple[str, ...]:
    """The check a correct image passes: it follows the twin from a release, and from a lean beyond
    the engage angle it neither lights its LED nor enables a driver."""
    if scenario is LEANING:
        problems = []
        if r.balancing.any():
            problems.append("engaged at 20 degrees")
        if r.enabled.any():
            problems.append("enabled a driver at 20 degrees")
        return tuple(problems)
    return pil.compare(r, twin_of_scenario).problems


@pytest.mark.parametrize("name", sorted(MUTANTS))
def test_a_board_code_mutant_fails_the_pil_check(name: str, design, work: Path, exe: Path) -> None:
    _, options, source = design
    m = MUTANTS[name]
    files = _mutate(dict(source.files), source.sketch, m)
    report = fb.build_for_board(files, work / "mutants" / name.replace(" ", "_"), cache_dir=work / "objects")
    assert report.ok and report.fits, report.log             # it builds and fits: only the PIL can tell
    r = pil.run(report.elf, m.scenario, HARDWARE, exe=exe, eeprom=CALIBRATED)
    problems = _judge(r, twin_run(m.scenario, HARDWARE, options, law=fresh_law()), m.scenario)
    print(f"\n{name}: {problems[:2]}")
    assert problems, f"the mutant '{name}' passed the PIL check"


def test_the_unmutated_image_passes_the_mutants_checks(design, image: Path, exe: Path) -> None:
    """The check of the mutants, on the real image, from both scenarios: it passes."""
    _, options, _ = design
    for scenario in (SHORT, LEANING):
        r = pil.run(image, scenario, HARDWARE, exe=exe, eeprom=CALIBRATED)
        assert _judge(r, twin_run(scenario, HARDWARE, options, law=fresh_law()), scenario) == ()


def test_the_driver_refuses_bad_input(image: Path, exe: Path, tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="elf"):
        pil.Harness(tmp_path / "none.elf", exe)
    with pytest.raises(ValueError, match="startup_cycles"):
        pil.Harness(image, exe, startup_cycles=-1)
    with pil.Harness(image, exe) as h:
        with pytest.raises(ValueError, match="words"):
            h.set_imu((0, 0, 40000, 0, 0, 0, 0))
        with pytest.raises(ValueError, match="max_cycles"):
            h.tick(0)
        s = h.tick(pil.CLOCK_HZ)
        assert s.reason == "sample" and s.register_writes >= 11
    with pytest.raises(RuntimeError, match="answered"):
        pil.Sample.parse("tick sample 1 2 3")
    with pytest.raises(ValueError, match="registers"):
        pil.full_scale_divisors(b"\x00" * 4)
    with pytest.raises(ValueError, match="scenario"):
        pil.run(image, "5 degrees", HARDWARE, exe=exe)
    with pytest.raises(ValueError, match="tolerance_deg"):
        pil.compare(pil.run(image, Scenario(0.05, 1.0), HARDWARE, exe=exe, eeprom=CALIBRATED), None, tolerance_deg=0)


def test_a_sample_counts_only_the_pulses_of_an_enabled_driver() -> None:
    # motor 1: 5 pulses DIR low enabled, 2 DIR low disabled, 1 DIR high enabled; motor 2: 3 DIR high enabled
    s = pil.Sample.parse("tick sample 100 5 2 1 0 0 0 3 0 0 1 0 0 1 4 0 12 0 1")
    assert s.wheel_pulses(0) == 5 - 1 and s.ignored_pulses(0) == 2
    assert s.wheel_pulses(1) == 3 and s.ignored_pulses(1) == 0
    assert s.led == 1 and s.bursts == 4 and s.sensor_awake


# ------------------------------------------------------------------------------ the cycle budget
from coursekit.views.firmware_pil import budget  # noqa: E402

#: Designs whose worst case is over half the period today (measured; see the closing note of
#: issue 23): strict, so that a faster image turns the mark into a failure to remove.
OVER_BUDGET = {"LQR": "its observer and gains take about 29,800 cycles per tick in float32 (a telemetry frame "
                      "included): 59.3 % of the period in the worst case"}


@pytest.mark.parametrize("design", bl.DESIGNS)
def test_the_worst_case_cycle_budget_is_under_half_the_period(design: str, work: Path, exe: Path,
                                                              request: pytest.FixtureRequest) -> None:
    if design in OVER_BUDGET:
        request.applymarker(pytest.mark.xfail(strict=True, reason=OVER_BUDGET[design]))
    microstep = bl.RECOMMENDED[1]
    source = render_firmware(bl.law_for(design, microstep), bl.options_for(design))
    report = fb.build_for_board(source, work / "budget" / design.replace(" ", "_"), cache_dir=work / "objects")
    assert report.ok, report.log
    b = budget.budget(report.elf, exe, HARDWARE)
    shares = b.shares
    print(f"\n{design}: " + ", ".join(f"{k} {100 * v:.1f} %" for k, v in shares.items()))
    # the sensor read: 156 bit periods at the 400 kHz the firmware sets (TWBR 12); simavr's is faster
    assert b.read_bus == pytest.approx(budget.READ_BITS * 40)
    assert 0 < b.read_simulated < b.read_bus
    # a step interrupt is tens of cycles, the control computation thousands
    assert 30 < b.step_isr < 400 and b.control > 5_000
    assert shares["total"] == pytest.approx(sum(v for k, v in shares.items() if k != "total"))
    assert shares["total"] < 0.5, f"{design}: {100 * shares['total']:.1f} % of the period in the worst case"


def test_the_budget_refuses_what_it_cannot_count(released: pil.PilRun) -> None:
    with pytest.raises(ValueError, match="twbr"):
        budget.bus_hz(300, 0)
    assert budget.bus_hz(12, 0) == pytest.approx(400_000)
    assert budget.bus_hz(12, 1) == pytest.approx(pil.CLOCK_HZ / (16 + 2 * 12 * 4))
    assert budget.max_step_rate() == pytest.approx(2e6 / 267, rel=1e-9)     # OCR 266 at MAX_SPEED
    with pytest.raises(ValueError, match="profile"):
        budget.from_run(released)                                           # not profiled


# ------------------------------------------------------------------------------ a firmware that fails safe
#: The fault scenarios: the robot let go at 3 degrees (a running firmware drives its wheels), or
#: lying against something at 79 degrees (on the floor, :data:`coursekit.sim.twin.FALLEN`, is 80).
UPRIGHT = Scenario(3.0, 3.0)
LYING = Scenario(1.5, 79.0)
#: The MPU-6050's gyro start-up, typical (datasheet): the sensor registers read 0 until then.
STARTUP_CYCLES = int(0.030 * pil.CLOCK_HZ)
#: A slow chip's (150 ms): longer than the firmware's wait for a still robot after its start-up wait,
#: which would otherwise hide a firmware that does not wait (a chip still starting reads 0: "still").
SLOW_STARTUP_CYCLES = int(0.150 * pil.CLOCK_HZ)


def _blinks(r: pil.PilRun) -> int:
    led = r.balancing.astype(int)
    return int(np.sum(np.diff(led) == 1))


def _fault_run(elf: Path, exe: Path, scenario: Scenario, **kw) -> pil.PilRun:
    return pil.run(elf, scenario, HARDWARE, exe=exe, keep_going=True, eeprom=kw.pop('eeprom', CALIBRATED), **kw)


@pytest.mark.parametrize("fault", ["absent", "not an MPU-6050"])
def test_without_its_sensor_the_image_keeps_the_drivers_off_and_blinks(fault: str, image: Path, exe: Path) -> None:
    kw = {"absent": True} if fault == "absent" else {"fault": pil.Fault(whoami=0x70)}
    r = _fault_run(image, exe, UPRIGHT, **kw)
    assert not r.enabled.any() and float(np.max(np.abs(r.wheel))) == 0.0
    blink_periods = (r.t[-1] - r.t[0]) / (FAILSAFE["BLINK_PERIOD_MS"] / 1000)
    assert _blinks(r) >= FAILSAFE["BLINK_ABSENT"] * int(blink_periods)    # the code, every period
    last = r.samples[-1]
    assert (last.naks > 0) if fault == "absent" else (last.whoami_reads > 1)   # and it keeps trying


@pytest.mark.parametrize("startup", [STARTUP_CYCLES, SLOW_STARTUP_CYCLES], ids=["typical", "slow"])
def test_the_image_waits_out_the_sensors_start_up(startup: int, image: Path, exe: Path) -> None:
    """A chip still starting reads 0: an angle of 0, which would engage balancing on a robot lying
    at 79 degrees. The image waits, then for a plausible reading, and does not engage."""
    r = _fault_run(image, exe, LYING, startup_cycles=startup)
    assert not r.enabled.any() and not r.balancing.any()
    assert r.raw[0][1] != 0 or r.raw[0][2] != 0


def test_a_sensor_lost_while_balancing_lets_go_at_once_and_it_comes_back_disengaged(image: Path, exe: Path) -> None:
    lost, back = 1.5, 2.5
    r = _fault_run(image, exe, Scenario(4.0, 3.0), fault=pil.Fault(vanish_s=lost, return_s=back))
    t_boot = r.setup_cycle / pil.CLOCK_HZ
    before = r.t < lost - t_boot
    after = r.t > lost - t_boot + HARDWARE.loop_period * 1.5          # the first read after the loss fails
    assert r.enabled[before][-1].all() and r.balancing[before][-1]      # balancing until then
    assert not r.enabled[after].any()                                  # both drivers off, for good
    assert _blinks(r) >= FAILSAFE["BLINK_LOST"]
    assert r.fell                                                       # let go, it falls over
    assert r.samples[-1].whoami_reads >= 2                              # asked again once it answered
    assert not r.balancing[r.t > back - t_boot + 0.5].any()             # lying on the floor: no engage


FAILSAFE_MUTANTS = {
    "no start-up wait": (Mutant("ino", "if (ck_mpu_read(ay, az, gx) && ck_plausible(*ay, *az)) return true;",
                                "if (ck_mpu_read(ay, az, gx)) return true;",
                                more=(("delay(CK_FS_STARTUP_MS);", ";"),)), "startup"),
    "a lost sensor ignored": (Mutant("ino", "if (!ck_read(&ay, &az, &gx)) {", "if (!ck_read(&ay, &az, &gx) && false) {"),
                              "lost"),
    "no WHO_AM_I check": (Mutant("ino", "return ck_mpu_read_bytes(CK_MPU_WHO_AM_I, &id, 1) && id == CK_FS_WHO_AM_I_VALUE;",
                                 "ck_mpu_read_bytes(CK_MPU_WHO_AM_I, &id, 1);\n    return true;"), "whoami"),
}


@pytest.mark.parametrize("name", sorted(FAILSAFE_MUTANTS))
def test_a_fail_safe_mutant_fails_its_fault_scenario(name: str, design, work: Path, exe: Path) -> None:
    m, scenario = FAILSAFE_MUTANTS[name]
    elf = _mutant_image(design, m, work, name.replace(" ", "_"))
    if scenario == "startup":
        r = _fault_run(elf, exe, LYING, startup_cycles=SLOW_STARTUP_CYCLES)
        assert r.enabled.any(), "the start-up scenario did not catch the mutant: it did not engage lying at 79 degrees"
    elif scenario == "lost":
        r = _fault_run(elf, exe, Scenario(2.5, 3.0), fault=pil.Fault(vanish_s=1.5))
        assert r.enabled[-1].any(), "the lost-sensor scenario did not catch the mutant: its drivers went off"
    else:
        r = _fault_run(elf, exe, UPRIGHT, fault=pil.Fault(whoami=0x70))
        assert r.enabled.any(), "the wrong-chip scenario did not catch the mutant: it did not run the motors"


# ------------------------------------------------------------------------------ the serial link
from coursekit.views.firmware_pil import telemetry as tm  # noqa: E402


def test_the_image_streams_telemetry_at_50_hz_that_agrees_with_the_run(released: pil.PilRun) -> None:
    frames, skipped = tm.frames(released.serial)
    assert skipped == 0 and frames
    t = np.array([f.t_ms for f in frames], dtype=float) / 1000
    assert np.all(np.diff(t) > 0)
    rate = 1 / np.median(np.diff(t))
    assert rate == pytest.approx(1 / (4 * HARDWARE.loop_period), rel=0.02)      # 50 Hz
    assert len(frames) >= 0.95 * RELEASE.duration * rate
    assert all(f.balancing and not f.stopped and f.fault == 0 for f in frames[2:])
    # the estimate the firmware sends follows the body's true tilt (its complementary filter's lag
    # and the IMU's filter make up the difference), and its step counts the pulses the pins carried
    t_run = released.t + released.setup_cycle / pil.CLOCK_HZ
    true = np.interp(t, t_run, released.tilt)
    late = t > t_run[0] + 1.0
    assert np.max(np.abs(np.array([f.tilt_deg for f in frames])[late] - true[late])) < 0.5
    counted = np.cumsum([[s.wheel_pulses(0), s.wheel_pulses(1)] for s in released.samples], axis=0)
    sample_t = np.array([s.cycle for s in released.samples]) / pil.CLOCK_HZ
    for k in (0, 1):
        sent = np.array([f.steps[k] for f in frames])
        near = np.interp(t, sample_t, counted[:, k])
        assert np.max(np.abs(sent - near)) <= 3 + 0.02 * np.max(np.abs(near))  # a few pulses of timing


def test_a_stop_command_lets_go_at_once_and_go_restarts_through_the_engage_check(image: Path, exe: Path) -> None:
    stop, go = 1.0, 2.0
    r = pil.run(image, Scenario(3.0, 3.0), HARDWARE, exe=exe, keep_going=True, eeprom=CALIBRATED,
                commands=((stop, tm.STOP), (go, tm.GO)))
    frames, _ = tm.frames(r.serial)
    assert r.balancing[r.t < stop].any() and r.enabled[(r.t > 0.5) & (r.t < stop)].any()
    after = (r.t > stop + 2 * HARDWARE.loop_period) & (r.t < go)
    assert not r.enabled[after].any() and not r.balancing[after].any()
    assert any(f.stopped for f in frames) and r.fell                      # let go, it fell
    assert not r.balancing[r.t > go + 0.2].any()                          # on the floor: no engage after G
    assert not any(f.stopped for f in frames if f.t_ms / 1000 > go + 0.3 + r.setup_cycle / pil.CLOCK_HZ)


def test_the_protocol_parses_what_it_encodes_and_skips_noise() -> None:
    f = tm.Frame(123456, -1.25, -300, 42, (1000, -7), True, False, 3)
    data = b"\x00\xa5" + tm.encode(f) + b"\x17" + tm.encode(f)
    got, skipped = tm.frames(data)
    assert got == [f, f] and skipped == 3
    bad = bytearray(tm.encode(f))
    bad[10] ^= 0xFF                                                       # a corrupted byte
    assert tm.frames(bytes(bad)) == ([], tm.FRAME_BYTES)
    assert len(tm.encode(f)) == tm.FRAME_BYTES == 24
    with pytest.raises(ValueError, match="data"):
        tm.frames("a5 5a")


def test_packets_read_and_write_the_parameters_and_bad_ones_go_unanswered(design, image: Path, exe: Path) -> None:
    law = fresh_law()
    kp = float(np.float32(law.inner.kp))
    bad = bytearray(tm.packet("read", 1))
    bad[-1] ^= 0x01                                                       # a wrong checksum
    commands = ((0.3, tm.packet("read", 0)), (0.4, tm.packet("write", 1, 1.5 * kp)), (0.5, bytes(bad)),
                (0.6, tm.packet("read", 2)[:5]),                          # cut short: dropped after 50 ms
                (0.8, tm.packet("read", 1)), (0.9, tm.packet("write", 0, 25.0)),   # a trim beyond 10 degrees
                (1.0, tm.packet("read", 40)), (1.1, tm.packet("write", 0, 0.25)))
    r = pil.run(image, Scenario(1.5, 3.0), HARDWARE, exe=exe, eeprom=CALIBRATED, commands=commands)
    replies = [m for m in tm.parse(r.serial)[0] if isinstance(m, tm.Param)]
    names = ("trim", "kp", "ki", "kd", "tau", "outer_kp", "outer_ki")
    assert [(p.index, p.written, p.refused) for p in replies] == [
        (0, False, False), (1, True, False), (1, False, False), (0, False, True), (40, False, True), (0, True, False)]
    assert all(p.count == len(names) for p in replies)
    assert replies[0].name == "trim" and replies[0].value == 0.0
    assert replies[1].name == "kp" and replies[1].value == pytest.approx(1.5 * kp, rel=1e-6)
    assert replies[2].value == replies[1].value                          # read back as written
    assert replies[-1].value == 0.25 and r.upright                       # a small trim: it still balances


# ------------------------------------------------------------------------------ engage only when still
#: A student's hand after a fall (times since power-up): it holds the robot lying at 60 degrees,
#: swings it through upright to -30 and back (tens of degrees per second), holds it still at
#: 2 degrees for a little longer than the firmware's STILL_MS, and lets go.
SWING = ((0.0, 60.0), (1.5, 60.0), (2.5, -30.0), (3.0, 2.0))
HOLD_UNTIL = 3.0 + FAILSAFE["STILL_MS"] / 1000 + 0.1
#: How long after the hand stops the image may engage beyond STILL_MS: the gyro's 10 Hz filter takes
#: about 40 ms to fall under 5 deg/s from the swing's 64, and the arming is one period before the engage.
SETTLE_S = 0.06


def _hand(t: float) -> tuple[float, float] | None:
    if t >= HOLD_UNTIL:
        return None
    if t >= SWING[-1][0]:
        return SWING[-1][1], 0.0
    for (t0, a0), (t1, a1) in zip(SWING, SWING[1:]):
        if t0 <= t < t1:
            rate = (a1 - a0) / (t1 - t0)
            return a0 + rate * (t - t0), rate
    return SWING[0][1], 0.0


def _engage_problems(r: pil.PilRun) -> list[str]:
    t = r.t + r.setup_cycle / pil.CLOCK_HZ                                # since power-up
    problems = []
    if r.balancing[t < SWING[-1][0]].any() or r.enabled[t < SWING[-1][0]].any():
        first = float(t[r.balancing | r.enabled.any(axis=1)][0])
        problems.append(f"engaged at {first:.2f} s, while the hand swung it through upright")
    engaged = r.balancing & (t >= SWING[-1][0])
    if not engaged.any():
        problems.append("never engaged when held still near upright")
    elif float(t[engaged][0]) > HOLD_UNTIL:
        problems.append(f"engaged only at {float(t[engaged][0]):.2f} s, after the hand let go")
    if not r.upright:
        problems.append(f"did not balance after the hand let go ({r.reason})")
    return problems


def test_the_image_engages_only_when_held_still_near_upright(image: Path, exe: Path) -> None:
    r = pil.run(image, Scenario(4.5, SWING[0][1]), HARDWARE, exe=exe, eeprom=CALIBRATED, hand=_hand,
                keep_going=True)
    assert _engage_problems(r) == []
    t = r.t + r.setup_cycle / pil.CLOCK_HZ
    first = float(t[r.balancing][0])
    still = FAILSAFE["STILL_MS"] / 1000
    assert SWING[-1][0] + still <= first <= SWING[-1][0] + still + SETTLE_S
    frames = tm.frames(r.serial)[0]
    assert not any(f.armed for f in frames if f.t_ms / 1000 < SWING[-1][0])


def _mutant_image(design, m: Mutant, work: Path, name: str) -> Path:
    """The recommended design's image with the board-code mutant ``m`` (it must build)."""
    _, _, source = design
    report = fb.build_for_board(_mutate(dict(source.files), source.sketch, m), work / "failsafe" / name,
                                cache_dir=work / "objects")
    assert report.ok, report.log
    return report.elf


def test_a_firmware_without_the_still_check_engages_while_swung(design, work: Path, exe: Path) -> None:
    m = Mutant("ino", "if (ck_still_reads >= CK_FS_STILL_READS) ck_engage_allowed = true;", "ck_engage_allowed = true;")
    elf = _mutant_image(design, m, work, "no_still_check")
    r = pil.run(elf, Scenario(4.5, SWING[0][1]), HARDWARE, exe=exe, eeprom=CALIBRATED, hand=_hand,
                keep_going=True)
    problems = _engage_problems(r)
    print(f"\nno still check: {problems}")
    assert any("swung" in p for p in problems)


# ------------------------------------------------------------------------------ the gyro's calibration
#: A student's chip: its x gyro reads 3 deg/s at rest (the datasheet allows up to 20).
CHIP_OFFSET = round(3.0 * cintra2021.APPENDIX_XI_GYRO_SCALE.value)
NOISY = Hardware(microstep=bl.RECOMMENDED[1], noise=True, seed=4)
HELD = Scenario(0.6, 20.0)


def _held(t: float) -> tuple[float, float]:
    return 20.0, 0.0


def _boot_s(r: pil.PilRun) -> float:
    return r.setup_cycle / pil.CLOCK_HZ


def test_a_new_board_calibrates_its_gyro_keeps_the_record_and_measures_again_if_damaged(image: Path, exe: Path) -> None:
    cal_s = FAILSAFE["CAL_SAMPLES"] * HARDWARE.loop_period
    fresh = pil.run(image, HELD, NOISY, exe=exe, hand=_held, keep_going=True, gyro_offset=CHIP_OFFSET)
    record = tm.read_calibration(fresh.eeprom)
    assert record is not None and record.samples == FAILSAFE["CAL_SAMPLES"]
    assert abs(record.gyro[0] - CHIP_OFFSET) <= 2                # the mean of 200 noisy readings
    assert _boot_s(fresh) > cal_s
    # the telemetry's rate is the reading less the offset: about 0 for a robot held still
    frames = tm.frames(fresh.serial)[0]
    assert frames and all(f.calibrated for f in frames)
    assert abs(float(np.mean([f.gx for f in frames]))) < 10
    assert abs(frames[-1].tilt_deg - 20.0) < 0.5
    # the next power-on reads the record and does not calibrate again
    again = pil.run(image, HELD, NOISY, exe=exe, hand=_held, keep_going=True, gyro_offset=CHIP_OFFSET,
                    eeprom=fresh.eeprom)
    assert again.eeprom == fresh.eeprom and _boot_s(again) < _boot_s(fresh) - 0.9 * cal_s
    # a damaged record (one bit of its offset flipped) is measured again
    damaged = bytearray(fresh.eeprom)
    damaged[3] ^= 0x10
    redo = pil.run(image, HELD, NOISY, exe=exe, hand=_held, keep_going=True, gyro_offset=CHIP_OFFSET,
                   eeprom=bytes(damaged))
    assert tm.read_calibration(bytes(damaged)) is None
    assert _boot_s(redo) > cal_s and abs(tm.read_calibration(redo.eeprom).gyro[0] - CHIP_OFFSET) <= 2


def test_a_robot_moved_during_its_calibration_is_measured_again(image: Path, exe: Path) -> None:
    """Rocked by 3 degrees at 1 Hz for the first 0.9 s: the readings stray, the firmware blinks and
    measures again once it is still; the offset is the chip's, not the rocking's."""
    def rocking(t: float) -> tuple[float, float]:
        if t < 0.9:
            return 20.0 + 3.0 * np.sin(2 * np.pi * t), 3.0 * 2 * np.pi * np.cos(2 * np.pi * t)
        return 20.0, 0.0
    r = pil.run(image, HELD, NOISY, exe=exe, hand=rocking, keep_going=True, gyro_offset=CHIP_OFFSET,
                boot_timeout_s=6.0)
    record = tm.read_calibration(r.eeprom)
    assert record is not None and abs(record.gyro[0] - CHIP_OFFSET) <= 2
    # it tried, gave up at the first stray reading, blinked its code and measured again once still: a
    # boot longer than a still robot's by the blinks
    still_boot = (_MPU_RESET_MS + FAILSAFE["STARTUP_MS"] + FAILSAFE["STILL_MS"]) / 1000 \
        + FAILSAFE["CAL_SAMPLES"] * HARDWARE.loop_period
    blinks = FAILSAFE["BLINK_CALIBRATE"] * FAILSAFE["BLINK_STEP_MS"] / 1000
    assert still_boot + blinks < _boot_s(r) < still_boot + blinks + 0.2


def test_a_firmware_that_ignores_its_calibration_reads_the_chips_offset_as_motion(design, work: Path, exe: Path) -> None:
    m = Mutant("ino", "const long g = (long)*gx - ck_cal.gyro[0];", "const long g = (long)*gx;")
    r = pil.run(_mutant_image(design, m, work, "no_offset"), HELD, NOISY, exe=exe, hand=_held, keep_going=True,
                gyro_offset=CHIP_OFFSET, eeprom=pil.calibrated_eeprom(NOISY, CHIP_OFFSET))
    frames = tm.frames(r.serial)[0]
    assert abs(float(np.mean([f.gx for f in frames])) - CHIP_OFFSET) < 10     # the offset as a rate
    assert abs(frames[-1].tilt_deg - 20.0) > 1.0                               # and the tilt drifts off


# ------------------------------------------------------------------------------ a chip that stops mid-read
def test_a_chip_that_stops_in_the_middle_of_a_read_lets_go_at_once_and_comes_back(image: Path, exe: Path) -> None:
    """From 1.5 s the chip answers no byte of a read: simavr's TWI then completes each byte with what
    its data register holds, so the firmware reads one value fourteen times over (a real bus left by
    a chip reads as its pull-ups, 0xFF). The image takes it for a lost sensor: both drivers off within
    a period, the blink code in the telemetry, and the sensor tried again until it answers."""
    stuck, unstuck = 1.5, 2.5
    r = _fault_run(image, exe, Scenario(4.0, 3.0), fault=pil.Fault(stuck_s=stuck, unstuck_s=unstuck))
    t = r.t + r.setup_cycle / pil.CLOCK_HZ
    assert r.enabled[t < stuck].any(axis=1)[-1]                          # balancing until then
    assert not r.enabled[t > stuck + 2 * HARDWARE.loop_period].any()     # let go within a period or two
    frames = tm.frames(r.serial)[0]
    during = [f for f in frames if stuck + 0.02 < f.t_ms / 1000 < unstuck]
    assert during and all(f.fault == FAILSAFE["BLINK_LOST"] and not f.balancing for f in during)
    after = [f for f in frames if f.t_ms / 1000 > unstuck + 0.4]
    assert after and all(f.fault == 0 and not f.balancing for f in after)   # back, on the floor: no engage
    assert r.samples[-1].whoami_reads >= 2 and r.fell


def test_a_firmware_that_trusts_any_bytes_drives_on_a_stuck_chip(design, work: Path, exe: Path) -> None:
    m = Mutant("ino", "if (!ck_mpu_read_bytes(CK_MPU_ACCEL_XOUT_H, b, 14) || ck_uniform(b, 14)) return false;",
               "if (!ck_mpu_read_bytes(CK_MPU_ACCEL_XOUT_H, b, 14)) return false;")
    r = _fault_run(_mutant_image(design, m, work, "trusts_any_bytes"), exe, Scenario(2.0, 3.0),
                   fault=pil.Fault(stuck_s=1.5))
    t = r.t + r.setup_cycle / pil.CLOCK_HZ
    assert r.enabled[(t > 1.55) & (t < 1.65)].any(), "the stuck-chip scenario did not catch the mutant"


def test_a_stuck_bus_times_out_lets_go_and_recovers(image: Path, exe: Path) -> None:
    """From 1.5 s to 2.5 s the bus is held low: the TWI never reports the end of a step. The Wire
    timeout gets the loop out of each wait: both drivers off within a period or two, the telemetry
    goes on with the blink code, and once the bus is free the sensor answers again."""
    stall, free = 1.5, 2.5
    r = _fault_run(image, exe, Scenario(4.0, 3.0), fault=pil.Fault(stall_s=stall, unstall_s=free))
    t = r.t + r.setup_cycle / pil.CLOCK_HZ
    assert r.enabled[t < stall].any(axis=1)[-1]
    assert not r.enabled[t > stall + 2 * HARDWARE.loop_period].any()
    frames = tm.frames(r.serial)[0]
    during = [f for f in frames if stall + 0.02 < f.t_ms / 1000 < free]
    assert len(during) >= 0.8 * (free - stall - 0.02) / (4 * HARDWARE.loop_period)   # the loop runs on
    assert all(f.fault == FAILSAFE["BLINK_LOST"] for f in during)
    assert any(f.fault == 0 for f in frames if f.t_ms / 1000 > free + 0.4)             # recovered


def test_a_firmware_without_the_wire_timeout_hangs_on_a_stuck_bus_with_its_motors_running(design, work: Path,
                                                                                          exe: Path) -> None:
    m = Mutant("ino", "    Wire.setWireTimeout(CK_FS_I2C_TIMEOUT_US, true);             // a stuck bus resets the TWI\n",
               "")
    r = _fault_run(_mutant_image(design, m, work, "no_wire_timeout"), exe, Scenario(2.5, 3.0),
                   fault=pil.Fault(stall_s=1.5))
    t = r.t + r.setup_cycle / pil.CLOCK_HZ
    frames = tm.frames(r.serial)[0]
    assert not [f for f in frames if f.t_ms / 1000 > 1.6], "the loop went on: the mutant was not caught"
    assert r.enabled[t > 1.6].all(), "the drivers went off: the mutant was not caught"
