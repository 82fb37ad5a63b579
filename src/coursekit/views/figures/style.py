"""The course's figure sizes, drawn for the width they are shown at (issue 22, item 2).

The book shows a figure's PNG at its natural width (100 dpi: a 4.8 in figure is 480 px) or
shrunk to the page's column, 688 CSS px on a 1280 px screen and 358 px on a 390 px phone
(:data:`coursekit.views.figure_log.COLUMN_CSS_PX`). A text of ``pt`` points in a figure
``w`` inches wide (the PNG's tight crop) is then ``pt / 72 * 358 / w`` CSS px on the phone, so
:data:`WIDTH_IN` and :data:`MIN_FONT_PT` keep every text at 9 CSS px or more: a figure no wider
than 5.5 in keeps 10 pt text at 9 px, and 4.8 in leaves room for the crop's labels. Panels that
do not fit side by side at this width are stacked. ``tests/test_figures.py`` checks every
figure of the book against its record (:mod:`coursekit.views.figure_log`).
"""

from __future__ import annotations

__all__ = ["WIDTH_IN", "MIN_FONT_PT", "PANEL_HEIGHT_IN", "figsize"]

#: The width of every figure (inches): one column of the page at any screen width.
WIDTH_IN = 4.8
#: The smallest font a figure uses (points): tick labels, legends, annotations, block labels.
MIN_FONT_PT = 10
#: The height of one panel of a stacked figure (inches).
PANEL_HEIGHT_IN = 2.6


def figsize(panels: int = 1, *, height_in: float | None = None) -> tuple[float, float]:
    """(width, height) in inches for ``panels`` panels stacked in one column."""
    if not isinstance(panels, int) or panels < 1:
        raise ValueError(f"panels must be a positive integer, got {panels!r}")
    if height_in is not None and not height_in > 0:
        raise ValueError(f"height_in must be positive, got {height_in!r}")
    return (WIDTH_IN, height_in if height_in is not None else PANEL_HEIGHT_IN * panels + 0.3)
