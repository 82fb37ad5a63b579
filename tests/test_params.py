"""Unit tests for :mod:`coursekit.params` and the version guard in :mod:`coursekit`.

The expected numbers are typed in from the sources, not taken from the package:

* cintra2021, Table 3 (Section 4.8.6) and Eqs. (62)-(63): the two-wheeled
  inverted pendulum;
* teles2019, Section 3.1: the propeller pendulum (m = 1.8e-2 kg, L = 0.282 m,
  g = 9.81 m/s^2, omega_n = 3.1621 rad/s, zeta = 0.1137, K = 0.00651).
"""

from __future__ import annotations

import dataclasses
import math
import re
from importlib.metadata import version as dist_version

import numpy as np
import pytest

import coursekit
from coursekit.params import (
    TELES2019_PRINTED_PLANT,
    PropellerPendulumParams,
    TwoWheeledPendulumParams,
    describe,
    validate_positive,
)
from coursekit.sources import cintra2021, teles2019

# The measured fields, in declaration order, typed in (not read from the class)
# so that adding or dropping a field makes these tests fail and the grids below
# get extended.
TWIP_FIELDS = ("g", "m_p", "R", "m_r", "H", "L", "l")
PROP_FIELDS = ("m", "L", "g", "omega_n", "zeta", "K")

# cintra2021 Table 3 (decimal commas in the source).
TABLE3 = {"g": 9.807, "m_p": 0.850, "R": 0.040, "m_r": 0.116, "H": 0.160, "L": 0.075, "l": 0.045}
# teles2019 Section 3.1.
SECTION31 = {"m": 1.8e-2, "L": 0.282, "g": 9.81, "omega_n": 3.1621, "zeta": 0.1137, "K": 0.00651}


def names_field(message: str, name: str) -> bool:
    """Whether ``message`` mentions ``name`` as a whole word (case-sensitive).

    A plain substring test would be useless for one-letter fields such as
    ``l`` or ``g``, which occur inside almost any English sentence.
    """
    return re.search(rf"(?<![A-Za-z0-9_]){re.escape(name)}(?![A-Za-z0-9_])", message) is not None


# --------------------------------------------------------------------------
# Two-wheeled inverted pendulum (cintra2021)
# --------------------------------------------------------------------------


