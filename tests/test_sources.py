"""Published numbers are typed once (issue 9, item 2).

Every number the course takes from a source lives in :mod:`coursekit.sources`
(one module per source) as a :class:`~coursekit.sources.Published` constant with
the source's own label and a unit. These tests check

(a) that every constant is well formed (label in the sources' style, a unit
    string, a finite value);
(b) that no *distinctive* published number is typed again as a literal anywhere
    else under ``src/coursekit`` (the literal scan below), apart from the short,
    explicit :data:`ALLOWED` list;
(c) that the scan can fail: it finds a published literal in a small source string.

What counts as a literal: every ``int``/``float`` constant of the parsed module
(a negative number ``-0.8401`` is read as one literal), the value of a constant
arithmetic expression of two such literals (``1.0 / 1.2``), and every string that
is a decimal number with at least three significant digits (``"5.3277"``: the
printed text of a number, typed again). Shorter numeric strings are not scanned:
they are matplotlib grey levels (``"0.6"``) and section numbers (``"3.3"``).
Numbers are compared by magnitude (the sign is often written elsewhere:
``-b * s`` with ``b = 0.8401``), to 12 significant digits.
"""

from __future__ import annotations

import ast
import fnmatch
import math
import operator
import re
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

import pytest

import coursekit
from coursekit.sources import SOURCE_MODULES, Published, all_published, source_module

PACKAGE = Path(coursekit.__file__).resolve().parent
#: The modules allowed to type published numbers.
SOURCES_DIR = "sources"

#: The label style of the sources as the course cites them (cintra2021: Eq., Table, Fig.,
#: Section, Apêndice; teles2019: Section, Eq., Table, Abstract). Written out here again,
#: independently of coursekit.sources.LABEL_PATTERN, so that a change there is noticed.
_LABEL = (r"(?:Eqs?\. \(\d+(?:\.\d+)?\)(?:-\(\d+(?:\.\d+)?\))?|Table \d+|Figs?\. \d+(?:-\d+)?"
          r"|Section \d+(?:\.\d+)*|Apêndices? [IVXL]+|Abstract)")
LABEL_STYLE = re.compile(rf"^{_LABEL}(?:, {_LABEL})*$")

# --------------------------------------------------------------------------- what is distinctive
#: A published number is *distinctive* (the scan looks for it) unless it is an integer
#: below 1000 in magnitude (counts, indices, polynomial orders, sample counts, degrees,
#: percentages and limits such as 10 %, 45 deg, 300 speed units are everywhere in code for
#: other reasons) or one of these round numbers, which the code uses for other purposes
#: all the time. The published numbers this hides are replaced by hand (the report of the
#: phase that added this test lists them).
ROUND_NUMBERS: dict[float, str] = {
    0.5: "halves: T/2 of Tustin's rule and of Eqs. (94)-(95), half a unit in the last place, "
         "axis margins (hides Section 5.3's 0.5 s and Table 2's 0.5 Kcr, 0.5 Pcr)",
    0.3: "line widths, alpha values, grid steps (hides Apêndice XI's speedKp = 0.300)",
    0.25: "quarters: axis margins, quarter-second marks (hides Apêndice XI's ramp increments 0.25)",
    1.5: "one and a half: figure heights, time marks (hides nothing used)",
    0.0001: "tolerances (hides Apêndice XI's speedKi command step)",
    0.2: "grid and slider steps, 1-2-5 sample-time candidates",
    0.1: "tolerances, slider steps, a 10 % band, 1-2-5 candidates "
         "(hides Eq. (80)'s PI zero, Section 4.4's 0.1 and the ramp's 0.1)",
    0.05: "tolerances, 5 % bands, 1-2-5 candidates (hides the firmware ramp's 0.05 deg)",
    0.02: "the 2 % settling band, 1-2-5 candidates",
    0.01: "tolerances, 1-2-5 candidates (hides Eq. (85)'s printed 0.01)",
    0.005: "tolerances (half a unit of the third decimal), 1-2-5 candidates "
           "(hides Section 5.4's T_a = 5 ms)",
    0.002: "1-2-5 sample-time candidates",
    0.001: "tolerances, 1 ms, 1-2-5 candidates",
}


