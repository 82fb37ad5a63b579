"""Claims of the propeller pendulum's controllers: teles2019 Sections 3.3-3.10 (chapter 12).

The model's equations (Sections 3.1-3.2) are claimed in
:mod:`coursekit.claimsets.propeller_model` (this module uses its helpers), the
Section 3.1 parameter values in :mod:`coursekit.claimsets.parameters`, and the
results the report gives for these controllers (Sections 4.1-4.5) in
:mod:`coursekit.claimsets.propeller_results`.

How the numbers are checked:

* **Procedures** (a gain computed from a formula, a polynomial multiplied out)
  are recomputed with the report's own inputs, so an arithmetic slip is not
  mistaken for a modelling choice.
* **Statements** ("the Bode plot gives no information", "the method is not
  needed") become booleans or short strings computed from the model, or from
  the course's own designs (:func:`coursekit.studies.propeller_tuning.designs`).

The published numbers are read from :mod:`coursekit.sources.teles2019`.
Claims are cheap to build: every computation runs when a claim is evaluated.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import lru_cache
from typing import Any

import control
import numpy as np
import sympy as sp

from coursekit.claims import Claim, Tolerance
from coursekit.claimsets.propeller_model import claim, plant_abc, printed_plant, sorted_poles
from coursekit.design.frequency import margins
from coursekit.design.loops import unity_feedback
from coursekit.design.pole_placement import pid_pole_placement
from coursekit.design.stability import proportional_loop, ultimate_gain
from coursekit.design.state_feedback import ackermann, companion_form, controllability_matrix
from coursekit.design.ziegler_nichols import ZN_ULTIMATE_GAIN_TABLE, ziegler_nichols
from coursekit.models import propeller as model
from coursekit.sources import teles2019 as teles
from coursekit.studies.propeller_tuning import (
    REPORT_LEAD_LAG,
    REPORT_PP_PID,
    REQUIREMENT,
    designs,
)

# the report's Section 3.10 data (its own, not G(s)'s): a1 = 0.7 and b = 1.309
S310_A1, S310_A0 = teles.SECTION_3_10_OPEN_LOOP_POLYNOMIAL.value
S310_B = teles.SECTION_3_10_INPUT_GAIN.value
# Section 3.3's ultimate gain and period, and Section 3.6's gains (Kp, Ki, Kd)
K_CR = teles.SECTION_3_3_ULTIMATE_GAIN.value
P_CR = teles.SECTION_3_3_ULTIMATE_PERIOD.value
_S36_GAINS = teles.SECTION_3_6_PID_GAINS.value


# --------------------------------------------------------------------------------------
# cached computations (run only when a claim is evaluated)
# --------------------------------------------------------------------------------------
@lru_cache(maxsize=None)
def _course_designs() -> dict[str, Any]:
    """The course's designs of :func:`coursekit.studies.propeller_tuning.designs`, by method."""
    out: dict[str, Any] = {}
    for d in designs():
        if d.by == "course" and d.closed_loop is not None:
            out.setdefault(d.method, d)
    return out


def _course_meets(method: str) -> Callable[[], bool]:
    return lambda: bool(_course_designs()[method].metrics().meets(REQUIREMENT))


def corrected_pole_placement_gains() -> tuple[float, float, float]:
    """Section 3.6's gains with the report's target and the correct polynomial: (Kd, Kp, Ki)."""
    b0, a1, a0 = plant_abc()
    pid = pid_pole_placement(printed_plant(), [teles.SECTION_3_6_THIRD_POLE.value, *np.roots([1.0, a1, a0])])
    return pid.kd, pid.kp, pid.ki


def _q_coefficients() -> list[float]:
    _, a1, a0 = plant_abc()
    return [float(c) for c in np.polymul([1.0, a1, a0], [1.0, -teles.SECTION_3_6_THIRD_POLE.value])[1:]]


def _s310_open_loop_poles() -> np.ndarray:
    return np.roots([1.0, S310_A1, S310_A0])


def _s310_new_poles() -> np.ndarray:
    return teles.SECTION_3_10_POLE_FACTOR.value * _s310_open_loop_poles()


