"""Static root-locus explorers for the rendered book: plotly figures with precomputed slider steps.

The book has no kernel, so a slider cannot call Python. Instead every slider
position is computed here, once, with :func:`coursekit.design.explorer.update` (the
same pure function the live widget calls), and stored in the figure as a plotly
*frame*; moving the slider shows that frame. Nothing is computed in the browser.

One figure shows one linear model (a :class:`~coursekit.plants.LinearModel` of
:func:`coursekit.design.explorer.models`) and varies one parameter (``vary``: the PD
zero, the PI zero or the loop gain) with the others held at fixed values (by
default the model's starting values, :func:`coursekit.design.explorer.default_ranges`).
Each figure has two panels: the root
locus with the open-loop poles and zeros, the design pole, the region that meets
the overshoot and settling-time requirements and the closed-loop poles at the
current gain; and the closed-loop step response. The numbers of the current
position (overshoot, settling time, steady-state error, angle deficiency) are in
the figure's title, which each frame updates.

For the book, :func:`static_explorer_html` returns the figure as
:class:`IPython.display.HTML` written with ``include_plotlyjs=False``: myst-nb
renders it as ``text/html`` (the plotly mime type would not be rendered and trips
``-W``), and plotly.js itself is loaded once per page by
:mod:`coursekit.sphinx_offline` from the site's ``_static/plotly/``. The HTML
names no external URL and uses a fixed ``div_id``, so it is the same on every
run (nbval compares it).

**Precision.** Numbers are rounded to :data:`SIGNIFICANT_DIGITS` significant
digits and stored as 32-bit floats (base64 typed arrays, about 5.3 characters
per number): small pages, and output that does not change with the last bits of
a BLAS. The stored values equal :func:`coursekit.design.explorer.update`'s to a relative
``5e-6`` (half a unit in the sixth digit); :func:`decode_array` reads them back (the tests compare every frame).
Infinite or undefined values, and values beyond the float32 range (a diverging
response), are stored as NaN (a gap in a line).
"""

from __future__ import annotations

import base64
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
import plotly.graph_objects as go
import plotly.io as pio
from plotly.subplots import make_subplots

from coursekit.design.explorer import ExplorerState, default_ranges, format_number, update
from coursekit.numerics import siso_polynomials
from coursekit.plants import LinearModel

__all__ = [
    "SIGNIFICANT_DIGITS",
    "STATIC_N_GAINS",
    "STATIC_N_SAMPLES",
    "VARIABLES",
    "StaticExplorer",
    "decode_array",
    "default_values",
    "explorer_states",
    "quantize",
    "static_explorer",
    "static_explorer_figure",
    "static_explorer_html",
    "trace_data",
    "typed_array",
]

SIGNIFICANT_DIGITS = 6
#: Locus gains and response samples per frame (fewer than the live widget: page size).
STATIC_N_GAINS = 120
STATIC_N_SAMPLES = 201

#: What a static explorer can vary: argument of update -> (label, unit).
VARIABLES: dict[str, tuple[str, str]] = {
    "pd_zero": ("PD zero z_PD", ""),
    "pi_zero": ("PI zero z_PI", ""),
    "gain": ("loop gain K", ""),
}

#: Trace order (fixed for every figure): name -> index.
TRACES = ("region", "locus", "open-loop poles", "open-loop zeros", "design pole",
          "closed-loop poles", "reference", "step response")
_IDX = {name: i for i, name in enumerate(TRACES)}
#: Traces a frame must replace, by the varied parameter.
_VARYING = {
    "pd_zero": ("locus", "open-loop zeros", "closed-loop poles", "step response"),
    "pi_zero": ("locus", "open-loop zeros", "closed-loop poles", "step response"),
    "gain": ("closed-loop poles", "step response"),
}


# ------------------------------------------------------------------- numbers


