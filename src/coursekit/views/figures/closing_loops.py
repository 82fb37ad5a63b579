"""The figures of the "closing the loop" sections of chapters 4 and 5
(:mod:`coursekit.studies.closing_loops`): what the thesis's loop does once it is sampled.

Every figure is :data:`coursekit.views.figures.style.WIDTH_IN` wide with its panels stacked in one
column, and no text under :data:`coursekit.views.figures.style.MIN_FONT_PT` (issue 22)."""

from __future__ import annotations

from typing import Any

from coursekit.studies.closing_loops import ROBOT_VERSIONS, Closing04, Closing05
from coursekit.studies.sampling import held_samples
from coursekit.views.figures import style

__all__ = ["chapter04_figure", "chapter05_figure", "hold_primer_figure"]

#: One colour per plant version, in :data:`ROBOT_VERSIONS` order.
COLORS = ("C3", "C0")
#: The size of every text of these figures (points): the titles one point larger.
FONT = style.MIN_FONT_PT
TITLE_FONT = style.MIN_FONT_PT + 1


def _stacked(height_in: float) -> tuple[Any, Any, Any]:
    import matplotlib.pyplot as plt

    fig, (top, bottom) = plt.subplots(2, 1, figsize=style.figsize(2, height_in=height_in), layout="constrained")
    for ax in (top, bottom):
        ax.tick_params(labelsize=FONT)
    return fig, top, bottom


def _legend_as_title(ax: Any, title: str, order: list[str], ncols: int = 2) -> Any:
    """The axes' legend above it, its entries in ``order`` (labels; a legend fills its columns
    top to bottom), with the panel's title as the legend's: the lines of these panels run off
    the bottom of their axes, never the top, so there it covers nothing."""
    by_label = dict(zip(*reversed(ax.get_legend_handles_labels())))
    return ax.legend([by_label[k] for k in order], order, fontsize=FONT, title=title,
                     title_fontsize=TITLE_FONT, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncols=ncols,
                     frameon=False, handlelength=1.75, columnspacing=1.2, borderaxespad=0.2)


def chapter04_figure(closing: Closing04) -> Any:
    """Top: the largest |z| of the sampled loop with a gain alone against |K|, both signs and
    both plants; bottom: the tilt after a push under the thesis's sampled PID."""
    fig, left, right = _stacked(6.4)
    gains = closing.gains
    for v, color in zip(ROBOT_VERSIONS, COLORS):
        left.loglog(gains[gains > 0], closing.p_radius[v][gains > 0], color=color, label=f"{v}, K > 0")
        left.loglog(-gains[gains < 0], closing.p_radius[v][gains < 0], "--", color=color, label=f"{v}, K < 0")
        right.plot(closing.pushed[v].t, closing.pushed[v].tilt_deg, "o-", ms=3, color=color, label=v)
    left.axhline(1, color="k", lw=0.8, ls=":")
    left.set_xlabel("|K|", fontsize=FONT)
    left.set_ylabel("largest |z|", fontsize=FONT)
    left.set_title("a gain alone, sampled", fontsize=TITLE_FONT)
    left.legend(fontsize=FONT, loc="upper left", handlelength=1.75)
    right.axhline(40, color="k", lw=0.8, ls=":")
    right.set_ylim(0, 60)
    right.set_xlim(0, 0.3)
    right.set_xlabel("time (s)", fontsize=FONT)
    right.set_ylabel("tilt (deg)", fontsize=FONT)
    right.set_title("thesis PID, sampled, after a push", fontsize=TITLE_FONT)
    right.legend(fontsize=FONT, loc="lower right")
    return fig


def chapter05_figure(closing: Closing05) -> Any:
    """Top: the unit step in the tilt reference, continuous design against the sampled loop on
    both plants; bottom: the set-point programme as steps and as ramps, with the 40 deg stop."""
    fig, left, right = _stacked(7.4)
    left.plot(closing.continuous.t, closing.continuous.y, color="k", label="continuous design, published")
    for v, color in zip(ROBOT_VERSIONS, COLORS):
        left.plot(closing.loops[v].response.t, closing.loops[v].response.y, "o-", ms=3, color=color,
                  label=f"sampled, {v}")
        right.plot(closing.steps[v].t, closing.steps[v].tilt_deg, "o-", ms=3, color=color, label=f"steps, {v}")
        right.plot(closing.ramps[v].t, closing.ramps[v].tilt_deg, "--", color=color, label=f"ramps, {v}")
    right.plot(closing.ramps["published"].t, closing.ramps["published"].reference_deg, ":", color="k",
               label="ramped set-point")
    left.set_xlim(0, 0.5)
    left.set_ylim(-4, 4)
    left.set_xlabel("time (s)", fontsize=FONT)
    left.set_ylabel("tilt / reference", fontsize=FONT)
    left.set_title("unit step in the tilt reference", fontsize=TITLE_FONT)
    left.legend(fontsize=FONT, loc="upper right")
    right.axhline(-40, color="k", lw=0.8, ls=":")
    right.set_xlim(0, 0.3)
    right.set_ylim(-45, 10)
    right.set_xlabel("time (s)", fontsize=FONT)
    right.set_ylabel("tilt (deg)", fontsize=FONT)
    first, second = ROBOT_VERSIONS                 # one plant per column of the legend
    _legend_as_title(right, "1 deg set-point programme (dotted: 40 deg stop)",
                     [f"steps, {first}", f"ramps, {first}", "ramped set-point", f"steps, {second}",
                      f"ramps, {second}"])
    return fig


def hold_primer_figure(pole: float, sample_time: float, t_end: float) -> Any:
    """The sampled-loop primer of chapter 3: the uncontrolled tilt's mode ``e^{p t}`` (a line), what a
    computer reads of it every ``sample_time`` (dots, ``z^k``) and holds until the next reading (steps)."""
    import matplotlib.pyplot as plt
    import numpy as np

    t_k, y_k = held_samples(pole, sample_time, t_end)
    t = np.linspace(0.0, t_end, 400)
    fig, ax = plt.subplots(figsize=style.figsize(1, height_in=3.0), layout="constrained")
    ax.plot(t, np.exp(pole * t), color="0.4", label="$e^{pt}$, the continuous mode")
    ax.step(t_k, y_k, where="post", color="C0", label="held (zero-order hold)")
    ax.plot(t_k, y_k, "o", color="C0", ms=4, label=f"read every T = {sample_time * 1000:g} ms: $z^k$")
    ax.set_xlabel("time (s)", fontsize=FONT)
    ax.set_ylabel("tilt / initial tilt", fontsize=FONT)
    ax.tick_params(labelsize=FONT)
    ax.set_title(f"p = {pole:.2f} rad/s: z = e^(pT) = {float(np.exp(pole * sample_time)):.3f} per sample",
                 fontsize=FONT)
    ax.legend(fontsize=FONT, loc="upper left")
    return fig
