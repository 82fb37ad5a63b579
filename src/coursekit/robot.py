"""The host tool for the robot's serial link: ``python -m coursekit robot PORT`` (issue 23, item 5).

It talks protocol version 2 of :mod:`coursekit.views.firmware_pil.telemetry` through pyserial
(a dependency of the course package) to a real port (the robot's Bluetooth module or a
USB-serial adapter on Serial1: ``/dev/rfcomm0``, ``/dev/ttyUSB0``, ``COM5``) or to the PIL robot:
``PORT`` = ``pil`` starts the course's recommended firmware image in simavr against the twin's body
behind a pseudo-terminal (:class:`~coursekit.views.firmware_pil.serial_port.VirtualPort`) and
connects to that, so every command can be tried without a robot.

From Python, :class:`Robot`::

    with Robot("/dev/rfcomm0") as robot:
        robot.parameters()          # {'trim': 0.0, 'kp': ..., 'ki': ..., 'kd': ..., 'tau': ...}
        robot.set("kp", -1.2)       # written, read back and checked; RobotError if refused
        robot.record("run.csv", 5)  # five seconds of telemetry to a CSV file
        robot.stop()                # both drivers off at once

Every wait is for an answer (a parameter frame, a telemetry frame showing the new state), with a
timeout that only bounds a robot that never answers; a missing answer is asked again.
"""

from __future__ import annotations

import argparse
import csv
import math
import struct
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from coursekit.views.firmware_pil import telemetry as tm

__all__ = ["Robot", "RobotError", "CSV_FIELDS", "FallFit", "fit_fall", "main"]

#: The columns of a recording, one row per telemetry frame.
CSV_FIELDS = ("t_s", "tilt_deg", "gyro_raw", "command", "steps1", "steps2", "balancing", "stopped", "armed",
              "calibrated", "fault")


class RobotError(RuntimeError):
    """The robot did not answer, or refused what was asked."""


def _float32(x: float) -> float:
    return struct.unpack("<f", struct.pack("<f", x))[0]


