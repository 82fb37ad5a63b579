"""Processor in the loop (PIL): the exact firmware image that would be flashed, run on simavr's
ATmega32U4 at 16 MHz against the twin's body (issue 23).

The software-in-the-loop test (``tests/test_firmware_build.py``) runs ``control.cpp`` compiled for
the host, in double precision, open loop. Here nothing is recompiled: the ``.elf`` that
:func:`coursekit.views.firmware_build.build_for_board` makes runs instruction by instruction in
simavr (Debian's ``simavr`` and ``libsimavr-dev``), with its pins, timers, interrupts, ``micros()``,
the Wire library and float32 arithmetic. ``harness.c`` (beside this file, compiled with the
system's gcc against libsimavr by :func:`build_harness`) connects it to:

- an **MPU-6050** on the TWI bus: a register file with auto-increment, WHO_AM_I, PWR_MGMT_1's
  reset and sleep bits and a start-up delay after wake-up (its sensor registers read 0 until then);
  its 14 sensor bytes are what this driver sets before each read;
- the **STEP, DIR and ENABLE pins** of the two A4988 drivers: each rising edge of a STEP pin is
  counted with the levels of its DIR and ENABLE pins at that instant.

:func:`run` closes the loop. The harness stops each time the firmware starts its burst read of the
sensor registers (the instant a real IMU would be sampled); the driver then moves the body from the
previous sample to this one with what the pins did in between, and answers the read with the twin's
IMU model (:class:`~coursekit.sim.imu.ImuModel`) at that state:

- each wheel turns by its own counted pulses: a pulse moves its wheel only while the driver is
  enabled (ENABLE low, the A4988's active-low input), one way or the other by its DIR level read
  through the robot's *wiring* (:data:`FORWARD_DIR_LEVEL`: motor 1 turns its wheel forward with DIR
  low, motor 2, mounted mirrored, with DIR high), ``2 pi / (200 m)`` rad per pulse;
- the body's pitch (:class:`~coursekit.sim.body.Body`) is driven by the mean of the two wheels'
  rates, as in the planar twin, and the heading follows kinematically from their difference
  (``R (w2 - w1) / track``), so a left/right difference shows as a turn;
- nothing of the firmware is mirrored in Python: a board file with a wrong pin, polarity, byte,
  scale, prescaler or sign drives this body the wrong way, as it would drive the robot.
"""

from __future__ import annotations

import hashlib
import math
import shutil
import subprocess
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from coursekit import validators
from coursekit.sim.body import Body, body_for
from coursekit.sim.imu import ImuModel, specific_force
from coursekit.sim.twin import FALLEN, Hardware, Scenario, corrected_params
from coursekit.sources import cintra2021 as src

__all__ = ["CLOCK_HZ", "FORWARD_DIR_LEVEL", "HARNESS_SOURCE", "Comparison", "Harness", "PilRun", "Profile", "Sample",
           "build_harness", "compare", "full_scale_divisors", "run", "simavr_missing", "symbol_range"]

HARNESS_SOURCE = Path(__file__).with_name("harness.c")
#: The board's clock (the thesis's Table 5: 16 MHz).
CLOCK_HZ = 16_000_000
#: The DIR level with which each motor turns its wheel forward (the robot's wiring; the thesis's
#: Apêndice XI sets motor 2's DIR opposite to motor 1's, since it is mounted mirrored).
FORWARD_DIR_LEVEL = (0, 1)
#: The distance between the two wheels' contact points, m: the chassis's width (Table 3's L); the
#: thesis gives no track, and the heading is only read for its sign and size.
TRACK = src.TABLE3_CHASSIS_WIDTH.value
_SIMAVR_HEADER = Path("/usr/include/simavr/sim_avr.h")
#: The ATmega32U4's TWI bit rate and status registers (data-space addresses).
TWBR, TWSR = 0xB8, 0xB9


