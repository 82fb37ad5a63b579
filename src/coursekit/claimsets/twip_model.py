"""Claims about the robot's model: cintra2021 Chapter 4, Eqs. (5)-(64), Section 5.1-5.2.

For every numbered equation the question is the one a reviewer asks: *does the
printed form follow from what the thesis wrote before it?* The check runs the
derivation step on the printed predecessors and compares exactly
(:func:`coursekit.models.twip.check`). First principles (a free-body diagram, a
kinematic relation, a definition) are compared with the course's own.

Where a printed equation follows from an earlier *mistaken* one, it is
``reproduced`` here (the step itself is right) and a separate ``.corrected``
claim records what the mistake does downstream, on the course's derivation.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import lru_cache

import control
import numpy as np
import sympy as sp

from coursekit.claims import Claim, Tolerance
from coursekit.plants import ROBOT
from coursekit.models import inertia, twip
from coursekit.params import TwoWheeledPendulumParams
from coursekit.sources import cintra2021 as cintra

_WHAT: dict[int, str] = {
    5: "motor torque proportional to armature current",
    6: "back-EMF proportional to motor speed",
    7: "armature circuit, Kirchhoff's voltage law",
    8: "armature circuit without inductance",
    9: "motor torque in terms of voltage and speed",
    10: "gearbox torque ratio",
    11: "output torque in terms of voltage and motor speed",
    12: "torque constant from a stall test",
    13: "back-EMF with the speed in rpm",
    14: "back-EMF constant from a no-load test",
    15: "cart speed from motor speed through the gearbox",
    16: "motor speed from cart speed",
    17: "output torque in terms of voltage and cart speed",
    18: "full steps per revolution of a 1.8 degree stepper",
    19: "stepper speed from step rate",
    20: "right wheel, horizontal forces",
    21: "right wheel, moments about the axle",
    22: "ground friction on the right wheel",
    23: "right wheel, friction eliminated",
    24: "rolling without slip",
    25: "right wheel equation",
    26: "left wheel equation",
    27: "both wheels",
    28: "centre of mass, horizontal position",
    29: "centre of mass, vertical position",
    30: "centre of mass, horizontal velocity",
    31: "centre of mass, vertical velocity",
    32: "centre of mass, horizontal acceleration",
    33: "centre of mass, vertical acceleration",
    34: "pendulum, horizontal forces",
    35: "pendulum, horizontal forces expanded",
    36: "pendulum, vertical forces",
    37: "vertical reaction expanded",
    38: "Euler's law of rotation about the centre of mass",
    39: "pendulum, moments about its centre of mass",
    40: "first equation of motion",
    41: "second equation of motion",
    42: "equal torques on both wheels",
    43: "nonlinear tilt equation",
    44: "nonlinear cart equation",
    45: "small-angle rule cos(theta) ~ 1",
    46: "small-angle rule sin(theta) ~ theta",
    47: "small-angle rule theta'^2 ~ 0",
    48: "linearized tilt equation",
    49: "linearized cart equation",
    50: "constant A", 51: "constant B", 52: "constant C", 53: "constant D", 54: "constant E",
    55: "compact tilt equation",
    56: "compact cart equation",
    57: "Laplace transform of Eq. (55)",
    58: "Laplace transform of Eq. (56)",
    59: "rolling without slip, Laplace domain",
    60: "transfer function with input sX(s)",
    61: "transfer function with input s Theta_r(s)",
}

#: Every printed equation that does not follow from the ones before it, with the
#: cause and what exactly goes wrong. The audit verifies each one by computation.
_DIFFERS: dict[int, tuple[str, str]] = {
    13: ("typo", "The rpm-to-rad/s factor is inverted: Eq. (6) with theta_m' = 2 pi N / 60 gives "
                 "V_b = 2 pi N k_b / 60, not 60 N k_b / (2 pi). Eq. (14) uses the right factor."),
    15: ("model", "A gearbox that multiplies torque by N_g (Eq. (10)) divides speed by N_g, so "
                  "x' = R theta_m' / N_g; Eq. (15) multiplies. Eq. (14) assumes the correct relation."),
    41: ("sign", "Substituting Eq. (35) into Eq. (27) gives +m_p l sin(theta_p) theta_p'^2 on the "
                 "right; the printed minus sign is lost in the step. Eq. (44) inherits it; "
                 "linearization removes the term, so nothing downstream changes."),
    58: ("sign", "The Laplace transform of Eq. (56), D x'' = -E theta_p'' + 2 T_r, is "
                 "D s^2 X = -E s^2 Theta_p + 2 T_r; the printed +E flips the sign of E, which turns "
                 "A + E into A - E in Eqs. (60), (61) and (64)."),
}

_PRINCIPLE_NOTE = "A first principle; the course's free-body diagram, kinematics or definition gives the same."
_FOLLOWS_NOTE = "Follows exactly from the printed equations before it."


def _eq_claim(number: int) -> Claim:
    # Building a claim must stay cheap: the symbolic checks run only when it is evaluated.
    published: str
    if number in twip.DEFINITIONS:
        published = _definition_text(number)
    elif number in (45, 46, 47):
        published = {45: "cos(theta_p) ~ 1", 46: "sin(theta_p) ~ theta_p", 47: "theta_p'^2 ~ 0"}[number]
    else:
        published = twip.text(twip.PUBLISHED[number])
    principle = number in twip.DEFINITIONS or number in (45, 46, 47) or getattr(
        twip.STEPS.get(number), "principle", False)
    verdict, cause, note = "reproduced", None, _FOLLOWS_NOTE
    if number in _DIFFERS:
        verdict, (cause, note) = "differs", _DIFFERS[number]
    elif principle:
        note = _PRINCIPLE_NOTE
    if number == 14:
        note = ("Follows from Eq. (8) at no load if N is the no-load speed of the gearbox's output "
                "shaft and the motor turns N_g times faster (the correct gearbox relation).")
    if number == 19:
        note = ("Right for the rotor's rate relative to the motor's stator; which body that is "
                "matters (claim twip.eq59.input_frame).")
    if number in (16, 17):
        note = "Follows from the printed Eq. (15), and so inherits its error (see twip.eq15)."
    if number in (44, 60, 61):
        note = {44: "Follows from the printed Eq. (41) and inherits its sign (see twip.eq41).",
                60: "Follows from the printed Eqs. (57)-(58), and inherits Eq. (58)'s sign.",
                61: "Follows from Eqs. (59)-(60); the printed A, B, C are the blackboard constants."}[number]
    return Claim(
        id=f"twip.eq{number}",
        source="cintra2021",
        where=f"Eq. ({number})",
        quantity=_WHAT[number],
        published=published,
        unit="",
        recompute=_recompute(number),
        compare=_compare(number),
        verdict=verdict,
        cause=cause,
        note=note,
    )


def _definition_text(number: int) -> str:
    if number == 38:
        return "sum T = I theta_p''"
    sym = {50: twip.A_, 51: twip.B_, 52: twip.C_, 53: twip.D_, 54: twip.E_}[number]
    return f"{sym.name[0]} = {sp.sstr(_PRINTED_CONSTANTS[number])}"


_PRINTED_CONSTANTS = {
    50: twip.J_p + twip.m_p * twip.l**2,
    51: twip.m_p * twip.g * twip.l,
    52: twip.m_p * twip.l,
    53: twip.m_p * twip.R + 2 * twip.m_r * twip.R + 2 * twip.J_r / twip.R,
    54: twip.m_p * twip.l * twip.R,
}


def _constants_from_linear_equations() -> dict[int, sp.Expr]:
    """A..E read off the printed linear equations: (48) as is, (49) times R."""
    eq48, eq49 = twip.PUBLISHED[48], twip.PUBLISHED[49]
    th, xpp, thpp = twip.theta, twip.x.diff(twip.t, 2), twip.theta.diff(twip.t, 2)
    r48 = sp.expand(eq48.lhs - eq48.rhs)
    r49 = sp.expand(twip.R * (eq49.lhs - eq49.rhs))
    return {
        50: sp.simplify(r48.coeff(thpp)),
        51: sp.simplify(-r48.coeff(th)),
        52: sp.simplify(r48.coeff(xpp)),
        53: sp.simplify(r49.coeff(xpp)),
        54: sp.simplify(r49.coeff(thpp)),
    }


def _recompute(number: int) -> Callable[[], str]:
    def run() -> str:
        if number == 38:
            return "J_p theta_p'' = sum of torques about the centre of mass"
        if number in (50, 51, 52, 53, 54):
            sym = {50: "A", 51: "B", 52: "C", 53: "D", 54: "E"}[number]
            return f"{sym} = {sp.sstr(_constants_from_linear_equations()[number])}"
        if number in (45, 46, 47):
            ok = twip.check(number).correct
            return f"first-order Taylor term {'agrees' if ok else 'disagrees'}"
        c = twip.check(number)
        return twip.text(c.from_printed)
    return run


def _compare(number: int) -> Callable[[object, object], bool]:
    def cmp(_published: object, _recomputed: object) -> bool:
        if number == 38:
            return True
        if number in (50, 51, 52, 53, 54):
            return sp.simplify(_constants_from_linear_equations()[number] - _PRINTED_CONSTANTS[number]) == 0
        if number in (45, 46, 47):
            return twip.check(number).correct
        return twip.check(number).follows
    return cmp


def _corrected_claim(number: int, cause: str, note: str) -> Claim:
    """Printed Eq. ``number`` against the course's derivation (downstream effect)."""
    return Claim(
        id=f"twip.eq{number}.corrected",
        source="cintra2021",
        where=f"Eq. ({number})",
        quantity=f"{_WHAT[number]}, against the course's derivation",
        published=twip.text(twip.PUBLISHED[number]),
        unit="",
        recompute=lambda: twip.text(twip.check(number).derived),
        compare=lambda _p, _r: twip.check(number).correct,
        verdict="differs",
        cause=cause,
        note=note,
    )