def quantize(values: object) -> np.ndarray:
    """Round to :data:`SIGNIFICANT_DIGITS` significant digits, as float32; non-finite -> NaN."""
    a = np.asarray(values, dtype=float)
    out = np.full(a.shape, np.nan)
    finite = np.isfinite(a)
    if np.any(finite):
        v = a[finite]
        with np.errstate(divide="ignore"):
            mag = np.where(v == 0.0, 0.0, np.floor(np.log10(np.abs(v))))
        scale = 10.0 ** (SIGNIFICANT_DIGITS - 1 - mag)
        out[finite] = np.round(v * scale) / scale
    with np.errstate(over="ignore"):
        q = out.astype(np.float32)
    return np.where(np.isfinite(q), q, np.float32(np.nan)).astype(np.float32)


def decode_array(value: object) -> np.ndarray:
    """A trace array as stored in plotly JSON (a list, or ``{"dtype", "bdata"}``) -> numpy."""
    if isinstance(value, Mapping) and "bdata" in value:
        dtype = np.dtype(str(value["dtype"]))
        arr = np.frombuffer(base64.b64decode(str(value["bdata"])), dtype=dtype)
        if "shape" in value:
            shape = tuple(int(n) for n in str(value["shape"]).split(","))
            arr = arr.reshape(shape)
        return arr.astype(float)
    return np.asarray([math.nan if v is None else v for v in value], dtype=float)  # type: ignore[union-attr]


def _points(z: Iterable[complex]) -> tuple[np.ndarray, np.ndarray]:
    arr = np.asarray(list(z), dtype=complex).ravel()
    return quantize(arr.real), quantize(arr.imag)


def _branches(locus: np.ndarray) -> np.ndarray:
    """All branches in one complex array, NaN between branches (one line trace)."""
    n, order = locus.shape
    out = np.full((order, n + 1), np.nan + 1j * np.nan, dtype=complex)
    out[:, :n] = locus.T
    out = out.ravel()
    return np.where(np.isfinite(out), out, np.nan + 1j * np.nan)


def trace_data(state: ExplorerState) -> dict[str, dict[str, np.ndarray]]:
    """``{trace name: {"x": ..., "y": ...}}`` for one state, quantized as stored in the figure."""
    locus = _branches(state.locus)
    poles = state.open_loop_poles
    zeros = state.open_loop_zeros
    d = state.design_pole
    return {
        "locus": {"x": quantize(locus.real), "y": quantize(locus.imag)},
        "open-loop poles": dict(zip("xy", _points(poles))),
        "open-loop zeros": dict(zip("xy", _points(zeros))),
        "design pole": dict(zip("xy", _points([d, d.conjugate()]))),
        "closed-loop poles": dict(zip("xy", _points(state.closed_loop_poles))),
        "step response": {"x": quantize(state.t), "y": quantize(state.y)},
    }


def _region_polygon(zeta_min: float, sigma_max: float, x_min: float) -> tuple[list[float], list[float]]:
    """Closed polygon of the requirement region, from ``sigma_max`` left to ``x_min``."""
    slope = math.tan(math.acos(min(max(zeta_min, 0.0), 1.0)))  # |Im| <= slope * |Re|
    x0, x1 = sigma_max, min(x_min, sigma_max - 1e-9)
    xs = [x0, x1, x1, x0, x0]
    ys = [-slope * x0, -slope * x1, slope * x1, slope * x0, -slope * x0]
    return [float(v) for v in quantize(xs)], [float(v) for v in quantize(ys)]


def _fmt(x: float, unit: str = "") -> str:
    return format_number(x, unit, never="not within the plot")


