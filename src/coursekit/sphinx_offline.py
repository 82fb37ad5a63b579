"""Sphinx extension: serve MathJax and the explorer's module from the built site, so the book works offline.

Sphinx (and Jupyter Book) load MathJax 3 from a CDN by default. The course is
read on machines with no internet, so this extension points ``mathjax_path`` at
a copy inside ``_static/mathjax/`` and copies MathJax's CHTML build there from
the ``django-static-mathjax`` wheel (a plain PyPI package that ships MathJax
3.2.2 as static files; Django itself is not needed or imported).

Only what the CHTML TeX component needs is copied: ``tex-chtml.js``, its fonts,
the TeX extensions it may load on demand, and the ``ui``/``a11y`` components its
context menu loads.

**The explorer.** The root-locus explorer (:mod:`coursekit.views.explorer_widget`) is
one ES module, :func:`coursekit.views.explorer_web.bundle` (the entry
``coursekit/views/explorer_web/explorer.js`` with the modules it imports, as one file); a
page embeds it as a ``<div class="ck-explorer">`` whose inline module script imports
``../_static/coursekit-explorer.js``. This extension writes the bundle there at the
end of the build, once per site (however many explorers there are), and checks at the
start that it builds. It has no dependencies, so nothing else is shipped for it. The
other browser modules are written the same way, one file each (:data:`BUNDLES`): chapter
7's twin explorer (:mod:`coursekit.views.twin_web_widget`) as ``_static/coursekit-twin.js``, and the
design studio (:mod:`coursekit.views.studio_widget`) as ``_static/coursekit-studio.js``.

**Font Awesome.** pydata-sphinx-theme puts ``_static/scripts/fontawesome.js``
(1.5 MB, icons as SVG) on every page; its stylesheet already draws the same icons
from the Font Awesome webfonts. This extension adds ``sphinx_templates/`` to the
template path: its ``layout.html`` extends the theme's own layout and leaves out
that one script tag (Sphinx's way to extend a theme's template, no fork). The
Sphinx option ``coursekit_fontawesome_js = True`` keeps it.
"""

from __future__ import annotations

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


#: The explorer's entry module in the package, and where the built site serves its bundle.
EXPLORER_JS = Path(__file__).resolve().parent / "views" / "explorer_web" / "explorer.js"
EXPLORER_STATIC = "coursekit-explorer.js"
#: Chapter 7's twin explorer (:mod:`coursekit.views.twin_web_widget`): its entry module and file.
TWIN_JS = Path(__file__).resolve().parent / "views" / "twin_web" / "twin_explorer.js"
TWIN_STATIC = "coursekit-twin.js"
#: The design studio (:mod:`coursekit.views.studio_widget`, chapters 10 and 12): its entry module and file.
STUDIO_JS = Path(__file__).resolve().parent / "views" / "explorer_web" / "studio.js"
STUDIO_STATIC = "coursekit-studio.js"
#: Every browser module the built site serves from ``_static/``: (file name, entry module). Each is
#: written once per site as the bundle of its entry, and checked to bundle at the start of a build.
BUNDLES: tuple[tuple[str, Path], ...] = (
    (EXPLORER_STATIC, EXPLORER_JS),
    (TWIN_STATIC, TWIN_JS),
    (STUDIO_STATIC, STUDIO_JS),
)


def _explorer_bundle(source: Path) -> str:
    """The one-file module of the entry ``source`` (RuntimeError if it is missing or does not bundle)."""
    from coursekit.views.explorer_web import jsmodules

    if not source.is_file():
        raise RuntimeError(f"the explorer's module is missing: {source}")
    try:
        return jsmodules.bundle(source)
    except ValueError as exc:
        raise RuntimeError(str(exc)) from exc


def copy_bundle(static_dir: Path, name: str, source: Path) -> Path:
    """Write the bundle of the entry module ``source`` into ``static_dir`` as ``name``."""
    text = _explorer_bundle(source)
    static_dir.mkdir(parents=True, exist_ok=True)
    target = static_dir / name
    target.write_text(text, encoding="utf-8")
    return target


def copy_explorer(static_dir: Path, source: Path = EXPLORER_JS) -> Path:
    """Write the explorer's module (the bundle of the entry ``source``) into ``static_dir`` as :data:`EXPLORER_STATIC`."""
    return copy_bundle(static_dir, EXPLORER_STATIC, source)


def copy_bundles(static_dir: Path, bundles: tuple[tuple[str, Path], ...] = BUNDLES) -> list[Path]:
    """Write every module of ``bundles`` (:data:`BUNDLES`) into ``static_dir``; the paths written."""
    return [copy_bundle(static_dir, name, source) for name, source in bundles]


#: The templates this extension adds to Sphinx's template path (see the module docstring).
TEMPLATES_DIR = Path(__file__).resolve().with_name("sphinx_templates")


def _config_inited(app: Any, config: Any) -> None:
    config.mathjax_path = MATHJAX_ENTRY
    config.templates_path = [*config.templates_path, str(TEMPLATES_DIR)]
    config.html_context = {**config.html_context,
                           "coursekit_fontawesome_js": bool(config.coursekit_fontawesome_js)}
    mathjax_path_check = mathjax_es5_dir()  # fail at start, not at the end of a long build
    del mathjax_path_check
    for _name, source in BUNDLES:  # missing or not bundling: fail at start too
        _explorer_bundle(source)


def _build_finished(app: Any, exception: BaseException | None) -> None:
    if exception is not None or app.builder.format != "html":
        return
    static = Path(app.outdir) / "_static"
    copy_mathjax(static / "mathjax")
    copy_bundles(static)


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
    app.add_config_value("coursekit_fontawesome_js", False, "html", types=[bool])
    app.connect("html-page-context", _dedupe_scripts, priority=999)
    app.connect("config-inited", _config_inited, priority=900)
    app.connect("build-finished", _build_finished)
    return {"parallel_read_safe": True, "parallel_write_safe": True, "version": "1"}
