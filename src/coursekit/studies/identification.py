"""Chapter 1's identification lab: two parameters recovered from simulated, noisy experiments.

Two experiments, each simulated on the course's own model, measured the way the real machine
would be measured, and repeated over noise seeds so that the estimate comes with a spread:

**The robot's swing test** (:func:`swing_lab`). The chassis hangs by its wheel axle, wheels
free, and swings as a compound pendulum,
``J_a theta'' + b theta' + m_p g l sin(theta) = 0`` with ``J_a = J_p + m_p l^2`` (the
nonlinear equation, released from rest at :data:`SWING_RELEASE_DEG`; the bearing friction
``b`` = :data:`SWING_FRICTION` is the course's assumption, the thesis does not measure it).
The MPU-6050's gyro reads the swing rate every 5 ms (the firmware's loop, cintra2021
Section 5.4), with the noise, filter, calibration residue and 16-bit rounding that
:class:`coursekit.sim.imu.ImuModel` models. From the record:

* the damped period ``T_d`` is the mean spacing of the rising zero crossings (linear
  interpolation between samples) — a constant gyro bias does not move it;
* the logarithmic decrement ``delta = ln(x_k / x_{k+1})`` of successive positive peaks (each
  refined by a parabola through the samples around it), fitted over all peaks as the slope
  of ``ln x_k`` against ``k``, gives ``zeta = delta / sqrt(4 pi^2 + delta^2)``;
* ``T_0 = T_d sqrt(1 - zeta^2)`` is the undamped period and
  ``J_p = m_p g l T_0^2 / (4 pi^2) - m_p l^2``.

**The propeller's step** (:func:`step_lab`). teles2019 identifies a second-order model from a
step response (Section 3.1; its Fig. 11 shows the open-loop unit step). Here the identified
plant's response to :data:`STEP_VOLTS` is read every 20 ms with white measurement noise of
:data:`STEP_NOISE_DEG` (an assumption: the report does not describe its angle sensor). The
final value is the mean of the record's last quarter; the deviation from it rings like the
swing, so the same decrement (over successive peaks) and the peak spacing give ``zeta`` and
``omega_n``, then ``J = m g L / omega_n^2``, ``c = 2 zeta omega_n J`` and ``K = m g L y_f / V``.
The first peak alone gives a second estimate of ``zeta``: its height above the final value, as
a fraction ``M`` of it, is a half-period decrement, ``zeta = -ln M / sqrt(pi^2 + ln^2 M)``.

Everything here is numbers and arrays; :mod:`coursekit.views.figures.identification` draws them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import control
import numpy as np
from scipy.integrate import solve_ivp

from coursekit import validators
from coursekit.params import PropellerPendulumParams, TwoWheeledPendulumParams
from coursekit.plants import PROPELLER
from coursekit.sim.imu import ImuModel
from coursekit.sources import cintra2021, teles2019

__all__ = [
    "LOOP_PERIOD", "STEP_NOISE_DEG", "STEP_READ_PERIOD", "STEP_VOLTS", "SWING_FRICTION",
    "SWING_RELEASE_DEG", "SEEDS", "StepEstimate", "StepLab", "SwingEstimate", "SwingLab",
    "damping_from_decrement", "damping_from_first_peak", "gyro_record", "identify_step",
    "identify_swing", "inertia_from_swing", "log_decrement", "refined_peaks",
    "rising_zero_crossings", "step_lab", "step_record", "swing_lab", "swing_trajectory",
]

#: The firmware's loop period, s (cintra2021 Section 5.4): the gyro is read this often.
LOOP_PERIOD: float = cintra2021.SECTION_5_4_SAMPLE_TIME.value
#: Release angle of the swing test, degrees from hanging straight down (the course's choice).
SWING_RELEASE_DEG = 10.0
#: Viscous friction of the axle's bearings, N m s/rad (the course's assumption, not measured).
SWING_FRICTION = 1.0e-3
#: Length of a swing record, s.
SWING_DURATION = 8.0
#: Height of the IMU above the axle, m (the thesis does not say; only the gyro is used here).
IMU_HEIGHT = 0.05
#: Half a unit of the last digit Table 3 prints for ``l`` (0.045 m): how well ``l`` is known, m.
L_HALF_DIGIT = 0.0005
#: Noise seeds each experiment is repeated over.
SEEDS = tuple(range(20))

#: The propeller's step: volts applied, how often the angle is read (s), the noise (degrees, one
#: standard deviation) and the record's length (s).
STEP_VOLTS = 1.0
STEP_READ_PERIOD: float = PROPELLER.default_sample_time
STEP_NOISE_DEG = 0.25
STEP_DURATION = 16.0
#: How many peaks of the step's ringing the decrement uses (later ones drown in the noise).
STEP_PEAKS = 3


# ---------------------------------------------------------------- the two formulas, numerically
def damping_from_decrement(delta: float) -> float:
    """``zeta = delta / sqrt(4 pi^2 + delta^2)`` from the decrement ``delta = ln(x_k / x_{k+1})``
    of peaks one damped period apart (``delta > 0``: the swing dies out)."""
    d = validators.positive("delta", delta)
    return d / math.sqrt(4.0 * math.pi**2 + d * d)


def damping_from_first_peak(fraction: float) -> float:
    """``zeta = -ln M / sqrt(pi^2 + ln^2 M)`` from how far the first peak of a step passes the
    final value, as a fraction ``M`` of the final value (``0 < M < 1``): half a period of decay."""
    m = validators.positive("fraction", fraction)
    if m >= 1.0:
        raise ValueError(f"fraction must be below 1 (a damped response), got {fraction!r}")
    lm = math.log(m)
    return -lm / math.sqrt(math.pi**2 + lm * lm)


def inertia_from_swing(period: float, zeta: float, m_p: float, l: float, g: float) -> float:
    """``J_p`` (kg m^2) from the damped swing period ``period`` (s) and damping ratio ``zeta``:
    ``T_0 = T_d sqrt(1 - zeta^2)``, ``J_p = m_p g l T_0^2 / (4 pi^2) - m_p l^2``."""
    T = validators.positive("period", period)
    z = validators.nonnegative("zeta", zeta)
    if z >= 1.0:
        raise ValueError(f"zeta must be below 1 (a swing that oscillates), got {zeta!r}")
    m, arm, grav = (validators.positive(n, v) for n, v in (("m_p", m_p), ("l", l), ("g", g)))
    T0 = T * math.sqrt(1.0 - z * z)
    return m * grav * arm * T0**2 / (4.0 * math.pi**2) - m * arm**2


# ---------------------------------------------------------------- reading a record
def _record(t: object, y: object) -> tuple[np.ndarray, np.ndarray]:
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.ndim != 1 or t.shape != y.shape or t.size < 5:
        raise ValueError(f"t and y must be 1-D arrays of the same length >= 5, got {t.shape} and {y.shape}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(y))):
        raise ValueError("t and y must be finite")
    if np.any(np.diff(t) <= 0):
        raise ValueError("t must increase")
    return t, y


def rising_zero_crossings(t: object, y: object) -> np.ndarray:
    """Times where ``y`` goes from negative to non-negative, interpolated linearly between samples.

    Noise near a crossing can make ``y`` cross back and forth; crossings closer together than a
    tenth of their median spacing are merged (the first one kept).
    """
    t, y = _record(t, y)
    k = np.nonzero((y[:-1] < 0.0) & (y[1:] >= 0.0))[0]
    times = t[k] - y[k] * (t[k + 1] - t[k]) / (y[k + 1] - y[k])
    if times.size > 2:
        gap = 0.1 * float(np.median(np.diff(times)))
        keep = [times[0]]
        for x in times[1:]:
            if x - keep[-1] > gap:
                keep.append(x)
        times = np.array(keep)
    return times


def refined_peaks(t: object, y: object, *, half_window: int = 3, min_height: float = 0.0,
                  min_spacing: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """``(times, heights)`` of the positive peaks of ``y``, each refined by a least-squares parabola
    through the ``2 half_window + 1`` samples around the largest sample of the peak.

    A peak is the largest value of the moving average over the same window between a rising and
    the next falling zero crossing of that average; peaks lower
    than ``min_height`` or closer than ``min_spacing`` (s) to the previous one are dropped.
    """
    t, y = _record(t, y)
    hw = validators.integer("half_window", half_window, minimum=1)
    validators.nonnegative("min_height", min_height)
    validators.nonnegative("min_spacing", min_spacing)
    # the peaks are located on a moving average over the window (noise moves a single sample's
    # maximum), and fitted on the samples themselves
    box = np.ones(2 * hw + 1) / (2 * hw + 1)
    smooth = np.convolve(y, box, mode="same")
    positive = smooth > 0.0
    edges = np.diff(positive.astype(int))
    starts = list(np.nonzero(edges == 1)[0] + 1)
    ends = list(np.nonzero(edges == -1)[0] + 1)
    if positive[0]:
        starts.insert(0, 0)
    times: list[float] = []
    heights: list[float] = []
    for s in starts:
        e = next((x for x in ends if x > s), y.size)
        i = s + int(np.argmax(smooth[s:e]))
        lo, hi = i - hw, i + hw + 1
        if lo < 0 or hi > y.size or smooth[i] < min_height:
            continue
        a, b, c = np.polyfit(t[lo:hi] - t[i], y[lo:hi], 2)
        if a >= 0.0:            # not a maximum: keep the sample
            tp, yp = float(t[i]), float(y[i])
        else:
            dt = -b / (2.0 * a)
            tp, yp = float(t[i] + dt), float(c - b * b / (4.0 * a))
        if times and tp - times[-1] < min_spacing:
            if yp > heights[-1]:
                times[-1], heights[-1] = tp, yp
            continue
        times.append(tp)
        heights.append(yp)
    return np.array(times), np.array(heights)


def log_decrement(heights: Sequence[float]) -> float:
    """``delta``: minus the slope of ``ln x_k`` against ``k`` (least squares) over successive peaks
    one period apart; for two peaks it is ``ln(x_0 / x_1)``."""
    x = np.asarray(heights, dtype=float)
    if x.ndim != 1 or x.size < 2:
        raise ValueError(f"heights must hold at least two peaks, got {x.size if x.ndim == 1 else x.shape}")
    if np.any(~np.isfinite(x)) or np.any(x <= 0.0):
        raise ValueError("heights must be finite and positive")
    slope = np.polyfit(np.arange(x.size, dtype=float), np.log(x), 1)[0]
    return float(-slope)


# ---------------------------------------------------------------- the swing test
def _axle_friction_zeta(p: TwoWheeledPendulumParams, friction: float) -> float:
    return friction / (2.0 * math.sqrt(p.J_about_axle * p.m_p * p.g * p.l))


def swing_trajectory(params: TwoWheeledPendulumParams | None = None, *,
                     release_deg: float = SWING_RELEASE_DEG, friction: float = SWING_FRICTION,
                     duration: float = SWING_DURATION, period: float = LOOP_PERIOD
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(t, theta, rate)`` of the hanging chassis, released from rest at ``release_deg``, read
    every ``period``: ``J_a theta'' = -friction theta' - m_p g l sin(theta)``, integrated with
    SciPy's ``solve_ivp`` (relative tolerance 1e-10)."""
    p = params or TwoWheeledPendulumParams(chassis_inertia="uniform-rectangle")
    release = validators.positive("release_deg", release_deg)
    if release >= 90.0:
        raise ValueError(f"release_deg must be below 90 degrees, got {release_deg!r}")
    b = validators.nonnegative("friction", friction)
    T = validators.positive("duration", duration)
    dt = validators.sample_time(period, "period")
    Ja, k = p.J_about_axle, p.m_p * p.g * p.l
    t = np.arange(0.0, T + dt / 2.0, dt)

    def rhs(_t: float, x: np.ndarray) -> list[float]:
        return [x[1], -(b * x[1] + k * math.sin(x[0])) / Ja]

    sol = solve_ivp(rhs, (0.0, float(t[-1])), [math.radians(release), 0.0], t_eval=t,
                    rtol=1e-10, atol=1e-12, method="DOP853")
    if not sol.success:
        raise RuntimeError(sol.message)
    return t, sol.y[0], sol.y[1]


