"""Chapter 7: the firmware's own limits: saturation, integrator windup and anti-windup, quantization.

Saturation (*saturação*). The listing clamps the stability PID's output to ``±speedLimit``
(300 speed units), the motors' speeds to ``±MAX_SPEED`` (300) and their change per period to
``MAX_ACCEL`` (10). While the output is clamped, an integrator that keeps adding the error
*winds up*: it grows far beyond what the clamp lets out, and when the error turns, the output
stays saturated until the excess has been integrated away.

* :class:`PositionalPID` is the listing's ``dPID`` (the same gains per period, ``Ta = 1.0``, the
  same trapezoidal integral and difference derivative) written in *positional* form
  ``u = sat(Kp e + I + Kd (e - e_1))``, with an anti-windup choice: ``"none"`` (the integrator
  runs free), ``"clamp"`` (conditional integration: the period's increment is skipped when the
  output is saturated and the increment would push it further) or ``"back-calculation"``
  (``I += dI + k_t (u - v)``, with ``v`` the unclamped output and tracking gain ``k_t`` per period).
  The listing's velocity form stores the *clamped* output and adds increments to it, so its
  implied integrator (:func:`implied_integrator`) cannot wind up: it is back-calculation with
  ``k_t = 1``.
* :func:`windup_runs`: the twin released from 15° with the engage angle raised to 30° in 1/16 step
  (:data:`WINDUP_CASE`), run with the listing's ``dPID`` and with the positional PID in each
  anti-windup mode.
* :func:`plain_loop`: the same loop simulated independently of the twin: the linearized robot
  (python-control's zero-order-hold sampling of its transfer function, the wheel acceleration
  held over a period as the twin's ramped wheel rate is), the sensor as a first-order lag of the
  datasheet's gyro delay, the PID, the clamps and ``MAX_ACCEL`` written again in a few lines.

Quantization (*quantização*). :func:`quanta` lists the firmware's quanta (a micro-step of the
wheel per mode, the MPU-6050's LSBs as configured, the integer timer's slowest step rate);
:func:`limit_cycles` reruns the Fig. 43 release with the listing's integer timer and with an
exact one (:class:`~coursekit.sim.firmware.FirmwareOptions` ``exact_timer``), to show which
quantum sets the residual oscillation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np

from coursekit.models.diskcache import disk_cached
from coursekit import validators
from coursekit.sim.imu import DATASHEET
from coursekit.sim.twin import MICROSTEPS, Hardware, Scenario, TwinRun, corrected_params, run
from coursekit.sources import cintra2021 as src
from coursekit.studies import twin as st

__all__ = [
    "ANTI_WINDUP",
    "COMMAND_LIMIT",
    "TRACKING_GAIN",
    "WINDUP_CASE",
    "LimitCycle",
    "PlainRun",
    "PositionalPID",
    "WindupRun",
    "case_options",
    "exact_timer_release",
    "implied_integrator",
    "limit_cycles",
    "plain_loop",
    "quanta",
    "windup_run",
    "windup_runs",
]

COMMAND_LIMIT = float(src.APPENDIX_XI_SPEED_LIMIT.value)       # speedLimit, MAX_SPEED
MAX_ACCEL = float(src.APPENDIX_XI_MAX_ACCEL.value)
PULSES_PER_UNIT = float(src.APPENDIX_XI_PULSES_PER_SPEED_UNIT.value)
_PRESCALER, TIMER_HZ, TIMER_MAX = src.APPENDIX_XI_TIMER.value
_FULL_STEPS = float(src.EQ18_FULL_STEPS_PER_REV.value)
_GYRO_FS, _ACCEL_FS, ACCEL_LSB_PER_G, _DLPF = src.APPENDIX_XV_IMU_CONFIG.value
GYRO_LSB_PER_DPS = float(src.APPENDIX_XI_GYRO_SCALE.value)
PERIOD = src.APPENDIX_XI_SAMPLE_TIME.value * 1e-6
STOP_ANGLE = float(src.APPENDIX_XI_STOP_ANGLE.value)

#: The anti-windup choices of :class:`PositionalPID`.
ANTI_WINDUP = ("none", "clamp", "back-calculation")
#: The back-calculation's tracking gain, per period (half the excess is fed back each period).
TRACKING_GAIN = 0.5
#: The windup experiment: step mode, release tilt (deg), engage angle (deg), duration (s).
WINDUP_CASE = {"microstep": 16, "tilt": 15.0, "engage_angle": 30.0, "duration": 4.0}
#: A tilt within this many degrees of upright counts as recovered (:attr:`WindupRun.recovery_time`).
RECOVERED = 1.0


# ----------------------------------------------------------------------------- the positional PID
@dataclass
class PositionalPID:
    """The listing's ``dPID`` in positional form with an anti-windup choice. See the module docstring.

    A balance law (:mod:`coursekit.sim.laws`): ``update(firmware, dt)`` returns ``controlOutput``
    for the error ``reference - currentAngle`` (degrees), in speed units. ``kp``, ``ki``, ``kd``
    are per period, as the listing's gains act with ``Ta = 1.0``. ``integrator`` and ``output``
    record each period's ``I`` and clamped ``u``.
    """

    kp: float
    ki: float
    kd: float
    anti_windup: str = "none"
    limit: float = COMMAND_LIMIT
    tracking: float = TRACKING_GAIN
    reference: float = 0.0
    integrator: list[float] = field(default_factory=list, init=False)
    output: list[float] = field(default_factory=list, init=False)
    _i: float = field(default=0.0, init=False)
    _e: float = field(default=0.0, init=False)

    def __post_init__(self) -> None:
        for name in ("kp", "ki", "kd", "reference"):
            validators.finite_number(name, getattr(self, name))
        validators.choice("anti_windup", self.anti_windup, ANTI_WINDUP)
        validators.positive("limit", self.limit)
        validators.positive("tracking", self.tracking)
        if self.tracking > 1.0:
            raise ValueError(f"tracking must be at most 1 per period, got {self.tracking!r}")

    def reset(self) -> None:
        """``resetPID()``: the integrator and the last error to zero (the records are kept)."""
        self._i = self._e = 0.0

    def step(self, error: float) -> float:
        """One period: the clamped output for ``error`` (degrees)."""
        d_i = self.ki / 2.0 * (error + self._e)
        v = self.kp * error + self._i + d_i + self.kd * (error - self._e)
        u = min(max(v, -self.limit), self.limit)
        if self.anti_windup == "none":
            self._i += d_i
        elif self.anti_windup == "clamp":
            if u == v or (v > u and d_i < 0) or (v < u and d_i > 0):
                self._i += d_i
        else:
            self._i += d_i + self.tracking * (u - v)
        self._e = error
        self.integrator.append(self._i)
        self.output.append(u)
        return u

    def update(self, fw: Any, dt: float) -> float:
        return self.step(self.reference - fw.current_angle)


def implied_integrator(r: TwinRun, gains: tuple[float, float, float] | None = None) -> np.ndarray:
    """The integrator the listing's velocity-form ``dPID`` holds: ``u_k - Kp e_k - Kd (e_k - e_{k-1})``.

    ``e = targetAngle - currentAngle``, and ``e_{-1} = 0`` when balancing starts (``resetPID``);
    NaN while not balancing.
    """
    kp, _ki, kd = gains or r.options.stability_gains
    e = r.target - r.estimate
    out = np.full(len(e), math.nan)
    previous = 0.0
    for k in range(len(e)):
        if not r.balancing[k]:
            previous = 0.0
            continue
        out[k] = r.command[k] - kp * e[k] - kd * (e[k] - previous)
        previous = e[k]
    return out


# ----------------------------------------------------------------------------- the windup experiment
def recovery_time(t: np.ndarray, tilt: np.ndarray, fell: bool) -> float:
    """The first time after which ``tilt`` (deg) stays within :data:`RECOVERED` of upright; NaN if the
    run fell or ends outside it."""
    outside = np.nonzero(np.abs(tilt) >= RECOVERED)[0]
    if fell or (outside.size and outside[-1] == len(tilt) - 1):
        return math.nan
    return float(t[outside[-1] + 1]) if outside.size else 0.0


@dataclass(frozen=True)
class WindupRun:
    """One controller in :data:`WINDUP_CASE`: tilt (deg), integrator and command (speed units) per period."""

    name: str
    t: np.ndarray
    tilt: np.ndarray
    integrator: np.ndarray
    command: np.ndarray
    fell: bool
    balanced: bool

    @property
    def peak_integrator(self) -> float:
        return float(np.nanmax(np.abs(self.integrator)))

    @property
    def saturated_time(self) -> float:
        """How long the command sat on its clamp, s."""
        return float(np.sum(np.abs(self.command) >= COMMAND_LIMIT - 1e-9) * PERIOD)

    @property
    def recovery_time(self) -> float:
        """The first time after which the tilt stays within :data:`RECOVERED` of upright (NaN if never)."""
        return recovery_time(self.t, self.tilt, self.fell)


def case_options(engage_angle: float) -> Any:
    """The stability configuration (speed loop off) with the engage angle raised to ``engage_angle``."""
    return st.CONFIGS["stability"].with_(engage_angle=engage_angle)


@lru_cache(maxsize=16)
def windup_run(controller: str, microstep: int = WINDUP_CASE["microstep"], tilt: float = WINDUP_CASE["tilt"],
               engage_angle: float = WINDUP_CASE["engage_angle"],
               duration: float = WINDUP_CASE["duration"]) -> WindupRun:
    """The twin in the windup experiment with ``controller``: ``"listing"`` (the listing's ``dPID``) or an
    anti-windup choice of :class:`PositionalPID` with the listing's gains."""
    validators.choice("controller", controller, ("listing", *ANTI_WINDUP))
    opts = case_options(engage_angle)
    law = None if controller == "listing" else PositionalPID(*opts.stability_gains, anti_windup=controller)
    r = run(Scenario(duration, tilt, name=f"windup-{controller}"), Hardware(microstep=microstep), opts, law=law)
    if law is None:
        integ = implied_integrator(r)
    else:
        integ = np.full(len(r.t), math.nan)
        on = np.nonzero(r.balancing)[0]
        integ[on[: len(law.integrator)]] = law.integrator[: on.size]
    return WindupRun(controller, r.t, r.tilt, integ, r.command, r.fell, r.balanced)


@disk_cached
def windup_runs() -> dict[str, WindupRun]:
    """:func:`windup_run` for the listing's ``dPID`` and each anti-windup choice."""
    return {c: windup_run(c) for c in ("listing", *ANTI_WINDUP)}


# ----------------------------------------------------------------------------- the independent loop
@dataclass(frozen=True)
class PlainRun:
    """:func:`plain_loop`'s result: per period, tilt (deg), integrator and command (speed units)."""

    t: np.ndarray
    tilt: np.ndarray
    integrator: np.ndarray
    command: np.ndarray
    fell: bool

    @property
    def peak_integrator(self) -> float:
        return float(np.max(np.abs(self.integrator)))

    @property
    def recovery_time(self) -> float:
        """The first time after which the tilt stays within :data:`RECOVERED` of upright (NaN if never)."""
        return recovery_time(self.t, self.tilt, self.fell)

    def oscillation(self, last: float = 1.0) -> float:
        """Peak-to-peak tilt over the last ``last`` seconds, deg."""
        return float(np.ptp(self.tilt[self.t >= self.t[-1] - last]))


def _plain_rate(speed: float, timer: str) -> float:
    """STEP pulses/s for a motor speed: exactly 25 per unit, or through the integer 2 MHz timer."""
    if speed == 0.0:
        return 0.0
    if timer == "exact":
        return PULSES_PER_UNIT * speed
    counts = min(math.floor(TIMER_HZ / (PULSES_PER_UNIT * abs(speed))), TIMER_MAX)
    return math.copysign(TIMER_HZ / (counts + 1), speed)


def plain_loop(controller: str, microstep: int = WINDUP_CASE["microstep"], tilt: float = WINDUP_CASE["tilt"],
               duration: float = WINDUP_CASE["duration"], timer: str = "exact",
               gains: tuple[float, float, float] | None = None) -> PlainRun:
    """The windup experiment's loop without the twin: linear robot, lagged ideal sensor, same PID and limits.

    ``controller``: ``"listing"`` (velocity form on the clamped output) or an anti-windup choice.
    ``timer``: ``"exact"`` (25 pulses/s per speed unit) or ``"listing"`` (the integer timer).
    The run stops when the tilt passes the listing's 40° (the firmware stops balancing there).
    """
    import control

    validators.choice("controller", controller, ("listing", *ANTI_WINDUP))
    validators.choice("timer", timer, ("exact", "listing"))
    if isinstance(microstep, bool) or microstep not in MICROSTEPS:
        raise ValueError(f"microstep must be one of {MICROSTEPS}, got {microstep!r}")
    validators.finite_number("tilt", tilt)
    validators.positive("duration", duration)
    kp, ki, kd = gains or src.APPENDIX_XI_STABILITY_GAINS.value
    from coursekit.studies.balancing import plant

    g = plant()                                     # wheel rate -> tilt: b s / (s^2 - a)
    num, den = (np.asarray(x, dtype=float).ravel() for x in control.tfdata(g))
    a, b = -den[2] / den[0], num[-2] / den[0]
    # states (tilt, tilt rate), input the wheel acceleration relative to the chassis
    sys_d = control.sample_system(control.ss([[0.0, 1.0], [a, 0.0]], [[0.0], [b]], [[1.0, 0.0]], [[0.0]]),
                                  PERIOD, "zoh")
    A, B = np.asarray(sys_d.A), np.asarray(sys_d.B).ravel()
    lag = math.exp(-PERIOD / DATASHEET["gyro_delay"])
    rad_per_pulse = -2.0 * math.pi / (_FULL_STEPS * microstep)          # the robot's wiring sign, -1
    x = np.array([math.radians(tilt), 0.0])
    measured = tilt
    integ = e1 = e2 = u1 = speed = 0.0
    wheel_rate = 0.0
    rec: dict[str, list[float]] = {"t": [], "tilt": [], "i": [], "u": []}
    fell = False
    for k in range(int(round(duration / PERIOD))):
        e = -measured
        if controller == "listing":
            u = u1 + (kp + ki / 2 + kd) * e + (-kp + ki / 2 - 2 * kd) * e1 + kd * e2
            u = min(max(u, -COMMAND_LIMIT), COMMAND_LIMIT)
            integ = u - kp * e - kd * (e - e1)
        else:
            d_i = ki / 2 * (e + e1)
            v = kp * e + integ + d_i + kd * (e - e1)
            u = min(max(v, -COMMAND_LIMIT), COMMAND_LIMIT)
            if controller == "back-calculation":
                integ += d_i + TRACKING_GAIN * (u - v)
            elif controller == "none" or u == v or (v > u) == (d_i < 0):
                integ += d_i
        e2, e1, u1 = e1, e, u
        speed += min(max(u - speed, -MAX_ACCEL), MAX_ACCEL)
        new_rate = _plain_rate(speed, timer) * rad_per_pulse
        rec["t"].append(k * PERIOD)
        rec["tilt"].append(math.degrees(x[0]))
        rec["i"].append(integ)
        rec["u"].append(u)
        x = A @ x + B * ((new_rate - wheel_rate) / PERIOD)
        wheel_rate = new_rate
        measured = lag * measured + (1.0 - lag) * math.degrees(x[0])
        if abs(math.degrees(x[0])) > STOP_ANGLE:
            fell = True
            break
    arr = {k: np.asarray(v) for k, v in rec.items()}
    return PlainRun(arr["t"], arr["tilt"], arr["i"], arr["u"], fell)


# ----------------------------------------------------------------------------- quantization
def quanta(period: float = PERIOD) -> dict[str, Any]:
    """The firmware's quanta, and what each is in the loop's quantities.

    ``wheel_step_deg``, ``ground_step_mm``: one micro-step of the wheel, per mode; ``accel_lsb_tilt_deg``:
    the tilt of one accelerometer LSB of ``ay`` at upright (``atan2(1, 16384)``); ``gyro_lsb_dps``: one
    gyro LSB, °/s, and ``gyro_lsb_per_period_deg`` what the filter integrates of it in one period;
    ``timer_floor_rate``: the slowest step rate (the longest period, 65535 counts), pulses/s, and
    ``timer_floor_speed``: the same in speed units; ``speed_unit_wheel_deg_s``: one speed unit, °/s of
    wheel, per mode.
    """
    validators.positive("period", period)
    r = corrected_params().R
    floor_rate = TIMER_HZ / (TIMER_MAX + 1)
    return {
        "wheel_step_deg": {m: 360.0 / (_FULL_STEPS * m) for m in MICROSTEPS},
        "ground_step_mm": {m: 1e3 * r * 2.0 * math.pi / (_FULL_STEPS * m) for m in MICROSTEPS},
        "accel_lsb_g": 1.0 / ACCEL_LSB_PER_G,
        "accel_lsb_tilt_deg": math.degrees(math.atan2(1.0, ACCEL_LSB_PER_G)),
        "gyro_lsb_dps": 1.0 / GYRO_LSB_PER_DPS,
        "gyro_lsb_per_period_deg": period / GYRO_LSB_PER_DPS,
        "timer_floor_rate": floor_rate,
        "timer_floor_speed": floor_rate / PULSES_PER_UNIT,
        "speed_unit_wheel_deg_s": {m: PULSES_PER_UNIT * 360.0 / (_FULL_STEPS * m) for m in MICROSTEPS},
    }


@dataclass(frozen=True)
class LimitCycle:
    """The Fig. 43 release in one mode: the tilt's peak-to-peak over its last 2 s (deg) with each timer, and the
    share of its last second in which the step rate sat at the timer's slowest rate."""

    microstep: int
    oscillation: float
    oscillation_exact: float
    at_floor: float


@lru_cache(maxsize=8)
def exact_timer_release(microstep: int) -> TwinRun:
    """:func:`coursekit.studies.twin.release` with the exact timer (``exact_timer=True``)."""
    opts = st.CONFIGS["stability"].with_(exact_timer=True)
    return run(Scenario(6.0, src.FIG43_RELEASE_ANGLE.value, name="release"), Hardware(microstep=microstep), opts)


@disk_cached
def limit_cycles() -> list[LimitCycle]:
    """:class:`LimitCycle` per micro-step mode."""
    floor = TIMER_HZ / (TIMER_MAX + 1)
    out = []
    for m in MICROSTEPS:
        r = st.release(m)
        last = r.t >= r.t[-1] - 1.0
        at_floor = float(np.mean(np.isclose(np.abs(r.step_rate[last]), floor, rtol=1e-9)))
        out.append(LimitCycle(m, st.regulation(r).oscillation, st.regulation(exact_timer_release(m)).oscillation,
                              at_floor))
    return out
