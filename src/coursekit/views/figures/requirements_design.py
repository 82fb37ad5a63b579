"""The figure of chapter 5's worked design (:mod:`coursekit.studies.requirements_design`)."""

from __future__ import annotations

import math
from typing import Any

import control
import numpy as np

from coursekit.studies.requirements_design import WorkedDesign
from coursekit.views.figures import style

__all__ = ["LOCUS_XLIM", "LOCUS_YLIM", "locus_branches", "worked_design_figure"]

LOCUS_XLIM = (-26.0, 9.0)
LOCUS_YLIM = (-14.0, 14.0)


def locus_branches(design: WorkedDesign, n_gains: int = 600) -> tuple[np.ndarray, np.ndarray]:
    """Gains from 0 to 4 K (K < 0) and the closed-loop poles along them (the factor s cancelled)."""
    z = design.zero
    loop = control.tf(np.polymul([1.0, 2.0 * z, z * z], design.plant.num[0][0][:-1]),
                      design.plant.den[0][0])                   # G(s)(s + z)^2/s, the s cancelled
    gains = np.linspace(0.0, 4.0 * design.gain, n_gains)
    loci = control.root_locus_map(loop, gains).loci
    return gains, np.asarray(loci)


def _region(ax: Any, design: WorkedDesign) -> None:
    sigma = -design.design_pole.real
    slope = math.tan(math.acos(design.zeta))
    x0 = LOCUS_XLIM[0]
    top = min(-x0 * slope, LOCUS_YLIM[1])
    x_top = -top / slope
    xs = [-sigma, x_top, x0, x0, x_top, -sigma]
    ys = [sigma * slope, top, top, -top, -top, -sigma * slope]
    ax.fill(xs, ys, color="tab:green", alpha=0.15, lw=0, label="requirement region")


def worked_design_figure(design: WorkedDesign) -> Any:
    """Top: the locus for K < 0 with the requirement region, the design pole and the chosen
    closed-loop poles; bottom: the tilt's step, continuous and sampled at the design's sample time,
    with the 2 % band around the final value. One column :data:`style.WIDTH_IN` wide, no text
    under :data:`style.MIN_FONT_PT` (issue 22); the locus's legend sits above its axes, where it
    covers neither the region nor the locus."""
    import matplotlib.pyplot as plt

    font, title_font = style.MIN_FONT_PT, style.MIN_FONT_PT + 1
    fig, (left, right) = plt.subplots(2, 1, figsize=style.figsize(2, height_in=7.6), layout="constrained",
                                      height_ratios=[1.25, 1])
    _region(left, design)
    _gains, loci = locus_branches(design)
    for k in range(loci.shape[1]):
        left.plot(loci[:, k].real, loci[:, k].imag, color="C0", lw=1.2,
                  label="locus, K from 0 to 4K" if k == 0 else None)
    p = np.roots(design.plant.den[0][0])
    left.plot(p.real, p.imag, "x", color="k", ms=8, mew=2, label="plant poles")
    left.plot([-design.zero], [0.0], "o", mfc="none", mec="C3", ms=9, mew=2, label="double zero")
    visible = design.poles[np.abs(design.poles) > 1e-9]
    left.plot(visible.real, visible.imag, "s", mfc="none", mec="C1", ms=10, mew=2,
              label="closed-loop poles at K")
    left.plot([design.design_pole.real], [design.design_pole.imag], "*", color="C2", ms=9,
              label="design pole")
    left.axhline(0, color="0.6", lw=0.6)
    left.axvline(0, color="0.6", lw=0.6)
    left.set_xlim(*LOCUS_XLIM)
    left.set_ylim(*LOCUS_YLIM)
    left.set_xlabel("real part (1/s)", fontsize=font)
    left.set_ylabel("imaginary part (1/s)", fontsize=font)
    left.legend(fontsize=font, title="the locus for K < 0 (180° rules)", title_fontsize=title_font,
                loc="lower center", bbox_to_anchor=(0.5, 1.0), ncols=2, frameon=False, handlelength=1.6,
                columnspacing=1.0, borderaxespad=0.2)

    final = design.final_value
    right.axhspan(0.98 * final, 1.02 * final, color="tab:green", alpha=0.15, lw=0, label="2 % of the final value")
    right.plot(design.t, design.y, color="C0", lw=1.5, label="continuous")
    right.step(design.t_sampled, design.y_sampled, where="post", color="C1", lw=1.0, ls="--",
               label=f"sampled, {1000 * design.requirements.sample_time:g} ms")
    right.axhline(1.0, color="k", lw=0.8, ls=":", label="reference")
    right.set_xlim(0.0, 2.0)
    right.set_ylim(0.0, 1.15 * max(float(np.max(design.y)), 1.0))
    right.set_xlabel("time (s)", fontsize=font)
    right.set_ylabel("tilt / tilt reference", fontsize=font)
    right.set_title("unit step in the tilt reference", fontsize=title_font)
    right.legend(fontsize=font, loc="lower right", ncols=2, framealpha=0.9, handlelength=1.6, columnspacing=1.0)
    for ax in (left, right):
        ax.tick_params(labelsize=font)
    return fig
