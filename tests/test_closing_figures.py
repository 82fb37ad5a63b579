"""The closing-the-loop figures of chapters 4 and 5 draw the studies' data."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from coursekit.studies import closing_loops  # noqa: E402
from coursekit.views.figures.closing_loops import chapter04_figure, chapter05_figure  # noqa: E402


@pytest.fixture(scope="module")
def ch04():
    return closing_loops.chapter04(n_gains=21)


@pytest.fixture(scope="module")
def ch05():
    return closing_loops.chapter05(t_final=0.3)


def test_chapter04_figure_draws_the_radius_and_the_push(ch04):
    fig = chapter04_figure(ch04)
    left, right = fig.axes
    lines = {ln.get_label(): ln for ln in left.get_lines()}
    for v in closing_loops.ROBOT_VERSIONS:
        pos = ch04.gains > 0
        np.testing.assert_allclose(lines[f"{v}, K > 0"].get_ydata(), ch04.p_radius[v][pos])
        np.testing.assert_allclose(lines[f"{v}, K < 0"].get_xdata(), -ch04.gains[ch04.gains < 0])
        (push,) = [ln for ln in right.get_lines() if ln.get_label() == v]
        np.testing.assert_allclose(push.get_ydata(), ch04.pushed[v].tilt_deg)
    assert left.get_xscale() == left.get_yscale() == "log"


def test_chapter05_figure_draws_the_steps_and_the_programme(ch05):
    fig = chapter05_figure(ch05)
    left, right = fig.axes
    lines = {ln.get_label(): ln for ln in left.get_lines()}
    np.testing.assert_allclose(lines["continuous design, published"].get_ydata(), ch05.continuous.y)
    right_lines = {ln.get_label(): ln for ln in right.get_lines()}
    for v in closing_loops.ROBOT_VERSIONS:
        np.testing.assert_allclose(lines[f"sampled, {v}"].get_ydata(), ch05.loops[v].response.y)
        np.testing.assert_allclose(right_lines[f"ramps, {v}"].get_ydata(), ch05.ramps[v].tilt_deg)
    np.testing.assert_allclose(right_lines["ramped set-point"].get_ydata(), ch05.ramps["published"].reference_deg)


# -- legible on a phone, no collisions, time axes that show the action (issue 22) ----------------
@pytest.fixture(scope="module")
def book_data():
    """The studies as the chapters build them (default arguments)."""
    return closing_loops.chapter04(), closing_loops.chapter05()


def _problems(fig):
    from coursekit.views.figure_log import problems_of

    return problems_of(fig)


def test_the_primer_figure_reads_on_a_phone():
    from coursekit.views.figures.closing_loops import hold_primer_figure

    assert _problems(hold_primer_figure(6.49, 0.05, 0.5)) == []        # chapter 3's call


def test_chapter04_figure_reads_on_a_phone(book_data):
    fig = chapter04_figure(book_data[0])
    assert len(fig.axes) == 2 and fig.get_size_inches()[0] <= 4.8     # stacked in one column
    assert _problems(fig) == []


def test_chapter05_figure_reads_on_a_phone(book_data):
    fig = chapter05_figure(book_data[1])
    assert fig.axes[1].get_legend().get_title().get_text().startswith("1 deg set-point programme")
    assert _problems(fig) == []
