"""The loop and PID formulas (coursekit.design.pid_forms) and their claims (claimsets.pid_theory).

The derivations are checked against hand-written expressions and numbers here,
and every check is shown to fail on a wrong formula.
"""

from __future__ import annotations

import dataclasses
import re

import control
import numpy as np
import pytest
import sympy as sp

from coursekit.claimsets import MODULES, all_claims, pid_theory, rootlocus_design
from coursekit.design import pid_forms as pf
from coursekit.design.pid import PID
from coursekit.plants import ROBOT
from coursekit.views.audit import audit_table

EQ1 = "Y(s)/R(s) = C(s) G(s)"
EQ2 = "Y(s)/R(s) = C(s) G(s) / (1 + C(s) G(s))"
EQ3 = "G_c(s) = K_p + K_i/s + K_d s = (K_p s + K_i + K_d s^2)/s"
EQ4 = "u(t) = K_p e(t) + K_i ∫ e(t) dt + K_d d/dt e(t)"
EQ70 = "G_PD(s) = K_PD (s + z_c)"
IDS = ["twip.eq1.open_loop", "twip.eq1.thesis_loop", "twip.eq2.closed_loop", "twip.eq2.thesis_loop",
       "twip.eq3.pid_tf", "twip.eq4.pid_time", "twip.eq70.pd_form", "twip.eq70.thesis_pd"]

s = sp.Symbol("s")
Kp, Ki, Kd = sp.symbols("K_p K_i K_d")
C, G = sp.Function("C"), sp.Function("G")


# ------------------------------------------------------------------ parsing
def test_parse_formula_reads_juxtaposition_powers_and_blocks() -> None:
    lhs, rhs = pf.parse_formula("Y(s)/R(s) = C(s) G(s) / (1 + C(s) G(s))")
    assert sp.simplify(rhs - C(s) * G(s) / (1 + C(s) * G(s))) == 0
    assert lhs == sp.Function("Y")(s) / sp.Function("R")(s)
    _, total, fraction = pf.parse_formula(EQ3)
    assert sp.expand(total - (Kp + Ki / s + Kd * s)) == 0
    assert sp.expand(fraction - (Kd * s**2 + Kp * s + Ki) / s) == 0


def test_parse_formula_reads_integral_and_derivative() -> None:
    t, tau = sp.symbols("t tau")
    e = sp.Function("e")
    _, rhs = pf.parse_formula(EQ4)
    expected = Kp * e(t) + Ki * sp.Integral(e(tau), (tau, 0, t)) + Kd * sp.Derivative(e(t), t)
    assert rhs == expected


@pytest.mark.parametrize("bad", ["C(s) G(s)", "Y(s)/R(s) = ", "Y(s) = C(s) G(s) +", 3.0])
def test_parse_formula_rejects_bad_text(bad) -> None:
    with pytest.raises(ValueError, match="text"):
        pf.parse_formula(bad)


# ------------------------------------------------------------------ Eqs. (1) and (2)
def test_block_algebra() -> None:
    assert sp.simplify(pf.open_loop_by_blocks() - C(s) * G(s)) == 0
    assert sp.simplify(pf.closed_loop_by_blocks() - C(s) * G(s) / (1 + C(s) * G(s))) == 0
    assert sp.simplify(pf.closed_loop_by_blocks(+1) - C(s) * G(s) / (1 - C(s) * G(s))) == 0
    with pytest.raises(ValueError, match="sign"):
        pf.closed_loop_by_blocks(0)


def test_printed_loops_match_and_wrong_ones_do_not() -> None:
    assert pf.check_open_loop(EQ1).matches
    assert pf.check_closed_loop(EQ2).matches
    assert not pf.check_open_loop("Y(s)/R(s) = C(s) + G(s)").matches
    assert not pf.check_closed_loop("Y(s)/R(s) = C(s) G(s) / (1 - C(s) G(s))").matches
    assert pf.check_closed_loop("Y(s)/R(s) = C(s) G(s) / (1 - C(s) G(s))", sign=+1).matches
    assert not pf.check_closed_loop("Y(s)/R(s) = 1 / (1 + C(s) G(s))").matches   # the error's transfer function
    assert not pf.check_open_loop("R(s)/Y(s) = C(s) G(s)").matches               # the wrong ratio


