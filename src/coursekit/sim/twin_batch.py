"""The digital twin for many gain sets at once: :func:`coursekit.sim.twin.run`, vectorised over a batch.

:func:`run_batch` runs one :class:`~coursekit.sim.twin.Scenario` on one
:class:`~coursekit.sim.twin.Hardware` for ``N`` gain sets of the firmware's
stability PID (and, optionally, of its speed PID), as ``N`` runs of
:func:`~coursekit.sim.twin.run` would, but with every per-member quantity an
array of shape ``(N,)`` and one pass of NumPy per tick. The semantics are those
of the scalar mirror, branch for branch: the start-up angle, the engage and stop
angles, the cascade (or the ``angulo`` ramp when the speed loop is off), the
ramps, the output clamps and ``setPID``'s refusal of negative gains, the
acceleration limit, ``timer_period``'s truncation, 65535 clamp and modulo-2^16
wrap (and ``motor1_direction``), the CTC rate ``2 MHz / (OCR + 1)``, the
Bluetooth commands, the push, the IMU's filter and 16-bit quantization.

**Noise.** Every run of :func:`~coursekit.sim.twin.run` with the same hardware
draws its IMU noise (and bias) from a generator seeded with ``hardware.seed``,
and the stream does not depend on the gains; so the batch draws that one stream
once and every member sees the same noise, exactly as its own ``run`` would.

**Falls.** A member whose tilt passes :data:`~coursekit.sim.twin.FALLEN` stops:
its body and IMU are frozen (the batch keeps its shape; its firmware keeps
running on the frozen reading, which changes nothing that is reported) and
nothing after that tick enters its results (``run``'s default; its
``continue_after_fall`` has no counterpart here).

The arithmetic is the scalar mirror's, operation for operation, so a member's
results equal its own ``run``'s exactly (the same functions are called where
NumPy's would round differently from :mod:`math`'s; see ``_atan2``, ``_sin``, ``_cos``).
Only the loads (torque, friction), evaluated after each tick and fed back into
nothing, use NumPy's ``sin`` and ``cos`` as :class:`~coursekit.sim.twin.TwinRun` does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from coursekit.sim.body import body_for
from coursekit.sim.firmware import FirmwareOptions
from coursekit.sim.imu import DATASHEET, ImuModel, specific_force
from coursekit.sim.twin import FALLEN, Hardware, Scenario, corrected_params
from coursekit.sources import cintra2021 as src

__all__ = ["BatchResult", "run_batch"]

# The firmware's constants, read as sim.firmware reads them.
_SPEED_LIMIT = float(src.APPENDIX_XI_SPEED_LIMIT.value)
_MAX_ACCEL = float(src.APPENDIX_XI_MAX_ACCEL.value)
_ANGLE_LIMIT = float(src.APPENDIX_XI_ANGLE_LIMIT.value)
_, _TIMER_HZ, _TIMER_MAX = src.APPENDIX_XI_TIMER.value
_PULSES_PER_UNIT = float(src.APPENDIX_XI_PULSES_PER_SPEED_UNIT.value)
_GYRO_SCALE = float(src.APPENDIX_XI_GYRO_SCALE.value)
_KEEP, _NEW = src.APPENDIX_XI_SPEED_FILTER.value
_RAD_TO_DEG = 180.0 / math.pi         # Arduino's RAD_TO_DEG, and twin.run's deg
_LONG_MAX = 2**31 - 1
_WRAP = 2**16
_INT16_MAX = 2**15 - 1


def _elementwise(f: Any, nin: int = 1) -> Any:
    """``f`` of :mod:`math` applied element by element (its rounding, not NumPy's)."""
    ufunc = np.frompyfunc(f, nin, 1)
    return lambda *args: ufunc(*args).astype(float)


def _numpy_rounds_as_math(numpy_f: Any, math_f: Any) -> bool:
    probe = np.random.default_rng(0).uniform(-1.6, 1.6, 4096)
    return bool(np.array_equal(numpy_f(probe), np.array([math_f(v) for v in probe.tolist()])))


# The mirror's loop amplifies a difference in the last bit into a different run within a
# few hundred ticks (the cascade especially), so the batch calls the same functions as the
# scalar mirror: math.atan2 always (NumPy's SIMD arctan2 rounds differently on AVX-512
# machines), NumPy's sin and cos where they round as math's do (checked on a probe), else math's.
_atan2 = _elementwise(math.atan2, 2)
_sin = np.sin if _numpy_rounds_as_math(np.sin, math.sin) else _elementwise(math.sin)
_cos = np.cos if _numpy_rounds_as_math(np.cos, math.cos) else _elementwise(math.cos)


@dataclass(frozen=True)
class BatchResult:
    """Per-member results of :func:`run_batch`: arrays over the batch, shape ``(N,)``, read-only.

    The definitions are :class:`~coursekit.sim.twin.TwinRun`'s, on the ticks ``run``
    records (the tick in which a member falls is the last one): ``fell``;
    ``fell_at``: end of the tick in which ``|tilt|`` passed ``FALLEN``, s (NaN if not);
    ``max_abs_tilt``, ``final_tilt``: ``max |tilt|`` and ``tilt[-1]``, deg (the true tilt
    at the start of each tick, as ``TwinRun.tilt``); ``final_position``: ``position[-1]``, m;
    ``peak_rpm``: ``max loads["rpm"]`` over the whole run; ``peak_torque_ratio``,
    ``peak_friction``, ``imu_saturated``, ``upright``, ``balanced``: ``TwinRun.torque_ratio``,
    ``.peak_friction``, ``.imu_saturated``, ``.upright``, ``.balanced``; ``ticks``: ticks
    recorded. ``t``: the ticks' start times ``(n,)``, s. ``tilt``: with ``record=True``, the
    tilt traces ``(N, n)``, deg, NaN after a fall.
    """

    fell: np.ndarray
    fell_at: np.ndarray
    max_abs_tilt: np.ndarray
    final_tilt: np.ndarray
    final_position: np.ndarray
    peak_rpm: np.ndarray
    peak_torque_ratio: np.ndarray
    peak_friction: np.ndarray
    imu_saturated: np.ndarray
    upright: np.ndarray
    balanced: np.ndarray
    ticks: np.ndarray
    t: np.ndarray
    tilt: np.ndarray | None = None

    def __post_init__(self) -> None:
        for value in vars(self).values():
            if isinstance(value, np.ndarray):
                value.setflags(write=False)

    @property
    def size(self) -> int:
        """Members in the batch."""
        return int(self.fell.size)


# ----------------------------------------------------------------------------- the firmware, batched
class _Pids:
    """``dPID`` for the batch (see :class:`coursekit.sim.firmware.DPID`)."""

    def __init__(self, gains: np.ndarray, out_min: float, out_max: float, ta_as_printed: bool, ta: float):
        self.out_min, self.out_max = out_min, out_max
        self.ta = 1.0 if ta_as_printed else ta             # Ta = 1.0;
        n = gains.shape[0]
        self.uk1, self.ek1, self.ek2 = np.zeros(n), np.zeros(n), np.zeros(n)
        self.set_pid(gains)                                # setup(): readEEPROM()

    def set_pid(self, gains: np.ndarray) -> None:
        """``setPID``: a negative gain becomes 0 (``max(gain, 0.0)``)."""
        g = np.where(0.0 > gains, 0.0, gains)
        self.kp, self.ki, self.kd = g[:, 0].copy(), g[:, 1].copy(), g[:, 2].copy()
        self.coefficients()

    def coefficients(self) -> None:
        kp, ki, kd, ta = self.kp, self.ki, self.kd, self.ta
        self.a = kp + ki * ta / 2.0 + kd / ta
        self.b = -kp + ki * ta / 2.0 - 2.0 * kd / ta
        self.c = kd / ta

    def update(self, setpoint: Any, input_: np.ndarray, mask: np.ndarray) -> np.ndarray:
        ek = setpoint - input_
        uk = self.uk1 + self.a * ek + self.b * self.ek1 + self.c * self.ek2
        uk = np.where(uk < self.out_min, self.out_min, np.where(uk > self.out_max, self.out_max, uk))
        self.ek2 = np.where(mask, self.ek1, self.ek2)
        self.ek1 = np.where(mask, ek, self.ek1)
        self.uk1 = np.where(mask, uk, self.uk1)
        return uk

    def reset(self, mask: np.ndarray) -> None:
        self.uk1 = np.where(mask, 0.0, self.uk1)
        self.ek1 = np.where(mask, 0.0, self.ek1)
        self.ek2 = np.where(mask, 0.0, self.ek2)

    def step_gain(self, i: int, step: float) -> None:
        name = ("kp", "ki", "kd")[i]
        x = getattr(self, name) + step
        setattr(self, name, np.where(0.0 > x, 0.0, x))     # setP/setI/setD: max(gain, 0.0)
        self.coefficients()


class _Ramps:
    """``ramp`` for the batch: one value per member, one direction for all (the commands are shared).

    In 32 bits, as :class:`coursekit.sim.firmware.Ramp` (the ATmega32U4's ``float``).
    """

    def __init__(self, inc: float, dec: float, limit: float, n: int):
        self.inc, self.dec, self.limit = np.float32(inc), np.float32(dec), np.float32(limit)
        self.direction = 0
        self.value = np.zeros(n, dtype=np.float32)

    def setpoint(self, mask: np.ndarray) -> np.ndarray:
        v, inc, dec, limit = self.value, self.inc, self.dec, self.limit
        if self.direction == 0:
            new = np.where(v > dec, v - dec, np.where(v < -dec, v + dec, np.float32(0.0)))
        elif self.direction < 0:
            new = np.where(v > -limit, v - inc, v)
        else:
            new = np.where(v < limit, v + inc, v)
        self.value = np.where(mask, new, v).astype(np.float32)
        return self.value.astype(float)


def _timer_period(speed: np.ndarray, direction_speed: Any) -> tuple[np.ndarray, np.ndarray]:
    """:func:`coursekit.sim.firmware.timer_period` on arrays."""
    stopped = speed == 0
    forward = direction_speed > 0
    safe = np.where(stopped, 1.0, speed)
    value = np.where(forward, _TIMER_HZ / (safe * _PULSES_PER_UNIT), _TIMER_HZ / (-safe * _PULSES_PER_UNIT))
    period = np.trunc(np.clip(value, -_LONG_MAX - 1, _LONG_MAX)).astype(np.int64)
    period = np.where(period > _TIMER_MAX, int(_TIMER_MAX), period) % _WRAP
    return (np.where(stopped, int(_TIMER_MAX), period),
            np.where(stopped, 0, np.where(forward, 1, -1)))


class _Firmware:
    """:class:`coursekit.sim.firmware.Firmware`'s ``loop`` and ``serialData`` for the batch."""

    def __init__(self, options: FirmwareOptions, stability: np.ndarray, speed: np.ndarray, dt: float):
        n = stability.shape[0]
        self.options, self.dt = options, dt
        self.speed_pid = _Pids(speed, -_ANGLE_LIMIT, _ANGLE_LIMIT, options.ta_as_printed, dt)
        self.stability_pid = _Pids(stability, -_SPEED_LIMIT, _SPEED_LIMIT, options.ta_as_printed, dt)
        self.velocidade = _Ramps(*src.APPENDIX_XI_SPEED_RAMP.value, n)
        self.giro = _Ramps(*src.APPENDIX_XI_STEER_RAMP.value, n)
        self.angulo = _Ramps(*src.APPENDIX_XI_ANGLE_RAMP.value, n)
        self.stability_status, self.speed_status = True, options.speed_status
        self.angle_offset, self.balancing, z = 0.0, np.zeros(n, dtype=bool), np.zeros(n)
        self.angle, self.current_angle, self.speed_filtered = z.copy(), z.copy(), z.copy()
        self.target_angle, self.control_output, self.throttle, self.steering = z.copy(), z.copy(), z.copy(), z.copy()
        self.speed_motor = [z.copy(), z.copy()]
        self.ocr = [np.full(n, int(_TIMER_MAX), dtype=np.int64), np.full(n, int(_TIMER_MAX), dtype=np.int64)]
        self.dir = [np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64)]
        self.motor1_tests_command = options.motor1_direction == "tspeed"
        # readEEPROM before any saveEEPROM: the gains as loaded, no offset (see Firmware.read_eeprom)
        self.eeprom: tuple[np.ndarray, np.ndarray, float] = (speed, stability, 0.0)

    def save_eeprom(self) -> None:
        """``saveEEPROM()``: the six gains (as the PIDs hold them) and ``angleOffset``."""
        gains = [np.column_stack([pid.kp, pid.ki, pid.kd]) for pid in (self.speed_pid, self.stability_pid)]
        self.eeprom = (gains[0], gains[1], self.angle_offset)

    def read_eeprom(self) -> None:
        """``readEEPROM()``: the saved gains through ``setPID`` (a negative gain becomes 0) and the offset."""
        speed, stability, self.angle_offset = self.eeprom
        for pid, gains in ((self.speed_pid, speed), (self.stability_pid, stability)):
            pid.set_pid(gains)

    def loop(self, ay: np.ndarray, az: np.ndarray, gx: np.ndarray) -> None:
        """``loop()``; see :meth:`coursekit.sim.firmware.Firmware.loop`."""
        dt, o = self.dt, self.options
        previous_angle = self.current_angle
        roll = _atan2(ay, az) * _RAD_TO_DEG                       # computeAngle(dt)
        self.angle = (1.0 - dt) * (self.angle + gx / _GYRO_SCALE * dt) + dt * roll
        self.current_angle = self.angle + self.angle_offset
        current_speed = (self.speed_motor[0] + self.speed_motor[1]) / 2.0
        angular_velocity = (self.current_angle - previous_angle) / dt
        estimated_speed = -current_speed + angular_velocity
        self.speed_filtered = _KEEP * self.speed_filtered + _NEW * estimated_speed
        abs_angle = np.abs(self.current_angle)
        if self.stability_status:
            engage = ~self.balancing & (abs_angle < o.engage_angle)
            if engage.any():
                self.balancing = self.balancing | engage
                self.speed_pid.reset(engage)
                self.stability_pid.reset(engage)
        b = self.balancing
        if b.any():
            if self.speed_status:
                self.throttle = np.where(b, self.velocidade.setpoint(b), self.throttle)
                target = self.speed_pid.update(self.throttle, self.speed_filtered, b)
            else:
                self.speed_pid.reset(b)
                target = self.angulo.setpoint(b)
            self.target_angle = np.where(b, target, self.target_angle)
            if self.stability_status:
                out = self.stability_pid.update(self.target_angle, self.current_angle, b)
            else:
                out = 0.0
                self.stability_pid.reset(b)
            self.control_output = np.where(b, out, self.control_output)
            self.steering = np.where(b, self.giro.setpoint(b), self.steering)
            motor1 = np.minimum(np.maximum(self.control_output + self.steering, -_SPEED_LIMIT), _SPEED_LIMIT)
            motor2 = np.minimum(np.maximum(self.control_output - self.steering, -_SPEED_LIMIT), _SPEED_LIMIT)
            self.set_speed_motor(0, motor1, b)
            self.set_speed_motor(1, motor2, b)
        stop = abs_angle > o.stop_angle
        if not self.stability_status:
            stop = np.ones_like(stop)
        if stop.any():
            self.balancing = self.balancing & ~stop
            self.target_angle = np.where(stop, 0.0, self.target_angle)
            self.control_output = np.where(stop, 0.0, self.control_output)
            self.set_speed_motor(0, 0.0, stop)
            self.set_speed_motor(1, 0.0, stop)
            self.throttle = np.where(stop, 0.0, self.throttle)
            self.steering = np.where(stop, 0.0, self.steering)

    def set_speed_motor(self, motor: int, tspeed: Any, mask: np.ndarray) -> None:
        """``setSpeedMotor1``/``setSpeedMotor2`` where ``mask``."""
        speed = self.speed_motor[motor]
        gap = speed - tspeed
        new = np.where(gap > _MAX_ACCEL, speed - _MAX_ACCEL, np.where(gap < -_MAX_ACCEL, speed + _MAX_ACCEL, tspeed))
        ocr, direction = _timer_period(new, tspeed if (motor == 0 and self.motor1_tests_command) else new)
        self.speed_motor[motor] = np.where(mask, new, speed)
        self.ocr[motor] = np.where(mask, ocr, self.ocr[motor])
        self.dir[motor] = np.where(mask, direction, self.dir[motor])

    def step_rates(self) -> tuple[np.ndarray, np.ndarray]:
        """:func:`coursekit.sim.firmware.step_rate` of both motors."""
        return tuple(np.where(d == 0, 0.0, d * _TIMER_HZ / (ocr + 1))    # type: ignore[return-value]
                     for ocr, d in zip(self.ocr, self.dir))

    def serial_command(self, command: str) -> None:
        """``serialData()``; see :meth:`coursekit.sim.firmware.Firmware.serial_command`."""
        d_skp, d_ski, d_skd, d_kp, d_ki, d_kd, d_off = src.APPENDIX_XI_SERIAL_STEPS.value
        gain_steps = {"I": (self.speed_pid, 0, d_skp), "J": (self.speed_pid, 1, d_ski),
                      "K": (self.speed_pid, 2, d_skd), "X": (self.stability_pid, 0, d_kp),
                      "Y": (self.stability_pid, 1, d_ki), "Z": (self.stability_pid, 2, d_kd)}
        if command.upper() in gain_steps and command not in "OoHETfbtlrSUR":
            pid, i, step = gain_steps[command.upper()]
            pid.step_gain(i, step if command.isupper() else -step)
        elif command in ("O", "o"):
            self.angle_offset += d_off if command == "O" else -d_off
        elif command == "H":
            self.speed_status = not self.speed_status
        elif command == "E":
            self.stability_status = not self.stability_status
        elif command in ("T", "f", "b"):
            direction = {"T": 0, "f": 1, "b": -1}[command]
            self.velocidade.direction = direction
            self.angulo.direction = direction
        elif command in ("t", "l", "r"):
            self.giro.direction = {"t": 0, "l": 1, "r": -1}[command]
        elif command == "S":
            self.save_eeprom()
        elif command == "U":
            self.read_eeprom()
        elif command != "R":
            raise ValueError(f"command must be one of serialData's characters, got {command!r}")


