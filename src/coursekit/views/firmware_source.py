"""The course's Arduino program for cintra2021's robot, with a balance law of the course compiled in.

:func:`render_firmware` turns a balance law of :mod:`coursekit.sim.laws`
(:class:`~coursekit.sim.laws.PIDLaw`, :class:`~coursekit.sim.laws.StateFeedbackLaw`,
:class:`~coursekit.sim.laws.CascadeLaw`), or ``None`` for the listing's own cascade
(two ``dPID`` with ``Ta = 1.0``), into a complete sketch for the Pro Micro
(ATmega32U4), as a :class:`FirmwareSource` of three files:

``<sketch>.ino``
    the board program: the listing's pins (Apêndice XI), the MPU-6050 set up as
    the thesis's ``Mpu6050::init`` does (Apêndice XV), the loop timed with
    ``micros()`` at ``sampleTime``, timers 1 and 3 in CTC mode at 2 MHz with their
    compare interrupts emitting the STEP pulses;
``control.h``, ``control.cpp``
    the control routine, with no Arduino dependency: ``computeAngle``'s
    complementary filter, the speed estimate, the engage and stop angles, the
    ``±MAX_SPEED`` clamp, ``MAX_ACCEL`` and the timer period, with the law between
    them. ``real_t`` is ``float`` on the AVR and ``double`` when compiled with
    ``-DCOURSEKIT_HOST``; the ramps are ``float`` always. Line by line it is the
    course's Python mirror (:class:`coursekit.sim.firmware.Firmware`), so that
    the host build can be checked against the mirror tick by tick
    (:func:`coursekit.views.firmware_build.build_for_host`).

The code is the course's own, written for it; the text lives in
``firmware_templates/`` (package data) with ``${NAME}`` slots. Every number is
filled in here: the thesis's from :mod:`coursekit.sources.cintra2021`, the law's
from the law object (``repr`` of each float, so the C++ constants are the same
doubles), the :class:`~coursekit.sim.firmware.FirmwareOptions` the mirror runs
with, and the MPU-6050's register map (the chip's datasheet, not the thesis).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from string import Template

import numpy as np

from coursekit.sim.firmware import FirmwareOptions
from coursekit.sim.laws import CascadeLaw, PIDLaw, StateFeedbackLaw, Units
from coursekit.sources import Published
from coursekit.sources import cintra2021 as src

__all__ = ["MPU6050_REGISTERS", "FirmwareSource", "law_name", "render_firmware", "template"]

#: The MPU-6050's I2C address (AD0 low) and the registers the program writes and reads
#: (InvenSense, MPU-6000/MPU-6050 Register Map and Descriptions, rev. 4.2).
MPU6050_REGISTERS = {
    "ADDRESS": 0x68, "PWR_MGMT_1": 0x6B, "GYRO_CONFIG": 0x1B, "ACCEL_CONFIG": 0x1C, "CONFIG": 0x1A,
    "ACCEL_XOUT_H": 0x3B, "DEVICE_RESET": 0x80, "CLOCK_PLL_X": 0x01, "WHO_AM_I": 0x75,
    "OFFSETS": (0x06, 0x08, 0x0A, 0x13, 0x15, 0x17),       # XA, YA, ZA_OFFS_H and XG, YG, ZG_OFFS_USRH
}
#: The register map's tables: FS_SEL by gyro full scale (deg/s), AFS_SEL by accelerometer full
#: scale (g), DLPF_CFG by the accelerometer's bandwidth (Hz); the selector sits at bit 3 of its register.
_GYRO_FS_SEL = {250: 0, 500: 1, 1000: 2, 2000: 3}
_ACCEL_AFS_SEL = {2: 0, 4: 1, 8: 2, 16: 3}
_DLPF_CFG = {260: 0, 184: 1, 94: 2, 44: 3, 21: 4, 10: 5, 5: 6}
#: Wait after the chip's reset, ms (the datasheet's start-up time for register access).
_MPU_RESET_MS = 100
#: The fail-safe board file's own choices (issue 23, item 4), not the thesis's:
#: WHO_AM_I's value on an MPU-6050 (register map, 4.32: the address's upper six bits, 0x68);
#: the wait after wake-up (the datasheet's gyro start-up time is 30 ms typical: three times that);
#: the plausible size of gravity in a still reading, as a share of 1 g (a chip still starting reads 0);
#: the Wire timeout (a read at 400 kHz takes 0.4 ms; a stuck bus is given up after 5 ms, and the
#: TWI is reset); how long the sensor may be lost before the motors are switched off (one period:
#: the first failed read disables them), how often a lost sensor is tried again, and the blink codes
#: of the LED (blinks per 2 s: 2 for no sensor, 3 for a lost one).
#: The telemetry and command link on Serial1, the USART the thesis's Bluetooth module sits on
#: (protocol version 2, documented in coursekit.views.firmware_pil.telemetry): a frame of
#: FRAME_BYTES every EVERY loop periods (50 Hz at 5 ms), the tilt in hundredths of a degree.
#: Version 2 adds the packets of CMD_BYTES (sync CMD_SYNC, version, command, index, a float32, a
#: checksum) that write and read the parameters, start a calibration or hold, each answered by a
#: parameter frame of PARAM_BYTES; a written trim is limited to TRIM_LIMIT degrees, a gain to
#: PARAM_LIMIT; a packet not complete within CMD_TIMEOUT_MS is dropped.
TELEMETRY = {"BAUD": 115200, "SYNC1": 0xA5, "SYNC2": 0x5A, "VERSION": 2, "FRAME_BYTES": 24, "EVERY": 4,
             "ANGLE_SCALE": 100, "CMD_STOP": ord("S"), "CMD_GO": ord("G"), "CMD_SYNC": 0xA5, "CMD_BYTES": 9,
             "CMD_WRITE": ord("W"), "CMD_READ": ord("R"), "CMD_CALIBRATE": ord("C"), "CMD_HOLD": ord("H"),
             "CMD_TIMEOUT_MS": 50, "PARAM_BYTES": 20, "NAME_BYTES": 8, "TRIM_LIMIT": 10.0, "PARAM_LIMIT": 1.0e6,
             "CAL_INDEX": 255, "HOLD_INDEX": 254}
#: Still: the gyro under STILL_RATE_DPS for STILL_MS in a row (a hand holding the robot shakes it by
#: a degree or two per second; swinging it through upright is tens); the calibration: CAL_SAMPLES
#: readings, one per period, none further than CAL_SPREAD_DPS from the first, kept in EEPROM at
#: CAL_ADDRESS as a record of CAL_BYTES, version CAL_VERSION; the LED blinks BLINK_CALIBRATE times
#: between tries while the robot is moved during its calibration.
FAILSAFE = {"WHO_AM_I_VALUE": 0x68, "STARTUP_MS": 90, "GRAVITY_MIN_PERCENT": 50, "GRAVITY_MAX_PERCENT": 150,
            "STARTUP_TRIES": 50, "I2C_TIMEOUT_US": 5000, "RETRY_MS": 200, "BLINK_ABSENT": 2, "BLINK_LOST": 3,
            "BLINK_PERIOD_MS": 2000, "BLINK_ON_MS": 150, "BLINK_STEP_MS": 400, "BLINK_CALIBRATE": 4,
            "STILL_RATE_DPS": 5, "STILL_MS": 100, "CAL_SAMPLES": 200, "CAL_SPREAD_DPS": 2, "CAL_ADDRESS": 0,
            "CAL_VERSION": 1, "CAL_BYTES": 13}
_IN_DPS = ("STILL_RATE_DPS", "CAL_SPREAD_DPS", "STILL_MS")
#: The 16-bit timers' clock-select bits by prescaler (ATmega32U4 datasheet, TCCRnB).
_CLOCK_SELECT = {1: ("0",), 8: ("1",), 64: ("1", "0"), 256: ("2",), 1024: ("2", "0")}
_PIN_NAMES = ("DIR1", "STEP1", "ENABLE1", "DIR2", "STEP2", "ENABLE2", "LED")
_TEMPLATE_DIR = "firmware_templates"


def template(name: str) -> str:
    """The text of one template of ``firmware_templates/`` (package data)."""
    return resources.files("coursekit.views").joinpath(_TEMPLATE_DIR, name).read_text(encoding="utf-8")


@dataclass(frozen=True)
class FirmwareSource:
    """A rendered sketch: ``files`` maps each file name to its text; ``sketch`` names the ``.ino``."""

    files: dict[str, str]
    sketch: str
    law: str
    constants: dict[str, str] = field(default_factory=dict)

    def write(self, directory: str | Path) -> Path:
        """Write the files into ``directory`` (created; name it like the sketch for the Arduino IDE)."""
        out = Path(directory)
        out.mkdir(parents=True, exist_ok=True)
        for name, text in self.files.items():
            (out / name).write_text(text, encoding="utf-8")
        return out


# ---------------------------------------------------------------------------- C++ literals
def _real(x: float) -> str:
    v = float(x)
    if not math.isfinite(v):
        raise ValueError(f"constant must be finite, got {v}")
    text = repr(v)
    return text if any(c in text for c in ".e") else text + ".0"


def _array(values: np.ndarray) -> str:
    a = np.asarray(values, dtype=float)
    if a.ndim == 1:
        return "{" + ", ".join(_real(v) for v in a) + "}"
    return "{" + ", ".join(_array(row) for row in a) + "}"


class _Constants:
    """``static const`` lines for control.cpp, each with the source or object it comes from."""

    def __init__(self) -> None:
        self.lines: list[str] = []
        self.values: dict[str, str] = {}

    def add(self, name: str, value: float | bool | int | np.ndarray, note: str, ctype: str = "real_t") -> None:
        if isinstance(value, (bool, np.bool_)):
            text, ctype = ("true" if value else "false"), "bool"
        elif isinstance(value, np.ndarray):
            text = _array(value)
            name += "".join(f"[{n}]" for n in value.shape)
        elif ctype in ("int32_t", "uint8_t"):
            text = str(int(value))
        else:
            text = _real(value)
        self.values[name] = text
        self.lines.append(f"static const {ctype} {name} = {text};  // {note}")

    def published(self, name: str, published: Published, value: float, ctype: str = "real_t") -> None:
        self.add(name, value, f"{published.where}: {published.quantity}", ctype)

    def text(self) -> str:
        return "\n".join(self.lines)


def _loop_constants(options: FirmwareOptions, c: _Constants) -> None:
    _prescaler, timer_hz, timer_max = src.APPENDIX_XI_TIMER.value
    keep, new = src.APPENDIX_XI_SPEED_FILTER.value
    c.add("CK_SPEED_STATUS", options.speed_status, "speedStatus at start-up (FirmwareOptions.speed_status)")
    c.add("CK_MOTOR1_TESTS_COMMAND", options.motor1_direction == "tspeed",
          "setSpeedMotor1 takes the direction from its command (FirmwareOptions.motor1_direction)")
    c.add("CK_ENGAGE_ANGLE", options.engage_angle, "deg, balancing starts below (FirmwareOptions.engage_angle)")
    c.add("CK_STOP_ANGLE", options.stop_angle, "deg, balancing stops beyond (FirmwareOptions.stop_angle)")
    c.published("CK_MAX_SPEED", src.APPENDIX_XI_SPEED_LIMIT, src.APPENDIX_XI_SPEED_LIMIT.value)
    c.published("CK_MAX_ACCEL", src.APPENDIX_XI_MAX_ACCEL, src.APPENDIX_XI_MAX_ACCEL.value)
    c.add("CK_TIMER_HZ", timer_hz, f"{src.APPENDIX_XI_TIMER.where}: the step timers' counting rate, Hz")
    c.add("CK_TIMER_MAX", timer_max, f"{src.APPENDIX_XI_TIMER.where}: the longest period", "int32_t")
    c.published("CK_PULSES_PER_UNIT", src.APPENDIX_XI_PULSES_PER_SPEED_UNIT,
                src.APPENDIX_XI_PULSES_PER_SPEED_UNIT.value)
    c.published("CK_GYRO_SCALE", src.APPENDIX_XI_GYRO_SCALE, src.APPENDIX_XI_GYRO_SCALE.value)
    c.add("CK_SPEED_FILTER_KEEP", keep, f"{src.APPENDIX_XI_SPEED_FILTER.where}: weight of the old speedFiltered")
    c.add("CK_SPEED_FILTER_NEW", new, f"{src.APPENDIX_XI_SPEED_FILTER.where}: weight of estimatedSpeed")
    c.add("CK_RAD_TO_DEG", 180.0 / math.pi, "RAD_TO_DEG")
    for part, value in zip(("INC", "DEC", "LIMIT"), src.APPENDIX_XI_STEER_RAMP.value):
        c.add(f"CK_STEER_RAMP_{part}", value, f"{src.APPENDIX_XI_STEER_RAMP.where}: giro", "float")


def _units_constants(units: Units, c: _Constants) -> None:
    c.add("CK_DEG_TO_RAD", math.pi / 180.0, "math.radians")
    c.add("CK_RAD_PER_PULSE", units.rad_per_pulse, f"Units(microstep={units.microstep}): wheel rad per STEP pulse")
    c.add("CK_RATE_PER_UNIT", units.rate_per_unit, "Units: wheel rad/s (model's convention) per speed unit")
    c.add("CK_WIRING_SIGN", units.wiring_sign, "Units.wiring_sign")


def _listing_constants(options: FirmwareOptions, c: _Constants) -> None:
    c.add("CK_TA_AS_PRINTED", options.ta_as_printed, "updatePID overwrites its period (FirmwareOptions)")
    c.published("CK_TA_PRINTED", src.APPENDIX_XIII_TA, src.APPENDIX_XIII_TA.value)
    c.published("CK_ANGLE_LIMIT", src.APPENDIX_XI_ANGLE_LIMIT, src.APPENDIX_XI_ANGLE_LIMIT.value)
    for prefix, gains in (("CK_SPEED", options.speed_gains), ("CK_STABILITY", options.stability_gains)):
        for part, value in zip(("KP", "KI", "KD"), gains):
            c.add(f"{prefix}_{part}", value, "FirmwareOptions: the gains as loaded")
    for ramp, name, published in (("CK_SPEED_RAMP", "velocidade", src.APPENDIX_XI_SPEED_RAMP),
                                  ("CK_ANGLE_RAMP", "angulo", src.APPENDIX_XI_ANGLE_RAMP)):
        for part, value in zip(("INC", "DEC", "LIMIT"), published.value):
            c.add(f"{ramp}_{part}", value, f"{published.where}: {name}", "float")


def _pid_constants(law: PIDLaw, c: _Constants) -> None:
    for name in ("kp", "ki", "kd", "tau", "reference"):
        c.add(f"CK_PID_{name.upper()}", getattr(law, name), f"PIDLaw.{name}")
    c.add("CK_PID_T", law.sample_time, "PIDLaw.sample_time, s")


def _state_feedback_constants(law: StateFeedbackLaw, c: _Constants) -> None:
    n, p = law.A.shape[0], law.C.shape[0]
    if n != 4:
        raise ValueError(f"law must have the four states (tilt, tilt rate, wheel angle, wheel rate), got {n}")
    if not 1 <= p <= 3:
        raise ValueError(f"law.C must have 1 to 3 rows (tilt, tilt rate, wheel angle), got {p}")
    c.lines += [f"#define CK_SF_N {n}", f"#define CK_SF_P {p}", "#define CK_SF_WHEEL_RATE 3"]
    for name, value in (("A", law.A), ("B", law.B), ("C", law.C), ("K", law.K), ("L", law.L),
                        ("REFERENCE", law.reference)):
        attribute = "reference" if name == "REFERENCE" else name
        c.add(f"CK_SF_{name}", np.asarray(value, dtype=float), f"StateFeedbackLaw.{attribute}")
    c.add("CK_SF_T", law.sample_time, "StateFeedbackLaw.sample_time, s")


def _cascade_constants(law: CascadeLaw, c: _Constants) -> None:
    _pid_constants(law.inner, c)
    for name in ("outer_kp", "outer_ki", "radius", "tilt_limit", "speed_filter", "speed_reference"):
        c.add(f"CK_{name.upper()}" if name.startswith("outer") else f"CK_OUTER_{name.upper()}",
              getattr(law, name), f"CascadeLaw.{name}")


def law_name(law: object) -> str:
    """What the firmware runs: ``"the listing's cascade"`` or the law's class name."""
    if law is None:
        return "the listing's cascade"
    if isinstance(law, (PIDLaw, StateFeedbackLaw, CascadeLaw)):
        return type(law).__name__
    raise ValueError(f"law must be None, a PIDLaw, a StateFeedbackLaw or a CascadeLaw, got {type(law).__name__}")