def state_title(state: ExplorerState, label: str, value: float) -> str:
    """The figure title for one frame: the position and its numbers, in the problem's words."""
    if state.io_stable:
        verdict = "stable" if state.stable else "stable from reference to output; a hidden pole is not"
        numbers = (f"overshoot {_fmt(state.overshoot_pct_measured, ' %')}, "
                   f"settling (2 %) {_fmt(state.settling_time_measured, ' s')}, "
                   f"steady-state error {_fmt(state.steady_state_error)}")
    else:
        verdict = "UNSTABLE closed loop"
        numbers = "no overshoot, settling time or final value"
    region = "closed-loop poles in the required region" if state.poles_in_region \
        else "closed-loop poles outside the required region"
    return (f"<b>{label} = {value:.4g}</b>, K = {state.gain:.4g}: {verdict}<br>"
            f"{numbers}<br>{region}; angle deficiency at the design pole "
            f"{_fmt(state.angle_deficiency_deg, '°')}")


# ------------------------------------------------------------------- the figure


def default_values(model: LinearModel) -> dict[str, float]:
    """The fixed values of a static explorer on ``model``: the explorer's starting values."""
    return default_ranges(model).values()


def explorer_states(model: LinearModel, vary: str, values: Sequence[float],
                    fixed: Mapping[str, float] | None = None) -> list[ExplorerState]:
    """:func:`coursekit.design.explorer.update` on ``model`` at every slider value (the frames' source)."""
    kwargs = {**default_values(model), **(fixed or {})}
    if vary not in VARIABLES:
        raise ValueError(f"vary must be one of {tuple(VARIABLES)}, got {vary!r}")
    states = []
    for v in values:
        kw = {**kwargs, vary: float(v)}
        states.append(update(model, n_gains=STATIC_N_GAINS, n_samples=STATIC_N_SAMPLES, **kw))
    return states


@dataclass(frozen=True)
class StaticExplorer:
    """A static explorer: its figure and what each slider step was computed from."""

    model: LinearModel
    vary: str
    values: tuple[float, ...]
    fixed: dict[str, float]     # every other argument of update
    active: int                 # the step shown first
    figure: dict[str, Any]      # plotly figure JSON (data, layout, frames)
    div_id: str

    def update_kwargs(self, i: int) -> dict[str, float]:
        """The arguments of :func:`coursekit.design.explorer.update` (after the model) behind step ``i``."""
        return {**self.fixed, self.vary: self.values[i],
                "n_gains": STATIC_N_GAINS, "n_samples": STATIC_N_SAMPLES}  # type: ignore[dict-item]

    def as_figure(self) -> go.Figure:
        """The figure as a (validated) :class:`plotly.graph_objects.Figure`."""
        return go.Figure(self.figure)

    def to_html(self) -> str:
        """A ``<div>`` and ``<script>``; plotly.js must already be on the page."""
        return pio.to_html(
            self.figure, validate=False, full_html=False, include_plotlyjs=False,
            include_mathjax=False, div_id=self.div_id, auto_play=False,
            default_width="100%", default_height="620px",
            config={"displaylogo": False, "responsive": True,
                    "modeBarButtonsToRemove": ["toImage", "select2d", "lasso2d"]})


def _default_slider_values(model: LinearModel, vary: str) -> np.ndarray:
    start = default_values(model)[vary]
    num, den = siso_polynomials(model.tf)
    poles = np.roots(den)
    real_poles = [float(-p.real) for p in poles if abs(p.imag) < 1e-12]
    if vary == "pd_zero":
        # from a zero in the right half-plane to well left of the design pole, the plant's
        # stable pole (a cancellation) and the origin included
        lo, hi = (-4.0, 16.0) if abs(start) < 8 else (start - 10.0, start + 10.0)
        grid = np.arange(lo, hi + 1e-9, 0.5)
        extra = [start, 0.0, *[z for z in real_poles if lo <= z <= hi]]
    elif vary == "pi_zero":
        grid = np.concatenate([np.arange(-1.0, 0.0, 0.25), np.arange(0.0, 3.01, 0.25)])
        extra = [start, 0.0, 0.05, 0.1, 0.2]
    else:
        k0 = abs(start) if start else 1.0
        grid = k0 * np.concatenate([np.arange(0.0, 1.0, 0.1), np.arange(1.0, 3.01, 0.25)])
        extra = [start]
        # where the characteristic polynomial loses its leading coefficient
        if num.size == den.size:
            extra.append(float(-den[0] / num[0]))
    values = np.unique(np.round(np.concatenate([grid, extra]), 4))
    return values


