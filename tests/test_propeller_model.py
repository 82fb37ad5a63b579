"""coursekit.models.propeller: the propeller pendulum's model (teles2019 Sections 3.1-3.2).

Expected values are written here by hand from the report's literals
(m = 0.018 kg, L = 0.282 m, g = 9.81, omega_n = 3.1621, zeta = 0.1137, K = 0.00651).
"""

from __future__ import annotations

import math

import control
import numpy as np
import pytest
import sympy as sp

from coursekit.plants import PROPELLER
from coursekit.models import propeller as pm
from coursekit.params import PropellerPendulumParams

M, LL, G0, WN, ZETA, KV = 0.018, 0.282, 9.81, 3.1621, 0.1137, 0.00651
J_HAND = M * G0 * LL / WN**2
C_HAND = 2 * ZETA * WN * J_HAND


def test_equation_of_motion_is_eulers_law_with_three_torques() -> None:
    eq = pm.equation_of_motion()
    th = pm.theta
    expected = pm.K * pm.V - pm.c * th.diff(pm.t) - pm.m * pm.g * pm.L * sp.sin(th)
    assert sp.simplify(eq.lhs - pm.J * th.diff(pm.t, 2)) == 0
    assert sp.simplify(eq.rhs - expected) == 0


def test_linearization_about_rest_is_the_reports_model() -> None:
    eq = pm.linearize(0)
    d = pm.dtheta
    residual = sp.expand(eq.lhs - eq.rhs)
    expected = pm.J * d.diff(pm.t, 2) + pm.c * d.diff(pm.t) + pm.m * pm.g * pm.L * d - pm.K * pm.dV
    assert sp.simplify(residual - expected) == 0


def test_linearization_about_an_operating_angle_has_cosine_stiffness() -> None:
    eq = pm.linearize(pm.theta0)
    stiffness = sp.expand(eq.lhs).coeff(pm.dtheta)
    assert sp.simplify(stiffness - pm.m * pm.g * pm.L * sp.cos(pm.theta0)) == 0
    assert sp.simplify(pm.equilibrium_voltage(pm.theta0) - pm.m * pm.g * pm.L * sp.sin(pm.theta0) / pm.K) == 0


def test_transfer_function_and_state_space_agree() -> None:
    tf = pm.transfer_function()
    assert sp.simplify(tf - pm.K / (pm.J * pm.s**2 + pm.c * pm.s + pm.m * pm.g * pm.L)) == 0
    A, B, C, D = pm.state_space()
    assert A == sp.Matrix([[0, 1], [-pm.m * pm.g * pm.L / pm.J, -pm.c / pm.J]])
    assert B == sp.Matrix([[0], [pm.K / pm.J]])
    assert C == sp.Matrix([[1, 0]]) and D == sp.Matrix([[0]])
    assert sp.simplify(pm.state_space_transfer_function() - tf) == 0
    # returned matrices are copies: mutating one does not poison the cache
    A[0, 0] = 99
    assert pm.state_space()[0][0, 0] == 0


def test_standard_form_matching_solves_for_j_c_and_static_gain() -> None:
    sol = pm.standard_form_matching()
    assert sp.simplify(sol[pm.J] - pm.m * pm.g * pm.L / pm.omega_n**2) == 0
    assert sp.simplify(sol[pm.c] - 2 * pm.zeta * pm.omega_n * sol[pm.J]) == 0
    assert sp.simplify(sol[pm.K_m] - pm.K / (pm.m * pm.g * pm.L)) == 0


def test_printed_equations_all_agree_except_the_taylor_step() -> None:
    checks = pm.check_printed_equations()
    wrong = {k for k, c in checks.items() if not c.agrees}
    assert wrong == {"Eq. (2) step"}
    assert {"Eq. (2)", "Eq. (5)", "Eq. (6)", "Eq. (7)", "Eq. (8)", "A", "B", "C", "D", "Eq. (2.1)"} <= set(checks)


