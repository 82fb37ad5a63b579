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

__all__ = ["inertia_budget", "linear_validity_figure", "open_loop_steps", "pole_zero_map", "proportional_loci"]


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


def open_loop_steps(plants: "dict[str, control.TransferFunction]", t_final: float = 0.5) -> Figure:
    """Step responses of several open-loop plants (unstable ones diverge)."""
    import control
    import numpy as np

    if not plants:
        raise ValueError("plants must not be empty")
    if not (t_final > 0):
        raise ValueError(f"t_final must be positive, got {t_final!r}")
    t = np.linspace(0.0, t_final, 500)
    fig, ax = plt.subplots(figsize=(7.0, 3.4), layout="constrained")
    for name, G in plants.items():
        resp = control.step_response(G, t)
        ax.plot(resp.time, np.degrees(np.squeeze(resp.outputs)), label=name)
    ax.set_xlabel("time (s)")
    ax.set_ylabel(r"tilt $\theta_p$ (deg) per rad/s of wheel rate")
    ax.axhline(0, color="0.6", lw=0.8)
    ax.legend(fontsize="small")
    ax.set_title("Open-loop step response: a unit step in the wheel rate")
    return fig


def pole_zero_map(plants: "dict[str, control.TransferFunction]") -> Figure:
    """Real poles (x) and zeros (o) of several plants, one row per plant.

    The robot's plants have only real poles and zeros, so each plant gets its own
    row on the real axis; a plant with complex poles is refused (use
    :func:`control.pzmap` for those).
    """
    import control

    if not plants:
        raise ValueError("plants must not be empty")
    fig, ax = plt.subplots(figsize=(7.0, 0.8 + 0.6 * len(plants)), layout="constrained")
    for i, (name, G) in enumerate(plants.items()):
        poles, zeros = control.poles(G), control.zeros(G)
        if any(abs(z.imag) > 1e-9 for z in [*poles, *zeros]):
            raise ValueError(f"plant {name!r} has complex poles or zeros; use control.pzmap")
        ax.scatter(poles.real, [-i] * len(poles), marker="x", s=70, color=f"C{i}")
        ax.scatter(zeros.real, [-i] * len(zeros), marker="o", s=70, facecolors="none", edgecolors=f"C{i}")
        for p in poles.real:
            ax.annotate(f"{p:+.2f}", (p, -i), textcoords="offset points", xytext=(0, 7),
                        ha="center", fontsize="small")
    ax.set_yticks([-i for i in range(len(plants))], list(plants))
    ax.set_ylim(-len(plants) + 0.4, 0.6)
    ax.axvline(0, color="0.6", lw=0.8)
    ax.set_xlabel(r"Re $s$ (1/s); all poles and zeros are real")
    ax.set_title("Poles (x) and zeros (o)")
    return fig


def proportional_loci(G: "control.TransferFunction", k_max: float = 200.0) -> Figure:
    """Closed-loop poles of ``K G`` under unity negative feedback, for K > 0 and K < 0.

    Uses :func:`control.root_locus_map`, which accepts negative gains, so both
    the negative- and the positive-feedback locus are drawn with the same rule.
    """
    import control
    import numpy as np

    if not (k_max > 0):
        raise ValueError(f"k_max must be positive, got {k_max!r}")
    gains = np.concatenate([np.linspace(0, k_max, 400)])
    fig, axes = plt.subplots(1, 2, figsize=(8.0, 3.2), sharey=True, layout="constrained")
    for ax, sign, title in ((axes[0], 1.0, "K > 0"), (axes[1], -1.0, "K < 0")):
        loci = control.root_locus_map(G, sign * gains).loci
        for branch in range(loci.shape[1]):
            ax.plot(loci[:, branch].real, loci[:, branch].imag, lw=1.5)
        open_loop = control.poles(G)
        ax.scatter(open_loop.real, open_loop.imag, marker="x", color="k", zorder=3)
        ax.scatter(control.zeros(G).real, control.zeros(G).imag, marker="o", facecolors="none",
                   edgecolors="k", zorder=3)
        ax.axvspan(0, max(20.0, float(np.max(loci.real)) * 1.05), color="#f4cccc", alpha=0.5, lw=0)
        ax.axvline(0, color="0.5", lw=0.8)
        ax.set_title(f"{title}, |K| up to {k_max:g}")
        ax.set_xlabel(r"Re $s$")
    axes[0].set_ylabel(r"Im $s$")
    return fig


def linear_validity_figure(study: "object", source_range_deg: float) -> Figure:
    """Worst relative gap between linear and nonlinear falls, against initial tilt."""
    import numpy as np

    fig, ax = plt.subplots(figsize=(7.0, 3.2), layout="constrained")
    tilts = np.asarray(study.tilts_deg)  # type: ignore[attr-defined]
    err = np.asarray(study.max_relative_error) * 100  # type: ignore[attr-defined]
    ax.plot(tilts, err, lw=2)
    ax.axhline(study.tolerance * 100, color="C3", ls="--",  # type: ignore[attr-defined]
               label=f"{study.tolerance * 100:g} % tolerance")  # type: ignore[attr-defined]
    ax.axvline(source_range_deg, color="0.4", ls=":", label=f"thesis's range, {source_range_deg:g} deg")
    largest = study.largest_valid_tilt_deg  # type: ignore[attr-defined]
    if np.isfinite(largest):
        ax.axvline(largest, color="C2", ls="-.", label=f"largest valid tilt, {largest:g} deg")
    ax.set_xlabel("initial tilt (deg)")
    ax.set_ylabel(f"worst gap over {study.duration:g} s (%)")  # type: ignore[attr-defined]
    ax.legend(fontsize="small")
    return fig
