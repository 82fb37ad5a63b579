"""The course's own statements (source ``course2026``): what the prose and the exercises say on their own.

The audit of the two reports checks what the course takes from them. The course also states
things of its own: a formula in an exercise, a margin in a table, a physical law used to explain
a result. Each one here is a claim with the same contract, recomputed *independently* of the code
that produced the number the book shows:

* ``course.ch5.ex_rl_dc.dc_gain``: the DC gain formula chapter 5's exercise prints (glued from
  :func:`coursekit.design.pid_forms.dc_gain_latex`), evaluated on the thesis's PID and plant and
  compared with python-control's DC gain of the closed loop (``control.feedback``, then
  ``control.minreal`` for the cancellation at ``s = 0``). It replaces a printed
  ``... / (K b z_PD z_PI - a)``, which gave -0.00885 where the loop has +0.0087.
* ``course.ch10.margins.*_lower_gain``: chapter 10's margins table says how far the loop gain may
  drop (python-control's ``stability_margins``); recomputed from the closed loop's constant term
  ``D(0) + k N(0)``, which changes sign at ``k = -D(0)/N(0)``. The table used to say "none".
* ``course.ch7.held_lean.acceleration_per_tilt``: chapter 7 explains a held lean by
  ``x'' = g_eff theta`` from the linearized model (``studies.balancing.ground_acceleration_gain``);
  recomputed on the nonlinear twin as acceleration divided by the tilt actually held, for leans of
  0.5 to 3 degrees (it used to say ``g tan theta``, twice too much for this robot).
* ``course.ch3.primer.growth_per_sample``: chapter 3's sampled-loop primer says a mode ``e^{p t}``
  read every ``T`` is ``z^k`` with ``z = e^{p T}``; recomputed as the largest pole of the corrected
  plant held and sampled at 5 ms (``control.sample_system``, zero-order hold).
* ``course.ch10.nyquist.<design>``: chapter 10's Nyquist count ``Z = N + P`` (python-control's
  ``nyquist_response`` counts N), against the number of right-half-plane poles of the closed loop
  computed directly (``control.feedback``), on the loop the tilt sees (the pole at ``s = 0`` that
  the integrator and the plant's zero share is cancelled, and named in the chapter).
* ``course.formula.<name>``: every formula a chapter displays (:mod:`coursekit.models.formulas`),
  glued from its SymPy expression and checked symbolically against an independent derivation.
"""

from __future__ import annotations

import math

import control
import numpy as np
import sympy as sp

from coursekit.claims import Claim, Tolerance
from coursekit.design import pid_forms
from coursekit.design.discretization import THESIS_SAMPLE_TIME
from coursekit.models import formulas
from coursekit.plants import ROBOT
from coursekit.sources.cintra2021 import EQS86_88_PID_GAINS

_COURSE = "course2026"
#: Where each displayed formula is shown: the chapter and the equation's label.
FORMULA_PAGES = {
    "chassis_rectangle": ("Chapter 1, eq-jp-rectangle",
                          "the integral of (u^2 + v^2) dm over a uniform L x H plate"),
    "propeller_torque_balance": ("Chapter 1, eq-prop-balance",
                                 "the first Taylor term of the arm's nonlinear equation of motion about 0"),
    "propeller_matching": ("Chapter 1, eq-prop-j-c",
                           "matching the transfer function with the standard second-order form"),
    "damping_from_overshoot": ("Chapter 5, eq-rl-damping",
                               "solving OS/100 = exp(-pi zeta / sqrt(1 - zeta^2)) for zeta"),
    "fast_sampled_pole": ("Chapter 6, eq-dpid-fast-pole",
                          "solving 1 + (b T/(z - 1)) (K_d/T)(z - 1)/z = 0 for z"),
    "pid_characteristic_polynomial": ("Chapter 6, eq-dpid-char-poly",
                                      "den_C den_G + num_C num_G of the PID on b s/(s^2 - a), divided by "
                                      "the shared factor s"),
}
#: The leans (deg) at which chapter 7's table checks the held-lean law.
LEANS = (0.5, 1.0, 2.0, 3.0)


