"""Figures of chapter 9 (estimating the tilt): the filter's sketch, its split in frequency, the closed loop.

* :func:`filter_sketch`: the complementary filter as two paths, the accelerometer's tilt through
  ``F(s)`` and the gyro's rate through ``tau/(tau s + 1)``, summed;
* :func:`split_figure`: ``|F(jw)|`` and ``|1 - F(jw)|`` of the firmware's filter and of the
  steady-state Kalman filter on one axis, each crossover marked;
* :func:`loop_figure`: the tilt estimate's error and the wheel-rate command of each estimator
  in the sampled PID loop.

The numbers come from :mod:`coursekit.studies.estimation`; this module only draws them.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from coursekit.studies import estimation as es
from coursekit.views.figures import style

__all__ = ["filter_sketch", "loop_figure", "split_figure"]

_COLOURS = {"firmware": "#1f77b4", "Kalman": "#d62728", "accelerometer alone": "#7f7f7f",
            "complementary (firmware)": "#1f77b4"}


def _plt() -> Any:
    import matplotlib.pyplot as plt

    return plt


def filter_sketch() -> Any:
    """The complementary filter's block diagram, one column wide."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(style.WIDTH_IN, 2.9))
    ax.set_xlim(0, 10)
    ax.set_ylim(-0.3, 4.15)
    ax.axis("off")
    box = {"boxstyle": "round,pad=0.35", "facecolor": "#f3f3f3", "edgecolor": "black"}
    ax.text(0.0, 3.0, "accelerometer\natan2(ay, az)", va="center")
    ax.text(0.0, 1.0, "gyroscope\nrate gx / 131", va="center")
    ax.text(4.55, 3.0, r"$F(s)=\dfrac{1}{\tau s+1}$", fontsize=11, va="center", ha="center", bbox=box)
    ax.text(4.55, 1.0, r"$\dfrac{\tau}{\tau s+1}$", fontsize=11, va="center", ha="center", bbox=box)
    ax.text(7.6, 2.0, "+", fontsize=14, va="center", ha="center",
            bbox={"boxstyle": "circle,pad=0.3", "facecolor": "white", "edgecolor": "black"})
    ax.text(9.3, 2.0, r"$\hat\theta$", fontsize=13, va="center")
    arrow = {"arrowstyle": "->", "lw": 1.2, "shrinkA": 0, "shrinkB": 0}
    ax.annotate("", xy=(3.52, 3.0), xytext=(2.55, 3.0), arrowprops=arrow)
    ax.annotate("", xy=(3.96, 1.0), xytext=(2.55, 1.0), arrowprops=arrow)
    ax.annotate("", xy=(7.37, 2.16), xytext=(5.8, 2.9), arrowprops=arrow)
    ax.annotate("", xy=(7.37, 1.84), xytext=(5.3, 1.0), arrowprops=arrow)
    ax.annotate("", xy=(9.2, 2.0), xytext=(7.95, 2.0), arrowprops=arrow)
    ax.text(4.55, 3.85, "low-pass: trusted slowly", ha="center")
    ax.text(4.55, 0.0, r"the rate's integral $1/s$, high-passed by $\tau s/(\tau s+1)$", ha="center")
    fig.tight_layout(pad=0.2)
    return fig


def split_figure(taus: dict[str, float], frequencies: Sequence[float] | None = None) -> Any:
    """``|F|`` (solid) and ``|1 - F|`` (dashed) for each named ``tau`` (s), crossovers marked; the
    legend under the axes."""
    if not taus:
        raise ValueError("taus must name at least one time constant")
    plt = _plt()
    w = np.logspace(-2, 2, 400) if frequencies is None else np.asarray(frequencies, dtype=float)
    fig, ax = plt.subplots(figsize=(style.WIDTH_IN, 4.4), layout="constrained")
    for i, (name, tau) in enumerate(taus.items()):
        low, high = es.magnitudes(tau, w)
        colour = _COLOURS.get(name, f"C{i}")
        ax.loglog(w, low, color=colour, lw=2, label=f"{name}: accelerometer path F")
        ax.loglog(w, high, color=colour, lw=2, ls="--", label=f"{name}: gyro path 1 - F")
        ax.axvline(1.0 / tau, color=colour, lw=0.8, ls=":")
    ax.set_xlabel("frequency (rad/s)")
    ax.set_ylabel("magnitude")
    ax.set_ylim(1e-3, 2.0)
    ax.grid(True, which="both", alpha=0.3)
    ax.set_title("Two paths that add up to one\n(dotted: each crossover 1/τ)", fontsize=style.MIN_FONT_PT + 1)
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=_COLOURS.get(name, f"C{i}"), lw=2) for i, name in enumerate(taus)]
    handles += [Line2D([], [], color="0.3", lw=2), Line2D([], [], color="0.3", lw=2, ls="--")]
    labels = [*taus, "solid: F (accelerometer)", "dashed: 1 − F (gyro)"]
    fig.legend(handles, labels, loc="outside lower center", ncol=2, frameon=False)
    return fig


def loop_figure(traces: Sequence[es.LoopTrace]) -> Any:
    """Each trace's estimation error (deg) and wheel-rate command (rad/s), stacked on a shared time
    axis, the legend under them."""
    if not traces:
        raise ValueError("traces must hold at least one run")
    plt = _plt()
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=style.figsize(2, height_in=5.6), sharex=True, layout="constrained")
    for tr in traces:
        colour = _COLOURS.get(tr.estimator, None)
        thin = tr.estimator == "accelerometer alone"
        style_ = {"color": colour, "lw": 0.6 if thin else 1.6, "alpha": 0.4 if thin else 1.0, "label": tr.estimator}
        ax1.plot(tr.time, np.degrees(tr.estimate - tr.tilt), **style_)
        ax2.plot(tr.time, tr.command, **style_)
    ax1.set_ylabel("estimate − tilt (deg)")
    ax2.set_ylabel("wheel-rate\ncommand (rad/s)")
    ax2.set_xlabel("time (s)")
    ax1.set_ylim(-0.1, 0.1)
    ax2.set_ylim(-1.0, 1.0)
    ax1.set_title("After the release from 3° (the accelerometer\nalone is clipped at ±0.1° and ±1 rad/s)",
                  fontsize=style.MIN_FONT_PT + 1)
    for ax in (ax1, ax2):
        ax.grid(True, alpha=0.3)
    fig.legend(*ax2.get_legend_handles_labels(), loc="outside lower center", ncol=2, frameon=False)
    return fig
