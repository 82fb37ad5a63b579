"""Any compensator, in Python (:mod:`coursekit.design.compensator`) and in the browser (``compensator.js``).

Python side: JSON <-> :class:`Compensator` <-> transfer function round trips on many compensators
(pairs, repeated roots, roots at 0, eight roots); every refusal names its field; each problem the
studio reports; the PID it may be; the presets and the edits; Tustin's rule against
``control.sample_system``. The two reproductions: (1) chapter 12's lead-lag by pole placement on
the propeller (teles2019 Section 3.9, :func:`coursekit.studies.propeller_tuning.designs`): the same
transfer function, closed-loop poles and step metrics as the study's; (2) chapter 10's root-locus
redesign of the corrected robot (two equal zeros and a derivative filter,
:func:`coursekit.studies.balancing.rootlocus_design`): the same, continuous and sampled at 5 ms with
Tustin's rule, against :func:`coursekit.design.redesign.sampled_check` and
:class:`coursekit.sim.laws.PIDLaw`.

Browser side (``@pytest.mark.browser``): ``compensator.js`` imported by URL from a served copy of
the source folder, checked against the Python twin on every function, with mutants of the module
(a pair's conjugate dropped) shown to fail the same comparisons.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import control
import numpy as np
import pytest
import scipy.signal

from conftest import browser_pages, serve_directory  # tests/conftest.py
from coursekit.design import compensator as cm
from coursekit.design.compensator import Compensator
from coursekit.design.leadlag import LeadLag
from coursekit.design.loops import unity_feedback
from coursekit.design.redesign import FilteredPID
from coursekit.plants import PROPELLER
from coursekit.sim.laws import PIDLaw, Units
from coursekit.studies import balancing as bl
from coursekit.studies import propeller_tuning as pt
from coursekit.views import explorer_web as ew
from coursekit.views.explorer_web import jsmodules

FOLDER = ew.EXPLORER_JS.parent
MODULE = FOLDER / "compensator.js"
EXPORTS = ["addRoot", "asPid", "checkCompensator", "compensatorProblems", "compensatorRoots", "compensatorTf",
           "filteredPid", "lagCompensator", "leadCompensator", "moveRoot", "pidCompensator", "presetFor",
           "removeRoot", "tustinCompensator"]
TIMEOUT_MS = 120_000
PAGE = """<!doctype html><html lang="en"><head><meta charset="utf-8"><link rel="icon" href="data:,">
<title>compensator module</title></head><body><main><h1>compensator module</h1></main>
<script>window.load = (name) => import(new URL(name, location.href).href);</script></body></html>"""
#: The two mutants: a pair's conjugate dropped from the transfer function, and from the roots.
MUTANTS = {
    "tf": ("return r[1] > 0 ? [1, -2 * r[0], r[0] * r[0] + r[1] * r[1]] : [1, -r[0]];", "return [1, -r[0]];"),
    "roots": ("if (r[1] > 0) out.push([r[0], -r[1]]);", ""),
}


# =========================================================================== compensators to test

def degenerate() -> list[Compensator]:
    """Edge cases: no roots, roots at 0, repeated roots and pairs, pairs on the axis, eight roots, K = 0."""
    C = Compensator
    return [
        C(3.0),
        C(-2.5, (0j,), (0j, 0j)),
        C(1.0, (-5 + 0j, -5 + 0j), (-1 + 2j, -1 + 2j)),
        C(4.0, (3j,), (0j, -7 + 0j)),
        C(0.5, (-1 + 1j, -2 + 3j), (-4 + 1j, -0.5 + 0.5j)),
        C(1e-3, (-1e-6 + 0j,), (-1e4 + 0j,)),
        C(7.0, (-10 + 0j, -10 + 0j, -10 + 0j), (0j, -1 + 0j, -1 + 0j, -1 + 0j, -20 + 0j)),
        C(-1.0, (2 + 0j,), (1 + 1j,)),
        C(0.0, (-3 + 0j,), (-1 + 0j, -2 + 0j)),
        C(2.0, (-1 + 2j, -3 + 0j, 0j), (-0.5 + 0j, -4 + 1j)),
        C(1.0, (), (-1 + 1j, -2 + 2j, -3 + 3j, -4 + 4j)),
        C(1.0, (-1 + 0j,) * 4, (-2 + 0j,) * 4),
        C.pid(2.0, 0.5, 3.0),
        C.filtered_pid(23.7, 23.7, -1.28, 0.01),
        C.lead(-1.0, -10.0, 5.0),
        C.lag(-0.1, -0.01, 2.0),
    ]


def random_compensators(n: int, seed: int = 24) -> list[Compensator]:
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        entries: dict[str, list[complex]] = {"zeros": [], "poles": []}
        budget = int(rng.integers(0, 9))
        while budget > 0:
            kind = "zeros" if rng.random() < 0.45 else "poles"
            re_ = float(rng.choice([0.0, rng.uniform(-30, 5), -rng.lognormal(0, 2)]))
            if budget >= 2 and rng.random() < 0.4:
                entries[kind].append(complex(re_, float(rng.lognormal(0, 1.5))))
                budget -= 2
            else:
                entries[kind].append(complex(re_))
                budget -= 1
        gain = float(rng.choice([1.0, -1.0]) * rng.lognormal(0, 2))
        out.append(Compensator(gain, tuple(entries["zeros"]), tuple(entries["poles"])))
    return out


def _poly_ref(c: Compensator) -> tuple[np.ndarray, np.ndarray]:
    zeros, poles = c.roots()
    return c.gain * np.real(np.poly(zeros)), np.real(np.poly(poles))


def _close(a: Any, b: Any, rtol: float) -> bool:
    a, b = np.atleast_1d(np.asarray(a, dtype=float)), np.atleast_1d(np.asarray(b, dtype=float))
    scale = max(float(np.max(np.abs(b))), 1e-300)
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= rtol * scale))


def _same_set(a: Any, b: Any, rtol: float) -> bool:
    free = [complex(*z) if isinstance(z, (list, tuple)) else complex(z) for z in a]
    for p in (complex(*z) if isinstance(z, (list, tuple)) else complex(z) for z in b):
        hits = [i for i, z in enumerate(free) if abs(z - p) <= rtol * max(1.0, abs(p))]
        if not hits:
            return False
        free.pop(hits[0])
    return not free


def _tf_polys(sys: control.TransferFunction) -> tuple[np.ndarray, np.ndarray]:
    num, den = (np.trim_zeros(np.atleast_1d(np.asarray(x[0][0], dtype=float)), "f") for x in control.tfdata(sys))
    return num / den[0], den / den[0]


# =========================================================================== Python: representation

@pytest.mark.parametrize("c", degenerate() + random_compensators(40), ids=lambda c: f"{c.order}")
def test_json_compensator_tf_round_trips(c: Compensator) -> None:
    d = c.to_json()
    assert Compensator.from_json(d) == c
    assert Compensator.from_json(Compensator.from_json(d).to_json()).to_json() == d
    num, den = c.polynomials
    ref_num, ref_den = _poly_ref(c)
    assert _close(num, ref_num, 1e-12) and _close(den, ref_den, 1e-12), (num, ref_num, den, ref_den)
    tnum, tden = (np.asarray(x[0][0], dtype=float) for x in control.tfdata(c.tf))
    if c.gain != 0:
        np.testing.assert_array_equal(np.trim_zeros(tnum, "f"), num)   # control.tf keeps the coefficients
        back = Compensator.from_tf(c.tf)
        bnum, bden = back.polynomials
        assert _close(bnum, num, 1e-8) and _close(bden, den, 1e-8), (back, c)
        assert back.order == c.order and back.gain == pytest.approx(c.gain, rel=1e-14)
        np.testing.assert_array_equal(tden, den)
    else:   # python-control writes a zero transfer function as 0/1
        assert complex(c.tf(1.0 + 1.0j)) == 0
    zeros, poles = c.roots()
    assert zeros.size == c.order[0] and poles.size == c.order[1]


def test_from_tf_folds_pairs_and_keeps_roots_at_the_origin() -> None:
    s = control.tf("s")
    c = Compensator.from_tf(4 * s * (s**2 + 2 * s + 5) / ((s + 3) * s**2))
    assert c.gain == 4.0
    assert sorted(c.zeros, key=lambda z: z.real) == [pytest.approx(-1 + 2j), 0j]
    assert [r.imag for r in c.zeros] == [2.0, 0.0] or all(r.imag >= 0 for r in c.zeros)
    assert sorted(p.real for p in c.poles) == pytest.approx([-3.0, 0.0, 0.0])
    zero = Compensator.from_tf(control.tf([0.0], [1.0, 2.0]))   # python-control writes it 0/1
    assert zero.gain == 0.0 and zero.zeros == ()
    double = Compensator.from_tf((s + 5) ** 2 / (s + 1) ** 3)   # repeated roots fold to real ones
    assert all(r.imag == 0 for r in double.zeros + double.poles) and double.order == (2, 3)


@pytest.mark.parametrize(("bad", "field"), [
    (None, "compensator"), ([1, [], []], "compensator"), ({"gain": 1, "zeros": [], "poles": [], "gian": 2}, "gian"),
    ({"zeros": [], "poles": []}, "gain"), ({"gain": "1", "zeros": [], "poles": []}, "gain"),
    ({"gain": math.nan, "zeros": [], "poles": []}, "gain"), ({"gain": True, "zeros": [], "poles": []}, "gain"),
    ({"gain": 1, "zeros": {}, "poles": []}, "zeros"), ({"gain": 1, "zeros": [], "poles": None}, "poles"),
    ({"gain": 1, "zeros": [[0, 0], [1]], "poles": []}, r"zeros\[1\]"),
    ({"gain": 1, "zeros": [], "poles": [[0, 0], [1, 2], [math.inf, 0]]}, r"poles\[2\]"),
    ({"gain": 1, "zeros": [[0, 0], [-1, -2]], "poles": []}, r"zeros\[1\] has im < 0"),
    ({"gain": 1, "zeros": [["1", 0]], "poles": []}, r"zeros\[0\]"),
    ({"gain": 1, "zeros": [[-1, 1]] * 3, "poles": [[-2, 1], [-3, 0]]}, "9 roots .*at most 8"),
])
def test_from_json_refuses_naming_the_field(bad: Any, field: str) -> None:
    with pytest.raises(ValueError, match=field):
        Compensator.from_json(bad)


def test_every_constructor_refuses_naming_the_field() -> None:
    s = control.tf("s")
    cases = [
        (lambda: Compensator(math.inf), "gain"), (lambda: Compensator(1.0, (1 - 1j,)), r"zeros\[0\]"),
        (lambda: Compensator(1.0, (), (0j, "x")), r"poles\[1\]"), (lambda: Compensator(1.0, 5), "zeros"),
        (lambda: Compensator(1.0, (-1 + 1j,) * 4, (-1 + 0j,)), "at most 8"),
        (lambda: Compensator.from_tf(control.tf([[[1]], [[1]]], [[[1, 1]], [[1, 2]]])), "tf must be SISO"),
        (lambda: Compensator.from_tf(control.tf([1.0], [1.0, math.nan])), "tf has a coefficient"),
        (lambda: Compensator.from_tf(control.tf([1.0], [1.0, 1.0], 0.1)), "tf must be continuous"),
        (lambda: Compensator.from_tf(control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]])), "tf must be"),
        (lambda: Compensator.from_tf((s + 1) ** 9 / (s + 2)), "at most 8"),
        (lambda: Compensator.pid(math.nan, 1.0, 1.0), "pd_zero"), (lambda: Compensator.pid(1.0, "a", 1.0), "pi_zero"),
        (lambda: Compensator.filtered_pid(1.0, 2.0, 1.0, 0.0), "tau"),
        (lambda: Compensator.lead(-10.0, -1.0, 1.0), r"\|zero\| < \|pole\|"),
        (lambda: Compensator.lag(-1.0, -10.0, 1.0), r"\|pole\| < \|zero\|"),
        (lambda: Compensator.lead(0.0, -1.0, 1.0), "zero must be negative"),
        (lambda: Compensator.lag(-1.0, 0.5, 1.0), "pole must be negative"),
        (lambda: Compensator.from_lead_lag(LeadLag(1.0, (1 + 1j, 2 + 1j), (1.0, 2.0))), "ll.zeros"),
        (lambda: Compensator.from_lead_lag("ll"), "ll must be a LeadLag"),
        (lambda: Compensator.from_filtered_pid((1, 2, 3, 4)), "pid must be a FilteredPID"),
        (lambda: Compensator.preset("pi", s / (s + 1)), "name"),
        (lambda: Compensator.preset("lead", "G"), "plant"),
        (lambda: Compensator(1.0).add_root("zeroes", 1j), "kind"),
        (lambda: Compensator(1.0, (-1 + 0j,)).remove_root("zero", 1), "index"),
        (lambda: Compensator(1.0, (-1 + 0j,)).move_root("zero", 0, math.nan), "at"),
        (lambda: Compensator(1.0, (-1 + 0j,)).move_root("zero", 0, 1j, pair="yes"), "pair"),
        (lambda: Compensator(1.0, (-1 + 1j,) * 4).add_root("pole", -1.0), "at most 8"),
        (lambda: Compensator(1.0, (-1 + 0j,), ()).tustin(0.01), "improper"),
        (lambda: Compensator(1.0, (), (-1 + 0j,)).tustin(-0.01), "sample_time"),
        (lambda: Compensator(1.0).problems(control.tf([0.0], [1.0, 1.0])), "plant"),
    ]
    for make, field in cases:
        with pytest.raises(ValueError, match=field):
            make()


def test_format_number_writes_numbers_as_javascript_does() -> None:
    cases = {0.0: "0", -0.0: "0", 12345.0: "12350", 123.25: "123.3", -0.00012345: "-0.0001234",
             1.234e-7: "1.234e-7", 9.99951: "10", 999999.7: "1e+6", 5e6: "5e+6", 0.1: "0.1", -2.5: "-2.5",
             1 / 3: "0.3333", 2.0**0.5 * 1e8: "1.414e+8", 1e-4: "0.0001", 123456: "123500"}
    assert {x: cm.format_number(x) for x in cases} == cases


# =========================================================================== Python: problems, PID, edits

def _plants() -> dict[str, control.TransferFunction]:
    s = control.tf("s")
    return {"robot": bl.plant(), "propeller": PROPELLER.transfer_function("printed"),
            "unstable": 2 / ((s - 3) * (s + 1)), "zero": (s + 2) / ((s + 1) * (s + 4) * (s + 5)),
            "rhp-zero": (1 - s) / ((s + 1) * (s + 2)), "oscillator": 1 / (s**2 + 4)}


def problem_cases() -> list[tuple[str, Compensator, str, list[str]]]:
    """(what, compensator, plant, words each problem must contain in order)."""
    C = Compensator
    return [
        ("clean", C.lead(-2.0, -20.0, 3.0), "unstable", []),
        ("gain 0", C(0.0, (-1.5 + 0j,), (-10 + 0j,)), "unstable", ["the gain is 0"]),
        ("pole on zero", C(1.0, (-3 + 0j, -1 + 1j), (-7 + 0j, -3.002 + 0j, -1 + 1.0005j)), "zero",
         ["poles[1] at s = -3.002 is on zeros[0] at s = -3: a pole dragged onto a zero cancels it",
          "poles[2] at s = -1 ± j1 is on zeros[1] at s = -1 ± j1"]),
        ("zero on a stable pole", C(2.0, (-1 + 0j,), (-10 + 0j,)), "unstable",
         ["zeros[0] at s = -1 cancels the plant's pole at s = -1: that mode stays in the closed loop"]),
        ("zero on an unstable pole", C(2.0, (3.0 + 0j,), (-10 + 0j,)), "unstable",
         ["zeros[0] at s = 3 cancels the plant's pole at s = 3: a hidden unstable mode"]),
        ("pole on a plant zero in the right half-plane", C(1.0, (), (1 + 0j, -5 + 0j)), "rhp-zero",
         ["poles[0] at s = 1 cancels the plant's zero at s = 1: a hidden unstable mode"]),
        ("pair on a pair of axis poles", C(1.0, (2j,), (-10 + 0j, -10 + 0j)), "oscillator",
         ["zeros[0] at s = 0 ± j2 cancels the plant's pole at s = 0 ± j2: a hidden mode on the imaginary axis"]),
        ("the explorer's PID on the robot", C.pid(2.0, 0.5, -3.0), "robot",
         ["poles[0] at s = 0 cancels the plant's zero at s = 0: a hidden mode on the imaginary axis",
          "the compensator is improper (an ideal PID)"]),
        ("improper, not a PID", C(1.0, (-1 + 0j, -2 + 0j), (-3 + 0j,)), "propeller",
         ["the compensator is improper (more zeros than poles)"]),
        ("loop improper", C(1.0, (-1 + 0j, -2 + 0j, -3 + 0j, -4 + 0j), (0j,)), "propeller",
         ["the compensator is improper (more zeros than poles)", "the loop is improper: add a pole"]),
        ("everything", C(0.0, (-1 + 0j, -4 + 0j, -6 + 0j), (-6 + 0j,)), "zero",
         ["the gain is 0", "poles[0] at s = -6 is on zeros[2]", "zeros[0] at s = -1 cancels the plant's pole",
          "zeros[1] at s = -4 cancels the plant's pole", "the compensator is improper (more zeros than poles)"]),
    ]


@pytest.mark.parametrize(("what", "c", "plant", "words"), problem_cases(), ids=[p[0] for p in problem_cases()])
def test_problems_name_each_case(what: str, c: Compensator, plant: str, words: list[str]) -> None:
    got = c.problems(_plants()[plant])
    assert len(got) == len(words), got
    for text, w in zip(got, words):
        assert w in text, (text, w)


def test_problems_on_the_chapters_designs() -> None:
    design, _ = bl.rootlocus_design()
    robot = Compensator.from_filtered_pid(design.pid).problems(bl.plant())
    assert robot == ["poles[0] at s = 0 cancels the plant's zero at s = 0: a hidden mode on the imaginary axis "
                     "(it never decays: the closed loop is not stable, whatever its step response shows)"]
    ll = next(d for d in pt.designs() if d.method == "Lead-lag by pole placement" and d.by == "course").law
    assert Compensator.from_lead_lag(ll).problems(PROPELLER.transfer_function("printed")) == []


def test_as_pid_is_the_parallel_form_exactly_when_it_is_one() -> None:
    s = control.tf("s")
    cases = [Compensator.pid(2.0, 0.5, 3.0), Compensator(2.0, (-1 + 3j,), (0j,)), Compensator(1.5, (-2 + 0j,), (0j,)),
             Compensator(1.5, (), (0j,)), Compensator(-4.0, (-2 + 0j,)), Compensator(0.7)]
    for c in cases:
        g = c.as_pid()
        assert g is not None, c
        pid = g["kp"] + g["ki"] / s + g["kd"] * s
        for point in (0.3j, 1 + 2j, 5.0):
            assert complex(pid(point)) == pytest.approx(complex(c.tf(point)), rel=1e-13), c
    assert Compensator.pid(2.0, 0.5, 3.0).as_pid() == {"kp": 7.5, "ki": 3.0, "kd": 3.0}
    for c in (Compensator(1.0, (-1 + 0j,) * 3, (0j,)), Compensator(1.0, (-1 + 0j,), (1e-12 + 0j,)),
              Compensator(1.0, (-1 + 0j,), (0j, -100 + 0j)), Compensator(1.0, (-1 + 0j, -2 + 0j)),
              Compensator.filtered_pid(1.0, 2.0, 1.0, 0.01), Compensator(1.0, (), (0j, 0j))):
        assert c.as_pid() is None, c


def test_edits_are_pure_and_keep_pairs_whole() -> None:
    c = Compensator(2.0, (-1 + 0j,), (0j,))
    added = c.add_root("zero", -3 - 4j)
    assert added.zeros == (-1 + 0j, -3 + 4j) and c.zeros == (-1 + 0j,)
    assert added.add_root("pole", -2.0).poles == (0j, -2 + 0j)
    assert added.remove_root("zero", 1) == c and added.remove_root("zero", 0).zeros == (-3 + 4j,)
    assert added.move_root("zero", 1, -2 + 1j).zeros == (-1 + 0j, -2 + 1j)
    flat = added.move_root("zero", 1, -2 - 1j)   # a pair pulled below the axis: two equal real roots
    assert flat.zeros == (-1 + 0j, -2 + 0j, -2 + 0j) and flat.order == added.order
    assert added.move_root("zero", 1, -2.0).zeros == (-1 + 0j, -2 + 0j, -2 + 0j)
    assert c.move_root("zero", 0, -5 + 2j).zeros == (-5 + 0j,)   # a real root stays real
    assert c.move_root("zero", 0, -5 - 2j, pair=True).zeros == (-5 + 2j,)
    assert c.move_root("zero", 0, -5.0, pair=True).zeros == (-5 + 0j,)
    # the polynomial is continuous as a pair meets the axis
    near = added.move_root("zero", 1, -2 + 1e-9j)
    assert _close(near.polynomials[0], flat.polynomials[0], 1e-15)


@pytest.mark.parametrize("name", cm.PRESETS)
def test_presets_are_scaled_to_the_plant(name: str) -> None:
    for plant_name, G in _plants().items():
        c = Compensator.preset(name, G)
        w = max(abs(complex(p)) for p in control.poles(G) if abs(p) > 0)
        mag = abs(complex(c.tf(1j * w) * G(1j * w)))
        if plant_name != "oscillator":   # G is infinite at its poles ±2j: scaled at 2 w instead
            assert mag == pytest.approx(1.0, rel=1e-12), plant_name
        else:
            assert abs(complex(c.tf(2j * w) * G(2j * w))) == pytest.approx(1.0, rel=1e-12)
        lead = control.tfdata(G)[0][0][0]
        hf_sign = np.sign(np.trim_zeros(np.asarray(lead, dtype=float), "f")[0] / control.tfdata(G)[1][0][0][0])
        assert np.sign(c.gain) == hf_sign
        zeros = sorted(-z.real / w for z in c.zeros)
        poles = sorted(-p.real / w for p in c.poles)
        want = {
            "pid": ([0.1, 1.0], [0.0]), "pid-filter": ([0.1, 1.0], [0.0, 10.0]), "lead": ([1.0], [10.0]),
            "lag": ([0.1], [0.01]), "lead-lag": ([0.1, 1.0], [0.01, 10.0])}[name]
        assert zeros == pytest.approx(want[0], rel=1e-14) and poles == pytest.approx(want[1], rel=1e-14, abs=1e-300)
    assert Compensator.preset("lead", 1 / control.tf("s") ** 2).zeros == (-1 + 0j,)   # no nonzero pole: w = 1


#: python-control's Tustin of the degenerate compensator of gain 0 has the numerator 0, which SciPy's
#: conversion calls badly conditioned (its warning); expected here: both sides are compared as 0.
_DEGENERATE_TUSTIN = pytest.mark.filterwarnings("ignore:Badly conditioned filter coefficients:scipy.signal.BadCoefficients")


@_DEGENERATE_TUSTIN
@pytest.mark.parametrize("c", [c for c in degenerate() + random_compensators(30, seed=7) if c.proper],
                         ids=lambda c: f"{c.order}")
def test_tustin_is_control_s(c: Compensator) -> None:
    for T in (0.005, 0.1):
        got = c.tustin(T)
        ref = control.sample_system(c.tf, T, method="tustin")
        assert got.dt == T
        for a, b in zip(_tf_polys(got), _tf_polys(ref)):
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-14)


# =========================================================================== Python: the two reproductions

def _course_lead_lag() -> pt.Design:
    return next(d for d in pt.designs() if d.method == "Lead-lag by pole placement" and d.by == "course")


def _report_lead_lag() -> pt.Design:
    return next(d for d in pt.designs() if d.method == "Lead-lag by pole placement" and d.by == "teles2019")


@pytest.mark.parametrize("which", ["course", "report"])
def test_the_propeller_lead_lag_as_a_compensator(which: str) -> None:
    """Chapter 12's lead-lag of teles2019 Section 3.9: the study's law as a Compensator, same loop and numbers."""
    d = _course_lead_lag() if which == "course" else _report_lead_lag()
    G = PROPELLER.transfer_function("printed")
    comp = Compensator.from_lead_lag(d.law)
    assert comp.order == (2, 2)
    for a, b in zip(_tf_polys(comp.tf), _tf_polys(d.law.transfer_function())):
        np.testing.assert_allclose(a, b, rtol=1e-12)
    study = d.metrics()
    ours = pt.closed_loop_metrics(unity_feedback(comp.tf, G))
    assert _same_set(ours.poles, study.poles, 1e-9)
    assert ours.stable == study.stable == (which == "course")
    if which == "course":   # chapter 12 reports these three (os_llc, ts_llc, ess_llc)
        assert ours.overshoot_pct == pytest.approx(study.overshoot_pct, rel=1e-9)
        assert ours.settling_time == pytest.approx(study.settling_time, rel=1e-9)
        assert ours.steady_state_error == pytest.approx(study.steady_state_error, rel=1e-9)
        assert study.meets(pt.REQUIREMENT)
        assert comp.zeros[0].imag > 0   # the placed lead-lag's zeros are a complex pair
    # the JSON round trip keeps it
    assert Compensator.from_json(comp.to_json()) == comp


def test_the_robot_redesign_as_a_compensator_continuous_and_sampled() -> None:
    """Chapter 10's root-locus redesign (two equal zeros, a derivative filter) as a Compensator."""
    design, check = bl.rootlocus_design()
    G, T = bl.plant(), check.sample_time
    comp = Compensator.from_filtered_pid(design.pid)
    z1, z2 = design.zeros
    direct = Compensator.filtered_pid(z1, z2, design.gain, design.pid.tau)
    for a, b, c in zip(_tf_polys(comp.tf), _tf_polys(design.pid.transfer_function()), _tf_polys(direct.tf)):
        np.testing.assert_allclose(a, b, rtol=1e-12)
        np.testing.assert_allclose(a, c, rtol=1e-12)
    assert [z.real for z in comp.zeros] == pytest.approx([-z1, -z2], rel=1e-6)   # a double root, found by np.roots
    assert comp.poles == (0j, complex(-1.0 / design.pid.tau))
    # continuous: the closed loop's poles, the cancelled s = 0 removed, are the design's
    cl = control.minreal(control.feedback(comp.tf * G, 1), verbose=False)
    assert _same_set(control.poles(cl), design.poles, 1e-8)
    # sampled at 5 ms: Tustin's rule is the redesign's discrete PID and what PIDLaw runs
    for a, b in zip(_tf_polys(comp.tustin(T)), _tf_polys(design.pid.discrete(T))):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12)
    law = PIDLaw(design.pid.kp, design.pid.ki, design.pid.kd, design.pid.tau, Units(8), T)
    errors = np.random.default_rng(3).normal(size=200)
    run = [law.output(float(e)) for e in errors]
    num, den = _tf_polys(comp.tustin(T))
    np.testing.assert_allclose(scipy.signal.lfilter(num, den, errors), run, rtol=1e-9, atol=1e-9)
    # the sampled loop: same poles and the step numbers chapter 10 reports (prefiltered reference)
    Gd = control.sample_system(G, T, "zoh")
    loop = control.minreal(control.feedback(comp.tustin(T) * Gd, 1), tol=1e-9, verbose=False)
    assert _same_set(control.poles(loop), check.poles, 1e-8)
    assert float(np.max(np.abs(control.poles(loop)))) == pytest.approx(check.radius, rel=1e-9)
    F = control.sample_system(z1 * z2 / ((control.tf("s") + z1) * (control.tf("s") + z2)), T, "tustin")
    _, y = control.step_response(F * loop, check.t)
    np.testing.assert_allclose(y, check.response, rtol=1e-8, atol=1e-10)
    from coursekit import metrics
    assert metrics.overshoot_pct(check.t, y, float(y[-1])) == pytest.approx(check.overshoot_pct, rel=1e-7)
    assert metrics.settling_time(check.t, y, float(y[-1])) == pytest.approx(check.settling_time, rel=1e-7)


