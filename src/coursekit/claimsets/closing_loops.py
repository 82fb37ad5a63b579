"""Claims of the chapters' closing sections: the discrete PID in the sampled loop against the sources' figures.

Each chapter that produces a plant or a controller ends with "Closing the
loop" (:mod:`coursekit.studies.closing_loops` computes its data). The claims
here are the checks those sections add, ``twip.closing.<chapter>.*`` and
``prop.closing.<chapter>.*``; what is already claimed elsewhere is shown in the
chapters' audit tables instead of being claimed twice:

* the ZOH loop's stability and the Section 5.3 requirements on it
  (``twip.s54.zoh_stable.*``, ``twip.s54.requirements.*``, which include "settles
  within 0.5 s"), Fig. 43's simulated curve (the Tustin loop, ``twip.fig43.simulated_*``)
  and the measured curves of Figs. 43-46, which are ``not-checkable``
  (``twip.fig43.prototype_*``, ``twip.fig44.disturbance``, ``twip.fig45.*``,
  ``twip.fig46.ramp``): :mod:`coursekit.claimsets.discrete_loop`;
* the report's Section 4 numbers in continuous time on the printed plant
  (``prop.s41.*`` to ``prop.s45.*``, Figure 10's PID is not printed) and the
  Section 3.6 PID sampled on the printed plant against the requirement
  (``prop.s36.discrete.*``): :mod:`coursekit.claimsets.propeller_results`,
  :mod:`coursekit.claimsets.discrete_loop`.

New here: what the sampled loop does with the thesis's PID when it is released
(Fig. 43), pushed (Fig. 44) and driven by the set-point programme (Figs. 45-46),
Section 5.2's proportional gain in the sampled loop, and the report's Figures 13
and 14 numbers on the sampled loop of both propeller plants.
"""

from __future__ import annotations

from typing import Any

from coursekit.claims import Claim, Tolerance
from coursekit.claimsets.propeller_results import SIMULATED
from coursekit.sources import cintra2021 as cintra
from coursekit.sources import teles2019 as teles
from coursekit.studies.closing_loops import (
    PROPELLER_VERSIONS,
    PUSH_TILT_RATE_DEG,
    ROBOT_VERSIONS,
    TiltRun,
    chapter03,
    chapter04,
    chapter05,
    chapter09,
    chapter10,
)
from coursekit.studies.firmware import FIRMWARE

_STOP = f"{cintra.APPENDIX_XI_STOP_ANGLE.value:g} deg"
#: Why the thesis's PID cannot hold either plant in the sampled loop, by version (cause, note).
#: The numbers in the notes are those :mod:`coursekit.studies.closing_loops` computes (tests check them).
_WHY: dict[str, tuple[str, str]] = {
    "published": ("method", "On Eq. (64) the continuous loop is stable only because 0.8401 K_d > 1 flips the "
                            "sign of its leading coefficient; with the hold the extra pole sits at |z| = 1.63 "
                            "per 5 ms (twip.s54.zoh_stable.published)."),
    "corrected": ("model", "On the corrected plant the thesis's gains do not stabilize even the continuous "
                           "loop (0.3869 K_d < 1); the sampled loop keeps that pole, |z| = 1.09 per 5 ms "
                           "(twip.s54.zoh_stable.corrected)."),
}

#: chapter 3: the uncontrolled robot's growth per sample, e^{pT} (against the loop's |z|).
_LEFT_ALONE: dict[str, str] = {
    "published": "Left alone the tilt of Eq. (64) grows by e^{pT} = 1.049 per sample, so with the hold "
                 "the PID makes the robot fall faster than no control at all.",
    "corrected": "Left alone the corrected plant's tilt grows by e^{pT} = 1.033 per sample, so with the "
                 "hold the PID makes the robot fall faster than no control at all.",
}
_ZN_PI_TEXT = f"{teles.SECTION_3_3_PI.value[0]:g} + {teles.SECTION_3_3_PI.value[1]:g}/s"


def _fall_text(run: TiltRun) -> str:
    if not run.falls:
        return f"stays within {_STOP}"
    return f"falls: past {_STOP} after {run.fall_time:.3f} s (|z| = {run.radius:.3f})"


def _holds(run: TiltRun) -> bool:
    """The loop is stable and the run stays within the stop angle."""
    return bool(run.stable and not run.falls)


# ---------------------------------------------------------------- chapter 3: release from 3 deg
def _chapter03_claims() -> list[Claim]:
    out = []
    for v in ROBOT_VERSIONS:
        cause, why = _WHY[v]
        out.append(Claim(
            id=f"twip.closing.03.fig43_release.{v}",
            source="cintra2021",
            where="Fig. 43",
            quantity=f"released at about {cintra.FIG43_RELEASE_ANGLE.value:g} deg, the thesis's PID in the "
                     f"sampled loop (ZOH, 5 ms) brings the {v} plant back upright",
            published="balances (o pêndulo se equilibra)",
            unit="",
            recompute=lambda v=v: _fall_text(chapter03().released[v]),
            compare=lambda _p, _r, v=v: _holds(chapter03().released[v]),
            verdict="differs",
            cause=cause,
            note=f"{why} {_LEFT_ALONE[v]}",
        ))
    return out


