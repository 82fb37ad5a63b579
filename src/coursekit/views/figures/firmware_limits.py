"""Figures of chapter 7's "The firmware's own limits" (data from :mod:`coursekit.studies.firmware_limits`).

* :func:`windup_figure`: the windup experiment, the tilt and the integrator against time, one line
  per controller on the twin, with the independent plain loop's dashed beside it;
* :func:`limit_cycle_figure`: the Fig. 43 release's residual oscillation per micro-step mode, with
  the listing's integer timer and with an exact one, beside the accelerometer's one-LSB tilt.

Figures are matplotlib (imported when drawn) and are returned, not shown; they are
:data:`~coursekit.views.figures.style.WIDTH_IN` wide, their texts at least
:data:`~coursekit.views.figures.style.MIN_FONT_PT`, their legends below the axes.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from coursekit.studies.firmware_limits import COMMAND_LIMIT, WINDUP_CASE, LimitCycle, PlainRun, WindupRun
from coursekit.views.figures import style

__all__ = ["limit_cycle_figure", "windup_figure"]

_STYLE = {"listing": ("#1f77b4", "the listing's dPID (velocity form)"),
          "none": ("#d62728", "positional, no anti-windup"),
          "clamp": ("#2ca02c", "positional, conditional integration"),
          "back-calculation": ("#9467bd", "positional, back-calculation")}


def _plt() -> Any:
    import matplotlib.pyplot as plt

    logging.getLogger("matplotlib").setLevel(logging.ERROR)
    return plt


def windup_figure(runs: Mapping[str, WindupRun], plain: Mapping[str, PlainRun] | None = None,
                  t_max: float = 2.0) -> Any:
    """Tilt (deg) and integrator (speed units) against time, per controller; ``plain`` dashed."""
    if not runs or not all(isinstance(r, WindupRun) for r in runs.values()):
        raise ValueError("runs must map controller names to WindupRun (from windup_runs())")
    if any(name not in _STYLE for name in runs):
        raise ValueError(f"runs: names must be among {sorted(_STYLE)}, got {sorted(runs)}")
    if t_max <= 0 or not math.isfinite(t_max):
        raise ValueError(f"t_max must be a positive number of seconds, got {t_max!r}")
    plt = _plt()
    fs = style.MIN_FONT_PT
    fig, (ax_t, ax_i) = plt.subplots(2, 1, figsize=(style.WIDTH_IN, 7.0), sharex=True, layout="constrained")
    for name, r in runs.items():
        colour, label = _STYLE[name]
        lw = 3.2 if name == "listing" else 1.6          # drawn wide: the others lie on it
        ax_t.plot(r.t, r.tilt, color=colour, lw=lw, label=label + (", falls" if r.fell else ""))
        ax_i.plot(r.t, r.integrator, color=colour, lw=lw)
    for name, p in (plain or {}).items():
        colour, _ = _STYLE[name]
        ax_t.plot(p.t, p.tilt, color=colour, lw=1.0, ls="--")
        ax_i.plot(p.t, p.integrator, color=colour, lw=1.0, ls="--")
    if plain:
        ax_t.plot([], [], color="0.3", lw=1.0, ls="--", label="same loop, plain linear simulation")
    for sign in (1, -1):
        ax_i.axhline(sign * COMMAND_LIMIT, color="0.5", lw=0.8, ls=":")
    ax_i.annotate(f"output clamp ±{COMMAND_LIMIT:.0f}", (0.985, COMMAND_LIMIT), xycoords=("axes fraction", "data"),
                  xytext=(0, 3), textcoords="offset points", fontsize=fs, va="bottom", ha="right", color="0.3",
                  bbox=dict(fc="white", ec="none", pad=1.0, alpha=0.9), zorder=6)
    ax_t.axhline(0.0, color="0.6", lw=0.6)
    ax_t.set_ylim(-45.0, 80.0)
    ax_i.set_ylim(-2800.0, 2800.0)
    ax_t.set_ylabel("tilt (deg)", fontsize=fs)
    ax_i.set_ylabel("integrator I (speed units)", fontsize=fs)
    ax_i.set_xlabel("time after release (s)", fontsize=fs)
    ax_i.set_xlim(0.0, t_max)
    handles, labels = ax_t.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", fontsize=fs, ncols=1, frameon=False)
    for ax in (ax_t, ax_i):
        ax.tick_params(labelsize=fs)
        ax.grid(alpha=0.3)
    case = WINDUP_CASE
    ax_t.set_title(f"Released from {case['tilt']:g} deg, 1/{case['microstep']} step,\nengaging up to "
                   f"{case['engage_angle']:g} deg", fontsize=fs)
    ax_i.set_title("the PID's integrator", fontsize=fs, loc="left")
    return fig


def limit_cycle_figure(cycles: Sequence[LimitCycle], lsb_tilt: float) -> Any:
    """Bars: the residual peak-to-peak tilt per mode, integer timer and exact timer (log scale)."""
    if not cycles or not all(isinstance(c, LimitCycle) for c in cycles):
        raise ValueError("cycles must be LimitCycle values (from limit_cycles())")
    if not (lsb_tilt > 0 and math.isfinite(lsb_tilt)):
        raise ValueError(f"lsb_tilt must be a positive number of degrees, got {lsb_tilt!r}")
    plt = _plt()
    fs = style.MIN_FONT_PT
    fig, ax = plt.subplots(figsize=(style.WIDTH_IN, 4.2), layout="constrained")
    x = np.arange(len(cycles))
    w = 0.38
    ax.bar(x - w / 2, [c.oscillation for c in cycles], w, color="#d62728", label="the listing's integer timer")
    ax.bar(x + w / 2, [c.oscillation_exact for c in cycles], w, color="#2ca02c", label="an exact timer")
    ax.axhline(lsb_tilt, color="0.3", lw=1.0, ls="--", label="tilt of one accelerometer LSB")
    ax.set_yscale("log")
    ax.set_xticks(x, [("full" if c.microstep == 1 else f"1/{c.microstep}") + " step" for c in cycles], fontsize=fs)
    ax.set_ylabel("residual oscillation,\nlast 2 s (deg p-p)", fontsize=fs)
    ax.set_ylim(1e-4, 1.0)
    ax.tick_params(labelsize=fs)
    ax.grid(alpha=0.3, axis="y")
    fig.legend(loc="outside lower center", fontsize=fs, ncols=1, frameon=False)
    ax.set_title("Released from 3 deg, speed loop off", fontsize=fs)
    return fig
