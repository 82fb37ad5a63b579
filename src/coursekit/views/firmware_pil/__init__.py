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

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from coursekit import validators
from coursekit.sim.body import Body, body_for
from coursekit.sim.imu import ImuModel
from coursekit.sim.twin import FALLEN, Hardware, Scenario, corrected_params
from coursekit.views.firmware_pil.harness import (CLOCK_HZ, FORWARD_DIR_LEVEL, HARNESS_SOURCE, TWBR, TWSR, Fault,
                                                  Harness, Profile, Sample, build_harness, data_symbol,
                                                  simavr_missing, symbol_range)
from coursekit.views.firmware_pil.loop import TRACK, Hand, PilLoop, full_scale_divisors
from coursekit.views.firmware_pil.telemetry import Calibration, calibration_record
from coursekit.views.firmware_source import FAILSAFE

#: The bytes of the firmware's calibration record in EEPROM (board.ino's ck_calibration).
EEPROM_RECORD = FAILSAFE["CAL_BYTES"]

__all__ = ["CLOCK_HZ", "EEPROM_RECORD", "FORWARD_DIR_LEVEL", "HARNESS_SOURCE", "TRACK", "Comparison", "Fault", "Hand",
           "Harness", "PilLoop", "PilRun", "Profile", "Sample", "build_harness", "calibrated_eeprom", "compare", "data_symbol",
           "full_scale_divisors", "run", "simavr_missing", "symbol_range"]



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
    serial: bytes = b""                  # what the firmware sent on Serial1
    eeprom: bytes = b""                  # the EEPROM's calibration record at the end

    @property
    def upright(self) -> bool:
        """Never fell, and ends within 5 degrees of upright."""
        return (not self.fell) and len(self.tilt) > 0 and abs(float(self.tilt[-1])) < 5.0


def calibrated_eeprom(hardware: Hardware = Hardware(), gyro_offset: int = 0) -> bytes:
    """The EEPROM of a board calibrated beforehand on the twin's IMU model of ``hardware`` and a chip
    whose x gyro reads ``gyro_offset`` LSB at rest: the record the firmware stores at its first
    power-on, held still (the model's bias, 0 without ``hardware.bias``, plus the chip's offset,
    rounded), so that a run need not wait out the calibration."""
    if not isinstance(hardware, Hardware):
        raise ValueError(f"hardware must be a Hardware, got {type(hardware).__name__}")
    g = body_for(corrected_params()).params.g          # the bias does not depend on it; the twin's
    imu = ImuModel(1.0, hardware.loop_period, g, hardware.noise, hardware.bias, hardware.seed)
    return calibration_record(Calibration((round(imu.bias_lsb[2] + gyro_offset), 0, 0), FAILSAFE["CAL_SAMPLES"]))