class TestTwoWheeledDefaults:
    @pytest.mark.parametrize("name, expected", sorted(TABLE3.items()))
    def test_default_equals_table3(self, name: str, expected: float) -> None:
        p = TwoWheeledPendulumParams()
        assert getattr(p, name) == pytest.approx(expected, rel=1e-12, abs=0)

    def test_default_chassis_formula_is_eq62_as_printed(self) -> None:
        assert TwoWheeledPendulumParams().chassis_inertia == "eq62-as-printed"

    def test_j_p_eq62_as_printed(self) -> None:
        expected = 0.850 * (0.075 + 0.160) ** 2 / 12  # m_p (L + H)^2 / 12
        j_p = TwoWheeledPendulumParams(chassis_inertia="eq62-as-printed").J_p
        assert j_p == pytest.approx(expected, rel=1e-12)
        assert f"{j_p:.4g}" == "0.003912"
        assert j_p == pytest.approx(0.0039117708, rel=1e-8)

    def test_j_p_uniform_rectangle(self) -> None:
        expected = 0.850 * (0.075**2 + 0.160**2) / 12  # m_p (L^2 + H^2) / 12
        j_p = TwoWheeledPendulumParams(chassis_inertia="uniform-rectangle").J_p
        assert j_p == pytest.approx(expected, rel=1e-12)
        assert f"{j_p:.4g}" == "0.002212"

    def test_the_two_formulas_differ_by_2_LH(self) -> None:
        printed = TwoWheeledPendulumParams(chassis_inertia="eq62-as-printed").J_p
        rect = TwoWheeledPendulumParams(chassis_inertia="uniform-rectangle").J_p
        assert printed - rect == pytest.approx(0.850 * 2 * 0.075 * 0.160 / 12, rel=1e-10)

    def test_j_r(self) -> None:
        j_r = TwoWheeledPendulumParams().J_r
        assert j_r == pytest.approx(0.116 * 0.040**2 / 2, rel=1e-12)
        assert j_r == pytest.approx(9.28e-5, rel=1e-12)

    def test_inertias_follow_non_default_parameters(self) -> None:
        base = TwoWheeledPendulumParams()
        heavy = TwoWheeledPendulumParams(m_p=2 * 0.850, m_r=2 * 0.116)
        assert heavy.J_p == pytest.approx(2 * base.J_p, rel=1e-12)
        assert heavy.J_r == pytest.approx(2 * base.J_r, rel=1e-12)
        wide = TwoWheeledPendulumParams(L=0.1, H=0.2, R=0.05, chassis_inertia="uniform-rectangle")
        assert wide.J_p == pytest.approx(0.850 * (0.01 + 0.04) / 12, rel=1e-12)
        assert wide.J_r == pytest.approx(0.5 * 0.116 * 0.0025, rel=1e-12)

    def test_derived_matches_properties(self) -> None:
        for formula in ("eq62-as-printed", "uniform-rectangle"):
            p = TwoWheeledPendulumParams(chassis_inertia=formula)
            d = p.derived()
            assert {"J_p", "J_r"} <= set(d)
            for key, (value, unit, formula) in d.items():
                assert unit.strip() and formula.strip()
                if hasattr(p, key):  # every derived entry named after a property equals it
                    assert value == pytest.approx(getattr(p, key), rel=1e-15), key
            assert d["J_p"][0] == pytest.approx(p.J_p, rel=1e-15)
            assert d["J_r"][0] == pytest.approx(p.J_r, rel=1e-15)
            assert d["J_p"][1] == d["J_r"][1] == "kg m^2"
        assert "Eq. (62)" in TwoWheeledPendulumParams().derived()["J_p"][2]
        assert "uniform rectangle" in TwoWheeledPendulumParams(
            chassis_inertia="uniform-rectangle").derived()["J_p"][2]
        assert "Eq. (63)" in TwoWheeledPendulumParams().derived()["J_r"][2]


# --------------------------------------------------------------------------
# Propeller pendulum (teles2019)
# --------------------------------------------------------------------------


