"""Chapter 6's checked coding exercises (see :mod:`coursekit.exercises`)."""

from __future__ import annotations

from coursekit.exercises import Exercise

#: Exercise ch6.ex1: teles2019's K_d is multiplied by this factor.
EX1_KD_FACTOR = 2.0
#: Exercise ch6.ex2: how close (relative) the largest |z| must come to its short-period limit.
EX2_CLOSENESS = 0.01


def _propeller_limit(kd_factor: float = EX1_KD_FACTOR, version: str = "printed") -> float:
    from coursekit.plants import PROPELLER
    from coursekit.studies.discrete_pid import PROPELLER_PID
    from coursekit.studies.sample_time import stability_limit

    kp, ki, kd = PROPELLER_PID
    limit = stability_limit(PROPELLER.transfer_function(version), (kp, ki, kd_factor * kd), t_max=1.0).limit
    if limit is None:  # pragma: no cover - the chapter shows it is stable at small T
        raise ValueError("the propeller loop is unstable at every sample time")
    return float(limit)


def _propeller_limit_doubled_kd() -> float:
    return _propeller_limit()


def _propeller_limit_mistakes() -> dict[str, float]:
    from coursekit.plants import PROPELLER
    from coursekit.studies.discrete_pid import PROPELLER_PID
    from coursekit.studies.sample_time import stability_limit

    kp, ki, kd = PROPELLER_PID
    report = _propeller_limit(1.0)
    both = stability_limit(PROPELLER.transfer_function("printed"),
                           tuple(EX1_KD_FACTOR * g for g in PROPELLER_PID), t_max=1.0).limit
    return {
        "the report's gains, K_d not doubled (the chapter's value)": report,
        "the report's limit halved, as if the limit fell with K_d": report / EX1_KD_FACTOR,
        "all three gains doubled": float(both) if both is not None else float("inf"),
    }


def _short_period_limit() -> float:
    """``|b K_d|``: where the extra pole of the thesis's PID loop on Eq. (64) goes as ``T -> 0``."""
    from coursekit.plants import ROBOT
    from coursekit.studies.discrete_pid import THESIS_PID

    G = ROBOT.transfer_function("published")
    b = float(G.num[0][0][0] / G.den[0][0][0])
    return abs(b * THESIS_PID[2])


def _radius(sample_time: float) -> float:
    from coursekit.plants import ROBOT
    from coursekit.sim.poles import loop_poles
    from coursekit.studies.discrete_pid import THESIS_PID

    return float(loop_poles(ROBOT.transfer_function("published"), THESIS_PID, sample_time).radius[0])


def _period_within(closeness: float = EX2_CLOSENESS) -> float:
    """The sample time (s) below which the largest |z| is within ``closeness`` of ``|b K_d|``."""
    from scipy.optimize import brentq

    target = (1.0 + closeness) * _short_period_limit()
    return float(brentq(lambda T: _radius(T) - target, 1e-6, 0.05, xtol=1e-12, rtol=1e-10))


def _period_within_one_percent() -> float:
    return _period_within()


def _period_mistakes() -> dict[str, float]:
    return {
        "1 ms, a round guess": 0.001,
        "5 ms, the thesis's period": 0.005,
        "within 10 %, not 1 %": _period_within(10 * EX2_CLOSENESS),
        "within 0.1 %, a factor of ten off": _period_within(EX2_CLOSENESS / 10),
    }


#: Chapter 6's exercises, in the order the chapter asks them.
EXERCISES: list[Exercise] = [
    Exercise(
        id="ch6.ex1",
        question="Double the K_d of teles2019's pole-placement PID (K_p and K_i as the report's). Run as a "
                 "discrete PID with a zero-order hold on the printed propeller plant, up to which sample time "
                 "T is the loop stable? (in s)",
        answer=_propeller_limit_doubled_kd,
        hint="The limit does not scale with K_d: bisect on T, stable while the largest |z| of the closed-loop "
             "poles is below 1 (radius_over_sample_times on a grid, then loop_poles near the crossing), or use "
             "stability_limit with the new gains and t_max=1.0.",
        kind="find-limit",
        rel_tol=1e-3,
        unit=" s",
        mistakes=_propeller_limit_mistakes,
    ),
    Exercise(
        id="ch6.ex2",
        question="As T shrinks, the largest |z| of the thesis's PID loop on Eq. (64) (the published plant) "
                 "tends to |b K_d|, not to 1. Below which sample time T is it within 1 % of that limit "
                 "(|z| <= 1.01 |b K_d|)? (in s)",
        answer=_period_within_one_percent,
        hint="Compute |b K_d| from the plant's numerator and the thesis's K_d, then bisect on T (or use "
             "scipy.optimize.brentq) on loop_poles(G, THESIS_PID, T).radius[0] - 1.01 |b K_d|; the radius "
             "falls as T shrinks.",
        kind="find-limit",
        rel_tol=1e-3,
        unit=" s",
        mistakes=_period_mistakes,
    ),
]