def simavr_missing() -> str | None:
    """Why the harness cannot be built here (None when it can): gcc and Debian's libsimavr-dev."""
    if shutil.which("gcc") is None:
        return "gcc not found (Debian: gcc)"
    if not _SIMAVR_HEADER.is_file():
        return f"{_SIMAVR_HEADER} not found (Debian: simavr libsimavr-dev)"
    return None


def build_harness(cache_dir: str | Path) -> Path:
    """Compile ``harness.c`` against libsimavr into ``cache_dir`` (once per source text)."""
    missing = simavr_missing()
    if missing:
        raise RuntimeError(f"cannot build the PIL harness: {missing}")
    text = HARNESS_SOURCE.read_bytes()
    cache = Path(cache_dir)
    cache.mkdir(parents=True, exist_ok=True)
    exe = cache / f"pil-harness-{hashlib.sha256(text).hexdigest()[:16]}"
    if not exe.is_file():
        tmp = exe.with_suffix(".tmp")
        proc = subprocess.run(["gcc", "-O2", "-Wall", "-Wextra", "-Werror", "-o", str(tmp), str(HARNESS_SOURCE),
                               "-lsimavr"], capture_output=True, text=True)
        if proc.returncode != 0:
            raise RuntimeError(f"gcc could not build the PIL harness:\n{proc.stderr[-3000:]}")
        tmp.replace(exe)
    return exe


@dataclass(frozen=True)
class Sample:
    """What one ``tick`` of the harness reports: why it stopped (``"sample"``: the firmware started a
    burst read of the sensors; ``"timeout"``: none within the cycles allowed; ``"crashed"``,
    ``"done"``), the cycle, the STEP pulses since the last report by motor, DIR level and ENABLE
    level (``pulses[m][dir][enable]``), the pins' levels now, and running counts."""

    reason: str
    cycle: int
    pulses: tuple[tuple[tuple[int, int], tuple[int, int]], tuple[tuple[int, int], tuple[int, int]]]
    dir_level: tuple[int, int]
    enable_level: tuple[int, int]
    led: int
    bursts: int
    whoami_reads: int
    register_writes: int
    naks: int
    sensor_awake: bool

    @classmethod
    def parse(cls, line: str) -> Sample:
        parts = line.split()
        if len(parts) != 21 or parts[0] != "tick":
            raise RuntimeError(f"the PIL harness answered {line!r}")
        n = [int(p) for p in parts[2:]]
        c = n[1:9]
        pulses = (((c[0], c[1]), (c[2], c[3])), ((c[4], c[5]), (c[6], c[7])))
        return cls(parts[1], n[0], pulses, (n[9], n[10]), (n[11], n[12]), n[13], n[14], n[15], n[16], n[17],
                   bool(n[18]))

    def wheel_pulses(self, motor: int) -> int:
        """Pulses that turned ``motor``'s wheel, forward positive: only those sent while its driver
        was enabled (ENABLE low), signed by the DIR level through :data:`FORWARD_DIR_LEVEL`."""
        forward = FORWARD_DIR_LEVEL[motor]
        return self.pulses[motor][forward][0] - self.pulses[motor][1 - forward][0]

    def ignored_pulses(self, motor: int) -> int:
        """Pulses sent to ``motor`` while its driver was disabled."""
        return self.pulses[motor][0][1] + self.pulses[motor][1][1]


def symbol_range(elf: str | Path, name: str) -> tuple[int, int]:
    """The byte addresses ``[start, end)`` of function ``name`` in ``elf`` (avr-nm's symbol table)."""
    nm = shutil.which("avr-nm")
    if nm is None:
        raise RuntimeError("avr-nm not found (Debian: binutils-avr, with gcc-avr)")
    out = subprocess.run([nm, "-S", str(elf)], capture_output=True, text=True, check=True).stdout
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 4 and parts[3] == name and parts[2] in ("T", "t"):
            start, size = int(parts[0], 16), int(parts[1], 16)
            return start, start + size
    raise ValueError(f"name: no function {name!r} in {elf}")


