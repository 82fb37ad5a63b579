"""The block diagrams (coursekit.views.figures.block_diagrams): each draws the expected blocks and signal
labels, each connection runs from its source element's edge into its target element (direction), and each
diagram, as its chapter draws it, is legible on a phone and free of collisions (figure_log's rules)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from coursekit.design.discretization import THESIS_SAMPLE_TIME  # noqa: E402
from coursekit.views.figure_log import figure_problems, measure  # noqa: E402
from coursekit.views.figures import block_diagrams as bd  # noqa: E402
from coursekit.views.figures import style  # noqa: E402

EXPECTED = {
    "continuous": (
        bd.continuous_loop,
        {"$C(s)$", "$G(s)$", "$R(s)$", "$E(s)$", r"$s\Theta_r(s)$", r"$\Theta_p(s)$", "reference", "error", "tilt"},
        {"reference->error", "error->C", "C->G", "G->tilt", "branch->error"},
    ),
    "sampled": (
        lambda: bd.sampled_loop(0.005),
        {"$C(z)$", "ZOH", "$G(s)$", "$T$ = 5 ms", "$r[k]$", "$e[k]$", "$u[k]$", "$u(t)$", r"$\theta_p(t)$",
         r"$\theta_p[k] = \theta_p(kT)$", "zero-order hold"},
        {"reference->error", "error->C", "C->ZOH", "ZOH->G", "G->tilt", "branch->sampler", "sampler->error"},
    ),
    "cascade": (
        bd.firmware_cascade,
        {"speed PID\nspeed_pid", "stability PID\nstability_pid", "setSpeedMotor\n$\\pm$MAX_ACCEL", "stepper\nmotors",
         "IMU\nMPU-6050", "complementary\nfilter, Eq. (103)\ncompute_angle", "throttle", "target_angle",
         "control_output", "speed_motor", "estimated_speed", "speed_filtered", "current_angle", r"$\hat\theta_p$",
         "ay, az, gx"},
        {"throttle->speed error", "speed error->speed PID", "speed PID->angle error", "angle error->stability PID",
         "stability PID->setSpeedMotor", "setSpeedMotor->steppers", "steppers->body", "body->IMU",
         "IMU->complementary filter", "complementary filter->angle error", "angle branch->speed estimate",
         "motor branch->speed estimate", "speed estimate->speed filter", "speed filter->speed error"},
    ),
    "state feedback": (
        bd.state_feedback_loop,
        {"$-K$", "ZOH", r"$\dot x = A x + B u$", "Kalman filter", "$u[k]$", "$u(t)$", "$y$", r"$\hat x[k]$"},
        {"gain->ZOH", "ZOH->robot", "robot->estimator", "u branch->estimator", "estimator->gain"},
    ),
    "propeller": (
        bd.propeller_loop,
        {"$C(s)$", "$G(s)$", "$R(s)$", "$E(s)$", "$V(s)$", r"$\Theta(s)$", "reference", "error", "motor voltage",
         "arm angle", "measured angle"},
        {"reference->error", "error->C", "C->G", "G->arm angle", "branch->error"},
    ),
    "propeller state feedback": (
        bd.propeller_state_feedback_loop,
        {"$K$", r"$\bar N$", "$C$", r"$\dot x = A x + B u$", "$r$", "$V$", "$x$", r"$\theta$", "$Kx$",
         r"$x = (\theta, \dot\theta)$", "motor voltage", "measured state", "arm angle"},
        {"reference->reference gain", "reference gain->sum", "sum->plant", "plant->C", "C->output",
         "state branch->gain", "gain->sum"},
    ),
    "linearized plant": (
        bd.linearized_plant,
        {r"$\dot\theta_r(t)$", r"$\theta_p(t)$", r"$s\Theta_r(s)$", r"$\Theta_p(s)$", "wheel speed", "tilt"},
        {"wheel speed->nonlinear", "nonlinear->tilt", "wheel speed (s)->G", "G->tilt (s)"},
    ),
}


def _elements(fig):
    """name -> (kind, centre, half-width, half-height) of every drawn block, junction and point."""
    out = {}
    (ax,) = fig.axes
    for p in ax.patches:
        gid = p.get_gid() or ""
        kind, _, name = gid.partition(":")
        if kind == "block":
            x, y = p.get_xy()
            out[name] = ("block", np.array([x + p.get_width() / 2, y + p.get_height() / 2]),
                         p.get_width() / 2, p.get_height() / 2)
        elif kind == "sum":
            out[name] = ("sum", np.array(p.center), p.radius, p.radius)
    for line in ax.lines:
        kind, _, name = (line.get_gid() or "").partition(":")
        if kind == "point":
            out[name] = ("point", np.array([line.get_xdata()[0], line.get_ydata()[0]]), 0.0, 0.0)
    return out


def _on_edge(pt, element, tol=1e-6):
    kind, c, hw, hh = element
    d = np.asarray(pt) - c
    if kind == "sum":
        return abs(np.hypot(*d) - hw) < tol
    if kind == "point":
        return np.hypot(*d) < tol
    inside = abs(d[0]) <= hw + tol and abs(d[1]) <= hh + tol
    return inside and (abs(abs(d[0]) - hw) < tol or abs(abs(d[1]) - hh) < tol)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.mark.parametrize("name", list(EXPECTED))
def test_diagram_draws_its_blocks_and_signal_labels(name):
    """Every label is drawn (a label may be broken over lines to fit the width: compared with its
    line breaks as spaces; a block's text keeps its own)."""
    make, labels, _ = EXPECTED[name]
    fig = make()
    assert isinstance(fig, Figure)
    drawn = set(bd.texts(fig)) | {t.replace("\n", " ") for t in bd.texts(fig)}
    assert labels <= drawn, f"missing: {labels - drawn}"


@pytest.mark.parametrize("name", list(EXPECTED))
def test_diagram_connections_run_from_source_edge_into_target(name):
    make, _, wanted = EXPECTED[name]
    fig = make()
    conns = bd.connections(fig)
    gids = [a.get_gid() for a in conns]
    assert sorted(gids) == sorted(wanted), "the connections drawn are not the expected ones"
    assert all(a.arrow_patch is not None and a.arrow_patch.get_arrowstyle() is not None for a in conns)
    elements = _elements(fig)
    (ax,) = fig.axes
    for a in conns:
        src, dst = a.get_gid().split("->")
        # the head ends on the target's edge (or at an unmarked terminal) and points into it
        if dst in elements:
            assert _on_edge(a.xy, elements[dst]), f"{a.get_gid()}: head not on {dst}'s edge"
            direction = np.asarray(a.xy) - np.asarray(a.xyann)
            assert np.dot(direction, elements[dst][1] - np.asarray(a.xy)) >= 0, f"{a.get_gid()} points away"
        # the route starts on the source's edge (its first segment, or the head's tail)
        lines = [ln for ln in ax.lines if ln.get_gid() == a.get_gid()]
        start = (lines[0].get_xdata()[0], lines[0].get_ydata()[0]) if lines else a.xyann
        if src in elements:
            assert _on_edge(start, elements[src]), f"{a.get_gid()}: does not start on {src}'s edge"


def test_feedback_enters_the_junction_with_a_minus_sign():
    for make in (bd.continuous_loop, lambda: bd.sampled_loop(None), bd.propeller_loop):
        fig = make()
        (ax,) = fig.axes
        signs = {t.get_gid(): t.get_text() for t in ax.texts if (t.get_gid() or "").startswith("sign:")}
        assert signs == {"sign:error:left": "+", "sign:error:bottom": "\u2212"}
        (fb,) = [a for a in bd.connections(fig) if a.get_gid().endswith("->error") and
                 not a.get_gid().startswith("reference")]
        assert fb.xyann[1] < fb.xy[1], "the feedback does not enter the junction from below"


def test_sampled_loop_without_a_value_writes_T_only_and_primitives_refuse_bad_input():
    assert "$T$" in bd.texts(bd.sampled_loop())
    fig, ax = plt.subplots()
    with pytest.raises(ValueError, match="signs"):
        bd.summing_junction(ax, "s", 0, 0, {"left": "*"})
    node = bd.block(ax, "b", 0, 0, "x")
    with pytest.raises(ValueError, match="side"):
        node.port("middle")
    with pytest.raises(ValueError, match="route"):
        bd.arrow(ax, node, node, [(0, 0)])


def test_the_direction_check_can_fail():
    """A connection drawn backwards (its head on the source) is caught by the edge checks."""
    fig, ax = plt.subplots()
    a = bd.block(ax, "a", 0.0, 0.0, "A")
    b = bd.block(ax, "b", 3.0, 0.0, "B")
    bd.arrow(ax, a, b, [b.port("left"), a.port("right")])  # named a->b, drawn b->a
    (conn,) = bd.connections(fig)
    elements = _elements(fig)
    assert conn.get_gid() == "a->b"
    assert not _on_edge(conn.xy, elements["b"])
    assert _on_edge(conn.xy, elements["a"])


def _block_texts(fig) -> dict[str, str]:
    (ax,) = fig.axes
    return {t.get_gid()[len("text:"):]: t.get_text() for t in ax.texts if (t.get_gid() or "").startswith("text:")}


def test_propeller_loop_relabels_the_robot_loop_without_robot_symbols():
    """Same blocks and connections as chapter 4's loop, the propeller's signals (notation page)."""
    robot, prop = bd.continuous_loop(), bd.propeller_loop()
    assert _block_texts(robot) == _block_texts(prop) == {"C": "$C(s)$", "G": "$G(s)$"}
    drawn = set(bd.texts(prop))
    assert not drawn & {r"$s\Theta_r(s)$", r"$\Theta_p(s)$", "wheel speed", "tilt", "robot, Eq. (64)"}
    assert any("K/J" in t and "mgL/J" in t for t in drawn), "the plant's caption is not G(s) of the notation page"
    # the voltage runs from the controller to the plant, the angle leaves the plant
    conns = {a.get_gid(): a for a in bd.connections(prop)}
    assert conns["C->G"].xy[0] > conns["C->G"].xyann[0]
    assert conns["G->arm angle"].xy[0] > conns["G->arm angle"].xyann[0]


def test_propeller_state_feedback_subtracts_Kx_and_drops_hold_and_estimator():
    fig = bd.propeller_state_feedback_loop()
    (ax,) = fig.axes
    signs = {t.get_gid(): t.get_text() for t in ax.texts if (t.get_gid() or "").startswith("sign:")}
    assert signs == {"sign:sum:left": "+", "sign:sum:bottom": "\u2212"}
    blocks = {p.get_gid() for p in ax.patches if (p.get_gid() or "").startswith("block:")}
    assert blocks == {"block:reference gain", "block:plant", "block:gain", "block:C"}
    conns = {a.get_gid(): a for a in bd.connections(fig)}
    fb = conns["gain->sum"]
    assert fb.xyann[1] < fb.xy[1], "Kx does not enter the junction from below"
    # the state is fed back from the right of the plant, leftwards into the gain
    into_gain = conns["state branch->gain"]
    assert into_gain.xy[0] < into_gain.xyann[0]


def test_state_feedback_loop_refuses_a_mixed_layout():
    with pytest.raises(ValueError, match="reference"):
        bd.state_feedback_loop(hold=None, estimator=None)
    with pytest.raises(ValueError, match="hold"):
        bd.state_feedback_loop(reference=("$r$", r"$\bar N$"))
    with pytest.raises(ValueError, match="hold"):
        bd.state_feedback_loop(hold=None)


def test_linearized_plant_names_the_small_angle_rules_between_the_two_models():
    fig = bd.linearized_plant()
    (ax,) = fig.axes
    steps = {t.get_gid(): t for t in ax.texts if (t.get_gid() or "").startswith("step:")}
    rules = steps["step:linearize"].get_text()
    for rule in (r"\sin\theta_p \approx \theta_p", r"\cos\theta_p \approx 1", r"\dot\theta_p^2 \approx 0",
                 "Eqs. (45)$-$(47)"):
        assert rule in rules, rule
    assert "Eq. (59)" in steps["step:laplace"].get_text()
    # the derivation arrow runs down, from the nonlinear block's bottom edge to G's top edge
    step = steps["step:arrow"]
    elements = _elements(fig)
    assert _on_edge(step.xyann, elements["nonlinear"]) and _on_edge(step.xy, elements["G"])
    assert step.xy[1] < step.xyann[1]
    g_text = _block_texts(fig)["G"]
    assert r"(\mathbb{A} + \mathbb{E})" in g_text and r"-(\mathbb{C} + \mathbb{D})" in g_text


#: Each diagram as its chapter's notebook draws it (the cell's own call).
CHAPTER_CALLS = {
    "03 linearized_plant": bd.linearized_plant,
    "04/05 continuous_loop": bd.continuous_loop,
    "06 sampled_loop": lambda: bd.sampled_loop(THESIS_SAMPLE_TIME),
    "06 sampled_loop, no T": bd.sampled_loop,
    "07 firmware_cascade": bd.firmware_cascade,
    "08/12 propeller_state_feedback_loop": bd.propeller_state_feedback_loop,
    "09 state_feedback_loop, observer": lambda: bd.state_feedback_loop(
        gain_caption="state feedback", estimator="observer", estimator_caption=r"$\hat x$ from $y$ and $u$",
        measured=("$y$", "tilt,\nstep count")),
    "10 state_feedback_loop": bd.state_feedback_loop,
    "12 propeller_loop": bd.propeller_loop,
}


@pytest.mark.parametrize("name", list(CHAPTER_CALLS))
def test_diagram_is_legible_on_a_phone_without_collisions(name):
    """At style.WIDTH_IN, with no text under style.MIN_FONT_PT: no text under 9 CSS px on a phone
    or a laptop, no text over a text, a box's outline, an arrow or a line (figure_log.RULES)."""
    fig = CHAPTER_CALLS[name]()
    record = measure(fig)
    assert figure_problems(record) == []
    assert fig.get_size_inches()[0] == pytest.approx(style.WIDTH_IN)
    assert record.natural_px[0] <= round((style.WIDTH_IN + 0.25) * fig.dpi)
    assert record.min_font_px >= style.MIN_FONT_PT * fig.dpi / 72 - 1e-9


def test_cascade_keeps_the_signs_and_the_feedback_sides():
    """The speed error is throttle minus the filtered speed, the angle error target_angle minus the tilt
    estimate; each feedback enters its junction from the side, the set-point from above."""
    fig = bd.firmware_cascade()
    (ax,) = fig.axes
    signs = {t.get_gid(): t.get_text() for t in ax.texts if (t.get_gid() or "").startswith("sign:")}
    assert signs == {"sign:speed error:top": "+", "sign:speed error:right": "\u2212",
                     "sign:angle error:top": "+", "sign:angle error:right": "\u2212"}
    conns = {a.get_gid(): a for a in bd.connections(fig)}
    for fb in ("speed filter->speed error", "complementary filter->angle error"):
        assert conns[fb].xyann[0] > conns[fb].xy[0], f"{fb} does not enter from the right"
    for sp in ("throttle->speed error", "speed PID->angle error"):
        assert conns[sp].xyann[1] > conns[sp].xy[1], f"{sp} does not enter from above"
    # the Arduino's box holds the controller and the filters, not the steppers, the body or the IMU
    (box,) = [p for p in ax.patches if p.get_gid() == "region"]
    y0, y1 = box.get_y(), box.get_y() + box.get_height()
    elements = _elements(fig)
    for name in ("speed PID", "stability PID", "setSpeedMotor", "complementary filter", "speed estimate",
                 "speed filter"):
        assert y0 < elements[name][1][1] < y1, name
    for name in ("steppers", "body", "IMU"):
        assert not y0 < elements[name][1][1] < y1, name
