"""The studies behind chapter 6: the discrete PID on the identified plants.

Everything chapter 6 shows is computed here, by pure functions of the plant,
the gains and the sample time; the notebook only calls them and the tests
check them. The loop studied is the sampled-data loop of
:mod:`coursekit.simulate` (zero-order hold, the Section 5.4 difference
equation, exact between samples), with one extra choice:

``error_sign``
    ``+1``: the error is ``e = r - y`` (the package's convention, and what the
    firmware's ``updatePID`` computes); ``-1``: ``e = y - r``. The second is
    the same loop with every gain negated. The thesis's plant has a *negative*
    gain, and whether the hardware's sign conventions (IMU axis, motor
    direction pins) match the model's is not in the thesis, so both are
    studied where it matters.

What is here, in the order of the chapter:

* :func:`discrete_pid_study` / :func:`twip_thesis_loop`: one loop (response,
  closed-loop poles, step metrics), and :func:`continuous_loop` for the
  continuous design it came from;
* :func:`sample_time_study`, :func:`stability_limit` and
  :func:`small_sample_time_limit`: the sample-time study, the largest stable
  sample time (or the statement that none is stable) and the reason, read
  from the poles as ``T -> 0``;
* :class:`FirmwarePID`, :func:`firmware_loop_scale`, :func:`firmware_study`:
  the controller the firmware really runs (Apêndices XI-XIII);
* :func:`appendix_ix_loop`: the all-Tustin loop of Apêndice IX;
* :func:`thesis_design_unrounded`: the Section 5.3 design chain without
  rounding, to see where Eq. (102)'s last digits come from;
* :func:`propeller_rate_choice`, :func:`propeller_study`: the same study for
  teles2019's propeller pendulum;
* :func:`derivation_markdown` and the ``figure_*`` functions: what the
  notebook displays.

Metrics of an unstable loop are reported as ``inf`` (it never settles, its
overshoot and steady-state error are unbounded) rather than computed from a
diverging finite run.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import control
import numpy as np
import sympy as sp

from coursekit.design.discretization import THESIS_GAINS, THESIS_SAMPLE_TIME, derive_difference_equation
from coursekit.design.pid import pid_coefficients
from coursekit.validators import gain as validate_gain
from coursekit.validators import sample_time as validate_sample_time
from coursekit.views.tables import Markdown, Table
from coursekit.plants import PROPELLER, ROBOT
from coursekit.metrics import settling_time_peak_error, step_metrics
from coursekit.sim.loops import LoopResult, sampled_data_loop, tustin_pid
from coursekit.sim.poles import loop_poles, loop_poles_radius_over_sample_times, stable_intervals
from coursekit.sim.zoh import as_siso_state_space

__all__ = [
    "FIRMWARE",
    "PROPELLER_PID",
    "PROPELLER_REQUIREMENTS",
    "RULE_OF_THUMB_RATIO",
    "STUDY_SAMPLE_TIMES",
    "THESIS_PID",
    "TWIP_REQUIREMENTS",
    "AppendixIXLoop",
    "ContinuousLoop",
    "DiscreteLoopStudy",
    "FirmwareCase",
    "FirmwarePID",
    "LoopMetrics",
    "PropellerRateChoice",
    "Requirements",
    "SampleTimeStudy",
    "SmallSampleTimeLimit",
    "StabilityLimit",
    "ThesisDesign",
    "appendix_ix_loop",
    "continuous_loop",
    "continuous_poles_with_lag",
    "derivation_markdown",
    "discrete_pid_study",
    "firmware_loop_scale",
    "firmware_study",
    "propeller_rate_choice",
    "propeller_study",
    "radius_over_sample_times",
    "rule_of_thumb_sample_time",
    "sample_time_study",
    "settling_time_curve",
    "small_sample_time_limit",
    "stability_limit",
    "thesis_design_unrounded",
    "tustin_image",
    "twip_sample_time_study",
    "twip_thesis_loop",
]

#: cintra2021 Eqs. (86)-(88), ``(K_p, K_i, K_d)`` as printed.
THESIS_PID: tuple[float, float, float] = (THESIS_GAINS["kp"], THESIS_GAINS["ki"], THESIS_GAINS["kd"])
#: The sample times of the chapter's study, s (5 ms is the thesis's).
STUDY_SAMPLE_TIMES: tuple[float, ...] = (0.005, 0.010, 0.020, 0.050)
#: cintra2021 Section 5.4: "a sample time fifteen times shorter than the settling time".
RULE_OF_THUMB_RATIO = 15.0

_ERROR_SIGNS = (1, -1)


@dataclass(frozen=True)
class Requirements:
    """Step-response requirements: settling time (2 % band), overshoot and steady-state error.

    A bound is ``None`` when the source sets none. ``strict`` names the bounds the
    source states with a strict inequality ("below 40 %").
    """

    settling_time: float | None
    overshoot_pct: float | None
    steady_state_error_pct: float | None
    where: str
    strict: tuple[str, ...] = ()

    def met_by(self, m: LoopMetrics) -> dict[str, bool]:
        """Which bounds the metrics meet (only the bounds that are set)."""
        out: dict[str, bool] = {}
        for name, value in (("settling_time", m.settling_time), ("overshoot_pct", m.overshoot_pct),
                            ("steady_state_error_pct", abs(m.steady_state_error_pct))):
            bound = getattr(self, name)
            if bound is None:
                continue
            out[name] = bool(value < bound) if name in self.strict else bool(value <= bound)
        return out


#: cintra2021 Section 5.3: settling time up to 0.5 s, overshoot at most 10 %, steady-state error below 2 %.
TWIP_REQUIREMENTS = Requirements(0.5, 10.0, 2.0, "Section 5.3", strict=("steady_state_error_pct",))
#: teles2019 (Abstract; Section 4.3): overshoot below 40 %, settling time up to 4.0 s.
PROPELLER_REQUIREMENTS = Requirements(4.0, 40.0, None, "Abstract", strict=("overshoot_pct",))
#: teles2019 Section 3.6 (repeated in Section 4.3): ``(K_p, K_i, K_d)`` of the pole-placement PID.
PROPELLER_PID: tuple[float, float, float] = (0.591, 25.208, 2.521)


# --------------------------------------------------------------------------
# validation
# --------------------------------------------------------------------------
def _error_sign(value: object) -> int:
    if isinstance(value, bool) or value not in _ERROR_SIGNS:
        raise ValueError(f"error_sign must be +1 (e = r - y) or -1 (e = y - r), got {value!r}")
    return int(value)  # type: ignore[arg-type]


def _gains(gains: object, name: str = "gains") -> tuple[float, float, float]:
    try:
        arr = np.asarray(gains, dtype=float).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be three numbers (kp, ki, kd): {exc}") from exc
    if arr.size != 3:
        raise ValueError(f"{name} must be three numbers (kp, ki, kd), got {arr.size}")
    kp, ki, kd = (validate_gain(float(v), n) for v, n in zip(arr, ("kp", "ki", "kd")))
    return kp, ki, kd


def _signed(gains: tuple[float, float, float], error_sign: int) -> tuple[float, float, float]:
    return tuple(error_sign * g for g in gains)  # type: ignore[return-value]


def _sample_times(values: object, name: str = "sample_times") -> tuple[float, ...]:
    try:
        arr = np.asarray(values, dtype=float).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a sequence of sample times: {exc}") from exc
    if arr.size == 0:
        raise ValueError(f"{name} must not be empty")
    return tuple(validate_sample_time(float(v), name) for v in arr)


def _twip_version(version: object) -> str:
    if not isinstance(version, str) or version not in ROBOT.versions:
        raise ValueError(f"version must be one of {tuple(ROBOT.versions)}, got {version!r}")
    return version


@lru_cache(maxsize=None)
def _twip_plant(version: str) -> control.TransferFunction:
    """:func:`coursekit.lti.twip_plant`, cached (it derives the plant with SymPy each call)."""
    return ROBOT.transfer_function(version)


# --------------------------------------------------------------------------
# one loop
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class LoopMetrics:
    """Step metrics of a loop (definitions in :mod:`coursekit.metrics`), ``inf`` if it is unstable.

    ``steady_state_error_pct`` is ``100 (r - y_ss) / |r|`` with ``y_ss`` the mean
    over the last 5 % of the run.
    """

    overshoot_pct: float
    settling_time: float
    rise_time: float
    steady_state_error_pct: float
    stable: bool

    @classmethod
    def unstable(cls) -> LoopMetrics:
        return cls(math.inf, math.inf, math.inf, math.inf, False)

    @classmethod
    def from_response(cls, t: np.ndarray, y: np.ndarray, reference: float) -> LoopMetrics:
        m = step_metrics(t, y, reference)
        return cls(m.overshoot_pct, m.settling_time, m.rise_time,
                   100.0 * m.steady_state_error / abs(reference), True)


@dataclass(frozen=True)
class DiscreteLoopStudy:
    """One sampled-data loop: plant with a ZOH, the Section 5.4 discrete PID, sample time ``T``.

    ``gains`` are as given; the controller acts on ``error_sign * (r - y)``.
    ``poles``/``fixed``: every closed-loop pole and the mask of the ones a
    cancellation pins in place (see :class:`coursekit.simulate.LoopPoles`);
    ``radius``: the largest ``|z|`` of the others; ``stable``: ``radius < 1``.
    """

    label: str
    plant: control.TransferFunction
    gains: tuple[float, float, float]
    error_sign: int
    sample_time: float
    response: LoopResult
    poles: np.ndarray
    fixed: np.ndarray
    radius: float
    stable: bool
    metrics: LoopMetrics

    @property
    def coefficients(self) -> tuple[float, float, float]:
        """``(a, b, c)`` of the difference equation actually run (signed gains)."""
        return pid_coefficients(*_signed(self.gains, self.error_sign), self.sample_time)


def discrete_pid_study(
    plant: control.TransferFunction,
    gains: Sequence[float],
    sample_time: float,
    t_final: float,
    *,
    error_sign: int = 1,
    reference: float = 1.0,
    label: str = "",
) -> DiscreteLoopStudy:
    """Simulate and analyse one sampled-data loop (a unit step in the reference by default)."""
    g = _gains(gains)
    sign = _error_sign(error_sign)
    T = validate_sample_time(sample_time)
    signed = _signed(g, sign)
    lp = loop_poles(plant, signed, T)
    with np.errstate(over="ignore", invalid="ignore"):
        res = sampled_data_loop(plant, signed, T, t_final, reference=reference)
    radius = float(lp.radius[0])
    stable = radius < 1.0
    metrics = LoopMetrics.from_response(res.t, res.y, reference) if stable else LoopMetrics.unstable()
    return DiscreteLoopStudy(label, plant, g, sign, T, res, np.asarray(lp.poles), np.asarray(lp.fixed),
                             radius, stable, metrics)


def twip_thesis_loop(version: str = "published", sample_time: float = THESIS_SAMPLE_TIME,
                     t_final: float = 1.0, *, gains: Sequence[float] = THESIS_PID,
                     error_sign: int = 1) -> DiscreteLoopStudy:
    """The thesis's PID (Eqs. (86)-(88)) at ``sample_time`` on one version of the robot's plant."""
    v = _twip_version(version)
    return discrete_pid_study(_twip_plant(v), gains, sample_time, t_final, error_sign=error_sign, label=v)


@dataclass(frozen=True)
class ContinuousLoop:
    """The continuous loop ``C(s) = K_p + K_i/s + K_d s`` with unity feedback on ``error_sign (r - y)``.

    ``poles`` are the closed-loop poles with the origin's pole-zero cancellation
    removed when the plant has a zero at ``s = 0`` (the PID's integrator is
    then cancelled). ``closed_loop`` is ``y/r``.
    """

    label: str
    poles: np.ndarray
    stable: bool
    closed_loop: control.TransferFunction
    t: np.ndarray
    y: np.ndarray
    metrics: LoopMetrics


def _poly(tf: control.TransferFunction) -> tuple[np.ndarray, np.ndarray]:
    return (np.trim_zeros(np.asarray(tf.num[0][0], dtype=float), "f"),
            np.trim_zeros(np.asarray(tf.den[0][0], dtype=float), "f"))


def _continuous_char(plant: control.TransferFunction, gains: tuple[float, float, float],
                     sign: int) -> tuple[np.ndarray, np.ndarray, bool]:
    """Characteristic polynomial ``s den + sign (K_d s^2 + K_p s + K_i) num`` (or divided by s)."""
    num, den = _poly(control.tf(plant))
    kp, ki, kd = gains
    pid = np.array([kd, kp, ki]) * sign
    cancelled = bool(num.size and num[-1] == 0.0 and np.any(num != 0.0))
    if cancelled:
        num_r = num[:-1]
        char = np.polyadd(den, np.polymul(pid, num_r))
    else:
        char = np.polyadd(np.polymul([1.0, 0.0], den), np.polymul(pid, num))
    char = np.trim_zeros(char, "f")
    return char, np.polymul(pid, num), cancelled


def continuous_loop(plant: control.TransferFunction, gains: Sequence[float], t_final: float = 1.0, *,
                    error_sign: int = 1, n_points: int = 2001, label: str = "") -> ContinuousLoop:
    """Poles and unit-step response of the continuous design (what Eq. (89) is for the thesis)."""
    g = _gains(gains)
    sign = _error_sign(error_sign)
    tf_ = validate_sample_time(t_final, "t_final")
    if isinstance(n_points, bool) or not isinstance(n_points, int) or n_points < 2:
        raise ValueError(f"n_points must be an integer >= 2, got {n_points!r}")
    char, open_num, cancelled = _continuous_char(plant, g, sign)
    if char.size < 2:
        raise ValueError("gains: the closed loop has no poles (degenerate characteristic polynomial)")
    poles = np.roots(char)
    open_den = np.polymul([1.0, 0.0], _poly(control.tf(plant))[1])
    if cancelled:
        open_num = open_num[:-1]
        open_den = open_den[:-1]
    closed = control.tf(open_num, np.polyadd(open_den, open_num))
    stable = bool(np.all(poles.real < 0.0))
    t = np.linspace(0.0, tf_, n_points)
    with np.errstate(over="ignore", invalid="ignore"):
        y = np.asarray(control.step_response(closed, t).outputs, dtype=float).reshape(-1)
    metrics = LoopMetrics.from_response(t, y, 1.0) if stable else LoopMetrics.unstable()
    return ContinuousLoop(label, poles, stable, closed, t, y, metrics)


# --------------------------------------------------------------------------
# sample times
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class SmallSampleTimeLimit:
    """Where the sampled loop's poles go as ``T -> 0``.

    The ZOH loop has one pole more than the continuous one (the plant of order
    ``n`` plus the controller's two states, against ``n + 1``). As ``T -> 0``
    the others tend to ``e^{s_i T} -> 1`` from the side the continuous poles
    ``s_i`` are on, and the extra one tends to
    ``fast_pole = -error_sign * b_inf * K_d``, with ``b_inf = lim s G(s)``
    (zero for a relative degree of 2 or more). Hence the sampled loop is stable
    for small ``T`` exactly when the continuous loop is stable *and*
    ``|fast_pole| < 1``.
    """

    fast_pole: float
    high_frequency_gain: float
    continuous_poles: np.ndarray
    continuous_stable: bool
    stable_as_t_to_0: bool
    reason: str


def small_sample_time_limit(plant: control.TransferFunction, gains: Sequence[float], *,
                            error_sign: int = 1) -> SmallSampleTimeLimit:
    """The ``T -> 0`` limit of the sampled loop's poles, and the reason for (in)stability."""
    g = _gains(gains)
    sign = _error_sign(error_sign)
    as_siso_state_space(plant)  # validates: SISO, continuous, strictly proper
    num, den = _poly(control.tf(plant))
    b_inf = float(num[0] / den[0]) if den.size - num.size == 1 else 0.0
    fast = -sign * b_inf * g[2]
    char, _, _ = _continuous_char(plant, g, sign)
    poles = np.roots(char)
    cont_stable = bool(np.all(poles.real < 0.0))
    small_ok = cont_stable and abs(fast) < 1.0
    if not cont_stable:
        worst = float(np.max(poles.real))
        reason = (f"the continuous loop is itself unstable (a pole with real part {worst:.4g} rad/s); "
                  "the sampled loop's slow poles tend to exp(s T), so short sample times inherit it")
    elif abs(fast) >= 1.0:
        reason = (f"the continuous loop is stable, but the pole the sampling adds tends to z = {fast:.4f} "
                  "(= -sign * b_inf * K_d), outside the unit circle, so short sample times are unstable")
    else:
        reason = (f"the continuous loop is stable and the pole the sampling adds tends to z = {fast:.4f}, "
                  "inside the unit circle: short enough sample times are stable")
    return SmallSampleTimeLimit(fast, b_inf, poles, cont_stable, small_ok, reason)


@dataclass(frozen=True)
class StabilityLimit:
    """The stable sample times of one loop, scanned from ``t_min`` to ``t_max``.

    ``limit``: the largest sample time of the stable interval that starts at
    ``t_min`` (``None`` if the loop is unstable at ``t_min``, ``inf`` if the
    whole range is stable). ``stable_intervals``: every stable run, edges
    refined by bisection. ``grid``/``radius``: a logarithmic scan of the largest
    gain-dependent ``|z|``. ``small_t``: the ``T -> 0`` limit (the reason).
    """

    label: str
    limit: float | None
    stable_intervals: tuple[tuple[float, float], ...]
    t_min: float
    t_max: float
    grid: np.ndarray
    radius: np.ndarray
    small_t: SmallSampleTimeLimit

    @property
    def any_stable(self) -> bool:
        return bool(self.stable_intervals)

    @property
    def min_radius(self) -> float:
        return float(np.min(self.radius))

    @property
    def statement(self) -> str:
        lo, hi = _ms(self.t_min), _ms(self.t_max)
        if not self.stable_intervals:
            return f"unstable for every sample time from {lo} to {hi}"
        if self.limit is not None and math.isinf(self.limit):
            return f"stable for every sample time from {lo} to {hi}"
        parts = ", ".join(f"{_ms(a)} to {_ms(b)}" for a, b in self.stable_intervals)
        return f"stable only for sample times from {parts} (scanned {lo} to {hi})"


def _ms(t: float) -> str:
    if t < 1e-3:
        return f"{t * 1e6:.4g} µs"
    return f"{t * 1e3:.4g} ms"


def _poly_from_roots(roots: np.ndarray) -> np.ndarray:
    """Monic polynomial coefficients (highest power first) of each row of roots, shape (N, n+1)."""
    N, n = roots.shape
    coef = np.zeros((N, n + 1), dtype=complex)
    coef[:, 0] = 1.0
    for j in range(n):
        coef[:, 1:j + 2] = coef[:, 1:j + 2] - roots[:, j:j + 1] * coef[:, 0:j + 1]
    return coef


def radius_over_sample_times(plant: control.TransferFunction, gains: Sequence[float],
                             sample_times: Sequence[float] | np.ndarray, *, error_sign: int = 1,
                             cancel_tol: float = 1e-8) -> np.ndarray:
    """Largest gain-dependent ``|z|`` of the ZOH loop at many sample times at once.

    The same quantity as :func:`coursekit.simulate.loop_poles_radius_over_sample_times`
    (the tests check the two agree), computed in the plant's modal coordinates:
    with ``A = V diag(lam) V^-1`` the hold gives ``A_d = diag(e^{lam T})`` and
    ``B_d = diag((e^{lam T} - 1)/lam) V^-1 B`` for every ``T`` in one array
    operation. Plants whose ``A`` is defective or singular fall back to the
    matrix-exponential version.
    """
    g = _gains(gains)
    sign = _error_sign(error_sign)
    signed = _signed(g, sign)
    Ts = np.asarray(_sample_times(sample_times), dtype=float)
    A, B, C = as_siso_state_space(plant)
    lam, V = np.linalg.eig(A)
    n = lam.size
    gaps = [abs(lam[i] - lam[j]) for i in range(n) for j in range(i + 1, n)]
    if np.min(np.abs(lam)) < 1e-9 or (gaps and min(gaps) < 1e-6 * max(1.0, float(np.max(np.abs(lam))))) \
            or np.linalg.cond(V) > 1e8:
        return loop_poles_radius_over_sample_times(plant, signed, Ts)
    Vinv = np.linalg.inv(V)
    Bm = Vinv @ B.astype(complex)
    Cm = C.astype(complex) @ V
    E = np.exp(np.outer(Ts, lam))                      # (N, n): the eigenvalues of A_d
    Bd = (E - 1.0) / lam[None, :] * Bm[None, :]        # (N, n)
    den = _poly_from_roots(E)
    M = np.zeros((Ts.size, n, n), dtype=complex)
    M[:, np.arange(n), np.arange(n)] = E
    M -= Bd[:, :, None] * Cm[None, None, :]
    num = (_poly_from_roots(np.linalg.eigvals(M)) - den).real
    num[:, 0] = 0.0
    den = den.real
    return _radius_from_polynomials(num, den, Ts, signed, cancel_tol)


def _conv_rows(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Row-wise polynomial product of ``(N, a)`` and ``(N, b)`` coefficient arrays."""
    out = np.zeros((p.shape[0], p.shape[1] + q.shape[1] - 1))
    for k in range(p.shape[1]):
        out[:, k:k + q.shape[1]] += p[:, k:k + 1] * q
    return out


def _deflate_rows(p: np.ndarray, root: float) -> np.ndarray:
    """Row-wise synthetic division by ``(z - root)``, remainder dropped."""
    q = np.zeros((p.shape[0], p.shape[1] - 1))
    acc = np.zeros(p.shape[0])
    for k in range(p.shape[1] - 1):
        acc = p[:, k] + root * acc
        q[:, k] = acc
    return q


def _radius_from_polynomials(num: np.ndarray, den: np.ndarray, Ts: np.ndarray,
                             signed: tuple[float, float, float], cancel_tol: float) -> np.ndarray:
    """Largest gain-dependent |z| for each row's ZOH plant ``num/den`` (same rules as ``loop_poles``)."""
    N = Ts.size
    scale = np.max(np.abs(num), axis=1)
    scale[scale == 0.0] = 1.0
    at0 = np.abs(num[:, -1]) <= cancel_tol * scale
    at1 = np.abs(num.sum(axis=1)) <= cancel_tol * scale
    a, b, c = (np.array(x) for x in zip(*(pid_coefficients(*signed, float(T)) for T in Ts)))
    out = np.empty(N)
    for f0 in (False, True):
        for f1 in (False, True):
            rows = np.flatnonzero((at0 == f0) & (at1 == f1))
            if rows.size == 0:
                continue
            nump = num[rows]
            ctrl = np.array([1.0])
            for root, cancelled in ((0.0, f0), (1.0, f1)):
                if cancelled:
                    nump = _deflate_rows(nump, root)
                else:
                    ctrl = np.polymul(ctrl, [1.0, -root])
            abc = np.stack([a[rows], b[rows], c[rows]], axis=1)
            left = _conv_rows(np.broadcast_to(ctrl, (rows.size, ctrl.size)), den[rows])
            right = _conv_rows(abc, nump)
            width = max(left.shape[1], right.shape[1])
            char = np.zeros((rows.size, width))
            char[:, width - left.shape[1]:] += left
            char[:, width - right.shape[1]:] += right
            while char.shape[1] > 1 and np.all(char[:, 0] == 0.0):
                char = char[:, 1:]
            lead = char[:, 0]
            if np.any(lead == 0.0):
                raise ValueError("gains: the closed loop's leading coefficient vanishes")
            monic = char / lead[:, None]
            d = monic.shape[1] - 1
            comp = np.zeros((rows.size, d, d))
            comp[:, 0, :] = -monic[:, 1:]
            if d > 1:
                comp[:, np.arange(1, d), np.arange(d - 1)] = 1.0
            roots = np.linalg.eigvals(comp)
            mags = np.abs(roots)
            if not f1:
                own = np.abs(a[rows] + b[rows] + c[rows]) <= cancel_tol * np.maximum(
                    np.max(np.abs(abc), axis=1), 1e-300)
                if own.any():
                    nearest = np.argmin(np.abs(roots - 1.0), axis=1)
                    mags[np.flatnonzero(own), nearest[own]] = 0.0
            out[rows] = np.max(mags, axis=1)
    return out


def _stable_at(plant: control.TransferFunction, signed: tuple[float, float, float], T: float) -> bool:
    return bool(loop_poles(plant, signed, T).radius[0] < 1.0)


def stability_limit(plant: control.TransferFunction, gains: Sequence[float], *, error_sign: int = 1,
                    t_min: float = 1e-5, t_max: float = 0.1, n_grid: int = 2000, tol: float = 1e-9,
                    label: str = "") -> StabilityLimit:
    """The largest stable sample time (or that none is stable), with the reason from the poles.

    Scans ``n_grid`` logarithmically spaced sample times from ``t_min`` to
    ``t_max`` (:func:`radius_over_sample_times`) and refines every
    stable/unstable transition by bisection with
    :func:`coursekit.simulate.loop_poles` until the bracket is narrower than
    ``tol`` (relative). Same result as
    :func:`coursekit.simulate.max_stable_sample_time` on a linear grid, faster.
    """
    g = _gains(gains)
    sign = _error_sign(error_sign)
    lo = validate_sample_time(t_min, "t_min")
    hi = validate_sample_time(t_max, "t_max")
    if not lo < hi:
        raise ValueError(f"t_min must be less than t_max, got {lo} and {hi}")
    if isinstance(n_grid, bool) or not isinstance(n_grid, (int, np.integer)) or n_grid < 2:
        raise ValueError(f"n_grid must be an integer >= 2, got {n_grid!r}")
    signed = _signed(g, sign)
    grid = np.geomspace(lo, hi, int(n_grid))
    radius = radius_over_sample_times(plant, g, grid, error_sign=sign)
    stable = radius < 1.0

    def edge(a: float, b: float) -> float:
        sa = _stable_at(plant, signed, a)
        while b - a > tol * b:
            mid = 0.5 * (a + b)
            if _stable_at(plant, signed, mid) == sa:
                a = mid
            else:
                b = mid
        return a if sa else b

    intervals, limit = stable_intervals(grid, stable, edge)
    small = small_sample_time_limit(plant, g, error_sign=sign)
    return StabilityLimit(label, limit, tuple(intervals), lo, hi, grid, radius, small)


@dataclass(frozen=True)
class SampleTimeStudy:
    """One loop at several sample times, with its stability limit."""

    label: str
    loops: tuple[DiscreteLoopStudy, ...]
    limit: StabilityLimit

    @property
    def sample_times(self) -> tuple[float, ...]:
        return tuple(lp.sample_time for lp in self.loops)

    @property
    def radii(self) -> np.ndarray:
        return np.array([lp.radius for lp in self.loops])


def sample_time_study(plant: control.TransferFunction, gains: Sequence[float],
                      sample_times: Sequence[float] = STUDY_SAMPLE_TIMES, *, t_final: float = 1.0,
                      error_sign: int = 1, t_min: float = 1e-5, t_max: float = 0.1,
                      label: str = "") -> SampleTimeStudy:
    """:func:`discrete_pid_study` at each of ``sample_times``, plus :func:`stability_limit`."""
    times = _sample_times(sample_times)
    loops = tuple(discrete_pid_study(plant, gains, T, t_final, error_sign=error_sign, label=label)
                  for T in times)
    lim = stability_limit(plant, gains, error_sign=error_sign, t_min=t_min, t_max=t_max, label=label)
    return SampleTimeStudy(label, loops, lim)


def twip_sample_time_study(version: str = "published", sample_times: Sequence[float] = STUDY_SAMPLE_TIMES,
                           *, gains: Sequence[float] = THESIS_PID, error_sign: int = 1,
                           t_final: float = 1.0) -> SampleTimeStudy:
    """The thesis's PID on one version of the robot's plant at ``sample_times``."""
    v = _twip_version(version)
    return sample_time_study(_twip_plant(v), gains, sample_times, t_final=t_final, error_sign=error_sign,
                             label=v)


def continuous_poles_with_lag(plant: control.TransferFunction, gains: Sequence[float], lag: float, *,
                              error_sign: int = 1) -> np.ndarray:
    """Closed-loop poles of the continuous design with a first-order lag ``1/(lag s + 1)`` in the loop.

    Any real actuator, sensor filter or computation adds such a lag. The
    characteristic polynomial is ``(lag s + 1) s den + sign (K_d s^2 + K_p s + K_i) num``
    (divided by ``s`` when the plant's zero at the origin cancels the integrator).
    """
    g = _gains(gains)
    sign = _error_sign(error_sign)
    tau = validate_sample_time(lag, "lag")
    num, den = _poly(control.tf(plant))
    lagged = control.tf(num, np.polymul([tau, 1.0], den))
    char, _, _ = _continuous_char(lagged, g, sign)
    return np.roots(char)


def rule_of_thumb_sample_time(settling_time: float, ratio: float = RULE_OF_THUMB_RATIO) -> float:
    """cintra2021 Section 5.4's rule: a sample time ``ratio`` (15) times shorter than the settling time."""
    ts = validate_sample_time(settling_time, "settling_time")
    r = validate_sample_time(ratio, "ratio")
    return ts / r


# --------------------------------------------------------------------------
# the firmware
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class FirmwarePID:
    """The stability PID the firmware runs (cintra2021 Apêndices XI and XIII).

    ``dPID::updatePID`` receives the measured loop period but overwrites it
    (``Ta = 1.0;``) before computing ``a, b, c`` with the Section 5.4 formulas,
    so its coefficients are ``pid_coefficients(kp, ki, kd, 1.0)``. The gains are
    the initial values in Apêndice XI (``stabilityKp = 12``, ``Ki = 1``,
    ``Kd = 2``); ``setup()`` then calls ``readEEProm()``, which replaces them by
    whatever was last saved, so the gains of the experiments are not known.
    The loop period is 5000 µs (``sampleTime``); the output is limited to
    ``±300`` speed units (``speedLimit``, ``MAX_SPEED``) and its change to 10
    units per period (``MAX_ACCEL``); the error is ``setpoint - input`` in degrees.
    Balancing starts once ``abs(currentAngle) < 5`` (``engage_angle``, degrees);
    the set-point ramp ``ramp angulo(0.05, 0.1, 5.0)`` (Apêndices XI, XVII) moves
    the target angle by ``angle_ramp_step`` degrees per period up to ``angle_ramp_limit``.
    """

    kp: float = 12.0
    ki: float = 1.0
    kd: float = 2.0
    ta_used: float = 1.0
    loop_period: float = 5000e-6
    output_limit: float = 300.0
    max_change_per_period: float = 10.0
    engage_angle: float = 5.0
    angle_ramp_step: float = 0.05
    angle_ramp_limit: float = 5.0

    def __post_init__(self) -> None:
        for name in ("kp", "ki", "kd"):
            validate_gain(getattr(self, name), name)
        validate_sample_time(self.ta_used, "ta_used")
        validate_sample_time(self.loop_period, "loop_period")

    @property
    def angle_ramp_rate(self) -> float:
        """The set-point ramp's slope, degrees per second."""
        return self.angle_ramp_step / self.loop_period

    @property
    def coefficients(self) -> tuple[float, float, float]:
        """``(a, b, c)`` as ``updatePID`` computes them (with ``Ta = 1.0``)."""
        return pid_coefficients(self.kp, self.ki, self.kd, self.ta_used)

    def equivalent_gains(self, sample_time: float | None = None) -> tuple[float, float, float]:
        """The gains that give the same ``(a, b, c)`` in the Section 5.4 formulas at ``sample_time``.

        ``K_p = kp``, ``K_i = ki Ta / T``, ``K_d = kd T / Ta`` (firmware units:
        speed units per degree). Default ``T``: the loop period.
        """
        T = self.loop_period if sample_time is None else validate_sample_time(sample_time)
        return self.kp, self.ki * self.ta_used / T, self.kd * T / self.ta_used


FIRMWARE = FirmwarePID()
_MICROSTEPS = (1, 2, 4, 8, 16)
#: Apêndice XI: the step timer runs at 2 MHz and its period is 2e6 / (25 speed), so one
#: speed unit is 25 STEP pulses per second.
FIRMWARE_PULSES_PER_SPEED_UNIT = 25.0
#: cintra2021 Eq. (18): 200 full steps per revolution.
FULL_STEPS_PER_REV = 200.0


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
                   firmware: FirmwarePID = FIRMWARE) -> tuple[FirmwareCase, ...]:
    """Whether the firmware's controller stabilizes each plant version, for each scale and error sign."""
    if not isinstance(firmware, FirmwarePID):
        raise ValueError(f"firmware must be a FirmwarePID, got {type(firmware).__name__}")
    vs = [_twip_version(v) for v in versions]
    ms = list(microsteps)
    signs = [_error_sign(s) for s in error_signs]
    if not vs or not ms or not signs:
        raise ValueError("versions, microsteps and error_signs must not be empty")
    T = firmware.loop_period
    base = np.array(firmware.equivalent_gains(T))
    out = []
    for v in vs:
        G = _twip_plant(v)
        for m in ms:
            k = firmware_loop_scale(m)
            gains = tuple(float(x) for x in base * k)
            for sgn in signs:
                lp = loop_poles(G, _signed(gains, sgn), T)  # type: ignore[arg-type]
                r = float(lp.radius[0])
                out.append(FirmwareCase(v, int(m), sgn, gains, r, r < 1.0))  # type: ignore[arg-type]
    return tuple(out)


# --------------------------------------------------------------------------
# Apêndice IX: everything mapped with Tustin
# --------------------------------------------------------------------------
def tustin_image(s_poles: Sequence[complex] | np.ndarray, sample_time: float) -> np.ndarray:
    """Where Tustin's map sends continuous poles: ``z = (1 + sT/2) / (1 - sT/2)``."""
    T = validate_sample_time(sample_time)
    s_ = np.asarray(s_poles, dtype=complex)
    return (1.0 + s_ * T / 2.0) / (1.0 - s_ * T / 2.0)


@dataclass(frozen=True)
class AppendixIXLoop:
    """The closed loop ``feedback(c2d(gpid,'tustin') * c2d(gs,'tustin'), 1)`` of Apêndice IX.

    ``poles``: all poles of the unreduced closed loop, as MATLAB's
    ``feedback`` leaves them; ``cancelled``: those that a zero of the same
    closed loop cancels (at ``z = 1`` and ``z = -1``); ``others``: the rest, which
    are the Tustin images of the continuous closed-loop poles
    (``continuous_images``). ``t``/``y``: the unit-step response the script
    plots (``step``), ``final_value``: its DC gain, ``settling_time``: MATLAB
    R2021a ``stepinfo``'s definition (error to the final value below 2 % of its
    peak), ``overshoot_pct``: relative to the reference 1.
    """

    closed_loop: control.TransferFunction
    poles: np.ndarray
    cancelled: np.ndarray
    others: np.ndarray
    continuous_images: np.ndarray
    t: np.ndarray
    y: np.ndarray
    final_value: float
    settling_time: float
    overshoot_pct: float


def appendix_ix_loop(version: str = "published", gains: Sequence[float] = THESIS_PID,
                     sample_time: float = THESIS_SAMPLE_TIME, t_final: float = 1.0) -> AppendixIXLoop:
    """Apêndice IX's simulation: plant and PID both mapped with Tustin, unit step in the reference."""
    v = _twip_version(version)
    g = _gains(gains)
    T = validate_sample_time(sample_time)
    tf_ = validate_sample_time(t_final, "t_final")
    G = _twip_plant(v)
    C = tustin_pid(g, T)
    Gd = control.sample_system(G, T, "tustin")
    closed = control.feedback(C * Gd, 1)
    poles = np.asarray(control.poles(closed), dtype=complex)
    zeros = np.asarray(control.zeros(closed), dtype=complex)
    tol = 1e-6
    is_cancelled = np.array([np.min(np.abs(zeros - p)) < tol if zeros.size else False for p in poles])
    reduced = control.minreal(closed, tol=tol, verbose=False)
    final = float(np.real(control.dcgain(reduced)))
    n = int(math.floor(tf_ / T + 1e-9))
    t = np.arange(n + 1) * T
    y = np.asarray(control.forced_response(closed, T=t, U=np.ones_like(t)).outputs, dtype=float).reshape(-1)
    cont = continuous_loop(G, g, error_sign=1)
    return AppendixIXLoop(closed, poles, poles[is_cancelled], poles[~is_cancelled],
                          tustin_image(cont.poles, T), t, y, final,
                          settling_time_peak_error(t, y, final), 100.0 * max(0.0, float(np.max(y)) - 1.0))


# --------------------------------------------------------------------------
# the Section 5.3 design, unrounded
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class ThesisDesign:
    """cintra2021 Section 5.3 computed without rounding (as the MATLAB of Apêndice X does)."""

    zeta: float
    omega_n: float
    design_pole: complex
    pd_zero: float
    pi_zero: float
    gain: float
    kp: float
    ki: float
    kd: float

    @property
    def gains(self) -> tuple[float, float, float]:
        return self.kp, self.ki, self.kd


def thesis_design_unrounded(overshoot_pct: float = 10.0, settling_time: float = 0.5,
                            pi_zero: float = 0.1) -> ThesisDesign:
    """Eqs. (66)-(88) without intermediate rounding, on Eq. (64) computed from Table 3.

    Design pole from Eqs. (66)-(68); the PD zero from the angle condition for
    a negative-gain plant, ``arg((P_d + z_c) G(P_d)) = 0`` (Eq. (71)); the PI zero
    fixed at 0.1 (Apêndice X overrides the computed one); the gain from the
    magnitude condition (Eq. (81)); then ``K_d = K``, ``K_p = K (z_c + z_i)``,
    ``K_i = K z_c z_i`` (Eq. (85)).
    """
    os_ = validate_sample_time(overshoot_pct, "overshoot_pct")
    ts = validate_sample_time(settling_time, "settling_time")
    zi = validate_sample_time(pi_zero, "pi_zero")
    lnos = math.log(os_ / 100.0)
    zeta = -lnos / math.sqrt(math.pi**2 + lnos**2)
    wn = 4.0 / (zeta * ts)
    pd = complex(-zeta * wn, wn * math.sqrt(1.0 - zeta**2))
    G = _twip_plant("published")
    g_pd = complex(G(pd))
    theta = -np.angle(g_pd)  # the angle (P_d + z_c) must contribute
    zc = float(pd.imag / math.tan(theta) - pd.real)
    K = float(1.0 / abs((pd + zc) * ((pd + zi) / pd) * g_pd))
    return ThesisDesign(zeta, wn, pd, zc, zi, K, K * (zc + zi), K * zc * zi, K)


# --------------------------------------------------------------------------
# the propeller pendulum
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class PropellerRateChoice:
    """How the propeller loop's sample time is chosen, with the numbers behind it.

    ``rise_time``, ``settling_time``, ``bandwidth``: of the continuous loop
    (10-90 %, 2 %, -3 dB). ``rise_time_bound = rise_time / samples_per_rise``;
    ``bandwidth_bound = 2 pi / (20 bandwidth)`` (sampling 20 times faster than
    the bandwidth); ``chosen``: the largest of ``candidates`` within both.
    ``rule_of_thumb``: cintra2021's rule applied to the 4 s requirement;
    ``rule_of_thumb_actual``: applied to the continuous loop's own settling time.
    """

    rise_time: float
    settling_time: float
    bandwidth: float
    samples_per_rise: int
    rise_time_bound: float
    bandwidth_bound: float
    chosen: float
    rule_of_thumb: float
    rule_of_thumb_actual: float


_RATE_CANDIDATES = (0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2)


def propeller_rate_choice(samples_per_rise: int = 20, candidates: Sequence[float] = _RATE_CANDIDATES,
                          gains: Sequence[float] = PROPELLER_PID) -> PropellerRateChoice:
    """Choose the propeller loop's sample time from the continuous loop's rise time and bandwidth."""
    if isinstance(samples_per_rise, bool) or not isinstance(samples_per_rise, int) or samples_per_rise < 1:
        raise ValueError(f"samples_per_rise must be a positive integer, got {samples_per_rise!r}")
    cands = sorted(_sample_times(candidates, "candidates"))
    cont = continuous_loop(PROPELLER.transfer_function("printed"), gains, t_final=30.0, n_points=30001)
    if not cont.stable:
        raise ValueError("gains: the continuous propeller loop is unstable")
    bw = float(control.bandwidth(cont.closed_loop))
    tr = cont.metrics.rise_time
    bound_tr = tr / samples_per_rise
    bound_bw = 2.0 * math.pi / (20.0 * bw)
    ok = [c for c in cands if c <= min(bound_tr, bound_bw)]
    if not ok:
        raise ValueError(f"candidates: none is below {min(bound_tr, bound_bw):.4g} s")
    return PropellerRateChoice(tr, cont.metrics.settling_time, bw, samples_per_rise, bound_tr, bound_bw,
                               ok[-1], rule_of_thumb_sample_time(PROPELLER_REQUIREMENTS.settling_time),
                               rule_of_thumb_sample_time(cont.metrics.settling_time))


def propeller_study(sample_times: Sequence[float] = STUDY_SAMPLE_TIMES, *,
                    gains: Sequence[float] = PROPELLER_PID, t_final: float = 30.0,
                    t_max: float = 1.0) -> SampleTimeStudy:
    """teles2019's pole-placement PID as a discrete PID on the printed plant, at ``sample_times``."""
    return sample_time_study(PROPELLER.transfer_function("printed"), gains, sample_times, t_final=t_final,
                             t_min=1e-4, t_max=t_max, label="propeller")


def settling_time_curve(plant: control.TransferFunction, gains: Sequence[float],
                        sample_times: Sequence[float], t_final: float,
                        reference: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(sample_times, settling_time, overshoot_pct)`` of the discrete loop at each sample time."""
    times = _sample_times(sample_times)
    ts, os_ = [], []
    for T in times:
        s = discrete_pid_study(plant, gains, T, t_final, reference=reference)
        ts.append(s.metrics.settling_time)
        os_.append(s.metrics.overshoot_pct)
    return np.array(times), np.array(ts), np.array(os_)


# --------------------------------------------------------------------------
# what the notebook displays
# --------------------------------------------------------------------------
_A, _B, _C = sp.symbols("a b c")


def _abc(expr: Any, d: Any) -> Any:
    """``expr`` with the derived coefficient expressions ``d.a, d.b, d.c`` replaced by symbols a, b, c."""
    return expr.xreplace({d.a: _A, d.b: _B}).subs(d.c, _C)


def _tex_zinv(expr: Any) -> str:
    """LaTeX with ``(z^{-1})^2`` written as ``z^{-2}``."""
    return sp.latex(expr).replace(r"\left(z^{-1}\right)^{2}", "z^{-2}")


def derivation_markdown() -> Markdown:
    """The Section 5.4 derivation, step by step, from :func:`coursekit.discrete.derive_difference_equation`."""
    d = derive_difference_equation()
    a, b, c = (sp.latex(x) for x in d.coefficients())
    lat = sp.latex
    integral = sp.factor(d.integral_approximation)
    term_by_term = sp.Add(*[sp.factor(term) for term in d.controller_z.args])
    steps = [
        ("The continuous PID (Eq. (3)):", rf"C(s) = {lat(d.continuous)}"),
        ("Tustin's rule replaces $1/s$ in the integral term (Eq. (90)), and the backward "
         "difference replaces $s$ in the derivative term (Eq. (91)):",
         rf"\frac{{1}}{{s}} \;\to\; {lat(integral)}, \qquad s \;\to\; {lat(d.derivative_approximation)}"),
        ("Substituted term by term (Eq. (92)):", rf"C(z) = {lat(term_by_term)}"),
        ("Over the common denominator $z^2 - z$, collected in powers of $z$ (Eq. (93)):",
         rf"C(z) = {lat(d.controller_z_rational)} = \frac{{a\,z^2 + b\,z + c}}{{{lat(d.denominator)}}}"),
        ("with the coefficients read off the numerator (Eqs. (94)-(96)):",
         rf"a = {a}, \qquad b = {b}, \qquad c = {c}"),
        ("Dividing numerator and denominator by $z^2$ leaves only past samples (Eq. (97)):",
         rf"C = {_tex_zinv(_abc(d.controller_z_inverse, d))}"),
        ("Cross-multiplied, with $U$ and $E$ the transforms of $u$ and $e$ (Eq. (98)):",
         _tex_zinv(_abc(d.cross_multiplied, d))),
        ("and with $z^{-n}X(z) \\leftrightarrow x[k-n]$ (Eqs. (99)-(100)), the difference equation (Eq. (101)):",
         _tex_zinv(_abc(d.difference_equation, d))),
    ]
    return Markdown("\n\n".join(f"{text}\n\n$$\n{tex}\n$$" for text, tex in steps))


def _plt():
    import matplotlib.pyplot as plt

    logging.getLogger("matplotlib").setLevel(logging.ERROR)
    return plt


def figure_radius(studies: dict[str, SampleTimeStudy], title: str = "") -> Any:
    """Largest gain-dependent ``|z|`` against the sample time, one line per study."""
    if not studies:
        raise ValueError("studies must not be empty")
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7.0, 3.6), layout="constrained")
    for name, st in studies.items():
        ax.semilogx(st.limit.grid * 1e3, st.limit.radius, label=name)
        ax.plot(np.array(st.sample_times) * 1e3, st.radii, "o", color=ax.lines[-1].get_color(), ms=4)
    ax.axhline(1.0, color="k", lw=0.8, ls="--")
    ax.text(ax.get_xlim()[0] * 1.1, 1.0, " unit circle", va="bottom", fontsize="small")
    ax.set_xlabel("sample time T (ms)")
    ax.set_ylabel("largest |z| of the closed loop")
    ax.legend(fontsize="small")
    if title:
        ax.set_title(title)
    return fig


def figure_growth(studies: dict[str, SampleTimeStudy], t_show: float = 0.25) -> Any:
    """``|y|`` on a log scale for each study's sample times: a straight line is an exponential."""
    if not studies:
        raise ValueError("studies must not be empty")
    plt = _plt()
    n = len(studies)
    cols = 2 if n > 1 else 1
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(7.0, 2.6 * rows), layout="constrained", sharex=True,
                             squeeze=False)
    for ax, (name, st) in zip(axes.flat, studies.items()):
        for lp in st.loops:
            t, y = lp.response.t, np.abs(lp.response.y)
            keep = (t <= t_show) & (y > 0)
            ax.semilogy(t[keep], y[keep], drawstyle="steps-post",
                        label=f"T = {lp.sample_time * 1e3:g} ms, |z| = {lp.radius:.3f}")
        ax.set_title(name, fontsize="medium")
        ax.legend(fontsize="x-small")
        ax.set_ylabel("|tilt| (rad)")
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    fig.suptitle("Unit step in the tilt reference, thesis PID, ZOH", fontsize="medium")
    return fig


def figure_discrete_vs_continuous(cont: ContinuousLoop, disc: DiscreteLoopStudy,
                                  tustin: AppendixIXLoop | None = None, ylim: tuple[float, float] = (-2, 4),
                                  t_zoom: float = 0.05) -> Any:
    """The continuous design, the ZOH loop and (optionally) Apêndice IX's all-Tustin loop.

    Left: the whole run; right: the first ``t_zoom`` seconds, sample by sample.
    """
    plt = _plt()
    fig, (ax, az) = plt.subplots(1, 2, figsize=(7.6, 3.4), layout="constrained",
                                 gridspec_kw={"width_ratios": [2.2, 1]})
    r = disc.response
    zoh_label = f"ZOH plant, discrete PID, T = {disc.sample_time * 1e3:g} ms"
    for axis, t_end in ((ax, float(cont.t[-1])), (az, t_zoom)):
        k = cont.t <= t_end
        axis.plot(cont.t[k], cont.y[k], label="continuous loop (Eq. (89))", lw=2)
        if tustin is not None:
            kt = tustin.t <= t_end
            axis.step(tustin.t[kt], tustin.y[kt], where="post",
                      label="Apêndice IX: plant and PID mapped with Tustin")
        kd = r.t <= t_end
        axis.step(r.t[kd], r.y[kd], where="post", label=zoh_label)
        axis.plot(r.t[kd], r.y[kd], "o", ms=3, color=axis.lines[-1].get_color())
        axis.axhline(1.0, color="0.5", lw=0.8, ls=":")
        axis.set_ylim(*ylim)
        axis.set_xlim(0, t_end)
        axis.set_xlabel("time (s)")
    ax.set_ylabel("tilt (rad), unit step in the reference")
    az.set_title(f"first {t_zoom * 1e3:g} ms", fontsize="small")
    ax.legend(fontsize="x-small", loc="upper right")
    return fig


def figure_propeller(study: SampleTimeStudy, curve: tuple[np.ndarray, np.ndarray, np.ndarray],
                     cont: ContinuousLoop, chosen: float, t_show: float = 10.0) -> Any:
    """Propeller loop: responses at the study's sample times, and settling time against T."""
    plt = _plt()
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(7.6, 3.2), layout="constrained")
    keep = cont.t <= t_show
    ax1.plot(cont.t[keep], cont.y[keep], color="k", lw=1.5, label="continuous")
    for lp in study.loops:
        t, y = lp.response.t, lp.response.y
        k = t <= t_show
        ax1.step(t[k], y[k], where="post", lw=1, label=f"T = {lp.sample_time * 1e3:g} ms")
    ax1.axhline(1.0, color="0.5", lw=0.8, ls=":")
    ax1.set_xlabel("time (s)")
    ax1.set_ylabel("angle / reference")
    ax1.legend(fontsize="x-small")
    T, ts, os_ = curve
    ax2.semilogx(T * 1e3, ts, ".-", label="settling time (2 %)")
    ax2.axhline(cont.metrics.settling_time, color="k", lw=0.8, label="continuous loop")
    ax2.axhline(PROPELLER_REQUIREMENTS.settling_time, color="r", lw=0.8, ls="--", label="requirement 4 s")
    ax2.axvline(chosen * 1e3, color="0.4", lw=0.8, ls=":", label=f"chosen T = {chosen * 1e3:g} ms")
    ax2.set_xlabel("sample time T (ms)")
    ax2.set_ylabel("settling time (s)")
    ax2.legend(fontsize="x-small")
    return fig



