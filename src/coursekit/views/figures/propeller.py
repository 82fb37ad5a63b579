"""Chapter 12's tables and figures (and chapter 11's): the propeller pendulum's tuning methods.

The data come from :mod:`coursekit.studies.propeller_tuning` and
:mod:`coursekit.design`; this module only lays them out. Tables are
:class:`coursekit.views.tables.Table` (plain text for nbval, HTML for the book);
figures are matplotlib (imported only when a figure is drawn).
"""

from __future__ import annotations

import logging
import math
import textwrap
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from coursekit import validators
from coursekit.design.loops import as_lti, as_siso_tf
from coursekit.design.stability import proportional_loop
from coursekit.studies.propeller_tuning import (
    REQUIREMENT,
    Requirement,
    damping_variants,
    designs,
    robustness,
    step_samples,
)
from coursekit.views.figures import style
from coursekit.views.tables import Table

__all__ = [
    "bode_figure",
    "damping_variants_table",
    "method_table",
    "proportional_sweep_figure",
    "robustness_table",
    "step_figure",
]


# --------------------------------------------------------------------------------------
# tables
# --------------------------------------------------------------------------------------
def method_table(plant: object = None, requirement: Requirement = REQUIREMENT,
                 plant_label: str = "G(s) as printed") -> Table:
    """Every design of :func:`coursekit.studies.propeller_tuning.designs` with its step metrics."""

    def num(v: float) -> str:
        return "0" if abs(v) < 1e-9 else f"{v:.3g}"

    rows = []
    for d in designs(plant):
        m = d.metrics()
        text = d.controller + (f" ({d.note})" if d.note else "")
        who = f"{d.where} ({'report' if d.by == 'teles2019' else 'course'})"
        if m is None:
            rows.append([d.method, who, text, "—", "—", "—", "—"])
            continue
        if not m.stable:
            rows.append([d.method, who, text, "unstable", "—", "—", "no"])
            continue
        rows.append([d.method, who, text, num(m.overshoot_pct), num(m.settling_time),
                     num(m.steady_state_error), "yes" if m.meets(requirement) else "no"])
    return Table(["method", "section (by)", "controller", "OS %", "t_s (s)", "e_ss", "meets"], rows,
                 caption=(f"Every method on {plant_label}; requirement: overshoot < "
                          f"{requirement.max_overshoot_pct:g} %, settling (2 %) within "
                          f"{requirement.max_settling_time:g} s; metrics as MATLAB measures them "
                          "(against the final value)"))


def robustness_table(requirement: Requirement = REQUIREMENT) -> Table:
    """:func:`coursekit.studies.propeller_tuning.robustness`: the course's designs on the identified plant."""
    rows = [[c.method, c.design, f"{c.printed.overshoot_pct:.3g}", f"{c.printed.settling_time:.3g}",
             f"{c.identified.overshoot_pct:.3g}", f"{c.identified.settling_time:.3g}", "yes" if c.meets else "no"]
            for c in robustness(requirement)]
    return Table(["method", "design", "OS % printed", "t_s printed", "OS % identified",
                  "t_s identified", "meets"], rows,
                 caption="The course's controllers, designed for G(s) as printed, on the identified plant")


def damping_variants_table() -> Table:
    """:func:`coursekit.studies.propeller_tuning.damping_variants`: one plant, four damping coefficients."""
    b0, a0, variants = damping_variants()
    rows = [[v.where, f"{v.a1:.4g}", f"{v.zeta:.4g}", f"{v.pole.real:.4g} ± j{abs(v.pole.imag):.4g}",
             f"{v.open_loop.overshoot_pct:.3g}", f"{v.open_loop.settling_time:.3g}"] for v in variants]
    return Table(["where", "a1 (1/s)", "zeta", "poles", "open-loop overshoot %", "settling time s"], rows,
                 caption=f"One plant, four damping coefficients: b0 = {b0:g}, a0 = {a0:g} throughout")


# --------------------------------------------------------------------------------------
# figures
# --------------------------------------------------------------------------------------
def _pyplot() -> Any:
    import matplotlib.pyplot as plt

    logging.getLogger("matplotlib").setLevel(logging.ERROR)
    return plt


#: The size of every text of these figures (points).
FONT = style.MIN_FONT_PT
#: The longest legend label (characters) that still fits two to a row at :data:`style.WIDTH_IN`.
TWO_PER_ROW = 26
#: The height (inches) of :func:`step_figure`'s axes with its labels, and of each row of its legend.
STEP_AXES_HEIGHT_IN, LEGEND_ROW_IN = 2.9, 0.23
#: The longest y label (characters) that fits the height of :func:`step_figure`'s axes on one line.
LONGEST_YLABEL = 30


def _inside_view(y: np.ndarray, ylim: tuple[float, float] | None) -> np.ndarray:
    """``y`` with the samples that lie beyond ``ylim`` (and whose neighbours do too) blanked: what the
    axes show is unchanged (a line that leaves the view still runs to its edge), but no line runs on
    outside the axes under the legend. ``ylim=None`` (autoscaled axes, all data inside) returns ``y``."""
    if ylim is None:
        return y
    lo, hi = min(ylim), max(ylim)
    out = (y < lo) | (y > hi)
    far = out.copy()
    far[1:] &= out[:-1]
    far[:-1] &= out[1:]
    return np.where(far, np.nan, y)


