"""Chapter 9's checked coding exercises (see :mod:`coursekit.exercises`)."""

from __future__ import annotations

from coursekit.exercises import Exercise

#: Exercise ch9.ex1: another weight of the gyro's path.
EX1_ALPHA = 0.98
#: Exercise ch9.ex2: the gyro's noise is multiplied by this factor.
EX2_GYRO_NOISE_FACTOR = 10.0


def _tau_for_alpha() -> float:
    from coursekit.studies import estimation as es

    return es.tau_from_alpha(EX1_ALPHA, es.SAMPLE_TIME)


def _tau_mistakes() -> dict[str, float]:
    import math

    from coursekit.studies import estimation as es

    T = es.SAMPLE_TIME
    return {
        "the firmware's tau (alpha = 0.995)": es.tau_from_alpha(es.firmware_alpha(), T),
        "T/(1 - alpha), the alpha in the numerator forgotten": T / (1.0 - EX1_ALPHA),
        "(1 - alpha) T / alpha, the weights swapped": (1.0 - EX1_ALPHA) * T / EX1_ALPHA,
        "-T/ln(alpha), the pole-matched time constant": -T / math.log(EX1_ALPHA),
    }


def _kalman_tau_noisier_gyro() -> float:
    from coursekit.studies import estimation as es

    n = es.imu_noise()
    return es.kalman_tilt(n.tilt_sigma, EX2_GYRO_NOISE_FACTOR * n.rate_sigma).tau


def _kalman_tau_mistakes() -> dict[str, float]:
    from coursekit.studies import estimation as es

    n = es.imu_noise()
    return {
        "the chapter's tau, the noise unchanged": es.kalman_tilt().tau,
        "the accelerometer's noise multiplied instead": es.kalman_tilt(EX2_GYRO_NOISE_FACTOR * n.tilt_sigma,
                                                                         n.rate_sigma).tau,
        "the variance multiplied by 10 instead of the standard deviation": es.kalman_tilt(
            n.tilt_sigma, EX2_GYRO_NOISE_FACTOR**0.5 * n.rate_sigma).tau,
    }


def _rank_with_wheel_rate() -> float:
    import control
    import numpy as np

    from coursekit.models import twip_statespace

    sys = twip_statespace.state_space()
    C = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
    return float(np.linalg.matrix_rank(control.obsv(sys.A, C)))


def _rank_mistakes() -> dict[str, float]:
    return {"the tilt alone": 2.0, "the tilt and the step count": 4.0,
            "the rank of the tilt and the wheel angle and rate together (all four states)": 4.0 + 0.0}


#: Chapter 9's exercises, in the order the chapter asks them.
EXERCISES: list[Exercise] = [
    Exercise(
        id="ch9.ex1",
        question="A complementary filter at T = 5 ms gives the gyro's path the weight alpha = 0.98. What is its "
                 "time constant tau, in seconds (the backward-Euler relation alpha = tau/(tau + T))?",
        answer=_tau_for_alpha,
        hint="Solve alpha = tau/(tau + T) for tau: tau = alpha T/(1 - alpha); es.tau_from_alpha(0.98, 0.005) "
             "does it.",
        kind="change-parameter",
        rel_tol=1e-4,
        unit=" s",
        mistakes=_tau_mistakes,
    ),
    Exercise(
        id="ch9.ex2",
        question="Suppose the gyro were ten times noisier (rate standard deviation times 10, the accelerometer "
                 "unchanged). What is the time constant of the steady-state Kalman filter of the tilt, in seconds?",
        answer=_kalman_tau_noisier_gyro,
        hint="Take n = es.imu_noise() and call es.kalman_tilt(n.tilt_sigma, 10 * n.rate_sigma).tau. A noisier "
             "gyro is trusted less, so the crossover 1/tau rises and tau falls, by about the factor of ten.",
        kind="change-parameter",
        rel_tol=1e-4,
        unit=" s",
        mistakes=_kalman_tau_mistakes,
    ),
    Exercise(
        id="ch9.ex3",
        question="If the robot measured its tilt and the wheels' rate (a tachometer) instead of counting steps, "
                 "what would the rank of the observability matrix of the four-state model be?",
        answer=_rank_with_wheel_rate,
        hint="Build C with a 1 on the tilt and a 1 on the wheel rate (the fourth state), then "
             "np.linalg.matrix_rank(control.obsv(sys.A, C)). A rate tells how fast the wheels turn, not where "
             "they are.",
        kind="compute",
        abs_tol=1e-9,
        mistakes=_rank_mistakes,
    ),
]