def static_explorer(model: LinearModel, vary: str = "pd_zero",
                    values: Sequence[float] | None = None,
                    fixed: Mapping[str, float] | None = None,
                    div_id: str | None = None) -> StaticExplorer:
    """Build the static explorer on ``model`` varying ``vary`` over ``values``.

    ``model``: one of :func:`coursekit.design.explorer.models` (a
    :class:`~coursekit.plants.LinearModel` with an explorer preset). ``fixed``
    overrides the other arguments of :func:`coursekit.design.explorer.update`
    (default: the model's starting values). ``values`` default to a grid that
    includes the starting value and the degenerate positions. The default
    ``div_id`` is made from the model's label and ``vary``.
    """
    fixed_all = {**default_values(model), **(fixed or {})}
    if vary not in VARIABLES:
        raise ValueError(f"vary must be one of {tuple(VARIABLES)}, got {vary!r}")
    start = fixed_all[vary]
    vals = np.asarray(_default_slider_values(model, vary) if values is None else values,
                      dtype=float)
    if vals.ndim != 1 or vals.size < 2:
        raise ValueError("values must be a sequence of at least two numbers")
    if not np.all(np.isfinite(vals)):
        raise ValueError("values must be finite")
    states = explorer_states(model, vary, vals, fixed_all)
    active = int(np.argmin(np.abs(vals - start)))
    label, _unit = VARIABLES[vary]
    slug = "".join(c if c.isalnum() else "-" for c in model.label.lower()).strip("-")
    div_id = div_id or f"explorer-{slug}-{vary}".replace("--", "-")
    fig = _figure(vary, label, vals, states, active)
    fixed_out = {k: float(v) for k, v in fixed_all.items() if k != vary}
    return StaticExplorer(model, vary, tuple(float(v) for v in vals), fixed_out, active,
                          fig, div_id)


def _axis_ranges(states: Sequence[ExplorerState]) -> tuple[list[float], list[float], list[float]]:
    """Fixed axis ranges for all frames: the locus from the open-loop poles and zeros and the
    design pole (closed-loop poles far away are off the plot), the response from the stable frames."""
    pts: list[complex] = []
    for s in states:
        pts.extend(s.open_loop_poles)
        pts.extend(s.open_loop_zeros)
        pts.append(s.design_pole)
    p = np.asarray(pts, dtype=complex)
    p = p[np.isfinite(p)]
    d = states[0].design_pole
    re_lo = float(min(p.real.min(), 2.0 * d.real))
    re_hi = float(max(p.real.max(), 0.0))
    span = max(re_hi - re_lo, 1.0)
    x = [math.floor(re_lo - 0.2 * span), math.ceil(re_hi + 0.2 * span)]
    im = float(max(np.abs(p.imag).max(), 1.6 * abs(d.imag), 0.3 * (x[1] - x[0])))
    y = [-math.ceil(1.15 * im), math.ceil(1.15 * im)]
    finite = [s.y[np.isfinite(s.y)] for s in states if s.io_stable]
    finite = [f for f in finite if f.size]
    if finite:
        lo = min(float(f.min()) for f in finite)
        hi = max(float(f.max()) for f in finite)
    else:
        lo, hi = 0.0, 1.0
    lo, hi = min(lo, 0.0), max(hi, 1.0)
    pad = 0.08 * (hi - lo)
    yr = [max(lo - pad, -5.0), min(hi + pad, 5.0)]
    return [float(v) for v in x], [float(v) for v in y], yr


