"""Chapter 7: the firmware listing (cintra2021 Apêndices XI-XV) read as a code reviewer would, and why it balanced.

Each function checks one finding on the text as printed
(:mod:`coursekit.sources.cintra2021`'s ``APPENDIX_*`` strings) or on the mirror
and the twin, and returns what it found:

* :func:`declaration_compiles`: ``float stabilityKp stabilityKp = 12.0;`` is not a
  C++ declaration (the name is repeated);
* :func:`eeprom_name_mismatch`: the functions called and defined differ in case;
* :func:`loop_end_depth`: where the printed braces close ``loop()``;
* :func:`wire_method_mismatch`, :func:`char_from_string_literal`;
* :func:`motor1_wrong_direction`: what ``setSpeedMotor1``'s test does when the
  command and the limited speed have opposite signs;
* :func:`erased_eeprom_gain`: the float an erased EEPROM (bytes ``0xFF``) gives;
* :func:`speed_estimate_weight`: the weight of the tilt rate that would make
  ``estimatedSpeed`` the ground speed in speed units;
* :func:`effective_gains`: the firmware's gains in the plant's units;
* :func:`designed_pid_gains`: the thesis's designed PID in the firmware's units.
"""

from __future__ import annotations

import math
import re
import struct

from coursekit.sim.firmware import Firmware, FirmwareOptions, step_rate
from coursekit.sources import cintra2021 as src
from coursekit.studies.firmware import FIRMWARE, firmware_loop_scale

__all__ = [
    "char_from_string_literal",
    "declaration_compiles",
    "designed_pid_gains",
    "eeprom_name_mismatch",
    "effective_gains",
    "erased_eeprom_gain",
    "loop_end_depth",
    "motor1_wrong_direction",
    "speed_estimate_weight",
    "wire_method_mismatch",
]

#: A C++ declaration of one float with an initializer: ``float name = number;``.
_DECLARATION = re.compile(r"^\s*(?:const\s+)?float\s+[A-Za-z_]\w*\s*=\s*[-+]?\d+(?:\.\d*)?\s*;\s*$")


def declaration_compiles(line: str = src.APPENDIX_XI_GAIN_DECLARATION.value) -> bool:
    """Whether ``line`` is a well-formed ``float name = value;`` declaration."""
    return bool(_DECLARATION.match(line))


def eeprom_name_mismatch(names: tuple[str, ...] = src.APPENDIX_XI_EEPROM_NAMES.value) -> list[str]:
    """The called/defined pairs that differ (C++ names are case-sensitive), as ``"called != defined"``."""
    pairs = [(names[i], names[i + 1]) for i in range(0, len(names), 2)]
    return [f"{a} != {b}" for a, b in pairs if a != b]


def loop_end_depth(text: str = src.APPENDIX_XI_LOOP_END.value) -> int:
    """How many statements of the stop block sit outside every function (brace depth 0) as printed."""
    depth, outside = 0, 0
    for token in re.findall(r"\{|\}|;", text):
        if token == "{":
            depth += 1
        elif token == "}":
            depth -= 1
        elif depth == 0:
            outside += 1
    return outside


def wire_method_mismatch(calls: tuple[str, ...] = src.APPENDIX_XV_WIRE_CALLS.value) -> bool:
    """Whether the two classes' I2C calls name different methods of ``Wire``."""
    return calls[0] != calls[1]


def char_from_string_literal(assignment: tuple[str, ...] = src.APPENDIX_XI_CHAR_ASSIGNMENT.value) -> bool:
    """Whether a string literal is assigned to a ``char`` (an error in ISO C++; a warning with ``-fpermissive``)."""
    kind, literal = assignment
    return kind == "char" and literal.startswith('"')


def motor1_wrong_direction(previous: float = 20.0, command: float = -5.0) -> dict[str, float]:
    """Motor 1 and motor 2 given the same deceleration: their limited speed, direction and pulse rate.

    Both start at ``previous`` speed units and are commanded ``command``; the
    acceleration limit leaves ``previous - MAX_ACCEL``. ``setSpeedMotor1`` chooses
    the direction from ``tspeed`` (the command) and computes a negative period,
    which the 16-bit register wraps.
    """
    fw = Firmware(FirmwareOptions())
    fw.speed_motor = [previous, previous]
    fw.set_speed_motor(0, command)
    fw.set_speed_motor(1, command)
    r1, r2 = step_rate(fw.ocr[0], fw.dir[0]), step_rate(fw.ocr[1], fw.dir[1])
    return {"speed": fw.speed_motor[0], "motor1_rate": r1, "motor2_rate": r2,
            "motor1_units": r1 / src.APPENDIX_XI_PULSES_PER_SPEED_UNIT.value,
            "motor2_units": r2 / src.APPENDIX_XI_PULSES_PER_SPEED_UNIT.value}


def erased_eeprom_gain() -> float:
    """``EEPROM.get`` of a float from four erased bytes (``0xFF``): NaN."""
    return struct.unpack("<f", b"\xff\xff\xff\xff")[0]


def speed_estimate_weight(microstep: int) -> float:
    """The weight of ``angularVelocity`` (deg/s) that turns ``-currentSpeed + w angularVelocity`` into
    the ground speed of the wheels in speed units: ``w = 200 m / (25 * 360)`` (``m / 45``)."""
    pulses_per_deg = src.EQ18_FULL_STEPS_PER_REV.value * microstep / 360.0
    return pulses_per_deg / src.APPENDIX_XI_PULSES_PER_SPEED_UNIT.value


def effective_gains(microstep: int) -> tuple[float, float, float]:
    """The firmware's initial gains as a continuous PID in the plant's units (rad/s per rad, /s, s).

    ``updatePID`` with ``Ta = 1.0`` at a 5 ms period is the Section 5.4 PID with
    ``K_p = kp``, ``K_i = ki / T``, ``K_d = kd T`` (:meth:`~coursekit.studies.firmware.FirmwareSettings.equivalent_gains`);
    one firmware unit of gain is ``45 / m`` plant units (:func:`~coursekit.studies.firmware.firmware_loop_scale`).
    """
    k = firmware_loop_scale(microstep)
    return tuple(g * k for g in FIRMWARE.equivalent_gains(FIRMWARE.loop_period))  # type: ignore[return-value]


def designed_pid_gains(microstep: int) -> tuple[float, float, float]:
    """Eqs. (86)-(88)'s PID (plant units) in the firmware's units for ``microstep``, with ``Ta = dt``."""
    k = firmware_loop_scale(microstep)
    return tuple(g / k for g in src.EQS86_88_PID_GAINS.value)  # type: ignore[return-value]


def filter_time_constant(dt: float) -> float:
    """The complementary filter's time constant, s, with weights ``1 - dt`` and ``dt``: ``-dt / ln(1 - dt)``."""
    if not 0 < dt < 1:
        raise ValueError(f"dt must be between 0 and 1 s, got {dt!r}")
    return -dt / math.log(1.0 - dt)
