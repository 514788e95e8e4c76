"""In Chromium, at 1280 and at 390 px: the game recorded by presses only, no notation typed. The operator's
ready, set and playing (each enabled only when it is legal, the reason shown when not), the head referee's
kick-off, a penalty as robot then violation, and a goal; a double press records once; the match clock never
goes back."""

from __future__ import annotations

import httpx
import pytest

from tests.conftest import login

pytestmark = pytest.mark.browser


@pytest.mark.parametrize("width", [1280, 390])
def test_a_kick_off_and_a_goal_by_presses(live_server, browser, match, width):
    mid, h, url = match["id"], live_server.headers, live_server.url
    assert httpx.post(f"{url}/api/matches/{mid}/formation", json={"formation": "offensive"}, headers=h).is_success
    assert httpx.patch(f"{url}/api/matches/{mid}", json={"status": "live"}, headers=h).is_success
    context = browser.new_context(viewport={"width": width, "height": 900})
    operator, referee = context.new_page(), context.new_page()
    login(operator, url)
    operator.goto(f"{url}/matches/{mid}/console?agent=h4")
    referee.goto(f"{url}/matches/{mid}/console?agent=h1")
    clock: list[float] = []

    def now() -> None:
        clock.append(httpx.get(f"{url}/api/matches/{mid}/state", headers=h).json()["t"])

    def press(page, key: str, receipt: str) -> None:
        page.click(f"#press-{key}")
        page.locator("#receipt").filter(has_text=receipt).wait_for(timeout=10_000)
        now()

    assert operator.is_disabled("#press-game-set")  # set comes after ready: said, not hidden in a tooltip
    assert "set comes after ready" in operator.inner_text("#why-game-set")
    operator.dblclick("#press-game-ready")  # a double press
    operator.locator("#receipt").filter(has_text="'ready'").wait_for(timeout=10_000)
    now()
    press(operator, "game-set", "'set'")
    referee.reload()
    press(referee, "kick-off-home", "gameSituation(KickOff, home)")
    press(operator, "game-playing", "'playing'")
    referee.reload()
    assert referee.is_disabled("#press-kick-off-home")  # no kick-off once play runs
    referee.click("#press-robots a:text-is('b3')")
    referee.wait_for_selector("#press-robots a.chosen:text-is('b3')")
    press(referee, "penalty-Pushing", "decide-penalty(h1, b3, Pushing, standardRemovalPenalty)")
    press(referee, "goal-home", "gameSituation(GoalScored, home)")
    state = httpx.get(f"{url}/api/matches/{mid}/state", headers=h).json()
    assert state["score"] == {"home": 1} and state["clock"]["phase"] == "playing"
    acts = httpx.get(f"{url}/api/matches/{mid}/events", headers=h).json()
    assert [e["args"].get("content") for e in acts].count("'ready'") == 1  # the double press recorded once
    assert all(e["source"] == "console" for e in acts)  # every act by a press
    assert clock == sorted(clock)  # the match clock never went back
    for page in (operator, referee):
        assert page.evaluate("document.documentElement.scrollWidth <= window.innerWidth + 1")  # no overflow
    context.close()
