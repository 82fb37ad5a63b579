"""Block diagrams of the robot's closed loops, drawn with matplotlib.

Four diagrams, each a :class:`matplotlib.figure.Figure`, with the symbols of the
notation page (``book/notation.md``):

* :func:`continuous_loop` (chapter 4): unity negative feedback, reference
  :math:`R(s)`, error :math:`E(s)`, the PID :math:`C(s)`, the plant :math:`G(s)`
  from wheel speed :math:`s\\Theta_r(s)` to tilt :math:`\\Theta_p(s)`;
* :func:`sampled_loop` (chapter 6): the same loop as the Arduino runs it, the tilt
  sampled every :math:`T`, the discrete PID :math:`C(z)`, a zero-order hold;
* :func:`firmware_cascade` (chapter 7): the thesis's ``loop()``
  (:meth:`coursekit.sim.firmware.Firmware.loop`) block by block: the speed PID
  around the balancing (stability) PID, the acceleration-limited motor command, the
  steppers, the body, the IMU and the complementary filter of Eq. (103), and the
  speed estimate with its low-pass filter;
* :func:`state_feedback_loop` (chapter 8): the discrete LQR with the Kalman
  estimator (:mod:`coursekit.studies.balancing_lqr`).

They are built from three primitives, :func:`block`, :func:`summing_junction` and
:func:`arrow` (plus :func:`point` for a take-off point or a terminal). Each drawn
element carries a ``gid`` so a test can read the diagram back: a block is a patch
with gid ``"block:<name>"``, a junction ``"sum:<name>"``, a point ``"point:<name>"``;
a connection is one :class:`matplotlib.text.Annotation` (its ``arrow_patch`` is the
arrowhead) with gid ``"<from>-><to>"``, whose ``xy`` is the head; earlier segments
of a routed connection are a :class:`~matplotlib.lines.Line2D` with the same gid.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

__all__ = [
    "Node",
    "arrow",
    "block",
    "connections",
    "continuous_loop",
    "firmware_cascade",
    "point",
    "sampled_loop",
    "state_feedback_loop",
    "summing_junction",
    "texts",
]

_LINE = "0.15"
_FONT = 10


@dataclass(frozen=True)
class Node:
    """A drawn element's name, kind (``block``, ``sum`` or ``point``), centre and size (data units)."""

    name: str
    kind: str
    x: float
    y: float
    w: float = 0.0
    h: float = 0.0

    def port(self, side: str) -> tuple[float, float]:
        """The middle of the element's ``left``, ``right``, ``top`` or ``bottom`` edge."""
        dx = {"left": -0.5, "right": 0.5}.get(side, 0.0) * self.w
        dy = {"bottom": -0.5, "top": 0.5}.get(side, 0.0) * self.h
        if side not in ("left", "right", "top", "bottom"):
            raise ValueError(f"side must be left, right, top or bottom, got {side!r}")
        return (self.x + dx, self.y + dy)


def _axes(figsize: tuple[float, float], xlim: tuple[float, float], ylim: tuple[float, float]) -> Any:
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=figsize, layout="constrained")
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_aspect("equal")
    ax.axis("off")
    return fig, ax


def block(ax: Any, name: str, x: float, y: float, text: str, w: float = 1.2, h: float = 0.6,
          caption: str | None = None, fontsize: float = _FONT, dashed: bool = False) -> Node:
    """A rectangular block centred at ``(x, y)`` with ``text`` inside and an optional ``caption`` below."""
    from matplotlib.patches import Rectangle

    ax.add_patch(Rectangle((x - w / 2, y - h / 2), w, h, facecolor="white", edgecolor=_LINE, lw=1.2,
                           linestyle="--" if dashed else "-", gid=f"block:{name}", zorder=2))
    ax.text(x, y, text, ha="center", va="center", fontsize=fontsize, zorder=3, gid=f"text:{name}")
    if caption:
        ax.text(x, y - h / 2 - 0.08, caption, ha="center", va="top", fontsize=fontsize - 2,
                color="0.35", zorder=3, gid=f"caption:{name}")
    return Node(name, "block", x, y, w, h)


def summing_junction(ax: Any, name: str, x: float, y: float, signs: dict[str, str],
                     r: float = 0.17) -> Node:
    """A summing junction (circle of radius ``r``) with a sign (``"+"`` or ``"-"``) at each input side."""
    from matplotlib.patches import Circle

    ax.add_patch(Circle((x, y), r, facecolor="white", edgecolor=_LINE, lw=1.2, gid=f"sum:{name}", zorder=2))
    offsets = {"left": (-1.5, -1.0), "right": (1.5, -1.0), "top": (1.0, 1.5), "bottom": (1.1, -1.5)}
    for side, sign in signs.items():
        if sign not in ("+", "-"):
            raise ValueError(f"signs: each sign must be '+' or '-', got {sign!r}")
        dx, dy = offsets[side]
        ax.text(x + dx * r, y + dy * r, "+" if sign == "+" else "\u2212", ha="center", va="center",
                fontsize=_FONT, gid=f"sign:{name}:{side}")
    return Node(name, "sum", x, y, 2 * r, 2 * r)


