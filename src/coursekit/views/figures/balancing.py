"""Chapter 10's figures and tables: the designs that balance the robot."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import control
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from coursekit.design.redesign import Redesign, SampledCheck
from coursekit.studies.balancing import Comparison, Margins
from coursekit.studies.balancing_frequency import Sensitivities, Window
from coursekit.views.tables import Table

__all__ = ["comparison_table", "crossover_window_figure", "frequency_figure", "margins_table", "nyquist_count_figure",
           "redesign_figure", "sensitivity_figure"]


def redesign_figure(design: Redesign, check: SampledCheck, plant: control.TransferFunction,
                    overshoot_pct: float, settling_time: float) -> Figure:
    """Left: the s-plane (plant poles, the controller's zeros, closed-loop poles, the design pole).
    Right: the loop sampled at 5 ms, tilt for a unit step of the tilt reference, with and without the
    prefilter, and the requirement's band."""
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10.5, 4.0))
    p = control.poles(plant)
    ax1.plot(p.real, p.imag, "x", ms=9, mew=2, color="C3", label="plant poles")
    z1, z2 = design.zeros
    ax1.plot([-z1, -z2], [0, 0], "o", mfc="none", ms=9, mew=2, color="C0", label="controller zeros")
    ax1.plot([-1 / design.pid.tau], [0], "x", ms=9, mew=2, color="C1", label="derivative filter pole")
    cl = design.poles
    ax1.plot(cl.real, cl.imag, "s", ms=6, color="C2", label="closed-loop poles")
    pd_ = design.design_pole
    ax1.plot([pd_.real, pd_.real], [pd_.imag, -pd_.imag], "*", ms=14, color="k", label="design pole P_d")
    ax1.axhline(0, color="0.7", lw=0.8)
    ax1.axvline(0, color="0.7", lw=0.8)
    ax1.set_xlim(-1.25 * max(z1, z2, 2 * abs(pd_.real)), 1.5 * float(np.max(p.real)) + 1)
    ax1.set_ylim(-1.6 * pd_.imag, 1.6 * pd_.imag)
    ax1.set_xlabel("Re s (rad/s)")
    ax1.set_ylabel("Im s (rad/s)")
    ax1.set_title("the redesign in the s-plane (filter pole off to the left)")
    ax1.legend(fontsize=8, loc="lower left")
    ax2.plot(check.t, check.response, label="with the reference prefilter")
    ax2.plot(check.t, check.raw_response, "--", label="without (the zeros in the reference path)")
    yf = check.final_value
    ax2.axhline(yf * (1 + overshoot_pct / 100), color="C3", ls=":", lw=1, label=f"{overshoot_pct:g} % overshoot")
    ax2.axvline(settling_time, color="0.5", ls=":", lw=1, label=f"{settling_time:g} s")
    ax2.set_xlim(0, 1.5)
    ax2.set_xlabel("time (s)")
    ax2.set_ylabel("tilt per unit tilt reference")
    ax2.set_title("sampled at 5 ms (zero-order hold)")
    ax2.legend(fontsize=8)
    fig.tight_layout()
    return fig


def frequency_figure(loops: Mapping[str, Any]) -> Figure:
    """Bode magnitude and phase, and the Nyquist curve, of each loop broken at the plant input."""
    fig, axes = plt.subplots(1, 3, figsize=(12.5, 3.8))
    for i, (name, L) in enumerate(loops.items()):
        dt = L.dt if L.dt not in (None, 0) else None
        wmax = math.pi / dt * 0.999 if dt else 1e3
        w = np.geomspace(1e-1, wmax, 1500)
        resp = np.asarray(L(np.exp(1j * w * dt)) if dt else L(1j * w)).reshape(-1)
        c = f"C{i}"
        axes[0].semilogx(w, 20 * np.log10(np.abs(resp)), color=c, label=name)
        axes[1].semilogx(w, np.degrees(np.unwrap(np.angle(resp))), color=c)
        axes[2].plot(resp.real, resp.imag, color=c)
        axes[2].plot(resp.real, -resp.imag, color=c, ls=":", lw=0.8)
    axes[0].axhline(0, color="0.5", lw=0.8)
    axes[0].set_xlabel("frequency (rad/s)")
    axes[0].set_ylabel("|L| (dB)")
    axes[0].legend(fontsize=8)
    axes[1].set_xlabel("frequency (rad/s)")
    axes[1].set_ylabel("phase of L (deg)")
    axes[2].plot([-1], [0], "r+", ms=12, mew=2)
    axes[2].set_xlim(-4, 2)
    axes[2].set_ylim(-3, 3)
    axes[2].set_xlabel("Re L")
    axes[2].set_ylabel("Im L")
    axes[2].set_title("Nyquist (zoomed on -1)")
    fig.tight_layout()
    return fig