def test_loop_response_is_python_control_and_formula_response_agrees() -> None:
    Cn, Gn = control.tf([2.0, 3.0], [1.0]), control.tf([1.0], [1.0, 1.0, 4.0])
    pts = [1j, 2.5j, 0.3 + 1j]
    for p, v in zip(pts, pf.loop_response(Cn, Gn, pts, loop="open")):
        assert v == pytest.approx((2 * p + 3) / (p * p + p + 4), rel=1e-12)
    for p, v in zip(pts, pf.loop_response(Cn, Gn, pts, loop="closed")):
        assert v == pytest.approx((2 * p + 3) / (p * p + p + 4 + 2 * p + 3), rel=1e-12)
    closed = pf.loop_response(Cn, Gn, pts)
    assert pf.formula_response(EQ2, Cn, Gn, pts) == pytest.approx(closed, rel=1e-12)
    wrong = pf.formula_response("Y(s)/R(s) = C(s) G(s) / (1 - C(s) G(s))", Cn, Gn, pts)
    assert not np.allclose(wrong, closed, rtol=1e-3)
    with pytest.raises(ValueError, match="loop"):
        pf.loop_response(Cn, Gn, pts, loop="half")
    with pytest.raises(ValueError, match="plant"):
        pf.loop_response(Cn, "G", pts)
    with pytest.raises(ValueError, match="points"):
        pf.loop_response(Cn, Gn, [])


# ------------------------------------------------------------------ Eqs. (3) and (4)
def test_pid_forms() -> None:
    assert sp.expand(pf.pid_single_fraction() * s - (Kd * s**2 + Kp * s + Ki)) == 0
    assert pf.check_pid_transfer_function(EQ3).matches
    for wrong in ["G_c(s) = K_p + K_i/s + K_d s = (K_p s + K_i + K_d s^2)/s^2",
                  "G_c(s) = K_p + K_i s + K_d/s = (K_p s + K_i + K_d s^2)/s",
                  "G_c(s) = K_p + K_i/s + K_d s = (K_p + K_i s + K_d s^2)/s"]:
        assert not pf.check_pid_transfer_function(wrong).matches, wrong


def test_pid_class_is_the_printed_fraction() -> None:
    """coursekit's PID (the thesis's gains) has the coefficients of Eq. (3)'s fraction."""
    gains = (9.7289, 0.9549, 1.7924)
    num, den = control.tfdata(PID(*gains).transfer_function())
    assert list(num[0][0]) == pytest.approx([gains[2], gains[0], gains[1]], rel=1e-15)
    assert list(den[0][0]) == pytest.approx([1.0, 0.0], abs=0.0)


def test_laplace_by_rule() -> None:
    t, tau = sp.symbols("t tau")
    e, E = sp.Function("e"), sp.Function("E")
    expr = 2 * e(t) + 3 * sp.Integral(e(tau), (tau, 0, t)) + 5 * sp.Derivative(e(t), t)
    assert sp.simplify(pf.laplace_by_rule(expr) - (2 + 3 / s + 5 * s) * E(s)) == 0
    with pytest.raises(ValueError, match="expr"):
        pf.laplace_by_rule(sp.Derivative(e(t), t, 2))
    with pytest.raises(ValueError, match="expr"):
        pf.laplace_by_rule(sp.Integral(e(tau), (tau, 1, t)))
    with pytest.raises(ValueError, match="expr"):
        pf.laplace_by_rule(t * e(t))


def test_pid_time_domain() -> None:
    check = pf.check_pid_time_domain(EQ4)
    assert check.matches and "laplace_transform" in check.detail
    assert not pf.check_pid_time_domain("u(t) = K_p e(t) + K_d ∫ e(t) dt + K_i d/dt e(t)").matches
    assert not pf.check_pid_time_domain("u(t) = K_p e(t) + K_i e(t) + K_d d/dt e(t)").matches
    assert not pf.check_pid_time_domain("y(t) = K_p e(t) + K_i ∫ e(t) dt + K_d d/dt e(t)").matches


# ------------------------------------------------------------------ Eq. (70)
def test_pd_form() -> None:
    assert sp.expand(pf.pd_factored()) == Kp + Kd * s
    assert pf.check_pd_form(EQ70).matches
    assert not pf.check_pd_form("G_PD(s) = K_PD (s - z_c)").matches
    assert not pf.check_pd_form("G_PD(s) = K_PD s + z_c").matches


