"""Unit tests for the claims core, the audit tables and the course's registry.

Covers the comparison rule (:class:`Tolerance`, :func:`values_agree`), claim
validation and evaluation, source keys (:func:`register_source`), the
:class:`Registry` (all in :mod:`coursekit.claims`), the :class:`AuditTable`
views and :func:`audit_table` (:mod:`coursekit.views.audit`), the JSON contract
of ``ClaimResult.as_dict`` (DESIGN.md, "The claims contract"), and the verdicts
of the default registry (:mod:`coursekit.claimsets.registry`), whose expected
numbers are recomputed here from the sources' printed values.
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest

import coursekit.claimsets.registry as registry_mod
from coursekit.claims import (
    CAUSES,
    FIELDS,
    SOURCES,
    VERDICTS,
    Claim,
    ClaimResult,
    Registry,
    Tolerance,
    register_source,
    registered_sources,
    to_jsonable,
    values_agree,
)
from coursekit.claimsets.registry import default_registry
from coursekit.views.audit import AuditTable, audit_table, errata, source_summaries
from coursekit.views.tables import format_value

CONTRACT_FIELDS = [
    "id", "source", "where", "quantity", "published", "recomputed",
    "unit", "tolerance", "verdict", "cause", "note",
]


def make_claim(**overrides) -> Claim:
    """A valid reproduced claim; keyword arguments replace its fields."""
    kw = dict(
        id="test.claim.one",
        source="cintra2021",
        where="Table 3",
        quantity="a test quantity",
        published=1.0,
        unit="kg",
        verdict="reproduced",
        note="a note",
        recompute=lambda: 1.0,
        tolerance=Tolerance(abs=1e-9),
    )
    kw.update(overrides)
    return Claim(**kw)


def strict_json(x) -> str:
    """``json.dumps`` that refuses NaN/Infinity, which are not valid JSON."""
    return json.dumps(x, allow_nan=False)


# --------------------------------------------------------------------------
# Tolerance
# --------------------------------------------------------------------------


class TestTolerance:
    # Values are chosen to be exact in binary so the edges are really edges.
    def test_exactly_at_abs_bound_passes(self) -> None:
        t = Tolerance(abs=0.5)
        assert t.allows(1.5, 1.0)
        assert t.allows(0.5, 1.0)

    def test_just_beyond_abs_bound_fails(self) -> None:
        t = Tolerance(abs=0.5)
        assert not t.allows(math.nextafter(1.5, 2.0), 1.0)
        # 0.5 - 2**-52 keeps 1.0 - p exact (nextafter(0.5, 0) would round back to 0.5)
        assert not t.allows(0.5 - 2**-52, 1.0)

    def test_rel_bound_is_relative_to_recomputed(self) -> None:
        t = Tolerance(rel=0.25)
        assert t.allows(5.0, 4.0)  # |1| <= 0.25 * 4
        assert not t.allows(math.nextafter(5.0, 6.0), 4.0)
        assert t.allows(3.0, 4.0)
        assert not t.allows(math.nextafter(3.0, 2.0), 4.0)
        # the band scales with |recomputed|, not |published|
        assert t.allows(-5.0, -4.0)
        assert not t.allows(4.0, 3.0)  # |1| > 0.25 * 3

    def test_rel_and_abs_add(self) -> None:
        t = Tolerance(rel=0.25, abs=0.5)
        assert t.allows(5.5, 4.0)  # 1.5 <= 0.5 + 1.0
        assert not t.allows(math.nextafter(5.5, 6.0), 4.0)

    def test_zero_tolerance_is_exact(self) -> None:
        t = Tolerance()
        assert t.allows(0.1, 0.1)
        assert not t.allows(0.1, math.nextafter(0.1, 1.0))

    @pytest.mark.parametrize(
        "p, r",
        [(math.nan, 1.0), (1.0, math.nan), (math.nan, math.nan),
         (complex(1, math.nan), 1.0), (1.0, complex(math.nan, 0)), (math.inf, math.inf)],
    )
    def test_nan_never_agrees(self, p, r) -> None:
        assert not Tolerance(rel=1.0, abs=1e9).allows(p, r)

    def test_complex_uses_modulus_of_difference(self) -> None:
        # |(3 + 4j) - 0| = 5: within 5, not within 4.5 even though both parts are.
        assert Tolerance(abs=5.0).allows(3 + 4j, 0)
        assert not Tolerance(abs=4.5).allows(3 + 4j, 0)
        assert Tolerance(abs=1e-6).allows(1 + 2j, complex(1, 2 + 5e-7))
        assert not Tolerance(abs=1e-6).allows(1 + 2j, 1 - 2j)  # conjugates differ
        assert Tolerance(rel=0.5).allows(3 + 4j, 3 + 6.5j)  # 2.5 <= 0.5 * |3+6.5j|

    @pytest.mark.parametrize("part", ["rel", "abs"])
    @pytest.mark.parametrize(
        "bad", [-1e-9, -1.0, math.nan, math.inf, -math.inf, True, False, "0.1", None, 1j],
        ids=["tiny-negative", "negative", "nan", "inf", "-inf", "True", "False", "str", "None", "complex"],
    )
    def test_bad_parts_raise_naming_the_part(self, part: str, bad) -> None:
        other = "abs" if part == "rel" else "rel"
        with pytest.raises(ValueError) as excinfo:
            Tolerance(**{part: bad})
        msg = str(excinfo.value)
        assert re.search(rf"\b{part}\b", msg), msg
        assert not re.search(rf"\b{other}\b", msg), msg

    def test_parts_stored_as_float(self) -> None:
        t = Tolerance(rel=np.float64(0.01), abs=1)
        assert type(t.rel) is float and type(t.abs) is float
        assert t.as_dict() == {"rel": pytest.approx(0.01), "abs": pytest.approx(1.0)}

    def test_str(self) -> None:
        assert str(Tolerance(rel=0.001)) == "0.1 %"
        assert str(Tolerance(abs=0.0005)) == "±0.0005"
        assert str(Tolerance()) == "±0"
        assert str(Tolerance(rel=0.02, abs=0.5)) == "2 % + ±0.5"


# --------------------------------------------------------------------------
# values_agree
# --------------------------------------------------------------------------

TOL = Tolerance(abs=1e-6)


class TestValuesAgree:
    def test_numbers(self) -> None:
        assert values_agree(1.0, 1.0 + 5e-7, TOL)
        assert not values_agree(1.0, 1.0 + 2e-6, TOL)
        assert values_agree(2, 2.0, None)
        assert not values_agree(2, 2.0 + 1e-12, None)  # no tolerance: exact

    def test_lists(self) -> None:
        assert values_agree([1.0, 2.0], [1.0, 2.0 + 5e-7], TOL)
        assert not values_agree([1.0, 2.0], [1.0, 2.1], TOL)
        assert not values_agree([1.0, 2.0], [1.0, 2.0, 3.0], TOL)
        assert not values_agree([1.0, 2.0, 3.0], [1.0, 2.0], TOL)
        assert not values_agree([1.0], [], TOL)
        assert values_agree([], [], TOL)
        assert values_agree([[1.0, 2.0], [3.0]], [[1.0, 2.0], [3.0]], TOL)
        assert not values_agree([[1.0, 2.0], [3.0]], [[1.0, 2.0], [3.5]], TOL)

    def test_tuples_vs_lists(self) -> None:
        assert values_agree((1.0, 2.0), [1.0, 2.0], TOL)
        assert values_agree([1.0, 2.0], (1.0, 2.0), TOL)
        assert not values_agree((1.0, 2.0), [1.0, 2.5], TOL)

    def test_numpy(self) -> None:
        assert values_agree(np.array([1.0, 2.0]), [1.0, 2.0 + 5e-7], TOL)
        assert values_agree([1.0, 2.0], np.array([1.0, 2.0]), TOL)
        assert values_agree(np.array([1.0, 2.0]), np.array([1.0, 2.0]), TOL)
        assert not values_agree(np.array([1.0, 2.0]), np.array([1.0, 2.1]), TOL)
        assert not values_agree(np.array([1.0, 2.0]), np.array([1.0, 2.0, 3.0]), TOL)
        assert values_agree(np.float64(0.5), 0.5, TOL)
        assert values_agree(0.5, np.float32(0.5), TOL)
        assert values_agree(np.array([[1.0, 0.0], [0.0, 1.0]]), [[1, 0], [0, 1]], TOL)

    def test_strings(self) -> None:
        assert values_agree("s^2 + 0.719 s", "s^2 + 0.719 s", None)
        assert not values_agree("s^2 + 0.719 s", "s^2 + 0.72 s", None)
        assert not values_agree("1.0", 1.0, TOL)
        assert not values_agree(1.0, "1.0", TOL)
        assert not values_agree("ab", ["a", "b"], TOL)

    def test_bool_vs_number_is_not_agreement(self) -> None:
        assert not values_agree(True, 1, TOL)
        assert not values_agree(1, True, TOL)
        assert not values_agree(False, 0.0, TOL)
        assert not values_agree(np.True_, 1, TOL)
        assert values_agree(True, True, None)
        assert not values_agree(True, False, None)

    def test_complex_lists(self) -> None:
        poles = [-0.316 + 3.14j, -0.316 - 3.14j]
        assert values_agree(poles, [complex(-0.316, 3.14 + 5e-7), complex(-0.316, -3.14)], TOL)
        assert not values_agree(poles, list(reversed(poles)), TOL)  # order matters
        assert values_agree(np.array(poles), poles, TOL)

    def test_nan_in_a_list_fails(self) -> None:
        assert not values_agree([1.0, math.nan], [1.0, math.nan], Tolerance(abs=1.0))

    def test_unrelated_types_fail(self) -> None:
        assert not values_agree({"a": 1.0}, {"a": 1.0}, TOL)
        assert not values_agree(None, None, TOL)
        assert not values_agree(1.0, [1.0], TOL)


# --------------------------------------------------------------------------
# Claim construction
# --------------------------------------------------------------------------


class TestClaimValidation:
    def test_valid_claim(self) -> None:
        c = make_claim()
        assert c.id == "test.claim.one" and c.verdict == "reproduced"

    @pytest.mark.parametrize(
        "bad_id",
        ["nodot", "Twip.table3.g", "twip.Table3.g", "twip.table 3.g", "", " ", "twip..g",
         ".twip.g", "twip.g.", "twip.table3.g\n", "\ntwip.table3.g", None, 3],
    )
    def test_bad_id(self, bad_id) -> None:
        with pytest.raises(ValueError, match="id"):
            make_claim(id=bad_id)

    def test_unknown_source(self) -> None:
        with pytest.raises(ValueError, match="source") as excinfo:
            make_claim(source="nobody2020")
        assert "cintra2021" in str(excinfo.value)  # lists the allowed keys

    @pytest.mark.parametrize("bad", [None, 2021, "", "Cintra2021", "cintra21", "cintra 2021"])
    def test_bad_source(self, bad) -> None:
        with pytest.raises(ValueError, match="source"):
            make_claim(source=bad)

    @pytest.mark.parametrize("name", ["where", "quantity", "note"])
    @pytest.mark.parametrize("bad", ["", "   ", None], ids=["empty", "blank", "None"])
    def test_empty_text_fields(self, name: str, bad) -> None:
        with pytest.raises(ValueError, match=name) as excinfo:
            make_claim(**{name: bad})
        assert "test.claim.one" in str(excinfo.value)  # names the claim

    def test_unit_must_be_string_but_may_be_empty(self) -> None:
        assert make_claim(unit="").unit == ""
        with pytest.raises(ValueError, match="unit"):
            make_claim(unit=None)

    @pytest.mark.parametrize("bad", ["Reproduced", "agrees", "error", "", None])
    def test_unknown_verdict(self, bad) -> None:
        with pytest.raises(ValueError, match="verdict"):
            make_claim(verdict=bad)

    def test_differs_without_cause(self) -> None:
        with pytest.raises(ValueError, match="cause"):
            make_claim(verdict="differs")

    def test_differs_with_unknown_cause(self) -> None:
        with pytest.raises(ValueError, match="cause") as excinfo:
            make_claim(verdict="differs", cause="sloppiness")
        assert "arithmetic" in str(excinfo.value)

    @pytest.mark.parametrize("cause", CAUSES)
    def test_differs_with_each_known_cause(self, cause: str) -> None:
        assert make_claim(verdict="differs", cause=cause).cause == cause

    @pytest.mark.parametrize("verdict", ["reproduced", "not-checkable"])
    def test_cause_only_with_differs(self, verdict: str) -> None:
        with pytest.raises(ValueError, match="cause"):
            make_claim(verdict=verdict, cause="arithmetic")

    @pytest.mark.parametrize("verdict, cause", [("reproduced", None), ("differs", "typo")])
    def test_recompute_required_unless_not_checkable(self, verdict, cause) -> None:
        with pytest.raises(ValueError, match="recompute"):
            make_claim(verdict=verdict, cause=cause, recompute=None)

    def test_not_checkable_needs_no_recompute(self) -> None:
        c = make_claim(verdict="not-checkable", recompute=None, tolerance=None)
        assert c.recompute is None

    @pytest.mark.parametrize(
        "published", [1.0, 3, 1 + 2j, np.float64(1.0), [1.0, 2.0], ("a", 2.0), np.array([1.0, 2.0])],
        ids=["float", "int", "complex", "np-float", "list", "tuple-with-number", "np-array"],
    )
    def test_numeric_claim_with_recompute_needs_tolerance(self, published) -> None:
        with pytest.raises(ValueError, match="tolerance"):
            make_claim(published=published, tolerance=None)

    def test_non_numeric_claim_needs_no_tolerance(self) -> None:
        c = make_claim(published="s^2 + 1", recompute=lambda: "s^2 + 1", tolerance=None)
        assert c.evaluate().computed_verdict == "reproduced"

    def test_custom_compare_replaces_tolerance(self) -> None:
        c = make_claim(tolerance=None, compare=lambda p, r: True)
        assert c.evaluate().computed_verdict == "reproduced"

    def test_tolerance_must_be_a_tolerance(self) -> None:
        with pytest.raises(ValueError, match="tolerance"):
            make_claim(tolerance=0.001)

    @pytest.mark.parametrize("bad", [0.0039, "lambda: 1", [1.0]])
    def test_non_callable_recompute(self, bad) -> None:
        with pytest.raises(ValueError, match="recompute.*callable"):
            make_claim(recompute=bad)

    def test_non_callable_compare(self) -> None:
        with pytest.raises(ValueError, match="compare"):
            make_claim(compare="equal")

    def test_frozen(self) -> None:
        import dataclasses
        with pytest.raises(dataclasses.FrozenInstanceError):
            make_claim().verdict = "differs"  # type: ignore[misc]


# --------------------------------------------------------------------------
# Source keys
# --------------------------------------------------------------------------


class TestSources:
    def test_book_sources(self) -> None:
        assert SOURCES == ("cintra2021", "teles2019", "course2026")
        assert tuple(registered_sources())[:3] == SOURCES
        for key in SOURCES:
            assert make_claim(source=key).source == key

    def test_registered_source_is_accepted(self) -> None:
        key = register_source("cartpole2099", "A made-up cart-pole report, for the tests")
        assert key == "cartpole2099"
        assert registered_sources()["cartpole2099"] == "A made-up cart-pole report, for the tests"
        c = make_claim(id="cart.eq1.mass", source=key)
        reg = Registry([make_claim(), c])
        assert reg.select(source=key) == [c]
        assert [r.claim.id for r in audit_table(source=key, registry=reg).results] == ["cart.eq1.mass"]
        # registering it again with the same citation is harmless; the book's sources stay three
        assert register_source(key, "A made-up cart-pole report, for the tests") == key
        assert SOURCES == ("cintra2021", "teles2019", "course2026")

    def test_unregistered_source_is_refused(self) -> None:
        with pytest.raises(ValueError, match="source") as excinfo:
            make_claim(source="neverregistered2099")
        assert "register_source" in str(excinfo.value)
        with pytest.raises(ValueError, match="source"):
            small_registry().select(source="neverregistered2099")

    @pytest.mark.parametrize("bad", ["", "Smith2024", "smith", "smith24", "smith2024ab", "2024",
                                     "smith_2024", None, 2024])
    def test_bad_key(self, bad) -> None:
        with pytest.raises(ValueError, match="source key"):
            register_source(bad, "a citation")

    @pytest.mark.parametrize("bad", ["", "   ", None])
    def test_citation_required(self, bad) -> None:
        with pytest.raises(ValueError, match="citation"):
            register_source("smith2098", bad)
        assert "smith2098" not in registered_sources()

    def test_conflicting_citation(self) -> None:
        with pytest.raises(ValueError, match="cintra2021.*already registered"):
            register_source("cintra2021", "someone else's thesis")
        assert registered_sources()["cintra2021"].startswith("Cintra (2021)")

    def test_registered_sources_is_a_copy(self) -> None:
        registered_sources()["fake2000"] = "not really"
        assert "fake2000" not in registered_sources()


# --------------------------------------------------------------------------
# Claim.evaluate
# --------------------------------------------------------------------------


class TestEvaluate:
    def test_reproduced_within_tolerance(self) -> None:
        r = make_claim(published=0.0039, recompute=lambda: 0.0039118,
                       tolerance=Tolerance(abs=0.00005)).evaluate()
        assert r.computed_verdict == "reproduced"
        assert r.recomputed == pytest.approx(0.0039118)
        assert r.agrees and r.error is None

    def test_differs_outside_tolerance(self) -> None:
        c = make_claim(published=0.0039, recompute=lambda: 0.0022118,
                       tolerance=Tolerance(abs=0.00005), verdict="differs", cause="model")
        r = c.evaluate()
        assert r.computed_verdict == "differs"
        assert r.recomputed == pytest.approx(0.0022118)
        assert r.agrees

    def test_disagreement_with_asserted_verdict(self) -> None:
        r = make_claim(recompute=lambda: 2.0).evaluate()
        assert r.computed_verdict == "differs"
        assert not r.agrees

    def test_not_checkable(self) -> None:
        r = make_claim(verdict="not-checkable", recompute=None, tolerance=None).evaluate()
        assert r.computed_verdict == "not-checkable"
        assert r.recomputed is None and r.agrees
        assert r.as_dict()["recomputed"] is None

    def test_not_checkable_claim_with_a_recompute_is_checked(self) -> None:
        r = make_claim(verdict="not-checkable").evaluate()
        assert r.computed_verdict == "reproduced" and not r.agrees

    def test_recompute_that_raises(self) -> None:
        def boom() -> float:
            raise ZeroDivisionError("omega_n is zero")

        r = make_claim(recompute=boom).evaluate()  # must not raise
        assert r.computed_verdict == "error"
        assert r.agrees is False
        assert r.recomputed is None
        assert "ZeroDivisionError" in r.error and "omega_n is zero" in r.error
        d = r.as_dict()
        assert "ZeroDivisionError" in d["note"] and "omega_n is zero" in d["note"]
        assert d["note"].startswith("a note")
        strict_json(d)

    def test_compare_that_raises_is_an_error(self) -> None:
        def bad_compare(p, r):
            raise TypeError("cannot compare")

        r = make_claim(compare=bad_compare).evaluate()
        assert r.computed_verdict == "error" and "cannot compare" in r.error

    def test_custom_compare_is_used(self) -> None:
        seen = []

        def compare(p, r):
            seen.append((p, r))
            return r == p.upper()

        c = make_claim(published="abc", recompute=lambda: "ABC", tolerance=None, compare=compare)
        assert c.evaluate().computed_verdict == "reproduced"
        assert seen == [("abc", "ABC")]
        # a compare that says no wins over a tolerance that would say yes
        c2 = make_claim(recompute=lambda: 1.0, compare=lambda p, r: False)
        assert c2.evaluate().computed_verdict == "differs"

    def test_recompute_runs_at_each_evaluation(self) -> None:
        calls = []
        c = make_claim(recompute=lambda: calls.append(1) or 1.0)
        c.evaluate()
        c.evaluate()
        assert len(calls) == 2


# --------------------------------------------------------------------------
# Registry
# --------------------------------------------------------------------------


def small_registry() -> Registry:
    return Registry([
        make_claim(id="twip.table3.g"),
        make_claim(id="twip.table3.m_p"),
        make_claim(id="twip.eq62.uniform_rectangle"),
        make_claim(id="twipx.other.one"),
        make_claim(id="prop.s31.c", source="teles2019"),
    ])


class TestRegistry:
    def test_len_iter_contains(self) -> None:
        reg = small_registry()
        assert len(reg) == 5
        assert [c.id for c in reg][:2] == ["twip.table3.g", "twip.table3.m_p"]  # insertion order
        assert "prop.s31.c" in reg and "prop.s31" not in reg

    def test_duplicate_id(self) -> None:
        reg = small_registry()
        with pytest.raises(ValueError, match=r"duplicate.*twip\.table3\.g"):
            reg.add(make_claim(id="twip.table3.g", quantity="another"))
        with pytest.raises(ValueError, match="duplicate"):
            Registry([make_claim(), make_claim()])

    def test_add_rejects_non_claims(self) -> None:
        with pytest.raises(ValueError):
            Registry().add({"id": "a.b"})  # type: ignore[arg-type]

    def test_select_by_source(self) -> None:
        reg = small_registry()
        assert [c.id for c in reg.select(source="teles2019")] == ["prop.s31.c"]
        assert len(reg.select(source="cintra2021")) == 4
        assert len(reg.select()) == 5

    def test_select_unknown_source(self) -> None:
        with pytest.raises(ValueError, match="source"):
            small_registry().select(source="nobody")

    @pytest.mark.parametrize(
        "prefix, expected",
        [
            ("twip", ["twip.table3.g", "twip.table3.m_p", "twip.eq62.uniform_rectangle"]),
            ("twip.", ["twip.table3.g", "twip.table3.m_p", "twip.eq62.uniform_rectangle"]),
            ("twip.table3", ["twip.table3.g", "twip.table3.m_p"]),
            ("twip.table", []),  # whole dotted segments only
            ("twip.table3.g", ["twip.table3.g"]),  # a full id selects itself
            ("twip.table3.m", []),
            ("tw", []),
            ("twipx", ["twipx.other.one"]),
            ("prop.s31", ["prop.s31.c"]),
        ],
    )
    def test_select_by_prefix(self, prefix: str, expected: list[str]) -> None:
        assert [c.id for c in small_registry().select(prefix=prefix)] == expected

    def test_select_by_several_prefixes(self) -> None:
        ids = [c.id for c in small_registry().select(prefix=("twip.eq62", "prop"))]
        assert ids == ["twip.eq62.uniform_rectangle", "prop.s31.c"]

    @pytest.mark.parametrize("bad", ["", ".", "  "])
    def test_select_rejects_empty_prefix(self, bad: str) -> None:
        with pytest.raises(ValueError, match="prefix"):
            small_registry().select(prefix=bad)

    def test_select_by_source_and_prefix(self) -> None:
        reg = small_registry()
        assert reg.select(source="teles2019", prefix="twip") == []
        assert [c.id for c in reg.select(source="cintra2021", prefix="twip.eq62")] == [
            "twip.eq62.uniform_rectangle"]

    def test_get(self) -> None:
        reg = small_registry()
        assert reg.get("prop.s31.c").source == "teles2019"
        with pytest.raises(KeyError, match="nope.nothing"):
            reg.get("nope.nothing")

    def test_table_filters_verdicts(self) -> None:
        reg = Registry([make_claim(id="a.ok"), make_claim(id="a.bad", recompute=lambda: 5.0)])
        t = audit_table(verdicts=["differs"], registry=reg)
        assert [r.claim.id for r in t.results] == ["a.bad"]
        assert [r.claim.id for r in reg.evaluate(prefix="a")] == ["a.ok", "a.bad"]
        assert [r.claim.id for r in audit_table(verdicts=[], registry=reg).results] == []

    @pytest.mark.parametrize("bad", [["agrees"], ["differs", "Reproduced"], "differs"])
    def test_table_rejects_unknown_verdicts(self, bad) -> None:
        reg = Registry([make_claim(id="a.ok")])
        with pytest.raises(ValueError, match="verdicts"):
            audit_table(verdicts=bad, registry=reg)

    def test_table_selects_like_the_registry(self) -> None:
        reg = small_registry()
        for select in ({}, {"source": "teles2019"}, {"prefix": "twip.table3"},
                       {"source": "cintra2021", "prefix": ("twip.eq62", "prop")}):
            t = audit_table(registry=reg, **select)
            assert [r.claim.id for r in t.results] == [c.id for c in reg.select(**select)]
        with pytest.raises(ValueError, match="source"):
            audit_table(source="nobody", registry=reg)

    def test_registry_has_no_view(self) -> None:
        # rendering lives in coursekit.views.audit, not in the claims core
        assert not hasattr(Registry, "table")


# --------------------------------------------------------------------------
# AuditTable
# --------------------------------------------------------------------------


def mixed_table() -> AuditTable:
    reg = Registry([
        make_claim(id="t.rep", published=2.0, recompute=lambda: 2.0),
        make_claim(id="t.dif", published=2.0, recompute=lambda: 3.0,
                   verdict="differs", cause="arithmetic"),
        make_claim(id="t.nc", verdict="not-checkable", recompute=None),
        make_claim(id="t.drift", published=2.0, recompute=lambda: 2.5),  # asserted reproduced
    ])
    return audit_table(registry=reg)


class TestAuditTable:
    def test_to_text_exactly(self) -> None:
        reg = Registry([
            make_claim(id="t.a", where="Eq. (1)", quantity="mass", published=0.0039,
                       recompute=lambda: 0.00391176, unit="kg", tolerance=Tolerance(abs=5e-5)),
            make_claim(id="t.long.name", source="teles2019", where="Table 2", quantity="poles",
                       published=[-1 + 2j, -1 - 2j], recompute=lambda: [-1 + 2.5j, -1 - 2.5j],
                       unit="1/s", tolerance=Tolerance(abs=0.01), verdict="differs", cause="typo",
                       note="see the text"),
        ])
        # column widths by hand: the longest cell or header of each column
        widths = (11, 18, 8, 18, 22, 4, 10, 5)

        def line(*cells: str) -> str:
            return "  ".join(c.ljust(w) for c, w in zip(cells, widths)).rstrip()

        assert audit_table(registry=reg).to_text().splitlines() == [
            line("id", "where", "quantity", "published", "recomputed", "unit", "verdict", "cause"),
            line(*("-" * w for w in widths)),
            line("t.a", "cintra2021 Eq. (1)", "mass", "0.0039", "0.003912", "kg", "reproduced", ""),
            line("t.long.name", "teles2019 Table 2", "poles", "[-1 + 2j, -1 - 2j]",
                 "[-1 + 2.5j, -1 - 2.5j]", "1/s", "differs", "typo"),
            "",
            "2 claims: 1 reproduced, 1 differs, 0 not-checkable; all verdicts agree with the text",
        ]

    def test_to_text_contains_every_id_and_summary(self) -> None:
        t = mixed_table()
        text = t.to_text()
        for cid in ("t.rep", "t.dif", "t.nc", "t.drift"):
            assert cid in text
        assert text.splitlines()[-1] == t.summary()
        assert repr(t) == text

    def test_summary_counts(self) -> None:
        t = mixed_table()
        assert t.counts() == {"reproduced": 1, "differs": 2, "not-checkable": 1}
        assert t.summary() == (
            "4 claims: 1 reproduced, 2 differs, 1 not-checkable; 1 verdict(s) DISAGREE with the text"
        )

    def test_all_agree_and_disagreements(self) -> None:
        t = mixed_table()
        assert t.all_agree is False
        assert [r.claim.id for r in t.disagreements] == ["t.drift"]
        good = AuditTable([r for r in t.results if r.claim.id != "t.drift"])
        assert good.all_agree is True
        assert good.summary().endswith("all verdicts agree with the text")

    def test_disagreeing_row_shows_asserted(self) -> None:
        t = mixed_table()
        rows = {row["id"]: row for row in t.rows()}
        assert rows["t.drift"]["verdict"] == "differs (asserted reproduced)"
        assert rows["t.rep"]["verdict"] == "reproduced"
        assert rows["t.dif"]["cause"] == "arithmetic"
        drift_line = next(line for line in t.to_text().splitlines() if line.startswith("t.drift"))
        assert "(asserted reproduced)" in drift_line

    def test_error_rows_are_counted(self) -> None:
        t = audit_table(registry=Registry([make_claim(id="e.x", recompute=lambda: 1 / 0)]))
        assert t.counts()["error"] == 1
        assert "1 error" in t.summary()
        row = t.rows()[0]
        assert "error (asserted reproduced)" == row["verdict"]
        assert "ZeroDivisionError" in row["note"]

    def test_long_ids_are_not_truncated(self) -> None:
        long_id = "ctrl.chapter5.lead_lag.closed_loop_overshoot_percent"
        assert len(long_id) > 40
        text = audit_table(registry=Registry([make_claim(id=long_id)])).to_text()
        assert long_id in text

    def test_repr_html_escapes(self) -> None:
        reg = Registry([make_claim(id="h.x", note="<script>alert('x')</script> & <b>",
                                   quantity="a < b")])
        html_ = audit_table(registry=reg)._repr_html_()
        assert "<script>" not in html_
        assert "&lt;script&gt;" in html_
        assert "&amp; &lt;b&gt;" in html_
        assert "a &lt; b" in html_
        assert "<code>h.x</code>" in html_
        assert 'class="verdict-reproduced"' in html_

    def test_repr_html_marks_disagreements(self) -> None:
        html_ = mixed_table()._repr_html_()
        assert 'class="verdict-differs verdict-disagrees"' in html_
        assert html_.count("<tr") == 5  # header + 4 rows
        assert "DISAGREE" in html_


class TestFormatValue:
    @pytest.mark.parametrize(
        "value, digits, text",
        [
            (None, 4, "—"),
            (True, 4, "True"),
            ("Eq. (62)", 4, "Eq. (62)"),
            (0.0, 4, "0"),
            (-0.0, 4, "0"),
            (0.00391176, 4, "0.003912"),
            (0.00391176, 6, "0.00391176"),
            (123456.7, 4, "1.235e+05"),
            (3, 4, "3"),
            (np.float64(9.80665), 4, "9.807"),
            (1 - 2.5j, 4, "1 - 2.5j"),
            (complex(-0.316, 3.1), 3, "-0.316 + 3.1j"),
            (np.array([1.0, 0.5]), 4, "[1, 0.5]"),
            ((1.0, "x", [2.0]), 4, "[1, x, [2]]"),
            ({"a": 1}, 4, "{'a': 1}"),
        ],
    )
    def test_text(self, value, digits: int, text: str) -> None:
        assert format_value(value, digits=digits) == text


# --------------------------------------------------------------------------
# ClaimResult.as_dict and to_jsonable
# --------------------------------------------------------------------------


class TestJsonContract:
    def test_fields_constant_matches_design(self) -> None:
        assert list(FIELDS) == CONTRACT_FIELDS

    def test_as_dict_keys_in_order(self) -> None:
        d = make_claim().evaluate().as_dict()
        assert list(d) == CONTRACT_FIELDS
        assert d["tolerance"] == {"rel": 0.0, "abs": pytest.approx(1e-9)}
        assert d["verdict"] == "reproduced" and d["cause"] is None

    def test_as_dict_reports_computed_verdict(self) -> None:
        d = make_claim(recompute=lambda: 9.0).evaluate().as_dict()
        assert d["verdict"] == "differs"
        assert d["recomputed"] == pytest.approx(9.0)

    def test_as_dict_with_complex_and_numpy_values(self) -> None:
        c = make_claim(
            published=[-0.316 + 3.14j, -0.316 - 3.14j],
            recompute=lambda: np.roots([1.0, 0.632, 9.998]),
            tolerance=Tolerance(abs=0.01),
        )
        d = c.evaluate().as_dict()
        text = strict_json(d)
        back = json.loads(text)
        assert back["published"] == [{"re": -0.316, "im": 3.14}, {"re": -0.316, "im": -3.14}]
        assert len(back["recomputed"]) == 2
        assert back["recomputed"][0]["re"] == pytest.approx(-0.316, abs=1e-12)
        assert back["recomputed"][0]["im"] == pytest.approx(math.sqrt(9.998 - 0.316**2), rel=1e-9)

    def test_as_dict_with_numpy_scalars(self) -> None:
        c = make_claim(published=np.float64(0.5), recompute=lambda: np.float32(0.5))
        back = json.loads(strict_json(c.evaluate().as_dict()))
        assert back["published"] == 0.5 and back["recomputed"] == 0.5

    def test_as_dict_with_nan_recomputed(self) -> None:
        c = make_claim(recompute=lambda: math.nan)
        d = c.evaluate().as_dict()
        assert d["verdict"] == "differs"
        assert d["recomputed"] == "nan"
        strict_json(d)

    @pytest.mark.parametrize(
        "value, expected",
        [
            (1 + 2j, {"re": 1.0, "im": 2.0}),
            (np.complex128(-1.5 - 0.5j), {"re": -1.5, "im": -0.5}),
            (math.nan, "nan"),
            (math.inf, "inf"),
            (-math.inf, "-inf"),
            (np.float64("nan"), "nan"),
            (0.25, 0.25),
            (3, 3),
            (np.int64(3), 3),
            (True, True),
            (None, None),
            ("Eq. (62)", "Eq. (62)"),
            (np.array([1.0, 2.0]), [1.0, 2.0]),
            ((1.0, math.nan), [1.0, "nan"]),
            ({"a": 1j}, {"a": {"re": 0.0, "im": 1.0}}),
        ],
    )
    def test_to_jsonable(self, value, expected) -> None:
        out = to_jsonable(value)
        assert out == expected
        strict_json(out)

    def test_to_jsonable_types(self) -> None:
        assert type(to_jsonable(3)) is int
        assert type(to_jsonable(np.float64(0.5))) is float
        assert type(to_jsonable(True)) is bool

    def test_to_jsonable_complex_with_nan_parts_is_valid_json(self) -> None:
        # NaN floats become strings; the parts of a complex number must too.
        out = to_jsonable(complex(math.nan, 1.0))
        strict_json(out)
        assert out == {"re": "nan", "im": 1.0}


# --------------------------------------------------------------------------
# The default registry
# --------------------------------------------------------------------------

# The sources' own labels, as printed (appendices keep the thesis's Portuguese "Apêndice").
LABEL = (r"(Table \d+|Eqs?\. \(\d+(\.\d+)?\)(-\(\d+(\.\d+)?\))?|Figs?\. \d+(-\d+)?"
         r"|Figures? \d+(-\d+)?|Sections? \d+(\.\d+)*(-\d+(\.\d+)*)?|Apêndice [IVXL]+)")
WHERE_RE = re.compile(rf"^{LABEL}(, {LABEL})*$")


@pytest.fixture(scope="module")
def registry() -> Registry:
    return default_registry()


@pytest.fixture(scope="module")
def results(registry) -> dict[str, ClaimResult]:
    return {r.claim.id: r for r in registry.evaluate()}


class TestDefaultRegistry:
    def test_is_cached_registry(self, registry) -> None:
        assert isinstance(registry, Registry)
        assert default_registry() is registry
        assert registry_mod.default_registry() is registry

    def test_ids_unique(self, registry) -> None:
        ids = [c.id for c in registry]
        assert len(ids) == len(set(ids)) == len(registry)
        assert len(ids) >= 23

    def test_every_computed_verdict_agrees(self, registry, results) -> None:
        bad = {cid: (r.claim.verdict, r.computed_verdict, r.error)
               for cid, r in results.items() if not r.agrees}
        assert bad == {}
        assert audit_table().all_agree

    def test_every_verdict_is_a_contract_verdict(self, results) -> None:
        assert {r.computed_verdict for r in results.values()} <= set(VERDICTS)
        assert {r.claim.source for r in results.values()} <= set(SOURCES)

    @pytest.mark.parametrize(
        "cid, verdict, cause",
        [
            ("twip.table3.g", "reproduced", None),
            ("twip.table3.j_p", "reproduced", None),
            ("twip.eq62.uniform_rectangle", "differs", "model"),
            ("twip.table3.j_r", "reproduced", None),
            ("twip.table3.m_p", "not-checkable", None),
            ("prop.s31.j", "reproduced", None),
            ("prop.s31.c", "differs", "arithmetic"),
            ("prop.s31.g_s_damping", "differs", "inconsistent-data"),
            ("prop.s31.g_s_stiffness", "reproduced", None),
            ("prop.s31.g_s_gain", "reproduced", None),
            ("prop.s31.k", "not-checkable", None),
            ("prop.eq9.damping_coefficient", "reproduced", None),
            ("prop.eq9.stiffness_coefficient", "reproduced", None),
        ],
    )
    def test_specific_verdicts(self, results, cid: str, verdict: str, cause) -> None:
        r = results[cid]
        assert r.claim.verdict == verdict
        assert r.computed_verdict == verdict
        assert r.claim.cause == cause

    @pytest.mark.parametrize(
        "cid, published, recomputed, rel",
        [
            ("twip.table3.j_p", 0.0039, 0.850 * (0.075 + 0.160) ** 2 / 12, 1e-9),
            ("twip.table3.j_p", 0.0039, 0.0039118, 2e-5),
            ("twip.eq62.uniform_rectangle", 0.0039, 0.0022118, 2e-5),
            ("twip.table3.j_r", 0.0000928, 0.116 * 0.040**2 / 2, 1e-9),
            ("twip.table3.g", 9.807, 9.80665, 1e-12),
            ("prop.s31.j", 0.00498, 0.0049801, 2e-5),
            ("prop.s31.c", 0.00349, 0.003581, 1e-4),
            ("prop.s31.g_s_damping", 0.632, 0.71906, 1e-5),
            ("prop.eq9.damping_coefficient", 0.719, 2 * 0.1137 * 3.1621, 1e-12),
            ("prop.eq9.stiffness_coefficient", 9.998, 3.1621**2, 1e-12),
            ("prop.s31.g_s_gain", 1.3088, 1.3072, 5e-5),
        ],
    )
    def test_published_and_recomputed_values(self, results, cid, published, recomputed, rel) -> None:
        r = results[cid]
        assert r.claim.published == pytest.approx(published, rel=1e-12)
        assert r.recomputed == pytest.approx(recomputed, rel=rel)

    @pytest.mark.parametrize(
        "cid, value",
        [("twip.table3.m_p", 0.850), ("twip.table3.r_wheel", 0.040), ("twip.table3.m_r", 0.116),
         ("twip.table3.h_height", 0.160), ("twip.table3.l_width", 0.075), ("twip.table3.l_com", 0.045),
         ("prop.s31.m", 1.8e-2), ("prop.s31.l_arm", 0.282), ("prop.s31.omega_n", 3.1621),
         ("prop.s31.zeta", 0.1137), ("prop.s31.k", 0.00651), ("prop.s31.g", 9.81)],
    )
    def test_measured_values_are_the_printed_ones(self, registry, cid: str, value: float) -> None:
        assert registry.get(cid).published == pytest.approx(value, rel=1e-12)

    def test_differs_claims_miss_by_more_than_tolerance(self, results) -> None:
        c = results["prop.s31.c"]
        assert abs(c.claim.published - c.recomputed) > c.claim.tolerance.abs
        # 2.6 % above the printed value, as the note says
        assert c.recomputed / c.claim.published - 1 == pytest.approx(0.026, abs=0.001)

    def test_cintra_where_labels(self, registry) -> None:
        wheres = [c.where for c in registry.select(source="cintra2021")]
        assert wheres  # there are some
        assert "Table 3" in wheres and "Eq. (62)" in wheres
        for where in wheres:
            assert WHERE_RE.match(where), where

    def test_teles_where_labels(self, registry) -> None:
        for c in registry.select(source="teles2019"):
            assert WHERE_RE.match(c.where), c.where
        assert registry.get("prop.s31.k").where == "Section 3.1, Eq. (3.1)"

    def test_every_claim_serialises(self, results) -> None:
        for r in results.values():
            d = r.as_dict()
            assert list(d) == CONTRACT_FIELDS
            strict_json(d)

    def test_errata_are_the_differing_claims(self, registry, results) -> None:
        table = errata()
        expected = [cid for cid, r in results.items() if r.computed_verdict == "differs"]
        assert [r.claim.id for r in table.results] == expected
        assert expected and all(registry.get(cid).cause for cid in expected)
        assert "twip.eq62.uniform_rectangle" in expected and "twip.table3.g" not in expected

    def test_source_summaries(self, registry) -> None:
        lines = source_summaries().splitlines()
        assert [line.split(":")[0] for line in lines] == list(SOURCES)
        for source, line in zip(SOURCES, lines):
            n = len(registry.select(source=source))
            assert line.startswith(f"{source}: {n} claims: ")
            assert line.endswith("; all verdicts agree with the text")

    def test_text_table_of_the_registry(self, registry) -> None:
        t = audit_table()
        text = t.to_text()
        for c in registry:
            assert c.id in text
        n = len(registry)
        counts = t.counts()
        assert sum(counts.values()) == n
        assert t.summary().startswith(f"{n} claims: ")
        for verdict in VERDICTS:
            assert counts[verdict] == sum(c.verdict == verdict for c in registry)


# --------------------------------------------------------------------------
# The shared store of evaluated claims (coursekit.claimsets.registry)
# --------------------------------------------------------------------------


class TestResultStore:
    def _counting(self, value=1.0):
        calls = []

        def recompute():
            calls.append(1)
            return value
        return calls, recompute

    def test_a_second_process_reads_instead_of_computing(self, tmp_path) -> None:
        calls, recompute = self._counting()
        first = Registry([make_claim(recompute=recompute)], store=registry_mod.DiskResultStore(tmp_path, "k"))
        r1 = first.evaluate()[0]
        # a new store on the same folder is what another process sees
        second = Registry([make_claim(recompute=recompute)], store=registry_mod.DiskResultStore(tmp_path, "k"))
        r2 = second.evaluate()[0]
        assert calls == [1]
        assert r2.as_dict() == r1.as_dict() and r2.computed_verdict == "reproduced"

    def test_another_key_or_claim_computes_again(self, tmp_path) -> None:
        calls, recompute = self._counting()
        Registry([make_claim(recompute=recompute)], store=registry_mod.DiskResultStore(tmp_path, "k")).evaluate()
        Registry([make_claim(recompute=recompute)], store=registry_mod.DiskResultStore(tmp_path, "k2")).evaluate()
        assert calls == [1, 1]

    def test_a_failed_recomputation_is_not_stored(self, tmp_path) -> None:
        def boom():
            raise RuntimeError("no")
        store = registry_mod.DiskResultStore(tmp_path, "k")
        assert Registry([make_claim(recompute=boom)], store=store).evaluate()[0].computed_verdict == "error"
        assert not list(tmp_path.rglob("*.pickle"))
        calls, recompute = self._counting()
        assert Registry([make_claim(recompute=recompute)], store=store).evaluate()[0].agrees
        assert calls == [1]

    def test_a_damaged_entry_is_computed_again(self, tmp_path) -> None:
        calls, recompute = self._counting()
        store = registry_mod.DiskResultStore(tmp_path, "k")
        Registry([make_claim(recompute=recompute)], store=store).evaluate()
        (entry,) = tmp_path.rglob("*.pickle")
        entry.write_bytes(b"not a pickle")
        Registry([make_claim(recompute=recompute)], store=registry_mod.DiskResultStore(tmp_path, "k")).evaluate()
        assert calls == [1, 1]

    def test_the_key_follows_the_code_and_the_libraries(self) -> None:
        import control
        import numpy

        from coursekit.models.diskcache import source_fingerprint

        key = registry_mod.results_key()
        assert source_fingerprint("coursekit.claimsets.registry") in key
        assert f"numpy {numpy.__version__}" in key and f"control {control.__version__}" in key

    def test_no_cache_means_no_store(self, monkeypatch) -> None:
        monkeypatch.setenv("COURSEKIT_NO_CACHE", "1")
        assert registry_mod._store() is None

    def test_every_stored_result_is_what_a_fresh_evaluation_gives(self, results) -> None:
        """The registry's results (read from the store when another process computed them)
        are those of the claims computed here again, for a sample across the chapters."""
        ids = sorted(results)[:: max(1, len(results) // 25)]
        for cid in ids:
            fresh = results[cid].claim.evaluate()
            assert fresh.computed_verdict == results[cid].computed_verdict, cid
            assert strict_json(fresh.as_dict()) == strict_json(results[cid].as_dict()), cid


def test_every_audit_table_says_what_its_columns_hold():
    """Issue 21, item 4: the table names what published, recomputed and verdict mean, and how a list
    and a bound are shown, above its rows."""
    from coursekit.views.audit import COLUMN_LEGEND, audit_table

    html_text = audit_table(prefix="twip.plaus")._repr_html_()
    legend = html_text.index('class="audit-legend"')
    assert legend < html_text.index("<table")
    for word in ("published:", "recomputed:", "verdict:", "a list names each of its values", "bound"):
        assert word in COLUMN_LEGEND


def _plain_numbers(value: object) -> bool:
    return (isinstance(value, (list, tuple)) and len(value) > 1
            and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value))


def test_every_list_of_numbers_in_an_audit_table_is_named():
    """Issue 21, item 4: a claim whose published value is a list of plain numbers names each entry,
    so an audit row reads "K_PD = 1.78; z_c = 5.33", not "[1.78, 5.33]"; a set of poles (complex)
    or a matrix (nested lists) keeps its list form."""
    from coursekit.claimsets.registry import default_registry
    from coursekit.views.audit import audit_table

    unnamed = [c.id for c in default_registry() if _plain_numbers(c.published) and not c.labels]
    assert unnamed == []
    row = next(r for r in audit_table(prefix="twip.eq78").rows() if r["id"] == "twip.eq78")
    assert row["published"].startswith("K_PD = 1.7846; z_c = 5.3277"), row["published"]
    assert "K_PD = 1.785" in row["recomputed"], row["recomputed"]


def test_labels_must_match_the_published_values():
    with pytest.raises(ValueError, match="labels has 1 names for 2 published"):
        Claim(id="x.y", source="cintra2021", where="Eq. (1)", quantity="q", published=[1.0, 2.0], unit="",
              verdict="reproduced", note="n", recompute=lambda: [1.0, 2.0], tolerance=Tolerance(rel=1e-3),
              labels=("a",))
    with pytest.raises(ValueError, match="labels must be a tuple"):
        Claim(id="x.y", source="cintra2021", where="Eq. (1)", quantity="q", published=[1.0, 2.0], unit="",
              verdict="reproduced", note="n", recompute=lambda: [1.0, 2.0], tolerance=Tolerance(rel=1e-3),
              labels=["a", "b"])
