"""coursekit.design.rootlocus: angle and magnitude conditions, zero placement, PD/PI/PID.

Every function is checked twice: against a hand computation (atan2 of the
geometry, the expanded polynomials) and against python-control (the phase of
the evaluated transfer function, ``control.root_locus_map``, ``control.feedback``),
for both signs of the root-locus gain.
"""

from __future__ import annotations

import math

import control
import numpy as np
import pytest

from coursekit.design import rootlocus as rl
from coursekit.design import specs

# cintra2021's plant at full precision (Eq. (64)): G = B s / (s^2 - A)
B = -0.8400639772525326
A = 91.42477341
P0 = math.sqrt(A)
G = control.tf([B, 0.0], [1.0, 0.0, -A])
PD_POINT = specs.design_pole(10, 0.5)  # -8 + j10.915


def deg(z: complex) -> float:
    return math.degrees(math.atan2(z.imag, z.real))


def nearest_pole_distance(L, k, point) -> float:
    loci = np.asarray(control.root_locus_map(L, [k]).loci[0])
    return float(np.min(np.abs(loci - point)))


# ------------------------------------------------------------------ angles by hand
def test_angle_contributions_thesis_by_hand():
    c = rl.angle_contributions(G, PD_POINT)
    s = PD_POINT
    assert c.zeros == (0j,)
    assert c.zero_angles[0] == pytest.approx(deg(s - 0), abs=1e-10)          # 126.24
    assert [p.real for p in c.poles] == pytest.approx([P0, -P0], rel=1e-12)  # decreasing real part
    assert c.pole_angles[0] == pytest.approx(deg(s - P0), abs=1e-10)         # 148.14
    assert c.pole_angles[1] == pytest.approx(deg(s + P0), abs=1e-10)         # 81.858
    assert (c.zero_angles[0], *c.pole_angles) == pytest.approx((126.24, 148.14, 81.858), abs=5e-3)
    assert c.net == pytest.approx(c.zero_sum - c.pole_sum)
    assert c.gain == pytest.approx(B)
    assert [r[0] for r in c.rows()] == ["zero", "pole", "pole"]


def test_angle_deficiency_thesis_both_rules():
    hand = deg(PD_POINT - P0) + deg(PD_POINT + P0) - deg(PD_POINT)       # Eq. (72)
    assert rl.angle_deficiency(G, PD_POINT, gain_sign=-1) == pytest.approx(hand, abs=1e-10)
    assert rl.angle_deficiency(G, PD_POINT, -1) == pytest.approx(103.757, abs=1e-3)
    assert rl.angle_deficiency(G, PD_POINT, 1) == pytest.approx(hand - 180.0, abs=1e-10)


def test_angle_deficiency_signature():
    import inspect

    sig = inspect.signature(rl.angle_deficiency)
    assert list(sig.parameters) == ["sys", "point", "gain_sign"]
    assert sig.parameters["gain_sign"].default == 1
    assert sig.parameters["point"].annotation in (complex, "complex")
    assert sig.return_annotation in (float, "float")


def test_rule_sign():
    assert rl.rule_sign(G) == -1                             # the thesis: positive-feedback rules
    assert rl.rule_sign(-1 * G) == 1
    assert rl.rule_sign(G, feedback=1) == 1
    assert rl.rule_sign(G, controller_gain=-2.0) == 1
    assert rl.rule_sign(control.tf([1], [1, 2, 0])) == 1
    with pytest.raises(ValueError, match="controller_gain"):
        rl.rule_sign(G, controller_gain=0.0)
    with pytest.raises(ValueError, match="feedback"):
        rl.rule_sign(G, feedback=0)


@pytest.mark.parametrize("a, expected", [(180, 180), (-180, 180), (540, 180), (190, -170),
                                         (-190, 170), (360, 0), (0, 0), (103.5, 103.5)])
def test_wrap_angle(a, expected):
    assert rl.wrap_angle(a) == pytest.approx(expected)
    assert math.isnan(rl.wrap_angle(math.nan))


