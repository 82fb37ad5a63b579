"""The live twin explorer for instructors (JupyterLab, ipywidgets): change the firmware or the hardware, rerun.

:func:`twin_explorer` builds controls for the stability PID's gains (starting at
the listing's initial gains, cintra2021 Apêndice XI), the A4988's micro-step mode,
the wiring sign, the speed loop (``speedStatus``), the IMU's noise, a push (force,
start, duration), the initial tilt and the run's duration, and an
:class:`ipywidgets.Output` that shows :func:`coursekit.views.figures.twin.run_figure`
of the rerun (as a PNG) with a one-line verdict.

Every change calls :func:`evaluate`, which calls the pure functions :func:`rerun`
(a state dict -> :class:`~coursekit.sim.twin.TwinRun`) and :func:`describe` (a run ->
one line); the tests call them directly. Bad input (a push that ends after the
run, a gain that is not a number) raises :class:`ValueError` in :func:`rerun`;
:func:`evaluate` turns it into the message the widget shows, so no exception
escapes a callback. Importing this module runs nothing; building the widget runs
the twin once (a few tens of milliseconds for the default 5 s).

:func:`live_twin_explorer` builds it only in a live kernel (see
:func:`coursekit.views.live.live_kernel`); in the rendered book it prints
a note instead.
"""

from __future__ import annotations

import base64
import html
import io
import math
from collections.abc import Mapping
from typing import Any

from coursekit import validators
from coursekit.sim.firmware import FirmwareOptions
from coursekit.sim.twin import MICROSTEPS, Hardware, Push, Scenario, TwinRun, run
from coursekit.sources import cintra2021 as src
from coursekit.views.live import live_kernel
from coursekit.views.figures.twin import run_figure, verdict

__all__ = ["DEFAULT_STATE", "NOTE", "describe", "evaluate", "live_twin_explorer", "rerun", "twin_explorer"]

_GAINS = src.APPENDIX_XI_STABILITY_GAINS.value
_HW = Hardware()

#: What :func:`rerun` reads, and its defaults: the listing as printed, released at Fig. 43's tilt.
DEFAULT_STATE: dict[str, Any] = {
    "kp": float(_GAINS[0]), "ki": float(_GAINS[1]), "kd": float(_GAINS[2]),
    "microstep": _HW.microstep, "wiring_sign": _HW.wiring_sign,
    "speed_loop": FirmwareOptions().speed_status, "noise": _HW.noise,
    "push_force": 0.0, "push_start": 2.0, "push_duration": 0.1,
    "initial_tilt": float(src.FIG43_RELEASE_ANGLE.value), "duration": 5.0,
}

_DPI = 80


def _flag(name: str, value: object) -> bool:
    if not isinstance(value, bool):
        raise ValueError(f"{name} must be True or False, got {value!r}")
    return value


def rerun(state: Mapping[str, Any]) -> TwinRun:
    """Run the twin with ``state`` (keys of :data:`DEFAULT_STATE`; missing keys take its values).

    ``kp``, ``ki``, ``kd``: the stability PID's gains as loaded (the firmware's
    ``setPID`` turns a negative gain into 0); ``microstep``: one of
    :data:`~coursekit.sim.twin.MICROSTEPS`; ``wiring_sign``: +1 or -1;
    ``speed_loop``: the cascade's speed loop on (as printed) or off; ``noise``: the
    IMU's noise; ``push_force`` (N, 0 for no push), ``push_start`` and
    ``push_duration`` (s); ``initial_tilt`` (deg); ``duration`` (s). Raises
    :class:`ValueError` naming the bad entry.
    """
    if not isinstance(state, Mapping):
        raise ValueError(f"state must be a dict, got {type(state).__name__}")
    unknown = sorted(set(state) - set(DEFAULT_STATE))
    if unknown:
        raise ValueError(f"state has unknown keys {unknown}; the keys are {sorted(DEFAULT_STATE)}")
    s = {**DEFAULT_STATE, **state}
    gains = tuple(validators.finite_number(k, s[k]) for k in ("kp", "ki", "kd"))
    microstep = s["microstep"]
    if isinstance(microstep, bool) or microstep not in MICROSTEPS:
        raise ValueError(f"microstep must be one of {MICROSTEPS}, got {microstep!r}")
    wiring = validators.sign("wiring_sign", s["wiring_sign"])
    speed_loop, noise = _flag("speed_loop", s["speed_loop"]), _flag("noise", s["noise"])
    force = validators.finite_number("push_force", s["push_force"])
    start = validators.nonnegative("push_start", validators.finite_number("push_start", s["push_start"]))
    length = validators.positive("push_duration", validators.finite_number("push_duration", s["push_duration"]))
    tilt = validators.finite_number("initial_tilt", s["initial_tilt"])
    duration = validators.positive("duration", validators.finite_number("duration", s["duration"]))
    push = Push(start, length, force) if force != 0 else None
    if push is not None and start + length > duration + 1e-9:
        raise ValueError(f"the push must end within the run: it ends at {start + length:g} s "
                         f"(push_start + push_duration) but the run lasts {duration:g} s")
    scenario = Scenario(duration=duration, initial_tilt=tilt, push=push)
    hardware = Hardware(microstep=int(microstep), wiring_sign=wiring, noise=noise)
    options = FirmwareOptions(stability_gains=gains, speed_status=speed_loop)  # type: ignore[arg-type]
    return run(scenario, hardware, options)


