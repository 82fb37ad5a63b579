"""Figures for the chapters. Each function returns a matplotlib Figure and takes
its numbers from :mod:`coursekit.params`, never from literals."""

from __future__ import annotations

import logging

import matplotlib.pyplot as plt
from matplotlib.figure import Figure

from coursekit.params import TwoWheeledPendulumParams

# python-control's root-locus plots log an aspect-ratio warning through the
# matplotlib logger on every call; in the book that would be stderr noise.
logging.getLogger("matplotlib").setLevel(logging.ERROR)

__all__ = ["inertia_budget"]


def inertia_budget(base: TwoWheeledPendulumParams | None = None) -> Figure:
    """Chassis inertia about the axle, split into J_p and m_p l^2, for both
    chassis-inertia formulas (Eq. (62) as printed and the uniform rectangle)."""
    base = base or TwoWheeledPendulumParams()
    labels, own, offset = [], [], []
    for formula, label in (("eq62-as-printed", "Eq. (62) as printed\n$m_p(L+H)^2/12$"),
                           ("uniform-rectangle", "uniform rectangle\n$m_p(L^2+H^2)/12$")):
        p = TwoWheeledPendulumParams(**{**_fields(base), "chassis_inertia": formula})
        labels.append(label)
        own.append(p.J_p * 1e3)
        offset.append(p.m_p * p.l**2 * 1e3)
    fig, ax = plt.subplots(figsize=(7.0, 3.0), layout="constrained")
    ax.barh(labels, own, color="#4c72b0", label="$J_p$ (about the centre of mass)")
    ax.barh(labels, offset, left=own, color="#dd8452", label="$m_p l^2$ (parallel-axis term)")
    for y, (a, b) in enumerate(zip(own, offset)):
        ax.text(a + b, y, f"  {a + b:.2f}", va="center")
    ax.set_xlabel("inertia about the wheel axle (g m$^2$ = $10^{-3}$ kg m$^2$)")
    ax.set_xlim(0, max(a + b for a, b in zip(own, offset)) * 1.2)
    ax.invert_yaxis()
    fig.legend(loc="outside upper center", ncols=2, fontsize="small", frameon=False)
    return fig


def _fields(p: TwoWheeledPendulumParams) -> dict[str, object]:
    return {k: getattr(p, k) for k in ("g", "m_p", "R", "m_r", "H", "L", "l")}
