"""In Chromium, at a phone's 390 px and a laptop's 1280 px: no page is wider than the window."""

import httpx
import pytest

from tests.conftest import login

pytestmark = pytest.mark.browser

WIDTHS = [390, 1280]
OFFENDERS = """(width) => [...document.querySelectorAll('body *')]
  .filter(e => e.getBoundingClientRect().right > width + 1)
  .slice(-3)
  .map(e => e.tagName.toLowerCase() + (e.id ? '#' + e.id : '')
    + (e.className ? '.' + String(e.className).split(' ')[0] : ''))"""


@pytest.fixture
def busy_match(live_server, match):
    """A match with agents, contracts, scenes, obligations, violations and coach messages: the pages' widest content."""
    mid, h, url = match["id"], live_server.headers, live_server.url
    httpx.post(f"{url}/api/matches/{mid}/formation", headers=h, json={"formation": "offensive"})
    events = [
        {
            "t": 1.0 * i,
            "actor": "h1",
            "act": "decide-penalty",
            "args": {"robot": f"b{2 + i % 4}", "violation": "Pushing"},
        }
        for i in range(1, 30)
    ]
    events += [
        {"t": 40.0, "actor": "h5", "act": "request", "args": {"receiver": "h1", "content": "pickup(b4)"}},
        {"t": 41.0, "actor": "b6", "act": "communicate", "args": {"receiver": "b2", "channel": "direct"}},
    ]
    assert httpx.post(f"{url}/api/matches/{mid}/events", headers=h, json={"events": events}).status_code == 201
    httpx.post(
        f"{url}/api/matches/{mid}/coach-messages",
        headers=h,
        json={"team": "home", "text": "push up together on the left side", "t": 42},
    )
    return mid


@pytest.mark.parametrize("width", WIDTHS)
def test_no_page_overflows_the_window(live_server, browser, busy_match, width):
    mid = busy_match
    pages = [
        "/matches",
        f"/matches/{mid}",
        f"/matches/{mid}/monitor",
        f"/matches/{mid}/console?agent=h1",
        f"/matches/{mid}/coach-queue",
        f"/matches/{mid}/coach",
        f"/matches/{mid}/display",
        f"/matches/{mid}/setup",
        f"/matches/{mid}/monitor/coverage",
        "/society",
        "/society/roles",
        "/society/roles/GC-op",
        "/society/scenes",
        "/society/scenes/penalty-decision",
        "/society/norm-library",
        "/society/parameters",
        "/society/verification",
        "/society/dependencies",
        "/login",
    ]
    context = browser.new_context(viewport={"width": width, "height": 900})
    page = context.new_page()
    login(page, live_server.url)
    too_wide = {}
    for path in pages:
        page.goto(f"{live_server.url}{path}")
        page.wait_for_load_state("load")
        scroll = page.evaluate("() => document.documentElement.scrollWidth")
        if scroll > width:
            too_wide[path] = (scroll, page.evaluate(OFFENDERS, width))
    context.close()
    assert too_wide == {}, f"pages wider than {width} px: {too_wide}"