def point(ax: Any, name: str, x: float, y: float, dot: bool = True) -> Node:
    """A take-off point (a dot) or, with ``dot=False``, an input or output terminal."""
    if dot:
        ax.plot([x], [y], "o", color=_LINE, markersize=4, gid=f"point:{name}", zorder=4)
    return Node(name, "point", x, y)


def arrow(ax: Any, source: Node, target: Node, route: Sequence[tuple[float, float]],
          label: str | None = None, word: str | None = None, at: int = 0,
          side: str = "above") -> Any:
    """A connection from ``source`` to ``target`` along ``route`` (the points, first and last included).

    ``label`` (the signal's symbol) is written beside segment ``at`` of the route, on
    ``side`` (``above``, ``below``, ``left``, ``right``), ``word`` (what the signal is)
    on the other side. Returns the annotation that draws the head.
    """
    pts = [tuple(map(float, p)) for p in route]
    if len(pts) < 2:
        raise ValueError("route: a connection needs at least two points")
    gid = f"{source.name}->{target.name}"
    if len(pts) > 2:
        xs, ys = zip(*pts[:-1])
        ax.plot(xs, ys, color=_LINE, lw=1.2, gid=gid, zorder=1, solid_capstyle="butt")
    head = ax.annotate("", xy=pts[-1], xytext=pts[-2], zorder=1,
                       arrowprops=dict(arrowstyle="-|>", color=_LINE, lw=1.2, shrinkA=0, shrinkB=0,
                                       mutation_scale=11))
    head.set_gid(gid)
    head.arrow_patch.set_gid(gid)
    (x0, y0), (x1, y1) = pts[at], pts[at + 1]
    mx, my = (x0 + x1) / 2, (y0 + y1) / 2
    place = {"above": (0, 0.09, "center", "bottom"), "below": (0, -0.09, "center", "top"),
             "left": (-0.09, 0, "right", "center"), "right": (0.09, 0, "left", "center")}
    opposite = {"above": "below", "below": "above", "left": "right", "right": "left"}
    for text, where, size in ((label, side, _FONT), (word, opposite[side] if label else side, _FONT - 2.5)):
        if text:
            dx, dy, ha, va = place[where]
            ax.text(mx + dx, my + dy, text, ha=ha, va=va, fontsize=size, gid=f"signal:{gid}",
                    color="0.35" if size < _FONT else "black")
    return head


def _h(a: Node, b: Node, a_side: str = "right", b_side: str = "left") -> list[tuple[float, float]]:
    return [a.port(a_side), b.port(b_side)]


def _region(ax: Any, x0: float, y0: float, x1: float, y1: float, text: str) -> None:
    from matplotlib.patches import Rectangle

    ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, edgecolor="0.55", lw=0.9,
                           linestyle=(0, (4, 3)), gid="region", zorder=0))
    ax.text(x0 + 0.08, y1 - 0.06, text, ha="left", va="top", fontsize=_FONT - 2, color="0.35", gid="region")


def continuous_loop() -> Any:
    """Chapter 4's loop: unity negative feedback around the PID :math:`C(s)` and the plant :math:`G(s)`."""
    fig, ax = _axes((7.6, 2.4), (-0.2, 8.4), (0.1, 2.35))
    y = 1.55
    r_in = point(ax, "reference", 0.0, y, dot=False)
    s = summing_junction(ax, "error", 1.3, y, {"left": "+", "bottom": "-"})
    c = block(ax, "C", 3.2, y, "$C(s)$", w=1.3, caption="PID, $K_p + K_i/s + K_d s$")
    g = block(ax, "G", 5.75, y, "$G(s)$", w=1.3, caption="robot, Eq. (64)")
    b = point(ax, "branch", 6.85, y)
    out = point(ax, "tilt", 8.2, y, dot=False)
    arrow(ax, r_in, s, _h(r_in, s, "right"), "$R(s)$", "reference")
    arrow(ax, s, c, _h(s, c), "$E(s)$", "error")
    arrow(ax, c, g, _h(c, g), r"$s\Theta_r(s)$", "wheel speed")
    arrow(ax, g, out, [g.port("right"), (b.x, y), out.port("left")], r"$\Theta_p(s)$", "tilt", at=1)
    arrow(ax, b, s, [b.port("bottom"), (b.x, 0.42), (s.x, 0.42), s.port("bottom")],
          None, "measured tilt", at=1, side="above")
    return fig


