"""Drawings of the two-wheeled robot's mechanics: a side-view sketch and the two
free-body diagrams (chapters 1 and 2).

Each function returns a matplotlib :class:`~matplotlib.figure.Figure` drawn to scale
from :class:`coursekit.params.TwoWheeledPendulumParams` (wheel radius ``R``, chassis
width ``L`` and height ``H``, axle-to-centre-of-mass distance ``l``), with the symbols
of the notation page (book/notation.md).

Sign conventions (those of :mod:`coursekit.models.twip`): ``x`` to the right; the tilt
``theta_p`` from the upward vertical, positive when the chassis leans towards ``+x``
(clockwise in the drawing); the wheel angle ``theta_r`` and every torque positive
clockwise. ``H_D``, ``P_D`` are the horizontal and vertical forces the right axle
exerts on the chassis, drawn positive (right, up) on the chassis; the wheel feels
them reversed (Newton's third law). The ground pushes the wheel forward with the
friction ``H_fD``; the motor turns the wheel with ``C_D`` (clockwise) and its stator,
bolted to the chassis, takes the reaction (counter-clockwise on the chassis).

So that a test can read what is drawn, every force or torque is an
:class:`~matplotlib.text.Annotation` arrow with ``gid`` ``"force:NAME"`` or
``"torque:NAME"`` (a coordinate: ``"coord:NAME"``), from its tail (``xyann``) to its
head (``xy``), and its label is a :class:`~matplotlib.text.Text` with ``gid``
``"label:NAME"``. A torque's arrow runs along an arc around the point stored as the
annotation's attribute ``centre``. Arrow heads are :class:`FilledHead` (matplotlib's ``"-|>"``).

The drawings are one column wide (:mod:`coursekit.views.figures.style`), with every label
clear of the arrows, lines and outlines around it (checked by :mod:`coursekit.views.figure_log`).
"""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import ArrowStyle, Circle, Polygon
from matplotlib.path import Path

from coursekit.params import TwoWheeledPendulumParams
from coursekit.views.figures import style

__all__ = ["chassis_fbd", "robot_sketch", "small_angle_sketch", "wheel_fbd", "DEFAULT_TILT_DEG", "FilledHead"]

#: The tilt at which the sketch and the chassis's diagram are drawn, degrees (positive:
#: leaning towards +x). Large enough to see, small enough to read as "near upright".
DEFAULT_TILT_DEG = 15.0

_FORCE = "#c0392b"
_TORQUE = "#8e44ad"
_COORD = "#2c3e50"
_BODY = "#d6e4f0"


class FilledHead(ArrowStyle.CurveFilledB):
    """matplotlib's ``"-|>"`` arrow, drawn the same, but the closing vertex of its head is the
    head's first point rather than the (0, 0) that matplotlib leaves there (``CLOSEPOLY``
    ignores it when drawing, but a path test such as :mod:`coursekit.views.figure_log`'s reads
    it as a segment to the canvas's corner, through every text on the way)."""

    def transmute(self, path: Path, mutation_size: float, linewidth: float) -> tuple[list[Path], list[bool]]:
        paths, fills = super().transmute(path, mutation_size, linewidth)
        out = []
        for q in paths:
            if q.codes is not None and len(q.codes) > 1 and q.codes[-1] == Path.CLOSEPOLY:
                v = q.vertices.copy()
                v[-1] = v[0]
                q = Path(v, q.codes)
            out.append(q)
        return out, fills


def _label(ax: Axes, name: str, xy: tuple[float, float], text: str, color: str, **kw: object) -> None:
    opts: dict[str, object] = {"fontsize": 12, "ha": "center", "va": "center", **kw}
    ax.text(xy[0], xy[1], text, color=color, gid=f"label:{name}", **opts)  # type: ignore[arg-type]


def _arrow(ax: Axes, kind: str, name: str, tail: tuple[float, float], head: tuple[float, float],
           color: str, rad: float = 0.0, lw: float = 2.0) -> None:
    style = f"arc3,rad={rad}"
    ann = ax.annotate("", xy=head, xytext=tail, gid=f"{kind}:{name}",
                      arrowprops={"arrowstyle": FilledHead(), "color": color, "lw": lw,
                                  "shrinkA": 0, "shrinkB": 0, "connectionstyle": style,
                                  "mutation_scale": 14})
    ann.centre = None  # type: ignore[attr-defined]