def typed_array(values: object) -> dict[str, str]:
    """A plotly.js typed-array spec ``{"dtype": "f4", "bdata": base64}`` of quantized values."""
    q = np.ascontiguousarray(quantize(values))
    return {"dtype": "f4", "bdata": base64.b64encode(q.tobytes()).decode("ascii")}


def _xy(d: Mapping[str, np.ndarray]) -> dict[str, Any]:
    return {"x": typed_array(d["x"]), "y": typed_array(d["y"])}


@lru_cache(maxsize=1)
def _subplot_layout() -> dict[str, Any]:
    """Axis domains and panel titles of the two-panel layout (from plotly's make_subplots)."""
    fig = make_subplots(
        rows=1, cols=2, column_widths=[0.56, 0.44], horizontal_spacing=0.09,
        subplot_titles=("root locus (lugar geométrico das raízes)",
                        "response to a unit reference step"))
    layout = fig.to_plotly_json()["layout"]
    return {k: layout[k] for k in ("xaxis", "yaxis", "xaxis2", "yaxis2", "annotations")}


def _figure(vary: str, label: str, values: np.ndarray,
            states: Sequence[ExplorerState], active: int) -> dict[str, Any]:
    """The figure as a plotly JSON dict (built without plotly's slow validation)."""
    first = states[active]
    xr, yr, sr = _axis_ranges(states)
    data = trace_data(first)
    rx, ry = _region_polygon(first.zeta_min, first.sigma_max, xr[0] - 10.0)
    t_final = float(first.t[-1])
    locus_axes = {"xaxis": "x", "yaxis": "y"}
    step_axes = {"xaxis": "x2", "yaxis": "y2"}
    traces: list[dict[str, Any]] = [
        {"type": "scatter", **locus_axes, "x": rx, "y": ry, "fill": "toself", "mode": "lines",
         "name": f"meets OS ≤ {first.overshoot_pct:g} % and Ts ≤ {first.settling_time:g} s",
         "line": {"width": 0}, "fillcolor": "rgba(44,160,44,0.16)", "hoverinfo": "skip"},
        {"type": "scatter", **locus_axes, **_xy(data["locus"]), "name": "root locus",
         "mode": "lines", "line": {"color": "#1f77b4", "width": 2}, "connectgaps": False,
         "hovertemplate": "s = %{x:.3g} %{y:+.3g}j<extra>locus</extra>"},
        {"type": "scatter", **locus_axes, **_xy(data["open-loop poles"]),
         "name": "open-loop poles", "mode": "markers",
         "marker": {"symbol": "x-thin", "size": 11, "line": {"width": 2, "color": "#d62728"}},
         "hovertemplate": "pole %{x:.4g} %{y:+.4g}j<extra></extra>"},
        {"type": "scatter", **locus_axes, **_xy(data["open-loop zeros"]),
         "name": "open-loop zeros", "mode": "markers",
         "marker": {"symbol": "circle-open", "size": 10,
                    "line": {"width": 2, "color": "#d62728"}},
         "hovertemplate": "zero %{x:.4g} %{y:+.4g}j<extra></extra>"},
        {"type": "scatter", **locus_axes, **_xy(data["design pole"]), "name": "design pole",
         "mode": "markers", "marker": {"symbol": "star", "size": 13, "color": "black"},
         "hovertemplate": "design pole %{x:.4g} %{y:+.4g}j<extra></extra>"},
        {"type": "scatter", **locus_axes, **_xy(data["closed-loop poles"]),
         "name": "closed-loop poles at K", "mode": "markers",
         "marker": {"symbol": "square", "size": 9, "color": "#ff7f0e",
                    "line": {"width": 1, "color": "black"}},
         "hovertemplate": "closed-loop pole %{x:.4g} %{y:+.4g}j<extra></extra>"},
        {"type": "scatter", **step_axes, "x": [0.0, t_final], "y": [1.0, 1.0],
         "name": "reference", "mode": "lines",
         "line": {"color": "gray", "dash": "dot", "width": 1}, "hoverinfo": "skip"},
        {"type": "scatter", **step_axes, **_xy(data["step response"]), "name": "output y(t)",
         "mode": "lines", "line": {"color": "#1f77b4", "width": 2},
         "hovertemplate": "t = %{x:.3g} s, y = %{y:.4g}<extra></extra>"},
    ]
    assert [t["name"] for t in traces][1:6] == ["root locus", "open-loop poles",
                                                "open-loop zeros", "design pole",
                                                "closed-loop poles at K"]
    varying = _VARYING[vary]
    frames, steps = [], []
    for v, s in zip(values, states):
        d = trace_data(s)
        name = f"{vary}={float(v):.6g}"
        frames.append({
            "name": name,
            "data": [{"type": "scatter", **_xy(d[t])} for t in varying],
            "traces": [_IDX[t] for t in varying],
            "layout": {"title": {"text": state_title(s, label, float(v))}},
        })
        steps.append({"label": f"{float(v):.4g}", "method": "animate",
                      "args": [[name], {"mode": "immediate",
                                        "frame": {"duration": 0, "redraw": True},
                                        "transition": {"duration": 0}}]})
    axis = {"gridcolor": "#eee", "showline": True, "linecolor": "#444", "zeroline": True,
            "zerolinecolor": "#999", "ticks": "outside"}
    sub = _subplot_layout()
    layout = {
        "template": {}, "height": 620, "margin": {"l": 60, "r": 15, "t": 110, "b": 150},
        "font": {"size": 12}, "paper_bgcolor": "white", "plot_bgcolor": "white",
        "title": {"text": state_title(first, label, float(values[active])),
                  "font": {"size": 12}, "x": 0.01, "xanchor": "left", "y": 0.985,
                  "yanchor": "top"},
        "legend": {"orientation": "h", "x": 0.0, "y": -0.5, "yanchor": "top",
                   "font": {"size": 11}},
        # tick labels of every step would overlap: hidden (transparent); the current value
        # is shown above the slider
        "sliders": [{"active": active, "steps": steps, "x": 0.0, "len": 1.0, "y": -0.17,
                     "yanchor": "top", "pad": {"t": 0, "b": 0}, "ticklen": 4,
                     "currentvalue": {"prefix": f"{label} = ", "font": {"size": 12, "color": "#222"},
                                      "xanchor": "left"},
                     "font": {"size": 9, "color": "rgba(0,0,0,0)"}}],
        "annotations": sub["annotations"],
        "xaxis": {**sub["xaxis"], **axis, "title": {"text": "real part (1/s)"}, "range": xr},
        "yaxis": {**sub["yaxis"], **axis, "title": {"text": "imaginary part (rad/s)"},
                  "range": yr},
        "xaxis2": {**sub["xaxis2"], **axis, "title": {"text": "time t (s)"},
                   "range": [0.0, t_final]},
        "yaxis2": {**sub["yaxis2"], **axis, "title": {"text": "y / reference"}, "range": sr},
    }
    return {"data": traces, "layout": layout, "frames": frames}


def static_explorer_figure(model: LinearModel, vary: str = "pd_zero",
                           values: Sequence[float] | None = None,
                           fixed: Mapping[str, float] | None = None) -> go.Figure:
    """Just the plotly figure of :func:`static_explorer`, validated."""
    return static_explorer(model, vary, values, fixed).as_figure()


def static_explorer_html(model: LinearModel, vary: str = "pd_zero",
                         values: Sequence[float] | None = None,
                         fixed: Mapping[str, float] | None = None,
                         div_id: str | None = None) -> Any:
    """The static explorer as :class:`IPython.display.HTML` (plotly.js not included)."""
    from IPython.display import HTML

    return HTML(static_explorer(model, vary, values, fixed, div_id).to_html())
