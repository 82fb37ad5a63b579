"""The figure log (:mod:`coursekit.views.figure_log`): each rule fails on a figure made to break it
and passes on its fixed twin, and a kernel started with :func:`kernel_environment` logs the figure
it shows under the SHA-256 of the PNG it sent."""

from __future__ import annotations

import base64
import json
import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.patches import Circle, FancyArrowPatch, Rectangle  # noqa: E402

from coursekit.views import figure_log as fl  # noqa: E402
from coursekit.views.figures import style  # noqa: E402


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def kinds(fig) -> list[str]:
    return sorted({c.kind for c in fl.measure(fig).collisions})


def blank(width: float = 4.0, height: float = 3.0):
    fig, ax = plt.subplots(figsize=(width, height))
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.axis("off")
    return fig, ax


def test_a_clean_figure_has_no_problem() -> None:
    fig, ax = plt.subplots(figsize=style.figsize(), layout="constrained")
    t = np.linspace(0, 2, 200)
    ax.plot(t, 1 - np.exp(-3 * t), label="response")
    ax.set_xlabel("time (s)")
    fig.legend(loc="outside lower center")
    record = fl.measure(fig)
    assert fl.figure_problems(record) == []
    assert record.n_texts > 5
    assert record.min_font_px == pytest.approx(10 * 100 / 72, abs=1e-3)   # 10 pt at 100 dpi


def test_text_over_text_fails() -> None:
    fig, ax = blank()
    ax.text(0.5, 0.5, "first label", ha="center")
    ax.text(0.52, 0.51, "second", ha="center")
    assert kinds(fig) == ["text-text"]
    fig, ax = blank()
    ax.text(0.5, 0.5, "first label", ha="center")
    ax.text(0.5, 0.2, "second", ha="center")
    assert kinds(fig) == []


@pytest.mark.parametrize("patch", [Rectangle((0.2, 0.2), 0.3, 0.3, fill=False), Circle((0.35, 0.35), 0.15, fill=False)])
def test_a_text_across_a_box_outline_fails_inside_or_outside_passes(patch) -> None:
    fig, ax = blank()
    ax.add_patch(patch)
    ax.text(0.35, 0.25, "in", ha="center", va="center")          # inside
    ax.text(0.85, 0.85, "out", ha="center", va="center")         # outside
    assert kinds(fig) == []
    ax.text(0.5, 0.35, "across the edge", ha="center", va="center")
    assert kinds(fig) == ["text-box"]


def test_an_arrow_through_a_text_fails_and_one_beside_it_passes() -> None:
    fig, ax = blank()
    ax.add_patch(FancyArrowPatch((0.6, 0.1), (0.6, 0.9), arrowstyle="->", mutation_scale=10))
    ax.text(0.8, 0.5, "beside", ha="center")
    assert kinds(fig) == []
    ax.text(0.6, 0.5, "struck", ha="center")
    assert kinds(fig) == ["text-arrow"]


def test_a_text_between_a_filled_arrow_head_and_the_canvas_corner_is_clear() -> None:
    """A filled head's path ends with a CLOSEPOLY whose stored vertex is (0, 0) in display
    coordinates: it is not a segment to the canvas's lower-left corner."""
    fig, ax = blank()
    ax.add_patch(FancyArrowPatch((0.8, 0.8), (0.9, 0.9), arrowstyle="-|>", mutation_scale=15))
    ax.text(0.45, 0.45, "on the diagonal", ha="center", va="center")
    assert kinds(fig) == []


def test_an_annotation_arrow_counts_from_its_text_and_through_another() -> None:
    """An annotation's extent is its text alone (matplotlib's includes the arrow), and its arrow,
    which starts beside its own text, still fails on another text it runs through."""
    fig, ax = blank()
    ax.annotate("from the label", xy=(0.2, 0.2), xytext=(0.5, 0.6), ha="center",
                arrowprops=dict(arrowstyle="->"))
    assert kinds(fig) == []
    ax.text(0.35, 0.4, "in the way", ha="center", va="center")
    assert kinds(fig) == ["text-arrow"]


