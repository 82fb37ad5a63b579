"""The audit claims about the robot's model (claimsets.twip_model).

Numbers are recomputed here from Table 3's literals and closed-form formulas;
claims are evaluated once per module.
"""

from __future__ import annotations

import math
import re

import control
import numpy as np
import pytest

from coursekit.claimsets import all_claims, twip_model

TABLE3 = dict(g=9.807, m_p=0.850, R=0.040, m_r=0.116, H=0.160, L=0.075, l=0.045)
ALLOWED_CAUSES = {"arithmetic", "typo", "sign", "model", "method", "inconsistent-data"}
EXPECTED_DIFFERS = {
    "twip.eq13", "twip.eq15", "twip.eq41", "twip.eq58",
    "twip.eq16.corrected", "twip.eq17.corrected", "twip.eq44.corrected",
    "twip.eq60.corrected", "twip.eq61.corrected",
    "twip.eq62", "twip.eq64.sign_corrected", "twip.eq64.corrected", "twip.eq65",
    "twip.eq59.input_frame",
}


def plant(e_sign: int, reference: str, jp: str) -> tuple[float, float]:
    """(gain b, constant c) of G = b s / (s^2 + c) from Table 3 and the hand formulas."""
    p = TABLE3
    J_p = p["m_p"] * (p["L"] + p["H"]) ** 2 / 12 if jp == "eq62" else p["m_p"] * (p["L"] ** 2 + p["H"] ** 2) / 12
    J_r = p["m_r"] * p["R"] ** 2 / 2
    A, B = J_p + p["m_p"] * p["l"] ** 2, p["m_p"] * p["g"] * p["l"]
    C, E = p["m_p"] * p["l"], p["m_p"] * p["l"] * p["R"]
    D = p["m_p"] * p["R"] + 2 * p["m_r"] * p["R"] + 2 * J_r / p["R"]
    lead = A + e_sign * E + ((C + D) * p["R"] if reference == "chassis" else 0.0)
    return -(C + D) * p["R"] / lead, -B / lead


PUBLISHED_PLANT = plant(-1, "ground", "eq62")


@pytest.fixture(scope="module")
def claims():
    return twip_model.claims()


@pytest.fixture(scope="module")
def by_id(claims):
    return {c.id: c for c in claims}


@pytest.fixture(scope="module")
def results(claims):
    return {c.id: c.evaluate() for c in claims}


def test_ids_unique_and_prefixed(claims):
    ids = [c.id for c in claims]
    assert len(ids) == len(set(ids))
    assert all(i.startswith("twip.") for i in ids)
    assert all(c.source == "cintra2021" for c in claims)


def test_ids_unique_across_all_claimsets():
    ids = [c.id for c in all_claims()]
    assert len(ids) == len(set(ids))


def test_every_equation_has_a_claim(by_id):
    for n in range(5, 62):
        c = by_id.get(f"twip.eq{n}")
        assert c is not None, n
        assert c.where == f"Eq. ({n})"


@pytest.mark.parametrize("claim_id", sorted(
    [f"twip.eq{n}" for n in range(5, 62)] + sorted(EXPECTED_DIFFERS - {f"twip.eq{n}" for n in range(5, 62)})
    + ["twip.eq63", "twip.eq64", "twip.eq64.unnormalized", "twip.eq65.closed_loop",
       "twip.s51.rhp_poles", "twip.s52.no_proportional_gain", "twip.s45.linear_range"]))
def test_claim_verdict_agrees(results, claim_id):
    r = results[claim_id]
    assert r.error is None, r.error
    assert r.computed_verdict == r.claim.verdict, (claim_id, r.recomputed)


def test_all_claims_agree(results):
    bad = {i: (r.claim.verdict, r.computed_verdict, r.error) for i, r in results.items() if not r.agrees}
    assert not bad


def test_differs_set(results):
    differs = {i for i, r in results.items() if r.claim.verdict == "differs"}
    assert differs == EXPECTED_DIFFERS
    assert {i for i, r in results.items() if r.computed_verdict == "differs"} == EXPECTED_DIFFERS


def test_differs_have_allowed_cause(by_id):
    for i in EXPECTED_DIFFERS:
        assert by_id[i].cause in ALLOWED_CAUSES, i
    assert by_id["twip.eq41"].cause == "sign"
    assert by_id["twip.eq58"].cause == "sign"
    for c in by_id.values():
        if c.verdict != "differs":
            assert c.cause is None, c.id


# each differs note must say what goes wrong (any one of the phrases)
NOTE_KEYWORDS = {
    "twip.eq13": ("inverted", "2 pi n / 60"),
    "twip.eq15": ("divides speed", "/ n_g"),
    "twip.eq41": ("+m_p l sin",),
    "twip.eq58": ("flips the sign", "+e"),
    "twip.eq16.corrected": ("n_g x' / r",),
    "twip.eq17.corrected": ("n_g^2",),
    "twip.eq44.corrected": ("+m_p l sin",),
    "twip.eq60.corrected": ("(a + e) s^2 - b",),
    "twip.eq61.corrected": ("(a + e) s^2 - b",),
    "twip.eq62": ("l^2 + h^2", "2lh"),
    "twip.eq64.sign_corrected": ("a + e",),
    "twip.eq64.corrected": ("sign", "chassis", "stepper", "j_p", "inertia", "a + e"),
    "twip.eq65": ("closed loop",),
    "twip.eq59.input_frame": ("chassis",),
}