# =========================================================================== the module's text

def test_the_module_bundles_with_the_explorer_s_and_has_a_header(tmp_path: Path) -> None:
    from test_explorer_widget import _js_hits

    text = MODULE.read_text(encoding="utf-8")
    lines = text.splitlines()
    assert len(lines) < 600 and all(line.startswith("// ") for line in lines[:3]) and "coursekit" in lines[0]
    assert _js_hits(text) == []
    for p in FOLDER.glob("*.js"):
        (tmp_path / p.name).write_bytes(p.read_bytes())
    (tmp_path / "main.js").write_text(
        f'import {{ {", ".join(EXPORTS)} }} from "./compensator.js";\n'
        'import { compute } from "./loop.js";\nimport { mount } from "./ui.js";\n'
        f'export {{ {", ".join(EXPORTS)}, compute, mount }};\n', encoding="utf-8")
    assert jsmodules.problems(tmp_path / "main.js") == []
    module = next(m for m in jsmodules.modules(tmp_path / "main.js") if m.name == "compensator.js")
    assert sorted(module.exported) == EXPORTS
    assert all(n in EXPORTS or n.startswith(("cmp", "CMP_")) for n in module.declared), module.declared


# =========================================================================== the browser



@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory):
    """The module and numerics.js as they are, and one mutant folder per entry of MUTANTS, served."""
    folder = tmp_path_factory.mktemp("compensator_module")
    text = MODULE.read_text(encoding="utf-8")
    for name in ("numerics.js", "compensator.js"):
        (folder / name).write_bytes((FOLDER / name).read_bytes())
    for mutant, (old, new) in MUTANTS.items():
        assert text.count(old) == 1, f"the mutant {mutant} no longer applies"
        sub = folder / f"mutant-{mutant}"
        sub.mkdir()
        (sub / "numerics.js").write_bytes((FOLDER / "numerics.js").read_bytes())
        (sub / "compensator.js").write_text(text.replace(old, new), encoding="utf-8")
    (folder / "index.html").write_text(PAGE, encoding="utf-8")
    with serve_directory(folder, name="compensator-http") as base_url:
        yield base_url