def _printed_gmf_gain_only() -> bool:
    """Whether Section 3.9's Gmf(s) is right apart from the 11.31 (it is not: K is missing too).

    Compared exactly by cross-multiplying: ``num_p den_c - num_c den_p`` must expand to 0.
    """
    K, z1, z2, p1, p2 = sp.symbols("K z1 z2 p1 p2", positive=True)
    s = sp.Symbol("s")
    b0, a1, a0 = (sp.nsimplify(x) for x in plant_abc())
    plant_den = s**2 + a1 * s + a0
    zeros = (s + z1) * (s + z2)
    poles = (s + p1) * (s + p2)
    # C G / (1 + C G) = b0 K zeros / (b0 K zeros + plant_den poles)
    num_c, den_c = b0 * K * zeros, b0 * K * zeros + plant_den * poles
    num_p, den_p = b0 * K * zeros, b0 * zeros + plant_den * poles
    return sp.expand(num_p * den_c - num_c * den_p) == 0


def _pnf_matches() -> bool:
    """Section 3.10's pn_f(s) against det(sI - (A - B K)) for x = [theta, theta'], u = -K x."""
    s, k1, k2 = sp.symbols("s k1 k2")
    a1, a0, b = (sp.nsimplify(x) for x in (S310_A1, S310_A0, S310_B))
    A = sp.Matrix([[0, 1], [-a0, -a1]])
    B = sp.Matrix([[0], [b]])
    correct = sp.expand((s * sp.eye(2) - (A - B * sp.Matrix([[k1, k2]]))).det())
    printed = s**2 + (a1 + b * k1) * s + a0 + b * k2
    return sp.expand(correct - printed) == 0


def _pi_formula_matches() -> bool:
    """Section 3.3's "PID = Kp + 1/(Ti s)" against the standard PI, Kp (1 + 1/(Ti s))."""
    s, Kp, Ti = sp.symbols("s K_p T_i", positive=True)
    return sp.simplify(Kp + 1 / (Ti * s) - Kp * (1 + 1 / (Ti * s))) == 0


def _closed_loop_order(controller: Any) -> int:
    return len(control.poles(unity_feedback(controller, printed_plant())))


def _plant_description() -> str:
    G = printed_plant()
    zeros = control.zeros(G)
    poles = control.poles(G)
    stable = bool(np.all(poles.real < 0))
    complex_pair = bool(len(poles) == 2 and abs(poles[0].imag) > 0)
    return (f"{'stable' if stable else 'unstable'}, {len(zeros)} zeros, "
            f"{'two complex poles' if complex_pair else f'{len(poles)} poles'}")


def _margins_text() -> str:
    m = margins(printed_plant())
    if not m.has_gain_crossover and not m.has_phase_crossover:
        return "no gain crossover and no phase crossover"
    return f"gain crossover {m.gain_crossover:.3g} rad/s, phase crossover {m.phase_crossover:.3g} rad/s"


