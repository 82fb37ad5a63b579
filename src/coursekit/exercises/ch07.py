"""Chapter 7's checked coding exercises (see :mod:`coursekit.exercises`).

Each runs the twin a few times (well under a second in all); the scenarios are the
chapter's exercises ``ex-twin-kp``, ``ex-twin-imu``, ``ex-twin-noise`` and ``ex-twin-windup``.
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


#: Exercise ch7.ex4's release tilt, deg (the chapter's windup experiment releases from 15 deg).
WINDUP_TILT = 20.0


def _clamped_peak() -> float:
    from coursekit.studies import firmware_limits as fl

    return fl.windup_run("clamp", tilt=WINDUP_TILT).peak_integrator


def _clamped_peak_mistakes() -> dict[str, float]:
    from coursekit.studies import firmware_limits as fl

    return {
        "no anti-windup: the free integrator's peak": fl.windup_run("none", tilt=WINDUP_TILT).peak_integrator,
        "the listing's velocity form, not conditional integration":
            fl.windup_run("listing", tilt=WINDUP_TILT).peak_integrator,
        "the chapter's 15 deg release, not 20 deg": fl.windup_run("clamp").peak_integrator,
        "the output clamp itself": fl.COMMAND_LIMIT,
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
    Exercise(
        id="ch7.ex4",
        question="Write the listing's PID in positional form with conditional integration (skip the period's "
                 "integral increment when the output is clamped at +-300 and the increment pushes further): "
                 "released from 20 deg in 1/16 step with the engage angle at 30 deg, what is the peak |I|, "
                 "in speed units?",
        answer=_clamped_peak,
        hint="dI = ki/2 (e + e1); v = kp e + I + dI + kd (e - e1); u = clip(v, -300, 300); add dI to I only if "
             "u == v or dI pulls v back towards the clamp. Run it as a law: run(Scenario(4.0, 20.0), "
             "Hardware(microstep=16), st.CONFIGS['stability'].with_(engage_angle=30.0), law=...).",
        kind="design",
        rel_tol=1e-3,
        unit=" speed units",
        mistakes=_clamped_peak_mistakes,
    ),
]
