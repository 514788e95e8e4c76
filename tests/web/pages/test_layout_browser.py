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


def _measured(browser, url: str, viewport: dict, pages: list[str], extent: str) -> dict[str, tuple[int, list]]:
    """Each page's document extent (scrollWidth or scrollHeight) in a logged-in browser of that size, with the
    elements that stick out past the window's width."""
    context = browser.new_context(viewport=viewport)
    page = context.new_page()
    login(page, url)
    found = {}
    for path in pages:
        page.goto(f"{url}{path}")
        page.wait_for_load_state("load")
        size = page.evaluate(f"() => document.documentElement.{extent}")
        found[path] = (size, page.evaluate(OFFENDERS, viewport["width"]))
    context.close()
    return found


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
    widths = _measured(browser, live_server.url, {"width": width, "height": 900}, pages, "scrollWidth")
    too_wide = {path: (scroll, offenders) for path, (scroll, offenders) in widths.items() if scroll > width}
    assert too_wide == {}, f"pages wider than {width} px: {too_wide}"


PHONE = {"width": 390, "height": 844}
SCREENS = 5.5  # "about five phone screens": a page a person reads through, its long parts paged or folded


def test_no_page_of_the_demo_is_taller_than_about_five_phone_screens(live_server, browser, app):
    """Both demo matches (the scripted one, with every scene and fate, and the real half), and the society's pages,
    at a phone's size with their default filters: each ends within about five screens, and a page that holds back
    rows says how many."""
    from sqlmodel import Session

    from webapp.demo import load_demo_matches

    with Session(app.state.engine) as session:
        scripted, real = (m.id for m, _ in load_demo_matches(session))
    pages = ["/matches", "/recognition"] + [
        f"/society{p}" for p in ("", "/roles", "/roles/h-ref", "/scenes", "/scenes/kick-off", "/norm-library")
    ]
    pages += [f"/society{p}" for p in ("/parameters", "/verification", "/dependencies", "/ontology", "/norm-analysis")]
    for mid in (scripted, real):
        pages += [f"/matches/{mid}{p}" for p in ("", "/monitor", "/console?agent=h1", "/coach-queue", "/coach")]
        pages += [f"/matches/{mid}{p}" for p in ("/display", "/setup", "/monitor/coverage")]
    heights = _measured(browser, live_server.url, PHONE, pages, "scrollHeight")
    tall = {path: round(h / PHONE["height"], 1) for path, (h, _) in heights.items() if h > SCREENS * PHONE["height"]}
    assert tall == {}, f"pages taller than {SCREENS} phone screens: {tall}"
    context = browser.new_context(viewport=PHONE)
    page = context.new_page()
    login(page, live_server.url)
    page.goto(f"{live_server.url}/matches/{scripted}")
    held_back = page.locator("#older-events").inner_text()
    context.close()
    assert "more, not shown" in held_back
