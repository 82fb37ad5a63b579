"""Tests for the command line, ``python -m coursekit audit``.

A real process (``sys.executable -m coursekit``, the way the Makefile and CI call it)
checks what only a process shows: the entry point, the exit status reaching the shell
(0 for the full audit, 2 for a selection that matches nothing), stdout and stderr kept
apart, the text of the full audit and JSON with non-ASCII text, as printed through a
real stdout (its encoding). Each run imports the package and audits in a fresh
interpreter, so there is one per behaviour; the rest (the full JSON's content,
filters, bad usage, ``--help``, ``--version``) is checked in-process through
:func:`coursekit.__main__.main` with ``capsys``, where argparse's exits arrive as
``SystemExit``. Exit status 1 (a computed
verdict that disagrees with the book) can only be provoked in-process, by swapping in
a registry with a drifting claim.
"""

from __future__ import annotations

import functools
import json
import subprocess
import sys

import pytest

import coursekit
import coursekit.__main__ as cli
from coursekit.claims import SOURCES, Claim, Registry, Tolerance
from coursekit.claimsets.registry import default_registry
from coursekit.views.audit import audit_table

CONTRACT_FIELDS = [
    "id", "source", "where", "quantity", "published", "recomputed",
    "unit", "tolerance", "verdict", "cause", "note",
]
VERDICTS = {"reproduced", "differs", "not-checkable"}


@functools.lru_cache(maxsize=None)
def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    """Run the CLI once per distinct argument list (a full audit takes seconds)."""
    return subprocess.run(
        [sys.executable, "-m", "coursekit", *args],
        capture_output=True, text=True, timeout=120, encoding="utf-8",
    )


def run_main(capsys, *args: str) -> tuple[int, str, str]:
    """Call ``main`` in-process; argparse errors come back as their exit code."""
    try:
        code = cli.main(list(args))
    except SystemExit as exc:  # argparse: --help, --version, bad usage
        code = exc.code if isinstance(exc.code, int) else 1
    out, err = capsys.readouterr()
    return code, out, err


_FULL_AUDITS: dict[tuple[str, ...], tuple[int, str, str]] = {}


def run_main_on_the_registry(capsys, *args: str) -> tuple[int, str, str]:
    """:func:`run_main` with the real registry, once per distinct argument list (each full
    audit recomputes every claim; the tests that swap the registry call run_main)."""
    if args not in _FULL_AUDITS:
        _FULL_AUDITS[args] = run_main(capsys, *args)
    return _FULL_AUDITS[args]


def registry_ids(**select) -> list[str]:
    return [c.id for c in default_registry().select(**select)]


# --------------------------------------------------------------------------
# The real registry, in a subprocess
# --------------------------------------------------------------------------


@functools.lru_cache(maxsize=1)
def audit_subprocess() -> subprocess.CompletedProcess[str]:
    """``python -m coursekit audit`` once per test run (it recomputes every claim)."""
    return run_cli("audit")


class TestSubprocess:
    def test_audit_table(self) -> None:
        proc = audit_subprocess()
        assert proc.returncode == 0, proc.stderr
        assert "twip.table3.j_p" in proc.stdout
        n = len(default_registry())
        last = proc.stdout.rstrip("\n").splitlines()[-1]
        assert last.startswith(f"{n} claims: ")
        assert last.endswith("all verdicts agree with the text")
        assert "DISAGREES" not in proc.stderr

    def test_audit_text_is_the_audit_table(self) -> None:
        proc = audit_subprocess()
        assert proc.stdout == audit_table().to_text() + "\n"

    def test_json_through_a_real_stdout(self) -> None:
        # twip.eq102's claims carry non-ASCII text (the JSON is written with ensure_ascii=False)
        proc = run_cli("audit", "--json", "--prefix", "twip.eq102")
        assert proc.returncode == 0, proc.stderr
        data = json.loads(proc.stdout, parse_constant=_reject_constant)
        assert [o["id"] for o in data] == registry_ids(prefix="twip.eq102")
        assert all(list(o) == CONTRACT_FIELDS and o["verdict"] in VERDICTS for o in data)
        assert any(ord(c) > 127 for c in proc.stdout), "no non-ASCII text to check the encoding on"
        assert proc.stdout == json.dumps(data, indent=2, ensure_ascii=False) + "\n"


    def test_prefix_matching_nothing_exits_2(self) -> None:
        # main's own return value (not an argparse exit) reaches the shell
        proc = run_cli("audit", "--prefix", "nothing.here")
        assert proc.returncode == 2
        assert "no claims match" in proc.stderr
        assert proc.stdout == ""


def _reject_constant(name: str):
    raise ValueError(f"invalid JSON constant {name}")


# --------------------------------------------------------------------------
# The real registry, in-process
# --------------------------------------------------------------------------


