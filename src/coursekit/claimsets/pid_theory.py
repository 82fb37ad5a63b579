"""Claims of the loop and PID formulas the design rests on: cintra2021 Eqs. (1)-(4) and (70).

The thesis's theory chapter prints the open loop (Eq. (1)), the unity-feedback
closed loop (Eq. (2)), the PID's transfer function as a sum and as one
fraction (Eq. (3)) and in the time domain (Eq. (4)); Section 5.3.2 prints the
PD compensator's form (Eq. (70)). The course's chapter 4 (open and closed loop)
and chapter 5 (the root-locus design) show them.

Each printed formula (a string constant of :mod:`coursekit.sources.cintra2021`)
is compared with an independent derivation in
:mod:`coursekit.design.pid_forms`: block algebra on symbolic ``C(s)`` and
``G(s)``, ``together``/``apart``, the Laplace transform at rest, and the PD's
factored form. The claims whose ids end in ``.thesis_loop`` and
``.thesis_pd`` evaluate the same formulas on the thesis's own plant
(``ROBOT.transfer_function("published")``, Eq. (64) at full precision) and PID
(Eqs. (86)-(88)), against python-control (``control.series``,
``control.feedback``) and the course's recomputed PD design
(:func:`coursekit.claimsets.rootlocus_design.design`).
"""

from __future__ import annotations

import math
from typing import Any

import control

from coursekit.claims import Claim
from coursekit.claimsets.rootlocus_design import design, printed_tol
from coursekit.design import pid_forms
from coursekit.design.pid import PID
from coursekit.plants import ROBOT
from coursekit.sources.cintra2021 import (
    EQ1_OPEN_LOOP,
    EQ2_CLOSED_LOOP,
    EQ3_PID_TRANSFER_FUNCTION,
    EQ4_PID_TIME_DOMAIN,
    EQ70_PD_FORM,
    EQ74_PD_ZERO,
    EQ77_PD_GAIN,
    EQS86_88_PID_GAINS,
)

_CINTRA = "cintra2021"
#: Where the numeric cross-checks evaluate the loops: s = j omega, omega = 1, 10, 100 rad/s.
TEST_POINTS: tuple[complex, ...] = (1j, 10j, 100j)
#: Relative agreement asked of a printed formula and python-control at each test point.
RESPONSE_RTOL = 1e-9


def _blocks() -> tuple[control.TransferFunction, control.TransferFunction]:
    """The thesis's PID (Eqs. (86)-(88), parallel form) and plant (Eq. (64), full precision)."""
    return PID(*EQS86_88_PID_GAINS.value).transfer_function(), ROBOT.transfer_function("published")


def _python_control(loop: str) -> list[complex]:
    controller, plant = _blocks()
    return pid_forms.loop_response(controller, plant, TEST_POINTS, loop=loop)


def _formula_agrees(printed: str, recomputed: list[complex]) -> bool:
    controller, plant = _blocks()
    values = pid_forms.formula_response(printed, controller, plant, TEST_POINTS)
    return len(values) == len(recomputed) and all(
        abs(v - r) <= RESPONSE_RTOL * abs(r) for v, r in zip(values, recomputed))


def _pd_from_design() -> list[float]:
    """(K_PD, z_c) of the course's recomputed PD, written as parallel gains and read back as K_PD (s + z_c)."""
    d = design()
    pd = PID(kp=d.k_pd * d.zc, ki=0.0, kd=d.k_pd)
    from_tf = pid_forms.pd_form_from_tf(pd.transfer_function())
    from_gains = pid_forms.pd_form_from_gains(pd.kp, pd.kd)
    if not all(math.isclose(a, b, rel_tol=1e-12) for a, b in zip(from_tf, from_gains)):
        raise ValueError(f"the PD's transfer function gives {from_tf}, its gains {from_gains}")
    return list(from_tf)


def _formula_claim(id_: str, where: str, quantity: str, printed: str, check: Any, note: str,
                   verdict: str = "reproduced", cause: str | None = None) -> Claim:
    """A printed formula against its derivation: recomputed is the derivation's text."""
    return Claim(id=id_, source=_CINTRA, where=where, quantity=quantity, published=printed, unit="",
                 recompute=lambda: check(printed).derived_text,
                 compare=lambda p, _r: check(p).matches,
                 verdict=verdict, cause=cause, note=note)


