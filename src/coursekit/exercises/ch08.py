"""Chapter 8's checked coding exercises (see :mod:`coursekit.exercises`)."""

from __future__ import annotations

from coursekit.exercises import Exercise

#: Exercise ch8.ex2: the acceptable wheel angle of Bryson's rule is divided by this factor.
EX2_WHEEL_ANGLE_FACTOR = 4.0
#: Exercise ch8.ex1: the slower derivative filter's time constant, s.
EX1_FILTER_TAU = 0.02


def _slowest_lqr_pole() -> float:
    import numpy as np

    from coursekit.design import lqr
    from coursekit.models import twip_statespace
    from coursekit.sources import cintra2021 as src
    from coursekit.studies import balancing_lqr as bq

    sys = twip_statespace.state_space()
    maxima = dict(bq.MAXIMA, wheel_angle=bq.MAXIMA["wheel_angle"] / EX2_WHEEL_ANGLE_FACTOR)
    Q = np.diag([1 / maxima[n] ** 2 for n in sys.state_labels])
    R = np.array([[1 / maxima["wheel_acceleration"] ** 2]])
    design = lqr.dlqr_gains(sys, Q, R, src.SECTION_5_4_SAMPLE_TIME.value)
    return float(np.max(np.abs(design.poles)))


def _zero_with_slower_filter() -> float:
    from coursekit.design import redesign as rd
    from coursekit.sources import cintra2021 as src
    from coursekit.studies import balancing as bl

    design, _ = rd.redesign_for_sampled_loop(bl.plant(), src.SECTION_5_3_OVERSHOOT.value,
                                             src.SECTION_5_3_SETTLING_TIME.value, EX1_FILTER_TAU,
                                             src.SECTION_5_4_SAMPLE_TIME.value)
    return float(design.zeros[0])


#: Chapter 8's exercises, in the order the chapter asks them.
EXERCISES: list[Exercise] = [
    Exercise(
        id="ch8.ex1",
        question="Redo the root-locus redesign with a derivative filter of tau = 20 ms: where are the two zeros "
                 "(give z, the zeros being at s = -z)?",
        answer=_zero_with_slower_filter,
        hint="rd.redesign_for_sampled_loop(G, OS, TS, 0.02, T) returns the design first; its .zeros are the "
             "zeros' distances from the origin.",
        kind="design",
        rel_tol=1e-3,
    ),
    Exercise(
        id="ch8.ex2",
        question="Divide the acceptable wheel angle of Bryson's rule by 4 and redo the discrete LQR at 5 ms: "
                 "what is the largest |z| of the closed-loop poles (the slowest pole)?",
        answer=_slowest_lqr_pole,
        hint="Build Q = diag(1/max^2) with bq.MAXIMA's wheel_angle divided by 4, R = 1/max_accel^2, call "
             "lqr.dlqr_gains(twip_statespace.state_space(), Q, R, T) and take np.max(np.abs(design.poles)).",
        kind="change-parameter",
        rel_tol=1e-4,
    ),
]