class Robot:
    """A connection to the robot's Serial1 (see the module docstring). ``port``: a device path, or
    an object with pyserial's ``read``/``write``/``in_waiting`` (a ``serial.Serial``)."""

    def __init__(self, port: Any, *, baud: int = 115200, timeout: float = 10.0, retries: int = 3) -> None:
        if not (isinstance(timeout, (int, float)) and timeout > 0):
            raise ValueError(f"timeout must be a positive number of seconds, got {timeout!r}")
        if isinstance(port, (str, Path)):
            try:
                import serial
            except ImportError:
                raise RobotError("the host tool needs pyserial, a dependency of the course package: "
                                 "pip install pyserial") from None
            try:
                self._serial = serial.Serial(str(port), baud, timeout=0.02)
            except (serial.SerialException, OSError) as exc:
                raise RobotError(f"port: cannot open {port}: {exc}") from None
        else:
            self._serial = port
        self.timeout, self.retries = float(timeout), int(retries)
        self.decoder = tm.Decoder()
        self.frames: list[tm.Frame] = []
        self._replies: list[tm.Param] = []
        self._names: dict[str, int] | None = None

    # ------------------------------------------------------------------ bytes in and out
    def poll(self) -> list[tm.Frame]:
        """Read what has arrived; keep the telemetry frames (also in :attr:`frames`) and answers."""
        data = self._serial.read(max(1, getattr(self._serial, "in_waiting", 0) or 1))
        new: list[tm.Frame] = []
        for m in self.decoder.feed(data):
            if isinstance(m, tm.Frame):
                new.append(m)
            else:
                self._replies.append(m)
        self.frames += new
        return new

    def wait_for(self, condition: Callable[[], bool], what: str, timeout: float | None = None) -> None:
        """Poll until ``condition()`` holds; RobotError naming ``what`` after ``timeout`` s."""
        end = time.monotonic() + (self.timeout if timeout is None else timeout)
        while not condition():
            if time.monotonic() > end:
                raise RobotError(f"the robot did not {what} within {self.timeout if timeout is None else timeout:g} s")
            self.poll()

    def frame(self) -> tm.Frame:
        """The next telemetry frame."""
        n = len(self.frames)
        self.wait_for(lambda: len(self.frames) > n, "send telemetry")
        return self.frames[-1]

    def _ask(self, data: bytes, index: int) -> tm.Param:
        for _ in range(self.retries):
            self._replies.clear()
            self._serial.write(data)
            try:
                self.wait_for(lambda: any(r.index == index for r in self._replies), "answer",
                              timeout=self.timeout / self.retries)
            except RobotError:
                continue
            return next(r for r in self._replies if r.index == index)
        raise RobotError(f"the robot did not answer a packet for parameter {index} in {self.timeout:g} s")

    # ------------------------------------------------------------------ parameters
    def parameters(self) -> dict[str, float]:
        """Every parameter's name and value, as the firmware reports them (trim first)."""
        first = self._ask(tm.packet("read", 0), 0)
        values = {first.name: first.value}
        for i in range(1, first.count):
            p = self._ask(tm.packet("read", i), i)
            values[p.name] = p.value
        self._names = {name: i for i, name in enumerate(values)}
        return values

    def _index(self, name: str) -> int:
        if self._names is None:
            self.parameters()
        assert self._names is not None
        if name not in self._names:
            raise ValueError(f"name must be one of the robot's parameters {sorted(self._names)}, got {name!r}")
        return self._names[name]

    def get(self, name: str) -> float:
        """One parameter's value, read from the robot."""
        return self._ask(tm.packet("read", self._index(name)), self._index(name)).value

    def set(self, name: str, value: float) -> float:
        """Write a parameter, and check the robot's answer: written, and the float32 of ``value``."""
        v = float(value)
        if not math.isfinite(v):
            raise ValueError(f"value must be finite, got {value!r}")
        i = self._index(name)
        answer = self._ask(tm.packet("write", i, v), i)
        if answer.refused or not answer.written:
            raise RobotError(f"the robot refused {name} = {v:g} (the trim is limited to ±{tm.TRIM_LIMIT:g} deg)")
        if answer.value != _float32(v):
            raise RobotError(f"the robot wrote {name} = {answer.value!r}, not {v!r}")
        return answer.value

    def calibrate(self) -> int:
        """Stop the robot and measure its gyro's offset again (hold it still); the new x offset."""
        answer = self._ask(tm.packet("calibrate"), tm.CAL_INDEX)
        if answer.refused:
            raise RobotError("the calibration failed: the robot moved (hold it still) or its sensor did not answer")
        return int(answer.value)

    # ------------------------------------------------------------------ stop, go, record
    def stop(self) -> tm.Frame:
        """Stop: both drivers off at once. Returns the first frame that shows it."""
        for _ in range(self.retries):
            self._serial.write(tm.STOP)
            try:
                self.wait_for(lambda: bool(self.frames) and self.frames[-1].stopped, "stop",
                              timeout=self.timeout / self.retries)
                return self.frames[-1]
            except RobotError:
                continue
        raise RobotError(f"the robot did not report stopped within {self.timeout:g} s")

    def hold(self) -> tm.Param:
        """Stop, with both drivers enabled and no steps: the motors lock the wheels to the chassis
        (the fall test: let go of the robot held upright, record, :func:`fit_fall`)."""
        return self._ask(tm.packet("hold"), tm.HOLD_INDEX)

    def go(self) -> tm.Frame:
        """Start again (balancing engages once the robot is held still near upright)."""
        self._serial.write(tm.GO)
        self.wait_for(lambda: bool(self.frames) and not self.frames[-1].stopped, "start again")
        return self.frames[-1]

    def record(self, path: str | Path | None, seconds: float,
               on_frame: Callable[[tm.Frame], None] | None = None) -> list[tm.Frame]:
        """``seconds`` of the robot's time (by its own clock) of telemetry, to a CSV if ``path``."""
        if not (isinstance(seconds, (int, float)) and seconds > 0):
            raise ValueError(f"seconds must be positive, got {seconds!r}")
        start = self.frame()
        got = [start]
        wall_limit = self.timeout + 4 * seconds
        end = time.monotonic() + wall_limit
        while got[-1].t_ms - start.t_ms < seconds * 1000:
            if time.monotonic() > end:
                raise RobotError(f"the robot sent {len(got)} frames in {wall_limit:g} s, not {seconds:g} s of them")
            for f in self.poll():
                got.append(f)
                if on_frame is not None:
                    on_frame(f)
        if path is not None:
            write_csv(path, got)
        return got

    def close(self) -> None:
        self._serial.close()

    def __enter__(self) -> Robot:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


