"""Claims of what cintra2021's root-locus PID achieves: Section 5.3's requirements, the scripts, the corrected plant.

The design itself, step by step (Eqs. (66)-(89)), is claimed in
:mod:`coursekit.claimsets.rootlocus_design`; this module uses its full-precision
design (:func:`~coursekit.claimsets.rootlocus_design.design`), its unit-step loop
check (:func:`~coursekit.claimsets.rootlocus_design.loop_check`) and its
tolerance rule (:func:`~coursekit.claimsets.rootlocus_design.printed_tol`).

* **The requirements** of Section 5.3 (settling time, overshoot, steady-state
  error) are checked on the continuous closed loop of Eq. (89) with
  :mod:`coursekit.metrics`, and the PD loop's step response (Fig. 30) likewise.
* **The thesis's scripts**: Apêndice VII's ``zeroCompensador`` transcribed
  literally, and the gain quoted in Apêndice IV's comment.
* **The corrected plant**: what the thesis's printed controller does on it (the
  claims whose ids end in ``.corrected``).

The published numbers are read from :mod:`coursekit.sources.cintra2021`.
"""

from __future__ import annotations

import math

import control
import numpy as np

from coursekit.claims import Claim
from coursekit.claimsets.rootlocus_design import (
    SETTLING_TIME,
    LoopCheck,
    claim,
    design,
    loop_check,
    pd_loop_settling,
    printed_tol,
)
from coursekit.plants import ROBOT
from coursekit.sources.cintra2021 import APPENDIX_IV_COMMENT_GAIN, EQ74_PD_ZERO, EQ89_CLOSED_LOOP


def zero_compensador_as_printed(sys: control.TransferFunction, point: complex) -> float:
    """Apêndice VII's ``zeroCompensador`` transcribed literally (MATLAB ``atan`` is in radians)."""
    poles = control.poles(sys)
    zeros = control.zeros(sys)

    def theta(r: complex) -> float:
        a = math.atan(point.imag / abs(point.real - r.real))
        return abs(a - 180.0) if point.real < r.real else abs(a)

    theta_zero = sum(theta(p) for p in poles) - sum(theta(z) for z in zeros)
    return point.imag / math.tan(math.radians(theta_zero)) + abs(point.real)


# ---------------------------------------------------------------- the claims
def _requirement_and_script_claims() -> list[Claim]:
    d = design  # evaluated lazily inside each recompute
    return [
        # ---------------------------------------------------------------- requirements
        claim("twip.s53.settling", "Section 5.3",
              "the design meets settling time <= 0.5 s (2 % band about the reference)", True, "",
              lambda: loop_check("published").meets_settling,
              "No: the response of Eq. (89) jumps to 2.977 at t = 0+ and decays to its final value "
              "0.0087, so it never enters the 2 % band about the reference 1 (settling time inf); "
              "even about its own final value it settles (2 %) only at 1.19 s. The design pole method "
              "ignores the closed-loop zeros and this feedthrough.",
              verdict="differs", cause="method"),
        claim("twip.s53.overshoot", "Section 5.3", "the design meets overshoot <= 10 %", True, "",
              lambda: loop_check("published").meets_overshoot,
              "No: the peak is the jump at t = 0+, y = 2.977, an overshoot of 197.7 %; the poles alone "
              "(zeta = 0.598) would give about 9.6 %.",
              verdict="differs", cause="method"),
        claim("twip.s53.steady_state_error", "Section 5.3", "the design meets steady-state error < 2 %",
              True, "",
              lambda: loop_check("published").meets_steady_state_error,
              "No: e_ss = 0.9913 (99.1 %). The PI's pole at s = 0 cancels the plant's zero at s = 0, so "
              "the loop has no integrator left: L(0) = 0.8401 Ki/91.42 = 0.0088 and the closed loop's DC "
              "gain T(0) = L(0)/(1 + L(0)) = 0.0087 (Eq. (89) at s = 0: 2.9772 x 0.53277/182.4). Zero "
              "error to a step would need a second integrator.",
              verdict="differs", cause="method"),
        claim("twip.s532.pd_step", "Section 5.3.2",
              "the PD loop's step response (Fig. 30) has settled within 0.5 s", True, "",
              lambda: pd_loop_settling() <= SETTLING_TIME,
              "It jumps to 3.003 at t = 0+ (the 'peak at the start' the text sees) and decays to 0, not "
              "to the reference: with the poles exactly at P_d it is within 0.02 of its final value "
              "only after 0.61 s (0.37 s if the band is 2 % of the initial jump).",
              verdict="differs", cause="method"),
        # ---------------------------------------------------------------- the thesis's scripts
        claim("twip.apendice7", "Apêndice VII", "PD zero from the function zeroCompensador as printed",
              EQ74_PD_ZERO.value, "",
              lambda: zero_compensador_as_printed(ROBOT.transfer_function("published"), d().pd),
              "The function mixes MATLAB's atan (radians) with 180 and tand (degrees): as printed it gives "
              "theta = 1.81 deg and z_c = 353.2. With atand it gives 103.757 deg and 5.3277, the "
              "printed results.",
              tolerance=printed_tol(EQ74_PD_ZERO.text), verdict="differs", cause="typo"),
        claim("twip.apendice4.k", "Apêndice IV", "the PID gain quoted in the script's comment",
              APPENDIX_IV_COMMENT_GAIN.value, "",
              lambda: d().k_pi,
              "The comment (also in Apêndice X) says 'O ganho encontrado foi K = 2.7949'; the script's own "
              "K line and Eq. (82) give 1.7924.",
              tolerance=printed_tol(APPENDIX_IV_COMMENT_GAIN.text), verdict="differs",
              cause="inconsistent-data"),
    ]


