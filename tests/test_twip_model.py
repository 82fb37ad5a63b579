"""Symbolic checks of the TWIP derivation (cintra2021, Chapter 4, Eqs. (5)-(61)).

Every expected value here is written out by hand from the thesis (transcribed
independently of ``twip.PUBLISHED``) or derived in the test with SymPy from
those hand transcriptions; the package is only ever the thing under test.

Symbols are re-created with the same names and assumptions as the package's, so
that SymPy considers them equal (checked by ``test_symbols_match_package``).
"""

from __future__ import annotations

import pytest
import sympy as sp

from coursekit.models import symbolic, twip

# ---------------------------------------------------------------- own symbols
t = sp.Symbol("t", real=True)
s = sp.Symbol("s")
g, m_p, m_r, R, l, J_p, J_r = sp.symbols("g m_p m_r R l J_p J_r", positive=True)
A, B, C, D, E = sp.symbols("A_c B_c C_c D_c E_c", positive=True)
x = sp.Function("x", real=True)(t)
th = sp.Function("theta_p", real=True)(t)
T_r = sp.Function("T_r", real=True)(t)
theta_m = sp.Function("theta_m", real=True)(t)
H_D, H_E, C_D, C_E = sp.symbols("H_D H_E C_D C_E", real=True)
Theta, X, Theta_r, T_s = sp.symbols("Theta_p X Theta_r T_rs")
V_b, k_b, N_g, N_rpm, k_t, R_a, V_a = sp.symbols("V_b k_b N_g N k_t R_a V_a", real=True)
T_r_motor = sp.Symbol("T_r_motor")

MY_COMPACT = {
    A: J_p + m_p * l**2,                       # Eq. (50)
    B: m_p * g * l,                            # Eq. (51)
    C: m_p * l,                                # Eq. (52)
    D: m_p * R + 2 * m_r * R + 2 * J_r / R,    # Eq. (53)
    E: m_p * l * R,                            # Eq. (54)
}

EXPECTED_NOT_FOLLOWING = {13, 15, 41, 58}
EXPECTED_NOT_CORRECT = {13, 15, 16, 17, 41, 44, 58, 60, 61}


def d1(f):
    return sp.diff(f, t)


def d2(f):
    return sp.diff(f, t, 2)


def zero(expr) -> bool:
    return sp.simplify(sp.expand(expr)) == 0


@pytest.fixture(scope="module")
def checks():
    return twip.check_all()


@pytest.fixture(scope="module")
def derived():
    return twip.derivation()


def test_symbols_match_package():
    assert (g, m_p, m_r, R, l, J_p, J_r) == twip.PARAMETERS
    assert (A, B, C, D, E) == (twip.A_, twip.B_, twip.C_, twip.D_, twip.E_)
    assert (x, th, T_r, t, s) == (twip.x, twip.theta, twip.T_r, twip.t, twip.s)
    assert (Theta, X, Theta_r, T_s) == (twip.Theta, twip.X, twip.Theta_r, twip.T_s)


def test_compact_definitions_are_eqs_50_to_54():
    assert set(twip.COMPACT_DEFINITIONS) == set(MY_COMPACT)
    for k, v in MY_COMPACT.items():
        assert zero(twip.COMPACT_DEFINITIONS[k] - v), k


def test_chapter4_numbers_are_5_to_61():
    assert twip.CHAPTER4_NUMBERS == tuple(range(5, 62))


# ---------------------------------------------------------------- verdicts of every equation
@pytest.mark.parametrize("n", list(range(5, 62)))
def test_follows_from_printed(checks, n):
    assert checks[n].follows is (n not in EXPECTED_NOT_FOLLOWING), f"Eq. ({n})"


@pytest.mark.parametrize("n", list(range(5, 62)))
def test_correct_against_derivation(checks, n):
    assert checks[n].correct is (n not in EXPECTED_NOT_CORRECT), f"Eq. ({n})"


def test_sets_of_failures(checks):
    assert {n for n, c in checks.items() if not c.follows} == EXPECTED_NOT_FOLLOWING
    assert {n for n, c in checks.items() if not c.correct} == EXPECTED_NOT_CORRECT


