"""What an assignment is made of, read from a chapter's notebook (which is never changed).

A chapter asks a checked exercise in three cells: a Markdown ``:::{exercise}`` block (with its
``:label:``), a code cell that calls ``check_answer("chN.exM", my_answer)``, and a Markdown
``:::{solution} <label>`` block whose ```` ```python ```` fence is the solution. :func:`read_chapter`
finds them, gives each exercise its own answer variable (``answer_ch5_ex1``), turns the MyST of
the statement into Markdown that plain Jupyter shows (roles resolved: ``{glue:text}`` from the
chapter's stored outputs, ``{ref}`` to the section's heading), and keeps of the chapter's code
only the statements the exercises build on (:func:`context_statements`): the names the starter
and solution cells use, and what those names are computed from, in the chapter's order.
"""

from __future__ import annotations

import ast
import builtins
import json
import re
from dataclasses import dataclass
from pathlib import Path

from coursekit.exercises import Exercise, exercises

__all__ = ["ChapterSource", "ExerciseSource", "read_chapter", "answer_variable", "checked_name",
           "notebook_of", "context_statements"]

NOTEBOOKS = Path(__file__).resolve().parents[3] / "notebooks"

_BLOCK = re.compile(r"^:::\{(exercise|solution)\}[ \t]*(\S*)[ \t]*\n(.*?)^:::[ \t]*$", re.M | re.S)
_CHECK = re.compile(r"check_answer\(\s*[\"'](ch\d+\.ex\d+)[\"']")
_FENCE = re.compile(r"^```python[ \t]*\n(.*?)^```[ \t]*$", re.M | re.S)
_ROLE = re.compile(r"\{([\w:-]+)\}`([^`]*)`")
_LABEL = re.compile(r"^\(([\w-]+)\)=[ \t]*\n+#+[ \t]+(.+)$", re.M)


def answer_variable(exercise_id: str) -> str:
    """The variable a student's notebook answers ``exercise_id`` in: ``"ch5.ex1"`` -> ``answer_ch5_ex1``."""
    return "answer_" + exercise_id.replace(".", "_")


@dataclass(frozen=True)
class ExerciseSource:
    """One checked exercise as the assignment asks it."""

    exercise: Exercise
    label: str
    statement: str        # Markdown (MyST roles resolved)
    starter: str          # the student's code cell: the chapter's, answering in `variable`, no checker
    solution: str         # the chapter's solution code, answering in `variable`, no checker

    @property
    def variable(self) -> str:
        return answer_variable(self.exercise.id)


@dataclass(frozen=True)
class ChapterSource:
    """A chapter's checked exercises and the code of the chapter they build on."""

    chapter: int
    title: str
    notebook: Path
    context: tuple[str, ...]              # code cells (the chapter's statements, sliced)
    exercises: tuple[ExerciseSource, ...]

    @property
    def name(self) -> str:
        return f"ch{self.chapter:02d}"


def notebook_of(chapter: int, notebooks: Path = NOTEBOOKS) -> Path:
    """The chapter's notebook, ``notebooks/NN_*.ipynb``."""
    found = sorted(notebooks.glob(f"{chapter:02d}_*.ipynb"))
    if len(found) != 1:
        raise ValueError(f"chapter: expected one notebook {chapter:02d}_*.ipynb in {notebooks}, found {found}")
    return found[0]


def _source(cell: dict) -> str:
    src = cell.get("source", "")
    return "".join(src) if isinstance(src, list) else src


def _title(cells: list[dict], path: Path) -> str:
    for cell in cells:
        if cell["cell_type"] == "markdown":
            m = re.search(r"^#[ \t]+(.+)$", _source(cell), re.M)
            if m:
                return m.group(1).strip()
    return path.stem


def _glued(cells: list[dict]) -> dict[str, dict[str, str]]:
    """Every value the chapter glued, by name: its stored mime bundle, prefix removed."""
    out: dict[str, dict[str, str]] = {}
    for cell in cells:
        for o in cell.get("outputs", []):
            sb = o.get("metadata", {}).get("scrapbook")
            if sb:
                pre = sb.get("mime_prefix", "")
                out[sb["name"]] = {k[len(pre):]: "".join(v) if isinstance(v, list) else v
                                   for k, v in o.get("data", {}).items() if k.startswith(pre)}
    return out


