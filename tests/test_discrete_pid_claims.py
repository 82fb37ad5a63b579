"""The claims of chapter 6 (coursekit.claimsets.discrete_pid and coursekit.claimsets.discrete_loop).

Every claim's computed verdict must be the asserted one; the printed equations
are checked here a second way, by a SymPy derivation written independently of
coursekit.design.discretization; and the numbers the notes state in words are recomputed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

from coursekit.claims import CAUSES, Registry
from coursekit.claimsets import discrete_loop, discrete_pid
from coursekit.claimsets.registry import default_registry
from coursekit.design.discretization import THESIS_EQ102
from coursekit.design.pid import pid_coefficients
from coursekit.plants import PROPELLER, ROBOT
from coursekit.studies.discrete_pid import (
    PROPELLER_PID,
    THESIS_PID,
    appendix_ix_loop,
    continuous_loop,
    thesis_design_unrounded,
    twip_thesis_loop,
)
from coursekit.studies.firmware import FIRMWARE
from coursekit.studies.sample_time import rule_of_thumb_sample_time, small_sample_time_limit, stability_limit
from coursekit.views.audit import audit_table

PREFIXES = tuple(f"twip.eq{n}" for n in range(90, 103)) + (
    "twip.s54", "twip.fig43", "twip.fig44", "twip.fig45", "twip.fig46", "prop.s36.discrete")


def _chapter_claims() -> list:
    return discrete_pid.claims() + discrete_loop.claims()


@pytest.fixture(scope="module")
def results():
    return {r.claim.id: r for r in Registry(_chapter_claims()).evaluate()}


def test_every_computed_verdict_agrees_with_the_asserted_one(results) -> None:
    bad = {i: (r.computed_verdict, r.claim.verdict, r.error) for i, r in results.items() if not r.agrees}
    assert bad == {}


def test_expected_ids_are_there(results) -> None:
    for n in range(90, 102):
        assert f"twip.eq{n}" in results
    for name in ("a", "b", "c", "unrounded"):
        assert f"twip.eq102.{name}" in results
    for suffix in ("settling", "overshoot", "ess"):
        for version in ("published", "corrected"):
            assert f"twip.s54.requirements.{suffix}.{version}" in results
    assert {"prop.s36.discrete.stable", "prop.s36.discrete.overshoot", "prop.s36.discrete.settling"} <= set(results)
    assert all(i.startswith(("twip.", "prop.")) for i in results)


def test_registered_in_the_default_registry() -> None:
    reg = default_registry()
    ids = {c.id for c in reg.select(prefix=PREFIXES)}
    assert ids == {c.id for c in _chapter_claims()}
    assert audit_table(prefix=PREFIXES, registry=reg).all_agree


def test_where_labels_are_the_sources_own(results) -> None:
    allowed = {f"Eq. ({n})" for n in range(90, 103)} | {
        "Section 5.3", "Section 5.4", "Apêndice IX", "Apêndice XIII",
        "Fig. 43", "Fig. 44", "Fig. 45", "Fig. 46", "Section 3.6", "Section 4.3"}
    for r in results.values():
        assert r.claim.where in allowed, r.claim.id
        if r.claim.id.startswith("twip.eq"):
            n = int(r.claim.id.split(".")[1][2:])
            assert r.claim.where == f"Eq. ({n})"


def test_differs_have_cause_and_not_checkable_have_no_recompute(results) -> None:
    for r in results.values():
        c = r.claim
        if c.verdict == "differs":
            assert c.cause in CAUSES and len(c.note) > 40
        if c.verdict == "not-checkable":
            assert c.recompute is None
            assert "not" in c.note or "Measured" in c.note
    verdicts = {i: r.computed_verdict for i, r in results.items()}
    assert verdicts["twip.s54.zoh_stable.published"] == "differs"
    assert verdicts["twip.fig43.simulated_stable"] == "reproduced"
    assert sum(v == "not-checkable" for v in verdicts.values()) == 6


# ---------------------------------------------------------------- Eqs. (90)-(101), a second way
def test_equations_follow_by_an_independent_derivation() -> None:
    Kp, Ki, Kd, T, z, zi = sp.symbols("K_p K_i K_d T z w")  # w stands for z^-1
    integral = (z + 1) * T / ((z - 1) * 2)                        # Eq. (90) as printed
    derivative = (z - 1) / (z * T)                                # Eq. (91) as printed
    # Tustin: 1/s -> (T/2)(z+1)/(z-1); backward Euler: s -> (1 - z^-1)/T
    assert sp.simplify(integral - 1 / ((2 / T) * (z - 1) / (z + 1))) == 0
    assert sp.simplify(derivative - (1 - 1 / z) / T) == 0
    eq92 = Kp + Ki * T * (z + 1) / (2 * (z - 1)) + Kd * (z - 1) / (T * z)
    assert sp.simplify(eq92 - (Kp + Ki * integral + Kd * derivative)) == 0
    a = Kp + Ki * T / 2 + Kd / T                                  # Eq. (94)
    b = -Kp + Ki * T / 2 - 2 * Kd / T                             # Eq. (95)
    c = Kd / T                                                    # Eq. (96)
    eq93 = (a * z**2 + b * z + c) / (z**2 - z)
    assert sp.simplify(eq93 - eq92) == 0
    eq97 = (a + b * zi + c * zi**2) / (1 - zi)
    assert sp.simplify(eq97.subs(zi, 1 / z) - eq93) == 0
    # Eq. (98) and Eq. (101): run the recursion on an arbitrary causal error sequence and
    # compare with the impulse response of C(z) = Eq. (93), obtained by long division in z^-1
    e = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    vals = {Kp: 2.0, Ki: 3.0, Kd: 0.5, T: 0.1}
    av, bv, cv = (float(x.subs(vals)) for x in (a, b, c))
    u = []
    for k in range(len(e)):
        u.append((u[k - 1] if k >= 1 else 0.0) + av * e[k] + bv * (e[k - 1] if k >= 1 else 0.0)
                 + cv * (e[k - 2] if k >= 2 else 0.0))
    series = sp.series(eq97.subs(vals), zi, 0, len(e)).removeO()
    coeffs = [float(series.coeff(zi, k)) for k in range(len(e))]
    np.testing.assert_allclose(u, coeffs, rtol=1e-12)


def test_printed_eq93_factor_is_one_but_misplaced() -> None:
    z = sp.Symbol("z")
    factor = z**-2 / z**-2
    assert factor == 1  # SymPy simplifies it away: it changes nothing where it is printed


# ---------------------------------------------------------------- Eq. (102)
def test_eq102_tolerances_from_printed_precision() -> None:
    T = 0.005
    assert discrete_pid.eq102_tolerance("a") == pytest.approx(0.005 + 5e-5 * (1 + T / 2 + 1 / T))
    assert discrete_pid.eq102_tolerance("b") == pytest.approx(0.05 + 5e-5 * (1 + T / 2 + 2 / T))
    assert discrete_pid.eq102_tolerance("c") == pytest.approx(0.005 + 5e-5 / T)
    with pytest.raises(ValueError, match="name"):
        discrete_pid.eq102_tolerance("d")


def test_eq102_by_hand_and_why_the_last_digits_differ() -> None:
    kp, ki, kd, T = 9.7289, 0.9549, 1.7924, 0.005
    by_hand = (kp + ki * T / 2 + kd / T, -kp + ki * T / 2 - 2 * kd / T, kd / T)
    assert by_hand == pytest.approx(pid_coefficients(kp, ki, kd, T))
    assert round(by_hand[0], 2) != THESIS_EQ102["a"] and round(by_hand[2], 2) != THESIS_EQ102["c"]
    assert round(by_hand[1], 1) == THESIS_EQ102["b"]
    # the printed c = 358.49 needs K_d = c T in [1.792425, 1.792475): the unrounded design gain
    K = thesis_design_unrounded().gain
    assert 358.485 * T <= K < 358.495 * T
    unrounded = pid_coefficients(*thesis_design_unrounded().gains, T)
    assert [round(unrounded[0], 2), round(unrounded[1], 1), round(unrounded[2], 2)] == [
        THESIS_EQ102["a"], THESIS_EQ102["b"], THESIS_EQ102["c"]]


# ---------------------------------------------------------------- numbers stated in the notes
def test_numbers_in_the_notes(results) -> None:
    pub = twip_thesis_loop("published")
    assert 0.8401 * 1.7924 == pytest.approx(1.506, abs=5e-4)
    assert small_sample_time_limit(pub.plant, THESIS_PID).fast_pole == pytest.approx(1.506, abs=5e-4)
    G = ROBOT.transfer_function("corrected")
    assert -float(G.num[0][0][0]) * THESIS_PID[2] < 1  # "0.3869 K_d < 1"
    cor = continuous_loop(G, THESIS_PID)
    assert np.max(cor.poles.real) == pytest.approx(19.4, abs=0.5)  # "near +19 rad/s"
    app = appendix_ix_loop()
    assert app.final_value == pytest.approx(0.0087, abs=5e-5)
    assert app.y[0] == pytest.approx(2.9, abs=0.01)  # "jumps at once to about 2.9"
    assert stability_limit(PROPELLER.transfer_function("printed"), PROPELLER_PID, t_min=1e-4,
                             t_max=1.0).limit == pytest.approx(0.32, abs=0.005)
    assert results["twip.s54.firmware_coefficients"].recomputed == pytest.approx([14.5, -15.5, 2.0])
    assert rule_of_thumb_sample_time(0.5) == pytest.approx(0.0333, abs=5e-5)  # "33 ms"
    assert FIRMWARE.angle_ramp_step == 0.05 and FIRMWARE.angle_ramp_limit == 5.0
    assert results["twip.s54.rule_of_thumb"].recomputed == pytest.approx(100.0)
    assert results["twip.s54.zoh_stable.published"].recomputed == pytest.approx(1.628, abs=5e-4)
    assert math.isinf(results["twip.s54.requirements.settling.published"].recomputed)


def test_propeller_claim_values(results) -> None:
    assert results["prop.s36.discrete.overshoot"].recomputed == pytest.approx(3.464, abs=1e-3)
    assert results["prop.s36.discrete.settling"].recomputed == pytest.approx(3.716, abs=1e-3)
    assert results["prop.s36.discrete.stable"].recomputed < 1.0
    cont = continuous_loop(PROPELLER.transfer_function("printed"), PROPELLER_PID, t_final=30.0, n_points=30001)
    assert cont.metrics.settling_time > 4.0  # "the continuous loop ... take[s] longer than 4 s"