@dataclass(frozen=True)
class FallFit:
    """The fall test's result: the tilt's growth rate ``rate`` (1/s), from ``frames`` frames between
    ``window`` (s from the first frame), with the fit's root-mean-square residual (deg)."""

    rate: float
    frames: int
    window: tuple[float, float]
    rms_deg: float


def fit_fall(frames: Sequence[tm.Frame], *, low_deg: float = 1.0, high_deg: float = 10.0,
             skip_s: float = 0.1) -> FallFit:
    """Fit the fall of a robot held with its wheels locked (:meth:`Robot.hold`) and let go: on the
    linear model with the wheel acceleration 0, ``theta'' = p^2 theta``, so ``theta(t) = A e^{pt} +
    B e^{-pt}``; fitted where ``low_deg <= |theta| <= high_deg`` (small enough for the linear model:
    sin 10° is 0.5 % below 10° in radians), up to the first frame beyond ``high_deg``, from
    ``skip_s`` after the first frame on (the wheels' sudden stop at the hold has passed through the
    gyro's filter and the tilt estimate by then). ``p`` is the plant's unstable pole."""
    import numpy as np
    from scipy.optimize import curve_fit

    if not 0 < low_deg < high_deg:
        raise ValueError(f"low_deg and high_deg must satisfy 0 < low_deg < high_deg, got {low_deg!r}, {high_deg!r}")
    if not skip_s >= 0:
        raise ValueError(f"skip_s must be >= 0 s, got {skip_s!r}")
    tilt = np.array([f.tilt_deg for f in frames], dtype=float)
    t = np.array([(f.t_ms - frames[0].t_ms) / 1000 for f in frames], dtype=float) if len(frames) else np.zeros(0)
    beyond = np.nonzero(np.abs(tilt) > high_deg)[0]
    end = int(beyond[0]) if beyond.size else len(tilt)
    inside = np.nonzero((np.abs(tilt[:end]) >= low_deg) & (t[:end] >= skip_s))[0]
    if inside.size < 5:
        raise ValueError(f"frames must hold a fall through {low_deg:g} to {high_deg:g} degrees "
                         f"(5 frames at least), got {inside.size}")
    tt, th = t[inside] - t[inside[0]], tilt[inside]
    slope = np.polyfit(tt, np.log(np.abs(th)), 1)[0]
    def model(x: np.ndarray, a: float, b: float, p: float) -> np.ndarray:
        return a * np.exp(p * x) + b * np.exp(-p * x)
    (a, b, p), _ = curve_fit(model, tt, th, p0=(th[0], 0.0, max(slope, 1.0)))
    rms = float(np.sqrt(np.mean((model(tt, a, b, p) - th) ** 2)))
    return FallFit(float(abs(p)), int(inside.size), (float(t[inside[0]]), float(t[inside[-1]])), rms)


