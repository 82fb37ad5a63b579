"""Chapter 6: what the firmware runs (cintra2021 Apêndices XI-XIII), and whether it stabilizes the plant.

* :data:`FIRMWARE`: the firmware's settings (:class:`FirmwareSettings`), its
  stability controller being the package's one PID type with the firmware's
  quirks as options;
* :func:`firmware_loop_scale`: how a gain in the firmware's units (speed units
  per degree) reads in the plant's (rad/s per rad);
* :func:`firmware_study`: the firmware's controller on every version of the
  robot's plant, micro-step mode and error sign.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from coursekit import validators
from coursekit.design.pid import PID
from coursekit.plants import ROBOT
from coursekit.sim.poles import loop_poles
from coursekit.sources import cintra2021
from coursekit.studies.discrete_pid import _ERROR_SIGNS, _error_sign, _signed, _twip_version

__all__ = [
    "FIRMWARE",
    "FIRMWARE_PULSES_PER_SPEED_UNIT",
    "FULL_STEPS_PER_REV",
    "FirmwareCase",
    "FirmwareSettings",
    "firmware_loop_scale",
    "firmware_study",
]


@dataclass(frozen=True)
class FirmwareSettings:
    """What the firmware of cintra2021 runs (Apêndices XI, XIII and XVII).

    ``pid``: the stability PID, a :class:`coursekit.design.pid.PID` with the
    firmware's options. ``dPID::updatePID`` receives the measured loop period but
    overwrites it (``Ta = 1.0;``) before computing ``a, b, c`` with the Section 5.4
    formulas (``coefficient_sample_time=1.0``), so its coefficients are
    ``pid_coefficients(kp, ki, kd, 1.0)``. The gains are the initial values in
    Apêndice XI (``stabilityKp = 12``, ``Ki = 1``, ``Kd = 2``); ``setup()`` then
    calls ``readEEProm()``, which replaces them by whatever was last saved, so the
    gains of the experiments are not known. Its ``sample_time`` is the loop period,
    5000 µs (``sampleTime``); the output is limited to ``±300`` speed units
    (``speedLimit``, ``MAX_SPEED``) and its change to 10 units per period
    (``MAX_ACCEL``, ``max_change_per_sample``); the error is ``setpoint - input``
    in degrees.

    Balancing starts once ``abs(currentAngle) < 5`` (``engage_angle``, degrees);
    the set-point ramp ``ramp angulo(0.05, 0.1, 5.0)`` (Apêndices XI, XVII) moves
    the target angle by ``angle_ramp_step`` degrees per period up to
    ``angle_ramp_limit``.
    """

    pid: PID
    engage_angle: float
    angle_ramp_step: float
    angle_ramp_limit: float

    def __post_init__(self) -> None:
        if not isinstance(self.pid, PID):
            raise ValueError(f"pid must be a coursekit.design.pid.PID, got {type(self.pid).__name__}")
        if self.pid.sample_time is None:
            raise ValueError("pid: the firmware's PID needs its sample_time (the loop period)")
        for name in ("engage_angle", "angle_ramp_step", "angle_ramp_limit"):
            object.__setattr__(self, name, validators.positive(name, getattr(self, name)))

    @property
    def loop_period(self) -> float:
        """The main loop's period, s (``sampleTime``): the PID's sample time."""
        return self.pid.sample_time  # type: ignore[return-value]

    @property
    def output_limit(self) -> float:
        """The symmetric limit of the controller's output, speed units (``speedLimit``)."""
        return self.pid.u_max

    @property
    def max_change_per_period(self) -> float | None:
        """The largest change of the motor speed per loop period, speed units (``MAX_ACCEL``)."""
        return self.pid.max_change_per_sample

    @property
    def angle_ramp_rate(self) -> float:
        """The set-point ramp's slope, degrees per second."""
        return self.angle_ramp_step / self.loop_period

    @property
    def coefficients(self) -> tuple[float, float, float]:
        """``(a, b, c)`` as ``updatePID`` computes them (with ``Ta = 1.0``)."""
        return self.pid.coefficients

    def equivalent_gains(self, sample_time: float | None = None) -> tuple[float, float, float]:
        """The gains that give the same ``(a, b, c)`` in the Section 5.4 formulas at ``sample_time``.

        ``K_p = kp``, ``K_i = ki Ta / T``, ``K_d = kd T / Ta`` (firmware units:
        speed units per degree). Default ``T``: the loop period.
        """
        return self.pid.equivalent_gains(sample_time)


