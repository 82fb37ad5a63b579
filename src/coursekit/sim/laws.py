"""Balance laws: the course's controllers, run inside the thesis's program on the twin.

A balance law replaces the listing's cascade in ``loop()``
(:class:`~coursekit.sim.firmware.Firmware` ``law=``); everything around it stays
as printed (the complementary filter, the engage and stop angles, the ±300 speed
clamp, the ``MAX_ACCEL`` limit and the step timers). A law has ``reset()``
(called when balancing starts) and ``update(firmware, dt) -> controlOutput``
(speed units, as the stability PID's output).

Laws work in the plant's units. :class:`Units` converts: the tilt in radians
from ``currentAngle``, the tilt rate in rad/s from the gyro's ``gx / 131``, the
wheel angle relative to the chassis in radians from the step counters
(``steps1``, ``steps2``), the wheel rate in rad/s from the motors' limited
speeds, and a wheel-rate command back to speed units. ``wiring_sign`` is the
robot's (:class:`~coursekit.sim.twin.Hardware`): a positive speed unit turns the
wheels by ``wiring_sign * 25 * 2 pi / (200 m)`` rad/s in the model's convention.

* :class:`PIDLaw`: a PID with a filtered derivative on the tilt error, output the
  wheel rate (the thesis's structure), discretized with Tustin's rule;
* :class:`StateFeedbackLaw`: ``u = -K (x^ - x_ref)`` on the four-state model
  (tilt, tilt rate, wheel angle, wheel rate) with the wheel *acceleration* as
  input, integrated into a wheel-rate command, and a current-form steady-state
  estimator ``x^_k = x^-_k + L (y_k - C x^-_k)``, ``x^-_k = A x^_{k-1} + B u_{k-1}``
  on the measured tilt, tilt rate and wheel angle, started from the first
  measurement when balancing begins;
* :class:`CascadeLaw`: an outer PI on the ground speed that sets the tilt
  reference of an inner :class:`PIDLaw` (the firmware's structure, designed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from coursekit import validators
from coursekit.sources import cintra2021 as src

__all__ = ["CascadeLaw", "PIDLaw", "StateFeedbackLaw", "Units"]

_FULL_STEPS = float(src.EQ18_FULL_STEPS_PER_REV.value)
_PULSES_PER_UNIT = float(src.APPENDIX_XI_PULSES_PER_SPEED_UNIT.value)


@dataclass(frozen=True)
class Units:
    """Conversions between the firmware's variables and the plant's units for one micro-step mode and wiring."""

    microstep: int
    wiring_sign: int = -1

    def __post_init__(self) -> None:
        validators.integer("microstep", self.microstep, 1)
        validators.sign("wiring_sign", self.wiring_sign)

    @property
    def rad_per_pulse(self) -> float:
        return 2.0 * math.pi / (_FULL_STEPS * self.microstep)

    @property
    def rate_per_unit(self) -> float:
        """Wheel rate relative to the chassis, rad/s in the model's convention, per speed unit."""
        return self.wiring_sign * _PULSES_PER_UNIT * self.rad_per_pulse

    def tilt(self, fw: Any) -> float:
        return math.radians(fw.current_angle)

    def tilt_rate(self, fw: Any) -> float:
        return math.radians(fw.gyro_rate)

    def wheel_angle(self, fw: Any) -> float:
        return 0.5 * (fw.steps[0] + fw.steps[1]) * self.rad_per_pulse * self.wiring_sign

    def wheel_rate(self, fw: Any) -> float:
        return 0.5 * (fw.speed_motor[0] + fw.speed_motor[1]) * self.rate_per_unit

    def to_speed(self, wheel_rate: float) -> float:
        """A wheel-rate command, rad/s, in speed units."""
        return wheel_rate / self.rate_per_unit


def _finite(name: str, value: float) -> float:
    return validators.finite_number(name, value)


