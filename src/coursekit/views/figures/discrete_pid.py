"""Chapter 6's figures, and the tables and Markdown that show the discrete PID's studies.

The data come from :mod:`coursekit.studies.discrete_pid`,
:mod:`coursekit.studies.sample_time`, :mod:`coursekit.studies.open_closed_loop`
(how chapter 4 ends) and :mod:`coursekit.studies.propeller_tuning` (how chapter 12
ends); this module only lays them out. Tables are
:class:`coursekit.views.tables.Table` (plain text for nbval, HTML for the book),
the derivation is :class:`coursekit.views.tables.Markdown`, figures are
matplotlib (imported only when a figure is drawn).
"""

from __future__ import annotations

import logging
import math
from typing import Any

import numpy as np
import sympy as sp

from coursekit.design.discretization import THESIS_SAMPLE_TIME
from coursekit.studies.discrete_pid import (
    PROPELLER_REQUIREMENTS,
    AppendixIXLoop,
    ContinuousLoop,
    DiscreteLoopStudy,
    derivation_steps,
)
from coursekit.studies.open_closed_loop import twip_discrete_summary
from coursekit.studies.propeller_tuning import propeller_discrete_designs
from coursekit.studies.sample_time import SampleTimeStudy
from coursekit.views.figures import style
from coursekit.views.tables import Markdown, Table

__all__ = [
    "derivation_markdown",
    "figure_discrete_vs_continuous",
    "figure_growth",
    "figure_propeller",
    "figure_radius",
    "propeller_discrete_designs_table",
    "twip_discrete_summary_table",
]


# --------------------------------------------------------------------------
# the derivation
# --------------------------------------------------------------------------
def _tex_zinv(expr: Any) -> str:
    """LaTeX with ``(z^{-1})^2`` written as ``z^{-2}``."""
    return sp.latex(expr).replace(r"\left(z^{-1}\right)^{2}", "z^{-2}")


def derivation_markdown() -> Markdown:
    """The Section 5.4 derivation, step by step (:func:`coursekit.studies.discrete_pid.derivation_steps`)."""
    d = derivation_steps()
    a, b, c = (sp.latex(x) for x in d.coefficients)
    lat = sp.latex
    steps = [
        ("The continuous PID (Eq. (3)):", rf"C(s) = {lat(d.continuous)}"),
        ("Tustin's rule replaces $1/s$ in the integral term (Eq. (90)), and the backward "
         "difference replaces $s$ in the derivative term (Eq. (91)):",
         rf"\frac{{1}}{{s}} \;\to\; {lat(d.integral_approximation)}, \qquad s \;\to\; "
         rf"{lat(d.derivative_approximation)}"),
        ("Substituted term by term (Eq. (92)):", rf"C(z) = {lat(d.term_by_term)}"),
        ("Over the common denominator $z^2 - z$, collected in powers of $z$ (Eq. (93)):",
         rf"C(z) = {lat(d.controller_z_rational)} = \frac{{a\,z^2 + b\,z + c}}{{{lat(d.denominator)}}}"),
        ("with the coefficients read off the numerator (Eqs. (94)-(96)):",
         rf"a = {a}, \qquad b = {b}, \qquad c = {c}"),
        ("Dividing numerator and denominator by $z^2$ leaves only past samples (Eq. (97)):",
         rf"C = {_tex_zinv(d.controller_z_inverse)}"),
        ("Cross-multiplied, with $U$ and $E$ the transforms of $u$ and $e$ (Eq. (98)):",
         _tex_zinv(d.cross_multiplied)),
        ("and with $z^{-n}X(z) \\leftrightarrow x[k-n]$ (Eqs. (99)-(100)), the difference equation (Eq. (101)):",
         _tex_zinv(d.difference_equation)),
    ]
    return Markdown("\n\n".join(f"{text}\n\n$$\n{tex}\n$$" for text, tex in steps))


# --------------------------------------------------------------------------
# tables: how chapters 4 and 10 end
# --------------------------------------------------------------------------
def twip_discrete_summary_table(sample_time: float = THESIS_SAMPLE_TIME) -> Table:
    """:func:`coursekit.studies.open_closed_loop.twip_discrete_summary`: the thesis's PID at
    ``sample_time`` on every version of the robot's plant (how the chapters on the robot end)."""
    rows = [[version, f"{st.radius:.3f}", "yes" if st.stable else "no"]
            for version, st in twip_discrete_summary(sample_time).items()]
    return Table(["plant version", "largest |z| of the closed loop", "stable"], rows,
                 caption=f"Thesis PID (Eqs. (86)-(88)), zero-order hold, T = {sample_time * 1000:g} ms")


