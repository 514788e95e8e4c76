"""In Chromium: the society view follows the match live, and the console records what is owed in one click."""

import httpx
import pytest

from tests.conftest import login

pytestmark = pytest.mark.browser


def test_an_obligation_appears_live_and_the_console_fulfils_it(live_server, browser, match):
    mid = match["id"]
    httpx.post(
        headers=live_server.headers,
        url=f"{live_server.url}/api/matches/{mid}/formation",
        json={"formation": "offensive"},
    )
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    view, console = context.new_page(), context.new_page()
    login(view, live_server.url)
    view.goto(f"{live_server.url}/matches/{mid}/monitor")
    view.wait_for_function("() => window.htmx !== undefined")
    httpx.post(
        headers=live_server.headers,
        url=f"{live_server.url}/api/matches/{mid}/events",
        json={
            "events": [
                {"t": 100, "actor": "h1", "act": "decide-penalty", "args": {"robot": "b3", "violation": "Pushing"}}
            ]
        },
    )
    view.wait_for_selector(
        "#obligations article.ob.active >> text=must apply standardRemovalPenalty to b3", timeout=10_000
    )
    console.goto(f"{live_server.url}/matches/{mid}/console?agent=h2")
    console.click("form.act.owed button:has-text('Record apply-penalty(b3')")
    console.wait_for_selector("#console")
    view.wait_for_selector(
        "#obligations article.ob.fulfilled >> text=did apply standardRemovalPenalty to b3", timeout=10_000
    )
    assert "h2" in view.locator("#obligations article.ob.fulfilled").first.inner_text()
    context.close()


def test_the_console_and_the_slider_follow_the_match_without_a_reload(live_server, browser, match):
    mid, h, url = match["id"], live_server.headers, live_server.url
    httpx.post(headers=h, url=f"{url}/api/matches/{mid}/formation", json={"formation": "offensive"})
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    console, view = context.new_page(), context.new_page()
    login(console, url)
    console.goto(f"{url}/matches/{mid}/console?agent=h2")
    console.wait_for_selector("#owed-now >> text=Nothing is owed now")
    view.goto(f"{url}/matches/{mid}/monitor")
    view.wait_for_function("() => window.htmx !== undefined")
    assert view.get_attribute("#t-range", "max") == "0.0"
    httpx.post(
        headers=h,
        url=f"{url}/api/matches/{mid}/events",
        json={
            "events": [
                {"t": 100, "actor": "h1", "act": "decide-penalty", "args": {"robot": "b3", "violation": "Pushing"}}
            ]
        },
    )
    console.wait_for_selector("#owed-now >> text=Record apply-penalty(b3, standardRemovalPenalty)", timeout=10_000)
    view.wait_for_function("() => Number(document.getElementById('t-range').max) === 100", timeout=10_000)
    httpx.post(
        headers=h,
        url=f"{url}/api/matches/{mid}/events",
        json={"events": [{"t": 130, "actor": "h1", "act": "check", "args": {"robot": "b2"}}]},
    )
    # the deadline (110 s) passed: the console shows the obligation as missed, not gone
    console.wait_for_selector(
        "#owed-now .missed >> text=h2 or h3 had to apply standardRemovalPenalty to b3 by 1:50.0", timeout=10_000
    )
    view.wait_for_function("() => Number(document.getElementById('t-range').max) === 130", timeout=10_000)
    context.close()
