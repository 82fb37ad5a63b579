"""MyST in a notebook's markdown cells, as the Markdown nbconvert renders on a slide (:mod:`coursekit.slides`).

nbconvert knows CommonMark, not MyST: a role such as ``{glue:text}`w_K:.4f``` or a directive such
as ``:::{exercise}`` would reach the audience as raw text. :func:`myst_to_markdown` turns

* glue roles and directives (``glue:text``, ``glue:math``, ``glue:md``) into their values, from the
  notebook's glue outputs, formatted as myst-nb formats them; a ``glue:math`` with a label is numbered;
* references into plain text: ``{ref}`` into the section's heading (or the exercise's number),
  ``{doc}`` into the page's title, ``{eq}`` into the equation's number, ``{term}`` into its text
  (an explicit ``text <target>`` always wins); citations into author and year;
* exercises and admonitions (``admonition``, ``note``, ``tip``, ``dropdown``...) into titled boxes,
  and leaves solutions out (and label lines, directive options and comments).

:func:`leftover_myst` finds what would still show raw.
"""

from __future__ import annotations

import ast
import html
import json
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

__all__ = ["Context", "book_context", "chapter_numbers", "default_slide_type", "glue_store",
           "leftover_myst", "myst_to_markdown", "split_cell"]

GLUE_MIME = "application/papermill.record/"
BOXES = {"note", "tip", "hint", "important", "warning", "caution", "attention", "danger", "error",
         "seealso", "admonition", "dropdown", "exercise"}
LEFT_OUT = {"solution", "toctree", "bibliography", "glossary", "raw"}
_ROLE = re.compile(r"\{([\w:+.-]+)\}`([^`]*)`")
_TOKEN = re.compile(r"\{([\w:+.-]+)\}`([^`]*)`|``.+?``|`[^`]+`")
_FENCE = re.compile(r"^(\s*)(`{3,}|:{3,})\s*(?:\{([\w:+.-]+)\})?\s*(.*)$")
_LABEL_LINE = re.compile(r"^\s*\(([\w.:-]+)\)=\s*$")
_HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
_OPTION = re.compile(r"^\s*:([\w-]+):\s*(.*)$")
#: Raw MyST a reader must never see on a slide.
_RAW = re.compile(r"\{(glue|ref|doc|numref|eq|term|cite|download|abbr|math)[\w:-]*\}|^\s*:::|^\s*```+\s*\{"
                  r"|^\s*\([\w.:-]+\)=\s*$|^\s*:(label|class|name):", re.M)


# ------------------------------------------------------------------ what the chapters refer to

@dataclass
class Context:
    """What :func:`myst_to_markdown` resolves: ``labels`` (section label -> heading), ``titles``
    (document path without suffix -> its title), ``cites`` (bib key -> (authors, year)), the
    chapter's ``glue`` values, and its exercises' and equations' numbers."""

    labels: dict[str, str] = field(default_factory=dict)
    titles: dict[str, str] = field(default_factory=dict)
    cites: dict[str, tuple[str, str]] = field(default_factory=dict)
    glue: dict[str, dict[str, Any]] = field(default_factory=dict)
    numbers: dict[str, str] = field(default_factory=dict)
    doc: str = "notebooks/x"


def _plain(text: str) -> str:
    return _ROLE.sub(lambda m: _role_text(m.group(2)), text).replace("*", "").strip()


def _role_text(content: str) -> str:
    match = re.match(r"^(.*?)\s*<([^<>]+)>$", content, re.S)
    return match.group(1) if match else content


def _sources(root: Path) -> dict[str, str]:
    texts = {}
    for path in sorted((root / "notebooks").glob("*.ipynb")):
        nb = json.loads(path.read_text(encoding="utf-8"))
        texts[f"notebooks/{path.stem}"] = "\n\n".join(
            "".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "markdown")
    for path in sorted((root / "book").glob("*.md")):
        texts[f"book/{path.stem}"] = path.read_text(encoding="utf-8")
    return texts


def _bib(root: Path) -> dict[str, tuple[str, str]]:
    path = root / "book" / "references.bib"
    text = path.read_text(encoding="utf-8") if path.is_file() else ""
    cites = {}
    for key, body in re.findall(r"@\w+\{([^,\s]+),(.*?)\n\}", text, re.S):
        authors = re.search(r"author\s*=\s*\{(.*?)\},?\s*\n", body, re.S)
        year = re.search(r"year\s*=\s*\{?(\d{4})", body)
        names = [a.split(",")[0].strip() if "," in a else a.split()[-1]
                 for a in (authors.group(1).split(" and ") if authors else [key])]
        who = names[0] if len(names) == 1 else (" and ".join(names) if len(names) == 2 else f"{names[0]} et al.")
        cites[key] = (re.sub(r"[{}\\]", "", who), year.group(1) if year else "")
    return cites