# --------------------------------------------------------------------------------------
# the claims
# --------------------------------------------------------------------------------------
def _zn_claims() -> list[Claim]:
    """Section 3.3: Ziegler-Nichols."""
    return [
        claim("prop.s33.table2", "Table 2", "Ziegler-Nichols ultimate-gain rules: Kp/Kcr (P, PI, PID), "
               "Ti/Pcr (PI, PID), Td/Pcr (PID)", list(teles.TABLE2_ZIEGLER_NICHOLS.value), "", "reproduced",
               "Ogata's table (Modern Control Engineering, Table 8-1 of the 5th ed.), as printed.",
               recompute=lambda: [ZN_ULTIMATE_GAIN_TABLE[k][0] for k in ("P", "PI", "PID")]
               + [ZN_ULTIMATE_GAIN_TABLE["PI"][1], *ZN_ULTIMATE_GAIN_TABLE["PID"][1:]],
               tolerance=Tolerance(abs=1e-12)),
        claim("prop.s33.kcr", "Section 3.3", "critical (ultimate) gain", K_CR, "V/rad", "differs",
               "On G(s) no finite gain gives sustained oscillation: with u = K e the closed loop is "
               "s^2 + 0.632 s + (9.998 + 1.3088 K), whose Routh column 1, 0.632, 9.998 + 1.3088 K never "
               "changes sign for K > 0 (ultimate_gain returns None, shown as inf). At K = 17 the loop "
               "oscillates with zeta = 0.056, which decays slowly enough to look sustained on a short plot. "
               "If 17 was measured on the rig, it reveals dynamics (motor, sampling) that G(s) lacks, and "
               "the tuned PI cannot be judged on G(s).",
               recompute=lambda: (lambda u: math.inf if u is None else u.k_cr)(ultimate_gain(printed_plant())),
               tolerance=Tolerance(abs=0.5), cause="method"),
        claim("prop.s33.pcr", "Section 3.3", "critical period", P_CR, "s", "differs",
               "The proportional loop at K = 17 oscillates with period 2 pi/omega_d = 1.11 s; for any K > 0 "
               "the period is below the open loop's 2.00 s. A 9 s period cannot come from G(s) under "
               "proportional control.",
               recompute=lambda: proportional_loop(printed_plant(), K_CR)[1], tolerance=Tolerance(rel=0.05),
               cause="inconsistent-data"),
        claim("prop.s33.kp", "Section 3.3", "PI proportional gain 0.45 Kcr", teles.SECTION_3_3_PI_KP.value, "V/rad",
               "reproduced",
               "0.45 x 17 = 7.65.",
               recompute=lambda: ziegler_nichols(K_CR, P_CR, "PI").kp, tolerance=Tolerance(abs=0.005)),
        claim("prop.s33.ti", "Section 3.3", "PI integral time Pcr/1.2", teles.SECTION_3_3_PI_TI.value, "s", "differs",
               "9/1.2 = 7.5 s. The printed 7.47 is 0.83 x 9: 1/1.2 = 0.8333 was rounded to 0.83 first.",
               recompute=lambda: ziegler_nichols(K_CR, P_CR, "PI").ti, tolerance=Tolerance(abs=0.005),
               cause="arithmetic"),
        claim("prop.s33.pi_formula", "Section 3.3", "PI controller built from Kp and Ti", "Kp + 1/(Ti s)", "",
               "differs", "Ziegler and Nichols's Ti belongs to the standard form Kp (1 + 1/(Ti s)) = "
               "Kp + (Kp/Ti)/s; the printed Kp + 1/(Ti s) drops Kp from the integral term.",
               recompute=lambda: "Kp (1 + 1/(Ti s))", compare=lambda _p, _r: _pi_formula_matches(),
               cause="method"),
        claim("prop.s33.pi_kp_printed", "Section 3.3", "proportional coefficient of the printed PI, "
               "7.47 + 0.14/s", teles.SECTION_3_3_PI.value[0], "V/rad", "differs",
               "The proportional term must be Kp = 7.65; 7.47 is the value of Ti, copied into Kp's place.",
               recompute=lambda: ziegler_nichols(K_CR, P_CR, "PI").kp, tolerance=Tolerance(abs=0.005),
               cause="typo"),
        claim("prop.s33.pi_ki_printed", "Section 3.3", "integral coefficient of the printed PI, 7.47 + 0.14/s",
               teles.SECTION_3_3_PI.value[1], "V/(rad s)", "differs",
               "The standard PI's integral gain is Kp/Ti = 7.65/7.5 = 1.02. Even the report's own formula "
               "gives 1/Ti = 1/7.47 = 0.134, which rounds to 0.13, not 0.14.",
               recompute=lambda: ziegler_nichols(K_CR, P_CR, "PI").pid.ki, tolerance=Tolerance(abs=0.005),
               cause="method"),
        claim("prop.s33.linear_range", "Section 3.3", "largest angle for which the linear model holds",
               teles.SECTION_3_3_LINEAR_RANGE.value, "deg", "differs",
               "Criterion: the gravity torque of the linear model, m g L theta, within 10 % of m g L sin(theta). "
               "That holds up to 42.9 degrees; at 60 degrees the linear torque is 21 % too large, and the local "
               "stiffness m g L cos(theta) is half the model's. The report's 45 degree set point is already at "
               "the edge.",
               recompute=lambda: math.degrees(model.small_angle_limit(0.10)),
               tolerance=Tolerance(abs=2.0), cause="model"),
        claim("prop.s33.rad_to_degree", "Section 3.3", "the radToDegree conversion gain",
               teles.SECTION_3_3_RAD_TO_DEGREE.value, "deg/rad", "reproduced", "180/pi, printed as a formula.",
               recompute=lambda: math.degrees(1.0), tolerance=Tolerance(rel=1e-12)),
        claim("prop.s33.degree_to_volt", "Section 3.3", "the degreeToVolt conversion gain",
               "(load voltage / desired angle) + load voltage", "V/deg", "not-checkable",
               "No value is printed, and the formula adds a voltage per degree to a voltage, so its units do "
               "not agree. The Simulink loop of Figure 6 is therefore not fully specified; the course "
               "simulates the loop the text describes (controller, plant, unity feedback, radians)."),
    ]


