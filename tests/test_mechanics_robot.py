"""The robot's drawings (coursekit.views.figures.mechanics_robot): what is drawn matches
the course's sign conventions (x right, y up, theta_p, theta_r and torques clockwise; the
axle forces positive on the chassis and reversed on the wheel) and the parameters' sizes."""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402
from matplotlib.patches import Circle, Polygon  # noqa: E402

from coursekit.params import TwoWheeledPendulumParams  # noqa: E402
from coursekit.views.figures import mechanics_robot as mr  # noqa: E402


def _arrows(fig) -> dict[str, object]:
    ax = fig.axes[0]
    return {t.get_gid(): t for t in ax.texts if (t.get_gid() or "").split(":")[0] in ("force", "torque", "coord")}


def _labels(fig) -> dict[str, str]:
    ax = fig.axes[0]
    return {t.get_gid()[len("label:"):]: t.get_text() for t in ax.texts
            if (t.get_gid() or "").startswith("label:")}


def _direction(arrow) -> tuple[float, float]:
    (hx, hy), (tx, ty) = arrow.xy, arrow.xyann
    return hx - tx, hy - ty


def _turn(arrow) -> str:
    """'cw' or 'ccw': the sense in which a curved arrow runs round its centre."""
    cx, cy = arrow.centre
    (tx, ty), (hx, hy) = arrow.xyann, arrow.xy
    cross = (tx - cx) * (hy - cy) - (ty - cy) * (hx - cx)
    return "ccw" if cross > 0 else "cw"


def _sense(vector: tuple[float, float]) -> str:
    dx, dy = vector
    if abs(dx) > 10 * abs(dy):
        return "+x" if dx > 0 else "-x"
    if abs(dy) > 10 * abs(dx):
        return "+y" if dy > 0 else "-y"
    return "oblique"


@pytest.fixture(scope="module")
def figures():
    figs = {"sketch": mr.robot_sketch(), "wheel": mr.wheel_fbd(), "chassis": mr.chassis_fbd()}
    yield figs
    for f in figs.values():
        plt.close(f)


def test_wheel_forces_and_torque_follow_the_conventions(figures):
    fig = figures["wheel"]
    arrows, labels = _arrows(fig), _labels(fig)
    expected = {"force:H_D": "-x", "force:P_D": "-y", "force:m_r g": "-y", "force:H_fD": "+x",
                "force:N_D": "+y"}
    for gid, sense in expected.items():
        assert _sense(_direction(arrows[gid])) == sense, gid
    assert _turn(arrows["torque:C_D"]) == "cw"
    assert _turn(arrows["coord:theta_r"]) == "cw"
    assert labels == {"H_D": "$H_D$", "P_D": "$P_D$", "m_r g": "$m_r g$", "H_fD": "$H_{fD}$",
                      "N_D": "$N_D$", "C_D": "$C_D$", "theta_r": r"$\theta_r$", "R": "$R$"}
    # friction acts at the contact point, a radius below the axle; the chassis's forces at the axle
    R = TwoWheeledPendulumParams().R
    assert arrows["force:H_fD"].xyann == pytest.approx((0.0, -R))
    assert arrows["force:H_D"].xyann == pytest.approx((0.0, 0.0))
    (wheel,) = [p for p in fig.axes[0].patches if isinstance(p, Circle)]
    assert wheel.get_radius() == pytest.approx(R)