@dataclass
class PIDLaw:
    """``C(s) = kp + ki/s + kd s/(tau s + 1)`` on ``e = reference - tilt`` (rad), output the wheel rate (rad/s).

    Tustin's rule for the integral and for the filtered derivative at ``sample_time``.
    The gains are in the plant's units and keep their sign: on the robot a
    stabilizing PID with ``e = r - y`` has negative gains (the plant's high-frequency
    gain is negative), which the listing's ``dPID`` could not hold.
    """

    kp: float
    ki: float
    kd: float
    tau: float
    units: Units
    sample_time: float
    reference: float = 0.0
    _i: float = field(default=0.0, init=False)
    _d: float = field(default=0.0, init=False)
    _e: float = field(default=0.0, init=False)

    def __post_init__(self) -> None:
        for name in ("kp", "ki", "kd", "reference"):
            _finite(name, getattr(self, name))
        validators.positive("tau", self.tau)
        validators.positive("sample_time", self.sample_time)
        if not isinstance(self.units, Units):
            raise ValueError(f"units must be a Units, got {type(self.units).__name__}")

    def reset(self) -> None:
        self._i = self._d = self._e = 0.0

    def output(self, error: float) -> float:
        """One period of the discrete PID: the wheel-rate command, rad/s."""
        T, tau = self.sample_time, self.tau
        self._i += self.ki * T / 2.0 * (error + self._e)
        self._d = ((2.0 * tau - T) * self._d + 2.0 * self.kd * (error - self._e)) / (2.0 * tau + T)
        self._e = error
        return self.kp * error + self._i + self._d

    def update(self, fw: Any, dt: float) -> float:
        return self.units.to_speed(self.output(self.reference - self.units.tilt(fw)))


#: Significant digits a state-feedback law keeps of its matrices. A design's matrices come from
#: LAPACK (Riccati equations, matrix exponentials), whose last bits differ between processors;
#: a twin run with sensor noise and step quantization turns a one-ulp difference into a
#: different run, so the law keeps them to this many digits (far below any tolerance of the
#: design, far above the machines' differences) and the run is the same on every machine.
KEPT_DIGITS = 10


def _kept(a: Any) -> np.ndarray:
    """``a`` as floats rounded to :data:`KEPT_DIGITS` significant digits (non-finite ones unchanged)."""
    arr = np.asarray(a, dtype=float)
    flat = [float(f"{v:.{KEPT_DIGITS}g}") if math.isfinite(v) else v for v in arr.reshape(-1).tolist()]
    return np.array(flat, dtype=float).reshape(arr.shape)


def _dot(row: list[float], vec: list[float]) -> float:
    """``sum(row[j] * vec[j])`` from ``j = 0`` up, as the firmware's C loop adds them."""
    s = 0.0
    for a, b in zip(row, vec):
        s += a * b
    return s