def _control(law: object, options: FirmwareOptions) -> tuple[str, _Constants]:
    c = _Constants()
    _loop_constants(options, c)
    if law is None:
        _listing_constants(options, c)
        return template("law_listing.cpp"), c
    if isinstance(law, PIDLaw):
        _units_constants(law.units, c)
        _pid_constants(law, c)
        return template("law_pid.cpp") + "\n" + template("law_pid_only.cpp"), c
    if isinstance(law, CascadeLaw):
        _units_constants(law.inner.units, c)
        _cascade_constants(law, c)
        return template("law_pid.cpp") + "\n" + template("law_cascade.cpp"), c
    assert isinstance(law, StateFeedbackLaw)
    _units_constants(law.units, c)
    _state_feedback_constants(law, c)
    return template("law_state_feedback.cpp"), c


def _board_constants(imu_offsets: bool, engage_angle: float) -> str:
    lines = []
    pins = src.APPENDIX_XI_PINOUT.value
    for name, pin in zip(_PIN_NAMES, pins):
        port, bit = pin[1], int(pin[2:])
        lines += [f"#define CK_{name}_PORT PORT{port}", f"#define CK_{name}_DDR DDR{port}",
                  f"#define CK_{name}_BIT {bit}"]
    lines.append(f"// {src.APPENDIX_XI_PINOUT.where}: {src.APPENDIX_XI_PINOUT.quantity}")
    reg = MPU6050_REGISTERS
    for key in ("ADDRESS", "PWR_MGMT_1", "GYRO_CONFIG", "ACCEL_CONFIG", "CONFIG", "ACCEL_XOUT_H", "DEVICE_RESET",
                "CLOCK_PLL_X", "WHO_AM_I"):
        lines.append(f"#define CK_MPU_{key} 0x{reg[key]:02X}")
    lines.append("// the fail-safe board file's choices (coursekit.views.firmware_source.FAILSAFE)")
    lines += [f"#define CK_FS_{k} {v}" for k, v in FAILSAFE.items() if not k.startswith("GRAVITY") and k not in _IN_DPS]
    lines += [f"#define CK_TM_{k} {v}" for k, v in TELEMETRY.items()]
    gyro_lsb = src.APPENDIX_XI_GYRO_SCALE.value                 # LSB per deg/s
    period_ms = src.APPENDIX_XI_SAMPLE_TIME.value / 1000
    lines += [f"#define CK_FS_STILL_LSB {round(FAILSAFE['STILL_RATE_DPS'] * gyro_lsb)}L"
              f"  // {FAILSAFE['STILL_RATE_DPS']} deg/s at {gyro_lsb:g} LSB per deg/s",
              f"#define CK_FS_CAL_SPREAD_LSB {round(FAILSAFE['CAL_SPREAD_DPS'] * gyro_lsb)}L"
              f"  // {FAILSAFE['CAL_SPREAD_DPS']} deg/s",
              f"#define CK_FS_STILL_READS {math.ceil(FAILSAFE['STILL_MS'] / period_ms)}"
              f"  // {FAILSAFE['STILL_MS']} ms of {period_ms:g} ms periods",
              f"#define CK_FS_ARM_ANGLE {_real(engage_angle)}  // deg: FirmwareOptions.engage_angle"]
    lsb = int(src.APPENDIX_XV_IMU_CONFIG.value[2])            # the accelerometer's LSB per g
    for bound in ("MIN", "MAX"):
        lines.append(f"#define CK_FS_GRAVITY_{bound}_LSB {lsb * FAILSAFE[f'GRAVITY_{bound}_PERCENT'] // 100}L"
                     f"  // {FAILSAFE[f'GRAVITY_{bound}_PERCENT']} % of 1 g ({src.APPENDIX_XV_IMU_CONFIG.where}: "
                     f"{lsb} LSB per g)")
    gyro_fs, accel_fs, _lsb, bandwidth = src.APPENDIX_XV_IMU_CONFIG.value
    lines += [f"// {src.APPENDIX_XV_IMU_CONFIG.where}: {src.APPENDIX_XV_IMU_CONFIG.quantity} = "
              f"{gyro_fs}, {accel_fs}, {_lsb}, {bandwidth}",
              f"#define CK_MPU_GYRO_FS_SEL ({_GYRO_FS_SEL[gyro_fs]} << 3)",
              f"#define CK_MPU_ACCEL_AFS_SEL ({_ACCEL_AFS_SEL[accel_fs]} << 3)",
              f"#define CK_MPU_DLPF_CFG {_DLPF_CFG[bandwidth]}",
              f"#define CK_MPU_RESET_MS {_MPU_RESET_MS}",
              f"#define CK_MPU_WRITE_OFFSETS {1 if imu_offsets else 0}",
              "#define CK_MPU_OFFSETS {" + ", ".join(str(int(v)) for v in src.APPENDIX_XI_IMU_OFFSETS.value) + "}"
              f"  // {src.APPENDIX_XI_IMU_OFFSETS.where}: {src.APPENDIX_XI_IMU_OFFSETS.quantity}",
              "#define CK_MPU_OFFSET_REGISTERS {" + ", ".join(f"0x{r:02X}" for r in reg["OFFSETS"]) + "}",
              f"#define CK_I2C_CLOCK {int(src.APPENDIX_XI_I2C_CLOCK.value)}UL"
              f"  // {src.APPENDIX_XI_I2C_CLOCK.where}: {src.APPENDIX_XI_I2C_CLOCK.quantity}"]
    prescaler, timer_hz, timer_max = src.APPENDIX_XI_TIMER.value
    clock_hz = src.TABLE5_CLOCK.value * 1e6
    if prescaler not in _CLOCK_SELECT or clock_hz / prescaler != timer_hz:
        raise ValueError(f"prescaler {prescaler} does not give the timers' {timer_hz} Hz from {clock_hz} Hz")
    for timer in ("1", "3"):
        bits = " | ".join(f"(1 << CS{timer}{b})" for b in _CLOCK_SELECT[prescaler])
        lines.append(f"#define CK_TIMER{timer}_CLOCK_SELECT ({bits})  // prescaler {prescaler}: {timer_hz:g} Hz")
    lines += [f"#define CK_TIMER_TOP {int(timer_max)}",
              f"#define CK_SAMPLE_TIME_US {int(src.APPENDIX_XI_SAMPLE_TIME.value)}UL"
              f"  // {src.APPENDIX_XI_SAMPLE_TIME.where}: {src.APPENDIX_XI_SAMPLE_TIME.quantity}",
              "#define CK_STEP_PULSE_US 1  // the A4988's STEP pulse, at least 1 us high"]
    return "\n".join(lines)