def _force(ax: Axes, name: str, point: tuple[float, float], vector: tuple[float, float], text: str,
           label_at: tuple[float, float] | None = None, kind: str = "force", color: str = _FORCE,
           **label_kw: object) -> None:
    """An arrow starting at ``point`` along ``vector`` (a push or pull at that point)."""
    head = (point[0] + vector[0], point[1] + vector[1])
    _arrow(ax, kind, name, point, head, color)
    if label_at is None:
        label_at = (head[0] + 0.18 * vector[0], head[1] + 0.18 * vector[1])
    _label(ax, name, label_at, text, color, **label_kw)


def _torque(ax: Axes, name: str, centre: tuple[float, float], radius: float, clockwise: bool,
            text: str, start_deg: float = 135.0, sweep_deg: float = 90.0, kind: str = "torque",
            color: str = _TORQUE, label_scale: float = 1.3, label_at: tuple[float, float] | None = None,
            **label_kw: object) -> None:
    """A curved arrow around ``centre``, clockwise or counter-clockwise."""
    a0 = math.radians(start_deg)
    a1 = a0 - math.radians(sweep_deg) if clockwise else a0 + math.radians(sweep_deg)
    tail = (centre[0] + radius * math.cos(a0), centre[1] + radius * math.sin(a0))
    head = (centre[0] + radius * math.cos(a1), centre[1] + radius * math.sin(a1))
    # arc3 bends the chord to the right of tail->head for rad > 0: away from the centre
    # when turning clockwise
    chord = math.radians(sweep_deg)
    rad = (1 - math.cos(chord / 2)) / (2 * math.sin(chord / 2))  # the circle's sagitta / chord
    _arrow(ax, kind, name, tail, head, color, rad=-rad if clockwise else rad)
    ann = [a for a in ax.texts if a.get_gid() == f"{kind}:{name}"][-1]
    ann.centre = centre  # type: ignore[attr-defined]
    mid = (a0 + a1) / 2
    if label_at is None:
        label_at = (centre[0] + label_scale * radius * math.cos(mid), centre[1] + label_scale * radius * math.sin(mid))
    _label(ax, name, label_at, text, color, **label_kw)


def _chassis(ax: Axes, p: TwoWheeledPendulumParams, axle: tuple[float, float], tilt: float) -> None:
    """The chassis as an L x H rectangle whose lower edge holds the axle, tilted by ``tilt``."""
    c, s = math.cos(tilt), math.sin(tilt)

    def rot(u: float, v: float) -> tuple[float, float]:  # body frame (u across, v along) -> world
        return (axle[0] + u * c + v * s, axle[1] - u * s + v * c)

    corners = [rot(-p.L / 2, 0.0), rot(p.L / 2, 0.0), rot(p.L / 2, p.H), rot(-p.L / 2, p.H)]
    ax.add_patch(Polygon(corners, closed=True, facecolor=_BODY, edgecolor="0.3", lw=1.2, gid="chassis"))
    top = rot(0.0, p.H * 1.05)
    ax.plot([axle[0], top[0]], [axle[1], top[1]], color="0.4", lw=0.8, ls="-.")


def _com(p: TwoWheeledPendulumParams, axle: tuple[float, float], tilt: float) -> tuple[float, float]:
    return (axle[0] + p.l * math.sin(tilt), axle[1] + p.l * math.cos(tilt))


def _dimension(ax: Axes, name: str, a: tuple[float, float], b: tuple[float, float], offset: float,
               tilt: float, text: str, tick: float) -> None:
    """A dimension line from ``a`` to ``b`` (along the chassis's axis), set ``offset`` to the
    right of them across the chassis, with end ticks and its label outside it."""
    n = (math.cos(tilt), -math.sin(tilt))  # across the chassis, to the right
    for q in (a, b):
        c = (q[0] + offset * n[0], q[1] + offset * n[1])
        ax.plot([c[0] - tick * n[0], c[0] + tick * n[0]], [c[1] - tick * n[1], c[1] + tick * n[1]],
                color=_COORD, lw=1)
    ax.plot([a[0] + offset * n[0], b[0] + offset * n[0]], [a[1] + offset * n[1], b[1] + offset * n[1]],
            color=_COORD, lw=1, gid=f"dimension:{name}")
    mid = ((a[0] + b[0]) / 2 + (offset + 2 * tick) * n[0], (a[1] + b[1]) / 2 + (offset + 2 * tick) * n[1])
    _label(ax, name, mid, text, _COORD)