def step_figure(loops: Mapping[str, object], t_final: float = 8.0, requirement: Requirement | None = REQUIREMENT,
                ylim: tuple[float, float] | None = None, ylabel: str = r"$\theta / \theta_{ref}$",
                reference: float | None = 1.0) -> Any:
    """Unit-step responses of LTI systems (closed loops by default), with the requirement's limits.

    Each loop is drawn at 4001 times from 0 to ``t_final`` with
    :func:`coursekit.studies.propeller_tuning.step_samples`. ``requirement=None``
    and ``reference=None`` leave out the limit lines and the reference line (for
    open-loop or disturbance responses). The legend sits under the axes, where it covers no
    line; with ``ylim`` the samples far outside it are left out of the lines (:func:`_inside_view`).
    """
    plt = _pyplot()
    tf = validators.positive("t_final", t_final)
    if not loops:
        raise ValueError("loops must not be empty")
    t = np.linspace(0.0, tf, 4001)
    labels = list(loops)
    if requirement is not None:
        labels += [f"overshoot limit ({requirement.max_overshoot_pct:g} %)",
                   f"settling deadline ({requirement.max_settling_time:g} s)"]
    ncols = 2 if max(len(lab) for lab in labels) <= TWO_PER_ROW else 1
    rows = -(-len(labels) // ncols)
    fig, ax = plt.subplots(figsize=style.figsize(1, height_in=STEP_AXES_HEIGHT_IN + LEGEND_ROW_IN * rows),
                           layout="constrained")
    for name, T in loops.items():
        ax.plot(t, _inside_view(step_samples(as_lti(name, T), t), ylim), label=name)
    if reference is not None:
        ax.axhline(reference, color="k", lw=0.8)
    if requirement is not None:
        ax.axhline(1.0 + requirement.max_overshoot_pct / 100.0, color="tab:red", ls=":", lw=1,
                   label=labels[-2])
        ax.axvline(requirement.max_settling_time, color="tab:red", ls="--", lw=1, label=labels[-1])
    ax.set_xlabel("time (s)", fontsize=FONT)
    ax.set_ylabel(ylabel if len(ylabel) <= LONGEST_YLABEL or "$" in ylabel
                  else textwrap.fill(ylabel, math.ceil(len(ylabel) / 2) + 4), fontsize=FONT)
    ax.tick_params(labelsize=FONT)
    if ylim is not None:
        ax.set_ylim(*ylim)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=FONT, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncols=ncols, frameon=False,
              handlelength=1.75, columnspacing=1.2, borderaxespad=0.0)
    return fig


def bode_figure(systems: Mapping[str, object], w_min: float = 0.1, w_max: float = 100.0) -> Any:
    """Bode magnitude (dB) and phase (degrees) of loop transfer functions, with 0 dB and -180 deg lines."""
    plt = _pyplot()
    lo, hi = validators.positive("w_min", w_min), validators.positive("w_max", w_max)
    if not lo < hi:
        raise ValueError(f"w_min must be below w_max, got {lo} and {hi}")
    if not systems:
        raise ValueError("systems must not be empty")
    w = np.logspace(math.log10(lo), math.log10(hi), 2000)
    fig, (ax_m, ax_p) = plt.subplots(2, 1, figsize=style.figsize(2, height_in=5.4), sharex=True,
                                     layout="constrained")
    for name, L in systems.items():
        resp = np.squeeze(as_siso_tf(name, L)(1j * w))
        ax_m.semilogx(w, 20 * np.log10(np.abs(resp)), label=name)
        ax_p.semilogx(w, np.degrees(np.unwrap(np.angle(resp))), label=name)
    ax_m.axhline(0.0, color="k", lw=0.8)
    ax_p.axhline(-180.0, color="k", lw=0.8)
    ax_m.set_ylabel("magnitude (dB)", fontsize=FONT)
    ax_p.set_ylabel("phase (deg)", fontsize=FONT)
    ax_p.set_xlabel(r"$\omega$ (rad/s)", fontsize=FONT)
    for ax in (ax_m, ax_p):
        ax.grid(alpha=0.3, which="both")
        ax.tick_params(labelsize=FONT)
    ax_m.legend(fontsize=FONT, loc="lower left")
    return fig


def proportional_sweep_figure(plant: object, gains: Sequence[float] | np.ndarray,
                              report_gain: float | None = None, report_period: float | None = None) -> Any:
    """Damping ratio (top) and oscillation period (bottom) of the proportional loop against the gain."""
    plt = _pyplot()
    ks = np.asarray(gains, dtype=float).reshape(-1)
    if ks.size < 2:
        raise ValueError("gains must have at least two values")
    vals = np.array([proportional_loop(plant, float(k)) for k in ks])
    fig, (ax_z, ax_p) = plt.subplots(2, 1, figsize=style.figsize(2, height_in=5.2), sharex=True,
                                     layout="constrained")
    ax_z.plot(ks, vals[:, 0])
    ax_z.axhline(0.0, color="k", lw=0.8)
    ax_z.set_ylabel(r"closed-loop damping $\zeta$", fontsize=FONT)
    ax_p.plot(ks, vals[:, 1])
    ax_p.set_xlabel("proportional gain K", fontsize=FONT)
    ax_p.set_ylabel("oscillation period (s)", fontsize=FONT)
    if report_gain is not None:
        for ax in (ax_z, ax_p):
            ax.axvline(report_gain, color="tab:red", ls="--", lw=1, label=f"report's $K_{{cr}}$ = {report_gain:g}")
    if report_period is not None:
        ax_p.axhline(report_period, color="tab:purple", ls=":", lw=1, label=f"report's $P_{{cr}}$ = {report_period:g} s")
    for ax in (ax_z, ax_p):
        ax.grid(alpha=0.3)
        ax.tick_params(labelsize=FONT)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=FONT, loc="upper right" if ax is ax_z else "center right")
    ax_z.set_ylim(bottom=0.0)
    ax_p.set_ylim(bottom=0.0)
    return fig