def is_distinctive(x: float) -> bool:
    """Whether the scan looks for the published number ``x`` (see :data:`ROUND_NUMBERS`)."""
    a = abs(float(x))
    if a == int(a) and a < 1000:
        return False
    return _key(a) not in {_key(r) for r in ROUND_NUMBERS}


@dataclass(frozen=True)
class Allowed:
    """A distinctive published value that may appear as a literal in the modules matching ``scope``."""

    value: float
    scope: tuple[str, ...]  # fnmatch patterns on the path relative to src/coursekit
    reason: str


#: The explicit exceptions: the literal equals a published number, but means something else.
ALLOWED: tuple[Allowed, ...] = (
    Allowed(5000.0, ("*",), "closed_loop_metrics caps the simulated horizon at 5000 s; the firmware's "
                            "sampleTime = 5000 µs (Apêndice XI) is written 5000e-6 there"),
    Allowed(0.6, ("views/*", "widgets.py", "interactive.py"),
            "figure layout (0.8 + 0.6 n inches, a y limit of 0.6), not Table 2's 0.6 Kcr or p1 = 0.6"),
    Allowed(0.6, ("sim/twin.py",), "the tyres' friction coefficient the twin assumes (rubber on a floor), "
                                   "not Table 2's 0.6 Kcr"),
    Allowed(0.85, ("views/*", "widgets.py", "interactive.py"),
            "a legend's framealpha, not Table 3's m_p = 0.850 kg"),
    Allowed(0.35, ("views/*", "widgets.py", "interactive.py"),
            "the share of the step axis a response must fill before it is rescaled, "
            "not Section 3.10's pole -0.35 +/- j3.14"),
)


def _key(x: float) -> float:
    return float(f"{abs(float(x)):.12g}")


def _allowed(value: float, path: str) -> Allowed | None:
    for a in ALLOWED:
        if _key(a.value) == _key(value) and any(fnmatch.fnmatch(path, s) for s in a.scope):
            return a
    return None


# --------------------------------------------------------------------------- the scan
_NUMERIC_STRING = re.compile(r"^\s*[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?\s*$")
_FOLD = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
         ast.Div: operator.truediv, ast.Pow: operator.pow}


def _significant_digits(text: str) -> int:
    mantissa = re.split(r"[eE]", text.strip().lstrip("+-"))[0]
    digits = mantissa.replace(".", "").lstrip("0")
    return len(digits)


def _number(node: ast.AST) -> float | None:
    """The value of a numeric literal, or of ``-literal`` / ``+literal``; else ``None``."""
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) \
            and not isinstance(node.value, bool):
        return float(node.value)
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        inner = _number(node.operand)
        if inner is not None:
            return -inner if isinstance(node.op, ast.USub) else inner
    return None


@dataclass(frozen=True)
class Literal:
    line: int
    value: float
    text: str  # as written in the module


def literals(source: str) -> list[Literal]:
    """Every numeric literal of ``source`` (see the module docstring), in line order."""
    tree = ast.parse(source)
    out: list[Literal] = []
    inner: set[int] = set()  # constants already read as part of -x
    for node in ast.walk(tree):
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            v = _number(node)
            if v is not None:
                inner.add(id(node.operand))
                out.append(Literal(node.lineno, v, ast.unparse(node)))
        elif isinstance(node, ast.BinOp) and type(node.op) in _FOLD:
            left, right = _number(node.left), _number(node.right)
            if left is not None and right is not None:
                try:
                    v = _FOLD[type(node.op)](left, right)
                except (ArithmeticError, ValueError):
                    continue
                if isinstance(v, float) and math.isfinite(v):
                    out.append(Literal(node.lineno, v, ast.unparse(node)))
    for node in ast.walk(tree):
        if not isinstance(node, ast.Constant) or id(node) in inner or isinstance(node.value, bool):
            continue
        v = node.value
        if isinstance(v, (int, float)):
            out.append(Literal(node.lineno, float(v), repr(v)))
        elif isinstance(v, complex):
            out += [Literal(node.lineno, v.real, repr(v)), Literal(node.lineno, v.imag, repr(v))]
        elif isinstance(v, str) and _NUMERIC_STRING.match(v) and _significant_digits(v) >= 3:
            out.append(Literal(node.lineno, float(v), repr(v)))
    return sorted(out, key=lambda lit: lit.line)