def book_context(root: Path) -> Context:
    """Labels, titles and citations of the whole book (notebooks and ``book/`` pages)."""
    ctx = Context(cites=_bib(root))
    for doc, text in _sources(root).items():
        lines = text.splitlines()
        for i, line in enumerate(lines):
            heading = _HEADING.match(line)
            if heading and doc not in ctx.titles and len(heading.group(1)) == 1:
                ctx.titles[doc] = _plain(heading.group(2))
            label = _LABEL_LINE.match(line)
            if label:
                after = next((x for x in lines[i + 1:] if x.strip()), "")
                heading = _HEADING.match(after)
                ctx.labels[label.group(1)] = _plain(heading.group(2)) if heading else label.group(1)
    return ctx


# ------------------------------------------------------------------ MyST -> Markdown

def _glue_value(ctx: Context, key: str, kind: str) -> str:
    name, _, spec = key.partition(":")
    data = ctx.glue.get(name.split("::")[-1].strip())
    if data is None:
        raise ValueError(f"{ctx.doc}: no glue value named {name!r}")
    if kind == "math" or (kind == "" and "text/latex" in data):
        latex = data.get("text/latex", data.get("text/plain", "")).strip().strip("$")
        return latex.replace("\\displaystyle", "").strip()
    if kind == "md" and "text/markdown" in data:
        return data["text/markdown"]
    text = data.get("text/plain", "")
    try:
        value: Any = ast.literal_eval(text)
    except (SyntaxError, ValueError):
        value = text
    if not spec:
        return str(value)
    kind_char = spec[-1]
    if kind_char in "bcdoxX":
        value = int(value)
    elif kind_char in "eEfFgGn%":
        value = float(value)
    elif kind_char == "s":
        value = str(value)
    return format(value, spec) if kind_char != "t" else str(value)


def _role(ctx: Context, name: str, content: str) -> str:
    if name.startswith("glue"):
        value = _glue_value(ctx, content, name.partition(":")[2])
        return f"${value}$" if name == "glue:math" else value
    explicit = re.match(r"^(.*?)\s*<([^<>]+)>$", content, re.S)
    text, target = (explicit.group(1), explicit.group(2)) if explicit else (None, content)
    if name.startswith("cite"):
        found = [ctx.cites.get(k.strip(), (k.strip(), "")) for k in target.split(",")]
        if name == "cite:t":
            return "; ".join(f"{who} ({year})" for who, year in found)
        return "(" + "; ".join(f"{who}, {year}" for who, year in found) + ")"
    if name == "eq":
        return f"({ctx.numbers.get(target, '?')})"
    if text:
        return text.replace("{number}", ctx.numbers.get(target, "")).replace("%s", ctx.numbers.get(target, ""))
    if name in ("ref", "numref"):
        return ctx.numbers.get(target) or ctx.labels.get(target) or target
    if name == "doc":
        base = ctx.doc.rsplit("/", 1)[0]
        parts: list[str] = []
        for part in (target if target.startswith("/") else f"{base}/{target}").strip("/").split("/"):
            if part == "..":
                parts = parts[:-1]
            elif part not in ("", "."):
                parts.append(part)
        title = ctx.titles.get("/".join(parts), target.rsplit("/", 1)[-1])
        return re.sub(r"^(\d+)\. ", r"\1\\. ", title)   # "4. Open-..." at a line's start is no list
    if name == "math":
        return f"${content}$"
    if name in ("sub", "sup"):
        return f"<{name}>{html.escape(content)}</{name}>"
    return content


def _inline(ctx: Context, text: str) -> str:
    # one left-to-right scan, so that inline code is left alone and never taken for a role
    return _TOKEN.sub(lambda m: _role(ctx, m.group(1), m.group(2)) if m.group(1) else m.group(0), text)


def _box(kind: str, title: str, body: str, css: str = "") -> str:
    return (f'<div class="ck-box ck-{kind} {css}">\n<p class="ck-box-title">{html.escape(title)}</p>\n\n'
            f"{body.strip()}\n\n</div>")


def _directive(ctx: Context, name: str, arg: str, body: list[str]) -> str:
    options: dict[str, str] = {}
    while body and _OPTION.match(body[0]):
        key, value = _OPTION.match(body[0]).groups()  # type: ignore[union-attr]
        options[key] = value
        body = body[1:]
    if name in LEFT_OUT:
        return ""
    if name.startswith("glue"):
        key = arg or (body[0].strip() if body else "")
        value = _glue_value(ctx, key, name.partition(":")[2])
        if name == "glue:math" or (name == "glue" and "$" not in value and "\\" in value):
            tag = ctx.numbers.get(options.get("label", ""), "").strip("()")
            suffix = " \\tag{" + tag + "}" if tag else ""
            return f"$$\n{value}{suffix}\n$$"
        return value
    if name == "math":
        return "$$\n" + "\n".join(body) + "\n$$"
    inner = _myst_lines(ctx, body)
    if name == "exercise":
        number = ctx.numbers.get(options.get("label", ""), "Exercise")
        return _box("exercise", f"{number}: {_inline(ctx, arg)}" if arg else number, inner)
    if name in BOXES:
        title = _inline(ctx, arg) if arg else name.capitalize()
        return _box(name if name != "admonition" else "note", title, inner, options.get("class", ""))
    if name in ("code-block", "code", "code-cell", "sourcecode"):
        return "```" + (arg.split()[0] if arg else "") + "\n" + "\n".join(body) + "\n```"
    return inner


