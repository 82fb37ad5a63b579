"""References to a part of this course are MyST references, never typed numbers.

A course reference written as plain text ("Chapter 3", "Section 8.6", "see 9.2", "§") is not
checked by the book build and goes stale when chapters move; a MyST reference ({doc}, {ref},
{numref}, {eq}) is resolved by Sphinx, and the strict build fails when it breaks. A reference
to a source's own numbering is fine as long as it names the source ("the thesis's Section 5.3",
"Section 3.1 of the report"), so a reader can tell the two numberings apart.

The rules the scanner applies to the markdown cells of notebooks/*.ipynb and to book/*.md:

* "Chapter N" / "chapters N-M" is a course reference unless a source owns it ("the thesis's
  Chapter 4", "Chapter 4 of the report");
* "Section N.M" (also "Sections N.M, P.Q and ...", "see N.M") is a course reference when N.M
  is the number of a course section heading ("## N.M Title") and neither its sentence nor the
  parenthesis around it names a source;
* "§" is always flagged.

Code cells, code blocks, inline code, URLs, MyST roles (which are already references) and the
first column of a notation table headed "Source (where)" (every row there is a source's own label,
the source named by the table) are not scanned.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from conftest import ROOT

NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
PAGES = sorted((ROOT / "book").glob("*.md"))

# Words that say a number belongs to a source, not to this course.
SOURCE_WORDS = re.compile(r"\b(?:thesis|report)\b|cintra2021|teles2019|\{cite", re.IGNORECASE)

_SEP = r"(?:\s*(?:,|\band\b|\bor\b|\bto\b|–|-)\s*)"
CHAPTER_REF = re.compile(rf"\b[Cc]hapters?\s+\d+(?:{_SEP}\d+)*\b")
SECTION_REF = re.compile(rf"\b(?:[Ss]ections?|[Ss]ee)\s+\d+\.\d+(?:\.\d+)*(?:{_SEP}\d+(?:\.\d+)+)*")
SECTION_NUMBER = re.compile(r"\d+(?:\.\d+)+")
HEADING_NUMBER = re.compile(r"^##\s+(\d+\.\d+)\s", re.MULTILINE)
CHAPTER_HEADING = re.compile(r"^#\s+(\d+)\.\s", re.MULTILINE)

ABBREVIATIONS = ("Eq", "Eqs", "Fig", "Figs", "e.g", "i.e", "cf", "vs", "al", "No", "approx")


def course_numbers() -> tuple[set[int], set[str]]:
    """The course's chapter numbers and the numbers of its "## N.M" section headings."""
    chapters: set[int] = set()
    sections: set[str] = set()
    for path in NOTEBOOKS:
        for cell in json.loads(path.read_text())["cells"]:
            if cell["cell_type"] == "markdown":
                text = "".join(cell["source"])
                chapters.update(int(n) for n in CHAPTER_HEADING.findall(text))
                sections.update(HEADING_NUMBER.findall(text))
    return chapters, sections


def _clean(text: str) -> str:
    """Drop what is not prose: MyST reference roles, inline code, URLs, HTML comments.
    A role such as {cite:t}`teles2019` keeps its text so that the source stays named."""
    text = re.sub(r"<!--.*?-->", " ", text, flags=re.DOTALL)
    text = re.sub(r"\{(?:doc|ref|numref|eq|download|glue:\w+|glue)\}`[^`]*`", " REF ", text)
    text = re.sub(r"(\{[\w:.-]+\})`([^`]*)`", r"\1\2", text)     # other roles: keep the target
    text = re.sub(r"`[^`\n]*`", " CODE ", text)
    text = re.sub(r"https?://\S+", " URL ", text)
    text = re.sub(r"\]\([^)]*\)", "]", text)                       # markdown link targets
    return text


