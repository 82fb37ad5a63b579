"""The discrete PID: the SymPy derivation (coursekit.design.discretization), the coefficients
and the discrete form of coursekit.design.pid.PID checked against it and against python-control."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest
import sympy as sp

from coursekit.design.discretization import (
    THESIS_EQ102,
    THESIS_GAINS,
    THESIS_SAMPLE_TIME,
    check_thesis_equations,
    derive_difference_equation,
)
from coursekit.design.pid import PID, pid_coefficients

GAINS = (9.7289, 0.9549, 1.7924)  # cintra2021 Eqs. (86)-(88)


@pytest.fixture(scope="module")
def derivation():
    return derive_difference_equation()


@pytest.fixture(scope="module")
def checks():
    return {(c.where, c.quantity): c for c in check_thesis_equations()}


# -- the derivation ---------------------------------------------------------
def test_derived_coefficients_equal_the_closed_form(derivation):
    sy = derivation.symbols
    Kp, Ki, Kd, T = sy["K_p"], sy["K_i"], sy["K_d"], sy["T"]
    assert sp.simplify(derivation.a - (Kp + Ki * T / 2 + Kd / T)) == 0
    assert sp.simplify(derivation.b - (-Kp + Ki * T / 2 - 2 * Kd / T)) == 0
    assert sp.simplify(derivation.c - Kd / T) == 0


def test_every_step_of_the_derivation_is_the_same_controller(derivation):
    sy = derivation.symbols
    z, zi = sy["z"], sy["z_inv"]
    direct = derivation.controller_z
    assert sp.simplify(derivation.controller_z_rational - direct) == 0
    assert sp.simplify(derivation.controller_z_inverse.subs(zi, 1 / z) - direct) == 0
    assert sp.simplify(derivation.numerator / derivation.denominator - direct) == 0
    assert sp.expand(derivation.denominator - (z**2 - z)) == 0
    # the difference equation, with coefficients read off, is the same recursion
    u, e, k = sy["u"], sy["e"], sy["k"]
    rhs = derivation.difference_equation.rhs
    expected = u(k - 1) + derivation.a * e(k) + derivation.b * e(k - 1) + derivation.c * e(k - 2)
    assert sp.simplify(rhs - expected) == 0
    assert len(derivation.steps) >= 8


def test_derived_controller_is_the_continuous_pid_as_T_goes_to_zero(derivation):
    # substitute z = e^{sT} and let T -> 0: the discretized controller tends to C(s)
    sy = derivation.symbols
    s, z, T = sp.Symbol("s"), sy["z"], sy["T"]
    limit = sp.limit(derivation.controller_z.subs(z, sp.exp(s * T)), T, 0)
    assert sp.simplify(limit - derivation.continuous) == 0


def test_pid_coefficients_agree_with_the_symbolic_derivation(derivation):
    sy = derivation.symbols
    f = sp.lambdify((sy["K_p"], sy["K_i"], sy["K_d"], sy["T"]), [derivation.a, derivation.b, derivation.c])
    rng = np.random.default_rng(1)
    for kp, ki, kd, T in rng.uniform([-5, -5, -5, 1e-4], [5, 5, 5, 0.5], size=(20, 4)):
        assert np.allclose(pid_coefficients(kp, ki, kd, T), f(kp, ki, kd, T), rtol=1e-13, atol=1e-12)


def test_pid_coefficients_thesis_values():
    a, b, c = pid_coefficients(*GAINS, 0.005)
    assert a == pytest.approx(9.7289 + 0.9549 * 0.0025 + 1.7924 / 0.005, rel=1e-15)
    assert (a, b, c) == pytest.approx((368.2112873, -726.6865128, 358.48), abs=1e-6)
    # sum a + b + c is the integral increment Ki*T; a - c is Kp + Ki*T/2
    assert a + b + c == pytest.approx(0.9549 * 0.005, rel=1e-9)


# -- the thesis's printed equations ---------------------------------------
@pytest.mark.parametrize("where", ["Eq. (90)", "Eq. (91)", "Eq. (92)", "Eq. (93)", "Eq. (94)",
                                   "Eq. (95)", "Eq. (96)", "Eq. (97)", "Eq. (98)",
                                   "Eqs. (99)-(100)", "Eq. (101)"])
def test_thesis_symbolic_equations_follow_from_the_approximations(checks, where):
    found = [c for (w, _q), c in checks.items() if w == where]
    assert len(found) == 1
    assert found[0].matches, (where, found[0].difference)
    assert found[0].difference == 0


def test_thesis_eq93_note_records_the_misplaced_factor(checks):
    (c93,) = [c for (w, _q), c in checks.items() if w == "Eq. (93)"]
    assert "z^{-2}/z^{-2}" in c93.note


def test_thesis_eq102_agrees_to_rounding_of_the_gains(checks):
    rows = {q[0]: c for (w, q), c in checks.items() if w == "Eq. (102)"}
    assert set(rows) == {"a", "b", "c"}
    # b agrees at its printed precision; a and c are one unit high in the last printed digit
    assert rows["b"].matches
    assert not rows["a"].matches and not rows["c"].matches
    for name, row in rows.items():
        assert row.published == THESIS_EQ102[name]
        assert abs(row.difference) <= 0.014
        assert abs(row.difference / row.derived) < 3e-5
    # c = Kd/T printed as 358.49 needs Kd >= 1.792425: Eq. (88) prints 1.7924
    assert THESIS_EQ102["c"] * THESIS_SAMPLE_TIME > THESIS_GAINS["kd"]


# -- the discrete PID -----------------------------------------------------------
def _error_sequence(n: int = 300, seed: int = 3) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.cumsum(rng.normal(size=n)) * 0.01 + rng.normal(size=n) * 0.1


def test_discrete_pid_matches_forced_response_of_its_transfer_function():
    T = 0.005
    pid = PID(*GAINS, sample_time=T)
    e = _error_sequence()
    u = np.array([pid.update(ek, 0.0) for ek in e])  # r = e, y = 0 -> error e
    tf = pid.discrete_transfer_function()
    assert isinstance(tf, control.TransferFunction)
    assert tf.dt == T
    t = np.arange(e.size) * T
    u_ref = control.forced_response(tf, T=t, U=e).outputs
    assert np.max(np.abs(u - u_ref)) <= 1e-9 * np.max(np.abs(u))


def test_discrete_pid_matches_the_difference_equation_written_out(derivation):
    T = 0.01
    kp, ki, kd = 2.0, 3.0, 0.05
    sy = derivation.symbols
    a, b, c = (float(x.subs({sy["K_p"]: kp, sy["K_i"]: ki, sy["K_d"]: kd, sy["T"]: T}))
               for x in derivation.coefficients())
    e = _error_sequence(200, seed=5)
    u_direct = np.zeros(e.size)
    for k in range(e.size):
        prev_u = u_direct[k - 1] if k >= 1 else 0.0
        e1 = e[k - 1] if k >= 1 else 0.0
        e2 = e[k - 2] if k >= 2 else 0.0
        u_direct[k] = prev_u + a * e[k] + b * e1 + c * e2
    pid = PID(kp, ki, kd, sample_time=T)
    u = np.array([pid.update_error(ek) for ek in e])
    assert np.allclose(u, u_direct, rtol=1e-12, atol=1e-12)


def test_tustin_pi_plus_backward_euler_d_is_the_controller():
    """PI part sampled with 'tustin', D part with 'backward_diff': their sum is the discrete PID."""
    T = 0.005
    kp, ki, kd = GAINS
    pi = control.sample_system(control.tf([kp, ki], [1, 0]), T, method="tustin")
    # Kd*s is improper, which sample_system refuses; backward_diff is the substitution
    # s -> (z-1)/(Tz), so sample 1/s and invert: Kd / (T z/(z-1)) = Kd (z-1)/(T z).
    integ = control.sample_system(control.tf([1], [1, 0]), T, method="backward_diff")
    assert np.allclose(np.polyval(integ.num[0][0], 2.0) / np.polyval(integ.den[0][0], 2.0), T * 2 / (2 - 1))
    d_part = kd * control.tf(integ.den[0][0], integ.num[0][0], T)
    total = pi + d_part
    pid_tf = PID(kp, ki, kd, sample_time=T).discrete_transfer_function()
    for zval in (0.3 + 0.4j, 2.0, -0.7, np.exp(0.9j), 1.5 - 2j):
        assert complex(total(zval)) == pytest.approx(complex(pid_tf(zval)), rel=1e-10)
    # and the responses to the same error sequence agree
    e = _error_sequence(200, seed=7)
    t = np.arange(e.size) * T
    u1 = control.forced_response(total, T=t, U=e).outputs
    u2 = control.forced_response(pid_tf, T=t, U=e).outputs
    assert np.max(np.abs(u1 - u2)) <= 1e-8 * np.max(np.abs(u2))


MODES = ["clamp-stored-output", "conditional-integration"]


@pytest.mark.parametrize("mode", MODES)
def test_both_modes_are_the_difference_equation_without_limits(mode):
    T = 0.005
    e = _error_sequence(300, seed=11)
    ref = PID(*GAINS, sample_time=T).discrete_transfer_function()
    u_ref = control.forced_response(ref, T=np.arange(e.size) * T, U=e).outputs
    pid = PID(*GAINS, sample_time=T, anti_windup=mode)
    u = np.array([pid.update_error(ek) for ek in e])
    assert np.max(np.abs(u - u_ref)) <= 1e-9 * np.max(np.abs(u_ref))


@pytest.mark.parametrize("mode", MODES)
def test_integral_does_not_wind_up(mode):
    """After a long saturation, the output leaves it on the sample the error changes sign."""
    T, kp, ki, kd = 0.01, 1.0, 20.0, 0.01
    pid = PID(kp, ki, kd, sample_time=T, u_min=-1.0, u_max=1.0, anti_windup=mode)
    errors = 0.5 + 0.001 * np.arange(400)  # positive and growing: saturated throughout
    outputs = [pid.update_error(ek) for ek in errors]
    assert all(u == 1.0 for u in outputs[-300:])  # saturated for the last 3 s
    u_next = pid.update_error(-0.1)
    assert u_next < 1.0
    # a PID without anti-windup (integral unlimited, output clipped) stays saturated
    integral, e_prev = 0.0, 0.0
    for ek in errors:
        integral += ki * T * (ek + e_prev) / 2.0
        e_prev = ek
    naive = kp * -0.1 + integral + ki * T * (-0.1 + e_prev) / 2.0 + kd * (-0.1 - e_prev) / T
    assert integral > 10.0 and naive > 1.0


def test_clamped_velocity_form_forgets_proportional_and_derivative_parts():
    """The documented price of "clamp-stored-output": a step error that saturates the
    output throws it to the opposite limit on the next sample (thesis gains, 5 ms)."""
    T = 0.005
    vel = PID(*GAINS, sample_time=T, u_min=-1.0, u_max=1.0)
    cond = PID(*GAINS, sample_time=T, u_min=-1.0, u_max=1.0, anti_windup="conditional-integration")
    u_vel = [vel.update(0.5, 0.0) for _ in range(400)]
    u_cond = [cond.update(0.5, 0.0) for _ in range(400)]
    a, b, c = vel.coefficients
    assert u_vel[0] == 1.0
    assert u_vel[1] == -1.0  # 1 + (a + b) * 0.5 is far below -1
    # from there only the integral climbs back, K_i T e per sample
    assert u_vel[2] - u_vel[1] == pytest.approx((a + b + c) * 0.5, rel=1e-9)
    assert u_vel[-1] < 0.0  # still of the wrong sign after 2 s of positive error
    assert all(u == 1.0 for u in u_cond)  # position form: stays saturated, integral frozen
    assert cond.integral == pytest.approx(0.0, abs=0.01)


def test_anti_windup_mode_is_validated():
    with pytest.raises(ValueError, match="anti_windup"):
        PID(*GAINS, sample_time=0.005, anti_windup="none")  # type: ignore[arg-type]


def test_limits_clip_the_output():
    pid = PID(1.0, 0.0, 0.0, sample_time=0.1, u_min=-0.2, u_max=0.3)
    assert pid.update(10.0, 0.0) == 0.3
    pid.reset()
    assert pid.update(-10.0, 0.0) == -0.2


def test_reset_forgets_the_past():
    pid = PID(*GAINS, sample_time=0.005)
    first = [pid.update(1.0, 0.2 * k) for k in range(5)]
    pid.reset()
    assert pid.state == (0.0, 0.0, 0.0)
    again = [pid.update(1.0, 0.2 * k) for k in range(5)]
    assert first == again


@pytest.mark.parametrize("bad", [0.0, -0.005, math.nan, math.inf, -math.inf])
def test_sample_time_must_be_positive_and_finite(bad):
    with pytest.raises(ValueError, match="sample_time"):
        PID(*GAINS, sample_time=bad)
    with pytest.raises(ValueError, match="sample_time"):
        pid_coefficients(*GAINS, bad)


@pytest.mark.parametrize("name", ["kp", "ki", "kd"])
@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_gains_must_be_finite(name, bad):
    gains = dict(kp=1.0, ki=1.0, kd=1.0)
    gains[name] = bad
    with pytest.raises(ValueError, match=name):
        PID(sample_time=0.01, **gains)
    with pytest.raises(ValueError, match=name):
        pid_coefficients(sample_time=0.01, **gains)


def test_negative_gains_are_allowed():
    assert PID(-1.0, -2.0, -0.1, sample_time=0.01).coefficients[2] == pytest.approx(-10.0)


@pytest.mark.parametrize("lo, hi", [(1.0, 1.0), (2.0, -2.0), (math.nan, 1.0), (0.0, math.nan)])
def test_limits_must_be_ordered(lo, hi):
    with pytest.raises(ValueError, match="u_m"):
        PID(*GAINS, sample_time=0.005, u_min=lo, u_max=hi)


def test_assignment_is_validated_too():
    pid = PID(*GAINS, sample_time=0.005, u_min=-1.0, u_max=1.0)
    with pytest.raises(ValueError, match="sample_time"):
        pid.sample_time = 0.0
    with pytest.raises(ValueError, match="kd"):
        pid.kd = math.nan
    with pytest.raises(ValueError, match="u_min"):
        pid.u_min = 5.0
    pid.kp = 2.0
    assert pid.coefficients[0] == pytest.approx(2.0 + 0.9549 * 0.0025 + 1.7924 / 0.005)


def test_bad_reference_or_measurement():
    pid = PID(*GAINS, sample_time=0.005)
    with pytest.raises(ValueError, match="measurement"):
        pid.update(1.0, math.nan)
    with pytest.raises(ValueError, match="reference"):
        pid.update(math.nan, 0.0)


# -- chapter 6's figures, legible on a phone, no collisions (issue 22) -------------------------
@pytest.fixture(scope="module")
def chapter6():
    """The figures' data as chapter 6 builds them."""
    from coursekit.plants import PROPELLER, ROBOT
    from coursekit.studies.discrete_pid import (PROPELLER_PID, THESIS_PID, appendix_ix_loop, continuous_loop,
                                                twip_thesis_loop)
    from coursekit.studies.sample_time import (propeller_rate_choice, propeller_study, settling_time_curve,
                                               twip_sample_time_study)

    versions = ("published", "sign-corrected", "hardware-input", "corrected")
    prop = PROPELLER.transfer_function("printed")
    choice = propeller_rate_choice()
    return {
        "cont": continuous_loop(ROBOT.transfer_function("published"), THESIS_PID, t_final=1.0),
        "disc": twip_thesis_loop("published", 0.005),
        "app": appendix_ix_loop(),
        "studies": {v: twip_sample_time_study(v) for v in versions},
        "pstudy": propeller_study((0.005, 0.010, choice.chosen, 0.050, choice.rule_of_thumb)),
        "curve": settling_time_curve(prop, PROPELLER_PID, np.geomspace(0.005, 0.3, 36), t_final=30.0),
        "pcont": continuous_loop(prop, PROPELLER_PID, t_final=30.0, n_points=30001),
        "chosen": choice.chosen,
    }


