"""A side view of the digital twin's robot, animated in the page: inline SVG and a small script.

:func:`animation_html` turns a :class:`~coursekit.sim.twin.TwinRun` into one
self-contained HTML snippet: an ``<svg>`` drawing of the robot to scale (the
chassis a ``L`` x ``H`` rectangle centred on its centre of mass ``l`` above the
axle, the wheel of radius ``R`` with spokes, from
:func:`coursekit.sim.twin.corrected_params`), a floor with tick marks, a caption
with the time and the tilt, a play/pause button, a time slider and an inline
script that plays the run in real time (``requestAnimationFrame``). It loads
nothing: no external file, no CDN, so it works offline in the built book and in
JupyterLab (``IPython.display.HTML``, or :func:`animation`).

What moves: the chassis turns by the true tilt (positive: the top leans towards
+x, to the right); the axle moves along the floor by the run's ``position``; the
wheel turns by its angle to the ground, ``position / R`` (it rolls without slip).
When the run covers more floor than fits the view, the view follows the robot.

**How long it plays** follows the motion (:func:`play_times`): the animation plays in real time
while the robot moves and runs :data:`FAST` times faster through the parts where it stands still,
so a 6 s run that settles in 0.2 s, or a robot that lies on the floor after its fall, does not show
a still drawing for seconds. An interval between two frames is *moving* when the fastest point of
the drawing, the chassis's top, moves at :data:`STILL_SPEED` or more (``|dx| + (l + H/2) |dtheta|``
over the interval); the moving intervals are widened by :data:`HOLD` of run time on each side, so the
animation slows down before the motion starts and keeps real time a little after it ends; every
other interval plays :data:`FAST` times faster, and the caption says so (``x10``). Every frame is
shown either way, and the slider and the caption give the run's own time. A run that moves from
start to end plays in real time, whole.

**The button** says what a click does: ``play`` while paused, ``pause`` while playing and
``replay`` at the last frame, after a click, the end of the run or any move of the slider.

**The data** are embedded as JSON (``<script type="application/json">``): every
``every``-th tick and the last one, rounded to :data:`DECIMALS` decimals, so the
snippet is small (about 16 kB for a 10 s run at ``every = 4``) and the same on
any machine up to that rounding. Each call gets its own element id (a counter
and a hash of the data), so several animations can share a page.
"""

from __future__ import annotations

import hashlib
import html
import itertools
import json
import math
from typing import Any

import numpy as np

from coursekit import validators
from coursekit.sim.twin import TwinRun, corrected_params

__all__ = ["DECIMALS", "FAST", "HOLD", "STILL_SPEED", "animation", "animation_data", "animation_html",
           "play_times"]

#: Decimals kept in the embedded data: time (s), tilt (deg), axle position (m).
DECIMALS = {"t": 3, "tilt": 3, "x": 4}
_COUNTER = itertools.count(1)
#: Below this speed (m/s) of the chassis's top the robot counts as standing still.
STILL_SPEED = 0.02
#: Run time (s) kept in real time before and after each moving part.
HOLD = 0.3
#: How many times faster than real time the still parts play.
FAST = 10
#: The view spans at least this many chassis heights, and at most this many before it follows the robot.
_SPAN_MIN, _SPAN_MAX = 4.0, 10.0
_TICK_STEPS = (0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0)
_MAX_TICKS = 400
#: The smallest gap (px) between two labelled floor marks, and the drawing's smallest font (px): 9 CSS px
#: on a 390 px phone, where a 520 px drawing is shown 358 px wide.
_LABEL_GAP_PX, _FONT_PX = 64, 13


def _rounded(values: np.ndarray, decimals: int) -> list[float | None]:
    out: list[float | None] = []
    for v in np.asarray(values, dtype=float):
        if not math.isfinite(v):
            out.append(None)
            continue
        r = round(float(v), decimals)
        out.append(r + 0.0 if r != 0 else 0.0)   # no "-0.0"
    return out


def _indices(n: int, every: int) -> list[int]:
    idx = list(range(0, n, every))
    if idx[-1] != n - 1:
        idx.append(n - 1)
    return idx


