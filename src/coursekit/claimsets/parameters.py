"""Claims about the two plants' identified parameters (chapter 1).

cintra2021 Table 3 and Eqs. (62)-(63); teles2019 Section 3.1 and its Eq. (9).

Tolerances say how closely a printed number can be expected to match: a value
printed to ``n`` significant figures is allowed the half unit of its last digit
(``PRINTED``), or a little more where the source visibly truncates instead of
rounding (the note says so). The published numbers are read from
:mod:`coursekit.sources` (directly, or through the defaults of :mod:`coursekit.params`).
"""

from __future__ import annotations

from coursekit.claims import Claim, Tolerance
from coursekit.params import STANDARD_GRAVITY, PropellerPendulumParams, TwoWheeledPendulumParams
from coursekit.sources import cintra2021 as cintra
from coursekit.sources import teles2019 as teles

# field name -> (claim id suffix, quantity, unit)
_MEASURED_TWIP = {
    "m_p": ("m_p", "chassis mass, weighed without wheels and rotors (Section 4.8.1)", "kg"),
    "R": ("r_wheel", "wheel radius", "m"),
    "m_r": ("m_r", "mass of one wheel plus its motor's rotor (Section 4.8.2)", "kg"),
    "H": ("h_height", "chassis height", "m"),
    "L": ("l_width", "chassis width", "m"),
    "l": ("l_com", "axle-to-centre-of-mass distance, found by balancing on a string (Section 4.8.3)", "m"),
}


def _twip(**kw: object) -> TwoWheeledPendulumParams:
    return TwoWheeledPendulumParams(**kw)  # type: ignore[arg-type]


def _cintra_claims() -> list[Claim]:
    p = _twip()
    out = [
        Claim(
            id="twip.table3.g",
            source="cintra2021",
            where="Table 3",
            quantity="acceleration of gravity",
            published=cintra.TABLE3_GRAVITY.value,
            unit="m/s^2",
            recompute=lambda: STANDARD_GRAVITY,
            tolerance=Tolerance(abs=0.0005),
            verdict="reproduced",
            note="Standard gravity is 9.80665 m/s^2; 9.807 is it rounded to four figures.",
        )
    ]
    for name, (suffix, quantity, unit) in _MEASURED_TWIP.items():
        out.append(
            Claim(
                id=f"twip.table3.{suffix}",
                source="cintra2021",
                where="Table 3",
                quantity=quantity,
                published=getattr(p, name),
                unit=unit,
                verdict="not-checkable",
                note="A measurement of the prototype; the thesis gives no data to recompute it.",
            )
        )
    out += [
        Claim(
            id="twip.table3.j_p",
            source="cintra2021",
            where="Table 3",
            quantity="chassis moment of inertia, from Eq. (62) as printed",
            published=cintra.TABLE3_CHASSIS_INERTIA.value,
            unit="kg m^2",
            recompute=lambda: _twip(chassis_inertia="eq62-as-printed").J_p,
            tolerance=Tolerance(abs=0.00005),
            verdict="reproduced",
            note="m_p (L + H)^2 / 12 = 0.003912 kg m^2 with Table 3's m_p, L, H: the table "
            "value is Eq. (62) evaluated correctly (arithmetic check only).",
        ),
        Claim(
            id="twip.eq62.uniform_rectangle",
            source="cintra2021",
            where="Eq. (62)",
            quantity="chassis inertia of a uniform rectangle L x H about its centroid",
            published=cintra.TABLE3_CHASSIS_INERTIA.value,
            unit="kg m^2",
            recompute=lambda: _twip(chassis_inertia="uniform-rectangle").J_p,
            tolerance=Tolerance(abs=0.00005),
            verdict="differs",
            cause="model",
            note="A uniform rectangle has J = m (L^2 + H^2) / 12 = 0.002212 kg m^2; Eq. (62) "
            "squares the sum, adding 2LH, which makes J_p 77 % too large.",
        ),
        Claim(
            id="twip.table3.j_r",
            source="cintra2021",
            where="Table 3",
            quantity="wheel moment of inertia, from Eq. (63)",
            published=cintra.TABLE3_WHEEL_INERTIA.value,
            unit="kg m^2",
            recompute=lambda: _twip().J_r,
            tolerance=Tolerance(abs=0.00000005),
            verdict="reproduced",
            note="m_r R^2 / 2 = 9.28e-5 kg m^2 exactly. Eq. (63) treats wheel and rotor as one "
            "uniform disc of radius R; the model chapter examines that assumption.",
        ),
    ]
    return out


def _prop(**kw: object) -> PropellerPendulumParams:
    return PropellerPendulumParams(**kw)  # type: ignore[arg-type]


