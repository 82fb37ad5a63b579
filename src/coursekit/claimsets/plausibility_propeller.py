"""Plausibility of the propeller pendulum's identified model: teles2019 Section 3.1 (chapter 11).

Before chapter 11 builds on the identified model, it checks the model against physics a
student already knows. Four checks, each a claim:

* **signs** (:func:`all_positive`): an inertia, a friction coefficient, a torque constant and
  the coefficients of ``G(s)`` are positive, and a pendulum that rings has ``0 < zeta < 1``;
* **natural frequency from the geometry** (:func:`frequency_range`): for an arm of length ``L``
  hanging from a pivot at one end, with its mass anywhere along the arm,
  ``omega_n^2 = g (int r dm) / (int r^2 dm)``; because ``r^2 <= r L`` on the arm,
  ``omega_n >= sqrt(g / L)`` whatever the mass distribution (all of it at the tip is the
  slowest). A uniform rod plus a motor at the tip, the report's description of the arm,
  lies between ``sqrt(g/L)`` (all motor) and ``sqrt(3 g / (2 L))`` (all rod);
* **inertia from the masses and lengths** (:func:`inertia_range`): with the mass ``m`` along
  the arm, ``J = int r^2 dm <= m L^2``; rod plus tip motor gives ``m L^2 / 3 <= J <= m L^2``;
* **damping supported by the reported response** (:func:`coursekit.design.specs.damping_ratio`): the
  open-loop overshoot that the report's Section 4.2 reads off its Figure 11 gives the damping
  ratio of the step it shows, ``zeta = -ln(OS) / sqrt(pi^2 + ln^2(OS))``.

A check that fails is a claim that ``differs`` with cause ``inconsistent-data`` and a note
saying what it means for the design. :func:`claims` takes an optional parameter set so that
a test can run the same checks on a deliberately bad one.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from coursekit.claims import Claim, Tolerance
from coursekit.design.loops import second_order_coefficients
from coursekit.design.specs import damping_ratio
from coursekit.params import PropellerPendulumParams
from coursekit.plants import PROPELLER
from coursekit.sources import teles2019 as teles
from coursekit.validators import positive as validate_positive

__all__ = [
    "DAMPING_TOLERANCE",
    "all_positive",
    "claims",
    "frequency_range",
    "in_range",
    "inertia_range",
    "model_signs",
]

SRC = "teles2019"

#: How far (relative) the damping ratio read from a reported overshoot may be from the
#: identified one and still "support" it: an overshoot read off a plot, and a model that the
#: report writes with slightly different damping coefficients in different places.
DAMPING_TOLERANCE = 0.05

#: A uniform rod's ``int r dm / int r^2 dm`` is ``(L/2) / (L^2/3)``, i.e. this many times ``1/L``.
_ROD_FACTOR = 3.0 / 2.0


def frequency_range(L: float, g: float) -> tuple[float, float]:
    """``(sqrt(g/L), sqrt(3 g/(2 L)))`` rad/s: the natural frequencies of an arm of length ``L``.

    The first is the slowest any mass distribution along the arm can give (all of the mass at
    the tip); the second that of a uniform rod, the fastest mix of a rod and a tip motor.
    """
    length = validate_positive("L", L)
    grav = validate_positive("g", g)
    return math.sqrt(grav / length), math.sqrt(_ROD_FACTOR * grav / length)


def inertia_range(m: float, L: float) -> tuple[float, float]:
    """``(m L^2 / 3, m L^2)`` kg m^2: the inertia about the pivot of a mass ``m`` along an arm of length ``L``.

    ``m L^2`` is the largest any distribution along the arm allows (all of it at the tip);
    ``m L^2 / 3`` is a uniform rod, the smallest mix of a rod and a tip motor.
    """
    mass = validate_positive("m", m)
    length = validate_positive("L", L)
    return mass * length**2 / 3.0, mass * length**2


def in_range(value: float, bounds: tuple[float, float], rel: float = 0.0) -> bool:
    """``lo (1 - rel) <= value <= hi (1 + rel)``."""
    lo, hi = bounds
    return lo * (1.0 - rel) <= float(value) <= hi * (1.0 + rel)


def all_positive(values: Mapping[str, float]) -> bool:
    """Every value is a finite number > 0, except ``zeta`` (if present), which must lie in (0, 1)."""
    for name, v in values.items():
        x = float(v)
        if not math.isfinite(x) or x <= 0.0:
            return False
        if name == "zeta" and x >= 1.0:
            return False
    return True


def model_signs(params: PropellerPendulumParams | None = None, *, printed: bool = True) -> dict[str, float]:
    """``J, c, K, zeta`` and the coefficients ``b0, a1, a0`` of G(s) (printed, or from ``params``)."""
    p = params or PropellerPendulumParams()
    if printed and params is None:
        b0, a1, a0 = second_order_coefficients(PROPELLER.transfer_function("printed"))
    else:
        b0, a1, a0 = p.numerator, p.denominator[1], p.denominator[2]
    return {"J": p.J, "c": p.c, "K": p.K, "zeta": p.zeta, "b0": b0, "a1": a1, "a0": a0}


def _claim(id: str, quantity: str, published: object, unit: str, verdict: str, note: str, recompute,
           compare=None, tolerance: Tolerance | None = None, cause: str | None = None,
           where: str = "Section 3.1") -> Claim:
    return Claim(id=id, source=SRC, where=where, quantity=quantity, published=published, unit=unit,
                 verdict=verdict, note=note, recompute=recompute, tolerance=tolerance, cause=cause,
                 compare=compare)


def claims(params: PropellerPendulumParams | None = None) -> list[Claim]:
    """The four plausibility checks on the report's model (or on ``params``, for tests).

    With ``params`` the published values are those of ``params`` and the asserted verdicts
    stay the report's, so a different parameter set shows up as a disagreement.
    """
    p = params or PropellerPendulumParams()
    j_pub = teles.SECTION_3_1_INERTIA.value if params is None else p.J
    os_pub = teles.SECTION_4_2_OPEN_LOOP_OVERSHOOT.value
    w_lo, w_hi = frequency_range(p.L, p.g)
    j_hi = inertia_range(p.m, p.L)[1]
    zeta_os = damping_ratio(os_pub)
    return [
        _claim("prop.plaus.signs", "J, c, K and the coefficients of G(s) are positive, and 0 < zeta < 1",
               True, "", "reproduced",
               "An inertia, a friction and a torque constant are positive, and so are the coefficients of a "
               "stable second-order plant; zeta below 1 is a pendulum that rings. All hold.",
               recompute=lambda: all_positive(model_signs(params))),
        _claim("prop.plaus.natural_frequency",
               "identified omega_n within the natural frequencies an arm of length L allows",
               p.omega_n, "rad/s", "differs",
               f"An arm of length L with its mass along it swings at least as fast as sqrt(g/L) = {w_lo:.2f} rad/s "
               f"(rod plus tip motor: up to {w_hi:.2f} rad/s), but the identified omega_n = {p.omega_n:.2f} rad/s is slower: "
               "it cannot be this arm's, and indeed it was identified on the pendulum of the article the "
               "report cites as [1]. G(s) depends on omega_n, zeta and the static gain only, so every "
               "design on it is a design for that other pendulum; on an arm of these m and L the "
               "lightly damped poles sit about twice as far out and a controller tuned for "
               f"{p.omega_n:.2f} rad/s "
               "must be checked again.",
               recompute=lambda: frequency_range(p.L, p.g),
               compare=lambda pub, rng: in_range(pub, rng), cause="inconsistent-data"),
        _claim("prop.plaus.inertia",
               "J = m g L / omega_n^2 within the inertia a mass m along an arm of length L allows",
               j_pub, "kg m^2", "differs",
               f"A mass m = {1e3 * p.m:.0f} g spread along {p.L:g} m has at most J = m L^2 = {j_hi:.5f} kg m^2 "
               f"about the pivot; the report's {j_pub:g} is {j_pub / j_hi:.1f} times that (the same "
               "contradiction as the natural frequency, "
               "since J = m g L / omega_n^2). The m g L factor cancels in G(s), so the printed plant and its "
               "designs do not change; but J and c are not this arm's inertia and friction, and any step "
               "that needs them in physical units (a torque budget, a feedforward in N m) inherits a "
               f"factor of {j_pub / j_hi:.1f}.",
               recompute=lambda: inertia_range(p.m, p.L),
               compare=lambda pub, rng: in_range(pub, rng), cause="inconsistent-data"),
        _claim("prop.plaus.damping",
               "identified zeta supported by the open-loop overshoot of Section 4.2 (Figure 11)",
               p.zeta, "", "reproduced",
               f"Figure 11's {os_pub:g} % overshoot is the step of a plant with zeta = {zeta_os:.3f}, "
               f"{100 * (1 - zeta_os / p.zeta):.0f} % below the identified {p.zeta:g} (the gap is the printed c, "
               "see the damping table): the reported "
               "response supports a lightly damped plant with this damping ratio.",
               recompute=lambda: damping_ratio(os_pub),
               tolerance=Tolerance(rel=DAMPING_TOLERANCE)),
    ]
