"""The formulas the chapters display are SymPy expressions checked against their derivations.

:mod:`coursekit.models.formulas` holds each displayed formula and an independent derivation;
:mod:`coursekit.views.formulas` glues its LaTeX; the claims ``course.formula.*`` record the check;
``tests/test_second_reader.py`` keeps typed display math out of the prose.
"""

from __future__ import annotations

import json

import pytest
import sympy as sp

from conftest import ROOT
from coursekit.claimsets.course import FORMULA_PAGES
from coursekit.claimsets.registry import default_registry
from coursekit.models import formulas as f
from coursekit.views.formulas import formula, printed_formula


@pytest.mark.parametrize("name", sorted(f.FORMULAS))
def test_each_displayed_formula_equals_its_derivation(name: str) -> None:
    assert f.agrees(name)


def test_a_wrong_formula_does_not_agree() -> None:
    """The check can fail: Eq. (62) as printed, the sum of the sides squared, is not the plate's inertia."""
    printed = sp.Eq(f.J_p, f.m_p * (f.L + f.H) ** 2 / 12)
    assert not f._same(printed, f.derived("chassis_rectangle"))
    wrong_sign = (1 - f.b * f.K_d) * f.s**2 + f.b * f.K_p * f.s + (f.b * f.K_i - f.a)
    assert not f._same(wrong_sign, f.derived("pid_characteristic_polynomial"))
    assert not f._same(sp.Eq(f.zeta, sp.log(f.OS / 100)), f.derived("damping_from_overshoot"))


def test_the_derivations_give_what_the_chapters_explain() -> None:
    eq, pole = f.derived("fast_sampled_pole")
    assert sp.simplify(pole + f.b * f.K_d) == 0
    char = sp.Poly(f.derived("pid_characteristic_polynomial"), f.s).all_coeffs()
    assert [sp.simplify(c) for c in char] == [1 + f.b * f.K_d, f.b * f.K_p, f.b * f.K_i - f.a]
    zeta = f.derived("damping_from_overshoot").rhs
    assert float(zeta.subs(f.OS, 10)) == pytest.approx(0.5911550338, rel=1e-9)


def test_every_formula_has_a_claim_and_its_verdict_agrees() -> None:
    assert set(FORMULA_PAGES) | {n for t in f.TOPICS for n in t.PAGES} == set(f.FORMULAS)
    reg = default_registry()
    results = reg.evaluate(prefix="course.formula")
    assert {r.claim.id for r in results} == {f"course.formula.{n}" for n in f.FORMULAS}
    assert all(r.agrees and r.computed_verdict == "reproduced" for r in results)


def test_the_glued_latex_is_the_formula_the_claim_records() -> None:
    reg = default_registry()
    for name in f.FORMULAS:
        assert formula(name).data == reg.get(f"course.formula.{name}").published == f.latex(name)
    assert printed_formula("twip.eq62", "J_p", {"m": "m_p"}).data == r"J_p = \frac{m_{p} \left(H + L\right)^{2}}{12}"


def test_each_chapter_glues_the_formulas_it_displays() -> None:
    """Every ``{glue:math}`` of a chapter is glued in that chapter from coursekit.views.formulas."""
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
        shown = {line.split()[-1] for c in cells if c["cell_type"] == "markdown"
                 for line in "".join(c["source"]).splitlines() if line.startswith("```{glue:math}")}
        code = "".join("".join(c["source"]) for c in cells if c["cell_type"] == "code")
        for name in shown:
            assert f'glue("{name}", formula(' in code or f'glue("{name}", printed_formula(' in code, (path.name, name)


@pytest.mark.parametrize("call, param", [
    (lambda: f.latex("nope"), "name"),
    (lambda: f.displayed("nope"), "name"),
    (lambda: formula("nope"), "name"),
    (lambda: printed_formula("twip.eq62", "J_p", {"q": "m_p"}), "rename"),
    (lambda: printed_formula("twip.table3.g", "g"), "claim_id"),
])
def test_bad_input_names_the_parameter(call, param) -> None:
    with pytest.raises(ValueError, match=param):
        call()
