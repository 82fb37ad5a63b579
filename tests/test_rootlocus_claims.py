"""The audit claims of the root-locus PID design (claimsets.rootlocus_design and rootlocus_results).

The key numbers are recomputed here a third way: the plant from Table 3's
literals and the hand formulas, the design with math.atan2 and polynomial
arithmetic, step responses with scipy.signal (not python-control, not
coursekit.design). Claims are evaluated once per module.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from scipy import signal

from coursekit.claimsets import MODULES, rootlocus_design, rootlocus_results

TABLE3 = dict(g=9.807, m_p=0.850, R=0.040, m_r=0.116, H=0.160, L=0.075, l=0.045)
CAUSES = {"arithmetic", "typo", "sign", "model", "method", "inconsistent-data"}
WHERE = re.compile(r"^(Eq\. \(\d+\)|Section \d+(\.\d+)*|Apêndice [IVXL]+)$")
EXPECTED_DIFFERS = {
    "twip.eq67.formula", "twip.eq79", "twip.eq80", "twip.eq81", "twip.eq85",
    "twip.s53.settling", "twip.s53.overshoot", "twip.s53.steady_state_error", "twip.s532.pd_step",
    "twip.apendice7", "twip.apendice4.k",
    "twip.eq89.corrected", "twip.eq89.stable.corrected", "twip.s53.overshoot.corrected",
    "twip.s53.settling.corrected", "twip.s53.steady_state_error.corrected",
}


def plant(version: str) -> tuple[float, float]:
    """(b, a) of G = b s / (s^2 - a) from Table 3 by hand."""
    p = TABLE3
    published = version == "published"
    J_p = p["m_p"] * ((p["L"] + p["H"]) ** 2 if published else p["L"] ** 2 + p["H"] ** 2) / 12
    J_r = p["m_r"] * p["R"] ** 2 / 2
    A_, B_ = J_p + p["m_p"] * p["l"] ** 2, p["m_p"] * p["g"] * p["l"]
    C_, E_ = p["m_p"] * p["l"], p["m_p"] * p["l"] * p["R"]
    D_ = p["m_p"] * p["R"] + 2 * p["m_r"] * p["R"] + 2 * J_r / p["R"]
    lead = A_ - E_ if published else A_ + E_ + (C_ + D_) * p["R"]
    return -(C_ + D_) * p["R"] / lead, B_ / lead


class Hand:
    """Section 5.3 by hand, at full precision."""

    b, a = plant("published")
    zeta = -math.log(0.1) / math.sqrt(math.pi**2 + math.log(0.1) ** 2)
    wn = 4 / (0.5 * zeta)
    pd = complex(-zeta * wn, wn * math.sqrt(1 - zeta**2))
    p0 = math.sqrt(a)
    ang = staticmethod(lambda z: math.degrees(math.atan2(z.imag, z.real)))
    a_rhp = ang(pd - p0)
    a_lhp = ang(pd + p0)
    a_zero = ang(pd)
    theta = a_rhp + a_lhp - a_zero
    zc = pd.imag / math.tan(math.radians(theta)) - pd.real
    G = staticmethod(lambda s, b=b, a=a: b * s / (s * s - a))
    k_pd = abs(1 / ((pd + zc) * G(pd)))
    k = abs(1 / ((pd + zc) * ((pd + 0.1) / pd) * G(pd)))
    kp, ki, kd = k * (zc + 0.1), k * zc * 0.1, k


def closed_loop(b: float, a: float, kp: float, ki: float, kd: float) -> tuple[np.ndarray, np.ndarray]:
    """T = C G / (1 + C G) with C = (kd s^2 + kp s + ki)/s, G = b s/(s^2 - a); the s cancels."""
    num = b * np.array([kd, kp, ki])
    den = np.array([1.0, 0.0, -a]) + num
    return num / den[0], den / den[0]


@pytest.fixture(scope="module")
def claims():
    return rootlocus_design.claims() + rootlocus_results.claims()


@pytest.fixture(scope="module")
def results(claims):
    return {c.id: c.evaluate() for c in claims}


def test_registered():
    i = MODULES.index(rootlocus_design)
    assert MODULES[i + 1] is rootlocus_results


def test_split_by_topic():
    """Eqs. (66)-(89) in rootlocus_design; requirements, scripts and the corrected plant after them."""
    design_ids = [c.id for c in rootlocus_design.claims()]
    assert design_ids[0] == "twip.eq66" and design_ids[-1] == "twip.eq89.stable"
    assert all(re.match(r"twip\.eq(6[6-9]|7\d|8\d)\b", i) for i in design_ids)
    assert [c.id for c in rootlocus_results.claims()][0] == "twip.s53.settling"


def test_every_computed_verdict_agrees(results):
    bad = {i: (r.computed_verdict, r.claim.verdict, r.error) for i, r in results.items() if not r.agrees}
    assert not bad


def test_ids_sources_where(claims):
    ids = [c.id for c in claims]
    assert len(ids) == len(set(ids))
    for c in claims:
        assert c.id.startswith("twip."), c.id
        assert c.source == "cintra2021"
        assert WHERE.match(c.where), (c.id, c.where)
        m = re.match(r"twip\.eq(\d+)", c.id)
        if m:
            assert c.where == f"Eq. ({m.group(1)})"


def test_differs_set_and_causes(claims):
    differs = {c.id for c in claims if c.verdict == "differs"}
    assert differs == EXPECTED_DIFFERS
    for c in claims:
        if c.verdict == "differs":
            assert c.cause in CAUSES and len(c.note) > 30
        if c.id.endswith(".corrected"):
            assert c.verdict == "differs" and c.cause == "model"


def test_every_section_53_equation_has_a_claim(claims):
    numbers = {int(m.group(1)) for c in claims if (m := re.match(r"twip\.eq(\d+)", c.id))}
    assert numbers == set(range(66, 90)) - {70}   # Eq. (70) is the PD form, no number


def test_everything_is_checkable(claims):
    assert all(c.verdict != "not-checkable" and c.recompute is not None for c in claims)


def test_ids_do_not_collide_with_other_chapters(claims):
    mine = {c.id for c in claims}
    for module in MODULES:
        if module not in (rootlocus_design, rootlocus_results):
            assert not mine & {c.id for c in module.claims()}, module.__name__


# ------------------------------------------------------------------ key numbers, by hand
def test_plant_by_hand_matches_eq64():
    assert Hand.b == pytest.approx(-0.8401, abs=5e-5)
    assert Hand.a == pytest.approx(91.4209, rel=1e-4)


@pytest.mark.parametrize("cid, value", [
    ("twip.eq67", Hand.zeta), ("twip.eq68", Hand.wn), ("twip.eq69", Hand.pd),
    ("twip.eq72.pole_rhp", Hand.a_rhp), ("twip.eq72.pole_lhp", Hand.a_lhp),
    ("twip.eq72.zero", Hand.a_zero), ("twip.eq72", Hand.theta), ("twip.eq74", Hand.zc),
    ("twip.eq77", Hand.k_pd), ("twip.eq82", Hand.k), ("twip.eq84", Hand.k),
    ("twip.eq86", Hand.kp), ("twip.eq87", Hand.ki), ("twip.eq88", Hand.kd),
])
def test_recomputed_values_match_hand(results, cid, value):
    assert complex(results[cid].recomputed) == pytest.approx(complex(value), abs=1e-6)


def test_printed_digits_come_from_the_full_precision_chain():
    assert round(Hand.zc, 4) == 5.3277
    assert round(Hand.k_pd, 4) == 1.7846
    assert round(Hand.k, 4) == 1.7924
    assert round(Hand.kp, 4) == 9.7289
    assert round(Hand.ki, 4) == 0.9550              # printed 0.9549 = 1.7924 * 0.1 * 5.3277
    assert round(1.7924 * 0.1 * 5.3277, 4) == 0.9549
    assert round(148.14 + 81.858 - 126.24, 3) == 103.758
    assert round(Hand.theta, 3) == 103.757


def test_eq79_arithmetic_error():
    assert 0.8401 * 5.3277 == pytest.approx(4.4758, abs=1e-4)
    assert abs(4.5134 - 0.8401 * 5.3277) > 0.03


def test_eq80_angle_condition_puts_the_pi_zero_on_its_pole(results):
    # adding a pole at 0 costs arg(pd); the zero that repays it sits at 0
    assert results["twip.eq80"].recomputed == pytest.approx(0.0, abs=1e-12)
    lost = Hand.ang(Hand.pd + 0.1) - Hand.ang(Hand.pd)
    assert lost == pytest.approx(-0.343, abs=1e-3)       # the 0.34 deg of twip.eq81's note


def test_eq85_zero_is_a_typo():
    roots = sorted(abs(np.roots([1.7924, 9.7289, 0.9549])))
    assert roots == pytest.approx([0.1, 5.3277], abs=2e-4)


def test_eq89_closed_loop_by_hand(results):
    num, den = closed_loop(Hand.b, Hand.a, Hand.kp, Hand.ki, Hand.kd)
    assert num[0] == pytest.approx(2.9772, abs=5e-5)
    assert den.tolist() == pytest.approx([1.0, 16.16, 182.4], abs=0.05)
    assert results["twip.eq89"].recomputed == pytest.approx(num[0], rel=1e-9)
    assert results["twip.eq89.s1"].recomputed == pytest.approx(den[1], rel=1e-9)
    assert results["twip.eq89.s0"].recomputed == pytest.approx(den[2], rel=1e-9)
    poles = np.roots(den)
    assert poles.real == pytest.approx([-8.080, -8.080], abs=5e-4)
    assert abs(poles[0].imag) == pytest.approx(10.820, abs=5e-4)
    assert abs(poles[0]) == pytest.approx(13.50, abs=5e-3)
    assert -poles[0].real / abs(poles[0]) == pytest.approx(0.598, abs=5e-4)
    # stable only because the leading coefficient 1 + b Kd is negative
    assert 1 + Hand.b * 1.7924 < 0
    assert -Hand.b * 1.7924 == pytest.approx(1.506, abs=5e-4)


def test_eq89_step_response_with_scipy():
    num, den = closed_loop(Hand.b, Hand.a, *rootlocus_design.PRINTED_GAINS)
    t = np.linspace(0, 4, 4001)
    _, y = signal.step(signal.lti(num, den), T=t)
    assert num[0] / den[0] == pytest.approx(2.977, abs=5e-4)       # y(0+)
    assert y[0] == pytest.approx(2.977, abs=5e-4)
    dc = num[-1] / den[-1]
    assert dc == pytest.approx(0.0087, abs=5e-5)
    assert y[-1] == pytest.approx(dc, abs=1e-6)
    assert 1 - dc == pytest.approx(0.9913, abs=5e-5)                 # e_ss
    assert 100 * (y.max() - 1) == pytest.approx(197.7, abs=0.05)   # overshoot
    outside = np.flatnonzero(np.abs(y - 1) > 0.02)
    assert outside[-1] == t.size - 1                                 # never settles about 1
    own = np.flatnonzero(np.abs(y - y[-1]) > 0.02 * y[-1])
    assert t[own[-1]] == pytest.approx(1.19, abs=0.01)               # about its own final value
    # the dominant pair alone would overshoot by ~9.6 %
    z = 0.5983
    assert 100 * math.exp(-z * math.pi / math.sqrt(1 - z * z)) == pytest.approx(9.6, abs=0.05)
    # L(0) = 0.8401 Ki / 91.42
    assert -Hand.b * 0.9549 / Hand.a == pytest.approx(0.0088, abs=5e-5)


def test_any_derivative_filter_destabilises_eq89():
    b, a = Hand.b, Hand.a
    kp, ki, kd = rootlocus_design.PRINTED_GAINS
    for tau in np.logspace(-6, 0, 25):
        # (tau s + 1)(s^2 - a) + b [(kp tau + kd) s^2 + (kp + ki tau) s + ki]
        char = np.polymul([tau, 1.0], [1.0, 0.0, -a]) + np.concatenate(
            [[0.0], b * np.array([kp * tau + kd, kp + ki * tau, ki])])
        assert max(np.roots(char).real) > 0, tau
    char = np.polymul([1e-4, 1.0], [1.0, 0.0, -a]) + np.concatenate(
        [[0.0], b * np.array([kp * 1e-4 + kd, kp + ki * 1e-4, ki])])
    assert max(np.roots(char).real) == pytest.approx(5082, abs=1)
    assert (-b * kd - 1) / 1e-4 == pytest.approx(5082, rel=0.01)


def test_pd_loop_by_hand():
    b, a, zc, k = Hand.b, Hand.a, Hand.zc, Hand.k_pd
    num = b * k * np.array([1.0, zc, 0.0])
    den = np.array([1.0, 0.0, -a]) + num
    poles = np.roots(den)
    assert min(abs(poles - Hand.pd)) < 1e-9
    t = np.linspace(0, 2, 20001)
    _, y = signal.step(signal.lti(num / den[0], den / den[0]), T=t)
    assert y[0] == pytest.approx(3.003, abs=5e-4)
    assert y[-1] == pytest.approx(0.0, abs=1e-6)
    assert t[np.flatnonzero(np.abs(y) > 0.02)[-1]] == pytest.approx(0.61, abs=0.005)
    assert t[np.flatnonzero(np.abs(y) > 0.02 * y[0])[-1]] == pytest.approx(0.37, abs=0.005)


def test_corrected_plant_by_hand(results):
    b, a = plant("corrected")
    assert (b, a) == pytest.approx((-0.3869, 42.10), abs=5e-3)
    kp, ki, kd = rootlocus_design.PRINTED_GAINS
    assert -b * kd == pytest.approx(0.693, abs=5e-4)
    num, den = closed_loop(b, a, kp, ki, kd)
    poles = sorted(np.roots(den).real, reverse=True)
    assert poles == pytest.approx([19.41, -7.14], abs=0.01)
    got = sorted((complex(p).real for p in results["twip.eq89.corrected"].recomputed), reverse=True)
    assert got == pytest.approx(poles, abs=1e-6)
    assert num[0] / den[0] == pytest.approx(-2.26, abs=5e-3)
    t = np.linspace(0, 0.5, 501)
    _, y = signal.step(signal.lti(num, den), T=t)
    assert y[-1] == pytest.approx(-3.5e4, rel=0.02)
    assert max(y) < 0                       # diverges downwards: the overshoot metric alone reads 0
    # DC gain would be the same as on the published plant: b/a is the same on every version
    assert b / a == pytest.approx(Hand.b / Hand.a, rel=1e-9)
    assert -b / a == pytest.approx(0.00919, abs=5e-6)


def test_requirement_claims_use_the_loop(results):
    for cid in ("twip.s53.settling", "twip.s53.overshoot", "twip.s53.steady_state_error"):
        assert results[cid].recomputed is False
    chk = rootlocus_design.loop_check("published")
    assert chk.stable and chk.metrics is not None
    assert chk.metrics.overshoot_pct == pytest.approx(197.7, abs=0.05)
    assert chk.metrics.settling_time == math.inf
    assert chk.metrics.steady_state_error == pytest.approx(0.9913, abs=5e-5)
    assert chk.feedthrough == pytest.approx(2.977, abs=5e-4)
    assert not rootlocus_design.loop_check("corrected").stable


def test_apendice7_as_printed():
    pd, p0 = Hand.pd, Hand.p0

    def th(r, use_degrees):
        a = math.atan(pd.imag / abs(pd.real - r))
        a = math.degrees(a) if use_degrees else a
        return abs(a - 180) if pd.real < r else abs(a)

    for use_degrees, zc in ((False, 353.2), (True, 5.3277)):
        theta = th(p0, use_degrees) + th(-p0, use_degrees) - th(0.0, use_degrees)
        assert pd.imag / math.tan(math.radians(theta)) + abs(pd.real) == pytest.approx(zc, abs=0.05)
    assert th(p0, False) + th(-p0, False) - th(0.0, False) == pytest.approx(1.81, abs=0.005)


def test_eq68_notes():
    z, wn = Hand.zeta, Hand.wn
    assert 4 / (0.5 * 0.591) == pytest.approx(13.536, abs=5e-4)
    assert -math.log(0.02 * math.sqrt(1 - z * z)) / (z * 0.5) == pytest.approx(13.96, abs=5e-3)
    t = np.linspace(0, 2, 20001)
    _, y = signal.step(signal.lti([wn**2], [1, 2 * z * wn, wn**2]), T=t)
    assert t[np.flatnonzero(np.abs(y - 1) > 0.02)[-1]] == pytest.approx(0.438, abs=1e-3)


def test_teles_rltool_numbers_imply():
    """For the report: what 5.7 % and 2.98 s imply for a dominant pair (teles2019 Section 4.1)."""
    z = -math.log(0.057) / math.sqrt(math.pi**2 + math.log(0.057) ** 2)
    assert z == pytest.approx(0.674, abs=5e-4)
    assert 4 / (z * 2.98) == pytest.approx(1.99, abs=5e-3)


def test_numbers_quoted_in_the_notes():
    """Every derived number a note quotes, recomputed (so the prose cannot drift)."""
    b, a = Hand.b, Hand.a

    def g(s):
        return -0.8401 * s / (s * s - 91.4209)

    s = complex(-8, 10.915)
    assert 10.915 / math.tan(math.radians(103.758)) + 8 == pytest.approx(5.32750, abs=5e-6)   # eq74
    assert abs(1 / ((s + 5.3277) * g(s))) == pytest.approx(1.78455, abs=5e-6)                  # eq77
    assert abs(1 / ((s + 5.3277) * ((s + 0.1) / s) * g(s))) == pytest.approx(1.79234, abs=5e-6)  # eq82
    assert 4.5134 / 0.8401 == pytest.approx(5.3725, abs=5e-5)                                   # eq79
    assert b * Hand.zc == pytest.approx(-4.4756, abs=5e-5)
    assert Hand.k * Hand.k_pd == pytest.approx(3.199, abs=5e-4)                                 # eq84
    num, den = closed_loop(b, a, *rootlocus_design.PRINTED_GAINS)
    assert num[0] == pytest.approx(2.97734, abs=5e-6)                                          # eq89
    num, den = closed_loop(b, a, Hand.kp, Hand.ki, Hand.kd)
    assert num[0] == pytest.approx(2.97720, abs=5e-6)
    assert den[1] == pytest.approx(16.1595, abs=5e-5) and den[2] == pytest.approx(182.352, abs=5e-4)
    _, den_printed = closed_loop(b, a, *rootlocus_design.PRINTED_GAINS)
    assert den_printed[1] == pytest.approx(16.1606, abs=5e-5)
    assert den_printed[2] == pytest.approx(182.364, abs=5e-4)
    assert 2.9772 * 0.53277 / 182.4 == pytest.approx(0.0087, abs=5e-5)
    assert rootlocus_design.design().pi_deficiency == pytest.approx(0.343, abs=1e-3)            # eq81