def _glue_text(bundle: dict[str, str] | None, spec: str) -> str | None:
    if bundle is None:
        return None
    text = bundle.get("text/plain", "")
    m = re.fullmatch(r"(?:np\.\w+\()?(.*?)\)?", text.strip())
    try:
        value = ast.literal_eval(m.group(1) if m else text)
    except (ValueError, SyntaxError):
        return text.strip("'\"") or None
    if spec and isinstance(value, (int, float)) and not isinstance(value, bool):
        try:
            return format(int(value) if spec.endswith("d") else value, spec)
        except ValueError:
            return str(value)
    return str(value)


class _Roles:
    """Rewrites MyST roles as plain Markdown, from the chapter's glue and section labels."""

    def __init__(self, cells: list[dict], notebooks: Path):
        self.glue = _glued(cells)
        self.sections = {m.group(1): m.group(2).strip() for c in cells if c["cell_type"] == "markdown"
                         for m in _LABEL.finditer(_source(c))}
        self.notebooks = notebooks

    def _doc(self, target: str) -> str:
        path = self.notebooks / f"{target.rsplit('/', 1)[-1]}.ipynb"
        if path.exists():
            return "chapter *" + _title(json.loads(path.read_text(encoding="utf-8"))["cells"], path) + "*"
        return f"*{target}*"

    def _one(self, m: re.Match[str]) -> str:
        role, body = m.group(1), m.group(2)
        text = re.fullmatch(r"(.+?)\s*<([^>]+)>", body, re.S)
        shown, target = (text.group(1), text.group(2)) if text else (None, body)
        if role.startswith("glue"):
            name, _, spec = target.partition(":")
            bundle = self.glue.get(name)
            if role == "glue:md" and bundle and "text/markdown" in bundle:
                return bundle["text/markdown"]
            if role == "glue:math" and bundle and "text/latex" in bundle:
                return bundle["text/latex"]
            value = _glue_text(bundle, spec)
            if value is None:
                raise ValueError(f"the chapter glues no value {name!r} (used by an exercise's statement)")
            return value
        if role in ("ref", "numref"):
            return shown or (f"section *{self.sections[target]}*" if target in self.sections
                             else "the chapter")
        if role == "doc":
            return shown or self._doc(target)
        if role == "eq":
            return f"the chapter's equation ({target})"
        if role.startswith("cite"):
            return target
        return shown or target          # {term}, {math}, ... : their text

    def __call__(self, text: str) -> str:
        return _ROLE.sub(self._one, text)


def _statement_body(body: str) -> str:
    """A directive's body without its ``:option:`` lines."""
    return re.sub(r"\A(?:[ \t]*:[\w-]+:.*\n)*", "", body).strip()


def checked_name(code: str, exercise_id: str) -> str | None:
    """The variable ``code`` hands to ``check_answer(exercise_id, ...)``, if it hands one (``my_answer``)."""
    for node in ast.walk(ast.parse(code)):
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "check_answer"
                and len(node.args) > 1 and isinstance(node.args[0], ast.Constant)
                and node.args[0].value == exercise_id and isinstance(node.args[1], ast.Name)):
            return node.args[1].id
    return None


def _rename_answer(code: str, exercise_id: str, answer_name: str | None = "my_answer") -> str:
    """The student's answer variable (``answer_name``, ``my_answer`` in most chapters) becomes the
    exercise's own; ``check_answer(id, expr)`` becomes ``answer_... = expr`` (or is dropped when it
    checks the variable itself)."""
    var = answer_variable(exercise_id)
    names = {"my_answer", var} | ({answer_name} if answer_name else set())
    tree = ast.parse(code)
    lines = code.splitlines()
    edits: list[tuple[int, int, str]] = []
    for node in tree.body:
        call = node.value if isinstance(node, (ast.Expr, ast.Assert)) else None
        if isinstance(node, ast.Assert):
            call = node.test.value if isinstance(node.test, ast.Attribute) else node.test
        if (isinstance(call, ast.Call) and isinstance(call.func, ast.Name) and call.func.id == "check_answer"
                and call.args and isinstance(call.args[0], ast.Constant) and call.args[0].value == exercise_id):
            arg = ast.get_source_segment(code, call.args[1]) if len(call.args) > 1 else "None"
            indent = re.match(r"\s*", lines[node.lineno - 1]).group(0)
            new = "" if arg in names else f"{indent}{var} = {arg}"
            edits.append((node.lineno - 1, node.end_lineno, new))
    for start, end, new in reversed(edits):
        lines[start:end] = [new] if new else []
    out = "\n".join(lines)
    for name in names - {var}:
        out = re.sub(rf"(?<![\w.]){re.escape(name)}\b", var, out)
    return out.strip("\n")


