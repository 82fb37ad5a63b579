"""Chapter 1's checked coding exercises (see :mod:`coursekit.exercises`)."""

from __future__ import annotations

from coursekit.exercises import Exercise


def _axle_inertia_uniform_rectangle() -> float:
    from coursekit.params import TwoWheeledPendulumParams

    return TwoWheeledPendulumParams(chassis_inertia="uniform-rectangle").J_about_axle


def _propeller_free_period() -> float:
    import math

    from coursekit.params import PropellerPendulumParams

    p = PropellerPendulumParams()
    return 2 * math.pi / (p.omega_n * math.sqrt(1 - p.zeta**2))


#: Chapter 1's exercises, in the order the chapter asks them.
EXERCISES: list[Exercise] = [
    Exercise(
        id="ch1.ex1",
        question="With the uniform-rectangle formula for J_p and Table 3's numbers, what is the "
                 "chassis's inertia about the wheel axle, J_p + m_p l^2, in kg m^2?",
        answer=_axle_inertia_uniform_rectangle,
        hint="Compute J_p = m_p (L^2 + H^2) / 12 from the fields of TwoWheeledPendulumParams(), "
             "then add the parallel-axis term m_p l^2.",
        kind="compute",
        rel_tol=1e-3,
        unit=" kg m^2",
    ),
    Exercise(
        id="ch1.ex2",
        question="Left alone after a small push, the propeller arm of teles2019 oscillates at its "
                 "damped frequency omega_d = omega_n sqrt(1 - zeta^2). What is the period of that "
                 "oscillation, 2 pi / omega_d, in seconds?",
        answer=_propeller_free_period,
        hint="Read omega_n and zeta from PropellerPendulumParams(); the period is 2 pi divided by "
             "omega_n sqrt(1 - zeta^2), a little longer than 2 pi / omega_n.",
        kind="compute",
        rel_tol=1e-3,
        unit=" s",
    ),
]
