"""coursekit.models.twip_nonlinear: nonlinear tilt dynamics under a kinematic
wheel input, the fall study, and the range of the linear model.

The reference physics is derived here, with SymPy, from the thesis's Eqs. (43)
and (44) transcribed by hand, the sign of the centripetal term of Eq. (41)
corrected, and evaluated with Table 3's literals.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

from coursekit.models import twip_nonlinear as tn
from coursekit.params import TwoWheeledPendulumParams

TABLE3 = dict(g=9.807, m_p=0.850, R=0.040, m_r=0.116, H=0.160, L=0.075, l=0.045)


def constants(jp: str = "eq62") -> dict[str, float]:
    p = TABLE3
    J_p = p["m_p"] * (p["L"] + p["H"]) ** 2 / 12 if jp == "eq62" else p["m_p"] * (p["L"] ** 2 + p["H"] ** 2) / 12
    J_r = p["m_r"] * p["R"] ** 2 / 2
    return dict(g=p["g"], m_p=p["m_p"], R=p["R"], m_r=p["m_r"], l=p["l"], J_p=J_p, J_r=J_r,
                A=J_p + p["m_p"] * p["l"] ** 2, B=p["m_p"] * p["g"] * p["l"], C=p["m_p"] * p["l"],
                D=p["m_p"] * p["R"] + 2 * p["m_r"] * p["R"] + 2 * J_r / p["R"],
                E=p["m_p"] * p["l"] * p["R"])


K = constants()
# the package's plain symbols (module-level in twip_nonlinear)
TH, W, U = sp.symbols("theta omega u", real=True)
PHYS = sp.symbols("g m_p m_r R l J_p J_r", positive=True)


def _values(k: dict) -> dict:
    return {sym: k[sym.name] for sym in PHYS}


@pytest.fixture(scope="module")
def my_tilt():
    """theta'' from hand-transcribed Eqs. (43), (44) (sign of (41) corrected)."""
    g, m_p, m_r, R, l, J_p, J_r = PHYS
    thpp, torque = sp.symbols("thpp torque")
    out = {}
    for ref in ("ground", "chassis"):
        xpp = R * U if ref == "ground" else R * (U + thpp)
        e43 = (J_p + m_p * l**2) * thpp - (m_p * l * g * sp.sin(TH) - m_p * l * sp.cos(TH) * xpp - 2 * torque)
        e44 = ((m_p + 2 * m_r + 2 * J_r / R**2) * xpp
               - (-m_p * l * sp.cos(TH) * thpp + m_p * l * sp.sin(TH) * W**2 + 2 / R * torque))
        sol = sp.solve([e43, e44], [thpp, torque], dict=True)
        assert len(sol) == 1
        out[ref] = sp.lambdify((TH, W, U), sol[0][thpp].subs(_values(K)), "math")
    return out


def _pkg(form: str, ref: str):
    return sp.lambdify((TH, W, U), tn.tilt_acceleration(form, ref).subs(_values(K)), "math")


STATES = [(0.05, 0.0, 0.0), (0.3, 0.0, 0.0), (0.7, 2.0, 0.0), (-1.0, -4.0, 0.0),
          (1.2, 6.0, 0.0), (0.4, 1.5, 30.0), (-0.6, 3.0, -80.0)]


# ---------------------------------------------------------------- linearization
@pytest.mark.parametrize("ref", ["ground", "chassis"])
def test_linear_coefficients(ref):
    lead = K["A"] + K["E"] + ((K["C"] + K["D"]) * K["R"] if ref == "chassis" else 0.0)
    a_exp, b_exp = K["B"] / lead, -(K["C"] + K["D"]) * K["R"] / lead
    a, b = tn.linear_tilt_coefficients(TwoWheeledPendulumParams(), "corrected", ref)
    assert a == pytest.approx(a_exp, rel=1e-10)
    assert b == pytest.approx(b_exp, rel=1e-10)
    # theta'' = a theta + b u, u = s W(s) with W the wheel rate: G = b s / (s^2 - a)
    gain, const = {"ground": (-0.48119, -52.369), "chassis": (-0.32487, -35.356)}[ref]
    assert b == pytest.approx(gain, rel=2e-4) and -a == pytest.approx(const, rel=2e-4)


@pytest.mark.parametrize("ref", ["ground", "chassis"])
def test_linearization_by_taylor(ref):
    f = tn.tilt_acceleration("corrected", ref)
    at0 = {TH: 0, W: 0, U: 0}
    assert sp.simplify(f.subs(at0)) == 0
    assert sp.simplify(f.diff(W).subs(at0)) == 0
    g, m_p, m_r, R, l, J_p, J_r = PHYS
    A, B, C, D, E = (J_p + m_p * l**2, m_p * g * l, m_p * l, m_p * R + 2 * m_r * R + 2 * J_r / R, m_p * l * R)
    lead = A + E + ((C + D) * R if ref == "chassis" else 0)
    assert sp.simplify(f.diff(TH).subs(at0) - B / lead) == 0
    assert sp.simplify(f.diff(U).subs(at0) + (C + D) * R / lead) == 0


def test_linear_coefficients_match_plant():
    """Cross-check with the transfer functions: G = b s / (s^2 - a)."""
    from coursekit.plants import ROBOT

    for ref, version in (("ground", "sign-corrected"), ("chassis", "hardware-input")):
        a, b = tn.linear_tilt_coefficients(TwoWheeledPendulumParams(), "corrected", ref)
        G = ROBOT.transfer_function(version)
        for z in (0.5j, 2.0 + 1.0j, 20.0):
            assert complex(G(z)) == pytest.approx(b * z / (z**2 - a), rel=1e-9)


def test_published_nonlinear_is_inconsistent_with_published_tf():
    """The printed Eqs. (43)-(44) linearize with A + E; only Eq. (58) flips it."""
    a, _ = tn.linear_tilt_coefficients(TwoWheeledPendulumParams(), "published", "ground")
    assert a == pytest.approx(K["B"] / (K["A"] + K["E"]), rel=1e-10)
    assert abs(a - K["B"] / (K["A"] - K["E"])) > 30


# ---------------------------------------------------------------- large-angle physics
@pytest.mark.parametrize("state", [st for st in STATES if st[2] == 0.0])
def test_free_ground_closed_form(state):
    theta, omega, _ = state
    # (A + E cos th) th'' = B sin th + E sin th th'^2   (corrected, ground input, u = 0)
    expected = (K["B"] + K["E"] * omega**2) * math.sin(theta) / (K["A"] + K["E"] * math.cos(theta))
    assert _pkg("corrected", "ground")(theta, omega, 0.0) == pytest.approx(expected, rel=1e-10)


@pytest.mark.parametrize("state", STATES)
def test_free_chassis_closed_form(state):
    theta, omega, u = state
    # x'' = R (u + th''): (A + D R + 2 E cos th) th'' = B sin th + E sin th th'^2 - (C cos th + D) R u
    expected = ((K["B"] + K["E"] * omega**2) * math.sin(theta)
                - (K["C"] * math.cos(theta) + K["D"]) * K["R"] * u) \
        / (K["A"] + K["D"] * K["R"] + 2 * K["E"] * math.cos(theta))
    assert _pkg("corrected", "chassis")(theta, omega, u) == pytest.approx(expected, rel=1e-10)


@pytest.mark.parametrize("ref", ["ground", "chassis"])
def test_tilt_acceleration_matches_own_derivation(my_tilt, ref):
    f = _pkg("corrected", ref)
    for theta, omega, u in STATES:
        assert f(theta, omega, u) == pytest.approx(my_tilt[ref](theta, omega, u), rel=1e-10, abs=1e-12)


def test_published_tilt_has_opposite_centripetal_sign():
    f = _pkg("published", "ground")
    theta, omega = 0.5, 4.0
    expected = (K["B"] - K["E"] * omega**2) * math.sin(theta) / (K["A"] + K["E"] * math.cos(theta))
    assert f(theta, omega, 0.0) == pytest.approx(expected, rel=1e-10)


def test_tilt_acceleration_bad_reference():
    with pytest.raises(ValueError, match="input_reference"):
        tn.tilt_acceleration("corrected", "wheel")


# ---------------------------------------------------------------- falls
@pytest.fixture(scope="module")
def falls():
    return {deg: tn.simulate_fall(deg) for deg in (1.0, 5.0, 10.0, 20.0, 30.0)}


def test_fall_at_one_degree_agrees(falls):
    assert falls[1.0].max_relative_error < 1e-3
    assert falls[1.0].t[-1] == pytest.approx(0.3) and falls[1.0].t.size == 301


def test_gap_grows_with_tilt(falls):
    errs = [falls[d].max_relative_error for d in sorted(falls)]
    assert all(e2 > e1 for e1, e2 in zip(errs, errs[1:])), errs
    assert falls[30.0].max_relative_error > falls[10.0].max_relative_error


def test_linear_branch_is_exponential_growth(falls):
    lead = K["A"] + K["E"] + (K["C"] + K["D"]) * K["R"]      # chassis input, Eq. (62) J_p
    a = K["B"] / lead
    f = falls[10.0]
    theta0 = math.radians(10.0)
    sol = solve_ivp(lambda _t, y: (y[1], a * y[0]), (0.0, 0.3), (theta0, 0.0),
                    t_eval=f.t, rtol=1e-11, atol=1e-13)
    np.testing.assert_allclose(f.linear, sol.y[0], rtol=1e-8)
    np.testing.assert_allclose(f.linear, theta0 * np.cosh(math.sqrt(a) * f.t), rtol=1e-12)


def test_nonlinear_branch_matches_own_integration(falls, my_tilt):
    f = falls[20.0]
    sol = solve_ivp(lambda _t, y: (y[1], my_tilt["chassis"](y[0], y[1], 0.0)), (0.0, 0.3),
                    (math.radians(20.0), 0.0), t_eval=f.t, rtol=1e-11, atol=1e-13)
    np.testing.assert_allclose(f.nonlinear, sol.y[0], rtol=1e-7)
    mine = np.max(np.abs(f.linear - sol.y[0]) / np.abs(sol.y[0]))
    assert f.max_relative_error == pytest.approx(mine, rel=1e-5)


def test_fall_ground_reference_uses_ground_model(my_tilt):
    f = tn.simulate_fall(15.0, duration=0.2, input_reference="ground", samples=51)
    sol = solve_ivp(lambda _t, y: (y[1], my_tilt["ground"](y[0], y[1], 0.0)), (0.0, 0.2),
                    (math.radians(15.0), 0.0), t_eval=f.t, rtol=1e-11, atol=1e-13)
    np.testing.assert_allclose(f.nonlinear, sol.y[0], rtol=1e-7)
    a = K["B"] / (K["A"] + K["E"])
    np.testing.assert_allclose(f.linear, math.radians(15.0) * np.cosh(math.sqrt(a) * f.t), rtol=1e-12)


# ---------------------------------------------------------------- bad inputs
@pytest.mark.parametrize("tilt", [0.0, -5.0, float("nan"), 90.0, 120.0, float("inf")])
def test_simulate_fall_bad_tilt(tilt):
    with pytest.raises(ValueError, match="initial_tilt_deg"):
        tn.simulate_fall(tilt)


@pytest.mark.parametrize("duration", [0.0, -1.0, float("nan"), float("inf")])
def test_simulate_fall_bad_duration(duration):
    with pytest.raises(ValueError, match="duration"):
        tn.simulate_fall(5.0, duration=duration)


@pytest.mark.parametrize("samples", [1, 0, 2.5])
def test_simulate_fall_bad_samples(samples):
    with pytest.raises(ValueError, match="samples"):
        tn.simulate_fall(5.0, samples=samples)


@pytest.mark.parametrize("tilts", [[], [5.0, 0.0], [10.0, 95.0], [float("nan")]])
def test_linear_validity_bad_tilts(tilts):
    with pytest.raises(ValueError, match="tilts_deg"):
        tn.linear_validity(tilts_deg=tilts)


@pytest.mark.parametrize("tolerance", [0.0, 1.5, -0.1, 1.0, float("nan")])
def test_linear_validity_bad_tolerance(tolerance):
    with pytest.raises(ValueError, match="tolerance"):
        tn.linear_validity(tilts_deg=[5.0, 10.0], tolerance=tolerance)


# ---------------------------------------------------------------- validity study
TILTS = [2.0, 6.0, 10.0, 14.0, 20.0, 30.0]


@pytest.fixture(scope="module")
def study():
    return tn.linear_validity(tilts_deg=[30.0, 2.0, 14.0, 6.0, 20.0, 10.0], tolerance=0.003)


def test_validity_study_consistent_with_its_errors(study):
    np.testing.assert_allclose(study.tilts_deg, TILTS)
    errs = study.max_relative_error
    assert errs.shape == (len(TILTS),)
    ok = errs <= study.tolerance
    # largest tilt below the first failure
    first_fail = int(np.argmin(ok)) if not ok.all() else len(TILTS)
    expected = TILTS[first_fail - 1]
    assert study.largest_valid_tilt_deg == expected
    assert 0 < first_fail < len(TILTS)  # the grid brackets the limit
    assert all(errs[:first_fail] <= 0.003) and errs[first_fail] > 0.003
    assert study.tolerance == 0.003 and study.duration == 0.3


def test_validity_study_errors_match_falls(study, falls):
    for tilt in (10.0, 20.0, 30.0):
        i = TILTS.index(tilt)
        assert study.max_relative_error[i] == pytest.approx(falls[tilt].max_relative_error, rel=1e-9)


def test_validity_none_valid_gives_nan():
    st = tn.linear_validity(tilts_deg=[5.0, 8.0], tolerance=1e-7)
    assert math.isnan(st.largest_valid_tilt_deg)


def test_validity_all_valid_gives_last():
    st = tn.linear_validity(tilts_deg=[1.0, 3.0], tolerance=0.5)
    assert st.largest_valid_tilt_deg == 3.0
