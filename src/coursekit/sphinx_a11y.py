"""Accessibility fixes to the built book (issue 12, item 10): a Sphinx extension.

Placeholder until the accessibility work lands: it registers nothing yet.
"""

from __future__ import annotations

from typing import Any


def setup(app: Any) -> dict[str, Any]:
    return {"parallel_read_safe": True, "parallel_write_safe": True, "version": "0"}