def _vertical_and_tilt(ax: Axes, axle: tuple[float, float], length: float, tilt: float,
                       radius: float) -> None:
    ax.plot([axle[0], axle[0]], [axle[1], axle[1] + length], color="0.5", lw=0.8, ls="--")
    _torque(ax, "theta_p", axle, radius, clockwise=tilt > 0, text=r"$\theta_p$",
            start_deg=90.0, sweep_deg=math.degrees(abs(tilt)), kind="coord", color=_COORD)


def _finish(ax: Axes, title: str) -> None:
    """Equal scale, limits that hold every arrow and label (autoscaling ignores them)."""
    ax.set_aspect("equal")
    ax.autoscale_view()
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    xs, ys = [x0, x1], [y0, y1]
    for t in ax.texts:
        points = [t.get_position()]
        if hasattr(t, "xyann"):
            points += [t.xy, t.xyann]  # type: ignore[attr-defined]
        xs += [q[0] for q in points]
        ys += [q[1] for q in points]
    pad = 0.08 * max(max(xs) - min(xs), max(ys) - min(ys))
    ax.set_xlim(min(xs) - pad, max(xs) + pad)
    ax.set_ylim(min(ys) - pad, max(ys) + pad)
    ax.set_axis_off()
    ax.set_title(title, fontsize=10)


def robot_sketch(params: TwoWheeledPendulumParams | None = None,
                 tilt_deg: float = DEFAULT_TILT_DEG) -> Figure:
    """Side view of the robot with its coordinates ``x``, ``theta_p``, ``theta_r``, the
    wheel radius ``R`` and the distance ``l`` to the chassis's centre of mass, to scale."""
    p = params or TwoWheeledPendulumParams()
    tilt = math.radians(tilt_deg)
    fig, ax = plt.subplots(figsize=(style.WIDTH_IN, 4.9), layout="constrained")
    x0 = 2.2 * p.R
    axle = (x0, p.R)
    ax.plot([-0.5 * p.R, x0 + 2.2 * p.R], [0, 0], color="0.2", lw=1.5)
    for k in range(10):  # hatching under the ground line
        u = -0.5 * p.R + k * 0.3 * p.R
        ax.plot([u, u - 0.15 * p.R], [0, -0.15 * p.R], color="0.5", lw=0.6)
    _chassis(ax, p, axle, tilt)
    ax.add_patch(Circle(axle, p.R, facecolor="#f2f2f2", edgecolor="0.2", lw=1.5, gid="wheel"))
    ax.plot(*axle, "o", color="0.2", ms=4)
    # wheel radius R
    ax.plot([axle[0], axle[0] - p.R * math.cos(math.radians(30))],
            [axle[1], axle[1] - p.R * math.sin(math.radians(30))], color=_COORD, lw=1)
    _label(ax, "R", (axle[0] - 0.55 * p.R, axle[1] - 0.12 * p.R), "$R$", _COORD)
    # centre of mass at distance l along the chassis's axis
    g = _com(p, axle, tilt)
    ax.plot(*g, marker="o", ms=9, mfc="white", mec="k", gid="com")
    ax.plot(*g, marker="+", ms=9, color="k")
    # the distance l: a dimension line beside the chassis, clear of the wheel
    off = max(0.5 * p.L, p.R) + 0.25 * p.R
    _dimension(ax, "l", axle, g, off, tilt, "$l$", tick=0.25 * p.R)
    # the centre of mass's name, left of the chassis, with a leader line to it
    name_at = (axle[0] - 0.9 * p.R, g[1] + 0.8 * p.R)
    ax.annotate("$(x_g, y_g)$", xy=g, xytext=name_at, ha="right", va="center", fontsize=12,
                color="k", gid="label:com",
                arrowprops={"arrowstyle": "-", "color": "0.35", "lw": 0.8, "shrinkA": 2, "shrinkB": 5})
    _vertical_and_tilt(ax, axle, 1.1 * p.H, tilt, radius=0.62 * p.H)
    # the wheel angle, clockwise
    _torque(ax, "theta_r", axle, 0.5 * p.R, clockwise=True, text=r"$\theta_r$", start_deg=-10.0,
            sweep_deg=100.0, kind="coord", color=_COORD, label_scale=1.45)
    # displacement x of the axle, measured from an origin on the ground
    y_x = -0.8 * p.R
    ax.plot([0, 0], [y_x - 0.15 * p.R, 0.2 * p.R], color=_COORD, lw=0.8)
    _force(ax, "x", (0.0, y_x), (x0, 0.0), "$x$", label_at=(x0 / 2, y_x + 0.36 * p.R), kind="coord",
           color=_COORD)
    # the axes' positive directions, in the empty corner above the origin
    o = (0.0, axle[1] + 0.75 * p.H)
    _force(ax, "+x", o, (0.8 * p.R, 0.0), "$+x$", kind="coord", color="0.35",
           label_at=(o[0] + 1.25 * p.R, o[1]))
    _force(ax, "+y", o, (0.0, 0.8 * p.R), "$+y$", kind="coord", color="0.35",
           label_at=(o[0], o[1] + 1.1 * p.R))
    _finish(ax, f"Side view to scale: tilt {tilt_deg:g}°, angles positive clockwise")
    return fig


