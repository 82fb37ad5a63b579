"""The browser checks of the second half of the book's pages (``tests/test_browser.py`` has the
first half and the checks themselves): two files, so that ``make test``'s two pytest-xdist
workers (``--dist loadfile``) share the pages."""

from __future__ import annotations

from typing import Any

import pytest

from test_browser import PAGES, check_one_page, site  # noqa: F401  (site: the served book, a fixture)

pytestmark = pytest.mark.browser
SECOND_HALF = PAGES[1::2]


@pytest.mark.parametrize("rel", SECOND_HALF)
def test_page(rel: str, site: Any, chromium: Any, built_book: Any, record_property: Any) -> None:  # noqa: F811
    """:func:`test_browser.check_one_page` on the second half of the pages."""
    check_one_page(rel, site, chromium, built_book, record_property)
