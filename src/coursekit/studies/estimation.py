"""Chapter 9: estimating the tilt (complementary filter, steady-state Kalman filter, observers).

* What the robot measures (:func:`imu_noise`): the standard deviations of the
  accelerometer's tilt and of the gyro's rate per sample, and the largest residual
  gyro bias, read from the twin's sensor model (:class:`coursekit.sim.imu.ImuModel`).
* The complementary filter as a split in frequency (:func:`firmware_alpha`,
  :func:`tau_from_alpha`, :func:`alpha_from_tau`, :func:`complementary_parts`):
  the firmware's update ``theta_k = alpha (theta_{k-1} + T w_k) + (1 - alpha) a_k`` is
  the backward-Euler image of ``F(s) = 1/(tau s + 1)`` on the accelerometer and
  ``tau/(tau s + 1)`` on the gyro's rate, with ``alpha = tau/(tau + T)``.
* The steady-state Kalman filter of the tilt with the gyro as input and the
  accelerometer as measurement (:func:`kalman_tilt`): the same update with
  ``alpha = 1 - L``, so a complementary filter whose ``tau`` the noise ratio sets.
* Observability and an observer by pole placement on the robot's four-state model
  (:func:`observability`, :func:`observer_design`).
* Parity interlacing (:func:`parity_interlacing`): whether a stable controller can
  stabilize a plant; :func:`scan_stable_controllers` and :func:`step_count_controller`
  demonstrate it on the tilt's transfer function.
* Closing the loop (:func:`closed_loop_noise`): the course's root-locus PID in the
  sampled loop at 5 ms on the linear plant, fed by each estimator, with the IMU's
  noise and bias.

Bad input raises :class:`ValueError` naming the parameter.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import control
import numpy as np

from coursekit.models.diskcache import disk_cached
from coursekit import validators
from coursekit.design import lqr
from coursekit.models import twip_statespace
from coursekit.sim.imu import ImuModel
from coursekit.sources import cintra2021 as src

__all__ = [
    "ESTIMATORS",
    "OBSERVER_POLES",
    "SAMPLE_TIME",
    "ClosedLoopNoise",
    "LoopTrace",
    "StepCountController",
    "ImuNoise",
    "KalmanTilt",
    "ParityCount",
    "alpha_from_tau",
    "closed_loop_noise",
    "complementary_parts",
    "firmware_alpha",
    "imu_noise",
    "kalman_tilt",
    "loop_trace",
    "constant_term_sign",
    "magnitudes",
    "observability",
    "observer_design",
    "parity_interlacing",
    "scan_stable_controllers",
    "step_count_controller",
    "tau_from_alpha",
]

#: The firmware's loop period, s (cintra2021 Section 5.4).
SAMPLE_TIME = float(src.SECTION_5_4_SAMPLE_TIME.value)
#: The observer's error poles, rad/s: a few times faster than the balancing loop's design pole
#: (about 13 rad/s), so that the estimate converges before the loop acts on it.
OBSERVER_POLES = (-30.0, -35.0, -40.0, -45.0)
#: The tilt estimators of the closed-loop comparison.
ESTIMATORS = ("accelerometer alone", "complementary (firmware)", "Kalman")


# ----------------------------------------------------------------------------- what the robot measures
@dataclass(frozen=True)
class ImuNoise:
    """Per-sample standard deviations of the accelerometer's tilt (rad) and the gyro's rate (rad/s),
    and the largest residual gyro bias after calibration (rad/s)."""

    tilt_sigma: float
    rate_sigma: float
    rate_bias_max: float

    @property
    def ratio(self) -> float:
        """``tilt_sigma / rate_sigma``, s: the continuous-time Kalman filter's time constant."""
        return self.tilt_sigma / self.rate_sigma


def imu_noise(period: float = SAMPLE_TIME) -> ImuNoise:
    """The twin's MPU-6050 noise, converted to the tilt and the rate (near the upright ``ay/az`` is the tilt)."""
    T = validators.sample_time(period)
    g = src.TABLE3_GRAVITY.value
    imu = ImuModel(height=0.0, period=T, g=g)
    accel_lsb_per_g = imu.accel_lsb * g
    gyro_deadzone = src.APPENDIX_XV_DEADZONES.value[1]
    return ImuNoise(imu.accel_sigma / accel_lsb_per_g, imu.gyro_sigma / imu.gyro_lsb,
                    gyro_deadzone / imu.gyro_lsb)