@dataclass(frozen=True)
class Profile:
    """Where the cycles went between two ``profile`` commands (harness.c says how they are counted):
    the sensor reads' bus time (START of the pointer write to STOP), the control computation
    (the read's STOP to loop()'s first call of ``micros()``), the step timers' interrupts (with the
    longest single one), and every other interrupt (timer 0's for ``millis()``, the TWI's, USB's)."""

    cycles: int
    reads: int
    read_max: int
    read_sum: int
    controls: int
    control_max: int
    control_sum: int
    step_isr_cycles: int
    step_isr_entries: int
    step_isr_max: int
    other_isr_cycles: int

    @classmethod
    def parse(cls, line: str) -> Profile:
        parts = line.split()
        if len(parts) != 12 or parts[0] != "profile":
            raise RuntimeError(f"the PIL harness answered {line!r}")
        return cls(*(int(p) for p in parts[1:]))


class Harness:
    """The harness as a subprocess: ``with Harness(elf, exe) as h: h.tick(...)``."""

    def __init__(self, elf: str | Path, exe: str | Path, *, startup_cycles: int = 0, absent: bool = False,
                 wait_pc: tuple[int, int] | None = None) -> None:
        elf = Path(elf)
        if not elf.is_file():
            raise ValueError(f"elf must be a firmware image file, got {str(elf)!r}")
        validators.integer("startup_cycles", startup_cycles, 0)
        args = [str(exe), str(elf), "--startup-cycles", str(startup_cycles)] + (["--absent"] if absent else [])
        if wait_pc is not None:
            lo, hi = wait_pc
            if not 0 <= lo < hi:
                raise ValueError(f"wait_pc must be (start, end) byte addresses, got {wait_pc!r}")
            args += ["--wait-pc", f"{lo:x}:{hi:x}"]
        self._proc = subprocess.Popen(args, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                      text=True, bufsize=1)
        while True:                                 # simavr's loader prints its own lines first
            line = self._readline()
            if line.startswith("ready"):
                break

    def _readline(self) -> str:
        line = self._proc.stdout.readline() if self._proc.stdout else ""
        if not line:
            err = self._proc.stderr.read() if self._proc.stderr else ""
            raise RuntimeError(f"the PIL harness stopped: {err[-2000:]}")
        return line.strip()

    def _ask(self, command: str) -> str:
        assert self._proc.stdin is not None
        self._proc.stdin.write(command + "\n")
        self._proc.stdin.flush()
        return self._readline()

    def tick(self, max_cycles: int) -> Sample:
        validators.integer("max_cycles", max_cycles, 1)
        return Sample.parse(self._ask(f"tick {max_cycles}"))

    def set_imu(self, words: tuple[int, int, int, int, int, int, int]) -> None:
        if len(words) != 7 or any(not -32768 <= int(w) <= 32767 for w in words):
            raise ValueError(f"words must be seven 16-bit values (ax ay az temp gx gy gz), got {words!r}")
        answer = self._ask("imu " + " ".join(str(int(w)) for w in words))
        if answer != "ok":
            raise RuntimeError(f"the PIL harness refused the IMU words: {answer}")

    def profile(self) -> Profile:
        """Where the cycles went since the last call (the first: since the start)."""
        return Profile.parse(self._ask("profile"))

    def data(self, address: int) -> int:
        """One byte of the data space (an I/O register), e.g. TWBR at 0xB8."""
        validators.integer("address", address, 0)
        answer = self._ask(f"data {address}").split()
        if answer[0] != "data":
            raise ValueError(f"address: the harness answered {' '.join(answer)!r} for {address:#x}")
        return int(answer[1])

    def registers(self) -> bytes:
        """The MPU-6050's register file as the firmware left it (128 bytes)."""
        parts = self._ask("regs").split()
        return bytes(int(p, 16) for p in parts[1:])

    def close(self) -> None:
        if self._proc.poll() is None:
            try:
                self._ask("quit")
            except (RuntimeError, BrokenPipeError, OSError):
                pass
            try:
                self._proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self._proc.kill()
                self._proc.wait()

    def __enter__(self) -> Harness:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