# ---------------------------------------------------------------- the four failures, specifically
def test_eq41_discrepancy_is_twice_the_centripetal_term(checks):
    """Eq. (35) into Eq. (27), by hand: the printed Eq. (41) has the sign of
    m_p l sin(theta) theta'^2 flipped."""
    wheel = m_r + J_r / R**2
    sum_h = m_p * d2(x) + m_p * l * d2(th) * sp.cos(th) - m_p * l * d1(th) ** 2 * sp.sin(th)  # (35)
    # (27): 2 (m_r + J_r/R^2) x'' = (C_D + C_E)/R - (H_D + H_E); substitute (35), move m_p x''
    rhs_27 = (C_D + C_E) / R - sum_h
    lhs_coeff = 2 * wheel + m_p
    my_rhs = sp.expand(rhs_27 + m_p * d2(x))
    assert zero(my_rhs - ((C_D + C_E) / R - m_p * l * sp.cos(th) * d2(th)
                          + m_p * l * sp.sin(th) * d1(th) ** 2))
    # the printed Eq. (41), transcribed from the thesis
    printed_lhs = (m_p + 2 * m_r + 2 * J_r / R**2) * d2(x)
    printed_rhs = (-m_p * l * sp.cos(th) * d2(th) - m_p * l * sp.sin(th) * d1(th) ** 2
                   + (C_D + C_E) / R)
    assert zero(printed_lhs - lhs_coeff * d2(x))
    centripetal = m_p * l * sp.sin(th) * d1(th) ** 2
    assert zero(printed_rhs - my_rhs - (-2 * centripetal))
    # the package agrees: its transcription and its step give exactly this
    c = checks[41]
    assert zero(c.printed.lhs - printed_lhs) and zero(c.printed.rhs - printed_rhs)
    # residual = lhs - rhs, so printed minus derived residual is -(printed rhs - derived rhs)
    assert zero(symbolic.residual(c.printed) - symbolic.residual(c.from_printed) - 2 * centripetal)
    assert zero(symbolic.residual(c.from_printed) - (printed_lhs - my_rhs))


def test_eq44_corrected_has_plus_centripetal(derived):
    my44 = sp.Eq((m_p + 2 * m_r + 2 * J_r / R**2) * d2(x),
                 -m_p * l * sp.cos(th) * d2(th) + m_p * l * sp.sin(th) * d1(th) ** 2 + 2 * T_r / R)
    assert symbolic.scale_factor(derived[44], my44, twip.UNKNOWNS) == 1
    assert not symbolic.equivalent(twip.PUBLISHED[44], my44, twip.UNKNOWNS)


def test_eq58_discrepancy_is_2_E_s2_Theta(checks):
    # Laplace transform of Eq. (56), D x'' = -E theta'' + 2 T_r, zero initial conditions
    my_lhs, my_rhs = D * s**2 * X, -E * s**2 * Theta + 2 * T_s
    printed_lhs, printed_rhs = D * s**2 * X, E * s**2 * Theta + 2 * T_s   # as printed
    assert zero(printed_rhs - my_rhs - 2 * E * s**2 * Theta)
    assert zero((printed_lhs - printed_rhs) - (my_lhs - my_rhs) + 2 * E * s**2 * Theta)
    c = checks[58]
    assert zero(c.printed.lhs - printed_lhs) and zero(c.printed.rhs - printed_rhs)
    assert zero(c.derived.lhs - my_lhs) and zero(c.derived.rhs - my_rhs)
    # exact residual difference, printed minus derived
    assert zero(symbolic.residual(c.printed) - symbolic.residual(c.derived) + 2 * E * s**2 * Theta)


def test_eq13_ratio_is_30_over_pi_squared(checks):
    printed = N_rpm * 60 / (2 * sp.pi) * k_b              # Eq. (13) as printed
    mine = k_b * (2 * sp.pi * N_rpm / 60)                 # Eq. (6) with theta_m' = 2 pi N / 60
    assert sp.simplify(printed / mine - (30 / sp.pi) ** 2) == 0
    c = checks[13]
    assert c.printed.lhs == V_b and c.derived.lhs == V_b
    assert sp.simplify(c.printed.rhs / c.derived.rhs - (30 / sp.pi) ** 2) == 0
    assert sp.simplify(c.derived.rhs - mine) == 0


def test_eq15_ratio_is_N_g_squared(checks):
    # ideal gearbox: power in = power out, torque out = N_g torque in (Eq. (10))
    T_m, w_m, w_out = sp.symbols("T_m w_m w_out")
    w_out_sol = sp.solve(sp.Eq(N_g * T_m * w_out, T_m * w_m), w_out)[0]
    assert sp.simplify(w_out_sol - w_m / N_g) == 0
    mine = R * d1(theta_m) / N_g
    printed = N_g * d1(theta_m) * R
    assert sp.simplify(printed / mine - N_g**2) == 0
    c = checks[15]
    assert c.printed.lhs == d1(x) and c.derived.lhs == d1(x)
    assert sp.simplify(c.printed.rhs / c.derived.rhs - N_g**2) == 0
    assert sp.simplify(c.derived.rhs - mine) == 0


