"""Chapter 12's checked coding exercises (see :mod:`coursekit.exercises`).

Both are asked on ``G(s)`` as printed (``PROPELLER.transfer_function("printed")``), the plant
every design of the chapter starts from.
"""

from __future__ import annotations

import numpy as np

from coursekit.design.pole_placement import design_poles, pid_pole_placement
from coursekit.exercises import Exercise
from coursekit.plants import PROPELLER
from coursekit.sim.zoh import zoh_plant_polynomials
from coursekit.studies.propeller_tuning import DESIGN_OVERSHOOT_PCT, FAR_POLE_FACTOR

#: The sample time of the sampled proportional loop (s): the 20 ms chapter 6 chooses for this plant.
SAMPLE_TIME = 0.02
#: The faster settling time the retuned PID must meet (s).
FAST_SETTLING_TIME = 1.0


def sampled_proportional_limit() -> float:
    """The gain ``K`` at which ``1 + K G_zoh(z) = 0`` first has a root on the unit circle (20 ms).

    Found by bisection on the largest closed-loop pole radius (stable below, unstable above).
    """
    return _limit_at(SAMPLE_TIME)


def _proportional_limit_mistakes() -> dict[str, float]:
    import control

    G = PROPELLER.transfer_function("printed")
    delay = control.tf(*control.pade(SAMPLE_TIME / 2.0, 1))      # the hold as half a period's delay
    gm_pade = control.stability_margins(G * delay)[0]
    return {
        "the hold as a first-order Pade delay of T/2 on the continuous loop": float(gm_pade),
        "forward Euler instead of the zero-order hold": _limit_of(*_euler_polynomials()),
        "the limit at 10 ms, half the period": _limit_at(SAMPLE_TIME / 2.0),
    }


def _euler_polynomials() -> tuple[np.ndarray, np.ndarray]:
    import control

    Gz = control.sample_system(PROPELLER.transfer_function("printed"), SAMPLE_TIME, method="euler")
    return np.asarray(Gz.num[0][0], dtype=float), np.asarray(Gz.den[0][0], dtype=float)


def _limit_at(sample_time: float) -> float:
    return _limit_of(*zoh_plant_polynomials(PROPELLER.transfer_function("printed"), sample_time))


def _limit_of(num: np.ndarray, den: np.ndarray) -> float:
    """The smallest positive ``K`` (found by doubling, then bisection) at which ``den + K num`` has a root on
    the unit circle."""
    from scipy.optimize import brentq

    def radius(k: float) -> float:
        return float(np.max(np.abs(np.roots(np.polyadd(den, k * num)))))

    hi = 1.0
    while radius(hi) < 1.0:
        hi *= 2.0
        if hi > 1e12:
            raise ValueError("den + K num stays inside the unit circle for every K up to 1e12")
    return float(brentq(lambda k: radius(k) - 1.0, hi / 2.0, hi, xtol=1e-10))


def _pid(settling_time: float, far_factor: float = FAR_POLE_FACTOR) -> tuple[float, float, float]:
    pair = design_poles(DESIGN_OVERSHOOT_PCT, settling_time)
    pid = pid_pole_placement(PROPELLER.transfer_function("printed"), [*pair, far_factor * pair[0].real])
    return pid.kp, pid.ki, pid.kd


def fast_pid() -> tuple[float, float, float]:
    """``(Kp, Ki, Kd)`` of the pole-placement PID for the faster settling time."""
    return _pid(FAST_SETTLING_TIME)


def _fast_pid_mistakes() -> dict[str, tuple[float, float, float]]:
    from coursekit.studies.propeller_tuning import DESIGN_SETTLING_TIME

    kp, ki, kd = fast_pid()
    return {
        "the chapter's PID, settling time not changed": _pid(DESIGN_SETTLING_TIME),
        "(kd, ki, kp), the order turned round": (kd, ki, kp),
        "the third pole at the pair's real part, not 5 times it": _pid(FAST_SETTLING_TIME, 1.0),
    }


#: Chapter 12's exercises, in the order the chapter asks them.
EXERCISES: list[Exercise] = [
    Exercise(
        id="ch12.ex1",
        question="Sample G(s) with a zero-order hold at 20 ms and close the loop with a proportional gain K: "
                 "at which K does the sampled loop become unstable?",
        answer=sampled_proportional_limit,
        hint="Use zoh_plant_polynomials(G, 0.02) for num and den, and bisect on K until the largest "
             "|root| of den + K num is 1 (the continuous loop is stable for every K; the hold is what "
             "destabilizes it).",
        kind="find-limit", rel_tol=2e-4, unit=" V/rad", mistakes=_proportional_limit_mistakes),
    Exercise(
        id="ch12.ex2",
        question="Retune the pole-placement PID for a 1 s settling time (same 10 % overshoot, third pole "
                 "5 times the pair's real part): what are (Kp, Ki, Kd)?",
        answer=fast_pid,
        hint="Change only the settling time in design_poles(DESIGN_OVERSHOOT_PCT, ...), then call "
             "pid_pole_placement(G, [*pair, FAR_POLE_FACTOR * pair[0].real]); give (kp, ki, kd) in that order.",
        kind="design", rel_tol=1e-3, mistakes=_fast_pid_mistakes),
]
