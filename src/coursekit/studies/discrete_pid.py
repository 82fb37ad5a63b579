"""Chapter 6's study of one loop: the discrete PID on the identified plants.

Everything chapter 6 shows about one loop is computed here, by pure functions
of the plant, the gains and the sample time; the notebook only calls them, the
tests check them and :mod:`coursekit.views.figures.discrete_pid` draws them.
The loop studied is the sampled-data loop of :mod:`coursekit.sim.loops`
(zero-order hold, the Section 5.4 difference equation, exact between samples),
with one extra choice:

``error_sign``
    ``+1``: the error is ``e = r - y`` (the package's convention, and what the
    firmware's ``updatePID`` computes); ``-1``: ``e = y - r``. The second is
    the same loop with every gain negated. The thesis's plant has a *negative*
    gain, and whether the hardware's sign conventions (IMU axis, motor
    direction pins) match the model's is not in the thesis, so both are
    studied where it matters.

What is here, in the order of the chapter:

* :data:`THESIS_PID`, :data:`PROPELLER_PID` and the requirements
  (:class:`Requirements`) of both sources;
* :func:`derivation_steps`: the Section 5.4 derivation in the symbols
  ``a, b, c``, for the notebook to show;
* :func:`thesis_design_unrounded`: the Section 5.3 design chain without
  rounding, to see where Eq. (102)'s last digits come from;
* :func:`discrete_pid_study` / :func:`twip_thesis_loop`: one loop (response,
  closed-loop poles, step metrics), and :func:`continuous_loop` for the
  continuous design it came from;
* :func:`appendix_ix_loop`: the all-Tustin loop of Apêndice IX.

The sample-time study is in :mod:`coursekit.studies.sample_time`, the
firmware's controller in :mod:`coursekit.studies.firmware`.

Metrics of an unstable loop are reported as ``inf`` (it never settles, its
overshoot and steady-state error are unbounded) rather than computed from a
diverging finite run.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import control
import numpy as np
import sympy as sp

from coursekit import validators
from coursekit.design.discretization import THESIS_SAMPLE_TIME, derive_difference_equation
from coursekit.design.pid import pid_coefficients
from coursekit.metrics import settling_time_peak_error, step_metrics
from coursekit.numerics import siso_polynomials
from coursekit.plants import ROBOT
from coursekit.sim.loops import LoopResult, sampled_data_loop, tustin_pid
from coursekit.sim.poles import loop_poles
from coursekit.sources import cintra2021, teles2019

__all__ = [
    "PROPELLER_PID",
    "PROPELLER_REQUIREMENTS",
    "THESIS_PID",
    "TWIP_REQUIREMENTS",
    "AppendixIXLoop",
    "ContinuousLoop",
    "DerivationSteps",
    "DiscreteLoopStudy",
    "LoopMetrics",
    "Requirements",
    "ThesisDesign",
    "appendix_ix_loop",
    "continuous_loop",
    "derivation_steps",
    "discrete_pid_study",
    "thesis_design_unrounded",
    "tustin_image",
    "twip_thesis_loop",
]

#: cintra2021 Eqs. (86)-(88), ``(K_p, K_i, K_d)`` as printed.
THESIS_PID: tuple[float, float, float] = cintra2021.EQS86_88_PID_GAINS.value
#: teles2019 Section 3.6 (repeated in Section 4.3): ``(K_p, K_i, K_d)`` of the pole-placement PID.
PROPELLER_PID: tuple[float, float, float] = teles2019.SECTION_3_6_PID_GAINS.value

_ERROR_SIGNS = (1, -1)


# --------------------------------------------------------------------------
# the requirements
# --------------------------------------------------------------------------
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
TWIP_REQUIREMENTS = Requirements(cintra2021.SECTION_5_3_SETTLING_TIME.value,
                                 cintra2021.SECTION_5_3_OVERSHOOT.value,
                                 cintra2021.SECTION_5_3_STEADY_STATE_ERROR.value,
                                 cintra2021.SECTION_5_3_SETTLING_TIME.where, strict=("steady_state_error_pct",))
#: teles2019 (Abstract; Section 4.3): overshoot below 40 %, settling time up to 4.0 s.
PROPELLER_REQUIREMENTS = Requirements(teles2019.ABSTRACT_MAX_SETTLING_TIME.value,
                                      teles2019.ABSTRACT_MAX_OVERSHOOT.value,
                                      None, teles2019.ABSTRACT_MAX_SETTLING_TIME.where, strict=("overshoot_pct",))


# --------------------------------------------------------------------------
# validation, shared by the studies of chapter 6
# --------------------------------------------------------------------------
def _error_sign(value: object) -> int:
    return validators.sign("error_sign", value, "+1 (e = r - y) or -1 (e = y - r)")


def _signed(gains: tuple[float, float, float], error_sign: int) -> tuple[float, float, float]:
    return tuple(error_sign * g for g in gains)  # type: ignore[return-value]


def _twip_version(version: object) -> str:
    if not isinstance(version, str) or version not in ROBOT.versions:
        raise ValueError(f"version must be one of {tuple(ROBOT.versions)}, got {version!r}")
    return version


# --------------------------------------------------------------------------
# the Section 5.4 derivation, in the symbols a, b, c
# --------------------------------------------------------------------------
_A, _B, _C = sp.symbols("a b c")


@dataclass(frozen=True)
class DerivationSteps:
    """The Section 5.4 derivation as the chapter shows it, step by step (SymPy expressions).

    From :func:`coursekit.design.discretization.derive_difference_equation`, with
    the integral operator factored, ``C(z)`` written term by term, and the last
    three steps written in the symbols ``a, b, c`` instead of their expressions
    (``coefficients`` gives those).
    """

    continuous: Any
    """Eq. (3): ``C(s)``."""
    integral_approximation: Any
    """Eq. (90): the operator that replaces ``1/s`` (Tustin), factored."""
    derivative_approximation: Any
    """Eq. (91): the operator that replaces ``s`` in the derivative term (backward difference)."""
    term_by_term: Any
    """Eq. (92): ``C(z)`` as the sum of the three discretized terms, each factored."""
    controller_z_rational: Any
    """Eq. (93): ``C(z)`` over the common denominator."""
    denominator: Any
    """The common denominator ``z^2 - z``."""
    coefficients: tuple[Any, Any, Any]
    """Eqs. (94)-(96): ``(a, b, c)`` in ``K_p, K_i, K_d, T``."""
    controller_z_inverse: Any
    """Eq. (97): ``C`` in powers of ``z^{-1}``, in the symbols ``a, b, c``."""
    cross_multiplied: Any
    """Eq. (98), in the symbols ``a, b, c``."""
    difference_equation: Any
    """Eq. (101), in the symbols ``a, b, c``."""


def derivation_steps() -> DerivationSteps:
    """The steps of :func:`coursekit.design.discretization.derive_difference_equation` the chapter shows."""
    d = derive_difference_equation()

    def in_abc(expr: Any) -> Any:
        return expr.xreplace({d.a: _A, d.b: _B}).subs(d.c, _C)

    return DerivationSteps(
        continuous=d.continuous,
        integral_approximation=sp.factor(d.integral_approximation),
        derivative_approximation=d.derivative_approximation,
        term_by_term=sp.Add(*[sp.factor(term) for term in d.controller_z.args]),
        controller_z_rational=d.controller_z_rational,
        denominator=d.denominator,
        coefficients=d.coefficients(),
        controller_z_inverse=in_abc(d.controller_z_inverse),
        cross_multiplied=in_abc(d.cross_multiplied),
        difference_equation=in_abc(d.difference_equation),
    )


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


def thesis_design_unrounded(overshoot_pct: float = TWIP_REQUIREMENTS.overshoot_pct,
                            settling_time: float = TWIP_REQUIREMENTS.settling_time,
                            pi_zero: float = cintra2021.EQ80_PI_ZERO.value) -> ThesisDesign:
    """Eqs. (66)-(88) without intermediate rounding, on Eq. (64) computed from Table 3.

    Design pole from Eqs. (66)-(68); the PD zero from the angle condition for
    a negative-gain plant, ``arg((P_d + z_c) G(P_d)) = 0`` (Eq. (71)); the PI zero
    fixed at 0.1 (Apêndice X overrides the computed one); the gain from the
    magnitude condition (Eq. (81)); then ``K_d = K``, ``K_p = K (z_c + z_i)``,
    ``K_i = K z_c z_i`` (Eq. (85)).
    """
    os_ = validators.positive("overshoot_pct", overshoot_pct)
    ts = validators.positive("settling_time", settling_time)
    zi = validators.positive("pi_zero", pi_zero)
    lnos = math.log(os_ / 100.0)
    zeta = -lnos / math.sqrt(math.pi**2 + lnos**2)
    wn = 4.0 / (zeta * ts)
    pd = complex(-zeta * wn, wn * math.sqrt(1.0 - zeta**2))
    G = ROBOT.transfer_function("published")
    g_pd = complex(G(pd))
    theta = -np.angle(g_pd)  # the angle (P_d + z_c) must contribute
    zc = float(pd.imag / math.tan(theta) - pd.real)
    K = float(1.0 / abs((pd + zc) * ((pd + zi) / pd) * g_pd))
    return ThesisDesign(zeta, wn, pd, zc, zi, K, K * (zc + zi), K * zc * zi, K)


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
    cancellation pins in place (see :class:`coursekit.sim.poles.LoopPoles`);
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
    g = validators.gain_triple(gains)
    sign = _error_sign(error_sign)
    T = validators.sample_time(sample_time)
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
    return discrete_pid_study(ROBOT.transfer_function(v), gains, sample_time, t_final, error_sign=error_sign,
                              label=v)


# --------------------------------------------------------------------------
# the continuous loop
# --------------------------------------------------------------------------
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


def _poly(plant: control.TransferFunction) -> tuple[np.ndarray, np.ndarray]:
    return siso_polynomials(plant, allow_zero_numerator=True)


def _continuous_char(plant: control.TransferFunction, gains: tuple[float, float, float],
                     sign: int) -> tuple[np.ndarray, np.ndarray, bool]:
    """Characteristic polynomial ``s den + sign (K_d s^2 + K_p s + K_i) num`` (or divided by s)."""
    num, den = _poly(plant)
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
    g = validators.gain_triple(gains)
    sign = _error_sign(error_sign)
    tf_ = validators.positive("t_final", t_final)
    if isinstance(n_points, bool) or not isinstance(n_points, int) or n_points < 2:
        raise ValueError(f"n_points must be an integer >= 2, got {n_points!r}")
    char, open_num, cancelled = _continuous_char(plant, g, sign)
    if char.size < 2:
        raise ValueError("gains: the closed loop has no poles (degenerate characteristic polynomial)")
    poles = np.roots(char)
    open_den = np.polymul([1.0, 0.0], _poly(plant)[1])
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
# Apêndice IX: everything mapped with Tustin
# --------------------------------------------------------------------------
def tustin_image(s_poles: Sequence[complex] | np.ndarray, sample_time: float) -> np.ndarray:
    """Where Tustin's map sends continuous poles: ``z = (1 + sT/2) / (1 - sT/2)``."""
    T = validators.sample_time(sample_time)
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
    g = validators.gain_triple(gains)
    T = validators.sample_time(sample_time)
    tf_ = validators.positive("t_final", t_final)
    G = ROBOT.transfer_function(v)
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