def test_eq16_eq17_corrected_forms(derived):
    assert zero(derived[16].rhs - N_g * d1(x) / R)
    assert derived[17].lhs == T_r_motor
    assert zero(derived[17].rhs - (N_g * k_t / R_a * V_a - N_g**2 * k_t * k_b / (R_a * R) * d1(x)))


# ---------------------------------------------------------------- transfer functions
def _my_tf(e_sign: int, reference: str, quantity: str) -> sp.Expr:
    """Eliminate the torque between my transcription of Eqs. (57) and (58)
    (``e_sign=-1``: (58) as printed, ``+1``: corrected) for a given input."""
    U = sp.Symbol("U_in")
    th_s, tq = sp.symbols("Th_s Tq_s")
    if reference == "ground":
        x_of = R * U / s if quantity == "wheel-rate" else U / s
    else:
        phi = U / s if quantity == "wheel-rate" else U / (R * s)
        x_of = R * (phi + th_s)
    eq57 = sp.Eq(A * s**2 * th_s, B * th_s - C * s**2 * x_of - 2 * tq)
    eq58 = sp.Eq(D * s**2 * x_of, (-e_sign) * E * s**2 * th_s + 2 * tq)
    sol = sp.solve([eq57, eq58], [th_s, tq], dict=True)[0]
    return sp.factor(sol[th_s] / U)


HAND = {
    ("published", "ground", "wheel-rate"): -(C + D) * R * s / ((A - E) * s**2 - B),       # Eq. (61)
    ("published", "ground", "displacement-rate"): -(C + D) * s / ((A - E) * s**2 - B),    # Eq. (60)
    ("corrected", "ground", "wheel-rate"): -(C + D) * R * s / ((A + E) * s**2 - B),
    ("corrected", "ground", "displacement-rate"): -(C + D) * s / ((A + E) * s**2 - B),
    ("corrected", "chassis", "wheel-rate"): -(C + D) * R * s / ((A + E + (C + D) * R) * s**2 - B),
    # the input is R phi', so the wheel-rate function divided by R
    ("corrected", "chassis", "displacement-rate"): -(C + D) * s / ((A + E + (C + D) * R) * s**2 - B),
    ("published", "chassis", "wheel-rate"): -(C + D) * R * s / ((A - E + (C + D) * R) * s**2 - B),
    ("published", "chassis", "displacement-rate"): -(C + D) * s / ((A - E + (C + D) * R) * s**2 - B),
}


@pytest.mark.parametrize("key", list(HAND))
def test_hand_formula_matches_own_elimination(key):
    form, ref, qty = key
    assert sp.cancel(_my_tf(-1 if form == "published" else 1, ref, qty) - HAND[key]) == 0


@pytest.mark.parametrize("key", list(HAND))
def test_transfer_function_matches_hand_formula(key):
    form, ref, qty = key
    got = twip.transfer_function(form, input_reference=ref, input_quantity=qty)
    assert sp.cancel(got - HAND[key]) == 0


def test_displacement_rate_is_wheel_rate_over_R():
    for form in ("published", "corrected"):
        for ref in ("ground", "chassis"):
            w = twip.transfer_function(form, ref, "wheel-rate")
            d = twip.transfer_function(form, ref, "displacement-rate")
            assert sp.cancel(w / d - R) == 0


def test_published_tf_is_not_corrected_tf():
    pub = twip.transfer_function("published", "ground")
    cor = twip.transfer_function("corrected", "ground")
    assert sp.cancel(pub - cor) != 0


@pytest.mark.parametrize("key", [("published", "ground", "wheel-rate"),
                                 ("corrected", "ground", "wheel-rate"),
                                 ("corrected", "chassis", "wheel-rate"),
                                 ("corrected", "chassis", "displacement-rate")])
def test_transfer_function_not_compact(key):
    form, ref, qty = key
    got = twip.transfer_function(form, ref, qty, compact=False)
    assert not got.free_symbols & {A, B, C, D, E}
    assert sp.cancel(got - HAND[key].subs(MY_COMPACT)) == 0