def write_csv(path: str | Path, frames: Sequence[tm.Frame]) -> Path:
    """The frames as a CSV of :data:`CSV_FIELDS`, time from the first frame."""
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    t0 = frames[0].t_ms if frames else 0
    with out.open("w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(CSV_FIELDS)
        for fr in frames:
            w.writerow([f"{(fr.t_ms - t0) / 1000:.3f}", f"{fr.tilt_deg:.2f}", fr.gx, fr.command, fr.steps[0],
                        fr.steps[1], int(fr.balancing), int(fr.stopped), int(fr.armed), int(fr.calibrated), fr.fault])
    return out


class LivePlot:
    """The tilt and the command against time, redrawn as frames arrive (a window with an
    interactive Matplotlib backend; :meth:`save` writes the last picture)."""

    def __init__(self, window_s: float = 10.0) -> None:
        import matplotlib.pyplot as plt

        from coursekit.views.figures.style import figsize

        self._plt = plt
        self.window_s = window_s
        self.fig, (self.ax_tilt, self.ax_cmd) = plt.subplots(2, 1, sharex=True, figsize=figsize(2))
        (self.tilt_line,) = self.ax_tilt.plot([], [], label="tilt")
        (self.cmd_line,) = self.ax_cmd.plot([], [], color="C1", label="command")
        self.ax_tilt.set_ylabel("tilt (deg)")
        self.ax_cmd.set_ylabel("command")
        self.ax_cmd.set_xlabel("time (s)")
        self.frames: list[tm.Frame] = []
        self._last_draw = 0.0

    def add(self, frame: tm.Frame) -> None:
        self.frames.append(frame)
        if time.monotonic() - self._last_draw > 0.2:
            self.update()

    def update(self) -> None:
        if not self.frames:
            return
        t0 = self.frames[0].t_ms
        t = [(f.t_ms - t0) / 1000 for f in self.frames]
        self.tilt_line.set_data(t, [f.tilt_deg for f in self.frames])
        self.cmd_line.set_data(t, [f.command for f in self.frames])
        for ax in (self.ax_tilt, self.ax_cmd):
            ax.relim()
            ax.autoscale_view()
            ax.set_xlim(max(0.0, t[-1] - self.window_s), max(t[-1], 1e-3))
        self.fig.canvas.draw_idle()
        if self._plt.get_backend().lower() not in ("agg", "pdf", "svg", "ps", "cairo"):
            self._plt.pause(0.001)
        self._last_draw = time.monotonic()

    def save(self, path: str | Path) -> Path:
        self.update()
        out = Path(path)
        out.parent.mkdir(parents=True, exist_ok=True)
        self.fig.savefig(out)
        return out


# ---------------------------------------------------------------------------- the command line
def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m coursekit robot",
        description="Talk to the robot's serial link (protocol version 2): telemetry, its parameters (the trim "
                    "and the law's gains), stop, start, hold, calibration.",
        epilog="The actions run in this order: --calibrate, --set, --list, --get, --go, --hold, the recording "
               "(--seconds, with --csv, --plot, --live), --stop. Example, the fall test on the emulated robot: "
               "python -m coursekit robot pil --hold --seconds 1.5 --csv fall.csv")
    p.add_argument("port", help="the serial port (/dev/rfcomm0, /dev/ttyUSB0, COM5), or 'pil' for the PIL robot")
    p.add_argument("--baud", type=int, default=115200, help="the link's baud rate (default: 115200, the firmware's)")
    p.add_argument("--seconds", type=float, default=0.0, help="record this long (the robot's clock)")
    p.add_argument("--csv", help="write the recording to this CSV file")
    p.add_argument("--plot", help="save a plot of the recording to this image file")
    p.add_argument("--live", action="store_true", help="plot the telemetry live in a window")
    p.add_argument("--list", action="store_true", help="print every parameter")
    p.add_argument("--get", action="append", default=[], metavar="NAME", help="print one parameter")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="set a parameter")
    p.add_argument("--calibrate", action="store_true", help="stop, and measure the gyro's offset again")
    p.add_argument("--go", action="store_true", help="start again after a stop")
    p.add_argument("--hold", action="store_true",
                   help="stop with the wheels locked, then record (the fall test: let go of the robot)")
    p.add_argument("--stop", action="store_true", help="stop at the end (both drivers off)")
    p.add_argument("--timeout", type=float, default=10.0, help="seconds to wait for an answer (default: 10)")
    p.add_argument("--pil-work", default=None, help="where 'pil' builds the firmware and harness")
    return p


