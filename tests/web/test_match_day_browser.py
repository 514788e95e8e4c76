"""A whole match day in Chromium, each person in a browser context of their own: the admin sets the match up on
the pages, the head referee decides a penalty, the assistant applies it, the operator misses the 10-s
announcement, the coach sends two messages, the operator forwards one and drops the other."""

import httpx
import pytest
from sqlmodel import Session

from tests.conftest import login
from webapp.auth import accounts

pytestmark = pytest.mark.browser

PEOPLE = {"referee": "h1", "assistant": "h2", "operator": "h4", "coach": "b6"}
PASSWORD = "match-day-password"


def _person(browser, url: str, name: str):
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    page = context.new_page()
    login(page, url, name, PASSWORD)
    return context, page


def test_a_match_day(live_server, browser, app):
    url = live_server.url
    with Session(app.state.engine) as s:
        for name in PEOPLE:
            accounts.add_user(s, name, PASSWORD)

    # the admin: a match, its agents, the formation, the people linked to agents, started
    admin_context = browser.new_context(viewport={"width": 1280, "height": 900})
    admin = admin_context.new_page()
    login(admin, url)
    admin.goto(f"{url}/matches")
    admin.fill("#match-form input[name=name]", "Final")
    admin.fill("#match-form input[name=home_team]", "B-Human")
    admin.fill("#match-form input[name=away_team]", "HTWK Robots")
    admin.click("#match-form button[type=submit]")
    admin.wait_for_selector("#match-form >> text=Created")
    admin.click("#match-form a:has-text('Final')")
    mid = int(admin.url.rstrip("/").split("/")[-1])
    admin.goto(f"{url}/matches/{mid}/setup")
    admin.click("#agents-setup button:has-text('Add the default agents')")
    admin.wait_for_selector("#agents-setup >> text=Every default agent is there")
    admin.click("button:has-text('Apply the offensive formation')")
    admin.wait_for_selector("text=social model complete")
    for name, agent in PEOPLE.items():
        admin.select_option("#link-form select[name=user]", name)
        admin.select_option("#link-form select[name=agent]", agent)
        admin.click("#link-form button[type=submit]")
        admin.wait_for_selector(f"#links >> text={name} → {agent}")
    admin.click("#match-status button:has-text('Start the match')")
    admin.wait_for_selector("#match-status >> text=The match is live")

    contexts = {name: _person(browser, url, name) for name in PEOPLE}
    referee, assistant, operator, coach = (contexts[n][1] for n in ("referee", "assistant", "operator", "coach"))

    def happened(t: float, robot: str) -> None:
        """Time passes: the record gets an act at t from outside the pages (the console stamps its own at now)."""
        event = {"t": t, "actor": "h1", "act": "check", "args": {"robot": robot, "violation": "Pushing"}}
        r = httpx.post(f"{url}/api/matches/{mid}/events", json={"events": [event]}, headers=live_server.headers)
        assert r.status_code == 201, r.text

    # the head referee decides a removal penalty for b3, then requests it of an assistant in one click
    happened(100, "b1")
    referee.goto(f"{url}/matches/{mid}/console")
    referee.click("#press-robots a:text-is('b3')")  # two presses: the robot, then its violation
    referee.wait_for_selector("#press-robots a.chosen:text-is('b3')")
    referee.click("#press-penalty-Pushing")
    referee.wait_for_selector("#receipt >> text=at 1:40.0: decide-penalty(h1, b3, Pushing, standardRemovalPenalty)")
    referee.wait_for_selector(
        "#owed-now >> text=Record request(h2, apply-penalty(b3, standardRemovalPenalty))", timeout=10_000
    )
    referee.click("#owed-now button:has-text('Record request(h2, apply-penalty(b3, standardRemovalPenalty))')")

    # the assistant sees what is owed, live, and applies it
    assistant.goto(f"{url}/matches/{mid}/console")
    assistant.wait_for_selector("#owed-now >> text=Record apply-penalty(b3, standardRemovalPenalty)", timeout=10_000)
    assistant.click("#owed-now button:has-text('Record apply-penalty(b3, standardRemovalPenalty)')")
    assistant.wait_for_selector("#owed-now >> text=Nothing is owed now", timeout=10_000)

    # the operator owes the 10-s announcement and misses it: the referee's next act is past its deadline
    operator.goto(f"{url}/matches/{mid}/console")
    operator.wait_for_selector("#owed-now >> text=timed-penalty-10sec-left", timeout=10_000)
    happened(150, "b2")
    operator.wait_for_selector(
        "#owed-now .missed >> text=h4 had to set the clock: timed-penalty-10sec-left b3", timeout=10_000
    )

    # the coach sends a good message and one with a number; the operator forwards the first, drops the second
    coach.goto(f"{url}/matches/{mid}/coach")
    coach.fill("#coach input[name=text]", "push up together")
    coach.click("#coach button:has-text('Send to the GC operator')")
    coach.wait_for_selector("#my-messages >> text=push up together", timeout=10_000)
    operator.goto(f"{url}/matches/{mid}/coach-queue")
    first = operator.locator("article.message", has_text="push up together")
    first.wait_for(timeout=10_000)
    first.locator("button[value=forward]").click()
    operator.wait_for_selector("#decided >> text=push up together", timeout=10_000)
    coach.wait_for_selector("#send-button:disabled >> text=Send in 10 s")  # the rule set's interval
    happened(165, "b4")  # time passes: Send comes back with the next live refresh
    coach.fill("#coach input[name=text]", "go 4 now")
    coach.wait_for_selector("#typed-checks >> text=✗ noNumbers: it holds the digit 4", timeout=10_000)  # as typed
    coach.click("#coach button:has-text('Send to the GC operator')", timeout=10_000)
    second = operator.locator("article.message", has_text="go 4 now")
    second.wait_for(timeout=10_000)
    assert "✗ noNumbers" in second.inner_text()
    second.locator("input[name=reason]").fill("it names a number")
    second.locator("button[value=drop]").click()
    operator.wait_for_selector("#decided >> text=it names a number", timeout=10_000)
    coach.wait_for_selector("#my-messages >> text=it names a number", timeout=10_000)  # the coach sees the fate, live

    # what the society view shows of the day, and the public display
    admin.goto(f"{url}/matches/{mid}/monitor?state=fulfilled")  # the newest few by default; a filter keeps more
    assert "did apply standardRemovalPenalty to b3" in admin.locator("#obligations").inner_text()
    admin.goto(f"{url}/matches/{mid}/monitor?state=violated")
    assert "h4 had to set the clock: timed-penalty-10sec-left b3" in admin.locator("#obligations").inner_text()
    display = browser.new_context(viewport={"width": 1600, "height": 900}).new_page()
    display.goto(f"{url}/matches/{mid}/display")
    display.wait_for_selector("#display-messages >> text=push up together", timeout=10_000)
    assert "go 4 now" not in display.locator("#display-messages").inner_text()
    for context, _ in contexts.values():
        context.close()
    admin_context.close()
