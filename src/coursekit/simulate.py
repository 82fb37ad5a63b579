"""Sampled-data loops: a continuous plant, a zero-order hold, a discrete PID.

The loop every function here simulates (sample time ``T``, instants ``t_k = kT``)::

    r[k] --(+)--> e[k] --> DiscretePID --> u[k] --> ZOH --(+ d[k])--> plant --> y(t)
           ^ (-)                                                                |
           +------------------ y[k] + n[k]  <--- sampler <-----------------------+

* **Sign convention.** ``e[k] = r[k] - (y(t_k) + n[k])``; the controller output
  ``u[k]`` is held constant on ``[t_k, t_{k+1})``; the plant input there is
  ``u[k] + d[k]`` (input disturbance ``d``, also held); ``n`` is measurement
  noise. A plant with negative gain therefore needs controller gains that make
  the loop work with ``e = r - y``. cintra2021's plant (Eq. (64),
  ``G(s) = -0.8401 s/(s^2 - 91.4209)``) is one: in continuous time its positive
  PID gains stabilize the model only because ``0.8401 K_d > 1`` flips the sign
  of the closed loop's leading coefficient; with a zero-order hold that same
  condition makes the sampled loop unstable for every sample time (its fast
  pole tends to ``z = 0.8401 K_d`` as ``T -> 0``; see :func:`loop_poles`).
* **Exact between samples.** With the input held, the plant state obeys
  ``x[k+1] = A_d x[k] + B_d w[k]`` with ``A_d = e^{AT}`` and
  ``B_d = \\int_0^T e^{A\\tau} d\\tau\\, B``, computed with one matrix exponential
  of the block matrix ``[[A, B], [0, 0]] T`` (:func:`zoh_matrices`). No ODE
  solver, no step-size error. Outputs between samples (``t_fine``/``y_fine``)
  use the same exact map over sub-intervals.
* **Plants.** A SISO, continuous-time, strictly proper ``control.TransferFunction``
  or ``control.StateSpace`` (a direct feedthrough would make ``y(t_k)`` depend
  on the ``u[k]`` being computed from it).
* **Signals** (reference, disturbance, noise) may be a scalar (constant), an
  array with one value per sample instant, or a callable of time (evaluated at
  the sample instants, then held). A callable disturbance is therefore applied
  as its sampled-and-held version.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Literal, Protocol, Union

import control
import numpy as np
import scipy.linalg

from .discrete import DiscretePID, validate_gain, validate_sample_time

__all__ = [
    "LoopPoles",
    "LoopResult",
    "SampleTimeLimit",
    "SweepResult",
    "as_siso_state_space",
    "loop_poles",
    "loop_poles_radius_over_sample_times",
    "max_stable_sample_time",
    "pid_coefficients_vector",
    "sampled_data_loop",
    "sweep",
    "tustin_loop",
    "tustin_pid",
    "zoh_matrices",
    "zoh_plant_polynomials",
]

Signal = Union[float, Sequence[float], np.ndarray, Callable[[Any], Any]]


class Controller(Protocol):
    """Anything with ``update(reference, measurement) -> u`` (such as :class:`DiscretePID`)."""

    def update(self, reference: float, measurement: float) -> float: ...


# --------------------------------------------------------------------------
# plant handling
# --------------------------------------------------------------------------
def as_siso_state_space(plant: control.TransferFunction | control.StateSpace,
                        name: str = "plant") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(A, B, C)`` of a SISO, continuous-time, strictly proper plant.

    ``B`` has shape ``(n,)`` and ``C`` shape ``(n,)``. Anything else raises
    :class:`ValueError` naming ``name``.
    """
    if not isinstance(plant, (control.TransferFunction, control.StateSpace)):
        raise ValueError(f"{name} must be a control.TransferFunction or control.StateSpace, "
                         f"got {type(plant).__name__}")
    if not plant.isctime():
        raise ValueError(f"{name} must be continuous-time (dt = 0), got dt = {plant.dt}")
    if plant.ninputs != 1 or plant.noutputs != 1:
        raise ValueError(f"{name} must be SISO, got {plant.ninputs} inputs and {plant.noutputs} outputs")
    try:
        ss = control.ss(plant)
    except (ValueError, control.ControlMIMONotImplemented) as exc:  # improper TF
        raise ValueError(f"{name} must be proper: {exc}") from exc
    A = np.asarray(ss.A, dtype=float)
    B = np.asarray(ss.B, dtype=float).reshape(-1)
    C = np.asarray(ss.C, dtype=float).reshape(-1)
    D = float(np.asarray(ss.D, dtype=float).reshape(-1)[0])
    if D != 0.0:
        raise ValueError(f"{name} must be strictly proper (no direct feedthrough), got D = {D}")
    if A.shape[0] == 0:
        raise ValueError(f"{name} must have at least one state")
    if not (np.all(np.isfinite(A)) and np.all(np.isfinite(B)) and np.all(np.isfinite(C))):
        raise ValueError(f"{name} must have finite coefficients")
    return A, B, C