def gyro_record(t: np.ndarray, rate: np.ndarray, *, seed: int = 0, noise: bool = True,
                period: float = LOOP_PERIOD, g: float = cintra2021.TABLE3_GRAVITY.value) -> np.ndarray:
    """What the firmware reads from the gyro, rad/s, one reading per sample of ``rate`` (rad/s):
    :class:`coursekit.sim.imu.ImuModel` with its filter, noise, calibration residue and rounding."""
    t, rate = _record(t, rate)
    imu = ImuModel(height=IMU_HEIGHT, period=period, g=g, noise=noise, bias=noise, seed=seed)
    imu.reset(0.0, g, float(rate[0]))
    out = np.empty_like(rate)
    for i, w in enumerate(rate):
        imu.advance(0.0, g, float(w))
        out[i] = imu.read().gx / imu.gyro_lsb
    return out


@dataclass(frozen=True)
class SwingEstimate:
    """What one swing record gives: damped period (s), decrement, damping ratio, J_p (kg m^2)."""

    period: float
    delta: float
    zeta: float
    J_p: float


def identify_swing(t: object, rate: object, params: TwoWheeledPendulumParams | None = None) -> SwingEstimate:
    """:class:`SwingEstimate` from a gyro record (zero crossings, decrement, then ``J_p``) with
    ``m_p``, ``l`` and ``g`` of ``params`` (Table 3's)."""
    p = params or TwoWheeledPendulumParams()
    t, y = _record(t, rate)
    crossings = rising_zero_crossings(t, y)
    if crossings.size < 3:
        raise ValueError("rate must hold at least two full swings (three rising zero crossings)")
    period = float(np.polyfit(np.arange(crossings.size, dtype=float), crossings, 1)[0])
    _, heights = refined_peaks(t, y, min_height=0.05 * float(np.max(np.abs(y))), min_spacing=0.5 * period)
    delta = log_decrement(heights)
    zeta = damping_from_decrement(delta)
    return SwingEstimate(period, delta, zeta, inertia_from_swing(period, zeta, p.m_p, p.l, p.g))


