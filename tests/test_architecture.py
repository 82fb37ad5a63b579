"""The shape of the package: layers, no import cycles, small modules, a free claims core.

DESIGN.md ("The house inside coursekit") gives the layers; the import-linter
contracts in ``pyproject.toml`` encode them and :func:`test_import_linter_contracts`
runs ``lint-imports``. The other tests check the same house independently of
import-linter's configuration: the cycle test builds the import graph with grimp,
and the claims-core test reads the source with :mod:`ast` and imports it in a
fresh interpreter.
"""

from __future__ import annotations

import ast
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import grimp
import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "coursekit"

#: The layers of the target layout, highest first (DESIGN.md; the layers contract).
LAYERS = (
    "views | exercises", "claimsets", "claims", "studies", "sim", "design", "plants", "models",
    "params", "sources", "metrics", "numerics", "validators",
)
#: Top-level modules outside the layers: the command line, the Sphinx extension and the
#: book build driver.
ON_TOP = ("__main__", "sphinx_offline", "sphinx_a11y", "sphinx_layout", "booktools", "printbook", "slides",
          "assignments")
#: Below them and above the views: the robot's host tool (the command line calls it; it uses the
#: firmware's serial protocol and the PIL robot of coursekit.views).
TOOLS = ("robot",)

MAX_LINES = 500
LONG_MODULE_REASON = "over 500 lines because"


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _python_files(under: Path = PACKAGE) -> list[Path]:
    return sorted(p for p in under.rglob("*.py") if "__pycache__" not in p.parts)


# --------------------------------------------------------------------------
# import-linter
# --------------------------------------------------------------------------


def _layers_contract() -> dict:
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    linter = config["tool"]["importlinter"]
    assert linter["root_package"] == "coursekit"
    (contract,) = [c for c in linter["contracts"] if c["type"] == "layers"]
    return contract


def test_import_linter_contracts() -> None:
    """``lint-imports`` keeps every contract of pyproject.toml."""
    lint = Path(sys.executable).with_name("lint-imports")
    assert lint.exists(), f"{lint} is missing: install the test extra (import-linter)"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(ROOT / "src"), *filter(None, [os.environ.get("PYTHONPATH")])]))
    proc = subprocess.run(
        [str(lint), "--no-cache", "--no-logo", str(ROOT / "pyproject.toml")],
        cwd=ROOT, env=env, capture_output=True, text=True, timeout=300,
    )
    assert proc.returncode == 0, f"lint-imports exited {proc.returncode}:\n{proc.stdout}\n{proc.stderr}"


def test_layers_contract_is_the_target_layout() -> None:
    """The contract lists the layout's layers in order, and every top-level module."""
    contract = _layers_contract()
    assert contract.get("containers") == ["coursekit"]
    assert contract.get("exhaustive") is True  # no module outside the layers
    listed = [layer.strip("()") for layer in contract["layers"]]
    assert listed[0] == " | ".join(ON_TOP)
    assert tuple(listed[1:2]) == TOOLS
    assert tuple(listed[2:]) == LAYERS


@pytest.mark.parametrize("layer", LAYERS)
def test_every_layer_exists(layer: str) -> None:
    """Optional layers of the contract, written ``(name)``, must exist all the same."""
    for name in layer.split(" | "):
        assert (PACKAGE / name).is_dir() or (PACKAGE / f"{name}.py").is_file(), (
            f"coursekit.{name} is missing")


def test_claims_core_contract_is_declared() -> None:
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    contracts = config["tool"]["importlinter"]["contracts"]
    assert {"type": "forbidden", "source_modules": ["coursekit.claims"],
            "forbidden_modules": ["coursekit.*"]}.items() <= next(
        c for c in contracts if c.get("source_modules") == ["coursekit.claims"]).items()


# --------------------------------------------------------------------------
# No import cycle
# --------------------------------------------------------------------------


def import_cycles(graph: grimp.ImportGraph) -> list[list[str]]:
    """Every import cycle among the graph's modules, once each, as a closed chain.

    A direct import ``a -> b`` lies on a cycle when ``b`` leads back to ``a``;
    the cycle reported is ``a`` followed by the shortest chain from ``b`` to ``a``.
    Every import counts, wherever it stands (module top, function body,
    ``if TYPE_CHECKING``): each one is a dependency.
    """
    cycles: dict[frozenset[str], list[str]] = {}
    for importer in sorted(graph.modules):
        for imported in sorted(graph.find_modules_directly_imported_by(importer)):
            if imported == importer:
                continue
            back = graph.find_shortest_chain(importer=imported, imported=importer)
            if back:
                chain = [importer, *back]
                cycles.setdefault(frozenset(chain), chain)
    return list(cycles.values())


def test_import_cycles_are_found() -> None:
    """The cycle finder itself, on a small graph with one cycle of three."""
    graph = grimp.ImportGraph()
    for a, b in [("p.a", "p.b"), ("p.b", "p.c"), ("p.c", "p.a"), ("p.c", "p.d")]:
        graph.add_import(importer=a, imported=b)
    (cycle,) = import_cycles(graph)
    assert cycle[0] == cycle[-1] and set(cycle) == {"p.a", "p.b", "p.c"}
    graph.remove_import(importer="p.c", imported="p.a")
    assert import_cycles(graph) == []


