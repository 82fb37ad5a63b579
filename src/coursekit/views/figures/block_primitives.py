"""The block diagrams' primitives (:mod:`coursekit.views.figures.block_diagrams` draws the loops with
them): a :class:`Node` and :func:`block`, :func:`summing_junction`, :func:`point`, :func:`arrow`, on
one axes whose data units are inches (:func:`_axes`), with the text measured at the size it is shown
(:func:`_size`); :func:`texts` and :func:`connections` read a drawn diagram back for the tests.
See the diagrams' module docstring for the ``gid`` of each element.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from coursekit.views.figures import style

__all__ = ["Node", "arrow", "block", "connections", "point", "summing_junction", "texts"]

_LINE = "0.15"
#: Every text of a diagram, block labels, captions, signal names and signs alike (points).
_FONT = style.MIN_FONT_PT
#: The colour of the words that explain a symbol (captions, signal names).
_GREY = "0.35"
#: The distance from a line or a block's edge to its label (data units: inches, see :func:`_axes`).
_GAP = 0.07
#: The radius of a summing junction (inches).
_R = 0.12


@dataclass(frozen=True)
class Node:
    """A drawn element's name, kind (``block``, ``sum`` or ``point``), centre and size (data units)."""

    name: str
    kind: str
    x: float
    y: float
    w: float = 0.0
    h: float = 0.0

    def port(self, side: str) -> tuple[float, float]:
        """The middle of the element's ``left``, ``right``, ``top`` or ``bottom`` edge."""
        dx = {"left": -0.5, "right": 0.5}.get(side, 0.0) * self.w
        dy = {"bottom": -0.5, "top": 0.5}.get(side, 0.0) * self.h
        if side not in ("left", "right", "top", "bottom"):
            raise ValueError(f"side must be left, right, top or bottom, got {side!r}")
        return (self.x + dx, self.y + dy)


def _axes(width: float, height: float) -> Any:
    """A figure ``width`` x ``height`` inches whose one axes fills it, with data units of inches:
    the layouts below place their elements, and measure their texts, in inches."""
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(width, height))
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    ax.set_xlim(0.0, width)
    ax.set_ylim(0.0, height)
    ax.set_aspect("equal")
    ax.axis("off")
    return fig, ax


def _resize(fig: Any, ax: Any, width: float, height: float) -> None:
    """Give the figure of :func:`_axes` a new size, its data units still inches."""
    fig.set_size_inches(width, height)
    ax.set_xlim(0.0, width)
    ax.set_ylim(0.0, height)


def _renderer(fig: Any) -> Any:
    get = getattr(fig.canvas, "get_renderer", None)
    if get is not None:
        return get()
    from matplotlib.backends.backend_agg import RendererAgg

    return RendererAgg(int(fig.bbox.width), int(fig.bbox.height), fig.dpi)


def _size(ax: Any, text: str, fontsize: float = _FONT) -> tuple[float, float]:
    """The width and height (inches) that ``text`` takes when drawn at ``fontsize``."""
    t = ax.text(0.0, 0.0, text, fontsize=fontsize)
    try:
        bbox = t.get_window_extent(renderer=_renderer(ax.figure))
    finally:
        t.remove()
    return bbox.width / ax.figure.dpi, bbox.height / ax.figure.dpi


def block(ax: Any, name: str, x: float, y: float, text: str, w: float = 1.2, h: float = 0.6,
          caption: str | None = None, fontsize: float = _FONT, dashed: bool = False,
          caption_at: str = "below") -> Node:
    """A rectangular block centred at ``(x, y)`` with ``text`` inside and an optional ``caption``
    beside it, ``below`` (the default), ``above``, ``left`` or ``right``."""
    from matplotlib.patches import Rectangle

    ax.add_patch(Rectangle((x - w / 2, y - h / 2), w, h, facecolor="white", edgecolor=_LINE, lw=1.2,
                           linestyle="--" if dashed else "-", gid=f"block:{name}", zorder=2))
    ax.text(x, y, text, ha="center", va="center", fontsize=fontsize, zorder=3, gid=f"text:{name}")
    if caption:
        where = {"below": (x, y - h / 2 - _GAP, "center", "top"), "above": (x, y + h / 2 + _GAP, "center", "bottom"),
                 "left": (x - w / 2 - _GAP, y, "right", "center"), "right": (x + w / 2 + _GAP, y, "left", "center")}
        if caption_at not in where:
            raise ValueError(f"caption_at must be below, above, left or right, got {caption_at!r}")
        cx, cy, ha, va = where[caption_at]
        ax.text(cx, cy, caption, ha=ha, va=va, fontsize=fontsize, color=_GREY, zorder=3, gid=f"caption:{name}")
    return Node(name, "block", x, y, w, h)


