"""Plausibility checks of the robot's parameters (coursekit.claimsets.plausibility_robot):
every computed verdict is the asserted one, each check can fail on a bad parameter, and a
failed check carries the cause and a note the contract asks for."""

from __future__ import annotations

import math

import pytest

from coursekit.claimsets import plausibility_robot as pr
from coursekit.params import TwoWheeledPendulumParams
from coursekit.sources import cintra2021

CLAIMS = {c.id: c for c in pr.claims()}


@pytest.mark.parametrize("claim_id", list(CLAIMS))
def test_computed_verdict_is_the_asserted_one(claim_id):
    claim = CLAIMS[claim_id]
    result = claim.evaluate()
    assert result.error is None, result.error
    assert result.computed_verdict == claim.verdict, (claim_id, result.recomputed)
    assert claim.source == "cintra2021" and claim.where in ("Table 3", "Eq. (64)")
    assert claim.id.startswith(pr.PREFIX + ".")


def test_failed_checks_say_inconsistent_data():
    differs = [c for c in CLAIMS.values() if c.verdict == "differs"]
    assert [c.id for c in differs] == ["twip.plaus.pole_fixed_axle", "twip.plaus.pole_free_wheels"]
    assert all(c.cause == "inconsistent-data" and "design" in c.note for c in differs)


def test_bounds_against_hand_values():
    p = TwoWheeledPendulumParams()
    n = pr.table3()
    assert pr.chassis_inertia_bound(p.m_p, p.L, p.H) == pytest.approx(0.85 * (0.075**2 + 0.16**2) / 4, rel=1e-12)
    assert pr.wheel_disc_inertia(p.m_r, p.R) == pytest.approx(p.J_r, rel=1e-12)
    assert pr.wheel_ring_bound(p.m_r, p.R) == pytest.approx(2 * p.J_r, rel=1e-12)
    assert pr.pendulum_pole_bound(p.g, p.l) == pytest.approx(math.sqrt(p.g / p.l), rel=1e-12)
    # the still-axle pole with Table 3's J_p: sqrt(B / A) of Eqs. (50)-(51)
    B, A = n["m_p"] * n["g"] * n["l"], n["J_p"] + n["m_p"] * n["l"] ** 2
    assert pr.fixed_axle_pole(n) == pytest.approx(math.sqrt(B / A), rel=1e-12)
    assert pr.fixed_axle_pole(n) == pytest.approx(8.169, abs=0.001)
    assert pr.published_pole() == pytest.approx(math.sqrt(-cintra2021.EQ64_PLANT.value[1]), rel=1e-12)
    # every bound is a real restriction: the pendulum bound lies above the still-axle pole
    assert pr.fixed_axle_pole(n) < pr.pendulum_pole_bound(n["g"], n["l"])


def _verdicts(**bad: float) -> dict[str, str]:
    numbers = {**pr.table3(), **bad}
    return {c.id: c.evaluate().computed_verdict for c in pr.claims(numbers)}


@pytest.mark.parametrize("bad, failing", [
    ({"m_p": -0.85}, "twip.plaus.masses_positive"),
    ({"m_r": 0.0}, "twip.plaus.masses_positive"),
    ({"J_r": -1e-4}, "twip.plaus.inertias_positive"),
    ({"J_p": 0.01}, "twip.plaus.chassis_inertia_box"),          # more than the corners allow
    ({"J_p": -0.001}, "twip.plaus.axle_inertia_point_mass"),    # below the point-mass value
    ({"J_r": 2.5e-4}, "twip.plaus.wheel_ring_bound"),           # more than a ring
    ({"J_r": 5e-5}, "twip.plaus.wheel_disc"),                   # not the disc of Eq. (63)
    ({"l": 0.2}, "twip.plaus.com_in_chassis"),                  # outside the chassis
    ({"l": 0.5}, "twip.plaus.pole_pendulum_bound"),             # Eq. (64)'s pole now too fast
])
def test_a_bad_parameter_fails_its_check(bad, failing):
    assert _verdicts()[failing] == "reproduced"
    assert _verdicts(**bad)[failing] == "differs"


def test_the_failing_check_passes_on_a_plausible_plant():
    # with an inertia large enough for Eq. (64)'s pole, the still-axle check would pass:
    # B / A = 91.42 needs A = m_p g l / 91.42, i.e. a smaller J_p than Table 3's
    n = pr.table3()
    needed = n["m_p"] * n["g"] * n["l"] / pr.published_pole() ** 2 - n["m_p"] * n["l"] ** 2
    assert _verdicts(J_p=0.99 * needed)["twip.plaus.pole_fixed_axle"] == "reproduced"
    assert _verdicts(J_p=1.01 * needed)["twip.plaus.pole_fixed_axle"] == "differs"


def test_free_wheels_fall_faster_than_a_still_axle_and_slower_than_eq64():
    """Issue 20, item 4: the two bounds hold for a model whose input imposes the wheels' rotation
    (Eq. (64)'s wheel rate); with the motors' torque at zero the base moves away and the chassis
    falls faster (about 9.23 rad/s on Table 3's numbers), still slower than Eq. (64)'s 9.56."""
    n = pr.table3()
    free, still = pr.free_wheel_pole(n), pr.fixed_axle_pole(n)
    assert free == pytest.approx(9.2, abs=0.05)
    assert still < free < pr.published_pole() < pr.pendulum_pole_bound(n["g"], n["l"])
    # a lighter wheel lets the base move more easily: the free fall gets faster still
    assert pr.free_wheel_pole({**n, "m_r": 0.5 * n["m_r"], "J_r": 0.5 * n["J_r"]}) > free
    for c in CLAIMS.values():
        if c.id.endswith(("pole_pendulum_bound", "pole_fixed_axle")):
            assert "still axle" in c.quantity and "wheel" in c.quantity
