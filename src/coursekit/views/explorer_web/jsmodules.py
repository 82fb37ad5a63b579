"""The explorer's ES modules as one module: the bundle every host loads, and the checks it passes.

The browser explorer is written as small ES modules beside this file (``numerics.js``,
``loop.js``, ``views.js``, ``ui.js`` and the entry ``explorer.js``), each importing what it
uses from the others with one-line relative imports::

    import { roots, fmt } from "./numerics.js";

A module of a sibling folder may import one of this folder's the same way, one folder up
(``import { setupCanvas } from "../explorer_web/canvas.js";``: chapter 7's twin explorer
shares the canvas helpers); a module is named by its path from the entry's folder.

Each host loads exactly one module: anywidget's ``_esm`` is one module's text (JupyterLab
imports it from a blob URL, where a relative import resolves to nothing), the slide decks
inline it in a ``<script type="module">``, and the static book ships one file in
``_static/``. So :func:`bundle` writes the modules as one ES module: the modules in
dependency order (each after the modules it imports), their import lines removed, the
``export`` keyword removed from every module but the entry, whose exports are the bundle's.
That works because the modules share one namespace once concatenated, which
:func:`problems` makes safe; :func:`bundle` refuses to build when it finds any:

* every import line has the one-line form above and names a module of its folder or of a
  sibling folder;
* every imported name is exported by that module, and used by the importing module;
* no top-level name is declared by two modules (the bundle would not parse);
* a module uses another module's top-level name only if it imports it (as a separate
  module it would otherwise fail at run time, and in the bundle it would silently work).
  The check is lexical: a local variable with another module's top-level name counts as a
  use, so modules do not shadow one another's names (rename the local).

Nothing is minified or transformed beyond that, so a line of the bundle is a line of a
module, and the browser tests that import the modules one by one test the same code.
"""

from __future__ import annotations

import functools
import os
import re
from dataclasses import dataclass
from pathlib import Path

__all__ = ["Module", "bundle", "identifiers", "modules", "problems"]

#: The only import form the modules use (one line, named imports, a module of the same folder or of a
#: sibling folder).
IMPORT = re.compile(r'^import \{([^}]*)\} from "((?:\./|\.\./[\w-]+/)[\w-]+\.js)";[ \t]*$', re.M)
_ANY_IMPORT = re.compile(r"^import\b.*$", re.M)
#: A top-level declaration: at the start of a line, optionally exported.
_DECL = re.compile(r"^(export[ \t]+)?(?:async[ \t]+)?(function\*?|const|let|var|class)[ \t]+([A-Za-z_$][\w$]*)", re.M)
_DESTRUCTURED = re.compile(r"^(export[ \t]+)?(const|let|var)[ \t]*[\[{]", re.M)
_EXPORT_LIST = re.compile(r"^export[ \t]*\{([^}]*)\};?[ \t]*$", re.M)
_EXPORT_DEFAULT = re.compile(r"^export[ \t]+default\b", re.M)


@dataclass(frozen=True)
class Module:
    """One ES module of the folder: its text, its imports and its top-level names."""

    name: str                              # path from the entry's folder: "numerics.js", "../explorer_web/canvas.js"
    text: str
    imports: tuple[tuple[str, str], ...]   # (name, module file) in order of appearance
    declared: tuple[str, ...]              # top-level names it declares
    exported: tuple[str, ...]              # names it exports (declarations and export lists)


def _names(listing: str) -> list[str]:
    return [n.strip() for n in listing.split(",") if n.strip()]


def _relative(path: Path, base: Path) -> str:
    """``path`` named from the folder ``base``: ``x.js`` beside it, ``../folder/x.js`` in a sibling."""
    return Path(os.path.relpath(os.path.normpath(path), base)).as_posix()


def _parse(path: Path, base: Path) -> Module:
    text = path.read_text(encoding="utf-8")
    imports = tuple((n, _relative(path.parent / m.group(2), base))
                    for m in IMPORT.finditer(text) for n in _names(m.group(1)))
    declared = tuple(m.group(3) for m in _DECL.finditer(text))
    exported = [m.group(3) for m in _DECL.finditer(text) if m.group(1)]
    exported += [n for m in _EXPORT_LIST.finditer(text) for n in _names(m.group(1))]
    if _EXPORT_DEFAULT.search(text):
        exported.append("default")
    return Module(_relative(path, base), text, imports, declared, tuple(exported))


