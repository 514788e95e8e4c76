"""In Chromium: a match opened from a GameController 3 log shows the SPL's statistics, what was skipped and where
the monitor did not follow the log, on its own page."""

from __future__ import annotations

import pytest
from sqlmodel import Session

from tests.conftest import login
from tests.gc3log.logs import LogWriter, Tagged
from webapp.gc3log.importer import import_log

pytestmark = pytest.mark.browser


def test_the_match_page_shows_what_the_log_held(live_server, browser, app, tmp_path):
    w = LogWriter("2025", messages=3)
    w.state()
    w.set_state("ready", "startSetPlay", {"side": "home", "setPlay": "kickOff"})
    w.run(2, status=True)
    w.set_state("set", "waitForSetPlay")
    w.set_state("playing", "freeSetPlay")
    w.penalize("away", 3, "foul", "playerPushing", 45)
    w.run(3, status=True)
    w.goal("home")
    for _ in range(4):
        w.team_message("away")  # one over the budget of 3
    w.item(Tagged("statusMessage", host="10.0.5.1", data="???"))  # damaged: skipped with its line
    path = w.write(tmp_path / "log_2025-07-18_10-00-00_B-Human_HTWK-Robots.yaml")
    with Session(app.state.engine) as session:
        match, summary = import_log(session, path)
        mid = match.id
    assert summary["damaged"] == 1
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    page = context.new_page()
    login(page, live_server.url)
    page.goto(f"{live_server.url}/matches/{mid}")
    table = page.locator("#gc3-statistics-1")
    assert "B-Human (5; black, goalkeeper blue)" in table.inner_text()
    goals = page.locator("#gc3-statistics-1 td[data-stat=goals]").all_inner_texts()
    assert goals == ["1", "0"]
    assert page.locator("#gc3-statistics-1 td[data-stat=penalty-pushing]").all_inner_texts() == ["0", "1"]
    messages = page.locator("#gc3-statistics-1 td[data-stat=messages]").all_inner_texts()
    assert messages[0].startswith("0 of 3") and "1 over the budget" in messages[1]
    skipped = page.locator("#gc3-damage-1")
    assert not skipped.locator("ul.damage").is_visible()  # folded until opened
    skipped.locator("summary").click()
    assert "a status message whose data is not base64" in skipped.locator("ul.damage").inner_text()
    findings = page.locator("#gc3-findings-1")
    findings.locator("summary").click()
    assert "agree with every game state the log recorded" in findings.inner_text()
    differs = page.locator("#gc3-parameters-1")  # its budget of 3 team messages is not the rule set's 1200
    differs.locator("summary").click()
    assert "messagesPerTeam is 3" in differs.inner_text() and "messageBudget 1200" in differs.inner_text()
    context.close()