def run(elf: str | Path, scenario: Scenario, hardware: Hardware = Hardware(), *, exe: str | Path,
        body: Body | None = None, startup_cycles: int = 0, absent: bool = False,
        boot_timeout_s: float = 2.0, profile: bool = False, fault: Fault | None = None,
        keep_going: bool = False, commands: tuple[tuple[float, bytes], ...] = (),
        eeprom: bytes | None = None, hand: Hand | None = None, gyro_offset: int = 0) -> PilRun:
    """Run the firmware image ``elf`` on the twin's body for ``scenario`` (see the module docstring).

    The robot is held still at ``scenario.initial_tilt`` while the firmware boots, and let go when
    ``setup()`` is done (:class:`~coursekit.views.firmware_pil.loop.PilLoop`); the run ends after
    ``scenario.duration`` s, when the chassis lies on the floor, or when the firmware reads no
    sensor for three loop periods (a stuck loop). With ``keep_going`` (the fault scenarios:
    ``absent``, ``fault``, a start-up the firmware must wait out), it goes on to the end of the
    scenario whatever happens: a robot on the floor stays there (unless ``hand`` picks it up), and
    a period with no sensor read is a row too. With ``profile``, the run also counts where the
    cycles went after setup() (:class:`Profile`). ``commands``: ``(t, bytes)`` pairs sent on
    Serial1 at the first sample at or after ``t`` s from the release
    (:mod:`~coursekit.views.firmware_pil.telemetry`); what the firmware sends there is in
    :attr:`PilRun.serial`. ``eeprom``: the EEPROM at power-up (``None``: erased, as on a new
    board: the firmware then calibrates its gyro first). ``hand``: see :data:`~.loop.Hand`;
    ``gyro_offset``: the chip's own, see :class:`~.loop.PilLoop`."""
    if not isinstance(scenario, Scenario):
        raise ValueError(f"scenario must be a Scenario, got {type(scenario).__name__}")
    validators.positive("boot_timeout_s", boot_timeout_s)
    if scenario.push is not None or scenario.commands or scenario.angle_ramp is not None:
        raise ValueError("scenario: the PIL run takes an initial tilt and rate only (no push, commands or ramp yet)")
    T = getattr(hardware, "loop_period", None)
    rec: dict[str, list[Any]] = {k: [] for k in ("t", "tilt", "rate", "heading", "x", "wheel", "en", "led",
                                                  "ign", "period", "raw")}
    reason = "duration"
    pending = sorted(commands, key=lambda c: c[0])
    serial = bytearray()
    with PilLoop(elf, scenario.initial_tilt, scenario.initial_rate, hardware, exe=exe, body=body,
                 startup_cycles=startup_cycles, absent=absent, fault=fault, eeprom=eeprom, hand=hand,
                 profile=profile, gyro_offset=gyro_offset) as loop:
        h = loop.harness
        booted = loop.boot(boot_timeout_s)
        samples: list[Sample] = list(loop.boot_samples)
        if profile:
            h.profile()                                           # count from here on
        if not booted and not keep_going:
            return PilRun(*(np.zeros(0) for _ in range(11)), fell=False, setup_cycle=loop.release_cycle or 0,
                          reason=f"setup() did not finish within {boot_timeout_s:g} s "
                                 f"({samples[-1].reason if samples else 'no tick'})",
                          registers=h.registers(), samples=samples, eeprom=h.eeprom(EEPROM_RECORD))
        assert T is not None
        wait = int((1.5 if keep_going else 3.0) * T * CLOCK_HZ)
        while True:
            row = loop.step(wait)
            s = row.sample
            samples.append(s)
            if s.reason != "sample" and not keep_going:
                reason = f"the firmware read no sensor for {wait / CLOCK_HZ * 1e3:.1f} ms ({s.reason})"
                break
            if s.reason in ("crashed", "done"):
                reason = f"the core stopped ({s.reason})"
                break
            while pending and pending[0][0] <= row.t:
                loop.send(pending.pop(0)[1])
            rec["t"].append(row.t)
            rec["tilt"].append(row.tilt)
            rec["rate"].append(row.rate)
            rec["heading"].append(row.heading)
            rec["x"].append(row.x)
            rec["wheel"].append(row.wheel)
            rec["en"].append((s.enable_level[0] == 0, s.enable_level[1] == 0))
            rec["led"].append(bool(s.led))
            rec["ign"].append((s.ignored_pulses(0), s.ignored_pulses(1)))
            rec["period"].append(row.period)
            rec["raw"].append((row.words[1], row.words[2], row.words[4]))
            if loop.fell and not keep_going:
                reason = "fell"
                break
            if row.t >= scenario.duration - 0.5 * T:
                reason = "fell" if loop.fell else "duration"
                break
        registers = h.registers()
        serial += loop.received()
        counted = h.profile() if profile else None
        twi = (h.data(TWBR), h.data(TWSR))
        stored = h.eeprom(EEPROM_RECORD)
        fell = loop.fell or any(abs(v) >= FALLEN for v in rec["tilt"])
        setup_cycle = loop.release_cycle or 0
    a = {k: np.asarray(v) for k, v in rec.items()}
    return PilRun(a["t"], a["tilt"], a["rate"], a["heading"], a["x"], a["wheel"].reshape(-1, 2),
                  a["en"].reshape(-1, 2).astype(bool), a["led"].astype(bool), a["ign"].reshape(-1, 2),
                  a["period"], a["raw"].reshape(-1, 3), fell, setup_cycle, reason, registers, samples,
                  counted, twi, bytes(serial), stored)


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