class TestPropellerDerived:
    @pytest.mark.parametrize("name, expected", sorted(SECTION31.items()))
    def test_default_equals_section31(self, name: str, expected: float) -> None:
        assert getattr(PropellerPendulumParams(), name) == pytest.approx(expected, rel=1e-12, abs=0)

    def test_inertia(self) -> None:
        expected = 1.8e-2 * 9.81 * 0.282 / 3.1621**2
        p = PropellerPendulumParams()
        assert p.J == pytest.approx(expected, rel=1e-12)
        assert p.J == pytest.approx(0.0049801, rel=5e-5)

    def test_viscous_friction(self) -> None:
        p = PropellerPendulumParams()
        assert p.c == pytest.approx(2 * 0.1137 * 3.1621 * p.J, rel=1e-12)
        assert p.c == pytest.approx(0.0035810, rel=5e-5)

    def test_gravity_stiffness(self) -> None:
        assert PropellerPendulumParams().gravity_stiffness == pytest.approx(1.8e-2 * 9.81 * 0.282, rel=1e-12)

    def test_denominator(self) -> None:
        den = PropellerPendulumParams().denominator
        assert isinstance(den, tuple) and len(den) == 3
        assert den == pytest.approx((1.0, 0.71906, 9.99888), rel=1e-5)
        assert den[1] == pytest.approx(2 * 0.1137 * 3.1621, rel=1e-12)
        assert den[2] == pytest.approx(3.1621**2, rel=1e-12)

    def test_numerator(self) -> None:
        p = PropellerPendulumParams()
        assert p.numerator == pytest.approx(0.00651 / p.J, rel=1e-12)
        assert p.numerator == pytest.approx(1.3072, rel=5e-5)

    def test_static_gain(self) -> None:
        p = PropellerPendulumParams()
        assert p.static_gain == pytest.approx(0.00651 / (1.8e-2 * 9.81 * 0.282), rel=1e-12)
        assert p.static_gain == pytest.approx(0.13073, rel=5e-5)
        # Eq. (8): K_m omega_n^2 is the numerator K/J.
        assert p.static_gain * p.omega_n**2 == pytest.approx(p.numerator, rel=1e-12)

    def test_doubling_the_mass(self) -> None:
        base = PropellerPendulumParams()
        heavy = PropellerPendulumParams(m=2 * 1.8e-2)
        assert heavy.J == pytest.approx(2 * base.J, rel=1e-12)
        assert heavy.c == pytest.approx(2 * base.c, rel=1e-12)
        assert heavy.denominator == pytest.approx(base.denominator, rel=1e-12)
        assert heavy.numerator == pytest.approx(base.numerator / 2, rel=1e-12)
        assert heavy.static_gain == pytest.approx(base.static_gain / 2, rel=1e-12)

    def test_other_non_default_parameters(self) -> None:
        p = PropellerPendulumParams(m=0.05, L=0.5, g=10.0, omega_n=2.0, zeta=0.25, K=0.1)
        assert p.J == pytest.approx(0.05 * 10.0 * 0.5 / 4.0, rel=1e-12)  # 0.0625
        assert p.c == pytest.approx(2 * 0.25 * 2.0 * 0.0625, rel=1e-12)
        assert p.denominator == pytest.approx((1.0, 1.0, 4.0), rel=1e-12)
        assert p.numerator == pytest.approx(0.1 / 0.0625, rel=1e-12)
        assert p.static_gain == pytest.approx(0.1 / 0.25, rel=1e-12)

    def test_derived_matches_properties(self) -> None:
        p = PropellerPendulumParams()
        d = p.derived()
        assert {"J", "c", "c/J", "mgL/J", "K/J", "K_m"} <= set(d)
        assert d["J"][0] == pytest.approx(p.J, rel=1e-15)
        assert d["c"][0] == pytest.approx(p.c, rel=1e-15)
        assert d["c/J"][0] == pytest.approx(p.denominator[1], rel=1e-15)
        assert d["mgL/J"][0] == pytest.approx(p.denominator[2], rel=1e-15)
        assert d["K/J"][0] == pytest.approx(p.numerator, rel=1e-15)
        assert d["K_m"][0] == pytest.approx(p.static_gain, rel=1e-15)
        assert d["J"][1] == "kg m^2"
        assert d["c"][1] == "N m s/rad"
        assert d["K_m"][1] == "rad/V"


# --------------------------------------------------------------------------
# Immutability and validation (both classes)
# --------------------------------------------------------------------------

CLASSES = {"twip": (TwoWheeledPendulumParams, TWIP_FIELDS), "prop": (PropellerPendulumParams, PROP_FIELDS)}
ALL_FIELDS = [(cls, name) for cls, names in CLASSES.values() for name in names]
ALL_FIELD_IDS = [f"{key}.{name}" for key, (_, names) in CLASSES.items() for name in names]

BAD_VALUES = {
    "negative": -1.0,
    "zero": 0.0,
    "int-zero": 0,
    "nan": math.nan,
    "numpy-nan": np.float64("nan"),
    "+inf": math.inf,
    "-inf": -math.inf,
    "string": "1.0",
    "none": None,
    "bool": True,
    "numpy-bool": np.True_,
    "complex": 0.85 + 0j,
}


@pytest.mark.parametrize("cls, names", CLASSES.values(), ids=CLASSES.keys())
def test_field_lists_are_complete(cls, names) -> None:
    assert tuple(r.name for r in describe(cls())) == names


@pytest.mark.parametrize("cls, name", ALL_FIELDS, ids=ALL_FIELD_IDS)
def test_frozen(cls, name: str) -> None:
    p = cls()
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(p, name, 1.0)


def test_chassis_inertia_is_frozen_too() -> None:
    with pytest.raises(dataclasses.FrozenInstanceError):
        TwoWheeledPendulumParams().chassis_inertia = "uniform-rectangle"  # type: ignore[misc]


