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

__all__ = ["filter_sketch", "loop_figure", "split_figure"]

_COLOURS = {"firmware": "#1f77b4", "Kalman": "#d62728", "accelerometer alone": "#7f7f7f",
            "complementary (firmware)": "#1f77b4"}


def _plt() -> Any:
    import matplotlib.pyplot as plt

    return plt


def filter_sketch() -> Any:
    """The complementary filter's block diagram."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7.5, 2.6))
    ax.set_xlim(0, 10)
    ax.set_ylim(0, 4)
    ax.axis("off")
    box = {"boxstyle": "round,pad=0.4", "facecolor": "#f3f3f3", "edgecolor": "black"}
    ax.text(0.1, 3.0, "accelerometer\natan2(ay, az)", fontsize=10, va="center")
    ax.text(0.1, 1.0, "gyroscope\nrate gx / 131", fontsize=10, va="center")
    ax.text(4.3, 3.0, r"$F(s)=\dfrac{1}{\tau s+1}$", fontsize=11, va="center", ha="center", bbox=box)
    ax.text(4.3, 1.0, r"$\dfrac{\tau}{\tau s+1}$", fontsize=11, va="center", ha="center", bbox=box)
    ax.text(7.0, 2.0, "+", fontsize=14, va="center", ha="center",
            bbox={"boxstyle": "circle,pad=0.3", "facecolor": "white", "edgecolor": "black"})
    ax.text(8.6, 2.0, r"$\hat\theta$", fontsize=12, va="center")
    arrow = {"arrowstyle": "->", "lw": 1.2}
    ax.annotate("", xy=(3.2, 3.0), xytext=(2.2, 3.0), arrowprops=arrow)
    ax.annotate("", xy=(3.4, 1.0), xytext=(2.2, 1.0), arrowprops=arrow)
    ax.annotate("", xy=(6.75, 2.2), xytext=(5.4, 3.0), arrowprops=arrow)
    ax.annotate("", xy=(6.75, 1.75), xytext=(5.2, 1.0), arrowprops=arrow)
    ax.annotate("", xy=(8.5, 2.0), xytext=(7.3, 2.0), arrowprops=arrow)
    ax.text(4.3, 3.75, "low-pass: trusted slowly", fontsize=9, ha="center")
    ax.text(4.3, 0.2, r"the rate's integral $1/s$, high-passed by $\tau s/(\tau s+1)$", fontsize=9, ha="center")
    fig.tight_layout()
    return fig


def split_figure(taus: dict[str, float], frequencies: Sequence[float] | None = None) -> Any:
    """``|F|`` (solid) and ``|1 - F|`` (dashed) for each named ``tau`` (s), crossovers marked."""
    if not taus:
        raise ValueError("taus must name at least one time constant")
    plt = _plt()
    w = np.logspace(-2, 2, 400) if frequencies is None else np.asarray(frequencies, dtype=float)
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    for name, tau in taus.items():
        low, high = es.magnitudes(tau, w)
        colour = _COLOURS.get(name, None)
        ax.loglog(w, low, color=colour, lw=2, label=f"{name}: accelerometer path F")
        ax.loglog(w, high, color=colour, lw=2, ls="--", label=f"{name}: gyro path 1 - F")
        ax.axvline(1.0 / tau, color=colour, lw=0.8, ls=":")
    ax.set_xlabel("frequency (rad/s)", fontsize=10)
    ax.set_ylabel("magnitude", fontsize=10)
    ax.set_ylim(1e-3, 2.0)
    ax.tick_params(labelsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=9, loc="lower left", framealpha=0.95)
    ax.set_title("Two paths that add up to one; dotted lines at the crossover 1/τ", fontsize=10)
    fig.tight_layout()
    return fig


def loop_figure(traces: Sequence[es.LoopTrace]) -> Any:
    """Each trace's estimation error (deg) and wheel-rate command (rad/s), on a shared time axis."""
    if not traces:
        raise ValueError("traces must hold at least one run")
    plt = _plt()
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7.5, 5.0), sharex=True)
    for tr in traces:
        colour = _COLOURS.get(tr.estimator, None)
        thin = tr.estimator == "accelerometer alone"
        style = {"color": colour, "lw": 0.6 if thin else 1.6, "alpha": 0.4 if thin else 1.0, "label": tr.estimator}
        ax1.plot(tr.time, np.degrees(tr.estimate - tr.tilt), **style)
        ax2.plot(tr.time, tr.command, **style)
    ax1.set_ylabel("estimate - tilt (deg)", fontsize=10)
    ax2.set_ylabel("wheel-rate command (rad/s)", fontsize=10)
    ax2.set_xlabel("time (s)", fontsize=10)
    ax1.set_ylim(-0.1, 0.1)
    ax2.set_ylim(-1.0, 1.0)
    ax1.set_title("After the release from 3°: the accelerometer alone is clipped at ±0.1° and ±1 rad/s",
                  fontsize=10)
    for ax in (ax1, ax2):
        ax.tick_params(labelsize=9)
        ax.grid(True, alpha=0.3)
    ax2.legend(fontsize=9, loc="lower right", ncol=3, framealpha=0.95)
    fig.tight_layout()
    return fig
