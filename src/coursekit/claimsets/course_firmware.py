"""The course's own statements (source ``course2026``) of chapter 7's saturation, anti-windup and quantization.

Same contract as :mod:`coursekit.claimsets.course`: each number, word or law the chapter states
about a result is a claim recomputed independently of the code that produced what the page shows.

* the windup experiment (:func:`coursekit.studies.firmware_limits.windup_run`, on the twin) against
  the same loop simulated without the twin (:func:`~coursekit.studies.firmware_limits.plain_loop`:
  python-control's sampled linear robot, a lagged ideal sensor, the PID written again);
* the velocity form as back-calculation with tracking gain 1: the twin's two runs against each other;
* the quanta (:func:`~coursekit.studies.firmware_limits.quanta`) against the firmware mirror's own
  routines and Table 2;
* the limit cycle's cause (the integer timer's slowest rate) on the twin and on the plain loop.
"""

from __future__ import annotations

import math

import numpy as np

from coursekit.claims import Claim, Tolerance
from coursekit.sources import cintra2021 as _CINTRA

_COURSE = "course2026"
_WHERE = "Chapter 7, sec-twin-limits"


def _fl():  # type: ignore[no-untyped-def]
    from coursekit.studies import firmware_limits as fl

    return fl


def _falls_word(fell: bool) -> str:
    return "falls" if fell else "recovers"


def _winds(peak: float, limit: float) -> str:
    return "winds far beyond the clamp" if peak > 2.0 * limit else "stays near the clamp"


def _exercise_words(fell: bool, peak: float, limit: float) -> str:
    return f"{_falls_word(fell)}, integrator {'past' if peak > limit else 'inside'} the clamp"


def _velocity_is_back_calculation() -> float:
    """Largest |command| difference between the listing's dPID and back-calculation with k_t = 1 on the twin."""
    from coursekit.sim.twin import Hardware, Scenario, run

    fl = _fl()
    case = fl.WINDUP_CASE
    opts = fl.case_options(case["engage_angle"])
    law = fl.PositionalPID(*opts.stability_gains, anti_windup="back-calculation", tracking=1.0)
    r = run(Scenario(case["duration"], case["tilt"]), Hardware(microstep=case["microstep"]), opts, law=law)
    listing = fl.windup_run("listing")
    return float(np.max(np.abs(r.command - listing.command)))


def _gyro_lsb_from_imu_model() -> float:
    from coursekit.sim.imu import ImuModel

    fl = _fl()
    imu = ImuModel(0.0, fl.PERIOD, _CINTRA.TABLE3_GRAVITY.value)
    return 1e6 * math.degrees(fl.PERIOD / imu.gyro_lsb)


def _batch_oscillation_4() -> float:
    from coursekit.sim.twin import Hardware, Scenario
    from coursekit.sim.twin_batch import run_batch
    from coursekit.sources import cintra2021 as src
    from coursekit.studies import twin as st

    res = run_batch(Scenario(6.0, src.FIG43_RELEASE_ANGLE.value), Hardware(microstep=4),
                    np.array([src.APPENDIX_XI_STABILITY_GAINS.value], dtype=float),
                    options=st.CONFIGS["stability"], record=True)
    tilt = np.asarray(res.tilt)[0]
    t = np.arange(tilt.size) * _fl().PERIOD
    return float(np.ptp(tilt[t >= t[-1] - 2.0]))


def _timer_floor_from_mirror() -> float:
    """The mirror's own routines: the timer period of a speed far below one unit, and its step rate."""
    from coursekit.sim.firmware import step_rate, timer_period

    ocr, direction = timer_period(0.01, 0.01)
    return step_rate(ocr, direction)


def _wheel_steps_from_table2() -> list[float]:
    from coursekit.sources import cintra2021 as src

    return [360.0 / ppr for ppr in src.TABLE2_PULSES_PER_REV.value]


def _cycle_cause(ratio: float) -> str:
    return "the timer's slowest rate" if ratio > 10.0 else "something else"


def _twin_cycle_ratio(microstep: int) -> float:
    fl = _fl()
    (c,) = [c for c in fl.limit_cycles() if c.microstep == microstep]
    return c.oscillation / max(c.oscillation_exact, 1e-12)


def _plain_cycle_ratio(microstep: int) -> float:
    fl = _fl()
    listing = fl.plain_loop("listing", microstep, 3.0, 6.0, "listing").oscillation()
    exact = fl.plain_loop("listing", microstep, 3.0, 6.0, "exact").oscillation()
    return listing / max(exact, 1e-12)