def play_times(t: np.ndarray, tilt: np.ndarray, x: np.ndarray, reach: float) -> tuple[list[float], list[int]]:
    """When each frame is shown (s from the start of playing) and how many times faster than real time
    the interval that ends at it plays (1 or :data:`FAST`): the rule of the module's docstring, for
    frames at times ``t`` (s) with the tilt (deg) and the axle's position (m), the chassis's top
    ``reach`` m above the axle."""
    t = np.asarray(t, dtype=float)
    if len(t) < 2:
        return [0.0] * len(t), [1] * len(t)
    dt = np.diff(t)
    th = np.nan_to_num(np.radians(np.asarray(tilt, dtype=float)))
    xx = np.nan_to_num(np.asarray(x, dtype=float))
    speed = (np.abs(np.diff(xx)) + reach * np.abs(np.diff(th))) / np.where(dt > 0, dt, np.inf)
    moving = speed >= STILL_SPEED
    near = np.zeros_like(moving)                     # widened by HOLD of run time on each side
    for a, b in zip(t[:-1][moving], t[1:][moving]):
        near |= (t[1:] > a - HOLD) & (t[:-1] < b + HOLD)
    rate = np.where(near, 1, FAST)
    play = np.concatenate([[0.0], np.cumsum(dt / rate)])
    return [round(float(v), DECIMALS["t"]) for v in play], [1] + [int(r) for r in rate]


def animation_data(run: TwinRun, every: int = 4) -> dict[str, Any]:
    """What :func:`animation_html` embeds: ``t`` (s), ``tilt`` (deg), ``x`` (m) and ``on``
    (1 while the firmware drives the motors) at ticks ``0, every, 2 every, ...`` and the last tick,
    rounded to :data:`DECIMALS`; ``play``: when each is shown (s after the start of playing) and
    ``speed``: how much faster than real time it plays (:func:`play_times`); ``index``: those ticks."""
    if not isinstance(run, TwinRun):
        raise ValueError(f"run must be a TwinRun (from coursekit.sim.twin.run), got {type(run).__name__}")
    every = validators.integer("every", every, 1)
    n = len(run.t)
    if n == 0:
        raise ValueError("run must have at least one tick")
    idx = _indices(n, every)
    drive = np.asarray(run.balancing, dtype=bool) & (np.abs(run.tilt) < run.options.stop_angle)
    p = corrected_params()
    play, speed = play_times(run.t[idx], run.tilt[idx], run.position[idx], p.l + p.H / 2)
    return {"index": idx,
            "t": _rounded(run.t[idx], DECIMALS["t"]),
            "tilt": _rounded(run.tilt[idx], DECIMALS["tilt"]),
            "x": _rounded(run.position[idx], DECIMALS["x"]),
            "on": [int(b) for b in drive[idx]],
            "play": play, "speed": speed}


def _tick_step(extent: float, scale: float = 0.0) -> float:
    """The floor's tick step (m): at most :data:`_MAX_TICKS` ticks over ``extent`` m, and labelled
    (every other) ticks at least :data:`_LABEL_GAP_PX` apart at ``scale`` px per m."""
    for step in _TICK_STEPS:
        if extent / step <= _MAX_TICKS and 2 * step * scale >= _LABEL_GAP_PX:
            return step
    return max(extent / _MAX_TICKS, _TICK_STEPS[-1])