# ----------------------------------------------------------------------------- the complementary filter
def firmware_alpha(dt: float = SAMPLE_TIME) -> float:
    """The weight ``computeAngle`` gives the gyro's path at period ``dt``: ``1 - dt`` (Eq. (103))."""
    if not 0 < validators.finite_number("dt", dt) < 1:
        raise ValueError(f"dt must be between 0 and 1 s, got {dt!r}")
    return 1.0 - dt


def tau_from_alpha(alpha: float, period: float = SAMPLE_TIME) -> float:
    """``tau = alpha T / (1 - alpha)``, s: the time constant whose backward-Euler filter has weight ``alpha``."""
    a = validators.finite_number("alpha", alpha)
    if not 0 < a < 1:
        raise ValueError(f"alpha must be between 0 and 1, got {alpha!r}")
    T = validators.sample_time(period)
    return a * T / (1.0 - a)


def alpha_from_tau(tau: float, period: float = SAMPLE_TIME) -> float:
    """``alpha = tau / (tau + T)``."""
    t = validators.positive("tau", tau)
    T = validators.sample_time(period)
    return t / (t + T)


def complementary_parts(tau: float) -> tuple[control.TransferFunction, control.TransferFunction]:
    """``(F, 1 - F)`` with ``F(s) = 1/(tau s + 1)``: what the accelerometer's and the gyro's angle pass."""
    t = validators.positive("tau", tau)
    low = control.tf([1.0], [t, 1.0])
    high = control.tf([t, 0.0], [t, 1.0])
    return low, high


