"""Figures of chapter 10's bring-up section (issue 23, item 6): the firmware image on the emulator.

* :func:`pil_figure`: the image in simavr (processor in the loop) against the Python twin, a release
  from 5 degrees: both tilts, and their difference inside the tolerance the tests hold it to;
* :func:`fall_figure`: the fall test through the host tool, the telemetry's tilt with the wheels
  locked and the fitted ``A e^{pt} + B e^{-pt}``.

Figures are matplotlib (imported when drawn) and are returned, not shown;
:data:`~coursekit.views.figures.style.WIDTH_IN` wide, texts at least
:data:`~coursekit.views.figures.style.MIN_FONT_PT`, legends below the axes.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from typing import Any

import numpy as np

from coursekit.views.figures import style

__all__ = ["fall_figure", "pil_figure"]


def _plt() -> Any:
    import matplotlib.pyplot as plt

    logging.getLogger("matplotlib").setLevel(logging.ERROR)
    return plt


def pil_figure(pil: Any, twin: Any, tolerance_deg: float, t_max: float = 1.5) -> Any:
    """The PIL run's tilt and the twin's (deg) against time, and their difference tick by tick."""
    n = min(len(pil.tilt), len(twin.tilt))
    if n == 0:
        raise ValueError("pil and twin must both have control ticks (a PilRun and a twin run)")
    if not tolerance_deg > 0 or not t_max > 0:
        raise ValueError(f"tolerance_deg and t_max must be positive, got {tolerance_deg!r}, {t_max!r}")
    plt = _plt()
    fs = style.MIN_FONT_PT
    fig, (ax, ax_d) = plt.subplots(2, 1, figsize=style.figsize(2, height_in=5.6), sharex=True, layout="constrained")
    t = np.asarray(twin.t[:n])
    ax.plot(twin.t, twin.tilt, color="#1f77b4", lw=3.0, label="Python twin (double precision)")
    ax.plot(pil.t, pil.tilt, color="#d62728", lw=1.4, ls="--", label="firmware image in simavr (float32)")
    diff = np.asarray(pil.tilt[:n]) - np.asarray(twin.tilt[:n])
    ax_d.plot(t, diff, color="0.2", lw=1.2, label="image minus twin")
    for sign in (1, -1):
        ax_d.axhline(sign * tolerance_deg, color="#d62728", lw=0.8, ls=":")
    ax_d.set_ylim(-1.6 * tolerance_deg, 1.6 * tolerance_deg)
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_ylabel("tilt (deg)", fontsize=fs)
    ax_d.set_ylabel("difference (deg)", fontsize=fs)
    ax_d.set_xlabel("time after release (s)", fontsize=fs)
    ax_d.set_xlim(0.0, t_max)
    ax_d.plot([], [], color="#d62728", lw=0.8, ls=":", label=f"the tests' tolerance, ±{tolerance_deg:g} deg")
    handles, labels = [], []
    for a in (ax, ax_d):
        h, lab = a.get_legend_handles_labels()
        handles += h
        labels += lab
        a.tick_params(labelsize=fs)
        a.grid(alpha=0.3)
    fig.legend(handles, labels, loc="outside lower center", fontsize=fs, ncols=1, frameon=False)
    return fig


def fall_figure(frames: Sequence[Any], fit: Any, t_max: float | None = None) -> Any:
    """The fall test: the telemetry's tilt (deg) against time, with the fit over its window."""
    if len(frames) < 2:
        raise ValueError("frames must hold the recorded fall (two telemetry frames at least)")
    plt = _plt()
    fs = style.MIN_FONT_PT
    t = np.array([(f.t_ms - frames[0].t_ms) / 1000 for f in frames])
    tilt = np.array([f.tilt_deg for f in frames])
    fig, ax = plt.subplots(figsize=style.figsize(1, height_in=3.6), layout="constrained")
    ax.plot(t, tilt, "o", color="#1f77b4", ms=3.2, label="telemetry, 50 Hz")
    lo, hi = fit.window
    tt = np.linspace(lo, hi, 200)
    inside = (t >= lo) & (t <= hi)
    a, b = np.linalg.lstsq(np.column_stack([np.exp(fit.rate * (t[inside] - lo)), np.exp(-fit.rate * (t[inside] - lo))]),
                           tilt[inside], rcond=None)[0]
    ax.plot(tt, a * np.exp(fit.rate * (tt - lo)) + b * np.exp(-fit.rate * (tt - lo)), color="#d62728", lw=2.0,
            label=f"fit: p = {fit.rate:.2f} 1/s")
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel("time after the hold (s)", fontsize=fs)
    ax.set_ylabel("tilt (deg)", fontsize=fs)
    right = t_max if t_max is not None else min(float(t[-1]), hi + 0.3)
    shown = tilt[t <= right]
    pad = 0.08 * (float(shown.max() - shown.min()) or 1.0)
    ax.set_xlim(0.0, right)
    ax.set_ylim(float(shown.min()) - pad, float(shown.max()) + pad)
    ax.tick_params(labelsize=fs)
    ax.grid(alpha=0.3)
    fig.legend(loc="outside lower center", fontsize=fs, ncols=2, frameon=False)
    return fig
