"""Claims of the propeller pendulum's model: teles2019 Sections 3.1-3.2 (chapter 11).

The Section 3.1 parameter values (m, L, g, omega_n, zeta, J, c, K and the
coefficients of G(s)) are claimed in :mod:`coursekit.claimsets.parameters`
(``prop.s31.*`` and ``prop.eq9.*`` there); this module claims the equations of
Sections 3.1-3.2, checked exactly against the course's SymPy derivation
(:func:`coursekit.models.propeller.check_printed_equations`), and the roots of
G(s). Every number of Sections 3.3-4.5 (the controllers and their results) is
claimed in :mod:`coursekit.claimsets.propeller_tuning`, which shares this
module's helpers (:func:`claim`, :func:`printed_plant`, :func:`plant_abc`,
:func:`sorted_poles`).

The published numbers are read from :mod:`coursekit.sources.teles2019`.
Claims are cheap to build: every computation runs when a claim is evaluated.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import lru_cache
from typing import Any

import control
import numpy as np
import sympy as sp

from coursekit.claims import Claim, Tolerance
from coursekit.design.loops import second_order_coefficients
from coursekit.models import propeller as model
from coursekit.params import PropellerPendulumParams
from coursekit.plants import PROPELLER
from coursekit.sources import teles2019 as teles

SRC = "teles2019"


# --------------------------------------------------------------------------------------
# helpers (every computation runs only when a claim is evaluated)
# --------------------------------------------------------------------------------------
def printed_plant() -> control.TransferFunction:
    """G(s) as teles2019 prints it: ``PROPELLER.transfer_function("printed")`` (the plant caches it)."""
    return PROPELLER.transfer_function("printed")


def plant_abc() -> tuple[float, float, float]:
    """``(b0, a1, a0)`` of the printed plant ``b0 / (s^2 + a1 s + a0)``."""
    return second_order_coefficients(printed_plant())


def sorted_poles(p: np.ndarray) -> list[complex]:
    """Roots as complex numbers, by increasing real part, then upper half-plane first."""
    return [complex(x) for x in sorted(p, key=lambda z: (z.real, -z.imag))]


def claim(id: str, where: str, quantity: str, published: Any, unit: str, verdict: str, note: str,
          recompute: Callable[[], Any] | None = None, tolerance: Tolerance | None = None,
          cause: str | None = None, compare: Callable[[Any, Any], bool] | None = None) -> Claim:
    """A teles2019 claim (positional: id, where, quantity, published, unit, verdict, note)."""
    return Claim(id=id, source=SRC, where=where, quantity=quantity, published=published, unit=unit,
                 verdict=verdict, note=note, recompute=recompute, tolerance=tolerance, cause=cause,
                 compare=compare)


@lru_cache(maxsize=None)
def _checks() -> dict[str, Any]:
    return model.check_printed_equations()


def _static_gain() -> float:
    return PropellerPendulumParams().static_gain


def _check(key: str) -> Callable[[object, object], bool]:
    return lambda _p, _r: bool(_checks()[key].agrees)


def _derived_text(key: str) -> Callable[[], str]:
    return lambda: sp.sstr(_checks()[key].derived)


# --------------------------------------------------------------------------------------
# the claims
# --------------------------------------------------------------------------------------
def _model_claims() -> list[Claim]:
    """Sections 3.1-3.2: the equations, checked exactly against the SymPy derivation."""
    def eq(id_: str, where: str, quantity: str, printed: str, key: str, note: str,
           verdict: str = "reproduced", cause: str | None = None) -> Claim:
        return claim(id_, where, quantity, printed, "", verdict, note,
                      recompute=_derived_text(key), compare=_check(key), cause=cause)

    out = [
        claim("prop.eq1", "Eq. (1)", "Euler's law of rotation about the pivot", "M = J theta''", "",
               "reproduced", "A first principle: the left side of the course's equation of motion is J theta''.",
               recompute=lambda: "J*theta''",
               compare=lambda _p, _r: _checks()["Eq. (5)"].agrees),
        eq("prop.eq2", "Eq. (2)", "gravity torque, linearized", "T_g = m g L theta", "Eq. (2)",
           "The first-order Taylor term of m g L sin(theta) about theta = 0 (computed with sympy.series)."),
        eq("prop.eq2.taylor_step", "Eq. (2)", "the Taylor step printed before Eq. (2)",
           "T_g - T_0 = m g L d/dt sin(theta)|_0 (theta - 0)", "Eq. (2) step",
           "The derivative must be taken with respect to theta, d/dtheta sin(theta) = cos(theta); "
           "d/dt sin(theta) = cos(theta) theta' would put theta' theta in the torque. The next line, "
           "m g L theta cos 0, is what d/dtheta gives, so only the symbol is wrong.",
           verdict="differs", cause="typo"),
        claim("prop.eq3", "Eq. (3)", "propeller torque proportional to voltage", "T_v = K V", "",
               "reproduced", "A modelling assumption (thrust torque proportional to voltage); the course "
               "uses the same, so the check is that the equation of motion contains K V.",
               recompute=lambda: "K*V", compare=lambda _p, _r: _checks()["Eq. (5)"].agrees),
        eq("prop.eq3_1", "Eq. (3.1)", "torque constant from a static test", "K = m g L theta / V",
           "Eq. (3.1)",
           "The linear model at rest (theta' = theta'' = 0) gives K V = m g L theta. The nonlinear balance "
           "is K V = m g L sin(theta); at the 45 degree test angle the linear form overestimates K by "
           "pi/4 / sin(45 deg) - 1 = 11 %, a source of model error if K was measured there."),
        claim("prop.eq4", "Eq. (4)", "viscous friction torque", "tau = -c theta'", "", "reproduced",
               "A modelling assumption (linear viscous friction); the course uses the same.",
               recompute=lambda: "-c*theta'", compare=lambda _p, _r: _checks()["Eq. (5)"].agrees),
        eq("prop.eq5", "Eq. (5)", "linearized torque balance", "J theta'' + c theta' + m g L theta = T_v",
           "Eq. (5)", "Equivalent to the first-order Taylor expansion of J theta'' = K V - c theta' - "
           "m g L sin(theta) about the hanging position."),
        eq("prop.eq6", "Eq. (6)", "transfer function angle over torque", "1/(J s^2 + c s + m g L)",
           "Eq. (6)", "The Laplace transform of Eq. (5) with zero initial conditions."),
        eq("prop.eq7", "Eq. (7)", "transfer function angle over voltage",
           "(K/J)/(s^2 + (c/J) s + m g L/J)", "Eq. (7)", "Eq. (6) times K, made monic."),
        eq("prop.eq8", "Eq. (8)", "standard second-order form", "K_m omega_n^2/(s^2 + 2 zeta omega_n s + "
           "omega_n^2)", "Eq. (8)", "Matches Eq. (7) with omega_n^2 = m g L/J, 2 zeta omega_n = c/J and "
           "K_m = K/(m g L) (static gain, rad/V)."),
        eq("prop.eq8.j_formula", "Section 3.1", "inertia from the matching", "J = m g L/omega_n^2", "J",
           "Solved by SymPy from the coefficient match of Eqs. (7) and (8); the number is claim prop.s31.j."),
        eq("prop.eq8.c_formula", "Section 3.1", "friction from the matching", "c = 2 zeta omega_n J", "c",
           "Solved by SymPy from the coefficient match; the number is claim prop.s31.c."),
        claim("prop.gs.roots", "Section 3.1", "roots of the denominator of G(s)",
               list(teles.SECTION_3_1_PLANT_POLES.value), "1/s", "reproduced",
               "Roots of s^2 + 0.632 s + 9.998: -0.316 +/- j3.1461; the report truncates the imaginary part "
               "(rounding gives 3.15), hence a tolerance of 0.01.",
               recompute=lambda: sorted_poles(np.roots([1.0, plant_abc()[1], plant_abc()[2]])),
               tolerance=Tolerance(abs=0.01)),
        claim("prop.gs.stable", "Section 3.1", "the open loop is stable (both roots in the left half-plane)",
               True, "", "reproduced", "Both real parts are -0.316 < 0.",
               recompute=lambda: bool(np.all(np.roots([1.0, plant_abc()[1], plant_abc()[2]]).real < 0))),
        # Section 3.2
        eq("prop.s32.eq2_1", "Eq. (2.1)", "equation of motion divided by J",
           "theta'' + (c/J) theta' + (m g L/J) theta = K_m V/J", "Eq. (2.1)",
           "Right when the K_m of Section 3.2 is read as Eq. (3)'s torque constant K (see prop.s32.k_m)."),
        claim("prop.s32.k_m", "Section 3.2", "the constant written K_m in T_v(s) = K_m V(s)",
               teles.SECTION_3_1_TORQUE_CONSTANT.value, "N m/V",
               "differs", "Section 3.2 writes K_m for the torque per volt (Eq. (3)'s K = 0.00651 N m/V, which "
               "B = K_m/J = 1.3088 needs), but Eq. (8) defines K_m as the static gain K/(m g L) = 0.1307 rad/V. "
               "Read K for K_m throughout Section 3.2.",
               recompute=_static_gain,
               tolerance=Tolerance(rel=0.01), cause="typo"),
        claim("prop.s32.mixed_domain", "Eq. (2.1)", "the input term of a time-domain equation", "K_m V(s)/J", "",
               "differs", "Eq. (2.1) is an equation in time (theta'', theta'), so its input is V(t); V(s) "
               "belongs to the Laplace-transformed line that follows it.",
               recompute=lambda: "K V(t)/J", cause="typo"),
        claim("prop.s32.state_text", "Section 3.2", "the second state variable named in the text",
               "resultant torque T = T_v - C - T", "", "differs",
               "The text names the resultant torque as a state, but the matrices use x = [theta, theta'], and "
               "they are right. The resultant torque J theta'' is not a state: it depends on the input V "
               "directly.", recompute=lambda: "theta'", cause="typo"),
        claim("prop.s32.x2_dot", "Section 3.2", "definition of the second state's derivative", "x_2 = theta''",
               "", "differs", "With x_2 = theta', it is the derivative x_2' that equals theta''; the next lines "
               "use x_2' correctly.", recompute=lambda: "x_2' = theta''", cause="typo"),
        eq("prop.s32.a", "Section 3.2", "state matrix A, x = [theta, theta']", "[[0, 1], [-m g L/J, -c/J]]", "A",
           "The Jacobian of (theta', theta'') with respect to (theta, theta') at rest."),
        eq("prop.s32.b", "Section 3.2", "input matrix B", "[[0], [K_m/J]]", "B",
           "The Jacobian with respect to V, with K_m read as K (prop.s32.k_m)."),
        eq("prop.s32.c", "Section 3.2", "output matrix C", "[1, 0]", "C", "The output is the angle."),
        eq("prop.s32.d", "Section 3.2", "feedthrough D", "0", "D", "No direct feedthrough."),
        claim("prop.s32.tf", "Section 3.2", "transfer function of the state-space model",
               "(K_m/J)/(s^2 + (c/J) s + m g L/J)", "", "reproduced",
               "C (sI - A)^-1 B + D of the derived matrices equals Eq. (7).",
               recompute=lambda: sp.sstr(model.state_space_transfer_function()),
               compare=lambda _p, _r: bool(sp.simplify(
                   model.state_space_transfer_function() - _checks()["Eq. (7)"].derived) == 0)),
    ]
    return out


def claims() -> list[Claim]:
    """The claims of teles2019 Sections 3.1-3.2 not already in :mod:`coursekit.claimsets.parameters`."""
    return _model_claims()