class TestMain:
    def test_audit_table(self, capsys) -> None:
        code, out, err = run_main_on_the_registry(capsys, "audit")
        assert code == 0, err
        assert "twip.table3.j_p" in out
        assert audit_table().summary() in out
        for cid in registry_ids():
            assert cid in out

    def test_filtered_text_is_the_audit_table(self, capsys) -> None:
        code, out, err = run_main(capsys, "audit", "--source", "teles2019", "--prefix", "prop.eq9")
        assert code == 0, err
        assert out == audit_table(source="teles2019", prefix="prop.eq9").to_text() + "\n"

    def test_source_choices_are_the_book_sources(self, capsys) -> None:
        code, out, _ = run_main(capsys, "audit", "--help")
        assert code == 0
        assert "{" + ",".join(SOURCES) + "}" in out

    def test_audit_json(self, capsys) -> None:
        code, out, err = run_main_on_the_registry(capsys, "audit", "--json")
        assert code == 0, err
        data = json.loads(out, parse_constant=_reject_constant)
        assert isinstance(data, list) and data
        assert [list(o) for o in data] == [CONTRACT_FIELDS] * len(data)
        assert [o["id"] for o in data] == registry_ids()
        assert {o["verdict"] for o in data} <= VERDICTS

    def test_audit_json_values(self, capsys) -> None:
        data = {o["id"]: o for o in json.loads(run_main_on_the_registry(capsys, "audit", "--json")[1])}
        jp = data["twip.table3.j_p"]
        assert jp["source"] == "cintra2021" and jp["where"] == "Table 3"
        assert jp["published"] == pytest.approx(0.0039)
        assert jp["recomputed"] == pytest.approx(0.850 * (0.075 + 0.160) ** 2 / 12, rel=1e-9)
        assert jp["tolerance"] == {"rel": 0.0, "abs": pytest.approx(0.00005)}
        assert jp["verdict"] == "reproduced" and jp["cause"] is None
        c = data["prop.s31.c"]
        assert c["verdict"] == "differs" and c["cause"] == "arithmetic"
        assert c["recomputed"] == pytest.approx(0.003581, rel=1e-4)
        k = data["prop.s31.k"]
        assert k["verdict"] == "not-checkable" and k["recomputed"] is None and k["tolerance"] is None

    def test_json_verdicts_match_evaluation(self, capsys) -> None:
        _, out, _ = run_main_on_the_registry(capsys, "audit", "--json")
        expected = {r.claim.id: r.computed_verdict for r in default_registry().evaluate()}
        assert {o["id"]: o["verdict"] for o in json.loads(out)} == expected

    @pytest.mark.parametrize("source", SOURCES)
    def test_source_filter(self, capsys, source: str) -> None:
        code, out, err = run_main(capsys, "audit", "--source", source, "--json")
        assert code == 0, err
        data = json.loads(out)
        assert data
        assert {o["source"] for o in data} == {source}
        assert [o["id"] for o in data] == registry_ids(source=source)

    def test_source_and_prefix_together(self, capsys) -> None:
        code, out, _ = run_main(capsys, "audit", "--source", "teles2019", "--prefix", "twip")
        assert code == 2
        code, out, _ = run_main(capsys, "audit", "--source", "teles2019", "--prefix", "prop.eq9", "--json")
        assert code == 0
        assert [o["id"] for o in json.loads(out)] == [
            "prop.eq9.damping_coefficient", "prop.eq9.stiffness_coefficient"]

    def test_unknown_source_exits_2(self, capsys) -> None:
        code, out, err = run_main(capsys, "audit", "--source", "nobody")
        assert code == 2
        assert "nobody" in err and out == ""

    def test_prefix(self, capsys) -> None:
        code, out, err = run_main(capsys, "audit", "--prefix", "twip.eq62.uniform_rectangle", "--json")
        assert code == 0, err
        data = json.loads(out)
        assert [o["id"] for o in data] == ["twip.eq62.uniform_rectangle"]
        assert data[0]["verdict"] == "differs" and data[0]["cause"] == "model"
        assert data[0]["recomputed"] == pytest.approx(0.850 * (0.075**2 + 0.160**2) / 12, rel=1e-9)

    @pytest.mark.parametrize("prefix", ["nothing.here", "twip.eq999", "twip.table"])
    def test_prefix_matching_nothing_exits_2(self, capsys, prefix: str) -> None:
        code, out, err = run_main(capsys, "audit", "--prefix", prefix)
        assert code == 2
        assert "no claims match" in err and prefix in err and out == ""

    @pytest.mark.parametrize("prefix", ["", "."])
    def test_empty_prefix_is_bad_usage(self, capsys, prefix: str) -> None:
        # Bad usage exits 2 with a message, not 1 with a traceback (run_main lets
        # anything but SystemExit propagate, so a traceback would fail this test).
        code, out, err = run_main(capsys, "audit", "--prefix", prefix)
        assert code == 2, err
        assert "prefix" in err and out == ""
        assert "Traceback" not in err

    def test_no_command_exits_2(self, capsys) -> None:
        code, _, err = run_main(capsys)
        assert code == 2
        assert "command" in err

    def test_version(self, capsys) -> None:
        code, out, _ = run_main(capsys, "--version")
        assert code == 0
        assert out.strip() == f"coursekit {coursekit.__version__}"


