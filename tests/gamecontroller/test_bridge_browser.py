"""In Chromium: the society view of a match follows a GameController's packets, with nobody typing."""

import pytest

from tests.conftest import CHROMIUM_ARGS, login  # noqa: F401
from tests.gamecontroller.test_bridge import BLUE, fake_gc, field, settings, teams  # noqa: F401  (fixtures)

pytestmark = pytest.mark.browser


def test_the_monitor_page_updates_from_packets_alone(field, browser):
    match_id = field.new_match()
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    view = context.new_page()
    login(view, field.url)
    view.goto(f"{field.url}/matches/{match_id}/monitor")
    view.wait_for_function("() => window.htmx !== undefined")
    assert "penalized" not in view.locator("#robots").inner_text()
    field.packet_9(state=1, kick_off_team=BLUE, teams=teams())
    field.packet_9(state=2, kick_off_team=BLUE, teams=teams())
    field.packet_9(state=3, kick_off_team=BLUE, secs_remaining=590, teams=teams())
    field.packet_9(state=3, kick_off_team=BLUE, secs_remaining=580, teams=teams(b3=(2, 45)))
    row = view.locator("#robots tr", has_text="b3")
    row.filter(has_text="penalized").wait_for(timeout=10_000)
    assert "s left" in row.inner_text()
    assert "playing" in view.locator("#robots tr", has_text="b1").inner_text()
    field.packet_9(state=3, kick_off_team=BLUE, secs_remaining=535, teams=teams(score=1))
    view.locator("#robots tr", has_text="b3").filter(has_text="playing").wait_for(timeout=10_000)
    # the match page shows the link: version, rate, the fed match
    page = context.new_page()
    page.goto(f"{field.url}/matches/{match_id}")
    link = page.locator("#gc-link")
    assert "RGme version 9 (2015)" in link.inner_text() and "receiving" in link.inner_text()
    context.close()