# ---------------------------------------------------------------- chapter 4: a gain alone; a push
def _p_no_gain(v: str) -> float:
    return chapter04().min_p_radius(v)


def _chapter04_claims() -> list[Claim]:
    out = []
    for v in ROBOT_VERSIONS:
        out.append(Claim(
            id=f"twip.closing.04.p_sampled.{v}",
            source="cintra2021",
            where="Section 5.2",
            quantity=f"no proportional gain of either sign (|K| from 1e-3 to 1e4) stabilizes the sampled loop "
                     f"(ZOH, 5 ms) on the {v} plant: smallest largest-|z| over the sweep",
            published=True,
            unit="",
            recompute=lambda v=v: _p_no_gain(v),
            compare=lambda p, r, v=v: bool(p) == bool(r > 1.0 and chapter04().zoh_den_at_one[v] < 0.0),
            verdict="reproduced",
            note="As in continuous time, and for every K, not only the ones swept: the plant's zero at s = 0 "
                 "gives the held plant a zero at z = 1, so the characteristic polynomial at z = 1 is the "
                 "held plant's denominator, 2 (1 - cosh(sqrt(a) T)) < 0, and a real pole lies beyond z = 1. "
                 "Fig. 23's unity-feedback step (K = 1) falls in the sampled loop too.",
        ))
    for v in ROBOT_VERSIONS:
        cause, why = _WHY[v]
        out.append(Claim(
            id=f"twip.closing.04.fig44_push.{v}",
            source="cintra2021",
            where="Fig. 44",
            quantity=f"after a push (tilt rate {PUSH_TILT_RATE_DEG:g} deg/s from upright) the thesis's PID in "
                     f"the sampled loop (ZOH, 5 ms) returns the {v} plant to equilibrium",
            published="returns to equilibrium (logo retorna ao equilíbrio)",
            unit="",
            recompute=lambda v=v: _fall_text(chapter04().pushed[v]),
            compare=lambda _p, _r, v=v: _holds(chapter04().pushed[v]),
            verdict="differs",
            cause=cause,
            note=f"{why} The push's size only scales the linear response; the measured curve itself is "
                 f"not-checkable (twip.fig44.disturbance).",
        ))
    return out


# ---------------------------------------------------------------- chapter 5: the set-point programme
def _ramp_helps(v: str) -> bool:
    d = chapter05()
    step, ramp = d.steps[v], d.ramps[v]
    if not (_holds(step) and _holds(ramp)):
        return False
    over = [max(0.0, float((r.tilt_deg - r.reference_deg).max())) for r in (step, ramp)]
    return over[1] < over[0]


def _programme_text(v: str) -> str:
    d = chapter05()
    return f"steps: {_fall_text(d.steps[v])}; ramps: {_fall_text(d.ramps[v])}"


def _chapter05_claims() -> list[Claim]:
    period = cintra.FIG45_SETPOINT_PERIOD.value
    out = []
    for v in ROBOT_VERSIONS:
        cause, why = _WHY[v]
        out.append(Claim(
            id=f"twip.closing.05.fig45_steps.{v}",
            source="cintra2021",
            where="Fig. 45",
            quantity=f"with set-point steps every {period:g} s the thesis's PID in the sampled loop (ZOH, 5 ms) "
                     f"follows each step on the {v} plant, its overshoot quickly corrected",
            published="follows each step, overshoot quickly corrected",
            unit="",
            recompute=lambda v=v: _fall_text(chapter05().steps[v]),
            compare=lambda _p, _r, v=v: _holds(chapter05().steps[v]),
            verdict="differs",
            cause=cause,
            note=f"{why} It falls before the first change of the set-point, whatever the size of the steps "
                 f"(the programme's levels are not in the thesis).",
        ))
        out.append(Claim(
            id=f"twip.closing.05.fig46_ramp.{v}",
            source="cintra2021",
            where="Fig. 46",
            quantity=f"ramping the set-point changes (the firmware's {FIRMWARE.angle_ramp_rate:g} deg/s) makes the "
                     f"sampled loop overshoot less than steps do, on the {v} plant",
            published="smaller overshoot (o sobre sinal é reduzido)",
            unit="",
            recompute=lambda v=v: _programme_text(v),
            compare=lambda _p, _r, v=v: _ramp_helps(v),
            verdict="differs",
            cause=cause,
            note=f"{why} A ramp only delays the fall by a few samples; an unstable loop has no overshoot to "
                 f"reduce.",
        ))
    return out


# ---------------------------------------------------------------- chapter 11: Figure 14 on both plants
def _pp(v: str) -> Any:
    return chapter09().loops[v]


