"""Figures and tables of the digital twin (:mod:`coursekit.sim.twin`): what one run did and what it needed.

* :func:`run_figure`: one run as four stacked panels on a shared time axis: the
  tilt (true, the firmware's estimate, the target), the speeds the firmware
  commands, the step pulses and the wheel's speed, and what the hardware would
  have had to give (torque and friction, as fractions of what it has);
* :func:`compare_figure`: one quantity of several runs on one axis (the five
  micro-step modes, two gain sets ...);
* :func:`credibility_table`: one row per run with the twin's verdicts
  (:class:`~coursekit.sim.twin.TwinRun`'s ``balanced``, ``upright``, ``credible``)
  and the peaks behind them.

The numbers are the run's own arrays; this module only lays them out. Figures
are matplotlib (imported when a figure is drawn) and are returned, not shown.
The figures are :data:`~coursekit.views.figures.style.WIDTH_IN` wide with no text under
:data:`~coursekit.views.figures.style.MIN_FONT_PT`, their legends below the axes, and their time
axes follow the action (:func:`time_view`): runs that settle early are shown up to 2.5 times
their settling, with a note of what the rest of the run does.
"""

from __future__ import annotations

import logging
import math
import textwrap
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from coursekit import validators
from coursekit.sim.twin import TwinRun
from coursekit.sources import cintra2021 as src
from coursekit.views.figures import style
from coursekit.views.tables import Table

__all__ = ["QUANTITIES", "action_end", "compare_figure", "credibility_table", "driving", "run_figure",
           "time_view", "verdict"]

_SPEED_LIMIT = float(src.APPENDIX_XI_SPEED_LIMIT.value)          # MAX_SPEED
_PULSES_PER_UNIT = float(src.APPENDIX_XI_PULSES_PER_SPEED_UNIT.value)
_IMU_FULL_SCALE = int(np.iinfo(np.int16).max)
_RPM_PER_RAD_S = 60.0 / (2.0 * math.pi)
_DRIVE_COLOUR = "#d9ead3"


def _plt() -> Any:
    import matplotlib.pyplot as plt

    logging.getLogger("matplotlib").setLevel(logging.ERROR)
    return plt


def _check_run(run: object, name: str = "run") -> TwinRun:
    if not isinstance(run, TwinRun):
        raise ValueError(f"{name} must be a TwinRun (from coursekit.sim.twin.run), got {type(run).__name__}")
    return run


def driving(run: TwinRun) -> np.ndarray:
    """Ticks where the firmware drives the motors (:attr:`~coursekit.sim.twin.TwinRun.driving`)."""
    return _check_run(run).driving


def verdict(run: TwinRun) -> str:
    """A few words: ``balanced``, ``upright, not credible (torque, ...)``, ``fell at 2.35 s`` or ``not upright``."""
    _check_run(run)
    if run.balanced:
        return "balanced"
    limits = run.limits_exceeded()
    over = f" (needs more {', '.join(limits)})" if limits else ""
    if run.upright:
        return "upright, not credible" + over
    if run.fell:
        return f"fell at {run.t[-1]:.2f} s" + over
    return "not upright" + over


def _spans(mask: np.ndarray, t: np.ndarray) -> list[tuple[float, float]]:
    """``(start, end)`` times of the runs of True in ``mask`` (each tick lasts until the next)."""
    if len(t) == 0:
        return []
    dt = float(t[1] - t[0]) if len(t) > 1 else 0.0
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    return [(float(t[a]), float(t[b - 1]) + dt) for a, b in zip(starts, ends)]


def _peak(x: np.ndarray, mask: np.ndarray) -> float:
    v = np.asarray(x, dtype=float)[mask]
    return float(np.max(v)) if v.size else 0.0