# ------------------------------------------------------------------ zero placement
def test_zero_for_angle_eq74_by_hand():
    theta = rl.angle_deficiency(G, PD_POINT, -1)
    zc = rl.zero_for_angle(PD_POINT, theta)
    sigma, wd = -PD_POINT.real, PD_POINT.imag
    assert zc == pytest.approx(wd / math.tan(math.radians(theta)) + sigma, rel=1e-12)  # Eq. (74)
    assert zc == pytest.approx(5.3277, abs=5e-5)
    assert deg(PD_POINT + zc) == pytest.approx(theta, abs=1e-10)  # the zero at -zc contributes theta


@pytest.mark.parametrize("point", [complex(-2, 3), complex(1, 0.5), complex(-4, -2)])
@pytest.mark.parametrize("angle", [10.0, 60.0, 90.0, 135.0, 170.0])
def test_zero_and_pole_for_angle_round_trip(point, angle):
    a = angle if point.imag > 0 else -angle
    z = rl.zero_for_angle(point, a)
    assert rl.angle_contributions(rl.pd(z, 1.0), point).zero_angles[0] == pytest.approx(a, abs=1e-9)
    p = rl.pole_for_angle(point, -a)
    c = rl.angle_contributions(control.tf([1.0], [1.0, p]), point)
    assert -c.pole_angles[0] == pytest.approx(-a, abs=1e-9)


def test_zero_for_angle_at_ninety_degrees_is_below_the_point():
    assert rl.zero_for_angle(complex(-3, 2), 90.0) == pytest.approx(3.0, abs=1e-12)


def test_zero_for_angle_wraps_its_angle():
    assert rl.zero_for_angle(PD_POINT, 103.0 + 360.0) == pytest.approx(rl.zero_for_angle(PD_POINT, 103.0))


@pytest.mark.parametrize("angle", [0.0, 180.0, -180.0, 360.0, -30.0, -179.0])
def test_zero_for_angle_impossible_angles(angle):
    with pytest.raises(ValueError, match="angle_deg"):
        rl.zero_for_angle(PD_POINT, angle)


@pytest.mark.parametrize("angle", [0.0, 180.0, 30.0])
def test_pole_for_angle_impossible_angles(angle):
    with pytest.raises(ValueError, match="angle_deg"):
        rl.pole_for_angle(PD_POINT, angle)


def test_zero_for_angle_bad_inputs():
    with pytest.raises(ValueError, match="angle_deg"):
        rl.zero_for_angle(PD_POINT, math.nan)
    with pytest.raises(ValueError, match="point"):
        rl.zero_for_angle(complex(math.nan, 1.0), 45.0)
    with pytest.raises(ValueError, match="point"):
        rl.zero_for_angle(-3.0, 45.0)          # a real test point
    with pytest.raises(ValueError, match="point"):
        rl.zero_for_angle(complex(math.inf, 1.0), 45.0)


# ------------------------------------------------------------------ magnitude condition and python-control
def test_pd_design_thesis_against_python_control():
    zc = rl.zero_for_angle(PD_POINT, rl.angle_deficiency(G, PD_POINT, -1))
    L = G * rl.pd(zc, 1.0)
    # angle condition on the evaluated transfer function (numpy.angle)
    val = complex(L(PD_POINT))
    assert abs(np.angle(val / B)) < 1e-9                 # pole-zero part: 0 deg (positive-feedback rules)
    assert abs(abs(np.angle(val)) - math.pi) < 1e-9      # full phase, k0 < 0 included: 180 deg
    assert rl.on_locus(L, PD_POINT, -1)
    assert not rl.on_locus(L, PD_POINT, 1)
    # magnitude condition, Eq. (76)-(77)
    K = rl.gain_for_point(L, PD_POINT)
    assert K == pytest.approx(1 / abs(val), rel=1e-12)
    assert K == pytest.approx(1.7846, abs=5e-5)
    k = rl.locus_gain(L, PD_POINT)
    assert k == pytest.approx(K)                         # positive: negative feedback with K > 0
    assert nearest_pole_distance(L, k, PD_POINT) < 1e-6
    # the same on the monic pole-zero part, where the gain is negative (root_locus_map accepts it)
    P = L * (1.0 / B)
    assert rl.locus_gain(P, PD_POINT) == pytest.approx(B * K)
    assert nearest_pole_distance(P, B * K, PD_POINT) < 1e-6
    # and the closed loop built by closed_loop has its pole there
    assert min(abs(rl.closed_loop_poles(G, rl.pd(zc, K)) - PD_POINT)) < 1e-6