def describe(r: TwinRun) -> str:
    """One line: the verdict of ``r`` and the numbers behind it (the peaks while the motors are driven)."""
    if not isinstance(r, TwinRun):
        raise ValueError(f"r must be a TwinRun, got {type(r).__name__}")
    mu, mu_hw = r.peak_friction, r.hardware.friction
    mu_txt = "a wheel lifts off" if math.isinf(mu) else f"friction {mu:.2f} of the tyres' {mu_hw:g}"
    needs = f"needs {100 * r.torque_ratio:.0f} % of the motors' torque, {mu_txt}"
    tilt = float(max(abs(r.tilt.max()), abs(r.tilt.min())))
    if r.balanced:
        return f"Balanced: upright after {r.t[-1]:.1f} s (largest tilt {tilt:.1f}°) and credible: {needs}."
    limits = r.limits_exceeded()
    over = f"; not credible: exceeds the hardware's {', '.join(limits)} ({needs})" if limits else f"; {needs}"
    if r.upright:
        return f"Upright in the model after {r.t[-1]:.1f} s{over}."
    if not r.balancing.any():
        ending = f"it fell over at t = {r.t[-1]:.2f} s" if r.fell else f"largest tilt {tilt:.1f}°"
        return (f"Never balanced: the estimated tilt never came within {r.options.engage_angle:g}° "
                f"and the motors never ran ({ending}).")
    if r.fell:
        return f"Fell over at t = {r.t[-1]:.2f} s{over}."
    end = "balancing" if r.balancing[-1] else "motors off"
    return (f"Not settled after {r.t[-1]:.1f} s: ends at tilt {r.tilt[-1]:.1f}° against a target of "
            f"{r.target[-1]:.1f}° ({end}){over}.")


def evaluate(state: Mapping[str, Any]) -> tuple[TwinRun | None, str]:
    """``(rerun(state), describe(run))``, or ``(None, message)`` when ``state`` is bad (what the widget shows)."""
    try:
        r = rerun(state)
    except ValueError as exc:
        return None, f"Cannot run the twin: {exc}"
    return r, describe(r)


def _png(r: TwinRun) -> bytes:
    import matplotlib.pyplot as plt

    fig = run_figure(r)
    try:
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=_DPI)
        return buf.getvalue()
    finally:
        plt.close(fig)


NOTE = ("The live twin explorer needs a running Jupyter kernel: open this notebook in\n"
        "JupyterLab (`make lab`). In the book, the figures on this page show the same runs.")


def live_twin_explorer(**initial: Any) -> Any:
    """:func:`twin_explorer` in a live kernel (displayed); otherwise print :data:`NOTE` and return None."""
    if not live_kernel():
        print(NOTE)
        return None
    from IPython.display import display

    box = twin_explorer(**initial)
    display(box)
    return box