def _title(run: TwinRun) -> str:
    hw, kp_ki_kd = run.hardware, run.options.stability_gains
    mode = "full step" if hw.microstep == 1 else f"1/{hw.microstep} step"
    loop = "cascade (speed loop on)" if run.options.speed_status else "stability PID alone"
    name = run.scenario.name or f"released at {run.scenario.initial_tilt:g}°"
    return (f"{name}: {mode}, wiring {hw.wiring_sign:+d}, {loop}\n"
            f"stability Kp, Ki, Kd = {kp_ki_kd[0]:g}, {kp_ki_kd[1]:g}, {kp_ki_kd[2]:g}: {verdict(run)}")


def _nice_up(v: float) -> float:
    """``v`` rounded up to a multiple of half its decade (0.35 -> 0.4, 1.3 -> 1.5, 13 -> 15)."""
    step = 10.0 ** math.floor(math.log10(v)) / 2.0
    return step * math.ceil(v / step - 1e-9)


def action_end(t: np.ndarray, *series: np.ndarray) -> float:
    """The time after which every one of ``series`` stays within :data:`SETTLED_SHARE` of its range
    from its last value (the rule of :mod:`coursekit.views.figure_log`); ``t[0]`` if none changes."""
    t = np.asarray(t, dtype=float)
    end = float(t[0]) if len(t) else 0.0
    for y in series:
        y = np.asarray(y, dtype=float)
        keep = np.isfinite(y)
        if keep.sum() < 2:
            continue
        tt, yy = t[keep], y[keep]
        span = float(np.ptp(yy))
        if span <= 0:
            continue
        moving = np.flatnonzero(np.abs(yy - yy[-1]) > SETTLED_SHARE * span)
        if len(moving):
            end = max(end, float(tt[min(moving[-1] + 1, len(tt) - 1)]))
    return end


#: Share of a series' range within which it counts as settled (as :mod:`coursekit.views.figure_log`).
SETTLED_SHARE = 0.02
#: The automatic view shows :data:`VIEW_FACTOR` times the time the action takes (rounded up), and
#: is shortened only when that is at most :data:`SHORTEN_BELOW` of the run.
VIEW_FACTOR, SHORTEN_BELOW = 2.5, 0.6
#: The share of the axis the action must fill (``figure_log.MIN_ACTION_FRACTION``, with a margin).
MIN_ACTION_SHARE = 0.3


def time_view(t: np.ndarray, *series: np.ndarray, t_max: float | None = None) -> float:
    """Where a figure's time axis ends: ``t_max`` if given, else the rule of the figures here:
    :data:`VIEW_FACTOR` times the time until ``series`` settle (:func:`action_end`, from
    ``t[0]``), rounded up to half a decade (0.4, 1.5, 15 s), when that is at most
    :data:`SHORTEN_BELOW` of the run; otherwise the run's end. The action then fills at least
    a quarter of the axis (issue 22: time axes that show the action)."""
    t = np.asarray(t, dtype=float)
    last = float(t[-1]) if len(t) > 1 else float(t[0]) + 1.0 if len(t) else 1.0
    first = float(t[0]) if len(t) else 0.0
    if t_max is not None:
        t_max = float(t_max)
        if not (math.isfinite(t_max) and t_max > first):
            raise ValueError(f"t_max must be a time after the run's start ({first:g} s), got {t_max!r}")
        return min(t_max, last)
    view = last
    for _ in range(4):             # the action of what is shown: its last value is the view's end
        shown = t <= view
        active = action_end(t[shown], *(np.asarray(y, dtype=float)[shown] for y in series)) - first
        if active <= 0 or active >= MIN_ACTION_SHARE * (view - first):
            break
        view = first + _nice_up(VIEW_FACTOR * active)
    return view if view - first <= SHORTEN_BELOW * (last - first) else last