def _prose_blocks(markdown: str) -> list[tuple[int, str]]:
    """(first line, text) of each prose block; fenced code and code-cell blocks are skipped,
    and so are list-tables with a "Source (where)" column."""
    blocks: list[tuple[int, str]] = []
    lines = markdown.split("\n")
    if lines and lines[0].strip() == "---":              # YAML front matter
        end = next((i for i in range(1, len(lines)) if lines[i].strip() == "---"), 0)
        lines = [""] * (end + 1) + lines[end + 1:]
    i = 0
    current: list[str] = []
    start = 0

    def flush() -> None:
        if current:
            blocks.append((start, "\n".join(current)))
            current.clear()

    while i < len(lines):
        line = lines[i]
        fence = re.match(r"^\s*(`{3,}|~{3,})\s*(\{[^}]*\}|\w*)", line)
        if fence:
            flush()
            marker, kind = fence.group(1), fence.group(2)
            j = i + 1
            while j < len(lines) and not lines[j].strip().startswith(marker):
                j += 1
            body = lines[i + 1:j]
            is_code = not kind.startswith("{") or kind in ("{code-cell}", "{code-block}", "{code}")
            is_source_table = kind == "{list-table}" and any("Source (where)" in b for b in body)
            if not is_code:
                for k, b in enumerate(body):
                    if b.lstrip().startswith(":"):        # directive options
                        continue
                    if is_source_table and b.startswith("* - "):
                        continue                          # the source's own label, named by the table
                    blocks.append((i + 2 + k, b))
            i = j + 1
            continue
        if not line.strip() or re.match(r"^\s*(#|[-*+]\s|\d+\.\s|\||\(.*\)=)", line):
            flush()
        if line.strip():
            if not current:
                start = i + 1
            current.append(line)
            if line.lstrip().startswith("#"):
                flush()
        i += 1
    flush()
    return blocks


def _sentences(block: str) -> list[tuple[int, str]]:
    """(offset, sentence) pairs; a period after an abbreviation such as "Eq." does not end one."""
    out: list[tuple[int, str]] = []
    begin = 0
    for m in re.finditer(r"[.!?](?=\s+\S)", block):
        word = re.search(r"([\w.]+)$", block[begin:m.start()])
        if word and word.group(1).split()[-1] in ABBREVIATIONS:
            continue
        if re.match(r"\d", block[m.end():].lstrip()):     # "Section 4. 2" never occurs; "3.1" does
            continue
        out.append((begin, block[begin:m.end()]))
        begin = m.end()
    out.append((begin, block[begin:]))
    return out


def _enclosing_parenthesis(sentence: str, pos: int) -> str:
    """The text of the innermost parenthesis around position pos of sentence, or ''."""
    depth = 0
    for left in range(pos, -1, -1):
        ch = sentence[left]
        if ch == ")" and left != pos:
            depth += 1
        elif ch == "(":
            if depth == 0:
                right = sentence.find(")", pos)
                return sentence[left:right + 1 if right >= 0 else len(sentence)]
            depth -= 1
    return ""


OWNER_BEFORE = re.compile(r"(?:thesis|report|cintra2021|teles2019)(?:'s|’s)\s*$", re.IGNORECASE)
OWNER_AFTER = re.compile(r"^\s*(?:of|in)\s+(?:the\s+)?(?:thesis|report|\{cite|cintra2021|teles2019)",
                         re.IGNORECASE)


def _owned_by_source(sentence: str, match: re.Match[str]) -> bool:
    """True when a "Chapter N" is a source's: "the thesis's Chapter 4", "Chapter 4 of the report".
    Stricter than naming the source anywhere in the sentence: "the thesis's PID (Chapter 5)"
    still means this course's chapter 5."""
    return bool(OWNER_BEFORE.search(sentence[:match.start()])
                or OWNER_AFTER.search(sentence[match.end():]))


