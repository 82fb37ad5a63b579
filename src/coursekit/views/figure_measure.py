"""Measuring one matplotlib figure as the book shows it: its smallest text, its collisions, its time
axes (issue 22, items 2-4). :func:`measure` returns a :class:`FigureRecord`; :func:`figure_problems`
lists what breaks the rules (:data:`RULES`, :data:`MIN_CSS_PX` at the columns of
:data:`COLUMN_CSS_PX`, :data:`MIN_ACTION_FRACTION`). :mod:`coursekit.views.figure_log` logs the
record of every figure a kernel shows, and its module docstring says how the book's figures are
checked with them.
"""

from __future__ import annotations

import contextlib
import json
import re
from collections.abc import Iterator
from dataclasses import asdict, dataclass, field
from typing import Any

__all__ = ["COLUMN_CSS_PX", "MIN_ACTION_FRACTION", "MIN_CSS_PX", "RULES", "Collision", "FigureRecord", "TimeAxis",
           "figure_problems", "measure", "problems_of", "smallest_text_css_px"]

#: The smallest text a figure may show, in CSS pixels at the width it is displayed at.
MIN_CSS_PX = 9.0
#: The collision rules, by the ``kind`` a :class:`Collision` reports.
RULES = {
    "text-text": "two texts overlap",
    "text-box": "a text crosses the outline of a box, circle or polygon (inside or outside is fine)",
    "text-arrow": "an arrow runs through a text (its own arrow included: it must start beside it)",
    "text-line": "a plotted or drawn line runs through a text (unless the text sits on an opaque "
                 "box drawn above the line)",
    "legend-data": "a legend covers a line, a marker or a text of its axes",
}
#: The page's column in CSS px at each page width (measured in Chromium on the built book): a
#: figure is shown at its natural width, or shrunk to the column.
COLUMN_CSS_PX = {1280: 688.0, 390: 358.0}
#: A time axis must give at least this share of its width to the interval where the response changes.
MIN_ACTION_FRACTION = 0.25
#: A line has settled once it stays within this share of its range from its final value.
SETTLED_SHARE = 0.02
#: How far (display px) two extents must overlap to count: anti-aliased edges that touch do not.
TOLERANCE_PX = 1.0


@dataclass(frozen=True)
class Collision:
    kind: str
    first: str
    second: str

    def __str__(self) -> str:
        return f"{self.kind}: {self.first!r} / {self.second!r}"


@dataclass(frozen=True)
class TimeAxis:
    """An axes whose horizontal axis is time: where its lines stop changing (:func:`_time_axis`)."""

    title: str
    xlim: tuple[float, float]
    action_end: float

    @property
    def fraction(self) -> float:
        span = self.xlim[1] - self.xlim[0]
        return 1.0 if span <= 0 else (min(self.action_end, self.xlim[1]) - self.xlim[0]) / span


@dataclass
class FigureRecord:
    """What :func:`measure` found in one figure, in pixels of its PNG (``dpi`` per inch)."""

    dpi: float
    natural_px: tuple[int, int]
    min_font_px: float
    min_font_text: str
    n_texts: int
    collisions: list[Collision] = field(default_factory=list)
    time_axes: list[TimeAxis] = field(default_factory=list)
    png_sha256: str = ""

    def legibility_problems(self, columns: dict[int, float] | None = None) -> list[str]:
        """The smallest text at each page width's column (the PNG shown at its natural width, or
        shrunk to the column), below :data:`MIN_CSS_PX`."""
        out = []
        for page, column in (COLUMN_CSS_PX if columns is None else columns).items():
            shown = min(float(self.natural_px[0]), column)
            px = smallest_text_css_px(self, shown)
            if px < MIN_CSS_PX:
                out.append(f"at {page} px the PNG ({self.natural_px[0]} px wide) is shown {shown:.0f} px wide: "
                           f"{self.min_font_text[:30]!r} is {px:.1f} CSS px (under {MIN_CSS_PX:g})")
        return out

    def time_axis_problems(self) -> list[str]:
        return [f"axes {t.title!r}: the response changes only until t = {t.action_end:.3g}, "
                f"{100 * t.fraction:.0f} % of its time axis [{t.xlim[0]:.3g}, {t.xlim[1]:.3g}] "
                f"(under {100 * MIN_ACTION_FRACTION:.0f} %)" for t in self.time_axes
                if t.fraction < MIN_ACTION_FRACTION]

    def to_json(self) -> str:
        return json.dumps(asdict(self), indent=1)

    @classmethod
    def from_json(cls, text: str) -> FigureRecord:
        data = json.loads(text)
        data["natural_px"] = tuple(data["natural_px"])
        data["collisions"] = [Collision(**c) for c in data["collisions"]]
        data["time_axes"] = [TimeAxis(t["title"], tuple(t["xlim"]), t["action_end"]) for t in data.get("time_axes", [])]
        return cls(**data)


