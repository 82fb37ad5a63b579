"""axe-core in a loaded page: the accessibility check shared by the browser tests.

``tests/test_browser.py`` runs it on every page of the built book in the same visit as
its other checks (one page load each), and ``tests/test_accessibility.py`` shows on a
small page with known violations that it can fail. axe-core is
``node_modules/axe-core/axe.min.js``, installed by ``npm ci`` from ``package.json``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parent.parent
AXE_JS = ROOT / "node_modules" / "axe-core" / "axe.min.js"
#: The impacts that fail the test (axe's are minor, moderate, serious, critical).
FAILING_IMPACTS = frozenset({"serious", "critical"})


# --------------------------------------------------------------------------- axe


@dataclass(frozen=True)
class Violation:
    rule: str
    impact: str
    help: str
    url: str
    targets: tuple[str, ...]

    def lines(self, page: str) -> list[str]:
        head = f"{self.rule} ({self.impact}) on {page}: {len(self.targets)} node(s): {self.help}"
        return [head, *(f"    {t}" for t in self.targets), f"    see {self.url}"]


def require_axe() -> str:
    """axe-core's source; a skip without it (a failure when the ``CI`` variable is set)."""
    if not AXE_JS.is_file():
        why = f"axe-core not found at {AXE_JS}: run `npm ci` (package.json pins axe-core)"
        if os.environ.get("CI"):
            pytest.fail(f"{why} (CI is set, so this is a failure, not a skip)", pytrace=False)
        pytest.skip(why)
    return AXE_JS.read_text(encoding="utf-8")


_AXE_RUN_JS = """
async () => {
  const result = await axe.run(document, {resultTypes: ['violations']});
  return result.violations.map(v => ({
    rule: v.id, impact: v.impact || '', help: v.help, url: v.helpUrl,
    targets: v.nodes.map(n => n.target.map(t => Array.isArray(t) ? t.join(' >>> ') : t)
                                       .join(' >>> ')),
  }));
}
"""


def run_axe(page: Any, axe_source: str) -> list[Violation]:
    """Inject axe-core into the loaded ``page`` and return every violation it finds."""
    page.add_script_tag(content=axe_source)
    return [Violation(v["rule"], v["impact"], v["help"], v["url"], tuple(v["targets"]))
            for v in page.evaluate(_AXE_RUN_JS)]


def failing(violations: list[Violation]) -> list[Violation]:
    """The violations that fail the test: impact serious or critical."""
    return [v for v in violations if v.impact in FAILING_IMPACTS]


def report(pages: dict[str, list[Violation]]) -> str:
    """One block per failing violation: rule id, impact, page, node targets."""
    lines = []
    for rel, violations in pages.items():
        for v in failing(violations):
            lines.extend(v.lines(rel))
    return "\n".join(lines)


def axe_if_installed() -> str | None:
    """axe-core's source, or None without it (a failure when the ``CI`` variable is set):
    the page checks then run without the accessibility check rather than not at all."""
    if AXE_JS.is_file():
        return AXE_JS.read_text(encoding="utf-8")
    return require_axe()  # fails under CI, skips otherwise