@pytest.fixture()
def page(chromium: Any, site: str):
    with browser_pages(chromium, TIMEOUT_MS) as pages:
        yield pages.open(site + "index.html")


def _call(page: Any, body: str, arg: Any = None, module: str = "compensator.js") -> Any:
    """Run ``body`` (a function body with ``m``, the module, ``n``, numerics.js, and ``arg``) in the page."""
    return page.evaluate(
        "async ([name, arg]) => { const m = await window.load(name); "
        f"const n = await window.load(name.replace('compensator.js', 'numerics.js')); {body} }}", [module, arg])


def _errors(page: Any, calls: list[str], module: str = "compensator.js") -> list[str | None]:
    """The message each call (an expression of ``m``) throws, or None if it returns."""
    return _call(page, "return arg.map((c) => { try { new Function('m', 'return ' + c)(m); return null; } "
                       "catch (err) { return err.message; } });", calls, module)


def _tf_mismatches(js: list[dict[str, Any]], comps: list[Compensator]) -> list[str]:
    """Where compensatorTf / compensatorRoots differ from the Python twin and from numpy.poly."""
    out = []
    for i, (r, c) in enumerate(zip(js, comps)):
        num, den = c.polynomials
        ref_num, ref_den = _poly_ref(c)
        if r["tf"]["num"] != num or r["tf"]["den"] != den:
            out.append(f"{i}: coefficients differ from Compensator.polynomials")
        if not (_close(r["tf"]["num"], ref_num, 1e-12) and _close(r["tf"]["den"], ref_den, 1e-12)):
            out.append(f"{i}: coefficients differ from numpy.poly")
        zeros, poles = c.roots()
        if not (_same_set(r["roots"]["zeros"], zeros, 0.0) and _same_set(r["roots"]["poles"], poles, 0.0)):
            out.append(f"{i}: roots differ")
    return out