def test_pd_form_from_gains_and_tf() -> None:
    assert pf.pd_form_from_gains(9.5, 2.0) == pytest.approx((2.0, 4.75), rel=1e-15)
    k, z = pf.pd_form_from_tf(control.tf([2.0, 9.5], [1.0]))
    assert (k, z) == pytest.approx((2.0, 4.75), rel=1e-15)
    assert pf.pd_form_from_tf(control.tf([4.0, 19.0], [2.0])) == pytest.approx((2.0, 4.75), rel=1e-15)
    with pytest.raises(ValueError, match="kd"):
        pf.pd_form_from_gains(1.0, 0.0)
    with pytest.raises(ValueError, match="controller"):
        pf.pd_form_from_tf(control.tf([1.0, 2.0], [1.0, 0.0]))   # a PI, not a PD


# ------------------------------------------------------------------ the claims
@pytest.fixture(scope="module")
def results():
    return {c.id: c.evaluate() for c in pid_theory.claims()}


def test_ids_and_registration(results) -> None:
    assert list(results) == IDS
    assert MODULES[MODULES.index(pid_theory) + 1] is rootlocus_design
    ids = [c.id for c in all_claims()]
    assert len(ids) == len(set(ids))
    for cid, r in results.items():
        n = re.match(r"twip\.eq(\d+)\.", cid).group(1)
        assert r.claim.where == f"Eq. ({n})" and r.claim.source == "cintra2021"


def test_every_claim_is_reproduced(results) -> None:
    assert {cid: r.computed_verdict for cid, r in results.items()} == dict.fromkeys(IDS, "reproduced")
    assert audit_table(prefix=("twip.eq1.", "twip.eq2.", "twip.eq3.", "twip.eq4.", "twip.eq70")).all_agree


def test_printed_formulas_are_the_thesis_text(results) -> None:
    assert results["twip.eq1.open_loop"].claim.published == EQ1
    assert results["twip.eq2.closed_loop"].claim.published == EQ2
    assert results["twip.eq3.pid_tf"].claim.published == EQ3
    assert results["twip.eq4.pid_time"].claim.published == EQ4
    assert results["twip.eq70.pd_form"].claim.published == EQ70


def test_thesis_loop_values_by_hand(results) -> None:
    """C G and C G/(1 + C G) at s = j w from the thesis's gains and the plant's coefficients."""
    nums, dens = control.tfdata(ROBOT.transfer_function("published"))
    b, a0 = float(nums[0][0][-2]), float(dens[0][0][-1])     # G = b s / (s^2 + a0)
    kp, ki, kd = 9.7289, 0.9549, 1.7924
    for p, open_, closed in zip(pid_theory.TEST_POINTS, results["twip.eq1.thesis_loop"].recomputed,
                                results["twip.eq2.thesis_loop"].recomputed):
        L = (kp + ki / p + kd * p) * b * p / (p * p + a0)
        assert open_ == pytest.approx(L, rel=1e-12)
        assert closed == pytest.approx(L / (1 + L), rel=1e-12)


def test_thesis_pd_values(results) -> None:
    k_pd, zc = results["twip.eq70.thesis_pd"].recomputed
    assert k_pd == pytest.approx(1.78464, abs=1e-5)
    assert zc == pytest.approx(5.32774, abs=1e-5)


@pytest.mark.parametrize("cid, wrong", [
    ("twip.eq1.open_loop", "Y(s)/R(s) = C(s) + G(s)"),
    ("twip.eq1.thesis_loop", "Y(s)/R(s) = C(s) G(s) / (1 + C(s) G(s))"),
    ("twip.eq2.closed_loop", "Y(s)/R(s) = C(s) G(s) / (1 - C(s) G(s))"),
    ("twip.eq2.thesis_loop", "Y(s)/R(s) = C(s) G(s) / (1 - C(s) G(s))"),
    ("twip.eq3.pid_tf", "G_c(s) = K_p + K_i/s + K_d s = (K_p s + K_i + K_d s^2)/s^2"),
    ("twip.eq4.pid_time", "u(t) = K_p e(t) + K_d ∫ e(t) dt + K_i d/dt e(t)"),
    ("twip.eq70.pd_form", "G_PD(s) = K_PD (s - z_c)"),
    ("twip.eq70.thesis_pd", [1.7846, 5.4279]),
])
def test_a_wrong_formula_differs(results, cid: str, wrong) -> None:
    claim = dataclasses.replace(results[cid].claim, published=wrong)
    assert claim.evaluate().computed_verdict == "differs"
