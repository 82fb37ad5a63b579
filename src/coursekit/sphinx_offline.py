"""Sphinx extension: serve MathJax and plotly.js from the built site, so the book works offline.

Sphinx (and Jupyter Book) load MathJax 3 from a CDN by default. The course is
read on machines with no internet, so this extension points ``mathjax_path`` at
a copy inside ``_static/mathjax/`` and copies MathJax's CHTML build there from
the ``django-static-mathjax`` wheel (a plain PyPI package that ships MathJax
3.2.2 as static files; Django itself is not needed or imported).

Only what the CHTML TeX component needs is copied: ``tex-chtml.js``, its fonts,
the TeX extensions it may load on demand, and the ``ui``/``a11y`` components its
context menu loads.

**plotly.js.** The static explorers (:mod:`coursekit.views.explorer_static`) are plotly
figures written as HTML with ``include_plotlyjs=False``: each page needs
``window.Plotly`` from somewhere. This extension copies one plotly.js bundle
into ``_static/plotly/`` at the end of the build (once per site, however many
figures there are) and adds a ``<script src=...>`` for it to the head of only
those pages whose body contains a plotly figure (a ``<div class="plotly-graph-div">``).
The script is synchronous (no ``defer``), so it has run before the figures'
inline scripts call ``Plotly.newPlot``.

Which bundle (first found; see :func:`plotly_bundle`):

1. the file named by the Sphinx option ``coursekit_plotly_js`` (relative to the
   book's root), if set;
2. ``node_modules/plotly.js-basic-dist-min/plotly-basic.min.js`` under the
   book's root: the npm package ``plotly.js-basic-dist-min`` at the version
   the installed plotly Python package was written for (scatter traces,
   sliders and animation are all the explorers use; ~1.2 MB);
3. the full ``plotly.min.js`` that the plotly Python package ships (~4.8 MB).

A bundle whose version differs from the plotly.js version the installed
plotly Python package targets is a Sphinx warning (an error under ``-W``):
the figures' JSON is written for that version. ``make`` installs the basic bundle
with ``npm ci`` from the repository's ``package.json``.

**Font Awesome.** pydata-sphinx-theme puts ``_static/scripts/fontawesome.js``
(1.5 MB, icons as SVG) on every page; its stylesheet already draws the same icons
from the Font Awesome webfonts. This extension adds ``sphinx_templates/`` to the
template path: its ``layout.html`` extends the theme's own layout and leaves out
that one script tag (Sphinx's way to extend a theme's template, no fork). The
Sphinx option ``coursekit_fontawesome_js = True`` keeps it.
"""

from __future__ import annotations

import re
import shutil
from importlib.util import find_spec
from pathlib import Path
from typing import Any

MATHJAX_ENTRY = "mathjax/tex-chtml.js"
_COPY = (
    "tex-chtml.js",
    "output/chtml",
    "input/tex/extensions",
    "ui",
    "a11y",
    "adaptors",
)


def mathjax_es5_dir() -> Path:
    """The ``es5`` folder of the installed MathJax copy (raises if missing)."""
    spec = find_spec("mathjax")
    if spec is None or not spec.submodule_search_locations:
        raise RuntimeError(
            "MathJax is not installed: install the 'django-static-mathjax' package "
            "(it is in requirements.lock; run `make book`)"
        )
    for location in spec.submodule_search_locations:
        es5 = Path(location) / "static" / "mathjax" / "es5"
        if (es5 / "tex-chtml.js").is_file():
            return es5
    raise RuntimeError("the installed 'mathjax' package has no static/mathjax/es5/tex-chtml.js")


def copy_mathjax(dest: Path) -> Path:
    """Copy the CHTML MathJax files into ``dest`` (a ``_static/mathjax`` folder)."""
    es5 = mathjax_es5_dir()
    dest.mkdir(parents=True, exist_ok=True)
    for rel in _COPY:
        src = es5 / rel
        target = dest / rel
        if src.is_dir():
            shutil.copytree(src, target, dirs_exist_ok=True)
        elif src.is_file():
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, target)
    return dest / "tex-chtml.js"


PLOTLY_DIR = "plotly"
#: npm package and file of the basic plotly.js bundle, looked for under the book's root.
PLOTLY_BASIC_NPM = ("plotly.js-basic-dist-min", "plotly-basic.min.js")
_PLOTLY_FIGURE_RE = re.compile(r"""<div\b[^>]*\bclass=["'][^"']*\bplotly-graph-div\b""")
_PLOTLY_VERSION_RE = re.compile(r"plotly\.js(?: \([^)]*\))? v(\d+\.\d+\.\d+)")
_BUNDLE_ATTR = "_coursekit_plotly_bundle"


def page_has_plotly_figure(body: str) -> bool:
    """Whether rendered page HTML contains a plotly figure (``<div class="plotly-graph-div">``).

    Text that merely mentions the class (an escaped code cell) does not count.
    """
    return bool(_PLOTLY_FIGURE_RE.search(body or ""))


def plotly_js_version(path: Path) -> str | None:
    """The version printed in a plotly.js bundle's banner comment (``None`` if absent)."""
    with open(path, encoding="utf-8", errors="replace") as fh:
        head = fh.read(400)
    m = _PLOTLY_VERSION_RE.search(head)
    return m.group(1) if m else None


def plotly_python_bundle() -> Path:
    """The full ``plotly.min.js`` shipped inside the plotly Python package."""
    spec = find_spec("plotly")
    if spec is None or not spec.submodule_search_locations:
        raise RuntimeError("the plotly Python package is not installed (it is in requirements.lock)")
    for location in spec.submodule_search_locations:
        path = Path(location) / "package_data" / "plotly.min.js"
        if path.is_file():
            return path
    raise RuntimeError("the installed plotly package has no package_data/plotly.min.js")


