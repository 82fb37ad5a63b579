"""State feedback and state estimation for multi-state models: pole placement, LQR, Kalman.

The plant is a :class:`control.StateSpace` with named states, for the robot
:func:`coursekit.models.twip_statespace.state_space` (tilt, tilt rate, wheel angle,
wheel rate; input the wheel acceleration relative to the chassis). The law is
``u = -K x``; the discrete designs sample the plant with a zero-order hold
(:func:`control.sample_system`, ``"zoh"``), as the firmware's loop holds its
command for one period.

* :func:`place_gains` ``K`` with ``eig(A - B K)`` at chosen poles (s or z).
* :func:`lqr_gains`, :func:`dlqr_gains`: ``K`` minimising
  ``J = integral (x'Q x + u'R u) dt`` (continuous) or ``sum_k (x_k'Q x_k + u_k'R u_k)``
  (discrete, the *same* ``Q``, ``R`` per sample, so that as the period ``T -> 0``
  the discrete cost is ``1/T`` times the continuous one and the gains tend to the
  continuous gains; :func:`gain_gap` measures that).
* :func:`kalman_gain` (steady-state Kalman filter) and :func:`observer_gain`
  (pole placement on the dual), both in the **current (filtered) form**::

      x^-_k = Ad x^_{k-1} + Bd u_{k-1}            prediction
      x^_k  = x^-_k + L (y_k - C x^-_k)           correction with the newest sample

  whose error ``e_k = x_k - x^_k`` obeys ``e_k = (I - L C) Ad e_{k-1}`` (noise apart),
  so the estimator's poles are ``eig(Ad - L C Ad)``. The predictor form
  ``x^_{k+1|k} = Ad x^_{k|k-1} + Bd u_k + Lp (y_k - C x^_{k|k-1})`` has ``Lp = Ad L``
  (given as ``predictor_gain``; it is what :func:`control.dlqe` returns).
* :func:`integral_augmented` adds the integral of one output as a state.

**What the LQR weights mean for the robot.** ``Q = diag(q_tilt, q_rate, q_wheel, q_speed)``
and ``R = r``. ``q_tilt`` is the price of leaning: raise it and the robot stays
more upright, by driving its wheels harder under the chassis. ``q_wheel`` is the
price of wandering from where it started (the wheel angle is the distance rolled,
``R phi``, once upright): raise it and the robot rolls back more firmly to where
it started after a push, at the price of larger leans on the way. ``q_rate`` and
``q_speed`` damp the motions. ``r`` is the price of asking the motors for wheel
acceleration: raise it and the design is gentler (slower poles, smaller gains,
less risk of a stepper skipping steps), at the cost of larger and longer
excursions. Only ratios matter: scaling ``Q`` and ``R`` together leaves ``K``.
A practical start is Bryson's rule, ``Q_ii = 1 / (largest acceptable x_i)^2``,
``R = 1 / (largest acceptable u)^2`` (:func:`example_robot_lqr`).

Bad input raises :class:`ValueError` naming the argument: a ``Q`` that is not
symmetric positive semi-definite, an ``R`` (or ``measurement_noise``) that is not
positive definite, shapes that do not match, an uncontrollable pair (naming the
state combinations the input cannot move) or an unobservable one (naming the
states the outputs cannot see), a non-positive or non-finite ``sample_time``,
poles not closed under conjugation or repeated more often than the inputs (for
an observer: the outputs) allow.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import control
import numpy as np
from scipy import linalg

from coursekit import validators
from coursekit.design.loops import target_poles
from coursekit.models import twip_statespace
from coursekit.sources import cintra2021

__all__ = [
    "EstimatorDesign",
    "IntegralAugmentation",
    "RobotLQRExample",
    "StateFeedbackDesign",
    "dlqr_gains",
    "example_robot_lqr",
    "gain_gap",
    "integral_augmented",
    "kalman_gain",
    "lqr_gains",
    "observer_gain",
    "place_gains",
    "uncontrollable_directions",
    "unobservable_directions",
]

_RANK_TOL = 1e-9        # relative size below which a new Krylov direction counts as zero
_BOUNDARY_TOL = 1e-7    # how close to the imaginary axis / unit circle a mode is "on" it


# ----------------------------------------------------------------------- results
@dataclass(frozen=True, eq=False)
class StateFeedbackDesign:
    """A gain ``K`` (``u = -K x``), the closed-loop poles (in s or z) and what was asked."""

    method: str                       # "place", "lqr" or "dlqr"
    K: np.ndarray                     # inputs x states
    poles: np.ndarray                 # eig(A - B K), sorted by real part
    domain: str                       # "s" (continuous) or "z" (discrete)
    sample_time: float | None
    sys: control.StateSpace           # the model the gain is for (the sampled one if discrete)
    requested_poles: np.ndarray | None = None
    Q: np.ndarray | None = None
    R: np.ndarray | None = None
    P: np.ndarray | None = None       # the Riccati solution (LQR)

    @property
    def state_names(self) -> tuple[str, ...]:
        return tuple(self.sys.state_labels)

    def riccati_residual(self) -> float:
        """Relative residual of the CARE/DARE with this ``K`` (``nan`` for pole placement)."""
        if self.P is None or self.Q is None or self.R is None:
            return math.nan
        A, B, P, K = self.sys.A, self.sys.B, self.P, self.K
        if self.domain == "s":
            terms = [A.T @ P, P @ A, -K.T @ self.R @ K, self.Q]   # A'P + PA - P B R^-1 B'P + Q
        else:                                                    # A'PA - P - A'PB K + Q
            terms = [A.T @ P @ A, -P, -A.T @ P @ B @ K, self.Q]
        scale = max(float(np.linalg.norm(t)) for t in terms)
        return float(np.linalg.norm(sum(terms))) / scale


@dataclass(frozen=True, eq=False)
class EstimatorDesign:
    """A current-form estimator gain ``L`` (see the module docstring), its poles and what was asked."""

    method: str                       # "kalman" or "observer"
    L: np.ndarray                     # states x outputs
    predictor_gain: np.ndarray        # Ad L
    poles: np.ndarray                 # eig(Ad - L C Ad), in z
    sample_time: float
    sys: control.StateSpace           # the sampled model
    requested_poles: np.ndarray | None = None
    process_noise: np.ndarray | None = None       # G Qn G', per sample
    measurement_noise: np.ndarray | None = None
    P: np.ndarray | None = None       # steady prior covariance (Kalman)


@dataclass(frozen=True, eq=False)
class IntegralAugmentation:
    """``sys`` with one more state, the integral of output ``output_index``.

    ``reference_input`` ``E`` enters a reference ``r`` as ``x' = A x + B u + E r``
    (``xi' = y_i - r``), so a stabilising ``K`` of the augmented model drives
    ``y_i`` to ``r`` with no steady error under constant disturbances.
    """

    sys: control.StateSpace
    output_index: int
    output_name: str
    state_name: str
    reference_input: np.ndarray


# ----------------------------------------------------------------------- checks
def _state_space(name: str, sys: object, continuous: bool = False) -> control.StateSpace:
    if not isinstance(sys, control.StateSpace):
        raise ValueError(f"{name} must be a control.StateSpace, got {type(sys).__name__}")
    if sys.nstates < 1 or sys.ninputs < 1:
        raise ValueError(f"{name} must have at least one state and one input")
    if continuous and not sys.isctime(strict=True):
        raise ValueError(f"{name} must be continuous-time (it is sampled here), got dt={sys.dt}")
    if not all(np.all(np.isfinite(M)) for M in (sys.A, sys.B, sys.C, sys.D)):
        raise ValueError(f"{name} must have finite matrices")
    return sys


def _matrix(name: str, value: object, shape: tuple[int, int]) -> np.ndarray:
    try:
        M = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a numeric matrix: {exc}") from exc
    M = M.reshape(1, 1) if M.ndim == 0 and shape == (1, 1) else M
    if M.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got {M.shape}")
    if not np.all(np.isfinite(M)):
        raise ValueError(f"{name} must be finite")
    return M


def _symmetric(name: str, value: object, size: int, definite: bool) -> np.ndarray:
    M = _matrix(name, value, (size, size))
    scale = max(1.0, float(np.max(np.abs(M))))
    if np.max(np.abs(M - M.T)) > 1e-10 * scale:
        raise ValueError(f"{name} must be symmetric")
    M = (M + M.T) / 2
    eig = np.linalg.eigvalsh(M)
    if definite and not eig[0] > 1e-12 * max(abs(eig[-1]), np.finfo(float).tiny):
        raise ValueError(f"{name} must be positive definite, smallest eigenvalue {eig[0]:.3g}")
    if not definite and eig[0] < -1e-10 * scale:
        raise ValueError(f"{name} must be positive semi-definite, smallest eigenvalue {eig[0]:.3g}")
    return M


def _krylov_basis(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """An orthonormal basis of ``span[B, AB, A^2 B, ...]``, built one orthogonalised block at a
    time (better conditioned than the rank of ``[B, AB, ...]``, even for a sampled ``Ad ~ I``)."""
    n = A.shape[0]
    Q = np.zeros((n, 0))
    size = float(np.linalg.norm(B, 2))
    block, scale = (B / size if size > 0 else B), 1.0          # the range of B, at unit size
    while Q.shape[1] < n:
        for _ in range(2):                                     # Gram-Schmidt twice
            block = block - Q @ (Q.T @ block)
        U, S, _ = np.linalg.svd(block, full_matrices=False)
        new = U[:, S > _RANK_TOL * scale]
        if new.shape[1] == 0:
            break
        Q = np.hstack([Q, new])
        block, scale = A @ new, max(float(np.linalg.norm(A, 2)), np.finfo(float).tiny)
    return Q


def _complement(Q: np.ndarray) -> np.ndarray:
    """Rows spanning the orthogonal complement of ``Q``'s columns, in reduced row-echelon form."""
    n = Q.shape[0]
    W = linalg.null_space(Q.T).T if Q.shape[1] else np.eye(n)
    rows = W.copy()
    r = 0
    for col in range(n):                         # Gauss-Jordan with partial pivoting
        if r == rows.shape[0]:
            break
        pivot = r + int(np.argmax(np.abs(rows[r:, col])))
        if abs(rows[pivot, col]) < 1e-9:
            continue
        rows[[r, pivot]] = rows[[pivot, r]]
        rows[r] /= rows[r, col]
        for i in range(rows.shape[0]):
            if i != r:
                rows[i] -= rows[i, col] * rows[r]
        r += 1
    return rows


def _combination(row: np.ndarray, names: Sequence[str]) -> str:
    """``row . x`` in words, largest coefficient first and scaled to 1: ``"x3 - 0.5 x1"``."""
    row = row / row[np.argmax(np.abs(row))]
    order = sorted((i for i in range(len(row)) if abs(row[i]) >= 1e-9), key=lambda i: -abs(row[i]))
    text = " ".join(f"{'-' if row[i] < 0 else '+'} {'' if abs(abs(row[i]) - 1) < 1e-9 else f'{abs(row[i]):.4g} '}"
                    f"{names[i]}" for i in order)
    return text.removeprefix("+ ")


def uncontrollable_directions(sys: control.StateSpace) -> tuple[str, ...]:
    """The combinations ``w'x`` of ``sys``'s states that its inputs cannot move (empty if controllable)."""
    sys = _state_space("sys", sys)
    rows = _complement(_krylov_basis(sys.A, sys.B))
    return tuple(_combination(w, sys.state_labels) for w in rows)


def unobservable_directions(sys: control.StateSpace) -> tuple[str, ...]:
    """The state directions ``sys``'s outputs cannot see (empty if observable)."""
    sys = _state_space("sys", sys)
    rows = _complement(_krylov_basis(sys.A.T, sys.C.T))
    return tuple(_combination(w, sys.state_labels) for w in rows)


def _require_controllable(name: str, sys: control.StateSpace) -> None:
    missing = uncontrollable_directions(sys)
    if missing:
        raise ValueError(f"{name}: the pair (A, B) is not controllable; the input cannot move "
                         f"{'; '.join(missing)}")


def _require_observable(name: str, sys: control.StateSpace) -> None:
    missing = unobservable_directions(sys)
    if missing:
        raise ValueError(f"{name}: the pair (A, C) is not observable; the outputs {list(sys.output_labels)} "
                         f"cannot see {'; '.join(missing)}")


def _require_weighted_boundary_modes(name: str, A: np.ndarray, W: np.ndarray, domain: str,
                                     names: Sequence[str], what: str) -> None:
    """A stabilising Riccati solution needs every mode on the stability boundary seen by ``W``:
    the modes of ``A`` on the subspace ``W`` cannot see (an ``A``-invariant subspace) must be
    off the imaginary axis (``domain="s"``) or the unit circle (``"z"``)."""
    lam, V = np.linalg.eigh(W)
    rows = _complement(_krylov_basis(A.T, V * np.sqrt(np.clip(lam, 0.0, None))))  # W^(1/2)
    if rows.shape[0] == 0:
        return
    H = linalg.orth(rows.T)
    modes = np.linalg.eigvals(H.T @ A @ H)
    distance = np.abs(modes.real) if domain == "s" else np.abs(np.abs(modes) - 1.0)
    if np.any(distance <= _BOUNDARY_TOL * max(1.0, float(np.linalg.norm(A, 2)))):
        boundary = "the imaginary axis" if domain == "s" else "the unit circle"
        raise ValueError(f"{name} {what} {'; '.join(_combination(w, names) for w in rows)} (a mode on "
                         f"{boundary} there: no stabilising Riccati solution exists; weight it or "
                         "remove it from the model)")


def _poles(name: str, poles: object, n: int, max_multiplicity: int, limit: str) -> np.ndarray:
    p = target_poles(name, poles, n)
    for q in p:
        count = int(np.sum(np.abs(p - q) <= 1e-9 * max(1.0, abs(q))))
        if count > max_multiplicity:
            raise ValueError(f"{name}: {q:.6g} appears {count} times; pole placement can repeat a pole "
                             f"at most {max_multiplicity} times ({limit})")
    return p


def _sampled(sys: control.StateSpace, sample_time: object) -> tuple[control.StateSpace, float]:
    T = validators.sample_time(sample_time)
    return control.sample_system(sys, T, method="zoh"), T


def _sorted(poles: np.ndarray) -> np.ndarray:
    p = np.asarray(poles, dtype=complex)
    return p[np.lexsort((p.imag, p.real))]


def _frozen(*arrays: np.ndarray | None) -> list[np.ndarray | None]:
    out = [None if a is None else np.array(a) for a in arrays]
    for a in out:
        if a is not None:
            a.setflags(write=False)
    return out


# ----------------------------------------------------------------------- state feedback
def place_gains(sys: control.StateSpace, poles: Sequence[complex]) -> StateFeedbackDesign:
    """``K`` with ``eig(A - B K) = poles`` (:func:`control.place`); ``sys`` continuous (poles in s)
    or discrete (poles in z). Each pole may repeat at most as often as ``sys`` has independent inputs."""
    sys = _state_space("sys", sys)
    _require_controllable("sys", sys)
    m = int(np.linalg.matrix_rank(sys.B))
    p = _poles("poles", poles, sys.nstates, m, f"the rank of B, the number of independent inputs, is {m}")
    K = np.atleast_2d(control.place(sys.A, sys.B, p))
    discrete = not sys.isctime(strict=True)
    K, cl, asked = _frozen(K, _sorted(np.linalg.eigvals(sys.A - sys.B @ K)), _sorted(p))
    return StateFeedbackDesign("place", K, cl, "z" if discrete else "s",
                               float(sys.dt) if discrete and sys.dt is not True else None,
                               sys, requested_poles=asked)


def lqr_gains(sys: control.StateSpace, Q: object, R: object) -> StateFeedbackDesign:
    """The continuous LQR gain (:func:`control.lqr`) minimising ``integral (x'Q x + u'R u) dt``."""
    sys = _state_space("sys", sys, continuous=True)
    Qm, Rm = _symmetric("Q", Q, sys.nstates, False), _symmetric("R", R, sys.ninputs, True)
    _require_controllable("sys", sys)
    _require_weighted_boundary_modes("Q", sys.A, Qm, "s", sys.state_labels, "puts no weight on")
    K, P, _ = control.lqr(sys.A, sys.B, Qm, Rm)
    K, P, cl = _frozen(np.atleast_2d(K), P, _sorted(np.linalg.eigvals(sys.A - sys.B @ K)))
    return StateFeedbackDesign("lqr", K, cl, "s", None, sys, Q=Qm, R=Rm, P=P)


def dlqr_gains(sys: control.StateSpace, Q: object, R: object, sample_time: object) -> StateFeedbackDesign:
    """The discrete LQR gain of ``sys`` sampled with a zero-order hold (:func:`control.dlqr`),
    minimising ``sum_k (x_k'Q x_k + u_k'R u_k)``."""
    sys = _state_space("sys", sys, continuous=True)
    Qm, Rm = _symmetric("Q", Q, sys.nstates, False), _symmetric("R", R, sys.ninputs, True)
    sysd, T = _sampled(sys, sample_time)
    _require_controllable("sys", sysd)
    _require_weighted_boundary_modes("Q", sysd.A, Qm, "z", sys.state_labels, "puts no weight on")
    K, P, _ = control.dlqr(sysd.A, sysd.B, Qm, Rm)
    K, P, cl = _frozen(np.atleast_2d(K), P, _sorted(np.linalg.eigvals(sysd.A - sysd.B @ K)))
    return StateFeedbackDesign("dlqr", K, cl, "z", T, sysd, Q=Qm, R=Rm, P=P)


def gain_gap(discrete: StateFeedbackDesign, continuous: StateFeedbackDesign) -> dict[str, float]:
    """How far a discrete LQR design is from the continuous one with the same ``Q``, ``R``.

    ``gain``: ``|K_d - K_c| / |K_c|`` (Frobenius norms); ``poles``: the largest
    ``|ln(z_i)/T - s_i|`` over the closed-loop poles (matched after sorting), relative
    to the largest ``|s_i|``. Both are O(T) as ``T -> 0``.
    """
    if discrete.domain != "z" or continuous.domain != "s" or discrete.sample_time is None:
        raise ValueError("discrete must be a sampled design and continuous a continuous one")
    T = discrete.sample_time
    mapped = _sorted(np.log(discrete.poles.astype(complex)) / T)
    return {"gain": float(np.linalg.norm(discrete.K - continuous.K) / np.linalg.norm(continuous.K)),
            "poles": float(np.max(np.abs(mapped - continuous.poles)) / np.max(np.abs(continuous.poles)))}


# ----------------------------------------------------------------------- estimators
def kalman_gain(sys: control.StateSpace, process_noise: object, measurement_noise: object,
                sample_time: object, noise_input: object | None = None) -> EstimatorDesign:
    """The steady-state Kalman filter of ``sys`` sampled with a zero-order hold, current form.

    Model: ``x_{k+1} = Ad x_k + Bd u_k + G w_k``, ``y_k = C x_k + v_k``, with
    ``cov(w) = process_noise`` (per sample) and ``cov(v) = measurement_noise``;
    ``G = noise_input`` (default the identity: ``process_noise`` is then the
    covariance of the per-sample disturbance of each state). The prior covariance
    ``P`` solves the DARE ``P = Ad P Ad' - Ad P C' (C P C' + Rn)^-1 C P Ad' + G Qn G'``
    and ``L = P C' (C P C' + Rn)^-1``.
    """
    sys = _state_space("sys", sys, continuous=True)
    sysd, T = _sampled(sys, sample_time)
    n, p = sys.nstates, sys.noutputs
    G = np.eye(n)
    if noise_input is not None:                    # a 1-D sequence is one column
        arr = np.asarray(noise_input)
        arr = arr.reshape(-1, 1) if arr.ndim == 1 else arr
        G = _matrix("noise_input", arr, (n, arr.shape[1] if arr.ndim == 2 else 0))
    Qn = _symmetric("process_noise", process_noise, G.shape[1], definite=False)
    Rn = _symmetric("measurement_noise", measurement_noise, p, definite=True)
    _require_observable("sys", sysd)
    W = G @ Qn @ G.T
    _require_weighted_boundary_modes("process_noise", sysd.A.T, W, "z", sys.state_labels,
                                     "does not disturb")
    Ad, C = sysd.A, sysd.C
    P = linalg.solve_discrete_are(Ad.T, C.T, W, Rn)
    L = P @ C.T @ np.linalg.inv(C @ P @ C.T + Rn)
    L, Lp, P, poles = _frozen(L, Ad @ L, P, _sorted(np.linalg.eigvals(Ad - L @ C @ Ad)))
    return EstimatorDesign("kalman", L, Lp, poles, T, sysd, process_noise=W, measurement_noise=Rn, P=P)


def observer_gain(sys: control.StateSpace, poles: Sequence[complex], sample_time: object) -> EstimatorDesign:
    """A current-form observer gain with ``eig(Ad - L C Ad) = poles`` (in z), placed on the dual
    pair ``(Ad', (C Ad)')``. Each pole may repeat at most as often as ``sys`` has independent outputs."""
    sys = _state_space("sys", sys, continuous=True)
    sysd, T = _sampled(sys, sample_time)
    _require_observable("sys", sysd)
    p_out = int(np.linalg.matrix_rank(sysd.C))
    p = _poles("poles", poles, sys.nstates, p_out, f"the rank of C, the number of independent outputs, is {p_out}")
    Ad, C = sysd.A, sysd.C
    L = np.atleast_2d(control.place(Ad.T, (C @ Ad).T, p)).T
    L, Lp, cl, asked = _frozen(L, Ad @ L, _sorted(np.linalg.eigvals(Ad - L @ C @ Ad)), _sorted(p))
    return EstimatorDesign("observer", L, Lp, cl, T, sysd, requested_poles=asked)


# ----------------------------------------------------------------------- integral action
def integral_augmented(sys: control.StateSpace, output_index: int | str) -> IntegralAugmentation:
    """``sys`` with the integral of one output as an extra (last) state.

    Continuous: ``xi' = C_i x + D_i u``; discrete: ``xi_{k+1} = xi_k + T (C_i x_k + D_i u_k)``.
    The outputs are ``sys``'s plus ``xi`` (the controller computes it, so it is known).
    On the robot with outputs ``[tilt, wheel_angle]``, ``output_index=1`` (or
    ``"wheel_angle"``) lets it hold a position ``r`` with no steady error under a
    constant push or a tilt-sensor offset; to drive at a speed ``w``, the law acts on
    the error from a moving reference (``phi_ref = r = w t``, ``phi'_ref = w``).
    Whether the augmented pair is controllable is checked when a gain is designed:
    it fails when the output's transfer function has a zero at ``s = 0`` (the tilt of
    the wheel-rate model: its integral is already the state ``tilt_momentum / a``).
    """
    sys = _state_space("sys", sys)
    labels = list(sys.output_labels)
    if isinstance(output_index, str):
        i = labels.index(validators.choice("output_index", output_index, labels))
    else:
        i = validators.integer("output_index", output_index, minimum=0)
        if i >= sys.noutputs:
            raise ValueError(f"output_index must be below {sys.noutputs} (the outputs are {labels}), got {i}")
    n, m = sys.nstates, sys.ninputs
    discrete = not sys.isctime(strict=True)
    step = 1.0 if not discrete or sys.dt is True else float(sys.dt)
    Ci, Di = sys.C[i:i + 1, :], sys.D[i:i + 1, :]
    A = np.block([[sys.A, np.zeros((n, 1))], [step * Ci, np.eye(1) if discrete else np.zeros((1, 1))]])
    B = np.vstack([sys.B, step * Di])
    C = np.block([[sys.C, np.zeros((sys.noutputs, 1))], [np.zeros((1, n)), np.ones((1, 1))]])
    D = np.vstack([sys.D, np.zeros((1, m))])
    name = f"integral_of_{labels[i]}"
    aug = control.ss(A, B, C, D, sys.dt, states=[*sys.state_labels, name], inputs=list(sys.input_labels),
                     outputs=[*labels, name], name=f"{sys.name} + {name}")
    E = np.vstack([np.zeros((n, 1)), [[-step]]])
    return IntegralAugmentation(aug, i, labels[i], name, _frozen(E)[0])


# ----------------------------------------------------------------------- the worked example
@dataclass(frozen=True, eq=False)
class RobotLQRExample:
    """The course's LQR for the corrected robot at the firmware's 5 ms loop."""

    maxima: dict[str, float]          # Bryson's rule: the largest acceptable value of each quantity
    continuous: StateFeedbackDesign
    discrete: StateFeedbackDesign

    @property
    def slowest_settling_time(self) -> float:
        """``4 / min(-Re ln(z)/T)``: the 2 % settling time of the slowest discrete pole, s."""
        T = self.discrete.sample_time or math.nan
        return 4.0 / float(np.min(-np.log(self.discrete.poles.astype(complex)).real / T))

    def wheel_acceleration_for_tilt(self, tilt_deg: float = 5.0) -> float:
        """``|K_tilt| * tilt``: the wheel acceleration a tilt alone asks for, rad/s^2."""
        return abs(float(self.discrete.K[0, 0])) * math.radians(validators.real("tilt_deg", tilt_deg))

    def summary(self) -> str:
        """The gains and the poles, rounded for printing."""
        names = self.discrete.state_names
        K = ", ".join(f"{n} {k:.1f}" for n, k in zip(names, self.discrete.K[0]))
        z = ", ".join(f"{p.real:.4f}{p.imag:+.4f}j" for p in self.discrete.poles)
        s = ", ".join(f"{p.real:.2f}{p.imag:+.2f}j" for p in self.continuous.poles)
        return (f"T = {self.discrete.sample_time * 1e3:.0f} ms; K (u = -K x): {K}\n"
                f"discrete poles z: {z}\ncontinuous LQR poles s: {s}\n"
                f"slowest settling {self.slowest_settling_time:.2f} s; a 5 deg tilt asks for "
                f"{self.wheel_acceleration_for_tilt(5.0):.0f} rad/s^2")


def example_robot_lqr(sample_time: float | None = None) -> RobotLQRExample:
    """The corrected robot (:func:`coursekit.models.twip_statespace.state_space`), LQR by Bryson's rule.

    Acceptable excursions: tilt 10 deg, tilt rate 2 rad/s, wheel angle 0.5 rad
    (2 cm of travel on wheels of 4 cm radius), wheel rate 10 rad/s, wheel acceleration
    100 rad/s^2. ``sample_time`` defaults to the firmware's loop, cintra2021
    Section 5.4's 5 ms. Print :meth:`RobotLQRExample.summary` to see the design.
    """
    T = cintra2021.SECTION_5_4_SAMPLE_TIME.value if sample_time is None else sample_time
    maxima = {"tilt": math.radians(10.0), "tilt_rate": 2.0, "wheel_angle": 0.5, "wheel_rate": 10.0,
              "wheel_acceleration": 100.0}
    sys = twip_statespace.state_space()
    Q = np.diag([1.0 / maxima[n] ** 2 for n in sys.state_labels])
    R = np.array([[1.0 / maxima["wheel_acceleration"] ** 2]])
    return RobotLQRExample(maxima, lqr_gains(sys, Q, R), dlqr_gains(sys, Q, R, T))
