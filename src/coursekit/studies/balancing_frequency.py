"""Chapter 10, the loop in the frequency domain: the four sensitivity functions, Bode's sensitivity
integral and the crossover window of the robot.

Every loop is broken at the plant input, as in :mod:`coursekit.studies.balancing`: the plant ``G`` is
the corrected robot from the wheel rate (relative to the chassis) to the tilt, ``b s/(s^2 - a)``.

* :func:`sensitivities`: on a frequency grid, from the responses ``L(jw)``, ``G(jw)`` and the
  controller's, by the formulas ``S = 1/(1 + L)``, ``T = L/(1 + L)``, ``PS = G S`` (tilt per unit of a
  disturbance added to the wheel-rate command) and ``CS = C S`` (wheel-rate command per radian of noise
  on the measured tilt). For the LQR, whose controller reads every state, ``C`` is its path from the
  tilt to the wheel rate, ``K_theta / s`` (it commands an acceleration), and ``CS = (K_theta/s) S``.
* :func:`bode_integral`: ``int_0^inf ln|S(jw)| dw`` by ``scipy.integrate.quad`` on log-spaced
  pieces, the tail beyond :data:`_W_TOP` added as ``c / W`` (``ln|S| -> c / w^2``).
* :func:`loop_with_lags`: the design's loop with the hardware's two lags, the gyro's low-pass
  (:data:`GYRO_DELAY`, as the twin models it: a first-order filter of that time constant on the tilt
  and its rate) and the zero-order hold (half a period, as a first-order lag).
* :func:`crossover_window`: the unstable pole ``p`` asks for a crossover above
  :data:`CROSSOVER_FACTOR` ``p``; a total delay ``tau`` costs ``w tau`` rad of phase at ``w``, and the
  budget :data:`DELAY_PHASE_BUDGET` caps the crossover at ``budget / tau``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import control
import numpy as np
from scipy import integrate

from coursekit.models.diskcache import disk_cached
from coursekit import validators
from coursekit.design import redesign as rd
from coursekit.sim.imu import DATASHEET
from coursekit.sources import cintra2021 as src
from coursekit.studies import balancing as bl
from coursekit.studies import balancing_lqr as bq
from coursekit.studies import twin_review as rv

__all__ = [
    "CROSSOVER_FACTOR",
    "DELAY_PHASE_BUDGET",
    "DESIGNS",
    "GYRO_DELAY",
    "HOLD_DELAY",
    "Sensitivities",
    "Window",
    "bode_integral",
    "bode_integral_rhs",
    "controller",
    "crossover_window",
    "crossovers",
    "loop",
    "loop_delay",
    "loop_with_lags",
    "sensitivities",
    "unstable_pole",
]

#: The designs that balance the robot, each with its own loop (the cascade's inner loop is the
#: root-locus redesign's, and its outer loop is ten times slower, so at these frequencies it is that loop).
DESIGNS = ("root-locus redesign", "firmware gains", "LQR")
SAMPLE_TIME = src.SECTION_5_4_SAMPLE_TIME.value
#: The zero-order hold delays the command by half a period on average, s.
HOLD_DELAY = SAMPLE_TIME / 2
#: The MPU-6050's low-pass (DLPF_CFG = 5) delays the gyro by this, s (:data:`coursekit.sim.imu.DATASHEET`).
GYRO_DELAY = DATASHEET["gyro_delay"]
#: Rule of thumb: an unstable pole p asks for a crossover above this many times p.
CROSSOVER_FACTOR = 2.0
#: The phase, rad, the loop's delays may cost at the crossover (w tau <= budget).
DELAY_PHASE_BUDGET = 1.0
#: Grid of the sensitivity functions, rad/s.
GRID = np.geomspace(1e-2, 1e4, 6001)
_W_BOTTOM, _W_TOP = 1e-6, 1e5
_S = control.tf("s")


def unstable_pole() -> float:
    """The plant's right-half-plane pole p = sqrt(a), rad/s."""
    return float(max(np.real(control.poles(bl.plant()))))


def controller(design: str) -> control.TransferFunction:
    """The PID ``C(s)`` of a PID ``design`` (tilt error -> wheel rate), as :func:`bl.loop_at_input` builds it."""
    validators.choice("design", design, ("root-locus redesign", "firmware gains", "thesis PID"))
    if design == "firmware gains":
        k = rv.effective_gains(8)
        return rd.FilteredPID(-k[0], -k[1], -k[2], bl.RL_TAU).transfer_function()
    if design == "thesis PID":
        return rd.FilteredPID(*src.EQS86_88_PID_GAINS.value, bl.RL_TAU).transfer_function()
    return bl.rootlocus_design()[0].pid.transfer_function()