def _pil_port(work: str | None) -> Any:
    """The recommended image on the PIL robot behind a pseudo-terminal (built into ``work``)."""
    import tempfile

    from coursekit.studies import balancing as bl
    from coursekit.views import firmware_build as fb
    from coursekit.views import firmware_pil as pil
    from coursekit.views.firmware_pil.serial_port import VirtualPort
    from coursekit.views.firmware_source import render_firmware

    missing = pil.simavr_missing() or fb.toolchain_missing()
    if missing:
        raise RobotError(f"the PIL robot needs simavr and the AVR toolchain: {missing}")
    base = Path(work) if work else Path(tempfile.gettempdir()) / "coursekit-pil"
    law, options = bl.recommended()
    report = fb.build_for_board(render_firmware(law, options), base / "recommended", cache_dir=base / "objects")
    if not report.ok or report.elf is None:
        raise RobotError(f"the recommended firmware did not build:\n{report.log[-2000:]}")
    from coursekit.sim.twin import Hardware

    return VirtualPort(report.elf, exe=pil.build_harness(base / "harness"),
                       hardware=Hardware(microstep=bl.RECOMMENDED[1])).start()


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    settings = []
    for item in args.set:
        name, sep, value = item.partition("=")
        try:
            settings.append((name, float(value.replace(",", "."))))
        except ValueError:
            sep = ""
        if not sep or not name:
            print(f"python -m coursekit robot: --set takes NAME=VALUE, got {item!r}", file=sys.stderr)
            return 2
    virtual = None
    try:
        port = args.port
        if port == "pil":
            virtual = _pil_port(args.pil_work)
            virtual.booted.wait(60)
            if virtual.error:
                raise RobotError(f"the PIL robot stopped: {virtual.error}")
            port = virtual.port
            print(f"PIL robot on {port}")
        with Robot(port, baud=args.baud, timeout=args.timeout) as robot:
            first = robot.frame()
            print(f"connected: protocol {tm.VERSION}, tilt {first.tilt_deg:.2f} deg, "
                  f"{'balancing' if first.balancing else 'not balancing'}")
            if args.calibrate:
                print(f"calibrated: gyro x offset {robot.calibrate()} LSB")
            for name, value in settings:
                print(f"set {name} = {robot.set(name, value):.6g}")
            if args.list:
                for name, value in robot.parameters().items():
                    print(f"{name} = {value:.6g}")
            for name in args.get:
                print(f"{name} = {robot.get(name):.6g}")
            if args.go:
                robot.go()
                print("started")
            if args.hold:
                robot.hold()
                print("holding: the wheels are locked, the control routine stopped")
            if args.seconds > 0:
                plot = LivePlot() if (args.live or args.plot) else None
                got = robot.record(args.csv, args.seconds, on_frame=plot.add if plot else None)
                last = got[-1]
                print(f"recorded {len(got)} frames over {(last.t_ms - got[0].t_ms) / 1000:.2f} s: tilt at the end "
                      f"{last.tilt_deg:.2f} deg, {'balancing' if last.balancing else 'not balancing'}")
                if args.csv:
                    print(f"CSV: {args.csv}")
                if plot and args.plot:
                    print(f"plot: {plot.save(args.plot)}")
                if args.hold:
                    fit = fit_fall(got)
                    print(f"fall test: the tilt grows as e^(p t), p = {fit.rate:.2f} 1/s "
                          f"({fit.frames} frames, {fit.rms_deg:.2f} deg rms)")
            if args.stop:
                robot.stop()
                print("stopped: both drivers off")
        return 0
    except (RobotError, ValueError) as exc:
        print(f"python -m coursekit robot: {exc}", file=sys.stderr)
        return 1
    finally:
        if virtual is not None:
            virtual.close()
