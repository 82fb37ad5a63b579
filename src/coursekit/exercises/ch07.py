"""Chapter 7's checked coding exercises (see :mod:`coursekit.exercises`).

Each runs the twin a few times (well under a second in all); the scenarios are the
chapter's exercises ``ex-twin-kp``, ``ex-twin-imu`` and ``ex-twin-noise``.
"""

from __future__ import annotations

from coursekit.exercises import Exercise

#: The scan of exercise ch7.ex1: integer stability gains K_p from 1 to 39.
KP_SCAN = range(1, 40)
#: Exercise ch7.ex3's seeds.
NOISE_SEEDS = range(5)


def _smallest_kp() -> float:
    from coursekit.sim.twin import Hardware, Scenario, run
    from coursekit.studies import twin as st

    for kp in KP_SCAN:
        options = st.CONFIGS["stability"].with_(stability_gains=(float(kp), 1.0, 2.0))
        if run(Scenario(4.0, 3.0), Hardware(microstep=8), options).balanced:
            return float(kp)
    raise ValueError("no stability gain of the scan balances the twin")  # pragma: no cover


def _imu_error_at_top() -> float:
    import numpy as np

    from coursekit.sim.twin import Hardware, Push, Scenario, corrected_params, run
    from coursekit.studies import twin as st

    r = run(Scenario(4.0, 0.0, push=Push(2.0, 0.1, 2.0)), Hardware(microstep=4, imu_height=corrected_params().H),
            st.CONFIGS["stability"])
    return float(np.max(np.abs(r.estimate - r.tilt)))


def _noisy_oscillation() -> float:
    from coursekit.sim.twin import Hardware, Scenario, run
    from coursekit.studies import twin as st

    runs = [run(Scenario(6.0, 3.0), Hardware(microstep=8, noise=True, bias=True, seed=s), st.CONFIGS["stability"])
            for s in NOISE_SEEDS]
    return float(max(st.regulation(r).oscillation for r in runs))


def _smallest_kp_mistakes() -> dict[str, float]:
    kp = _smallest_kp()
    return {"one below, the last gain that falls": kp - 1.0, "one above": kp + 1.0,
            "not rounded to the integer the scan asks for": kp - 0.4}


def _imu_error_mistakes() -> dict[str, float]:
    import math

    import numpy as np

    from coursekit.sim.twin import Hardware, Push, Scenario, run
    from coursekit.studies import twin as st

    at_top = _imu_error_at_top()
    r = run(Scenario(4.0, 0.0, push=Push(2.0, 0.1, 2.0)), Hardware(microstep=4), st.CONFIGS["stability"])
    return {
        "the IMU at its usual height (the chapter's run)": float(np.max(np.abs(r.estimate - r.tilt))),
        "in radians, not degrees": math.radians(at_top),
        "the largest |tilt|, not the estimate's error": float(np.max(np.abs(r.tilt))),
    }


def _noisy_oscillation_mistakes() -> dict[str, float]:
    import math

    from coursekit.sim.twin import Hardware, Scenario, run
    from coursekit.studies import twin as st

    worst = _noisy_oscillation()
    quiet = run(Scenario(6.0, 3.0), Hardware(microstep=8), st.CONFIGS["stability"])
    each = [st.regulation(run(Scenario(6.0, 3.0), Hardware(microstep=8, noise=True, bias=True, seed=s),
                              st.CONFIGS["stability"])).oscillation for s in NOISE_SEEDS]
    return {
        "noise and bias off": st.regulation(quiet).oscillation,
        "the mean of the five seeds, not the largest": sum(each) / len(each),
        "in radians, not degrees": math.radians(worst),
    }


#: Chapter 7's exercises, in the order the chapter asks them.
EXERCISES: list[Exercise] = [
    Exercise(
        id="ch7.ex1",
        question="What is the smallest integer stability K_p (K_i = 1, K_d = 2) for which the 3 deg release "
                 "balances in 1/8 step with the speed loop off?",
        answer=_smallest_kp,
        hint="Scan kp = 1, 2, 3, ... with run(Scenario(4.0, 3.0), Hardware(microstep=8), "
             "st.CONFIGS['stability'].with_(stability_gains=(kp, 1.0, 2.0))) and stop at the first .balanced.",
        kind="find-limit",
        abs_tol=1e-9,
        rel_tol=1e-9,
        mistakes=_smallest_kp_mistakes,
    ),
    Exercise(
        id="ch7.ex2",
        question="With the IMU at the top of the chassis (imu_height = corrected_params().H), 1/4 step, pushed "
                 "with Push(2.0, 0.1, 2.0): what is the largest |estimate - tilt|, in degrees?",
        answer=_imu_error_at_top,
        hint="Run Scenario(4.0, 0.0, push=Push(2.0, 0.1, 2.0)) with Hardware(microstep=4, imu_height=H) and "
             "st.CONFIGS['stability'], then take np.max(np.abs(run.estimate - run.tilt)).",
        kind="change-parameter",
        rel_tol=1e-3,
        unit=" deg",
        mistakes=_imu_error_mistakes,
    ),
    Exercise(
        id="ch7.ex3",
        question="With noise and bias on (seeds 0 to 4, 1/8 step, 3 deg release over 6 s): what is the largest "
                 "residual oscillation st.regulation(run).oscillation, in degrees?",
        answer=_noisy_oscillation,
        hint="Run Scenario(6.0, 3.0) with Hardware(microstep=8, noise=True, bias=True, seed=s) for s in range(5) "
             "and take the max of st.regulation(r).oscillation.",
        kind="compute",
        rel_tol=1e-3,
        unit=" deg",
        mistakes=_noisy_oscillation_mistakes,
    ),
]
