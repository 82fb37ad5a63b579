"""Chapter 10's figures and tables: the designs that balance the robot."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import control
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import NullFormatter

from coursekit.design.redesign import Redesign, SampledCheck
from coursekit.studies.balancing import Comparison, Margins
from coursekit.studies.balancing_frequency import Sensitivities, Window
from coursekit.views.figures import style
from coursekit.views.tables import Table

__all__ = ["comparison_table", "crossover_window_figure", "frequency_figure", "margins_table", "nyquist_count_figure",
           "redesign_figure", "sensitivity_figure"]


def redesign_figure(design: Redesign, check: SampledCheck, plant: control.TransferFunction,
                    overshoot_pct: float, settling_time: float) -> Figure:
    """Above: the s-plane (plant poles, the controller's zeros, closed-loop poles, the design pole).
    Below: the loop sampled at 5 ms, tilt for a unit step of the tilt reference, with and without the
    prefilter, and the requirement's overshoot line and settling time. Stacked in one column, each
    panel's legend under it."""
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=style.figsize(2, height_in=7.4), layout="constrained")
    p = control.poles(plant)
    ax1.plot(p.real, p.imag, "x", ms=9, mew=2, color="C3", label="plant poles")
    z1, z2 = design.zeros
    ax1.plot([-z1, -z2], [0, 0], "o", mfc="none", ms=9, mew=2, color="C0", label="controller zeros")
    ax1.plot([-1 / design.pid.tau], [0], "x", ms=9, mew=2, color="C1", label="derivative filter pole")
    cl = design.poles
    ax1.plot(cl.real, cl.imag, "s", ms=6, color="C2", label="closed-loop poles")
    pd_ = design.design_pole
    ax1.plot([pd_.real, pd_.real], [pd_.imag, -pd_.imag], "*", ms=14, color="k", label="design pole $P_d$")
    ax1.axhline(0, color="0.7", lw=0.8)
    ax1.axvline(0, color="0.7", lw=0.8)
    ax1.set_xlim(-1.25 * max(z1, z2, 2 * abs(pd_.real)), 1.5 * float(np.max(p.real)) + 1)
    ax1.set_ylim(-1.6 * pd_.imag, 1.6 * pd_.imag)
    ax1.set_xlabel("Re s (rad/s)")
    ax1.set_ylabel("Im s (rad/s)")
    ax1.set_title("s-plane (the filter pole is off to the left)", fontsize=style.MIN_FONT_PT + 1)
    ax1.legend(loc="upper center", bbox_to_anchor=(0.5, -0.22), ncol=2, frameon=False)
    ax2.plot(check.t, check.response, label="with the reference prefilter")
    ax2.plot(check.t, check.raw_response, "--", label="without (zeros in the reference path)")
    yf = check.final_value
    ax2.axhline(yf * (1 + overshoot_pct / 100), color="C3", ls=":", lw=1, label=f"{overshoot_pct:g} % overshoot")
    ax2.axvline(settling_time, color="0.5", ls=":", lw=1, label=f"required settling, {settling_time:g} s")
    ax2.set_xlim(0, 1.5)
    ax2.set_xlabel("time (s)")
    ax2.set_ylabel("tilt / tilt reference")
    ax2.set_title("sampled at 5 ms (zero-order hold)", fontsize=style.MIN_FONT_PT + 1)
    ax2.legend(loc="upper center", bbox_to_anchor=(0.5, -0.22), ncol=1, frameon=False)
    return fig