def scan_text(markdown: str, chapters: set[int], sections: set[str]) -> list[tuple[int, str]]:
    """(line within markdown, offending text) for every plain-text course reference."""
    hits: list[tuple[int, str]] = []
    for line0, raw in _prose_blocks(markdown):
        block = _clean(raw)
        for offset, sentence in _sentences(block):
            line = line0 + block[:offset].count("\n")
            flat = " ".join(sentence.split())
            named = bool(SOURCE_WORDS.search(flat))
            for m in re.finditer(r"§+\s*[\d.]*\d|§", flat):
                hits.append((line, m.group()))
            for m in CHAPTER_REF.finditer(flat):
                numbers = [int(n) for n in re.findall(r"\d+", m.group())]
                if any(n in chapters for n in numbers) and not _owned_by_source(flat, m):
                    hits.append((line, m.group()))
            for m in SECTION_REF.finditer(flat):
                numbers = SECTION_NUMBER.findall(m.group())
                if not any(n in sections and int(n.split(".")[0]) in chapters for n in numbers):
                    continue
                paren = _enclosing_parenthesis(flat, m.start())
                if named or SOURCE_WORDS.search(paren):
                    continue
                hits.append((line, m.group()))
    return hits


def _all_hits() -> list[str]:
    chapters, sections = course_numbers()
    found: list[str] = []
    for path in NOTEBOOKS:
        for index, cell in enumerate(json.loads(path.read_text())["cells"]):
            if cell["cell_type"] != "markdown":
                continue
            for line, text in scan_text("".join(cell["source"]), chapters, sections):
                found.append(f"notebooks/{path.name} cell {index} line {line}: {text!r}")
    for path in PAGES:
        for line, text in scan_text(path.read_text(), chapters, sections):
            found.append(f"book/{path.name} line {line}: {text!r}")
    return found


def test_course_numbers_are_found() -> None:
    chapters, sections = course_numbers()
    assert set(range(1, 13)) <= chapters
    assert {"1.1", "3.5", "10.6", "11.2", "12.10"} <= sections


def test_no_plain_text_course_references() -> None:
    hits = _all_hits()
    assert hits == [], ("plain-text references to this course; use {doc}/{ref}/{numref}/{eq}, "
                        "or name the source:\n" + "\n".join(hits))


@pytest.mark.parametrize("text, flagged", [
    ("As Chapter 3 showed, the pole is unstable.", ["Chapter 3"]),
    ("The thesis's Chapter 4 derives it by hand.", []),
    ("It is derived in Chapter 4 of {cite:t}`cintra2021`.", []),
    ("The thesis's PID is designed in Chapter 5.", ["Chapter 5"]),
    ("Chapters 2-4 model the robot.", ["Chapters 2-4"]),
    ("Use the table in Section 3.5 to check it.", ["Section 3.5"]),
    ("The report (Section 3.5) plots it.", []),
    ("Section 3.1 of {cite:t}`teles2019` fits the model.", []),
    ("The design (Section 3.6, results in the report's Section 4.3) is redone.", []),
    ("Eq. (3) is exact; see 9.2 for the expansion.", ["see 9.2"]),
    ("Section 4.8 measures the masses.", []),
    ("What does that say about what Section 3.5 reports?", ["Section 3.5"]),   # a verb, not the source                 # no course section 4.8
    ("Read {doc}`Chapter 1 <01_two_plants>` first.", []),
    ("The code `Chapter 3` is a string.", []),
    ("In § 2 we begin.", ["§ 2"]),
    ("## 10.2 Ziegler–Nichols (Sections 3.3 and 4.2)", ["Sections 3.3 and 4.2"]),
    ("```python\n# Chapter 3\n```\n", []),
])
def test_scanner_flags_course_references_only(text: str, flagged: list[str]) -> None:
    chapters = set(range(1, 11))
    sections = {"3.3", "3.5", "3.6", "4.2", "4.3", "9.2"}
    found = [hit for _, hit in scan_text(text, chapters, sections)]
    assert [f.strip() for f in found] == flagged


def test_scanner_can_fail_on_a_notebook_cell() -> None:
    chapters, sections = course_numbers()
    cell = ("The corrected plant of Chapter 3 is unstable. The thesis's Chapter 5 says so too.\n\n"
            "Its poles follow from Section 9.2. The report's Section 3.2 writes them differently.\n")
    found = [hit for _, hit in scan_text(cell, chapters, sections)]
    assert found == ["Chapter 3", "Section 9.2"]
