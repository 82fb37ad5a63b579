"""Chapter 4's checked coding exercises (see :mod:`coursekit.exercises`)."""

from __future__ import annotations

from coursekit.exercises import Exercise

#: The gain of exercise ch4.ex2 (a proportional gain of the negative sign).
EX2_GAIN = -50.0


def _unstable_open_loop_pole() -> float:
    import control

    from coursekit.plants import ROBOT

    return float(max(control.poles(ROBOT.transfer_function("corrected")).real))


def _unstable_closed_loop_pole() -> float:
    import numpy as np

    from coursekit.plants import ROBOT

    G = ROBOT.transfer_function("published")
    num, den = np.asarray(G.num[0][0], dtype=float), np.asarray(G.den[0][0], dtype=float)
    return float(max(np.roots(np.polyadd(den, EX2_GAIN * num)).real))


#: Chapter 4's exercises, in the order the chapter asks them.
EXERCISES: list[Exercise] = [
    Exercise(
        id="ch4.ex1",
        question="What is the unstable (right half-plane) pole of the corrected plant "
                 "ROBOT.transfer_function('corrected'), in rad/s?",
        answer=_unstable_open_loop_pole,
        hint="Take control.poles of the corrected plant and keep the one with a positive real part; "
             "it is sqrt(a) for G(s) = b s / (s^2 - a).",
        kind="compute",
        rel_tol=1e-4,
        unit=" rad/s",
    ),
    Exercise(
        id="ch4.ex2",
        question="With a proportional gain K = -50 in unity negative feedback around Eq. (64) "
                 "(the published plant), where is the closed-loop pole in the right half-plane, in rad/s?",
        answer=_unstable_closed_loop_pole,
        hint="The characteristic polynomial is den(s) + K num(s); take np.roots of it with K = -50 "
             "and keep the root with a positive real part (it moves towards the zero at 0 but never crosses it).",
        kind="change-parameter",
        rel_tol=1e-4,
        unit=" rad/s",
    ),
]