def _frequency_and_rl_claims() -> list[Claim]:
    """Sections 3.4-3.5: root locus (rltool) and frequency response."""
    return [
        claim("prop.s34.gains", "Section 3.4", "PID gains tuned with rltool (Figure 7)", "not printed", "",
               "not-checkable", "Neither Section 3.4 nor Section 4.1 prints Kp, Ki, Kd; Figure 7 only shows the "
               "locus. Chapter 5's explorer designs a root-locus PID for this plant."),
        claim("prop.s35.no_crossover", "Section 3.5", "what the plant's Bode diagram shows",
               "no gain crossover and no phase crossover", "", "reproduced",
               "|G(j omega)| peaks at 0.658 (-3.6 dB) near 3.13 rad/s, so it never reaches 0 dB (no phase "
               "margin), and the phase tends to -180 degrees only as omega -> infinity (no gain margin): "
               "control.margin gives inf, inf. That is the report's 'no information', correctly observed.",
               recompute=_margins_text),
        claim("prop.s35.tunable", "Section 3.5", "a controller can be tuned from the frequency response", False,
               "", "differs",
               "Infinite margins mean the loop is far from instability, not that the diagram is useless. Any "
               "gain above 1/0.658 = 1.52 creates a gain crossover (K = 10: phase margin 13 degrees at 4.8 "
               "rad/s, which predicts strong ringing), and a PID that puts the crossover at 8 rad/s with 60 "
               "degrees of phase margin meets the requirement (overshoot 9.6 %, settling 2.5 s).",
               recompute=_course_meets("Frequency response"), cause="method"),
        claim("prop.s35.figures", "Figures 8-9", "Bode diagrams of the PID and of the lead-lag",
               "figures only", "", "not-checkable",
               "The text does not say which PID and which lead-lag were plotted, and gives no margins."),
    ]