def _tail_note(lines: Sequence[tuple[np.ndarray, np.ndarray]], view: float, unit: str, what: str) -> str:
    """``"first 0.4 s of 6 s shown; after it the tilt stays between -0.05 and 0.04 deg"``: what is left
    out of ``lines``, ``(t, y)`` pairs, by a time axis that ends at ``view``."""
    after = []
    for t, y in lines:
        a = np.asarray(y, dtype=float)[np.asarray(t, dtype=float) > view]
        if np.isfinite(a).any():
            after.append(a[np.isfinite(a)])
    note = f"first {view:g} s of {max(float(t[-1]) for t, _ in lines):.3g} s shown"
    if after:
        lo, hi = min(float(a.min()) for a in after), max(float(a.max()) for a in after)
        note += f"; after it {what} stays between {_g(lo)} and {_g(hi)} {unit}".rstrip()
    return note


def _g(x: float) -> str:
    s = f"{x:.2g}" if abs(x) < 10 else f"{x:.0f}"
    return "0" if s in ("-0", "0.0", "-0.0") else s


def _wrap(text: str, width: int) -> str:
    return "\n".join(textwrap.fill(line, width) for line in text.split("\n"))


def run_figure(run: TwinRun, title: str | None = None, t_max: float | None = None) -> Any:
    """One twin run, four panels on one time axis: tilt; commanded and limited speed; step rate
    and wheel speed; torque and friction needed as fractions of the hardware's (green: motors driven).

    (a) the true tilt, the firmware's estimate (``currentAngle``) and its target
    (``targetAngle``), deg, with the stop angle (``±40°``) when the estimate reaches it;
    (b) the stability PID's output (``controlOutput``) and the acceleration-limited
    motor speed (``speedMotor1``/``2``), speed units, with ``±MAX_SPEED``;
    (c) the STEP pulse rate, pulses/s (left), and the wheel's speed relative to the
    chassis, RPM (right, dashed), with the speed up to which the stepper's torque is
    taken as constant; (d) the motor torque needed over the torque the stepper gives
    at that speed, and the friction coefficient the tyres need over ``hardware.friction``:
    above 1 the real robot could not have done what the model did. ``title``: the
    figure's title (default: the scenario, the hardware, the gains and the verdict).

    ``t_max``: where the time axis ends (s). By default (None) it follows the action
    (:func:`time_view` of the tilt, the estimate, the command and the motor speed): a run
    that settles early is shown up to 2.5 times its settling, and the title says what the
    rest of the run does; a run that moves to its end is shown whole. Drawn
    :data:`~coursekit.views.figures.style.WIDTH_IN` wide, every text at least
    :data:`~coursekit.views.figures.style.MIN_FONT_PT`, each panel's legend below it.
    """
    _check_run(run)
    if title is not None and not isinstance(title, str):
        raise ValueError(f"title must be a string or None, got {type(title).__name__}")
    plt = _plt()
    fs = style.MIN_FONT_PT
    t = np.asarray(run.t)
    drive = driving(run)
    ms = np.asarray(run.motor_speed)
    view = time_view(t, run.tilt, run.estimate, run.command, ms[:, 0], ms[:, 1], t_max=t_max)
    fig, axes = plt.subplots(4, 1, figsize=(style.WIDTH_IN, 12.4), sharex=True, layout="constrained",
                             gridspec_kw={"height_ratios": [1.2, 1.0, 1.0, 1.0]})
    ax_a, ax_b, ax_c, ax_d = axes
    on_top = dict(bbox=dict(fc="white", ec="none", pad=1.0, alpha=0.9), zorder=6, fontsize=fs)

    def legend_below(ax: Any, handles: Any = None, labels: Any = None, ncols: int = 2) -> None:
        if handles is None:
            handles, labels = ax.get_legend_handles_labels()
        ax.legend(handles, labels, fontsize=fs, loc="upper left", bbox_to_anchor=(-0.02, -0.03),
                  ncols=ncols, frameon=False, borderaxespad=0.0, handlelength=1.6, columnspacing=1.0)

    # (a) the tilt
    ax_a.plot(t, run.tilt, color="C0", lw=2.0, label="true tilt")
    ax_a.plot(t, run.estimate, color="C1", lw=1.1, label="estimate (currentAngle)")
    ax_a.plot(t, run.target, color="C2", lw=1.1, ls="--", label="target (targetAngle)")
    stop = run.options.stop_angle
    if np.max(np.abs(run.estimate)) >= stop or np.max(np.abs(run.tilt)) >= stop:
        for s in (stop, -stop):
            ax_a.axhline(s, color="C3", lw=0.9, ls=":")
        ax_a.annotate(f"stop angle ±{stop:g}°: motors off", (0.01, stop), xycoords=("axes fraction", "data"),
                      xytext=(0, 2), textcoords="offset points", color="C3", va="bottom", **on_top)
    if run.fell:
        ax_a.plot(t[-1], run.tilt[-1], "x", color="C3", ms=8, label="on the floor")
    ax_a.axhline(0.0, color="0.6", lw=0.6)
    ax_a.set_ylabel("tilt (deg)", fontsize=fs)
    legend_below(ax_a)
    ax_a.set_title("(a) tilt", fontsize=fs, loc="left")

    # (b) the speeds the firmware commands
    ax_b.plot(t, ms[:, 0], color="C0", lw=2.0, label="speedMotor1 (limited)")
    if not np.allclose(ms[:, 0], ms[:, 1]):
        ax_b.plot(t, ms[:, 1], color="C9", lw=1.0, ls="--", label="speedMotor2")
    ax_b.plot(t, run.command, color="C4", lw=0.9, label="controlOutput")
    for s in (_SPEED_LIMIT, -_SPEED_LIMIT):
        ax_b.axhline(s, color="C3", lw=0.9, ls=":")
    ax_b.annotate(f"±MAX_SPEED = {_SPEED_LIMIT:g}", (0.01, _SPEED_LIMIT), xycoords=("axes fraction", "data"),
                  xytext=(0, -2), textcoords="offset points", color="C3", va="top", **on_top)
    ax_b.set_ylabel(f"speed units\n({_PULSES_PER_UNIT:g} pulses/s each)", fontsize=fs)
    ax_b.set_ylim(-1.15 * _SPEED_LIMIT, 1.15 * _SPEED_LIMIT)
    legend_below(ax_b)
    ax_b.set_title("(b) speed commanded by the stability PID", fontsize=fs, loc="left")

    # (c) step pulses and the wheel's speed
    sr = np.asarray(run.step_rate)
    ax_c.plot(t, sr[:, 0], color="C0", lw=1.2, label="STEP rate, motor 1")
    if not np.allclose(sr[:, 0], sr[:, 1]):
        ax_c.plot(t, sr[:, 1], color="C9", lw=1.0, ls="--", label="STEP rate, motor 2")
    ax_c.axhline(0.0, color="0.6", lw=0.6)
    ax_c.set_ylabel("step rate (pulses/s)", fontsize=fs)
    ax_r = ax_c.twinx()
    rpm = np.asarray(run.loads["rpm"])
    ax_r.plot(t, rpm, color="C5", lw=1.0, ls="--", label="|wheel speed| (right)")
    corner = run.hardware.constant_torque_rpm
    top = max(1.0, 1.1 * float(np.max(rpm)) if rpm.size else 1.0)
    if rpm.size and np.max(rpm) > 0.5 * corner:
        ax_r.axhline(corner, color="C5", lw=0.8, ls=":")
        top = max(top, 1.25 * corner)
        ax_r.annotate(f"torque falls above {corner:g} RPM", (0.985, corner), xycoords=("axes fraction", "data"),
                      xytext=(0, 3), textcoords="offset points", color="C5", ha="right", va="bottom", **on_top)
    ax_r.set_ylabel("|wheel speed| (RPM)", fontsize=fs)
    ax_r.set_ylim(bottom=0.0, top=top)
    h1, l1 = ax_c.get_legend_handles_labels()
    h2, l2 = ax_r.get_legend_handles_labels()
    legend_below(ax_c, h1 + h2, l1 + l2)
    mode = "full step" if run.hardware.microstep == 1 else f"1/{run.hardware.microstep} step"
    ax_c.set_title(f"(c) STEP pulses ({mode}), wheel speed", fontsize=fs, loc="left")

    # (d) what the hardware would have had to give
    loads = run.loads
    torque_ratio = np.asarray(loads["torque"]) / np.asarray(loads["available_torque"])
    friction = np.where(np.asarray(loads["normal"]) > 0, loads["friction"], np.nan)
    friction_ratio = friction / run.hardware.friction
    for a, b in _spans(drive, t):
        ax_d.axvspan(a, b, color=_DRIVE_COLOUR, lw=0, zorder=0)
    ax_d.plot(t, torque_ratio, color="C0", lw=1.2, label="torque needed / available")
    ax_d.plot(t, friction_ratio, color="C1", lw=1.2, label=f"friction needed / μ = {run.hardware.friction:g}")
    ax_d.axhline(1.0, color="C3", lw=1.0, ls="--", label="the hardware's limit")
    full_scale = np.any(np.abs(np.asarray(run.imu_raw)) >= _IMU_FULL_SCALE, axis=1) & drive
    if full_scale.any():
        ax_d.plot(t[full_scale], np.full(full_scale.sum(), 1.0), "|", color="C6", ms=10,
                  label="IMU at full scale")
    ax_d.axvspan(np.nan, np.nan, color=_DRIVE_COLOUR, label="motors driven")
    shown = t <= view
    peak = max(_peak(np.nan_to_num(torque_ratio, nan=0.0), drive & shown),
               _peak(np.nan_to_num(friction_ratio, nan=0.0, posinf=0.0), drive & shown))
    ax_d.set_ylim(0.0, max(1.3, 1.12 * peak) if math.isfinite(peak) else 1.3)
    ax_d.set_ylabel("needed / available (1)", fontsize=fs)
    ax_d.set_xlabel("time (s)", fontsize=fs)
    handles, labels = ax_d.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower left", fontsize=fs, ncols=2, frameon=False,
               handlelength=1.6, columnspacing=1.0)
    ax_d.set_title("(d) what the hardware would have to give", fontsize=fs, loc="left")
    fell_shown = run.fell and view >= float(t[-1])
    ax_d.set_xlim(float(t[0]), view + (0.015 * (view - float(t[0])) if fell_shown else 0.0))   # the cross whole
    for ax in (*axes, ax_r):
        ax.tick_params(labelsize=fs)
    head = _title(run) if title is None else title
    if view < float(t[-1]):
        head += "\n(" + _tail_note([(t, run.tilt)], view, "deg", "the tilt") + ")"
    fig.suptitle(_wrap(head, 52), fontsize=fs)
    return fig