def modules(entry: Path) -> list[Module]:
    """``entry`` and every module it imports (transitively), each after the modules it imports."""
    order: list[Module] = []
    seen: dict[str, Module | None] = {}   # None: on the current path (a cycle if met again)

    base = Path(entry).parent

    def visit(path: Path, via: str) -> None:
        name = _relative(path, base)
        if name in seen:
            if seen[name] is None:
                raise ValueError(f"import cycle through {name} (imported by {via})")
            return
        if not path.is_file():
            raise ValueError(f"{via} imports {name}, which is not in {path.parent}")
        seen[name] = None
        module = _parse(path, base)
        for target in dict.fromkeys(m for _, m in module.imports):
            visit(base / target, name)
        seen[name] = module
        order.append(module)

    visit(Path(entry), "the entry")
    return order


# ---------------------------------------------------------------- a small JavaScript scanner

_TOKEN = re.compile(r"""
    (?P<ws>\s+)
  | (?P<line>//[^\n]*)
  | (?P<block>/\*.*?\*/)
  | (?P<str>"(?:[^"\\\n]|\\.)*"|'(?:[^'\\\n]|\\.)*')
  | (?P<num>\.?\d[\w.]*)
  | (?P<name>[A-Za-z_$][\w$]*)
  | (?P<punct>\?\.|[{}()\[\];,.:?`/]|[^\s\w$"'`/{}()\[\];,.:?]+)
""", re.X | re.S)
_REGEX = re.compile(r"/(?:[^/\\\[\n]|\\.|\[(?:[^\]\\\n]|\\.)*\])+/[a-z]*")
_TEMPLATE_TEXT = re.compile(r"(?:[^`\\$]|\\.|\$(?!\{))*", re.S)
#: Tokens after which a ``/`` starts a regular expression, not a division.
_BEFORE_REGEX = {"(", ",", "=", ":", "[", "!", "&", "&&", "|", "||", "?", "{", "}", ";", "return",
                 "typeof", "=>", "==", "===", "!=", "!==", "+", "-", "*", "%", "<", ">", "<=", ">=", "", "&&=", "??"}


def identifiers(source: str) -> list[str]:
    """The identifiers ``source`` uses as names: not in strings, comments or regular expressions,
    not a property after ``.``, not an object key (``{key: ...}``); template ``${...}`` parts count."""
    out: list[str] = []
    i, n = 0, len(source)
    prev = ""               # the previous significant token
    pending: str | None = None   # a name waiting to see whether ':' (a key) follows
    pending_key_ok = False
    braces: list[str] = []  # "{" of code, "${" of a template substitution
    in_template = False

    def flush(nxt: str) -> None:
        nonlocal pending
        if pending is not None and not (nxt == ":" and pending_key_ok):
            out.append(pending)
        pending = None

    while i < n:
        if in_template:
            m = _TEMPLATE_TEXT.match(source, i)
            i = m.end()
            if i >= n:
                break
            if source[i] == "`":
                in_template, i, prev = False, i + 1, "`"
            else:               # "${"
                braces.append("${")
                in_template, i, prev = False, i + 2, "("
            continue
        if source[i] == "/" and prev in _BEFORE_REGEX and not source.startswith(("//", "/*"), i):
            m = _REGEX.match(source, i)
            if m:
                flush("")
                i, prev = m.end(), "regex"
                continue
        m = _TOKEN.match(source, i)
        if m is None:
            raise ValueError(f"cannot scan the JavaScript at offset {i}: {source[i:i + 40]!r}")
        i = m.end()
        kind, tok = m.lastgroup, m.group(0)
        if kind in ("ws", "line", "block"):
            continue
        flush(tok)
        if kind == "name":
            if prev not in (".", "?."):
                pending, pending_key_ok = tok, prev in ("{", ",")
        elif tok == "`":
            in_template = True
        elif tok == "{":
            braces.append("{")
        elif tok == "}":
            if braces and braces.pop() == "${":
                in_template = True
        prev = tok
    flush("")
    return out


