"""Figures for the chapters. Each function returns a matplotlib Figure and takes
its numbers from :mod:`coursekit.params`, never from literals.

Every figure is drawn for the width the book shows it at (:mod:`coursekit.views.figures.style`):
:data:`~coursekit.views.figures.style.WIDTH_IN` wide, no text under
:data:`~coursekit.views.figures.style.MIN_FONT_PT`, panels stacked in one column, legends
outside the axes or in a corner the data leave empty (checked by ``tests/test_robot_figures.py``
with :mod:`coursekit.views.figure_log`).
"""

from __future__ import annotations

import logging

import matplotlib.pyplot as plt
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from coursekit.params import TwoWheeledPendulumParams
from coursekit.views.figures import style

# python-control's root-locus plots log an aspect-ratio warning through the
# matplotlib logger on every call; in the book that would be stderr noise.
logging.getLogger("matplotlib").setLevel(logging.ERROR)

__all__ = ["inertia_budget", "linear_validity_figure", "open_loop_steps", "pole_zero_map", "proportional_loci",
           "fall_figure", "released_pid_figure"]

_FONT = style.MIN_FONT_PT
_TITLE = style.MIN_FONT_PT + 1


def inertia_budget(base: TwoWheeledPendulumParams | None = None) -> Figure:
    """Chassis inertia about the axle, split into J_p and m_p l^2, for both
    chassis-inertia formulas (Eq. (62) as printed and the uniform rectangle)."""
    base = base or TwoWheeledPendulumParams()
    labels, own, offset = [], [], []
    for formula, label in (("eq62-as-printed", "Eq. (62) as printed\n$m_p(L+H)^2/12$"),
                           ("uniform-rectangle", "uniform rectangle\n$m_p(L^2+H^2)/12$")):
        p = TwoWheeledPendulumParams(**{**_fields(base), "chassis_inertia": formula})
        labels.append(label)
        own.append(p.J_p * 1e3)
        offset.append(p.m_p * p.l**2 * 1e3)
    fig, ax = plt.subplots(figsize=style.figsize(1, height_in=2.9), layout="constrained")
    ax.barh(labels, own, color="#4c72b0", label="$J_p$, about the centre of mass")
    ax.barh(labels, offset, left=own, color="#dd8452", label="$m_p l^2$, the parallel-axis term")
    for y, (a, b) in enumerate(zip(own, offset)):
        ax.text(a + b, y, f" {a + b:.2f}", va="center", fontsize=_FONT)
    ax.set_xlabel("inertia about the wheel axle ($10^{-3}$ kg m$^2$)", fontsize=_FONT)
    ax.set_xlim(0, max(a + b for a, b in zip(own, offset)) * 1.22)
    ax.tick_params(labelsize=_FONT)
    ax.invert_yaxis()
    fig.legend(loc="outside upper center", ncols=1, fontsize=_FONT, frameon=False)
    return fig


def _fields(p: TwoWheeledPendulumParams) -> dict[str, object]:
    return {k: getattr(p, k) for k in ("g", "m_p", "R", "m_r", "H", "L", "l")}


def open_loop_steps(plants: "dict[str, control.TransferFunction]", t_final: float = 0.5) -> Figure:
    """Step responses of several open-loop plants (unstable ones diverge)."""
    import control
    import numpy as np

    if not plants:
        raise ValueError("plants must not be empty")
    if not (t_final > 0):
        raise ValueError(f"t_final must be positive, got {t_final!r}")
    t = np.linspace(0.0, t_final, 500)
    fig, ax = plt.subplots(figsize=style.figsize(1, height_in=3.2), layout="constrained")
    for name, G in plants.items():
        resp = control.step_response(G, t)
        ax.plot(resp.time, np.degrees(np.squeeze(resp.outputs)), label=name)
    ax.set_xlabel("time (s)", fontsize=_FONT)
    ax.set_ylabel(r"tilt $\theta_p$ (deg)", fontsize=_FONT)
    ax.axhline(0, color="0.6", lw=0.8)
    ax.tick_params(labelsize=_FONT)
    ax.set_title("Tilt after a unit step in the wheel rate", fontsize=_TITLE)
    fig.legend(loc="outside lower center", ncols=2, fontsize=_FONT, frameon=False)
    return fig


