"""The PIL's closed loop one sensor read at a time (:class:`PilLoop`): the harness's firmware image
against the twin's body, with a student's hand that may hold the robot, and Serial1 open both ways.

:func:`coursekit.views.firmware_pil.run` records a whole run with it; the virtual serial port of
:mod:`coursekit.views.firmware_pil.serial_port` runs it live for the host tool. The module docstring
of :mod:`coursekit.views.firmware_pil` says how the body is moved from the pins.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from coursekit import validators
from coursekit.sim.body import Body, body_for
from coursekit.sim.imu import ImuModel, int16, specific_force
from coursekit.sim.twin import FALLEN, Hardware, corrected_params
from coursekit.sources import cintra2021 as src
from coursekit.views.firmware_pil.harness import CLOCK_HZ, Fault, Harness, Sample, data_symbol, symbol_range

__all__ = ["Hand", "PilLoop", "Row", "TRACK", "full_scale_divisors"]

#: The distance between the two wheels' contact points, m: the chassis's width (Table 3's L); the
#: thesis gives no track, and the heading is only read for its sign and size.
TRACK = src.TABLE3_CHASSIS_WIDTH.value
#: A student's hand: given the time since power-up (s), the tilt (deg) and tilt rate (deg/s) it
#: holds the chassis at, or ``None`` when it does not touch it.
Hand = Callable[[float], "tuple[float, float] | None"]
#: The MPU-6050's temperature word at a room's 25 °C (register map, 4.18: degrees C = TEMP_OUT / 340
#: + 36.53): the chip reads it while its accelerometer and gyro still start up and read 0.
_TEMP_LSB_PER_DEG, _TEMP_OFFSET_DEG, ROOM_DEG = 340.0, 36.53, 25.0
TEMPERATURE_WORD = round((ROOM_DEG - _TEMP_OFFSET_DEG) * _TEMP_LSB_PER_DEG)
#: The byte the firmware sets at the end of setup() (board.ino's ``ck_running``).
RELEASE_SYMBOL = "ck_running"


@dataclass(frozen=True)
class Row:
    """One control period after the release: the body as it is at this sensor read."""

    sample: Sample
    t: float
    tilt: float
    rate: float
    heading: float
    x: float
    wheel: tuple[float, float]
    held: bool
    words: tuple[int, ...]
    period: float


def full_scale_divisors(registers: bytes) -> tuple[int, int]:
    """How many times coarser than the firmware's constants the chip reports, from the full-scale
    fields the firmware wrote: ACCEL_CONFIG's AFS_SEL (±2 g: 1, ±4 g: 2, ...) and GYRO_CONFIG's
    FS_SEL (±250 deg/s: 1, ±500: 2, ...). The twin's IMU model reads in ±2 g and ±250 deg/s."""
    if len(registers) < 0x1D:
        raise ValueError(f"registers must hold the MPU-6050's register file, got {len(registers)} bytes")
    return 1 << ((registers[0x1C] >> 3) & 3), 1 << ((registers[0x1B] >> 3) & 3)


def _words(imu: ImuModel, heading_rate: float, divisors: tuple[int, int],
           gyro_offset: int = 0) -> tuple[int, int, int, int, int, int, int]:
    """The seven sensor words (ax ay az temp gx gy gz) the chip would send: the model's pitch-plane
    reading, no sideways acceleration, the heading rate on the gyro's z axis, the temperature word
    of a room (:data:`TEMPERATURE_WORD`), each scaled to the full scale the firmware configured;
    ``gyro_offset`` (LSB at ±250 deg/s) is the chip's own zero-rate offset on the x gyro."""
    r = imu.read()
    acc, gyro = divisors
    return (0, int16(r.ay / acc), int16(r.az / acc), TEMPERATURE_WORD, int16((r.gx + gyro_offset) / gyro), 0,
            int16(heading_rate * imu.gyro_lsb / gyro))


