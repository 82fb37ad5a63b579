"""coursekit.models.lti (SymPy -> python-control) and coursekit.plants: the named plants and the interface.

Expected plant coefficients are computed here from Table 3's literals with the
hand formulas (compact constants of Eqs. (50)-(54)):

    published       G = -(C+D) R s / ((A - E) s^2 - B)
    sign-corrected  G = -(C+D) R s / ((A + E) s^2 - B)
    hardware-input  G = -(C+D) R s / ((A + E + (C+D) R) s^2 - B)
    corrected       as hardware-input, with J_p = m_p (L^2 + H^2) / 12
"""

from __future__ import annotations

import math

import control
import numpy as np
import pytest
import sympy as sp

from coursekit.models import lti
from coursekit.plants import PROPELLER, ROBOT, all_plants, get_plant
from coursekit.params import TwoWheeledPendulumParams

TABLE3 = dict(g=9.807, m_p=0.850, R=0.040, m_r=0.116, H=0.160, L=0.075, l=0.045)


def compact(p: dict, jp_formula: str) -> dict:
    m_p, R, m_r, H, L, l, g = (p[k] for k in ("m_p", "R", "m_r", "H", "L", "l", "g"))
    J_p = m_p * (L + H) ** 2 / 12 if jp_formula == "eq62" else m_p * (L**2 + H**2) / 12
    J_r = m_r * R**2 / 2
    return dict(A=J_p + m_p * l**2, B=m_p * g * l, C=m_p * l,
                D=m_p * R + 2 * m_r * R + 2 * J_r / R, E=m_p * l * R, R=R, J_p=J_p)


def hand_plant(p: dict, e_sign: int, reference: str, jp_formula: str) -> tuple[float, float, float]:
    """(gain b, constant c, leading coefficient) of G = b s / (s^2 + c), normalised."""
    k = compact(p, jp_formula)
    lead = k["A"] + e_sign * k["E"] + (k["C"] + k["D"]) * k["R"] * (reference == "chassis")
    return -(k["C"] + k["D"]) * k["R"] / lead, -k["B"] / lead, lead


VERSIONS = {
    "published": (-1, "ground", "eq62"),
    "sign-corrected": (+1, "ground", "eq62"),
    "hardware-input": (+1, "chassis", "eq62"),
    "corrected": (+1, "chassis", "rect"),
}
GUIDE = {  # the brief's rounded values, only to catch a wrong hand formula
    "published": (-0.84006, -91.4248),
    "sign-corrected": (-0.48119, -52.369),
    "hardware-input": (-0.32487, -35.356),
    "corrected": (-0.38685, -42.102),
}


def gain_and_constant(G: control.TransferFunction) -> tuple[float, float]:
    num = np.atleast_1d(np.asarray(G.num[0][0], dtype=float))
    den = np.atleast_1d(np.asarray(G.den[0][0], dtype=float))
    assert den.shape == (3,), den
    assert den[0] == pytest.approx(1.0, abs=1e-12)
    assert abs(den[1]) < 1e-12
    num = np.trim_zeros(num, "f")
    assert num.shape == (2,) and abs(num[1]) < 1e-15, num
    return float(num[0]), float(den[2])


# ---------------------------------------------------------------- coefficients / to_transfer_function
s = sp.Symbol("s")
a, b, c = sp.symbols("a b c")


def test_coefficients_monic():
    num, den = lti.coefficients((2 * s + 4) / (2 * s**2 + 6 * s + 8), s)
    np.testing.assert_allclose(num, [1.0, 2.0])
    np.testing.assert_allclose(den, [1.0, 3.0, 4.0])


def test_coefficients_not_monic():
    num, den = lti.coefficients((3 * s + 1) / (2 * s**2 + 5), s, monic=False)
    np.testing.assert_allclose(num, [3.0, 1.0])
    np.testing.assert_allclose(den, [2.0, 0.0, 5.0])
    num_m, den_m = lti.coefficients((3 * s + 1) / (2 * s**2 + 5), s)
    np.testing.assert_allclose(num_m, [1.5, 0.5])
    np.testing.assert_allclose(den_m, [1.0, 0.0, 2.5])