@pytest.mark.parametrize("bad", BAD_VALUES.values(), ids=BAD_VALUES.keys())
@pytest.mark.parametrize("cls, name", ALL_FIELDS, ids=ALL_FIELD_IDS)
def test_bad_field_value_raises_naming_the_field(cls, name: str, bad: object) -> None:
    with pytest.raises(ValueError) as excinfo:
        cls(**{name: bad})
    assert names_field(str(excinfo.value), name), str(excinfo.value)


@pytest.mark.parametrize("bad", ["bogus", "", "Eq62-As-Printed", None, 62])
def test_bad_chassis_formula_raises(bad: object) -> None:
    with pytest.raises(ValueError, match="chassis_inertia"):
        TwoWheeledPendulumParams(chassis_inertia=bad)  # type: ignore[arg-type]


def test_replace_revalidates() -> None:
    with pytest.raises(ValueError, match="m_p"):
        dataclasses.replace(TwoWheeledPendulumParams(), m_p=-0.85)
    q = dataclasses.replace(PropellerPendulumParams(), zeta=0.1)
    assert q.denominator[1] == pytest.approx(2 * 0.1 * 3.1621, rel=1e-12)


GOOD_VALUES = {
    "numpy-float64": (np.float64(0.85), 0.85),
    "numpy-float32": (np.float32(0.5), 0.5),
    "numpy-int64": (np.int64(2), 2.0),
    "int": (3, 3.0),
    "float": (0.85, 0.85),
}


@pytest.mark.parametrize("value, expected", GOOD_VALUES.values(), ids=GOOD_VALUES.keys())
@pytest.mark.parametrize("cls, name", ALL_FIELDS, ids=ALL_FIELD_IDS)
def test_numbers_are_stored_as_plain_float(cls, name: str, value: object, expected: float) -> None:
    p = cls(**{name: value})
    stored = getattr(p, name)
    assert type(stored) is float
    assert stored == pytest.approx(expected, rel=1e-12)


def test_validate_positive_directly() -> None:
    assert validate_positive("x", 2) == pytest.approx(2.0)
    assert type(validate_positive("x", np.float64(2.5))) is float
    with pytest.raises(ValueError, match="spam"):
        validate_positive("spam", -1)
    with pytest.raises(ValueError, match="spam"):
        validate_positive("spam", False)


# --------------------------------------------------------------------------
# The defaults are the published numbers of coursekit.sources (typed once, there)
# --------------------------------------------------------------------------

#: field -> the sources constant its default and its label come from
TWIP_SOURCES = {"g": cintra2021.TABLE3_GRAVITY, "m_p": cintra2021.TABLE3_CHASSIS_MASS,
                "R": cintra2021.TABLE3_WHEEL_RADIUS, "m_r": cintra2021.TABLE3_WHEEL_MASS,
                "H": cintra2021.TABLE3_CHASSIS_HEIGHT, "L": cintra2021.TABLE3_CHASSIS_WIDTH,
                "l": cintra2021.TABLE3_AXLE_TO_COM}
PROP_SOURCES = {"m": teles2019.SECTION_3_1_MASS, "L": teles2019.SECTION_3_1_ARM_LENGTH,
                "g": teles2019.SECTION_3_1_GRAVITY, "omega_n": teles2019.SECTION_3_1_NATURAL_FREQUENCY,
                "zeta": teles2019.SECTION_3_1_DAMPING_RATIO, "K": teles2019.SECTION_3_1_TORQUE_CONSTANT}


@pytest.mark.parametrize("cls, table, sources", [
    (TwoWheeledPendulumParams, TABLE3, TWIP_SOURCES),
    (PropellerPendulumParams, SECTION31, PROP_SOURCES),
])
def test_defaults_and_labels_are_read_from_the_sources(cls, table, sources) -> None:
    assert set(sources) == {f.name for f in dataclasses.fields(cls) if f.metadata.get("unit")}
    p = cls()
    for f in dataclasses.fields(cls):
        if f.name not in sources:
            continue
        published = sources[f.name]
        assert getattr(p, f.name) == published.value == table[f.name]   # bit-identical
        assert f.metadata["where"] == published.where
        assert type(getattr(p, f.name)) is float