def _fmt(v: float) -> str:
    """A coordinate in px, one decimal, no trailing zeros."""
    s = f"{v:.1f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def animation_html(run: TwinRun, every: int = 4, width: int = 520) -> str:
    """An HTML snippet (inline SVG and script, nothing loaded) that plays ``run``'s robot, seen from the side,
    in real time while it moves (its still parts :data:`FAST` times faster, :func:`play_times`): the
    chassis tilting, the wheel rolling along a ticked floor, a caption with time and tilt.

    ``every``: keep every ``every``-th tick of the run (5 ms each; 4 gives 50 frames per
    second). ``width``: the drawing's width in px (it shrinks to fit a narrower page).
    """
    data = animation_data(run, every)
    width = validators.integer("width", width, 160)
    p = corrected_params()
    R, H, L, l = p.R, p.H, p.L, p.l
    xs = np.array([v for v in data["x"] if v is not None] or [0.0])
    x_lo, x_hi = float(xs.min()), float(xs.max())
    reach = l + H / 2 + R                              # how far the chassis can reach from the axle
    span = max(x_hi - x_lo + 2 * reach, _SPAN_MIN * H)
    follows = span > _SPAN_MAX * H
    span = min(span, _SPAN_MAX * H)
    scale = width / span                               # px per m
    half = span / 2
    cam = [x_lo - reach + half, x_hi + reach - half] if follows else [(x_lo + x_hi) / 2] * 2
    top = R + l + H / 2                                # the upright robot's top above the floor, m
    floor_y = round(1.25 * top * scale + 14, 1)        # px from the top of the drawing
    height = int(round(floor_y + 46))
    axle_y = floor_y - R * scale
    # the floor's ticks, in world px (the world group is shifted by the camera)
    lo, hi = cam[0] - half - reach, cam[1] + half + reach
    step = _tick_step(hi - lo, scale)
    k0, k1 = math.floor(lo / step), math.ceil(hi / step)
    ticks, labels = [], []
    for k in range(k0, k1 + 1):
        xp = k * step * scale
        major = k % 2 == 0
        ticks.append(f"M{_fmt(xp)} {_fmt(floor_y)}v{7 if major else 4}")
        if major:
            labels.append(f'<text x="{_fmt(xp)}" y="{_fmt(floor_y + 23)}">{k * step:.2f}</text>')
    payload = {**{k: data[k] for k in ("t", "tilt", "x", "on", "play", "speed")},
               "s": round(scale, 4), "R": R, "w": width, "axle": round(axle_y, 2), "cam": [round(c, 4) for c in cam]}
    blob = json.dumps(payload, separators=(",", ":"))
    uid = f"ck-twin-{hashlib.sha1(blob.encode()).hexdigest()[:8]}-{next(_COUNTER)}"
    duration = data["t"][-1] if data["t"][-1] is not None else 0.0
    tilts = [abs(v) for v in data["tilt"] if v is not None] or [0.0]
    ending = "it falls over" if run.fell else "it is still standing at the end"
    summary = (f"Animated side view of the simulated robot over {duration:.1f} s: the chassis tilts by the "
               f"simulated tilt (largest {max(tilts):.1f} degrees) while the wheel rolls along the floor "
               f"(axle from {x_lo:+.3f} m to {x_hi:+.3f} m); {ending}.")
    played = data["play"][-1]
    if played < 0.95 * duration:
        summary += (f" It plays in {played:.1f} s: real time while the robot moves, {FAST} times faster "
                    f"while it stands still.")
    sw, sh = L * scale, H * scale
    x0, th0 = data["x"][0] or 0.0, data["tilt"][0] or 0.0    # frame 0, drawn without the script too
    cx0 = min(max(x0, cam[0]), cam[1])
    r_px = R * scale
    spokes = "".join(f'<line x1="0" y1="0" x2="{_fmt(r_px * 0.92 * math.cos(a))}" '
                     f'y2="{_fmt(r_px * 0.92 * math.sin(a))}"/>'
                     for a in (math.pi * k / 3 for k in range(6)))
    svg = f"""<svg id="{uid}-svg" viewBox="0 0 {width} {height}" \
width="{width}" height="{height}" style="max-width:100%;height:auto;background:#fbfbf8" role="img" \
aria-labelledby="{uid}-title {uid}-desc" font-family="sans-serif" font-size="{_FONT_PX}">
<title id="{uid}-title">The twin's robot, side view</title>
<desc id="{uid}-desc">{html.escape(summary)}</desc>
<g id="{uid}-world" transform="translate({_fmt(width / 2 - cx0 * scale)},0)">
<line x1="{_fmt(lo * scale)}" y1="{_fmt(floor_y)}" x2="{_fmt(hi * scale)}" y2="{_fmt(floor_y)}" stroke="#555" \
stroke-width="1.5"/>
<path d="{''.join(ticks)}" stroke="#777" stroke-width="1" fill="none"/>
<g fill="#555" font-size="{_FONT_PX}" text-anchor="middle">{''.join(labels)}</g>
<g id="{uid}-robot" transform="translate({_fmt(x0 * scale)},{_fmt(axle_y)})">
<g id="{uid}-chassis" transform="rotate({th0:.2f})"><rect x="{_fmt(-sw / 2)}" y="{_fmt(-(l + H / 2) * scale)}" width="{_fmt(sw)}" \
height="{_fmt(sh)}" rx="2" fill="#8fb3d9" stroke="#2f5f8f" stroke-width="1.5"/>
<line x1="0" y1="0" x2="0" y2="{_fmt(-(l + H / 2) * scale)}" stroke="#2f5f8f" stroke-width="1" \
stroke-dasharray="3 2"/><circle cx="0" cy="{_fmt(-l * scale)}" r="3.5" fill="#c0392b"/></g>
<g id="{uid}-wheel" transform="rotate({math.degrees(x0 / R):.1f})"><circle r="{_fmt(r_px)}" fill="#ddd" fill-opacity="0.85" stroke="#222" stroke-width="4"/>
<g stroke="#444" stroke-width="2">{spokes}</g><circle cx="{_fmt(r_px * 0.68)}" cy="0" r="3" fill="#e67e22"/>
<circle r="3" fill="#222"/></g>
</g>
</g>
<line x1="{width / 2:g}" y1="{_fmt(floor_y - top * scale * 1.15)}" x2="{width / 2:g}" y2="{_fmt(floor_y)}" \
stroke="#bbb" stroke-width="0.8" stroke-dasharray="2 3" id="{uid}-mark" visibility="hidden"/>
<text id="{uid}-cap" x="8" y="18" fill="#222">t = 0.00 s</text>
<text x="{width - 8}" y="{height - 4}" fill="#666" font-size="{_FONT_PX}" text-anchor="end">floor marks in m; \
drawn to scale</text>
</svg>"""
    controls = (f'<div style="display:flex;align-items:center;gap:8px;max-width:{width}px;font:13px sans-serif">'
                f'<button type="button" id="{uid}-play" aria-label="play or pause the animation">&#9654; play</button>'
                f'<input type="range" id="{uid}-slider" min="0" max="{len(data["t"]) - 1}" step="1" value="0" '
                f'aria-label="time in the run" style="flex:1"></div>')
    script = _SCRIPT.replace("__ID__", uid)
    return (f'<div id="{uid}" class="coursekit-twin-animation" role="figure" aria-label="{html.escape(summary)}" '
            f'data-frame="0">\n{svg}\n{controls}\n<script type="application/json" id="{uid}-data">{blob}</script>\n'
            f"<script>{script}</script>\n</div>")