def propeller_discrete_designs_table(sample_time: float | None = None, t_final: float = 30.0) -> Table:
    """:func:`coursekit.studies.propeller_tuning.propeller_discrete_designs`: the report's PID and
    the course's pole-placement PID as discrete PIDs on the printed plant."""
    designs = propeller_discrete_designs(sample_time, t_final)
    rows = []
    for d in designs:
        m, g = d.study.metrics, d.gains
        rows.append([d.name, f"{g[0]:.4g}, {g[1]:.4g}, {g[2]:.4g}", "yes" if d.study.stable else "no",
                     f"{m.overshoot_pct:.2f}", f"{m.settling_time:.2f}", "yes" if d.meets else "no"])
    T = designs[0].study.sample_time
    return Table(["design", "Kp, Ki, Kd", "stable", "overshoot (%)", "settling (s)", "meets requirement"],
                 rows, caption=f"Discrete PID on G(s) as printed, zero-order hold, T = {T * 1000:g} ms")


# --------------------------------------------------------------------------
# figures: one column style.WIDTH_IN wide, panels stacked, no text under style.MIN_FONT_PT (issue 22)
# --------------------------------------------------------------------------
#: The size of every text of these figures (points): the titles one point larger.
FONT = style.MIN_FONT_PT
TITLE_FONT = style.MIN_FONT_PT + 1
#: How far above its lines :func:`figure_growth` lifts the top of each panel (a share of the decades
#: the lines span): room for the legend in the upper left, clear of lines rising to the right.
GROWTH_HEADROOM = 0.46


def _plt() -> Any:
    import matplotlib.pyplot as plt

    logging.getLogger("matplotlib").setLevel(logging.ERROR)
    return plt


def _legend_above(ax: Any, **kwargs: Any) -> Any:
    """The axes' legend above it, outside the data (these panels' lines never leave the top)."""
    opts = dict(fontsize=FONT, loc="lower center", bbox_to_anchor=(0.5, 1.0), frameon=False,
                handlelength=1.75, columnspacing=1.2, borderaxespad=0.2)
    return ax.legend(**(opts | kwargs))


def figure_radius(studies: dict[str, SampleTimeStudy], title: str = "") -> Any:
    """Largest gain-dependent ``|z|`` against the sample time, one line per study."""
    if not studies:
        raise ValueError("studies must not be empty")
    plt = _plt()
    fig, ax = plt.subplots(figsize=style.figsize(1, height_in=3.4), layout="constrained")
    for name, st in studies.items():
        ax.semilogx(st.limit.grid * 1e3, st.limit.radius, label=name)
        ax.plot(np.array(st.sample_times) * 1e3, st.radii, "o", color=ax.lines[-1].get_color(), ms=4)
    ax.axhline(1.0, color="k", lw=0.8, ls="--")
    ax.text(ax.get_xlim()[0] * 1.1, 1.0, " unit circle", va="bottom", fontsize=FONT)
    ax.set_xlabel("sample time T (ms)", fontsize=FONT)
    ax.set_ylabel("largest |z| of the closed loop", fontsize=FONT)
    ax.tick_params(labelsize=FONT)
    ax.legend(fontsize=FONT, loc="upper left")
    if title:
        ax.set_title(title, fontsize=TITLE_FONT)
    return fig


def figure_growth(studies: dict[str, SampleTimeStudy], t_show: float = 0.25) -> Any:
    """``|y|`` on a log scale for each study's sample times: a straight line is an exponential.
    One panel per study, stacked in one column."""
    if not studies:
        raise ValueError("studies must not be empty")
    plt = _plt()
    n = len(studies)
    fig, axes = plt.subplots(n, 1, figsize=style.figsize(n, height_in=0.5 + 2.3 * n), layout="constrained",
                             sharex=True, squeeze=False)
    for ax, (name, st) in zip(axes.flat, studies.items()):
        for lp in st.loops:
            t, y = lp.response.t, np.abs(lp.response.y)
            keep = (t <= t_show) & (y > 0)
            ax.semilogy(t[keep], y[keep], drawstyle="steps-post",
                        label=f"T = {lp.sample_time * 1e3:g} ms, |z| = {lp.radius:.3f}")
        ax.set_title(name, fontsize=FONT)
        lo, hi = ax.get_ylim()                      # headroom above the lines for the legend
        ax.set_ylim(lo, hi * (hi / lo) ** GROWTH_HEADROOM)
        ax.legend(fontsize=FONT, loc="upper left", handlelength=1.5, borderaxespad=0.3, labelspacing=0.3)
        ax.set_ylabel("|tilt| (rad)", fontsize=FONT)
        ax.tick_params(labelsize=FONT)
    axes[-1, 0].set_xlabel("time (s)", fontsize=FONT)
    fig.suptitle("Unit step in the tilt reference, thesis PID, ZOH", fontsize=TITLE_FONT)
    return fig


