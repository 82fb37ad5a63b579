"""Plausibility checks of the robot's parameters (chapter 2, before the model uses them).

Before a chapter builds on cintra2021's Table 3 and on its Eq. (64), it checks them
against physics a student should know: masses and inertias are positive; no body of
mass ``m`` that fits in an ``L x H`` rectangle can have more inertia about its centre
than ``m (L^2 + H^2) / 4`` (all the mass in the corners); the inertia about the axle is
at least the point-mass value ``m_p l^2``; a wheel of radius ``R`` has at most the
inertia of a thin ring, ``m_r R^2``, and Table 3's value should be the disc's
``m_r R^2 / 2`` that Eq. (63) says it is; the centre of mass lies within the chassis's
height; and the open-loop unstable pole cannot exceed what the geometry allows.

Each check is a :class:`~coursekit.claims.Claim` whose ``published`` value is the
source's number and whose ``recompute`` gives the bound (or the value) physics
allows; its ``compare`` function is the inequality. A check that fails is a
``differs`` claim with cause ``inconsistent-data`` and a note on what it means for
the design.

The bounds are plain functions of the numbers (:func:`chassis_inertia_bound`, ...)
and :func:`claims` takes the numbers as a mapping, so a test can feed it a
deliberately bad value (a negative mass, an inertia too large) and see the check fail;
:class:`coursekit.params.TwoWheeledPendulumParams` itself refuses non-positive values.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from functools import lru_cache

import sympy as sp

from coursekit.claims import Claim, Tolerance
from coursekit.sources import cintra2021 as cintra

__all__ = [
    "axle_inertia_bound",
    "chassis_inertia_bound",
    "claims",
    "fixed_axle_pole",
    "pendulum_pole_bound",
    "published_pole",
    "table3",
    "wheel_disc_inertia",
    "wheel_ring_bound",
]

#: Claim-id prefix of this module.
PREFIX = "twip.plaus"


def table3() -> dict[str, float]:
    """Table 3's numbers as printed, by the course's names (``J_p``, ``J_r`` the table's)."""
    return {
        "g": cintra.TABLE3_GRAVITY.value,
        "m_p": cintra.TABLE3_CHASSIS_MASS.value,
        "J_p": cintra.TABLE3_CHASSIS_INERTIA.value,
        "R": cintra.TABLE3_WHEEL_RADIUS.value,
        "J_r": cintra.TABLE3_WHEEL_INERTIA.value,
        "m_r": cintra.TABLE3_WHEEL_MASS.value,
        "H": cintra.TABLE3_CHASSIS_HEIGHT.value,
        "L": cintra.TABLE3_CHASSIS_WIDTH.value,
        "l": cintra.TABLE3_AXLE_TO_COM.value,
    }


def chassis_inertia_bound(m_p: float, L: float, H: float) -> float:  # noqa: N803 - the source's symbols
    """The most inertia about its centre a body of mass ``m_p`` inside an ``L x H`` box can
    have: all the mass in the four corners, ``m_p ((L/2)^2 + (H/2)^2)``."""
    return m_p * (L**2 + H**2) / 4


def axle_inertia_bound(m_p: float, l: float) -> float:  # noqa: E741
    """The least inertia about the axle of a mass ``m_p`` whose centre is ``l`` away: ``m_p l^2``."""
    return m_p * l**2


def wheel_disc_inertia(m_r: float, R: float) -> float:  # noqa: N803
    """A uniform disc's inertia about its axis, ``m_r R^2 / 2`` (Eq. (63))."""
    return m_r * R**2 / 2


def wheel_ring_bound(m_r: float, R: float) -> float:  # noqa: N803
    """The most inertia a wheel of mass ``m_r`` within radius ``R`` can have: a thin ring."""
    return m_r * R**2


def pendulum_pole_bound(g: float, l: float) -> float:  # noqa: E741
    """``sqrt(g / l)``: how fast a point mass on a massless rod of length ``l`` falls; a body
    with inertia of its own falls more slowly."""
    return math.sqrt(g / l)


def fixed_axle_pole(numbers: Mapping[str, float]) -> float:
    """The falling rate of the chassis on an axle held still, ``sqrt(m_p g l / (J_p + m_p l^2))``.

    With the wheel-rate input at zero, the linear model keeps the axle still; the motor's
    reaction on the chassis can only slow the fall (it adds ``m_p l R`` to the inertia),
    so no correct plant with a wheel-rate input has a faster unstable pole than this.
    """
    n = numbers
    return math.sqrt(n["m_p"] * n["g"] * n["l"] / (n["J_p"] + n["m_p"] * n["l"] ** 2))


@lru_cache(maxsize=1)
def _free_wheel_stiffness() -> tuple[sp.Expr, dict[str, sp.Symbol]]:
    """``d theta''/d theta`` at upright, at rest, with the motors' torque at zero: the corrected
    Eqs. (43)-(44) with the torque as input (:func:`coursekit.models.twip.nonlinear_accelerations`)."""
    from coursekit.models import twip

    acc = twip.nonlinear_accelerations("corrected", "torque")["theta_pp"]
    names = {sym.name: sym for sym in acc.free_symbols}
    at_rest = {names["T"]: 0, names["theta"]: 0, names["omega"]: 0}
    return sp.simplify(sp.diff(acc, names["theta"]).subs(at_rest)), names


def free_wheel_pole(numbers: Mapping[str, float]) -> float:
    """The falling rate with the motors' torque at zero (wheels free to roll): the base moves away
    as the chassis falls, so the chassis falls faster than on a still axle. This is the bound of a
    model whose input is the motors' torque; a model whose input imposes the wheels' rotation (the
    wheel rate, as Eq. (64)'s) has the still axle's instead (:func:`fixed_axle_pole`)."""
    k, names = _free_wheel_stiffness()
    value = float(k.subs({sym: numbers[name] for name, sym in names.items() if name in numbers}))
    return math.sqrt(value) if value > 0 else 0.0


def published_pole() -> float:
    """The unstable pole of Eq. (64) as printed, ``sqrt(91.4209)`` rad/s."""
    return math.sqrt(-cintra.EQ64_PLANT.value[1])


def _at_most(published: float, bound: float) -> bool:
    return published <= bound


def _at_least(published: float, bound: float) -> bool:
    return published >= bound


def _between_zero_and(published: float, bound: float) -> bool:
    return 0 < published <= bound


def _ratio(a: float, b: float) -> float:
    """``a / b`` for a note, ``nan`` when ``b`` is 0 (a deliberately bad parameter set)."""
    return a / b if b else math.nan


def _signs(*values: float) -> tuple[str, ...]:
    """Each value's sign in words: what a plausibility check of a mass or an inertia reports."""
    def word(v: float) -> str:
        if not (isinstance(v, (int, float)) and math.isfinite(v)):
            return "not a finite number"
        return "positive" if v > 0 else ("zero" if v == 0 else "negative")
    return tuple(word(v) for v in values)


def _all_said_positive(_published: object, recomputed: tuple[str, ...]) -> bool:
    return all(word == "positive" for word in recomputed)


def claims(numbers: Mapping[str, float] | None = None) -> list[Claim]:
    """The plausibility checks of Table 3 and Eq. (64) (``numbers`` replaces Table 3's)."""
    n = dict(table3() if numbers is None else numbers)
    src, tab = "cintra2021", "Table 3"
    box = _ratio(chassis_inertia_bound(n["m_p"], n["L"], n["H"]), n["J_p"])
    axle = _ratio(n["J_p"] + n["m_p"] * n["l"] ** 2, axle_inertia_bound(n["m_p"], n["l"]))
    ring = _ratio(n["J_r"], wheel_ring_bound(n["m_r"], n["R"]))
    height = _ratio(n["l"], n["H"])
    return [
        Claim(
            id=f"{PREFIX}.masses_positive", source=src, where=tab,
            quantity="chassis and wheel masses (m_p, m_r) are positive",
            published=(n["m_p"], n["m_r"]), unit="kg",
            recompute=lambda: _signs(n["m_p"], n["m_r"]), compare=_all_said_positive, verdict="reproduced",
            labels=("m_p", "m_r"), note="Both masses are positive.",
        ),
        Claim(
            id=f"{PREFIX}.inertias_positive", source=src, where=tab,
            quantity="chassis and wheel inertias (J_p, J_r) are positive",
            published=(n["J_p"], n["J_r"]), unit="kg m^2",
            recompute=lambda: _signs(n["J_p"], n["J_r"]), compare=_all_said_positive, verdict="reproduced",
            labels=("J_p", "J_r"), note="Both inertias are positive.",
        ),
        Claim(
            id=f"{PREFIX}.chassis_inertia_box", source=src, where=tab,
            quantity="J_p at most m_p (L^2 + H^2) / 4, the most a mass inside L x H can have",
            published=n["J_p"], unit="kg m^2",
            recompute=lambda: chassis_inertia_bound(n["m_p"], n["L"], n["H"]),
            compare=_at_most, verdict="reproduced",
            note="Table 3's J_p is below the all-mass-in-the-corners bound, so it fits the stated "
                 f"mass and size (the bound is about {box:.1f} times larger).",
        ),
        Claim(
            id=f"{PREFIX}.axle_inertia_point_mass", source=src, where=tab,
            quantity="inertia about the axle J_p + m_p l^2 at least the point-mass m_p l^2",
            published=n["J_p"] + n["m_p"] * n["l"] ** 2, unit="kg m^2",
            recompute=lambda: axle_inertia_bound(n["m_p"], n["l"]),
            compare=_at_least, verdict="reproduced",
            note="The parallel-axis theorem: the inertia the fall feels is at least m_p l^2, and "
                 f"with Table 3's J_p it is {axle:.1f} times that.",
        ),
        Claim(
            id=f"{PREFIX}.wheel_disc", source=src, where=tab,
            quantity="J_r equals a uniform disc's m_r R^2 / 2, as Eq. (63) says",
            published=n["J_r"], unit="kg m^2",
            recompute=lambda: wheel_disc_inertia(n["m_r"], n["R"]),
            tolerance=Tolerance(rel=0.01), verdict="reproduced",
            note="Table 3's J_r is the disc of the stated mass and radius, within 1 %.",
        ),
        Claim(
            id=f"{PREFIX}.wheel_ring_bound", source=src, where=tab,
            quantity="J_r at most a thin ring's m_r R^2",
            published=n["J_r"], unit="kg m^2",
            recompute=lambda: wheel_ring_bound(n["m_r"], n["R"]),
            compare=_at_most, verdict="reproduced",
            note="No wheel of this mass within this radius can have more inertia than a ring; "
                 f"Table 3's is {ring:.2g} of that.",
        ),
        Claim(
            id=f"{PREFIX}.com_in_chassis", source=src, where=tab,
            quantity="centre of mass within the chassis's height: 0 < l <= H",
            published=n["l"], unit="m",
            recompute=lambda: n["H"], compare=_between_zero_and, verdict="reproduced",
            note=f"l is {height:.2f} of the chassis's height: the motors and battery sit low.",
        ),
        Claim(
            id=f"{PREFIX}.pole_pendulum_bound", source=src, where="Eq. (64)",
            quantity="unstable pole at most sqrt(g / l), a point mass on a rod of length l on a still "
                     "axle (a model whose input imposes the wheels' rotation)",
            published=published_pole(), unit="rad/s",
            recompute=lambda: pendulum_pole_bound(n["g"], n["l"]),
            compare=_at_most, verdict="reproduced",
            note="Eq. (64) is a wheel-rate model, so with its input at zero the axle stays still and no "
                 "body falls faster than a point mass: its pole is below that bound.",
        ),
        Claim(
            id=f"{PREFIX}.pole_fixed_axle", source=src, where="Eq. (64)",
            quantity="unstable pole at most sqrt(m_p g l / (J_p + m_p l^2)), the chassis on a still axle "
                     "(the bound of a wheel-rate model, which Eq. (64) is)",
            published=published_pole(), unit="rad/s",
            recompute=lambda: fixed_axle_pole(n),
            compare=_at_most, verdict="differs", cause="inconsistent-data",
            note="Eq. (64) is the plant from the wheel rate, so this is its bound, and it falls faster "
                 "than Table 3's chassis can on an axle held still: plant and parameters disagree (the "
                 "sign of Eq. (58)); a design tuned on Eq. (64) expects a faster fall than the robot's.",
        ),
        Claim(
            id=f"{PREFIX}.pole_free_wheels", source=src, where="Eq. (64)",
            quantity="unstable pole at most that of the corrected model with the motors' torque at zero "
                     "(wheels free: the bound of a torque-input model)",
            published=published_pole(), unit="rad/s",
            recompute=lambda: free_wheel_pole(n),
            compare=_at_most, verdict="differs", cause="inconsistent-data",
            note="With free wheels the base moves away and the chassis falls faster than on a still "
                 "axle, yet still slower than Eq. (64); and Eq. (64) is a wheel-rate model, whose bound "
                 "is the still axle's. Either reading, a design tuned on Eq. (64) expects too fast a fall.",
        ),
    ]