def test_positive_gain_design_negative_feedback_rules():
    """Nise-style: plant 1/(s (s + 2)), design point -4 + j4, gain_sign = +1."""
    plant = control.tf([1.0], [1.0, 2.0, 0.0])
    point = complex(-4.0, 4.0)
    assert rl.rule_sign(plant) == 1
    theta = rl.angle_deficiency(plant, point, 1)
    hand = 180.0 - (0.0 - deg(point) - deg(point + 2.0))
    assert theta == pytest.approx(rl.wrap_angle(hand), abs=1e-10)
    assert theta > 0
    z = rl.zero_for_angle(point, theta)
    L = plant * rl.pd(z, 1.0)
    assert abs(abs(np.angle(complex(L(point)))) - math.pi) < 1e-9
    k = rl.locus_gain(L, point)
    assert k > 0
    assert nearest_pole_distance(L, k, point) < 1e-6


def test_positive_plant_positive_feedback_rules_negative_gain():
    plant = control.tf([2.0], [1.0, 1.0, 0.0])
    point = complex(-1.0, 2.0)
    theta = rl.angle_deficiency(plant, point, -1)
    assert theta == pytest.approx(rl.wrap_angle(0.0 - (-deg(point) - deg(point + 1.0))), abs=1e-10)
    z = rl.zero_for_angle(point, theta) if theta > 0 else None
    L = plant * (rl.pd(z, 1.0) if z is not None else control.tf([1.0], [1.0, rl.pole_for_angle(point, theta)]))
    assert abs(np.angle(complex(L(point)))) < 1e-9       # phase 0
    k = rl.locus_gain(L, point)
    assert k < 0
    assert nearest_pole_distance(L, k, point) < 1e-6
    assert rl.gain_for_point(L, point) == pytest.approx(-k)


def test_negative_deficiency_is_met_by_a_pole():
    plant = control.tf([1.0, 1.0], [1.0, 0.0])            # (s + 1)/s: needs phase lag at -3 + j1
    point = complex(-3.0, 1.0)
    theta = rl.angle_deficiency(plant, point, 1)
    assert theta < 0
    with pytest.raises(ValueError, match="angle_deg"):
        rl.zero_for_angle(point, theta)
    p = rl.pole_for_angle(point, theta)
    L = plant * control.tf([1.0], [1.0, p])
    assert rl.on_locus(L, point, 1)
    assert nearest_pole_distance(L, rl.locus_gain(L, point), point) < 1e-6


def test_locus_gain_off_the_locus_raises():
    with pytest.raises(ValueError, match="not on the root locus"):
        rl.locus_gain(G, PD_POINT)


# ------------------------------------------------------------------ compensators
def test_pd_pi_pid_transfer_functions():
    s0 = complex(0.3, 1.7)
    assert complex(rl.pd(5.0, 2.0)(s0)) == pytest.approx(2.0 * (s0 + 5.0))
    assert complex(rl.pi(0.1, 3.0)(s0)) == pytest.approx(3.0 * (s0 + 0.1) / s0)
    C = rl.pid_from_zeros(5.3277, 0.1, 1.7924)
    assert complex(C(s0)) == pytest.approx(1.7924 * (s0 + 5.3277) * (s0 + 0.1) / s0)
    assert np.asarray(C.den[0][0]).tolist() == [1.0, 0.0]
    kp, ki, kd = rl.pid_gains(5.3277, 0.1, 1.7924)
    assert (kp, ki, kd) == pytest.approx((1.7924 * 5.4277, 1.7924 * 0.53277, 1.7924))
    assert complex(rl.pid(kp, ki, kd)(s0)) == pytest.approx(kp + ki / s0 + kd * s0)
    # cascade PI * PD equals the PID with the product of the gains
    assert complex((rl.pi(0.1, 2.0) * rl.pd(5.0, 3.0))(s0)) == pytest.approx(
        complex(rl.pid_from_zeros(5.0, 0.1, 6.0)(s0)))


