"""Physical parameters of the two plants, with units and provenance.

Each plant has one frozen dataclass. Its *fields* are the numbers a source
measured or took from elsewhere (so they can only be checked against the source,
not recomputed); its *properties* are the quantities the source derives from
them, always computed here from the formula, never typed in.

Every field carries metadata: ``unit``, ``symbol`` (the source's symbol),
``where`` (the source's own label, as printed) and ``term`` (English and
Portuguese names). :func:`describe` turns that into rows for a table. The
default values and their labels are read from :mod:`coursekit.sources` (each
published number is typed once, there).

Validation happens on construction: a value that is not a real number, is NaN or
infinite, or is zero or negative where the physics forbids it raises
:class:`ValueError` naming the field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from numbers import Real
from typing import Any, Literal

from coursekit.sources import Published
from coursekit.sources import cintra2021 as cintra
from coursekit.sources import teles2019 as teles

__all__ = [
    "ChassisInertiaFormula",
    "ParameterRow",
    "PrintedSecondOrderPlant",
    "TELES2019_PRINTED_PLANT",
    "PropellerPendulumParams",
    "TwoWheeledPendulumParams",
    "corrected_robot_params",
    "describe",
    "validate_positive",
    "STANDARD_GRAVITY",
]

#: Standard acceleration of gravity (CGPM 1901), m/s^2.
STANDARD_GRAVITY = 9.80665

ChassisInertiaFormula = Literal["eq62-as-printed", "uniform-rectangle"]
_CHASSIS_FORMULAS: tuple[str, ...] = ("eq62-as-printed", "uniform-rectangle")


def _param(
    published: Published,
    *,
    unit: str,
    symbol: str,
    term: str,
) -> Any:
    """A dataclass field with the metadata every physical parameter carries.

    Its default is ``published.value`` and its ``where`` is ``published.where``.
    """
    return field(
        default=published.value,
        metadata={
            "unit": unit,
            "symbol": symbol,
            "where": published.where,
            "term": term,
        },
    )


def validate_positive(name: str, value: object) -> float:
    """Return ``value`` as a float if it is a finite real number > 0.

    Raises :class:`ValueError` naming ``name`` otherwise. Booleans are refused
    (``True`` is an ``int`` in Python but never a mass).
    """
    if isinstance(value, bool) or not isinstance(value, Real):
        raise ValueError(
            f"{name} must be a real number, got {type(value).__name__} {value!r}"
        )
    v = float(value)
    if math.isnan(v):
        raise ValueError(f"{name} must be a number, got NaN")
    if math.isinf(v):
        raise ValueError(f"{name} must be finite, got {v}")
    if v <= 0.0:
        raise ValueError(f"{name} must be positive, got {v}")
    return v


def _validate_fields(obj: object) -> None:
    for f in fields(obj):  # type: ignore[arg-type]
        if not f.metadata.get("unit"):
            continue
        value = getattr(obj, f.name)
        checked = validate_positive(f.name, value)
        # Store a plain float (an int or numpy scalar in, a float out).
        object.__setattr__(obj, f.name, checked)


@dataclass(frozen=True)
class TwoWheeledPendulumParams:
    """The two-wheeled inverted pendulum of cintra2021 (Table 3).

    Fields are the measured values of Table 3 (Section 4.8). The chassis and
    wheel inertias are *derived* (Eqs. (62) and (63)), so they are properties.

    ``chassis_inertia`` chooses the formula for :attr:`J_p`:

    * ``"eq62-as-printed"`` (default): ``J_p = m_p (L + H)**2 / 12``, Eq. (62)
      exactly as the source prints it and as its Table 3 value was computed;
    * ``"uniform-rectangle"``: ``J_p = m_p (L**2 + H**2) / 12``, the moment of
      inertia of a uniform rectangular plate of sides ``L`` and ``H`` about the
      axis through its centroid perpendicular to the plate, which is what the
      text of Section 4.8.4 says Eq. (62) is.
    """

    g: float = _param(
        cintra.TABLE3_GRAVITY, unit="m/s^2", symbol="g",
        term="acceleration of gravity (aceleração da gravidade)",
    )
    m_p: float = _param(
        cintra.TABLE3_CHASSIS_MASS, unit="kg", symbol="m_p",
        term="chassis (pendulum body) mass (massa do chassi)",
    )
    R: float = _param(
        cintra.TABLE3_WHEEL_RADIUS, unit="m", symbol="R",
        term="wheel radius (raio das rodas)",
    )
    m_r: float = _param(
        cintra.TABLE3_WHEEL_MASS, unit="kg", symbol="m_r",
        term="mass of one wheel with its motor rotor (massa das rodas)",
    )
    H: float = _param(
        cintra.TABLE3_CHASSIS_HEIGHT, unit="m", symbol="H",
        term="chassis height (altura do chassi)",
    )
    L: float = _param(
        cintra.TABLE3_CHASSIS_WIDTH, unit="m", symbol="L",
        term="chassis width (largura do chassi)",
    )
    l: float = _param(  # noqa: E741 - the source's symbol
        cintra.TABLE3_AXLE_TO_COM, unit="m", symbol="l",
        term="distance from the wheel axle to the centre of mass "
        "(distância do centro de massa até o centro da roda)",
    )
    chassis_inertia: ChassisInertiaFormula = "eq62-as-printed"

    def __post_init__(self) -> None:
        _validate_fields(self)
        if self.chassis_inertia not in _CHASSIS_FORMULAS:
            raise ValueError(
                f"chassis_inertia must be one of {_CHASSIS_FORMULAS}, "
                f"got {self.chassis_inertia!r}"
            )

    @property
    def J_p(self) -> float:
        """Chassis moment of inertia, kg m^2 (Eq. (62) or its correction)."""
        if self.chassis_inertia == "eq62-as-printed":
            return self.m_p * (self.L + self.H) ** 2 / 12.0
        return self.m_p * (self.L**2 + self.H**2) / 12.0

    @property
    def J_r(self) -> float:
        """Wheel moment of inertia, kg m^2: a uniform disc, Eq. (63)."""
        return 0.5 * self.m_r * self.R**2

    @property
    def J_about_axle(self) -> float:
        """Chassis inertia about the wheel axle, kg m^2: ``J_p + m_p l**2``.

        The parallel-axis theorem; it is the constant the source calls A in Eq. (50).
        """
        return self.J_p + self.m_p * self.l**2

    @property
    def hanging_period(self) -> float:
        """Period of small swings, s, of the chassis hung by its axle (wheels free).

        A compound pendulum: ``T = 2 pi sqrt(J_about_axle / (m_p g l))``. Timing
        a few swings of the real robot is a cheap experimental check of ``J_p``.
        """
        return 2.0 * math.pi * math.sqrt(self.J_about_axle / (self.m_p * self.g * self.l))

    def derived(self) -> dict[str, tuple[float, str, str]]:
        """Derived quantities as ``name -> (value, unit, formula)``."""
        jp_formula = (
            "m_p (L + H)^2 / 12, Eq. (62) as printed"
            if self.chassis_inertia == "eq62-as-printed"
            else "m_p (L^2 + H^2) / 12, uniform rectangle"
        )
        return {
            "J_p": (self.J_p, "kg m^2", jp_formula),
            "J_r": (self.J_r, "kg m^2", "m_r R^2 / 2, Eq. (63)"),
            "J_about_axle": (self.J_about_axle, "kg m^2", "J_p + m_p l^2, parallel axes"),
            "hanging_period": (self.hanging_period, "s", "2 pi sqrt(J_about_axle / (m_p g l))"),
        }


@dataclass(frozen=True)
class PropellerPendulumParams:
    """The propeller-driven pendulum of teles2019 (Section 3.1).

    ``m``, ``L`` and ``g`` are the report's values; ``omega_n`` and ``zeta`` were
    identified experimentally in the article the report cites as [1]; ``K``
    (torque per volt, Eq. (3.1)) is the report's value, which it obtains from a
    static angle-per-volt measurement it does not print, so here it is an input.

    The inertia ``J``, the viscous friction ``c`` and the transfer-function
    coefficients follow from matching Eq. (7) with Eq. (8), and are properties.
    """

    m: float = _param(
        teles.SECTION_3_1_MASS, unit="kg", symbol="m",
        term="mass of the arm plus motor (massa da haste somada à do motor)",
    )
    L: float = _param(
        teles.SECTION_3_1_ARM_LENGTH, unit="m", symbol="L",
        term="arm length (comprimento da haste)",
    )
    g: float = _param(
        teles.SECTION_3_1_GRAVITY, unit="m/s^2", symbol="g",
        term="acceleration of gravity (aceleração da gravidade)",
    )
    omega_n: float = _param(
        teles.SECTION_3_1_NATURAL_FREQUENCY, unit="rad/s", symbol="\\omega_n",
        term="natural frequency (frequência natural)",
    )
    zeta: float = _param(
        teles.SECTION_3_1_DAMPING_RATIO, unit="1", symbol="\\zeta",
        term="damping ratio (coeficiente de amortecimento)",
    )
    K: float = _param(
        teles.SECTION_3_1_TORQUE_CONSTANT, unit="N m/V", symbol="K",
        term="torque per volt of the propeller (constante de ganho)",
    )

    def __post_init__(self) -> None:
        _validate_fields(self)

    @property
    def gravity_stiffness(self) -> float:
        """``m g L``, N m/rad: the restoring torque per radian, Eq. (2)."""
        return self.m * self.g * self.L

    @property
    def J(self) -> float:
        """Moment of inertia, kg m^2: ``m g L / omega_n**2`` (Section 3.1)."""
        return self.gravity_stiffness / self.omega_n**2

    @property
    def c(self) -> float:
        """Viscous friction, N m s/rad: ``2 zeta omega_n J`` (Section 3.1)."""
        return 2.0 * self.zeta * self.omega_n * self.J

    @property
    def static_gain(self) -> float:
        """Angle per volt at rest, rad/V: ``K / (m g L)``, Eq. (3.1) inverted."""
        return self.K / self.gravity_stiffness

    @property
    def denominator(self) -> tuple[float, float, float]:
        """Coefficients of ``s^2 + (c/J) s + m g L / J``, Eq. (7)."""
        return (1.0, self.c / self.J, self.gravity_stiffness / self.J)

    @property
    def numerator(self) -> float:
        """``K / J``, rad/(V s^2): the numerator of Eq. (7)."""
        return self.K / self.J

    def derived(self) -> dict[str, tuple[float, str, str]]:
        """Derived quantities as ``name -> (value, unit, formula)``."""
        return {
            "J": (self.J, "kg m^2", "m g L / omega_n^2"),
            "c": (self.c, "N m s/rad", "2 zeta omega_n J"),
            "c/J": (self.denominator[1], "1/s", "c / J = 2 zeta omega_n"),
            "mgL/J": (self.denominator[2], "1/s^2", "m g L / J = omega_n^2"),
            "K/J": (self.numerator, "rad/(V s^2)", "K / J"),
            "K_m": (self.static_gain, "rad/V", "K / (m g L)"),
        }


@dataclass(frozen=True)
class ParameterRow:
    """One row of a parameter table: what a number is and where it comes from."""

    name: str
    symbol: str
    value: float
    unit: str
    where: str
    term: str


def corrected_robot_params() -> TwoWheeledPendulumParams:
    """Table 3's robot with the chassis inertia of a uniform rectangle (the course's corrected robot)."""
    return TwoWheeledPendulumParams(chassis_inertia="uniform-rectangle")


def describe(params: TwoWheeledPendulumParams | PropellerPendulumParams) -> list[ParameterRow]:
    """Rows describing every measured field of ``params``, in declaration order."""
    rows = []
    for f in fields(params):
        if not f.metadata.get("unit"):
            continue
        rows.append(
            ParameterRow(
                name=f.name,
                symbol=f.metadata["symbol"],
                value=getattr(params, f.name),
                unit=f.metadata["unit"],
                where=f.metadata["where"],
                term=f.metadata["term"],
            )
        )
    return rows


@dataclass(frozen=True)
class PrintedSecondOrderPlant:
    """A plant ``b0 / (s^2 + a1 s + a0)`` exactly as a source prints it.

    These are published numbers, kept because later sections of the source use
    them; the claims compare each with what the identified parameters give.
    """

    b0: float
    a1: float
    a0: float
    where: str

    def __post_init__(self) -> None:
        for name in ("b0", "a1", "a0"):
            object.__setattr__(self, name, validate_positive(name, getattr(self, name)))


#: teles2019 Section 3.1's final G(s) = 1.3088 / (s^2 + 0.632 s + 9.998), as printed
#: (:data:`coursekit.sources.teles2019.SECTION_3_1_PLANT`).
TELES2019_PRINTED_PLANT = PrintedSecondOrderPlant(*teles.SECTION_3_1_PLANT.value,
                                                  where=teles.SECTION_3_1_PLANT.where)