# --------------------------------------------------------------------------
# Disagreement: exit status 1
# --------------------------------------------------------------------------


def _patch_registry(monkeypatch, registry: Registry) -> None:
    monkeypatch.setattr(cli, "default_registry", lambda: registry)


def _drifting_claim() -> Claim:
    """Asserted reproduced, but the recomputation is 10 % off with a 0.1 % band."""
    return Claim(
        id="drift.test.value",
        source="cintra2021",
        where="Table 3",
        quantity="a value whose prose has drifted",
        published=1.0,
        unit="kg",
        recompute=lambda: 1.1,
        tolerance=Tolerance(rel=0.001),
        verdict="reproduced",
        note="the text says it matches",
    )


def _agreeing_claim() -> Claim:
    return Claim(
        id="fine.test.value",
        source="teles2019",
        where="Section 3.1",
        quantity="a value that matches",
        published=2.0,
        unit="m",
        recompute=lambda: 2.0,
        tolerance=Tolerance(abs=1e-12),
        verdict="reproduced",
        note="fine",
    )


def _raising_claim() -> Claim:
    def boom() -> float:
        raise ZeroDivisionError("division by zero in the test")

    return Claim(
        id="boom.test.value",
        source="teles2019",
        where="Section 3.1",
        quantity="a value whose recomputation fails",
        published=1.0,
        unit="",
        recompute=boom,
        tolerance=Tolerance(abs=1e-3),
        verdict="reproduced",
        note="should be checked",
    )


class TestDisagreement:
    def test_patched_registry_is_used(self, monkeypatch, capsys) -> None:
        _patch_registry(monkeypatch, Registry([_agreeing_claim()]))
        code, out, err = run_main(capsys, "audit", "--json")
        assert code == 0, err
        assert [o["id"] for o in json.loads(out)] == ["fine.test.value"]

    @pytest.mark.parametrize("as_json", [False, True], ids=["text", "json"])
    def test_drift_exits_1(self, monkeypatch, capsys, as_json: bool) -> None:
        _patch_registry(monkeypatch, Registry([_agreeing_claim(), _drifting_claim()]))
        code, out, err = run_main(capsys, "audit", *(["--json"] if as_json else []))
        assert code == 1
        assert "drift.test.value" in err
        assert "reproduced" in err and "differs" in err
        drift_line = next(line for line in err.splitlines() if "drift.test.value" in line)
        assert "'reproduced'" in drift_line and "'differs'" in drift_line
        assert "fine.test.value" not in err  # only the disagreements are listed
        if as_json:
            data = {o["id"]: o for o in json.loads(out)}
            assert data["drift.test.value"]["verdict"] == "differs"
            assert data["drift.test.value"]["recomputed"] == pytest.approx(1.1)
            assert data["fine.test.value"]["verdict"] == "reproduced"
        else:
            assert "differs (asserted reproduced)" in out
            assert "1 verdict(s) DISAGREE" in out

    def test_drift_outside_filter_does_not_count(self, monkeypatch, capsys) -> None:
        _patch_registry(monkeypatch, Registry([_agreeing_claim(), _drifting_claim()]))
        code, _, err = run_main(capsys, "audit", "--source", "teles2019")
        assert code == 0, err
        code, _, _ = run_main(capsys, "audit", "--prefix", "drift")
        assert code == 1

    def test_raising_recompute_exits_1(self, monkeypatch, capsys) -> None:
        _patch_registry(monkeypatch, Registry([_agreeing_claim(), _raising_claim()]))
        code, out, err = run_main(capsys, "audit")
        assert code == 1
        line = next(line for line in err.splitlines() if "boom.test.value" in line)
        assert "'reproduced'" in line and "'error'" in line
        assert "ZeroDivisionError" in line and "division by zero in the test" in line
        assert "boom.test.value" in out

    def test_raising_recompute_json_is_valid(self, monkeypatch, capsys) -> None:
        _patch_registry(monkeypatch, Registry([_raising_claim()]))
        code, out, err = run_main(capsys, "audit", "--json")
        assert code == 1
        (obj,) = json.loads(out, parse_constant=_reject_constant)
        assert list(obj) == CONTRACT_FIELDS
        assert obj["recomputed"] is None
        assert "ZeroDivisionError" in obj["note"]
        assert "boom.test.value" in err