def pole_zero_map(plants: "dict[str, control.TransferFunction]") -> Figure:
    """Real poles (x) and zeros (o) of several plants, one row per plant.

    The robot's plants have only real poles and zeros, so each plant gets its own
    row on the real axis; a plant with complex poles is refused (use
    :func:`control.pzmap` for those).
    """
    import control

    if not plants:
        raise ValueError("plants must not be empty")
    fig, ax = plt.subplots(figsize=style.figsize(1, height_in=0.9 + 0.6 * len(plants)), layout="constrained")
    for i, (name, G) in enumerate(plants.items()):
        poles, zeros = control.poles(G), control.zeros(G)
        if any(abs(z.imag) > 1e-9 for z in [*poles, *zeros]):
            raise ValueError(f"plant {name!r} has complex poles or zeros; use control.pzmap")
        ax.scatter(poles.real, [-i] * len(poles), marker="x", s=60, color=f"C{i}")
        ax.scatter(zeros.real, [-i] * len(zeros), marker="o", s=60, facecolors="none", edgecolors=f"C{i}")
        for p in poles.real:
            ax.annotate(f"{p:+.2f}".replace("-", "\N{MINUS SIGN}"), (p, -i), textcoords="offset points", xytext=(0, 6),
                        ha="center", va="bottom", fontsize=_FONT)
    ax.set_yticks([-i for i in range(len(plants))], list(plants))
    ax.set_ylim(-len(plants) + 0.5, 0.65)
    ax.margins(x=0.08)
    ax.axvline(0, color="0.6", lw=0.8, zorder=0)
    ax.tick_params(labelsize=_FONT)
    ax.set_xlabel(r"Re $s$ (1/s); all poles and zeros are real", fontsize=_FONT)
    ax.set_title("Poles (x) and zeros (o)", fontsize=_TITLE)
    return fig


def proportional_loci(G: "control.TransferFunction", k_max: float = 200.0) -> Figure:
    """Closed-loop poles of ``K G`` under unity negative feedback, for K > 0 (top) and K < 0
    (bottom), stacked.

    Uses :func:`control.root_locus_map`, which accepts negative gains, so both
    the negative- and the positive-feedback locus are drawn with the same rule.
    """
    import control
    import numpy as np

    if not (k_max > 0):
        raise ValueError(f"k_max must be positive, got {k_max!r}")
    gains = np.linspace(0, k_max, 400)
    fig, axes = plt.subplots(2, 1, figsize=style.figsize(2, height_in=4.4), layout="constrained")
    for ax, sign, title in ((axes[0], 1.0, "K > 0"), (axes[1], -1.0, "K < 0")):
        loci = control.root_locus_map(G, sign * gains).loci
        for branch in range(loci.shape[1]):
            ax.plot(loci[:, branch].real, loci[:, branch].imag, lw=1.5)
        open_loop = control.poles(G)
        ax.scatter(open_loop.real, open_loop.imag, marker="x", color="k", zorder=3)
        ax.scatter(control.zeros(G).real, control.zeros(G).imag, marker="o", facecolors="none",
                   edgecolors="k", zorder=3)
        ax.axvspan(0, max(20.0, float(np.max(loci.real)) * 1.05), color="#f4cccc", alpha=0.5, lw=0)
        ax.axvline(0, color="0.5", lw=0.8)
        ax.set_title(f"{title}, |K| up to {k_max:g}", fontsize=_TITLE)
        ax.set_xlabel(r"Re $s$", fontsize=_FONT)
        ax.set_ylabel(r"Im $s$", fontsize=_FONT)
        ax.tick_params(labelsize=_FONT)
        ax.xaxis.set_major_locator(MaxNLocator(nbins=7))
        ax.yaxis.set_major_locator(MaxNLocator(nbins=3, symmetric=True))
    return fig


