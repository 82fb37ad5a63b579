"""Claims of the propeller pendulum's results: teles2019 Sections 4.1-4.5 (chapter 12).

Each result the report gives (overshoot, settling time, steady-state error) is
recomputed on the report's plant *as printed*, G(s) = 1.3088/(s^2 + 0.632 s +
9.998), with the report's controller *as printed* (Sections 3.3-3.10, claimed in
:mod:`coursekit.claimsets.propeller_tuning`), in the loop the text describes
(unity negative feedback; for state feedback ``u = r - K x``), and measured as
MATLAB's step-plot characteristics measure them (against the final value, 2 %
band; :mod:`coursekit.studies.propeller_tuning`). A simulated number is allowed
5 % (``SIMULATED``): MATLAB and an exact computation agree far better than that
for the same loop, so a larger gap means a different loop.

The published numbers are read from :mod:`coursekit.sources.teles2019`.
Claims are cheap to build: every computation runs when a claim is evaluated.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import lru_cache

import control

from coursekit.claims import Claim, Tolerance
from coursekit.claimsets.propeller_model import claim, printed_plant
from coursekit.claimsets.propeller_tuning import corrected_pole_placement_gains
from coursekit.design.loops import unity_feedback
from coursekit.design.pid import PID
from coursekit.design.state_feedback import companion_form, state_feedback_loop
from coursekit.sources import teles2019 as teles
from coursekit.studies.propeller_tuning import (
    REPORT_LEAD_LAG,
    REPORT_PP_PID,
    REPORT_STATE_GAIN,
    REPORT_ZN_PI,
    REQUIREMENT,
    closed_loop_metrics,
)

#: allowance for a number the report read off a simulation (see the module doc)
SIMULATED = Tolerance(rel=0.05)
#: Section 4.3 repeats Section 3.6's gains (Kp, Ki, Kd)
_S36_GAINS = teles.SECTION_3_6_PID_GAINS.value


# --------------------------------------------------------------------------------------
# the report's loops, measured (run only when a claim is evaluated)
# --------------------------------------------------------------------------------------
@lru_cache(maxsize=None)
def _report_loop_metrics(name: str):  # type: ignore[no-untyped-def]
    G = printed_plant()
    if name == "open-loop":
        # the open loop's step response, measured against its final value
        return closed_loop_metrics(control.ss(G))
    if name == "unity":
        return closed_loop_metrics(unity_feedback(PID(1.0, 0.0, 0.0), G))
    if name == "zn":
        return closed_loop_metrics(unity_feedback(REPORT_ZN_PI, G))
    if name == "pp":
        return closed_loop_metrics(unity_feedback(REPORT_PP_PID, G))
    if name == "ll":
        return closed_loop_metrics(unity_feedback(REPORT_LEAD_LAG, G))
    if name == "sf":
        A, B, C = companion_form(G)
        return closed_loop_metrics(state_feedback_loop(A, B, C, REPORT_STATE_GAIN, 1.0))
    raise ValueError(f"name: unknown loop {name!r}")


def _overshoot(name: str) -> Callable[[], float]:
    def run() -> float:
        m = _report_loop_metrics(name)
        return m.overshoot_pct if m.stable else math.nan
    return run


def _settling(name: str) -> Callable[[], float]:
    def run() -> float:
        m = _report_loop_metrics(name)
        return m.settling_time if m.stable else math.nan
    return run


def _meets(name: str) -> Callable[[], bool]:
    return lambda: bool(_report_loop_metrics(name).meets(REQUIREMENT))


# --------------------------------------------------------------------------------------
# the claims
# --------------------------------------------------------------------------------------
def _results_claims() -> list[Claim]:
    """Section 4: each reported result, recomputed on G(s) with the printed controller."""
    def unstable_note(what: str) -> str:
        return (f"With K = 10, z = (9, 4), p = (0.6, 10) the closed loop on G(s) is unstable (poles "
                f"+0.43 +/- j4.95, also on the 0.7 and 0.719 variants of the plant; the loop is stable only "
                f"for K below 2.19). {what}")

    return [
        claim("prop.s41.overshoot", "Section 4.1", "overshoot of the rltool PID (Figure 10)",
               teles.SECTION_4_1_OVERSHOOT.value, "%",
               "not-checkable", "The controller is not printed (prop.s34.gains)."),
        claim("prop.s41.settling", "Section 4.1", "settling time of the rltool PID (Figure 10)",
               teles.SECTION_4_1_SETTLING_TIME.value, "s",
               "not-checkable", "The controller is not printed (prop.s34.gains)."),
        claim("prop.s41.meets", "Section 4.1", "the rltool PID meets the requirement", True, "", "reproduced",
               "5.7 % < 40 % and 2.98 s <= 4 s: the report's numbers are consistent with its conclusion.",
               recompute=lambda: bool(teles.SECTION_4_1_OVERSHOOT.value < REQUIREMENT.max_overshoot_pct
                                      and teles.SECTION_4_1_SETTLING_TIME.value <= REQUIREMENT.max_settling_time)),
        claim("prop.s42.open_loop_overshoot", "Section 4.2", "overshoot of the open-loop step response "
               "(Figure 11)", teles.SECTION_4_2_OPEN_LOOP_OVERSHOOT.value, "%", "differs",
               "G(s) as printed (zeta = 0.632/(2 x 3.162) = 0.0999) overshoots its final value by 72.9 %. "
               "70.4 % is what c/J = 0.701 from the printed c and J gives (zeta = 0.1108; the same a1 as "
               "Section 3.10's 0.7): Figure 11 was drawn for a plant other than G(s).",
               recompute=_overshoot("open-loop"), tolerance=Tolerance(abs=0.05), cause="inconsistent-data"),
        claim("prop.s42.unity_feedback", "Section 4.2", "unity feedback without a controller is "
               "unsatisfactory (Figure 12)", False, "", "reproduced",
               "G/(1 + G) overshoots its final value 0.116 by 74 % and settles in 12 s.",
               recompute=_meets("unity")),
        claim("prop.s42.pi_overshoot", "Section 4.2", "overshoot with the ZN PI (Figure 13)",
               teles.SECTION_4_2_PI_OVERSHOOT.value, "%",
               "differs",
               "With 7.47 + 0.14/s the closed loop has poles -0.31 +/- j4.44 and -0.0093: the response rings "
               "around 0.49, then creeps up to 1 without ever passing it (0 % overshoot). The report's number "
               "must come from a different loop (Figure 6 contains conversion gains whose values are not "
               "given, prop.s33.degree_to_volt).",
               recompute=_overshoot("zn"), tolerance=Tolerance(abs=5.0), cause="inconsistent-data"),
        claim("prop.s42.pi_settling", "Section 4.2", "settling time with the ZN PI (Figure 13)",
               teles.SECTION_4_2_PI_SETTLING_TIME.value, "s",
               "differs",
               "The slow pole at -0.0093 (from Ki = 0.14) makes the 2 % settling time about 350 s. Even the "
               "fast oscillation (decay rate 0.31 1/s) needs about 13 s; 0.14 s is impossible for this loop "
               "and happens to equal the printed integral coefficient.",
               recompute=_settling("zn"), tolerance=SIMULATED, cause="inconsistent-data"),
        claim("prop.s42.pi_zero_error", "Section 4.2", "with the PI the output reaches the reference", True, "",
               "reproduced", "The integrator makes the final value exactly 1 (after several minutes).",
               recompute=lambda: bool(abs(_report_loop_metrics("zn").steady_state_error) < 1e-9)),
        claim("prop.s42.meets", "Section 4.2", "the ZN PI meets the requirement", True, "", "differs",
               "Settling takes about 350 s, not within 4 s (prop.s42.pi_settling).",
               recompute=_meets("zn"), cause="inconsistent-data"),
        claim("prop.s43.gains", "Section 4.3", "pole-placement gains Kd, Kp, Ki (repeated from Section 3.6)",
               [_S36_GAINS[2], _S36_GAINS[0], _S36_GAINS[1]], "", "differs",
               "Kp inherits Section 3.6's 11.31 (prop.s36.kp): it "
               "should be 1.5935.", recompute=lambda: list(corrected_pole_placement_gains()), tolerance=Tolerance(abs=0.001),
               cause="arithmetic"),
        claim("prop.s43.overshoot", "Section 4.3", "overshoot with the pole-placement PID (Figure 14)",
               teles.SECTION_4_3_OVERSHOOT.value, "%",
               "differs",
               "With the printed gains (Kp = 0.591) the zeros no longer cancel the plant's poles; the closed "
               "loop has -3.53 and -0.20 +/- j3.05, and overshoots by 4.46 %, 8 % less than printed. The "
               "reference of 45 changes nothing (linear loop). No variant of the report's plant (0.632, 0.7, "
               "0.719, 11.31) gives 4.84 %.",
               recompute=_overshoot("pp"), tolerance=SIMULATED, cause="inconsistent-data"),
        claim("prop.s43.settling", "Section 4.3", "settling time with the pole-placement PID (Figure 14)",
               teles.SECTION_4_3_SETTLING_TIME.value, "s", "differs",
               "The lightly damped pair -0.20 +/- j3.05 keeps the response outside the 2 % band until 5.73 s.",
               recompute=_settling("pp"), tolerance=SIMULATED, cause="inconsistent-data"),
        claim("prop.s43.meets", "Section 4.3", "the pole-placement PID meets the requirement", True, "",
               "differs", "5.73 s > 4 s. With the correct Kp = 1.5935 it settles in 1.19 s without overshoot.",
               recompute=_meets("pp"), cause="inconsistent-data"),
        claim("prop.s44.section_reference", "Section 4.4", "section where the lead-lag design is described",
               "3.10", "", "differs", "The lead-lag by pole placement is Section 3.9; 3.10 is state feedback.",
               recompute=lambda: "3.9", cause="typo"),
        claim("prop.s44.design", "Section 4.4", "lead-lag zeros and poles z1, z2, p1, p2",
               list(teles.SECTION_3_9_LEAD_LAG.value[1:]), "", "reproduced", "The same as Section 3.9.",
               recompute=lambda: [*REPORT_LEAD_LAG.zeros, *REPORT_LEAD_LAG.poles],
               tolerance=Tolerance(abs=0.0)),
        claim("prop.s44.overshoot", "Section 4.4", "overshoot with the lead-lag (Figure 15)",
               teles.SECTION_4_4_OVERSHOOT.value, "%",
               "differs", unstable_note("An unstable loop has no overshoot to measure (recomputed: nan)."),
               recompute=_overshoot("ll"), tolerance=SIMULATED, cause="inconsistent-data"),
        claim("prop.s44.settling", "Section 4.4", "settling time with the lead-lag (Figure 15)",
               teles.SECTION_4_4_SETTLING_TIME.value, "s",
               "differs", unstable_note("It never settles (recomputed: nan)."),
               recompute=_settling("ll"), tolerance=SIMULATED, cause="inconsistent-data"),
        claim("prop.s44.steady_state_error", "Section 4.4", "steady-state error with the lead-lag",
               teles.SECTION_4_4_STEADY_STATE_ERROR.value, "",
               "differs", unstable_note("1/(1 + L(0)) = 1/(1 + 7.854) = 0.113 would be the error if the "
               "loop were stable, which suggests the 0.1 was read off a stable loop with the same DC gain."),
               recompute=lambda: (lambda m: m.steady_state_error if m.stable else math.nan)(
                   _report_loop_metrics("ll")),
               tolerance=Tolerance(abs=0.05), cause="inconsistent-data"),
        claim("prop.s44.meets", "Section 4.4", "the lead-lag meets the requirement", True, "", "differs",
               unstable_note(""), recompute=_meets("ll"), cause="inconsistent-data"),
        claim("prop.s45.overshoot", "Section 4.5", "overshoot with the state-feedback regulator (Figure 17)",
               teles.SECTION_4_5_OVERSHOOT.value, "%", "differs",
               "u = r - K x with K = [183.24, 2.14] gives the closed loop 1.3088/(s^2 + 3.433 s + 249.82): two "
               "poles, no zero, zeta = 0.109, so the overshoot is exp(-pi zeta/sqrt(1 - zeta^2)) = 71 % "
               "whatever the amplitude. 37.5 % would need zeta = 0.30.",
               recompute=_overshoot("sf"), tolerance=SIMULATED, cause="inconsistent-data"),
        claim("prop.s45.settling", "Section 4.5", "settling time with the state-feedback regulator (Figure 17)",
               teles.SECTION_4_5_SETTLING_TIME.value, "s", "differs",
               "The decay rate 1.72 1/s gives 2.23 s to enter the 2 % band.",
               recompute=_settling("sf"), tolerance=SIMULATED, cause="inconsistent-data"),
        claim("prop.s45.tracks", "Section 4.5", "the regulator's output follows the reference", False, "",
               "reproduced", "Without a reference gain or integrator the final value is 1.3088/249.82 = 0.0052 "
               "of the reference. A gain Nbar = 190.9 in front of r, or an integrator, fixes it.",
               recompute=lambda: bool(_report_loop_metrics("sf").tracks_reference)),
        claim("prop.s45.meets", "Section 4.5", "the regulator meets the requirement", False, "", "reproduced",
               "It does not: 71 % overshoot (the report's own 37.5 % would have passed the 40 % limit).",
               recompute=_meets("sf")),
    ]


def claims() -> list[Claim]:
    """Every claim of teles2019 Sections 4.1-4.5."""
    return _results_claims()
