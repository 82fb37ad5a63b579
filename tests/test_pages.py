"""The book's reader pages: the errata ranked by consequence, the wheel the site ships,
and the students page's link to it."""

from __future__ import annotations

import re
import zipfile
from pathlib import Path

import pytest

import coursekit
from coursekit.claims import CAUSES, Claim, Registry, Tolerance
from coursekit.views.errata import GROUPS, RankedErrata, consequence_rank, first_sentence, ranked_errata

ROOT = Path(__file__).resolve().parents[1]


def _claim(cid: str, cause: str | None, *, differs: bool = True, note: str = "A note. More.") -> Claim:
    published = 2.0 if differs else 1.0
    return Claim(id=cid, source="cintra2021", where="Eq. (1)", quantity=f"quantity {cid}",
                 published=published, unit="", verdict="differs" if differs else "reproduced",
                 cause=cause, note=note, recompute=lambda: 1.0, tolerance=Tolerance(rel=1e-6))


def test_every_cause_has_one_group_and_the_groups_are_ranked() -> None:
    grouped = [c for g in GROUPS for c in g.causes]
    assert sorted(grouped) == sorted(CAUSES)                  # every cause once
    assert [g.key for g in GROUPS] == ["plant", "number", "typo"]
    assert consequence_rank("model") < consequence_rank("arithmetic") < consequence_rank("typo")
    assert consequence_rank("sign")[0] == consequence_rank("method")[0] == 0
    assert consequence_rank("inconsistent-data")[0] == 1
    with pytest.raises(ValueError, match="cause"):
        consequence_rank("misprint")


def test_a_typo_sorts_after_a_model_error() -> None:
    reg = Registry([_claim("t.a.typo", "typo"), _claim("t.b.arith", "arithmetic"),
                    _claim("t.c.model", "model"), _claim("t.d.ok", None, differs=False)])
    ranked = ranked_errata(registry=reg)
    assert [r.claim.id for r in ranked.results] == ["t.c.model", "t.b.arith", "t.a.typo"]
    assert ranked.counts() == {"plant": 1, "number": 1, "typo": 1}
    text = ranked.section("typo").text
    assert text.startswith("- **cintra2021, Eq. (1)**, quantity t.a.typo (typo): A note.")
    assert "More" not in text                                    # one sentence per claim
    assert ranked.section("plant").text.count("\n") == 0
    assert "No differing claim" in RankedErrata([]).section("plant").text
    with pytest.raises(ValueError, match="key"):
        ranked.section("typos")


def test_markdown_special_characters_are_escaped() -> None:
    reg = Registry([_claim("t.a.star", "typo", note="A stray '* 100' and $x$ <b>.")])
    line = ranked_errata(registry=reg).section("typo").text
    assert r"'\* 100'" in line and r"\$x\$" in line and r"\<b\>" in line


def test_first_sentence() -> None:
    assert first_sentence("Eq. (58) is wrong. Eq. (59) too.") == "Eq. (58) is wrong."
    assert first_sentence("See Figs. 45-46 and Eq. (6) here.  Next.") == "See Figs. 45-46 and Eq. (6) here."
    assert first_sentence("One sentence") == "One sentence"


def test_every_differing_course_claim_appears_once() -> None:
    from coursekit.claimsets.registry import default_registry

    results = default_registry().evaluate()
    differing = [r.claim.id for r in results if r.computed_verdict == "differs"]
    ranked = ranked_errata()
    listed = [r.claim.id for g in GROUPS for r in ranked.group(g.key)]
    assert len(differing) > 50
    assert sorted(listed) == sorted(differing) and len(set(listed)) == len(listed)
    ranks = [consequence_rank(r.claim.cause) for r in ranked.results]
    assert ranks == sorted(ranks)
    markdown = ranked.to_markdown()
    assert sum(1 for line in markdown.splitlines() if line.startswith("- **")) == len(differing)
    assert ranked.summary().startswith(f"{len(differing)} claims differ: ")


def test_the_errata_page_shows_the_three_groups() -> None:
    page = (ROOT / "book" / "errata.md").read_text(encoding="utf-8")
    for g in GROUPS:
        assert f"## {g.heading}\n" in page
        assert f'ranked.section("{g.key}")' in page
    assert page.index(GROUPS[0].heading) < page.index(GROUPS[1].heading) < page.index(GROUPS[2].heading)


# ---------------------------------------------------------------------- the wheel
@pytest.fixture(scope="module")
def shipped_wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from coursekit.booktools import ship_wheel

    html = tmp_path_factory.mktemp("html")
    stale = html / "_static" / "wheels" / "coursekit-0.0.1-py3-none-any.whl"
    stale.parent.mkdir(parents=True)
    stale.write_bytes(b"old")
    return ship_wheel(ROOT, html)


def test_ship_wheel_builds_the_package_into_the_site(shipped_wheel: Path) -> None:
    assert shipped_wheel.name == f"coursekit-{coursekit.__version__}-py3-none-any.whl"
    assert shipped_wheel.parent.as_posix().endswith("/_static/wheels")
    assert [p.name for p in shipped_wheel.parent.iterdir()] == [shipped_wheel.name]  # old one gone
    assert zipfile.is_zipfile(shipped_wheel)
    with zipfile.ZipFile(shipped_wheel) as whl:
        names = set(whl.namelist())
    assert "coursekit/__init__.py" in names
    assert "coursekit/views/errata.py" in names
    assert any(n.startswith("coursekit/sphinx_templates/") for n in names)    # package data
    assert not any("__pycache__" in n for n in names)
    assert not (ROOT / "build").exists()                  # nothing built inside the repository


def test_the_students_page_links_the_shipped_wheel() -> None:
    page = (ROOT / "book" / "students.md").read_text(encoding="utf-8")
    wheel = f"coursekit-{coursekit.__version__}-py3-none-any.whl"
    links = re.findall(r'href="([^"]+\.whl)"', page)
    assert links == [f"../_static/wheels/{wheel}"], (
        f"book/students.md must link the wheel of the installed version, {wheel}")
    assert f"pip install {wheel}" in page


def test_the_how_to_use_page_is_split() -> None:
    toc = (ROOT / "_toc.yml").read_text(encoding="utf-8")
    assert "book/students" in toc and "book/instructors" in toc and "how-to-use" not in toc
    for folder in ("book", "notebooks"):
        for path in (ROOT / folder).glob("*.*"):
            if path.suffix in {".md", ".ipynb"}:
                assert "how-to-use" not in path.read_text(encoding="utf-8"), path
