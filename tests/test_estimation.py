"""Chapter 9's study (coursekit.studies.estimation): filters, Kalman gain, observability, parity interlacing."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest

from coursekit.exercises import ch09
from coursekit.models import formulas, twip_statespace
from coursekit.plants import ROBOT
from coursekit.sim.firmware import Firmware
from coursekit.studies import estimation as es

T = es.SAMPLE_TIME


def test_alpha_tau_round_trip_and_firmware() -> None:
    assert es.firmware_alpha(T) == pytest.approx(0.995, abs=1e-12)
    assert es.tau_from_alpha(es.firmware_alpha(T), T) == pytest.approx(0.995, rel=1e-9)
    for tau in (0.01, 0.5, 3.0):
        assert es.tau_from_alpha(es.alpha_from_tau(tau, T), T) == pytest.approx(tau, rel=1e-12)
    # the firmware mirror's update: one period moves 1 - alpha of the way to a constant angle
    fw = Firmware()
    fw.angle = 0.0
    target = math.degrees(math.atan2(286, 16384))
    assert fw.compute_angle(286, 16384, 0, T) == pytest.approx((1 - es.firmware_alpha(T)) * target, rel=1e-12)


@pytest.mark.parametrize("bad", [0.0, 1.0, -0.2, math.nan])
def test_alpha_rejects(bad: float) -> None:
    with pytest.raises(ValueError, match="alpha"):
        es.tau_from_alpha(bad, T)


def test_bad_inputs_name_parameter() -> None:
    with pytest.raises(ValueError, match="tau"):
        es.complementary_parts(0.0)
    with pytest.raises(ValueError, match="frequencies"):
        es.magnitudes(1.0, [0.0, 1.0])
    with pytest.raises(ValueError, match="dt"):
        es.firmware_alpha(1.5)
    with pytest.raises(ValueError, match="rate_sigma"):
        es.kalman_tilt(1e-3, -1.0)
    with pytest.raises(ValueError, match="poles"):
        es.observer_design((-1.0, -2.0, 3.0, -4.0))
    with pytest.raises(ValueError, match="poles"):
        es.step_count_controller((-1.0, -2.0, -3.0))
    with pytest.raises(ValueError, match="estimator"):
        es.loop_trace("magic")
    with pytest.raises(ValueError, match="plant"):
        es.parity_interlacing("G")  # type: ignore[arg-type]


def test_parts_add_to_one() -> None:
    w = np.logspace(-3, 3, 50)
    low, high = es.complementary_parts(0.7)
    total = control.frequency_response(low + high, w)
    assert np.allclose(np.abs(np.squeeze(total.complex)), 1.0, atol=1e-12)
    mlow, mhigh = es.magnitudes(0.7, [1 / 0.7])
    assert mlow[0] == pytest.approx(1 / math.sqrt(2), rel=1e-9) and mhigh[0] == pytest.approx(mlow[0], rel=1e-9)


def test_imu_noise_matches_model() -> None:
    n = es.imu_noise(T)
    bw = math.pi / 2 * 10.0
    assert n.tilt_sigma == pytest.approx(400e-6 * math.sqrt(bw), rel=1e-9)
    assert n.rate_sigma == pytest.approx(math.radians(0.005 * math.sqrt(bw)), rel=1e-9)
    assert n.rate_bias_max == pytest.approx(math.radians(1 / 131), rel=1e-9)


def test_kalman_against_dlqe_and_ratio() -> None:
    n = es.imu_noise(T)
    k = es.kalman_tilt()
    L, _, _ = control.dlqe(np.eye(1), np.eye(1), np.eye(1), [[(T * n.rate_sigma) ** 2]], [[n.tilt_sigma**2]])
    assert k.gain == pytest.approx(float(np.asarray(L)[0, 0]), rel=1e-9)
    assert k.tau == pytest.approx(n.ratio, rel=2e-3)
    assert 4.0 < k.tau / es.tau_from_alpha(es.firmware_alpha()) < 5.0
    # a gyro ten times noisier: tau falls about tenfold
    assert ch09.EXERCISES[1].expected() == pytest.approx(k.tau / 10, rel=0.02)


def test_observability_and_observer() -> None:
    assert es.observability("tilt") == (2, ("wheel_angle", "wheel_rate"))
    assert es.observability("tilt-and-wheel-angle") == (4, ())
    o = es.observer_design()
    assert np.allclose(o.poles, sorted(es.OBSERVER_POLES), rtol=1e-8)
    sys = twip_statespace.state_space(outputs="tilt-and-wheel-angle")
    assert np.allclose(np.sort(np.linalg.eigvals(sys.A - o.L @ sys.C).real), sorted(es.OBSERVER_POLES))


def test_parity_interlacing() -> None:
    pc = es.parity_interlacing(ROBOT.transfer_function("corrected"))
    assert pc.zeros == (0.0, math.inf)
    assert pc.poles_between == (1,)
    assert not pc.strongly_stabilizable
    assert pc.real_rhp_poles[0] == pytest.approx(math.sqrt(42.1016), rel=1e-4)
    # a stable plant with a zero at 0: nothing between, strongly stabilizable
    assert es.parity_interlacing(control.tf([1, 0], [1, 3, 2])).strongly_stabilizable
    # two unstable poles between 0 and infinity: even, strongly stabilizable
    assert es.parity_interlacing(control.tf([1, 0], [1, -3, 2])).poles_between == (2,)
    assert es.constant_term_sign(1.0) == -1.0 and es.constant_term_sign(-1.0) == 1.0


def test_scan_and_step_count_controller() -> None:
    assert es.scan_stable_controllers(3) == {"tried": es.scan_stable_controllers(3)["tried"], "stabilized": 0}
    c = es.step_count_controller()
    assert c.controller_stable and c.loop_stable
    assert np.allclose(sorted(c.closed_loop_poles, key=lambda p: (p.real, p.imag)),
                       sorted(c.requested, key=lambda p: (p.real, p.imag)), rtol=1e-7)
    # the controller's own pole is -1/tau, in the left half-plane
    assert c.controller_pole == pytest.approx(-1.0 / c.tau) and c.controller_pole < 0


def test_closed_loop_noise_orders() -> None:
    rows = {r.estimator: r for r in es.closed_loop_noise(seeds=2, duration=4.0)}
    acc, cf, kf = rows["accelerometer alone"], rows["complementary (firmware)"], rows["Kalman"]
    assert all(r.balanced for r in rows.values())
    assert acc.tilt_error_rms == pytest.approx(es.imu_noise().tilt_sigma, rel=0.1)
    assert acc.command_jitter_rms > 50 * cf.command_jitter_rms
    assert kf.command_jitter_rms < cf.command_jitter_rms
    with pytest.raises(ValueError, match="settle"):
        es.closed_loop_noise(settle=10.0, duration=6.0)


def test_formulas_agree() -> None:
    for name in ("complementary_split", "complementary_alpha", "kalman_tau", "tilt_loop_constant_term"):
        assert formulas.agrees(name), name


def test_the_figures_are_legible_and_clear_on_a_phone() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from coursekit.views.figure_log import figure_problems, measure
    from coursekit.views.figures import estimation as fig_es

    T = es.SAMPLE_TIME
    tau_fw = es.tau_from_alpha(es.firmware_alpha(T), T)
    figs = {"filter_sketch": fig_es.filter_sketch(),
            "split_figure": fig_es.split_figure({"firmware": tau_fw, "Kalman": es.kalman_tilt(period=T).tau}),
            "loop_figure": fig_es.loop_figure([es.loop_trace(name, seed=0) for name in es.ESTIMATORS])}
    for name, fig in figs.items():
        assert figure_problems(measure(fig)) == [], name
        plt.close(fig)