_SCRIPT = """(function(){
var id="__ID__",root=document.getElementById(id);
if(!root||root.dataset.ready)return;root.dataset.ready="1";
var D=JSON.parse(document.getElementById(id+"-data").textContent),n=D.t.length;
function el(s){return document.getElementById(id+"-"+s);}
var world=el("world"),robot=el("robot"),chassis=el("chassis"),wheel=el("wheel"),cap=el("cap"),
btn=el("play"),sl=el("slider"),mark=el("mark");
var i=0,playing=false,p0=0,w0=0,follow=D.cam[1]>D.cam[0];
if(follow)mark.setAttribute("visibility","visible");
function v(a,k){var x=a[k];return x===null?0:x;}
function label(){var s=playing?"pause":(i>=n-1?"replay":"play");
btn.textContent=(playing?"\\u275a\\u275a ":"\\u25b6 ")+s;root.dataset.state=s;root.dataset.playing=playing?"1":"0";}
function show(k){i=k;var x=v(D.x,k),th=v(D.tilt,k),cx=Math.min(Math.max(x,D.cam[0]),D.cam[1]);
world.setAttribute("transform","translate("+(D.w/2-cx*D.s).toFixed(1)+",0)");
robot.setAttribute("transform","translate("+(x*D.s).toFixed(1)+","+D.axle+")");
chassis.setAttribute("transform","rotate("+th.toFixed(2)+")");
wheel.setAttribute("transform","rotate("+(x/D.R*180/Math.PI).toFixed(1)+")");
cap.textContent="t = "+v(D.t,k).toFixed(2)+" s \\u00b7 tilt = "+th.toFixed(1)+"\\u00b0 \\u00b7 x = "+
x.toFixed(3)+" m \\u00b7 "+(D.on[k]?"motors driven":"motors off")+
(playing&&D.speed[k]>1?" \\u00b7 \\u00d7"+D.speed[k]:"");
sl.value=k;root.dataset.frame=k;root.dataset.time=v(D.t,k);root.dataset.clock=D.play[k];}
function find(p){var a=0,b=n-1;if(p>=D.play[b])return b;while(b-a>1){var m=(a+b)>>1;if(D.play[m]<=p)a=m;else b=m;}
return a;}
function tick(now){if(!playing)return;var k=find(p0+(now-w0)/1000);if(k>=n-1)playing=false;show(k);label();
if(playing)requestAnimationFrame(tick);}
function start(){if(i>=n-1)show(0);p0=D.play[i];w0=performance.now();playing=true;label();show(i);
requestAnimationFrame(tick);}
btn.addEventListener("click",function(){if(playing){playing=false;label();show(i);}else start();});
function scrub(){show(+sl.value);if(playing){p0=D.play[i];w0=performance.now();}label();}
sl.addEventListener("input",scrub);sl.addEventListener("change",scrub);
show(0);label();})();"""


def animation(run: TwinRun, every: int = 4, width: int = 520) -> Any:
    """:func:`animation_html` as an :class:`IPython.display.HTML` (what a notebook cell shows)."""
    from IPython.display import HTML

    return HTML(animation_html(run, every, width))
