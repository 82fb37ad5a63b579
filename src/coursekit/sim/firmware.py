"""The robot's Arduino program (cintra2021 Apêndices XI-XVII), mirrored in Python routine by routine.

One class per class of the listing and one method per routine, with the
listing's names in the docstrings, so that a student can read them side by side:

* :class:`DPID` is ``dPID`` (Apêndices XII-XIII): the velocity-form PID whose
  ``updatePID`` overwrites the period it is given (``Ta = 1.0;``), computes the
  error as ``setpoint - input``, clamps its output, and whose setters refuse
  negative gains (they write 0 back through the pointer);
* :class:`Ramp` is ``ramp`` (Apêndices XVI-XVII), the set-point ramps;
* :class:`Firmware` is the main program (Apêndice XI): ``setup`` (the initial
  angle, the gains as loaded), ``loop`` (one control period: the angle, the
  finite-difference rate, the speed estimate and its filter, the start and stop
  angles, the cascade speed PID -> target angle -> stability PID -> motor speed),
  ``computeAngle`` (the complementary filter of Eq. (103) with ``dt``-dependent
  weights), ``setSpeedMotor1``/``setSpeedMotor2`` (the acceleration limit and the
  timer period) and ``serialData`` (the Bluetooth commands).

Every constant is read from :mod:`coursekit.sources.cintra2021` (its ``APPENDIX_*``
and ``EQ103_*`` names carry the label). Where the listing is ambiguous, does not
compile as printed, or probably does not do what its author meant, the choice
made here is a field of :class:`FirmwareOptions` (the chapter "The robot's
firmware, simulated" lists each as a claim); the defaults are the listing as
printed wherever it can run.

Arithmetic is Python's double precision, except in :class:`Ramp`; on the
ATmega32U4 ``float`` and ``double`` are both 32-bit. That changes the last digits
of a run but not its course, except where a comparison with a limit depends on
the last digit: the ramps' sums, which are therefore computed in 32 bits.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from coursekit import validators
from coursekit.sources import cintra2021 as src

__all__ = ["DPID", "Firmware", "FirmwareOptions", "Ramp", "step_rate", "timer_period"]

_SPEED_LIMIT = float(src.APPENDIX_XI_SPEED_LIMIT.value)     # MAX_SPEED, speedLimit
_MAX_ACCEL = float(src.APPENDIX_XI_MAX_ACCEL.value)         # MAX_ACCEL
_ANGLE_LIMIT = float(src.APPENDIX_XI_ANGLE_LIMIT.value)     # angleLimit
_PRESCALER, _TIMER_HZ, _TIMER_MAX = src.APPENDIX_XI_TIMER.value
_PULSES_PER_UNIT = float(src.APPENDIX_XI_PULSES_PER_SPEED_UNIT.value)
_GYRO_SCALE = float(src.APPENDIX_XI_GYRO_SCALE.value)
_KEEP, _NEW = src.APPENDIX_XI_SPEED_FILTER.value
_RAD_TO_DEG = 180.0 / math.pi                                # Arduino's RAD_TO_DEG
_LONG_MAX = 2**31 - 1


# ----------------------------------------------------------------------------- dPID
class DPID:
    """``dPID`` (Apêndices XII-XIII). ``ta_as_printed``: ``updatePID`` sets ``Ta = 1.0``."""

    __slots__ = ("kp", "ki", "kd", "out_min", "out_max", "uk", "uk1", "ek", "ek1", "ek2", "ta_as_printed")

    def __init__(self, kp: float, ki: float, kd: float, out_min: float, out_max: float,
                 ta_as_printed: bool = True) -> None:
        # dPID::dPID: the constructor takes the gains as given (no check of their sign).
        self.kp, self.ki, self.kd = float(kp), float(ki), float(kd)
        self.out_min, self.out_max = float(out_min), float(out_max)
        self.ta_as_printed = ta_as_printed
        self.reset_pid()

    def update_pid(self, setpoint: float, input_: float, ta: float) -> float:
        """``updatePID(setpoint, input, Ta)``: one step of the velocity-form PID."""
        if self.ta_as_printed:
            ta = 1.0                                   # Ta = 1.0;
        a = self.kp + self.ki * ta / 2.0 + self.kd / ta
        b = -self.kp + self.ki * ta / 2.0 - 2.0 * self.kd / ta
        c = self.kd / ta
        self.ek = setpoint - input_
        uk = self.uk1 + a * self.ek + b * self.ek1 + c * self.ek2
        uk = self.out_min if uk < self.out_min else (self.out_max if uk > self.out_max else uk)
        self.uk = uk
        self.ek2 = self.ek1
        self.ek1 = self.ek
        self.uk1 = uk
        return uk

    def reset_pid(self) -> None:
        """``resetPID()``: output and error history to zero."""
        self.uk = self.uk1 = 0.0
        self.ek = self.ek1 = self.ek2 = 0.0

    def set_pid(self, kp: float, ki: float, kd: float) -> tuple[float, float, float]:
        """``setPID(&Kp, &Ki, &Kd)``: a negative gain becomes 0; returns what is written back."""
        self.kp, self.ki, self.kd = max(float(kp), 0.0), max(float(ki), 0.0), max(float(kd), 0.0)
        return self.kp, self.ki, self.kd

    def set_p(self, kp: float) -> float:
        """``setP(&Kp)``."""
        self.kp = max(float(kp), 0.0)
        return self.kp

    def set_i(self, ki: float) -> float:
        """``setI(&Ki)``."""
        self.ki = max(float(ki), 0.0)
        return self.ki

    def set_d(self, kd: float) -> float:
        """``setD(&Kd)``."""
        self.kd = max(float(kd), 0.0)
        return self.kd

    def set_output_limits(self, out_min: float, out_max: float) -> None:
        """``SetOutputLimits(Min, Max)``: ignored unless ``Min < Max``."""
        if out_min >= out_max:
            return
        self.out_min, self.out_max = float(out_min), float(out_max)


# ----------------------------------------------------------------------------- ramp
class Ramp:
    """``ramp`` (Apêndices XVI-XVII): a set-point that moves by ``inc`` (or ``dec``) per call.

    Its arithmetic is 32-bit, as on the ATmega32U4: the sum of a hundred 0.05 steps is
    5.000001 in single precision, which stops the ramp at its limit of 5, while in double
    precision it is just below 5 and one more step would end at 5.05.
    """

    __slots__ = ("inc", "dec", "limit", "direction", "value")

    def __init__(self, inc: float, dec: float, limit: float) -> None:
        self.inc, self.dec, self.limit = np.float32(inc), np.float32(dec), np.float32(limit)
        self.direction = 0
        self.value = np.float32(0.0)

    def setpoint(self) -> float:
        """``setpoint()``: towards 0 by ``dec`` if the direction is 0, else towards ``±limit`` by ``inc``."""
        v = self.value
        if self.direction == 0:
            if v > self.dec:
                v -= self.dec
            elif v < -self.dec:
                v += self.dec
            else:
                v = np.float32(0.0)
        elif self.direction < 0:
            if v > -self.limit:
                v -= self.inc
        elif v < self.limit:
            v += self.inc
        self.value = v
        return float(v)

    def set_dir(self, direction: int) -> None:
        """``setDir(dir)``."""
        self.direction = int(direction)

    def set_inc(self, inc: float) -> None:
        """``setInc(inc)``."""
        self.inc = np.float32(inc)

    def set_dec(self, dec: float) -> None:
        """``setDec(dec)``."""
        self.dec = np.float32(dec)

    def set_limit(self, limit: float) -> None:
        """``setLimit(limit)``."""
        self.limit = np.float32(limit)


# ----------------------------------------------------------------------------- the step timers
def timer_period(speed: float, direction_speed: float) -> tuple[int, int]:
    """``(OCRnA, dir_Mn)`` that ``setSpeedMotorN`` writes for the limited ``speed``.

    ``direction_speed`` is what the listing tests to choose the branch: ``tspeed``
    (the command) in ``setSpeedMotor1``, ``speedMotor2`` (the limited speed) in
    ``setSpeedMotor2``. ``timer_period = 2000000.0 / (speed * 25.0)`` is a ``long``
    (truncated), clamped to 65535 from above only; a negative value (the branch's
    sign disagrees with the speed's) is written to the 16-bit register modulo 2^16.
    """
    if speed == 0:
        return int(_TIMER_MAX), 0
    if direction_speed > 0:
        value, direction = _TIMER_HZ / (speed * _PULSES_PER_UNIT), 1
    else:
        value, direction = _TIMER_HZ / (-speed * _PULSES_PER_UNIT), -1
    period = int(max(min(value, _LONG_MAX), -_LONG_MAX - 1))   # float -> long truncates
    if period > _TIMER_MAX:
        period = int(_TIMER_MAX)
    return period % 65536, direction


def step_rate(ocr: int, direction: int) -> float:
    """Signed STEP pulses per second: in CTC mode the timer fires every ``OCRnA + 1`` counts at 2 MHz."""
    if direction == 0:
        return 0.0
    return direction * _TIMER_HZ / (ocr + 1)


# ----------------------------------------------------------------------------- the main program
@dataclass(frozen=True)
class FirmwareOptions:
    """Choices where the listing is ambiguous or where a study changes it. Defaults: as printed.

    ``stability_gains``, ``speed_gains``: ``(Kp, Ki, Kd)`` as loaded at start-up. The
    listing initializes them (Apêndice XI) and then ``setup()`` calls
    ``readEEPROM()``, which replaces them by whatever was saved; the saved values
    are not published, so the initializers are the default.
    ``ta_as_printed``: ``updatePID`` overwrites its period with 1.0 (False: it uses ``dt``).
    ``motor1_direction``: what ``setSpeedMotor1`` tests for the direction, ``"tspeed"``
    as printed (the command) or ``"speedMotor1"`` as ``setSpeedMotor2`` does.
    ``speed_status``: the cascade's speed loop (``speedStatus``), on as printed.
    ``engage_angle``, ``stop_angle``: degrees (``abs(currentAngle) < 5``, ``> 40``).
    ``exact_timer``: a study's switch, not a reading of the listing (False: as printed). True
    replaces the integer timer period (truncated, at most 65535 counts) by the real-valued one,
    so that the step rate is exactly 25 pulses/s per speed unit, down to zero: what the loop
    would do without the timer's quantization (chapter 7's "The firmware's own limits").
    """

    stability_gains: tuple[float, float, float] = src.APPENDIX_XI_STABILITY_GAINS.value
    speed_gains: tuple[float, float, float] = src.APPENDIX_XI_SPEED_GAINS.value
    ta_as_printed: bool = True
    motor1_direction: str = "tspeed"
    speed_status: bool = True
    engage_angle: float = float(src.APPENDIX_XI_ENGAGE_ANGLE.value)
    stop_angle: float = float(src.APPENDIX_XI_STOP_ANGLE.value)
    exact_timer: bool = False

    def __post_init__(self) -> None:
        for name in ("stability_gains", "speed_gains"):
            gains = tuple(validators.finite_number(f"{name}[{i}]", g) for i, g in enumerate(getattr(self, name)))
            if len(gains) != 3:
                raise ValueError(f"{name} must be three gains (Kp, Ki, Kd), got {getattr(self, name)!r}")
            object.__setattr__(self, name, gains)
        for name in ("ta_as_printed", "speed_status", "exact_timer"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name} must be True or False, got {getattr(self, name)!r}")
        validators.choice("motor1_direction", self.motor1_direction, ("tspeed", "speedMotor1"))
        validators.positive("engage_angle", self.engage_angle)
        validators.positive("stop_angle", self.stop_angle)
        if self.stop_angle <= self.engage_angle:
            raise ValueError(f"stop_angle must exceed engage_angle ({self.engage_angle}), got {self.stop_angle}")

    def with_(self, **changes: object) -> FirmwareOptions:
        """A copy with some fields changed."""
        return replace(self, **changes)  # type: ignore[arg-type]


@dataclass
class Firmware:
    """The main program's state and routines (Apêndice XI). Drive it with :meth:`setup` and :meth:`loop`.

    ``law``: ``None`` runs the listing's cascade. A *balance law* (an object with
    ``reset()`` and ``update(firmware, dt) -> controlOutput``, see
    :mod:`coursekit.sim.laws`) replaces the cascade inside ``loop()`` while
    everything around it stays as printed: the angle estimate, the engage and stop
    angles, the speed clamp, the acceleration limit and the step timers. That is
    how the course's designs run "in the thesis's program".
    """

    options: FirmwareOptions = field(default_factory=FirmwareOptions)
    law: Any = None

    def __post_init__(self) -> None:
        o = self.options
        self.speed_pid = DPID(*o.speed_gains, -_ANGLE_LIMIT, _ANGLE_LIMIT, o.ta_as_printed)
        self.stability_pid = DPID(*o.stability_gains, -_SPEED_LIMIT, _SPEED_LIMIT, o.ta_as_printed)
        self.velocidade = Ramp(*src.APPENDIX_XI_SPEED_RAMP.value)
        self.giro = Ramp(*src.APPENDIX_XI_STEER_RAMP.value)
        self.angulo = Ramp(*src.APPENDIX_XI_ANGLE_RAMP.value)
        self.stability_status = True
        self.speed_status = o.speed_status
        self.balancing = False
        self.angle = self.previous_angle = self.current_angle = 0.0
        self.angular_velocity = self.target_angle = self.angle_offset = 0.0
        self.current_speed = self.estimated_speed = self.speed_filtered = 0.0
        self.speed_motor = [0.0, 0.0]
        self.ocr = [int(_TIMER_MAX), int(_TIMER_MAX)]
        self.dir = [0, 0]
        self.steps = [0, 0]
        self.control_output = self.steering = self.throttle = 0.0
        self.gyro_rate = 0.0
        self.gains = {"speed": list(o.speed_gains), "stability": list(o.stability_gains)}
        self.eeprom: tuple[tuple[float, ...], tuple[float, ...], float] | None = None

    # -- setup() ---------------------------------------------------------------------------------
    def setup(self, ay: int, az: int) -> None:
        """``setup()``: ``angle = imu.setInitialAngle()`` (``atan2(ay, az)``), then ``readEEPROM()``."""
        self.angle = math.atan2(ay, az) * _RAD_TO_DEG
        self.read_eeprom()

    def read_eeprom(self) -> None:
        """``readEEPROM()``: the gains and ``angleOffset`` saved by ``saveEEPROM()``, via ``setPID``.

        Before anything is saved in a run, the EEPROM is taken to hold
        :class:`FirmwareOptions`' gains and no offset (what it held on the robot is
        not published; erased, it would give NaN).
        """
        speed, stability, offset = self.eeprom or (self.options.speed_gains, self.options.stability_gains, 0.0)
        self.angle_offset = offset
        self.gains["speed"] = list(self.speed_pid.set_pid(*speed))
        self.gains["stability"] = list(self.stability_pid.set_pid(*stability))

    def save_eeprom(self) -> None:
        """``saveEEPROM()``: the six gains and ``angleOffset``."""
        self.eeprom = (tuple(self.gains["speed"]), tuple(self.gains["stability"]), self.angle_offset)

    # -- computeAngle(dt) -----------------------------------------------------------------------
    def compute_angle(self, ay: int, az: int, gx: int, dt: float) -> float:
        """``computeAngle(dt)``: the complementary filter with weights ``1 - dt`` and ``dt`` (Eq. (103))."""
        roll = math.atan2(ay, az) * _RAD_TO_DEG
        self.gyro_rate = gx / _GYRO_SCALE          # deg/s (kept for the course's balance laws)
        complement_gyro = 1.0 - dt
        complement_acc = dt
        self.angle = complement_gyro * (self.angle + gx / _GYRO_SCALE * dt) + complement_acc * roll
        return self.angle

    # -- loop() ---------------------------------------------------------------------------------
    def loop(self, ay: int, az: int, gx: int, dt: float) -> None:
        """``loop()``: one period, from the IMU reading to the two timer periods."""
        self.previous_angle = self.current_angle
        self.current_angle = self.compute_angle(ay, az, gx, dt) + self.angle_offset
        self.current_speed = (self.speed_motor[0] + self.speed_motor[1]) / 2.0
        self.angular_velocity = (self.current_angle - self.previous_angle) / dt
        self.estimated_speed = -self.current_speed + self.angular_velocity
        self.speed_filtered = _KEEP * self.speed_filtered + _NEW * self.estimated_speed
        if not self.balancing and abs(self.current_angle) < self.options.engage_angle and self.stability_status:
            self.balancing = True
            self.speed_pid.reset_pid()
            self.stability_pid.reset_pid()
            if self.law is not None:
                self.law.reset()
        if self.balancing and self.law is not None:
            self.control_output = self.law.update(self, dt)
        elif self.balancing:
            if self.speed_status:
                self.throttle = self.velocidade.setpoint()
                self.target_angle = self.speed_pid.update_pid(self.throttle, self.speed_filtered, dt)
            else:
                self.speed_pid.reset_pid()
                self.target_angle = self.angulo.setpoint()
            if self.stability_status:
                self.control_output = self.stability_pid.update_pid(self.target_angle, self.current_angle, dt)
            else:
                self.control_output = 0.0
                self.stability_pid.reset_pid()
        if self.balancing:
            self.steering = self.giro.setpoint()
            motor1 = min(max(self.control_output + self.steering, -_SPEED_LIMIT), _SPEED_LIMIT)
            motor2 = min(max(self.control_output - self.steering, -_SPEED_LIMIT), _SPEED_LIMIT)
            self.set_speed_motor(0, motor1)
            self.set_speed_motor(1, motor2)
        # As printed this block stands after loop()'s closing brace (it would not compile);
        # it is read as the end of loop(), as its comment and the variables it resets show.
        if abs(self.current_angle) > self.options.stop_angle or not self.stability_status:
            self.balancing = False
            self.target_angle = 0.0
            self.control_output = 0.0
            self.set_speed_motor(0, 0.0)
            self.set_speed_motor(1, 0.0)
            self.steps = [0, 0]
            self.throttle = 0.0
            self.steering = 0.0

    # -- setSpeedMotor1 / setSpeedMotor2 --------------------------------------------------------
    def set_speed_motor(self, motor: int, tspeed: float) -> None:
        """``setSpeedMotor1`` (``motor = 0``) or ``setSpeedMotor2`` (``1``): acceleration limit, then the timer."""
        speed = self.speed_motor[motor]
        if speed - tspeed > _MAX_ACCEL:
            speed -= _MAX_ACCEL
        elif speed - tspeed < -_MAX_ACCEL:
            speed += _MAX_ACCEL
        else:
            speed = tspeed
        self.speed_motor[motor] = speed
        tests_command = motor == 0 and self.options.motor1_direction == "tspeed"
        self.ocr[motor], self.dir[motor] = timer_period(speed, tspeed if tests_command else speed)
        if self.options.exact_timer:
            # the study's ideal timer: OCR + 1 = 2 MHz / (25 |speed|), not truncated, no longest period
            if speed == 0:
                self.ocr[motor], self.dir[motor] = int(_TIMER_MAX), 0
            else:
                self.ocr[motor] = _TIMER_HZ / (abs(speed) * _PULSES_PER_UNIT) - 1.0   # type: ignore[assignment]
                self.dir[motor] = 1 if speed > 0 else -1

    def timer_compare(self, motor: int, pulses: int = 1) -> None:
        """``ISR(TIMER1_COMPA_vect)`` / ``ISR(TIMER3_COMPA_vect)``, ``pulses`` times: unless the motor's
        direction is 0, one 1 µs STEP pulse and ``steps += dir`` per compare match."""
        if self.dir[motor] != 0:
            self.steps[motor] += self.dir[motor] * int(pulses)

    def step_rates(self) -> tuple[float, float]:
        """The two motors' signed STEP pulse rates, pulses/s, as the timer interrupts produce them."""
        return step_rate(self.ocr[0], self.dir[0]), step_rate(self.ocr[1], self.dir[1])

    # -- serialData() ---------------------------------------------------------------------------
    def serial_command(self, command: str) -> None:
        """``serialData()`` for one received character (the Bluetooth commands)."""
        d_skp, d_ski, d_skd, d_kp, d_ki, d_kd, d_off = src.APPENDIX_XI_SERIAL_STEPS.value
        sp_, st = self.gains["speed"], self.gains["stability"]
        gain_steps = {"I": (sp_, 0, d_skp, self.speed_pid.set_p), "J": (sp_, 1, d_ski, self.speed_pid.set_i),
                      "K": (sp_, 2, d_skd, self.speed_pid.set_d), "X": (st, 0, d_kp, self.stability_pid.set_p),
                      "Y": (st, 1, d_ki, self.stability_pid.set_i), "Z": (st, 2, d_kd, self.stability_pid.set_d)}
        if command.upper() in gain_steps and command not in "OoHETfbtlrSUR":
            gains, i, step, setter = gain_steps[command.upper()]
            gains[i] = setter(gains[i] + (step if command.isupper() else -step))
        elif command in ("O", "o"):
            self.angle_offset += d_off if command == "O" else -d_off
        elif command == "H":
            self.speed_status = not self.speed_status
        elif command == "E":
            self.stability_status = not self.stability_status
        elif command in ("T", "f", "b"):
            direction = {"T": 0, "f": 1, "b": -1}[command]
            self.velocidade.set_dir(direction)
            self.angulo.set_dir(direction)
        elif command in ("t", "l", "r"):
            self.giro.set_dir({"t": 0, "l": 1, "r": -1}[command])
        elif command == "S":
            self.save_eeprom()
        elif command == "U":
            self.read_eeprom()
        elif command != "R":
            raise ValueError(f"command must be one of serialData's characters, got {command!r}")
