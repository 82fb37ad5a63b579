"""coursekit.design.lqr: pole placement, LQR, Kalman filter and observer on the robot (issue 11, item 4).

Every design is checked by a route other than the one that made it: closed-loop
eigenvalues recomputed here, the Riccati equations' residuals, SciPy's solvers,
python-control's ``dlqe``, and simulations of the estimator's error and of the
example's law on the nonlinear twin body.

The worked example (:func:`coursekit.design.lqr.example_robot_lqr`) prints its
gains and poles with ``print(example_robot_lqr().summary())``; run this file with
``pytest -s`` to see them (:func:`test_example_summary_shows_the_design`).
"""

from __future__ import annotations

import math

import control
import numpy as np
import pytest
from scipy import linalg

from coursekit.design import lqr
from coursekit.models import twip_statespace as ts
from coursekit.sim.body import body_for
from coursekit.sim.twin import corrected_params
from coursekit.sources import cintra2021

T5 = cintra2021.SECTION_5_4_SAMPLE_TIME.value
#: weights of the tests (Bryson's rule with the example's maxima but a gentler motor)
Q = np.diag([1 / math.radians(10) ** 2, 1 / 2 ** 2, 1 / 0.5 ** 2, 1 / 10 ** 2])
R = np.array([[1 / 100.0 ** 2]])


@pytest.fixture(scope="module")
def sys():
    return ts.state_space(corrected_params())


@pytest.fixture(scope="module")
def measured():
    return ts.state_space(corrected_params(), outputs="tilt-and-wheel-angle")


#: the IMU's tilt noise (0.5 deg) and the step count's quantisation (a full step, 1.8 deg)
NOISE = np.diag([math.radians(0.5) ** 2, (math.radians(cintra2021.EQ18_STEP_ANGLE.value) / math.sqrt(12)) ** 2])
DISTURBANCE = np.diag([1e-8, 1e-4, 1e-8, 1e-4])


def _care(A, B, P, Qm, Rm):
    return A.T @ P + P @ A - P @ B @ np.linalg.solve(Rm, B.T @ P) + Qm


def _dare(A, B, P, Qm, Rm):
    return A.T @ P @ A - P - A.T @ P @ B @ np.linalg.solve(Rm + B.T @ P @ B, B.T @ P @ A) + Qm


# --------------------------------------------------------------------------- LQR
def test_continuous_lqr_is_stable_and_solves_the_care(sys):
    d = lqr.lqr_gains(sys, Q, R)
    assert d.method == "lqr" and d.domain == "s" and d.sample_time is None
    eig = np.linalg.eigvals(sys.A - sys.B @ d.K)
    assert np.all(eig.real < 0)
    np.testing.assert_allclose(np.sort_complex(eig), np.sort_complex(d.poles), rtol=1e-10)
    P = linalg.solve_continuous_are(sys.A, sys.B, Q, R)
    assert np.linalg.norm(_care(sys.A, sys.B, d.P, Q, R)) / np.linalg.norm(Q) < 1e-8
    np.testing.assert_allclose(d.K, np.linalg.solve(R, sys.B.T @ P), rtol=1e-8)
    assert d.riccati_residual() < 1e-8
    np.testing.assert_array_equal(d.Q, Q)


def test_discrete_lqr_is_stable_and_solves_the_dare(sys):
    d = lqr.dlqr_gains(sys, Q, R, T5)
    assert d.domain == "z" and d.sample_time == T5
    Ad, Bd = d.sys.A, d.sys.B
    np.testing.assert_allclose(Ad, linalg.expm(sys.A * T5), rtol=1e-10, atol=1e-12)
    assert np.all(np.abs(np.linalg.eigvals(Ad - Bd @ d.K)) < 1)
    P = linalg.solve_discrete_are(Ad, Bd, Q, R)
    assert np.linalg.norm(_dare(Ad, Bd, d.P, Q, R)) / np.linalg.norm(P) < 1e-8
    np.testing.assert_allclose(d.K, np.linalg.solve(R + Bd.T @ P @ Bd, Bd.T @ P @ Ad), rtol=1e-8)
    assert d.riccati_residual() < 1e-8
    assert d.state_names == ("tilt", "tilt_rate", "wheel_angle", "wheel_rate")