@dataclass
class StateFeedbackLaw:
    """Discrete state feedback with a steady-state estimator, in the thesis's loop. See the module docstring.

    ``A``, ``B``: the four-state model sampled at ``sample_time`` (input: the wheel
    acceleration relative to the chassis, held over a period, which is what the
    twin's ramped wheel rate is). ``C``: rows for the measured tilt, tilt rate and
    wheel angle. ``K``: (4,) feedback gain. ``L``: (4, rows of C) estimator gain.
    ``reference``: a state to regulate to (e.g. a wheel angle, to come back to a place).
    ``speed_reference``: a wheel rate (rad/s, relative to the chassis) to drive at: the
    reference's wheel angle then moves at that rate and its wheel rate is that rate, so
    the robot is told to drive rather than to stand.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    K: np.ndarray
    L: np.ndarray
    units: Units
    sample_time: float
    reference: np.ndarray | None = None
    speed_reference: float = 0.0
    _x: np.ndarray = field(default_factory=lambda: np.zeros(4), init=False)
    _ref: np.ndarray = field(default_factory=lambda: np.zeros(4), init=False)
    _u: float = field(default=0.0, init=False)
    _w: float = field(default=0.0, init=False)
    _fresh: bool = field(default=True, init=False)

    def __post_init__(self) -> None:
        self.A = _kept(self.A)
        self.B = _kept(self.B).reshape(-1)
        self.C = np.atleast_2d(_kept(self.C))
        self.K = _kept(self.K).reshape(-1)
        self.L = _kept(self.L).reshape(self.A.shape[0], -1)
        n = self.A.shape[0]
        if self.A.shape != (n, n) or self.B.shape != (n,) or self.K.shape != (n,) or self.C.shape[1] != n \
                or self.L.shape != (n, self.C.shape[0]):
            raise ValueError(f"A, B, C, K, L must be (n, n), (n,), (p, n), (n,), (n, p); got {self.A.shape}, "
                             f"{self.B.shape}, {self.C.shape}, {self.K.shape}, {self.L.shape}")
        for name in ("A", "B", "C", "K", "L"):
            if not np.all(np.isfinite(getattr(self, name))):
                raise ValueError(f"{name} must be finite")
        validators.positive("sample_time", self.sample_time)
        validators.finite_number("speed_reference", self.speed_reference)
        self.reference = np.zeros(n) if self.reference is None else np.asarray(self.reference, dtype=float)
        self._x = np.zeros(n)
        self._ref = self.reference.copy()
        self._A, self._B, self._C = self.A.tolist(), self.B.tolist(), self.C.tolist()
        self._L, self._K = self.L.tolist(), self.K.tolist()

    def measure(self, fw: Any) -> np.ndarray:
        """``y``: the tilt, the tilt rate and the wheel angle, as many as ``C`` has rows (in that order)."""
        u = self.units
        return np.array([u.tilt(fw), u.tilt_rate(fw), u.wheel_angle(fw)][: self.C.shape[0]])

    def reset(self) -> None:
        """Start again; the first update takes the estimate from the measurements (no prior)."""
        self._x = np.zeros(self.A.shape[0])
        self._u = 0.0
        self._w = 0.0
        self._fresh = True
        self._ref = self.reference.copy()

    def update(self, fw: Any, dt: float) -> float:
        w_now = self.units.wheel_rate(fw)
        if self._fresh:
            y = self.measure(fw)
            self._x[: y.size] = y
            self._x[3] = self._w = w_now
            self._fresh = False
        self._u = (w_now - self._w) / self.sample_time     # the acceleration the motors realized
        self._w = w_now
        # The products are summed term by term in the firmware's order (law_state_feedback.cpp),
        # not by numpy's BLAS, whose order (and use of FMA) depends on the processor.
        x, A, B, C, L = self._x.tolist(), self._A, self._B, self._C, self._L
        prior = [_dot(A[i], x) + B[i] * self._u for i in range(len(x))]
        prior[3] = w_now                                   # the wheel rate is known exactly
        measured = self.measure(fw).tolist()
        innovation = [measured[r] - _dot(C[r], prior) for r in range(len(C))]
        x = [prior[i] + _dot(L[i], innovation) for i in range(len(x))]
        x[3] = w_now
        self._x = np.array(x)
        if self.speed_reference:
            self._ref[2] += self.speed_reference * self.sample_time
            self._ref[3] = self.speed_reference
        ref = self._ref.tolist()
        accel = -_dot(self._K, [xi - ri for xi, ri in zip(x, ref)])
        return self.units.to_speed(w_now + accel * self.sample_time)


@dataclass
class CascadeLaw:
    """The firmware's cascade, designed: an outer PI on the ground speed sets the inner PID's tilt reference.

    Ground speed of the axle, m/s: ``R (wheel rate + tilt rate)`` (the wheel turns
    relative to the chassis), low-passed with time constant ``speed_filter`` (s) so
    that the outer loop does not act on the tilt's fast transients (the listing
    filters its speed estimate too, ``0.99``/``0.01`` per period). ``outer_kp``,
    ``outer_ki``: rad of tilt per m/s (and per m); ``speed_reference``: m/s.
    ``tilt_limit``: rad, as the listing's ``angleLimit``.
    """

    inner: PIDLaw
    outer_kp: float
    outer_ki: float
    radius: float
    tilt_limit: float
    speed_filter: float
    speed_reference: float = 0.0
    _i: float = field(default=0.0, init=False)
    _v: float = field(default=0.0, init=False)

    def __post_init__(self) -> None:
        for name in ("outer_kp", "outer_ki", "speed_reference"):
            _finite(name, getattr(self, name))
        validators.positive("radius", self.radius)
        validators.positive("tilt_limit", self.tilt_limit)
        validators.positive("speed_filter", self.speed_filter)

    def reset(self) -> None:
        self._i = self._v = 0.0
        self.inner.reset()

    def update(self, fw: Any, dt: float) -> float:
        u = self.inner.units
        speed = self.radius * (u.wheel_rate(fw) + u.tilt_rate(fw))
        alpha = self.inner.sample_time / (self.speed_filter + self.inner.sample_time)
        self._v += alpha * (speed - self._v)
        error = self.speed_reference - self._v
        self._i += self.outer_ki * error * self.inner.sample_time
        self._i = min(max(self._i, -self.tilt_limit), self.tilt_limit)
        ref = min(max(self.outer_kp * error + self._i, -self.tilt_limit), self.tilt_limit)
        self.inner.reference = ref
        return self.inner.update(fw, dt)