def _lqr_parts() -> tuple[np.ndarray, control.TransferFunction]:
    """``(K, tilt path)``: the continuous LQR's gain and its path from the tilt to the wheel rate, ``K_theta / s``."""
    d = bq.lqr_design(discrete=False)
    K = np.asarray(d.K, dtype=float).reshape(-1)
    return K, control.tf([K[0]], [1.0, 0.0])


def loop(design: str) -> control.TransferFunction:
    """The continuous loop ``L`` at the plant input, the cancelling pair at ``s = 0`` removed."""
    validators.choice("design", design, DESIGNS)
    if design == "LQR":
        return control.minreal(control.ss2tf(bq.lqr_loop_at_input(None)), tol=1e-9, verbose=False)
    return bl.reduced_loop(design)


def _lag(tau: float) -> control.TransferFunction:
    return 1 / (tau * _S + 1)


def loop_with_lags(design: str, gyro_delay: float = GYRO_DELAY, hold_delay: float = HOLD_DELAY) -> control.TransferFunction:
    """The loop of ``design`` with the gyro's low-pass on the tilt measurements (time constant
    ``gyro_delay``) and the hold as a lag of ``hold_delay``: relative degree 3."""
    validators.choice("design", design, DESIGNS)
    validators.positive("gyro_delay", gyro_delay)
    validators.positive("hold_delay", hold_delay)
    if design == "LQR":
        K, _ = _lqr_parts()
        sys = bq.lqr_design(discrete=False).sys
        a, b = float(sys.A[1, 0]), float(sys.B[1, 0])              # tilt'' = a tilt + b u, wheel'' = u
        tilt, wheel = control.tf([b], [1.0, 0.0, -a]), control.tf([1.0], [1.0, 0.0, 0.0])
        measured = (K[0] + K[1] * _S) * tilt                       # tilt and its rate: the IMU
        L = measured * _lag(gyro_delay) + (K[2] + K[3] * _S) * wheel
    else:
        L = controller(design) * _lag(gyro_delay) * bl.plant()
    return control.minreal(L * _lag(hold_delay), tol=1e-7, verbose=False)


def _response(sys: control.TransferFunction, w: np.ndarray) -> np.ndarray:
    num, den = np.asarray(sys.num[0][0], float), np.asarray(sys.den[0][0], float)
    s = 1j * np.asarray(w, float)
    return np.polyval(num, s) / np.polyval(den, s)


@dataclass(frozen=True)
class Sensitivities:
    """The four sensitivity functions of one design on :data:`GRID` (magnitudes) and their peaks.

    ``peak_cs`` is the largest ``|CS|`` at or above ``noise_band`` (twice the unstable pole, the lowest
    crossover the pole allows: above it the loop's gain mostly turns sensor noise into command): for the PID designs ``|CS|`` grows without bound as ``w -> 0`` (the integrator: a constant tilt error the
    plant's zero at ``s = 0`` cannot remove makes the wheels' speed ramp, the drift)."""

    design: str
    w: np.ndarray
    S: np.ndarray
    T: np.ndarray
    PS: np.ndarray
    CS: np.ndarray
    crossover: float
    noise_band: float

    @property
    def peak_s(self) -> float:
        return float(np.max(self.S))

    @property
    def peak_t(self) -> float:
        return float(np.max(self.T))

    @property
    def peak_ps(self) -> float:
        return float(np.max(self.PS))

    @property
    def peak_cs(self) -> float:
        return float(np.max(self.CS[self.w >= self.noise_band]))

    @property
    def peaks(self) -> list[float]:
        """``[max |S|, max |T|, max |PS|, max |CS| above noise_band]``, rounded to 6 significant figures."""
        return [float(f"{v:.6g}") for v in (self.peak_s, self.peak_t, self.peak_ps, self.peak_cs)]


@lru_cache(maxsize=None)
def sensitivities(design: str, lags: bool = False) -> Sensitivities:
    """The four sensitivity functions of ``design`` by their formulas (``lags``: on :func:`loop_with_lags`)."""
    validators.choice("design", design, DESIGNS)
    w = GRID
    L = _response(loop_with_lags(design) if lags else loop(design), w)
    G = _response(bl.plant(), w)
    C = _response(_lqr_parts()[1] if design == "LQR" else controller(design), w)
    if lags and design != "LQR":
        C = C * _response(_lag(GYRO_DELAY) * _lag(HOLD_DELAY), w)
    S = 1.0 / (1.0 + L)
    above = np.flatnonzero(np.abs(L) >= 1.0)
    wc = float(w[above[-1]]) if above.size else float(w[0])
    return Sensitivities(design, w, np.abs(S), np.abs(L * S), np.abs(G * S), np.abs(C * S), wc,
                         CROSSOVER_FACTOR * unstable_pole())