# ---------------------------------------------------------------- inertia formulas
def _inertia_claims() -> list[Claim]:
    m, Lw, H, R = inertia.m, inertia.L, inertia.H, inertia.R
    eq62_printed = m * (Lw + H) ** 2 / 12
    eq63_printed = m * R**2 / 2
    return [
        Claim(
            id="twip.eq62",
            source="cintra2021",
            where="Eq. (62)",
            quantity="inertia of a uniform rectangular chassis about its centroid",
            published=sp.sstr(eq62_printed),
            unit="kg m^2",
            recompute=lambda: sp.sstr(inertia.rectangle_inertia()),
            compare=lambda _p, _r: sp.simplify(inertia.rectangle_inertia() - eq62_printed) == 0,
            verdict="differs",
            cause="model",
            note="Integrating r^2 dm over a uniform L x H plate gives m (L^2 + H^2) / 12; the printed "
            "(L + H)^2 adds 2LH (claim twip.eq62.uniform_rectangle gives the numbers).",
        ),
        Claim(
            id="twip.eq63",
            source="cintra2021",
            where="Eq. (63)",
            quantity="inertia of a uniform disc about its axis",
            published=sp.sstr(eq63_printed),
            unit="kg m^2",
            recompute=lambda: sp.sstr(inertia.disc_inertia()),
            compare=lambda _p, _r: sp.simplify(inertia.disc_inertia() - eq63_printed) == 0,
            verdict="reproduced",
            note="Right for a uniform disc; the wheel-plus-rotor body it stands for is not one "
            "(chapter 1, exercise on the wheel disc).",
        ),
    ]


