"""Chapter 8's study: state space, controllability, pole placement and LQR on the two plants.

The propeller pendulum (teles2019) has two states, ``x = (theta, theta')``, input the
motor voltage and output the angle; its matrices come from the SymPy model
(:func:`coursekit.models.propeller.state_space`) with the *identified* parameters
(:class:`coursekit.params.PropellerPendulumParams`). The robot (cintra2021) has the four
states of :func:`coursekit.models.twip_statespace.state_space`. What this module computes:

* :func:`transfer_function_check`: the state-space model against the identified transfer
  function (``control.ss2tf``) and the round trip ``tf2ss -> ss2tf``;
* :func:`controllability_by_hand`: ``[B, AB, ..., A^(n-1) B]`` built column by column;
  :func:`two_pendulums`: two identical pendulums on one voltage, an uncontrollable pair;
* :func:`pole_placement`: ``u = -K x`` from a requirement (overshoot, settling time), by
  matching ``det(sI - A + B K)`` with the target in SymPy, by Ackermann's formula and by
  ``control.place``, with the reference gain ``Nbar``;
* :func:`riccati_by_hand`: the continuous algebraic Riccati equation solved in SymPy for the
  two-state case (the positive-definite root), ``K = R^-1 B' P``; :func:`bryson_weights`,
  :func:`r_sweep` (closed-loop poles as ``R`` changes);
* :func:`robot_lqr`: the discrete LQR at 5 ms of chapter 10 (:mod:`coursekit.studies.balancing_lqr`);
* :func:`sampled_state_feedback`, :func:`propeller_loops`, :func:`robot_release`: the
  discrete state feedback in the sampled loop (the plant held by a zero-order hold), as a
  recursion ``x[k+1] = Ad x[k] + Bd u[k]``.

Bad input raises :class:`ValueError` naming the parameter.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache

import control
import numpy as np
import sympy as sp

from coursekit.models.diskcache import disk_cached
from coursekit import validators
from coursekit.design import lqr
from coursekit.design.pole_placement import design_poles
from coursekit.design.state_feedback import ackermann, controllability_matrix, reference_gain
from coursekit.metrics import StepMetrics, step_metrics
from coursekit.models import propeller as pm
from coursekit.models import twip_statespace
from coursekit.plants import PROPELLER
from coursekit.sim.zoh import zoh_matrices
from coursekit.sources import cintra2021
from coursekit.studies import balancing_lqr
from coursekit.studies.propeller_tuning import DESIGN_OVERSHOOT_PCT, DESIGN_SETTLING_TIME

__all__ = [
    "OVERSHOOT_PCT",
    "PROPELLER_MAXIMA",
    "PROPELLER_SAMPLE_TIME",
    "R_FACTORS",
    "ROBOT_SAMPLE_TIME",
    "SETTLING_TIME",
    "PolePlacement",
    "PropellerLoops",
    "RiccatiSolution",
    "RobotRelease",
    "SampledRun",
    "TransferFunctionCheck",
    "bryson_weights",
    "characteristic_polynomial",
    "controllability_by_hand",
    "discrete_reference_gain",
    "pole_placement",
    "propeller_controllability_symbolic",
    "propeller_lqr",
    "propeller_loops",
    "propeller_matrices",
    "propeller_system",
    "r_sweep",
    "riccati_by_hand",
    "robot_lqr",
    "robot_release",
    "robot_system",
    "sampled_state_feedback",
    "transfer_function_check",
    "two_pendulums",
]

#: The requirement the propeller's pole placement is designed for (chapter 12's course designs).
OVERSHOOT_PCT = DESIGN_OVERSHOOT_PCT
SETTLING_TIME = DESIGN_SETTLING_TIME
#: Bryson's rule for the propeller: the largest acceptable angle (rad), rate (rad/s) and voltage (V),
#: all deviations from the operating point.
PROPELLER_MAXIMA = {"angle": math.radians(10.0), "angular_rate": 1.0, "voltage": 2.0}
#: The propeller's loop period (the rate chapter 6 chooses for it) and the robot's (the firmware's).
PROPELLER_SAMPLE_TIME = PROPELLER.default_sample_time
ROBOT_SAMPLE_TIME = cintra2021.SECTION_5_4_SAMPLE_TIME.value
#: The factors R is multiplied by in :func:`r_sweep` (R = factor x Bryson's R).
R_FACTORS = tuple(float(f) for f in np.geomspace(1e-3, 1e3, 61))

_STATES = ("angle", "angular_rate")
k1, k2 = sp.symbols("k_1 k_2", real=True)
s = pm.s


# ----------------------------------------------------------------------- the two models
def propeller_matrices() -> tuple[sp.Matrix, sp.Matrix, sp.Matrix, sp.Matrix]:
    """``(A, B, C, D)`` of the propeller in its physical symbols (``J, c, m, g, L, K``)."""
    return pm.state_space(0)


def propeller_system() -> control.StateSpace:
    """The propeller's state-space model with the identified parameters, named states."""
    values = pm.numeric_values()
    A, B, C, D = (np.array(M.subs(values).evalf(), dtype=float) for M in propeller_matrices())
    return control.ss(A, B, C, D, states=list(_STATES), inputs=["voltage"], outputs=["angle"],
                      name="propeller (identified)")