def test_coefficients_with_values_and_unnormalised_fraction():
    expr = a / (s + b) + 1 / (s + c)          # not a single fraction on input
    num, den = lti.coefficients(expr, s, {a: 2.0, b: 1.0, c: 3.0})
    # (2 (s + 3) + (s + 1)) / ((s + 1)(s + 3)) = (3 s + 7) / (s^2 + 4 s + 3)
    np.testing.assert_allclose(num, [3.0, 7.0])
    np.testing.assert_allclose(den, [1.0, 4.0, 3.0])


def test_to_transfer_function_matches_control():
    G = lti.to_transfer_function(a * s / (b * s**2 - c), s, {a: -3.0, b: 2.0, c: 8.0})
    ref = control.tf([-1.5, 0.0], [1.0, 0.0, -4.0])
    for z in (0.3j, 1.0 + 2.0j, 5.0):
        assert complex(G(z)) == pytest.approx(complex(ref(z)), rel=1e-12)
    np.testing.assert_allclose(sorted(control.poles(G).real), [-2.0, 2.0], atol=1e-12)


def test_missing_values_are_listed():
    with pytest.raises(ValueError) as info:
        lti.coefficients((a * s + b) / (s + c), s, {a: 1.0})
    msg = str(info.value)
    assert "'b'" in msg and "'c'" in msg and "'a'" not in msg


def test_missing_values_in_to_transfer_function():
    with pytest.raises(ValueError, match="'c'"):
        lti.to_transfer_function(1 / (s + c), s)


# ---------------------------------------------------------------- the named plants
def test_version_names():
    assert set(ROBOT.versions) == set(VERSIONS)


@pytest.mark.parametrize("version", list(VERSIONS))
def test_twip_plant_versions(version):
    gain, const, _ = hand_plant(TABLE3, *VERSIONS[version])
    assert (gain, const) == pytest.approx(GUIDE[version], rel=2e-4)
    got_gain, got_const = gain_and_constant(ROBOT.transfer_function(version))
    assert got_gain == pytest.approx(gain, rel=1e-9)
    assert got_const == pytest.approx(const, rel=1e-9)


@pytest.mark.parametrize("version", list(VERSIONS))
def test_poles_are_plus_minus_sqrt(version):
    _, const, _ = hand_plant(TABLE3, *VERSIONS[version])
    poles = np.sort(control.poles(ROBOT.transfer_function(version)).real)
    np.testing.assert_allclose(poles, [-math.sqrt(-const), math.sqrt(-const)], rtol=1e-9)
    assert np.all(np.abs(control.poles(ROBOT.transfer_function(version)).imag) < 1e-12)


def test_published_plant_unnormalised_coefficients_match_eq64():
    k = compact(TABLE3, "eq62")
    # Eq. (64): -0.003447 s / (0.004103 s^2 - 0.3751)
    assert -(k["C"] + k["D"]) * k["R"] == pytest.approx(-0.003447, rel=2e-4)
    assert k["A"] - k["E"] == pytest.approx(0.004103, rel=2e-4)
    assert -k["B"] == pytest.approx(-0.3751, rel=2e-4)


def test_version_none_needs_all_three_choices():
    with pytest.raises(ValueError, match="version=None"):
        ROBOT.transfer_function(None)
    with pytest.raises(ValueError):
        ROBOT.transfer_function(None, form="corrected", input_reference="chassis")
    G = ROBOT.transfer_function(None, form="corrected", input_reference="chassis",
                                 chassis_inertia="uniform-rectangle")
    gain, const, _ = hand_plant(TABLE3, +1, "chassis", "rect")
    assert gain_and_constant(G) == pytest.approx((gain, const), rel=1e-9)


