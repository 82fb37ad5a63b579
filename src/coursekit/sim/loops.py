"""Sampled-data loops: a continuous plant, a zero-order hold, a discrete PID.

The loop every function here simulates (sample time ``T``, instants ``t_k = kT``)::

    r[k] --(+)--> e[k] -->     PID     --> u[k] --> ZOH --(+ d[k])--> plant --> y(t)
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
  pole tends to ``z = 0.8401 K_d`` as ``T -> 0``; see
  :func:`coursekit.sim.poles.loop_poles`).
* **Exact between samples.** With the input held, the plant state obeys
  ``x[k+1] = A_d x[k] + B_d w[k]`` with ``A_d = e^{AT}`` and
  ``B_d = \\int_0^T e^{A\\tau} d\\tau\\, B``, from ``control.sample_system(plant, T,
  "zoh")`` (:func:`coursekit.sim.zoh.zoh_matrices`). No ODE solver, no
  step-size error. Outputs between samples (``t_fine``/``y_fine``)
  use the same exact map over sub-intervals.
* **Plants.** A SISO, continuous-time, strictly proper ``control.TransferFunction``
  or ``control.StateSpace`` (:func:`coursekit.sim.zoh.as_siso_state_space`).
* **Signals** (reference, disturbance, noise) may be a scalar (constant), an
  array with one value per sample instant, or a callable of time (evaluated at
  the sample instants, then held). A callable disturbance is therefore applied
  as its sampled-and-held version.

Also here: :func:`sweep` (many gain sets at once), :func:`tustin_loop` (the
all-Tustin loop of cintra2021 Appendix IX), :func:`pid_coefficients_vector` and
:func:`gain_rows` (the gain-array check the loops and :mod:`coursekit.sim.poles` share).
The loop's poles and its sample-time limit are in :mod:`coursekit.sim.poles`.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Literal, Protocol, Union

import control
import numpy as np

from coursekit import validators
from coursekit.numerics import siso_polynomials
from coursekit.design.pid import PID
from coursekit.sim.zoh import Plant, as_siso_state_space, zoh_matrices

__all__ = [
    "Controller",
    "LoopResult",
    "Signal",
    "SweepResult",
    "gain_rows",
    "pid_abc",
    "pid_coefficients_vector",
    "sampled_data_loop",
    "sweep",
    "tustin_loop",
    "tustin_pid",
]

Signal = Union[float, Sequence[float], np.ndarray, Callable[[Any], Any]]


class Controller(Protocol):
    """Anything with ``update(reference, measurement) -> u`` (such as :class:`coursekit.design.pid.PID`)."""

    def update(self, reference: float, measurement: float) -> float: ...


# --------------------------------------------------------------------------
# signals and the time grid
# --------------------------------------------------------------------------
def _time_grid(sample_time: object, t_final: object) -> tuple[float, np.ndarray]:
    T = validators.sample_time(sample_time)
    tf = validators.sample_time(t_final, "t_final")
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
    return validators.limits(lo, hi, ("u_limits[0] (u_min)", "u_limits[1] (u_max)"))


def _make_controller(controller: object, T: float, lo: float, hi: float) -> Controller:
    """A fresh controller for one run (the caller's object is never modified)."""
    if isinstance(controller, PID):
        if controller.sample_time is None or not math.isclose(controller.sample_time, T, rel_tol=1e-12):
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
    kp, ki, kd = validators.gain_triple(controller, "controller")
    return PID(kp, ki, kd, sample_time=T, u_min=lo, u_max=hi)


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
    plant: Plant,
    controller: Sequence[float] | PID | Callable[[], Controller],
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
        ``(kp, ki, kd)`` (a :class:`~coursekit.design.pid.PID` is built with ``u_limits``), a
        discrete :class:`~coursekit.design.pid.PID` (copied and reset; its own limits apply), or a
        zero-argument factory returning a fresh object with
        ``update(reference, measurement)``.
    sample_time, t_final
        ``T > 0``; samples at ``t_k = kT`` for ``k = 0 .. floor(t_final/T)``.
    reference, input_disturbance, measurement_noise
        scalar, array over the sample instants, or callable of ``t``.
    u_limits
        actuator limits ``(u_min, u_max)``, applied to the plant input. When
        ``controller`` is given as gains, the :class:`~coursekit.design.pid.PID` built from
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
    fine_steps = validators.integer("fine_steps", fine_steps, minimum=0)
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
    plant: Plant,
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
    G = gain_rows(gains)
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
    kp, ki, kd = validators.gain_triple(gains)
    T = validators.sample_time(sample_time)
    p = np.array([1.0, 0.0, -1.0]) * kp
    i = np.array([1.0, 2.0, 1.0]) * (ki * T / 2.0)
    dd = np.array([1.0, -2.0, 1.0]) * (2.0 * kd / T)
    return control.tf(p + i + dd, [1.0, 0.0, -1.0], T)


def tustin_loop(
    plant: Plant,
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
    if not isinstance(plant, (control.TransferFunction, control.StateSpace)):
        raise ValueError(f"plant must be a control.TransferFunction or control.StateSpace, "
                         f"got {type(plant).__name__}")
    siso_polynomials(plant, "plant", allow_zero_numerator=True)  # SISO, continuous-time, finite, proper
    T, t = _time_grid(sample_time, t_final)
    r = _signal_on_grid("reference", reference, t)
    kp, ki, kd = validators.gain_triple(gains)
    if controller == "tustin":
        C = tustin_pid((kp, ki, kd), T)
    elif controller == "difference-equation":
        C = PID(kp, ki, kd, sample_time=T).discrete_transfer_function()
    else:
        raise ValueError(f"controller must be 'tustin' or 'difference-equation', got {controller!r}")
    Gd = control.sample_system(control.tf(plant), T, "tustin")
    closed = control.feedback(C * Gd, 1)
    to_u = control.feedback(C, Gd)
    y = np.asarray(control.forced_response(closed, T=t, U=r).outputs, dtype=float).reshape(-1)
    u = np.asarray(control.forced_response(to_u, T=t, U=r).outputs, dtype=float).reshape(-1)
    return LoopResult(t=t, y=y, u=u, e=r - y, r=r)


def gain_rows(gains: Sequence[float] | Sequence[Sequence[float]] | np.ndarray) -> np.ndarray:
    """``gains`` as an ``(N, 3)`` float array of ``(kp, ki, kd)`` rows, ``N >= 1`` (one ``(3,)`` set is one row).

    ValueError naming ``gains`` for any other shape, a NaN or an infinite gain.
    """
    G = np.atleast_2d(np.asarray(gains, dtype=float))
    if G.ndim != 2 or G.shape[1] != 3 or G.shape[0] == 0:
        raise ValueError(f"gains must have shape (3,) or (N, 3), got {np.shape(gains)}")
    if np.isnan(G).any():
        raise ValueError("gains contains NaN")
    if not np.isfinite(G).all():
        raise ValueError("gains must be finite")
    return G


def pid_coefficients_vector(gains: np.ndarray, sample_time: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`coursekit.design.pid.pid_coefficients` for an ``(N, 3)`` array of gains."""
    G = np.atleast_2d(np.asarray(gains, dtype=float))
    if G.ndim != 2 or G.shape[1] != 3:
        raise ValueError(f"gains must have shape (3,) or (N, 3), got {np.shape(gains)}")
    T = validators.sample_time(sample_time)
    return pid_abc(G[:, 0], G[:, 1], G[:, 2], T)


def pid_abc(kp: np.ndarray, ki: np.ndarray, kd: np.ndarray,
            T: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(a, b, c)`` of the Section 5.4 difference equation, element by element (arrays broadcast; no checks)."""
    return kp + ki * T / 2.0 + kd / T, -kp + ki * T / 2.0 - 2.0 * kd / T, kd / T