def _pole_placement_claims() -> list[Claim]:
    """Sections 3.6-3.9: PID and lead-lag by pole placement, pole cancellation."""
    return [
        claim("prop.s36.s_coefficient", "Section 3.6", "s coefficient of s G(s)'s denominator, s(s^2 + 0.632 s + "
               "a0)", teles.SECTION_3_6_S_COEFFICIENT.value, "1/s^2", "differs",
               "Multiplying the denominator by s gives s^3 + 0.632 s^2 + 9.998 s. 11.31 = 9.998 + 1.3088 is "
               "the denominator of the unity-feedback loop G/(1 + G) (Figure 12): the feedback is counted "
               "twice. Every later step inherits it through P(s) = s^3 + (1.3088 Kd + 0.632) s^2 + "
               "(1.3088 Kp + 11.31) s + 1.3088 Ki.",
               recompute=lambda: plant_abc()[2], tolerance=Tolerance(abs=0.005), cause="arithmetic"),
        claim("prop.s36.order", "Section 3.6", "closed-loop order with a PID (number of poles to place)", 3, "",
               "reproduced", "The plant's two poles and the PID's integrator: one pole must be chosen in "
               "addition to two.",
               recompute=lambda: _closed_loop_order(REPORT_PP_PID), tolerance=Tolerance(abs=0)),
        claim("prop.s36.third_pole_ratio", "Section 3.6", "the added pole -3.3 is 'about 10 times' the existing "
               "ones", teles.SECTION_3_6_POLE_RATIO.value, "", "reproduced",
               "Read as decay rates (real parts): 3.3/0.316 = 10.4. By distance from the origin it is 1.04 "
               "times: -3.3 is as far out as -0.316 +/- j3.146. The target also keeps the plant's own poles "
               "(zeta = 0.1) as closed-loop poles, which only works because the PID's zeros then cancel them "
               "(see prop.s36.kp and Section 3.7).",
               recompute=lambda: (-teles.SECTION_3_6_THIRD_POLE.value
                                  / abs(np.roots([1.0, plant_abc()[1], plant_abc()[2]])[0].real)),
               tolerance=Tolerance(rel=0.1)),
        claim("prop.s36.q2", "Section 3.6", "q2 of (s^2 + 0.632 s + 9.998)(s + 3.3)",
               teles.SECTION_3_6_TARGET.value[0], "1/s",
               "reproduced", "0.632 + 3.3.", recompute=lambda: _q_coefficients()[0],
               tolerance=Tolerance(abs=0.0005)),
        claim("prop.s36.q1", "Section 3.6", "q1 of (s^2 + 0.632 s + 9.998)(s + 3.3)",
               teles.SECTION_3_6_TARGET.value[1], "1/s^2",
               "reproduced", "9.998 + 0.632 x 3.3.", recompute=lambda: _q_coefficients()[1],
               tolerance=Tolerance(abs=0.00005)),
        claim("prop.s36.q0", "Section 3.6", "q0 of (s^2 + 0.632 s + 9.998)(s + 3.3)",
               teles.SECTION_3_6_TARGET.value[2], "1/s^3",
               "reproduced", "9.998 x 3.3 = 32.9934.", recompute=lambda: _q_coefficients()[2],
               tolerance=Tolerance(abs=0.0005)),
        claim("prop.s36.kd", "Section 3.6", "derivative gain Kd", _S36_GAINS[2], "V s/rad", "reproduced",
               "(3.932 - 0.632)/1.3088 = 2.5214; the s^2 coefficient is not affected by the 11.31.",
               recompute=lambda: corrected_pole_placement_gains()[0], tolerance=Tolerance(abs=0.0005)),
        claim("prop.s36.kp_own_equation", "Section 3.6", "Kp from the report's own equation "
               "12.0836 = 1.3088 Kp + 11.31", _S36_GAINS[0], "V/rad", "reproduced",
               "(12.0836 - 11.31)/1.3088 = 0.5911: the last step is right, given its equation.",
               recompute=lambda: (teles.SECTION_3_6_TARGET.value[1] - teles.SECTION_3_6_S_COEFFICIENT.value)
                                 / plant_abc()[0],
               tolerance=Tolerance(abs=0.0005)),
        claim("prop.s36.kp", "Section 3.6", "proportional gain Kp", _S36_GAINS[0], "V/rad", "differs",
               "With the correct s coefficient, 12.0836 = 1.3088 Kp + 9.998 gives Kp = 1.5935. Then "
               "Kd s^2 + Kp s + Ki = 2.5214 (s^2 + 0.632 s + 9.998): the PID's zeros cancel the plant's poles, "
               "the loop is 3.3/s and the closed loop 3.3/(s + 3.3), without overshoot, settling in 1.19 s.",
               recompute=lambda: corrected_pole_placement_gains()[1], tolerance=Tolerance(abs=0.0005), cause="arithmetic"),
        claim("prop.s36.ki", "Section 3.6", "integral gain Ki", _S36_GAINS[1], "V/(rad s)", "reproduced",
               "32.9934/1.3088 = 25.2089; the report truncates (rounding gives 25.209).",
               recompute=lambda: corrected_pole_placement_gains()[2], tolerance=Tolerance(abs=0.001)),
        claim("prop.s37.plant", "Section 3.7", "the plant's poles and zeros", "stable, 0 zeros, two complex poles",
               "", "reproduced", "G(s) has no finite zeros and the poles -0.316 +/- j3.146.",
               recompute=_plant_description),
        claim("prop.s37.cancellation_useless", "Section 3.7", "pole cancellation is of no use for this plant",
               False, "", "differs",
               "A PID with zeros on the plant's poles, C(s) = Kd (s^2 + 0.632 s + 9.998)/s, leaves the loop "
               "1.3088 Kd/s: a first-order closed loop whose speed Kd sets. With the closed-loop pole at -2 it "
               "settles in 1.96 s without overshoot; the corrected Section 3.6 design is exactly this with the "
               "pole at -3.3. Caveat: the cancelled poles (zeta = 0.1) still ring in the response to a torque "
               "disturbance.", recompute=_course_meets("Pole cancellation"), cause="method"),
        claim("prop.s37.lead_lag_order", "Section 3.7", "closed-loop order with the lead-lag", 4, "",
               "reproduced", "Two plant poles and two controller poles.",
               recompute=lambda: _closed_loop_order(REPORT_LEAD_LAG), tolerance=Tolerance(abs=0)),
        claim("prop.s38.unattainable", "Section 3.8", "a lead-lag can meet the requirement", False, "",
               "differs",
               "The lead-lag K (s+z1)(s+z2)/((s+0.6)(s+p2)) placed by pole placement on the requirement's "
               "dominant poles meets it (overshoot 14 %, settling 1.6 s, steady-state error 0.11: no "
               "integrator). The report's own Section 4.4 also reports a lead-lag that meets it.",
               recompute=_course_meets("Lead-lag by pole placement"), cause="method"),
        claim("prop.s38.overshoot_above_50", "Section 3.8", "overshoot and error of the rltool lead-lag attempts",
               "> 50 %", "%", "not-checkable", "The attempted controllers are not printed."),
        claim("prop.s39.s_coefficient", "Section 3.9", "constant term of the plant polynomial in Gmf(s)",
               teles.SECTION_3_6_S_COEFFICIENT.value, "1/s^2", "differs",
               "The same slip as in Section 3.6: the plant's denominator is "
               "s^2 + 0.632 s + 9.998; 11.31 is that of G/(1 + G).",
               recompute=lambda: plant_abc()[2], tolerance=Tolerance(abs=0.005), cause="arithmetic"),
        claim("prop.s39.gmf", "Section 3.9", "closed loop with the lead-lag, Gmf(s)",
               "1.3088 K (s+z1)(s+z2) / (1.3088 (s+z1)(s+z2) + (s^2 + 0.632 s + 11.31)(s+p1)(s+p2))", "",
               "differs", "C G/(1 + C G) has 1.3088 K (s+z1)(s+z2) in the denominator too: the gain K is "
               "missing there (besides the 11.31). With K = 10 that changes the characteristic polynomial "
               "completely.",
               recompute=lambda: "1.3088 K (s+z1)(s+z2) / (1.3088 K (s+z1)(s+z2) + (s^2 + 0.632 s + 9.998)"
                                 "(s+p1)(s+p2))",
               compare=lambda _p, _r: _printed_gmf_gain_only(), cause="typo"),
        claim("prop.s39.design", "Section 3.9", "lead-lag chosen by trial: K, z1, z2, p1, p2",
               list(teles.SECTION_3_9_LEAD_LAG.value), "", "not-checkable",
               "Design choices found by trial in MATLAB, not solved from equations; there is nothing to "
               "recompute. What they do on G(s) is checked in prop.s44.*."),
    ]


