"""coursekit.design.pid.PID: the one PID type (continuous design, discrete controller, firmware quirks).

The discrete form's difference equation is checked against the SymPy derivation in
tests/test_discrete.py; here: the continuous form, equality, the derivative filter,
the firmware's two quirks (checked against a transcription of its C++), validation.
"""

from __future__ import annotations

import math

import control
import numpy as np
import pytest

from coursekit.design.loops import unity_feedback
from coursekit.design.pid import PID, pid_coefficients

GAINS = (9.7289, 0.9549, 1.7924)  # cintra2021 Eqs. (86)-(88)
Z_POINTS = (0.3 + 0.4j, 2.0, -0.7, np.exp(0.9j), 1.5 - 2j)
S_POINTS = (1j, 0.5 + 2j, -3.0 + 1j, 10.0)


def _errors(n: int = 300, seed: int = 3) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.cumsum(rng.normal(size=n)) * 0.01 + rng.normal(size=n) * 0.1


# ---------------------------------------------------------------- continuous design
def test_continuous_transfer_function_and_zeros() -> None:
    pid = PID(1.0, 2.0, 3.0)
    C = pid.transfer_function()
    assert np.allclose(np.squeeze(C.num), [3.0, 1.0, 2.0])
    for s in S_POINTS:
        assert complex(C(s)) == pytest.approx(1.0 + 2.0 / s + 3.0 * s)
    assert np.allclose(np.sort_complex(pid.zeros), np.sort_complex(np.roots([3.0, 1.0, 2.0])))
    assert pid.as_tuple() == (1.0, 2.0, 3.0)
    num, den = control.tfdata(PID(2.0, 0.0, 0.0).transfer_function())
    assert (list(num[0][0]), list(den[0][0])) == ([2.0], [1.0])
    assert complex(PID(2.0, 0.0, 0.5).transfer_function()(2j)) == pytest.approx(2.0 + 1j)
    with pytest.raises(ValueError, match="kd"):
        PID(1.0, 1.0, float("inf"))
    with pytest.raises(ValueError, match="kp"):
        PID(True, 1.0, 1.0)


def test_repr_shows_the_gains_and_only_the_options_that_are_set() -> None:
    assert repr(PID(1.0, 2.0, 3.0)) == "PID(kp=1.0, ki=2.0, kd=3.0)"
    assert repr(PID(1, 2, 3, sample_time=0.01, u_max=5.0)) == "PID(kp=1.0, ki=2.0, kd=3.0, sample_time=0.01, u_max=5.0)"


def test_equality_and_hash_follow_the_configuration_not_the_state() -> None:
    a, b = PID(*GAINS, sample_time=0.005), PID(*GAINS, sample_time=0.005)
    a.update(1.0, 0.0)
    assert a.state != b.state
    assert a == b and hash(a) == hash(b)
    assert {a: "x"}[b] == "x"
    assert PID(*GAINS) != a
    assert PID(*GAINS, sample_time=0.005, u_min=-1.0, u_max=1.0) != b


def test_a_continuous_pid_has_no_discrete_form() -> None:
    pid = PID(*GAINS)
    for call in (lambda: pid.coefficients, lambda: pid.update(1.0, 0.0), pid.discrete_transfer_function,
                 pid.equivalent_gains):
        with pytest.raises(ValueError, match="sample_time"):
            call()


# ---------------------------------------------------------------- derivative filter
def test_filtered_continuous_transfer_function() -> None:
    kp, ki, kd, tf_ = 2.0, 3.0, 0.5, 0.05
    C = PID(kp, ki, kd, derivative_filter=tf_).transfer_function()
    for s in S_POINTS:
        assert complex(C(s)) == pytest.approx(kp + ki / s + kd * s / (tf_ * s + 1))
    Cpd = PID(kp, 0.0, kd, derivative_filter=tf_).transfer_function()
    assert complex(Cpd(2j)) == pytest.approx(kp + kd * 2j / (tf_ * 2j + 1))
    pid = PID(kp, ki, kd, derivative_filter=tf_)
    assert np.allclose(np.sort_complex(pid.zeros), np.sort_complex(control.zeros(C)))
    # a filtered PID around a plant: the closed loop python-control builds
    G = control.tf([1.3088], [1.0, 0.632, 9.998])
    ref = control.feedback(control.tf([kp * tf_ + kd, kp + ki * tf_, ki], [tf_, 1.0, 0.0]) * G, 1)
    assert np.allclose(np.sort_complex(control.poles(unity_feedback(pid, G))), np.sort_complex(control.poles(ref)))


def test_filtered_discrete_form_is_tustin_pi_plus_backward_euler_filtered_d() -> None:
    kp, ki, kd, tf_, T = 2.0, 3.0, 0.05, 0.02, 0.01
    pid = PID(kp, ki, kd, sample_time=T, derivative_filter=tf_)
    pi = control.sample_system(control.tf([kp, ki], [1, 0]), T, method="tustin")
    d = control.sample_system(control.tf([kd, 0.0], [tf_, 1.0]), T, method="backward_diff")
    total = pi + d
    Cz = pid.discrete_transfer_function()
    assert Cz.dt == T
    for z in Z_POINTS:
        assert complex(Cz(z)) == pytest.approx(complex(total(z)), rel=1e-10)
    with pytest.raises(ValueError, match="derivative_filter"):
        _ = pid.coefficients