def test_eq60_61_derived_use_A_plus_E(derived):
    assert sp.cancel(derived[60].rhs - HAND[("corrected", "ground", "displacement-rate")]) == 0
    assert sp.cancel(derived[61].rhs - HAND[("corrected", "ground", "wheel-rate")]) == 0


# ---------------------------------------------------------------- symbolic helpers
Y_t = sp.Function("y", real=True)(t)
U_t = sp.Function("u", real=True)(t)
a_par = sp.Symbol("a_par", positive=True)


def test_equivalent_accepts_scaled_and_rearranged():
    e1 = sp.Eq(d2(Y_t) + 3 * d1(Y_t), U_t - 2 * Y_t)
    e2 = sp.Eq(-7 * U_t, -7 * d2(Y_t) - 21 * d1(Y_t) - 14 * Y_t)  # x(-7), sides swapped
    assert symbolic.equivalent(e1, e2, (t, Y_t, U_t))
    # residual(e2) = -7 u + 7 y'' + 21 y' + 14 y = 7 residual(e1)
    assert symbolic.scale_factor(e2, e1, (t, Y_t, U_t)) == 7
    # a scale by a parameter (not an unknown) is still equivalent
    e3 = sp.Eq(a_par * d2(Y_t), a_par * (U_t - 2 * Y_t - 3 * d1(Y_t)))
    assert symbolic.scale_factor(e3, e1, (t, Y_t, U_t)) == a_par


def test_equivalent_accepts_trig_identity():
    e1 = sp.Eq(d2(Y_t), sp.sin(Y_t) ** 2)
    e2 = sp.Eq(d2(Y_t) + sp.cos(Y_t) ** 2, 1)
    assert symbolic.equivalent(e1, e2, (t, Y_t))


def test_equivalent_rejects_sign_change():
    e1 = sp.Eq(d2(Y_t), -3 * d1(Y_t) - 2 * Y_t + U_t)
    e2 = sp.Eq(d2(Y_t), -3 * d1(Y_t) + 2 * Y_t + U_t)
    assert not symbolic.equivalent(e1, e2, (t, Y_t, U_t))
    assert symbolic.scale_factor(e1, e2, (t, Y_t, U_t)) is None


def test_equivalent_rejects_ratio_depending_on_unknown():
    e1 = sp.Eq(d2(Y_t), Y_t)
    e2 = sp.Eq(Y_t * d2(Y_t), Y_t**2)   # e1 times y(t)
    assert not symbolic.equivalent(e1, e2, (t, Y_t))
    q = sp.Symbol("q")
    e3 = sp.Eq(d2(Y_t), q)
    e4 = sp.Eq(q * d2(Y_t), q**2)        # e3 times q
    assert not symbolic.equivalent(e3, e4, (t, Y_t, q))
    # ... the same ratio is accepted when q is a parameter, not an unknown
    assert symbolic.scale_factor(e4, e3, (t, Y_t)) == q


def test_laplace_of_simple_ode():
    Ys, Us = sp.symbols("Y_s U_s")
    eq = sp.Eq(d2(Y_t) + 3 * d1(Y_t) + 2 * Y_t, 5 * U_t)
    out = symbolic.laplace_of_equation(eq, t, s, {Y_t: Ys, U_t: Us})
    assert sp.expand(out.lhs - out.rhs - ((s**2 + 3 * s + 2) * Ys - 5 * Us)) == 0
    assert sp.cancel(sp.solve(out, Ys)[0] / Us - 5 / ((s + 1) * (s + 2))) == 0


def test_laplace_raises_on_nonlinear_term():
    Ys = sp.Symbol("Y_s")
    with pytest.raises(ValueError, match="not linear"):
        symbolic.laplace_of_equation(sp.Eq(d2(Y_t), sp.sin(Y_t)), t, s, {Y_t: Ys})


# ---------------------------------------------------------------- bad arguments
def test_transfer_function_bad_form():
    with pytest.raises(ValueError, match="form"):
        twip.transfer_function(form="x")


def test_transfer_function_bad_reference():
    with pytest.raises(ValueError, match="input_reference"):
        twip.transfer_function(input_reference="wheel")


def test_transfer_function_bad_quantity():
    with pytest.raises(ValueError, match="input_quantity"):
        twip.transfer_function(input_quantity="bogus")


def test_follows_from_printed_bad_number():
    with pytest.raises(ValueError, match="number"):
        twip.follows_from_printed(3)


def test_follows_from_printed_matches_check(checks):
    assert symbolic.equivalent(twip.follows_from_printed(41), checks[41].from_printed, twip.UNKNOWNS)