def _speed_limit_rpm(microstep: int) -> float:
    """MAX_SPEED as a wheel speed, from the balance laws' unit conversion (``Units``)."""
    from coursekit.sim.laws import Units
    from coursekit.sources import cintra2021 as src

    return abs(src.APPENDIX_XI_SPEED_LIMIT.value * Units(microstep).rate_per_unit) * 60.0 / (2.0 * math.pi)


def claims() -> list[Claim]:
    fl = _fl()
    limit = fl.COMMAND_LIMIT
    out = [
        Claim(
            id="course.ch7.limits.windup_falls", source=_COURSE, where=_WHERE,
            quantity="the 15 deg release in 1/16 step (engaging up to 30 deg) with the positional PID and no "
                     "anti-windup",
            published=_falls_word(fl.windup_run("none").fell), unit="",
            recompute=lambda: _falls_word(fl.plain_loop("none").fell),
            compare=lambda p, r: p == r, verdict="reproduced",
            note="The plain linear loop (python-control's sampled robot, no twin) falls too."),
        Claim(
            id="course.ch7.limits.windup_peak", source=_COURSE, where=_WHERE,
            quantity="the free integrator's peak |I| before the fall, against the output clamp of 300",
            published=_winds(fl.windup_run("none").peak_integrator, limit), unit="",
            recompute=lambda: _winds(fl.plain_loop("none").peak_integrator, limit),
            compare=lambda p, r: p == r, verdict="reproduced",
            note="Both loops wind to about eight times the clamp; the trajectories differ in detail (the "
                 "plain loop has no accelerometer path and no nonlinearity), the windup does not."),
        Claim(
            id="course.ch7.limits.windup_peak_value", source=_COURSE, where=_WHERE,
            quantity="the free integrator's peak |I| before the fall, as a multiple of the output clamp",
            published=fl.windup_run("none").peak_integrator / limit, unit="",
            recompute=lambda: fl.plain_loop("none").peak_integrator / limit, tolerance=Tolerance(rel=0.1),
            verdict="reproduced",
            note="The plain linear loop's free integrator peaks within 10 % of the twin's, although it falls "
                 "the other way, sooner: the size of the windup is the robust result, not the trajectory."),
        Claim(
            id="course.ch7.limits.gyro_lsb_per_period", source=_COURSE, where=_WHERE,
            quantity="tilt the complementary filter integrates from one gyro LSB in one 5 ms period",
            published=1e6 * fl.quanta()["gyro_lsb_per_period_deg"], unit="millionths of a degree",
            recompute=_gyro_lsb_from_imu_model, tolerance=Tolerance(rel=1e-9), verdict="reproduced",
            note="From the IMU model's LSB per rad/s (131 x 180/pi), times the period."),
        Claim(
            id="course.ch7.limits.clamp_recovers", source=_COURSE, where=_WHERE,
            quantity="the same release with conditional integration",
            published=_falls_word(fl.windup_run("clamp").fell), unit="",
            recompute=lambda: _falls_word(fl.plain_loop("clamp").fell),
            compare=lambda p, r: p == r, verdict="reproduced",
            note="The plain linear loop recovers too."),
        Claim(
            id="course.ch7.limits.clamp_peak", source=_COURSE, where=_WHERE,
            quantity="peak |I| with conditional integration", published=fl.windup_run("clamp").peak_integrator,
            unit="speed units", recompute=lambda: fl.plain_loop("clamp").peak_integrator,
            tolerance=Tolerance(rel=0.02), verdict="reproduced",
            note="The plain linear loop's peak integrator agrees within 2 %."),
        Claim(
            id="course.ch7.limits.clamp_recovery_time", source=_COURSE, where=_WHERE,
            quantity="time after which the tilt stays within 1 deg, conditional integration (twin)",
            published=fl.windup_run("clamp").recovery_time, unit="s",
            recompute=lambda: fl.windup_run("listing").recovery_time, tolerance=Tolerance(abs=0.05),
            verdict="reproduced",
            note="The listing's own dPID (the firmware mirror's code, not the positional law) recovers "
                 "within 0.05 s of it: the two anti-windup schemes act alike here."),
        Claim(
            id="course.ch7.limits.velocity_is_back_calculation", source=_COURSE, where=_WHERE,
            quantity="largest |controlOutput| difference, listing's dPID against back-calculation with "
                     "k_t = 1, on the twin",
            published=0.0, unit="speed units", recompute=_velocity_is_back_calculation,
            tolerance=Tolerance(abs=1e-6), verdict="reproduced",
            note="The velocity form adds its increment to the clamped output, which is back-calculation "
                 "with a tracking gain of one per period (formula velocity_form_integrator)."),
        Claim(
            id="course.ch7.limits.speed_limit_rpm_16", source=_COURSE, where=_WHERE,
            quantity="MAX_SPEED (300 speed units) as a wheel speed in 1/16 step",
            published=300.0 * 25.0 * 60.0 / _CINTRA.TABLE2_PULSES_PER_REV.value[-1], unit="RPM",
            recompute=lambda: _speed_limit_rpm(16), tolerance=Tolerance(rel=1e-9), verdict="reproduced",
            note="300 units x 25 pulses/s / 3200 pulses per revolution, by the balance laws' unit conversion."),
        Claim(
            id="course.ch7.limits.accel_lsb_tilt", source=_COURSE, where=_WHERE,
            quantity="tilt of one accelerometer LSB of ay at upright (+-2 g, 16384 LSB/g)",
            published=fl.quanta()["accel_lsb_tilt_deg"], unit="deg",
            recompute=lambda: math.degrees(1.0 / _CINTRA.APPENDIX_XV_IMU_CONFIG.value[2]), tolerance=Tolerance(rel=1e-6),
            verdict="reproduced", note="The small-angle value 1/16384 rad agrees with atan2(1, 16384)."),
        Claim(
            id="course.ch7.limits.timer_floor", source=_COURSE, where=_WHERE,
            quantity="the slowest STEP rate of the integer timer (any small nonzero speed)",
            published=fl.quanta()["timer_floor_rate"], unit="pulse/s", recompute=_timer_floor_from_mirror,
            tolerance=Tolerance(rel=1e-12), verdict="reproduced",
            note="The firmware mirror's timer_period and step_rate give 2 MHz / 65536 for a speed of 0.01."),
        Claim(
            id="course.ch7.limits.wheel_step", source=_COURSE, where=_WHERE,
            quantity="wheel angle of one micro-step, full to 1/16 step",
            published=[fl.quanta()["wheel_step_deg"][m] for m in fl.MICROSTEPS], unit="deg",
            recompute=_wheel_steps_from_table2, tolerance=Tolerance(rel=1e-12), verdict="reproduced",
            note="360 degrees over Table 2's pulses per revolution."),
    ]
    tilt = 20.0                                          # exercise ex-twin-windup's release tilt
    for controller, said in (("none", "falls, its integrator past the clamp"),
                             ("clamp", "recovers, its integrator inside the clamp")):
        out.append(Claim(
            id=f"course.ch7.limits.exercise_{controller}", source=_COURSE, where="Chapter 7, exercise ex-twin-windup",
            quantity=f"the 20 deg release in 1/16 step, positional PID, anti-windup {controller!r}",
            published=_exercise_words(fl.windup_run(controller, tilt=tilt).fell,
                                      fl.windup_run(controller, tilt=tilt).peak_integrator, limit),
            unit="", recompute=lambda c=controller: _exercise_words(
                fl.plain_loop(c, tilt=tilt).fell, fl.plain_loop(c, tilt=tilt).peak_integrator, limit),
            compare=lambda p, r: p == r, verdict="reproduced",
            note=f"The solution says the run {said}; the plain linear loop agrees."))
    out.append(Claim(
        id="course.ch7.limits.limit_cycle_4", source=_COURSE, where=_WHERE,
        quantity="residual oscillation (tilt peak-to-peak, last 2 s) of the 3 deg release in 1/4 step, "
                 "the listing's integer timer",
        published=[c.oscillation for c in fl.limit_cycles() if c.microstep == 4][0], unit="deg",
        recompute=_batch_oscillation_4, tolerance=Tolerance(rel=0.1), verdict="reproduced",
        note="The vectorised twin (coursekit.sim.twin_batch, a separate implementation of the same loop) "
             "gives the same limit cycle."))
    for m in (2, 4):
        out.append(Claim(
            id=f"course.ch7.limits.limit_cycle_cause_{m}", source=_COURSE, where=_WHERE,
            quantity=f"what sets the residual oscillation of the 3 deg release in 1/{m} step",
            published=_cycle_cause(_twin_cycle_ratio(m)), unit="",
            recompute=lambda m=m: _cycle_cause(_plain_cycle_ratio(m)), compare=lambda p, r: p == r,
            verdict="reproduced",
            note="With an exact timer the oscillation falls more than tenfold, on the twin and in the plain "
                 "linear loop with the same integer timer written again."))
    return out
