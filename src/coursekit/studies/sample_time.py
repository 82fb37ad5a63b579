"""Chapter 6's sample-time study: which sample times keep the discrete PID's loop stable, and why.

The loop is the one of :mod:`coursekit.studies.discrete_pid` (a plant behind a
zero-order hold, the Section 5.4 difference equation, ``error_sign`` choosing
``e = r - y`` or ``e = y - r``). What is here:

* :func:`sample_time_study` / :func:`twip_sample_time_study`: one loop at
  several sample times, with :func:`stability_limit`, the largest stable
  sample time (or the statement that none is stable), scanned with
  :func:`radius_over_sample_times` and refined by bisection;
* :func:`small_sample_time_limit`: the reason, read from the poles as ``T -> 0``;
  :func:`continuous_poles_with_lag`: what a small lag in the loop does to the
  continuous design;
* :func:`rule_of_thumb_sample_time`: cintra2021 Section 5.4's rule;
* :func:`propeller_rate_choice`, :func:`propeller_study` and
  :func:`settling_time_curve`: the same study for teles2019's propeller
  pendulum.

The closed-loop poles come from :mod:`coursekit.sim.poles` (one kernel for one
sample time and for many).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import partial

import control
import numpy as np

from coursekit import validators
from coursekit.plants import PROPELLER, ROBOT
from coursekit.sim.poles import loop_poles, loop_poles_radius_over_sample_times, refine_edge, stable_intervals
from coursekit.sim.zoh import as_siso_state_space
from coursekit.sources import cintra2021
from coursekit.studies.discrete_pid import (
    PROPELLER_PID,
    PROPELLER_REQUIREMENTS,
    THESIS_PID,
    DiscreteLoopStudy,
    _continuous_char,
    _error_sign,
    _poly,
    _signed,
    _twip_version,
    continuous_loop,
    discrete_pid_study,
)

__all__ = [
    "RULE_OF_THUMB_RATIO",
    "STUDY_SAMPLE_TIMES",
    "PropellerRateChoice",
    "SampleTimeStudy",
    "SmallSampleTimeLimit",
    "StabilityLimit",
    "continuous_poles_with_lag",
    "propeller_rate_choice",
    "propeller_study",
    "radius_over_sample_times",
    "rule_of_thumb_sample_time",
    "sample_time_study",
    "settling_time_curve",
    "small_sample_time_limit",
    "stability_limit",
    "twip_sample_time_study",
]

#: The sample times of the chapter's study, s (5 ms is the thesis's).
STUDY_SAMPLE_TIMES: tuple[float, ...] = (0.005, 0.010, 0.020, 0.050)
#: cintra2021 Section 5.4: "a sample time fifteen times shorter than the settling time".
RULE_OF_THUMB_RATIO = float(cintra2021.SECTION_5_4_RULE_OF_THUMB_RATIO.value)


# --------------------------------------------------------------------------
# the limit T -> 0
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
    g = validators.gain_triple(gains)
    sign = _error_sign(error_sign)
    as_siso_state_space(plant)  # validates: SISO, continuous, strictly proper
    num, den = _poly(plant)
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


def continuous_poles_with_lag(plant: control.TransferFunction, gains: Sequence[float], lag: float, *,
                              error_sign: int = 1) -> np.ndarray:
    """Closed-loop poles of the continuous design with a first-order lag ``1/(lag s + 1)`` in the loop.

    Any real actuator, sensor filter or computation adds such a lag. The
    characteristic polynomial is ``(lag s + 1) s den + sign (K_d s^2 + K_p s + K_i) num``
    (divided by ``s`` when the plant's zero at the origin cancels the integrator).
    """
    g = validators.gain_triple(gains)
    sign = _error_sign(error_sign)
    tau = validators.positive("lag", lag)
    num, den = _poly(plant)
    lagged = control.tf(num, np.polymul([tau, 1.0], den))
    char, _, _ = _continuous_char(lagged, g, sign)
    return np.roots(char)


# --------------------------------------------------------------------------
# the stable sample times
# --------------------------------------------------------------------------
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


def radius_over_sample_times(plant: control.TransferFunction, gains: Sequence[float],
                             sample_times: Sequence[float] | np.ndarray, *, error_sign: int = 1,
                             cancel_tol: float = 1e-8) -> np.ndarray:
    """Largest gain-dependent ``|z|`` of the ZOH loop at many sample times at once.

    :func:`coursekit.sim.poles.loop_poles_radius_over_sample_times` on the gains
    signed by ``error_sign``: the ZOH plant at every sample time in one stacked
    computation, then the roots of every characteristic polynomial together.
    """
    g = validators.gain_triple(gains)
    sign = _error_sign(error_sign)
    Ts = np.asarray(validators.sample_times(sample_times), dtype=float)
    return loop_poles_radius_over_sample_times(plant, _signed(g, sign), Ts, cancel_tol=cancel_tol)


def stability_limit(plant: control.TransferFunction, gains: Sequence[float], *, error_sign: int = 1,
                    t_min: float = 1e-5, t_max: float = 0.1, n_grid: int = 2000, tol: float = 1e-9,
                    label: str = "") -> StabilityLimit:
    """The largest stable sample time (or that none is stable), with the reason from the poles.

    Scans ``n_grid`` logarithmically spaced sample times from ``t_min`` to
    ``t_max`` (:func:`radius_over_sample_times`) and refines every
    stable/unstable transition by bisection with
    :func:`coursekit.sim.poles.loop_poles` until the bracket is narrower than
    ``tol`` (relative). Same result as
    :func:`coursekit.sim.poles.max_stable_sample_time` on a linear grid, faster.
    """
    g = validators.gain_triple(gains)
    sign = _error_sign(error_sign)
    lo = validators.sample_time(t_min, "t_min")
    hi = validators.sample_time(t_max, "t_max")
    if not lo < hi:
        raise ValueError(f"t_min must be less than t_max, got {lo} and {hi}")
    n_grid = validators.integer("n_grid", n_grid, minimum=2)
    signed = _signed(g, sign)
    grid = np.geomspace(lo, hi, n_grid)
    radius = radius_over_sample_times(plant, g, grid, error_sign=sign)
    stable = radius < 1.0

    def stable_at(T: float) -> bool:
        return bool(loop_poles(plant, signed, T).stable[0])

    intervals, limit = stable_intervals(grid, stable, partial(refine_edge, stable_at, rtol=tol))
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
    """:func:`~coursekit.studies.discrete_pid.discrete_pid_study` at each of ``sample_times``,
    plus :func:`stability_limit`."""
    times = validators.sample_times(sample_times)
    loops = tuple(discrete_pid_study(plant, gains, T, t_final, error_sign=error_sign, label=label)
                  for T in times)
    lim = stability_limit(plant, gains, error_sign=error_sign, t_min=t_min, t_max=t_max, label=label)
    return SampleTimeStudy(label, loops, lim)


def twip_sample_time_study(version: str = "published", sample_times: Sequence[float] = STUDY_SAMPLE_TIMES,
                           *, gains: Sequence[float] = THESIS_PID, error_sign: int = 1,
                           t_final: float = 1.0) -> SampleTimeStudy:
    """The thesis's PID on one version of the robot's plant at ``sample_times``."""
    v = _twip_version(version)
    return sample_time_study(ROBOT.transfer_function(v), gains, sample_times, t_final=t_final,
                             error_sign=error_sign, label=v)


def rule_of_thumb_sample_time(settling_time: float, ratio: float = RULE_OF_THUMB_RATIO) -> float:
    """cintra2021 Section 5.4's rule: a sample time ``ratio`` (15) times shorter than the settling time."""
    ts = validators.positive("settling_time", settling_time)
    r = validators.positive("ratio", ratio)
    return ts / r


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
    cands = sorted(validators.sample_times(candidates, "candidates"))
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
    times = validators.sample_times(sample_times)
    ts, os_ = [], []
    for T in times:
        s = discrete_pid_study(plant, gains, T, t_final, reference=reference)
        ts.append(s.metrics.settling_time)
        os_.append(s.metrics.overshoot_pct)
    return np.array(times), np.array(ts), np.array(os_)