def test_a_line_through_a_text_fails_unless_the_text_sits_on_an_opaque_box_above_it() -> None:
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.plot([0, 1], [0.5, 0.5], ":", color="k")
    ax.text(0.5, 0.5, "torque falls above 600 RPM", ha="center", va="center")
    assert kinds(fig) == ["text-line"]
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.plot([0, 1], [0.5, 0.5], ":", color="k", zorder=2)
    ax.text(0.5, 0.5, "on its own box", ha="center", va="center", zorder=3, bbox=dict(fc="white", ec="none"))
    assert kinds(fig) == []


def test_markers_under_a_text_fail_but_tick_labels_and_grid_lines_do_not_count() -> None:
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.plot([0.3, 0.7], [0.5, 0.5], "x", ms=8)
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.grid(True)
    ax.text(0.1, 0.8, "away from the poles")
    assert kinds(fig) == []                                       # grid lines are not data
    ax.text(0.3, 0.5, "pole", ha="center", va="center")
    assert kinds(fig) == ["text-line"]


def test_a_legend_over_the_data_fails_outside_passes() -> None:
    t = np.linspace(0, 1, 100)
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.plot(t, np.ones_like(t) * 0.9, label="a line across the top")
    ax.set_ylim(0, 1)
    ax.legend(loc="upper center")
    assert kinds(fig) == ["legend-data"]
    fig, ax = plt.subplots(figsize=(4, 3), layout="constrained")
    ax.plot(t, np.ones_like(t) * 0.9, label="a line across the top")
    ax.set_ylim(0, 1)
    fig.legend(loc="outside lower center")
    assert kinds(fig) == []


def test_a_figure_legend_below_an_axes_is_clear_of_lines_clipped_by_it() -> None:
    """A line runs on below its axes' limits, where it is not drawn: a legend there covers nothing."""
    t = np.linspace(0, 1, 100)
    fig, ax = plt.subplots(figsize=(4, 3), layout="constrained")
    ax.plot(t, 4 * t - 3, label="a ramp from far below")
    ax.set_ylim(0, 1)
    fig.legend(loc="outside lower center")
    assert kinds(fig) == []


def test_hidden_axes_do_not_count_their_tick_labels() -> None:
    fig, ax = blank()
    ax.text(0.5, 0.5, "only text", ha="center")
    assert fl.measure(fig).n_texts == 1


def test_legibility_follows_the_width_the_figure_is_shown_at() -> None:
    fig, ax = plt.subplots(figsize=(10, 3))
    ax.plot([0, 1], [0, 1])
    record = fl.measure(fig)
    assert record.natural_px[0] > 800                              # the tight crop of 10 in at 100 dpi
    phone = fl.smallest_text_css_px(record, 358)
    assert phone == pytest.approx(record.min_font_px * 358 / record.natural_px[0])
    assert phone < fl.MIN_CSS_PX
    (problem,) = record.legibility_problems()                      # shrunk to 688 px it still reads
    assert problem.startswith("at 390 px")
    fig, ax = plt.subplots(figsize=style.figsize())
    ax.plot([0, 1], [0, 1])
    assert fl.measure(fig).legibility_problems() == []
    with pytest.raises(ValueError, match="displayed_width_css"):
        fl.smallest_text_css_px(record, 0)


def test_a_small_font_fails_even_in_a_narrow_figure() -> None:
    fig, ax = plt.subplots(figsize=style.figsize())
    ax.plot([0, 1], [0, 1])
    ax.text(0.5, 0.2, "footnote", fontsize=6)
    record = fl.measure(fig)
    assert record.min_font_text == "footnote"
    assert len(record.legibility_problems()) == 2                 # 8.3 CSS px even at its natural size


