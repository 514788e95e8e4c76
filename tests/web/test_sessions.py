"""An expired session or a log-out sends the page to the login page, with its return address (query included),
never into a fragment; after logging in the page opens where it was."""

from __future__ import annotations

from urllib.parse import parse_qs, urlsplit

import httpx
import pytest

from tests.conftest import ADMIN_PASSWORD, login


@pytest.fixture
def anonymous(live_server):
    with httpx.Client(base_url=live_server.url, follow_redirects=False) as c:
        yield c


def _next(location: str) -> str:
    return parse_qs(urlsplit(location).query)["next"][0]


def test_a_page_without_a_session_goes_to_the_login_with_its_query(anonymous):
    r = anonymous.get("/matches/1/monitor?t=30&agent=h2")
    assert r.status_code == 303 and _next(r.headers["location"]) == "/matches/1/monitor?t=30&agent=h2"


def test_a_fragment_without_a_session_redirects_the_page_it_came_from(anonymous, live_server):
    page = f"{live_server.url}/matches/1/console?agent=h2"
    for method in ("GET", "POST"):
        r = anonymous.request(
            method,
            "/matches/1/console?agent=h2&part=owed",
            headers={"HX-Request": "true", "HX-Current-URL": page},
        )
        assert r.status_code == 401 and r.text == ""  # nothing to swap into the fragment
        assert _next(r.headers["HX-Redirect"]) == "/matches/1/console?agent=h2"
    other = anonymous.get(
        "/matches/1/console?part=owed", headers={"HX-Request": "true", "HX-Current-URL": "http://elsewhere/x?y=1"}
    )
    assert _next(other.headers["HX-Redirect"]) == "/matches/1/console?part=owed"  # another site's address is not taken


def test_a_log_out_in_another_tab_sends_the_console_to_the_login_and_back(live_server, browser, match):
    mid = match["id"]
    r = httpx.post(
        f"{live_server.url}/api/matches/{mid}/formation", json={"formation": "offensive"}, headers=live_server.headers
    )
    assert r.status_code in (200, 201), r.text
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    console, other = context.new_page(), context.new_page()
    login(console, live_server.url)
    console.goto(f"{live_server.url}/matches/{mid}/console?agent=h2")
    console.wait_for_selector("#owed-now")
    other.goto(f"{live_server.url}/matches")
    other.click("form[action='/logout'] button")  # the other tab logs out
    console.wait_for_url("**/login?**", timeout=10_000)  # the owed list's refresh finds no session
    assert _next(console.url) == f"/matches/{mid}/console?agent=h2"
    assert console.locator("#console").count() == 0  # a whole login page, not a fragment
    console.fill("input[name=username]", "admin")
    console.fill("input[name=password]", ADMIN_PASSWORD)
    console.click("#login-form button[type=submit]")
    console.wait_for_url(f"**/matches/{mid}/console?agent=h2", timeout=10_000)
    context.close()
