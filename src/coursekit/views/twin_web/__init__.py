"""The firmware twin in the browser: the JSON a page's twin runs on, and the Python run it is checked against.

``twin.js`` beside this file (:data:`TWIN_JS`, one ES module, no imports, no library) is
:func:`coursekit.sim.twin.run` in JavaScript, tick for tick: the body
(:mod:`coursekit.sim.body`'s Runge-Kutta step), the two steppers' whole pulses, the IMU
(:mod:`coursekit.sim.imu`: its low-pass, its 16-bit rounding, half to even as Python's
``round``), the firmware mirror (:mod:`coursekit.sim.firmware`: the complementary filter,
the engage and stop angles, the listing's cascade of two ``dPID`` and its ramps in 32 bits,
the clamps, ``MAX_ACCEL``, the timer periods with their truncation and wrap, the serial
commands) and the balance laws (:mod:`coursekit.sim.laws`). Its ``run(config)`` takes the
JSON of :func:`config` and returns the keys of :func:`reference`.

The JavaScript holds no published number: the firmware's constants, the body's coefficients
(read off SymPy by :func:`coursekit.sim.body.body_for`) and the IMU's scale factors and
filter weights all come in the config, from the code the Python twin runs. What a page
changes (gains, micro-step mode, law, push, initial tilt) are plain fields.

**Noise.** The Python IMU draws its noise from NumPy's generator (PCG64 and its ziggurat),
which the JavaScript does not reimplement. With ``hardware.noise`` the config carries the
draws themselves (``imu.draws``: the standard normals :class:`~coursekit.sim.imu.ImuModel`
would draw, three per reading), so the browser run is the Python run; a page that wants
noise of its own may pass ``imu.seed`` without draws and gets a seeded stream of the
JavaScript's (a xorshift generator and Box-Muller), the same statistics, not the same numbers.
The bias (``hardware.bias``) is passed as the three numbers the Python model drew.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from coursekit.sim.body import Body
from coursekit.sim.firmware import FirmwareOptions
from coursekit.sim.imu import DATASHEET, ImuModel
from coursekit.sim.laws import CascadeLaw, PIDLaw, StateFeedbackLaw, Units
from coursekit.sim.twin import FALLEN, Hardware, Scenario, TwinRun, run_arguments
from coursekit.sources import cintra2021 as src

__all__ = ["LAW_TYPES", "OUTPUT_KEYS", "TWIN_EXPLORER_JS", "TWIN_JS", "bundle", "config", "constants", "events",
           "law_config", "reference", "source"]

#: The ES module (no imports, no build step): ``run(config)``, ``checkConfig(config)``.
TWIN_JS = Path(__file__).with_name("twin.js")
#: The ``law.type`` values ``twin.js`` knows (``law: null`` is the listing's own cascade of dPIDs).
LAW_TYPES = ("pid", "cascade", "state-feedback")
#: What ``run(config)`` returns (and :func:`reference`): per-tick arrays, then the run's events.
OUTPUT_KEYS = ("t", "tilt", "rate", "estimate", "target", "command", "motor_speed", "step_rate", "wheel_rate",
               "x", "balancing", "accel", "push_force", "tilt_acc", "imu_raw", "steps", "fell", "engage_time",
               "stop_time", "n")


#: Chapter 7's explorer, the entry module: it imports ``twin.js``, ``twin_state.js``, ``twin_views.js``
#: and ``twin_ui.js`` beside it, and the explorer's ``canvas.js`` and ``model.js`` from
#: ``../explorer_web`` (:func:`bundle` makes them one module; the state is
#: :mod:`coursekit.views.twin_web.state`).
TWIN_EXPLORER_JS = Path(__file__).with_name("twin_explorer.js")


def bundle() -> str:
    """The twin explorer as the one ES module every host loads (the book's ``_static/coursekit-twin.js``,
    the widget's ``_esm``, the tests): :data:`TWIN_EXPLORER_JS` and its imports, by
    :func:`coursekit.views.explorer_web.jsmodules.bundle` (which refuses to build, with a
    :class:`ValueError`, when the modules break its rules)."""
    from coursekit.views.explorer_web import jsmodules

    return jsmodules.bundle(TWIN_EXPLORER_JS)


def source() -> str:
    """The text of :data:`TWIN_JS` (what a page, a widget's ``_esm`` or a test loads)."""
    return TWIN_JS.read_text(encoding="utf-8")


def constants() -> dict[str, Any]:
    """The firmware's and the twin's constants, read from :mod:`coursekit.sources.cintra2021` as the mirror reads them."""
    _, timer_hz, timer_max = src.APPENDIX_XI_TIMER.value
    keep, new = src.APPENDIX_XI_SPEED_FILTER.value
    return {
        "speed_limit": float(src.APPENDIX_XI_SPEED_LIMIT.value),          # MAX_SPEED
        "max_accel": float(src.APPENDIX_XI_MAX_ACCEL.value),              # MAX_ACCEL
        "angle_limit": float(src.APPENDIX_XI_ANGLE_LIMIT.value),          # angleLimit
        "timer_hz": float(timer_hz), "timer_max": int(timer_max),
        "pulses_per_unit": float(src.APPENDIX_XI_PULSES_PER_SPEED_UNIT.value),
        "gyro_scale": float(src.APPENDIX_XI_GYRO_SCALE.value),
        "speed_filter": [float(keep), float(new)],
        "speed_ramp": [float(v) for v in src.APPENDIX_XI_SPEED_RAMP.value],   # velocidade
        "steer_ramp": [float(v) for v in src.APPENDIX_XI_STEER_RAMP.value],   # giro
        "angle_ramp": [float(v) for v in src.APPENDIX_XI_ANGLE_RAMP.value],   # angulo
        "serial_steps": [float(v) for v in src.APPENDIX_XI_SERIAL_STEPS.value],
        "full_steps": float(src.EQ18_FULL_STEPS_PER_REV.value),
        "fallen": float(FALLEN),
    }


def _units(units: Units) -> dict[str, int]:
    return {"microstep": int(units.microstep), "wiring_sign": int(units.wiring_sign)}


def _pid(law: PIDLaw) -> dict[str, Any]:
    return {"type": "pid", "kp": float(law.kp), "ki": float(law.ki), "kd": float(law.kd), "tau": float(law.tau),
            "sample_time": float(law.sample_time), "reference": float(law.reference), "units": _units(law.units)}


def _matrix(a: np.ndarray) -> list[Any]:
    return np.asarray(a, dtype=float).tolist()


def law_config(law: Any) -> dict[str, Any] | None:
    """A balance law of :mod:`coursekit.sim.laws` as ``twin.js``'s ``law`` (``None`` stays ``None``: the listing's cascade).

    A :class:`~coursekit.sim.laws.StateFeedbackLaw`'s matrices are passed as the law keeps
    them (already rounded to :data:`~coursekit.sim.laws.KEPT_DIGITS` digits), so both sides
    multiply the same numbers.
    """
    if law is None:
        return None
    if isinstance(law, PIDLaw):
        return _pid(law)
    if isinstance(law, CascadeLaw):
        return {"type": "cascade", "inner": _pid(law.inner), "outer_kp": float(law.outer_kp),
                "outer_ki": float(law.outer_ki), "radius": float(law.radius), "tilt_limit": float(law.tilt_limit),
                "speed_filter": float(law.speed_filter), "speed_reference": float(law.speed_reference)}
    if isinstance(law, StateFeedbackLaw):
        return {"type": "state-feedback", "A": _matrix(law.A), "B": _matrix(law.B), "C": _matrix(law.C),
                "K": _matrix(law.K), "L": _matrix(law.L), "sample_time": float(law.sample_time),
                "reference": _matrix(law.reference), "speed_reference": float(law.speed_reference),
                "units": _units(law.units)}
    raise ValueError(f"law must be None, a PIDLaw, a CascadeLaw or a StateFeedbackLaw, got {type(law).__name__}")


def _imu(hardware: Hardware, body: Body, n: int) -> dict[str, Any]:
    p = body.params
    T = hardware.loop_period
    height = p.l if hardware.imu_height is None else hardware.imu_height
    imu = ImuModel(height, T, p.g, hardware.noise, hardware.bias, hardware.seed)
    out: dict[str, Any] = {
        "height": float(height), "accel_lsb": float(imu.accel_lsb), "gyro_lsb": float(imu.gyro_lsb),
        "alpha_accel": math.exp(-T / DATASHEET["accel_delay"]), "alpha_gyro": math.exp(-T / DATASHEET["gyro_delay"]),
        "bias_lsb": [float(b) for b in imu.bias_lsb], "noise": bool(hardware.noise),
        "accel_sigma": float(imu.accel_sigma), "gyro_sigma": float(imu.gyro_sigma), "draws": None}
    if hardware.noise:
        # ImuModel's generator: seeded, the bias drawn first (if any), then three normals per read();
        # run() reads once in setup() and once per tick.
        rng = np.random.default_rng(hardware.seed)
        if hardware.bias:
            rng.uniform(-1.0, 1.0, 3)
        out["draws"] = [float(v) for _ in range(n + 1) for v in rng.standard_normal(3)]
    return out


def config(scenario: Scenario, hardware: Hardware = Hardware(), options: FirmwareOptions = FirmwareOptions(),
           law: Any = None, body: Body | None = None, continue_after_fall: bool = False) -> dict[str, Any]:
    """The JSON config ``twin.js``'s ``run`` takes for what :func:`coursekit.sim.twin.run` is called with.

    The same arguments as :func:`~coursekit.sim.twin.run` (validated the same way: a bad one
    raises :class:`ValueError` naming it). Plain JSON: numbers, booleans, lists, ``None``.
    """
    body = run_arguments(scenario, hardware, options, body)
    n = int(round(scenario.duration / hardware.loop_period))
    push = scenario.push
    return {
        "scenario": {
            "duration": float(scenario.duration), "initial_tilt": float(scenario.initial_tilt),
            "initial_rate": float(scenario.initial_rate),
            "push": None if push is None else {"start": float(push.start), "duration": float(push.duration),
                                               "force": float(push.force)},
            "commands": [[float(t), c] for t, c in scenario.commands],
            "angle_ramp": None if scenario.angle_ramp is None else [float(v) for v in scenario.angle_ramp],
            "continue_after_fall": bool(continue_after_fall),
        },
        "hardware": {"microstep": int(hardware.microstep), "wiring_sign": int(hardware.wiring_sign),
                     "loop_period": float(hardware.loop_period)},
        "options": {"stability_gains": [float(g) for g in options.stability_gains],
                    "speed_gains": [float(g) for g in options.speed_gains],
                    "ta_as_printed": options.ta_as_printed, "motor1_direction": options.motor1_direction,
                    "speed_status": options.speed_status, "engage_angle": float(options.engage_angle),
                    "stop_angle": float(options.stop_angle), "exact_timer": options.exact_timer},
        "law": law_config(law),
        "body": {"d0": body.d0, "d1": body.d1, "cu0": body.cu0, "cu1": body.cu1, "cF0": body.cF0,
                 "cF1": body.cF1, "kw": body.kw, "kg": body.kg, "R": float(body.params.R),
                 "g": float(body.params.g)},
        "imu": _imu(hardware, body, n),
        "constants": constants(),
    }


def events(balancing: np.ndarray, t: np.ndarray) -> tuple[float | None, float | None]:
    """``(engage_time, stop_time)``: the start of the first tick that ends balancing, and of the first
    tick after it that ends not balancing (the firmware's stop); ``None`` when it does not happen."""
    bal = np.asarray(balancing, dtype=bool)
    on = np.flatnonzero(bal)
    if not on.size:
        return None, None
    off = np.flatnonzero(~bal[on[0]:])
    return float(t[on[0]]), (float(t[on[0] + off[0]]) if off.size else None)


def reference(run: TwinRun) -> dict[str, Any]:
    """A :class:`~coursekit.sim.twin.TwinRun` as the dict ``twin.js``'s ``run`` returns (the same keys, :data:`OUTPUT_KEYS`)."""
    engage, stop = events(run.balancing, run.t)
    return {"t": run.t.tolist(), "tilt": run.tilt.tolist(), "rate": run.tilt_rate.tolist(),
            "estimate": run.estimate.tolist(), "target": run.target.tolist(), "command": run.command.tolist(),
            "motor_speed": run.motor_speed.tolist(), "step_rate": run.step_rate.tolist(),
            "wheel_rate": run.wheel_rate.tolist(), "x": run.position.tolist(),
            "balancing": run.balancing.tolist(), "accel": run.accel.tolist(), "push_force": run.push_force.tolist(),
            "tilt_acc": run.tilt_acc.tolist(), "imu_raw": run.imu_raw.astype(int).tolist(),
            "steps": run.steps.astype(int).tolist(), "fell": bool(run.fell), "engage_time": engage,
            "stop_time": stop, "n": len(run.t)}