def _ln_abs_s(num: np.ndarray, den: np.ndarray, w: float | np.ndarray) -> float | np.ndarray:
    s = 1j * np.asarray(w, float)
    d = np.polyval(den, s)
    return np.log(np.abs(d)) - np.log(np.abs(d + np.polyval(np.concatenate([np.zeros(len(den) - len(num)), num]), s)))


def bode_integral(L: control.TransferFunction) -> float:
    """``int_0^inf ln|S(jw)| dw`` of a loop ``L`` (its closed loop must be stable), numerically: quad on
    log-spaced pieces from 1e-6 to 1e5 rad/s, plus the tail ``c / W`` with ``c = W^2 ln|S(jW)|``
    (for a proper ``L`` of relative degree >= 1, ``ln|S| -> c / w^2``). Below 1e-6 the integrand is
    bounded by a logarithm and its share is below 1e-4."""
    if not isinstance(L, control.TransferFunction) or L.isdtime() or L.ninputs != 1 or L.noutputs != 1:
        raise ValueError(f"L must be a continuous SISO transfer function, got {L!r}")
    if not np.all(np.real(control.poles(control.feedback(L, 1))) < 0):
        raise ValueError("L: its closed loop 1/(1 + L) is unstable; Bode's integral needs a stable one")
    num, den = np.asarray(L.num[0][0], float), np.asarray(L.den[0][0], float)
    edges = np.geomspace(_W_BOTTOM, _W_TOP, 121)
    total = sum(integrate.quad(lambda x: _ln_abs_s(num, den, x), lo, hi, limit=200)[0]
                for lo, hi in zip(edges[:-1], edges[1:]))
    c = _W_TOP**2 * float(_ln_abs_s(num, den, _W_TOP))
    return float(total + c / _W_TOP)


def bode_integral_rhs(L: control.TransferFunction) -> float:
    """The right-hand side of Bode's sensitivity integral: ``pi sum Re p_k`` over the right-half-plane
    poles of ``L``, minus ``(pi/2) lim s L(s)`` when ``L`` has relative degree 1."""
    num, den = np.trim_zeros(np.asarray(L.num[0][0], float), "f"), np.asarray(L.den[0][0], float)
    rhp = [p.real for p in np.roots(den) if p.real > 0]
    degree = len(den) - len(num)
    if degree < 1:
        raise ValueError(f"L must be strictly proper, got relative degree {degree}")
    kappa = num[0] / den[0] if degree == 1 else 0.0
    return float(math.pi * sum(rhp) - math.pi / 2 * kappa)


def relative_degree(L: control.TransferFunction) -> int:
    """Poles minus zeros of a SISO ``L``."""
    num = np.trim_zeros(np.asarray(L.num[0][0], float), "f")
    return len(L.den[0][0]) - len(num)


def waterbed_areas(L: control.TransferFunction) -> tuple[float, float]:
    """``(reduction, amplification)``: the integral of ``ln|S|`` where ``|S| < 1`` (negative) and where
    ``|S| > 1`` (positive), on a dense grid from 1e-6 to 1e4 rad/s (trapezoids in ``w``)."""
    w = np.geomspace(1e-6, 1e4, 200001)
    y = _ln_abs_s(np.asarray(L.num[0][0], float), np.asarray(L.den[0][0], float), w)
    return (float(np.trapezoid(np.minimum(y, 0.0), w)), float(np.trapezoid(np.maximum(y, 0.0), w)))


def loop_delay(gyro_delay: float = GYRO_DELAY, hold_delay: float = HOLD_DELAY) -> float:
    """The loop's total delay: the gyro filter's plus the hold's half period, s."""
    return validators.positive("gyro_delay", gyro_delay) + validators.positive("hold_delay", hold_delay)


@dataclass(frozen=True)
class Window:
    """Where the crossover of a balancing loop may sit, rad/s: ``low = factor p``, ``high = budget / delay``."""

    low: float
    high: float
    pole: float
    delay: float
    budget: float
    factor: float

    def where(self, crossover: float) -> str:
        """``"below"``, ``"inside"`` or ``"above"`` the window."""
        return "below" if crossover < self.low else ("above" if crossover > self.high else "inside")


def crossover_window(delay: float | None = None, budget: float = DELAY_PHASE_BUDGET,
                     factor: float = CROSSOVER_FACTOR) -> Window:
    """The window ``[factor p, budget / delay]`` (``delay`` defaults to :func:`loop_delay`)."""
    tau = loop_delay() if delay is None else validators.positive("delay", delay)
    validators.positive("budget", budget)
    validators.positive("factor", factor)
    p = unstable_pole()
    return Window(factor * p, budget / tau, p, tau, budget, factor)


@disk_cached
def crossovers() -> dict[str, float]:
    """Each design's continuous crossover, rad/s (:func:`coursekit.studies.balancing.margins`)."""
    return {d: float(bl.margins(d, None).crossover) for d in DESIGNS}