def frequency_figure(loops: Mapping[str, Any]) -> Figure:
    """Bode magnitude and phase, and the Nyquist curve, of each loop broken at the plant input,
    stacked in one column (the two Bode panels share the frequency axis); the legend above them."""
    fig = plt.figure(figsize=style.figsize(3, height_in=8.6), layout="constrained")
    grid = fig.add_gridspec(3, 1, height_ratios=(1.0, 1.0, 1.35))
    mag = fig.add_subplot(grid[0])
    phase = fig.add_subplot(grid[1], sharex=mag)
    nyq = fig.add_subplot(grid[2])
    for i, (name, L) in enumerate(loops.items()):
        dt = L.dt if L.dt not in (None, 0) else None
        wmax = math.pi / dt * 0.999 if dt else 1e3
        w = np.geomspace(1e-1, wmax, 1500)
        resp = np.asarray(L(np.exp(1j * w * dt)) if dt else L(1j * w)).reshape(-1)
        c = f"C{i}"
        mag.semilogx(w, 20 * np.log10(np.abs(resp)), color=c, label=name)
        phase.semilogx(w, np.degrees(np.unwrap(np.angle(resp))), color=c)
        nyq.plot(resp.real, resp.imag, color=c)
        nyq.plot(resp.real, -resp.imag, color=c, ls=":", lw=0.8)
    mag.axhline(0, color="0.5", lw=0.8)
    mag.set_ylabel("|L| (dB)")
    mag.tick_params(labelbottom=False)
    mag.set_title("Bode plot", fontsize=style.MIN_FONT_PT + 1)
    phase.set_xlabel("frequency (rad/s)")
    phase.set_ylabel("phase of L (deg)")
    for ax in (mag, phase):
        ax.grid(True, which="major", color="0.9", lw=0.6)
    nyq.plot([-1], [0], "r+", ms=12, mew=2)
    nyq.set_xlim(-4, 2)
    nyq.set_ylim(-3, 3)
    nyq.set_xlabel("Re L")
    nyq.set_ylabel("Im L")
    nyq.set_title("Nyquist (zoomed on -1; dotted: $\\omega < 0$)", fontsize=style.MIN_FONT_PT + 1)
    fig.legend(loc="outside upper center", ncol=len(loops) if len(loops) <= 3 else 2, frameon=False)
    return fig