def smallest_text_css_px(record: FigureRecord, displayed_width_css: float) -> float:
    """The record's smallest font in CSS px when its PNG is shown ``displayed_width_css`` wide
    (the browser maps the PNG's natural width to that width)."""
    if not displayed_width_css > 0:
        raise ValueError(f"displayed_width_css must be positive, got {displayed_width_css!r}")
    return record.min_font_px * displayed_width_css / record.natural_px[0]


# ----------------------------------------------------------------------------- drawing, watched
@dataclass
class _Drawn:
    artist: Any
    roles: tuple[str, ...]     # the enclosing roles while it was drawn: "legend", "axis", "text"
    axes: Any
    owner: Any = None          # the Text whose background box or arrow this is


@contextlib.contextmanager
def _watch() -> Iterator[list[_Drawn]]:
    """Record every artist drawn inside the block, with the roles it was drawn under."""
    from matplotlib.axis import Axis
    from matplotlib.collections import Collection
    from matplotlib.legend import Legend
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    from matplotlib.text import Text

    drawn: list[_Drawn] = []
    seen: set[int] = set()
    stack: list[tuple[str, Any]] = []

    def family(base: type) -> list[type]:       # a subclass that draws itself (FancyArrowPatch,
        out, todo = [], [base]                  # Annotation, Spine...) is watched too
        while todo:
            cls = todo.pop()
            out.append(cls)
            todo.extend(cls.__subclasses__())
        return out

    role_of = {Legend: "legend", Axis: "axis", Text: "text"}
    originals = {cls: cls.__dict__["draw"] for base in (Text, Line2D, Patch, Collection, Legend, Axis)
                 for cls in family(base) if "draw" in cls.__dict__}

    def wrap(cls: type, original: Any) -> Any:
        root = next((b for b in role_of if issubclass(cls, b)), None)

        def draw(self: Any, renderer: Any, *args: Any, **kwargs: Any) -> Any:
            if root not in (Legend, Axis) and id(self) not in seen:
                seen.add(id(self))
                owner = next((a for r, a in reversed(stack) if r == "text"), None)
                drawn.append(_Drawn(self, tuple(r for r, _ in stack), getattr(self, "axes", None), owner))
            role = role_of.get(root)
            if role is None:
                return original(self, renderer, *args, **kwargs)
            stack.append((role, self))
            try:
                return original(self, renderer, *args, **kwargs)
            finally:
                stack.pop()
        return draw

    for cls, original in originals.items():
        cls.draw = wrap(cls, original)
    try:
        yield drawn
    finally:
        for cls, original in originals.items():
            cls.draw = original


def _shrunk(bbox: Any, by: float) -> Any:
    from matplotlib.transforms import Bbox

    return Bbox.from_extents(bbox.x0 + by, bbox.y0 + by, bbox.x1 - by, bbox.y1 - by)


def _overlap(a: Any, b: Any, tol: float = TOLERANCE_PX) -> bool:
    return (min(a.x1, b.x1) - max(a.x0, b.x0) > tol) and (min(a.y1, b.y1) - max(a.y0, b.y0) > tol)


def _name(artist: Any) -> str:
    from matplotlib.text import Text

    if isinstance(artist, Text):
        return artist.get_text()
    label = artist.get_label() if hasattr(artist, "get_label") else ""
    kind = type(artist).__name__
    return f"{kind} {label}" if label and not str(label).startswith("_") else kind


def _clip(bbox: Any, artist: Any) -> Any | None:
    """``bbox`` cut to what ``artist`` can be drawn in (its clip box), or None when nothing is left."""
    from matplotlib.transforms import Bbox

    clip = artist.get_clip_box() if artist.get_clip_on() else None
    if clip is None:
        return bbox
    inter = Bbox.intersection(bbox, clip)
    return inter if inter is not None and inter.width > 0 and inter.height > 0 else None


def _closed(path: Any) -> Any:
    """``path`` with each CLOSEPOLY's vertex set to its subpath's start. Matplotlib stores a dummy
    (0, 0) there (an arrow head's path does, in display coordinates), which ``intersects_bbox``
    would take for a segment to the canvas's corner."""
    from matplotlib.path import Path as MPath

    if path.codes is None or MPath.CLOSEPOLY not in path.codes:
        return path
    vertices, start = path.vertices.copy(), 0
    for i, code in enumerate(path.codes):
        if code == MPath.MOVETO:
            start = i
        elif code == MPath.CLOSEPOLY:
            vertices[i] = vertices[start]
    return MPath(vertices, path.codes)