def problems(entry: Path) -> list[str]:
    """What would make the bundle of ``entry`` wrong (see the module docstring); empty if none."""
    mods = modules(entry)
    by_name = {m.name: m for m in mods}
    owner: dict[str, str] = {}
    found: list[str] = []
    for m in mods:
        for line in _ANY_IMPORT.findall(m.text):
            if not IMPORT.match(line):
                found.append(f"{m.name}: an import must read `import {{ a, b }} from \"./x.js\";` "
                             f"on one line: {line.strip()}")
        if _DESTRUCTURED.search(m.text):
            found.append(f"{m.name}: a top-level destructuring declaration (declare one name at a time)")
        if m.name != mods[-1].name and (_EXPORT_LIST.search(m.text) or _EXPORT_DEFAULT.search(m.text)):
            found.append(f"{m.name}: only the entry module may have an export list or a default export")
        for name in m.declared:
            if name in owner:
                found.append(f"{name} is declared at the top level of both {owner[name]} and {m.name}")
            else:
                owner[name] = m.name
    for m in mods:
        imported = {n for n, _ in m.imports}
        for name, target in m.imports:
            if not re.fullmatch(r"[A-Za-z_$][\w$]*", name):
                found.append(f"{m.name} imports {name} from {target}: the bundle shares one namespace, "
                             "so an import cannot rename (import the name as it is)")
            elif name not in by_name[target].exported:
                found.append(f"{m.name} imports {name} from {target}, which does not export it")
            if name in m.declared:
                found.append(f"{m.name} imports {name} and declares it too")
        body = IMPORT.sub("", m.text)
        used = set(identifiers(body))
        for name in sorted(imported - used):
            found.append(f"{m.name} imports {name} but does not use it")
        for name in sorted(used - imported - set(m.declared)):
            if name in owner:
                found.append(f"{m.name} uses {name} of {owner[name]} without importing it "
                             "(or a local of that name shadows it: rename the local)")
    return found


def _strip(module: Module, entry: bool) -> str:
    text = IMPORT.sub("", module.text)
    if not entry:
        text = re.sub(r"^export[ \t]+(?=(?:async[ \t]+)?(?:function|const|let|var|class)\b)", "", text, flags=re.M)
    text = re.sub(r"\n{3,}", "\n\n", text.strip("\n"))
    return text + "\n"


_SIBLING = re.compile(r'^import \{[^}]*\} from "\.\./([\w-]+)/', re.M)


def _stamp(entry: Path) -> tuple[tuple[str, int, int], ...]:
    """The modules' folders as they are on disk (the entry's, and every sibling folder one imports from)."""
    folders, todo = set(), [Path(entry).parent]
    while todo:
        folder = todo.pop()
        if folder in folders:
            continue
        folders.add(folder)
        for p in folder.glob("*.js"):
            todo += [folder.parent / f for f in _SIBLING.findall(p.read_text(encoding="utf-8"))]
    return tuple((str(p), p.stat().st_mtime_ns, p.stat().st_size)
                 for folder in sorted(folders) for p in sorted(folder.glob("*.js")))


@functools.lru_cache(maxsize=8)
def _bundle(entry: Path, stamp: tuple[tuple[str, int, int], ...]) -> str:
    del stamp  # the cache key: the folder's modules as they are on disk
    found = problems(entry)
    if found:
        raise ValueError("the explorer's modules do not bundle: " + "; ".join(found))
    mods = modules(entry)
    names = ", ".join(m.name for m in mods)
    head = (f"// {entry.name} and the modules it imports, as one ES module: {names}, in that order,\n"
            "// their import lines removed, only the entry's exports kept. Built by\n"
            "// coursekit.views.explorer_web.bundle(); edit those modules, not this text.\n")
    parts = [f"\n// {'=' * 66} {m.name}\n\n{_strip(m, m is mods[-1])}" for m in mods]
    return head + "".join(parts)


def bundle(entry: Path) -> str:
    """The ES module text of ``entry`` with every module it imports (see the module docstring).

    Raises :class:`ValueError` listing the :func:`problems` if there are any.
    """
    entry = Path(entry).resolve()
    if not entry.is_file():
        raise ValueError(f"the explorer's entry module is missing: {entry}")
    return _bundle(entry, _stamp(entry))