def published_index() -> dict[float, list[str]]:
    """Magnitude -> ``["source.NAME", ...]`` for every distinctive published number."""
    index: dict[float, list[str]] = defaultdict(list)
    for key, name, p in all_published():
        for x in p.numbers():
            if is_distinctive(x) and f"{key}.{name}" not in index[_key(x)]:
                index[_key(x)].append(f"{key}.{name}")
    return dict(index)


@dataclass(frozen=True)
class Hit:
    path: str  # relative to src/coursekit
    line: int
    text: str
    constants: tuple[str, ...]

    def __str__(self) -> str:
        return f"{self.path}:{self.line} {self.text} -> {', '.join(self.constants)}"


def scan_source(source: str, path: str, index: dict[float, list[str]] | None = None) -> list[Hit]:
    """The literals of ``source`` (a module at ``path``) that equal a distinctive published number."""
    index = published_index() if index is None else index
    hits = []
    for lit in literals(source):
        names = index.get(_key(lit.value))
        if names and _allowed(lit.value, path) is None:
            hits.append(Hit(path, lit.line, lit.text, tuple(names)))
    return hits


def scan_package(root: Path = PACKAGE) -> list[Hit]:
    """:func:`scan_source` over every ``.py`` file under ``root`` except ``sources/``."""
    index = published_index()
    hits: list[Hit] = []
    for file in sorted(root.rglob("*.py")):
        rel = file.relative_to(root).as_posix()
        if rel.split("/")[0] == SOURCES_DIR:
            continue
        hits += scan_source(file.read_text(encoding="utf-8"), rel, index)
    return hits


def _report(hits: list[Hit]) -> str:
    by_file: dict[str, list[Hit]] = defaultdict(list)
    for h in hits:
        by_file[h.path].append(h)
    lines = [f"{len(hits)} literal(s) equal a published number; read them from coursekit.sources:"]
    for path in sorted(by_file):
        lines.append(f"  {path}")
        lines += [f"    {h.line}: {h.text} -> {', '.join(h.constants)}" for h in by_file[path]]
    return "\n".join(lines)


# --------------------------------------------------------------------------- (a) the constants
PUBLISHED = list(all_published())


def test_there_are_constants_for_both_sources() -> None:
    keys = {key for key, _, _ in PUBLISHED}
    assert keys == set(SOURCE_MODULES)
    for key in SOURCE_MODULES:
        module = source_module(key)
        assert module.KEY == key
        assert key[:-4].capitalize() in module.CITATION and key[-4:] in module.CITATION
        assert "How to add a number" in (module.__doc__ or "")


@pytest.mark.parametrize(("key", "name", "p"), PUBLISHED, ids=[f"{k}.{n}" for k, n, _ in PUBLISHED])
def test_every_published_number_is_well_formed(key: str, name: str, p: Published) -> None:
    assert re.fullmatch(r"[A-Z][A-Z0-9_]*", name), name
    assert LABEL_STYLE.match(p.where), f"{key}.{name}: where={p.where!r}"
    units = p.unit if isinstance(p.unit, tuple) else (p.unit,)
    assert all(isinstance(u, str) for u in units)
    if isinstance(p.unit, tuple):
        assert isinstance(p.value, tuple) and len(p.unit) == len(p.value)
    assert p.quantity.strip()
    numbers = p.numbers()
    texts = isinstance(p.value, str) or (isinstance(p.value, tuple) and all(isinstance(v, str) for v in p.value))
    assert numbers or texts, f"{key}.{name} holds no number (and is not the text of a listing)"
    assert all(math.isfinite(x) for x in numbers), f"{key}.{name}: {p.value!r}"
    assert not isinstance(p.value, list)