def test_printed_propeller_plant_is_section_3_1s() -> None:
    P = TELES2019_PRINTED_PLANT
    assert (P.b0, P.a1, P.a0) == teles2019.SECTION_3_1_PLANT.value == (1.3088, 0.632, 9.998)
    assert P.where == teles2019.SECTION_3_1_PLANT.where == "Section 3.1"
    assert P.a0 == teles2019.EQ9_POLYNOMIAL.value[1]   # the 9.998 of Eq. (9), printed once


# --------------------------------------------------------------------------
# describe()
# --------------------------------------------------------------------------


class TestDescribe:
    def test_twip_rows(self) -> None:
        p = TwoWheeledPendulumParams()
        rows = describe(p)
        assert [r.name for r in rows] == list(TWIP_FIELDS)
        assert [r.unit for r in rows] == ["m/s^2", "kg", "m", "kg", "m", "m", "m"]
        assert all(r.where == "Table 3" for r in rows)
        assert [r.symbol for r in rows] == ["g", "m_p", "R", "m_r", "H", "L", "l"]
        for r in rows:
            assert r.value == pytest.approx(TABLE3[r.name], rel=1e-12)
            assert r.term.strip()

    def test_propeller_rows(self) -> None:
        rows = describe(PropellerPendulumParams())
        assert [r.name for r in rows] == list(PROP_FIELDS)
        by_name = {r.name: r for r in rows}
        assert by_name["m"].unit == "kg"
        assert by_name["L"].unit == "m"
        assert by_name["g"].unit == "m/s^2"
        assert by_name["omega_n"].unit == "rad/s"
        assert by_name["K"].unit == "N m/V"
        assert "Eq. (3.1)" in by_name["K"].where
        assert all("Section 3.1" in r.where for r in rows)
        for r in rows:
            assert r.value == pytest.approx(SECTION31[r.name], rel=1e-12)

    def test_rows_report_non_default_values(self) -> None:
        rows = describe(PropellerPendulumParams(m=0.02))
        assert rows[0].name == "m" and rows[0].value == pytest.approx(0.02)

    def test_chassis_formula_is_not_a_measured_row(self) -> None:
        assert "chassis_inertia" not in [r.name for r in describe(TwoWheeledPendulumParams())]


# --------------------------------------------------------------------------
# Version guard
# --------------------------------------------------------------------------


class TestVersion:
    def test_version_is_the_installed_distribution(self) -> None:
        assert coursekit.__version__ == dist_version("coursekit")

    def test_expect_version_ok(self) -> None:
        assert coursekit.expect_version("0.1") == coursekit.__version__
        assert coursekit.expect_version("0.1", below="1.0") == coursekit.__version__

    def test_expect_version_too_new(self) -> None:
        with pytest.raises(RuntimeError, match="make book"):
            coursekit.expect_version("99.0")

    def test_expect_version_below(self) -> None:
        with pytest.raises(RuntimeError, match="make book"):
            coursekit.expect_version("0.0", below="0.0.1")
        with pytest.raises(RuntimeError):
            coursekit.expect_version("0.1", below=coursekit.__version__)

    def test_expect_version_trailing_zeros_are_equal(self) -> None:
        # 0.1.0 == 0.1.0.0 (PEP 440 pads with zeros); the guard must accept it.
        have = coursekit.__version__.split("+")[0]
        assert coursekit.expect_version(have + ".0") == coursekit.__version__

    @pytest.mark.parametrize(
        "text, expected",
        [
            ("0.1.0", (0, 1, 0)),
            ("1.2.3+local", (1, 2, 3)),
            ("0.1", (0, 1)),
            ("10.20.30", (10, 20, 30)),
            ("1.2.3.dev4", (1, 2, 3)),
            ("0.1.0rc1", (0, 1, 0)),
            ("1.2a3", (1, 2)),
        ],
    )
    def test_parse_version(self, text: str, expected: tuple[int, ...]) -> None:
        assert coursekit.parse_version(text) == expected

    @pytest.mark.parametrize("bad", ["", "   ", "abc", "v1.2", None, 1.0])
    def test_parse_version_rejects(self, bad: object) -> None:
        with pytest.raises(ValueError):
            coursekit.parse_version(bad)  # type: ignore[arg-type]
