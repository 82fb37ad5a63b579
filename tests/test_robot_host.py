"""The robot's host tool (:mod:`coursekit.robot`, ``python -m coursekit robot``; issue 23, item 5),
against the PIL robot: the recommended firmware image in simavr, its Serial1 behind a pseudo-terminal
(:class:`~coursekit.views.firmware_pil.serial_port.VirtualPort`) that pyserial opens as it would the
robot's Bluetooth module. Telemetry is received, a gain set and read back, a stop obeyed, a
recording written; and the command line does the same from ``PORT = pil``.

Needs simavr, libsimavr-dev and the AVR toolchain: skipped without them, except under CI.
"""

from __future__ import annotations

import csv
import os
from pathlib import Path

import numpy as np
import pytest

from coursekit import robot as host
from coursekit.__main__ import main as cli
from coursekit.sim.twin import Hardware
from coursekit.studies import balancing as bl
from coursekit.studies.balancing_frequency import unstable_pole
from coursekit.views import firmware_build as fb
from coursekit.views import firmware_pil as pil
from coursekit.views.firmware_pil import telemetry as tm
from coursekit.views.firmware_pil.serial_port import VirtualPort
from coursekit.views.firmware_source import render_firmware

_MISSING = pil.simavr_missing() or fb.toolchain_missing()
pytestmark = pytest.mark.skipif(_MISSING is not None and not os.environ.get("CI"), reason=f"PIL: {_MISSING}")

HARDWARE = Hardware(microstep=bl.RECOMMENDED[1])
CALIBRATED = pil.calibrated_eeprom(HARDWARE)