@dataclass
class PilRun:
    """One closed-loop run of the firmware image: one row per sensor read after ``setup()``'s.

    ``t`` is measured from ``setup()``'s read (when the robot is let go), ``tilt``/``rate`` in
    degrees and deg/s, ``heading`` in degrees, ``wheel`` each wheel's angle (rad, forward positive),
    ``enabled`` each driver's ENABLE low, ``balancing`` the LED (the firmware lights it while it
    balances), ``ignored`` the pulses sent to a disabled driver, ``period`` the cycles between reads."""

    t: np.ndarray
    tilt: np.ndarray
    rate: np.ndarray
    heading: np.ndarray
    x: np.ndarray
    wheel: np.ndarray
    enabled: np.ndarray
    balancing: np.ndarray
    ignored: np.ndarray
    period: np.ndarray
    raw: np.ndarray
    fell: bool
    setup_cycle: int
    reason: str
    registers: bytes = b""
    samples: list[Sample] = field(default_factory=list, repr=False)
    profile: Profile | None = None
    twi: tuple[int, int] = (0, 0)        # TWBR and TWSR as the firmware left them

    @property
    def upright(self) -> bool:
        """Never fell, and ends within 5 degrees of upright."""
        return (not self.fell) and len(self.tilt) > 0 and abs(float(self.tilt[-1])) < 5.0


def _clip16(x: float) -> int:
    return int(max(-32768, min(32767, round(x))))


def full_scale_divisors(registers: bytes) -> tuple[int, int]:
    """How many times coarser than the firmware's constants the chip reports, from the full-scale
    fields the firmware wrote: ACCEL_CONFIG's AFS_SEL (±2 g: 1, ±4 g: 2, ...) and GYRO_CONFIG's
    FS_SEL (±250 deg/s: 1, ±500: 2, ...). The twin's IMU model reads in ±2 g and ±250 deg/s."""
    if len(registers) < 0x1D:
        raise ValueError(f"registers must hold the MPU-6050's register file, got {len(registers)} bytes")
    return 1 << ((registers[0x1C] >> 3) & 3), 1 << ((registers[0x1B] >> 3) & 3)


def _words(imu: ImuModel, heading_rate: float, divisors: tuple[int, int]) -> tuple[int, int, int, int, int, int, int]:
    """The seven sensor words (ax ay az temp gx gy gz) the chip would send: the model's pitch-plane
    reading, no sideways acceleration, the heading rate on the gyro's z axis, the temperature
    word 0 (36.5 °C), each scaled to the full scale the firmware configured."""
    r = imu.read()
    acc, gyro = divisors
    return (0, _clip16(r.ay / acc), _clip16(r.az / acc), 0, _clip16(r.gx / gyro), 0,
            _clip16(heading_rate * imu.gyro_lsb / gyro))


