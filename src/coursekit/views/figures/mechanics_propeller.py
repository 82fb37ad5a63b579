"""Drawings of the propeller pendulum (chapter 11): a sketch of the machine and a free-body diagram.

Both use the symbols of the notation page (``book/notation.md``, "Propeller pendulum"):
the arm of length $L$ and mass $m$ (rod plus motor) hangs from a pivot; $\\theta$ is measured
from the hanging position, positive counter-clockwise in the drawing; the propeller at the tip
pushes perpendicular to the arm, in the direction of increasing $\\theta$, with the torque
$T_v = K V$ (Eq. (3)); gravity pulls the tip mass down, a torque $T_g = m g L\\sin\\theta$ that
restores; viscous friction $\\tau = -c\\,\\dot\\theta$ (Eq. (4)) opposes the motion.

Every force arrow is an ``Annotation`` whose ``gid`` names it (``"thrust"``, ``"weight"``,
``"reaction"``) with its tail at ``xyann`` and its head at ``xy``, so a test can read what is
drawn and in which direction. Figures are matplotlib (imported when a figure is drawn).
"""

from __future__ import annotations

import math
from typing import Any

from coursekit.validators import real
from coursekit.views.figures.style import WIDTH_IN

__all__ = ["arm_geometry", "free_body_diagram", "propeller_sketch"]

#: The angle at which the arm is drawn (degrees): large enough to read, inside the report's range.
DRAW_ANGLE_DEG = 35.0


def _plt() -> Any:
    import matplotlib.pyplot as plt

    return plt


def arm_geometry(angle_deg: float = DRAW_ANGLE_DEG, length: float = 1.0) -> dict[str, tuple[float, float]]:
    """Pivot, tip and the unit vectors of the drawing: the tip is at ``L (sin theta, -cos theta)``.

    ``along`` points from the pivot to the tip; ``thrust`` is perpendicular to the arm, towards
    increasing ``theta`` (``(cos theta, sin theta)``).
    """
    a = math.radians(real("angle_deg", angle_deg))
    if not 0.0 < a < math.pi / 2:
        raise ValueError(f"angle_deg must be in (0, 90) degrees to be drawn, got {angle_deg!r}")
    L = real("length", length)
    along = (math.sin(a), -math.cos(a))
    return {"pivot": (0.0, 0.0), "tip": (L * along[0], L * along[1]), "along": along,
            "thrust": (math.cos(a), math.sin(a))}


def _head() -> Any:
    """The filled arrow head of the robot's drawings (:class:`~coursekit.views.figures.mechanics_robot.FilledHead`)."""
    from coursekit.views.figures.mechanics_robot import FilledHead

    return FilledHead()


def _arrow(ax: Any, tail: tuple[float, float], head: tuple[float, float], gid: str, color: str,
           lw: float = 2.2) -> Any:
    ann = ax.annotate("", xy=head, xytext=tail, arrowprops={"arrowstyle": _head(), "color": color, "lw": lw,
                                                             "mutation_scale": 18, "shrinkA": 0, "shrinkB": 0})
    ann.set_gid(gid)
    return ann


def _label(ax: Any, xy: tuple[float, float], text: str, gid: str, **kw: Any) -> Any:
    t = ax.text(xy[0], xy[1], text, fontsize=kw.pop("fontsize", 13), **kw)
    t.set_gid(gid)
    return t


def _frame(ax: Any) -> None:
    ax.set_aspect("equal")
    ax.set_xlim(-0.75, 1.35)
    ax.set_ylim(-1.35, 0.35)
    ax.axis("off")


def _pivot_and_arm(ax: Any, g: dict[str, tuple[float, float]]) -> None:
    from matplotlib.patches import Circle, Polygon

    (x, y) = g["tip"]
    ax.add_patch(Polygon([(-0.12, 0.12), (0.12, 0.12), (0.0, 0.0)], closed=True, color="0.55"))
    ax.plot([-0.2, 0.2], [0.12, 0.12], color="0.3", lw=3)
    ax.plot([0.0, x], [0.0, y], color="0.15", lw=5, solid_capstyle="round", gid="arm")
    ax.add_patch(Circle((0.0, 0.0), 0.03, color="k", zorder=5))
    ax.add_patch(Circle((x, y), 0.07, color="C0", zorder=4, gid="motor"))


def _angle_arc(ax: Any, angle_deg: float, radius: float = 0.42) -> None:
    from matplotlib.patches import Arc

    ax.plot([0.0, 0.0], [0.0, -1.15], color="0.4", lw=1, ls="--", gid="vertical")
    ax.add_patch(Arc((0.0, 0.0), 2 * radius, 2 * radius, theta1=-90.0, theta2=-90.0 + angle_deg, color="k", lw=1.2))
    mid = math.radians(-90.0 + angle_deg / 2)
    _label(ax, (1.28 * radius * math.cos(mid), 1.28 * radius * math.sin(mid)), r"$\theta$", "theta",
           ha="center", va="center")