def nyquist_count_figure(designs: Mapping[str, Any]) -> Figure:
    """One Nyquist plot per loop (``{title: (L, NyquistCount)}``), zoomed on -1, with the count of the
    criterion in its title: P open-loop poles in the right half-plane, N clockwise encirclements of -1,
    Z = N + P closed-loop poles there. Solid: w > 0, dotted: w < 0; arrows point the way w increases."""
    fig, axes = plt.subplots(1, len(designs), figsize=(5.2 * len(designs), 4.4), squeeze=False)
    for ax, (title, (L, count)) in zip(axes[0], designs.items()):
        w = np.geomspace(1e-3, 1e4, 4000)
        resp = np.asarray(L(1j * w)).reshape(-1)
        ax.plot(resp.real, resp.imag, color="C0", label="$\\omega > 0$")
        ax.plot(resp.real, -resp.imag, color="C0", ls=":", label="$\\omega < 0$")
        left = min(-4.0, 1.15 * float(np.real(L(0.0)))) if np.isfinite(L(0.0)) else -4.0
        half = (2.0 - left) / 2.0
        shown = np.flatnonzero((resp.real > left) & (np.abs(resp.imag) < half))
        for k in shown[[len(shown) // 3, 2 * len(shown) // 3]] if shown.size > 10 else []:
            ax.annotate("", xy=(resp.real[k + 3], resp.imag[k + 3]), xytext=(resp.real[k], resp.imag[k]),
                        arrowprops={"arrowstyle": "-|>", "color": "C0", "lw": 1.5})   # the way w increases
        ax.plot([-1], [0], "r+", ms=14, mew=2.5)
        ax.annotate("$-1$", (-1, 0), xytext=(-22, 8), textcoords="offset points", color="r", fontsize=11)
        ax.set_xlim(left, 2.0)
        ax.set_ylim(-half, half)
        ax.set_aspect("equal")
        ax.axhline(0, color="0.7", lw=0.6)
        ax.axvline(0, color="0.7", lw=0.6)
        ax.set_xlabel("Re L(jw)", fontsize=11)
        ax.set_ylabel("Im L(jw)", fontsize=11)
        ax.set_title(f"{title}\nP = {count.open_loop_unstable}, N = {count.encirclements}, "
                     f"Z = N + P = {count.closed_loop_unstable}", fontsize=11)
        ax.legend(fontsize=9, loc="lower left")
    fig.tight_layout()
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
    """The magnitudes of S, T, PS and CS against frequency, one panel each, for every design
    (``{name: (design loop, with the lags)}``): solid on the design's loop, dashed with the gyro's
    filter and the hold's lag; on the |CS| panel, where the noise band (twice the unstable pole) starts."""
    fig, axes = plt.subplots(2, 2, figsize=(11.0, 7.8), sharex=True)
    panels = (("S", "|S|: disturbance at the tilt to the tilt"), ("T", "|T|: tilt-sensor noise into the tilt"),
              ("PS", "|PS|: tilt (rad) per rad/s added to the wheel command"),
              ("CS", "|CS|: wheel command (rad/s) per rad of tilt noise"))
    for ax, (key, title) in zip(axes.ravel(), panels):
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
            ax.annotate("2p", (band, 3e3), xytext=(5, 0), textcoords="offset points",
                        fontsize=9, color="0.3")
        ax.set_title(title, fontsize=10)
        ax.tick_params(labelsize=9)
        ax.grid(True, which="major", color="0.9", lw=0.6)
    axes[0, 0].set_xlim(1e-1, 1e3)
    for ax in axes[1]:
        ax.set_xlabel("frequency (rad/s)", fontsize=10)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=9, loc="lower center", ncol=len(designs), frameon=False)
    fig.tight_layout(rect=(0, 0.09, 1, 1))
    return fig


def crossover_window_figure(window: Window, crossovers: Mapping[str, float]) -> Figure:
    """The crossover window ``[factor p, budget/delay]`` on a log frequency axis, with each design's
    crossover on its own row."""
    names = list(crossovers)
    fig, ax = plt.subplots(figsize=(9.0, 1.2 + 0.6 * len(names)))
    ax.axvspan(window.low, window.high, color="C2", alpha=0.15, lw=0)
    ax.axvline(window.pole, color="C3", lw=1.0, ls=":")
    for x, text in ((window.pole, f"p = {window.pole:.1f}"), (window.low, f"{window.factor:g} p = {window.low:.1f}"),
                    (window.high, f"{window.budget:g} rad / {1000 * window.delay:.1f} ms = {window.high:.0f}")):
        ax.axvline(x, color="0.3" if x != window.pole else "C3", lw=1.0, ls="-" if x != window.pole else ":")
        ax.annotate(text, (x, len(names) - 0.4), xytext=(4, 0), textcoords="offset points", fontsize=9, va="bottom")
    for i, name in enumerate(names):
        wc = crossovers[name]
        ax.plot([wc], [i], "o", ms=9, color=f"C{i}")
        ax.annotate(f"{name}: {wc:.1f} rad/s", (wc, i), xytext=(9, -4), textcoords="offset points", fontsize=9.5)
    ax.set_xscale("log")
    ax.set_xlim(window.pole / 2, window.high * 3)
    ax.set_ylim(-0.6, len(names) + 0.2)
    ax.set_yticks([])
    ax.set_xlabel("crossover frequency (rad/s); shaded: the window", fontsize=10)
    ax.tick_params(labelsize=9)
    fig.tight_layout()
    return fig