# ---------------------------------------------------------------- chapter endings
def twip_discrete_summary(sample_time: float = THESIS_SAMPLE_TIME) -> Table:
    """The thesis's PID at ``sample_time`` on every version of the robot's plant: how the
    chapters on the robot end (the full study is chapter 6)."""
    rows = []
    for version in ROBOT.versions:
        st = twip_thesis_loop(version, sample_time)
        rows.append([version, f"{st.radius:.3f}", "yes" if st.stable else "no"])
    return Table(["plant version", "largest |z| of the closed loop", "stable"], rows,
                 caption=f"Thesis PID (Eqs. (86)-(88)), zero-order hold, T = {sample_time * 1000:g} ms")


def propeller_discrete_designs(sample_time: float | None = None, t_final: float = 30.0) -> Table:
    """The report's PID and the course's pole-placement PID, run as discrete PIDs on the
    printed plant at ``sample_time`` (default: :func:`propeller_rate_choice`)."""
    from coursekit.propeller_tuning_study import designs

    T = propeller_rate_choice().chosen if sample_time is None else validate_sample_time(sample_time)
    course = next(d for d in designs()
                  if d.by == "course" and d.method == "PID by pole placement" and "third pole" in d.controller)
    candidates = {"teles2019 PID (Sections 3.6, 4.3)": PROPELLER_PID,
                  "course PID by pole placement": (course.law.kp, course.law.ki, course.law.kd)}
    rows = []
    for name, gains in candidates.items():
        st = discrete_pid_study(PROPELLER.transfer_function("printed"), gains, T, t_final, label=name)
        m = st.metrics
        meets = st.stable and all(PROPELLER_REQUIREMENTS.met_by(m).values())
        rows.append([name, f"{gains[0]:.4g}, {gains[1]:.4g}, {gains[2]:.4g}", "yes" if st.stable else "no",
                     f"{m.overshoot_pct:.2f}", f"{m.settling_time:.2f}", "yes" if meets else "no"])
    return Table(["design", "Kp, Ki, Kd", "stable", "overshoot (%)", "settling (s)", "meets requirement"],
                 rows, caption=f"Discrete PID on G(s) as printed, zero-order hold, T = {T * 1000:g} ms")
