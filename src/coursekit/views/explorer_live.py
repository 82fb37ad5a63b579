"""The live root-locus explorer for instructors (JupyterLab, ipywidgets).

:func:`root_locus_explorer` builds, for one linear model (a
:class:`~coursekit.plants.LinearModel` of :func:`coursekit.design.explorer.models`),
sliders for the PD zero, the PI zero, the loop gain and the two requirements, and a
matplotlib figure (root locus on the left, closed-loop step response on the right).
Every slider event calls :func:`coursekit.design.explorer.update` (the pure function
the tests call) and moves the figure's existing artists (``set_data`` /
``set_offsets``) on one persistent figure, then redraws it into an
:class:`ipywidgets.Image`. That needs no
interactive matplotlib backend (ipympl is not installed): the figure is drawn by
Agg, so it works the same under ``%matplotlib inline``.

A "sampled at" menu runs the same PID as the discrete controller of cintra2021
Section 5.4 in the zero-order-hold loop (5, 10 or 20 ms; :func:`sampled_view`): its
response is drawn beside the continuous one and the message line says whether the
sampled loop is stable. With the robot's corrected plant at 5 ms that is the firmware's
loop.

When the model's plant offers more than one model to the explorer
(:meth:`coursekit.plants.Plant.explorer_models`), the explorer has a toggle between
them, labelled with their version names: for the robot, cintra2021's published plant
(Eq. (64)) and the course's corrected plant. It keeps the slider values, so toggling
shows what the thesis's controller does on the corrected plant (a "starting design"
button resets the sliders to the model's own design). The propeller offers one model
and gets no toggle.

No exception escapes a callback: any error is shown in the explorer's message
line instead (the widget keeps working).

In the rendered book there is no kernel and a widget would show as a blank box,
so :func:`live_explorer` only builds the widget when a Jupyter server started
the kernel (JupyterLab, Notebook) and otherwise prints a note that the explorer
needs a live kernel, pointing to the static version. Set the environment
variable ``COURSEKIT_LIVE_WIDGETS=1`` (or ``0``) to force either.
"""

from __future__ import annotations

import io
import math
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from coursekit.design import explorer
from coursekit.design.explorer import ExplorerDefaults, ExplorerState, SliderRange
from coursekit.plants import LinearModel

__all__ = [
    "ExplorerFigure",
    "LIVE_ENV",
    "live_explorer",
    "live_kernel",
    "SAMPLE_TIMES",
    "SampledView",
    "root_locus_explorer",
    "sampled_view",
]

LIVE_ENV = "COURSEKIT_LIVE_WIDGETS"
_DPI = 96


#: Programs that execute notebooks without a browser (their kernels get no widget frontend).
BATCH_EXECUTORS = ("nbconvert", "nbclient", "papermill", "pytest", "jupyter-book", "jupyter_book",
                   "jcache", "sphinx")


def _parent_command() -> str:
    """The command line of the process that launched this kernel ("" if unknown)."""
    pid = os.environ.get("JPY_PARENT_PID") or str(os.getppid())
    try:
        with open(f"/proc/{int(pid)}/cmdline", "rb") as fh:
            return fh.read().replace(b"\0", b" ").decode("utf-8", "replace")
    except (OSError, ValueError):
        return ""


def live_kernel() -> bool:
    """Whether widgets can be shown: a Jupyter server (Lab, Notebook) launched this kernel.

    True when ``JPY_SESSION_NAME`` is set (jupyter-server sets it for the kernels it
    starts) and the launching process is not a batch executor (``nbconvert``, which sets
    it too, ``jupyter-book``, ``pytest``/nbval ...). The environment variable
    :data:`LIVE_ENV` (``1``/``0``) overrides the guess.
    """
    forced = os.environ.get(LIVE_ENV)
    if forced is not None:
        return forced.strip().lower() not in ("", "0", "false", "no")
    if not os.environ.get("JPY_SESSION_NAME"):
        return False
    parent = _parent_command()
    return not any(tool in parent for tool in BATCH_EXECUTORS)


NOTE = ("The live explorer needs a running Jupyter kernel: open this notebook in\n"
        "JupyterLab (`make lab`). In the book, use the static explorers on this page:\n"
        "every slider position there was computed by the same function,\n"
        "coursekit.design.explorer.update.")


