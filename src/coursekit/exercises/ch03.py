"""Chapter 3's checked coding exercises (see :mod:`coursekit.exercises`)."""

from __future__ import annotations

from coursekit.exercises import Exercise

#: The growth per sample that exercise ch3.ex3 asks for.
EX3_GROWTH = 1.1

#: How much higher the centre of mass of exercise ch3.ex1 sits than Table 3's.
EX1_LENGTH_FACTOR = 2.0


def _pole(l: float | None = None) -> float:  # noqa: E741 - the source's symbol
    """The corrected plant's unstable pole, rad/s, with Table 3's ``l`` changed to ``l``."""
    import control

    from coursekit.params import TwoWheeledPendulumParams
    from coursekit.plants import ROBOT

    p = TwoWheeledPendulumParams() if l is None else TwoWheeledPendulumParams(l=l)
    return float(max(control.poles(ROBOT.transfer_function("corrected", params=p)).real))


def _pole_with_higher_com() -> float:
    from coursekit.params import TwoWheeledPendulumParams

    return _pole(EX1_LENGTH_FACTOR * TwoWheeledPendulumParams().l)


def _fastest_falling_length() -> float:
    from scipy.optimize import minimize_scalar

    from coursekit.params import TwoWheeledPendulumParams

    p = TwoWheeledPendulumParams()
    best = minimize_scalar(lambda length: -_pole(length), bounds=(0.2 * p.l, p.H),
                           method="bounded", options={"xatol": 1e-7})
    return float(best.x)


def _sample_time_for_growth() -> float:
    import math

    return math.log(EX3_GROWTH) / _pole()


def _sample_time_mistakes() -> dict[str, float]:
    import math

    import control

    from coursekit.plants import ROBOT

    published = float(max(control.poles(ROBOT.transfer_function("published")).real))
    return {
        "Eq. (64)'s pole, the published plant": math.log(EX3_GROWTH) / published,
        "the growth taken as linear, 0.1 / p": (EX3_GROWTH - 1.0) / _pole(),
        "log10 instead of the natural logarithm": math.log10(EX3_GROWTH) / _pole(),
    }


def _higher_com_mistakes() -> dict[str, float]:
    import math

    import control

    from coursekit.params import TwoWheeledPendulumParams
    from coursekit.plants import ROBOT

    p = TwoWheeledPendulumParams()
    high = TwoWheeledPendulumParams(l=EX1_LENGTH_FACTOR * p.l)
    return {
        "Table 3's l, not doubled": _pole(),
        "Eq. (64), the published plant, with l doubled":
            float(max(control.poles(ROBOT.transfer_function("published", params=high)).real)),
        "the point-mass bound sqrt(g / l) at the new l": math.sqrt(p.g / high.l),
    }


def _fastest_falling_mistakes() -> dict[str, float]:
    import math

    from coursekit.params import TwoWheeledPendulumParams

    p = TwoWheeledPendulumParams(chassis_inertia="uniform-rectangle")
    best = _fastest_falling_length()
    d_r = p.m_p * best**2 - p.J_p            # l* = sqrt((J_p + D R) / m_p) gives D R
    printed = TwoWheeledPendulumParams()     # J_p of Eq. (62) as printed
    return {
        "Table 3's l": p.l,
        "sqrt(J_p / m_p), the wheels' term D R forgotten": math.sqrt(p.J_p / p.m_p),
        "J_p of Eq. (62) as printed": math.sqrt((printed.J_p + d_r) / p.m_p),
        "the chassis's height H, the end of a scan that kept the inertia about the axle fixed": p.H,
    }


#: Chapter 3's exercises, in the order the chapter asks them.
EXERCISES: list[Exercise] = [
    Exercise(
        id="ch3.ex1",
        question="Move the centre of mass twice as high as Table 3's (l = 0.090 m, nothing else "
                 "changed). What is the unstable open-loop pole of the corrected plant, in rad/s?",
        answer=_pole_with_higher_com,
        hint="Build TwoWheeledPendulumParams(l=0.090), pass it as params= to "
             "ROBOT.transfer_function('corrected', ...) and take the positive pole; it barely moves, "
             "because l also grows the inertia about the axle.",
        kind="change-parameter",
        rel_tol=1e-4,
        unit=" rad/s",
        mistakes=_higher_com_mistakes,
    ),
    Exercise(
        id="ch3.ex2",
        question="For the corrected plant, which axle-to-centre-of-mass distance l makes the robot "
                 "fall fastest (the largest unstable pole), in metres? Only l changes: the chassis's mass "
                 "moves up or down without changing shape, so J_p, its inertia about its own centre of mass "
                 "(uniform-rectangle formula), stays at Table 3's value, while the inertia about the axle, "
                 "J_p + m_p l^2, grows with l.",
        answer=_fastest_falling_length,
        hint="The squared pole is B / (A + E + (C + D) R) with l inside A, B, C and E; set its "
             "derivative in l to zero with SymPy (or scan l numerically): l = sqrt((J_p + D R) / m_p).",
        kind="derive",
        rel_tol=1e-3,
        unit=" m",
        mistakes=_fastest_falling_mistakes,
    ),
    Exercise(
        id="ch3.ex3",
        question="With no control, the corrected plant's tilt grows as e^(p t), p its unstable pole. At what "
                 "sample time T, in seconds, does it grow by 10 % from one sample to the next (z = e^(p T) = 1.1)?",
        answer=_sample_time_for_growth,
        hint="z = e^(p T) = 1.1 gives T = ln(1.1) / p, with p the corrected plant's unstable pole (its largest "
             "real pole, about 6.5 rad/s).",
        kind="compute",
        rel_tol=1e-4,
        unit=" s",
        mistakes=_sample_time_mistakes,
    ),
]
