"""In Chromium: a message sent through the API appears on the open GC-op page without a reload, the operator
forwards it, and the public display page shows it."""

import httpx
import pytest
from sqlmodel import Session

from tests.conftest import login
from webapp.auth import accounts

pytestmark = pytest.mark.browser


def _offensive_with_operator(live_server, app, mid: int) -> None:
    """The offensive formation (b6 coaches, h4 is the GC-op), and the operator's account linked to h4."""
    httpx.post(
        headers=live_server.headers,
        url=f"{live_server.url}/api/matches/{mid}/formation",
        json={"formation": "offensive"},
    )
    with Session(app.state.engine) as s:
        accounts.add_user(s, "operator", "operator-password")
        accounts.link_agent(s, "operator", mid, "h4")


def test_message_to_queue_to_display(live_server, browser, app, match):
    mid = match["id"]
    _offensive_with_operator(live_server, app, mid)
    with Session(app.state.engine) as s:
        coach_token = accounts.create_token(s, "coach", match_id=mid, agent="b6")
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    queue = context.new_page()
    login(queue, live_server.url, "operator", "operator-password")
    queue.goto(f"{live_server.url}/matches/{mid}/coach-queue")
    queue.wait_for_function("() => window.htmx !== undefined")
    r = httpx.post(
        f"{live_server.url}/api/matches/{mid}/coach-messages",
        headers={"Authorization": f"Bearer {coach_token}"},
        json={"team": "home", "text": "press left wing", "t": 40},
    )
    assert r.status_code == 201
    message = queue.locator(f"#message-{r.json()['id']}")
    message.wait_for(timeout=10_000)
    assert "✓ noNumbers" in message.inner_text()
    message.locator("button[value=forward]").click()
    queue.wait_for_selector("#decided >> text=press left wing", timeout=10_000)
    display = browser.new_context(viewport={"width": 1600, "height": 900}).new_page()  # public: no login
    display.goto(f"{live_server.url}/matches/{mid}/display")
    display.wait_for_selector("#display-messages >> text=press left wing", timeout=10_000)
    context.close()


def _demo_coach_page(live_server, browser, app):
    """The scripted demo's coach page, open for the admin: the context (to close), the page and the match id."""
    from webapp.demo import load_demo

    with Session(app.state.engine) as s:
        demo, _ = load_demo(s)
        mid = demo.id
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    page = context.new_page()
    login(page, live_server.url)
    page.goto(f"{live_server.url}/matches/{mid}/coach")
    return context, page, mid


def test_the_coach_sees_recognised_players_and_sends_the_suggestion(live_server, browser, app):
    import re

    context, page, _ = _demo_coach_page(live_server, browser, app)
    rows = page.locator("#recognised tbody tr")
    rows.first.wait_for(timeout=10_000)
    assert rows.count() >= 4
    for cell in page.locator("#recognised td.recognised-role").all_inner_texts():
        assert re.fullmatch(r"(goalkeeper|field-player|undecided) \d+ %|too little play seen", cell.strip()), cell
    suggested = page.locator("#suggestion input[name=text]").get_attribute("value")
    page.locator("#suggestion button").click()
    page.wait_for_selector(f"#my-messages >> text={suggested}", timeout=10_000)
    context.close()


def test_the_coach_reviews_the_players_at_a_time_and_comes_back_to_now(live_server, browser, app):
    context, page, mid = _demo_coach_page(live_server, browser, app)
    page.locator("#suggestion").wait_for(timeout=10_000)
    page.wait_for_function("() => window.htmx !== undefined")
    page.fill("#review input[name=t]", "100")
    page.locator("#review button").click()
    page.wait_for_selector("h2 >> text=recognises them at 1:40.00", timeout=10_000)
    assert page.url.endswith(f"/matches/{mid}/coach?t=100")  # the time reviewed is in the address, to share
    assert page.locator("#suggestion").count() == 0 and page.locator("#suggestion-then").is_visible()
    then = page.locator("#recognised tbody").inner_text()
    page.wait_for_timeout(2_500)  # a live refresh, which keeps the time reviewed
    assert page.locator("h2 >> text=recognises them at 1:40.00").count() == 1
    assert page.locator("#recognised tbody").inner_text() == then
    page.fill("input[type=text][name=text]", "hold the line")  # what the coach types is never replaced by the review
    page.locator("#review a").click()
    page.locator("#suggestion").wait_for(timeout=10_000)
    assert page.locator("h2 >> text=recognises them at").count() == 0
    assert page.input_value("input[type=text][name=text]") == "hold the line"
    context.close()


def test_what_the_operator_and_the_coach_type_survives_the_live_refresh(live_server, browser, app, match):
    mid = match["id"]
    _offensive_with_operator(live_server, app, mid)
    with Session(app.state.engine) as s:
        accounts.add_user(s, "coach", "coach-password")
        accounts.link_agent(s, "coach", mid, "b6")
        coach_token = accounts.create_token(s, "coach", match_id=mid, agent="b6")
    r = httpx.post(
        f"{live_server.url}/api/matches/{mid}/coach-messages",
        headers={"Authorization": f"Bearer {coach_token}"},
        json={"team": "home", "text": "go 4 now", "t": 40},
    )
    queue = browser.new_context(viewport={"width": 1280, "height": 900}).new_page()
    login(queue, live_server.url, "operator", "operator-password")
    queue.goto(f"{live_server.url}/matches/{mid}/coach-queue")
    reason = queue.locator(f"#message-{r.json()['id']} input[name=reason]")
    reason.fill("it names a number")
    coach = browser.new_context(viewport={"width": 1280, "height": 900}).new_page()
    login(coach, live_server.url, "coach", "coach-password")
    coach.goto(f"{live_server.url}/matches/{mid}/coach")
    coach.fill("#coach input[name=text]", "keep the ball")
    queue.wait_for_timeout(4500)  # two refreshes of each page, every 2 s
    assert reason.input_value() == "it names a number"
    assert coach.locator("#coach input[name=text]").input_value() == "keep the ball"
    queue.locator(f"#message-{r.json()['id']} button[value=drop]").click()
    queue.wait_for_selector("#decided >> text=it names a number", timeout=10_000)
