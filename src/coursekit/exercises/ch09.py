"""Chapter 9's checked coding exercises (see :mod:`coursekit.exercises`).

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


def tip_mass_natural_frequency() -> float:
    """``omega_n`` (rad/s) of Eq. (7) when ``J = m L^2`` (all of the stated mass at the tip)."""
    _, den = sp.fraction(sp.cancel(pm.transfer_function()))
    a = sp.Poly(den, pm.s).all_coeffs()
    omega_sq = (a[2] / a[0]).subs(pm.J, pm.m * pm.L**2)
    return float(sp.sqrt(omega_sq).subs(pm.numeric_values()))


def trim_voltage_at_set_point() -> float:
    """The constant voltage (V) that holds the *nonlinear* arm at the report's set point."""
    return float(pm.equilibrium_voltage(sp.rad(REPORT_REFERENCE_DEG)).subs(pm.numeric_values()))


#: Chapter 9's exercises, in the order the chapter asks them.
EXERCISES: list[Exercise] = [
    Exercise(
        id="ch9.ex1",
        question="Double the viscous friction c of the identified plant (keep J, m g L and K): what is the "
                 "open-loop step overshoot, in percent?",
        answer=doubled_friction_overshoot,
        hint="Substitute 2c into the denominator J s^2 + c s + m g L of your transfer function; then "
             "zeta = c / (2 sqrt(J m g L)) and the overshoot is 100 exp(-pi zeta / sqrt(1 - zeta^2)).",
        kind="change-parameter", rel_tol=5e-3, unit=" %"),
    Exercise(
        id="ch9.ex2",
        question="Redo the coefficient match with all of the stated mass at the tip, J = m L^2: what natural "
                 "frequency does the transfer function then have?",
        answer=tip_mass_natural_frequency,
        hint="omega_n^2 is the constant term of the monic denominator, m g L / J; put J = m L^2 and the "
             "report's m, g, L (it is the plausibility bound sqrt(g/L)).",
        kind="derive", rel_tol=1e-3, unit=" rad/s"),
    Exercise(
        id="ch9.ex3",
        question="Which constant voltage holds the nonlinear arm at the report's 45 degree set point?",
        answer=trim_voltage_at_set_point,
        hint="Set theta'' = theta' = 0 in the nonlinear balance (keep sin(theta)) and solve for V; "
             "the linear model's voltage, m g L theta / K, is larger.",
        kind="compute", rel_tol=1e-3, unit=" V"),
]