def render_firmware(law: object = None, options: FirmwareOptions | None = None, *, imu_offsets: bool = True,
                    sketch: str = "coursekit_balance") -> FirmwareSource:
    """The sketch that runs ``law`` (``None``: the listing's cascade) as the mirror does with ``options``.

    ``imu_offsets``: write the listing's calibration offsets to the MPU-6050 in
    ``setup()`` as the thesis's program does (they are its chip's; a new chip needs
    its own). ``sketch``: the ``.ino``'s name (the Arduino IDE wants the folder named alike).
    """
    options = FirmwareOptions() if options is None else options
    if not isinstance(options, FirmwareOptions):
        raise ValueError(f"options must be a FirmwareOptions, got {type(options).__name__}")
    if not isinstance(sketch, str) or not sketch.isidentifier():
        raise ValueError(f"sketch must be a C identifier (the .ino's name), got {sketch!r}")
    name = law_name(law)
    law_code, constants = _control(law, options)
    control = Template(template("control.cpp")).substitute(
        LAW_NAME=name, CONSTANTS=constants.text(), LAW_CODE=law_code,
        UNITS_CODE="" if law is None else template("units.cpp"))     # the listing needs no plant units
    files = {
        f"{sketch}.ino": Template(template("board.ino")).substitute(
            SKETCH=sketch, LAW_NAME=name, BOARD_CONSTANTS=_board_constants(imu_offsets, options.engage_angle)),
        "control.h": Template(template("control.h")).substitute(LAW_NAME=name),
        "control.cpp": control,
    }
    return FirmwareSource(files, sketch, name, dict(constants.values))