def test_the_residual_can_fail(sys):
    d = lqr.lqr_gains(sys, Q, R)
    wrong = lqr.StateFeedbackDesign("lqr", 1.1 * d.K, d.poles, "s", None, sys, Q=Q, R=R, P=d.P)
    assert wrong.riccati_residual() > 1e-3
    assert math.isnan(lqr.place_gains(sys, [-3, -4, -5, -6]).riccati_residual())


def _closed_loop_integrals(A, B, K, x0):
    """``(J, integral tilt^2, integral u^2)`` from ``x0`` with ``u = -K x`` (Lyapunov equations)."""
    Acl = A - B @ K

    def integral(M):
        return float(x0 @ linalg.solve_continuous_lyapunov(Acl.T, -M) @ x0)
    return integral, integral(np.outer([1, 0, 0, 0], [1, 0, 0, 0])), integral(K.T @ K)


def test_a_heavier_tilt_weight_trades_effort_for_uprightness(sys):
    """Raising q_tilt: the total optimal cost grows (P is monotone in Q), the tilt's own
    integral falls and the wheel-acceleration effort grows."""
    x0 = np.array([math.radians(5), 0, 0, 0])
    rows = []
    for factor in (1, 10, 100, 1000):
        Qk = Q.copy()
        Qk[0, 0] *= factor
        d = lqr.lqr_gains(sys, Qk, R)
        integral, tilt2, effort = _closed_loop_integrals(sys.A, sys.B, d.K, x0)
        J = float(x0 @ d.P @ x0)
        assert J == pytest.approx(integral(Qk + d.K.T @ R @ d.K), rel=1e-8)   # J = x0' P x0
        rows.append((J, tilt2, effort))
    J, tilt2, effort = map(np.array, zip(*rows))
    assert np.all(np.diff(J) > 0) and np.all(np.diff(tilt2) < 0) and np.all(np.diff(effort) > 0)


def test_discrete_gains_tend_to_the_continuous_ones(sys):
    """With the same Q, R per sample, K_d(T) -> K_c at first order in T; log(z)/T -> s."""
    c = lqr.lqr_gains(sys, Q, R)
    gaps = []
    for T in (1e-2, 1e-3, 1e-4):
        d = lqr.dlqr_gains(sys, Q, R, T)
        gap = lqr.gain_gap(d, c)
        assert gap["gain"] == pytest.approx(np.linalg.norm(d.K - c.K) / np.linalg.norm(c.K), rel=1e-12)
        gaps.append(gap)
    g = [x["gain"] for x in gaps]
    assert g[0] > g[1] > g[2] and g[2] < 5e-3
    assert 5 < g[0] / g[1] < 20 and 5 < g[1] / g[2] < 20          # first order
    p = [x["poles"] for x in gaps]
    assert p[0] > p[1] > p[2] and p[2] < 1e-4


# --------------------------------------------------------------------------- pole placement
@pytest.mark.parametrize("discrete", [False, True])
def test_place_puts_the_poles_where_asked(sys, discrete):
    target = np.array([-4, -6, -8 + 3j, -8 - 3j])
    plant = control.sample_system(sys, T5) if discrete else sys
    poles = np.exp(target * T5) if discrete else target
    d = lqr.place_gains(plant, poles)
    eig = np.linalg.eigvals(plant.A - plant.B @ d.K)
    np.testing.assert_allclose(np.sort_complex(eig), np.sort_complex(poles), rtol=1e-8, atol=1e-10)
    assert d.domain == ("z" if discrete else "s") and d.sample_time == (T5 if discrete else None)
    np.testing.assert_allclose(np.sort_complex(d.requested_poles), np.sort_complex(poles))


# --------------------------------------------------------------------------- estimators
def _simulate_estimator(est, x0, xhat0, steps=400):
    """Plant and current-form estimator, noise-free, under a known input: the error norms."""
    Ad, Bd, C = est.sys.A, est.sys.B, est.sys.C
    x, xhat = np.array(x0, float), np.array(xhat0, float)
    errors = []
    for k in range(steps):
        u = 5.0 * math.sin(0.05 * k)
        x = Ad @ x + Bd[:, 0] * u
        prior = Ad @ xhat + Bd[:, 0] * u
        xhat = prior + est.L @ (C @ x - C @ prior)
        errors.append(np.linalg.norm(x - xhat))
    return np.array(errors)


