"""Chapter 6's checked coding exercises (see :mod:`coursekit.exercises`)."""

from __future__ import annotations

from coursekit.exercises import Exercise

#: Exercise ch6.ex2: the short sample period (s) the thesis's PID is tried at.
EX2_SAMPLE_TIME = 0.001


def _propeller_limit() -> float:
    from coursekit.plants import PROPELLER
    from coursekit.studies.discrete_pid import PROPELLER_PID
    from coursekit.studies.sample_time import stability_limit

    limit = stability_limit(PROPELLER.transfer_function("printed"), PROPELLER_PID, t_max=1.0).limit
    if limit is None:  # pragma: no cover - the chapter shows it is stable at small T
        raise ValueError("the propeller loop is unstable at every sample time")
    return float(limit)


def _thesis_radius_short_period() -> float:
    from coursekit.studies.discrete_pid import twip_thesis_loop

    return float(twip_thesis_loop("published", EX2_SAMPLE_TIME).radius)


#: Chapter 6's exercises, in the order the chapter asks them.
EXERCISES: list[Exercise] = [
    Exercise(
        id="ch6.ex1",
        question="Up to which sample time T is teles2019's pole-placement PID, run as a discrete PID with a "
                 "zero-order hold on the printed propeller plant, stable? (in s)",
        answer=_propeller_limit,
        hint="Bisect on T: the loop is stable while the largest |z| of its closed-loop poles is below 1 "
             "(radius_over_sample_times on a grid, then loop_poles near the crossing), or use stability_limit "
             "with t_max=1.0.",
        kind="find-limit",
        rel_tol=1e-3,
        unit=" s",
    ),
    Exercise(
        id="ch6.ex2",
        question="Shrink the sample time to T = 1 ms: what is the largest |z| of the thesis's PID loop on "
                 "Eq. (64) (the published plant)?",
        answer=_thesis_radius_short_period,
        hint="twip_thesis_loop('published', 0.001).radius; a shorter period does not help, because the extra "
             "pole tends to -b K_d, outside the unit circle.",
        kind="change-parameter",
        rel_tol=1e-4,
    ),
]