@pytest.mark.parametrize("mode", ["clamp-stored-output", "conditional-integration"])
def test_filtered_update_runs_its_transfer_function(mode) -> None:
    T = 0.005
    pid = PID(*GAINS, sample_time=T, derivative_filter=0.01, anti_windup=mode)
    e = _errors()
    u = np.array([pid.update_error(ek) for ek in e])
    ref = control.forced_response(pid.discrete_transfer_function(), T=np.arange(e.size) * T, U=e).outputs
    assert np.max(np.abs(u - ref)) <= 1e-9 * np.max(np.abs(ref))
    pid.reset()
    assert pid.state == (0.0, 0.0, 0.0) and pid.update_error(e[0]) == u[0]


def test_filtered_output_limits_and_anti_windup() -> None:
    pid = PID(1.0, 20.0, 0.01, sample_time=0.01, u_min=-1.0, u_max=1.0, derivative_filter=0.02,
              anti_windup="conditional-integration")
    outputs = [pid.update_error(0.5 + 0.001 * k) for k in range(400)]
    assert max(outputs) == 1.0 and all(u == 1.0 for u in outputs[-300:])
    assert pid.integral < 1.0  # frozen while saturated
    assert pid.update_error(-0.1) < 1.0


# ---------------------------------------------------------------- the firmware's quirks
def _firmware(kp: float, ki: float, kd: float, lo: float, hi: float, max_accel: float, errors: np.ndarray) -> list[float]:
    """cintra2021 Apêndice XIII (dPID::updatePID with Ta = 1.0) and setSpeedMotor's MAX_ACCEL, transcribed."""
    uk1 = ek1 = ek2 = 0.0
    speed = 0.0
    out = []
    for ek in errors:
        Ta = 1.0
        a = kp + ki * Ta / 2.0 + kd / Ta
        b = -kp + ki * Ta / 2.0 - 2.0 * kd / Ta
        c = kd / Ta
        uk = uk1 + a * ek + b * ek1 + c * ek2
        uk = lo if uk < lo else (hi if uk > hi else uk)
        ek2, ek1, uk1 = ek1, ek, uk
        tspeed = uk
        if (speed - tspeed) > max_accel:
            speed -= max_accel
        elif (speed - tspeed) < -max_accel:
            speed += max_accel
        else:
            speed = tspeed
        out.append(speed)
    return out


def _firmware_pid() -> PID:
    return PID(12.0, 1.0, 2.0, sample_time=0.005, coefficient_sample_time=1.0, u_min=-300.0, u_max=300.0,
               max_change_per_sample=10.0)


def test_the_firmware_controller_is_a_pid_with_two_options() -> None:
    pid = _firmware_pid()
    rng = np.random.default_rng(4)
    errors = np.concatenate([np.full(30, 8.0), rng.normal(scale=3.0, size=300), np.full(50, -20.0)])
    u = [pid.update_error(float(e)) for e in errors]
    assert u == _firmware(12.0, 1.0, 2.0, -300.0, 300.0, 10.0, errors)  # exactly
    assert max(abs(d) for d in np.diff([0.0, *u])) <= 10.0
    assert max(abs(x) for x in u) <= 300.0
    # the rate limit acts on what leaves the controller, not on what it remembers
    assert pid.last_output == u[-1] and pid.state[0] != u[-1]


def test_coefficients_at_the_coefficient_sample_time_and_the_equivalent_gains() -> None:
    pid = _firmware_pid()
    assert pid.coefficients == pid_coefficients(12.0, 1.0, 2.0, 1.0) == (14.5, -15.5, 2.0)
    assert pid.discrete_transfer_function().dt == 0.005
    kp, ki, kd = pid.equivalent_gains()
    assert (kp, ki, kd) == pytest.approx((12.0, 1.0 / 0.005, 2.0 * 0.005))
    same = PID(kp, ki, kd, sample_time=0.005)
    assert same.coefficients == pytest.approx(pid.coefficients, rel=1e-12)
    assert pid.equivalent_gains(0.01) == pytest.approx((12.0, 100.0, 0.02))
    # without the quirk the equivalent gains at the own sample time are the gains
    assert PID(*GAINS, sample_time=0.005).equivalent_gains() == pytest.approx(GAINS)


# ---------------------------------------------------------------- validation
@pytest.mark.parametrize("name", ["derivative_filter", "max_change_per_sample", "coefficient_sample_time"])
@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf])
def test_new_options_are_validated(name, bad) -> None:
    with pytest.raises(ValueError, match=name):
        PID(*GAINS, sample_time=0.005, **{name: bad})
    pid = PID(*GAINS, sample_time=0.005)
    with pytest.raises(ValueError, match=name):
        setattr(pid, name, bad)


def test_sample_time_may_be_cleared_but_not_zero() -> None:
    pid = PID(*GAINS, sample_time=0.005)
    pid.sample_time = None
    num, den = control.tfdata(pid.transfer_function())
    np.testing.assert_allclose(num[0][0], [GAINS[2], GAINS[0], GAINS[1]])
    np.testing.assert_allclose(den[0][0], [1.0, 0.0])
    with pytest.raises(ValueError, match="sample_time"):
        pid.sample_time = 0.0