def _display_paths(artist: Any) -> list[tuple[Any, bool]]:
    """An artist's outline in display coordinates, as (path, connected) pairs: connected paths
    are tested segment by segment, the others point by point (markers, scatter)."""
    return [(_closed(p), connected) for p, connected in _raw_display_paths(artist)]


def _raw_display_paths(artist: Any) -> list[tuple[Any, bool]]:
    from matplotlib.collections import LineCollection, PathCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import FancyArrowPatch
    from matplotlib.path import Path as MPath

    if isinstance(artist, Line2D):
        path = artist.get_transform().transform_path(artist.get_path())
        out = []
        if artist.get_linestyle() not in ("None", "none", "", " ") and len(path.vertices) > 1:
            out.append((path, True))
        if artist.get_marker() not in (None, "None", "none", "", " "):
            out.append((MPath(path.vertices), False))
        return out
    if isinstance(artist, FancyArrowPatch):
        paths, _ = artist._get_path_in_displaycoord()
        return [(p, True) for p in (paths if isinstance(paths, list) else [paths])]
    if isinstance(artist, LineCollection):
        t = artist.get_transform()
        return [(t.transform_path(p), True) for p in artist.get_paths() if len(p.vertices) > 1]
    if isinstance(artist, PathCollection):
        offsets = artist.get_offset_transform().transform(artist.get_offsets())
        return [(MPath(offsets), False)] if len(offsets) else []
    return []


def _hits(paths: list[tuple[Any, bool]], bbox: Any) -> bool:
    for path, connected in paths:
        if connected:
            if path.intersects_bbox(bbox, filled=False):
                return True
        elif bbox.count_contains(path.vertices) > 0:
            return True
    return False


def _opaque_background(text: Any, above: Any) -> bool:
    """Whether ``text`` sits on an opaque box drawn over ``above``."""
    from matplotlib.colors import to_rgba

    patch = text.get_bbox_patch()
    if patch is None or text.get_zorder() < above.get_zorder():
        return False
    face = patch.get_facecolor()
    return face is not None and to_rgba(face)[3] * (patch.get_alpha() or 1.0) >= 0.8


_TIME_LABEL = re.compile(r"(\btime\b|\bt\b.*\((m?s)\)|\[(m?s)\]|^\s*\(?(m?s)\)?\s*$)", re.IGNORECASE)


def _time_axis(ax: Any, lines: list[Any]) -> TimeAxis | None:
    """For an axes whose x label is a time (``time (s)``, ``t (ms)``), where its lines stop
    changing: the last time a line is farther than :data:`SETTLED_SHARE` of its range from its
    final value, the latest over the lines that change at all (constant lines, such as a
    reference or a limit, do not count). None for an axes that is not a time axis."""
    import numpy as np
    from matplotlib.lines import Line2D

    if not _TIME_LABEL.search(ax.get_xlabel() or ""):
        return None
    lo, hi = ax.get_xlim()
    end = None
    for line in lines:
        if not isinstance(line, Line2D):
            continue
        x, y = (np.asarray(v, dtype=float) for v in line.get_data())
        if x.ndim != 1 or len(x) < 10 or len(x) != len(y) or np.any(np.diff(x) < 0):
            continue
        keep = np.isfinite(y) & (x >= lo) & (x <= hi)
        x, y = x[keep], y[keep]
        if len(x) < 10:
            continue
        span = float(np.ptp(y))
        if span <= 0:
            continue
        moving = np.nonzero(np.abs(y - y[-1]) > SETTLED_SHARE * span)[0]
        if len(moving):
            t = float(x[min(moving[-1] + 1, len(x) - 1)])
            end = t if end is None else max(end, t)
    if end is None:
        return None
    return TimeAxis(ax.get_title() or ax.get_ylabel() or "", (float(lo), float(hi)), end)