def figure_discrete_vs_continuous(cont: ContinuousLoop, disc: DiscreteLoopStudy,
                                  tustin: AppendixIXLoop | None = None, ylim: tuple[float, float] = (-2, 4),
                                  t_zoom: float = 0.05) -> Any:
    """The continuous design, the ZOH loop and (optionally) Apêndice IX's all-Tustin loop.

    Top: the whole run; bottom: the first ``t_zoom`` seconds, sample by sample.
    """
    plt = _plt()
    fig, (ax, az) = plt.subplots(2, 1, figsize=style.figsize(2, height_in=5.9 if tustin is not None else 5.6),
                                 layout="constrained")
    r = disc.response
    zoh_label = f"ZOH plant, discrete PID, T = {disc.sample_time * 1e3:g} ms"
    for axis, t_end in ((ax, float(cont.t[-1])), (az, t_zoom)):
        k = cont.t <= t_end
        axis.plot(cont.t[k], cont.y[k], label="continuous loop (Eq. (89))", lw=2)
        if tustin is not None:
            kt = tustin.t <= t_end
            axis.step(tustin.t[kt], tustin.y[kt], where="post",
                      label="Apêndice IX: plant and PID mapped with Tustin")
        kd = r.t <= t_end
        axis.step(r.t[kd], r.y[kd], where="post", label=zoh_label)
        axis.plot(r.t[kd], r.y[kd], "o", ms=3, color=axis.lines[-1].get_color())
        axis.axhline(1.0, color="0.5", lw=0.8, ls=":")
        axis.set_ylim(*ylim)
        axis.set_xlim(0, t_end)
        axis.set_xlabel("time (s)", fontsize=FONT)
        axis.set_ylabel("tilt (rad)", fontsize=FONT)
        axis.tick_params(labelsize=FONT)
    az.set_title(f"first {t_zoom * 1e3:g} ms", fontsize=FONT)
    _legend_above(ax, title="unit step in the reference", title_fontsize=TITLE_FONT)
    return fig


def figure_propeller(study: SampleTimeStudy, curve: tuple[np.ndarray, np.ndarray, np.ndarray],
                     cont: ContinuousLoop, chosen: float, t_show: float = 10.0) -> Any:
    """Propeller loop: responses at the study's sample times (top), and settling time against T
    (bottom)."""
    plt = _plt()
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=style.figsize(2, height_in=6.2), layout="constrained")
    keep = cont.t <= t_show
    ax1.plot(cont.t[keep], cont.y[keep], color="k", lw=1.5, label="continuous")
    for lp in study.loops:
        t, y = lp.response.t, lp.response.y
        k = t <= t_show
        ax1.step(t[k], y[k], where="post", lw=1, label=f"T = {lp.sample_time * 1e3:g} ms")
    ax1.axhline(1.0, color="0.5", lw=0.8, ls=":")
    ax1.set_xlabel("time (s)", fontsize=FONT)
    ax1.set_ylabel("angle / reference", fontsize=FONT)
    ax1.legend(fontsize=FONT, loc="lower right", ncols=2, handlelength=1.5, columnspacing=1.0)
    T, ts, os_ = curve
    ax2.semilogx(T * 1e3, ts, ".-", label="settling time (2 %)")
    ax2.axhline(cont.metrics.settling_time, color="k", lw=0.8, label="continuous loop")
    ts_max = PROPELLER_REQUIREMENTS.settling_time
    ax2.axhline(ts_max, color="r", lw=0.8, ls="--", label=f"requirement {ts_max:g} s")
    ax2.axvline(chosen * 1e3, color="0.4", lw=0.8, ls=":", label=f"chosen T = {chosen * 1e3:g} ms")
    ax2.set_xlabel("sample time T (ms)", fontsize=FONT)
    ax2.set_ylabel("settling time (s)", fontsize=FONT)
    _legend_above(ax2, ncols=2)
    for ax in (ax1, ax2):
        ax.tick_params(labelsize=FONT)
    return fig
