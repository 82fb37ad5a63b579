"""Block diagrams of the two plants' closed loops, drawn with matplotlib.

Seven diagrams, each a :class:`matplotlib.figure.Figure`, with the symbols of the
notation page (``book/notation.md``), five of the robot:

* :func:`linearized_plant` (chapter 3): the nonlinear robot and its linearization
  :math:`G(s)`, from the wheel's speed to the tilt, with the small-angle rules between;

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
* :func:`state_feedback_loop` (chapter 10): the discrete LQR with the Kalman
  estimator (:mod:`coursekit.studies.balancing_lqr`);

and two of the propeller pendulum (chapter 12), the same functions relabelled:

* :func:`propeller_loop`: :func:`continuous_loop` with the motor voltage :math:`V(s)`
  in, the arm angle :math:`\\Theta(s)` out;
* :func:`propeller_state_feedback_loop`: :func:`state_feedback_loop` in continuous time
  on the measured state, with the reference gain :math:`\\bar N`.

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
    "linearized_plant",
    "point",
    "propeller_loop",
    "propeller_state_feedback_loop",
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


def continuous_loop(*, reference: str = "$R(s)$", error: str = "$E(s)$", controller: str = "$C(s)$",
                    controller_caption: str = "PID, $K_p + K_i/s + K_d s$", command: str = r"$s\Theta_r(s)$",
                    command_word: str = "wheel speed", plant: str = "$G(s)$",
                    plant_caption: str = "robot, Eq. (64)", output: str = r"$\Theta_p(s)$",
                    output_word: str = "tilt", feedback_word: str = "measured tilt") -> Any:
    r"""Unity negative feedback around a controller :math:`C(s)` and a plant :math:`G(s)`.

    The defaults draw chapter 4's robot loop (wheel speed :math:`s\Theta_r(s)` in, tilt
    :math:`\Theta_p(s)` out); the arguments relabel the signals and blocks for another
    plant (see :func:`propeller_loop`).
    """
    fig, ax = _axes((7.6, 2.4), (-0.2, 8.4), (0.1, 2.35))
    y = 1.55
    r_in = point(ax, "reference", 0.0, y, dot=False)
    s = summing_junction(ax, "error", 1.3, y, {"left": "+", "bottom": "-"})
    c = block(ax, "C", 3.2, y, controller, w=1.3, caption=controller_caption)
    g = block(ax, "G", 5.75, y, plant, w=1.3, caption=plant_caption)
    b = point(ax, "branch", 6.85, y)
    out = point(ax, output_word, 8.2, y, dot=False)
    arrow(ax, r_in, s, _h(r_in, s, "right"), reference, "reference")
    arrow(ax, s, c, _h(s, c), error, "error")
    arrow(ax, c, g, _h(c, g), command, command_word)
    arrow(ax, g, out, [g.port("right"), (b.x, y), out.port("left")], output, output_word, at=1)
    arrow(ax, b, s, [b.port("bottom"), (b.x, 0.42), (s.x, 0.42), s.port("bottom")],
          None, feedback_word, at=1, side="above")
    return fig


def propeller_loop() -> Any:
    r"""Chapter 12's loop: unity negative feedback, :math:`e = r - \theta`, around the
    controller :math:`C(s)` and the propeller pendulum
    :math:`G(s) = (K/J) / (s^2 + (c/J)s + mgL/J)` (teles2019 Section 3.1), which the
    course closes with python-control's ``feedback(C*G, 1)``
    (:func:`coursekit.design.loops.unity_feedback`)."""
    return continuous_loop(controller_caption="PID, lead-lag, ...", command="$V(s)$",
                           command_word="motor voltage",
                           plant_caption=r"pendulum, $\dfrac{K/J}{s^2 + (c/J)s + mgL/J}$",
                           output=r"$\Theta(s)$", output_word="arm angle", feedback_word="measured angle")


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


def state_feedback_loop(*, gain: str = "$-K$", gain_caption: str = "LQR gain", hold: str | None = "ZOH",
                        plant: str = r"$\dot x = A x + B u$", plant_caption: str = "robot, four states",
                        state: str = r"$x = (\theta_p, \dot\theta_p, \varphi, \dot\varphi)$",
                        command: tuple[str, str] = ("$u[k]$", "wheel acceleration"), held: str = "$u(t)$",
                        estimator: str | None = "Kalman filter",
                        estimator_caption: str = "estimates $\\hat x[k]$",
                        measured: tuple[str, str] = ("$y$", "tilt estimate,\ngyro rate,\nstep count"),
                        estimate: str = r"$\hat x[k]$", reference: tuple[str, str] | None = None,
                        output: tuple[str, str, str] | None = None) -> Any:
    """State feedback :math:`u = -K x`, drawn by default as chapter 10's discrete LQR:
    :math:`u[k] = -K\\hat x[k]`, a zero-order hold, the robot, a Kalman estimator.

    ``hold=None`` drops the hold (a continuous loop), ``estimator=None`` feeds the
    measured state straight back to the gain; ``reference=(r, Nbar)`` adds a reference
    through the gain ``Nbar`` and a junction, :math:`u = \\bar N r - K x` (then ``gain``
    is drawn with the junction's minus sign), and ``output=(y, C, word)`` draws the output
    :math:`y = C x` leaving the loop. :func:`propeller_state_feedback_loop` uses all four.
    """
    continuous = hold is None and estimator is None
    if continuous and reference is None:
        raise ValueError("reference: the continuous, measured-state loop (hold=None, estimator=None) needs one")
    if not continuous and (reference is not None or output is not None or hold is None or estimator is None):
        raise ValueError("hold, estimator: drop both (hold=None, estimator=None) to draw a reference or an output")
    if continuous:
        return _continuous_state_feedback(gain, gain_caption, plant, plant_caption, state, command,
                                          reference, output, measured)
    return _discrete_state_feedback(gain, gain_caption, hold, plant, plant_caption, state, command, held,
                                    estimator, estimator_caption, measured, estimate)


def _discrete_state_feedback(gain: str, gain_caption: str, hold: str | None, plant: str, plant_caption: str,
                             state: str, command: tuple[str, str], held: str, estimator: str | None,
                             estimator_caption: str, measured: tuple[str, str], estimate: str) -> Any:
    fig, ax = _axes((8.0, 3.0), (-0.3, 8.9), (-0.35, 2.55))
    y1, y2 = 1.85, 0.25
    k = block(ax, "gain", 2.2, y2, gain, w=1.0, caption=gain_caption)
    corner = point(ax, "u", 0.2, y1, dot=False)
    z = block(ax, "ZOH", 2.6, y1, str(hold), w=1.0)
    g = block(ax, "robot", 5.0, y1, plant, w=2.0, h=0.65, caption=plant_caption)
    est = block(ax, "estimator", 5.6, y2, str(estimator), w=1.6, caption=estimator_caption)
    b_u = point(ax, "u branch", 1.85, y1)
    arrow(ax, k, z, [k.port("left"), (corner.x, y2), (corner.x, y1), z.port("left")],
          command[0], command[1], at=2, side="above")
    arrow(ax, z, g, _h(z, g), held)
    arrow(ax, g, est, [g.port("right"), (7.6, y1), (7.6, y2), est.port("right")],
          measured[0], measured[1], at=1, side="left")
    arrow(ax, b_u, est, [b_u.port("bottom"), (b_u.x, 1.05), (est.x - 0.4, 1.05),
                         (est.x - 0.4, est.port("top")[1])])
    arrow(ax, est, k, _h(est, k, "left", "right"), estimate)
    ax.text(5.0, y1 + 0.52, state, ha="center", va="bottom", fontsize=_FONT - 1, gid="state")
    return fig


def _continuous_state_feedback(gain: str, gain_caption: str, plant: str, plant_caption: str, state: str,
                               command: tuple[str, str], reference: tuple[str, str],
                               output: tuple[str, str, str] | None, measured: tuple[str, str]) -> Any:
    fig, ax = _axes((8.6, 3.0), (-0.3, 9.5), (-0.35, 2.55))
    y1, y2 = 1.85, 0.25
    r_in = point(ax, "reference", -0.1, y1, dot=False)
    nbar = block(ax, "reference gain", 0.9, y1, reference[1], w=0.75, caption="reference gain")
    s = summing_junction(ax, "sum", 2.0, y1, {"left": "+", "bottom": "-"})
    g = block(ax, "plant", 4.5, y1, plant, w=1.9, h=0.65, caption=plant_caption)
    b = point(ax, "state branch", 6.2, y1)
    k = block(ax, "gain", 4.5, y2, gain, w=1.0, caption=gain_caption)
    arrow(ax, r_in, nbar, _h(r_in, nbar, "right"), reference[0], "reference")
    arrow(ax, nbar, s, _h(nbar, s))
    arrow(ax, s, g, _h(s, g), command[0], command[1])
    if output is not None:
        c = block(ax, "C", 7.25, y1, output[1], w=1.0)
        out = point(ax, "output", 9.2, y1, dot=False)
        arrow(ax, g, c, [g.port("right"), (b.x, y1), c.port("left")], None, None)
        arrow(ax, c, out, _h(c, out, "right"), output[0], output[2])
    arrow(ax, b, k, [b.port("bottom"), (b.x, y2), k.port("right")], measured[0], measured[1], at=0,
          side="right")
    arrow(ax, k, s, [k.port("left"), (s.x, y2), s.port("bottom")], "$Kx$", None, at=0, side="above")
    ax.text(4.5, y1 + 0.52, state, ha="center", va="bottom", fontsize=_FONT - 1, gid="state")
    return fig


def propeller_state_feedback_loop() -> Any:
    """Chapter 12's regulator (teles2019 Section 3.10): :math:`u = \\bar N r - K x` on the
    measured state :math:`x = (\\theta, \\dot\\theta)`, the voltage :math:`V = u` into the
    pendulum, the angle :math:`\\theta = C x` out
    (:func:`coursekit.design.state_feedback.state_feedback_loop`)."""
    return state_feedback_loop(gain="$K$", gain_caption="state-feedback gain", hold=None,
                               plant_caption="pendulum, companion form",
                               state=r"$x = (\theta, \dot\theta)$", command=("$V$", "motor voltage"),
                               estimator=None, measured=("$x$", "measured state"),
                               reference=("$r$", r"$\bar N$"), output=(r"$\theta$", "$C$", "arm angle"))


def linearized_plant() -> Any:
    """Chapter 3's step: the nonlinear robot of Eqs. (43)-(44) (corrected) and the linear plant
    :math:`G(s)` of Eqs. (60)-(61), both driven by the wheel's speed (the input of the
    thesis's Eq. (64)) and giving the tilt; the arrow between them says what linearizing
    and the Laplace transform do."""
    fig, ax = _axes((8.6, 3.4), (-0.2, 9.6), (-0.25, 3.25))
    y1, y2 = 2.55, 0.65
    top_in = point(ax, "wheel speed", 0.0, y1, dot=False)
    nl = block(ax, "nonlinear", 4.6, y1, "nonlinear robot, Eqs. (43)$-$(44)\nwith $\\sin\\theta_p$, "
               "$\\cos\\theta_p$, $\\dot\\theta_p^2$", w=3.6, h=0.8)
    top_out = point(ax, "tilt", 9.3, y1, dot=False)
    low_in = point(ax, "wheel speed (s)", 0.0, y2, dot=False)
    g = block(ax, "G", 4.6, y2, r"$G(s) = \dfrac{-(\mathbb{C} + \mathbb{D})\,s}"
              r"{(\mathbb{A} + \mathbb{E})\,s^2 - \mathbb{B}}$", w=3.6, h=0.9,
              caption="linear plant, Eqs. (60)$-$(61) with the sign of Eq. (58) corrected; numbers: Eq. (64)")
    low_out = point(ax, "tilt (s)", 9.3, y2, dot=False)
    arrow(ax, top_in, nl, _h(top_in, nl, "right"), r"$\dot\theta_r(t)$", "wheel speed")
    arrow(ax, nl, top_out, _h(nl, top_out, "right", "left"), r"$\theta_p(t)$", "tilt")
    arrow(ax, low_in, g, _h(low_in, g, "right"), r"$s\Theta_r(s)$", "wheel speed")
    arrow(ax, g, low_out, _h(g, low_out, "right", "left"), r"$\Theta_p(s)$", "tilt")
    head = ax.annotate("", xy=g.port("top"), xytext=nl.port("bottom"), zorder=1,
                       arrowprops=dict(arrowstyle="-|>", color="0.45", lw=1.2, linestyle="--",
                                       shrinkA=0, shrinkB=0, mutation_scale=12))
    head.set_gid("step:arrow")
    ym = (nl.port("bottom")[1] + g.port("top")[1]) / 2
    ax.text(nl.x - 0.15, ym, "linearize about $\\theta_p = 0$, Eqs. (45)$-$(47):\n"
            "$\\sin\\theta_p \\approx \\theta_p$,  $\\cos\\theta_p \\approx 1$,  "
            "$\\dot\\theta_p^2 \\approx 0$", ha="right", va="center", fontsize=_FONT - 1,
            gid="step:linearize")
    ax.text(nl.x + 0.15, ym, "Laplace, zero initial state, Eqs. (57)$-$(58);\n"
            "eliminate $T_r$, $X = R\\,\\Theta_r$, Eq. (59)", ha="left", va="center",
            fontsize=_FONT - 1, gid="step:laplace")
    return fig


def texts(fig: Any) -> list[str]:
    """Every non-empty string drawn in ``fig`` (blocks, captions, signal labels, signs)."""
    return [t.get_text() for ax in fig.axes for t in ax.texts if t.get_text()]


def connections(fig: Any) -> list[Any]:
    """The connections drawn in ``fig``: the annotations whose gid is ``"<from>-><to>"``."""
    from matplotlib.text import Annotation

    return [a for ax in fig.axes for a in ax.texts
            if isinstance(a, Annotation) and a.get_gid() and "->" in a.get_gid()]