@pytest.mark.parametrize("call, name", [
    (lambda: rl.pd(math.nan, 1.0), "zero"), (lambda: rl.pd(1.0, math.inf), "gain"),
    (lambda: rl.pi(True, 1.0), "zero"), (lambda: rl.pid_gains(1.0, math.nan, 1.0), "pi_zero"),
    (lambda: rl.pid_from_zeros("5", 0.1, 1.0), "pd_zero"), (lambda: rl.pid(1.0, 1.0, math.nan), "kd"),
])
def test_compensator_validation(call, name):
    with pytest.raises(ValueError, match=name):
        call()


# ------------------------------------------------------------------ closed loop
def test_closed_loop_eq89_by_hand_and_against_feedback():
    kp, ki, kd = 9.7289, 0.9549, 1.7924
    T = rl.closed_loop(G, rl.pid(kp, ki, kd))
    lead = 1 + B * kd                                   # negative: 1 - 0.8401 Kd < 0
    num = np.asarray(T.num[0][0])
    den = np.asarray(T.den[0][0])
    assert den.tolist() == pytest.approx([1.0, B * kp / lead, (-A + B * ki) / lead], rel=1e-12)
    assert num.tolist() == pytest.approx([B * kd / lead, B * kp / lead, B * ki / lead], rel=1e-12)
    ref = control.feedback(rl.pid(kp, ki, kd) * G, 1)   # keeps the cancelled s
    ref_poles = [p for p in control.poles(ref) if abs(p) > 1e-9]
    assert sorted(ref_poles, key=lambda c: c.imag) == pytest.approx(
        sorted(control.poles(T), key=lambda c: c.imag), abs=1e-9)
    s0 = complex(0.5, 2.0)
    assert complex(T(s0)) == pytest.approx(complex(ref(s0)), rel=1e-10)


def test_closed_loop_positive_feedback_sign():
    C = rl.pd(1.0, 2.0)
    T = rl.closed_loop(G, C, sign=1)
    s0 = complex(-1.0, 3.0)
    L = complex((C * G)(s0))
    assert complex(T(s0)) == pytest.approx(L / (1 - L), rel=1e-12)


def test_closed_loop_ill_posed():
    plant = control.tf([-1.0, 0.0], [1.0, 0.0, -1.0])
    with pytest.raises(ValueError, match="ill-posed"):
        rl.closed_loop(plant, rl.pid(0.0, 0.0, 1.0))


def test_closed_loop_bad_inputs():
    mimo = control.tf([[[1.0], [1.0]]], [[[1.0, 1.0], [1.0, 2.0]]])
    with pytest.raises(ValueError, match="plant"):
        rl.closed_loop(mimo, rl.pd(1.0, 1.0))
    with pytest.raises(ValueError, match="controller"):
        rl.closed_loop(G, mimo)
    with pytest.raises(ValueError, match="sign"):
        rl.closed_loop(G, rl.pd(1.0, 1.0), sign=0)


# ------------------------------------------------------------------ edge cases
def test_zero_exactly_on_a_plant_pole():
    """A compensator zero on the unstable pole: both stay listed; their angles cancel."""
    c0 = rl.angle_contributions(G, PD_POINT)
    L = G * rl.pd(-P0, 1.0)                              # zero at s = +P0
    c = rl.angle_contributions(L, PD_POINT)
    assert len(c.zeros) == 2 and len(c.poles) == 2
    assert c.net == pytest.approx(c0.net + deg(PD_POINT - P0), abs=1e-9)   # the added zero's angle
    assert c.zero_angles[0] == pytest.approx(c.pole_angles[0], abs=1e-9)    # equals its pole's
    assert rl.angle_deficiency(L, PD_POINT, -1) == pytest.approx(
        rl.angle_deficiency(control.tf([B, 0.0], [1.0, P0]), PD_POINT, -1), abs=1e-9)


