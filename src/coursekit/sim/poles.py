"""Closed-loop poles of the sampled-data loop, and the sample times that keep it stable.

The loop is the one of :mod:`coursekit.sim.loops`: a continuous plant behind a
zero-order hold, the Section 5.4 discrete PID (cintra2021),
``C(z) = (a z^2 + b z + c)/(z^2 - z)``. With ``num_p/den_p`` the ZOH plant
(:mod:`coursekit.sim.zoh`) its characteristic polynomial is

.. math:: (z^2 - z)\\,den_p(z) + (a z^2 + b z + c)\\,num_p(z),

and its roots are the loop's poles. One kernel computes them for a stack of
rows (each row one plant polynomial pair and one ``(a, b, c)``), with the roots
of all rows from :func:`coursekit.numerics.batched_roots`:

* :func:`loop_poles`: one sample time, many gain sets (the plant from
  ``control.sample_system``);
* :func:`loop_poles_radius_over_sample_times`: one gain set, many sample times
  (the plant from :func:`coursekit.sim.zoh.zoh_polynomials_over_sample_times`);
* :func:`max_stable_sample_time` and :func:`stable_intervals`: scan the sample
  times and refine every stable/unstable edge by bisection
  (:func:`refine_edge`) with :func:`loop_poles`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial

import numpy as np

from coursekit import validators
from coursekit.numerics import batched_roots, conv_rows, deflate_rows
from coursekit.sim.loops import gain_rows, pid_abc, pid_coefficients_vector
from coursekit.sim.zoh import Plant, _zoh_polynomials, as_siso_state_space, zoh_polynomials_over_sample_times

__all__ = [
    "LoopPoles",
    "SampleTimeLimit",
    "loop_poles",
    "loop_poles_radius_over_sample_times",
    "max_stable_sample_time",
    "refine_edge",
    "stable_intervals",
]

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
    plant: Plant,
    gains: Sequence[float] | np.ndarray,
    sample_time: float,
    *,
    cancel_tol: float = 1e-8,
) -> LoopPoles:
    """Closed-loop poles of the sampled-data loop for one ``(3,)`` or many ``(N, 3)`` gain sets.

    The characteristic polynomial is ``(z^2 - z) den_p + (a z^2 + b z + c) num_p``
    with ``num_p/den_p`` the ZOH plant (:func:`coursekit.sim.zoh.zoh_plant_polynomials`)
    and ``a, b, c`` from :func:`coursekit.design.pid.pid_coefficients`. Its roots, for
    all gain sets together, are the eigenvalues of a stack of companion
    matrices (:func:`coursekit.numerics.batched_roots`). Cancellations
    (relative tolerance ``cancel_tol``) are detected and their poles marked in
    :attr:`LoopPoles.fixed`, see there.
    """
    T = validators.sample_time(sample_time)
    return _loop_poles(as_siso_state_space(plant), gains, T, cancel_tol)


def _loop_poles(abc: tuple[np.ndarray, np.ndarray, np.ndarray], gains: Sequence[float] | np.ndarray,
                T: float, cancel_tol: float) -> LoopPoles:
    single = np.asarray(gains, dtype=float).ndim == 1
    G = gain_rows(gains)
    N = G.shape[0]
    num_p, den_p = _zoh_polynomials(*abc, T)
    a, b, c = pid_coefficients_vector(G, T)
    poles, fixed = _pid_loop_roots(np.broadcast_to(num_p, (N, num_p.size)),
                                   np.broadcast_to(den_p, (N, den_p.size)), a, b, c, cancel_tol)
    radius = np.max(np.where(fixed, 0.0, np.abs(poles)), axis=1)
    if np.all(np.abs(poles.imag) == 0.0):
        poles = poles.real
    if single:
        return LoopPoles(poles=poles[0], fixed=fixed[0], radius=radius)
    return LoopPoles(poles=poles, fixed=fixed, radius=radius)


def _pid_loop_roots(num: np.ndarray, den: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray,
                    cancel_tol: float) -> tuple[np.ndarray, np.ndarray]:
    """Poles and fixed-pole mask, each ``(N, n + 2)``, of the loop on every row.

    Row ``i``: the ZOH plant ``num[i]/den[i]`` (``(N, n + 1)`` each, ``num[:, 0] = 0``)
    and the controller coefficients ``a[i], b[i], c[i]``. See :class:`LoopPoles`
    for the cancellations: a controller pole at ``z = 0`` or ``z = 1`` on a zero of
    the plant is divided out of both and appended as a fixed pole; a controller
    zero on its own integrator pole (``a + b + c = 0``) marks the root nearest
    ``z = 1`` as fixed. Rows are grouped by which cancellations they have.
    """
    N, width = num.shape
    scale = np.max(np.abs(num), axis=1)
    scale[scale == 0.0] = 1.0
    at0 = np.abs(num[:, -1]) <= cancel_tol * scale
    at1 = np.abs(num.sum(axis=1)) <= cancel_tol * scale
    poles = np.empty((N, width + 1), dtype=complex)
    fixed = np.zeros((N, width + 1), dtype=bool)
    for f0 in (False, True):
        for f1 in (False, True):
            rows = np.flatnonzero((at0 == f0) & (at1 == f1))
            if rows.size == 0:
                continue
            nump = num[rows]
            ctrl_den = np.array([1.0])
            plant_fixed: list[float] = []
            for root, cancelled in ((0.0, f0), (1.0, f1)):
                if cancelled:
                    nump = deflate_rows(nump, root)
                    plant_fixed.append(root)
                else:
                    ctrl_den = np.polymul(ctrl_den, np.array([1.0, -root]))
            base = conv_rows(np.broadcast_to(ctrl_den, (rows.size, ctrl_den.size)), den[rows])
            deg = max(base.shape[1], nump.shape[1] + 2) - 1
            char = np.zeros((rows.size, deg + 1))
            char[:, deg + 1 - base.shape[1]:] += base
            for coef, power in ((a, 2), (b, 1), (c, 0)):
                term = np.concatenate([nump, np.zeros((rows.size, power))], axis=1)  # num_p * z**power
                char[:, deg + 1 - term.shape[1]:] += coef[rows, None] * term
            if np.any(char[:, 0] == 0.0):
                raise ValueError("gains: a gain set makes the closed loop's leading coefficient vanish")
            roots = batched_roots(char)
            own_fixed = np.zeros(roots.shape, dtype=bool)
            if not f1:  # the integrator pole z = 1 cancelled by the controller's own zero (K_i = 0)
                abc = np.stack([a[rows], b[rows], c[rows]])
                ctrl_scale = np.maximum(np.max(np.abs(abc), axis=0), 1e-300)
                own = np.abs(a[rows] + b[rows] + c[rows]) <= cancel_tol * ctrl_scale
                if own.any():
                    nearest = np.argmin(np.abs(roots - 1.0), axis=1)
                    hit = np.flatnonzero(own)
                    own_fixed[hit, nearest[hit]] = True
            extra = np.broadcast_to(np.array(plant_fixed, dtype=complex), (rows.size, len(plant_fixed)))
            poles[rows] = np.concatenate([roots, extra], axis=1)
            fixed[rows] = np.concatenate([own_fixed, np.ones(extra.shape, dtype=bool)], axis=1)
    return poles, fixed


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
    plant: Plant,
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
    lo_t = validators.sample_time(t_min, "t_min")
    hi_t = validators.sample_time(t_max, "t_max")
    if not lo_t < hi_t:
        raise ValueError(f"t_min must be less than t_max, got {lo_t} and {hi_t}")
    n_grid = validators.integer("n_grid", n_grid, minimum=2)
    gains3 = validators.gain_triple(gains)
    abc = as_siso_state_space(plant)

    def is_stable(T: float) -> bool:
        return bool(_loop_poles(abc, gains3, T, 1e-8).radius[0] < 1.0)

    grid = np.linspace(lo_t, hi_t, int(n_grid))
    radius = loop_poles_radius_over_sample_times(plant, gains3, grid)
    stable = radius < 1.0
    intervals, limit = stable_intervals(grid, stable, partial(refine_edge, is_stable, atol=tol))
    return SampleTimeLimit(limit, grid, radius, tuple(intervals))


def loop_poles_radius_over_sample_times(
    plant: Plant,
    gains: Sequence[float],
    sample_times: Sequence[float] | np.ndarray,
    *,
    cancel_tol: float = 1e-8,
) -> np.ndarray:
    """Largest gain-dependent ``|pole|`` (:attr:`LoopPoles.radius`) at each sample time, all at once.

    The ZOH plant at every sample time from
    :func:`coursekit.sim.zoh.zoh_polynomials_over_sample_times` (one stacked
    computation, for scans over hundreds of sample times), then the same
    kernel as :func:`loop_poles`. Agrees with :func:`loop_poles` at each sample
    time to rounding (the tests check it).
    """
    kp, ki, kd = validators.gain_triple(gains)
    Ts = np.array(validators.sample_times(sample_times))
    num, den = zoh_polynomials_over_sample_times(plant, Ts)
    a, b, c = pid_abc(np.full(Ts.shape, kp), np.full(Ts.shape, ki), np.full(Ts.shape, kd), Ts)
    poles, fixed = _pid_loop_roots(num, den, a, b, c, cancel_tol)
    return np.max(np.where(fixed, 0.0, np.abs(poles)), axis=1)


def refine_edge(stable_at: Callable[[float], bool], a: float, b: float, *,
                atol: float | None = None, rtol: float | None = None) -> float:
    """Bisect the stable/unstable transition in ``(a, b)``; returns the end on the stable side.

    ``stable_at(a)`` says which side ``a`` is on; the bracket is halved until it is
    no wider than ``atol`` (absolute) or ``rtol * b`` (relative to its current
    upper end): give exactly one of the two.
    """
    if (atol is None) == (rtol is None):
        raise ValueError("refine_edge needs exactly one of atol and rtol")
    sa = stable_at(a)
    while b - a > (atol if rtol is None else rtol * b):
        mid = 0.5 * (a + b)
        if stable_at(mid) == sa:
            a = mid
        else:
            b = mid
    return a if sa else b


def stable_intervals(grid: np.ndarray, stable: np.ndarray,
                     edge: Callable[[float, float], float]) -> tuple[list[tuple[float, float]], float | None]:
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