def sampled_loop(sample_time: float | None = None) -> Any:
    """Chapter 6's loop: the tilt sampled every :math:`T`, the discrete PID :math:`C(z)`, a zero-order hold.

    ``sample_time`` (s), if given, is written next to :math:`T`.
    """
    fig, ax = _axes((8.6, 2.9), (-0.2, 9.7), (-0.05, 2.7))
    y, yb = 1.7, 0.55
    t_label = "$T$" if sample_time is None else f"$T$ = {1e3 * float(sample_time):g} ms"
    _region(ax, 0.55, 0.05, 3.4, 2.6, "Arduino, once every $T$")
    r_in = point(ax, "reference", -0.1, y, dot=False)
    s = summing_junction(ax, "error", 1.1, y, {"left": "+", "bottom": "-"})
    c = block(ax, "C", 2.6, y, "$C(z)$", w=1.2, caption="discrete PID")
    z = block(ax, "ZOH", 4.85, y, "ZOH", w=1.1, caption="zero-order hold")
    g = block(ax, "G", 6.9, y, "$G(s)$", w=1.2, caption="robot")
    b = point(ax, "branch", 8.0, y)
    out = point(ax, "tilt", 9.5, y, dot=False)
    smp = block(ax, "sampler", 2.6, yb, "", w=0.72, h=0.36)
    smp_patch = ax.patches[-1]
    smp_patch.set_edgecolor("none")
    ax.plot([smp.x + 0.3, smp.x + 0.08], [yb, yb], color=_LINE, lw=1.2, gid="sampler-switch")
    ax.plot([smp.x + 0.08, smp.x - 0.22], [yb, yb + 0.17], color=_LINE, lw=1.2, gid="sampler-switch")
    ax.plot([smp.x - 0.22, smp.x - 0.35], [yb, yb], color=_LINE, lw=1.2, gid="sampler-switch")
    ax.text(smp.x, yb - 0.13, t_label, ha="center", va="top", fontsize=_FONT, gid="text:sampler")
    arrow(ax, r_in, s, _h(r_in, s, "right"), "$r[k]$", "reference")
    arrow(ax, s, c, _h(s, c), "$e[k]$", "error")
    arrow(ax, c, z, _h(c, z), "$u[k]$", "wheel speed")
    arrow(ax, z, g, _h(z, g), "$u(t)$", "held")
    arrow(ax, g, out, [g.port("right"), (b.x, y), out.port("left")], r"$\theta_p(t)$", "tilt", at=1)
    arrow(ax, b, smp, [b.port("bottom"), (b.x, yb), smp.port("right")], None, None)
    arrow(ax, smp, s, [smp.port("left"), (s.x, yb), s.port("bottom")],
          r"$\theta_p[k] = \theta_p(kT)$", None, at=0, side="above")
    return fig