class PilLoop:
    """The firmware image ``elf`` in the harness ``exe``, closed on the twin's body.

    :meth:`boot` runs ``setup()``: every sensor read meanwhile is answered with the robot held at
    ``tilt`` (deg) and ``rate`` (deg/s), or where ``hand`` holds it; the robot is let go when
    ``setup()`` is done (the firmware sets ``ck_running``). Each :meth:`step` then runs to the
    firmware's next sensor read and moves the body by what the pins did meanwhile (the hand, while
    it holds the chassis, sets its tilt instead). :meth:`send` and :meth:`received` are Serial1.
    ``eeprom``: the EEPROM's first bytes at power-up (``None``: erased, all 0xFF). ``gyro_offset``:
    the chip's zero-rate offset on its x gyro, LSB (the MPU-6050's datasheet allows ±20 deg/s, 2,620
    LSB, before calibration; the twin's IMU model is the thesis's chip after its calibration)."""

    def __init__(self, elf: str | Path, tilt: float, rate: float, hardware: Hardware = Hardware(), *,
                 exe: str | Path, body: Body | None = None, startup_cycles: int = 0, absent: bool = False,
                 fault: Fault | None = None, eeprom: bytes | None = None, hand: Hand | None = None,
                 profile: bool = False, work_dir: str | Path | None = None, gyro_offset: int = 0) -> None:
        if not isinstance(hardware, Hardware):
            raise ValueError(f"hardware must be a Hardware, got {type(hardware).__name__}")
        validators.finite_number("tilt", tilt)
        validators.finite_number("rate", rate)
        if hand is not None and not callable(hand):
            raise ValueError(f"hand must be a function of the time, got {type(hand).__name__}")
        self.body = body or body_for(corrected_params())
        self.hardware, self.hand = hardware, hand
        self.gyro_offset = validators.integer("gyro_offset", gyro_offset)
        if abs(self.gyro_offset) > 32767:
            raise ValueError(f"gyro_offset must fit the 16-bit word, got {gyro_offset}")
        p = self.body.params
        self.imu = ImuModel(p.l if hardware.imu_height is None else hardware.imu_height, hardware.loop_period, p.g,
                            hardware.noise, hardware.bias, hardware.seed)
        self.theta, self.omega = math.radians(tilt), math.radians(rate)
        self.imu.reset(*specific_force(self.theta, 0.0, 0.0, 0.0, self.imu.height, p.g), self.omega)
        self.rpp = hardware.rad_per_pulse * hardware.wiring_sign
        self.fell = False
        self.wheel, self.rates = np.zeros(2), np.zeros(2)
        self.heading, self.phi = 0.0, 0.0
        self.release_cycle: int | None = None
        self.boot_samples: list[Sample] = []
        self._divisors = (1, 1)
        wait_pc = symbol_range(elf, "micros") if profile else None
        self.harness = Harness(elf, exe, startup_cycles=startup_cycles, absent=absent, wait_pc=wait_pc, fault=fault,
                               eeprom=eeprom, release_addr=data_symbol(elf, RELEASE_SYMBOL), work_dir=work_dir)
        self._last_cycle = 0

    # ------------------------------------------------------------------ boot
    def _take(self, cycle: int, dt: float) -> float | None:
        """Where the hand holds the chassis at ``cycle`` (None: it does not touch it): the chassis is
        set there, and its tilt acceleration over the last ``dt`` s is returned."""
        held = self.hand(cycle / CLOCK_HZ) if self.hand is not None else None
        if held is None:
            return None
        theta, omega = math.radians(held[0]), math.radians(held[1])
        thpp = (omega - self.omega) / dt
        self.theta, self.omega, self.fell = theta, omega, False
        return thpp

    def _answer_held(self, s: Sample) -> None:
        """Answer a read during boot: the chassis held (by the hand, or still at the start)."""
        thpp = self._take(s.cycle, max((s.cycle - self._last_cycle) / CLOCK_HZ, 1e-6))
        if thpp is not None:
            thpp = thpp if self._last_cycle else 0.0
            fy, fz = specific_force(self.theta, self.omega, thpp, 0.0, self.imu.height, self.body.params.g)
            self.imu.advance(fy, fz, self.omega)
        self._last_cycle = s.cycle
        self._divisors = full_scale_divisors(self.harness.registers())
        self.harness.set_imu(_words(self.imu, 0.0, self._divisors, self.gyro_offset))

    def boot(self, timeout_s: float = 2.0) -> bool:
        """Run ``setup()`` until it is done (True) or ``timeout_s`` from power-up has passed (False)."""
        validators.positive("timeout_s", timeout_s)
        limit = int(timeout_s * CLOCK_HZ)
        while True:
            s = self.harness.tick(max(1, limit - self._last_cycle))
            self.boot_samples.append(s)
            if s.reason == "sample":
                self._answer_held(s)
                continue
            if s.reason == "release":
                self.release_cycle = self._last_cycle = s.cycle
                self._divisors = full_scale_divisors(self.harness.registers())
                return True
            self.release_cycle = self._last_cycle = s.cycle
            return False

    # ------------------------------------------------------------------ one control period
    def step(self, max_cycles: int) -> Row:
        """Run to the firmware's next sensor read (at most ``max_cycles``) and move the body."""
        if self.release_cycle is None:
            raise RuntimeError("boot() first: the firmware has not been started")
        s = self.harness.tick(max_cycles)
        p = self.body.params
        dt = (s.cycle - self._last_cycle) / CLOCK_HZ
        self._last_cycle = s.cycle
        t = (s.cycle - self.release_cycle) / CLOCK_HZ
        dt = max(dt, 1e-9)
        new = np.array([s.wheel_pulses(0), s.wheel_pulses(1)], dtype=float) * self.rpp / dt
        pitch_rate_old, pitch_rate_new = self.rates.mean(), new.mean()
        u = (pitch_rate_new - pitch_rate_old) / dt
        taken = self._take(s.cycle, dt)                       # the hand sets the chassis's tilt
        held = taken is not None
        if held:
            thpp = taken
        elif self.fell:                                       # on the floor: it stays there
            thpp = 0.0
        else:
            self.theta, self.omega, thpp = self.body.step(self.theta, self.omega, u, 0.0, dt)
        self.wheel += 0.5 * (self.rates + new) * dt
        self.phi += 0.5 * (pitch_rate_old + pitch_rate_new) * dt
        heading_rate = p.R * (new[1] - new[0]) / TRACK
        self.heading += 0.5 * p.R * ((self.rates[1] - self.rates[0]) + (new[1] - new[0])) / TRACK * dt
        self.rates = new
        x_pp = p.R * (u + thpp)
        fy, fz = specific_force(self.theta, self.omega, thpp, x_pp, self.imu.height, p.g)
        self.imu.advance(fy, fz, self.omega)
        if not held and (abs(self.theta) > math.radians(FALLEN) or not math.isfinite(self.theta)):
            self.fell = True
            self.theta, self.omega = math.copysign(math.radians(FALLEN), self.theta), 0.0
        words = _words(self.imu, heading_rate, self._divisors, self.gyro_offset)
        if s.reason == "sample":
            self.harness.set_imu(words)
        deg = 180.0 / math.pi
        return Row(s, t, self.theta * deg, self.omega * deg, self.heading * deg, p.R * (self.phi + self.theta),
                   (float(self.wheel[0]), float(self.wheel[1])), held, words, dt * CLOCK_HZ)

    # ------------------------------------------------------------------ Serial1 and the rest
    def send(self, data: bytes) -> None:
        """Put ``data`` into Serial1's receiver (in pieces the USART's 64-byte buffer takes)."""
        for i in range(0, len(data), 32):
            self.harness.uart_send(bytes(data[i:i + 32]))

    def received(self) -> bytes:
        """What the firmware sent on Serial1 since the last call."""
        return self.harness.uart_read()

    def close(self) -> None:
        self.harness.close()

    def __enter__(self) -> PilLoop:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
