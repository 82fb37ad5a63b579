"""Claims of chapter 6, the discrete PID in the loop: cintra2021 Section 5.4, Apêndices IX-XIII,
Figs. 43-46, and teles2019's PID run as a discrete controller.

The difference equation itself (Eqs. (90)-(102)) is claimed in
:mod:`coursekit.claimsets.discrete_pid`. Here:

* **What the discretization does**, on the sampled-data loop the hardware
  has (ZOH plant, the Eq. (102) controller, 5 ms), for the published plant
  (Eq. (64)) and the corrected one, and what the firmware really runs.
* **The thesis's Chapter 7 figures**: the measured curves are not available, so what
  they show is ``not-checkable``; what their text says about the simulation
  (Apêndice IX) and about the firmware can be checked.
* **teles2019's Section 3.6 PID** run as a discrete PID on the printed plant.

Every verdict is computed by :mod:`coursekit.studies` (:mod:`~coursekit.studies.discrete_pid`,
:mod:`~coursekit.studies.sample_time`, :mod:`~coursekit.studies.firmware`); the
published numbers are read from :mod:`coursekit.sources`.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

from coursekit.claims import Claim, Tolerance
from coursekit.claimsets.discrete_pid import SOURCE, eq102_tolerance
from coursekit.design.discretization import THESIS_EQ102, THESIS_SAMPLE_TIME
from coursekit.plants import PROPELLER, ROBOT
from coursekit.sources import cintra2021 as cintra
from coursekit.sources import teles2019 as teles
from coursekit.studies.discrete_pid import (
    PROPELLER_PID,
    PROPELLER_REQUIREMENTS,
    THESIS_PID,
    TWIP_REQUIREMENTS,
    appendix_ix_loop,
    discrete_pid_study,
    twip_thesis_loop,
)
from coursekit.studies.firmware import FIRMWARE, firmware_study
from coursekit.studies.sample_time import propeller_rate_choice, stability_limit

#: Section 5.3's requirements as the claims print them: "<= 0.5 s", "<= 10 %", "< 2 %".
_SETTLING_TEXT = f"<= {cintra.SECTION_5_3_SETTLING_TIME.value:g} s"
_OVERSHOOT_TEXT = f"<= {cintra.SECTION_5_3_OVERSHOOT.value:g} %"
_ERROR_TEXT = f"< {cintra.SECTION_5_3_STEADY_STATE_ERROR.value:g} %"


# ---------------------------------------------------------------- Section 5.4 and the firmware
@lru_cache(maxsize=None)
def _loop(version: str) -> Any:
    return twip_thesis_loop(version, THESIS_SAMPLE_TIME, t_final=1.0)


@lru_cache(maxsize=None)
def _limit(version: str) -> Any:
    return stability_limit(ROBOT.transfer_function(version), THESIS_PID, label=version)


@lru_cache(maxsize=None)
def _firmware(version: str, error_sign: int) -> tuple[Any, ...]:
    return firmware_study(versions=(version,), error_signs=(error_sign,))


def _firmware_text(version: str, error_sign: int) -> str:
    cases = _firmware(version, error_sign)
    n = sum(c.stable for c in cases)
    return f"{n} of {len(cases)} micro-step modes stable"


def _firmware_all_stable(version: str, error_sign: int) -> bool:
    return all(c.stable for c in _firmware(version, error_sign))


_REQ_TEXT = {"settling_time": ("settling time (2 %)", _SETTLING_TEXT, "s"),
             "overshoot_pct": ("overshoot", _OVERSHOOT_TEXT, "%"),
             "steady_state_error_pct": ("steady-state error", _ERROR_TEXT, "%")}
_REQ_SHORT = {"settling_time": "settling", "overshoot_pct": "overshoot", "steady_state_error_pct": "ess"}


def _requirement_claim(version: str, name: str) -> Claim:
    label, printed, unit = _REQ_TEXT[name]
    cause = "method" if version == "published" else "model"
    note = ("The ZOH loop is unstable at 5 ms (twip.s54.zoh_stable.published), so it never settles; "
            "the continuous design meets the requirement only on paper, and even there its step "
            "response ends at 0.87 % of the reference (twip.fig43.simulated_final_value)."
            if version == "published" else
            "On the corrected plant the thesis's gains do not stabilize even the continuous loop "
            "(twip.s54.zoh_stable.corrected), so no requirement can be met; the gains would have to "
            "be designed again for this plant.")
    return Claim(
        id=f"twip.s54.requirements.{_REQ_SHORT[name]}.{version}",
        source=SOURCE,
        where="Section 5.3",
        quantity=f"{label} of the discrete loop (Eq. (102), ZOH, 5 ms) on the {version} plant",
        published=printed,
        unit=unit,
        recompute=lambda: getattr(_loop(version).metrics, name),
        compare=lambda _p, _r: TWIP_REQUIREMENTS.met_by(_loop(version).metrics)[name],
        verdict="differs",
        cause=cause,
        note=note,
    )


def _section54_claims() -> list[Claim]:
    out = [
        Claim(
            id="twip.s54.sample_time",
            source=SOURCE,
            where="Section 5.4",
            quantity="sample time T_a, taken from the program's execution time",
            published=THESIS_SAMPLE_TIME,
            unit="s",
            recompute=lambda: FIRMWARE.loop_period,
            tolerance=Tolerance(abs=0.0),
            verdict="reproduced",
            note="The firmware's main loop waits for sampleTime = 5000 µs (Apêndice XI), and Apêndice IX "
                 "simulates with Ts = 0.005: a fixed 5 ms period, not just 'about 5 ms'.",
        ),
        Claim(
            id="twip.s54.rule_of_thumb",
            source=SOURCE,
            where="Section 5.4",
            quantity="settling time / sample time (the rule asks for at least 15; here 0.5 s / 5 ms)",
            published=float(cintra.SECTION_5_4_RULE_OF_THUMB_RATIO.value),
            unit="",
            recompute=lambda: TWIP_REQUIREMENTS.settling_time / THESIS_SAMPLE_TIME,
            compare=lambda p, r: bool(r >= p),
            verdict="reproduced",
            note="The 5 ms sample time satisfies the thesis's rule (0.5 s / 15 = 33 ms) with room to "
                 "spare. The rule says nothing about stability, though: twip.s54.stable_sample_times.",
        ),
        Claim(
            id="twip.s54.zoh_stable.published",
            source=SOURCE,
            where="Section 5.4",
            quantity="largest |z| of the ZOH loop with the Eq. (102) controller at 5 ms, Eq. (64) plant",
            published="|z| < 1 (stable)",
            unit="",
            recompute=lambda: _loop("published").radius,
            compare=lambda _p, _r: bool(_loop("published").stable),
            verdict="differs",
            cause="method",
            note="Unstable. The continuous loop of Eq. (89) is stable only because 0.8401 K_d > 1 flips "
                 "the sign of its leading coefficient; the pole that sampling adds tends to "
                 "z = 0.8401 K_d = 1.506 as T -> 0, outside the unit circle. Apêndice IX's Tustin-mapped "
                 "plant hides this (twip.fig43.simulated_stable).",
        ),
        Claim(
            id="twip.s54.zoh_stable.corrected",
            source=SOURCE,
            where="Section 5.4",
            quantity="largest |z| of the ZOH loop with the Eq. (102) controller at 5 ms, corrected plant",
            published="|z| < 1 (stable)",
            unit="",
            recompute=lambda: _loop("corrected").radius,
            compare=lambda _p, _r: bool(_loop("corrected").stable),
            verdict="differs",
            cause="model",
            note="Unstable, for a different reason: on the corrected plant 0.3869 K_d < 1, so the "
                 "continuous loop with the thesis's gains is already unstable (a real pole near "
                 "+19 rad/s), and sampling keeps that pole.",
        ),
        Claim(
            id="twip.s54.stable_sample_times.published",
            source=SOURCE,
            where="Section 5.4",
            quantity="sample times (10 µs to 100 ms) that make the ZOH loop stable, Eq. (64) plant",
            published="T <= settling time / 15 works",
            unit="",
            recompute=lambda: _limit("published").statement,
            compare=lambda _p, _r: bool(_limit("published").any_stable),
            verdict="differs",
            cause="method",
            note="No sample time works: the smallest |z| over the whole range is the T -> 0 limit 1.506. "
                 "Sampling faster cannot repair a loop whose continuous stability depends on a "
                 "relative degree of zero.",
        ),
        Claim(
            id="twip.s54.stable_sample_times.corrected",
            source=SOURCE,
            where="Section 5.4",
            quantity="sample times (10 µs to 100 ms) that make the ZOH loop stable, corrected plant",
            published="T <= settling time / 15 works",
            unit="",
            recompute=lambda: _limit("corrected").statement,
            compare=lambda _p, _r: bool(_limit("corrected").any_stable),
            verdict="differs",
            cause="model",
            note="None: as T -> 0 the sampled loop inherits the continuous loop's unstable pole.",
        ),
    ]
    for version in ("published", "corrected"):
        for name in _REQ_TEXT:
            out.append(_requirement_claim(version, name))
    out += [
        Claim(
            id="twip.s54.firmware_coefficients",
            source=SOURCE,
            where="Apêndice XIII",
            quantity="a, b, c that the firmware's updatePID uses (Ta overwritten to 1.0; gains 12, 1, 2)",
            published=[THESIS_EQ102["a"], THESIS_EQ102["b"], THESIS_EQ102["c"]],
            unit="",
            recompute=lambda: list(FIRMWARE.coefficients),
            tolerance=Tolerance(abs=eq102_tolerance("b")),
            verdict="differs",
            cause="inconsistent-data",
            note="Section 5.4 says Eq. (102) is what the microcontroller runs; the listing computes "
                 "14.5, -15.5, 2 instead, because updatePID sets Ta = 1.0 and the stability gains are "
                 "12, 1, 2 (and setup() may replace them from EEPROM). At 5 ms these coefficients are "
                 "K_p = 12, K_i = 200, K_d = 0.01 in the Section 5.4 formulas.",
        ),
        Claim(
            id="twip.s54.firmware.r_minus_y",
            source=SOURCE,
            where="Apêndice XIII",
            quantity="the firmware's controller with e = setpoint - input stabilizes the corrected model "
                     "(every micro-step mode)",
            published="stable (the robot balances, Section 7.2)",
            unit="",
            recompute=lambda: _firmware_text("corrected", 1),
            compare=lambda _p, _r: _firmware_all_stable("corrected", 1),
            verdict="differs",
            cause="sign",
            note="With the model's sign conventions e = r - y is the wrong sign for this negative-gain "
                 "plant: unstable in every mode and on every plant version. Whether the hardware's IMU "
                 "axis and motor direction match the model's conventions is not in the thesis.",
        ),
        Claim(
            id="twip.s54.firmware.y_minus_r",
            source=SOURCE,
            where="Apêndice XIII",
            quantity="the firmware's controller with e = input - setpoint stabilizes the corrected model "
                     "(every micro-step mode)",
            published="stable (the robot balances, Section 7.2)",
            unit="",
            recompute=lambda: _firmware_text("corrected", -1),
            compare=lambda _p, _r: _firmware_all_stable("corrected", -1),
            verdict="reproduced",
            note="With the opposite error sign the firmware's gains (K_i = 200 at 5 ms, scaled to plant "
                 "units by 45/m for m micro-steps) stabilize every plant version in every mode except "
                 "full steps on Eq. (64). Its integrator is cancelled by the plant's zero at s = 0, so "
                 "the wheel speed can drift: the outer speed loop (Apêndice I) is what stops that.",
        ),
    ]
    return out


# ---------------------------------------------------------------- Chapter 7's figures
@lru_cache(maxsize=1)
def _appendix_ix() -> Any:
    return appendix_ix_loop()


_MEASURED = "Measured prototype data, which the thesis does not publish: it cannot be recomputed."


def _figure_claims() -> list[Claim]:
    return [
        Claim(
            id="twip.fig43.engage_angle",
            source=SOURCE,
            where="Fig. 43",
            quantity="release angle (about 3 deg) inside the firmware's engage band |angle| < 5 deg",
            published=cintra.FIG43_RELEASE_ANGLE.value,
            unit="deg",
            recompute=lambda: FIRMWARE.engage_angle,
            compare=lambda p, r: bool(p < r),
            verdict="reproduced",
            note="Apêndice XI starts balancing only once abs(currentAngle) < 5, so the robot must be "
                 "held nearer upright than 5 deg before the controller acts; 3 deg is.",
        ),
        Claim(
            id="twip.fig43.simulated_stable",
            source=SOURCE,
            where="Apêndice IX",
            quantity="largest |z| of Apêndice IX's closed loop (plant and PID both mapped with Tustin), "
                     "without its cancelled poles at z = 1 and z = -1",
            published="|z| < 1 (stable)",
            unit="",
            recompute=lambda: float(max(abs(p) for p in _appendix_ix().others)),
            compare=lambda _p, _r: bool(max(abs(p) for p in _appendix_ix().others) < 1.0),
            verdict="reproduced",
            note="Stable: mapping both blocks with Tustin maps the whole continuous loop, so its poles "
                 "are the Tustin images of Eq. (89)'s. The hardware holds its output (a ZOH), and that "
                 "loop is unstable (twip.s54.zoh_stable.published).",
        ),
        Claim(
            id="twip.fig43.simulated_settling",
            source=SOURCE,
            where="Fig. 43",
            quantity="settling time of the simulated curve (Apêndice IX), as MATLAB's stepinfo measures it",
            published=_SETTLING_TEXT,
            unit="s",
            recompute=lambda: _appendix_ix().settling_time,
            compare=lambda _p, _r: bool(_appendix_ix().settling_time <= cintra.SECTION_5_3_SETTLING_TIME.value),
            verdict="reproduced",
            note="MATLAB R2021a's stepinfo: the error to the final value stays below 2 % of its peak. "
                 "The curve jumps at once to about 2.9 and decays to its final value within the 0.5 s; "
                 "it never approaches the reference 1 (twip.fig43.simulated_final_value).",
        ),
        Claim(
            id="twip.fig43.simulated_final_value",
            source=SOURCE,
            where="Fig. 43",
            quantity="final value of the simulated unit-step response (Apêndice IX), for an error below 2 %",
            published=1.0,
            unit="",
            recompute=lambda: _appendix_ix().final_value,
            tolerance=Tolerance(abs=0.02),
            verdict="differs",
            cause="method",
            note="The plant's zero at s = 0 cancels the PID's integrator, so the loop has no integral "
                 "action left: its DC gain is K_i|b|/(K_i|b| + a) = 0.0087 on Eq. (64), a 99 % "
                 "steady-state error for a step in the tilt reference.",
        ),
        Claim(
            id="twip.fig43.prototype_settling",
            source=SOURCE,
            where="Fig. 43",
            quantity="the prototype balances with small oscillations, settling within the required time",
            published=_SETTLING_TEXT,
            unit="s",
            verdict="not-checkable",
            note=_MEASURED + " The model with the thesis's PID cannot explain it (the ZOH loop is unstable).",
        ),
        Claim(
            id="twip.fig43.prototype_overshoot",
            source=SOURCE,
            where="Fig. 43",
            quantity="the prototype overshoots more than designed (10 %), then settles",
            published=f"> {cintra.SECTION_5_3_OVERSHOOT.value:g} %",
            unit="%",
            verdict="not-checkable",
            note=_MEASURED,
        ),
        Claim(
            id="twip.fig44.disturbance",
            source=SOURCE,
            where="Fig. 44",
            quantity="after a push the robot soon returns to equilibrium",
            published="returns to equilibrium",
            unit="",
            verdict="not-checkable",
            note=_MEASURED + " The push is not quantified either.",
        ),
        Claim(
            id="twip.fig45.start_angle",
            source=SOURCE,
            where="Fig. 45",
            quantity="starting angle (close to 5 deg) at the edge of the firmware's engage band",
            published=cintra.FIG45_START_ANGLE.value,
            unit="deg",
            recompute=lambda: FIRMWARE.engage_angle,
            compare=lambda p, r: bool(p <= r),
            verdict="reproduced",
            note="Consistent with Apêndice XI: the controller engages as the tilt drops below 5 deg.",
        ),
        Claim(
            id="twip.fig45.setpoint_period",
            source=SOURCE,
            where="Fig. 45",
            quantity="the set-point changes every 2 s (a programmed test routine)",
            published=cintra.FIG45_SETPOINT_PERIOD.value,
            unit="s",
            verdict="not-checkable",
            note="The routine is not in the listings: Apêndice XI changes the target angle only through "
                 "Bluetooth commands and the ramp class.",
        ),
        Claim(
            id="twip.fig45.overshoot",
            source=SOURCE,
            where="Fig. 45",
            quantity="each set-point step gives an unwanted overshoot, quickly corrected",
            published="overshoot, quickly corrected",
            unit="",
            verdict="not-checkable",
            note=_MEASURED + " On Eq. (64) the thesis's loop could not track a tilt step anyway "
                 "(twip.fig43.simulated_final_value).",
        ),
        Claim(
            id="twip.fig46.ramp",
            source=SOURCE,
            where="Fig. 46",
            quantity="with a ramped set-point the overshoot is smaller; the peaks come from the floor",
            published="smaller overshoot",
            unit="",
            verdict="not-checkable",
            note=_MEASURED + " The ramp itself is in the firmware (Apêndice XVII): 0.05 deg per 5 ms "
                 "period up to 5 deg.",
        ),
    ]


# ---------------------------------------------------------------- the propeller pendulum
@lru_cache(maxsize=1)
def _propeller() -> tuple[Any, Any]:
    choice = propeller_rate_choice()
    loop = discrete_pid_study(PROPELLER.transfer_function("printed"), PROPELLER_PID, choice.chosen, 30.0,
                              label="propeller")
    return choice, loop


def _propeller_claims() -> list[Claim]:
    return [
        Claim(
            id="prop.s36.discrete.stable",
            source="teles2019",
            where="Section 3.6",
            quantity="largest |z| of the Section 3.6 PID run as a discrete PID (ZOH) at the chosen T = 20 ms",
            published="|z| < 1 (stable)",
            unit="",
            recompute=lambda: _propeller()[1].radius,
            compare=lambda _p, _r: bool(_propeller()[1].stable),
            verdict="reproduced",
            note="T is chosen from the continuous loop: at least 20 samples per 10-90 % rise time and a "
                 "sampling rate 20 times its bandwidth. The loop stays stable up to about 0.32 s.",
        ),
        Claim(
            id="prop.s36.discrete.overshoot",
            source="teles2019",
            where="Section 4.3",
            quantity="overshoot of the discrete PID at T = 20 ms (the report: 4.84 %, required below 40 %)",
            published=f"< {teles.ABSTRACT_MAX_OVERSHOOT.value:g} %",
            unit="%",
            recompute=lambda: _propeller()[1].metrics.overshoot_pct,
            compare=lambda _p, _r: PROPELLER_REQUIREMENTS.met_by(_propeller()[1].metrics)["overshoot_pct"],
            verdict="reproduced",
            note="Far inside the requirement, and close to the continuous loop's: sampling at 20 ms "
                 "changes little.",
        ),
        Claim(
            id="prop.s36.discrete.settling",
            source="teles2019",
            where="Section 4.3",
            quantity="2 % settling time of the discrete PID at T = 20 ms (the report: 3.97 s, required "
                     "up to 4 s)",
            published=f"<= {teles.ABSTRACT_MAX_SETTLING_TIME.text} s",
            unit="s",
            recompute=lambda: _propeller()[1].metrics.settling_time,
            compare=lambda _p, _r: PROPELLER_REQUIREMENTS.met_by(_propeller()[1].metrics)["settling_time"],
            verdict="reproduced",
            note="Met, narrowly and by luck: the settling time is set by a lightly damped pole pair "
                 "that the PID's zeros almost cancel, so it jumps by half an oscillation period as the "
                 "sample time changes. By the same definition the continuous loop, and the discrete "
                 "one at 5 ms and 10 ms, take longer than 4 s.",
        ),
    ]


def claims() -> list[Claim]:
    out = _section54_claims()
    out += _figure_claims()
    out += _propeller_claims()
    return out