# ----------------------------------------------------------------------------- inputs
def _gain_sets(name: str, value: object, n: int | None) -> np.ndarray:
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be an array of gain sets (Kp, Ki, Kd), shape (N, 3): {exc}") from exc
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ValueError(f"{name} must have shape (N, 3), got {arr.shape}")
    if arr.shape[0] < 1:
        raise ValueError(f"{name} must hold at least one gain set (N >= 1)")
    if n is not None and arr.shape[0] != n:
        raise ValueError(f"{name} must have as many gain sets as stability_gains ({n}), got {arr.shape[0]}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got a NaN or infinite gain")
    return arr


# ----------------------------------------------------------------------------- the run
def run_batch(scenario: Scenario, hardware: Hardware, stability_gains: object, speed_gains: object = None,
              options: FirmwareOptions = FirmwareOptions(), record: bool = False) -> BatchResult:
    """Run ``scenario`` on ``hardware`` for each gain set; member ``i`` is ``twin.run`` with those gains.

    ``stability_gains``: ``(N, 3)`` ``(Kp, Ki, Kd)`` loaded into the stability PID
    (they replace ``options.stability_gains``); ``speed_gains``: ``(N, 3)`` for the
    speed PID, or ``None`` for ``options.speed_gains`` in every member. ``record``:
    keep the tilt traces. See the module docstring and :class:`BatchResult`.
    """
    for name, value, kind in (("scenario", scenario, Scenario), ("hardware", hardware, Hardware),
                              ("options", options, FirmwareOptions)):
        if not isinstance(value, kind):
            raise ValueError(f"{name} must be a {kind.__name__}, got {type(value).__name__}")
    if not isinstance(record, bool):
        raise ValueError(f"record must be True or False, got {record!r}")
    stability = _gain_sets("stability_gains", stability_gains, None)
    N = stability.shape[0]
    speed = (np.tile(np.asarray(options.speed_gains, dtype=float), (N, 1)) if speed_gains is None
             else _gain_sets("speed_gains", speed_gains, N))

    body = body_for(corrected_params())
    p = body.params
    T = hardware.loop_period
    n = int(round(scenario.duration / T))
    if n < 1:
        raise ValueError(f"scenario.duration must be at least one loop period ({T} s), got {scenario.duration}")
    imu = ImuModel(p.l if hardware.imu_height is None else hardware.imu_height, T, p.g,
                   hardware.noise, hardware.bias, hardware.seed)
    height, g, R = imu.height, p.g, p.R
    alpha_a, alpha_g = math.exp(-T / DATASHEET["accel_delay"]), math.exp(-T / DATASHEET["gyro_delay"])
    bias_ay, bias_az, bias_gx = imu.bias_lsb
    noise = None
    if hardware.noise:           # ImuModel's stream: the bias draw (if any), then 3 normals per read
        rng = np.random.default_rng(hardware.seed)
        if hardware.bias:
            rng.uniform(-1.0, 1.0, 3)
        noise = rng.standard_normal((n + 1, 3)) * np.array([imu.accel_sigma, imu.accel_sigma, imu.gyro_sigma])

    theta0, omega0 = math.radians(scenario.initial_tilt), math.radians(scenario.initial_rate)
    fy0, fz0 = specific_force(theta0, 0.0, 0.0, 0.0, height, g)    # twin's _static_reading
    imu.reset(fy0, fz0, 0.0)
    r0 = imu.read()                                                # consumed the first noise draw
    fw = _Firmware(options, stability, speed, T)
    fw.angle[:] = math.atan2(r0.ay, r0.az) * _RAD_TO_DEG           # setup(): setInitialAngle
    if scenario.angle_ramp is not None:
        fw.angulo.inc, fw.angulo.dec, fw.angulo.limit = scenario.angle_ramp

    theta, omega = np.full(N, theta0), np.full(N, omega0)
    fy, fz, rate = np.full(N, fy0), np.full(N, fz0), np.zeros(N)
    wheel_rate, phi = np.zeros(N), np.zeros(N)
    alive, fell, ticks, fell_at = np.ones(N, dtype=bool), np.zeros(N, dtype=bool), np.zeros(N, int), np.full(N, np.nan)
    max_abs_tilt, final_tilt, final_position = np.zeros(N), np.zeros(N), np.zeros(N)
    peak_rpm, peak_ratio, peak_friction = np.zeros(N), np.full(N, -np.inf), np.full(N, -np.inf)
    driven, ground_lost, saturated = np.zeros(N, dtype=bool), np.zeros(N, dtype=bool), np.zeros(N, dtype=bool)
    window_dev, window_lo, window_hi = np.full(N, -np.inf), np.full(N, np.inf), np.full(N, -np.inf)
    balancing_last = np.zeros(N, dtype=bool)
    t_all = np.arange(n) * T
    window_start = t_all[-1] - 1.0
    traces = np.full((N, n), np.nan) if record else None
    commands = list(scenario.commands)
    rpp = hardware.rad_per_pulse * hardware.wiring_sign
    push = scenario.push
    limit_int16 = (-_INT16_MAX - 1, _INT16_MAX)

    def accel(th: np.ndarray, w: np.ndarray, u: np.ndarray, force: float) -> np.ndarray:
        s, co = _sin(th), _cos(th)
        return (((body.cF0 + body.cF1 * co) * force - (body.cu0 + body.cu1 * co) * u
                 + (body.kw * w * w + body.kg) * s) / (body.d0 + body.d1 * co))

    with np.errstate(all="ignore"):
        for k in range(n):
            t = k * T
            while commands and commands[0][0] <= t + 1e-12:
                fw.serial_command(commands.pop(0)[1])
            # IMU read (getMotion): bias, noise, 16-bit quantization
            ay = fy * imu.accel_lsb + bias_ay
            az = fz * imu.accel_lsb + bias_az
            gx = rate * imu.gyro_lsb + bias_gx
            if noise is not None:
                ay, az, gx = ay + noise[k + 1, 0], az + noise[k + 1, 1], gx + noise[k + 1, 2]
            ay, az, gx = (np.clip(np.rint(v), *limit_int16) for v in (ay, az, gx))
            fw.loop(ay, az, gx)
            f1, f2 = fw.step_rates()
            new_rate = 0.5 * (f1 + f2) * rpp
            u = (new_rate - wheel_rate) / T
            force = push.mean_force(t, t + T) if push is not None else 0.0
            tilt_deg, rate_deg = theta * _RAD_TO_DEG, omega * _RAD_TO_DEG
            if traces is not None:
                traces[alive, k] = tilt_deg[alive]
            # the body: one RK4 step (Body.step)
            k1 = accel(theta, omega, u, force)
            k2 = accel(theta + 0.5 * T * omega, omega + 0.5 * T * k1, u, force)
            k3 = accel(theta + 0.5 * T * (omega + 0.5 * T * k1), omega + 0.5 * T * k2, u, force)
            k4 = accel(theta + T * (omega + 0.5 * T * k2), omega + T * k3, u, force)
            theta_new = theta + T * (omega + T * (k1 + k2 + k3) / 6.0)
            omega_new = omega + T * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0
            thpp = accel(theta_new, omega_new, u, force)
            phi_new = phi + 0.5 * (wheel_rate + new_rate) * T
            x_pp = R * (u + thpp)
            s, co = _sin(theta_new), _cos(theta_new)
            ax = x_pp + height * (thpp * co - omega_new * omega_new * s)       # specific_force
            az_ = -height * (thpp * s + omega_new * omega_new * co) + g
            sfy, sfz = -(ax * co - az_ * s), ax * s + az_ * co
            falls = alive & ((np.abs(theta_new) * _RAD_TO_DEG > FALLEN) | ~np.isfinite(theta_new))
            last = falls | (k == n - 1)
            # what TwinRun evaluates on this tick (its loads take the next tick's recorded tilt,
            # or this tick's on the last one)
            th_l = np.radians(np.where(last, tilt_deg, theta_new * _RAD_TO_DEG))
            w_l = np.radians(np.where(last, rate_deg, omega_new * _RAD_TO_DEG))
            torque, friction, normal = body.loads(th_l, w_l, u, np.full(N, force), thpp)
            rpm = np.abs(new_rate) * 60.0 / (2.0 * math.pi)
            ratio = np.abs(torque) / hardware.available_torque(rpm)
            mu = np.abs(friction) / np.maximum(normal, 1e-9)
            driving = alive & fw.balancing & (np.abs(tilt_deg) < options.stop_angle)
            driven |= driving
            peak_ratio = np.where(driving, np.maximum(peak_ratio, ratio), peak_ratio)
            peak_friction = np.where(driving, np.maximum(peak_friction, mu), peak_friction)
            ground_lost |= driving & (normal <= 0)
            saturated |= driving & ((np.abs(ay) >= _INT16_MAX) | (np.abs(az) >= _INT16_MAX)
                                    | (np.abs(gx) >= _INT16_MAX))
            peak_rpm = np.where(alive, np.maximum(peak_rpm, rpm), peak_rpm)
            max_abs_tilt = np.where(alive, np.maximum(max_abs_tilt, np.abs(tilt_deg)), max_abs_tilt)
            if t >= window_start:
                window_dev = np.where(alive, np.maximum(window_dev, np.abs(tilt_deg - fw.target_angle)), window_dev)
                window_lo = np.where(alive, np.minimum(window_lo, tilt_deg), window_lo)
                window_hi = np.where(alive, np.maximum(window_hi, tilt_deg), window_hi)
            ticks += alive
            final_tilt = np.where(alive, tilt_deg, final_tilt)
            final_position = np.where(alive, R * (phi_new + theta_new), final_position)
            balancing_last = np.where(alive, fw.balancing, balancing_last)
            # advance the live members (the IMU filter towards the new specific force)
            theta = np.where(alive, theta_new, theta)
            omega = np.where(alive, omega_new, omega)
            phi = np.where(alive, phi_new, phi)
            wheel_rate = np.where(alive, new_rate, wheel_rate)
            fy = np.where(alive, alpha_a * fy + (1.0 - alpha_a) * sfy, fy)
            fz = np.where(alive, alpha_a * fz + (1.0 - alpha_a) * sfz, fz)
            rate = np.where(alive, alpha_g * rate + (1.0 - alpha_g) * omega_new, rate)
            if falls.any():
                fell |= falls
                fell_at = np.where(falls, t + T, fell_at)
                alive = alive & ~falls
                if not alive.any():
                    break

    peak_ratio = np.where(driven, peak_ratio, 0.0)
    peak_friction = np.where(~driven, 0.0, np.where(ground_lost, np.inf, peak_friction))
    upright = ~fell & balancing_last & (window_dev < 1.0) & (window_hi - window_lo < 2.0)
    credible = ~(peak_ratio > 1.0) & ~(peak_friction > hardware.friction) & ~saturated
    return BatchResult(fell, fell_at, max_abs_tilt, final_tilt, final_position, peak_rpm, peak_ratio,
                       peak_friction, saturated, upright, upright & credible, ticks, t_all, traces)