# ---------------------------------------------------------------- the chapter's code the exercises use

def _bound_in(node: ast.AST) -> set[str]:
    names: set[str] = set()
    for n in ast.walk(node):
        if isinstance(n, ast.Name) and isinstance(n.ctx, (ast.Store, ast.Del)):
            names.add(n.id)
        elif isinstance(n, ast.arg):
            names.add(n.arg)
        elif isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names.add(n.name)
        elif isinstance(n, (ast.Import, ast.ImportFrom)):
            names.update((a.asname or a.name).split(".")[0] for a in n.names)
    return names


def _loads(node: ast.AST, bound: frozenset[str] = frozenset()) -> set[str]:
    """The names ``node`` reads from the enclosing (notebook) scope."""
    out: set[str] = set()
    if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
        for d in getattr(node, "decorator_list", []) + node.args.defaults + node.args.kw_defaults:
            if d is not None:
                out |= _loads(d, bound)
        inner = bound | _bound_in(node)
        for child in (node.body if isinstance(node.body, list) else [node.body]):
            out |= _loads(child, inner)
        return out
    if isinstance(node, (ast.ListComp, ast.SetComp, ast.DictComp, ast.GeneratorExp)):
        inner = bound | {n.id for g in node.generators for n in ast.walk(g.target) if isinstance(n, ast.Name)}
        for child in ast.iter_child_nodes(node):
            out |= _loads(child, inner)
        return out
    if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Load) and node.id not in bound:
        out.add(node.id)
    for child in ast.iter_child_nodes(node):
        out |= _loads(child, bound)
    return out


