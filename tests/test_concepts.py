"""The concept map (issue 21, item 1): every concept a chapter uses is taught first.

``book/concepts.yml`` declares, for each chapter, the concepts it teaches and uses; each
concept has ``signs`` (regular expressions) that show a chapter uses it. The checks, with the
book's order from ``_toc.yml``, are described at the top of that file. Run this module as a
script (``cd tests && ../.venv/bin/python test_concepts.py``) to print what the signs find.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
MAP_FILE = ROOT / "book" / "concepts.yml"
GLOSSARY = ROOT / "book" / "glossary.md"

_POINTER = re.compile(r"[^.\n]*\{(?:doc|ref)\}`[^`]*`[^.\n]*")
_SOLUTION = re.compile(r":::\{solution\}.*?\n:::", re.S)
_TERM_ROLE = re.compile(r"\{term\}`([^`<]*?)(?:\s*<([^>]+)>)?`")


def load_map(path: Path = MAP_FILE) -> dict:
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    for key in ("concepts", "chapters", "known_order_violations"):
        if key not in data:
            raise ValueError(f"{path.name}: missing section {key!r}")
    return data


def book_order() -> list[str]:
    """The notebooks in the order of ``_toc.yml``."""
    files = [line.split("file:", 1)[1].strip() for line in (ROOT / "_toc.yml").read_text().splitlines()
             if "file:" in line]
    return [f for f in files if f.startswith("notebooks/")]


def chapter_text(chapter: str, *, root: Path = ROOT) -> str:
    """A chapter's prose and code, without its solutions and without the sentences that only
    point to another chapter."""
    cells = json.loads((root / f"{chapter}.ipynb").read_text(encoding="utf-8"))["cells"]
    text = "\n\n".join("".join(c["source"]) for c in cells)
    text = _SOLUTION.sub(" ", text)
    return _POINTER.sub(" ", text)


def detected_uses(concepts: dict, text: str) -> set[str]:
    return {name for name, c in concepts.items()
            if any(re.search(sign, text, re.I) for sign in c["signs"])}


def order_violations(data: dict, order: list[str]) -> dict[str, list[str]]:
    """For each chapter, the concepts it uses (declared) that no chapter up to it teaches."""
    taught_by = {}
    for chapter, entry in data["chapters"].items():
        for concept in entry.get("teaches", []):
            taught_by[concept] = chapter
    position = {chapter: i for i, chapter in enumerate(order)}
    out: dict[str, list[str]] = {}
    for chapter in order:
        entry = data["chapters"][chapter]
        late = [c for c in entry.get("uses", [])
                if c not in taught_by or position[taught_by[c]] > position[chapter]]
        if late:
            out[chapter] = sorted(late)
    return out


# ---------------------------------------------------------------- the map is well formed
def test_every_chapter_is_mapped_and_every_concept_taught_once() -> None:
    data = load_map()
    assert sorted(data["chapters"]) == sorted(book_order())
    teachers: dict[str, list[str]] = {}
    for chapter, entry in data["chapters"].items():
        for concept in entry.get("teaches", []):
            teachers.setdefault(concept, []).append(chapter)
        for concept in [*entry.get("teaches", []), *entry.get("uses", [])]:
            assert concept in data["concepts"], f"{chapter}: {concept!r} is not a concept of the map"
        assert not set(entry.get("teaches", [])) & set(entry.get("uses", [])), chapter
    assert {c: t for c, t in teachers.items() if len(t) != 1} == {}, "a concept is taught once"
    # a concept that no chapter teaches yet may stand in the map: every use of it is a violation
    for name, c in data["concepts"].items():
        assert c.get("term") and c.get("signs"), name
        for sign in c["signs"]:
            re.compile(sign)


@pytest.mark.parametrize("chapter", book_order())
def test_a_chapter_declares_every_concept_its_text_uses(chapter: str) -> None:
    data = load_map()
    entry = data["chapters"][chapter]
    found = detected_uses(data["concepts"], chapter_text(chapter))
    declared = set(entry.get("teaches", [])) | set(entry.get("uses", []))
    assert sorted(found - declared) == [], f"{chapter} uses these without declaring them"
    taught_here_not_found = set(entry.get("teaches", [])) - found
    assert sorted(taught_here_not_found) == [], f"{chapter} claims to teach what its text never names"


def test_every_use_comes_after_its_teaching_or_is_in_the_shrinking_backlog() -> None:
    data = load_map()
    now = order_violations(data, book_order())
    backlog = {k: sorted(v) for k, v in (data["known_order_violations"] or {}).items()}
    new = {k: sorted(set(v) - set(backlog.get(k, []))) for k, v in now.items()}
    gone = {k: sorted(set(v) - set(now.get(k, []))) for k, v in backlog.items()}
    assert {k: v for k, v in new.items() if v} == {}, "uses before any chapter teaches them"
    assert {k: v for k, v in gone.items() if v} == {}, "fixed: take these off known_order_violations"


def test_the_order_check_fails_when_a_use_moves_before_its_teaching() -> None:
    data = {"concepts": {"a": {}, "b": {}},
            "chapters": {"one": {"teaches": ["a"], "uses": []}, "two": {"teaches": ["b"], "uses": ["a"]}}}
    assert order_violations(data, ["one", "two"]) == {}
    data["chapters"]["one"]["uses"] = ["b"]                    # chapter one now uses what two teaches
    assert order_violations(data, ["one", "two"]) == {"one": ["b"]}
    assert order_violations(data, ["two", "one"]) == {"two": ["a"]}  # or reorder the chapters
    data["chapters"]["two"]["uses"] = ["c"]                    # taught nowhere
    assert order_violations(data, ["one", "two"]) == {"one": ["b"], "two": ["c"]}


def test_signs_skip_pointers_and_solutions(tmp_path: Path) -> None:
    nb = {"cells": [
        {"cell_type": "markdown", "source": "A root locus here. See {doc}`10_x` for the Bode plot."},
        {"cell_type": "markdown", "source": ":::{solution} ex\n:class: dropdown\nthe Nyquist plot\n:::"},
    ]}
    (tmp_path / "notebooks").mkdir()
    (tmp_path / "notebooks" / "x.ipynb").write_text(json.dumps(nb))
    text = chapter_text("notebooks/x", root=tmp_path)
    concepts = {"rl": {"signs": ["root locus"]}, "bode": {"signs": [r"\bBode\b"]},
                "nyq": {"signs": ["Nyquist plot"]}}
    assert detected_uses(concepts, text) == {"rl"}


# ---------------------------------------------------------------- the glossary
def glossary_entries(path: Path = GLOSSARY) -> dict[str, str]:
    """Glossary term -> its whole definition, from the ``{glossary}`` directive."""
    block = re.search(r"```\{glossary\}\n(.*?)\n```", path.read_text(encoding="utf-8"), re.S)
    if block is None:
        raise ValueError(f"{path.name}: no {{glossary}} block")
    entries: dict[str, list[str]] = {}
    current = None
    for line in block.group(1).splitlines():
        if line and not line.startswith((" ", ":")):
            current = line.strip()
            entries[current] = []
        elif current and line.strip():
            entries[current].append(line.strip())
    return {k: " ".join(v) for k, v in entries.items()}


def test_every_glossary_concept_is_defined_in_the_glossary() -> None:
    data = load_map()
    terms = glossary_entries()
    wanted = {c["term"] for c in data["concepts"].values() if c.get("glossary")}
    assert sorted(wanted - set(terms)) == []
    assert all(terms[t] for t in wanted), "every term has a definition"


def test_each_glossary_entry_names_the_chapter_that_teaches_it() -> None:
    data = load_map()
    entries = glossary_entries()
    teacher = {c: ch for ch, e in data["chapters"].items() for c in e.get("teaches", [])}
    for name, c in data["concepts"].items():
        if not c.get("glossary"):
            continue
        text = entries[c["term"]]
        if name in teacher:
            assert f"Taught in {{doc}}`../{teacher[name]}`" in text, c["term"]
        else:
            assert "Not yet taught" in text, c["term"]
        if c.get("pt"):
            assert f"*{c['pt']}*" in text, f"{c['term']}: the Portuguese term {c['pt']!r}"


_NOT_PROSE = [re.compile(p, f) for p, f in (
    (r"\{[a-z:]+\}`[^`]*`", 0),          # roles: term, glue, doc, ref, eq, cite
    (r"`[^`]*`", 0),                      # inline code
    (r"\$\$.*?\$\$", re.S),             # display math
    (r"\$[^$\n]*\$", 0),                 # inline math
    (r"^#.*$", re.M),                     # headings
    (r"^:::.*$|^:[a-z_-]+:.*$", re.M),    # directive lines and options
    (r"```.*?```", re.S),                 # code and directive blocks
)]


def prose_only(text: str) -> str:
    """``text`` with everything that is not running prose blanked out, positions kept."""
    for pattern in _NOT_PROSE:
        text = pattern.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)
    return text


def _first_use(term: str, signs: list[str]) -> tuple[str, str] | None:
    """(chapter, the text of the first use) of a concept in book order: the first {term} link to
    it or the first sign, whichever comes first."""
    for chapter in book_order():
        cells = json.loads((ROOT / f"{chapter}.ipynb").read_text(encoding="utf-8"))["cells"]
        for c in cells:
            if c["cell_type"] != "markdown":
                continue
            text = _SOLUTION.sub(" ", "".join(c["source"]))
            hits = []
            for m in _TERM_ROLE.finditer(text):
                if (m.group(2) or m.group(1)).strip().lower() == term.lower():
                    hits.append((m.start(), "term"))
            prose = prose_only(text)
            for sign in signs:
                for m in re.finditer(sign, prose, re.I):
                    hits.append((m.start(), "plain"))
            if hits:
                return chapter, min(hits)[1]
    return None


def test_each_glossary_term_links_to_its_definition_at_its_first_use() -> None:
    data = load_map()
    unlinked = {}
    for name, c in data["concepts"].items():
        if not c.get("glossary"):
            continue
        first = _first_use(c["term"], c["signs"])
        if first is not None and first[1] != "term":
            unlinked[c["term"]] = first[0]
    assert unlinked == {}, "first uses that are not {term} links to the glossary"


if __name__ == "__main__":                                    # print what the signs find
    data = load_map()
    for chapter in book_order():
        entry = data["chapters"][chapter]
        found = detected_uses(data["concepts"], chapter_text(chapter))
        print(chapter, "\n  uses:", sorted(found - set(entry.get("teaches", []))),
              "\n  teaches not found:", sorted(set(entry.get("teaches", [])) - found), file=sys.stdout)
    print("violations:", order_violations(data, book_order()))