#: What :func:`compare_figure` can overlay: name -> (axis label with unit, the values of a run).
QUANTITIES: dict[str, tuple[str, Callable[[TwinRun], np.ndarray]]] = {
    "tilt": ("true tilt (deg)", lambda r: np.asarray(r.tilt)),
    "estimate": ("firmware's estimated tilt, currentAngle (deg)", lambda r: np.asarray(r.estimate)),
    "target": ("target angle, targetAngle (deg)", lambda r: np.asarray(r.target)),
    "command": ("commanded speed, controlOutput (speed units)", lambda r: np.asarray(r.command)),
    "motor_speed": ("limited motor speed, mean of the two (speed units)",
                    lambda r: np.asarray(r.motor_speed).mean(axis=1)),
    "step_rate": ("STEP rate, mean of the two motors (pulses/s)", lambda r: np.asarray(r.step_rate).mean(axis=1)),
    "wheel_speed": ("wheel speed relative to the chassis (RPM)", lambda r: np.asarray(r.wheel_rate) * _RPM_PER_RAD_S),
    "position": ("axle position x (m)", lambda r: np.asarray(r.position)),
    "torque_ratio": ("motor torque needed / available (1)",
                     lambda r: np.asarray(r.loads["torque"]) / np.asarray(r.loads["available_torque"])),
    "friction": ("friction coefficient the tyres need (1)",
                 lambda r: np.where(np.asarray(r.loads["normal"]) > 0, r.loads["friction"], np.nan)),
}