def wheel_fbd(params: TwoWheeledPendulumParams | None = None) -> Figure:
    """Free-body diagram of the right wheel (the thesis's Fig. 16): the chassis's
    reactions ``-H_D``, ``-P_D`` at the axle, the weight ``m_r g``, the ground's normal
    force ``N_D`` and friction ``H_fD`` at the contact point, the motor torque ``C_D``."""
    p = params or TwoWheeledPendulumParams()
    fig, ax = plt.subplots(figsize=(style.WIDTH_IN, 4.6), layout="constrained")
    c = (0.0, 0.0)
    ax.add_patch(Circle(c, p.R, facecolor="#f2f2f2", edgecolor="0.2", lw=1.5, gid="wheel"))
    ax.plot(*c, "o", color="0.2", ms=4)
    ax.plot([-1.6 * p.R, 1.05 * p.R], [-p.R, -p.R], color="0.6", lw=1, ls=":")   # the ground
    f = 1.1 * p.R  # drawn length of a force
    _force(ax, "H_D", c, (-f, 0.0), "$H_D$")                       # the chassis pulls the wheel back
    _force(ax, "P_D", (0.12 * p.R, 0.0), (0.0, -0.62 * p.R), "$P_D$",
           label_at=(0.36 * p.R, -0.5 * p.R))                      # and presses it down
    _force(ax, "m_r g", (-0.35 * p.R, 0.0), (0.0, -0.6 * f), "$m_r g$",
           label_at=(-0.62 * p.R, -0.36 * p.R))
    contact = (0.0, -p.R)
    _force(ax, "H_fD", contact, (f, 0.0), "$H_{fD}$",              # the ground pushes it forward
           label_at=(contact[0] + f + 0.28 * p.R, contact[1]))
    _force(ax, "N_D", (0.0, -p.R - 0.8 * f), (0.0, 0.8 * f), "$N_D$",
           label_at=(-0.3 * p.R, -p.R - 0.72 * f))
    _torque(ax, "C_D", c, 0.55 * p.R, clockwise=True, text="$C_D$", start_deg=150.0, sweep_deg=110.0)
    _torque(ax, "theta_r", c, 1.35 * p.R, clockwise=True, text=r"$\theta_r$", start_deg=60.0,
            sweep_deg=50.0, kind="coord", color=_COORD)
    _label(ax, "R", (0.62 * p.R, 0.22 * p.R), "$R$", _COORD)
    ax.plot([0, p.R * math.cos(math.radians(-20))], [0, p.R * math.sin(math.radians(-20))],
            color=_COORD, lw=0.8)
    _finish(ax, "Forces on the wheel; x right, torques clockwise")
    return fig