def live_explorer(model: LinearModel) -> Any:
    """:func:`root_locus_explorer` on ``model`` in a live kernel; otherwise print :data:`NOTE` and return None."""
    if not live_kernel():
        print(NOTE)
        return None
    from IPython.display import display

    box = root_locus_explorer(model)
    display(box)
    return box


# ------------------------------------------------------------------- the figure


@dataclass
class ExplorerFigure:
    """A persistent two-panel matplotlib figure whose artists follow an :class:`ExplorerState`."""

    figure: Figure
    artists: dict[str, Any] = field(default_factory=dict)
    sampled: "SampledView | None" = None
    _background: Any = None          # the figure without its moving artists (for blitting)
    _step_limits: tuple[float, float] | None = None

    @classmethod
    def create(cls, state: ExplorerState, title: str = "") -> "ExplorerFigure":
        fig = Figure(figsize=(10.0, 4.2), dpi=_DPI)
        FigureCanvasAgg(fig)
        ax_l, ax_s = fig.subplots(1, 2, width_ratios=[1.15, 1.0])
        a: dict[str, Any] = {"ax_locus": ax_l, "ax_step": ax_s}
        a["region"] = ax_l.fill([], [], color="tab:green", alpha=0.15, lw=0,
                                label="meets the overshoot and settling requirements")[0]
        a["branches"] = [ax_l.plot([], [], color="tab:blue", lw=1.6,
                                   label="root locus" if i == 0 else None)[0]
                         for i in range(state.locus.shape[1])]
        a["ol_poles"] = ax_l.scatter([], [], marker="x", s=60, color="tab:red", label="open-loop poles")
        a["ol_zeros"] = ax_l.scatter([], [], marker="o", s=50, facecolors="none",
                                     edgecolors="tab:red", label="open-loop zeros")
        a["design"] = ax_l.scatter([], [], marker="*", s=140, color="black", label="design pole")
        a["cl_poles"] = ax_l.scatter([], [], marker="s", s=45, color="tab:orange",
                                     edgecolors="black", zorder=5, label="closed-loop poles at K")
        ax_l.axhline(0.0, color="0.6", lw=0.8)
        ax_l.axvline(0.0, color="0.6", lw=0.8)
        ax_l.set_xlabel("real part (1/s)")
        ax_l.set_ylabel("imaginary part (rad/s)")
        ax_l.set_title("root locus (lugar geométrico das raízes)", fontsize=10)
        ax_l.legend(loc="upper left", fontsize=7, framealpha=0.85)
        a["reference"] = ax_s.axhline(1.0, color="0.5", ls=":", lw=1.0, label="reference")
        a["step"] = ax_s.plot([], [], color="tab:blue", lw=1.6, label="output y(t)")[0]
        a["sampled"] = ax_s.plot([], [], color="tab:orange", lw=1.2, drawstyle="steps-post",
                                 label="sampled loop (ZOH), if chosen")[0]
        ax_s.set_xlabel("time t (s)")
        ax_s.set_ylabel("y / reference")
        ax_s.set_title("closed-loop response to a unit reference step", fontsize=10)
        ax_s.legend(loc="upper right", fontsize=7)
        a["suptitle"] = fig.suptitle(title, fontsize=10)
        fig.subplots_adjust(left=0.07, right=0.985, bottom=0.12, top=0.86, wspace=0.22)
        for name in _DYNAMIC:
            for artist in _as_list(a[name]):
                artist.set_animated(True)  # drawn by blitting, not by canvas.draw()
        out = cls(fig, a)
        out.set_limits(state)
        out.show(state)
        return out

    def _set_limits(self, state: ExplorerState) -> None:
        """Axis limits from the open-loop poles and zeros and the design pole (kept while sliding)."""
        pts = np.concatenate([state.open_loop_poles, state.open_loop_zeros,
                              [state.design_pole, state.design_pole.conjugate()]])
        pts = pts[np.isfinite(pts)]
        lo = float(min(pts.real.min(), 2.0 * state.design_pole.real))
        hi = float(max(pts.real.max(), 0.0))
        span = max(hi - lo, 1.0)
        xl = (lo - 0.25 * span, hi + 0.25 * span)
        ym = float(max(np.abs(pts.imag).max(), 1.6 * abs(state.design_pole.imag), 0.3 * span))
        ax = self.artists["ax_locus"]
        ax.set_xlim(*xl)
        ax.set_ylim(-1.15 * ym, 1.15 * ym)
        self.artists["ax_step"].set_xlim(0.0, float(state.t[-1]))

    def show(self, state: ExplorerState, title: str | None = None) -> None:
        """Move every artist to ``state`` (no new artists)."""
        a = self.artists
        ax = a["ax_locus"]
        xl = ax.get_xlim()
        slope = math.tan(math.acos(min(max(state.zeta_min, 0.0), 1.0)))
        x0, x1 = state.sigma_max, min(xl[0] - 10.0, state.sigma_max)
        a["region"].set_xy(np.array([[x0, -slope * abs(x0)], [x1, -slope * abs(x1)],
                                     [x1, slope * abs(x1)], [x0, slope * abs(x0)]]))
        locus = state.locus
        for i, line in enumerate(a["branches"]):
            if i < locus.shape[1]:
                b = np.where(np.isfinite(locus[:, i]), locus[:, i], np.nan)
                line.set_data(b.real, b.imag)
            else:
                line.set_data([], [])
        a["ol_poles"].set_offsets(_xy(state.open_loop_poles))
        a["ol_zeros"].set_offsets(_xy(state.open_loop_zeros))
        a["design"].set_offsets(_xy([state.design_pole, state.design_pole.conjugate()]))
        a["cl_poles"].set_offsets(_xy(state.closed_loop_poles))
        a["step"].set_data(state.t, state.y)
        sv = getattr(self, "sampled", None)
        a["sampled"].set_data(sv.t, sv.y) if sv is not None else a["sampled"].set_data([], [])
        ax_s = a["ax_step"]
        ax_s.set_xlim(0.0, float(state.t[-1]))
        y = state.y[np.isfinite(state.y)]
        if y.size and state.io_stable:
            lo, hi = min(float(y.min()), 0.0), max(float(y.max()), 1.0)
        elif y.size:
            lo, hi = max(float(y.min()), -5.0), min(float(y.max()), 5.0)
            lo, hi = min(lo, 0.0), max(hi, 1.0)
        else:
            lo, hi = 0.0, 1.0
        pad = 0.08 * (hi - lo)
        want = (lo - pad, hi + pad)
        have = self._step_limits
        # keep the step axis still while the response fits it and fills a fair part of it
        if have is None or want[0] < have[0] or want[1] > have[1] or \
                (want[1] - want[0]) < 0.35 * (have[1] - have[0]):
            ax_s.set_ylim(*want)
            self._step_limits = want
            self._background = None
        if title is not None and title != a["suptitle"].get_text():
            a["suptitle"].set_text(title)
            self._background = None

    def set_limits(self, state: ExplorerState) -> None:
        """Axis limits for ``state`` (the locus axes are then kept while sliding)."""
        self._set_limits(state)
        self._step_limits = None
        self._background = None

    def render(self) -> np.ndarray:
        """Draw: the static background once (after any limit change), the moving artists each time."""
        canvas = self.figure.canvas
        if self._background is None:
            canvas.draw()
            self._background = canvas.copy_from_bbox(self.figure.bbox)
        else:
            canvas.restore_region(self._background)
        for name in _DYNAMIC:
            for artist in _as_list(self.artists[name]):
                artist.axes.draw_artist(artist)
        return np.asarray(canvas.buffer_rgba())

    def png(self) -> bytes:
        """The figure as PNG bytes (fast: blitting, and light compression)."""
        from PIL import Image

        rgba = self.render()
        buf = io.BytesIO()
        Image.fromarray(rgba[..., :3]).save(buf, format="png", compress_level=1)
        return buf.getvalue()