@pytest.fixture(scope="module")
def work(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("robot")


@pytest.fixture(scope="module")
def exe(work: Path) -> Path:
    return pil.build_harness(work / "harness")


@pytest.fixture(scope="module")
def image(work: Path) -> Path:
    report = fb.build_for_board(render_firmware(*bl.recommended()), work / "recommended", cache_dir=work / "objects")
    assert report.ok, report.log
    return report.elf


def test_the_host_tool_receives_telemetry_sets_a_gain_and_the_robot_obeys_a_stop(image: Path, exe: Path,
                                                                                  tmp_path: Path) -> None:
    law = bl.recommended()[0]
    with VirtualPort(image, exe=exe, hardware=HARDWARE, eeprom=CALIBRATED, realtime=None) as robot_end:
        with host.Robot(robot_end.port, timeout=60) as robot:
            robot.wait_for(lambda: bool(robot.frames) and robot.frames[-1].balancing, "balance")
            params = robot.parameters()
            assert list(params) == ["trim", "kp", "ki", "kd", "tau", "outer_kp", "outer_ki"]
            for name, value in (("kp", law.inner.kp), ("ki", law.inner.ki), ("kd", law.inner.kd),
                                ("tau", law.inner.tau), ("outer_kp", law.outer_kp), ("outer_ki", law.outer_ki)):
                assert params[name] == float(np.float32(value)), name          # the compiled-in gains
            new = robot.set("kp", 1.2 * params["kp"])
            assert new == pytest.approx(1.2 * params["kp"], rel=1e-6) and robot.get("kp") == new
            with pytest.raises(host.RobotError, match="refused"):
                robot.set("trim", 25.0)
            with pytest.raises(ValueError, match="name"):
                robot.set("gain", 1.0)
            got = robot.record(tmp_path / "run.csv", 1.0)
            assert 48 <= len(got) <= 53 and all(f.balancing and not f.stopped for f in got)   # 50 Hz
            with (tmp_path / "run.csv").open(encoding="utf-8") as f:
                rows = list(csv.DictReader(f))
            assert len(rows) == len(got) and tuple(rows[0]) == host.CSV_FIELDS
            assert float(rows[-1]["t_s"]) == pytest.approx(1.0, abs=0.03)
            stopped = robot.stop()
            n = len(robot_end.rows)
            robot.wait_for(lambda: len(robot_end.rows) > n + 40, "run on")   # 0.2 s of the robot's time
    assert robot_end.error is None and robot_end.dropped == 0
    # from the frame that says stopped on, both drivers are off and no wheel turns
    after = [r for r in robot_end.rows if r.sample.cycle / pil.CLOCK_HZ * 1000 > stopped.t_ms + 5]
    assert after and all(r.sample.enable_level == (1, 1) for r in after)
    assert all(r.sample.wheel_pulses(0) == r.sample.wheel_pulses(1) == 0 for r in after)


def test_the_command_line_talks_to_the_pil_robot(work: Path, tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    code = cli(["robot", "pil", "--pil-work", str(work), "--set", "kp=-50", "--get", "kp", "--list",
                "--seconds", "0.5", "--csv", str(tmp_path / "t.csv"), "--plot", str(tmp_path / "t.png"), "--stop"])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "set kp = -50" in out and "kp = -50" in out and "trim = 0" in out
    assert "stopped: both drivers off" in out and "recorded" in out
    assert (tmp_path / "t.png").stat().st_size > 10_000
    assert len((tmp_path / "t.csv").read_text(encoding="utf-8").splitlines()) >= 25


def test_the_host_tool_refuses_bad_input(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    assert cli(["robot", str(tmp_path / "no-such-port")]) == 1
    assert "cannot open" in capsys.readouterr().err
    assert cli(["robot", "pil", "--set", "kp"]) == 2
    assert "NAME=VALUE" in capsys.readouterr().err
    with pytest.raises(ValueError, match="timeout"):
        host.Robot(object(), timeout=0)
    with pytest.raises(ValueError, match="command"):
        tm.packet("jump")
    with pytest.raises(ValueError, match="index"):
        tm.packet("read", 256)
    with pytest.raises(ValueError, match="value"):
        tm.packet("write", 1, float("inf"))


class _Silent:
    """A port that never answers (a robot switched off)."""

    in_waiting = 0

    def read(self, n: int) -> bytes:
        return b""

    def write(self, data: bytes) -> int:
        return len(data)

    def close(self) -> None:
        pass


def test_a_robot_that_never_answers_is_reported_not_waited_for_forever() -> None:
    robot = host.Robot(_Silent(), timeout=0.3)
    with pytest.raises(host.RobotError, match="did not answer"):
        robot.parameters()
    with pytest.raises(host.RobotError, match="telemetry"):
        robot.frame()


def test_the_decoder_takes_a_stream_in_pieces_and_skips_noise() -> None:
    f = tm.Frame(1000, 2.5, -12, 7, (3, -4), True, False, 0, True, True)
    p = tm.Param(1, 7, -53.5, "kp", True, False)
    data = b"\x01\x02" + tm.encode(f) + tm.encode_param(p) + b"\xa5" + tm.encode(f)
    d = tm.Decoder()
    got = []
    for i in range(0, len(data), 5):                                     # five bytes at a time
        got += d.feed(data[i:i + 5])
    assert got == [f, p, f] and d.skipped == 3 and d.pending == 0
    assert tm.parse(tm.encode(f)[:-3]) == ([], tm.FRAME_BYTES - 3)        # a frame cut short
    record = tm.calibration_record(tm.Calibration((393, -5, 12), 200))
    assert tm.read_calibration(record) == tm.Calibration((393, -5, 12), 200)
    assert tm.read_calibration(b"\xff" * len(record)) is None             # an erased EEPROM
    with pytest.raises(ValueError, match="gyro"):
        tm.calibration_record(tm.Calibration((40000, 0, 0), 200))


def test_the_fall_test_through_the_host_tool_finds_the_plants_unstable_pole(image: Path, exe: Path) -> None:
    with VirtualPort(image, exe=exe, hardware=HARDWARE, eeprom=CALIBRATED, realtime=None) as robot_end:
        with host.Robot(robot_end.port, timeout=60) as robot:
            robot.wait_for(lambda: bool(robot.frames) and robot.frames[-1].balancing, "balance")
            answer = robot.hold()
            assert answer.written and answer.name == "hold"
            fall = robot.record(None, 1.5)
    assert all(f.stopped and not f.balancing for f in fall[2:])
    held = [r for r in robot_end.rows if r.sample.cycle / pil.CLOCK_HZ * 1000 > fall[0].t_ms + 10]
    assert all(r.sample.enable_level == (0, 0) for r in held)             # enabled: the rotors held
    assert all(r.sample.wheel_pulses(0) == r.sample.wheel_pulses(1) == 0 for r in held)
    fit = host.fit_fall(fall)
    print(f"\nfall test: p = {fit.rate:.4f} 1/s from {fit.frames} frames, model {unstable_pole():.4f}")
    # the fit reads the firmware's estimate (its complementary filter, 0.01 degree steps) over some 15
    # frames, from a hold the host sends whenever it does: over hold times it spreads by under 1 %
    assert fit.rate == pytest.approx(unstable_pole(), rel=0.02) and fit.rms_deg < 0.05
    with pytest.raises(ValueError, match="frames"):
        host.fit_fall(fall[:3])
    with pytest.raises(ValueError, match="low_deg"):
        host.fit_fall(fall, low_deg=20, high_deg=10)


def test_the_flash_command_is_the_cores_recipe_for_the_caterina_bootloader(tmp_path: Path) -> None:
    from coursekit.views.firmware_flash import avrdude_command

    c = avrdude_command(tmp_path / "firmware.hex", "/dev/ttyACM0")
    assert c.args == ("avrdude", "-patmega32u4", "-cavr109", "-P/dev/ttyACM0", "-b57600", "-D",
                      f"-Uflash:w:{tmp_path / 'firmware.hex'}:i")
    assert c.touch_1200bps and c.wait_for_port
    assert "-V" in avrdude_command(tmp_path / "firmware.hex", verify=False).args
    with pytest.raises(ValueError, match="hex_file"):
        avrdude_command(tmp_path / "firmware.elf")
    with pytest.raises(ValueError, match="port"):
        avrdude_command(tmp_path / "firmware.hex", "my port")
