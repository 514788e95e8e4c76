"""In Chromium: create a match through the form and see it listed; watch an event arrive live."""

import httpx
import pytest

pytestmark = pytest.mark.browser


def test_create_a_match_through_the_form_and_see_it_listed(live_server, page):
    page.goto(f"{live_server.url}/matches")
    assert page.locator("#matches-table").inner_text().count("No matches yet") == 1
    page.fill("input[name=name]", "Quarter-final")
    page.fill("input[name=home_team]", "rUNSWift")
    page.fill("input[name=away_team]", "B-Human")
    page.click("#match-form button[type=submit]")
    page.wait_for_selector("#matches-table >> text=Quarter-final")
    assert "rUNSWift – B-Human" in page.locator("#matches-table").inner_text()
    page.reload()
    assert "Quarter-final" in page.locator("#matches-table").inner_text()


def test_inline_errors_appear_without_a_reload(live_server, page):
    page.goto(f"{live_server.url}/matches")
    page.fill("input[name=name]", "Same teams")
    page.fill("input[name=home_team]", "HTWK")
    page.fill("input[name=away_team]", "HTWK")
    page.click("#match-form button[type=submit]")
    page.wait_for_selector("#match-form .error")
    assert "must be another team than the home team" in page.locator("#match-form").inner_text()
    assert page.input_value("input[name=name]") == "Same teams"


def test_a_new_event_appears_on_the_match_page_live(live_server, page, match):
    mid = match["id"]
    page.goto(f"{live_server.url}/matches/{mid}")
    page.wait_for_function("() => window.htmx !== undefined")
    page.wait_for_timeout(500)
    httpx.post(
        headers=live_server.headers,
        url=f"{live_server.url}/api/matches/{mid}/events",
        json={
            "events": [
                {"t": 61.0, "actor": "h1", "act": "decide-penalty", "args": {"robot": "b3", "violation": "Pushing"}}
            ]
        },
    )
    page.wait_for_selector("#event-1", timeout=10_000)
    assert "decide-penalty" in page.locator("#event-rows tr").first.inner_text()