TF_BODY = "return arg.map((c) => ({ tf: m.compensatorTf(c), roots: m.compensatorRoots(c), checked: m.checkCompensator(c) }));"


@pytest.mark.browser
def test_the_module_loads_with_its_exports(page: Any) -> None:
    assert _call(page, "return Object.keys(m).sort();") == EXPORTS


@pytest.mark.browser
def test_compensator_tf_and_roots_against_python_and_numpy(page: Any) -> None:
    comps = degenerate() + random_compensators(60, seed=11)
    assert len(comps) >= 60 and any(sum(c.order) == 8 for c in comps)
    js = _call(page, TF_BODY, [c.to_json() for c in comps])
    assert _tf_mismatches(js, comps) == []
    assert [r["checked"] for r in js] == [c.to_json() for c in comps]


@pytest.mark.browser
@pytest.mark.parametrize("mutant", sorted(MUTANTS))
def test_the_comparison_catches_a_dropped_conjugate(page: Any, mutant: str) -> None:
    comps = degenerate() + random_compensators(60, seed=11)
    js = _call(page, TF_BODY, [c.to_json() for c in comps], module=f"mutant-{mutant}/compensator.js")
    found = _tf_mismatches(js, comps)
    with_pairs = [i for i, c in enumerate(comps) if any(r.imag > 0 for r in c.zeros + c.poles)]
    assert {int(f.split(":")[0]) for f in found} == set(with_pairs), found
    assert len(with_pairs) >= 20