def _teles_claims() -> list[Claim]:
    p = _prop()
    given = {
        "m": ("mass of arm plus motor", "kg", "A measurement; the report gives no data to recompute it."),
        "l_arm": ("arm length", "m", "A measurement; the report gives no data to recompute it."),
        "omega_n": ("natural frequency, identified experimentally", "rad/s",
                    "Identified in the article the report cites as [1]; the data are not in the report."),
        "zeta": ("damping ratio, identified experimentally", "",
                 "Identified in the article the report cites as [1]; the data are not in the report."),
    }
    values = {"m": p.m, "l_arm": p.L, "omega_n": p.omega_n, "zeta": p.zeta}
    out = [
        Claim(
            id=f"prop.s31.{key}",
            source="teles2019",
            where="Section 3.1",
            quantity=quantity,
            published=values[key],
            unit=unit,
            verdict="not-checkable",
            note=note,
        )
        for key, (quantity, unit, note) in given.items()
    ]
    out += [
        Claim(
            id="prop.s31.g",
            source="teles2019",
            where="Section 3.1",
            quantity="acceleration of gravity",
            published=teles.SECTION_3_1_GRAVITY.value,
            unit="m/s^2",
            recompute=lambda: STANDARD_GRAVITY,
            tolerance=Tolerance(abs=0.005),
            verdict="reproduced",
            note="Standard gravity 9.80665 m/s^2 rounded to three figures.",
        ),
        Claim(
            id="prop.eq9.damping_coefficient",
            source="teles2019",
            where="Eq. (9)",
            quantity="s coefficient of P(s), 2 zeta omega_n",
            published=teles.EQ9_POLYNOMIAL.value[0],
            unit="1/s",
            recompute=lambda: 2 * _prop().zeta * _prop().omega_n,
            tolerance=Tolerance(abs=0.0005),
            verdict="reproduced",
            note="2 x 0.1137 x 3.1621 = 0.71906.",
        ),
        Claim(
            id="prop.eq9.stiffness_coefficient",
            source="teles2019",
            where="Eq. (9)",
            quantity="constant term of P(s), omega_n^2",
            published=teles.EQ9_POLYNOMIAL.value[1],
            unit="1/s^2",
            recompute=lambda: _prop().omega_n ** 2,
            tolerance=Tolerance(rel=0.001),
            verdict="reproduced",
            note="3.1621^2 = 9.99888; the report truncates (rounding gives 9.999). The 0.009 % "
            "gap is immaterial.",
        ),
        Claim(
            id="prop.s31.j",
            source="teles2019",
            where="Section 3.1",
            quantity="moment of inertia J = m g L / omega_n^2",
            published=teles.SECTION_3_1_INERTIA.value,
            unit="kg m^2",
            recompute=lambda: _prop().J,
            tolerance=Tolerance(abs=0.000005),
            verdict="reproduced",
            note="0.018 x 9.81 x 0.282 / 3.1621^2 = 0.0049801 kg m^2.",
        ),
        Claim(
            id="prop.s31.c",
            source="teles2019",
            where="Section 3.1",
            quantity="viscous friction c = 2 zeta omega_n J",
            published=teles.SECTION_3_1_FRICTION.value,
            unit="N m s/rad",
            recompute=lambda: _prop().c,
            tolerance=Tolerance(abs=0.000005),
            verdict="differs",
            cause="arithmetic",
            note="2 x 0.1137 x 3.1621 x 0.0049801 = 0.003581, 2.6 % above the printed 0.00349; "
            "the printed c gives c/J = 0.701, matching neither Eq. (9) (0.719) nor G(s) (0.632).",
        ),
        Claim(
            id="prop.s31.g_s_damping",
            source="teles2019",
            where="Section 3.1",
            quantity="s coefficient of the denominator of G(s), c/J",
            published=teles.SECTION_3_1_PLANT.value[1],
            unit="1/s",
            recompute=lambda: _prop().denominator[1],
            tolerance=Tolerance(abs=0.0005),
            verdict="differs",
            cause="inconsistent-data",
            note="c/J = 2 zeta omega_n = 0.719 (the report's own Eq. (9)); 0.632 = 2 x 0.1 x "
            "omega_n, as if zeta = 0.1 had been used. Later chapters use G(s) as printed.",
        ),
        Claim(
            id="prop.s31.g_s_stiffness",
            source="teles2019",
            where="Section 3.1",
            quantity="constant term of the denominator of G(s), m g L / J",
            published=teles.SECTION_3_1_PLANT.value[2],
            unit="1/s^2",
            recompute=lambda: _prop().denominator[2],
            tolerance=Tolerance(rel=0.001),
            verdict="reproduced",
            note="m g L / J = omega_n^2 by the definition of J; same truncation as Eq. (9).",
        ),
        Claim(
            id="prop.s31.k",
            source="teles2019",
            where="Section 3.1, Eq. (3.1)",
            quantity="torque per volt K = m g L theta / V",
            published=teles.SECTION_3_1_TORQUE_CONSTANT.value,
            unit="N m/V",
            verdict="not-checkable",
            note="Eq. (3.1) needs a static angle-per-volt reading theta/V that the report does not "
            "print; K implies theta/V = K/(m g L) = 0.1307 rad/V.",
        ),
        Claim(
            id="prop.s31.g_s_gain",
            source="teles2019",
            where="Section 3.1",
            quantity="numerator of G(s), K/J",
            published=teles.SECTION_3_1_PLANT.value[0],
            unit="rad/(V s^2)",
            recompute=lambda: _prop().numerator,
            tolerance=Tolerance(rel=0.002),
            verdict="reproduced",
            note="0.00651 / 0.0049801 = 1.3072, 0.12 % below 1.3088: within what rounding K and J "
            "to three figures allows (K/J could be 1.305 to 1.310).",
        ),
    ]
    return out


def claims() -> list[Claim]:
    """Every parameter claim of both sources, cintra2021 first."""
    return _cintra_claims() + _teles_claims()
