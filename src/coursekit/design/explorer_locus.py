"""The compensated loop of the root-locus explorer, its locus on an adaptive gain grid, the requirement region.

The pieces :func:`coursekit.design.explorer.update` is built from, each a pure
function of coefficient arrays (highest power first):

* :func:`loop_polynomials`: the loop shape ``L(s) = (s + z_PD)(s + z_PI) N(s) /
  (s D(s))`` of cintra2021's PID around ``G(s) = N(s)/D(s)``, not simplified;
* :func:`locus_gain_grid` and :func:`sorted_locus`: the gains at which the locus
  is drawn (half log-spaced around a reference gain, half inserted where the
  roots move furthest) and the roots there, sorted into continuous branches
  (:func:`coursekit.numerics.locus_roots`, :func:`coursekit.numerics.sort_branches`);
  :func:`reference_gain` and :func:`plot_scale` give the grid its scale;
* :func:`requirement_region` and :func:`in_region`: the poles that meet the
  overshoot and settling-time requirements.

They live apart from :mod:`coursekit.design.explorer` (which holds what the
explorer offers: its models, slider ranges, starting designs and the
:func:`~coursekit.design.explorer.update` a slider calls) because they are the
explorer's geometry, independent of any plant object or slider.
"""

from __future__ import annotations

import math

import control
import numpy as np

from coursekit.design import rootlocus, specs
from coursekit.numerics import locus_roots, match_consecutive_rows, sort_branches

__all__ = [
    "GAIN_DECADES",
    "N_GAINS",
    "in_region",
    "locus_gain_grid",
    "loop_polynomials",
    "plot_scale",
    "reference_gain",
    "requirement_region",
    "sorted_locus",
]

#: Number of gains on the locus grid, and the span of the log-spaced grid around the reference gain.
N_GAINS = 240
GAIN_DECADES = (-3.0, 3.0)


def loop_polynomials(num: np.ndarray, den: np.ndarray, pd_zero: float,
                     pi_zero: float) -> tuple[np.ndarray, np.ndarray]:
    """``L(s) = (s + z_PD)(s + z_PI) N(s) / (s D(s))``, not simplified: ``(loop_num, loop_den)``."""
    zeros = np.polymul([1.0, pd_zero], [1.0, pi_zero])
    return np.polymul(zeros, num), np.polymul([1.0, 0.0], den)


def requirement_region(overshoot_pct: float, settling_time: float) -> tuple[float, float]:
    """``(zeta_min, sigma_max)``: poles with damping ratio ``>= zeta_min`` and real part ``<= sigma_max`` meet both requirements."""
    zeta = float(specs.damping_ratio(overshoot_pct))
    pole = complex(specs.design_pole(overshoot_pct, settling_time))
    return zeta, float(pole.real)


def in_region(points: np.ndarray, zeta_min: float, sigma_max: float) -> np.ndarray:
    """Which ``points`` lie in the region (damping ratio ``>= zeta_min``, real part ``<= sigma_max``)."""
    p = np.asarray(points, dtype=complex)
    with np.errstate(invalid="ignore"):
        cos_angle = -p.real / np.abs(p)  # = damping ratio of a pole at p
        return np.isfinite(p) & (p.real <= sigma_max + 1e-12) & (cos_angle >= zeta_min - 1e-12)


def plot_scale(poles: np.ndarray, zeros: np.ndarray, design_pole: complex) -> float:
    """A length on the s-plane: the largest distance of the poles, zeros and design pole from 0."""
    pts = np.concatenate([np.asarray(poles, dtype=complex), np.asarray(zeros, dtype=complex),
                          [design_pole]])
    pts = pts[np.isfinite(pts)]
    return float(max(1.0, np.max(np.abs(pts)))) if pts.size else 1.0


def locus_gain_grid(loop_num: np.ndarray, loop_den: np.ndarray, gain_sign: int, k_ref: float,
                    n_gains: int = N_GAINS, scale: float = 1.0) -> np.ndarray:
    """``n_gains`` gain magnitudes (``0`` first, increasing) for a smooth locus.

    Half of them log-spaced over :data:`GAIN_DECADES` around ``k_ref``; the rest
    inserted, in up to four rounds, in the intervals where the roots move furthest
    (more than 2 % of ``scale`` in total), skipping intervals where every root is
    already far outside the plot (beyond ``20 scale``).
    """
    return sorted_locus(loop_num, loop_den, gain_sign, k_ref, n_gains, scale)[0]


def sorted_locus(loop_num: np.ndarray, loop_den: np.ndarray, gain_sign: int, k_ref: float,
                 n_gains: int, scale: float) -> tuple[np.ndarray, np.ndarray]:
    """:func:`locus_gain_grid` and the sorted locus on it (the roots computed once)."""
    n_base = max(2, n_gains // 2)
    grid = np.concatenate([[0.0], k_ref * np.logspace(*GAIN_DECADES, n_base - 1)])
    with np.errstate(all="ignore"):
        roots = locus_roots(loop_num, loop_den, gain_sign * grid, sort=False)
    big = 1e6 * scale
    for _ in range(4):
        budget = n_gains - grid.size
        if budget <= 0:
            break
        with np.errstate(all="ignore"):
            rr = np.where(np.isfinite(roots), roots, big)
            _best, jump = match_consecutive_rows(rr)
            near = np.min(np.abs(rr), axis=1)
        on_plot = np.minimum(near[:-1], near[1:]) < 20.0 * scale
        candidates = np.flatnonzero((jump > 0.02 * scale) & on_plot)
        if candidates.size == 0:
            break
        chosen = candidates[np.argsort(jump[candidates])[::-1][:budget]]
        lo, hi = grid[chosen], grid[chosen + 1]
        mid = np.where(lo > 0, np.sqrt(lo * hi), 0.5 * hi)
        mid = mid[(mid > lo) & (mid < hi)]
        if mid.size == 0:
            break
        with np.errstate(all="ignore"):
            new_roots = locus_roots(loop_num, loop_den, gain_sign * mid, sort=False)
        grid = np.concatenate([grid, mid])
        roots = np.concatenate([roots, new_roots])
        order = np.argsort(grid, kind="stable")
        grid, roots = grid[order], roots[order]
    with np.errstate(all="ignore"):
        return grid, sort_branches(roots)


def reference_gain(loop_num: np.ndarray, loop_den: np.ndarray, pole: complex, gain: float) -> float:
    """A gain scale for the locus grid: the magnitude-condition gain at the design pole."""
    try:
        k = abs(float(rootlocus.gain_for_point(control.tf(loop_num, loop_den), pole)))
    except Exception:  # the design pole on a zero or pole of the loop
        k = math.nan
    if not (math.isfinite(k) and k > 0):
        k = abs(gain) if gain != 0 else 1.0
    return k