@pytest.mark.browser
@_DEGENERATE_TUSTIN
def test_tustin_against_python_control(page: Any) -> None:
    comps = [c for c in degenerate() + random_compensators(40, seed=5) if c.proper]
    design, _ = bl.rootlocus_design()
    comps.append(Compensator.from_filtered_pid(design.pid))
    times = [0.005, 0.05, 0.5]
    js = _call(page, "return arg[0].map((c) => arg[1].map((T) => m.tustinCompensator(c, T)));",
               [[c.to_json() for c in comps], times])
    assert len(comps) >= 25
    for c, row in zip(comps, js):
        for T, got in zip(times, row):
            ref = _tf_polys(control.sample_system(c.tf, T, method="tustin"))
            assert got["den"][0] == 1.0 and len(got["den"]) == c.order[1] + 1 == len(got["num"])
            if len(ref[1]) == len(got["den"]):   # python-control's own error here is near 1e-14 (it warns of it)
                ref_num = np.concatenate([np.zeros(len(got["num"]) - len(ref[0])), ref[0]])
                np.testing.assert_allclose(got["num"], ref_num, rtol=1e-10, atol=1e-12 * max(1.0, np.max(np.abs(ref[0]))))
                np.testing.assert_allclose(got["den"], ref[1], rtol=1e-10, atol=1e-12)
            else:   # python-control's form has a common factor (a static gain K as K (z - 1)/(z - 1)), or K = 0 as 0/1
                assert c.gain == 0 or abs(len(ref[1]) - len(got["den"])) == 1, (c, ref)
            for z in (0.3 + 0.2j, np.exp(0.7j), -2.0, 1.5j):
                want = np.polyval(ref[0], z) / np.polyval(ref[1], z)
                assert np.polyval(got["num"], z) / np.polyval(got["den"], z) == pytest.approx(want, rel=1e-9, abs=1e-11)


