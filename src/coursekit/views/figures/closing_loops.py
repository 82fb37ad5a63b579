"""The figures of the "closing the loop" sections of chapters 4 and 5
(:mod:`coursekit.studies.closing_loops`): what the thesis's loop does once it is sampled."""

from __future__ import annotations

from typing import Any

from coursekit.studies.closing_loops import ROBOT_VERSIONS, Closing04, Closing05
from coursekit.studies.sampling import held_samples

__all__ = ["chapter04_figure", "chapter05_figure", "hold_primer_figure"]

#: One colour per plant version, in :data:`ROBOT_VERSIONS` order.
COLORS = ("C3", "C0")


def _two_panels() -> tuple[Any, Any, Any]:
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.2), layout="constrained")
    return fig, left, right


def chapter04_figure(closing: Closing04) -> Any:
    """Left: the largest |z| of the sampled loop with a gain alone against |K|, both signs and
    both plants; right: the tilt after a push under the thesis's sampled PID."""
    fig, left, right = _two_panels()
    gains = closing.gains
    for v, color in zip(ROBOT_VERSIONS, COLORS):
        left.loglog(gains[gains > 0], closing.p_radius[v][gains > 0], color=color, label=f"{v}, K > 0")
        left.loglog(-gains[gains < 0], closing.p_radius[v][gains < 0], "--", color=color, label=f"{v}, K < 0")
        right.plot(closing.pushed[v].t, closing.pushed[v].tilt_deg, "o-", ms=3, color=color, label=v)
    left.axhline(1, color="k", lw=0.8, ls=":")
    left.set_xlabel("|K|")
    left.set_ylabel("largest |z|")
    left.set_title("a gain alone, sampled")
    left.legend(fontsize=8)
    right.axhline(40, color="k", lw=0.8, ls=":")
    right.set_ylim(0, 60)
    right.set_xlim(0, 0.3)
    right.set_xlabel("time (s)")
    right.set_ylabel("tilt (deg)")
    right.set_title("thesis PID, sampled, after a push")
    right.legend(fontsize=8)
    return fig


def chapter05_figure(closing: Closing05) -> Any:
    """Left: the unit step in the tilt reference, continuous design against the sampled loop on
    both plants; right: the set-point programme as steps and as ramps, with the 40 deg stop."""
    fig, left, right = _two_panels()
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
    left.set_xlabel("time (s)")
    left.set_ylabel("tilt / reference")
    left.set_title("unit step in the tilt reference")
    left.legend(fontsize=8)
    right.axhline(-40, color="k", lw=0.8, ls=":")
    right.set_xlim(0, 0.3)
    right.set_ylim(-45, 10)
    right.set_xlabel("time (s)")
    right.set_ylabel("tilt (deg)")
    right.set_title("set-point programme, 1 deg (dotted: 40 deg stop)")
    right.legend(fontsize=8)
    return fig


def hold_primer_figure(pole: float, sample_time: float, t_end: float) -> Any:
    """The sampled-loop primer of chapter 3: the uncontrolled tilt's mode ``e^{p t}`` (a line), what a
    computer reads of it every ``sample_time`` (dots, ``z^k``) and holds until the next reading (steps)."""
    import matplotlib.pyplot as plt
    import numpy as np

    t_k, y_k = held_samples(pole, sample_time, t_end)
    t = np.linspace(0.0, t_end, 400)
    fig, ax = plt.subplots(figsize=(7, 3.2), layout="constrained")
    ax.plot(t, np.exp(pole * t), color="0.4", label="$e^{pt}$, the continuous mode")
    ax.step(t_k, y_k, where="post", color="C0", label="held between samples (zero-order hold)")
    ax.plot(t_k, y_k, "o", color="C0", ms=4, label=f"read every T = {sample_time * 1000:g} ms: $z^k$")
    ax.set_xlabel("time (s)", fontsize=11)
    ax.set_ylabel("tilt / initial tilt", fontsize=11)
    ax.set_title(f"p = {pole:.2f} rad/s: z = e^(pT) = {float(np.exp(pole * sample_time)):.3f} per sample", fontsize=11)
    ax.legend(fontsize=9)
    return fig