def test_kalman_gain_is_the_steady_filter_and_its_error_decays(measured):
    est = lqr.kalman_gain(measured, DISTURBANCE, NOISE, T5)
    Ad, C = est.sys.A, est.sys.C
    err_poles = np.linalg.eigvals(Ad - est.L @ C @ Ad)
    assert np.all(np.abs(err_poles) < 1)
    np.testing.assert_allclose(np.sort_complex(err_poles), np.sort_complex(est.poles), rtol=1e-10)
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals((np.eye(4) - est.L @ C) @ Ad)),
                               np.sort_complex(err_poles), rtol=1e-10)
    L_pred, P, _ = control.dlqe(Ad, np.eye(4), C, DISTURBANCE, NOISE)
    np.testing.assert_allclose(est.predictor_gain, L_pred, rtol=1e-7, atol=1e-12)
    np.testing.assert_allclose(est.P, P, rtol=1e-7, atol=1e-14)
    res = Ad @ P @ Ad.T - P - Ad @ P @ C.T @ np.linalg.solve(C @ P @ C.T + NOISE, C @ P @ Ad.T) + DISTURBANCE
    assert np.linalg.norm(res) / np.linalg.norm(P) < 1e-8
    errors = _simulate_estimator(est, [0.05, 0, 0.2, 0], [0, 0, 0, 0])
    assert errors[-1] < 1e-3 * errors[0]


def test_kalman_gain_with_a_noise_input(measured):
    sysd = control.sample_system(measured, T5)
    est = lqr.kalman_gain(measured, np.diag([4.0, 1e-6]), NOISE, T5,
                          noise_input=np.hstack([sysd.B, [[0], [1], [0], [0]]]))
    assert np.all(np.abs(est.poles) < 1) and est.L.shape == (4, 2)
    column = lqr.kalman_gain(measured, 4.0, NOISE, T5, noise_input=sysd.B[:, 0])   # 1-D: one column
    np.testing.assert_allclose(column.process_noise, 4.0 * sysd.B @ sysd.B.T)


def test_observer_places_the_current_form_error_poles(measured):
    poles = [0.8, 0.85, 0.9 + 0.05j, 0.9 - 0.05j]
    est = lqr.observer_gain(measured, poles, T5)
    Ad, C = est.sys.A, est.sys.C
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(Ad - est.L @ C @ Ad)),
                               np.sort_complex(poles), rtol=1e-8)
    np.testing.assert_allclose(est.predictor_gain, Ad @ est.L, rtol=1e-12)
    errors = _simulate_estimator(est, [0.05, 0, 0.2, 0], [0, 0, 0, 0])
    assert errors[-1] < 1e-8 * errors[0]
    # a double pole is allowed with two outputs
    lqr.observer_gain(measured, [0.8, 0.8, 0.9, 0.9], T5)


# --------------------------------------------------------------------------- integral action
def test_integral_of_the_wheel_angle_removes_the_position_offset_under_a_push(measured):
    aug = lqr.integral_augmented(measured, "wheel_angle")
    assert aug.output_index == 1 and aug.state_name == "integral_of_wheel_angle"
    assert aug.sys.state_labels[-1] == "integral_of_wheel_angle" and aug.sys.nstates == 5
    np.testing.assert_array_equal(aug.sys.A[4], [0, 0, 1, 0, 0])
    np.testing.assert_array_equal(aug.reference_input[:, 0], [0, 0, 0, 0, -1])
    push = np.array([0, 1.0, 0, 0])           # a constant tilt acceleration from a push
    d = lqr.lqr_gains(aug.sys, np.diag([*np.diag(Q), 10.0]), R)
    assert np.all(d.poles.real < 0)
    Acl = aug.sys.A - aug.sys.B @ d.K
    x_aug = np.linalg.solve(Acl, -np.append(push, 0))
    plain = lqr.lqr_gains(measured, Q, R)
    x_plain = np.linalg.solve(measured.A - measured.B @ plain.K, -push)
    assert abs(x_aug[2]) < 1e-12 and abs(x_plain[2]) > 1e-3   # wheel angle at rest
    # a reference moves the wheels there
    r = 0.3
    x_ref = np.linalg.solve(Acl, -aug.reference_input[:, 0] * r)
    assert x_ref[2] == pytest.approx(r, rel=1e-10)


def test_integral_of_tilt_in_the_rate_model_is_not_controllable():
    rate = ts.state_space(corrected_params(), "wheel-rate")
    aug = lqr.integral_augmented(rate, 0)
    a = rate.A[1, 0]              # the integral of the tilt is tilt_momentum / a already
    with pytest.raises(ValueError, match=rf"sys: .*not controllable.*move integral_of_tilt - {1 / a:.4g} "
                                         "tilt_momentum$"):
        lqr.lqr_gains(aug.sys, np.eye(4), 1.0)
    assert lqr.uncontrollable_directions(rate) == ()


