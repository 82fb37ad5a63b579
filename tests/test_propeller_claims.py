"""The audit claims of the propeller chapters (claimsets.propeller_model, propeller_tuning, propeller_results).

Every computed verdict must be the one the book asserts; the claims that differ
are listed here by hand, so that a change in a recomputation that flips a
verdict shows up as a test failure with the claim's id.
"""

from __future__ import annotations

import re

import pytest

from coursekit.claims import CAUSES
from coursekit.claimsets import MODULES, all_claims, parameters, propeller_model, propeller_results, propeller_tuning

#: Sections 3.1-3.2, 3.3-3.10 and 4.1-4.5, in book order.
PROPELLER_MODULES = (propeller_model, propeller_tuning, propeller_results)
CLAIMS = [c for module in PROPELLER_MODULES for c in module.claims()]
RESULTS = {c.id: c.evaluate() for c in CLAIMS}

EXPECTED_DIFFERS = {
    "prop.eq2.taylor_step", "prop.s32.k_m", "prop.s32.mixed_domain", "prop.s32.state_text", "prop.s32.x2_dot",
    "prop.s33.kcr", "prop.s33.pcr", "prop.s33.ti", "prop.s33.pi_formula", "prop.s33.pi_kp_printed",
    "prop.s33.pi_ki_printed", "prop.s33.linear_range",
    "prop.s35.tunable",
    "prop.s36.s_coefficient", "prop.s36.kp", "prop.s37.cancellation_useless", "prop.s38.unattainable",
    "prop.s39.s_coefficient", "prop.s39.gmf",
    "prop.s310.open_loop_poles", "prop.s310.pa_a1", "prop.s310.a", "prop.s310.mc_formula", "prop.s310.mc",
    "prop.s310.new_poles", "prop.s310.pnf", "prop.s310.k_on_printed_plant",
    "prop.s42.open_loop_overshoot", "prop.s42.pi_overshoot", "prop.s42.pi_settling", "prop.s42.meets",
    "prop.s43.gains", "prop.s43.overshoot", "prop.s43.settling", "prop.s43.meets",
    "prop.s44.section_reference", "prop.s44.overshoot", "prop.s44.settling", "prop.s44.steady_state_error",
    "prop.s44.meets", "prop.s45.overshoot", "prop.s45.settling",
}
EXPECTED_NOT_CHECKABLE = {
    "prop.s33.degree_to_volt", "prop.s34.gains", "prop.s35.figures", "prop.s38.overshoot_above_50",
    "prop.s39.design", "prop.s41.overshoot", "prop.s41.settling",
}


def test_every_computed_verdict_agrees_with_the_asserted_one() -> None:
    bad = {i: (r.computed_verdict, r.claim.verdict, r.error) for i, r in RESULTS.items() if not r.agrees}
    assert bad == {}


def test_differs_and_not_checkable_sets() -> None:
    assert {i for i, c in ((c.id, c) for c in CLAIMS) if c.verdict == "differs"} == EXPECTED_DIFFERS
    assert {c.id for c in CLAIMS if c.verdict == "not-checkable"} == EXPECTED_NOT_CHECKABLE


def test_ids_are_unique_prefixed_and_not_in_the_parameter_claims() -> None:
    ids = [c.id for c in CLAIMS]
    assert len(ids) == len(set(ids))
    pattern = r"prop\.(s(3[2-9]|310|4[1-5])\.[a-z0-9_]+|eq[1-8](_1)?(\.[a-z_]+)?|gs\.[a-z]+)"
    assert all(re.fullmatch(pattern, i) for i in ids), [i for i in ids if not re.fullmatch(pattern, i)]
    # chapter 1's audit selects prop.s31 and prop.eq9: this module adds nothing there
    assert not [i for i in ids if i.startswith(("prop.s31.", "prop.eq9."))]
    assert not set(ids) & {c.id for c in parameters.claims()}
    everything = [c.id for c in all_claims()]
    assert len(everything) == len(set(everything))
    assert set(ids) <= set(everything)


def test_the_modules_follow_each_other_in_book_order() -> None:
    i = MODULES.index(propeller_model)
    assert MODULES[i:i + 3] == PROPELLER_MODULES
    assert [c.id for c in propeller_model.claims()][:2] == ["prop.eq1", "prop.eq2"]
    assert propeller_tuning.claims()[0].id == "prop.s33.table2"
    assert {c.where for c in propeller_results.claims()} == {f"Section 4.{n}" for n in range(1, 6)}


def test_every_claim_is_teles2019_with_a_printed_label() -> None:
    for c in CLAIMS:
        assert c.source == "teles2019"
        assert re.fullmatch(r"(Section \d\.\d+|Eq\. \(\d+(\.\d)?\)|Table \d|Figures \d+-\d+)", c.where), c.where
        if c.verdict == "differs":
            assert c.cause in CAUSES and len(c.note) > 40


def test_every_number_of_section_4_is_claimed() -> None:
    published = {c.id: c.published for c in CLAIMS}
    for key, value in {"prop.s41.overshoot": 5.7, "prop.s41.settling": 2.98, "prop.s42.open_loop_overshoot": 70.4,
                       "prop.s42.pi_overshoot": 30.0, "prop.s42.pi_settling": 0.14, "prop.s43.overshoot": 4.84,
                       "prop.s43.settling": 3.97, "prop.s44.overshoot": 1.04, "prop.s44.settling": 0.87,
                       "prop.s44.steady_state_error": 0.1, "prop.s45.overshoot": 37.5,
                       "prop.s45.settling": 1.57}.items():
        assert published[key] == value


@pytest.mark.parametrize("claim_id, expected", [
    ("prop.s36.kp", 1.5935),
    ("prop.s33.ti", 7.5),
    ("prop.s33.pcr", 1.108),
    ("prop.s42.open_loop_overshoot", 72.94),
    ("prop.s43.overshoot", 4.46),
    ("prop.s43.settling", 5.73),
    ("prop.s45.overshoot", 70.95),
    ("prop.s310.k1", 183.31),
])
def test_key_recomputed_numbers(claim_id: str, expected: float) -> None:
    assert RESULTS[claim_id].recomputed == pytest.approx(expected, rel=2e-3)


def test_the_reports_lead_lag_is_unstable_on_g() -> None:
    import math

    assert math.isnan(RESULTS["prop.s44.overshoot"].recomputed)
    assert RESULTS["prop.s44.meets"].recomputed is False
