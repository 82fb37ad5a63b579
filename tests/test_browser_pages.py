"""The browser checks of the second half of the book's pages (``tests/test_browser.py`` has the
first half and the checks themselves), and of the redirect ``index.html``: two files, so that
``make test``'s two pytest-xdist workers (``--dist loadfile``) share the pages. The first half
has one page more, so the redirect is checked here."""

from __future__ import annotations

from typing import Any

import pytest

from test_browser import (PAGES, REDIRECT_PAGE, TOC_PAGES, _fail_if_problems, check_one_page, check_page,  # noqa: F401
                          site)  # site: the served book, a fixture

pytestmark = pytest.mark.browser
SECOND_HALF = PAGES[1::2]


@pytest.mark.parametrize("rel", SECOND_HALF)
def test_page(rel: str, site: Any, chromium: Any, built_book: Any, record_property: Any) -> None:  # noqa: F811
    """:func:`test_browser.check_one_page` on the second half of the pages."""
    check_one_page(rel, site, chromium, built_book, record_property)


def test_index_redirects_to_root_page(site: Any, chromium: Any) -> None:  # noqa: F811
    """``index.html`` sends the reader to the root page, without errors on the way."""
    site.require()
    browser = chromium.require()
    assert (site.html_dir / REDIRECT_PAGE).is_file(), f"no {REDIRECT_PAGE} in the build"
    root_page = TOC_PAGES[0]
    report = check_page(browser, site, REDIRECT_PAGE, screenshot_dir=None,
                        expect_url=site.url(root_page))
    _fail_if_problems([report])