class _OverSeeds:
    """Mean and spread over the noise seeds of one field of the ``estimates`` (a lab's result)."""

    estimates: tuple

    def _values(self, name: str) -> np.ndarray:
        fields = self.estimates[0].__dataclass_fields__
        if name not in fields:
            raise ValueError(f"name must be one of {sorted(fields)}, got {name!r}")
        return np.array([getattr(e, name) for e in self.estimates])

    def mean(self, name: str) -> float:
        return float(np.mean(self._values(name)))

    def std(self, name: str) -> float:
        return float(np.std(self._values(name), ddof=1))


@dataclass(frozen=True)
class SwingLab(_OverSeeds):
    """The swing test over noise seeds (see :func:`swing_lab`)."""

    truth: TwoWheeledPendulumParams
    release_deg: float
    friction: float
    true_zeta: float
    estimates: tuple[SwingEstimate, ...]
    noiseless: SwingEstimate
    small_swing: SwingEstimate
    t: np.ndarray
    reading: np.ndarray
    peak_times: np.ndarray
    peak_heights: np.ndarray

    @property
    def J_p_true(self) -> float:
        return self.truth.J_p

    @property
    def J_p_thesis(self) -> float:
        return cintra2021.TABLE3_CHASSIS_INERTIA.value

    def J_p_shift_with_l(self, dl: float = L_HALF_DIGIT) -> float:
        """How much the estimate of ``J_p`` moves (kg m^2) if ``l`` is ``dl`` (m) longer than Table 3's,
        for the mean period and damping ratio of the record (default: half of Table 3's last digit)."""
        validators.finite_number("dl", dl)
        p, T, z = self.truth, self.mean("period"), self.mean("zeta")
        return inertia_from_swing(T, z, p.m_p, p.l + dl, p.g) - inertia_from_swing(T, z, p.m_p, p.l, p.g)


