"""Chapter 10's checked coding exercises (see :mod:`coursekit.exercises`).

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


def _largest_pole_radius(k: float) -> float:
    num, den = zoh_plant_polynomials(PROPELLER.transfer_function("printed"), SAMPLE_TIME)
    return float(np.max(np.abs(np.roots(np.polyadd(den, k * num)))))


def sampled_proportional_limit() -> float:
    """The gain ``K`` at which ``1 + K G_zoh(z) = 0`` first has a root on the unit circle.

    Found by bisection on the largest closed-loop pole radius (stable below, unstable above).
    """
    from scipy.optimize import brentq

    hi = 1.0
    while _largest_pole_radius(hi) < 1.0:
        hi *= 2.0
    return float(brentq(lambda k: _largest_pole_radius(k) - 1.0, hi / 2.0, hi, xtol=1e-10))


def fast_pid() -> tuple[float, float, float]:
    """``(Kp, Ki, Kd)`` of the pole-placement PID for the faster settling time."""
    pair = design_poles(DESIGN_OVERSHOOT_PCT, FAST_SETTLING_TIME)
    pid = pid_pole_placement(PROPELLER.transfer_function("printed"), [*pair, FAR_POLE_FACTOR * pair[0].real])
    return pid.kp, pid.ki, pid.kd


#: Chapter 10's exercises, in the order the chapter asks them.
EXERCISES: list[Exercise] = [
    Exercise(
        id="ch10.ex1",
        question="Sample G(s) with a zero-order hold at 20 ms and close the loop with a proportional gain K: "
                 "at which K does the sampled loop become unstable?",
        answer=sampled_proportional_limit,
        hint="Use zoh_plant_polynomials(G, 0.02) for num and den, and bisect on K until the largest "
             "|root| of den + K num is 1 (the continuous loop is stable for every K; the hold is what "
             "destabilizes it).",
        kind="find-limit", rel_tol=1e-3, unit=" V/rad"),
    Exercise(
        id="ch10.ex2",
        question="Retune the pole-placement PID for a 1 s settling time (same 10 % overshoot, third pole "
                 "5 times the pair's real part): what are (Kp, Ki, Kd)?",
        answer=fast_pid,
        hint="Change only the settling time in design_poles(DESIGN_OVERSHOOT_PCT, ...), then call "
             "pid_pole_placement(G, [*pair, FAR_POLE_FACTOR * pair[0].real]); give (kp, ki, kd) in that order.",
        kind="design", rel_tol=1e-3),
]
