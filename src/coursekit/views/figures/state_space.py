"""Chapter 8's figures (:mod:`coursekit.studies.state_space`): where the LQR's poles go as ``R``
changes, the propeller's state feedback in the sampled loop, and the robot's discrete LQR after a
release.

Every figure is :data:`coursekit.views.figures.style.WIDTH_IN` wide with its panels stacked in one
column, every text at least :data:`~coursekit.views.figures.style.MIN_FONT_PT`; legends sit outside
the axes.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from coursekit.studies.state_space import PropellerLoops, RobotRelease
from coursekit.views.figures import style

__all__ = ["FONT", "propeller_loops_figure", "r_sweep_figure", "robot_release_figure"]

#: The smallest font of these figures, pt.
FONT = style.MIN_FONT_PT


def _style(ax: Any) -> None:
    ax.tick_params(labelsize=FONT)
    ax.xaxis.label.set_size(FONT + 0.5)
    ax.yaxis.label.set_size(FONT + 0.5)
    ax.title.set_size(FONT + 1)
    ax.grid(True, lw=0.4, alpha=0.5)


def r_sweep_figure(factors: np.ndarray, poles: np.ndarray, open_loop: np.ndarray, bryson: np.ndarray,
                   cheap_limit: float) -> Any:
    """The propeller's closed-loop LQR poles in the s-plane as ``R`` goes from small (cheap
    control) to large (expensive control): ``poles`` has shape ``(len(factors), 2)``."""
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    factors = np.asarray(factors, dtype=float)
    poles = np.asarray(poles, dtype=complex)
    if poles.shape != (factors.size, 2):
        raise ValueError(f"poles must have shape ({factors.size}, 2), got {poles.shape}")
    fig, (ax, zoom) = plt.subplots(2, 1, figsize=style.figsize(2, height_in=6.6), layout="constrained")
    norm = LogNorm(factors.min(), factors.max())
    for a, title in ((ax, "the whole sweep"), (zoom, "near the plant")):
        for j in range(2):
            a.plot(poles[:, j].real, poles[:, j].imag, color="0.6", lw=0.8, zorder=1)
            sc = a.scatter(poles[:, j].real, poles[:, j].imag, c=factors, norm=norm, cmap="viridis", s=14,
                           zorder=2)
        a.plot(open_loop.real, open_loop.imag, "x", color="C3", ms=9, mew=2, zorder=3,
               label="open-loop poles (G(s))")
        a.plot(bryson.real, bryson.imag, "o", mfc="none", mec="k", ms=10, mew=1.5, zorder=3,
               label="Bryson's R")
        a.axvline(cheap_limit, color="C1", ls="--", lw=1.0, label="small-R limit of the slow pole")
        a.axhline(0.0, color="k", lw=0.6)
        a.axvline(0.0, color="k", lw=0.6)
        a.set_xlabel("real part (1/s)")
        a.set_ylabel("imaginary part (rad/s)")
        a.set_title(title)
        _style(a)
    lo = float(np.min(poles.real))
    ax.set_xlim(1.08 * lo, 2.0)
    zoom.set_xlim(-7.5, 0.6)
    top = 1.25 * float(np.max(np.abs(poles.imag)))
    for a in (ax, zoom):
        a.set_ylim(-top, top)
    handles, labels = zoom.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=2, fontsize=FONT, frameon=False)
    bar = fig.colorbar(sc, ax=[ax, zoom], shrink=0.8, pad=0.02, aspect=30)
    bar.set_label("R / R (Bryson)", size=FONT + 0.5)
    bar.ax.tick_params(labelsize=FONT)
    return fig


def propeller_loops_figure(loops: PropellerLoops, overshoot_pct: float, settling_time: float,
                           t_max: float = 3.0) -> Any:
    """Above: the unit reference step of the continuous design, its gains held at ``T`` (emulation)
    and the design redone for the sampled plant, with the requirement's overshoot and 2 % band.
    Below, on the same time axis: how far each sampled loop is from the continuous design, at the
    samples. One legend, under both."""
    import matplotlib.pyplot as plt

    fig, (ax, gap) = plt.subplots(2, 1, figsize=style.figsize(2, height_in=6.4), sharex=True, layout="constrained")
    t, y = loops.continuous
    e, d = loops.emulated, loops.discrete
    held = f"same K held at {loops.sample_time * 1e3:.0f} ms"
    ax.plot(t, y, color="k", lw=1.4, label="continuous design")
    ax.step(e.t, e.y, where="post", color="C1", lw=1.2, label=held)
    ax.plot(d.t[::4], d.y[::4], "o", ms=3.2, color="C0", label="K designed for the samples")
    ax.axhline(1.0 + overshoot_pct / 100.0, color="C3", ls=":", lw=1.0)
    ax.text(t_max - 0.05, 1.0 + overshoot_pct / 100.0 + 0.015, f"{overshoot_pct:g} % overshoot", ha="right",
            va="bottom", fontsize=FONT, color="C3")
    ax.axhspan(0.98, 1.02, color="0.85", zorder=0)
    ax.axvline(settling_time, color="C3", ls="--", lw=1.0)
    ax.text(settling_time + 0.05, 0.1, f"required\nsettling {settling_time:g} s", fontsize=FONT, color="C3",
            va="bottom")
    ax.set_ylim(0.0, 1.32)
    ax.set_ylabel("angle / reference")
    ax.set_title("unit step of the reference")
    ref = np.interp(e.t, t, y)
    gap.plot(e.t, 100.0 * (e.y - ref), color="C1", lw=1.2)
    gap.plot(d.t, 100.0 * (d.y - np.interp(d.t, t, y)), color="C0", lw=1.2)
    gap.axhline(0.0, color="k", lw=0.6)
    gap.set_ylabel("sampled − continuous\n(% of the step)")
    gap.set_title("sampled minus continuous, at the samples")
    gap.set_xlabel("time (s)")
    for a in (ax, gap):
        a.set_xlim(0.0, t_max)
        _style(a)
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=2, fontsize=FONT, frameon=False)
    return fig


def robot_release_figure(release: RobotRelease, t_max: float = 2.0) -> Any:
    """The robot's discrete LQR released from a tilt: the tilt, the wheel angle (relative to the
    chassis) and the commanded wheel acceleration, at the samples: three panels stacked on one time axis."""
    import matplotlib.pyplot as plt

    run = release.run
    keep = run.t <= t_max + 1e-12
    fig, axes = plt.subplots(3, 1, figsize=style.figsize(3, height_in=7.2), sharex=True, layout="constrained")
    series = ((np.degrees(run.x[:, 0]), "tilt (deg)", "C0"),
              (np.degrees(run.x[:, 2]), "wheel angle (deg)", "C2"),
              (run.u, "wheel accel. (rad/s²)", "C1"))
    for a, (values, label, color) in zip(axes, series):
        a.step(run.t[keep], values[keep], where="post", color=color)
        a.axhline(0.0, color="k", lw=0.6)
        a.set_xlim(0.0, t_max)
        a.set_ylabel(label)
        _style(a)
    axes[-1].set_xlabel("time (s)")
    axes[0].axvline(release.settling_time, color="C3", ls="--", lw=1.0)
    axes[0].text(release.settling_time + 0.05, 0.6 * release.tilt_deg, "within 2 %\nfrom here", fontsize=FONT,
                 color="C3", va="top")
    axes[0].set_title(f"released from {release.tilt_deg:g} deg")
    axes[1].set_title("the wheels run under it")
    axes[2].set_title("the command u[k] = -K x[k]")
    return fig