def linear_validity_figure(study: "object", source_range_deg: float) -> Figure:
    """Worst relative gap between linear and nonlinear falls, against initial tilt."""
    import numpy as np

    fig, ax = plt.subplots(figsize=style.figsize(1, height_in=3.25), layout="constrained")
    tilts = np.asarray(study.tilts_deg)  # type: ignore[attr-defined]
    err = np.asarray(study.max_relative_error) * 100  # type: ignore[attr-defined]
    ax.plot(tilts, err, lw=2)
    ax.axhline(study.tolerance * 100, color="C3", ls="--",  # type: ignore[attr-defined]
               label=f"{study.tolerance * 100:g} % tolerance")  # type: ignore[attr-defined]
    ax.axvline(source_range_deg, color="0.4", ls=":", label=f"thesis's range, {source_range_deg:g} deg")
    largest = study.largest_valid_tilt_deg  # type: ignore[attr-defined]
    if np.isfinite(largest):
        ax.axvline(largest, color="C2", ls="-.", label=f"largest valid tilt, {largest:g} deg")
    ax.set_xlabel("initial tilt (deg)", fontsize=_FONT)
    ax.set_ylabel(f"worst gap over {study.duration:g} s (%)", fontsize=_FONT)  # type: ignore[attr-defined]
    ax.tick_params(labelsize=_FONT)
    fig.legend(loc="outside lower center", ncols=2, fontsize=_FONT, frameon=False)
    return fig


def fall_figure(fall: "object", nonlinear_label: str = "nonlinear, Eqs. (43)-(44) corrected") -> Figure:
    """The tilt of a released robot with the wheels' command at zero: the nonlinear fall and
    the linear one (dashed), from a :class:`~coursekit.models.twip_nonlinear.FallComparison`."""
    import numpy as np

    fig, ax = plt.subplots(figsize=style.figsize(1), layout="constrained")
    ax.plot(fall.t, np.degrees(fall.nonlinear), label=nonlinear_label)  # type: ignore[attr-defined]
    ax.plot(fall.t, np.degrees(fall.linear), "--", label="linear")  # type: ignore[attr-defined]
    ax.set_xlabel("time (s)", fontsize=_FONT)
    ax.set_ylabel("tilt (deg)", fontsize=_FONT)
    ax.tick_params(labelsize=_FONT)
    ax.legend(loc="upper left", fontsize=_FONT, frameon=False)
    ax.set_title(f"Released from {fall.initial_tilt_deg:g} deg", fontsize=_TITLE)  # type: ignore[attr-defined]
    return fig


def released_pid_figure(study: "object", versions: "tuple[str, ...] | None" = None) -> Figure:
    """Chapter 3's closing loop: the tilt after a release, with the thesis's sampled PID (dots)
    and with no control (dashed), one colour per plant version, and the firmware's stop angle
    (dotted). ``study`` is :func:`coursekit.studies.closing_loops.chapter03`'s result."""
    from coursekit.sources import cintra2021

    released, free_runs = study.released, study.uncontrolled  # type: ignore[attr-defined]
    versions = tuple(released) if versions is None else tuple(versions)
    stop = float(cintra2021.APPENDIX_XI_STOP_ANGLE.value)
    fig, ax = plt.subplots(figsize=style.figsize(1, height_in=3.45), layout="constrained")
    start = None
    for v, color in zip(versions, ("C3", "C0", "C2", "C1")):
        run, free = released[v], free_runs[v]
        ax.plot(run.t, run.tilt_deg, "o-", ms=3, color=color, label=f"{v}, thesis PID")
        ax.plot(free.t, free.tilt_deg, "--", color=color, label=f"{v}, no control")
        start = float(run.tilt_deg[0]) if start is None else start
    ax.axhline(stop, color="k", lw=0.8, ls=":")
    t_end = max(float(free_runs[v].t[-1]) for v in versions)
    ax.text(t_end, stop, f"firmware's stop, {stop:g} deg", ha="right", va="bottom", fontsize=_FONT)
    ax.set_ylim(0, 1.5 * stop)
    ax.set_xlabel("time (s)", fontsize=_FONT)
    ax.set_ylabel("tilt (deg)", fontsize=_FONT)
    ax.tick_params(labelsize=_FONT)
    ax.set_title(f"Released from {start:g} deg", fontsize=_TITLE)
    fig.legend(loc="outside lower center", ncols=2, fontsize=_FONT, frameon=False)
    return fig