def test_a_time_axis_must_show_where_the_response_changes() -> None:
    t = np.linspace(0, 6, 601)
    fig, ax = plt.subplots(figsize=style.figsize())
    ax.plot(t, 1 - np.exp(-t / 0.03))                  # settled by 0.15 s of 6 s
    ax.axhline(1.0, color="k")                          # a constant line does not count
    ax.set_xlabel("time (s)")
    record = fl.measure(fig)
    (axis,) = record.time_axes
    assert axis.action_end == pytest.approx(0.03 * np.log(50), abs=0.02)
    assert record.time_axis_problems()
    ax.set_xlim(0, 0.4)
    assert fl.measure(fig).time_axis_problems() == []
    fig, ax = plt.subplots(figsize=style.figsize())
    ax.plot(t, np.sin(t))
    ax.set_xlabel("frequency (rad/s)")                  # not a time axis
    assert fl.measure(fig).time_axes == []


def test_records_round_trip_and_bad_input_is_refused(tmp_path: Path) -> None:
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.text(0.5, 0.5, "a")
    ax.text(0.5, 0.5, "b")
    record = fl.measure(fig)
    again = fl.FigureRecord.from_json(record.to_json())
    assert again == record and again.collisions
    with pytest.raises(TypeError, match="fig"):
        fl.measure(None)
    with pytest.raises(ValueError, match="panels"):
        style.figsize(0)
    with pytest.raises(ValueError, match="height_in"):
        style.figsize(1, height_in=-1.0)


def test_a_kernel_logs_each_figure_it_shows(tmp_path: Path) -> None:
    """A real kernel, started with :func:`kernel_environment`: the record is found from the bytes of
    the PNG in the executed notebook, and it holds the collision drawn in the cell."""
    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(
        "%matplotlib inline\nimport matplotlib.pyplot as plt\n"
        "fig, ax = plt.subplots(figsize=(4, 3)); ax.text(0.5, 0.5, 'a'); ax.text(0.5, 0.5, 'b')\nplt.show()")]
    env = fl.kernel_environment(tmp_path / "build")
    old = {k: os.environ.get(k) for k in env}
    os.environ.update(env)
    try:
        NotebookClient(nb, timeout=120, kernel_name="python3",
                       resources={"metadata": {"path": str(tmp_path)}}).execute()
    finally:
        for k, v in old.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    path = tmp_path / "run.ipynb"
    nbformat.write(nb, path)
    (cell, png), = fl.notebook_figures(path)
    record = fl.read_record(Path(env[fl.LOG_ENV]), png)
    assert record is not None and record.png_sha256 == fl.png_sha256(png)
    assert [c.kind for c in record.collisions] == ["text-text"]
    problems = fl.report([path], Path(env[fl.LOG_ENV]))
    assert list(problems.values()) == [["collision text-text: 'a' / 'b'"]]
    # a figure no kernel logged is reported, not skipped
    assert "no record" in fl.report([path], tmp_path / "elsewhere")[next(iter(problems))][0]


def test_the_command_line_lists_the_problems(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.text(0.5, 0.5, "a")
    from io import BytesIO

    buf = BytesIO()
    fig.savefig(buf, format="png")
    png = buf.getvalue()
    nb = {"cells": [{"cell_type": "code", "id": "c1", "source": "", "metadata": {}, "execution_count": 1,
                     "outputs": [{"output_type": "display_data", "metadata": {},
                                  "data": {"image/png": base64.b64encode(png).decode()}}]}],
          "metadata": {}, "nbformat": 4, "nbformat_minor": 5}
    path = tmp_path / "x.ipynb"
    path.write_text(json.dumps(nb))
    assert fl.main([str(path), "--log", str(tmp_path / "none")]) == 1
    assert "no record" in capsys.readouterr().out
    assert sys.modules["coursekit.views.figure_log"] is fl


def test_problems_of_measures_and_closes_the_figure() -> None:
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.text(0.5, 0.5, "a")
    ax.text(0.5, 0.5, "b")
    number = fig.number
    assert fl.problems_of(fig) == ["collision text-text: 'a' / 'b'"]
    assert not plt.fignum_exists(number)
    fig, ax = plt.subplots(figsize=style.figsize())
    number = fig.number
    assert fl.problems_of(fig, close=False) == [] and plt.fignum_exists(number)