def test_linear_model_numbers_match_hand_values_and_lti() -> None:
    lm = pm.linear_model(0.0)
    assert lm.a0 == pytest.approx(WN**2, rel=1e-12)
    assert lm.a1 == pytest.approx(2 * ZETA * WN, rel=1e-12)
    assert lm.b0 == pytest.approx(KV / J_HAND, rel=1e-12)
    assert lm.damping_ratio == pytest.approx(ZETA, rel=1e-12)
    assert lm.natural_frequency == pytest.approx(WN, rel=1e-12)
    assert lm.V0 == 0.0
    G = PROPELLER.transfer_function("identified")
    assert np.allclose(np.sort_complex(control.poles(G)), np.sort_complex(lm.poles))
    assert control.dcgain(G) == pytest.approx(lm.b0 / lm.a0)
    ss_from_model = control.ss(lm.A, lm.B, lm.C, lm.D)
    assert control.dcgain(ss_from_model) == pytest.approx(control.dcgain(G))


def test_linear_model_at_45_degrees() -> None:
    a = math.pi / 4
    lm = pm.linear_model(a)
    assert lm.a0 == pytest.approx(WN**2 * math.cos(a), rel=1e-12)
    assert lm.V0 == pytest.approx(M * G0 * LL * math.sin(a) / KV, rel=1e-12)


@pytest.mark.parametrize("bad", [-0.1, math.pi / 2, 2.0, float("nan")])
def test_linear_model_rejects_bad_angles(bad: float) -> None:
    with pytest.raises(ValueError, match="operating_angle"):
        pm.linear_model(bad)


def test_nonlinear_simulation_settles_at_the_arcsine_angle() -> None:
    p = PropellerPendulumParams()
    v = p.gravity_stiffness * (math.pi / 4) / p.K  # the voltage the linear model says holds 45 degrees
    t, th = pm.simulate_nonlinear(v, t_final=60.0, n=601)
    assert t[-1] == pytest.approx(60.0)
    assert th[-1] == pytest.approx(math.asin(math.pi / 4), abs=1e-4)
    # small voltage: the linear model's static gain
    t, th = pm.simulate_nonlinear(0.01, t_final=60.0, n=601)
    assert th[-1] == pytest.approx(0.01 * p.static_gain, rel=1e-4)


@pytest.mark.parametrize("kwargs, name", [
    ({"voltage": float("nan")}, "voltage"),
    ({"voltage": 1.0, "t_final": 0.0}, "t_final"),
    ({"voltage": 1.0, "n": 1}, "n"),
    ({"voltage": 1.0, "initial_angle": float("inf")}, "initial_angle"),
])
def test_simulate_nonlinear_rejects_bad_input(kwargs: dict, name: str) -> None:
    with pytest.raises(ValueError, match=name):
        pm.simulate_nonlinear(**kwargs)


def test_small_angle_error_and_limit() -> None:
    assert pm.small_angle_error(math.radians(60)) == pytest.approx((math.pi / 3 - math.sin(math.pi / 3))
                                                                  / math.sin(math.pi / 3))
    lim = pm.small_angle_limit(0.10)
    assert pm.small_angle_error(lim) == pytest.approx(0.10, abs=1e-9)
    assert 40 < math.degrees(lim) < 45
    with pytest.raises(ValueError, match="angle"):
        pm.small_angle_error(0.0)
    with pytest.raises(ValueError, match="tolerance"):
        pm.small_angle_limit(-1.0)


def test_numeric_values_cover_every_symbol() -> None:
    vals = pm.numeric_values()
    assert vals[pm.J] == pytest.approx(J_HAND)
    assert vals[pm.c] == pytest.approx(C_HAND)
    num = pm.transfer_function().subs(vals)
    assert not (num.free_symbols - {pm.s})


def test_latex_uses_dot_notation() -> None:
    text = pm.latex(pm.equation_of_motion())
    assert r"\ddot{\theta}" in text and r"\dot{\theta}" in text


def test_linear_vs_nonlinear_final_angles() -> None:
    cmp = pm.linear_vs_nonlinear(math.pi / 4, t_final=80.0, n=801)
    assert cmp.final_linear == pytest.approx(math.pi / 4, abs=1e-5)
    assert cmp.final_nonlinear == pytest.approx(math.asin(math.pi / 4), abs=1e-4)
    with pytest.raises(ValueError, match="target_angle"):
        pm.linear_vs_nonlinear(1.2)
