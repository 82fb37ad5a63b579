"""The propeller pendulum's drawings (coursekit.views.figures.mechanics_propeller) show what
chapter 11 says they show: the notation page's symbols, and the forces pointing the right way."""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.patches import FancyArrowPatch  # noqa: E402
from matplotlib.text import Annotation  # noqa: E402

from coursekit.views.figures.mechanics_propeller import (  # noqa: E402
    DRAW_ANGLE_DEG,
    arm_geometry,
    free_body_diagram,
    propeller_sketch,
)


def _texts(fig) -> list[str]:
    return [t.get_text() for ax in fig.axes for t in ax.texts if t.get_text()]


def _arrows(fig) -> dict[str, np.ndarray]:
    """gid -> direction (head - tail) of every force arrow drawn as an annotation."""
    out = {}
    for ax in fig.axes:
        for t in ax.texts:
            if isinstance(t, Annotation) and t.get_gid():
                out[t.get_gid()] = np.subtract(t.xy, t.xyann)
    return out


def _turn(fig, gid: str) -> float:
    """Sense of a curved arrow (>0 counter-clockwise): the cross product of its Bezier legs
    (start -> control point -> end) in data coordinates."""
    (patch,) = [p for ax in fig.axes for p in ax.patches if isinstance(p, FancyArrowPatch) and p.get_gid() == gid]
    fig.canvas.draw()
    a, c, b = patch.get_path().vertices[:3]
    (ux, uy), (vx, vy) = c - a, b - c
    return ux * vy - uy * vx


@pytest.fixture(scope="module")
def sketch():
    fig = propeller_sketch()
    yield fig
    plt.close(fig)


@pytest.fixture(scope="module")
def fbd():
    fig = free_body_diagram()
    yield fig
    plt.close(fig)


def test_sketch_names_the_notation_symbols(sketch) -> None:
    text = " ".join(_texts(sketch))
    for symbol in (r"$\theta$", "$L$", "$m$", "$T_v = K V$", "pivot"):
        assert symbol in text, symbol


def test_thrust_is_perpendicular_to_the_arm_towards_increasing_theta(sketch, fbd) -> None:
    g = arm_geometry()
    a = math.radians(DRAW_ANGLE_DEG)
    assert np.allclose(g["tip"], (math.sin(a), -math.cos(a)))
    for fig in (sketch, fbd):
        d = _arrows(fig)["thrust"]
        assert abs(np.dot(d, g["along"])) < 1e-9 * np.linalg.norm(d)
        # torque about the pivot: r x F > 0, i.e. it turns the arm towards +theta
        r = np.asarray(g["tip"])
        assert r[0] * d[1] - r[1] * d[0] > 0


def test_free_body_diagram_forces_and_torques(fbd) -> None:
    text = " ".join(_texts(fbd))
    for symbol in ("$m g$", r"$T_g = m g L \sin\theta$", r"$\tau = -c\,\dot\theta$", "$R$",
                   r"$J\ddot\theta = T_v + \tau - T_g$", "$F = K V / L$"):
        assert symbol in text, symbol
    arrows = _arrows(fbd)
    w = arrows["weight"]
    assert w[0] == pytest.approx(0.0) and w[1] < 0           # gravity points down
    r = arm_geometry()["tip"]
    assert r[0] * w[1] - r[1] * w[0] < 0                      # a restoring (negative) torque
    (reaction,) = [t for t in fbd.axes[0].texts if t.get_gid() == "reaction"]
    assert np.allclose(reaction.xy, arm_geometry()["pivot"])  # the reaction acts at the pivot
    assert _turn(fbd, "friction") < 0                         # clockwise: against a positive theta'
    assert _turn(fbd, "positive-theta") > 0                   # the sign convention: +theta counter-clockwise


def test_the_drawn_angle_is_checked() -> None:
    with pytest.raises(ValueError, match="angle_deg"):
        arm_geometry(120.0)
    with pytest.raises(ValueError, match="angle_deg"):
        propeller_sketch(-5.0)


def test_text_scan_can_fail() -> None:
    fig, ax = plt.subplots()
    ax.annotate("", xy=(0.0, 1.0), xytext=(0.0, 0.0)).set_gid("weight")
    assert _arrows(fig)["weight"][1] > 0 and "$m g$" not in " ".join(_texts(fig))
    plt.close(fig)


@pytest.mark.parametrize("draw", [propeller_sketch, free_body_diagram], ids=["propeller_sketch", "free_body_diagram"])
def test_each_drawing_reads_on_a_phone_without_collisions(draw) -> None:
    """As chapter 11 draws them: every text at 9 CSS px or more on a phone, and no text crossed
    by an arrow, a line or an outline (coursekit.views.figure_log)."""
    from coursekit.views.figure_log import figure_problems, measure

    fig = draw()
    try:
        record = measure(fig)
        assert figure_problems(record) == []
        assert record.natural_px[0] <= 100 * 5.0   # one column: no wider than style.WIDTH_IN's crop
    finally:
        plt.close(fig)