def test_point_on_a_cancelled_pair():
    L = G * rl.pd(-P0, 1.0)
    on = complex(P0, 0.0)
    assert math.isnan(rl.gain_for_point(L, on))
    with pytest.raises(ValueError, match="cancelled"):
        rl.locus_gain(L, on)
    assert math.isnan(rl.angle_deficiency_or_nan(L, on))


def test_zero_at_the_origin():
    c = rl.angle_contributions(G, complex(-1.0, 1.0))
    assert c.zero_angles == pytest.approx((135.0,))
    with pytest.raises(ValueError, match="zero"):
        rl.angle_contributions(G, 0j)
    nan = rl.angle_contributions(G, 0j, on_coincident="nan")
    assert math.isnan(nan.zero_angles[0]) and math.isnan(nan.net)
    assert not math.isnan(nan.pole_angles[0])
    assert math.isnan(rl.angle_deficiency_or_nan(G, 0j, -1))
    assert rl.gain_for_point(G, 0j) == math.inf
    with pytest.raises(ValueError, match="zero"):
        rl.locus_gain(G, 0j)


def test_test_point_on_a_pole():
    with pytest.raises(ValueError, match="pole"):
        rl.angle_deficiency(G, complex(P0, 0.0), 1)
    with pytest.raises(ValueError, match="pole"):
        rl.angle_contributions(G, complex(P0 * (1 + 1e-12), 0.0))   # within the coincidence tolerance
    assert math.isnan(rl.angle_deficiency_or_nan(G, complex(P0, 0.0)))
    assert rl.gain_for_point(G, complex(-P0, 0.0)) == 0.0
    assert rl.locus_gain(G, complex(-P0, 0.0)) == 0.0
    assert rl.on_locus(G, complex(-P0, 0.0))


def test_state_space_is_accepted():
    ss = control.tf2ss(control.tf([1.0, 3.0], [1.0, 2.0, 5.0]))
    tf = control.tf([1.0, 3.0], [1.0, 2.0, 5.0])
    assert rl.angle_deficiency(ss, complex(-1, 4)) == pytest.approx(rl.angle_deficiency(tf, complex(-1, 4)))


@pytest.mark.parametrize("point", [complex(math.nan, 1.0), math.nan, complex(1.0, math.inf), "1+2j", None, True])
def test_bad_point(point):
    with pytest.raises(ValueError, match="point"):
        rl.angle_deficiency(G, point)
    assert math.isnan(rl.angle_deficiency_or_nan(G, point))


@pytest.mark.parametrize("gs", [0, 2, -2, 0.5, math.nan, True, "1", None])
def test_bad_gain_sign(gs):
    with pytest.raises(ValueError, match="gain_sign"):
        rl.angle_deficiency(G, PD_POINT, gs)
    assert math.isnan(rl.angle_deficiency_or_nan(G, PD_POINT, gs))


@pytest.mark.parametrize("sys", [
    control.tf([[[1.0], [1.0]]], [[[1.0, 1.0], [1.0, 2.0]]]),           # 2 outputs
    control.ss(np.eye(2), np.eye(2), np.eye(2), np.zeros((2, 2))),      # 2 x 2 state space
    "G", None, 3.0, control.tf([0.0], [1.0]),
])
def test_non_siso_or_non_system(sys):
    with pytest.raises(ValueError, match="sys"):
        rl.angle_contributions(sys, PD_POINT)
    with pytest.raises(ValueError, match="sys"):
        rl.gain_for_point(sys, PD_POINT)
    assert math.isnan(rl.angle_deficiency_or_nan(sys, PD_POINT))


def test_on_coincident_option_validated():
    with pytest.raises(ValueError, match="on_coincident"):
        rl.angle_contributions(G, PD_POINT, on_coincident="ignore")  # type: ignore[arg-type]


def test_gain_for_point_without_zeros():
    plant = control.tf([4.0], [1.0, 2.0, 0.0])
    s = complex(-1.0, 2.0)
    assert rl.gain_for_point(plant, s) == pytest.approx(abs(s) * abs(s + 2) / 4.0)
    assert rl.locus_gain(plant, s) == pytest.approx(abs(s) * abs(s + 2) / 4.0)  # -1 + j2 is on the locus