def test_note_keyword_table_covers_differs():
    assert set(NOTE_KEYWORDS) == EXPECTED_DIFFERS


@pytest.mark.parametrize("claim_id", sorted(NOTE_KEYWORDS))
def test_differs_note_says_what_goes_wrong(by_id, claim_id):
    note = by_id[claim_id].note.lower()
    assert len(note) > 20
    assert any(k in note for k in NOTE_KEYWORDS[claim_id]), (claim_id, by_id[claim_id].note)


def test_claim_ids_cited_in_notes_exist(claims):
    known = {c.id for c in all_claims()}
    for c in claims:
        for ref in re.findall(r"claim (twip\.[a-z0-9_.]*[a-z0-9_])", c.note):
            assert ref in known, (c.id, ref)


# numbers quoted in notes, recomputed: (claim, quoted text, value, decimals)
def _quoted():
    b, c = PUBLISHED_PLANT
    bs, cs = plant(+1, "ground", "eq62")
    bc, cc = plant(+1, "chassis", "rect")
    return [
        ("twip.eq64", "-0.84006", b, 5),
        ("twip.eq64", "-91.4248", c, 4),
        ("twip.eq64.sign_corrected", "-0.4812", bs, 4),
        ("twip.eq64.sign_corrected", "52.37", -cs, 2),
        ("twip.eq64.sign_corrected", "9.56", math.sqrt(-c), 2),
        ("twip.eq64.sign_corrected", "7.24", math.sqrt(-cs), 2),
        ("twip.eq64.corrected", "-0.3869", bc, 4),
        ("twip.eq64.corrected", "42.10", -cc, 2),
        ("twip.eq64.corrected", "6.49", math.sqrt(-cc), 2),
        # "s^2 - 91.4209 = (s - 9.5614)(s + 9.5614)"
        ("twip.eq65", "9.5614", math.sqrt(91.4209), 4),
    ]


@pytest.mark.parametrize("claim_id,text,value,decimals", _quoted())
def test_numbers_quoted_in_notes(by_id, claim_id, text, value, decimals):
    assert text in by_id[claim_id].note
    assert f"{value:.{decimals}f}" == text.lstrip("+"), (claim_id, text, value)


# ---------------------------------------------------------------- Eq. (64), (65)
def test_eq64_recomputed_from_table3(results):
    b, c = PUBLISHED_PLANT
    assert results["twip.eq64"].recomputed == pytest.approx([b, c], rel=1e-9)
    assert results["twip.eq64.sign_corrected"].recomputed == pytest.approx(list(plant(+1, "ground", "eq62")),
                                                                           rel=1e-9)
    assert results["twip.eq64.corrected"].recomputed == pytest.approx(list(plant(+1, "chassis", "rect")),
                                                                      rel=1e-9)
    # the printed values: -0.8401 s / (s^2 - 91.4209)
    assert b == pytest.approx(-0.8401, abs=1e-4) and c == pytest.approx(-91.4209, rel=1e-4)


def test_eq65_open_loop_poles(results):
    rec = results["twip.eq65"].recomputed
    root = math.sqrt(-PUBLISHED_PLANT[1])
    assert rec == pytest.approx([root, -root], rel=1e-9)
    assert rec == pytest.approx([9.5615, -9.5615], abs=5e-4)
    # the printed factors are not the open-loop poles
    assert abs(rec[0] - 9.991) > 0.4 and abs(rec[1] + 9.151) > 0.4


def test_eq65_closed_loop(results):
    printed_roots = sorted(np.roots([1.0, -0.8401, -91.4209]).real, reverse=True)
    assert printed_roots == pytest.approx([9.9907, -9.1506], abs=1e-4)
    assert printed_roots == pytest.approx([9.991, -9.151], abs=5e-4)  # Eq. (65) as printed
    b, c = PUBLISHED_PLANT
    mine = sorted(np.roots([1.0, b, c]).real, reverse=True)            # 1 + G = 0
    rec = results["twip.eq65.closed_loop"].recomputed
    assert rec == pytest.approx(mine, abs=1e-9)
    assert rec == pytest.approx([9.9906, -9.1505], abs=5e-4)
    assert rec == pytest.approx(printed_roots, abs=5e-4)


def test_rhp_pole_count(results):
    assert results["twip.s51.rhp_poles"].recomputed == 1


# ---------------------------------------------------------------- Section 5.2
def test_no_proportional_gain_stabilizes_function():
    assert twip_model.no_proportional_gain_stabilizes() is True


@pytest.mark.parametrize("which", ["mine", "package"])
def test_no_proportional_gain_stabilizes_sweep(which):
    from coursekit.plants import ROBOT

    b, c = PUBLISHED_PLANT
    G = control.tf([b, 0.0], [1.0, 0.0, c]) if which == "mine" else ROBOT.transfer_function("published")
    for K in np.linspace(-1e4, 1e4, 50):
        poles = control.poles(control.feedback(K * G, 1))
        assert max(p.real for p in poles) > 0, K


# ---------------------------------------------------------------- Section 4.5
def test_linear_range_at_least_10_deg(results):
    r = results["twip.s45.linear_range"]
    assert r.claim.published == 10.0
    assert r.recomputed >= 10.0
    assert r.computed_verdict == "reproduced"