@pytest.mark.browser
def test_problems_word_for_word(page: Any) -> None:
    plants = _plants()
    cases = [(c, plants[p]) for _, c, p, _ in problem_cases()]
    rng = np.random.default_rng(8)
    for G in plants.values():   # roots put on the plant's roots, and random ones
        poles, zeros = control.poles(G), control.zeros(G)
        for c in random_compensators(3, seed=int(rng.integers(1000))):
            picks = [complex(p.real, abs(p.imag)) for p in poles[:1]] + [complex(z.real, abs(z.imag)) for z in zeros[:1]]
            c2 = Compensator(c.gain, (*c.zeros[:2], *picks[:1]), (*c.poles[:2], *picks[1:]))
            cases += [(c, G), (c2, G)]
    args = [[c.to_json(), *(np.trim_zeros(np.asarray(x[0][0], dtype=float), "f").tolist() for x in control.tfdata(G))]
            for c, G in cases]
    js = _call(page, "return arg.map(([c, num, den]) => m.compensatorProblems(c, num, den));", args)
    py = [c.problems(G) for c, G in cases]
    assert js == py
    assert sum(len(p) for p in py) >= 30 and sum(1 for p in py if not p) >= 3
    numbers = [0.0, 12345.0, 123.25, -0.00012345, 1.234e-7, 9.99951, 999999.7, 5e6, 1 / 3, 2.0**0.5 * 1e8, -2.5]
    texts = _call(page, "return arg.map((x) => m.compensatorProblems({ gain: 1, zeros: [[x, 0]], poles: [[x, 0]] }, [1], [1, 1])[0]);",
                  numbers)
    assert texts == [Compensator(1.0, (complex(x),), (complex(x),)).problems(control.tf([1.0], [1.0, 1.0]))[0]
                     for x in numbers]