def chassis_fbd(params: TwoWheeledPendulumParams | None = None,
                tilt_deg: float = DEFAULT_TILT_DEG) -> Figure:
    """Free-body diagram of the chassis (the thesis's Fig. 17): the axles' forces
    ``H_D + H_E`` (right) and ``P_D + P_E`` (up) at the axle, the weight ``m_p g`` at the
    centre of mass, and the motors' reaction torque ``C_D + C_E`` (counter-clockwise)."""
    p = params or TwoWheeledPendulumParams()
    tilt = math.radians(tilt_deg)
    fig, ax = plt.subplots(figsize=(style.WIDTH_IN, 5.0), layout="constrained")
    axle = (0.0, 0.0)
    _chassis(ax, p, axle, tilt)
    ax.plot(*axle, "o", color="0.2", ms=5)
    g = _com(p, axle, tilt)
    ax.plot(*g, marker="o", ms=9, mfc="white", mec="k", gid="com")
    ax.plot(*g, marker="+", ms=9, color="k")
    f = 0.46 * p.H
    side = 1.0 if tilt >= 0 else -1.0  # the side the chassis leans to
    # the horizontal force (positive: right) is drawn on the side away from the lean, so that the
    # weight's arrow below the centre of mass stays clear of it
    if side > 0:
        _force(ax, "H", (axle[0] - f, axle[1]), (f, 0.0), "$H_D + H_E$",
               label_at=(axle[0] - 1.06 * f, axle[1]), ha="right")
    else:
        _force(ax, "H", axle, (f, 0.0), "$H_D + H_E$", label_at=(axle[0] + 1.06 * f, axle[1]), ha="left")
    _force(ax, "P", (0.0, -f), (0.0, f), "$P_D + P_E$", label_at=(0.0, -1.15 * f))
    _force(ax, "m_p g", g, (0.0, -0.8 * f), "$m_p g$",
           label_at=(g[0] + side * 0.1 * f, g[1] - 0.85 * f), ha="left" if side > 0 else "right")
    _torque(ax, "C", axle, 0.46 * p.H, clockwise=False, text="$C_D + C_E$", start_deg=285.0,
            sweep_deg=60.0, label_scale=1.4)
    _vertical_and_tilt(ax, axle, 1.1 * p.H, tilt, radius=0.72 * p.H)
    _label(ax, "l", (g[0] - side * 0.25 * f, g[1] - 0.15 * f), "$l$", _COORD)
    _finish(ax, "Forces on the chassis; x right, y up, torques clockwise")
    return fig