def _myst_lines(ctx: Context, lines: list[str]) -> str:
    out: list[str] = []
    i = 0
    while i < len(lines):
        line = lines[i]
        fence = _FENCE.match(line)
        if fence:
            marks, name, arg = fence.group(2), fence.group(3), fence.group(4)
            end = i + 1
            while end < len(lines) and not re.match(rf"^\s*{re.escape(marks[0])}{{{len(marks)},}}\s*$", lines[end]):
                end += 1
            body = lines[i + 1:end]
            if name:
                out.append(_directive(ctx, name, arg.strip(), body))
            elif marks[0] == "`":
                out.extend([line, *body, lines[end] if end < len(lines) else marks])
            else:
                out.append(_myst_lines(ctx, body))
            i = end + 1
            continue
        if _LABEL_LINE.match(line) or line.strip() == "+++" or re.match(r"^\s*%", line):
            i += 1
            continue
        out.append(_inline(ctx, line))
        i += 1
    return "\n".join(out)


def myst_to_markdown(text: str, ctx: Context) -> str:
    """The Markdown nbconvert renders for a MyST cell: roles and directives resolved (see the module doc)."""
    return re.sub(r"\n{3,}", "\n\n", _myst_lines(ctx, text.splitlines())).strip()


def leftover_myst(text: str) -> list[str]:
    """The raw MyST left in ``text`` (a slide's visible text): roles, fences, labels, options."""
    return sorted({m.group(0).strip() for m in _RAW.finditer(text)})


# ------------------------------------------------------------------ a chapter's cells

def split_cell(source: str) -> list[str]:
    """A markdown cell cut before each heading and each top-level exercise (fences kept whole)."""
    blocks: list[list[str]] = [[]]
    fence = None
    for line in source.splitlines():
        match = _FENCE.match(line)
        if fence is None and (_HEADING.match(line) or (match and match.group(3) == "exercise")
                              or _LABEL_LINE.match(line)) and any(x.strip() for x in blocks[-1]) \
                and not _LABEL_LINE.match(next((x for x in reversed(blocks[-1]) if x.strip()), "")):
            blocks.append([])
        if match and fence is None and (match.group(3) or match.group(2)[0] == "`"):
            fence = match.group(2)
        elif fence and re.match(rf"^\s*{re.escape(fence[0])}{{{len(fence)},}}\s*$", line):
            fence = None
        blocks[-1].append(line)
    return ["\n".join(b) for b in blocks if any(x.strip() for x in b)]


def default_slide_type(markdown: str) -> str:
    for line in markdown.splitlines():
        if not line.strip() or _LABEL_LINE.match(line):
            continue
        heading = _HEADING.match(line)
        if heading:
            return "slide" if len(heading.group(1)) <= 2 else "subslide"
        fence = _FENCE.match(line)
        return "subslide" if fence and fence.group(3) == "exercise" else "-"
    return "-"


def glue_store(nb: Any) -> dict[str, dict[str, Any]]:
    store = {}
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            name = out.get("metadata", {}).get("scrapbook", {}).get("name")
            if name:
                store[name] = {k[len(GLUE_MIME):]: "".join(v) if isinstance(v, list) else v
                               for k, v in out.get("data", {}).items() if k.startswith(GLUE_MIME)}
    return store


def chapter_numbers(nb: Any) -> dict[str, str]:
    numbers: dict[str, str] = {}
    text = "\n".join(c.source for c in nb.cells if c.cell_type == "markdown")
    for kind, prefix in (("exercise", "Exercise "), ("glue:math", ""), ("math", "")):
        found = re.findall(rf"^\s*(?:`{{3,}}|:{{3,}})\s*\{{{re.escape(kind)}\}}[^\n]*\n(?:\s*:[\w-]+:.*\n)*?"
                           rf"\s*:label:\s*(\S+)", text, re.M)
        for n, label in enumerate(found, 1):
            numbers[label] = f"{prefix}{n}"
    eqs = [k for k, v in numbers.items() if v.isdigit()]
    for n, label in enumerate(sorted(eqs, key=text.find), 1):
        numbers[label] = str(n)
    return numbers