@pytest.mark.browser
def test_presets_edits_and_pid_against_python(page: Any) -> None:
    plants = list(_plants().values()) + [control.tf(p["num"], p["den"]) for p in ew.plants_data()]
    polys = [[np.trim_zeros(np.asarray(x[0][0], dtype=float), "f").tolist() for x in control.tfdata(G)] for G in plants]
    js = _call(page, "return arg[0].map(([num, den]) => arg[1].map((name) => m.presetFor(name, { num, den })));",
               [polys, list(cm.PRESETS)])
    for G, row in zip(plants, js):
        for name, got in zip(cm.PRESETS, row):
            ref = Compensator.preset(name, G).to_json()
            assert got["gain"] == pytest.approx(ref["gain"], rel=1e-9)
            assert _close(got["zeros"], ref["zeros"], 1e-12) and _close(got["poles"], ref["poles"], 1e-12)
    made = _call(page, "return [m.pidCompensator(2, 0.5, 3), m.filteredPid(23.7, 20, -1.28, 0.01), "
                       "m.leadCompensator(-1, -10, 5), m.lagCompensator(-0.1, -0.01, 2)];")
    assert made == [Compensator.pid(2, 0.5, 3).to_json(), Compensator.filtered_pid(23.7, 20, -1.28, 0.01).to_json(),
                    Compensator.lead(-1, -10, 5).to_json(), Compensator.lag(-0.1, -0.01, 2).to_json()]
    # edits: the same sequence on both sides, each step compared
    steps = [("add", "zero", [-3, -4]), ("add", "pole", [-2, 0]), ("move", "zero", 1, [-2, 1]),
             ("move", "zero", 1, [-2, -1]), ("move", "pole", 0, [-5, 2]), ("move", "pole", 0, [-5, 2], True),
             ("add", "pole", [-1, 1e-3]), ("move", "pole", 2, [-1.5, 0]), ("remove", "zero", 2),
             ("remove", "pole", 0), ("move", "zero", 0, [-7, 3], True), ("add", "zero", [0, 0])]
    start = Compensator(2.0, (-1 + 0j,), (0j,))
    js_steps = _call(page, """let c = arg[0]; const out = [];
        for (const s of arg[1]) {
          if (s[0] === "add") c = m.addRoot(c, s[1], s[2]);
          else if (s[0] === "remove") c = m.removeRoot(c, s[1], s[2]);
          else c = m.moveRoot(c, s[1], s[2], s[3], { pair: s[4] === true });
          out.push(c);
        }
        return out;""", [start.to_json(), [list(s) for s in steps]])
    c = start
    for s, got in zip(steps, js_steps):
        if s[0] == "add":
            c = c.add_root(s[1], complex(*s[2]))
        elif s[0] == "remove":
            c = c.remove_root(s[1], s[2])
        else:
            c = c.move_root(s[1], s[2], complex(*s[3]), pair=len(s) > 4 and s[4] is True)
        assert got == c.to_json(), s
    # asPid
    comps = degenerate() + random_compensators(20, seed=2) + [
        Compensator(2.0, (-1 + 3j,), (0j,)), Compensator(1.5, (-2 + 0j,), (0j,)), Compensator(-4.0, (-2 + 0j,)),
        Compensator(1.0, (-1 + 0j,), (1e-12 + 0j,))]
    got = _call(page, "return arg.map((c) => m.asPid(c));", [c.to_json() for c in comps])
    for c, g in zip(comps, got):
        ref = c.as_pid()
        assert (g is None) == (ref is None), c
        if ref is not None:
            assert g == pytest.approx(ref, rel=1e-15, abs=1e-300), c
    assert sum(g is not None for g in got) >= 6


