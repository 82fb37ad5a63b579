"""Accessibility fixes to the built book (issue 12, item 10): a Sphinx extension.

``tests/test_accessibility.py`` runs axe-core (WCAG 2 A/AA and best practices) on every
page of the built book and fails on serious or critical violations. What it found in the
markup the course's tools write, and what this extension does about each (no fork of
any of them; each fix is the smallest change that makes the markup say what it shows):

**The theme's search button** (``label-content-name-mismatch``, serious, two per page:
the header's and the primary sidebar's). pydata-sphinx-theme's
``search-button-field.html`` is a button that shows "Search Ctrl+K" but is named
``aria-label="Search"``, so a speech-input user who says what they see ("click Search
Ctrl K") does not hit it (WCAG 2.5.3, label in name). ``sphinx_templates/
search-button-field.html`` includes the theme's own template and drops that one
attribute, so the button is named by its visible text; its ``title`` ("Search") stays
as the tooltip and description. This extension puts ``sphinx_templates/`` first on the
template path, before the theme's ``components/`` folder, so the override is found.

**Collapsed code cells** (``label-content-name-mismatch``, serious). MyST-NB writes a
``hide-input`` cell's toggle as ``<summary aria-label="Toggle hidden content">`` around
the visible text "Show code cell source" / "Hide code cell source". The ``aria-label``
is dropped from the page body, so the summary is named by the text it shows.

**The bibliography** (``aria-required-children``, critical, plus the minor
``aria-allowed-role`` and ``aria-deprecated-role`` on every entry). Docutils wraps
citations in ``<div role="list" class="citation-list">`` but gives each entry
``role="doc-biblioentry"``, a role ARIA 1.3 deprecates and which is not a list item, so
the list has no items for a screen reader. Each entry's role becomes ``listitem``.

**Links in exercise boxes** (``color-contrast``, serious). sphinx-exercise tints an
exercise admonition with ``rgba(68, 138, 255, .1)`` (about ``#ecf3ff`` on white); the
theme's light-mode link colour ``#176de8`` on it has a contrast of 4.29:1, under the
4.5:1 that WCAG 1.4.3 asks of body text. The stylesheet ``coursekit-a11y.css`` (written
by this extension into ``_static/``) draws links inside exercise and solution boxes in
``#1459c4`` in light mode (5.8:1 on the tint, 6.5:1 on white); hover keeps the theme's
colour. Dark mode is left as the theme draws it.

:func:`fix_body` holds the page-body fixes as a plain function of an HTML string, so
tests can check it without a build.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

#: The templates the course overrides (shared with :mod:`coursekit.sphinx_offline`).
TEMPLATES_DIR = Path(__file__).resolve().with_name("sphinx_templates")

#: The stylesheet this extension writes into ``_static/`` and adds to every page.
CSS_FILE = "coursekit-a11y.css"
CSS = """\
/* coursekit.sphinx_a11y: links inside exercise and solution boxes, light mode.
   sphinx-exercise tints the box rgba(68, 138, 255, .1); the theme's link colour
   #176de8 reaches only 4.29:1 on it (WCAG 1.4.3 asks 4.5:1). #1459c4 gives 5.8:1. */
html[data-theme="light"] div.exercise a:not(:hover),
html[data-theme="light"] div.solution a:not(:hover) {
  color: #1459c4;
}
"""

_SUMMARY_LABEL = re.compile(r'(<summary\b[^>]*?)\s+aria-label="Toggle hidden content"')
_BIBLIOENTRY = re.compile(r'\brole="doc-biblioentry"')


def fix_body(body: str) -> str:
    """The page-body fixes (see the module docstring) applied to ``body``'s HTML."""
    body = _SUMMARY_LABEL.sub(r"\1", body)
    return _BIBLIOENTRY.sub('role="listitem"', body)


def _config_inited(app: Any, config: Any) -> None:
    # first on the path, so sphinx_templates/search-button-field.html is found before
    # the theme's components/ folder (which pydata-sphinx-theme appends to the path)
    config.templates_path = [str(TEMPLATES_DIR),
                             *[p for p in config.templates_path if p != str(TEMPLATES_DIR)]]


def _page_context(app: Any, pagename: str, templatename: str, context: dict[str, Any],
                  doctree: Any) -> None:
    body = context.get("body")
    if isinstance(body, str):
        context["body"] = fix_body(body)


def _write_css(app: Any, exception: Exception | None) -> None:
    if exception is not None or app.builder.format != "html":
        return
    static = Path(app.outdir) / "_static"
    static.mkdir(parents=True, exist_ok=True)
    (static / CSS_FILE).write_text(CSS, encoding="utf-8")


def setup(app: Any) -> dict[str, Any]:
    app.connect("config-inited", _config_inited, priority=900)  # after sphinx_offline's
    app.connect("html-page-context", _page_context)
    app.connect("build-finished", _write_css)
    app.add_css_file(CSS_FILE)
    return {"parallel_read_safe": True, "parallel_write_safe": True, "version": "1"}