def measure(fig: Any) -> FigureRecord:
    """Draw ``fig`` once and measure it (see the module docstring)."""
    from matplotlib.collections import LineCollection, PathCollection
    from matplotlib.legend import Legend
    from matplotlib.lines import Line2D
    from matplotlib.patches import FancyArrowPatch, Patch
    from matplotlib.spines import Spine
    from matplotlib.text import Text

    if fig is None or not hasattr(fig, "canvas"):
        raise TypeError(f"fig must be a matplotlib Figure, got {type(fig).__name__}")
    with _watch() as drawn:
        fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    dpi = float(fig.dpi)
    tight = fig.get_tightbbox(renderer).padded(0.1)            # the inline backend's crop, inches
    natural = (round(tight.width * dpi), round(tight.height * dpi))

    texts, boxes, arrows, lines, legends = [], [], [], [], []
    backgrounds = {id(a.axes.patch) for a in drawn if a.axes is not None} | {id(fig.patch)}
    for d in drawn:
        a = d.artist
        if isinstance(a, Text):
            if a.get_visible() and a.get_text().strip():
                # Text's own extent: an Annotation's get_window_extent includes its arrow
                texts.append((a, Text.get_window_extent(a, renderer), "legend" in d.roles))
        elif isinstance(a, Legend):
            pass
        elif "axis" in d.roles or "legend" in d.roles or "text" in d.roles and not isinstance(a, FancyArrowPatch):
            continue                                             # ticks, grid, legend handles, text boxes
        elif isinstance(a, FancyArrowPatch):
            arrows.append((a, d.owner))
        elif isinstance(a, (Line2D, LineCollection, PathCollection)):
            lines.append(a)
        elif isinstance(a, Patch) and not isinstance(a, Spine) and id(a) not in backgrounds:
            boxes.append(a)
    for ax in fig.axes:
        legend = ax.get_legend()
        if legend is not None and legend.get_visible():
            legends.append((legend, ax))
    if fig.legends:
        legends += [(leg, None) for leg in fig.legends if leg.get_visible()]

    collisions: list[Collision] = []
    seen: set[tuple[str, str, str]] = set()

    def add(kind: str, a: Any, b: Any) -> None:
        key = (kind, _name(a), _name(b))
        if key not in seen:
            seen.add(key)
            collisions.append(Collision(*key))

    # text against text
    for i, (t1, b1, _) in enumerate(texts):
        for t2, b2, _ in texts[i + 1:]:
            if _overlap(b1, b2):
                add("text-text", t1, t2)
    for t, bbox, in_legend in texts:
        inner = _shrunk(bbox, TOLERANCE_PX)
        if inner.width <= 0 or inner.height <= 0:
            continue
        for box in boxes:
            clipped = _clip(inner, box)
            if clipped is None:
                continue
            outline = _closed(box.get_transform().transform_path(box.get_path()))
            if outline.intersects_bbox(clipped, filled=False):
                add("text-box", t, box)
        for arrow, owner in arrows:
            clipped = _clip(inner, arrow)
            if clipped is not None and _hits(_display_paths(arrow), clipped):
                add("text-arrow", t, arrow)
        if in_legend:
            continue
        for line in lines:
            clipped = _clip(inner, line)
            if clipped is None or _opaque_background(t, line):
                continue
            if _hits(_display_paths(line), clipped):
                add("text-line", t, line)
    # legends against the data and the texts of their axes
    for legend, ax in legends:
        frame = _shrunk(legend.get_window_extent(renderer), TOLERANCE_PX)
        own = {id(t) for t in legend.get_texts()} | {id(legend.get_title())}
        for line in lines:
            clipped = _clip(frame, line)                    # a line is drawn only inside its axes
            if clipped is not None and (ax is None or line.axes is ax) and _hits(_display_paths(line), clipped):
                add("legend-data", legend, line)
        for t, bbox, _ in texts:
            if id(t) not in own and (ax is None or t.axes is ax) and _overlap(frame, bbox):
                add("legend-data", legend, t)

    time_axes = [_time_axis(ax, [ln for ln in lines if ln.axes is ax]) for ax in fig.axes]
    sizes = [(t.get_fontsize() * dpi / 72.0, t.get_text()) for t, _, _ in texts]
    smallest = min(sizes) if sizes else (float("inf"), "")
    return FigureRecord(dpi, natural, round(smallest[0], 3), smallest[1], len(texts), collisions,
                        time_axes=[t for t in time_axes if t is not None])


def figure_problems(record: FigureRecord) -> list[str]:
    """Everything wrong with one figure: its text too small at a column's width, its collisions,
    its time axes that hide the response's action in a corner."""
    return (record.legibility_problems() + [f"collision {c}" for c in record.collisions]
            + record.time_axis_problems())


def problems_of(fig: Any, *, close: bool = True) -> list[str]:
    """:func:`figure_problems` of ``fig`` as drawn now (what a figure's test asserts is empty), and
    the figure closed afterwards unless ``close`` is false."""
    try:
        return figure_problems(measure(fig))
    finally:
        if close:
            import matplotlib.pyplot as plt

            plt.close(fig)
