"""Chapter 4's checked coding exercises (see :mod:`coursekit.exercises`)."""

from __future__ import annotations

import math

from coursekit.exercises import Exercise

#: The gain of exercise ch4.ex2 (a proportional gain of the negative sign).
EX2_GAIN = -50.0


def _unstable_pole(version: str) -> float:
    import control

    from coursekit.plants import ROBOT

    return float(max(control.poles(ROBOT.transfer_function(version)).real))


def _doubling_time() -> float:
    """How long a small lean of the corrected robot takes to double, s: ``ln 2 / p``."""
    return math.log(2.0) / _unstable_pole("corrected")


def _doubling_time_mistakes() -> dict[str, float]:
    p = _unstable_pole("corrected")
    return {
        "Eq. (64), the published plant, instead of the corrected one": math.log(2.0) / _unstable_pole("published"),
        "1 / p, the time to grow e-fold, not twofold": 1.0 / p,
        "ln 2 times p, not divided by it": math.log(2.0) * p,
        "the unstable pole p itself": p,
    }


def _closed_loop_root(gain: float, version: str = "published", largest: bool = True) -> float:
    import numpy as np

    from coursekit.plants import ROBOT

    G = ROBOT.transfer_function(version)
    num, den = np.asarray(G.num[0][0], dtype=float), np.asarray(G.den[0][0], dtype=float)
    roots = np.roots(np.polyadd(den, gain * num)).real
    return float(max(roots) if largest else min(roots))


def _unstable_closed_loop_pole() -> float:
    return _closed_loop_root(EX2_GAIN)


def _closed_loop_mistakes() -> dict[str, float]:
    return {
        "the other root, in the left half-plane": _closed_loop_root(EX2_GAIN, largest=False),
        "K = +50 (or den - K num): a sign lost": _closed_loop_root(-EX2_GAIN),
        "the corrected plant instead of Eq. (64)": _closed_loop_root(EX2_GAIN, "corrected"),
        "the open-loop pole, no feedback": _unstable_pole("published"),
    }


#: Chapter 4's exercises, in the order the chapter asks them.
EXERCISES: list[Exercise] = [
    Exercise(
        id="ch4.ex1",
        question="Left alone, a small lean of the corrected robot grows like exp(p t), p its unstable pole. "
                 "How long does the lean take to double, in seconds?",
        answer=_doubling_time,
        hint="Find the corrected plant's pole in the right half-plane (it is sqrt(a) for G(s) = b s / (s^2 - a)); "
             "exp(p t) = 2 gives t = ln 2 / p.",
        kind="compute",
        rel_tol=1e-4,
        unit=" s",
        mistakes=_doubling_time_mistakes,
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
        mistakes=_closed_loop_mistakes,
    ),
]
