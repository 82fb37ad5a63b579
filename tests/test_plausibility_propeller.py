"""Plausibility checks of teles2019's identified propeller model (claimsets.plausibility_propeller):
the computed verdicts are the asserted ones, the bounds are right, and a bad parameter fails."""

from __future__ import annotations

import dataclasses
import math

import pytest

from coursekit.claims import CAUSES
from coursekit.claimsets import plausibility_propeller as pp
from coursekit.design.specs import damping_ratio
from coursekit.params import PropellerPendulumParams
from coursekit.sources import teles2019 as teles

CLAIMS = pp.claims()
RESULTS = {c.id: c.evaluate() for c in CLAIMS}


def test_every_computed_verdict_agrees_with_the_asserted_one() -> None:
    assert {i: (r.computed_verdict, r.claim.verdict, r.error) for i, r in RESULTS.items() if not r.agrees} == {}
    assert {i: r.computed_verdict for i, r in RESULTS.items()} == {
        "prop.plaus.signs": "reproduced", "prop.plaus.natural_frequency": "differs",
        "prop.plaus.inertia": "differs", "prop.plaus.damping": "reproduced"}


def test_claims_follow_the_contract() -> None:
    for c in CLAIMS:
        assert c.source == "teles2019" and c.where.startswith("Section ")
        assert c.id.startswith("prop.plaus.")
        if c.verdict == "differs":
            assert c.cause == "inconsistent-data" and c.cause in CAUSES
            assert "design" in c.note                      # says what it means for the design


def test_bounds_are_the_physics() -> None:
    m, L, g = teles.SECTION_3_1_MASS.value, teles.SECTION_3_1_ARM_LENGTH.value, teles.SECTION_3_1_GRAVITY.value
    lo, hi = pp.frequency_range(L, g)
    assert lo == pytest.approx(5.898, abs=1e-3) and hi == pytest.approx(7.2236, abs=1e-3)
    j_lo, j_hi = pp.inertia_range(m, L)
    assert j_hi == pytest.approx(m * L**2, rel=1e-12) and j_lo == pytest.approx(j_hi / 3, rel=1e-12)
    # a point mass at the tip (J = m L^2) swings at exactly sqrt(g/L): the two bounds meet
    assert math.sqrt(m * g * L / j_hi) == pytest.approx(lo, rel=1e-12)
    # the report's J is about 3.5 times the largest inertia m and L allow
    assert teles.SECTION_3_1_INERTIA.value / j_hi == pytest.approx(3.48, abs=0.01)
    # Figure 11's overshoot gives zeta = 0.111, within 5 % of the identified 0.1137
    z = damping_ratio(teles.SECTION_4_2_OPEN_LOOP_OVERSHOOT.value)
    assert z == pytest.approx(0.1110, abs=2e-4)
    assert abs(z / teles.SECTION_3_1_DAMPING_RATIO.value - 1) < pp.DAMPING_TOLERANCE


def test_a_consistent_arm_passes_and_bad_parameters_fail() -> None:
    base = PropellerPendulumParams()
    # the arm as the stated geometry says it must swing: all mass at the tip, omega_n = sqrt(g/L)
    tip = dataclasses.replace(base, omega_n=math.sqrt(base.g / base.L))
    res = {c.id: c.evaluate() for c in pp.claims(tip)}
    assert res["prop.plaus.natural_frequency"].computed_verdict == "reproduced"
    assert res["prop.plaus.inertia"].computed_verdict == "reproduced"
    # deliberately bad: an arm that rings much too fast, and a damping the response does not support
    bad = dataclasses.replace(base, omega_n=20.0, zeta=0.5)
    res = {c.id: c.evaluate() for c in pp.claims(bad)}
    assert res["prop.plaus.natural_frequency"].computed_verdict == "differs"
    assert res["prop.plaus.damping"].computed_verdict == "differs"
    assert not res["prop.plaus.damping"].agrees  # the asserted verdict no longer holds: the audit would fail
    # an overdamped "pendulum" or a negative coefficient fails the sign check
    assert not pp.all_positive({**pp.model_signs(), "zeta": 1.2})
    assert not pp.all_positive({**pp.model_signs(), "c": -0.001})
    assert pp.all_positive(pp.model_signs())


def test_bad_input_names_the_parameter() -> None:
    with pytest.raises(ValueError, match="L"):
        pp.frequency_range(-0.282, 9.81)
    with pytest.raises(ValueError, match="m"):
        pp.inertia_range(0.0, 0.282)
