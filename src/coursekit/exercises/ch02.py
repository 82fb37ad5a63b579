"""Chapter 2's checked coding exercises (see :mod:`coursekit.exercises`)."""

from __future__ import annotations

from coursekit.exercises import Exercise

#: How much heavier the chassis of exercise ch2.ex1 is than Table 3's.
EX1_MASS_FACTOR = 1.5


def _coefficient(number: int, which: str, **changes: object) -> float:
    """The coefficient of theta_p'' (``which="theta"``) or x'' (``"x"``) on the left of the
    course's Eq. (number), with Table 3's numbers changed by ``changes``."""
    import sympy as sp

    from coursekit.models import twip
    from coursekit.params import TwoWheeledPendulumParams

    eq = twip.derivation()[number]
    target = twip.D2(twip.theta) if which == "theta" else twip.D2(twip.x)
    coefficient = sp.expand(eq.lhs).coeff(target)
    jr = changes.pop("J_r", None)
    values = twip.numeric_values(TwoWheeledPendulumParams(**changes))  # type: ignore[arg-type]
    if jr is not None:
        values[twip.J_r] = float(jr)  # type: ignore[arg-type]
    return float(coefficient.subs(values))


def _heavier_chassis() -> float:
    from coursekit.params import TwoWheeledPendulumParams

    m_p = EX1_MASS_FACTOR * TwoWheeledPendulumParams().m_p
    return _coefficient(40, "theta", m_p=m_p, chassis_inertia="uniform-rectangle")


def _ring_wheels() -> float:
    from coursekit.params import TwoWheeledPendulumParams

    p = TwoWheeledPendulumParams()
    return _coefficient(44, "x", J_r=p.m_r * p.R**2)


def _heavier_chassis_mistakes() -> dict[str, float]:
    from coursekit.params import TwoWheeledPendulumParams

    p = TwoWheeledPendulumParams(chassis_inertia="uniform-rectangle")
    heavy = EX1_MASS_FACTOR * p.m_p
    return {
        "Table 3's chassis, not made heavier": _coefficient(40, "theta", chassis_inertia="uniform-rectangle"),
        "only m_p l^2 made heavier, J_p left at Table 3's": p.J_p + heavy * p.l**2,
        "only J_p made heavier, m_p l^2 left at Table 3's": EX1_MASS_FACTOR * p.J_p + p.m_p * p.l**2,
        "J_p of Eq. (62) as printed": _coefficient(40, "theta", m_p=heavy),
    }


def _ring_wheels_mistakes() -> dict[str, float]:
    from coursekit.params import TwoWheeledPendulumParams

    p = TwoWheeledPendulumParams()
    return {
        "Table 3's discs, not changed to rings": _coefficient(44, "x"),
        "the wheels' inertia left out, m_p + 2 m_r": p.m_p + 2 * p.m_r,
        "the chassis left out, 2 m_r + 2 J_r / R^2": 4 * p.m_r,
    }


#: Chapter 2's exercises, in the order the chapter asks them.
EXERCISES: list[Exercise] = [
    Exercise(
        id="ch2.ex1",
        question="Redo the chassis's rotation balance for a chassis 50 % heavier than Table 3's "
                 "(same size, J_p by the uniform-rectangle formula). What is the coefficient of "
                 "theta_p'' in Eq. (40), in kg m^2?",
        answer=_heavier_chassis,
        hint="After eliminating H and P the coefficient is J_p + m_p l^2; both terms grow with m_p. "
             "Substitute m_p = 1.5 x 0.850 kg and J_p = m_p (L^2 + H^2) / 12.",
        kind="derive",
        rel_tol=1e-3,
        unit=" kg m^2",
        mistakes=_heavier_chassis_mistakes,
    ),
    Exercise(
        id="ch2.ex2",
        question="Replace each wheel's uniform disc (J_r = m_r R^2 / 2) by a thin ring of the same "
                 "mass and radius (J_r = m_r R^2). What is the coefficient of x'' in Eq. (44), the "
                 "robot's effective mass, in kg?",
        answer=_ring_wheels,
        hint="The coefficient is m_p + 2 m_r + 2 J_r / R^2; with a ring 2 J_r / R^2 = 2 m_r.",
        kind="change-parameter",
        rel_tol=1e-3,
        unit=" kg",
        mistakes=_ring_wheels_mistakes,
    ),
]
