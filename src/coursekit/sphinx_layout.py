"""Sphinx extension: the book's pages fit a phone (issue 22).

Read at 390 px (a phone), the theme let two things push the page wider than the screen, and hid
a third:

**Long inline code names.** ``coursekit.views.figures.block_diagrams.continuous_loop`` is one
word to the browser, and docutils' ``span.pre`` does not wrap: chapters 4 to 8 were 481–515 px
wide. Inline code now breaks where it must (``overflow-wrap: anywhere``), never elsewhere.

**Wide output tables.** A table printed by a cell (an audit table, a plausibility table) scrolls
inside its output box, which is right, but nothing showed that it does: the columns past the
edge were simply not there. Cells now wrap their text (so fewer tables are wide at all), and
:data:`JS_FILE` marks every output box (and every box the theme puts around a Markdown table) whose content is wider than the box with the class
``coursekit-scrolls`` (on load, on resize, and when a dropdown opens). The stylesheet then draws
a fading edge on the side that has more and a line "scroll sideways for more columns" above
the table. ``tests/test_browser.py`` fails on a table wider than its column whose box is not
marked, and on a page wider than the viewport, at 1280 px and at 390 px.

Headers keep whole words (``overflow-wrap: normal`` on ``th``), so "overshoot %" is not cut.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

#: The stylesheet and the script this extension writes into ``_static/`` and adds to every page.
CSS_FILE = "coursekit-layout.css"
JS_FILE = "coursekit-layout.js"
#: The class the script gives an output box whose content is wider than the box.
SCROLLS_CLASS = "coursekit-scrolls"

CSS = """\
/* coursekit.sphinx_layout: pages that fit a phone (see the module's docstring). */
article code.literal,
article code.literal span.pre {
  white-space: normal;
  overflow-wrap: anywhere;
}
article div.cell_output table td {
  white-space: normal;
  overflow-wrap: break-word;
  vertical-align: top;
  min-width: 10em;
  max-width: 28em;
}
article div.cell_output table code {
  white-space: normal;
  overflow-wrap: anywhere;
}
article div.cell_output table th {
  white-space: normal;
  overflow-wrap: normal;
  word-break: normal;
  hyphens: none;
}
article div.cell_output div.output {
  max-width: 100%;
  overflow-x: auto;
}
article div.cell_output div.output.coursekit-scrolls,
article div.pst-scrollable-table-container.coursekit-scrolls {
  position: relative;
  border-right: 3px solid var(--pst-color-border, #ccc);
  -webkit-mask-image: linear-gradient(to right, #000 calc(100% - 2.5em), rgba(0, 0, 0, .35));
  mask-image: linear-gradient(to right, #000 calc(100% - 2.5em), rgba(0, 0, 0, .35));
}
article div.cell_output div.output.coursekit-scrolls.coursekit-scrolled-end,
article div.pst-scrollable-table-container.coursekit-scrolls.coursekit-scrolled-end {
  -webkit-mask-image: none;
  mask-image: none;
}
p.coursekit-scroll-cue {
  font-size: .85rem;
  margin: .25rem 0;
  color: var(--pst-color-text-muted, #555);
}
"""

JS = """\
// coursekit.sphinx_layout: mark output boxes whose content is wider than the box, and say so.
(function () {
  "use strict";
  var CLASS = "%(cls)s";
  var CUE = "coursekit-scroll-cue";
  var BOXES = "article div.cell_output div.output, article div.pst-scrollable-table-container";
  function mark() {
    var boxes = document.querySelectorAll(BOXES);
    for (var i = 0; i < boxes.length; i++) {
      var box = boxes[i];
      var wide = box.clientWidth > 0 && box.scrollWidth > box.clientWidth + 1;
      box.classList.toggle(CLASS, wide);
      var prev = box.previousElementSibling;
      var hasCue = prev && prev.classList && prev.classList.contains(CUE);
      if (wide && !hasCue) {
        var cue = document.createElement("p");
        cue.className = CUE;
        cue.textContent = "\\u2194 This table is wider than the page: scroll sideways for more columns.";
        box.parentNode.insertBefore(cue, box);
      } else if (!wide && hasCue) {
        prev.remove();
      }
      var atEnd = box.scrollLeft + box.clientWidth >= box.scrollWidth - 1;
      box.classList.toggle("coursekit-scrolled-end", wide && atEnd);
    }
    document.documentElement.dataset.coursekitLayout = String(window.innerWidth);
  }
  function onScroll(e) {
    var box = e.target;
    if (box.classList && box.classList.contains(CLASS)) {
      box.classList.toggle("coursekit-scrolled-end", box.scrollLeft + box.clientWidth >= box.scrollWidth - 1);
    }
  }
  window.addEventListener("load", mark);
  window.addEventListener("resize", mark);
  document.addEventListener("toggle", mark, true);
  document.addEventListener("scroll", onScroll, true);
  if (document.readyState !== "loading") { mark(); } else { document.addEventListener("DOMContentLoaded", mark); }
})();
""" % {"cls": SCROLLS_CLASS}


def _write_assets(app: Any, exception: Exception | None) -> None:
    if exception is not None or app.builder.format != "html":
        return
    static = Path(app.outdir) / "_static"
    static.mkdir(parents=True, exist_ok=True)
    (static / CSS_FILE).write_text(CSS, encoding="utf-8")
    (static / JS_FILE).write_text(JS, encoding="utf-8")


def setup(app: Any) -> dict[str, Any]:
    app.connect("build-finished", _write_assets)
    app.add_css_file(CSS_FILE)
    app.add_js_file(JS_FILE, defer="defer")
    return {"parallel_read_safe": True, "parallel_write_safe": True, "version": "1"}