_DYNAMIC = ("region", "branches", "ol_poles", "ol_zeros", "design", "cl_poles", "step", "sampled")

#: The sample times the live explorer offers (s); ``None`` is the continuous loop only.
SAMPLE_TIMES: tuple[tuple[str, float | None], ...] = (
    ("continuous only", None), ("5 ms", 0.005), ("10 ms", 0.010), ("20 ms", 0.020))


@dataclass(frozen=True)
class SampledView:
    """The explorer's PID in the zero-order-hold loop at ``sample_time`` (the firmware's loop at 5 ms)."""

    sample_time: float
    t: np.ndarray
    y: np.ndarray
    radius: float

    @property
    def stable(self) -> bool:
        return self.radius < 1.0


def sampled_view(model: LinearModel, state: ExplorerState, sample_time: float) -> SampledView:
    """The discrete PID of cintra2021 Section 5.4 with ``state``'s gains on ``model`` sampled at ``sample_time``."""
    from coursekit.sim.loops import sampled_data_loop
    from coursekit.sim.poles import loop_poles

    res = sampled_data_loop(model.tf, state.pid_gains, sample_time, float(state.t[-1]))
    radius = float(np.ravel(loop_poles(model.tf, state.pid_gains, sample_time).radius)[0])
    y = np.asarray(res.y, dtype=float)
    return SampledView(float(sample_time), np.asarray(res.t, dtype=float), np.clip(y, -1e6, 1e6), radius)


