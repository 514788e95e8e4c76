"""The GameController on the pages: the coverage page's mapping table and the link fragment."""


def test_the_coverage_page_shows_how_packets_become_acts(client, match):
    r = client.get(f"/matches/{match['id']}/monitor/coverage")
    assert r.status_code == 200
    html = r.text
    # every change of a packet the thesis's `gamecontroller` table maps (webapp/society/thesis.yaml), listed by hand
    changes = ["state", "half", "game_phase", "set_play", "kick_off", "goal", "goal_undone"]
    changes += ["penalty_started", "penalty_warning", "penalty_ended", "coach_message"]
    for change in changes:
        assert f"<code>{change}</code>" in html
    assert "timed-penalty-started" in html and "player pushing" in html and "Pushing" in html
    data = client.get(f"/api/matches/{match['id']}/monitor/coverage").json()["gamecontroller"]
    assert data["actor"] == "GC-op" and data["penalties"]["9"]["2"]["violation"] == "Pushing"


def test_without_a_bridge_the_link_says_how_to_start_one(client, match, htmx_headers):
    assert client.get("/api/gamecontroller/link").json()["configured"] is False
    page = client.get(f"/matches/{match['id']}")
    assert "TOUCHLINE_GC_CONTROL_PORT" in page.text
    fragment = client.get(f"/gamecontroller?match={match['id']}", headers=htmx_headers)
    assert fragment.status_code == 200 and fragment.text.lstrip().startswith('<div id="gc-link"')
    full = client.get("/gamecontroller")
    assert "<html" in full.text and "GameController link" in full.text
