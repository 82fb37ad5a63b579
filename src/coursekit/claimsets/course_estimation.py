"""The course's own statements (source ``course2026``) of chapter 9 (estimating the tilt: observers, the complementary and Kalman filters).

Same contract as :mod:`coursekit.claimsets.course`: each number, word or law the chapter states
about a result is a claim recomputed independently of the code that produced what the page shows.
"""

from __future__ import annotations

import math

import control
import numpy as np
import sympy as sp

from coursekit.claims import Claim, Tolerance
from coursekit.studies import estimation as es
from coursekit.sources import cintra2021 as _CINTRA

_COURSE = "course2026"
_WHERE = "Chapter 9, "


# ----------------------------------------------------------------------------- independent recomputations
def _firmware_tau_by_running() -> float:
    """Run the firmware mirror's ``computeAngle`` on a constant accelerometer angle from 0 and read the
    decay per period of its error: ``alpha``, then ``tau = alpha T / (1 - alpha)``."""
    from coursekit.sim.firmware import Firmware

    fw = Firmware()
    fw.angle = 0.0
    T = es.SAMPLE_TIME
    errors = []
    one_g = _CINTRA.APPENDIX_XV_IMU_CONFIG.value[2]           # accelerometer LSB per g
    target = math.degrees(math.atan2(286, one_g))
    for _ in range(50):
        errors.append(target - fw.compute_angle(286, one_g, 0, T))
    ratio = float(np.median(np.array(errors[1:]) / np.array(errors[:-1])))
    return ratio * T / (1.0 - ratio)


def _imu_noise_by_sampling() -> list[float]:
    """The standard deviations of ``atan2(ay, az)`` and of ``gx`` (rad/s) from the twin's sensor at rest."""
    from coursekit.sim.imu import ImuModel

    g = _CINTRA.TABLE3_GRAVITY.value
    imu = ImuModel(height=0.0, period=es.SAMPLE_TIME, g=g, noise=True, seed=11)
    imu.reset(0.0, g, 0.0)
    reads = [imu.read() for _ in range(20000)]
    tilt = np.array([math.atan2(r.ay, r.az) for r in reads])
    rate = np.array([r.gx for r in reads]) / imu.gyro_lsb
    return [float(np.std(tilt)), float(np.std(rate))]


def _kalman_gain_dlqe() -> float:
    """python-control's ``dlqe`` on ``x_{k+1} = x_k + T w_k``, ``y = x + v``: with ``A = 1`` its
    predictor gain equals the current-form gain."""
    n = es.imu_noise()
    T = es.SAMPLE_TIME
    L, _, _ = control.dlqe(np.eye(1), np.eye(1), np.eye(1), [[(T * n.rate_sigma) ** 2]], [[n.tilt_sigma**2]])
    return float(np.asarray(L)[0, 0])


def _kalman_tau_closed_form() -> float:
    """The scalar Riccati equation solved by hand: ``P^2 = q (P + r)``, ``tau = T r / P``."""
    n = es.imu_noise()
    T = es.SAMPLE_TIME
    q, r = (T * n.rate_sigma) ** 2, n.tilt_sigma**2
    P = (q + math.sqrt(q * q + 4 * q * r)) / 2
    return T * r / P


def _observability_sympy() -> list[int]:
    from coursekit.models import twip_statespace

    rep = twip_statespace.structure()
    return [rep.observability_rank["tilt"], rep.observability_rank["tilt-and-wheel-angle"]]


def _observer_poles_sympy() -> list[float]:
    """The roots of ``det(sI - A + L C)`` from SymPy's characteristic polynomial."""
    from coursekit.models import twip_statespace

    sys = twip_statespace.state_space(outputs="tilt-and-wheel-angle")
    M = sp.Matrix(sys.A - es.observer_design().L @ sys.C)
    coeffs = [float(c) for c in M.charpoly().all_coeffs()]
    return sorted(float(r.real) for r in np.roots(coeffs))


def _parity_by_sympy() -> list[int]:
    """Real zeros in the closed right half-plane (plus infinity) and the real poles between, with SymPy."""
    from coursekit.plants import ROBOT

    G = ROBOT.transfer_function("corrected")
    s = sp.Symbol("s")
    num = sp.Poly([sp.nsimplify(round(float(c), 12)) for c in np.atleast_1d(np.squeeze(G.num[0][0]))], s)
    den = sp.Poly([sp.nsimplify(round(float(c), 12)) for c in np.atleast_1d(np.squeeze(G.den[0][0]))], s)
    zeros = sorted(float(r) for r in sp.real_roots(num) if r >= 0) + ([math.inf] if den.degree() > num.degree() else [])
    poles = [float(r) for r in sp.real_roots(den) if r > 0]
    return [sum(1 for p in poles if lo < p < hi) for lo, hi in zip(zeros, zeros[1:])]