def small_angle_sketch(params: TwoWheeledPendulumParams | None = None, tilt_deg: float = 25.0,
                       source_range_deg: float = 10.0) -> Figure:
    r"""Where the small-angle rules of chapter 3 enter (the thesis's Eqs. (45)-(47)).

    Above: the chassis reduced to its centre of mass at distance ``l`` from the axle,
    tilted by ``theta_p`` (drawn larger than life, ``tilt_deg``), with the centre of
    mass's horizontal offset :math:`l\sin\theta_p \approx l\theta_p`, its height
    :math:`l\cos\theta_p \approx l`, and the weight, whose torque about the axle
    :math:`m_p g l\sin\theta_p \approx \mathbb{B}\theta_p` (Eq. (51)). Below: the relative
    error of the two rules against the tilt, with the thesis's stated range
    (``source_range_deg``) marked. The drawing is to scale in ``l``. The arrows and labels follow the module's gids
    (``coord:l sin``, ``coord:l cos``, ``force:m_p g``); the error curves are lines with
    gids ``error:sin`` and ``error:cos``, the range ``range``.
    """
    p = params or TwoWheeledPendulumParams()
    if not 0.0 < tilt_deg < 90.0:
        raise ValueError(f"tilt_deg must be between 0 and 90 degrees, got {tilt_deg!r}")
    if not 0.0 < source_range_deg < 90.0:
        raise ValueError(f"source_range_deg must be between 0 and 90 degrees, got {source_range_deg!r}")
    tilt = math.radians(tilt_deg)
    # stacked: the drawing above, the error curves below (side by side they do not fit a phone)
    fig, (ax, ax_err) = plt.subplots(2, 1, figsize=style.figsize(2, height_in=6.8), layout="constrained",
                                     gridspec_kw={"height_ratios": [1.2, 1.0]})
    axle = (0.0, 0.0)
    g = _com(p, axle, tilt)
    ax.plot([axle[0], g[0]], [axle[1], g[1]], color="0.3", lw=3, solid_capstyle="round", gid="chassis axis")
    ax.plot(*axle, "o", color="0.2", ms=7, gid="axle")
    _label(ax, "axle", (axle[0] + 0.08 * p.l, axle[1] - 0.1 * p.l), "axle", "0.3", ha="left",
           fontsize=style.MIN_FONT_PT)
    ax.plot(*g, marker="o", ms=10, mfc="white", mec="k", gid="com")
    ax.plot(*g, marker="+", ms=10, color="k")
    _label(ax, "l", ((axle[0] + g[0]) / 2 + 0.12 * p.l, (axle[1] + g[1]) / 2 - 0.02 * p.l), "$l$", _COORD)
    _vertical_and_tilt(ax, axle, 1.25 * p.l, tilt, radius=0.55 * p.l)
    _force(ax, "l sin", (axle[0], g[1]), (g[0] - axle[0], 0.0), r"$l\sin\theta_p \approx l\,\theta_p$",
           label_at=(g[0] / 2, g[1] + 0.13 * p.l), kind="coord", color=_COORD)
    # the vertical through the axle runs behind this label: give it a background above the line
    ax.texts[-1].set_bbox({"fc": "white", "ec": "none", "pad": 1.0})
    ax.texts[-1].set_zorder(5)
    x_dim = -0.3 * p.l
    ax.plot([x_dim - 0.05 * p.l, g[0]], [g[1], g[1]], color="0.6", lw=0.6, ls=":")
    _force(ax, "l cos", (x_dim, axle[1]), (0.0, g[1] - axle[1]), r"$l\cos\theta_p \approx l$",
           label_at=(x_dim - 0.06 * p.l, g[1] / 2), kind="coord", color=_COORD)
    ax.texts[-1].set_ha("right")
    _force(ax, "m_p g", g, (0.0, -0.75 * p.l), "$m_p g$", label_at=(g[0] + 0.25 * p.l, g[1] - 0.55 * p.l))
    _finish(ax, f"Centre of mass, tilt drawn at {tilt_deg:g}°")
    ax.title.set_fontsize(style.MIN_FONT_PT + 1)
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    ax.text((x0 + x1) / 2, y0, "torque of the weight about the axle:\n"
            r"$m_p g\,l\sin\theta_p \approx \mathbb{B}\,\theta_p$, Eq. (51);" + "\n"
            r"and $\dot\theta_p^2 \approx 0$ (second order), Eq. (47)",
            ha="center", va="top", fontsize=style.MIN_FONT_PT, gid="note:gravity")
    ax.set_ylim(y0 - 0.42 * (y1 - y0), y1)
    deg = [0.5 * k for k in range(1, 61)]
    rad = [math.radians(d) for d in deg]
    ax_err.plot(deg, [100 * (r - math.sin(r)) / math.sin(r) for r in rad], color="C0", gid="error:sin",
                label=r"$\sin\theta_p \approx \theta_p$")
    ax_err.plot(deg, [100 * (1 - math.cos(r)) / math.cos(r) for r in rad], color="C1", ls="--",
                gid="error:cos", label=r"$\cos\theta_p \approx 1$")
    ax_err.axvline(source_range_deg, color="k", lw=0.9, ls=":", gid="range")
    ax_err.text(source_range_deg + 0.5, 0.96, f"thesis's range, {source_range_deg:g}°",
                transform=ax_err.get_xaxis_transform(), ha="left", va="top", fontsize=style.MIN_FONT_PT,
                gid="label:range")
    ax_err.set_xlabel(r"tilt $\theta_p$ (degrees)")
    ax_err.set_ylabel("relative error (%)")
    ax_err.set_xlim(0, 30)
    ax_err.set_ylim(0, None)
    ax_err.tick_params(labelsize=style.MIN_FONT_PT)
    ax_err.legend(fontsize=style.MIN_FONT_PT, loc="upper left")
    ax_err.set_title("How wrong each rule is", fontsize=style.MIN_FONT_PT + 1)
    return fig