def magnitudes(tau: float, frequencies: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """``|F(jw)|`` and ``|1 - F(jw)|`` at ``frequencies`` (rad/s), by :func:`control.frequency_response`."""
    w = np.asarray(frequencies, dtype=float)
    if w.ndim != 1 or w.size == 0 or not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise ValueError("frequencies must be a non-empty sequence of positive rad/s")
    low, high = complementary_parts(tau)
    return (np.asarray(control.frequency_response(low, w).magnitude).ravel(),
            np.asarray(control.frequency_response(high, w).magnitude).ravel())


# ----------------------------------------------------------------------------- the Kalman filter of the tilt
@dataclass(frozen=True)
class KalmanTilt:
    """The steady-state Kalman filter of ``theta_k = theta_{k-1} + T w_k``, measured by ``a_k = theta_k``."""

    gain: float          # L (current form)
    prior_variance: float  # P, rad^2
    period: float
    design: lqr.EstimatorDesign

    @property
    def alpha(self) -> float:
        """The gyro path's weight, ``1 - L``: the update is the complementary filter's."""
        return 1.0 - self.gain

    @property
    def tau(self) -> float:
        """The equivalent complementary filter's time constant, s."""
        return tau_from_alpha(self.alpha, self.period)

    @property
    def crossover(self) -> float:
        """``1/tau``, rad/s."""
        return 1.0 / self.tau


def kalman_tilt(tilt_sigma: float | None = None, rate_sigma: float | None = None,
                period: float = SAMPLE_TIME) -> KalmanTilt:
    """The steady-state Kalman filter of the tilt (:func:`coursekit.design.lqr.kalman_gain`).

    Model: the tilt integrates the gyro's rate, ``theta' = w``, sampled with a hold;
    the gyro's noise enters as a per-sample disturbance ``T n_g`` (variance
    ``(T rate_sigma)^2``); the accelerometer's tilt is the measurement (variance
    ``tilt_sigma^2``). Defaults: :func:`imu_noise`.
    """
    T = validators.sample_time(period)
    noise = imu_noise(T)
    sa = noise.tilt_sigma if tilt_sigma is None else validators.positive("tilt_sigma", tilt_sigma)
    sg = noise.rate_sigma if rate_sigma is None else validators.positive("rate_sigma", rate_sigma)
    sys = control.ss([[0.0]], [[1.0]], [[1.0]], [[0.0]], states=["tilt"], inputs=["gyro_rate"],
                     outputs=["accelerometer_tilt"])
    design = lqr.kalman_gain(sys, [[(T * sg) ** 2]], [[sa**2]], T)
    return KalmanTilt(float(design.L[0, 0]), float(design.P[0, 0]), T, design)


# ----------------------------------------------------------------------------- observability, observer
def observability(outputs: str = "tilt") -> tuple[int, tuple[str, ...]]:
    """Rank of ``control.obsv`` of the four-state model with ``outputs``, and what the outputs cannot see."""
    sys = twip_statespace.state_space(outputs=validators.choice("outputs", outputs, twip_statespace.OUTPUTS))
    rank = int(np.linalg.matrix_rank(control.obsv(sys.A, sys.C)))
    return rank, lqr.unobservable_directions(sys)


@dataclass(frozen=True)
class ObserverDesign:
    L: np.ndarray               # states x outputs
    poles: np.ndarray           # eig(A - L C), sorted
    requested: tuple[float, ...]


def observer_design(poles: Sequence[float] = OBSERVER_POLES) -> ObserverDesign:
    """``L`` with ``eig(A - L C) = poles`` for the four-state model measured by the tilt and the step
    count, by duality: :func:`control.place` on ``(A', C')``."""
    sys = twip_statespace.state_space(outputs="tilt-and-wheel-angle")
    p = [validators.finite_number("poles", q) for q in poles]
    if len(p) != sys.nstates or any(q >= 0 for q in p):
        raise ValueError(f"poles must be {sys.nstates} negative numbers (rad/s), got {poles!r}")
    L = np.asarray(control.place(sys.A.T, sys.C.T, p)).T
    eig = np.sort(np.linalg.eigvals(sys.A - L @ sys.C).real)
    return ObserverDesign(L, eig, tuple(sorted(p)))


# ----------------------------------------------------------------------------- parity interlacing
@dataclass(frozen=True)
class ParityCount:
    """Youla's parity interlacing count on a SISO plant."""

    zeros: tuple[float, ...]          # real zeros with Re >= 0, ascending, math.inf for infinity
    poles_between: tuple[int, ...]    # real poles strictly between each consecutive pair
    real_rhp_poles: tuple[float, ...]

    @property
    def strongly_stabilizable(self) -> bool:
        """True when every count is even: some stable controller stabilizes the plant."""
        return all(n % 2 == 0 for n in self.poles_between)


def _real(values: np.ndarray, tol: float) -> list[float]:
    return sorted(float(v.real) for v in np.atleast_1d(values) if abs(v.imag) <= tol * max(1.0, abs(v)))


def parity_interlacing(plant: control.TransferFunction, tol: float = 1e-9) -> ParityCount:
    """Count the real poles between each pair of real zeros of ``plant`` in the closed right half-plane
    (infinity included when the plant is strictly proper), after cancelling common factors."""
    if not isinstance(plant, control.TransferFunction) or plant.ninputs != 1 or plant.noutputs != 1:
        raise ValueError("plant must be a SISO control.TransferFunction")
    G = control.minreal(plant, tol=1e-9, verbose=False)
    num, den = (np.trim_zeros(np.atleast_1d(np.squeeze(c)), "f") for c in (G.num[0][0], G.den[0][0]))
    zeros = [z for z in _real(np.roots(num), tol) if z >= -tol]
    zeros = [0.0 if abs(z) <= tol else z for z in zeros]
    if len(den) > len(num):
        zeros.append(math.inf)
    poles = [p for p in _real(np.roots(den), tol) if p > tol]
    between = tuple(sum(1 for p in poles if lo < p < hi) for lo, hi in zip(zeros, zeros[1:]))
    return ParityCount(tuple(zeros), between, tuple(poles))


def _stable(poles: np.ndarray) -> bool:
    return bool(np.all(np.real(poles) < 0))


@lru_cache(maxsize=4)
@disk_cached
def scan_stable_controllers(points: int = 9) -> dict[str, int]:
    """How many stable controllers of the tilt from the wheel rate stabilize it, counted on a grid.

    Families: ``k (s + z)/(s + p)`` (lead, lag, first-order lag; ``p > 0``, ``z`` of both signs)
    and the filtered PD ``kp + kd s/(tau s + 1)``, gains of both signs over four decades. Returns
    how many were tried and how many gave a closed loop with every pole in the left half-plane.
    """
    n = validators.integer("points", points, 3)
    G = twip_statespace.wheel_rate_transfer_function()
    gains = np.concatenate([-np.logspace(-1, 3, n), np.logspace(-1, 3, n)])
    corners = np.logspace(-1, 3, n)
    tried = stabilized = 0
    for k in gains:
        for z in np.concatenate([-corners, corners]):
            for p in corners:
                tried += 1
                stabilized += _stable(control.poles(control.feedback(control.tf([k, k * z], [1.0, p]) * G, 1)))
    for kp in gains:
        for kd in gains:
            for tau in (0.002, 0.01, 0.05):
                tried += 1
                C = control.tf([kd + kp * tau, kp], [tau, 1.0])
                stabilized += _stable(control.poles(control.feedback(C * G, 1)))
    return {"tried": tried, "stabilized": stabilized}


def constant_term_sign(controller_den_at_zero: float) -> float:
    """The sign of the closed loop's characteristic polynomial at ``s = 0`` for the tilt loop:
    ``chi(0) = d_G(0) d_C(0) = -a d_C(0)`` (the plant's zero at ``s = 0`` removes ``n_G n_C``)."""
    a = float(twip_statespace.state_space().A[1, 0])
    return math.copysign(1.0, -a * validators.finite_number("controller_den_at_zero", controller_den_at_zero))


@dataclass(frozen=True)
class StepCountController:
    """``v = C1(s) theta + k2 phi`` with ``C1 = (kp + m s)/(tau s + 1)``: one stable pole at ``-1/tau``,
    placed so that the closed loop's four poles are the requested ones."""

    kp: float
    m: float
    k2: float
    tau: float
    requested: tuple[complex, ...]
    closed_loop_poles: np.ndarray     # from the state-space interconnection, sorted

    @property
    def controller_pole(self) -> float:
        return -1.0 / self.tau

    @property
    def controller_stable(self) -> bool:
        return self.tau > 0

    @property
    def loop_stable(self) -> bool:
        return _stable(self.closed_loop_poles)


def step_count_controller(poles: Sequence[complex] = (-8 + 10.7j, -8 - 10.7j, -3.0, -20.0)) -> StepCountController:
    """The stable first-order controller from the tilt and the step count that places ``poles``.

    With the plant ``theta = -b' s/(s^2 - a) v`` (``b' = -b``), ``phi = v/s`` and positive feedback
    ``v = C1 theta + k2 phi``, the closed loop's polynomial is
    ``tau s^4 + (1 - b m - k2 tau) s^3 - (a tau + b kp + k2) s^2 + a (k2 tau - 1) s + a k2``; matching
    it to ``tau prod(s - p_i)`` gives ``tau`` from a quadratic (always one positive root), then ``k2``,
    ``kp`` and ``m`` (the chapter's derivation). The poles are then checked on the state-space loop.
    """
    p = [complex(q) for q in poles]
    if len(p) != 4 or any(q.real >= 0 for q in p):
        raise ValueError(f"poles must be four poles in the left half-plane, got {poles!r}")
    c = np.real(np.poly(p))
    if np.max(np.abs(np.imag(np.poly(p)))) > 1e-9 * np.max(np.abs(c)):
        raise ValueError("poles must be closed under conjugation")
    sys = twip_statespace.state_space(input_="wheel-rate", outputs="tilt-and-wheel-angle")
    a, b = float(sys.A[1, 0]), float(sys.B[0, 0])
    c3, c2, c1, c0 = c[1:]
    tau = (c1 + math.sqrt(c1 * c1 + 4.0 * a * c0)) / (2.0 * c0)
    k2 = c0 * tau / a
    kp = -(c2 * tau + a * tau + k2) / b
    m = (1.0 - k2 * tau - c3 * tau) / b
    # the loop in state space: plant (3 states) and controller (1 state, shared denominator)
    A, B, C = sys.A, sys.B, sys.C
    # (kp + m s)/(tau s + 1) = m/tau + (kp - m/tau)/(tau s + 1): v = xc + Dc y, tau xc' = -xc + Bc y
    Dc = np.array([[m / tau, k2]])
    Bc = np.array([[kp - m / tau, 0.0]])
    Acl = np.block([[A + B @ Dc @ C, B], [Bc @ C / tau, np.array([[-1.0 / tau]])]])
    cl = np.linalg.eigvals(Acl)
    cl = cl[np.lexsort((cl.imag, cl.real))]
    return StepCountController(float(kp), float(m), float(k2), float(tau), tuple(p), cl)


# ----------------------------------------------------------------------------- closing the loop
@dataclass(frozen=True)
class ClosedLoopNoise:
    """One estimator in the sampled PID loop, averaged over seeds (after the first ``settle`` seconds)."""

    estimator: str
    tilt_error_rms: float      # estimate - true tilt, rad
    tilt_rms: float            # true tilt, rad
    command_jitter_rms: float  # RMS change of the wheel-rate command per sample, rad/s
    balanced: bool


def _pid_state_space(period: float) -> control.StateSpace:
    from coursekit.studies import balancing

    pid = balancing.rootlocus_design()[0].pid
    return control.ss(pid.discrete(period))


@dataclass(frozen=True)
class LoopTrace:
    """One run of the sampled loop: time (s), true tilt and its estimate (rad), wheel-rate command (rad/s)."""

    estimator: str
    time: np.ndarray
    tilt: np.ndarray
    estimate: np.ndarray
    command: np.ndarray

    @property
    def balanced(self) -> bool:
        return bool(np.all(np.abs(self.tilt) < 1.0))


def loop_trace(estimator: str, seed: int = 0, duration: float = 6.0, release_deg: float = 3.0,
               period: float = SAMPLE_TIME) -> LoopTrace:
    """The root-locus PID (Tustin) on the estimator's tilt, the zero-order-hold plant, the IMU's noise and
    a gyro bias drawn uniformly within the calibration's dead zone (seeded)."""
    validators.choice("estimator", estimator, ESTIMATORS)
    validators.integer("seed", seed, 0)
    validators.positive("duration", duration)
    validators.finite_number("release_deg", release_deg)
    T = validators.sample_time(period)
    plant = twip_statespace.state_space(input_="wheel-rate")
    b = float(plant.B[0, 0])
    Pd = control.sample_system(plant, T, "zoh")
    Ad, Bd = Pd.A, Pd.B[:, 0]
    C = _pid_state_space(T)
    Ac, Bc, Cc, Dc = C.A, C.B[:, 0], C.C[0], float(C.D[0, 0])
    noise = imu_noise(T)
    rng = np.random.default_rng(seed)
    bias = float(rng.uniform(-1.0, 1.0)) * noise.rate_bias_max
    alpha = {"Kalman": kalman_tilt(period=T).alpha, "complementary (firmware)": firmware_alpha(T),
             "accelerometer alone": 0.0}[estimator]
    steps = int(round(duration / T))
    x = np.array([math.radians(release_deg), 0.0, 0.0])
    xc = np.zeros(Ac.shape[0])
    v = 0.0
    est = x[0] + noise.tilt_sigma * rng.standard_normal()     # setup(): the accelerometer's first angle
    out = np.full((steps, 3), np.nan)
    for k in range(steps):
        rate = x[1] + b * v + bias + noise.rate_sigma * rng.standard_normal()   # the gyro sees z + b v
        acc = x[0] + noise.tilt_sigma * rng.standard_normal()
        if k > 0:
            est = alpha * (est + T * rate) + (1.0 - alpha) * acc
        e = -est                                   # e = r - y with r = 0
        v = float(Cc @ xc + Dc * e)
        xc = Ac @ xc + Bc * e
        out[k] = (x[0], est, v)
        x = Ad @ x + Bd * v
        if abs(x[0]) > 1.0:
            break
    return LoopTrace(estimator, np.arange(steps) * T, out[:, 0], out[:, 1], out[:, 2])


def _metrics(trace: LoopTrace, settle: float) -> tuple[float, float, float, bool]:
    if not trace.balanced:
        return math.inf, math.inf, math.inf, False
    keep = trace.time >= settle
    err = (trace.estimate - trace.tilt)[keep]
    jitter = np.diff(trace.command)[keep[1:]]
    return (float(np.sqrt(np.mean(err**2))), float(np.sqrt(np.mean(trace.tilt[keep] ** 2))),
            float(np.sqrt(np.mean(jitter**2))), True)


@lru_cache(maxsize=8)
@disk_cached
def closed_loop_noise(seeds: int = 5, duration: float = 6.0, settle: float = 2.0, release_deg: float = 3.0,
                      period: float = SAMPLE_TIME) -> tuple[ClosedLoopNoise, ...]:
    """Each of :data:`ESTIMATORS` feeding the root-locus PID (chapter 10's redesign, Tustin at ``period``)
    in the loop with the zero-order-hold linear plant (wheel-rate input), from a release at
    ``release_deg``, with the IMU's white noise and a gyro bias drawn within the calibration's dead zone.
    RMS values over ``t >= settle``, averaged over ``seeds`` runs (root mean square over the seeds)."""
    n = validators.integer("seeds", seeds, 1)
    validators.positive("duration", duration)
    if not 0 <= validators.finite_number("settle", settle) < duration:
        raise ValueError(f"settle must be in [0, duration), got {settle!r}")
    validators.finite_number("release_deg", release_deg)
    T = validators.sample_time(period)
    out = []
    for name in ESTIMATORS:
        runs = [_metrics(loop_trace(name, k, duration, release_deg, T), settle) for k in range(n)]
        ok = all(r[3] for r in runs)
        agg = [float(np.sqrt(np.mean([r[i] ** 2 for r in runs]))) for i in range(3)]
        out.append(ClosedLoopNoise(name, agg[0], agg[1], agg[2], ok))
    return tuple(out)