def claims() -> list[Claim]:
    return [
        # ---------------------------------------------------------------- Eq. (1)
        _formula_claim(
            "twip.eq1.open_loop", "Eq. (1)", "open-loop transfer function Y(s)/R(s), C in series with G",
            EQ1_OPEN_LOOP.value, pid_forms.check_open_loop,
            "Block algebra in SymPy: U = C R and Y = G U give Y/R = C G. Textbook (the thesis cites "
            "Ogata) and right."),
        Claim(
            id="twip.eq1.thesis_loop", source=_CINTRA, where="Eq. (1)",
            quantity="Eq. (1) on the thesis's PID and plant vs control.series(C, G) at s = j, 10j, 100j",
            published=EQ1_OPEN_LOOP.value, unit="",
            recompute=lambda: _python_control("open"),
            compare=_formula_agrees,
            verdict="reproduced",
            note="The printed formula evaluated with C = 9.7289 + 0.9549/s + 1.7924 s and G of Eq. (64) "
                 "equals python-control's series connection at each point (relative 1e-9)."),
        # ---------------------------------------------------------------- Eq. (2)
        _formula_claim(
            "twip.eq2.closed_loop", "Eq. (2)",
            "closed-loop transfer function Y(s)/R(s), unity negative feedback",
            EQ2_CLOSED_LOOP.value, pid_forms.check_closed_loop,
            "Block algebra in SymPy: E = R - Y, U = C E, Y = G U give Y/R = C G/(1 + C G). Right for the "
            "negative feedback of the thesis's Fig. 8; the positive-feedback root-locus rules of "
            "Section 5.3 come from the plant's negative gain, not from the loop (twip.eq71)."),
        Claim(
            id="twip.eq2.thesis_loop", source=_CINTRA, where="Eq. (2)",
            quantity="Eq. (2) on the thesis's PID and plant vs control.feedback(C G, 1) at s = j, 10j, 100j",
            published=EQ2_CLOSED_LOOP.value, unit="",
            recompute=lambda: _python_control("closed"),
            compare=_formula_agrees,
            verdict="reproduced",
            note="The printed formula evaluated with the thesis's PID and plant equals python-control's "
                 "negative-feedback loop at each point (relative 1e-9); it is the loop of Eq. (89)."),
        # ---------------------------------------------------------------- Eq. (3)
        _formula_claim(
            "twip.eq3.pid_tf", "Eq. (3)",
            "PID transfer function G_c(s), as a sum and as one fraction",
            EQ3_PID_TRANSFER_FUNCTION.value, pid_forms.check_pid_transfer_function,
            "SymPy's together(K_p + K_i/s + K_d s) is (K_d s^2 + K_p s + K_i)/s, the printed fraction, "
            "and apart of the fraction gives the sum back: the two forms are the same function."),
        # ---------------------------------------------------------------- Eq. (4)
        _formula_claim(
            "twip.eq4.pid_time", "Eq. (4)", "PID output u(t) in the time domain",
            EQ4_PID_TIME_DOMAIN.value, pid_forms.check_pid_time_domain,
            "With zero initial conditions (the integral taken from 0, e(0) = 0) its Laplace transform is "
            "U(s) = (K_p + K_i/s + K_d s) E(s), Eq. (3) times E(s); by rule and by sympy.laplace_transform "
            "on e(t) = t exp(-t)."),
        # ---------------------------------------------------------------- Eq. (70)
        _formula_claim(
            "twip.eq70.pd_form", "Eq. (70)", "PD compensator G_PD(s) = K_PD (s + z_c)",
            EQ70_PD_FORM.value, pid_forms.check_pd_form,
            "A PD K_p + K_d s is K_d (s + K_p/K_d): the printed form with K_PD = K_d and z_c = K_p/K_d, "
            "a zero at s = -z_c."),
        Claim(
            id="twip.eq70.thesis_pd", source=_CINTRA, where="Eq. (70)",
            quantity="K_PD and z_c of the designed PD, written as K_p + K_d s and read back in Eq. (70)'s form",
            published=[EQ77_PD_GAIN.value, EQ74_PD_ZERO.value], unit="",
            recompute=_pd_from_design,
            tolerance=printed_tol(EQ74_PD_ZERO.text),
            verdict="reproduced",
            note="The course's PD design (K_PD = 1.78464, z_c = 5.32774) as parallel gains K_d = K_PD, "
                 "K_p = K_PD z_c, read back from its python-control transfer function, gives the printed "
                 "Eqs. (77) and (74). The final PID's own K_p + K_d s is 1.7924 (s + 5.428): not this PD."),
    ]


__all__ = ["RESPONSE_RTOL", "TEST_POINTS", "claims"]