def twin_explorer(**initial: Any) -> Any:
    """The live twin explorer as an :class:`ipywidgets.VBox`; ``initial``: start values (keys of :data:`DEFAULT_STATE`).

    Each change reruns the twin (:func:`evaluate`) and replaces the output: the
    figure of the run and its verdict, or the message that says what is wrong.
    """
    import ipywidgets as widgets

    start = {**DEFAULT_STATE, **initial}
    first = evaluate(start)                            # bad start values are refused here, not in a callback
    if first[0] is None:
        raise ValueError(first[1])
    wide = {"description_width": "150px"}
    lay = widgets.Layout(width="360px")

    def slider(key: str, label: str, lo: float, hi: float, step: float, fmt: str = ".3g") -> Any:
        value = float(start[key])
        return widgets.FloatSlider(value=value, min=min(lo, value), max=max(hi, value), step=step,
                                   description=label, continuous_update=False, readout_format=fmt,
                                   style=wide, layout=lay)

    kp, ki, kd = (float(g) for g in _GAINS)
    controls: dict[str, Any] = {
        "kp": slider("kp", "stability Kp", 0.0, 4 * kp, kp / 48),
        "ki": slider("ki", "stability Ki", 0.0, 4 * ki, ki / 20),
        "kd": slider("kd", "stability Kd", 0.0, 4 * kd, kd / 40),
        "microstep": widgets.Dropdown(options=[("full step" if m == 1 else f"1/{m} step", m) for m in MICROSTEPS],
                                      value=start["microstep"], description="micro-steps (A4988)",
                                      style=wide, layout=lay),
        "wiring_sign": widgets.ToggleButtons(options=[("+1", 1), ("-1", -1)], value=start["wiring_sign"],
                                             description="wiring sign", style=wide),
        "speed_loop": widgets.Checkbox(value=start["speed_loop"], description="speed loop (speedStatus) on",
                                       indent=False),
        "noise": widgets.Checkbox(value=start["noise"], description="IMU noise", indent=False),
        "push_force": slider("push_force", "push force (N)", -5.0, 5.0, 0.1),
        "push_start": slider("push_start", "push starts at (s)", 0.0, 10.0, 0.1),
        "push_duration": slider("push_duration", "push lasts (s)", 0.01, 1.0, 0.01),
        "initial_tilt": slider("initial_tilt", "initial tilt (deg)", -10.0, 10.0, 0.1),
        "duration": slider("duration", "duration (s)", 1.0, 20.0, 0.5),
    }
    message = widgets.HTML(layout=widgets.Layout(width="100%"))
    output = widgets.Output(layout=widgets.Layout(width="100%", max_width="760px"))

    def state() -> dict[str, Any]:
        return {k: w.value for k, w in controls.items()}

    def refresh(*_args: Any, done: tuple[TwinRun | None, str] | None = None) -> None:
        try:
            r, text = done or evaluate(state())
            if r is None:
                message.value = f"<span style='color:#b00'><b>{html.escape(text)}</b></span>"
                output.outputs = ({"output_type": "display_data", "metadata": {},
                                   "data": {"text/plain": text}},)
                return
            png = base64.b64encode(_png(r)).decode("ascii")
            message.value = f"<b>{html.escape(verdict(r))}</b>: {html.escape(text)}"
            output.outputs = ({"output_type": "display_data", "metadata": {},
                               "data": {"image/png": png, "text/plain": text}},)
        except Exception as exc:  # never let an exception escape a widget callback
            message.value = (f"<span style='color:#b00'><b>could not update:</b> "
                             f"{html.escape(type(exc).__name__)}: {html.escape(str(exc))}</span>")

    for w in controls.values():
        w.observe(refresh, names="value")
    c = controls
    box = widgets.VBox([
        widgets.HTML("<b>The firmware on the digital twin</b>: change a gain, the micro-step mode, the wiring "
                     "or the experiment; the twin reruns (cintra2021 Apêndice XI's loop, 5 ms per tick)."),
        widgets.HBox([widgets.VBox([c["kp"], c["ki"], c["kd"], c["microstep"], c["wiring_sign"],
                                    widgets.HBox([c["speed_loop"], c["noise"]])]),
                      widgets.VBox([c["push_force"], c["push_start"], c["push_duration"], c["initial_tilt"],
                                    c["duration"]])]),
        message, output])
    refresh(done=first)
    box._coursekit_controls = controls   # for tests: set a control's value without a frontend
    box._coursekit_message = message
    box._coursekit_output = output
    box._coursekit_state = state
    return box