def _corrected_claims() -> list[Claim]:
    def check() -> LoopCheck:
        return loop_check("corrected")

    why = ("On the corrected plant -0.3869 s/(s^2 - 42.10), 0.3869 Kd = 0.693 < 1: the leading "
           "coefficient of (1 - 0.3869 Kd) s^2 - 0.3869 Kp s - (42.10 + 0.3869 Ki) stays positive "
           "while the others are negative, so one closed-loop pole is at +19.41.")
    printed_poles = sorted((complex(p) for p in np.roots([1.0, *EQ89_CLOSED_LOOP.value[1:]])),
                           key=lambda c: -c.imag)
    diverges = "The loop is unstable: the step response jumps to -2.26 and diverges (-3.5e4 at 0.5 s). "
    return [
        claim("twip.eq89.corrected", "Eq. (89)",
              "closed-loop poles with the printed Kp, Ki, Kd on the corrected plant",
              printed_poles, "rad/s",
              lambda: list(check().poles),
              "The printed poles are the roots of s^2 + 16.16 s + 182.4. " + why,
              tolerance=printed_tol(EQ89_CLOSED_LOOP.text[1]), verdict="differs", cause="model"),
        claim("twip.eq89.stable.corrected", "Eq. (89)",
              "the printed PID stabilizes the corrected plant", True, "",
              lambda: check().stable, why, verdict="differs", cause="model"),
        claim("twip.s53.overshoot.corrected", "Section 5.3",
              "on the corrected plant, the printed PID meets overshoot <= 10 %", True, "",
              lambda: check().meets_overshoot,
              diverges + "(The overshoot metric alone would read 0 %: the divergence is downwards.)",
              verdict="differs", cause="model"),
        claim("twip.s53.settling.corrected", "Section 5.3",
              "on the corrected plant, the printed PID meets settling time <= 0.5 s", True, "",
              lambda: check().meets_settling, diverges + "It never settles.",
              verdict="differs", cause="model"),
        claim("twip.s53.steady_state_error.corrected", "Section 5.3",
              "on the corrected plant, the printed PID meets steady-state error < 2 %", True, "",
              lambda: check().meets_steady_state_error,
              diverges + "There is no steady state; were it stabilized, the DC gain would again be "
              "0.0087 (G(s) ~ 0.00919 s at low frequency on every version of the plant).",
              verdict="differs", cause="model"),
    ]


def claims() -> list[Claim]:
    """Section 5.3's requirements, the scripts' claims, and the printed PID on the corrected plant."""
    return _requirement_and_script_claims() + _corrected_claims()