def test_integral_of_a_discrete_output(sys):
    sysd = control.sample_system(sys, T5)
    aug = lqr.integral_augmented(sysd, 0)
    np.testing.assert_allclose(aug.sys.A[4], [T5, 0, 0, 0, 1])
    assert aug.sys.dt == T5 and aug.reference_input[4, 0] == -T5


# --------------------------------------------------------------------------- the worked example
def test_example_is_a_sensible_design_at_the_firmware_rate():
    ex = lqr.example_robot_lqr()
    d = ex.discrete
    assert d.sample_time == T5 and d.domain == "z"
    z = np.linalg.eigvals(d.sys.A - d.sys.B @ d.K)
    assert np.all(np.abs(z) < 1)
    sigma = -np.log(np.abs(z)) / T5                     # decay rates, 1/s
    assert 4 / sigma.min() <= 2.0                       # the slowest pole settles (2 %) within 2 s
    assert ex.slowest_settling_time == pytest.approx(4 / sigma.min(), rel=1e-9)
    assert abs(d.K[0, 0]) * math.radians(5) < 300       # a 5 deg tilt asks < 300 rad/s^2
    assert ex.wheel_acceleration_for_tilt(5) == pytest.approx(abs(d.K[0, 0]) * math.radians(5))
    assert lqr.gain_gap(d, ex.continuous)["gain"] < 0.1


def test_example_law_rights_the_nonlinear_robot_from_five_degrees():
    """The example's discrete law, held for 5 ms, on the twin's nonlinear body (RK4, 1 ms)."""
    ex = lqr.example_robot_lqr()
    body = body_for(corrected_params())
    K = ex.discrete.K[0]
    theta, omega, phi, phi_dot = math.radians(5), 0.0, 0.0, 0.0
    commands = []
    for _ in range(int(round(3.0 / T5))):
        u = -float(K @ [theta, omega, phi, phi_dot])
        commands.append(u)
        for _ in range(5):
            theta, omega, _acc = body.step(theta, omega, u, 0.0, T5 / 5)
        phi, phi_dot = phi + phi_dot * T5 + u * T5 ** 2 / 2, phi_dot + u * T5
    assert abs(theta) < math.radians(0.05) and abs(phi) < 0.01 and abs(phi_dot) < 0.05
    assert max(abs(c) for c in commands) < 300


def test_example_summary_shows_the_design():
    ex = lqr.example_robot_lqr()
    text = ex.summary()
    print(text)
    for k in ex.discrete.K[0]:
        assert f"{k:.1f}" in text
    assert f"{ex.slowest_settling_time:.2f} s" in text


# --------------------------------------------------------------------------- bad input
def _decoupled(sys):
    """The robot plus a state the input cannot reach."""
    A = linalg.block_diag(sys.A, [[-1.0]])
    B = np.vstack([sys.B, [[0.0]]])
    return control.ss(A, B, np.eye(5), np.zeros((5, 1)),
                      states=[*sys.state_labels, "stray"], inputs=sys.input_labels)


@pytest.mark.parametrize("Qbad, Rbad, match", [
    (Q + np.triu(np.ones((4, 4)), 1), R, "Q must be symmetric"),
    (np.diag([1.0, -1.0, 1.0, 1.0]), R, "Q must be positive semi-definite"),
    (np.eye(3), R, r"Q must have shape \(4, 4\)"),
    (Q, 0.0, "R must be positive definite"),
    (Q, -1.0, "R must be positive definite"),
    (Q, np.eye(2), r"R must have shape \(1, 1\)"),
    (Q * np.nan, R, "Q must be finite"),
    (np.diag([1.0, 1.0, 0.0, 1.0]), R, "Q puts no weight on wheel_angle"),
])
def test_bad_weights(sys, Qbad, Rbad, match):
    with pytest.raises(ValueError, match=match):
        lqr.lqr_gains(sys, Qbad, Rbad)
    with pytest.raises(ValueError, match=match):
        lqr.dlqr_gains(sys, Qbad, Rbad, T5)


def test_uncontrollable_pair_names_the_state(sys):
    stray = _decoupled(sys)
    for call in (lambda: lqr.lqr_gains(stray, np.eye(5), R), lambda: lqr.dlqr_gains(stray, np.eye(5), R, T5),
                 lambda: lqr.place_gains(stray, [-1, -2, -3, -4, -5])):
        with pytest.raises(ValueError, match=r"sys: the pair \(A, B\) is not controllable.*stray$"):
            call()
    assert lqr.uncontrollable_directions(stray) == ("stray",)