def _as_list(x: Any) -> list[Any]:
    return list(x) if isinstance(x, list) else [x]


def _xy(points: Any) -> np.ndarray:
    p = np.asarray(list(points), dtype=complex).ravel()
    p = p[np.isfinite(p)]
    return np.column_stack([p.real, p.imag]) if p.size else np.empty((0, 2))


def describe(state: ExplorerState) -> str:
    """The numbers of one slider position, in the problem's words (HTML for the message line)."""
    def f(x: float, unit: str = "") -> str:
        return explorer.format_number(x, unit, digits=4, never="never (within the plot)")
    kp, ki, kd = state.pid_gains
    lines = [
        f"<b>PID</b> Kp = {kp:.4g}, Ki = {ki:.4g}, Kd = {kd:.4g}; design pole "
        f"{state.design_pole.real:.4g} ± j{abs(state.design_pole.imag):.4g}; angle deficiency "
        f"there {f(state.angle_deficiency_deg, '°')} "
        f"({'positive' if state.rules_sign < 0 else 'negative'}-feedback rules)",
        "<b>closed loop</b> " + ("stable" if state.stable else
                                  "stable from reference to output, but a hidden pole is not"
                                  if state.io_stable else "UNSTABLE")
        + f"; poles {', '.join(explorer.format_complex(p) for p in state.closed_loop_poles)}",
        f"<b>step</b> overshoot {f(state.overshoot_pct_measured, ' %')}, settling (2 %) "
        f"{f(state.settling_time_measured, ' s')}, steady-state error "
        f"{f(state.steady_state_error)}, final value T(0) = {f(state.final_value)}",
    ]
    lines += [f"<i>{flag}</i>" for flag in state.flags]
    return "<br>".join(lines)


# ------------------------------------------------------------------- the widget


def _slider(widgets: Any, rng: SliderRange, continuous: bool) -> Any:
    return widgets.FloatSlider(
        value=rng.value, min=rng.min, max=rng.max, step=rng.step, description="",
        continuous_update=continuous, readout_format=".4g",
        layout=widgets.Layout(width="420px"))