@lru_cache(maxsize=8)
def swing_lab(chassis_inertia: str = "uniform-rectangle", seeds: tuple[int, ...] = SEEDS, *,
              release_deg: float = SWING_RELEASE_DEG, friction: float = SWING_FRICTION) -> SwingLab:
    """The swing test simulated with the chassis's ``chassis_inertia`` as the truth, read by the
    gyro with each noise seed; also without noise (what is left is the method's own error, mostly
    the large release) and without noise from a 1-degree release."""
    truth = TwoWheeledPendulumParams(chassis_inertia=chassis_inertia)  # type: ignore[arg-type]
    if len(seeds) < 2:
        raise ValueError(f"seeds must hold at least two seeds (for a spread), got {seeds!r}")
    t, _, rate = swing_trajectory(truth, release_deg=release_deg, friction=friction)
    estimates = []
    first = None
    for seed in seeds:
        reading = gyro_record(t, rate, seed=int(seed), g=truth.g)
        if first is None:
            first = reading
        estimates.append(identify_swing(t, reading, truth))
    noiseless = identify_swing(t, gyro_record(t, rate, noise=False, g=truth.g), truth)
    t1, _, rate1 = swing_trajectory(truth, release_deg=1.0, friction=friction)
    small = identify_swing(t1, gyro_record(t1, rate1, noise=False, g=truth.g), truth)
    assert first is not None
    period = estimates[0].period
    pt, ph = refined_peaks(t, first, min_height=0.05 * float(np.max(np.abs(first))), min_spacing=0.5 * period)
    return SwingLab(truth, float(release_deg), float(friction), _axle_friction_zeta(truth, friction),
                    tuple(estimates), noiseless, small, t, first, pt, ph)