def firmware_cascade() -> Any:
    """Chapter 7's loop: the thesis's ``loop()``, the speed PID around the balancing PID, as the mirror runs it."""
    fig, ax = _axes((10.0, 4.5), (-0.35, 12.3), (-0.72, 4.35))
    y1, y2, y3 = 3.2, 1.75, 0.3
    _region(ax, 0.4, -0.55, 8.58, 4.25, "Arduino, loop() once every period")
    r_in = point(ax, "throttle", -0.25, y1, dot=False)
    s_v = summing_junction(ax, "speed error", 0.85, y1, {"left": "+", "bottom": "-"})
    pid_v = block(ax, "speed PID", 2.1, y1, "speed PID\nspeed_pid", w=1.4, h=0.75,
                  caption="outer loop; output within\n$\\pm$angleLimit", fontsize=9)
    s_a = summing_junction(ax, "angle error", 3.85, y1, {"left": "+", "bottom": "-"})
    pid_a = block(ax, "stability PID", 5.2, y1, "stability PID\nstability_pid", w=1.5, h=0.75,
                  caption="inner loop: balancing", fontsize=9)
    mot = block(ax, "setSpeedMotor", 7.45, y1, "setSpeedMotor\n$\\pm$MAX_ACCEL", w=1.5, h=0.75,
                caption="speed within $\\pm$MAX_SPEED", fontsize=9)
    step = block(ax, "steppers", 9.9, y1, "stepper\nmotors", w=1.2, h=0.75, fontsize=9)
    body = block(ax, "body", 11.65, y1, "body\n(chassis,\nwheels)", w=1.1, h=0.9, fontsize=9)
    imu = block(ax, "IMU", 11.65, y2, "IMU\nMPU-6050", w=1.1, h=0.75, fontsize=9)
    cf = block(ax, "complementary filter", 7.45, y2, "complementary\nfilter, Eq. (103)", w=1.55, h=0.75,
               caption="compute_angle", fontsize=9)
    b_a = point(ax, "angle branch", 5.2, y2)
    est = block(ax, "speed estimate", 5.2, y3, "speed estimate\n$-\\bar v_m + \\dot{\\hat\\theta}_p$",
                w=1.75, h=0.75, fontsize=9)
    filt = block(ax, "speed filter", 2.1, y3, "low-pass\nfilter", w=1.5, h=0.75,
                 caption="speed_filtered", fontsize=9)
    b_m = point(ax, "motor branch", 8.4, y1)
    arrow(ax, r_in, s_v, _h(r_in, s_v, "right"), None, "throttle")
    arrow(ax, s_v, pid_v, _h(s_v, pid_v))
    arrow(ax, pid_v, s_a, _h(pid_v, s_a), None, "target_angle")
    arrow(ax, s_a, pid_a, _h(s_a, pid_a))
    arrow(ax, pid_a, mot, _h(pid_a, mot), None, "control_output")
    arrow(ax, mot, step, [mot.port("right"), (b_m.x, y1), step.port("left")], None, "step rate", at=1)
    arrow(ax, step, body, _h(step, body), r"$\dot\varphi$", "wheel rate")
    arrow(ax, body, imu, [body.port("bottom"), imu.port("top")], r"$\theta_p$", None, side="right")
    arrow(ax, imu, cf, _h(imu, cf, "left", "right"), None, "ay, az, gx", side="above")
    arrow(ax, cf, s_a, [cf.port("left"), (s_a.x, y2), s_a.port("bottom")],
          r"$\hat\theta_p$", "current_angle", at=0, side="above")
    arrow(ax, b_a, est, [b_a.port("bottom"), est.port("top")])
    arrow(ax, b_m, est, [b_m.port("bottom"), (b_m.x, y3), est.port("right")],
          None, "speed_motor", at=1, side="above")
    arrow(ax, est, filt, _h(est, filt, "left", "right"), None, "estimated_speed", side="above")
    arrow(ax, filt, s_v, [filt.port("left"), (s_v.x, y3), s_v.port("bottom")], None, None)
    return fig


def state_feedback_loop() -> Any:
    """Chapter 8's state feedback: :math:`u[k] = -K\\hat x[k]`, a zero-order hold, the robot, a Kalman estimator."""
    fig, ax = _axes((8.0, 3.0), (-0.3, 8.9), (-0.35, 2.55))
    y1, y2 = 1.85, 0.25
    k = block(ax, "gain", 2.2, y2, "$-K$", w=1.0, caption="LQR gain")
    corner = point(ax, "u", 0.2, y1, dot=False)
    z = block(ax, "ZOH", 2.6, y1, "ZOH", w=1.0)
    g = block(ax, "robot", 5.0, y1, r"$\dot x = A x + B u$", w=2.0, h=0.65, caption="robot, four states")
    est = block(ax, "estimator", 5.6, y2, "Kalman filter", w=1.6, caption="estimates $\\hat x[k]$")
    b_u = point(ax, "u branch", 1.85, y1)
    arrow(ax, k, z, [k.port("left"), (corner.x, y2), (corner.x, y1), z.port("left")],
          "$u[k]$", "wheel acceleration", at=2, side="above")
    arrow(ax, z, g, _h(z, g), "$u(t)$")
    arrow(ax, g, est, [g.port("right"), (7.6, y1), (7.6, y2), est.port("right")],
          "$y$", "tilt estimate,\ngyro rate,\nstep count", at=1, side="left")
    arrow(ax, b_u, est, [b_u.port("bottom"), (b_u.x, 1.05), (est.x - 0.4, 1.05),
                         (est.x - 0.4, est.port("top")[1])])
    arrow(ax, est, k, _h(est, k, "left", "right"), r"$\hat x[k]$")
    ax.text(5.0, y1 + 0.52, r"$x = (\theta_p, \dot\theta_p, \varphi, \dot\varphi)$", ha="center",
            va="bottom", fontsize=_FONT - 1, gid="state")
    return fig


def texts(fig: Any) -> list[str]:
    """Every non-empty string drawn in ``fig`` (blocks, captions, signal labels, signs)."""
    return [t.get_text() for ax in fig.axes for t in ax.texts if t.get_text()]


def connections(fig: Any) -> list[Any]:
    """The connections drawn in ``fig``: the annotations whose gid is ``"<from>-><to>"``."""
    from matplotlib.text import Annotation

    return [a for ax in fig.axes for a in ax.texts
            if isinstance(a, Annotation) and a.get_gid() and "->" in a.get_gid()]