def robot_system() -> control.StateSpace:
    """The robot's four-state model (wheel-acceleration input, tilt output)."""
    return twip_statespace.state_space()


@dataclass(frozen=True)
class TransferFunctionCheck:
    """``ss2tf`` of the state-space model beside the identified transfer function."""

    numerator: tuple[float, ...]          # from ss2tf, monic denominator
    denominator: tuple[float, ...]
    reference_numerator: tuple[float, ...]
    reference_denominator: tuple[float, ...]
    gap: float                            # largest coefficient difference
    round_trip_gap: float                 # tf -> tf2ss -> ss2tf, against the tf


def _coefficients(tf: control.TransferFunction) -> tuple[np.ndarray, np.ndarray]:
    num = np.trim_zeros(np.asarray(tf.num[0][0], dtype=float), "f")
    den = np.asarray(tf.den[0][0], dtype=float)
    keep = np.flatnonzero(np.abs(num) > 1e-12 * max(1.0, float(np.max(np.abs(num)))))
    num = num[keep[0]:] if keep.size else np.zeros(1)
    return num / den[0], den / den[0]


def _gap(a: tuple[np.ndarray, np.ndarray], b: tuple[np.ndarray, np.ndarray]) -> float:
    return max(float(np.max(np.abs(x - y))) if x.shape == y.shape else math.inf for x, y in zip(a, b))


def transfer_function_check() -> TransferFunctionCheck:
    """The propeller's ``C (sI - A)^-1 B + D`` (``control.ss2tf``) against its identified
    transfer function, and the round trip through ``control.tf2ss``."""
    ours = _coefficients(control.ss2tf(propeller_system()))
    G = PROPELLER.transfer_function("identified")
    ref = _coefficients(G)
    back = _coefficients(control.ss2tf(control.tf2ss(G)))
    def floats(c: np.ndarray) -> tuple[float, ...]:
        return tuple(float(v) for v in c)

    return TransferFunctionCheck(floats(ours[0]), floats(ours[1]), floats(ref[0]), floats(ref[1]),
                                 _gap(ours, ref), _gap(back, ref))


# ----------------------------------------------------------------------- controllability
def controllability_by_hand(sys: control.StateSpace) -> np.ndarray:
    """``[B, AB, ..., A^(n-1) B]`` of a single-input model, column by column."""
    if not isinstance(sys, control.StateSpace):
        raise ValueError(f"sys must be a control.StateSpace, got {type(sys).__name__}")
    if sys.ninputs != 1:
        raise ValueError(f"sys must have one input, got {sys.ninputs}")
    return controllability_matrix(sys.A, sys.B)


def propeller_controllability_symbolic() -> sp.Matrix:
    """``[B, AB]`` of the propeller in its physical symbols."""
    A, B, _, _ = propeller_matrices()
    return sp.Matrix.hstack(B, A * B)


def two_pendulums() -> control.StateSpace:
    """Two identical propeller pendulums driven by the same voltage (four states)."""
    one = propeller_system()
    Z = np.zeros((2, 2))
    A = np.block([[one.A, Z], [Z, one.A]])
    B = np.vstack([one.B, one.B])
    C = np.hstack([one.C, np.zeros((1, 2))])
    return control.ss(A, B, C, 0, states=["angle_1", "rate_1", "angle_2", "rate_2"], inputs=["voltage"],
                      outputs=["angle_1"], name="two pendulums, one voltage")


# ----------------------------------------------------------------------- pole placement
def characteristic_polynomial() -> sp.Expr:
    """``det(sI - A + B K)`` of the propeller with ``K = [k_1, k_2]``, physical symbols."""
    A, B, _, _ = propeller_matrices()
    K = sp.Matrix([[k1, k2]])
    return sp.expand((s * sp.eye(2) - A + B * K).det())