def _problems(fig):
    from coursekit.views.figure_log import problems_of

    assert fig.get_size_inches()[0] <= 4.8                           # one column
    return problems_of(fig)


def test_figure_radius_reads_on_a_phone(chapter6):
    from coursekit.views.figures.discrete_pid import figure_radius

    fig = figure_radius(chapter6["studies"], title="Thesis PID (Eqs. (86)-(88)) with a zero-order hold")
    assert _problems(fig) == []


def test_figure_growth_stacks_one_panel_per_plant_and_reads_on_a_phone(chapter6):
    from coursekit.views.figures.discrete_pid import figure_growth

    fig = figure_growth(chapter6["studies"])
    assert [ax.get_title() for ax in fig.axes] == list(chapter6["studies"])
    assert len({round(ax.get_position().x0, 3) for ax in fig.axes}) == 1  # one column
    assert _problems(fig) == []


@pytest.mark.parametrize("with_tustin", [False, True])
def test_figure_discrete_vs_continuous_reads_on_a_phone(chapter6, with_tustin):
    from coursekit.views.figures.discrete_pid import figure_discrete_vs_continuous

    fig = figure_discrete_vs_continuous(chapter6["cont"], chapter6["disc"],
                                        tustin=chapter6["app"] if with_tustin else None)
    assert _problems(fig) == []


def test_figure_propeller_reads_on_a_phone(chapter6):
    from coursekit.views.figures.discrete_pid import figure_propeller

    fig = figure_propeller(chapter6["pstudy"], chapter6["curve"], chapter6["pcont"], chapter6["chosen"])
    assert _problems(fig) == []