def _random_second_order_controllers(count: int = 3000) -> int:
    """How many random *second-order* stable controllers stabilize the tilt from the wheel rate."""
    from coursekit.models import twip_statespace

    G = twip_statespace.wheel_rate_transfer_function()
    rng = np.random.default_rng(3)
    ok = 0
    for _ in range(count):
        poles = -10 ** rng.uniform(-1, 3, 2)
        num = rng.standard_normal(3) * 10 ** rng.uniform(-1, 4, 3)
        C = control.tf(num, np.poly(poles))
        ok += bool(np.all(np.real(control.poles(control.feedback(C * G, 1))) < 0))
    return ok


def _step_count_loop_by_interconnection() -> list[float]:
    """The step-count controller built as a python-control system and closed with ``control.feedback``."""
    from coursekit.models import twip_statespace

    c = es.step_count_controller()
    plant = twip_statespace.state_space(input_="wheel-rate", outputs="tilt-and-wheel-angle")
    ctrl = control.ss([[-1.0 / c.tau]], [[(c.kp - c.m / c.tau) / c.tau, 0.0]], [[1.0]], [[c.m / c.tau, c.k2]])
    poles = control.poles(control.feedback(plant, ctrl, sign=+1))
    return sorted(float(p.real) for p in poles) + [float(-1.0 / c.tau)]


def _error_order_predicted() -> list[str]:
    """The estimators ordered by their tilt error predicted from the noise alone: the error of
    ``e_k = alpha e_{k-1} + alpha T (b + n_g) - (1 - alpha) n_a`` has variance
    ``(alpha^2 T^2 sg^2 + (1 - alpha)^2 sa^2)/(1 - alpha^2)`` and mean ``tau b``; ``b^2`` averaged
    over the uniform bias is ``b_max^2 / 3``."""
    n = es.imu_noise()
    T = es.SAMPLE_TIME
    alphas = {"accelerometer alone": 0.0, "complementary (firmware)": es.firmware_alpha(),
              "Kalman": _kalman_alpha()}
    rms = {}
    for name, al in alphas.items():
        var = (al**2 * T**2 * n.rate_sigma**2 + (1 - al) ** 2 * n.tilt_sigma**2) / (1 - al**2)
        tau = al * T / (1 - al)
        rms[name] = math.sqrt(var + tau**2 * n.rate_bias_max**2 / 3)
    return sorted(rms, key=rms.get, reverse=True)


def _kalman_alpha() -> float:
    return 1.0 - _kalman_gain_dlqe()


def _published_error_order() -> list[str]:
    rows = es.closed_loop_noise()
    return [r.estimator for r in sorted(rows, key=lambda r: -r.tilt_error_rms)]


def _jitter_order(seeds: range) -> list[str]:
    out = {}
    for name in es.ESTIMATORS:
        vals = []
        for k in seeds:
            tr = es.loop_trace(name, k)
            keep = tr.time[1:] >= 2.0
            vals.append(float(np.sqrt(np.mean(np.diff(tr.command)[keep] ** 2))))
        out[name] = float(np.sqrt(np.mean(np.square(vals))))
    return sorted(out, key=out.get, reverse=True)


def _published_jitter_order() -> list[str]:
    rows = es.closed_loop_noise()
    return [r.estimator for r in sorted(rows, key=lambda r: -r.command_jitter_rms)]


