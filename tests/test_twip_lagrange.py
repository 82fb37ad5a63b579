"""The Lagrange derivation (twip_lagrange) against the Newton-Euler one (twip).

Besides comparing the two package derivations with each other, the equations
are compared with a hand transcription of the thesis's Eqs. (43)-(44), the sign
of the centripetal term of Eq. (41) corrected, and the accelerations are
checked numerically with Table 3's values.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from coursekit.models import symbolic, twip, twip_lagrange

t = sp.Symbol("t", real=True)
g, m_p, m_r, R, l, J_p, J_r = sp.symbols("g m_p m_r R l J_p J_r", positive=True)
x = sp.Function("x", real=True)(t)
th = sp.Function("theta_p", real=True)(t)
T_r = sp.Function("T_r", real=True)(t)

# Table 3 (cintra2021); J_p from Eq. (62) as printed, J_r from Eq. (63)
TABLE3 = dict(g=9.807, m_p=0.850, R=0.040, m_r=0.116, H=0.160, L=0.075, l=0.045)
NUM = {g: TABLE3["g"], m_p: TABLE3["m_p"], R: TABLE3["R"], m_r: TABLE3["m_r"], l: TABLE3["l"],
       J_p: TABLE3["m_p"] * (TABLE3["L"] + TABLE3["H"]) ** 2 / 12,
       J_r: 0.5 * TABLE3["m_r"] * TABLE3["R"] ** 2}

M_TOTAL = m_p + 2 * m_r + 2 * J_r / R**2
# thesis Eq. (43), and Eq. (44) with the sign of m_p l sin(theta) theta'^2 corrected
MY43 = sp.Eq((J_p + m_p * l**2) * th.diff(t, 2),
             m_p * l * g * sp.sin(th) - m_p * l * sp.cos(th) * x.diff(t, 2) - 2 * T_r)
MY44 = sp.Eq(M_TOTAL * x.diff(t, 2),
             -m_p * l * sp.cos(th) * th.diff(t, 2) + m_p * l * sp.sin(th) * th.diff(t) ** 2
             + 2 / R * T_r)

TH, W, TQ = sp.symbols("theta omega T")  # the plain symbols of nonlinear_accelerations


@pytest.fixture(scope="module")
def lagrange_eqs():
    return twip_lagrange.equations_of_motion()


@pytest.fixture(scope="module")
def lagrange_acc():
    return twip_lagrange.accelerations()


@pytest.fixture(scope="module")
def newton_acc():
    return twip.nonlinear_accelerations("corrected", "torque")


def _to_plain(expr: sp.Expr) -> sp.Expr:
    return expr.subs(th.diff(t), W).subs(th, TH).subs(T_r, TQ)


def test_table3_inertias():
    assert NUM[J_p] == pytest.approx(0.0039, abs=5e-5)      # Table 3 prints 0.0039
    assert NUM[J_r] == pytest.approx(0.0000928, rel=1e-9)   # Table 3 prints 0.0000928


def test_lagrange_x_equation_is_derived_eq44(lagrange_eqs):
    eq_x, _ = lagrange_eqs
    assert symbolic.equivalent(eq_x, twip.derivation()[44], twip.UNKNOWNS)
    assert symbolic.equivalent(eq_x, MY44, twip.UNKNOWNS)


def test_lagrange_theta_equation_is_derived_eq43(lagrange_eqs):
    _, eq_th = lagrange_eqs
    assert symbolic.equivalent(eq_th, twip.derivation()[43], twip.UNKNOWNS)
    assert symbolic.equivalent(eq_th, MY43, twip.UNKNOWNS)
    # Eq. (43) as printed is right
    assert symbolic.equivalent(eq_th, twip.PUBLISHED[43], twip.UNKNOWNS)


def test_lagrange_not_equivalent_to_printed_eq44(lagrange_eqs):
    eq_x, eq_th = lagrange_eqs
    assert not symbolic.equivalent(eq_x, twip.PUBLISHED[44], twip.UNKNOWNS)
    assert not symbolic.equivalent(eq_th, twip.PUBLISHED[44], twip.UNKNOWNS)


def test_lagrange_equations_are_not_swapped(lagrange_eqs):
    eq_x, eq_th = lagrange_eqs
    assert not symbolic.equivalent(eq_x, MY43, twip.UNKNOWNS)
    assert not symbolic.equivalent(eq_th, MY44, twip.UNKNOWNS)


def test_lagrange_residual_differs_from_printed_by_centripetal_term(lagrange_eqs):
    eq_x, _ = lagrange_eqs
    k = symbolic.scale_factor(eq_x, twip.derivation()[44], twip.UNKNOWNS)
    diff = sp.expand(symbolic.residual(twip.PUBLISHED[44]) * k - symbolic.residual(eq_x))
    assert sp.simplify(diff - k * 2 * m_p * l * sp.sin(th) * th.diff(t) ** 2) == 0


@pytest.mark.parametrize("name", ["theta_pp", "x_pp"])
def test_accelerations_equal_symbolically(lagrange_acc, newton_acc, name):
    lag = _to_plain(lagrange_acc[name])
    assert not lag.has(sp.Derivative) and not lag.has(sp.Function("T_r", real=True))
    diff = sp.expand_trig(sp.together(lag - newton_acc[name]))
    assert sp.simplify(diff) == 0


def _my_accelerations(theta: float, omega: float, torque: float) -> tuple[float, float]:
    """Solve my Eqs. (43)-(44) numerically: the 2x2 linear system in (theta'', x'')."""
    v = {k.name: float(val) for k, val in NUM.items()}
    a_ = v["J_p"] + v["m_p"] * v["l"] ** 2
    mtot = v["m_p"] + 2 * v["m_r"] + 2 * v["J_r"] / v["R"] ** 2
    c = v["m_p"] * v["l"] * np.cos(theta)
    mat = np.array([[a_, c], [c, mtot]])
    rhs = np.array([v["m_p"] * v["l"] * v["g"] * np.sin(theta) - 2 * torque,
                    v["m_p"] * v["l"] * np.sin(theta) * omega**2 + 2 * torque / v["R"]])
    thpp, xpp = np.linalg.solve(mat, rhs)
    return float(thpp), float(xpp)


def test_accelerations_numerically(lagrange_acc, newton_acc):
    rng = np.random.default_rng(20210)
    f_lag = {k: sp.lambdify((TH, W, TQ), _to_plain(v).subs(NUM), "numpy") for k, v in lagrange_acc.items()}
    f_new = {k: sp.lambdify((TH, W, TQ), v.subs(NUM), "numpy") for k, v in newton_acc.items()}
    for _ in range(8):
        theta, omega, torque = rng.uniform(-1.2, 1.2), rng.uniform(-10, 10), rng.uniform(-0.5, 0.5)
        thpp, xpp = _my_accelerations(theta, omega, torque)
        assert f_lag["theta_pp"](theta, omega, torque) == pytest.approx(thpp, rel=1e-9, abs=1e-9)
        assert f_lag["x_pp"](theta, omega, torque) == pytest.approx(xpp, rel=1e-9, abs=1e-9)
        assert f_new["theta_pp"](theta, omega, torque) == pytest.approx(thpp, rel=1e-9, abs=1e-9)
        assert f_new["x_pp"](theta, omega, torque) == pytest.approx(xpp, rel=1e-9, abs=1e-9)


def test_published_accelerations_differ_when_spinning():
    """The printed Eq. (44) gives a different x'' when theta' != 0 and theta != 0."""
    pub = twip.nonlinear_accelerations("published", "torque")
    f = sp.lambdify((TH, W, TQ), pub["x_pp"].subs(NUM), "numpy")
    _, xpp = _my_accelerations(0.3, 5.0, 0.1)
    assert abs(f(0.3, 5.0, 0.1) - xpp) > 1e-3
    _, xpp0 = _my_accelerations(0.3, 0.0, 0.1)
    assert f(0.3, 0.0, 0.1) == pytest.approx(xpp0, rel=1e-9)