# ---------------------------------------------------------------- the propeller's step
def step_record(params: PropellerPendulumParams | None = None, *, seed: int | None = 0,
                volts: float = STEP_VOLTS, noise_deg: float = STEP_NOISE_DEG,
                duration: float = STEP_DURATION, period: float = STEP_READ_PERIOD
                ) -> tuple[np.ndarray, np.ndarray]:
    """``(t, angle)``: the identified plant's response (rad) to ``volts`` applied at ``t = 0``
    (python-control's ``forced_response``), read every ``period`` with white noise of
    ``noise_deg`` (``seed=None``: no noise)."""
    p = params or PropellerPendulumParams()
    v = validators.finite_number("volts", volts)
    if v == 0.0:
        raise ValueError("volts must not be 0 (no step)")
    sigma = math.radians(validators.nonnegative("noise_deg", noise_deg))
    T = validators.positive("duration", duration)
    dt = validators.sample_time(period, "period")
    t = np.arange(0.0, T + dt / 2.0, dt)
    plant = PROPELLER.transfer_function("identified", params=p)
    y = np.asarray(control.forced_response(plant, t, np.full_like(t, v)).outputs, dtype=float)
    if seed is not None:
        y = y + sigma * np.random.default_rng(seed).standard_normal(t.size)
    return t, y


@dataclass(frozen=True)
class StepEstimate:
    """What one step record gives (rad, s, rad/s, kg m^2, N m s/rad, N m/V)."""

    final: float
    first_peak_time: float
    first_peak_fraction: float
    zeta_first_peak: float
    delta: float
    zeta: float
    period: float
    omega_n: float
    J: float
    c: float
    K: float


def identify_step(t: object, angle: object, params: PropellerPendulumParams | None = None, *,
                  volts: float = STEP_VOLTS, peaks: int = STEP_PEAKS) -> StepEstimate:
    """:class:`StepEstimate` from a step record, with the report's ``m``, ``L``, ``g``."""
    p = params or PropellerPendulumParams()
    t, y = _record(t, angle)
    v = validators.finite_number("volts", volts)
    if v == 0.0:
        raise ValueError("volts must not be 0 (no step)")
    n = validators.integer("peaks", peaks, minimum=2)
    final = float(np.mean(y[int(0.75 * y.size):]))
    x = (y - final) / math.copysign(1.0, final)
    # the parabola spans a quarter of the ringing's period (about 2 s), 0.25 s each side
    hw = max(1, int(round(0.25 / float(np.median(np.diff(t))))))
    times, heights = refined_peaks(t, x, half_window=hw, min_height=0.15 * float(np.max(x)), min_spacing=0.5)
    if times.size < n:
        raise ValueError(f"angle shows {times.size} peaks above its final value; {n} are needed")
    times, heights = times[:n], heights[:n]
    delta = log_decrement(heights)
    zeta = damping_from_decrement(delta)
    period = float(np.polyfit(np.arange(n, dtype=float), times, 1)[0])
    omega_n = 2.0 * math.pi / (period * math.sqrt(1.0 - zeta**2))
    J = p.m * p.g * p.L / omega_n**2
    fraction = float(heights[0] / abs(final))
    return StepEstimate(final, float(times[0]), fraction, damping_from_first_peak(fraction), delta, zeta,
                        period, omega_n, J, 2.0 * zeta * omega_n * J, p.m * p.g * p.L * final / v)


@dataclass(frozen=True)
class StepLab(_OverSeeds):
    """The propeller's step over noise seeds (see :func:`step_lab`)."""

    truth: PropellerPendulumParams
    estimates: tuple[StepEstimate, ...]
    noiseless: StepEstimate
    t: np.ndarray
    reading: np.ndarray
    clean: np.ndarray

    @property
    def report(self) -> dict[str, float]:
        """The report's numbers: identified zeta and omega_n, printed J, c and K (Section 3.1)."""
        return {"zeta": teles2019.SECTION_3_1_DAMPING_RATIO.value,
                "omega_n": teles2019.SECTION_3_1_NATURAL_FREQUENCY.value,
                "J": teles2019.SECTION_3_1_INERTIA.value, "c": teles2019.SECTION_3_1_FRICTION.value,
                "K": teles2019.SECTION_3_1_TORQUE_CONSTANT.value}


@lru_cache(maxsize=4)
def step_lab(seeds: tuple[int, ...] = SEEDS) -> StepLab:
    """The identified propeller plant's step, read with noise for each seed, and identified."""
    if len(seeds) < 2:
        raise ValueError(f"seeds must hold at least two seeds (for a spread), got {seeds!r}")
    truth = PropellerPendulumParams()
    estimates = []
    first = None
    for seed in seeds:
        t, y = step_record(truth, seed=int(seed))
        if first is None:
            first = y
        estimates.append(identify_step(t, y, truth))
    t, clean = step_record(truth, seed=None)
    assert first is not None
    return StepLab(truth, tuple(estimates), identify_step(t, clean, truth), t, first, clean)