def test_published_refuses_malformed_constants() -> None:
    with pytest.raises(ValueError, match="where"):
        Published(1.5, "s", "eq. 64", "x")
    with pytest.raises(ValueError, match="where"):
        Published(1.5, "s", "Tabela 3", "x")
    with pytest.raises(ValueError, match="unit"):
        Published((1.5, 2.5), ("s",), "Table 3", "x")
    with pytest.raises(ValueError, match="unit"):
        Published(1.5, None, "Table 3", "x")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="NaN"):
        Published(math.nan, "s", "Table 3", "x")
    with pytest.raises(ValueError, match="finite"):
        Published((1.0, math.inf), "s", "Table 3", "x")
    with pytest.raises(ValueError, match="bool"):
        Published(True, "", "Table 3", "x")
    with pytest.raises(ValueError, match="quantity"):
        Published(1.5, "s", "Table 3", " ")
    with pytest.raises(ValueError, match="printed"):
        Published(0.85, "kg", "Table 3", "x", printed="0.86")


def test_published_api() -> None:
    p = Published([0.850, complex(-8.0, 10.915)], ["kg", "rad/s"], "Table 3, Eq. (69)", "x",
                  printed=["0.850", repr(complex(-8.0, 10.915))])
    assert p.value == (0.85, complex(-8.0, 10.915))
    assert p.unit == ("kg", "rad/s") and p.unit_of(1) == "rad/s"
    assert p.numbers() == (0.85, -8.0, 10.915)
    assert p.text == ("0.850", repr(complex(-8.0, 10.915)))
    assert Published(5.3277, "", "Eq. (74)", "z_c").text == "5.3277"
    with pytest.raises(ValueError, match="index"):
        p.unit_of(2)
    with pytest.raises(Exception):
        p.value = 1.0  # type: ignore[misc]  # frozen


def test_repeated_numbers_are_built_from_one_constant() -> None:
    """Where a source prints a number twice, the second constant reuses the first's value."""
    from coursekit.sources import cintra2021 as c
    from coursekit.sources import teles2019 as t

    assert c.EQS86_88_PID_GAINS.value[2] == c.EQ82_PID_GAIN.value
    assert c.EQ79_NUMERATOR.value[0] == c.EQ64_PLANT.value[0]
    assert t.SECTION_3_1_PLANT.value[2] == t.EQ9_POLYNOMIAL.value[1]
    assert t.SECTION_3_10_A_MATRIX.value == ((0.0, -9.998), (1.0, -0.7))
    assert t.SECTION_3_3_PI.value[0] == t.SECTION_3_3_PI_TI.value


