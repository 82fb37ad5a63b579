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

Every diagram is :data:`~coursekit.views.figures.style.WIDTH_IN` wide with every text at
:data:`~coursekit.views.figures.style.MIN_FONT_PT` (issue 22): its one axes fills the figure
and its data units are inches, so a layout places its elements, and measures its texts
(:func:`_size`), in the units it is shown in. Where a row of blocks would not fit, the loop
is drawn as a ring (:func:`sampled_loop`) or top to bottom (:func:`firmware_cascade`), and a
long signal name breaks over two lines; ``tests/test_block_diagrams.py`` checks each one,
as its chapter calls it, against :mod:`coursekit.views.figure_log`'s rules.
"""

from __future__ import annotations

from typing import Any

from coursekit.views.figures import style
from coursekit.views.figures.block_primitives import (_FONT, _GAP, _GREY, _LINE, _R, Node, _axes, _h, _region,
                                                      _resize, _size, arrow, block, connections, point,
                                                      summing_junction, texts)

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

def continuous_loop(*, reference: str = "$R(s)$", error: str = "$E(s)$", controller: str = "$C(s)$",
                    controller_caption: str = "PID, $K_p + K_i/s + K_d s$", command: str = r"$s\Theta_r(s)$",
                    command_word: str = "wheel speed", plant: str = "$G(s)$",
                    plant_caption: str = "robot, Eq. (64)", output: str = r"$\Theta_p(s)$",
                    output_word: str = "tilt", feedback_word: str = "measured tilt") -> Any:
    r"""Unity negative feedback around a controller :math:`C(s)` and a plant :math:`G(s)`.

    The defaults draw chapter 4's robot loop (wheel speed :math:`s\Theta_r(s)` in, tilt
    :math:`\Theta_p(s)` out); the arguments relabel the signals and blocks for another
    plant (see :func:`propeller_loop`). One row, :data:`~coursekit.views.figures.style.WIDTH_IN`
    wide, each segment as long as its labels; the feedback runs under the captions.
    """
    fig, ax = _axes(style.WIDTH_IN, 2.0)
    width = lambda text: _size(ax, text)[0]  # noqa: E731
    height = lambda text: _size(ax, text)[1]  # noqa: E731
    pad = 0.2
    label_h = max(height(t) for t in (reference, error, command, output))
    h = max(0.5, 2 * (_GAP + label_h) + 0.06)                # the captions above clear the labels
    x_in = 0.03
    sx = x_in + max(width(reference), width("reference")) + pad + 0.05 + _R
    wc = max(width(controller) + 0.24, 0.55)
    cx = sx + _R + max(width(error), width("error")) + pad + wc / 2
    wg = max(width(plant) + 0.24, 0.55)
    gx = cx + wc / 2 + max(width(command), width(command_word)) + pad + wg / 2
    gx = max(gx, cx + (width(controller_caption) + width(plant_caption)) / 2 + 0.15)   # captions apart
    bx = gx + wg / 2 + 0.12
    ox = bx + max(width(output), width(output_word)) + pad
    words_h = max(height(t) for t in ("reference", "error", command_word, output_word))
    caption_h = max(height(controller_caption), height(plant_caption))
    y_fb = 0.05 + height(feedback_word) + _GAP
    y = y_fb + 0.13 + words_h + _GAP
    _resize(fig, ax, max(style.WIDTH_IN, ox + 0.05), y + h / 2 + _GAP + caption_h + 0.05)
    r_in = point(ax, "reference", x_in, y, dot=False)
    s = summing_junction(ax, "error", sx, y, {"left": "+", "bottom": "-"})
    c = block(ax, "C", cx, y, controller, w=wc, h=h, caption=controller_caption, caption_at="above")
    g = block(ax, "G", gx, y, plant, w=wg, h=h, caption=plant_caption, caption_at="above")
    b = point(ax, "branch", bx, y)
    out = point(ax, output_word, ox, y, dot=False)
    arrow(ax, r_in, s, _h(r_in, s, "right"), reference, "reference")
    arrow(ax, s, c, _h(s, c), error, "error")
    arrow(ax, c, g, _h(c, g), command, command_word)
    arrow(ax, g, out, [g.port("right"), (b.x, y), out.port("left")], output, output_word, at=1)
    arrow(ax, b, s, [b.port("bottom"), (b.x, y_fb), (s.x, y_fb), s.port("bottom")],
          None, feedback_word, at=1, side="below")
    return fig


def propeller_loop() -> Any:
    r"""Chapter 12's loop: unity negative feedback, :math:`e = r - \theta`, around the
    controller :math:`C(s)` and the propeller pendulum
    :math:`G(s) = (K/J) / (s^2 + (c/J)s + mgL/J)` (teles2019 Section 3.1), which the
    course closes with python-control's ``feedback(C*G, 1)``
    (:func:`coursekit.design.loops.unity_feedback`)."""
    return continuous_loop(controller_caption="PID,\nlead-lag, ...", command="$V(s)$",
                           command_word="motor\nvoltage",
                           plant_caption="pendulum\n" r"$\dfrac{K/J}{s^2 + (c/J)s + mgL/J}$",
                           output=r"$\Theta(s)$", output_word="arm angle", feedback_word="measured angle")


def sampled_loop(sample_time: float | None = None) -> Any:
    """Chapter 6's loop: the tilt sampled every :math:`T`, the discrete PID :math:`C(z)`, a zero-order hold.

    ``sample_time`` (s), if given, is written next to :math:`T`. Drawn as a ring, to fit
    :data:`~coursekit.views.figures.style.WIDTH_IN`: the Arduino's part along the top and down
    the left (junction, :math:`C(z)`, sampler, in the dashed box), the hold and the robot down
    the right, the tilt back along the bottom.
    """
    width_in = style.WIDTH_IN
    fig, ax = _axes(width_in, 3.0)
    y_top, y_mid, y_low, y_s = 2.3, 1.45, 0.38, 1.0
    x_s, x_r, edge = 1.05, 3.9, 2.45
    t_label = "$T$" if sample_time is None else f"$T$ = {1e3 * float(sample_time):g} ms"
    _region(ax, 0.0, 0.76, edge, 2.95, "Arduino, once every $T$")
    r_in = point(ax, "reference", 0.03, y_top, dot=False)
    s = summing_junction(ax, "error", x_s, y_top, {"left": "+", "bottom": "-"})
    c = block(ax, "C", 1.95, y_top, "$C(z)$", w=0.62, h=0.5, caption="discrete PID")
    z = block(ax, "ZOH", x_r, y_mid, "ZOH", w=0.55, h=0.5, caption="zero-order\nhold", caption_at="left")
    g = block(ax, "G", x_r, y_low, "$G(s)$", w=0.62, h=0.5, caption="robot", caption_at="right")
    b = point(ax, "branch", x_s, y_low)
    out = point(ax, "tilt", 0.03, y_low, dot=False)
    smp = block(ax, "sampler", x_s, y_s, "", w=0.36, h=0.36)
    ax.patches[-1].set_edgecolor("none")
    for xs, ys in (([x_s, x_s], [y_s - 0.18, y_s - 0.07]), ([x_s, x_s - 0.15], [y_s - 0.07, y_s + 0.13]),
                   ([x_s, x_s], [y_s + 0.1, y_s + 0.18])):
        ax.plot(xs, ys, color=_LINE, lw=1.2, gid="sampler-switch", solid_capstyle="butt")
    ax.text(x_s - 0.24, y_s, t_label, ha="right", va="center", fontsize=_FONT, gid="text:sampler")
    arrow(ax, r_in, s, _h(r_in, s, "right"), "$r[k]$", "reference")
    arrow(ax, s, c, _h(s, c), "$e[k]$", "error")
    arrow(ax, c, z, [c.port("right"), (x_r, y_top), z.port("top")], "$u[k]$", "wheel speed")
    arrow(ax, z, g, _h(z, g, "bottom", "top"), "$u(t)$", "held", side="right")
    arrow(ax, g, out, [g.port("left"), (b.x, y_low), out.port("right")], r"$\theta_p(t)$", "tilt")
    arrow(ax, b, smp, _h(b, smp, "top", "bottom"))
    arrow(ax, smp, s, _h(smp, s, "top", "bottom"), r"$\theta_p[k] = \theta_p(kT)$", None, side="right")
    return fig


def firmware_cascade() -> Any:
    """Chapter 7's loop: the thesis's ``loop()``, the speed PID around the balancing PID, as the mirror runs it.

    Drawn top to bottom to fit :data:`~coursekit.views.figures.style.WIDTH_IN`: the forward path
    down the left (throttle to the body), the tilt's feedback up the middle (IMU, complementary
    filter, into the stability PID's junction), the speed's up the right (speed estimate,
    low-pass filter, into the speed PID's junction). The motor branch's line crosses the IMU's
    (the cascade cannot be drawn flat); the dashed box is what runs on the Arduino.
    """
    lift = -1.05                                   # the rows below, from the body (bottom) to the throttle (top)
    fig, ax = _axes(style.WIDTH_IN, 7.4 + lift)
    x_f, x_m, x_s = 1.62, 2.95, 4.13
    y_v, y_sp, y_a, y_st, y_set, y_mb, y_step, y_body = (y + lift for y in (6.5, 5.9, 5.05, 4.5, 3.7, 3.15, 2.45, 1.55))
    y_cf, y_est, y_filt, y_top, y_box = 3.7 + lift, 4.55 + lift, 6.0 + lift, 7.3 + lift, 2.95 + lift
    _region(ax, 0.0, y_box, style.WIDTH_IN, 6.85 + lift, "")
    ax.texts[-1].remove()
    ax.text(style.WIDTH_IN - _GAP, 6.85 + lift - _GAP, "Arduino, loop() once every period", ha="right", va="top",
            fontsize=_FONT, color=_GREY, gid="region")
    r_in = point(ax, "throttle", x_f, y_top, dot=False)
    s_v = summing_junction(ax, "speed error", x_f, y_v, {"top": "+", "right": "-"})
    pid_v = block(ax, "speed PID", x_f, y_sp, "speed PID\nspeed_pid", w=1.0, h=0.5,
                  caption="outer loop,\n$\\pm$angleLimit", caption_at="left")
    s_a = summing_junction(ax, "angle error", x_f, y_a, {"top": "+", "right": "-"})
    pid_a = block(ax, "stability PID", x_f, y_st, "stability PID\nstability_pid", w=1.05, h=0.5,
                  caption="inner loop,\nbalancing", caption_at="left")
    mot = block(ax, "setSpeedMotor", x_f, y_set, "setSpeedMotor\n$\\pm$MAX_ACCEL", w=1.2, h=0.5,
                caption="speed within\n$\\pm$MAX_SPEED", caption_at="left")
    b_m = point(ax, "motor branch", x_f, y_mb)
    step = block(ax, "steppers", x_f, y_step, "stepper\nmotors", w=0.85, h=0.5)
    body = block(ax, "body", x_f, y_body, "body\n(chassis,\nwheels)", w=0.9, h=0.66)
    imu = block(ax, "IMU", x_m, y_body, "IMU\nMPU-6050", w=0.9, h=0.5)
    cf = block(ax, "complementary filter", x_m, y_cf, "complementary\nfilter, Eq. (103)\ncompute_angle",
               w=1.3, h=0.62)
    b_a = point(ax, "angle branch", x_m, y_est)
    est = block(ax, "speed estimate", x_s, y_est, "speed estimate\n$-\\bar v_m + \\dot{\\hat\\theta}_p$",
                w=1.28, h=0.6)
    filt = block(ax, "speed filter", x_s, y_filt, "low-pass\nfilter", w=0.85, h=0.5)
    arrow(ax, r_in, s_v, _h(r_in, s_v, "bottom", "top"), None, "throttle", side="left")
    arrow(ax, s_v, pid_v, _h(s_v, pid_v, "bottom", "top"))
    arrow(ax, pid_v, s_a, _h(pid_v, s_a, "bottom", "top"), None, "target_angle", side="left")
    arrow(ax, s_a, pid_a, _h(s_a, pid_a, "bottom", "top"))
    arrow(ax, pid_a, mot, _h(pid_a, mot, "bottom", "top"), None, "control_output", side="right")
    arrow(ax, mot, step, [mot.port("bottom"), (x_f, y_mb), step.port("top")], None, "step rate", side="left")
    arrow(ax, step, body, _h(step, body, "bottom", "top"), r"$\dot\varphi$", "wheel rate", side="left")
    arrow(ax, body, imu, _h(body, imu), r"$\theta_p$", None)
    arrow(ax, imu, cf, _h(imu, cf, "top", "bottom"), None, "ay, az, gx", side="right")
    arrow(ax, cf, s_a, [cf.port("top"), (x_m, y_a), s_a.port("right")],
          r"$\hat\theta_p$", "current_angle", at=1, side="below")
    arrow(ax, b_a, est, _h(b_a, est))
    arrow(ax, b_m, est, [b_m.port("right"), (x_m, y_mb), (x_s, y_mb), est.port("bottom")],
          None, "speed_motor", at=1, side="above")
    arrow(ax, est, filt, [est.port("top"), (x_s, y_a + 0.12), filt.port("bottom")], None, "estimated_speed",
          at=1, side="left")                     # the word above the tilt's corner
    arrow(ax, filt, s_v, [filt.port("top"), (x_s, y_v), s_v.port("right")], None, "speed_filtered", at=1,
          side="below")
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
    fig, ax = _axes(style.WIDTH_IN, 2.75)
    width = lambda text: _size(ax, text)[0]  # noqa: E731
    height = lambda text: _size(ax, text)[1]  # noqa: E731
    y2 = 0.62
    y1 = y2 + max(1.45, 0.3 + 0.62 + height(measured[1]) + 0.25)
    x_c, x_v, h = 0.1, 4.05, 0.55
    _resize(fig, ax, style.WIDTH_IN, y1 + h / 2 + 2 * _GAP + height(state) + 0.05)
    wg = max(width(plant) + 0.36, 1.0)
    west = max(width(str(estimator)) + 0.36, 1.0)
    k = block(ax, "gain", 1.25, y2, gain, w=0.62, h=h, caption=gain_caption)
    corner = point(ax, "u", x_c, y1, dot=False)
    z = block(ax, "ZOH", 1.7, y1, str(hold), w=0.62, h=h)
    g = block(ax, "robot", 3.0, y1, plant, w=wg, h=h, caption=plant_caption)
    est = block(ax, "estimator", 3.0, y2, str(estimator), w=west, h=h, caption=estimator_caption)
    b_u = point(ax, "u branch", 1.22, y1)
    y_m = min(y1 - h / 2 - 2 * _GAP - height(plant_caption) - 0.12, (y1 + y2) / 2 + 0.1)
    arrow(ax, k, z, [k.port("left"), (corner.x, y2), (corner.x, y1), z.port("left")],
          command[0], command[1].replace(" ", "\n", 1), at=2, side="above")
    arrow(ax, z, g, _h(z, g), held)
    arrow(ax, g, est, [g.port("right"), (x_v, y1), (x_v, y2), est.port("right")],
          measured[0], measured[1], at=1, side="right")
    arrow(ax, b_u, est, [b_u.port("bottom"), (b_u.x, y_m), (est.x - 0.35, y_m),
                         (est.x - 0.35, est.port("top")[1])])
    arrow(ax, est, k, _h(est, k, "left", "right"), estimate)
    ax.text(g.x, y1 + h / 2 + _GAP, state, ha="center", va="bottom", fontsize=_FONT, gid="state")
    return fig


def _continuous_state_feedback(gain: str, gain_caption: str, plant: str, plant_caption: str, state: str,
                               command: tuple[str, str], reference: tuple[str, str],
                               output: tuple[str, str, str] | None, measured: tuple[str, str]) -> Any:
    fig, ax = _axes(style.WIDTH_IN, 2.6)
    width = lambda text: _size(ax, text)[0]  # noqa: E731
    height = lambda text: _size(ax, text)[1]  # noqa: E731
    h, pad = 0.55, 0.18
    two = lambda text: text.replace(" ", "\n", 1)  # noqa: E731
    y2 = 0.1 + height(gain_caption) + _GAP + h / 2
    y1 = y2 + 1.35
    y_state = y1 + h / 2 + 2 * _GAP + height(plant_caption)
    _resize(fig, ax, style.WIDTH_IN, y_state + height(state) + 0.05)
    x_in = 0.03
    nx = x_in + width(reference[0]) + pad + 0.22
    sx = nx + 0.22 + 0.2 + _R
    gw = max(width(plant) + 0.36, 1.0)
    gx = sx + _R + max(width(command[0]), width(two(command[1]))) + pad + gw / 2
    bx = gx + gw / 2 + 0.13
    r_in = point(ax, "reference", x_in, y1, dot=False)
    nbar = block(ax, "reference gain", nx, y1, reference[1], w=0.44, h=h, caption=two("reference gain"))
    s = summing_junction(ax, "sum", sx, y1, {"left": "+", "bottom": "-"})
    g = block(ax, "plant", gx, y1, plant, w=gw, h=h, caption=plant_caption, caption_at="above")
    b = point(ax, "state branch", bx, y1)
    k = block(ax, "gain", gx, y2, gain, w=0.62, h=h, caption=gain_caption)
    arrow(ax, r_in, nbar, _h(r_in, nbar, "right"), reference[0])
    arrow(ax, nbar, s, _h(nbar, s))
    arrow(ax, s, g, _h(s, g), command[0], two(command[1]))
    if output is not None:
        c = block(ax, "C", bx + 0.2 + 0.22, y1, output[1], w=0.44, h=h)
        ox = c.x + 0.22 + max(width(output[0]), width(two(output[2]))) + pad
        out = point(ax, "output", ox, y1, dot=False)
        arrow(ax, g, c, [g.port("right"), (b.x, y1), c.port("left")], None, None)
        arrow(ax, c, out, _h(c, out, "right"), output[0], two(output[2]))
    arrow(ax, b, k, [b.port("bottom"), (b.x, y2), k.port("right")], measured[0], measured[1], at=0,
          side="left", word_side="right")
    arrow(ax, k, s, [k.port("left"), (s.x, y2), s.port("bottom")], "$Kx$", None, at=0, side="above")
    ax.text(g.x, y_state, state, ha="center", va="bottom", fontsize=_FONT, gid="state")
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
    fig, ax = _axes(style.WIDTH_IN, 3.1)
    y1, y2, xc = 2.65, 0.8, 2.45
    top_in = point(ax, "wheel speed", 0.03, y1, dot=False)
    nl = block(ax, "nonlinear", xc, y1, "nonlinear robot, Eqs. (43)$-$(44),\nwith $\\sin\\theta_p$, "
               "$\\cos\\theta_p$, $\\dot\\theta_p^2$", w=2.45, h=0.62)
    top_out = point(ax, "tilt", style.WIDTH_IN - 0.03, y1, dot=False)
    low_in = point(ax, "wheel speed (s)", 0.03, y2, dot=False)
    g = block(ax, "G", xc, y2, r"$G(s) = \dfrac{-(\mathbb{C} + \mathbb{D})\,s}"
              r"{(\mathbb{A} + \mathbb{E})\,s^2 - \mathbb{B}}$", w=1.7, h=0.62,
              caption="linear plant, Eqs. (60)$-$(61), the sign of\nEq. (58) corrected; numbers: Eq. (64)")
    low_out = point(ax, "tilt (s)", style.WIDTH_IN - 0.03, y2, dot=False)
    arrow(ax, top_in, nl, _h(top_in, nl, "right"), r"$\dot\theta_r(t)$", "wheel\nspeed")
    arrow(ax, nl, top_out, _h(nl, top_out, "right", "left"), r"$\theta_p(t)$", "tilt")
    arrow(ax, low_in, g, _h(low_in, g, "right"), r"$s\Theta_r(s)$", "wheel\nspeed")
    arrow(ax, g, low_out, _h(g, low_out, "right", "left"), r"$\Theta_p(s)$", "tilt")
    head = ax.annotate("", xy=g.port("top"), xytext=nl.port("bottom"), zorder=1,
                       arrowprops=dict(arrowstyle="-|>", color="0.45", lw=1.2, linestyle="--",
                                       shrinkA=0, shrinkB=0, mutation_scale=12))
    head.set_gid("step:arrow")
    ym = (nl.port("bottom")[1] + g.port("top")[1]) / 2
    ax.text(xc - 0.12, ym, "linearize about $\\theta_p = 0$,\nEqs. (45)$-$(47):\n"
            "$\\sin\\theta_p \\approx \\theta_p$\n$\\cos\\theta_p \\approx 1$\n"
            "$\\dot\\theta_p^2 \\approx 0$", ha="right", va="center", fontsize=_FONT,
            gid="step:linearize")
    ax.text(xc + 0.12, ym, "Laplace, zero initial\nstate, Eqs. (57)$-$(58);\n"
            "eliminate $T_r$,\n$X = R\\,\\Theta_r$, Eq. (59)", ha="left", va="center",
            fontsize=_FONT, gid="step:laplace")
    return fig
