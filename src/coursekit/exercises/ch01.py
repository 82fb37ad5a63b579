"""Chapter 1's checked coding exercises (see :mod:`coursekit.exercises`)."""

from __future__ import annotations

from coursekit.exercises import Exercise

#: Exercise ch1.ex1: how far (m) the batteries move the centre of mass up, away from the axle.
EX1_RAISE = 0.02


def _axle_inertia(chassis_inertia: str = "uniform-rectangle", raise_by: float = EX1_RAISE) -> float:
    """``J_p + m_p (l + raise_by)^2``: the chassis's inertia about the axle, its centre of mass raised."""
    from coursekit.params import TwoWheeledPendulumParams

    p = TwoWheeledPendulumParams(chassis_inertia=chassis_inertia)  # type: ignore[arg-type]
    return TwoWheeledPendulumParams(chassis_inertia=chassis_inertia, l=p.l + raise_by).J_about_axle  # type: ignore[arg-type]


def _axle_inertia_raised() -> float:
    return _axle_inertia()


def _axle_inertia_mistakes() -> dict[str, float]:
    from coursekit.params import TwoWheeledPendulumParams

    p = TwoWheeledPendulumParams(chassis_inertia="uniform-rectangle")
    return {
        "Table 3's l, not raised (the value printed in the chapter)": p.J_about_axle,
        "the parallel-axis term of the 2 cm only, added to Table 3's": p.J_about_axle + p.m_p * EX1_RAISE**2,
        "J_p of Eq. (62) as printed, m_p (L + H)^2 / 12": _axle_inertia("eq62-as-printed"),
        "J_p alone, without the parallel-axis term": p.J_p,
    }


def _propeller_free_period() -> float:
    import math

    from coursekit.params import PropellerPendulumParams

    p = PropellerPendulumParams()
    return 2 * math.pi / (p.omega_n * math.sqrt(1 - p.zeta**2))


def _propeller_period_mistakes() -> dict[str, float]:
    import math

    from coursekit.params import PropellerPendulumParams

    p = PropellerPendulumParams()
    omega_d = p.omega_n * math.sqrt(1 - p.zeta**2)
    return {
        "the undamped period 2 pi / omega_n": 2 * math.pi / p.omega_n,
        "1 / omega_d, without the 2 pi": 1 / omega_d,
        "omega_d itself, in rad/s": omega_d,
        "omega_n sqrt(1 - zeta) (the square forgotten), then 2 pi over it": 2 * math.pi / (p.omega_n * math.sqrt(1 - p.zeta)),
    }


#: Exercise ch1.ex3: a swing test's gyro peaks (rad/s), the first and the one ``EX3_CYCLES`` periods later.
EX3_FIRST = 1.50
EX3_LAST = 0.95
EX3_CYCLES = 6
#: Exercise ch1.ex4: a measured damped swing period (s), and its damping ratio.
EX4_PERIOD = 0.66
EX4_ZETA = 0.02


def _decrement_zeta() -> float:
    import math

    delta = math.log(EX3_FIRST / EX3_LAST) / EX3_CYCLES
    return delta / math.sqrt(4 * math.pi**2 + delta**2)


def _decrement_mistakes() -> dict[str, float]:
    import math

    delta = math.log(EX3_FIRST / EX3_LAST) / EX3_CYCLES
    whole = math.log(EX3_FIRST / EX3_LAST)
    return {
        "the decrement over all six periods, not per period": whole / math.sqrt(4 * math.pi**2 + whole**2),
        "the decrement delta itself, not zeta": delta,
        "pi instead of 2 pi (a half-period formula)": delta / math.sqrt(math.pi**2 + delta**2),
        "log10 instead of the natural logarithm": (math.log10(EX3_FIRST / EX3_LAST) / EX3_CYCLES)
        / math.sqrt(4 * math.pi**2 + (math.log10(EX3_FIRST / EX3_LAST) / EX3_CYCLES) ** 2),
        "the ratio upside down, ln(x_last / x_first)": -delta / math.sqrt(4 * math.pi**2 + delta**2),
    }


def _swing_inertia(subtract: bool = True, undamp: bool = True) -> float:
    import math

    from coursekit.params import TwoWheeledPendulumParams

    p = TwoWheeledPendulumParams()
    T0 = EX4_PERIOD * math.sqrt(1 - EX4_ZETA**2) if undamp else EX4_PERIOD
    return p.m_p * p.g * p.l * T0**2 / (4 * math.pi**2) - (p.m_p * p.l**2 if subtract else 0.0)


def _swing_inertia_answer() -> float:
    return _swing_inertia()


def _swing_inertia_mistakes() -> dict[str, float]:
    import math

    from coursekit.params import TwoWheeledPendulumParams

    p = TwoWheeledPendulumParams()
    return {
        "the inertia about the axle, m_p l^2 not subtracted": _swing_inertia(subtract=False),
        "2 pi instead of 4 pi^2 under T^2": p.m_p * p.g * p.l * EX4_PERIOD**2 / (2 * math.pi) - p.m_p * p.l**2,
        "T instead of T^2": p.m_p * p.g * p.l * EX4_PERIOD / (4 * math.pi**2) - p.m_p * p.l**2,
        "Table 3's J_p, not the measured one": p.J_p,
        "T_d sqrt(1 + zeta^2) (the sign of the damping correction)":
            p.m_p * p.g * p.l * EX4_PERIOD**2 * (1 + EX4_ZETA**2) / (4 * math.pi**2) - p.m_p * p.l**2,
    }


#: Chapter 1's exercises, in the order the chapter asks them.
EXERCISES: list[Exercise] = [
    Exercise(
        id="ch1.ex1",
        question="The batteries are moved so that the centre of mass sits 2 cm higher (l + 0.02 m); the "
                 "chassis's inertia about its own centre of mass, J_p (uniform-rectangle formula), does not "
                 "change. What is the chassis's inertia about the wheel axle now, in kg m^2?",
        answer=_axle_inertia_raised,
        hint="The parallel-axis theorem takes the whole distance from the axle: J_p + m_p (l + 0.02)^2, "
             "with J_p = m_p (L^2 + H^2) / 12 from the fields of TwoWheeledPendulumParams().",
        kind="change-parameter",
        rel_tol=1e-3,
        unit=" kg m^2",
        mistakes=_axle_inertia_mistakes,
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
        mistakes=_propeller_period_mistakes,
    ),
    Exercise(
        id="ch1.ex3",
        question="In a swing test the gyro's positive peaks fall from 1.50 rad/s to 0.95 rad/s over six "
                 "periods. What is the damping ratio zeta of the swing?",
        answer=_decrement_zeta,
        hint="The decrement is per period: delta = ln(x_first / x_last) / 6, the natural logarithm; then "
             "zeta = delta / sqrt(4 pi^2 + delta^2).",
        kind="compute",
        rel_tol=1e-3,
        mistakes=_decrement_mistakes,
    ),
    Exercise(
        id="ch1.ex4",
        question="Another chassis, with Table 3's m_p and l, swings with a damped period of 0.66 s and a "
                 "damping ratio of 0.02. What is its J_p about its own centre of mass, in kg m^2?",
        answer=_swing_inertia_answer,
        hint="Undo the damping first, T_0 = T_d sqrt(1 - zeta^2); then J_p = m_p g l T_0^2 / (4 pi^2) - m_p l^2 "
             "(the swing measures the inertia about the axle; the parallel-axis term comes off).",
        kind="compute",
        rel_tol=1e-3,
        unit=" kg m^2",
        mistakes=_swing_inertia_mistakes,
    ),
]