def test_chassis_forces_are_the_wheel_forces_reversed(figures):
    chassis, wheel = _arrows(figures["chassis"]), _arrows(figures["wheel"])
    assert _sense(_direction(chassis["force:H"])) == "+x"
    assert _sense(_direction(chassis["force:P"])) == "+y"
    assert _sense(_direction(chassis["force:m_p g"])) == "-y"
    for a, b in (("force:H", "force:H_D"), ("force:P", "force:P_D")):
        da, db = _direction(chassis[a]), _direction(wheel[b])
        assert da[0] * db[0] + da[1] * db[1] < 0, (a, b)  # opposite (Newton's third law)
    # the motors' reaction on the chassis turns the other way from C_D on the wheel
    assert _turn(chassis["torque:C"]) == "ccw" and _turn(wheel["torque:C_D"]) == "cw"
    assert _turn(chassis["coord:theta_p"]) == "cw"
    assert _labels(figures["chassis"])["C"] == "$C_D + C_E$"
    assert _labels(figures["chassis"])["H"] == "$H_D + H_E$"


def test_weight_acts_at_the_centre_of_mass_of_the_tilted_chassis(figures):
    p = TwoWheeledPendulumParams()
    tilt = math.radians(mr.DEFAULT_TILT_DEG)
    weight = _arrows(figures["chassis"])["force:m_p g"]
    assert weight.xyann == pytest.approx((p.l * math.sin(tilt), p.l * math.cos(tilt)))


def test_sketch_shows_the_coordinates_to_scale(figures):
    fig = figures["sketch"]
    labels = set(_labels(fig).values())
    assert {"$x$", r"$\theta_p$", r"$\theta_r$", "$R$", "$l$", "$+x$", "$+y$"} <= labels
    arrows = _arrows(fig)
    assert _sense(_direction(arrows["coord:x"])) == "+x"
    assert _sense(_direction(arrows["coord:+y"])) == "+y"
    assert _turn(arrows["coord:theta_p"]) == "cw" and _turn(arrows["coord:theta_r"]) == "cw"
    p = TwoWheeledPendulumParams()
    (wheel,) = [q for q in fig.axes[0].patches if isinstance(q, Circle)]
    assert wheel.get_radius() == pytest.approx(p.R)
    (chassis,) = [q for q in fig.axes[0].patches if isinstance(q, Polygon)]
    xy = chassis.get_xy()[:4]
    sides = sorted(math.dist(xy[i], xy[(i + 1) % 4]) for i in range(4))
    assert sides == pytest.approx([p.L, p.L, p.H, p.H])
    # the x arrow reaches the axle, the wheel's centre
    assert arrows["coord:x"].xy[0] == pytest.approx(wheel.center[0])


def test_a_negative_tilt_reverses_the_tilt_arrow_and_sizes_follow_the_parameters():
    fig = mr.chassis_fbd(tilt_deg=-10.0)
    assert _turn(_arrows(fig)["coord:theta_p"]) == "ccw"
    plt.close(fig)
    big = TwoWheeledPendulumParams(R=0.08)
    fig = mr.wheel_fbd(big)
    (wheel,) = [q for q in fig.axes[0].patches if isinstance(q, Circle)]
    assert wheel.get_radius() == pytest.approx(0.08)
    plt.close(fig)


def test_the_convention_check_can_fail():
    fig = plt.figure()
    ax = fig.add_subplot()
    ann = ax.annotate("", xy=(1.0, 0.0), xytext=(0.0, 0.0), gid="force:H_D")
    assert _sense(_direction(ann)) == "+x"   # a wheel drawn like this would fail the -x check
    ann.centre = (0.0, 1.0)
    assert _turn(ann) == "ccw"
    plt.close(fig)


