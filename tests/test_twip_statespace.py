"""coursekit.models.twip_statespace: the robot's state-space models (issue 11, item 3).

The models are checked against what they were derived from, by independent
routes: the robot's transfer function (SymPy, exactly, and the registered
plant, numerically), a finite-difference Jacobian of the twin's body
(:func:`coursekit.sim.body.body_for`), and a simulation showing *why* the wheel
angle is unobservable from the tilt.
"""

from __future__ import annotations

import control
import numpy as np
import pytest
import sympy as sp

from coursekit.models import twip, twip_nonlinear
from coursekit.models import twip_statespace as ts
from coursekit.params import TwoWheeledPendulumParams
from coursekit.plants import ROBOT
from coursekit.sim.body import body_for
from coursekit.sim.twin import corrected_params

S = twip.s


@pytest.fixture(scope="module")
def params():
    return corrected_params()


def _monic(tf: control.TransferFunction) -> tuple[np.ndarray, np.ndarray]:
    num, den = (np.trim_zeros(np.asarray(c[0][0], dtype=float), "f") for c in control.tfdata(tf))
    return num / den[0], den / den[0]


# --------------------------------------------------------------------------- the transfer function
@pytest.mark.parametrize("input_", ts.INPUTS)
def test_tilt_over_wheel_rate_is_the_robot_transfer_function_symbolically(input_):
    model = ts.symbolic_model(input_)
    tilt_over_input = model.transfer_function("tilt")[0, 0]
    ours = tilt_over_input * S if input_ == "wheel-acceleration" else tilt_over_input
    reference = twip.transfer_function("corrected", "chassis", "wheel-rate", compact=False)
    assert sp.cancel(sp.together(ours - reference)) == 0
    check = ts.check_transfer_function(input_)
    assert check.equal and check.symbolic_difference == 0
    assert check.max_coefficient_gap < 1e-9


def test_the_symbolic_comparison_can_fail():
    model = ts.symbolic_model("wheel-acceleration")
    doubled = model.B.copy()
    doubled[1, 0] = 2 * doubled[1, 0]
    wrong = (ts.SymbolicModel(model.input_, model.states, model.input_symbol, model.A, doubled,
                              model.a, 2 * model.b).transfer_function("tilt")[0, 0] * S)
    reference = twip.transfer_function("corrected", "chassis", "wheel-rate", compact=False)
    assert sp.cancel(sp.together(wrong - reference)) != 0


@pytest.mark.parametrize("input_", ts.INPUTS)
def test_tilt_over_wheel_rate_matches_the_registered_robot_numerically(params, input_):
    num, den = _monic(ts.wheel_rate_transfer_function(params, input_))
    ref_num, ref_den = _monic(ROBOT.transfer_function("corrected"))
    assert num.shape == ref_num.shape and den.shape == ref_den.shape
    np.testing.assert_allclose(num, ref_num, rtol=0, atol=1e-9)
    np.testing.assert_allclose(den, ref_den, rtol=0, atol=1e-9)
    # the shape itself: -b s / (s^2 - a), first order over second
    assert len(num) == 2 and abs(num[1]) < 1e-9 and num[0] < 0 and den[2] < 0


# --------------------------------------------------------------------------- A, B against the twin's body
def test_A_B_match_a_finite_difference_jacobian_of_the_body(params):
    body = body_for(params)
    A, B, C, D = ts.numeric_matrices(params, "wheel-acceleration", "tilt")
    h = 1e-6

    def f(th, w, u):
        return body.tilt_acceleration(th, w, u, 0.0)

    jac = [(f(h, 0, 0) - f(-h, 0, 0)) / (2 * h), (f(0, h, 0) - f(0, -h, 0)) / (2 * h),
           (f(0, 0, h) - f(0, 0, -h)) / (2 * h)]
    np.testing.assert_allclose(A[1], [jac[0], jac[1], 0.0, 0.0], rtol=1e-7, atol=1e-7)
    np.testing.assert_allclose(B[:, 0], [0.0, jac[2], 0.0, 1.0], rtol=1e-7, atol=1e-9)
    # the kinematic rows are exact
    np.testing.assert_array_equal(A[[0, 2, 3]], [[0, 1, 0, 0], [0, 0, 0, 1], [0, 0, 0, 0]])
    assert A[1, 0] > 0 and B[1, 0] < 0          # unstable upright; wheels forward tip the chassis back
    np.testing.assert_array_equal(C, [[1, 0, 0, 0]])
    np.testing.assert_array_equal(D, [[0]])


def test_A_B_agree_with_the_linear_tilt_coefficients(params):
    a, b = twip_nonlinear.linear_tilt_coefficients(params, "corrected", "chassis")
    A, B, _, _ = ts.numeric_matrices(params)
    assert A[1, 0] == pytest.approx(a, rel=1e-12) and B[1, 0] == pytest.approx(b, rel=1e-12)
    A3, B3, _, _ = ts.numeric_matrices(params, "wheel-rate")
    np.testing.assert_allclose(A3, [[0, 1, 0], [a, 0, 0], [0, 0, 0]], rtol=1e-12)
    np.testing.assert_allclose(B3[:, 0], [b, 0, 1], rtol=1e-12)