def nyquist_count_figure(designs: Mapping[str, Any]) -> Figure:
    """One Nyquist plot per loop (``{title: (L, NyquistCount)}``), zoomed on -1, with the count of the
    criterion in its title: P open-loop poles in the right half-plane, N clockwise encirclements of -1,
    Z = N + P closed-loop poles there. Solid: w > 0, dotted: w < 0; arrows point the way w increases.
    The plots are stacked in one column, the legend of the two line styles above them."""
    views = []
    for title, (L, count) in designs.items():
        w = np.geomspace(1e-3, 1e4, 4000)
        resp = np.asarray(L(1j * w)).reshape(-1)
        left = min(-4.0, 1.15 * float(np.real(L(0.0)))) if np.isfinite(L(0.0)) else -4.0
        half = (2.0 - left) / 2.0
        shown = np.flatnonzero((resp.real > left) & (resp.real < 2.0) & (np.abs(resp.imag) < half))
        # as tall as the curve inside that square, and a little more: a view wider than tall fills
        # the column without an empty band
        height = max(1.5, 1.25 * float(np.max(np.abs(resp.imag[shown])))) if shown.size else half
        views.append((title, count, resp, shown, left, height))
    ratios = [2 * v[5] / (2.0 - v[4]) for v in views]
    fig, axes = plt.subplots(len(views), 1, squeeze=False, layout="constrained", height_ratios=ratios,
                             figsize=style.figsize(len(views), height_in=0.4 + sum(0.95 + 3.95 * r for r in ratios)))
    for ax, (title, count, resp, shown, left, height) in zip(axes[:, 0], views):
        ax.plot(resp.real, resp.imag, color="C0", label="$\\omega > 0$")
        ax.plot(resp.real, -resp.imag, color="C0", ls=":", label="$\\omega < 0$")
        inside = shown[np.isin(shown + 3, shown)]                    # an arrow's both ends in view
        inside = inside[np.abs(resp.imag[inside]) < 0.95 * height]
        for k in inside[[len(inside) // 3, 2 * len(inside) // 3]] if inside.size > 10 else []:
            # the way w increases: a triangle turned along the curve (the aspect is equal, so the
            # angle in data units is the angle on the page)
            turn = math.degrees(math.atan2(resp.imag[k + 3] - resp.imag[k], resp.real[k + 3] - resp.real[k]))
            ax.plot([resp.real[k + 1]], [resp.imag[k + 1]], marker=(3, 0, turn - 90.0), ms=8, color="C0", ls="none")
        ax.plot([-1], [0], "r+", ms=14, mew=2.5)
        ax.annotate("$-1$", (-1, 0), xytext=(-22, 8), textcoords="offset points", color="r", fontsize=11,
                    bbox={"fc": "white", "ec": "none", "pad": 0.5}, zorder=5)
        ax.set_xlim(left, 2.0)
        ax.set_ylim(-height, height)
        ax.set_aspect("equal")
        ax.axhline(0, color="0.7", lw=0.6)
        ax.axvline(0, color="0.7", lw=0.6)
        ax.set_xlabel("Re L(jω)")
        ax.set_ylabel("Im L(jω)")
        ax.set_title(f"{title}\nP = {count.open_loop_unstable}, N = {count.encirclements}, "
                     f"Z = N + P = {count.closed_loop_unstable}", fontsize=11)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside upper center", ncol=2, frameon=False)
    return fig


def margins_table(rows: Mapping[str, tuple[Margins, Margins]]) -> Table:
    """Continuous and sampled margins of each design: how far the gain may drop and rise, the
    phase margin and the peak of |S|. "none" is written only where the computation found no limit,
    and "unstable" where the loop at its nominal gain is unstable (its margins mean nothing)."""
    def fmt(m: Margins) -> list[str]:
        if not m.stable:
            return ["unstable"] * 4
        low = "none" if not math.isfinite(m.lower_gain_margin) else f"{m.lower_gain_margin:.3f}"
        up = "none" if not math.isfinite(m.upper_gain_margin) else f"{m.upper_gain_margin:.2f}"
        pm = "none" if not math.isfinite(m.phase_margin) else f"{m.phase_margin:.0f}"
        return [low, up, pm, f"{m.peak_sensitivity:.2f}"]
    return Table(["design", "gain may drop to (cont.)", "gain may rise to (cont.)", "phase margin, deg (cont.)",
                  "peak |S| (cont.)", "gain may drop to (5 ms)", "gain may rise to (5 ms)",
                  "phase margin, deg (5 ms)", "peak |S| (5 ms)"],
                 [[name, *fmt(c), *fmt(d)] for name, (c, d) in rows.items()])


def comparison_table(rows: Sequence[Comparison]) -> Table:
    """The chapter's comparison of every design on the twin."""
    def mode(m: int) -> str:
        return f"1/{m}"
    out = []
    for r in rows:
        out.append([r.design, mode(r.microstep), "yes" if r.balanced_5deg else "no",
                    f"{r.recoverable_tilt:.1f}" if r.recoverable_tilt else "-",
                    f"{r.largest_push:.2f}" if r.largest_push else "-",
                    f"{1000 * r.drift:.0f}" if math.isfinite(r.drift) else "fell",
                    f"{r.peak_speed:.0f}", f"{100 * r.accel_limited:.1f}" if math.isfinite(r.accel_limited) else "-",
                    f"{r.command_noise:.2f}" if math.isfinite(r.command_noise) else "fell"])
    return Table(["design", "step mode", "balances from 5 deg", "recoverable tilt (deg)", "largest push (N s)",
                  "drift after 0.2 N s (mm)", "peak speed (of 300 units)", "periods cut by MAX_ACCEL (%)",
                  "command noise (units, std)"], out)


def sensitivity_figure(designs: Mapping[str, tuple[Sensitivities, Sensitivities]]) -> Figure:
    """The magnitudes of S, T, PS and CS against frequency, one panel each, stacked in one column on a
    shared frequency axis, for every design (``{name: (design loop, with the lags)}``): solid on the
    design's loop, dashed with the gyro's filter and the hold's lag; on the |CS| panel, where the noise
    band (twice the unstable pole) starts. The legend, below, names the colours and the two line styles."""
    from matplotlib.lines import Line2D

    fig, axes = plt.subplots(4, 1, figsize=style.figsize(4, height_in=10.2), sharex=True, layout="constrained")
    panels = (("S", "|S|: disturbance at the tilt, to the tilt"), ("T", "|T|: tilt-sensor noise, into the tilt"),
              ("PS", "|PS|: tilt (rad) per rad/s on the wheel command"),
              ("CS", "|CS|: wheel command (rad/s) per rad of tilt noise"))
    for ax, (key, title) in zip(axes, panels):
        for i, (name, (bare, lagged)) in enumerate(designs.items()):
            ax.loglog(bare.w, getattr(bare, key), color=f"C{i}", lw=1.6, label=name)
            ax.loglog(lagged.w, getattr(lagged, key), color=f"C{i}", lw=1.1, ls="--",
                      label=f"{name}, with the lags")
        if key in ("S", "T"):
            ax.axhline(1.0, color="0.5", lw=0.8, ls=":")
            ax.set_ylim(1e-3, 10.0)
        elif key == "PS":
            ax.set_ylim(1e-5, 0.2)
        else:
            band = next(iter(designs.values()))[0].noise_band
            ax.axvline(band, color="0.4", lw=0.9, ls=":")
            ax.annotate("2p", (band, 3e3), xytext=(5, 0), textcoords="offset points", color="0.3")
        ax.set_title(title, fontsize=style.MIN_FONT_PT)
        ax.grid(True, which="major", color="0.9", lw=0.6)
    axes[0].set_xlim(1e-1, 1e3)
    axes[-1].set_xlabel("frequency (rad/s)")
    handles = [Line2D([], [], color=f"C{i}", lw=1.6) for i in range(len(designs))]
    handles += [Line2D([], [], color="0.3", lw=1.6), Line2D([], [], color="0.3", lw=1.1, ls="--")]
    labels = [*designs, "solid: the design's loop", "dashed: with the lags"]
    fig.legend(handles, labels, loc="outside lower center", ncol=2, frameon=False)
    return fig


def crossover_window_figure(window: Window, crossovers: Mapping[str, float]) -> Figure:
    """The crossover window ``[factor p, budget/delay]`` on a log frequency axis, with each design's
    crossover on its own row, named just above its marker from the window's left edge; the window's
    edges are named above the rows."""
    names = list(crossovers)
    n = len(names)
    fig, ax = plt.subplots(figsize=(style.WIDTH_IN, 1.0 + 0.46 * (n + 1.5)), layout="constrained")
    ax.axvspan(window.low, window.high, color="C2", alpha=0.15, lw=0)
    pad = {"textcoords": "offset points", "va": "center"}
    ax.axvline(window.pole, color="C3", lw=1.0, ls=":")
    ax.annotate(f"p = {window.pole:.1f}", (window.pole, n + 0.55), xytext=(4, 0), ha="left", **pad)
    ax.axvline(window.low, color="0.3", lw=1.0)
    ax.annotate(f"{window.factor:g} p = {window.low:.1f}", (window.low, n - 0.05), xytext=(4, 0), ha="left", **pad)
    ax.axvline(window.high, color="0.3", lw=1.0)
    ax.annotate(f"{window.budget:g} rad / {1000 * window.delay:.1f} ms = {window.high:.0f}", (window.high, n + 0.55),
                xytext=(-4, 0), ha="right", **pad)
    for i, name in enumerate(names):
        wc = crossovers[name]
        ax.plot([wc], [i], "o", ms=9, color=f"C{i}")
        ax.annotate(f"{name}: {wc:.1f}", (window.low, i + 0.4), xytext=(4, 0), ha="left", **pad)
    ax.set_xscale("log")
    lo, hi = window.pole / 1.6, window.high * 1.4
    ax.set_xlim(lo, hi)
    ticks = [v * 10.0 ** e for e in range(math.floor(math.log10(lo)), math.ceil(math.log10(hi)) + 1)
             for v in (1, 2, 5) if lo <= v * 10.0 ** e <= hi]
    ax.set_xticks(ticks, [f"{v:g}" for v in ticks])
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_ylim(-0.46, n + 0.95)
    ax.set_yticks([])
    ax.set_xlabel("crossover frequency (rad/s); shaded: the window")
    return fig