def _thesis_numbers() -> dict[sp.Symbol, float]:
    """K, z_PD, z_PI of the thesis's PID (Eqs. (86)-(88)) and b, a of Eq. (64)."""
    kp, ki, kd = EQS86_88_PID_GAINS.value
    G = ROBOT.transfer_function("published")
    b, a = -float(G.num[0][0][0]), -float(G.den[0][0][-1])
    # K (s + z1)(s + z2) = kd s^2 + kp s + ki
    roots = np.roots([kd, kp, ki])
    z1, z2 = (-complex(r) for r in roots)
    return {pid_forms.K_pid: kd, pid_forms.z_PD: z1, pid_forms.z_PI: z2, pid_forms.b_plant: b,
            pid_forms.a_plant: a}


def printed_dc_gain() -> float:
    """The formula chapter 5 prints, on the thesis's numbers."""
    value = complex(pid_forms.dc_gain_after_cancellation().subs(_thesis_numbers()).evalf())
    return value.real


def loop_dc_gain() -> float:
    """python-control: the DC gain of the thesis's closed loop, after the cancellation at s = 0."""
    kp, ki, kd = EQS86_88_PID_GAINS.value
    s = control.tf("s")
    C = (kd * s**2 + kp * s + ki) / s
    T = control.minreal(control.feedback(C * ROBOT.transfer_function("published"), 1), verbose=False)
    return float(np.real(control.dcgain(T)))


def table_lower_gain(design: str) -> float:
    from coursekit.studies import balancing as bl

    return bl.margins(design, None).lower_gain_margin


def constant_term_gain(design: str) -> float:
    """``-D(0)/N(0)`` of the reduced continuous loop: the gain factor at which the closed loop's
    constant term ``D(0) + k N(0)`` changes sign."""
    from coursekit.studies import balancing as bl

    L = control.minreal(bl.loop_at_input(design, None), tol=1e-9, verbose=False)
    num, den = (np.ravel(c) for c in (L.num[0][0], L.den[0][0]))
    return float(-den[-1] / num[-1])


def primer_growth() -> float:
    """Chapter 3's primer: e^(p T) of the corrected plant's unstable pole at the thesis's 5 ms."""
    from coursekit.studies.sampling import growth_per_sample

    G = ROBOT.transfer_function("corrected")
    return growth_per_sample(float(max(np.real(control.poles(G)))), THESIS_SAMPLE_TIME)


def zoh_largest_pole() -> float:
    """The largest pole of the corrected plant held and sampled at 5 ms (python-control)."""
    Gd = control.sample_system(ROBOT.transfer_function("corrected"), THESIS_SAMPLE_TIME, "zoh")
    return float(max(np.abs(control.poles(Gd))))


def nyquist_z(design: str) -> int:
    """Z = N + P of chapter 10's Nyquist count for ``design``."""
    from coursekit.studies import balancing as bl

    return bl.nyquist_count(design).closed_loop_unstable


def closed_loop_rhp_count(design: str) -> int:
    """The right-half-plane poles of the reduced closed loop, counted from its poles."""
    from coursekit.studies import balancing as bl

    return len(bl.closed_loop_unstable_poles(design))


def model_g_eff() -> float:
    from coursekit.studies import balancing as bl

    return bl.ground_acceleration_gain()


def twin_acceleration_per_tilt() -> list[float]:
    """The twin's held-lean acceleration over the tilt it holds (m/s^2 per rad), for each of :data:`LEANS`."""
    from coursekit.studies import twin as st

    m = st.credible_modes()[0]
    out = []
    for a in LEANS:
        held = st.lean_speed(m, a)
        out.append(held["acceleration"] / math.radians(held["tilt"]))
    return out


