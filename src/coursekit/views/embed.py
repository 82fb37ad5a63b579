"""The static embeds' shared pieces: the JSON child and the module script that mounts a browser view.

Each browser view of the course (chapter 5's root-locus explorer, chapter 7's twin explorer, the
design studio of chapters 10 and 12) is embedded in a static page as a ``<div class="ck-KIND">``
holding its starting state as ``<script type="application/json">`` and a paragraph
``ck-KIND-fallback`` for a reader whose browser does not run it, followed by a module script that
imports the view's one ES module and mounts it on every such ``div`` not mounted yet (a page may
hold several). :func:`script_json` writes the JSON; :func:`mount_script` writes the script.
"""

from __future__ import annotations

import json

__all__ = ["mount_script", "script_json"]


def script_json(data: object) -> str:
    """JSON safe inside ``<script type="application/json">`` (no ``</script>``, no ``<!--``)."""
    text = json.dumps(data, allow_nan=False, separators=(",", ":"), ensure_ascii=True)
    return text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")


def mount_script(kind: str, url: str, *, what: str, mount: str = "mountStatic") -> str:
    """The module script that mounts every ``div.ck-<kind>`` of the page with the module at ``url``
    (as the page should write it: escape it first if it needs escaping) and its export ``mount``;
    on failure the fallback paragraph says "<what> could not start" and why."""
    if not kind.isidentifier() or not mount.isidentifier():
        raise ValueError(f"kind and mount must be plain names, got {kind!r} and {mount!r}")
    if '"' in url or "\n" in url:
        raise ValueError(f"url must not hold a double quote or a line break, got {url!r}")
    return f"""\
<script type="module">
for (const el of document.querySelectorAll("div.ck-{kind}:not([data-ck-mounted])")) {{
  el.dataset.ckMounted = "1";
  const note = el.querySelector(".ck-{kind}-fallback");
  import("{url}")
    .then((m) => {{ m.{mount}(el); if (note) note.remove(); }})
    .catch((e) => {{ if (note) note.textContent = "{what} could not start: " + e; }});
}}
</script>"""