def _defines(stmt: ast.stmt) -> tuple[set[str], set[str]]:
    """(names the statement binds, of them those it surely rebinds, so earlier values are not needed)."""
    if isinstance(stmt, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
        return {stmt.name}, {stmt.name}
    if isinstance(stmt, (ast.Import, ast.ImportFrom)):
        names = {(a.asname or a.name).split(".")[0] for a in stmt.names}
        return names, names
    if isinstance(stmt, (ast.Assign, ast.AnnAssign, ast.AugAssign)):
        targets = stmt.targets if isinstance(stmt, ast.Assign) else [stmt.target]
        plain = {n.id for t in targets for n in ast.walk(t) if isinstance(n, ast.Name)
                 and isinstance(n.ctx, ast.Store)}
        mutated = {n.id for t in targets if not isinstance(t, (ast.Name, ast.Tuple, ast.List))
                   for n in ast.walk(t) if isinstance(n, ast.Name)}
        killed = set() if isinstance(stmt, ast.AugAssign) else plain
        return plain | mutated, killed
    if isinstance(stmt, ast.Expr):
        call = stmt.value
        if isinstance(call, ast.Call) and isinstance(call.func, ast.Attribute):
            root = call.func.value
            while isinstance(root, (ast.Attribute, ast.Subscript)):
                root = root.value
            if isinstance(root, ast.Name):
                return {root.id}, set()      # obj.method(...): may change obj
        return set(), set()
    binds: set[str] = set()             # a compound statement: what its statements bind or change
    for field in ("target", "items", "body", "orelse", "finalbody", "handlers", "cases"):
        value = getattr(stmt, field, None)
        for part in value if isinstance(value, list) else [value] if value is not None else []:
            if isinstance(part, ast.stmt):
                binds |= _defines(part)[0]
            elif isinstance(part, (ast.excepthandler, ast.match_case)):
                binds |= {b for child in part.body for b in _defines(child)[0]}
            elif isinstance(part, ast.withitem) and part.optional_vars is not None:
                binds |= {n.id for n in ast.walk(part.optional_vars) if isinstance(n, ast.Name)}
            elif isinstance(part, ast.expr):
                binds |= {n.id for n in ast.walk(part) if isinstance(n, ast.Name)}
    return binds, set()


def _code_only(source: str) -> str:
    """A cell's Python without IPython magics and shell escapes."""
    return "\n".join("" if re.match(r"\s*[%!]", line) else line for line in source.splitlines())


def context_statements(cells: list[str], uses: set[str]) -> list[str]:
    """The statements of ``cells`` (code, in order) needed to define ``uses``, as cells (empty ones dropped)."""
    parsed: list[tuple[int, str, ast.stmt]] = []
    for i, cell in enumerate(cells):
        code = _code_only(cell)
        parsed += [(i, code, s) for s in ast.parse(code).body]
    needed = set(uses) - set(dir(builtins))
    keep: list[bool] = [False] * len(parsed)
    for k in range(len(parsed) - 1, -1, -1):
        _, _, stmt = parsed[k]
        binds, killed = _defines(stmt)
        if binds & needed:
            keep[k] = True
            needed = (needed - killed) | (_loads(stmt) - set(dir(builtins)))
    out: dict[int, list[str]] = {}
    for (i, code, stmt), kept in zip(parsed, keep):
        if kept:
            out.setdefault(i, []).append(ast.get_source_segment(code, stmt, padded=True) or ast.unparse(stmt))
    return ["\n".join(parts) for _, parts in sorted(out.items())]


def _free_names(codes: list[str]) -> set[str]:
    """The names a sequence of code cells reads before binding them itself."""
    defined: set[str] = set()
    free: set[str] = set()
    for code in codes:
        for stmt in ast.parse(_code_only(code)).body:
            free |= _loads(stmt) - defined
            defined |= _defines(stmt)[0] | _bound_in(stmt)
    return free


def read_chapter(chapter: int, notebooks: Path = NOTEBOOKS) -> ChapterSource:
    """The chapter's checked exercises, from its notebook (ValueError if one is not asked as expected)."""
    path = notebook_of(chapter, notebooks)
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    roles = _Roles(cells, notebooks)
    known = {i: e for i, e in exercises().items() if i.startswith(f"ch{chapter}.")}
    statements: dict[str, tuple[int, str]] = {}      # label -> (cell index, body)
    solutions: dict[str, str] = {}
    last_label: str | None = None
    asked: list[tuple[str, str, str, int]] = []      # (id, label, starter, cell index)
    for i, cell in enumerate(cells):
        src = _source(cell)
        if cell["cell_type"] == "markdown":
            for m in _BLOCK.finditer(src):
                kind, arg, body = m.groups()
                if kind == "exercise":
                    label = re.search(r"^:label:\s*(\S+)", body, re.M)
                    last_label = label.group(1) if label else None
                    if last_label:
                        statements[last_label] = (i, body)
                else:
                    solutions[arg] = body
        elif cell["cell_type"] == "code":
            ids = _CHECK.findall(src)
            tags = cell.get("metadata", {}).get("tags", [])
            if ids and not {"remove-input", "remove-cell"} & set(tags) and ids[0] not in {a[0] for a in asked}:
                if last_label is None:
                    raise ValueError(f"{path.name}: the cell checking {ids[0]} follows no exercise block")
                asked.append((ids[0], last_label, src, i))
    missing = sorted(set(known) - {a[0] for a in asked})
    if missing:
        raise ValueError(f"{path.name}: exercises {missing} are not asked in a code cell")
    first = min(statements[label][0] for _, label, _, _ in asked)
    out: list[ExerciseSource] = []
    for ex_id, label, starter, _ in asked:
        fence = _FENCE.search(solutions.get(label, ""))
        if fence is None:
            raise ValueError(f"{path.name}: exercise {ex_id} ({label}) has no solution with a python fence")
        out.append(ExerciseSource(
            exercise=known[ex_id], label=label,
            statement=roles(_statement_body(statements[label][1])),
            starter=_rename_answer(_code_only(starter), ex_id, checked_name(_code_only(starter), ex_id)),
            solution=_rename_answer(fence.group(1), ex_id, checked_name(_code_only(starter), ex_id))))
    chapter_code = [_source(c) for c in cells[:first] if c["cell_type"] == "code" and "check_answer(" not in _source(c)]
    uses = _free_names([c for e in out for c in (e.starter, e.solution)])
    return ChapterSource(chapter, _title(cells, path), path, tuple(context_statements(chapter_code, uses)), tuple(out))