def test_no_import_cycle() -> None:
    graph = grimp.build_graph("coursekit", cache_dir=None)
    cycles = import_cycles(graph)
    assert not cycles, "import cycles under src/coursekit:\n" + "\n".join(
        " -> ".join(c) for c in cycles)


# --------------------------------------------------------------------------
# Module size
# --------------------------------------------------------------------------


def opening_text(source: str) -> str:
    """The module docstring and the comment lines before the first statement."""
    comments = []
    for line in source.splitlines():
        stripped = line.strip()
        if stripped.startswith("#"):
            comments.append(stripped.lstrip("#"))
        elif stripped:
            break
    docstring = ast.get_docstring(ast.parse(source)) or ""
    return " ".join(" ".join(comments + [docstring]).split())


def test_opening_text() -> None:
    src = '#!/usr/bin/env python\n# This module is over 500\n#   lines because it is one table.\n"""Doc."""\nx = 1\n'
    assert LONG_MODULE_REASON in opening_text(src)
    src = '"""A module over 500\n    lines because of the data.\n"""\n# later comment\n'
    assert LONG_MODULE_REASON in opening_text(src)
    src = '"""Short."""\n\n# over 500 lines because: too late, after the docstring\nx = 1\n'
    assert LONG_MODULE_REASON not in opening_text(src)


def test_no_module_over_500_lines() -> None:
    too_long = {}
    for path in _python_files():
        source = path.read_text(encoding="utf-8")
        n = len(source.splitlines())
        if n > MAX_LINES and LONG_MODULE_REASON not in opening_text(source).lower():
            too_long[str(path.relative_to(ROOT))] = n
    assert not too_long, (
        f"modules over {MAX_LINES} lines whose opening docstring or comment does not say "
        f"'{LONG_MODULE_REASON} ...':\n" + "\n".join(f"{p}: {n} lines" for p, n in too_long.items()))


# --------------------------------------------------------------------------
# The claims core imports nothing else of coursekit
# --------------------------------------------------------------------------


def imported_names(source: str, module: str, is_package: bool = False) -> list[tuple[int, str]]:
    """(line, absolute module name) of every import in ``source``, relative ones resolved.

    ``module`` is the dotted name of the file (``is_package`` for an ``__init__.py``).
    Also counts ``importlib.import_module("...")`` and ``__import__("...")`` calls
    with a literal name.
    """
    package = module if is_package else module.rpartition(".")[0]
    out = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            out += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                name = ".".join(base + ([node.module] if node.module else []))
            else:
                name = node.module or ""
            out.append((node.lineno, name))
            # ``from coursekit import params`` imports the module coursekit.params
            out += [(node.lineno, f"{name}.{alias.name}") for alias in node.names]
        elif isinstance(node, ast.Call) and node.args and isinstance(node.args[0], ast.Constant):
            func = node.func
            fname = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
            if fname in ("import_module", "__import__") and isinstance(node.args[0].value, str):
                out.append((node.lineno, node.args[0].value))
    return out


def _file_imports(path: Path) -> list[tuple[int, str]]:
    return imported_names(path.read_text(encoding="utf-8"), _module_name(path),
                          is_package=path.name == "__init__.py")


def test_imported_names() -> None:
    source = "\n".join([
        "from . import core",
        "from .registry import Registry",
        "from ..views import audit",
        "import coursekit.params as p",
        "from coursekit import sim",
        "def f():",
        "    import importlib",
        "    return importlib.import_module('coursekit.studies')",
    ])
    names = {name for _, name in imported_names(source, "coursekit.claims.core")}
    assert {"coursekit.claims", "coursekit.claims.core", "coursekit.claims.registry",
            "coursekit.views", "coursekit.params", "coursekit.sim", "coursekit.studies"} <= names
    outside = {n for n in names if _outside_claims(n)}
    assert outside >= {"coursekit.views", "coursekit.params", "coursekit.sim", "coursekit.studies"}
    assert "coursekit.claims.registry" not in outside
    # in a package's __init__, "." is the package itself
    assert (1, "coursekit.claims.core") in imported_names(
        "from . import core", "coursekit.claims", is_package=True)


def _outside_claims(name: str) -> bool:
    return (name == "coursekit" or name.startswith("coursekit.")) and not (
        name == "coursekit.claims" or name.startswith("coursekit.claims."))


def test_claims_core_imports_no_coursekit_module() -> None:
    core = PACKAGE / "claims"
    assert core.is_dir() and (core / "__init__.py").is_file()
    bad = [f"{path.relative_to(ROOT)}:{line}: {name}"
           for path in _python_files(core)
           for line, name in _file_imports(path) if _outside_claims(name)]
    assert not bad, "the claims core imports other coursekit modules:\n" + "\n".join(bad)


def test_claims_core_loads_no_coursekit_module() -> None:
    """Importing the claims core in a fresh interpreter loads only coursekit itself."""
    code = ("import sys, coursekit.claims; "
            "print('\\n'.join(sorted(m for m in sys.modules if m.split('.')[0] == 'coursekit')))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120, cwd=ROOT, check=True)
    loaded = proc.stdout.split()
    assert "coursekit.claims" in loaded
    assert [m for m in loaded if m != "coursekit" and _outside_claims(m)] == []
