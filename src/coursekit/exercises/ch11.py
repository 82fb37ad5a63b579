"""Chapter 11's checked coding exercises (see :mod:`coursekit.exercises`).

Each answer is computed from the chapter's model, :mod:`coursekit.models.propeller`, with the
report's parameters (:class:`coursekit.params.PropellerPendulumParams`).
"""

from __future__ import annotations

import math

import sympy as sp

from coursekit.design.specs import overshoot_from_damping
from coursekit.exercises import Exercise
from coursekit.models import propeller as pm
from coursekit.params import PropellerPendulumParams
from coursekit.studies.propeller_tuning import REPORT_REFERENCE_DEG

#: How many times the friction is multiplied in the change-the-damping exercise.
FRICTION_FACTOR = 2.0


def doubled_friction_overshoot() -> float:
    """Open-loop step overshoot (%) of the identified plant with ``c`` doubled (J, m g L, K kept)."""
    p = PropellerPendulumParams()
    denominator = sp.Poly(sp.denom(pm.transfer_function()), pm.s).all_coeffs()   # [J, c, m g L]
    values = {**pm.numeric_values(p), pm.c: FRICTION_FACTOR * p.c}
    J, c, k = (float(a.subs(values)) for a in denominator)
    return overshoot_from_damping(c / (2.0 * math.sqrt(J * k)))


def _denominator(tip_mass: bool) -> tuple[float, float, float]:
    """``(J, c, m g L)`` of Eq. (7)'s denominator, with ``J = m L^2`` when ``tip_mass``."""
    _, den = sp.fraction(sp.cancel(pm.transfer_function()))
    a = sp.Poly(den, pm.s).all_coeffs()
    if tip_mass:
        a = [coef.subs(pm.J, pm.m * pm.L**2) for coef in a]
    values = pm.numeric_values()
    return tuple(float(coef.subs(values)) for coef in a)  # type: ignore[return-value]


def tip_mass_damping_ratio() -> float:
    """``zeta`` of Eq. (7) when ``J = m L^2`` (all of the stated mass at the tip), the identified ``c`` kept."""
    J, c, k = _denominator(tip_mass=True)
    return c / (2.0 * math.sqrt(J * k))


def _tip_mass_mistakes() -> dict[str, float]:
    p = PropellerPendulumParams()
    J, c, k = _denominator(tip_mass=True)
    return {
        "the report's zeta, J not changed": p.zeta,
        "the tip-mass natural frequency sqrt(g / L) instead of zeta": math.sqrt(k / J),
        "c / (2 J omega_n) with the identified omega_n kept": c / (2.0 * J * p.omega_n),
    }


def _friction_mistakes() -> dict[str, float]:
    p = PropellerPendulumParams()
    return {
        "the identified plant, c not doubled": overshoot_from_damping(p.zeta),
        "a fraction, not a percentage": doubled_friction_overshoot() / 100.0,
        "c halved instead of doubled": overshoot_from_damping(p.zeta / FRICTION_FACTOR),
    }


def _trim_mistakes() -> dict[str, float]:
    values = pm.numeric_values()
    mgl_over_k = float((pm.m * pm.g * pm.L / pm.K).subs(values))
    return {
        "the linear model's voltage, m g L theta / K": mgl_over_k * math.radians(REPORT_REFERENCE_DEG),
        "sin of 45 read in radians": mgl_over_k * math.sin(REPORT_REFERENCE_DEG),
        "the full-scale m g L / K, as if sin were 1": mgl_over_k,
    }


def trim_voltage_at_set_point() -> float:
    """The constant voltage (V) that holds the *nonlinear* arm at the report's set point."""
    return float(pm.equilibrium_voltage(sp.rad(REPORT_REFERENCE_DEG)).subs(pm.numeric_values()))


#: Chapter 11's exercises, in the order the chapter asks them.
EXERCISES: list[Exercise] = [
    Exercise(
        id="ch11.ex1",
        question="Double the viscous friction c of the identified plant (keep J, m g L and K): what is the "
                 "open-loop step overshoot, in percent?",
        answer=doubled_friction_overshoot,
        hint="Substitute 2c into the denominator J s^2 + c s + m g L of your transfer function; then "
             "zeta = c / (2 sqrt(J m g L)) and the overshoot is 100 exp(-pi zeta / sqrt(1 - zeta^2)).",
        kind="change-parameter", rel_tol=5e-3, unit=" %", mistakes=_friction_mistakes),
    Exercise(
        id="ch11.ex2",
        question="Redo the coefficient match with all of the stated mass at the tip, J = m L^2, and keep the "
                 "identified friction c: what damping ratio zeta does the transfer function then have?",
        answer=tip_mass_damping_ratio,
        hint="Match J s^2 + c s + m g L to J (s^2 + 2 zeta omega_n s + omega_n^2): zeta = c / (2 sqrt(J m g L)); "
             "put J = m L^2 with the report's m, L and the identified c. Both J and omega_n change.",
        kind="derive", rel_tol=1e-3, mistakes=_tip_mass_mistakes),
    Exercise(
        id="ch11.ex3",
        question="Which constant voltage holds the nonlinear arm at the report's 45 degree set point?",
        answer=trim_voltage_at_set_point,
        hint="Set theta'' = theta' = 0 in the nonlinear balance (keep sin(theta)) and solve for V; "
             "the linear model's voltage, m g L theta / K, is larger.",
        kind="compute", rel_tol=1e-3, unit=" V", mistakes=_trim_mistakes),
]