@dataclass(frozen=True)
class PolePlacement:
    """The propeller's state feedback for a requirement, computed three ways."""

    overshoot_pct: float
    settling_time: float
    poles: tuple[complex, complex]
    target: tuple[float, float]           # (q1, q0) of s^2 + q1 s + q0
    K_hand: tuple[float, float]           # SymPy coefficient matching
    K_ackermann: tuple[float, float]
    K_place: tuple[float, float]          # control.place
    nbar: float
    closed_loop_poles: tuple[complex, complex]


@disk_cached
def pole_placement(overshoot_pct: float = OVERSHOOT_PCT, settling_time: float = SETTLING_TIME) -> PolePlacement:
    """``u = Nbar r - K x`` on the identified propeller with the dominant pair of the requirement
    (:func:`coursekit.design.pole_placement.design_poles`)."""
    poles = design_poles(overshoot_pct, settling_time)
    q1, q0 = (float(c) for c in np.real(np.poly(poles))[1:])
    sys = propeller_system()
    values = pm.numeric_values()
    char = sp.Poly(characteristic_polynomial().subs(values), s).all_coeffs()
    sol = sp.solve([sp.Eq(char[1], q1), sp.Eq(char[2], q0)], [k1, k2], dict=True)[0]
    hand = (float(sol[k1]), float(sol[k2]))
    ack = tuple(float(v) for v in ackermann(sys.A, sys.B, poles))
    placed = tuple(float(v) for v in np.atleast_2d(control.place(sys.A, sys.B, poles))[0])
    nbar = reference_gain(sys.A, sys.B, sys.C, hand)
    cl = np.linalg.eigvals(sys.A - sys.B @ np.array([hand]))
    cl = tuple(sorted((complex(p) for p in cl), key=lambda p: p.imag))
    return PolePlacement(float(overshoot_pct), float(settling_time), tuple(sorted(poles, key=lambda p: p.imag)),
                         (q1, q0), hand, ack, placed, float(nbar), cl)  # type: ignore[arg-type]