def test_unknown_version():
    with pytest.raises(ValueError, match="version"):
        ROBOT.transfer_function("bogus")


def test_override_keyword():
    G = ROBOT.transfer_function("published", input_reference="chassis")
    # published Eq. (58) sign, chassis-relative input: lead A - E + (C + D) R
    gain, const, _ = hand_plant(TABLE3, -1, "chassis", "eq62")
    assert gain_and_constant(G) == pytest.approx((gain, const), rel=1e-9)
    G2 = ROBOT.transfer_function("published", chassis_inertia="uniform-rectangle")
    gain2, const2, _ = hand_plant(TABLE3, -1, "ground", "rect")
    assert gain_and_constant(G2) == pytest.approx((gain2, const2), rel=1e-9)
    G3 = ROBOT.transfer_function("corrected", form="published")
    gain3, const3, _ = hand_plant(TABLE3, -1, "chassis", "rect")
    assert gain_and_constant(G3) == pytest.approx((gain3, const3), rel=1e-9)


def test_params_with_other_mass():
    heavier = dict(TABLE3, m_p=1.3)
    G = ROBOT.transfer_function("sign-corrected", params=TwoWheeledPendulumParams(m_p=1.3))
    gain, const, _ = hand_plant(heavier, +1, "ground", "eq62")
    assert gain_and_constant(G) == pytest.approx((gain, const), rel=1e-9)
    base_gain, base_const, _ = hand_plant(TABLE3, +1, "ground", "eq62")
    assert abs(gain - base_gain) > 1e-2
    # -B / (A + E) = -g l / ((L+H)^2/12 + l^2 + l R): every term is proportional to m_p
    assert const == pytest.approx(base_const, rel=1e-12)
    # with the chassis-relative input the wheels' D R term does not scale with m_p
    G_hw = ROBOT.transfer_function("hardware-input", params=TwoWheeledPendulumParams(m_p=1.3))
    gain_hw, const_hw, _ = hand_plant(heavier, +1, "chassis", "eq62")
    assert gain_and_constant(G_hw) == pytest.approx((gain_hw, const_hw), rel=1e-9)
    assert abs(const_hw - hand_plant(TABLE3, +1, "chassis", "eq62")[1]) > 0.5


def test_params_inertia_choice_is_replaced_by_version():
    p = TwoWheeledPendulumParams(chassis_inertia="uniform-rectangle", l=0.06)
    G = ROBOT.transfer_function("published", params=p)
    gain, const, _ = hand_plant(dict(TABLE3, l=0.06), -1, "ground", "eq62")
    assert gain_and_constant(G) == pytest.approx((gain, const), rel=1e-9)


def test_unstable_pole_and_time_constant():
    _, const, _ = hand_plant(TABLE3, -1, "ground", "eq62")
    G = ROBOT.transfer_function("published")
    assert lti.unstable_pole(G) == pytest.approx(math.sqrt(-const), rel=1e-9)
    assert lti.time_constant(G) == pytest.approx(1 / math.sqrt(-const), rel=1e-9)
    assert lti.unstable_pole(G) == pytest.approx(9.5616, abs=1e-3)


def test_stable_system_time_constant_is_infinite():
    G = control.tf([1.0], [1.0, 5.0, 6.0])
    assert lti.unstable_pole(G) == pytest.approx(-2.0, rel=1e-12)
    assert lti.time_constant(G) == math.inf


def test_unstable_pole_without_poles():
    with pytest.raises(ValueError, match="no poles"):
        lti.unstable_pole(control.tf([2.0], [1.0]))


# ---------------------------------------------------------------- the plant interface
def test_registry_holds_both_plants():
    assert get_plant("robot") is ROBOT
    assert get_plant("propeller") is PROPELLER
    assert [p.key for p in all_plants()][:2] == ["robot", "propeller"]
    with pytest.raises(ValueError, match="plant must be one of"):
        get_plant("segway")