# ---------------------------------------------------------------- numeric plant (64)
def _published_compact_values() -> dict[str, float]:
    v = twip.numeric_values(TwoWheeledPendulumParams())
    A, B, C, D, E = (v[k] for k in (twip.A_, twip.B_, twip.C_, twip.D_, twip.E_))
    R = v[twip.R]
    return {"num": -(C + D) * R, "den2": A - E, "den0": -B}


def _gain_and_pole2(version: str) -> list[float]:
    num, den = control.tfdata(ROBOT.transfer_function(version))
    return [float(num[0][0][0]), float(den[0][0][2])]


def _numeric_claims() -> list[Claim]:
    out = [
        Claim(
            id="twip.eq64.unnormalized",
            source="cintra2021",
            where="Eq. (64)",
            quantity="coefficients of -(C + D) R s / ((A - E) s^2 - B) with Table 3",
            published=list(cintra.EQ64_UNNORMALIZED.value),
            unit="",
            recompute=lambda: [_published_compact_values()[k] for k in ("num", "den2", "den0")],
            tolerance=Tolerance(rel=5e-4),
            verdict="reproduced",
            note="-(C + D) R = -0.0034468, A - E = 0.0041030, -B = -0.37512 (J_p from Eq. (62) "
            "unrounded, 0.0039118).",
        ),
        Claim(
            id="twip.eq64",
            source="cintra2021",
            where="Eq. (64)",
            quantity="gain and constant term of G(s) = b s / (s^2 + a0), normalised",
            published=list(cintra.EQ64_PLANT.value),
            unit="",
            recompute=lambda: _gain_and_pole2("published"),
            tolerance=Tolerance(rel=5e-4),
            verdict="reproduced",
            note="-0.84006 and -91.4248: the printed -91.4209 is 0.3751 / 0.004103, i.e. computed "
            "from the rounded coefficients (0.004 % off).",
        ),
        Claim(
            id="twip.eq64.sign_corrected",
            source="cintra2021",
            where="Eq. (64)",
            quantity="G(s) with Eq. (58)'s sign corrected (gain, constant term)",
            published=list(cintra.EQ64_PLANT.value),
            unit="",
            recompute=lambda: _gain_and_pole2("sign-corrected"),
            tolerance=Tolerance(rel=5e-4),
            verdict="differs",
            cause="sign",
            note="With A + E instead of A - E: G(s) = -0.4812 s / (s^2 - 52.37); the unstable pole "
            "moves from 9.56 to 7.24 rad/s.",
        ),
        Claim(
            id="twip.eq64.corrected",
            source="cintra2021",
            where="Eq. (64)",
            quantity="G(s) with the sign, the stepper's chassis-relative input and J_p corrected",
            published=list(cintra.EQ64_PLANT.value),
            unit="",
            recompute=lambda: _gain_and_pole2("corrected"),
            tolerance=Tolerance(rel=5e-4),
            verdict="differs",
            cause="model",
            note="Eq. (58)'s sign (A + E, not A - E), the stepper's chassis-relative input and "
            "J_p = m_p (L^2 + H^2) / 12 together give G(s) = -0.3869 s / (s^2 - 42.10), unstable "
            "pole 6.49 rad/s: the plant later chapters call 'corrected'.",
        ),
        Claim(
            id="twip.eq65",
            source="cintra2021",
            where="Eq. (65)",
            quantity="poles of G(s) in the factorised form",
            published=list(cintra.EQ65_FACTORS.value),
            unit="rad/s",
            recompute=lambda: sorted((float(p.real) for p in control.poles(ROBOT.transfer_function("published"))),
                                     reverse=True),
            tolerance=Tolerance(abs=0.0005),
            verdict="differs",
            cause="method",
            note="s^2 - 91.4209 = (s - 9.5614)(s + 9.5614). The printed factors are the roots of "
            "s^2 - 0.8401 s - 91.4209, the unity-feedback closed loop (claim twip.eq65.closed_loop).",
        ),
        Claim(
            id="twip.eq65.closed_loop",
            source="cintra2021",
            where="Eq. (65)",
            quantity="poles of G/(1 + G), unity negative feedback",
            published=list(cintra.EQ65_FACTORS.value),
            unit="rad/s",
            recompute=lambda: sorted((float(p.real) for p in control.poles(
                control.feedback(ROBOT.transfer_function("published"), 1))), reverse=True),
            tolerance=Tolerance(abs=0.0005),
            verdict="reproduced",
            note="These are the printed factors: Eq. (65) factors the closed loop's denominator "
            "but labels it G(s).",
        ),
        Claim(
            id="twip.s51.rhp_poles",
            source="cintra2021",
            where="Section 5.1",
            quantity="open-loop poles in the right half-plane (Figs. 20-21: unstable)",
            published=1,
            unit="",
            recompute=lambda: int(sum(1 for p in control.poles(ROBOT.transfer_function("published")) if p.real > 0)),
            tolerance=Tolerance(abs=0),
            verdict="reproduced",
            note="One pole at +9.56 rad/s: the open-loop step response diverges, as Fig. 20 shows. "
            "Every corrected version also has exactly one.",
        ),
        Claim(
            id="twip.s52.no_proportional_gain",
            source="cintra2021",
            where="Section 5.2",
            quantity="no proportional gain (of either sign) stabilizes the loop",
            published=True,
            unit="",
            recompute=no_proportional_gain_stabilizes,
            verdict="reproduced",
            note="With a gain K the characteristic polynomial is (A - E) s^2 + K (C + D) R s - B: its "
            "constant term -B < 0 whatever K, so the roots' product is negative and one root is "
            "always positive. True of every version of the plant.",
        ),
        Claim(
            id="twip.eq59.input_frame",
            source="cintra2021",
            where="Eq. (59)",
            quantity="what the input wheel rate is measured against",
            published="the ground (x' = R theta_r')",
            unit="",
            recompute=lambda: "the chassis (a stepper turns its rotor relative to its stator)",
            verdict="differs",
            cause="model",
            note="The stepper's stator is bolted to the chassis, so Eq. (19) sets theta_r' - theta_p'; "
            "with that input G(s) = -(C + D) R s / ((A + E + (C + D) R) s^2 - B).",
        ),
        Claim(
            id="twip.s45.linear_range",
            source="cintra2021",
            where="Section 4.5",
            quantity="linear model valid for |theta_p| <= 10 deg (within 5 % over 0.3 s)",
            published=cintra.SECTION_4_5_LINEAR_RANGE.value,
            unit="deg",
            recompute=_largest_valid_tilt,
            compare=lambda published, recomputed: bool(recomputed >= published),  # type: ignore[operator]
            verdict="reproduced",
            note="Released at rest with the wheels' input held at zero, the linearized corrected model "
            "stays within 5 % of the nonlinear one for 0.3 s up to the recomputed tilt; 10 deg is "
            "safely inside (chapter 3 shows the study).",
        ),
    ]
    return out