@pytest.mark.browser
def test_bad_input_throws_naming_the_field(page: Any) -> None:
    ok = "{ gain: 1, zeros: [[-1, 0]], poles: [[0, 0], [-2, 1]] }"
    calls = {
        "m.checkCompensator(null)": "compensator", "m.checkCompensator([1])": "compensator",
        "m.checkCompensator({ gain: 1, zeros: [], poles: [], gian: 2 })": "gian",
        "m.checkCompensator({ gain: NaN, zeros: [], poles: [] })": "gain",
        "m.checkCompensator({ gain: '1', zeros: [], poles: [] })": "gain",
        "m.checkCompensator({ zeros: [], poles: [] })": "gain",
        "m.checkCompensator({ gain: 1, zeros: {}, poles: [] })": "zeros",
        "m.checkCompensator({ gain: 1, zeros: [], poles: [[0, 0], [1, 2], [Infinity, 0]] })": "poles[2]",
        "m.checkCompensator({ gain: 1, zeros: [[0, 0], [1]], poles: [] })": "zeros[1]",
        "m.checkCompensator({ gain: 1, zeros: [[0, 0], [-1, -2]], poles: [] })": "zeros[1] has im < 0",
        "m.checkCompensator({ gain: 1, zeros: [[-1, 1], [-1, 1], [-1, 1]], poles: [[-2, 1], [-3, 0]] })": "9 roots",
        f"m.compensatorTf({{ ...{ok}, zeros: [[1, null]] }})": "zeros[0]",
        f"m.tustinCompensator({ok}, 0)": "sample time T", f"m.tustinCompensator({ok}, NaN)": "sample time T",
        f"m.tustinCompensator({ok}, '0.1')": "sample time T",
        "m.tustinCompensator({ gain: 1, zeros: [[-1, 0]], poles: [] }, 0.1)": "improper",
        f"m.compensatorProblems({ok}, [1, NaN], [1, 1])": "plantNum[1]",
        f"m.compensatorProblems({ok}, [1], [0, 0])": "plantDen must not be zero",
        f"m.compensatorProblems({ok}, [1], 'x')": "plantDen",
        "m.pidCompensator(NaN, 1, 1)": "pdZero", "m.pidCompensator(1, 1, Infinity)": "K",
        "m.filteredPid(1, 2, 1, 0)": "tau", "m.filteredPid(1, 'a', 1, 0.1)": "z2",
        "m.leadCompensator(-10, -1, 1)": "|zero| < |pole|", "m.lagCompensator(-1, -10, 1)": "|pole| < |zero|",
        "m.leadCompensator(0, -1, 1)": "zero must be negative", "m.lagCompensator(-1, 2, 1)": "pole must be negative",
        "m.presetFor('pi', { num: [1], den: [1, 1] })": "preset name", "m.presetFor('lead', null)": "plant",
        "m.presetFor('lead', { num: [1], den: [1, Infinity] })": "plant.den[1]",
        f"m.addRoot({ok}, 'zeroes', [0, 1])": "kind", f"m.addRoot({ok}, 'zero', [0])": "at",
        f"m.addRoot({ok}, 'zero', [0, NaN])": "at[1]", f"m.removeRoot({ok}, 'pole', 2)": "index",
        f"m.removeRoot({ok}, 'pole', 0.5)": "index", f"m.moveRoot({ok}, 'pole', 1, [1, 1], {{ pair: 'yes' }})": "opts.pair",
        "m.addRoot({ gain: 1, zeros: [[-1, 1], [-1, 1], [-1, 1], [-1, 1]], poles: [] }, 'pole', [-1, 0])": "at most 8",
        f"m.moveRoot({ok}, 'zero', 0, [-1, 1], {{ pair: true }})": None,
    }
    got = _errors(page, list(calls))
    for (call, field), message in zip(calls.items(), got):
        if field is None:
            assert message is None, (call, message)
        else:
            assert message is not None and field in message, (call, message)
    # the same refusals of the JSON in Python
    py_bad = [{"gain": 1, "zeros": [[0, 0], [1]], "poles": []}, {"gain": 1, "zeros": [[0, 0], [-1, -2]], "poles": []},
              {"gain": 1, "zeros": [], "poles": [], "gian": 2}]
    js_msgs = _errors(page, [f"m.checkCompensator({__import__('json').dumps(d)})" for d in py_bad])
    for d, msg in zip(py_bad, js_msgs):
        with pytest.raises(ValueError) as exc:
            Compensator.from_json(d)
        assert re.match(r"^\S+", str(exc.value)).group(0) == re.match(r"^\S+", msg).group(0)


@pytest.mark.browser
def test_the_two_reproductions_in_the_browser(page: Any) -> None:
    # (1) the propeller's lead-lag by pole placement (chapter 12): tf, closed-loop poles, step metrics
    d = _course_lead_lag()
    G = PROPELLER.transfer_function("printed")
    comp = Compensator.from_lead_lag(d.law)
    gnum, gden = (np.asarray(x[0][0], dtype=float).tolist() for x in control.tfdata(G))
    study = d.metrics()
    slow = float(np.min(-np.real(study.poles)))
    t_final = min(max(12.0 / slow, 10.0), 5000.0)
    fast = float(np.max(np.abs(study.poles)))
    t = np.linspace(0.0, t_final, int(min(max(20001, t_final * fast * 20), 200001)))
    js = _call(page, """const tf = m.compensatorTf(arg[0]);
        const num = n.polymul(tf.num, arg[1]), den = n.polyAddScaled(n.polymul(tf.den, arg[2]), 1, n.polymul(tf.num, arg[1]));
        const y = n.stepResponse(num, den, arg[3]);
        const fv = n.polyval(num, 0) / n.polyval(den, 0);
        return { tf, poles: n.roots(den), os: n.overshootPct(y, fv), ts: n.settlingTime(arg[3], y, fv), fv };""",
               [comp.to_json(), gnum, gden, t.tolist()])
    assert js["tf"]["num"] == comp.polynomials[0] and js["tf"]["den"] == comp.polynomials[1]
    assert _same_set(js["poles"], study.poles, 1e-9)
    assert js["os"] == pytest.approx(study.overshoot_pct, rel=1e-7)
    assert js["ts"] == pytest.approx(study.settling_time, rel=1e-7)
    assert 1.0 - js["fv"] == pytest.approx(study.steady_state_error, rel=1e-9)

    # (2) the robot's root-locus redesign (chapter 10), sampled at 5 ms by Tustin's rule
    design, check = bl.rootlocus_design()
    T = check.sample_time
    comp = Compensator.from_filtered_pid(design.pid)
    Gd = control.sample_system(bl.plant(), T, "zoh")
    dnum, dden = (np.trim_zeros(np.asarray(x[0][0], dtype=float), "f").tolist() for x in control.tfdata(Gd))
    js = _call(page, """const cz = m.tustinCompensator(arg[0], arg[1]);
        const ch = n.polyAddScaled(n.polymul(cz.den, arg[3]), 1, n.polymul(cz.num, arg[2]));
        return { cz, poles: n.roots(ch), problems: m.compensatorProblems(arg[0], arg[4], arg[5]) };""",
               [comp.to_json(), T, dnum, dden, *(np.asarray(x[0][0], dtype=float).tolist() for x in control.tfdata(bl.plant()))])
    for a, b in zip((js["cz"]["num"], js["cz"]["den"]), _tf_polys(design.pid.discrete(T))):
        np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-12)
    whole = control.feedback(design.pid.discrete(T) * Gd, 1)   # with the pole the cancellation at z = 1 hides
    assert _same_set(js["poles"], control.poles(whole), 1e-7)
    hidden = min(range(len(js["poles"])), key=lambda i: abs(complex(*js["poles"][i]) - 1.0))
    rest = [p for i, p in enumerate(js["poles"]) if i != hidden]
    assert _same_set(rest, check.poles, 1e-7)
    assert max(abs(complex(*p)) for p in rest) == pytest.approx(check.radius, rel=1e-9)
    assert js["problems"] == comp.problems(bl.plant())