def root_locus_explorer(model: LinearModel, *, continuous: bool = False,
                        update: Callable[..., ExplorerState] = explorer.update) -> Any:
    """The live explorer on ``model`` as an :class:`ipywidgets.VBox` (display it in JupyterLab).

    ``model``: one of :func:`coursekit.design.explorer.models`. If its plant offers
    other explorer models, a toggle switches between them (the robot: published and
    corrected); otherwise there is none (the propeller). ``continuous=True`` updates
    while a slider is dragged (default: on release). ``update`` is the pure function
    called on every event with the current model first (tests may pass a spy).
    """
    import ipywidgets as widgets

    d0: ExplorerDefaults = explorer.default_ranges(model)
    current = {"model": model}
    sliders = {
        "pd_zero": _slider(widgets, d0.pd_zero, continuous),
        "pi_zero": _slider(widgets, d0.pi_zero, continuous),
        "gain": _slider(widgets, d0.gain, continuous),
        "overshoot_pct": _slider(widgets, d0.overshoot_pct, continuous),
        "settling_time": _slider(widgets, d0.settling_time, continuous),
    }
    labels = {k: getattr(d0, k).label for k in sliders}
    message = widgets.HTML(layout=widgets.Layout(width="100%"))
    sample = widgets.Dropdown(options=list(SAMPLE_TIMES), value=None, description="sampled at:",
                              tooltip="run the same PID in the zero-order-hold loop at this sample time")
    image = widgets.Image(format="png", layout=widgets.Layout(width="100%", max_width="960px"))

    def kwargs() -> dict[str, float]:
        d = explorer.default_ranges(current["model"])
        return {**{k: float(s.value) for k, s in sliders.items()}, "t_final": d.t_final}

    def title() -> str:
        return f"{current['model'].label}: C(s) = K (s + z_PD)(s + z_PI)/s, unity negative feedback"

    state = update(model, **kwargs())
    fig = ExplorerFigure.create(state, title())
    image.value = fig.png()
    message.value = describe(state)

    def refresh(*_args: Any, relimit: bool = False) -> None:
        try:
            st = update(current["model"], **kwargs())
            T = sample.value
            fig.sampled = sampled_view(current["model"], st, T) if T is not None else None
            if relimit:
                fig.set_limits(st)
            fig.show(st, title())
            image.value = fig.png()
            text = describe(st)
            if fig.sampled is not None:
                sv = fig.sampled
                text += (f"<br><b>sampled at {1e3 * sv.sample_time:g} ms</b> (zero-order hold, the discrete PID "
                         f"of Section 5.4): largest |z| = {sv.radius:.4f}, "
                         + ("stable" if sv.stable else "<b>UNSTABLE</b>"))
            message.value = text
        except Exception as exc:  # never let an exception escape a widget callback
            message.value = (f"<span style='color:#b00'><b>could not update:</b> "
                             f"{type(exc).__name__}: {exc}</span>")

    suspended = {"on": False}

    def on_slider(_change: Any) -> None:
        if not suspended["on"]:
            refresh()

    for s in sliders.values():
        s.observe(on_slider, names="value")
    sample.observe(on_slider, names="value")

    def reset(*_args: Any) -> None:
        try:
            d = explorer.default_ranges(current["model"])
            suspended["on"] = True
            try:
                for k, s in sliders.items():
                    rng = getattr(d, k)
                    s.min, s.max = min(rng.min, s.min), max(rng.max, s.max)
                    s.value = rng.value
                    s.min, s.max, s.step = rng.min, rng.max, rng.step
            finally:
                suspended["on"] = False
            refresh(relimit=True)
        except Exception as exc:  # never let an exception escape a widget callback
            message.value = f"<span style='color:#b00'>{type(exc).__name__}: {exc}</span>"

    reset_button = widgets.Button(description="starting design", tooltip=(
        "set the sliders to this plant's starting design: " + d0.source))
    reset_button.on_click(reset)
    rows = [widgets.HBox([widgets.Label(labels[k], layout=widgets.Layout(width="260px")), s])
            for k, s in sliders.items()]
    controls: list[Any] = []
    siblings = model.plant.explorer_models()
    if len(siblings) > 1:
        toggle = widgets.ToggleButtons(
            options=[(m.version, m) for m in siblings], value=model,
            tooltips=[m.label for m in siblings], description="plant version:",
            tooltip=f"which linear model of the {model.plant.title}")

        def switch(change: Any) -> None:
            try:
                current["model"] = change["new"]
                reset_button.tooltip = ("set the sliders to this plant's starting design: "
                                        + explorer.default_ranges(current["model"]).source)
                refresh(relimit=True)
            except Exception as exc:
                message.value = f"<span style='color:#b00'>{type(exc).__name__}: {exc}</span>"

        toggle.observe(switch, names="value")
        controls.append(toggle)
    controls.append(reset_button)
    box = widgets.VBox([
        widgets.HTML(f"<b>Root-locus PID design</b>: move the zeros and the gain of "
                     f"C(s) = K (s + z_PD)(s + z_PI)/s ({d0.source})."),
        widgets.HBox(controls), *rows, widgets.HBox([sample]), image, message])
    box._coursekit_refresh = refresh  # for tests: one slider event without a frontend
    box._coursekit_sliders = sliders
    box._coursekit_sample = sample
    box._coursekit_message = message
    box._coursekit_figure = fig
    box._coursekit_model = lambda: current["model"]
    return box