@lru_cache(maxsize=1)
def _largest_valid_tilt() -> float:
    from coursekit.models.twip_nonlinear import linear_validity

    study = linear_validity(tilts_deg=np.arange(1.0, 30.01, 0.5), form="corrected",
                            input_reference="chassis",
                            params=TwoWheeledPendulumParams(chassis_inertia="uniform-rectangle"))
    return study.largest_valid_tilt_deg


def no_proportional_gain_stabilizes() -> bool:
    """Symbolic proof for all real K and every plant version, plus a numeric sweep."""
    K = sp.Symbol("K", real=True)
    s = twip.s
    for form in ("published", "corrected"):
        for ref in ("ground", "chassis"):
            G = twip.transfer_function(form=form, input_reference=ref)
            num, den = sp.fraction(sp.together(G))
            char = sp.Poly(sp.expand(den + K * num), s)
            coeffs = char.all_coeffs()
            constant = coeffs[-1]
            leading = coeffs[0]
            # constant term independent of K and of opposite sign to the leading one
            if constant.has(K):
                return False
            product = sp.simplify(constant / leading)
            v = twip.numeric_values(TwoWheeledPendulumParams())
            if not float(product.subs(v)) < 0:
                return False
    # numeric cross-check over both signs of K on the published plant
    G = ROBOT.transfer_function("published")
    for k in np.concatenate([-np.logspace(-3, 4, 200), np.logspace(-3, 4, 200)]):
        if max(p.real for p in control.poles(control.feedback(k * G, 1))) <= 0:
            return False
    return True


def claims() -> list[Claim]:
    out = [_eq_claim(n) for n in twip.CHAPTER4_NUMBERS]
    out += [
        _corrected_claim(16, "model", "With x' = R theta_m' / N_g, theta_m' = N_g x' / R."),
        _corrected_claim(17, "model", "With the correct gearbox relation the back-EMF term is "
                         "N_g^2 k_t k_b x' / (R_a R). The DC-motor model is not used downstream "
                         "(the robot uses steppers)."),
        _corrected_claim(44, "sign", "The centripetal term is +m_p l sin(theta_p) theta_p'^2; the "
                         "Lagrange derivation agrees with the course's."),
        _corrected_claim(60, "sign", "With Eq. (58)'s sign corrected, the denominator is "
                         "(A + E) s^2 - B."),
        _corrected_claim(61, "sign", "With Eq. (58)'s sign corrected, the denominator is "
                         "(A + E) s^2 - B."),
    ]
    out += _inertia_claims()
    out += _numeric_claims()
    return out

