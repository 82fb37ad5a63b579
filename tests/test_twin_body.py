"""coursekit.sim.body, coursekit.sim.imu and coursekit.sim.twin: the digital twin's physics and inputs.

* :class:`~coursekit.sim.body.Body` against the SymPy model it is read from
  (:func:`coursekit.models.twip_nonlinear.pushed_dynamics`), its linearization,
  an adaptive integrator, and a hand computation of the loads;
* :mod:`coursekit.sim.imu`: the specific force, the quantization, the noise
  and the filter constant;
* :mod:`coursekit.sim.twin`: the validation of its inputs and one short run.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

from coursekit.models import twip, twip_nonlinear
from coursekit.sim.body import body_for
from coursekit.sim.firmware import FirmwareOptions
from coursekit.sim.imu import ImuModel, specific_force
from coursekit.sim.twin import Hardware, Push, Scenario, corrected_params, run

TH, W, U = sp.symbols("theta omega u", real=True)
F = sp.Symbol("F", real=True)
G = 9.807
LSB_PER_G = 16384.0                       # ACCEL_CONFIG = 0: +-2 g
GYRO_LSB_PER_DEG = 131.0                  # GYRO_CONFIG = 0: +-250 deg/s


@pytest.fixture(scope="module")
def params():
    return corrected_params()


@pytest.fixture(scope="module")
def body(params):
    return body_for(params)


@pytest.fixture(scope="module")
def sympy_theta_pp(params):
    expr = twip_nonlinear.pushed_dynamics()["theta_pp"].subs(twip.numeric_values(params))
    assert expr.free_symbols <= {TH, W, U, F}
    return sp.lambdify((TH, W, U, F), expr, "math")


def _points(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(-1.2, 1.2, n), rng.uniform(-8.0, 8.0, n),
                            rng.uniform(-300.0, 300.0, n), rng.uniform(-5.0, 5.0, n)])


# ============================================================================ Body
def test_tilt_acceleration_equals_the_sympy_expression(body, sympy_theta_pp) -> None:
    for th, w, u, f in _points(40, 1):
        expected = sympy_theta_pp(th, w, u, f)
        assert body.tilt_acceleration(th, w, u, f) == pytest.approx(expected, rel=1e-11, abs=1e-9)


def test_without_push_it_is_the_chassis_referenced_tilt_acceleration(params, body) -> None:
    expr = twip_nonlinear.tilt_acceleration("corrected", "chassis").subs(twip.numeric_values(params))
    f = sp.lambdify((TH, W, U), expr, "math")
    for th, w, u, _ in _points(20, 2):
        assert body.tilt_acceleration(th, w, u, 0.0) == pytest.approx(f(th, w, u), rel=1e-11, abs=1e-9)


def test_small_angle_slope_matches_the_linear_coefficients(params, body) -> None:
    a, b = twip_nonlinear.linear_tilt_coefficients(params)
    h = 1e-6
    slope = (body.tilt_acceleration(h, 0.0, 0.0, 0.0) - body.tilt_acceleration(-h, 0.0, 0.0, 0.0)) / (2 * h)
    assert slope == pytest.approx(a, rel=1e-8)
    assert body.tilt_acceleration(0.0, 0.0, 1.0, 0.0) == pytest.approx(b, rel=1e-12)   # linear in u
    # by hand at theta = 0: a = m_p g l / (J_p + 2 J_r + (m_p + 2 m_r) R^2 + 2 R l m_p + l^2 m_p)
    p = params
    den = p.J_p + 2 * p.J_r + (p.m_p + 2 * p.m_r) * p.R**2 + 2 * p.R * p.l * p.m_p + p.l**2 * p.m_p
    assert a == pytest.approx(p.m_p * p.g * p.l / den, rel=1e-12)
    # 0.85*9.807*0.045 = 0.37511775 over 0.0089098208: 42.1016
    assert a == pytest.approx(42.1016, rel=1e-5)
    # at theta = 0 the rate does not enter
    assert body.tilt_acceleration(0.0, 5.0, 0.0, 0.0) == 0.0


def _solve_ivp_step(body, th, w, u, f, h):
    sol = solve_ivp(lambda t, y: [y[1], body.tilt_acceleration(y[0], y[1], u, f)], (0.0, h), [th, w],
                    method="DOP853", rtol=1e-12, atol=1e-14)
    return sol.y[0, -1], sol.y[1, -1]


def test_step_against_solve_ivp(body) -> None:
    # one 5 ms step near upright with a moderate wheel acceleration: RK4 to 1e-9
    rng = np.random.default_rng(3)
    h = 0.005
    for th, w, u, f in np.column_stack([rng.uniform(-0.2, 0.2, 10), rng.uniform(-1.0, 1.0, 10),
                                        rng.uniform(-10.0, 10.0, 10), rng.uniform(-1.0, 1.0, 10)]):
        th_ref, w_ref = _solve_ivp_step(body, th, w, u, f, h)
        th1, w1, acc1 = body.step(th, w, u, f, h)
        assert th1 == pytest.approx(th_ref, abs=1e-9)
        assert w1 == pytest.approx(w_ref, abs=1e-9)
        assert acc1 == body.tilt_acceleration(th1, w1, u, f)


def test_step_is_fourth_order(body) -> None:
    # with the twin's largest inputs (|u| up to 300 rad/s^2) one 5 ms step is off by ~1e-8: RK4's
    # truncation, not a slip: halving h divides the one-step error by about 2^5 = 32
    for th, w, u, f in _points(5, 4):
        th, w = th / 3.0, w / 2.0
        errors = []
        for h in (0.005, 0.0025):
            th_ref, w_ref = _solve_ivp_step(body, th, w, u, f, h)
            th1, w1, _ = body.step(th, w, u, f, h)
            errors.append(max(abs(th1 - th_ref), abs(w1 - w_ref)))
        assert errors[0] < 2e-8
        assert 25.0 < errors[0] / errors[1] < 40.0


def test_loads_at_rest_upright(params, body) -> None:
    z = np.zeros(1)
    torque, friction, normal = body.loads(z, z, z, z, z)
    assert torque[0] == pytest.approx(0.0, abs=1e-15)
    assert friction[0] == pytest.approx(0.0, abs=1e-15)
    # (m_r + m_p/2) g = (0.116 + 0.425) * 9.807 = 0.541 * 9.807 = 5.305587 N per wheel
    assert normal[0] == pytest.approx(5.305587, abs=1e-9)
    assert normal[0] == pytest.approx((params.m_r + params.m_p / 2) * params.g, rel=1e-15)


def test_loads_against_a_hand_computation(params, body) -> None:
    p = params
    th, w, u, f = 0.1, 0.5, 3.0, 0.2
    thpp = body.tilt_acceleration(th, w, u, f)
    torque, friction, normal = (v[0] for v in body.loads(*(np.array([x]) for x in (th, w, u, f, thpp))))
    xpp = p.R * (u + thpp)                                  # the wheel turns at u relative to the chassis
    # Eq. (43) with the push's moment, solved for one motor's torque:
    # (J_p + m_p l^2) theta'' = m_p g l sin - m_p l cos x'' - 2 T + F l cos
    t_hand = (p.m_p * p.g * p.l * math.sin(th) - p.m_p * p.l * math.cos(th) * xpp
              + f * p.l * math.cos(th) - (p.J_p + p.m_p * p.l**2) * thpp) / 2
    assert torque == pytest.approx(t_hand, rel=1e-10)
    # Eq. (44) with the push holds with that torque
    lhs = (p.m_p + 2 * p.m_r + 2 * p.J_r / p.R**2) * xpp
    rhs = p.m_p * p.l * math.sin(th) * w**2 - p.m_p * p.l * math.cos(th) * thpp + 2 * t_hand / p.R + f
    assert lhs == pytest.approx(rhs, rel=1e-10)
    # the wheel (Eq. (22)): J_r x''/R = T - R H_f  ->  H_f = (T - J_r x''/R) / R
    assert friction == pytest.approx((t_hand - p.J_r * xpp / p.R) / p.R, rel=1e-10)
    # vertical: (m_r + m_p/2) g - (m_p/2) l (theta'' sin + omega^2 cos)
    n_hand = (p.m_r + p.m_p / 2) * p.g - p.m_p / 2 * p.l * (thpp * math.sin(th) + w**2 * math.cos(th))
    assert normal == pytest.approx(n_hand, rel=1e-12)


# ============================================================================ IMU
@pytest.mark.parametrize("theta", [-0.6, -0.1, 0.0, 0.05, 0.4])
def test_specific_force_at_rest_is_gravity_rotated(theta: float) -> None:
    fy, fz = specific_force(theta, 0.0, 0.0, 0.0, 0.1, G)
    assert math.atan2(fy, fz) == pytest.approx(theta, abs=1e-15)
    assert math.hypot(fy, fz) == pytest.approx(G, rel=1e-15)
    assert (fy, fz) == pytest.approx((G * math.sin(theta), G * math.cos(theta)), abs=1e-14)


def test_specific_force_under_forward_acceleration_upright() -> None:
    fy, fz = specific_force(0.0, 0.0, 0.0, 2.5, 0.1, G)
    assert fy == pytest.approx(-2.5, abs=1e-15)             # f_y points against the travel
    assert fz == pytest.approx(G, abs=1e-15)
    # spinning upright at omega = 2 rad/s, 0.1 m up: centripetal -h omega^2 along the axis
    _, fz = specific_force(0.0, 2.0, 0.0, 0.0, 0.1, G)
    assert fz == pytest.approx(G - 0.1 * 4.0, abs=1e-14)


def test_quantization_rounds_and_saturates() -> None:
    imu = ImuModel(0.045, 0.005, G)
    lsb = LSB_PER_G / G                                   # LSB per m/s^2
    deg_lsb = GYRO_LSB_PER_DEG * 180 / math.pi            # LSB per rad/s
    imu.reset(1000.4 / lsb, 1000.6 / lsb, math.radians(10.0))
    r = imu.read()
    assert (r.ay, r.az, r.gx) == (1000, 1001, 1310)        # 10 deg/s * 131 = 1310
    imu.reset(-1000.6 / lsb, -0.4 / lsb, -math.radians(1.0) - 0.3 / deg_lsb)
    r = imu.read()
    assert (r.ay, r.az, r.gx) == (-1001, 0, -131)          # -131.3 -> -131
    imu.reset(3 * G, -3 * G, math.radians(300.0))          # 49152 LSB and 39300 LSB: beyond 16 bits
    r = imu.read()
    assert (r.ay, r.az, r.gx) == (32767, -32768, 32767)
    imu.reset(2 * G, 0.0, -math.radians(300.0))            # 2 g = 32768: one above the top
    r = imu.read()
    assert (r.ay, r.gx) == (32767, -32768)


def test_noise_off_gives_the_exact_quantized_value() -> None:
    imu = ImuModel(0.045, 0.005, G, noise=False, bias=False, seed=7)
    fy, fz = specific_force(0.05, 0.0, 0.0, 0.0, 0.045, G)
    imu.reset(fy, fz, 0.2)
    expected = (round(LSB_PER_G * math.sin(0.05)), round(LSB_PER_G * math.cos(0.05)),
                round(0.2 * GYRO_LSB_PER_DEG * 180 / math.pi))      # (819, 16364, 1501)
    assert expected == (819, 16364, 1501)
    for _ in range(5):
        r = imu.read()
        assert (r.ay, r.az, r.gx) == expected


def test_noise_is_reproducible_per_seed() -> None:
    def reads(seed: int, n: int = 30) -> list[tuple[int, int, int]]:
        imu = ImuModel(0.045, 0.005, G, noise=True, seed=seed)
        imu.reset(0.0, G, 0.0)
        return [(r.ay, r.az, r.gx) for r in (imu.read() for _ in range(n))]

    assert reads(3) == reads(3)
    assert reads(3) != reads(4)
    assert len(set(reads(3))) > 1                           # the noise is on


def test_noise_level_is_the_datasheet_density() -> None:
    imu = ImuModel(0.045, 0.005, G, noise=True, seed=11)
    imu.reset(0.0, G, 0.0)
    raw = np.array([(r.ay, r.az, r.gx) for r in (imu.read() for _ in range(4000))], dtype=float)
    bw = math.pi / 2 * 10.0                                 # noise bandwidth of a 10 Hz first-order DLPF
    sigma_a = 400e-6 * math.sqrt(bw) * LSB_PER_G            # 25.97 LSB
    sigma_g = 0.005 * math.sqrt(bw) * GYRO_LSB_PER_DEG      # 2.60 LSB
    assert np.std(raw[:, 0]) == pytest.approx(sigma_a, rel=0.05)
    assert np.std(raw[:, 2]) == pytest.approx(sigma_g, rel=0.05)
    assert abs(np.mean(raw[:, 1]) - LSB_PER_G) < 3.0


def test_bias_within_the_calibration_dead_zones() -> None:
    imu = ImuModel(0.045, 0.005, G, bias=True, seed=5)
    ay_b, az_b, gx_b = imu.bias_lsb
    assert abs(ay_b) <= 8 and abs(az_b) <= 8 and abs(gx_b) <= 1
    assert ImuModel(0.045, 0.005, G, bias=True, seed=5).bias_lsb == imu.bias_lsb
    assert ImuModel(0.045, 0.005, G).bias_lsb == (0.0, 0.0, 0.0)


def test_filter_constant_is_exp_minus_period_over_delay() -> None:
    imu = ImuModel(0.045, 0.005, G)
    imu.reset(0.0, 0.0, 0.0)
    imu.advance(G, 0.0, math.radians(100.0))                # a step of 1 g and 100 deg/s
    r = imu.read()
    # accel: 1 - exp(-0.005/0.0138) = 1 - 0.69606040 = 0.30393960 -> 16384*0.3039396 = 4979.75 -> 4980
    # gyro:  1 - exp(-0.005/0.0134) = 1 - 0.68857273 = 0.31142727 -> 13100*0.31142727 = 4079.70 -> 4080
    assert (r.ay, r.az, r.gx) == (4980, 0, 4080)
    imu.advance(G, 0.0, math.radians(100.0))
    # after two periods 1 - 0.69606040^2 = 0.51550480 -> 8445.95 -> 8446
    assert imu.read().ay == 8446
    slow = ImuModel(0.045, 0.01, G)                         # period 10 ms: 1 - exp(-0.01/0.0138)
    slow.reset(0.0, 0.0, 0.0)
    slow.advance(G, 0.0, 0.0)
    assert slow.read().ay == round(LSB_PER_G * (1 - math.exp(-0.01 / 0.0138)))    # 8446 as well
    for _ in range(200):                                    # settles on the input
        slow.advance(G, 0.0, 0.0)
    assert slow.read().ay == 16384


@pytest.mark.parametrize("kwargs, name", [
    ({"height": -0.01, "period": 0.005, "g": G}, "height"),
    ({"height": 0.045, "period": 0.0, "g": G}, "period"),
    ({"height": 0.045, "period": -0.005, "g": G}, "period"),
    ({"height": float("nan"), "period": 0.005, "g": G}, "height"),
    ({"height": 0.045, "period": 0.005, "g": G, "noise": 1}, "noise"),
])
def test_imu_validation(kwargs: dict, name: str) -> None:
    with pytest.raises(ValueError, match=name):
        ImuModel(**kwargs)


# ============================================================================ the twin
@pytest.mark.parametrize("make, name", [
    (lambda: Hardware(microstep=3), "microstep"),
    (lambda: Hardware(microstep=0), "microstep"),
    (lambda: Hardware(microstep=32), "microstep"),
    (lambda: Hardware(microstep=True), "microstep"),
    (lambda: Hardware(loop_period=0.0), "loop_period"),
    (lambda: Hardware(loop_period=-0.005), "loop_period"),
    (lambda: Hardware(wiring_sign=0), "wiring_sign"),
    (lambda: Scenario(duration=1.0, initial_tilt=float("nan")), "initial_tilt"),
    (lambda: Scenario(duration=1.0, push=Push(0.5, 1.0, 1.0)), "push"),
    (lambda: Scenario(duration=0.0), "duration"),
    (lambda: Push(start=0.0, duration=0.0, force=1.0), "duration"),
    (lambda: Push(start=-0.1, duration=0.1, force=1.0), "start"),
])
def test_twin_validation(make, name: str) -> None:
    with pytest.raises(ValueError, match=name):
        make()


def test_microstep_error_lists_the_powers_of_two() -> None:
    with pytest.raises(ValueError, match=r"power of two.*\(1, 2, 4, 8, 16\)"):
        Hardware(microstep=3)


@pytest.fixture(scope="module")
def short_runs():
    scenario = Scenario(duration=2.0, initial_tilt=3.0)
    options = FirmwareOptions(speed_status=False)
    return (run(scenario, Hardware(microstep=4), options),
            run(scenario, Hardware(microstep=4, wiring_sign=+1), options))


def test_short_run_stays_upright_with_the_right_wiring(short_runs) -> None:
    good, _ = short_runs
    assert not good.fell and good.upright
    assert len(good.t) == 400                               # 2 s / 5 ms
    assert good.balancing.all()                             # engaged on the first tick (3 < 5 deg)
    assert np.max(np.abs(good.tilt)) < 4.0
    assert abs(good.tilt[-1]) < 0.5


def test_short_run_falls_with_the_wiring_reversed(short_runs) -> None:
    _, bad = short_runs
    assert bad.fell and not bad.upright
    assert abs(bad.tilt[-1]) > 40.0
    assert len(bad.t) < 400                                 # the run ends when the chassis lies down
