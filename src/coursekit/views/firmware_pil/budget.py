"""The firmware's cycle budget, measured on the image in PIL (issue 23, item 3).

Per 5 ms loop period, what the ATmega32U4 spends, from a profiled PIL run
(:func:`coursekit.views.firmware_pil.run` with ``profile=True``, counted by the harness):

- the **control computation**: the longest ``ck_loop()`` of the run (float32 on an 8-bit core,
  from the sensor read's STOP to loop()'s first call of ``micros()``);
- the **sensor read**: simavr's TWI finishes a byte sooner than a real bus does, so the read is
  *modelled*, not taken from the simulation: the bit periods of one read (:data:`READ_BITS`) at
  the SCL rate the firmware set (``F_CPU / (16 + 2 TWBR 4^TWPS)``, from TWBR and TWSR as the image
  left them); the longer of that and the simulated read is used. ``Wire.requestFrom`` waits for
  the bus, so the whole read is lost to the loop;
- the **step interrupts at the highest step rate**: the longest step interrupt of the run times
  the pulses per period both motors send at ``MAX_SPEED`` (the timer period the firmware writes
  for it, :func:`coursekit.sim.firmware.timer_period`), whatever the run's own speed was;
- **every other interrupt** (timer 0's for ``micros()``, the TWI's, USB's), as measured per period.

:func:`budget` adds them into a :class:`Budget`; ``benchmarks/pil_budget.py`` prints one per balance
law, and ``tests/test_firmware_pil.py`` fails above 50 % of the period.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from coursekit.sim.firmware import step_rate, timer_period
from coursekit.sim.twin import Hardware, Scenario
from coursekit.sources import cintra2021 as src
from coursekit.views.firmware_pil import CLOCK_HZ, PilRun, calibrated_eeprom, run

__all__ = ["READ_BITS", "Budget", "budget", "bus_hz", "max_step_rate"]

#: Bit periods on the bus for one sensor read: START, the address with W and its ACK (9), the
#: register (9), a repeated START, the address with R (9), 14 data bytes with their ACK/NACK (9 each),
#: STOP.
READ_BITS = 1 + 9 + 9 + 1 + 9 + 14 * 9 + 1
#: A run long enough for the step interrupt, the control path's branches and timer 0 to show.
SCENARIO = Scenario(1.5, 5.0)


def bus_hz(twbr: int, twsr: int) -> float:
    """The SCL rate the TWI runs at: ``F_CPU / (16 + 2 TWBR 4^TWPS)`` (ATmega32U4 datasheet, 20.5.2)."""
    if not 0 <= twbr <= 255 or not 0 <= twsr <= 255:
        raise ValueError(f"twbr and twsr must be register values 0..255, got {twbr!r}, {twsr!r}")
    return CLOCK_HZ / (16 + 2 * twbr * 4 ** (twsr & 3))


def max_step_rate() -> float:
    """The STEP pulses per second one motor gets at ``MAX_SPEED`` (the highest the firmware commands)."""
    limit = float(src.APPENDIX_XI_SPEED_LIMIT.value)
    return abs(step_rate(*timer_period(limit, limit)))


@dataclass(frozen=True)
class Budget:
    """Cycles per loop period, and their share of it (see the module docstring)."""

    period: float
    control: int
    read_simulated: int
    read_bus: float
    step_isr: int
    step_rate: float
    other_isr: float

    @property
    def read(self) -> float:
        return max(float(self.read_simulated), self.read_bus)

    @property
    def steps(self) -> float:
        """Both motors' step interrupts in one period at the highest step rate."""
        return 2 * self.step_rate * self.period / CLOCK_HZ * self.step_isr

    @property
    def total(self) -> float:
        return self.control + self.read + self.steps + self.other_isr

    @property
    def shares(self) -> dict[str, float]:
        parts = {"control": self.control, "sensor read": self.read, "step interrupts": self.steps,
                 "other interrupts": self.other_isr, "total": self.total}
        return {k: v / self.period for k, v in parts.items()}


def from_run(r: PilRun, hardware: Hardware = Hardware()) -> Budget:
    """The budget of a profiled run."""
    p = r.profile
    if p is None or p.controls == 0 or p.reads == 0:
        raise ValueError("r: a run with profile=True that read the sensor and ran the control computation")
    if p.step_isr_entries == 0:
        raise ValueError("r: no step interrupt ran, so its length is unknown (release the robot off upright)")
    period = hardware.loop_period * CLOCK_HZ
    periods = p.cycles / period
    return Budget(period, p.control_max, p.read_max, READ_BITS * CLOCK_HZ / bus_hz(*r.twi), p.step_isr_max,
                  max_step_rate(), p.other_isr_cycles / periods)


def budget(elf: str | Path, exe: str | Path, hardware: Hardware = Hardware(), scenario: Scenario = SCENARIO) -> Budget:
    """Run ``elf`` in PIL, profiled, and return its budget."""
    return from_run(run(elf, scenario, hardware, exe=exe, profile=True, eeprom=calibrated_eeprom(hardware)), hardware)