def propeller_sketch(angle_deg: float = DRAW_ANGLE_DEG) -> Any:
    """The machine: pivot, arm of length $L$ at the angle $\\theta$ from the hanging position, the
    motor and propeller (mass $m$ with the arm) at the tip, and the thrust that lifts it."""
    plt = _plt()
    g = arm_geometry(angle_deg)
    fig, ax = plt.subplots(figsize=(WIDTH_IN, 4.2), layout="constrained")
    _pivot_and_arm(ax, g)
    _angle_arc(ax, angle_deg)
    (x, y), (ax_, ay_), (tx, ty) = g["tip"], g["along"], g["thrust"]
    # the propeller: a short bar along the arm's direction, centred on the motor axis
    ax.plot([x - 0.15 * ax_, x + 0.15 * ax_], [y - 0.15 * ay_, y + 0.15 * ay_], color="C1", lw=4, gid="propeller")
    _arrow(ax, (x + 0.08 * tx, y + 0.08 * ty), (x + 0.5 * tx, y + 0.5 * ty), "thrust", "C3")
    _label(ax, (x + 0.5 * tx - 0.1, y + 0.5 * ty + 0.06), "thrust\n(torque $T_v = K V$)", "thrust-label",
           color="C3", fontsize=11)
    # the length, as a dimension line offset from the arm
    off = (-0.1 * tx, -0.1 * ty)
    ax.annotate("", xy=(x + off[0], y + off[1]), xytext=off,
                arrowprops={"arrowstyle": "<->", "color": "0.3", "lw": 1}).set_gid("length")
    _label(ax, (0.68 * x - 0.24 * tx, 0.68 * y - 0.24 * ty), "$L$", "L")
    _label(ax, (x + 0.13, y - 0.15), "$m$ (arm + motor)", "m", fontsize=11)
    _label(ax, (0.06, 0.15), "pivot", "pivot", fontsize=11)
    ax.set_title("The propeller pendulum", fontsize=12)
    _frame(ax)
    return fig


def free_body_diagram(angle_deg: float = DRAW_ANGLE_DEG) -> Any:
    """The arm alone, with every force and torque about the pivot and the sign convention.

    Weight $m g$ down at the tip (mass at the tip, as the report takes it); thrust
    perpendicular to the arm, towards increasing $\\theta$; the pivot's reaction $R$ (it
    passes through the pivot, so it has no torque there); the friction torque
    $\\tau = -c\\dot\\theta$ at the pivot, drawn against a positive $\\dot\\theta$; and Euler's
    law about the pivot that collects the torques.
    """
    plt = _plt()
    from matplotlib.patches import FancyArrowPatch

    g = arm_geometry(angle_deg)
    fig, ax = plt.subplots(figsize=(WIDTH_IN, 4.4), layout="constrained")
    (x, y), (tx, ty) = g["tip"], g["thrust"]
    ax.plot([0.0, x], [0.0, y], color="0.15", lw=5, solid_capstyle="round", gid="arm")
    ax.plot([0.0], [0.0], "o", color="k", ms=7)
    ax.plot([x], [y], "o", color="C0", ms=12)
    _angle_arc(ax, angle_deg)
    _arrow(ax, (x, y), (x + 0.5 * tx, y + 0.5 * ty), "thrust", "C3")
    _label(ax, (x + 0.52 * tx + 0.03, y + 0.52 * ty), "$F = K V / L$\n(torque $T_v = K V$)", "thrust-label",
           color="C3", fontsize=11)
    _arrow(ax, (x, y), (x, y - 0.44), "weight", "C2")
    _label(ax, (x + 0.05, y - 0.42), "$m g$\n(torque $T_g = m g L \\sin\\theta$)", "weight-label",
           color="C2", fontsize=11)
    _arrow(ax, (-0.38, 0.0), (0.0, 0.0), "reaction", "0.35", lw=1.6)
    _label(ax, (-0.62, 0.06), "$R$ (pivot)", "reaction-label", color="0.35", fontsize=11)
    # friction torque at the pivot: clockwise, against theta' > 0 (counter-clockwise)
    # drawn from left to right over the top of the pivot: a clockwise turn
    ax.add_patch(FancyArrowPatch((-0.17, 0.12), (0.17, 0.12), connectionstyle="arc3,rad=-0.6", arrowstyle=_head(),
                                 mutation_scale=14, color="C4", lw=1.6, gid="friction"))
    _label(ax, (0.2, 0.2), r"$\tau = -c\,\dot\theta$", "friction-label", color="C4", fontsize=12)
    # the sign convention: positive theta is counter-clockwise
    conv = FancyArrowPatch((1.2, -0.25), (1.2, 0.1), connectionstyle="arc3,rad=0.5", arrowstyle=_head(),
                           mutation_scale=12, color="k", lw=1.0, gid="positive-theta")
    ax.add_patch(conv)
    _label(ax, (0.72, -0.12), r"$+\theta,\ +M$", "convention", fontsize=11)
    _label(ax, (-0.72, -1.25), r"$J\ddot\theta = T_v + \tau - T_g$", "euler", fontsize=12)
    ax.set_title("Free-body diagram of the arm", fontsize=12)
    _frame(ax)
    return fig
