"""In Chromium: choosing roles on the set-up page validates inline, without a reload."""

import pytest

pytestmark = pytest.mark.browser


def _settled(page) -> None:
    """The panel was just swapped in: choose only once htmx has settled it and bound its selects."""
    page.wait_for_function("() => !document.querySelector('.htmx-settling, .htmx-swapping, .htmx-request')")


def test_setup_page_validates_choices_inline(live_server, page, match):
    mid = match["id"]
    page.goto(f"{live_server.url}/matches/{mid}/setup")
    page.wait_for_function("() => window.htmx !== undefined")
    page.click("button:has-text('Apply the offensive formation')")
    page.wait_for_selector("text=social model complete")
    assert page.locator("#agent-b1 select").input_value() == "goalkeeper"
    _settled(page)
    page.select_option("#agent-b2 select", "attacker")  # a fourth attacker: refused, and the page says why
    page.wait_for_selector("#agent-b2.refused")
    assert "a fourth attacker is refused" in page.locator("#agent-b2").inner_text()
    assert "so at most 3" in page.locator("#agent-b2").inner_text()
    _settled(page)
    page.select_option("#agent-b3 select", "defender")
    page.wait_for_function("() => !document.querySelector('#agent-b2.refused')")
    assert page.locator("#agent-b3 select").input_value() == "defender"