def claims() -> list[Claim]:
    out = [
        Claim(
            id="course.ch5.ex_rl_dc.dc_gain", source=_COURSE, where="Chapter 5, exercise ex-rl-dc",
            quantity="T(0) of K(s+z_PD)(s+z_PI)/s on -b s/(s^2-a), the printed formula on the thesis's numbers",
            published=pid_forms.dc_gain_latex(), unit="",
            recompute=lambda: [printed_dc_gain(), loop_dc_gain()],
            compare=lambda _p, r: math.isclose(r[0], r[1], rel_tol=1e-6, abs_tol=1e-12),
            verdict="reproduced",
            note="The printed T(0) equals python-control's DC gain of the thesis's closed loop (about "
                 "+0.0087). The formula first printed, with '- a' in the denominator, gave -0.00885."),
    ]
    for design, key in (("root-locus redesign", "redesign"), ("firmware gains", "firmware")):
        out.append(Claim(
            id=f"course.ch10.margins.{key}_lower_gain", source=_COURSE, where="Chapter 10, Section 10.6",
            quantity=f"factor the continuous loop gain of the {design} may drop to (margins table)",
            published=table_lower_gain(design), unit="",
            recompute=lambda d=design: constant_term_gain(d), tolerance=Tolerance(rel=1e-6),
            verdict="reproduced",
            note="python-control's lower gain margin (at w = 0) is where the closed loop's constant term "
                 "D(0) + k N(0) changes sign; the table used to show 'none' here."))
    out.append(Claim(
        id="course.ch7.held_lean.acceleration_per_tilt", source=_COURSE, where="Chapter 7, Sections 7.5-7.6",
        quantity="x''/theta of a held lean, g_eff of the linearized model, against the twin at 0.5-3 deg",
        published=[model_g_eff()] * len(LEANS), unit="m/s^2 per rad",
        recompute=twin_acceleration_per_tilt, tolerance=Tolerance(rel=0.02),
        verdict="reproduced",
        note="The nonlinear twin's acceleration over the tilt it actually holds is g_eff within 2 %; the "
             "chapter used to say g tan(theta), about twice as much for this robot."))
    out.append(Claim(
        id="course.ch3.primer.growth_per_sample", source=_COURSE, where="Chapter 3, sec-lin-sampling",
        quantity="z = e^(p T) of the corrected plant's unstable pole at T = 5 ms (growth per sample)",
        published=primer_growth(), unit="", recompute=zoh_largest_pole, tolerance=Tolerance(rel=1e-9),
        verdict="reproduced",
        note="The zero-order-hold plant's largest pole is e^(p T): the exponential mode read every T."))
    for design, key in (("thesis PID", "thesis_pid"), ("root-locus redesign", "redesign"),
                        ("firmware gains", "firmware")):
        out.append(Claim(
            id=f"course.ch10.nyquist.{key}", source=_COURSE, where="Chapter 10, Section 10.2",
            quantity=f"closed-loop poles in the right half-plane of the {design} on the course's plant, "
                     "Z = N + P from the Nyquist plot",
            published=nyquist_z(design), unit="",
            recompute=lambda d=design: closed_loop_rhp_count(d), tolerance=Tolerance(abs=0.0),
            verdict="reproduced",
            note="The count of encirclements and the open loop's unstable poles give the closed loop's "
                 "unstable poles that the closed loop's own poles show; the hidden pole at s = 0 is left "
                 "out of both."))
    pages = dict(FORMULA_PAGES)
    for topic in formulas.TOPICS:
        pages.update(topic.PAGES)
    for name, (where, derivation) in pages.items():
        out.append(Claim(
            id=f"course.formula.{name}", source=_COURSE, where=where,
            quantity=f"the displayed formula {name.replace('_', ' ')}, against its derivation",
            published=formulas.latex(name), unit="",
            recompute=lambda n=name: formulas.agrees(n),
            compare=lambda _p, r: r is True, verdict="reproduced",
            note=f"The glued expression is, symbolically, what {derivation} gives."))
    return out