def test_source_modules_import_only_the_standard_library_and_sources() -> None:
    for key in SOURCE_MODULES:
        tree = ast.parse(Path(source_module(key).__file__).read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                names = [node.module or ""]
            else:
                continue
            for n in names:
                assert n in ("__future__", "math", "coursekit.sources"), f"{key} imports {n}"


# --------------------------------------------------------------------------- (b) the scan
def test_no_published_number_is_typed_outside_sources() -> None:
    hits = scan_package()
    assert not hits, _report(hits)


def test_allow_list_is_short_and_every_entry_is_used_for_a_published_value() -> None:
    assert len(ALLOWED) <= 6
    index = published_index()
    for a in ALLOWED:
        assert _key(a.value) in index, f"{a.value} is not a distinctive published number"
        assert a.reason.strip()
    for value, reason in ROUND_NUMBERS.items():
        assert reason.strip() and not is_distinctive(value)


# --------------------------------------------------------------------------- (c) the scan can fail
def test_scan_finds_published_literals() -> None:
    source = (
        "G = control.tf([-0.8401, 0.0], [1.0, 0.0, -91.4209])\n"
        "PP = PID(kp=0.591, ki=25.208, kd=2.521)\n"
        "tol = _tol('5.3277')\n"
        "ti = 1.0 / 1.2\n"
        "pole = complex(-8.0, 10.915)\n"
    )
    hits = scan_source(source, "studies/robot.py")
    found = {(h.line, h.text) for h in hits}
    assert (1, "-0.8401") in found and (1, "-91.4209") in found
    assert {(2, "0.591"), (2, "25.208"), (2, "2.521")} <= found
    assert (3, "'5.3277'") in found
    assert (4, "1.0 / 1.2") in found
    assert (5, "10.915") in found
    by_text = {h.text: h.constants for h in hits}
    assert by_text["-0.8401"] == ("cintra2021.EQ64_PLANT", "cintra2021.EQ79_NUMERATOR")
    assert by_text["25.208"] == ("teles2019.SECTION_3_6_PID_GAINS",)
    assert "teles2019.TABLE2_ZIEGLER_NICHOLS" in by_text["1.0 / 1.2"]


def test_scan_ignores_round_numbers_short_strings_and_allowed_values() -> None:
    source = (
        "T = 0.005\n"                       # Section 5.4's T_a, but a round number
        "gains = (12.0, 1.0, 2.0)\n"        # integers below 1000
        "ax.axvline(0, color='0.6')\n"      # a short numeric string
        "doc = 'G(s) = 1.3088 / (s^2 + 0.632 s + 9.998)'\n"  # prose, not a number
        "tf = min(tf, 5000.0)\n"            # allowed everywhere
        "fig = plt.subplots(figsize=(7.0, 0.8 + 0.6 * n))\n"  # allowed in views only
    )
    assert scan_source(source, "views/figures/robot.py") == []
    hits = scan_source(source, "studies/robot.py")
    assert [(h.line, h.text) for h in hits] == [(6, "0.6")]


# --------------------------------------------------------------------------- (d) what the scan cannot see
def test_round_published_numbers_are_read_from_the_sources() -> None:
    """The published values the scan hides (:data:`ROUND_NUMBERS`, small integers) come from the sources.

    Each name below is where the package keeps such a number; it must equal the
    constant bit for bit (a change of the constant must reach it).
    """
    import math as _math

    from coursekit.claimsets import rootlocus_design
    from coursekit.design import discretization, ziegler_nichols
    from coursekit.plants import PROPELLER, ROBOT
    from coursekit.sources import cintra2021 as c
    from coursekit.sources import teles2019 as t

    assert ROBOT.default_sample_time == c.SECTION_5_4_SAMPLE_TIME.value == 0.005
    assert discretization.THESIS_SAMPLE_TIME == c.SECTION_5_4_SAMPLE_TIME.value
    assert tuple(discretization.THESIS_EQ102.values()) == c.EQ102_COEFFICIENTS.value
    assert tuple(discretization.THESIS_GAINS.values()) == c.EQS86_88_PID_GAINS.value
    assert rootlocus_design.OVERSHOOT_PCT == c.SECTION_5_3_OVERSHOOT.value
    assert rootlocus_design.SETTLING_TIME == c.SECTION_5_3_SETTLING_TIME.value
    assert rootlocus_design.SS_ERROR_MAX == c.SECTION_5_3_STEADY_STATE_ERROR.value / 100 == 0.02
    assert rootlocus_design.PI_ZERO == c.EQ80_PI_ZERO.value
    assert rootlocus_design.PRINTED_GAINS == c.EQS86_88_PID_GAINS.value
    start = ROBOT.explorer_preset("published")
    assert (start.overshoot_pct, start.settling_time) == (c.SECTION_5_3_OVERSHOOT.value,
                                                          c.SECTION_5_3_SETTLING_TIME.value)
    assert start.start == {"pd_zero": c.EQ74_PD_ZERO.value, "pi_zero": c.EQ80_PI_ZERO.value,
                           "gain": c.EQ82_PID_GAIN.value}
    report = PROPELLER.explorer_preset("printed")
    assert (report.overshoot_pct, report.settling_time) == (t.SECTION_4_1_OVERSHOOT.value,
                                                            t.SECTION_4_1_SETTLING_TIME.value)
    kp_p, kp_pi, kp_pid, ti_pi, ti_pid, td_pid = t.TABLE2_ZIEGLER_NICHOLS.value
    assert ziegler_nichols.ZN_ULTIMATE_GAIN_TABLE == {
        "P": (kp_p, _math.inf, 0.0), "PI": (kp_pi, ti_pi, 0.0), "PID": (kp_pid, ti_pid, td_pid)}