def _state_feedback_claims() -> list[Claim]:
    """Section 3.10: state-feedback regulator."""
    def mc_printed_plant() -> list[list[float]]:
        A, B, _ = companion_form(printed_plant())
        return controllability_matrix(A, B).tolist()

    def a_printed_plant() -> list[list[float]]:
        A, _, _ = companion_form(printed_plant())
        return A.tolist()

    def k_s310() -> np.ndarray:
        A = np.array([[0.0, 1.0], [-S310_A0, -S310_A1]])
        B = np.array([[0.0], [S310_B]])
        return ackermann(A, B, _s310_new_poles())

    def k_printed_plant() -> list[float]:
        A, B, _ = companion_form(printed_plant())
        return ackermann(A, B, np.roots([1.0, *teles.SECTION_3_10_DESIRED_POLYNOMIAL.value])).tolist()

    return [
        claim("prop.s310.open_loop_poles", "Section 3.10", "open-loop poles",
               list(teles.SECTION_3_10_OPEN_LOOP_POLES.value), "1/s", "differs",
               "G(s)'s poles are -0.316 +/- j3.146. -0.35 +/- j3.14 are the roots of s^2 + 0.7 s + 9.998, "
               "i.e. of c/J = 0.00349/0.00498 = 0.701 from the printed c and J (prop.s31.c), a third value "
               "besides Eq. (9)'s 0.719 and G(s)'s 0.632.",
               recompute=lambda: sorted_poles(np.roots([1.0, plant_abc()[1], plant_abc()[2]])),
               tolerance=Tolerance(abs=0.01), cause="inconsistent-data"),
        claim("prop.s310.pa_a1", "Section 3.10", "a1 of the open-loop polynomial p_a = s^2 + 0.7 s + 9.998",
               teles.SECTION_3_10_OPEN_LOOP_POLYNOMIAL.value[0], "1/s", "differs",
               "G(s) has 0.632. The rest of Section 3.10 uses 0.7 (and b = 1.309), so its "
               "gains are computed for a slightly different plant; prop.s310.k_on_printed_plant shows what "
               "that changes.", recompute=lambda: plant_abc()[1], tolerance=Tolerance(abs=0.005),
               cause="inconsistent-data"),
        claim("prop.s310.a", "Section 3.10", "state matrix A",
               [list(row) for row in teles.SECTION_3_10_A_MATRIX.value], "", "differs",
               "Section 3.2's A for x = [theta, theta'] is [[0, 1], [-9.998, -0.632]]. The printed matrix is "
               "its transpose (the observable canonical form), with 0.7. The controllability matrix printed "
               "next is computed with Section 3.2's form, not with this A.",
               recompute=a_printed_plant, tolerance=Tolerance(abs=0.005), cause="inconsistent-data"),
        claim("prop.s310.mc_formula", "Section 3.10", "definition of the controllability matrix", "[A; AB]", "",
               "differs", "The controllability matrix is [B, AB] (columns B and AB); the printed numbers are "
               "those of [B, AB].", recompute=lambda: "[B, AB]", cause="typo"),
        claim("prop.s310.mc", "Section 3.10", "controllability matrix",
               [list(row) for row in teles.SECTION_3_10_CONTROLLABILITY_MATRIX.value], "", "differs",
               "[B, AB] for G(s) is [[0, 1.3088], [1.3088, -0.8272]]. The printed -0.91 is "
               "-0.7 x 1.309 = -0.916 (truncated): Section 3.2's form with Section 3.10's a1 = 0.7.",
               recompute=mc_printed_plant, tolerance=Tolerance(abs=0.01), cause="inconsistent-data"),
        claim("prop.s310.det_mc", "Section 3.10", "determinant of the controllability matrix",
               teles.SECTION_3_10_CONTROLLABILITY_DET.value, "",
               "reproduced", "det [B, AB] = -b^2 = -1.3088^2 = -1.713, whatever a1 is.",
               recompute=lambda: float(np.linalg.det(np.array(mc_printed_plant()))),
               tolerance=Tolerance(abs=0.005)),
        claim("prop.s310.controllable", "Section 3.10", "the system is controllable", True, "", "reproduced",
               "det Mc != 0.", recompute=lambda: bool(abs(np.linalg.det(np.array(mc_printed_plant()))) > 1e-9)),
        claim("prop.s310.factor_five", "Section 3.10", "new poles five times farther from the origin",
               teles.SECTION_3_10_POLE_FACTOR.value, "",
               "reproduced", "|-1.58 + j15.7| / |-0.35 + j3.14| = 4.99. Scaling poles radially keeps their "
               "damping ratio (zeta = 0.11): the design makes the loop faster, not better damped.",
               recompute=lambda: abs(teles.SECTION_3_10_NEW_POLES.value[0]) / abs(_s310_open_loop_poles()[0]),
               tolerance=Tolerance(rel=0.01)),
        claim("prop.s310.new_poles", "Section 3.10", "new closed-loop poles",
               list(teles.SECTION_3_10_NEW_POLES.value), "1/s", "differs",
               "Five times -0.35 +/- j3.1425 is -1.75 +/- j15.71, which is what the next lines use (b1 = 3.5, "
               "and 249.86 = 1.75^2 + 15.71^2). -1.58 is five times G(s)'s -0.316.",
               recompute=lambda: sorted_poles(_s310_new_poles()), tolerance=Tolerance(abs=0.05),
               cause="inconsistent-data"),
        claim("prop.s310.b1", "Section 3.10", "b1 of the desired polynomial p_f",
               teles.SECTION_3_10_DESIRED_POLYNOMIAL.value[0], "1/s", "reproduced",
               "2 x 1.75 = 3.5 (with the printed -1.58 it would be 3.16; see prop.s310.new_poles).",
               recompute=lambda: float(np.real(np.poly(_s310_new_poles()))[1]), tolerance=Tolerance(abs=0.005)),
        claim("prop.s310.b0", "Section 3.10", "b0 of the desired polynomial p_f",
               teles.SECTION_3_10_DESIRED_POLYNOMIAL.value[1], "1/s^2", "reproduced",
               "|5 p|^2 = 25 x 9.998 = 249.95; printed truncated.",
               recompute=lambda: float(np.real(np.poly(_s310_new_poles()))[2]), tolerance=Tolerance(abs=0.1)),
        claim("prop.s310.pnf", "Section 3.10", "closed-loop polynomial with u = -K x",
               "s^2 + (0.7 + 1.309 k1) s + 9.998 + 1.309 k2", "", "differs",
               "For x = [theta, theta'], det(sI - A + B K) = s^2 + (0.7 + 1.309 k2) s + 9.998 + 1.309 k1: k1 "
               "(on the angle) sets the constant term, k2 (on the rate) the s term. The printed polynomial "
               "swaps them, but the gains below are computed the right way round.",
               recompute=lambda: "s^2 + (0.7 + 1.309 k2) s + 9.998 + 1.309 k1",
               compare=lambda _p, _r: _pnf_matches(), cause="typo"),
        claim("prop.s310.k1", "Section 3.10", "state-feedback gain k1 (on the angle)",
               teles.SECTION_3_10_STATE_GAIN.value[0], "V/rad",
               "reproduced", "(249.95 - 9.998)/1.309 = 183.31 (Ackermann, equal to control.acker); the printed "
               "249.86 = 1.75^2 + 15.71^2 uses the rounded pole, a 0.04 % difference.",
               recompute=lambda: float(k_s310()[0]), tolerance=Tolerance(rel=0.001)),
        claim("prop.s310.k2", "Section 3.10", "state-feedback gain k2 (on the rate)",
               teles.SECTION_3_10_STATE_GAIN.value[1], "V s/rad",
               "reproduced", "(3.5 - 0.7)/1.309 = 2.139.",
               recompute=lambda: float(k_s310()[1]), tolerance=Tolerance(abs=0.005)),
        claim("prop.s310.k_on_printed_plant", "Section 3.10", "the gains for p_f = s^2 + 3.5 s + 249.9 on G(s)",
               list(teles.SECTION_3_10_STATE_GAIN.value), "", "differs",
               "On G(s) (0.632, 1.3088) the same target needs K = [183.30, 2.191]: k2 is 2.4 % low because "
               "0.7 was used for 0.632. The loop with the printed gains has s^2 + 3.433 s + 249.82, "
               "damping 0.109 instead of 0.111: a small effect.",
               recompute=k_printed_plant, tolerance=Tolerance(rel=0.005), cause="inconsistent-data"),
    ]


def claims() -> list[Claim]:
    """Every claim of teles2019 Sections 3.3-3.10 (Section 4's are in
    :mod:`coursekit.claimsets.propeller_results`)."""
    return _zn_claims() + _frequency_and_rl_claims() + _pole_placement_claims() + _state_feedback_claims()