def test_one_cache_per_plant():
    """The same version gives the same object: the model is built once per plant."""
    assert ROBOT.transfer_function("corrected") is ROBOT.transfer_function("corrected")
    assert ROBOT.linear("corrected").tf is ROBOT.transfer_function("corrected")
    assert PROPELLER.linear("printed") is PROPELLER.linear("printed")


def test_linear_model_units_and_state_space():
    m = ROBOT.linear("published")
    assert (m.input.unit, m.output.unit) == ("rad/s", "rad")
    assert m.sample_time == pytest.approx(0.005)
    ss = m.ss
    np.testing.assert_allclose(np.sort(np.linalg.eigvals(ss.A).real),
                               np.sort(control.poles(m.tf).real), rtol=1e-9)
    w = 3.0
    np.testing.assert_allclose(complex(control.evalfr(ss, 1j * w)), complex(control.evalfr(m.tf, 1j * w)),
                               rtol=1e-9)


def test_explorer_models_and_labels():
    labels = [m.label for p in (ROBOT, PROPELLER) for m in p.explorer_models()]
    assert labels == ["cintra2021 Eq. (64) (published)", "cintra2021 corrected", "teles2019 G(s) as printed"]
    assert ROBOT.linear("sign-corrected").preset is None


def test_plant_params_default_and_given():
    """The base class keeps the parameters: ``params_type()`` unless the constructor is given some."""
    from coursekit.plants.propeller import PropellerPlant
    from coursekit.plants.robot import RobotPlant

    assert RobotPlant().params == TwoWheeledPendulumParams()
    assert type(PROPELLER.params) is PropellerPlant.params_type
    heavy = TwoWheeledPendulumParams(m_p=1.2)
    assert RobotPlant(heavy).params is heavy


def test_propeller_versions():
    G = PROPELLER.transfer_function("printed")
    np.testing.assert_allclose(control.tfdata(G)[1][0][0], [1.0, 0.632, 9.998])
    np.testing.assert_allclose(control.tfdata(G)[0][0][0], [1.3088])
    with pytest.raises(ValueError, match="version"):
        PROPELLER.transfer_function("measured")
    with pytest.raises(ValueError, match="params"):
        PROPELLER.transfer_function("printed", params=PROPELLER.params)


def test_nonlinear_rhs_linearizes_to_the_linear_model():
    """A small tilt: the nonlinear right-hand side's slope is the linear model's pole squared."""
    eps = 1e-6
    a_robot = (ROBOT.rhs(0.0, np.array([eps, 0.0]), 0.0)[1]) / eps
    # corrected model: theta'' = a theta + b u (u: wheel acceleration rel. chassis); the
    # wheel-rate plant has poles at +-sqrt(a)
    poles = control.poles(ROBOT.transfer_function("corrected")).real
    assert math.sqrt(a_robot) == pytest.approx(float(max(poles)), rel=1e-5)
    p = PROPELLER.params
    acc = PROPELLER.rhs(0.0, np.array([eps, 0.0]), 0.0)[1] / eps
    assert acc == pytest.approx(-p.gravity_stiffness / p.J, rel=1e-6)


def test_simulate_validates_and_integrates():
    t, x = PROPELLER.simulate([0.0, 0.0], 1.0, t_final=40.0, n=401)
    p = PROPELLER.params
    assert x[0, -1] == pytest.approx(math.asin(p.K / p.gravity_stiffness), rel=1e-3)
    with pytest.raises(ValueError, match="x0"):
        PROPELLER.simulate([0.0], 1.0, t_final=1.0)
    with pytest.raises(ValueError, match="t_final"):
        PROPELLER.simulate([0.0, 0.0], 1.0, t_final=0.0)
    with pytest.raises(ValueError, match="u must be"):
        PROPELLER.simulate([0.0, 0.0], float("nan"), t_final=1.0)