def _chapter09_claims() -> list[Claim]:
    os_pub, ts_pub = teles.SECTION_4_3_OVERSHOOT.value, teles.SECTION_4_3_SETTLING_TIME.value
    out = []
    for v in PROPELLER_VERSIONS:
        out.append(Claim(
            id=f"prop.closing.09.fig14.overshoot.{v}",
            source="teles2019",
            where="Section 4.3",
            quantity=f"overshoot of the Section 3.6 PID as a discrete PID (ZOH, 20 ms) on the {v} plant "
                     f"(Figure 14)",
            published=os_pub,
            unit="%",
            recompute=lambda v=v: _pp(v).study.metrics.overshoot_pct,
            tolerance=SIMULATED,
            verdict="differs",
            cause="inconsistent-data",
            note="Sampled at 20 ms: 3.46 % on the printed plant, 4.51 % on the identified one; in continuous "
                 "time 4.46 % on the printed plant (prop.s43.overshoot). No loop of the report's plants "
                 "gives 4.84 %.",
        ))
        out.append(Claim(
            id=f"prop.closing.09.fig14.settling.{v}",
            source="teles2019",
            where="Section 4.3",
            quantity=f"2 % settling time of the Section 3.6 PID as a discrete PID (ZOH, 20 ms) on the {v} "
                     f"plant (Figure 14)",
            published=ts_pub,
            unit="s",
            recompute=lambda v=v: _pp(v).study.metrics.settling_time,
            tolerance=SIMULATED,
            verdict="differs",
            cause="inconsistent-data",
            note="3.72 s printed, 4.74 s identified: set by a lightly damped pole pair that the PID's zeros "
                 "almost cancel, so it moves by half a ringing period when the plant's damping or the "
                 "sample time changes (prop.s36.discrete.settling).",
        ))
    out.append(Claim(
        id="prop.closing.09.fig14.meets.identified",
        source="teles2019",
        where="Section 4.3",
        quantity="the Section 3.6 PID as a discrete PID (ZOH, 20 ms) meets the requirement (overshoot below "
                 "40 %, settled within 4 s) on the identified plant",
        published=True,
        unit="",
        recompute=lambda: _pp("identified").meets,
        verdict="differs",
        cause="model",
        note="On the printed plant it does (prop.s36.discrete.*); on the identified plant, whose damping is "
             "0.719 instead of 0.632, the near-cancellation slips and it settles in 4.74 s.",
    ))
    return out


# ---------------------------------------------------------------- chapter 12: Figure 13 on both plants
def _pi(v: str) -> Any:
    return chapter10().loops[("zn-pi", v)]


def _chapter10_claims() -> list[Claim]:
    out = []
    for v in PROPELLER_VERSIONS:
        out += [
            Claim(
                id=f"prop.closing.10.fig13.overshoot.{v}",
                source="teles2019",
                where="Section 4.2",
                quantity=f"overshoot of the Ziegler-Nichols PI ({_ZN_PI_TEXT}) as a discrete PID (ZOH, 20 ms) "
                         f"on the {v} plant (Figure 13, 'about')",
                published=teles.SECTION_4_2_PI_OVERSHOOT.value,
                unit="%",
                recompute=lambda v=v: _pi(v).study.metrics.overshoot_pct,
                tolerance=Tolerance(abs=5.0),
                verdict="differs",
                cause="inconsistent-data",
                note="No overshoot at all, sampled as in continuous time (prop.s42.pi_overshoot): the "
                     "response rings around half the reference and then creeps up to it.",
            ),
            Claim(
                id=f"prop.closing.10.fig13.settling.{v}",
                source="teles2019",
                where="Section 4.2",
                quantity=f"2 % settling time of the Ziegler-Nichols PI as a discrete PID (ZOH, 20 ms) on the "
                         f"{v} plant (Figure 13)",
                published=teles.SECTION_4_2_PI_SETTLING_TIME.value,
                unit="s",
                recompute=lambda v=v: _pi(v).study.metrics.settling_time,
                tolerance=SIMULATED,
                verdict="differs",
                cause="inconsistent-data",
                note="About 350 s on both plants: the slow closed-loop pole that Ki = 0.14 leaves "
                     "(z = 0.9998 per 20 ms) is the continuous one, sampled (prop.s42.pi_settling).",
            ),
            Claim(
                id=f"prop.closing.10.fig13.final_value.{v}",
                source="teles2019",
                where="Section 4.2",
                quantity=f"final value of the unit-step response with the Ziegler-Nichols PI as a discrete PID "
                         f"(ZOH, 20 ms) on the {v} plant, after 600 s (Figure 13: equal to the reference)",
                published=1.0,
                unit="",
                recompute=lambda v=v: _pi(v).final_value,
                tolerance=Tolerance(abs=0.02),
                verdict="reproduced",
                note="The discrete integrator (a pole at z = 1) is not cancelled by this plant, so the output "
                     "reaches the reference; it takes minutes, not the 0.14 s printed.",
            ),
        ]
    return out


def claims() -> list[Claim]:
    """The closing sections' claims, in book order (chapters 3, 4, 5, 11, 12)."""
    return (_chapter03_claims() + _chapter04_claims() + _chapter05_claims() + _chapter09_claims()
            + _chapter10_claims())