def test_small_angle_sketch_draws_the_rules_where_they_enter():
    p = TwoWheeledPendulumParams()
    tilt = math.radians(25.0)
    fig = mr.small_angle_sketch(tilt_deg=25.0)
    try:
        arrows, labels = _arrows(fig), _labels(fig)
        assert labels["l sin"] == r"$l\sin\theta_p \approx l\,\theta_p$"
        assert labels["l cos"] == r"$l\cos\theta_p \approx l$"
        assert labels["m_p g"] == "$m_p g$" and labels["theta_p"] == r"$\theta_p$" and labels["l"] == "$l$"
        # the horizontal offset runs right from the vertical through the axle to the centre of mass,
        # the height runs up, the weight down, and the tilt is clockwise
        off, height, weight = arrows["coord:l sin"], arrows["coord:l cos"], arrows["force:m_p g"]
        assert _sense(_direction(off)) == "+x" and _sense(_direction(height)) == "+y"
        assert _sense(_direction(weight)) == "-y"
        assert _turn(arrows["coord:theta_p"]) == "cw"
        com = (p.l * math.sin(tilt), p.l * math.cos(tilt))
        assert off.xy == pytest.approx(com) and off.xyann[0] == pytest.approx(0.0)
        assert _direction(height)[1] == pytest.approx(p.l * math.cos(tilt))
        assert weight.xyann == pytest.approx(com)
        note = [t.get_text() for t in fig.axes[0].texts if t.get_gid() == "note:gravity"][0]
        assert r"\approx \mathbb{B}\,\theta_p" in note and "Eq. (51)" in note and r"\dot\theta_p^2 \approx 0" in note
        # the error panel: each rule's relative error, growing with the tilt, the thesis's range marked
        err = {ln.get_gid(): ln for ln in fig.axes[1].lines}
        deg, sin_err = err["error:sin"].get_data()
        at10 = sin_err[list(deg).index(10.0)]
        assert at10 == pytest.approx(100 * (math.radians(10) / math.sin(math.radians(10)) - 1), rel=1e-9)
        assert all(b > a for a, b in zip(sin_err, sin_err[1:]))
        assert err["range"].get_xdata()[0] == pytest.approx(10.0)
    finally:
        plt.close(fig)


def test_small_angle_sketch_refuses_bad_angles():
    with pytest.raises(ValueError, match="tilt_deg"):
        mr.small_angle_sketch(tilt_deg=0.0)
    with pytest.raises(ValueError, match="source_range_deg"):
        mr.small_angle_sketch(source_range_deg=95.0)


@pytest.mark.parametrize("draw", [mr.robot_sketch, mr.wheel_fbd, mr.chassis_fbd, mr.small_angle_sketch],
                         ids=["robot_sketch", "wheel_fbd", "chassis_fbd", "small_angle_sketch"])
def test_each_drawing_reads_on_a_phone_without_collisions(draw):
    """As the chapters draw them (Table 3's robot): every text at 9 CSS px or more on a phone,
    no text crossed by an arrow, a line or an outline (coursekit.views.figure_log)."""
    from coursekit.views.figure_log import figure_problems, measure

    fig = draw(TwoWheeledPendulumParams())
    try:
        record = measure(fig)
        assert figure_problems(record) == []
        assert record.natural_px[0] <= 100 * 5.0   # one column: no wider than style.WIDTH_IN's crop
    finally:
        plt.close(fig)


def test_the_filled_head_is_matplotlibs_with_its_closing_vertex_on_the_head():
    """FilledHead draws "-|>", but its head's CLOSEPOLY vertex is the head's first point, not
    the (0, 0) that a path test would read as a segment to the canvas's corner."""
    from matplotlib.patches import ArrowStyle
    from matplotlib.path import Path

    line = Path([(100.0, 100.0), (200.0, 100.0)])
    ours, fills = mr.FilledHead()(line, 14.0, 2.0)
    theirs, their_fills = ArrowStyle("-|>")(line, 14.0, 2.0)
    assert fills == their_fills
    for a, b in zip(ours, theirs, strict=True):
        codes = None if a.codes is None else list(a.codes)
        assert codes == (None if b.codes is None else list(b.codes))
        n = len(a.vertices) - (1 if codes and codes[-1] == Path.CLOSEPOLY else 0)
        assert a.vertices[:n].tolist() == b.vertices[:n].tolist()
    head = ours[-1]
    assert head.codes[-1] == Path.CLOSEPOLY and head.vertices[-1].tolist() == head.vertices[0].tolist()