def run(elf: str | Path, scenario: Scenario, hardware: Hardware = Hardware(), *, exe: str | Path,
        body: Body | None = None, startup_cycles: int = 0, absent: bool = False,
        boot_timeout_s: float = 2.0, profile: bool = False) -> PilRun:
    """Run the firmware image ``elf`` on the twin's body for ``scenario`` (see the module docstring).

    The robot is held still at ``scenario.initial_tilt`` while the firmware boots, and let go at
    ``setup()``'s sensor read; the run ends after ``scenario.duration`` s, when the chassis lies on
    the floor, or when the firmware reads no sensor for three loop periods (a stuck loop). With
    ``profile``, the run also counts where the cycles went after setup() (:class:`Profile`)."""
    if not isinstance(scenario, Scenario):
        raise ValueError(f"scenario must be a Scenario, got {type(scenario).__name__}")
    if not isinstance(hardware, Hardware):
        raise ValueError(f"hardware must be a Hardware, got {type(hardware).__name__}")
    validators.positive("boot_timeout_s", boot_timeout_s)
    if scenario.push is not None or scenario.commands or scenario.angle_ramp is not None:
        raise ValueError("scenario: the PIL run takes an initial tilt and rate only (no push, commands or ramp yet)")
    body = body or body_for(corrected_params())
    p = body.params
    T = hardware.loop_period
    imu = ImuModel(p.l if hardware.imu_height is None else hardware.imu_height, T, p.g,
                   hardware.noise, hardware.bias, hardware.seed)
    theta, omega = math.radians(scenario.initial_tilt), math.radians(scenario.initial_rate)
    fy, fz = specific_force(theta, 0.0, 0.0, 0.0, imu.height, p.g)
    imu.reset(fy, fz, 0.0)
    rpp = hardware.rad_per_pulse * hardware.wiring_sign
    deg = 180.0 / math.pi
    rec: dict[str, list[Any]] = {k: [] for k in ("t", "tilt", "rate", "heading", "x", "wheel", "en", "led",
                                                  "ign", "period", "raw")}
    samples: list[Sample] = []
    wait_pc = symbol_range(elf, "micros") if profile else None
    with Harness(elf, exe, startup_cycles=startup_cycles, absent=absent, wait_pc=wait_pc) as h:
        first = h.tick(int(boot_timeout_s * CLOCK_HZ))           # setup()'s read: the robot is let go
        samples.append(first)
        if profile:
            h.profile()                                           # count from here on
        if first.reason != "sample":
            return PilRun(*(np.zeros(0) for _ in range(11)), fell=False, setup_cycle=first.cycle,
                          reason=f"no sensor read during boot ({first.reason})", registers=h.registers(),
                          samples=samples)
        divisors = full_scale_divisors(h.registers())          # the configuration setup() wrote
        words = _words(imu, 0.0, divisors)
        h.set_imu(words)
        last_cycle, setup_cycle = first.cycle, first.cycle
        wheel = np.zeros(2)
        rates = np.zeros(2)
        heading, phi = 0.0, 0.0
        fell, reason = False, "duration"
        while True:
            s = h.tick(int(3 * T * CLOCK_HZ))
            samples.append(s)
            if s.reason != "sample":
                reason = f"the firmware read no sensor for {3 * T * 1e3:.0f} ms ({s.reason})"
                break
            dt = (s.cycle - last_cycle) / CLOCK_HZ
            last_cycle = s.cycle
            new = np.array([s.wheel_pulses(0), s.wheel_pulses(1)], dtype=float) * rpp / dt
            pitch_rate_old, pitch_rate_new = rates.mean(), new.mean()
            u = (pitch_rate_new - pitch_rate_old) / dt
            theta, omega, thpp = body.step(theta, omega, u, 0.0, dt)
            wheel += 0.5 * (rates + new) * dt
            phi += 0.5 * (pitch_rate_old + pitch_rate_new) * dt
            heading_rate = p.R * (new[1] - new[0]) / TRACK
            heading += 0.5 * p.R * ((rates[1] - rates[0]) + (new[1] - new[0])) / TRACK * dt
            rates = new
            x_pp = p.R * (u + thpp)
            fy, fz = specific_force(theta, omega, thpp, x_pp, imu.height, p.g)
            imu.advance(fy, fz, omega)
            if abs(theta) * deg > FALLEN or not math.isfinite(theta):
                fell = True
                theta, omega = math.copysign(math.radians(FALLEN), theta), 0.0
            words = _words(imu, heading_rate, divisors)
            h.set_imu(words)
            t = (s.cycle - setup_cycle) / CLOCK_HZ
            rec["t"].append(t)
            rec["tilt"].append(theta * deg)
            rec["rate"].append(omega * deg)
            rec["heading"].append(heading * deg)
            rec["x"].append(p.R * (phi + theta))
            rec["wheel"].append(wheel.copy())
            rec["en"].append((s.enable_level[0] == 0, s.enable_level[1] == 0))
            rec["led"].append(bool(s.led))
            rec["ign"].append((s.ignored_pulses(0), s.ignored_pulses(1)))
            rec["period"].append(dt * CLOCK_HZ)
            rec["raw"].append((words[1], words[2], words[4]))
            if fell:
                reason = "fell"
                break
            if t >= scenario.duration - 0.5 * T:
                break
        registers = h.registers()
        counted = h.profile() if profile else None
        twi = (h.data(TWBR), h.data(TWSR))
    a = {k: np.asarray(v) for k, v in rec.items()}
    return PilRun(a["t"], a["tilt"], a["rate"], a["heading"], a["x"], a["wheel"].reshape(-1, 2),
                  a["en"].reshape(-1, 2).astype(bool), a["led"].astype(bool), a["ign"].reshape(-1, 2),
                  a["period"], a["raw"].reshape(-1, 3), fell, setup_cycle, reason, registers, samples,
                  counted, twi)