def zoh_matrices(A: np.ndarray, B: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact zero-order-hold map over ``h``: ``(A_d, B_d) = (e^{Ah}, \\int_0^h e^{A\\tau}d\\tau B)``.

    Computed as ``expm([[A, B], [0, 0]] h)``, whose top blocks are ``A_d`` and ``B_d``.
    """
    n = A.shape[0]
    M = np.zeros((n + 1, n + 1))
    M[:n, :n] = A
    M[:n, n] = B
    Phi = scipy.linalg.expm(M * h)
    return Phi[:n, :n], Phi[:n, n].copy()


def zoh_plant_polynomials(plant: control.TransferFunction | control.StateSpace,
                          sample_time: float) -> tuple[np.ndarray, np.ndarray]:
    """Numerator and denominator (descending powers of ``z``) of the ZOH-sampled plant.

    ``den = det(zI - A_d)`` and ``num = det(zI - A_d + B_d C) - det(zI - A_d)``
    (for a SISO plant without feedthrough,
    ``det(zI - A_d + B_d C) = det(zI - A_d)(1 + C(zI - A_d)^{-1}B_d)``).
    Both have length ``n + 1``; ``num[0]`` is zero.
    """
    T = validate_sample_time(sample_time)
    return _zoh_polynomials(*as_siso_state_space(plant), T)


def _zoh_polynomials(A: np.ndarray, B: np.ndarray, C: np.ndarray, T: float) -> tuple[np.ndarray, np.ndarray]:
    Ad, Bd = zoh_matrices(A, B, T)
    den = np.poly(Ad)
    num = np.poly(Ad - np.outer(Bd, C)) - den
    num[0] = 0.0
    return num, den


# --------------------------------------------------------------------------
# signals and the time grid
# --------------------------------------------------------------------------
def _time_grid(sample_time: object, t_final: object) -> tuple[float, np.ndarray]:
    T = validate_sample_time(sample_time)
    tf = validate_sample_time(t_final, "t_final")
    n = int(math.floor(tf / T + 1e-9))
    if n < 1:
        raise ValueError(f"t_final must be at least one sample time ({T}), got {tf}")
    return T, np.arange(n + 1) * T


def _signal_on_grid(name: str, value: Signal | None, t: np.ndarray) -> np.ndarray:
    """A signal as an array of one value per sample instant; ValueError naming ``name``."""
    if value is None:
        return np.zeros_like(t)
    if callable(value):
        try:
            out = np.asarray(value(t), dtype=float)
        except Exception:  # a callable that only takes scalars
            out = None
        if out is None or (out.shape != t.shape and out.shape != ()):
            try:
                out = np.array([float(value(float(ti))) for ti in t])
            except Exception as exc:
                raise ValueError(f"{name}: the callable could not be evaluated at t: {exc}") from exc
        out = np.broadcast_to(out, t.shape).astype(float)
    else:
        if isinstance(value, bool):
            raise ValueError(f"{name} must be a number, an array or a callable, got a bool")
        try:
            out = np.asarray(value, dtype=float)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{name} must be a number, an array or a callable: {exc}") from exc
        if out.ndim == 0:
            out = np.full(t.shape, float(out))
        else:
            out = out.reshape(-1) if out.ndim == 1 else out
            if out.ndim != 1:
                raise ValueError(f"{name} must be one-dimensional, got shape {out.shape}")
            if out.size == 0:
                raise ValueError(f"{name} must not be empty")
            if out.size != t.size:
                raise ValueError(f"{name} must have one value per sample instant ({t.size}), "
                                 f"got {out.size}")
    if np.isnan(out).any():
        raise ValueError(f"{name} contains NaN")
    if not np.isfinite(out).all():
        raise ValueError(f"{name} must be finite")
    return out


def _limits(u_limits: tuple[float, float] | None) -> tuple[float, float]:
    if u_limits is None:
        return -math.inf, math.inf
    try:
        lo, hi = u_limits
    except (TypeError, ValueError) as exc:
        raise ValueError(f"u_limits must be a pair (u_min, u_max): {exc}") from exc
    lo = float(lo)
    hi = float(hi)
    if math.isnan(lo) or math.isnan(hi) or not lo < hi:
        raise ValueError(f"u_limits must satisfy u_min < u_max, got {u_limits!r}")
    return lo, hi


def _gain_triple(gains: object, name: str = "gains") -> tuple[float, float, float]:
    try:
        kp, ki, kd = (float(g) for g in np.asarray(gains, dtype=float).reshape(-1))  # type: ignore[misc]
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be three numbers (kp, ki, kd): {exc}") from exc
    return (validate_gain(kp, "kp"), validate_gain(ki, "ki"), validate_gain(kd, "kd"))


def _make_controller(controller: object, T: float, lo: float, hi: float) -> Controller:
    """A fresh controller for one run (the caller's object is never modified)."""
    if isinstance(controller, DiscretePID):
        if not math.isclose(controller.sample_time, T, rel_tol=1e-12):
            raise ValueError(f"controller: its sample_time {controller.sample_time} differs "
                             f"from the loop's sample_time {T}")
        fresh = copy.deepcopy(controller)
        fresh.reset()
        return fresh
    if callable(controller):
        made = controller()
        if not hasattr(made, "update"):
            raise ValueError("controller: the factory must return an object with update(reference, measurement)")
        return made
    kp, ki, kd = _gain_triple(controller, "controller")
    return DiscretePID(kp, ki, kd, T, lo, hi)


# --------------------------------------------------------------------------
# results
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class LoopResult:
    """One closed-loop run on the sample grid.

    ``t`` sample instants; ``r`` reference; ``y`` plant output at ``t`` (no
    noise); ``u`` the controller's output as it reaches the plant (after the
    actuator limits, before the input disturbance); ``e = r - (y + noise)``.
    ``t_fine``, ``y_fine``: the output between samples, when asked for.
    """

    t: np.ndarray
    y: np.ndarray
    u: np.ndarray
    e: np.ndarray
    r: np.ndarray
    t_fine: np.ndarray | None = None
    y_fine: np.ndarray | None = None


@dataclass(frozen=True)
class SweepResult:
    """``N`` runs at once: ``y``, ``u``, ``e`` have shape ``(N, len(t))``; row ``i`` used ``gains[i]``."""

    t: np.ndarray
    y: np.ndarray
    u: np.ndarray
    e: np.ndarray
    r: np.ndarray
    gains: np.ndarray


# --------------------------------------------------------------------------
# the loops
# --------------------------------------------------------------------------
def sampled_data_loop(
    plant: control.TransferFunction | control.StateSpace,
    controller: Sequence[float] | DiscretePID | Callable[[], Controller],
    sample_time: float,
    t_final: float,
    reference: Signal = 1.0,
    input_disturbance: Signal | None = None,
    measurement_noise: Signal | None = None,
    u_limits: tuple[float, float] | None = None,
    *,
    fine_steps: int = 0,
    initial_state: Sequence[float] | np.ndarray | None = None,
) -> LoopResult:
    """Simulate the sampled-data loop exactly (see the module docstring).

    Parameters
    ----------
    plant
        SISO continuous-time strictly proper plant.
    controller
        ``(kp, ki, kd)`` (a :class:`DiscretePID` is built with ``u_limits``), a
        :class:`DiscretePID` (copied and reset; its own limits apply), or a
        zero-argument factory returning a fresh object with
        ``update(reference, measurement)``.
    sample_time, t_final
        ``T > 0``; samples at ``t_k = kT`` for ``k = 0 .. floor(t_final/T)``.
    reference, input_disturbance, measurement_noise
        scalar, array over the sample instants, or callable of ``t``.
    u_limits
        actuator limits ``(u_min, u_max)``, applied to the plant input. When
        ``controller`` is given as gains, the :class:`DiscretePID` built from
        them gets the same limits (default anti-windup), so it knows about them; a given controller or factory keeps
        its own limits and ``u_limits`` only clips what reaches the plant.
    fine_steps
        if ``m > 0``, also return the output at ``m`` equal sub-steps of every
        sample interval (``t_fine``, ``y_fine``), from the exact ZOH map.
    initial_state
        plant state at ``t = 0`` (default zero), in the realization
        ``control.ss(plant)``.
    """
    A, B, C = as_siso_state_space(plant)
    T, t = _time_grid(sample_time, t_final)
    r = _signal_on_grid("reference", reference, t)
    d = _signal_on_grid("input_disturbance", input_disturbance, t)
    noise = _signal_on_grid("measurement_noise", measurement_noise, t)
    lo, hi = _limits(u_limits)
    if isinstance(fine_steps, bool) or not isinstance(fine_steps, (int, np.integer)) or fine_steps < 0:
        raise ValueError(f"fine_steps must be a non-negative integer, got {fine_steps!r}")
    n = A.shape[0]
    x = np.zeros(n) if initial_state is None else np.asarray(initial_state, dtype=float).reshape(-1)
    if x.shape != (n,) or not np.isfinite(x).all():
        raise ValueError(f"initial_state must be {n} finite numbers")
    ctrl = _make_controller(controller, T, lo, hi)
    Ad, Bd = zoh_matrices(A, B, T)

    K = t.size
    X = np.empty((K, n))
    y = np.empty(K)
    u = np.empty(K)
    e = np.empty(K)
    for k in range(K):
        X[k] = x
        y[k] = C @ x
        measured = y[k] + noise[k]
        e[k] = r[k] - measured
        u[k] = min(max(float(ctrl.update(r[k], measured)), lo), hi)
        x = Ad @ x + Bd * (u[k] + d[k])

    t_fine = y_fine = None
    if fine_steps:
        m = int(fine_steps)
        h = T / m
        CPhi = np.empty((m, n))
        CGam = np.empty(m)
        for j in range(m):
            Pj, Gj = zoh_matrices(A, B, j * h)
            CPhi[j] = C @ Pj
            CGam[j] = C @ Gj
        w = u + d
        Yf = X[:-1] @ CPhi.T + w[:-1, None] * CGam[None, :]   # (K-1, m)
        y_fine = np.concatenate([Yf.reshape(-1), y[-1:]])
        t_fine = np.concatenate([(t[:-1, None] + h * np.arange(m)[None, :]).reshape(-1), t[-1:]])
    return LoopResult(t=t, y=y, u=u, e=e, r=r, t_fine=t_fine, y_fine=y_fine)


def sweep(
    plant: control.TransferFunction | control.StateSpace,
    gains: Sequence[Sequence[float]] | np.ndarray,
    sample_time: float,
    t_final: float,
    reference: Signal = 1.0,
) -> SweepResult:
    """:func:`sampled_data_loop` for ``N`` gain sets at once (no limits, no noise).

    ``gains`` is an ``(N, 3)`` array of ``(kp, ki, kd)`` rows. The plant states
    are one ``(N, n)`` array and the controller memories ``(N,)`` arrays, so
    the only Python loop is over the sample instants. Gain sets that make the
    loop unstable may overflow to ``inf``/``nan`` late in the run; that is
    reported in the data, not as a warning.
    """
    A, B, C = as_siso_state_space(plant)
    T, t = _time_grid(sample_time, t_final)
    r = _signal_on_grid("reference", reference, t)
    G = np.asarray(gains, dtype=float)
    if G.ndim == 1 and G.size == 3:
        G = G[None, :]
    if G.ndim != 2 or G.shape[1] != 3 or G.shape[0] == 0:
        raise ValueError(f"gains must have shape (N, 3) with N >= 1, got {G.shape}")
    if np.isnan(G).any():
        raise ValueError("gains contains NaN")
    if not np.isfinite(G).all():
        raise ValueError("gains must be finite")
    a, b, c = pid_coefficients_vector(G, T)
    Ad, Bd = zoh_matrices(A, B, T)
    AdT = Ad.T.copy()
    N, K, n = G.shape[0], t.size, A.shape[0]
    x = np.zeros((N, n))
    y = np.empty((N, K))
    u = np.empty((N, K))
    e = np.empty((N, K))
    u1 = np.zeros(N)
    e1 = np.zeros(N)
    e2 = np.zeros(N)
    with np.errstate(over="ignore", invalid="ignore"):
        for k in range(K):
            yk = x @ C
            ek = r[k] - yk
            uk = u1 + a * ek + b * e1 + c * e2
            y[:, k] = yk
            e[:, k] = ek
            u[:, k] = uk
            x = x @ AdT + uk[:, None] * Bd[None, :]
            u1, e2, e1 = uk, e1, ek
    return SweepResult(t=t, y=y, u=u, e=e, r=r, gains=G.copy())


def tustin_pid(gains: Sequence[float], sample_time: float) -> control.TransferFunction:
    """The PID mapped *entirely* with Tustin, ``s -> (2/T)(z-1)/(z+1)``.

    This is what MATLAB's ``c2d(gpid, Ts, 'tustin')`` gives for the improper
    ``gpid = (Kd s^2 + Kp s + Ki)/s`` (cintra2021 Appendix IX); python-control's
    ``sample_system`` refuses improper systems, so it is built here:

    ``C(z) = [Kp (z^2 - 1) + (Ki T/2)(z + 1)^2 + (2 Kd/T)(z - 1)^2] / (z^2 - 1)``.

    Note the pole at ``z = -1``: a Tustin derivative has one.
    """
    kp, ki, kd = _gain_triple(gains)
    T = validate_sample_time(sample_time)
    p = np.array([1.0, 0.0, -1.0]) * kp
    i = np.array([1.0, 2.0, 1.0]) * (ki * T / 2.0)
    dd = np.array([1.0, -2.0, 1.0]) * (2.0 * kd / T)
    return control.tf(p + i + dd, [1.0, 0.0, -1.0], T)


def tustin_loop(
    plant: control.TransferFunction | control.StateSpace,
    gains: Sequence[float],
    sample_time: float,
    t_final: float,
    reference: Signal = 1.0,
    controller: Literal["tustin", "difference-equation"] = "tustin",
) -> LoopResult:
    """The loop as cintra2021 Appendix IX simulates it: everything mapped with Tustin.

    The plant is mapped with ``control.sample_system(plant, T, 'tustin')``
    (not with the zero-order hold the hardware actually has), the controller is
    either the all-Tustin PID (``controller="tustin"``, as ``c2d(gpid, Ts,
    'tustin')`` in the appendix; :func:`tustin_pid`) or the Section 5.4
    difference equation (``"difference-equation"``), and the closed loop is
    ``control.feedback(C*G_d, 1)`` (negative feedback, ``e = r - y``), driven by
    ``control.forced_response``. ``u`` comes from ``control.feedback(C, G_d)``.

    Compare with :func:`sampled_data_loop` to see what the choice changes: the
    Tustin plant has a direct feedthrough and a zero at ``z = -1`` that the ZOH
    plant does not have, and is not the discrete equivalent of a held input.
    """
    if not isinstance(plant, (control.TransferFunction, control.StateSpace)) or not plant.isctime():
        raise ValueError("plant must be a continuous-time control.TransferFunction or StateSpace")
    if plant.ninputs != 1 or plant.noutputs != 1:
        raise ValueError("plant must be SISO")
    T, t = _time_grid(sample_time, t_final)
    r = _signal_on_grid("reference", reference, t)
    kp, ki, kd = _gain_triple(gains)
    if controller == "tustin":
        C = tustin_pid((kp, ki, kd), T)
    elif controller == "difference-equation":
        C = DiscretePID(kp, ki, kd, T).as_transfer_function()
    else:
        raise ValueError(f"controller must be 'tustin' or 'difference-equation', got {controller!r}")
    Gd = control.sample_system(control.tf(plant), T, "tustin")
    closed = control.feedback(C * Gd, 1)
    to_u = control.feedback(C, Gd)
    y = np.asarray(control.forced_response(closed, T=t, U=r).outputs, dtype=float).reshape(-1)
    u = np.asarray(control.forced_response(to_u, T=t, U=r).outputs, dtype=float).reshape(-1)
    return LoopResult(t=t, y=y, u=u, e=r - y, r=r)


# --------------------------------------------------------------------------
# closed-loop poles and the sample-time limit
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class LoopPoles:
    """Closed-loop poles of the ZOH plant with the discrete PID of Section 5.4.

    ``poles``: all roots of ``(z^2 - z) den_p(z) + (a z^2 + b z + c) num_p(z)``,
    the closed-loop eigenvalues of the plant's ZOH realization together with
    the controller's two-state (velocity-form) realization; shape
    ``(N, n + 2)``, or ``(n + 2,)`` for one gain set.

    ``fixed``: a boolean mask, same shape, marking the poles that stay where
    they are for *every* gain because a pole of the controller is cancelled:

    * by a zero of the ZOH plant (``z = 1`` when the plant has a zero at
      ``s = 0``, as cintra2021's Eq. (64) plant does; the PID's integrator then
      drifts: invisible in ``y``, but ``u`` ramps under a steady error), or
    * by the controller's own numerator (``K_i = 0`` puts a zero on the
      integrator pole ``z = 1``; the velocity form's memory ``u[k-1]`` is then
      an uncontrollable state that never moves).

    ``radius``: largest ``|pole|`` among the poles that are not fixed, shape
    ``(N,)`` (``(1,)`` for one gain set).
    """

    poles: np.ndarray
    fixed: np.ndarray
    radius: np.ndarray

    @property
    def stable(self) -> np.ndarray:
        """``radius < 1``: every gain-dependent pole strictly inside the unit circle."""
        return self.radius < 1.0

    @property
    def internally_stable(self) -> np.ndarray:
        """All poles, the fixed ones included, strictly inside the unit circle."""
        mags = np.abs(np.atleast_2d(self.poles))
        return np.all(mags < 1.0, axis=1)


def loop_poles(
    plant: control.TransferFunction | control.StateSpace,
    gains: Sequence[float] | np.ndarray,
    sample_time: float,
    *,
    cancel_tol: float = 1e-8,
) -> LoopPoles:
    """Closed-loop poles of the sampled-data loop for one ``(3,)`` or many ``(N, 3)`` gain sets.

    The characteristic polynomial is ``(z^2 - z) den_p + (a z^2 + b z + c) num_p``
    with ``num_p/den_p`` the ZOH plant (:func:`zoh_plant_polynomials`) and
    ``a, b, c`` from :func:`coursekit.discrete.pid_coefficients`. Its roots, for
    all gain sets together, are the eigenvalues of a stack of companion
    matrices. Cancellations (relative tolerance ``cancel_tol``) are detected
    and their poles marked in :attr:`LoopPoles.fixed`, see there.
    """
    T = validate_sample_time(sample_time)
    return _loop_poles(as_siso_state_space(plant), gains, T, cancel_tol)


def _loop_poles(abc: tuple[np.ndarray, np.ndarray, np.ndarray], gains: Sequence[float] | np.ndarray,
                T: float, cancel_tol: float) -> LoopPoles:
    G = np.asarray(gains, dtype=float)
    single = G.ndim == 1
    G = np.atleast_2d(G)
    if G.ndim != 2 or G.shape[1] != 3 or G.shape[0] == 0:
        raise ValueError(f"gains must have shape (3,) or (N, 3), got {np.shape(gains)}")
    if np.isnan(G).any():
        raise ValueError("gains contains NaN")
    if not np.isfinite(G).all():
        raise ValueError("gains must be finite")
    N = G.shape[0]
    num_p, den_p = _zoh_polynomials(*abc, T)
    scale = float(np.max(np.abs(num_p))) or 1.0

    # 1. controller poles cancelled by plant zeros: divide them out of both.
    plant_fixed: list[float] = []
    ctrl_den = np.array([1.0])
    for root in (0.0, 1.0):
        if abs(np.polyval(num_p, root)) <= cancel_tol * scale:
            num_p, _ = np.polydiv(num_p, np.array([1.0, -root]))
            plant_fixed.append(root)
        else:
            ctrl_den = np.polymul(ctrl_den, np.array([1.0, -root]))

    a, b, c = pid_coefficients_vector(G, T)
    base = np.polymul(ctrl_den, den_p)
    deg = max(base.size, num_p.size + 2) - 1
    charpoly = np.zeros((N, deg + 1))
    charpoly[:, deg + 1 - base.size:] += base
    for coef, power in ((a, 2), (b, 1), (c, 0)):
        term = np.concatenate([num_p, np.zeros(power)])  # num_p * z**power
        charpoly[:, deg + 1 - term.size:] += coef[:, None] * term[None, :]
    lead = charpoly[:, 0]
    if np.any(lead == 0.0):
        raise ValueError("gains: a gain set makes the closed loop's leading coefficient vanish")
    monic = charpoly / lead[:, None]
    d = deg
    comp = np.zeros((N, d, d))
    comp[:, 0, :] = -monic[:, 1:]
    if d > 1:
        comp[:, np.arange(1, d), np.arange(d - 1)] = 1.0
    roots = np.linalg.eigvals(comp)
    fixed = np.zeros(roots.shape, dtype=bool)

    # 2. the integrator pole z = 1 cancelled by the controller's own zero (K_i = 0).
    if 1.0 not in plant_fixed:
        ctrl_scale = np.maximum(np.max(np.abs(np.stack([a, b, c])), axis=0), 1e-300)
        own = np.abs(a + b + c) <= cancel_tol * ctrl_scale
        if own.any():
            nearest = np.argmin(np.abs(roots - 1.0), axis=1)
            rows = np.flatnonzero(own)
            fixed[rows, nearest[rows]] = True

    extra = np.broadcast_to(np.array(plant_fixed, dtype=complex), (N, len(plant_fixed)))
    all_poles = np.concatenate([roots, extra], axis=1)
    all_fixed = np.concatenate([fixed, np.ones(extra.shape, dtype=bool)], axis=1)
    mags = np.where(all_fixed, 0.0, np.abs(all_poles))
    radius = np.max(mags, axis=1)
    if np.all(np.abs(all_poles.imag) == 0.0):
        all_poles = all_poles.real
    if single:
        return LoopPoles(poles=all_poles[0], fixed=all_fixed[0], radius=radius)
    return LoopPoles(poles=all_poles, fixed=all_fixed, radius=radius)


def pid_coefficients_vector(gains: np.ndarray, sample_time: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`coursekit.discrete.pid_coefficients` for an ``(N, 3)`` array of gains."""
    G = np.atleast_2d(np.asarray(gains, dtype=float))
    if G.ndim != 2 or G.shape[1] != 3:
        raise ValueError(f"gains must have shape (3,) or (N, 3), got {np.shape(gains)}")
    T = validate_sample_time(sample_time)
    kp, ki, kd = G[:, 0], G[:, 1], G[:, 2]
    return kp + ki * T / 2.0 + kd / T, -kp + ki * T / 2.0 - 2.0 * kd / T, kd / T


@dataclass(frozen=True)
class SampleTimeLimit:
    """Result of :func:`max_stable_sample_time`.

    ``limit``: the largest sample time of the stable interval that contains
    ``grid[0]`` (its upper edge refined by bisection to ``tol``); ``inf`` if the
    whole grid is stable; ``None`` if the loop is unstable already at
    ``grid[0]`` (then no sample time in the scanned range is "small enough").
    ``grid``/``radius``: the scan (largest gain-dependent ``|pole|``).
    ``stable_intervals``: every ``(start, end)`` run of stable sample times,
    both edges refined by bisection, to show whether stability returns at
    longer sample times.
    """

    limit: float | None
    grid: np.ndarray
    radius: np.ndarray
    stable_intervals: tuple[tuple[float, float], ...]


def max_stable_sample_time(
    plant: control.TransferFunction | control.StateSpace,
    gains: Sequence[float],
    t_min: float = 1e-3,
    t_max: float = 0.1,
    n_grid: int = 991,
    tol: float = 1e-10,
) -> SampleTimeLimit:
    """The largest sample time that keeps the loop's gain-dependent poles inside ``|z| < 1``.

    Scans ``n_grid`` sample times from ``t_min`` to ``t_max`` (stability as in
    :attr:`LoopPoles.stable`, via :func:`loop_poles`), then refines every
    stable/unstable transition between neighbouring grid points by bisection
    until the bracket is narrower than ``tol``. See :class:`SampleTimeLimit`.
    """
    lo_t = validate_sample_time(t_min, "t_min")
    hi_t = validate_sample_time(t_max, "t_max")
    if not lo_t < hi_t:
        raise ValueError(f"t_min must be less than t_max, got {lo_t} and {hi_t}")
    if isinstance(n_grid, bool) or not isinstance(n_grid, (int, np.integer)) or n_grid < 2:
        raise ValueError(f"n_grid must be an integer >= 2, got {n_grid!r}")
    gains3 = _gain_triple(gains)
    abc = as_siso_state_space(plant)

    def is_stable(T: float) -> bool:
        return bool(_loop_poles(abc, gains3, T, 1e-8).radius[0] < 1.0)

    def edge(a: float, b: float) -> float:
        """Bisect the transition in (a, b); returns the point on the stable side."""
        sa = is_stable(a)
        while b - a > tol:
            mid = 0.5 * (a + b)
            if is_stable(mid) == sa:
                a = mid
            else:
                b = mid
        return a if sa else b

    grid = np.linspace(lo_t, hi_t, int(n_grid))
    radius = loop_poles_radius_over_sample_times(plant, gains3, grid)
    stable = radius < 1.0
    intervals, limit = stable_intervals(grid, stable, edge)
    return SampleTimeLimit(limit, grid, radius, tuple(intervals))


def loop_poles_radius_over_sample_times(
    plant: control.TransferFunction | control.StateSpace,
    gains: Sequence[float],
    sample_times: Sequence[float] | np.ndarray,
) -> np.ndarray:
    """Largest gain-dependent ``|pole|`` (:attr:`LoopPoles.radius`) at each sample time."""
    abc = as_siso_state_space(plant)
    gains3 = _gain_triple(gains)
    times = [validate_sample_time(T) for T in np.asarray(sample_times, dtype=float).reshape(-1)]
    return np.array([_loop_poles(abc, gains3, T, 1e-8).radius[0] for T in times])


def stable_intervals(grid: np.ndarray, stable: np.ndarray,
                     edge: "Callable[[float, float], float]") -> tuple[list[tuple[float, float]], float | None]:
    """Intervals of ``grid`` where ``stable`` holds, with each boundary refined by
    ``edge(a, b)``; and the stability limit: ``None`` if the first grid point is
    unstable, ``inf`` if every point is stable, else the end of the first interval."""
    intervals: list[tuple[float, float]] = []
    start: float | None = float(grid[0]) if stable[0] else None
    for j in range(1, grid.size):
        if stable[j] and not stable[j - 1]:
            start = edge(float(grid[j - 1]), float(grid[j]))
        elif stable[j - 1] and not stable[j]:
            assert start is not None
            intervals.append((start, edge(float(grid[j - 1]), float(grid[j]))))
            start = None
    if start is not None:
        intervals.append((start, float(grid[-1])))
    if not stable[0]:
        limit: float | None = None
    elif stable.all():
        limit = math.inf
    else:
        limit = intervals[0][1]
    return intervals, limit