def _check_runs(runs: Sequence[TwinRun], labels: Sequence[str] | None) -> tuple[list[TwinRun], list[str]]:
    runs = list(runs)
    if not runs:
        raise ValueError("runs must not be empty")
    for i, r in enumerate(runs):
        _check_run(r, f"runs[{i}]")
    if labels is None:
        labels = [r.scenario.name or f"run {i + 1}" for i, r in enumerate(runs)]
    labels = [str(s) for s in labels]
    if len(labels) != len(runs):
        raise ValueError(f"labels must have one label per run ({len(runs)}), got {len(labels)}")
    return runs, labels


def compare_figure(runs: Sequence[TwinRun], labels: Sequence[str] | None = None, quantity: str = "tilt",
                   title: str | None = None, t_max: float | None = None) -> Any:
    """One quantity of several twin runs overlaid against time, one line per run, its verdict in the legend.

    ``quantity``: one of :data:`QUANTITIES` (``"tilt"``, ``"estimate"``, ``"target"``,
    ``"command"``, ``"motor_speed"``, ``"step_rate"``, ``"wheel_speed"``, ``"position"``,
    ``"torque_ratio"``, ``"friction"``). Tilts get the stop angle, speeds ``±MAX_SPEED``,
    the torque ratio its limit 1, the friction the runs' ``hardware.friction``.

    ``t_max``: where the time axis ends (s). By default (None) it follows the action
    (:func:`time_view` of the plotted lines): runs that all settle early are shown up to 2.5
    times their settling, and the axes' title says what the rest does; runs that move to their
    end are shown whole. :data:`~coursekit.views.figures.style.WIDTH_IN` wide, the legend
    below the axes.
    """
    runs, labels = _check_runs(runs, labels)
    validators.choice("quantity", quantity, tuple(QUANTITIES))
    ylabel, values = QUANTITIES[quantity]
    plt = _plt()
    fs = style.MIN_FONT_PT
    longest = max(runs, key=lambda r: float(r.t[-1]))
    ts = [np.asarray(r.t, dtype=float) for r in runs]
    ys = [np.asarray(values(r), dtype=float) for r in runs]
    ends = [time_view(t, y, t_max=t_max) for t, y in zip(ts, ys)]
    view = max(ends) if t_max is None else time_view(np.asarray(longest.t, dtype=float), t_max=t_max)
    t_first = min(float(t[0]) for t in ts)
    rows = sum(_wrap(f"{label}: {verdict(r)}", 46).count("\n") + 1 for r, label in zip(runs, labels))
    fig, ax = plt.subplots(figsize=(style.WIDTH_IN, 3.0 + 0.2 * (rows + 1)), layout="constrained")
    on_top = dict(bbox=dict(fc="white", ec="none", pad=1.0, alpha=0.9), zorder=6, fontsize=fs)
    for i, (r, label) in enumerate(zip(runs, labels)):
        ax.plot(r.t, values(r), color=f"C{i % 10}", lw=1.3, label=f"{label}: {verdict(r)}")
        if r.fell:
            ax.plot(r.t[-1], values(r)[-1], "x", color=f"C{i % 10}", ms=7)
    if quantity in ("tilt", "estimate", "target"):
        stop = runs[0].options.stop_angle
        reached = any(np.nanmax(np.abs(y[t <= view])) >= stop for t, y in zip(ts, ys) if np.any(t <= view))
        if reached:
            for s in (stop, -stop):
                ax.axhline(s, color="0.3", lw=0.9, ls=":")
            ax.annotate(f"stop angle ±{stop:g}°", (0.01, stop), xycoords=("axes fraction", "data"),
                        xytext=(0, 2), textcoords="offset points", va="bottom", **on_top)
    elif quantity in ("command", "motor_speed"):
        for s in (_SPEED_LIMIT, -_SPEED_LIMIT):
            ax.axhline(s, color="0.3", lw=0.9, ls=":")
    elif quantity == "torque_ratio":
        ax.axhline(1.0, color="C3", lw=1.0, ls="--", label="the motors' limit")
    elif quantity == "friction":
        for mu in sorted({r.hardware.friction for r in runs}):
            ax.axhline(mu, color="C3", lw=1.0, ls="--", label=f"tyres' friction μ = {mu:g}")
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_xlim(t_first, view)
    if view < max(float(t[-1]) for t in ts):        # the y range of what is shown, not of the tail
        shown = [y[(t <= view) & np.isfinite(y)] for t, y in zip(ts, ys)]
        levels = [float(ln.get_ydata()[0]) for ln in ax.lines if tuple(ln.get_xdata()) == (0, 1)]
        pts = np.concatenate([*shown, np.asarray(levels, dtype=float)])
        lo, hi = float(pts.min()), float(pts.max())
        pad = 0.05 * (hi - lo) if hi > lo else 1.0
        ax.set_ylim(lo - pad, hi + pad)
    ax.set_xlabel("time (s)", fontsize=fs)
    ax.set_ylabel(_wrap(ylabel, 30), fontsize=fs)
    ax.tick_params(labelsize=fs)
    handles, names = ax.get_legend_handles_labels()
    fig.legend(handles, [_wrap(n, 46) for n in names], loc="outside lower center", fontsize=fs, ncols=1,
               frameon=False, handlelength=1.6)
    unit = ylabel[ylabel.rfind("(") + 1:ylabel.rfind(")")] if ylabel.endswith(")") else ""
    note = _tail_note(list(zip(ts, ys)), view, unit, "every run" if len(runs) > 1 else "it") \
        if view < max(float(t[-1]) for t in ts) else ""
    head = "\n".join(x for x in (title or "", f"({note})" if note else "") if x)
    if head:
        ax.set_title(_wrap(head, 52), fontsize=fs)
    return fig