def test_symbolic_a_b_are_the_physical_expressions():
    m = ts.symbolic_model()
    den = twip.J_p + twip.m_p * (twip.l + twip.R) ** 2 + 2 * twip.J_r + 2 * twip.m_r * twip.R ** 2
    assert sp.simplify(m.a - twip.m_p * twip.g * twip.l / den) == 0
    num = twip.m_p * twip.R * (twip.R + twip.l) + 2 * twip.J_r + 2 * twip.m_r * twip.R ** 2
    assert sp.simplify(m.b + num / den) == 0


def test_the_rate_model_state_is_the_angular_momentum_about_the_contact():
    am = ts.contact_angular_momentum()
    assert am["gravity_torque_check"] == 0
    assert not (am["ratio"].free_symbols & {ts.omega, ts.phi_dot})


def test_a_wheel_rate_step_makes_the_tilt_rate_jump_by_b(params):
    """Why the rate model's second state is not the tilt rate: the acceleration model,
    driven by a smoothed step of wheel rate, gains tilt rate b in the rise time."""
    A, B, _, _ = ts.numeric_matrices(params)
    sys = control.ss(A, B, np.eye(4), np.zeros((4, 1)))
    rise = 1e-4
    t = np.linspace(0, rise, 201)
    u = np.full_like(t, 1.0 / rise)          # wheel acceleration that adds 1 rad/s of wheel rate
    x = control.forced_response(sys, t, u).states
    assert x[3, -1] == pytest.approx(1.0, rel=1e-9)
    assert x[1, -1] == pytest.approx(B[1, 0], rel=1e-2)


# --------------------------------------------------------------------------- controllability, observability
def test_ranks_of_the_acceleration_model():
    r = ts.structure("wheel-acceleration")
    assert r.controllability_rank == r.numeric_controllability_rank == 4
    assert r.observability_rank == r.numeric_observability_rank == {"tilt": 2, "tilt-and-wheel-angle": 4}
    assert r.unobservable_states == {"tilt": ("wheel_angle", "wheel_rate"), "tilt-and-wheel-angle": ()}


def test_ranks_of_the_rate_model():
    r = ts.structure("wheel-rate")
    assert r.controllability_rank == r.numeric_controllability_rank == 3
    assert r.observability_rank == r.numeric_observability_rank == {"tilt": 2, "tilt-and-wheel-angle": 3}
    assert r.unobservable_states == {"tilt": ("wheel_angle",), "tilt-and-wheel-angle": ()}


def test_matrices_helpers_match_python_control(params):
    A, B, C, _ = ts.numeric_matrices(params, outputs="tilt-and-wheel-angle")
    np.testing.assert_allclose(np.array(ts.controllability_matrix(A, B), dtype=float), control.ctrb(A, B))
    np.testing.assert_allclose(np.array(ts.observability_matrix(A, C), dtype=float), control.obsv(A, C))


def test_robots_differing_only_in_wheel_angle_and_rate_tilt_identically(params):
    """The unobservability, physically: same commands, same tilt, different wheels."""
    tilt_only = ts.state_space(params, outputs="tilt")
    both = ts.state_space(params, outputs="tilt-and-wheel-angle")
    t = np.linspace(0, 0.5, 501)
    u = 20 * np.sin(9 * t)
    x0 = np.array([0.02, -0.1, 0.0, 0.0])
    x1 = x0 + np.array([0, 0, 1.3, -2.0])    # other wheel angle and wheel rate
    y0 = control.forced_response(tilt_only, t, u, x0).outputs
    y1 = control.forced_response(tilt_only, t, u, x1).outputs
    np.testing.assert_allclose(y0, y1, rtol=0, atol=1e-12)
    w0 = control.forced_response(both, t, u, x0).outputs[1]
    w1 = control.forced_response(both, t, u, x1).outputs[1]
    assert np.max(np.abs(w0 - w1)) > 0.5     # the step count tells them apart


# --------------------------------------------------------------------------- the python-control system
def test_state_space_names_and_default_parameters(params):
    sys = ts.state_space()
    assert sys.state_labels == ["tilt", "tilt_rate", "wheel_angle", "wheel_rate"]
    assert sys.input_labels == ["wheel_acceleration"] and sys.output_labels == ["tilt"]
    assert sys.isctime(strict=True)
    np.testing.assert_array_equal(sys.A, ts.state_space(params).A)
    rate = ts.state_space(params, "wheel-rate", "tilt-and-wheel-angle")
    assert rate.state_labels == ["tilt", "tilt_momentum", "wheel_angle"]
    assert rate.input_labels == ["wheel_rate"] and rate.output_labels == ["tilt", "wheel_angle"]
    np.testing.assert_array_equal(rate.C, [[1, 0, 0], [0, 0, 1]])


def test_other_parameters_change_the_model(params):
    printed = ts.state_space(TwoWheeledPendulumParams())   # J_p of Eq. (62) as printed
    assert abs(printed.A[1, 0] - ts.state_space(params).A[1, 0]) > 1e-3


@pytest.mark.parametrize("kwargs, name", [
    ({"input_": "torque"}, "input_"), ({"outputs": "tilt-rate"}, "outputs"),
    ({"params": "robot"}, "params"),
])
def test_bad_input_names_the_argument(kwargs, name):
    with pytest.raises(ValueError, match=name):
        ts.state_space(**kwargs)
    if "params" not in kwargs:
        with pytest.raises(ValueError, match=name):
            ts.numeric_matrices(**kwargs)
