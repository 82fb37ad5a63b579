"""The course's own statements (issue 20): the ones a reviewer found wrong stay fixed.

Each test fails on the text or value the course used to print:

* chapter 5's DC-gain exercise printed ``... / (K b z_PD z_PI - a)``;
* chapter 10's margins table said "none" for how far the gain of the PID designs may drop;
* chapter 7 explained a held lean by ``g tan(theta)`` (twice too much for this robot);
* chapter 10 called the peak of |S| "the distance to -1" and pi/T "the Nyquist rate", and said the
  recommended firmware keeps the listing's engage angle;
* the introduction presented the identified natural frequency as the propeller arm's own.

and the course's claim source (``course2026``) checks them with computed verdicts.
"""

from __future__ import annotations

import math
from pathlib import Path

import nbformat
import pytest
import sympy as sp

from coursekit.claims import SOURCES
from coursekit.claimsets import course
from coursekit.claimsets.registry import default_registry
from coursekit.design import pid_forms

ROOT = Path(__file__).resolve().parent.parent


def _markdown(name: str) -> str:
    nb = nbformat.read(ROOT / "notebooks" / name, as_version=4)
    return "\n".join(c.source for c in nb.cells if c.cell_type == "markdown")


def _code(name: str) -> str:
    nb = nbformat.read(ROOT / "notebooks" / name, as_version=4)
    return "\n".join(c.source for c in nb.cells if c.cell_type == "code")


def test_the_course_is_a_claim_source_and_its_statements_agree():
    assert "course2026" in SOURCES
    results = default_registry().evaluate(source="course2026")
    assert len(results) >= 4
    assert all(r.agrees and r.computed_verdict == "reproduced" for r in results), [
        (r.claim.id, r.computed_verdict, r.error) for r in results if not r.agrees]


def test_dc_gain_formula_is_derived_and_the_old_one_is_wrong():
    K, b, a, z1, z2 = pid_forms.K_pid, pid_forms.b_plant, pid_forms.a_plant, pid_forms.z_PD, pid_forms.z_PI
    derived = pid_forms.dc_gain_after_cancellation()
    L0 = K * b * z1 * z2 / a
    assert sp.simplify(derived - L0 / (1 + L0)) == 0
    numbers = course._thesis_numbers()
    loop = course.loop_dc_gain()
    assert loop == pytest.approx(0.0087, abs=1e-4)
    assert course.printed_dc_gain() == pytest.approx(loop, rel=1e-6)
    old = K * b * z1 * z2 / (K * b * z1 * z2 - a)                     # what the exercise printed
    old_value = complex(old.subs(numbers).evalf()).real
    assert old_value == pytest.approx(-0.00885, abs=1e-4) and not math.isclose(old_value, loop, rel_tol=0.1)
    # the exercise shows the derived formula, glued, and no typed one
    text = _markdown("05_root_locus_design.ipynb")
    assert "{glue:md}`dc_formula:myst`" in text
    assert "z_{PD} z_{PI} - a)" not in text and "multiply through by $-a$" not in text
    assert "pid_forms.dc_gain_latex()" in _code("05_root_locus_design.ipynb")


def test_chapter_8_states_its_margins_and_terms_rightly():
    text = _markdown("10_balancing.ipynb")
    assert '"none" means no limit that way' not in text
    assert "is the distance to $-1$" not in text and "reciprocal of the smallest distance" in text
    assert "Nyquist rate" not in text and "Nyquist frequency" in text
    assert "the same engage and stop angles" not in text
    assert "{glue:text}`engage_course:.0f`" in text and "{glue:text}`engage_listing:.0f`" in text
    assert "the most noise in its command" not in text      # not so in every step mode


def test_chapter_7_explains_a_held_lean_with_the_models_law():
    text = _markdown("07_firmware_twin.ipynb")
    assert "$g \\tan 5° \\approx$ {glue:text}`lean_acc" not in text
    assert "(about $g\\tan\\theta$)" not in text
    assert "g_\\text{eff}" in text
    from coursekit.studies import balancing as bl

    ratios = course.twin_acceleration_per_tilt()
    g_eff = bl.ground_acceleration_gain()
    assert all(r == pytest.approx(g_eff, rel=0.02) for r in ratios)
    g = bl.corrected_params().g
    assert g * math.tan(math.radians(5.0)) > 2 * g_eff * math.radians(5.0)   # g tan(theta) was twice too much


def test_the_introduction_does_not_give_the_arm_the_identified_frequency():
    intro = (ROOT / "book" / "intro.md").read_text(encoding="utf-8")
    assert "3.1621" not in intro and "0.1137" not in intro


def test_chapter_8_names_the_hidden_pole_it_leaves_out():
    """The largest |z| of the sampled redesign (0.96) leaves out the closed-loop pole at z = 1 that
    the integrator's cancellation hides; the chapter says so, and python-control's loop has it."""
    import control
    import numpy as np

    from coursekit.studies import balancing as bl

    text = _markdown("10_balancing.ipynb")
    assert "{glue:text}`hidden_pole:.4f`" in text and "not as a whole" in text
    assert "besides the hidden pole" in _code("10_balancing.ipynb")
    d, chk = bl.rootlocus_design()
    G = bl.plant()
    whole = control.feedback(d.pid.discrete(0.005) * control.sample_system(G, 0.005, "zoh"), 1)
    radii = np.sort(np.abs(control.poles(whole)))
    assert radii[-1] == pytest.approx(1.0, abs=1e-6) and chk.radius < 0.97
    assert chk.radius == pytest.approx(radii[-2], abs=1e-6)