def claims() -> list[Claim]:
    n = es.imu_noise()
    k = es.kalman_tilt()
    return [
        Claim(
            id="course.ch9.imu.noise", source=_COURSE, where=_WHERE + "sec-est-measure",
            quantity="per-sample standard deviation of the accelerometer's tilt (rad) and the gyro's rate (rad/s)",
            published=[n.tilt_sigma, n.rate_sigma], unit="rad, rad/s",
            recompute=_imu_noise_by_sampling, tolerance=Tolerance(rel=0.03),
            verdict="reproduced",
            note="The twin's sensor model read 20,000 times at rest gives the densities' values over the "
                 "filter's noise bandwidth, quantization included."),
        Claim(
            id="course.ch9.split.firmware_tau", source=_COURSE, where=_WHERE + "sec-est-split",
            quantity="time constant tau = alpha T/(1 - alpha) of the firmware's complementary filter at 5 ms",
            published=es.tau_from_alpha(es.firmware_alpha()), unit="s",
            recompute=_firmware_tau_by_running, tolerance=Tolerance(rel=1e-6),
            verdict="reproduced",
            note="Running the firmware mirror's computeAngle on a constant accelerometer angle, the error "
                 "shrinks by alpha = 1 - dt each period, which gives the same tau."),
        Claim(
            id="course.ch9.kalman.gain", source=_COURSE, where=_WHERE + "sec-est-kalman",
            quantity="steady-state Kalman gain L of the tilt (gyro input, accelerometer measurement)",
            published=k.gain, unit="", recompute=_kalman_gain_dlqe, tolerance=Tolerance(rel=1e-6),
            verdict="reproduced",
            note="design/lqr.kalman_gain (SciPy's DARE) and python-control's dlqe agree."),
        Claim(
            id="course.ch9.kalman.tau", source=_COURSE, where=_WHERE + "sec-est-kalman",
            quantity="time constant of the complementary filter the steady-state Kalman filter is",
            published=k.tau, unit="s", recompute=_kalman_tau_closed_form, tolerance=Tolerance(rel=1e-6),
            verdict="reproduced",
            note="The scalar Riccati equation solved by hand gives tau = T r / P; it is about "
                 "sigma_a/sigma_g, several times the firmware's one second."),
        Claim(
            id="course.ch9.kalman.tau_ratio", source=_COURSE, where=_WHERE + "sec-est-kalman",
            quantity="the Kalman filter's tau against the noise ratio sigma_a/sigma_g",
            published=k.tau, unit="s", recompute=lambda: n.ratio, tolerance=Tolerance(rel=0.002),
            verdict="reproduced",
            note="At 5 ms the discrete filter's tau is within 0.2 % of its continuous-time limit, the ratio of "
                 "the accelerometer's to the gyro's noise."),
        Claim(
            id="course.ch9.observability.ranks", source=_COURSE, where=_WHERE + "sec-est-observer",
            quantity="rank of the observability matrix of the four-state model: tilt alone; tilt and step count",
            published=[es.observability("tilt")[0], es.observability("tilt-and-wheel-angle")[0]], unit="",
            recompute=_observability_sympy, tolerance=Tolerance(abs=0.0),
            verdict="reproduced",
            note="control.obsv's numeric rank and the SymPy rank of the symbolic matrix agree: the tilt alone "
                 "sees two of four states (not the wheel angle and rate)."),
        Claim(
            id="course.ch9.observer.poles", source=_COURSE, where=_WHERE + "sec-est-observer",
            quantity="eigenvalues of A - L C of the observer placed on (A', C')",
            published=[float(p) for p in es.observer_design().poles], unit="rad/s",
            recompute=_observer_poles_sympy, tolerance=Tolerance(rel=1e-6),
            verdict="reproduced",
            note="SymPy's characteristic polynomial of A - L C has the requested roots."),
        Claim(
            id="course.ch9.parity.count", source=_COURSE, where=_WHERE + "sec-est-parity",
            quantity="real unstable poles of the tilt's plant between its real zeros at s = 0 and infinity",
            published=list(es.parity_interlacing(es_plant()).poles_between), unit="",
            recompute=_parity_by_sympy, tolerance=Tolerance(abs=0.0),
            verdict="reproduced",
            note="One pole (sqrt(a)) between the zero at the origin and the zero at infinity: an odd count, so "
                 "no stable controller stabilizes the robot from the tilt alone (Youla et al. 1974)."),
        Claim(
            id="course.ch9.parity.scan", source=_COURSE, where=_WHERE + "sec-est-parity",
            quantity="stable first-order and filtered-PD controllers that stabilize the tilt (of the grid tried)",
            published=es.scan_stable_controllers()["stabilized"], unit="",
            recompute=_random_second_order_controllers, tolerance=Tolerance(abs=0.0),
            verdict="reproduced",
            note="None of the chapter's grid, and none of 3000 random stable second-order controllers either: "
                 "the closed loop's constant term is -a d_C(0) < 0 for every stable controller."),
        Claim(
            id="course.ch9.parity.step_count", source=_COURSE, where=_WHERE + "sec-est-parity",
            quantity="closed-loop poles and the controller's own pole of the stable controller from tilt and step count",
            published=sorted(float(p.real) for p in es.step_count_controller().closed_loop_poles)
            + [es.step_count_controller().controller_pole], unit="rad/s",
            recompute=_step_count_loop_by_interconnection, tolerance=Tolerance(rel=1e-6),
            verdict="reproduced",
            note="Closed with control.feedback, the loop has the placed poles and the controller a pole in the "
                 "left half-plane: with the step count a stable controller suffices."),
        Claim(
            id="course.ch9.loop.error_order", source=_COURSE, where=_WHERE + "sec-est-loop",
            quantity="estimators ordered by RMS tilt error in the sampled PID loop, largest first",
            published=_published_error_order(), unit="", recompute=_error_order_predicted,
            compare=lambda p, r: list(p) == list(r), verdict="reproduced",
            note="The order of the simulated loop is the order predicted from the noise and bias alone: the "
                 "Kalman filter, tuned for white noise, integrates the gyro's bias over its longer tau."),
        Claim(
            id="course.ch9.loop.jitter_order", source=_COURSE, where=_WHERE + "sec-est-loop",
            quantity="estimators ordered by RMS change of the wheel-rate command per sample, largest first",
            published=_published_jitter_order(), unit="", recompute=lambda: _jitter_order(range(5, 10)),
            compare=lambda p, r: list(p) == list(r), verdict="reproduced",
            note="Five other seeds give the same order: the Kalman filter's command is the quietest."),
    ]


def es_plant() -> control.TransferFunction:
    from coursekit.plants import ROBOT

    return ROBOT.transfer_function("corrected")
