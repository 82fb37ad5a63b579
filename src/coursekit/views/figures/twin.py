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
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from coursekit import validators
from coursekit.sim.twin import TwinRun
from coursekit.sources import cintra2021 as src
from coursekit.views.tables import Table

__all__ = ["QUANTITIES", "compare_figure", "credibility_table", "driving", "run_figure", "verdict"]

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


def run_figure(run: TwinRun, title: str | None = None) -> Any:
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
    """
    _check_run(run)
    if title is not None and not isinstance(title, str):
        raise ValueError(f"title must be a string or None, got {type(title).__name__}")
    plt = _plt()
    t = np.asarray(run.t)
    drive = driving(run)
    fig, axes = plt.subplots(4, 1, figsize=(7.6, 9.4), sharex=True, layout="constrained",
                             gridspec_kw={"height_ratios": [1.25, 1.0, 1.0, 1.0]})
    ax_a, ax_b, ax_c, ax_d = axes

    # (a) the tilt
    ax_a.plot(t, run.tilt, color="C0", lw=2.0, label="true tilt")
    ax_a.plot(t, run.estimate, color="C1", lw=1.1, label="firmware's estimate (currentAngle)")
    ax_a.plot(t, run.target, color="C2", lw=1.1, ls="--", label="target (targetAngle)")
    stop = run.options.stop_angle
    if np.max(np.abs(run.estimate)) >= stop or np.max(np.abs(run.tilt)) >= stop:
        for s in (stop, -stop):
            ax_a.axhline(s, color="C3", lw=0.9, ls=":")
        ax_a.text(t[0], stop, f" stop angle ±{stop:g}°: the motors are switched off", color="C3",
                  va="bottom", fontsize="x-small")
    if run.fell:
        ax_a.plot(t[-1], run.tilt[-1], "x", color="C3", ms=8, label="lies on the floor")
    ax_a.axhline(0.0, color="0.6", lw=0.6)
    ax_a.set_ylabel("tilt (deg)")
    ax_a.legend(fontsize="x-small", loc="best")
    ax_a.set_title("(a) tilt", fontsize="small", loc="left")

    # (b) the speeds the firmware commands
    ms = np.asarray(run.motor_speed)
    ax_b.plot(t, ms[:, 0], color="C0", lw=2.0, label="motor speed, limited (speedMotor1)")
    if not np.allclose(ms[:, 0], ms[:, 1]):
        ax_b.plot(t, ms[:, 1], color="C9", lw=1.0, ls="--", label="speedMotor2")
    ax_b.plot(t, run.command, color="C4", lw=0.9, label="commanded (controlOutput)")
    for s in (_SPEED_LIMIT, -_SPEED_LIMIT):
        ax_b.axhline(s, color="C3", lw=0.9, ls=":")
    ax_b.text(t[0], _SPEED_LIMIT, f" ±MAX_SPEED = {_SPEED_LIMIT:g}", color="C3", va="top", fontsize="x-small")
    ax_b.set_ylabel(f"speed (speed units,\n{_PULSES_PER_UNIT:g} pulses/s each)")
    ax_b.set_ylim(-1.15 * _SPEED_LIMIT, 1.15 * _SPEED_LIMIT)
    ax_b.legend(fontsize="x-small", loc="lower right")
    ax_b.set_title("(b) speed commanded by the stability PID", fontsize="small", loc="left")

    # (c) step pulses and the wheel's speed
    sr = np.asarray(run.step_rate)
    ax_c.plot(t, sr[:, 0], color="C0", lw=1.2, label="STEP rate, motor 1")
    if not np.allclose(sr[:, 0], sr[:, 1]):
        ax_c.plot(t, sr[:, 1], color="C9", lw=1.0, ls="--", label="STEP rate, motor 2")
    ax_c.axhline(0.0, color="0.6", lw=0.6)
    ax_c.set_ylabel("step rate (pulses/s)")
    ax_r = ax_c.twinx()
    rpm = np.asarray(run.loads["rpm"])
    ax_r.plot(t, rpm, color="C5", lw=1.0, ls="--", label="|wheel speed| relative to the chassis")
    corner = run.hardware.constant_torque_rpm
    if rpm.size and np.max(rpm) > 0.5 * corner:
        ax_r.axhline(corner, color="C5", lw=0.8, ls=":")
        ax_r.text(t[-1], corner, f"torque falls above {corner:g} RPM ", color="C5", ha="right",
                  va="bottom", fontsize="x-small")
    ax_r.set_ylabel("|wheel speed| (RPM)")
    ax_r.set_ylim(bottom=0.0, top=max(1.0, 1.1 * float(np.max(rpm)) if rpm.size else 1.0))
    h1, l1 = ax_c.get_legend_handles_labels()
    h2, l2 = ax_r.get_legend_handles_labels()
    ax_c.legend(h1 + h2, l1 + l2, fontsize="x-small", loc="upper right")
    mode = "full step" if run.hardware.microstep == 1 else f"1/{run.hardware.microstep} step"
    ax_c.set_title(f"(c) step pulses ({mode}) and the wheel's speed", fontsize="small", loc="left")

    # (d) what the hardware would have had to give
    loads = run.loads
    torque_ratio = np.asarray(loads["torque"]) / np.asarray(loads["available_torque"])
    friction = np.where(np.asarray(loads["normal"]) > 0, loads["friction"], np.nan)
    friction_ratio = friction / run.hardware.friction
    for a, b in _spans(drive, t):
        ax_d.axvspan(a, b, color=_DRIVE_COLOUR, lw=0, zorder=0)
    ax_d.plot(t, torque_ratio, color="C0", lw=1.2, label="motor torque needed / available")
    ax_d.plot(t, friction_ratio, color="C1", lw=1.2,
              label=f"friction needed / available (μ = {run.hardware.friction:g})")
    ax_d.axhline(1.0, color="C3", lw=1.0, ls="--", label="the hardware's limit")
    full_scale = np.any(np.abs(np.asarray(run.imu_raw)) >= _IMU_FULL_SCALE, axis=1) & drive
    if full_scale.any():
        ax_d.plot(t[full_scale], np.full(full_scale.sum(), 1.0), "|", color="C6", ms=10,
                  label="IMU reading at full scale")
    ax_d.axvspan(np.nan, np.nan, color=_DRIVE_COLOUR, label="firmware drives the motors")
    peak = max(_peak(np.nan_to_num(torque_ratio, nan=0.0), drive),
               _peak(np.nan_to_num(friction_ratio, nan=0.0, posinf=0.0), drive))
    ax_d.set_ylim(0.0, max(1.3, 1.12 * peak) if math.isfinite(peak) else 1.3)
    ax_d.set_ylabel("needed / available (1)")
    ax_d.set_xlabel("time (s)")
    ax_d.legend(fontsize="x-small", loc="upper right")
    ax_d.set_title("(d) what the hardware would have had to give", fontsize="small", loc="left")
    ax_d.set_xlim(float(t[0]), float(t[-1]) if len(t) > 1 else float(t[0]) + 1.0)
    fig.suptitle(_title(run) if title is None else title, fontsize="small")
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
                   title: str | None = None) -> Any:
    """One quantity of several twin runs overlaid against time, one line per run, its verdict in the legend.

    ``quantity``: one of :data:`QUANTITIES` (``"tilt"``, ``"estimate"``, ``"target"``,
    ``"command"``, ``"motor_speed"``, ``"step_rate"``, ``"wheel_speed"``, ``"position"``,
    ``"torque_ratio"``, ``"friction"``). Tilts get the stop angle, speeds ``±MAX_SPEED``,
    the torque ratio its limit 1, the friction the runs' ``hardware.friction``.
    """
    runs, labels = _check_runs(runs, labels)
    validators.choice("quantity", quantity, tuple(QUANTITIES))
    ylabel, values = QUANTITIES[quantity]
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7.6, 3.6), layout="constrained")
    for i, (r, label) in enumerate(zip(runs, labels)):
        ax.plot(r.t, values(r), color=f"C{i % 10}", lw=1.3, label=f"{label}: {verdict(r)}")
        if r.fell:
            ax.plot(r.t[-1], values(r)[-1], "x", color=f"C{i % 10}", ms=7)
    if quantity in ("tilt", "estimate", "target"):
        stop = runs[0].options.stop_angle
        reached = any(np.max(np.abs(values(r))) >= stop for r in runs)
        if reached:
            for s in (stop, -stop):
                ax.axhline(s, color="0.3", lw=0.9, ls=":")
            ax.text(ax.get_xlim()[0], stop, f" stop angle ±{stop:g}°", va="bottom", fontsize="x-small")
    elif quantity in ("command", "motor_speed"):
        for s in (_SPEED_LIMIT, -_SPEED_LIMIT):
            ax.axhline(s, color="0.3", lw=0.9, ls=":")
    elif quantity == "torque_ratio":
        ax.axhline(1.0, color="C3", lw=1.0, ls="--", label="the motors' limit")
    elif quantity == "friction":
        for mu in sorted({r.hardware.friction for r in runs}):
            ax.axhline(mu, color="C3", lw=1.0, ls="--", label=f"tyres' friction μ = {mu:g}")
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel("time (s)")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize="x-small", loc="best")
    if title:
        ax.set_title(title, fontsize="small")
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