#: How closely the image must follow the Python twin, degrees of tilt, tick by tick: the worst
#: difference and the root mean square (see :func:`compare`).
TILT_TOLERANCE_DEG = 0.5
TILT_RMS_TOLERANCE_DEG = 0.15


@dataclass(frozen=True)
class Comparison:
    """A PIL run against the Python twin's run of the same scenario (:func:`compare`)."""

    ticks: int
    worst_deg: float
    rms_deg: float
    problems: tuple[str, ...]

    @property
    def ok(self) -> bool:
        return not self.problems


def compare(pil: PilRun, twin: Any, *, tolerance_deg: float = TILT_TOLERANCE_DEG,
            rms_tolerance_deg: float = TILT_RMS_TOLERANCE_DEG, max_heading_deg: float = 2.0) -> Comparison:
    """Whether the image balanced as the twin says the same law does: both upright (never fallen,
    ending within 5 degrees), the image's LED lit and both drivers enabled at the end, the heading
    within ``max_heading_deg`` (both wheels stepped alike), and the tilt within ``tolerance_deg``
    of the twin's at every control tick (root mean square within ``rms_tolerance_deg``).

    Ticks are matched by count from the release: the twin reads its first sample at the release,
    the image one loop period later (its ``loop()`` waits a period first), so the two differ by
    that offset, by float32 against double arithmetic, by the loop's measured ``dt`` (``micros()``
    moves in 4 us steps) and by the pulses' timing (the timers' interrupts against the twin's
    phase accumulator). Over a release from 5 degrees these stay under a tenth of the tolerance's
    worst case; a wrong pin, byte, scale or sign changes the run by degrees."""
    validators.positive("tolerance_deg", tolerance_deg)
    validators.positive("rms_tolerance_deg", rms_tolerance_deg)
    problems = []
    n = min(len(pil.tilt), len(twin.tilt))
    if n == 0:
        return Comparison(0, math.inf, math.inf, (f"the image ran no control tick ({pil.reason})",))
    diff = np.asarray(pil.tilt[:n]) - np.asarray(twin.tilt[:n])
    worst, rms = float(np.max(np.abs(diff))), float(np.sqrt(np.mean(diff ** 2)))
    if getattr(twin, "fell", False) or not getattr(twin, "upright", True):
        problems.append("the twin itself does not balance this scenario")
    if not pil.upright:
        problems.append(f"the image did not balance: {pil.reason}, tilt ends at {float(pil.tilt[-1]):.2f} deg")
    if len(pil.tilt) < len(twin.tilt):
        problems.append(f"the image ran {len(pil.tilt)} ticks, the twin {len(twin.tilt)} ({pil.reason})")
    if not bool(pil.balancing[-1]):
        problems.append("the LED is off at the end: the firmware is not balancing")
    if not bool(pil.enabled[-1].all()):
        problems.append(f"a driver is disabled at the end (ENABLE low: {pil.enabled[-1].tolist()})")
    if float(np.max(np.abs(pil.heading))) > max_heading_deg:
        problems.append(f"the robot turned {float(np.max(np.abs(pil.heading))):.1f} deg: the wheels stepped "
                        f"differently")
    if worst > tolerance_deg:
        problems.append(f"the tilt differs from the twin's by up to {worst:.2f} deg (tolerance {tolerance_deg:g})")
    if rms > rms_tolerance_deg:
        problems.append(f"the tilt differs from the twin's by {rms:.3f} deg rms (tolerance {rms_tolerance_deg:g})")
    return Comparison(n, worst, rms, tuple(problems))