# ----------------------------------------------------------------------- LQR
def bryson_weights(maxima: Mapping[str, float] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``(Q, R)`` for the propeller by Bryson's rule: ``1 / (largest acceptable value)^2``."""
    m = dict(PROPELLER_MAXIMA if maxima is None else maxima)
    missing = [k for k in (*_STATES, "voltage") if k not in m]
    if missing:
        raise ValueError(f"maxima must give {missing}")
    vals = [validators.positive(f"maxima[{k!r}]", m[k]) for k in (*_STATES, "voltage")]
    return np.diag([1.0 / v**2 for v in vals[:2]]), np.array([[1.0 / vals[2] ** 2]])


@dataclass(frozen=True)
class RiccatiSolution:
    """The CARE of the propeller solved in SymPy."""

    P: np.ndarray                          # the positive-definite solution
    K: tuple[float, float]                 # R^-1 B' P
    solutions: tuple[np.ndarray, ...]      # every real symmetric solution SymPy found
    residual: float                        # |A'P + PA - P B R^-1 B'P + Q|, largest entry


def _rational(x: float) -> sp.Rational:
    return sp.nsimplify(float(x), rational=True)


@disk_cached
def riccati_by_hand(Q: object = None, R: object = None) -> RiccatiSolution:
    """Solve ``A'P + P A - P B R^-1 B' P + Q = 0`` for a symmetric ``P`` in SymPy (the three
    entries of the 2 x 2 case), keep the positive-definite root and return ``K = R^-1 B' P``.
    ``Q``, ``R`` default to :func:`bryson_weights`."""
    Qd, Rd = bryson_weights()
    Qn = np.asarray(Qd if Q is None else Q, dtype=float)
    Rn = np.asarray(Rd if R is None else R, dtype=float).reshape(1, 1)
    if Qn.shape != (2, 2) or not np.allclose(Qn, Qn.T) or np.min(np.linalg.eigvalsh(Qn)) < 0:
        raise ValueError(f"Q must be a symmetric positive semi-definite 2 x 2 matrix, got {Qn.tolist()}")
    if not Rn[0, 0] > 0:
        raise ValueError(f"R must be positive, got {Rn[0, 0]}")
    sys = propeller_system()
    A = sp.Matrix(2, 2, [_rational(v) for v in sys.A.flat])
    B = sp.Matrix(2, 1, [_rational(v) for v in sys.B.flat])
    Qs = sp.Matrix(2, 2, [_rational(v) for v in Qn.flat])
    Rs = sp.Matrix([[_rational(Rn[0, 0])]])
    p11, p12, p22 = sp.symbols("p_11 p_12 p_22", real=True)
    P = sp.Matrix([[p11, p12], [p12, p22]])
    E = A.T * P + P * A - P * B * Rs.inv() * B.T * P + Qs
    found = sp.solve([E[0, 0], E[0, 1], E[1, 1]], [p11, p12, p22], dict=True)
    sols = tuple(np.array(P.subs(f).evalf(30), dtype=float) for f in found)
    definite = [M for M in sols if np.all(np.linalg.eigvalsh(M) > 0)]
    if len(definite) != 1:
        raise ValueError(f"Q, R: expected one positive-definite solution, found {len(definite)}")
    Pn = definite[0]
    K = (np.linalg.inv(Rn) @ sys.B.T @ Pn).reshape(-1)
    res = sys.A.T @ Pn + Pn @ sys.A - Pn @ sys.B @ np.linalg.inv(Rn) @ sys.B.T @ Pn + Qn
    return RiccatiSolution(Pn, (float(K[0]), float(K[1])), sols, float(np.max(np.abs(res))))


def propeller_lqr(r_factor: float = 1.0) -> lqr.StateFeedbackDesign:
    """``control.lqr`` on the propeller with Bryson's weights, ``R`` multiplied by ``r_factor``."""
    f = validators.positive("r_factor", r_factor)
    Q, R = bryson_weights()
    return lqr.lqr_gains(propeller_system(), Q, R * f)


@disk_cached
def r_sweep(factors: Sequence[float] = R_FACTORS) -> np.ndarray:
    """The propeller's closed-loop LQR poles for ``R = factor x R_Bryson``: shape ``(len, 2)``,
    the upper pole first."""
    if len(factors) == 0:
        raise ValueError("factors must not be empty")
    rows = []
    for f in factors:
        p = propeller_lqr(f).poles
        rows.append(sorted(p, key=lambda z: -z.imag))
    return np.array(rows, dtype=complex)


@lru_cache(maxsize=2)
def robot_lqr(discrete: bool = True) -> lqr.StateFeedbackDesign:
    """The robot's LQR of chapter 10: Bryson's rule (:data:`coursekit.studies.balancing_lqr.MAXIMA`),
    discrete at 5 ms (``control.dlqr`` on the model held and sampled) or continuous."""
    return balancing_lqr.lqr_design(discrete)


# ----------------------------------------------------------------------- the sampled loop
@dataclass(frozen=True)
class SampledRun:
    """One run of discrete state feedback on a held, sampled plant: ``t`` the sample instants,
    ``x`` the states there (rows), ``u`` the held commands, ``y = C x``."""

    t: np.ndarray
    x: np.ndarray
    u: np.ndarray
    y: np.ndarray


def sampled_state_feedback(sys: control.StateSpace, K: object, sample_time: float, t_final: float, *,
                           nbar: float = 0.0, reference: float = 0.0,
                           initial_state: Sequence[float] | None = None) -> SampledRun:
    """``u[k] = nbar r - K x[k]`` held for one period on the continuous ``sys``, sampled exactly
    (``x[k+1] = Ad x[k] + Bd u[k]``, :func:`coursekit.sim.zoh.zoh_matrices`)."""
    if not isinstance(sys, control.StateSpace) or not sys.isctime(strict=True):
        raise ValueError("sys must be a continuous-time control.StateSpace")
    n = sys.nstates
    Kn = np.asarray(K, dtype=float).reshape(-1)
    if Kn.shape != (n,) or not np.all(np.isfinite(Kn)):
        raise ValueError(f"K must be {n} finite numbers")
    T = validators.sample_time(sample_time)
    tf = validators.positive("t_final", t_final)
    steps = int(math.floor(tf / T + 1e-9))
    if steps < 1:
        raise ValueError(f"t_final must be at least one sample time ({T}), got {tf}")
    x = np.zeros(n) if initial_state is None else np.asarray(initial_state, dtype=float).reshape(-1)
    if x.shape != (n,):
        raise ValueError(f"initial_state must be {n} numbers")
    Ad, Bd = zoh_matrices(np.asarray(sys.A, dtype=float), np.asarray(sys.B, dtype=float).reshape(-1), T)
    r = validators.real("reference", reference) * validators.real("nbar", nbar)
    X, U = np.empty((steps + 1, n)), np.empty(steps + 1)
    for k in range(steps + 1):
        X[k] = x
        U[k] = r - Kn @ x
        x = Ad @ x + Bd * U[k]
    t = np.arange(steps + 1) * T
    return SampledRun(t, X, U, X @ np.asarray(sys.C, dtype=float)[0])


def discrete_reference_gain(sysd: control.StateSpace, K: object) -> float:
    """``Nbar = 1 / (C (I - Ad + Bd K)^-1 Bd)``: unit final value of the sampled loop."""
    Kn = np.asarray(K, dtype=float).reshape(1, -1)
    M = np.eye(sysd.nstates) - sysd.A + sysd.B @ Kn
    dc = float((sysd.C @ np.linalg.solve(M, sysd.B))[0, 0])
    if dc == 0.0:
        raise ValueError("K: the sampled loop has zero DC gain")
    return 1.0 / dc


@dataclass(frozen=True)
class PropellerLoops:
    """The propeller's pole-placement design run three ways on a unit step of the reference."""

    sample_time: float
    continuous: tuple[np.ndarray, np.ndarray]     # (t, theta) of the continuous design
    emulated: SampledRun                          # the continuous K and Nbar, held at T
    discrete: SampledRun                          # K placed at z = exp(p T), discrete Nbar
    K_discrete: tuple[float, float]
    nbar_discrete: float
    emulated_final: float                         # C x* at the emulated loop's fixed point
    z_poles: tuple[complex, complex]
    metrics: dict[str, StepMetrics]


@lru_cache(maxsize=4)
def propeller_loops(sample_time: float = PROPELLER_SAMPLE_TIME, t_final: float = 4.0) -> PropellerLoops:
    """The continuous design, the same gains held at ``sample_time`` (emulation), and the design
    redone for the sampled plant (poles ``z = exp(p T)``), each on a unit reference step."""
    T = validators.sample_time(sample_time)
    sys = propeller_system()
    pp = pole_placement()
    cl = control.ss(sys.A - sys.B @ np.array([pp.K_hand]), sys.B * pp.nbar, sys.C, 0)
    tc = np.linspace(0.0, t_final, 2001)
    yc = np.asarray(control.step_response(cl, tc).outputs, dtype=float).reshape(-1)
    emulated = sampled_state_feedback(sys, pp.K_hand, T, t_final, nbar=pp.nbar, reference=1.0)
    sysd = control.sample_system(sys, T, method="zoh")
    z = tuple(complex(np.exp(p * T)) for p in pp.poles)
    Kd = lqr.place_gains(sysd, z).K[0]
    nbar_d = discrete_reference_gain(sysd, Kd)
    discrete = sampled_state_feedback(sys, Kd, T, t_final, nbar=nbar_d, reference=1.0)
    metrics = {"continuous": step_metrics(tc, yc, 1.0),
               "emulated": step_metrics(emulated.t, emulated.y, 1.0),
               "discrete": step_metrics(discrete.t, discrete.y, 1.0)}
    Ke = np.array([pp.K_hand])
    fixed = np.linalg.solve(np.eye(2) - sysd.A + sysd.B @ Ke, sysd.B * pp.nbar)
    return PropellerLoops(T, (tc, yc), emulated, discrete, (float(Kd[0]), float(Kd[1])), float(nbar_d),
                          float((sysd.C @ fixed)[0, 0]), z, metrics)  # type: ignore[arg-type]


@dataclass(frozen=True)
class RobotRelease:
    """The robot's discrete LQR from an initial tilt, in the sampled loop at 5 ms."""

    tilt_deg: float
    run: SampledRun
    peak_acceleration: float          # largest |u|, rad/s^2 (it is the first command)
    settling_time: float              # last time |tilt| is above 2 % of the initial tilt, s
    wheel_peak: float                 # largest |wheel angle|, rad
    radius: float                     # largest |z| of the closed loop


def _settling(t: np.ndarray, y: np.ndarray, band: float) -> float:
    outside = np.flatnonzero(np.abs(y) > band)
    if outside.size == 0:
        return 0.0
    if outside[-1] == y.size - 1:
        return math.inf
    return float(t[outside[-1] + 1])


@lru_cache(maxsize=4)
def robot_release(tilt_deg: float = 5.0, t_final: float = 6.0) -> RobotRelease:
    """The chapter's discrete LQR (:func:`robot_lqr`) on the four-state model released from
    ``tilt_deg`` at rest."""
    tilt = math.radians(validators.real("tilt_deg", tilt_deg))
    d = robot_lqr()
    run = sampled_state_feedback(robot_system(), d.K[0], ROBOT_SAMPLE_TIME, t_final,
                                 initial_state=(tilt, 0.0, 0.0, 0.0))
    return RobotRelease(float(tilt_deg), run, float(np.max(np.abs(run.u))),
                        _settling(run.t, run.x[:, 0], 0.02 * abs(tilt)), float(np.max(np.abs(run.x[:, 2]))),
                        float(np.max(np.abs(d.poles))))
