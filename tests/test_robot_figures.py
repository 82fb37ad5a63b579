"""The robot's figures (coursekit.views.figures.robot), each built as its chapter builds it: every
text legible at the phone's column, no collisions, time axes that show the response
(coursekit.views.figure_log)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from coursekit.models.twip_nonlinear import linear_validity, simulate_fall  # noqa: E402
from coursekit.params import TwoWheeledPendulumParams  # noqa: E402
from coursekit.plants import ROBOT  # noqa: E402
from coursekit.views.figure_log import figure_problems, measure  # noqa: E402
from coursekit.views.figures import robot, style  # noqa: E402

VERSIONS = ("published", "sign-corrected", "hardware-input", "corrected")
CORRECTED = dict(form="corrected", input_reference="chassis")


@pytest.fixture(scope="module")
def plants() -> dict:
    return {v: ROBOT.transfer_function(v) for v in VERSIONS}


@pytest.fixture(scope="module")
def corrected_params() -> TwoWheeledPendulumParams:
    return TwoWheeledPendulumParams(chassis_inertia="uniform-rectangle")


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _check(fig) -> None:
    assert fig.get_figwidth() == pytest.approx(style.WIDTH_IN)
    record = measure(fig)
    assert figure_problems(record) == []
    assert record.min_font_px >= style.MIN_FONT_PT * fig.dpi / 72 - 1e-9


def test_inertia_budget_is_legible_and_clear() -> None:
    _check(robot.inertia_budget(TwoWheeledPendulumParams()))


def test_linear_validity_figure_is_legible_and_clear(corrected_params) -> None:
    study = linear_validity(tilts_deg=np.arange(1.0, 30.01, 0.5), params=corrected_params, **CORRECTED)
    fig = robot.linear_validity_figure(study, source_range_deg=10)
    _check(fig)
    assert len(fig.legends) == 1 and not fig.axes[0].get_legend()     # the legend sits below the axes


def test_fall_figure_is_legible_and_clear(corrected_params) -> None:
    fall = simulate_fall(20.0, params=corrected_params, **CORRECTED)
    fig = robot.fall_figure(fall)
    _check(fig)
    assert fig.axes[0].get_title() == "Released from 20 deg"


def test_released_pid_figure_is_legible_and_clear() -> None:
    from coursekit.sources import cintra2021
    from coursekit.studies import closing_loops

    fig = robot.released_pid_figure(closing_loops.chapter03(), versions=closing_loops.ROBOT_VERSIONS)
    _check(fig)
    ax = fig.axes[0]
    assert ax.get_title() == "Released from 3 deg"
    stop = cintra2021.APPENDIX_XI_STOP_ANGLE.value
    assert any(np.allclose(line.get_ydata(), stop) for line in ax.get_lines())   # the firmware's stop
    assert len(ax.get_lines()) == 2 * len(closing_loops.ROBOT_VERSIONS) + 1


def test_open_loop_steps_is_legible_and_clear(plants) -> None:
    fig = robot.open_loop_steps(plants, t_final=0.5)
    _check(fig)
    assert [t.get_text() for t in fig.legends[0].get_texts()] == list(VERSIONS)


def test_pole_zero_map_is_legible_and_clear(plants) -> None:
    _check(robot.pole_zero_map(plants))


def test_proportional_loci_stacks_its_panels_legibly(plants) -> None:
    fig = robot.proportional_loci(plants["published"], k_max=200)
    _check(fig)
    top, bottom = fig.axes
    assert top.get_position().y0 > bottom.get_position().y1                 # one column
    assert [top.get_title(), bottom.get_title()] == ["K > 0, |K| up to 200", "K < 0, |K| up to 200"]