def summing_junction(ax: Any, name: str, x: float, y: float, signs: dict[str, str],
                     r: float = _R) -> Node:
    """A summing junction (circle of radius ``r``) with a sign (``"+"`` or ``"-"``) at each input side."""
    from matplotlib.patches import Circle

    ax.add_patch(Circle((x, y), r, facecolor="white", edgecolor=_LINE, lw=1.2, gid=f"sum:{name}", zorder=2))
    offsets = {"left": (-1.5, 1.1), "right": (1.5, -1.1), "top": (-1.15, 1.5), "bottom": (-1.15, -1.5)}
    for side, sign in signs.items():
        if sign not in ("+", "-"):
            raise ValueError(f"signs: each sign must be '+' or '-', got {sign!r}")
        dx, dy = offsets[side]
        ax.text(x + dx * r, y + dy * r, "+" if sign == "+" else "\u2212", ha="center", va="center",
                fontsize=_FONT, gid=f"sign:{name}:{side}")
    return Node(name, "sum", x, y, 2 * r, 2 * r)


def point(ax: Any, name: str, x: float, y: float, dot: bool = True) -> Node:
    """A take-off point (a dot) or, with ``dot=False``, an input or output terminal."""
    if dot:
        ax.plot([x], [y], "o", color=_LINE, markersize=4, gid=f"point:{name}", zorder=4)
    return Node(name, "point", x, y)


def arrow(ax: Any, source: Node, target: Node, route: Sequence[tuple[float, float]],
          label: str | None = None, word: str | None = None, at: int = 0,
          side: str = "above", word_side: str | None = None, word_at: int | None = None) -> Any:
    """A connection from ``source`` to ``target`` along ``route`` (the points, first and last included).

    ``label`` (the signal's symbol) is written beside segment ``at`` of the route, on
    ``side`` (``above``, ``below``, ``left``, ``right``), ``word`` (what the signal is)
    on the other side, or on ``word_side`` of segment ``word_at`` when given.
    Returns the annotation that draws the head.
    """
    pts = [tuple(map(float, p)) for p in route]
    if len(pts) < 2:
        raise ValueError("route: a connection needs at least two points")
    gid = f"{source.name}->{target.name}"
    if len(pts) > 2:
        xs, ys = zip(*pts[:-1])
        ax.plot(xs, ys, color=_LINE, lw=1.2, gid=gid, zorder=1, solid_capstyle="butt")
    head = ax.annotate("", xy=pts[-1], xytext=pts[-2], zorder=1,
                       arrowprops=dict(arrowstyle="-|>", color=_LINE, lw=1.2, shrinkA=0, shrinkB=0,
                                       mutation_scale=11))
    head.set_gid(gid)
    head.arrow_patch.set_gid(gid)
    place = {"above": (0, _GAP, "center", "bottom"), "below": (0, -_GAP, "center", "top"),
             "left": (-_GAP, 0, "right", "center"), "right": (_GAP, 0, "left", "center")}
    opposite = {"above": "below", "below": "above", "left": "right", "right": "left"}
    if word_side is None:
        word_side = opposite[side] if label else side
    for text, where, seg, colour in ((label, side, at, "black"),
                                     (word, word_side, at if word_at is None else word_at, _GREY)):
        if text:
            (x0, y0), (x1, y1) = pts[seg], pts[seg + 1]
            dx, dy, ha, va = place[where]
            ax.text((x0 + x1) / 2 + dx, (y0 + y1) / 2 + dy, text, ha=ha, va=va, fontsize=_FONT,
                    gid=f"signal:{gid}", color=colour)
    return head


def _h(a: Node, b: Node, a_side: str = "right", b_side: str = "left") -> list[tuple[float, float]]:
    return [a.port(a_side), b.port(b_side)]


def _region(ax: Any, x0: float, y0: float, x1: float, y1: float, text: str) -> None:
    from matplotlib.patches import Rectangle

    ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, edgecolor="0.55", lw=0.9,
                           linestyle=(0, (4, 3)), gid="region", zorder=0))
    ax.text(x0 + _GAP, y1 - _GAP, text, ha="left", va="top", fontsize=_FONT, color=_GREY, gid="region")


def texts(fig: Any) -> list[str]:
    """Every non-empty string drawn in ``fig`` (blocks, captions, signal labels, signs)."""
    return [t.get_text() for ax in fig.axes for t in ax.texts if t.get_text()]


def connections(fig: Any) -> list[Any]:
    """The connections drawn in ``fig``: the annotations whose gid is ``"<from>-><to>"``."""
    from matplotlib.text import Annotation

    return [a for ax in fig.axes for a in ax.texts
            if isinstance(a, Annotation) and a.get_gid() and "->" in a.get_gid()]