def test_unobservable_pair_names_the_states(sys):
    for call in (lambda: lqr.kalman_gain(sys, DISTURBANCE, NOISE[:1, :1], T5),
                 lambda: lqr.observer_gain(sys, [0.5, 0.6, 0.7, 0.8], T5)):
        with pytest.raises(ValueError, match=r"sys: .*not observable.*wheel_angle; wheel_rate"):
            call()


@pytest.mark.parametrize("T", [0, -0.005, math.nan, math.inf, "5 ms", True])
def test_bad_sample_time(sys, measured, T):
    for call in (lambda: lqr.dlqr_gains(sys, Q, R, T), lambda: lqr.kalman_gain(measured, DISTURBANCE, NOISE, T),
                 lambda: lqr.observer_gain(measured, [0.5, 0.6, 0.7, 0.8], T)):
        with pytest.raises(ValueError, match="sample_time"):
            call()


@pytest.mark.parametrize("poles, match", [
    ([-1, -2, -3 + 1j, -3 + 2j], "conjugate"),
    ([-1, -2, -3], "4 entries"),
    ([-2, -2, -3, -4], "appears 2 times.*at most 1"),
    ([-1, -2, -3, math.nan], "finite"),
])
def test_bad_poles_for_place(sys, poles, match):
    with pytest.raises(ValueError, match=f"poles.*{match}|poles: .*{match}"):
        lqr.place_gains(sys, poles)


def test_bad_poles_for_the_observer(measured):
    with pytest.raises(ValueError, match="poles: .*appears 3 times.*at most 2"):
        lqr.observer_gain(measured, [0.8, 0.8, 0.8, 0.9], T5)
    with pytest.raises(ValueError, match="poles.*conjugate"):
        lqr.observer_gain(measured, [0.8, 0.7, 0.9 + 0.1j, 0.9], T5)


def test_bad_noise(measured):
    with pytest.raises(ValueError, match="measurement_noise must be positive definite"):
        lqr.kalman_gain(measured, DISTURBANCE, np.diag([1e-4, 0.0]), T5)
    with pytest.raises(ValueError, match="process_noise must be positive semi-definite"):
        lqr.kalman_gain(measured, -DISTURBANCE, NOISE, T5)
    with pytest.raises(ValueError, match=r"measurement_noise must have shape \(2, 2\)"):
        lqr.kalman_gain(measured, DISTURBANCE, 1e-4, T5)
    with pytest.raises(ValueError, match=r"noise_input must have shape"):
        lqr.kalman_gain(measured, DISTURBANCE, NOISE, T5, noise_input=np.ones((3, 1)))
    with pytest.raises(ValueError, match="process_noise does not disturb wheel_angle; wheel_rate"):
        lqr.kalman_gain(measured, np.diag([1e-6, 1e-4, 0, 0]), NOISE, T5)
    # noise on the wheel rate alone reaches the wheel angle through the dynamics: accepted
    assert np.all(np.abs(lqr.kalman_gain(measured, np.diag([1e-6, 1e-4, 0, 1e-4]), NOISE, T5).poles) < 1)


def test_bad_systems(sys):
    with pytest.raises(ValueError, match="sys must be a control.StateSpace"):
        lqr.lqr_gains(control.tf([1], [1, 0, -4]), 1, 1)
    with pytest.raises(ValueError, match="sys must be continuous-time"):
        lqr.lqr_gains(control.sample_system(sys, T5), Q, R)
    with pytest.raises(ValueError, match="sys must be continuous-time"):
        lqr.kalman_gain(control.sample_system(sys, T5), DISTURBANCE, 1.0, T5)
    with pytest.raises(ValueError, match="discrete must be a sampled design"):
        lqr.gain_gap(lqr.lqr_gains(sys, Q, R), lqr.lqr_gains(sys, Q, R))


@pytest.mark.parametrize("index, match", [(2, "output_index must be below 2"), (-1, "output_index"),
                                          ("tilt_rate", "output_index must be one of"),
                                          (True, "output_index must be an integer"), (1.0, "output_index")])
def test_bad_output_index(measured, index, match):
    with pytest.raises(ValueError, match=match):
        lqr.integral_augmented(measured, index)