def _yes(flag: bool) -> str:
    return "yes" if flag else "no"


def _num(x: float, digits: int = 3) -> str:
    if math.isinf(x):
        return "inf (a wheel lifts)"
    return f"{x:.{digits}g}" if x != 0 else "0"


def credibility_table(runs: Sequence[TwinRun], labels: Sequence[str] | None = None, caption: str = "") -> Table:
    """One row per run: the twin's verdicts and the peaks behind them (while the firmware drives the motors).

    Columns: balanced (upright at the end *and* credible), upright, credible, which
    limits were exceeded (``torque``, ``friction``, ``imu-range``), the peak of the
    torque needed over the torque available, the peak friction coefficient needed
    (against ``hardware.friction``), the peak wheel speed relative to the chassis
    (RPM), the largest ``|tilt|`` (deg) and the axle's drift from its start (m).
    """
    runs, labels = _check_runs(runs, labels)
    rows = []
    for r, label in zip(runs, labels):
        drive = driving(r)
        limits = r.limits_exceeded()
        rows.append([label, _yes(r.balanced), _yes(r.upright), _yes(r.credible),
                     ", ".join(limits) if limits else "none",
                     _num(r.torque_ratio), f"{_num(r.peak_friction)} (of {r.hardware.friction:g})",
                     _num(round(_peak(r.loads["rpm"], drive), 1), 4), _num(float(np.max(np.abs(r.tilt))), 3),
                     _num(float(r.position[-1] - r.position[0]), 3) + (" (fell)" if r.fell else "")])
    columns = ["run", "balanced", "upright", "credible", "limits exceeded", "peak torque needed / available",
               "peak friction needed", "peak wheel speed (RPM)", "max |tilt| (deg)", "final drift (m)"]
    return Table(columns, rows, caption=caption or "The twin's verdicts (peaks while the firmware drives the motors)")