_RAMP_STEP, _, _RAMP_LIMIT = cintra2021.APPENDIX_XI_ANGLE_RAMP.value  # (inc, dec, limit)
_SPEED_LIMIT = float(cintra2021.APPENDIX_XI_SPEED_LIMIT.value)

#: The firmware's settings (Apêndices XI and XIII).
FIRMWARE = FirmwareSettings(
    pid=PID(*cintra2021.APPENDIX_XI_STABILITY_GAINS.value,
            sample_time=cintra2021.APPENDIX_XI_SAMPLE_TIME.value / 1e6,  # µs -> s
            coefficient_sample_time=cintra2021.APPENDIX_XIII_TA.value,
            u_min=-_SPEED_LIMIT, u_max=_SPEED_LIMIT,
            max_change_per_sample=float(cintra2021.APPENDIX_XI_MAX_ACCEL.value)),
    engage_angle=float(cintra2021.APPENDIX_XI_ENGAGE_ANGLE.value),
    angle_ramp_step=_RAMP_STEP,
    angle_ramp_limit=_RAMP_LIMIT,
)
_MICROSTEPS = (1, 2, 4, 8, 16)
#: Apêndice XI: the step timer runs at 2 MHz and its period is 2e6 / (25 speed), so one
#: speed unit is 25 STEP pulses per second.
FIRMWARE_PULSES_PER_SPEED_UNIT: float = cintra2021.APPENDIX_XI_PULSES_PER_SPEED_UNIT.value
#: cintra2021 Eq. (18): 200 full steps per revolution.
FULL_STEPS_PER_REV = float(cintra2021.EQ18_FULL_STEPS_PER_REV.value)


def firmware_loop_scale(microstep: int) -> float:
    """Plant units per firmware unit of the controller's gain: ``(180/pi) * 25 * 2 pi / (200 m)``.

    The firmware's error is in degrees and its output in speed units (25 STEP
    pulses/s each); the plant's input is a wheel rate in rad/s and its output a
    tilt in rad. With ``m`` micro-steps per full step (the A4988 allows 1, 2, 4,
    8, 16; the thesis does not say which it used) a gain ``K`` of the firmware
    is ``45 K / m`` in the plant's units.
    """
    if isinstance(microstep, bool) or microstep not in _MICROSTEPS:
        raise ValueError(f"microstep must be one of {_MICROSTEPS}, got {microstep!r}")
    rad_per_pulse = 2.0 * math.pi / (FULL_STEPS_PER_REV * microstep)
    return (180.0 / math.pi) * FIRMWARE_PULSES_PER_SPEED_UNIT * rad_per_pulse


@dataclass(frozen=True)
class FirmwareCase:
    """The firmware's controller on one plant version, micro-step mode and error sign, at its loop period."""

    version: str
    microstep: int
    error_sign: int
    gains: tuple[float, float, float]
    radius: float
    stable: bool


def firmware_study(versions: Sequence[str] = tuple(ROBOT.versions), microsteps: Sequence[int] = _MICROSTEPS,
                   error_signs: Sequence[int] = _ERROR_SIGNS,
                   firmware: FirmwareSettings = FIRMWARE) -> tuple[FirmwareCase, ...]:
    """Whether the firmware's controller stabilizes each plant version, for each scale and error sign."""
    if not isinstance(firmware, FirmwareSettings):
        raise ValueError(f"firmware must be a FirmwareSettings, got {type(firmware).__name__}")
    vs = [_twip_version(v) for v in versions]
    ms = list(microsteps)
    signs = [_error_sign(s) for s in error_signs]
    if not vs or not ms or not signs:
        raise ValueError("versions, microsteps and error_signs must not be empty")
    T = firmware.loop_period
    base = np.array(firmware.equivalent_gains(T))
    out = []
    for v in vs:
        G = ROBOT.transfer_function(v)
        for m in ms:
            k = firmware_loop_scale(m)
            gains = tuple(float(x) for x in base * k)
            for sgn in signs:
                lp = loop_poles(G, _signed(gains, sgn), T)  # type: ignore[arg-type]
                r = float(lp.radius[0])
                out.append(FirmwareCase(v, int(m), sgn, gains, r, r < 1.0))  # type: ignore[arg-type]
    return tuple(out)