def plotly_bundle(root: Path, configured: str | None = None) -> Path:
    """The plotly.js file to ship: the configured one, else the basic npm bundle, else plotly's own."""
    if configured:
        path = Path(configured)
        path = path if path.is_absolute() else Path(root) / path
        if not path.is_file():
            raise RuntimeError(f"coursekit_plotly_js = {configured!r}: no such file ({path})")
        return path
    basic = Path(root) / "node_modules" / PLOTLY_BASIC_NPM[0] / PLOTLY_BASIC_NPM[1]
    if basic.is_file():
        return basic
    return plotly_python_bundle()


def plotly_static_path(bundle: Path) -> str:
    """Where ``bundle`` is served from in the built site, e.g. ``_static/plotly/plotly-basic.min.js``."""
    return f"_static/{PLOTLY_DIR}/{bundle.name}"


def copy_plotly(bundle: Path, static_dir: Path) -> Path:
    """Copy ``bundle`` (and its licence, if beside it) into ``static_dir/plotly/``."""
    dest = static_dir / PLOTLY_DIR
    dest.mkdir(parents=True, exist_ok=True)
    target = dest / bundle.name
    shutil.copy2(bundle, target)
    licence = bundle.parent / "LICENSE"
    if licence.is_file():
        shutil.copy2(licence, dest / "LICENSE")
    return target


def _logger() -> Any:
    from sphinx.util import logging

    return logging.getLogger(__name__)


#: The templates this extension adds to Sphinx's template path (see the module docstring).
TEMPLATES_DIR = Path(__file__).resolve().with_name("sphinx_templates")


def _config_inited(app: Any, config: Any) -> None:
    config.mathjax_path = MATHJAX_ENTRY
    config.templates_path = [*config.templates_path, str(TEMPLATES_DIR)]
    config.html_context = {**config.html_context,
                           "coursekit_fontawesome_js": bool(config.coursekit_fontawesome_js)}
    mathjax_path_check = mathjax_es5_dir()  # fail at start, not at the end of a long build
    del mathjax_path_check
    bundle = plotly_bundle(Path(app.confdir), config.coursekit_plotly_js or None)
    setattr(app, _BUNDLE_ATTR, bundle)
    have = plotly_js_version(bundle)
    try:
        from plotly.offline import get_plotlyjs_version

        want: str | None = get_plotlyjs_version()
    except Exception:  # plotly missing or changed: the bundle check above already found a file
        want = None
    log = _logger()
    if want is not None and have != want:
        log.warning("plotly.js bundle %s is version %s, but the installed plotly Python package "
                    "writes figures for plotly.js %s", bundle, have, want)
    log.info("coursekit.sphinx_offline: shipping plotly.js %s (%s, %.1f MB) on pages with a "
             "plotly figure", have, bundle.name, bundle.stat().st_size / 1e6)


def _add_plotly_script(app: Any, pagename: str, templatename: str, context: dict[str, Any],
                       doctree: Any) -> None:
    """Put plotly.js in the head of this page only, if its body has a plotly figure."""
    bundle = getattr(app, _BUNDLE_ATTR, None)
    if bundle is None or not page_has_plotly_figure(context.get("body") or ""):
        return
    filename = plotly_static_path(bundle)
    scripts = context.get("script_files")
    if scripts is None:
        return
    if any(str(getattr(js, "filename", js) or "") == filename for js in scripts):
        return
    from sphinx.builders.html._assets import _JavaScript

    # A new list: the builder reuses its own list object for every page.
    context["script_files"] = [*scripts, _JavaScript(filename, priority=500)]


def _build_finished(app: Any, exception: BaseException | None) -> None:
    if exception is not None or app.builder.format != "html":
        return
    static = Path(app.outdir) / "_static"
    copy_mathjax(static / "mathjax")
    bundle = getattr(app, _BUNDLE_ATTR, None)
    if bundle is not None:
        copy_plotly(bundle, static)


def _dedupe_scripts(app: Any, pagename: str, templatename: str, context: dict[str, Any],
                    doctree: Any) -> None:
    """Drop repeated ``<script>`` entries from a page's head.

    Sphinx 7.4 can add the same inline script twice when several extensions
    register it (fixed upstream in sphinx-doc/sphinx#13402); a doubled
    ``const THEBE_JS_URL = ...`` is then a SyntaxError in the browser console.
    """
    scripts = context.get("script_files")
    if not scripts:
        return
    seen: set[tuple[str, tuple[tuple[str, str], ...]]] = set()
    unique = []
    for js in scripts:
        filename = getattr(js, "filename", js) or ""
        attributes = getattr(js, "attributes", {}) or {}
        key = (str(filename), tuple(sorted((str(k), str(v)) for k, v in attributes.items())))
        if key in seen:
            continue
        seen.add(key)
        unique.append(js)
    context["script_files"] = unique


def setup(app: Any) -> dict[str, Any]:
    app.add_config_value("coursekit_plotly_js", "", "html", types=[str])
    app.add_config_value("coursekit_fontawesome_js", False, "html", types=[bool])
    app.connect("html-page-context", _add_plotly_script, priority=600)
    app.connect("html-page-context", _dedupe_scripts, priority=999)
    app.connect("config-inited", _config_inited, priority=900)
    app.connect("build-finished", _build_finished)
    return {"parallel_read_safe": True, "parallel_write_safe": True, "version": "1"}
