"""The society view and the console, with and without htmx."""

import html
import re

import pytest


@pytest.fixture
def played(client, match):
    mid = match["id"]
    client.post(f"/api/matches/{mid}/formation", json={"formation": "offensive"})
    client.post(
        f"/api/matches/{mid}/events",
        json={
            "events": [
                {"t": 61, "actor": "h1", "act": "check", "args": {"robot": "b3", "violation": "Pushing"}},
                {"t": 62, "actor": "h1", "act": "decide-penalty", "args": {"robot": "b3", "violation": "Pushing"}},
                {"t": 66, "actor": "b6", "act": "communicate", "args": {"receiver": "b2", "channel": "direct"}},
            ]
        },
    )
    return mid


@pytest.mark.parametrize("htmx", [False, True])
def test_society_view(client, played, htmx_headers, htmx):
    r = client.get(f"/matches/{played}/monitor", headers=htmx_headers if htmx else {})
    assert r.status_code == 200 and ("<html" in r.text) is (not htmx)
    assert 'data-scene="penalty-decision"' in r.text and "coach.norms[2]" in r.text
    assert (
        "<strong>h2 or h3 must apply standardRemovalPenalty to b3 by 1:12.0</strong>" in r.text
    )  # N1, in words, bound
    assert re.search(r"6\.0 s left", r.text)  # its deadline is 62 + 10 s; the view stands at the newest event, 66


def test_time_scrubber_shows_the_past(client, played):
    past = client.get(f"/matches/{played}/monitor?t=61.5").text
    assert "coach.norms[2]" not in past and 'data-scene="penalty-decision"' in past and "replay" in past


def test_a_finished_match_opens_at_its_end_not_live(client, played):
    """Followed without a time, a finished match stands at the end of its record, which is no longer live."""
    poses = [{"agent": "b2", "t": 90.0, "x": 0.0, "y": 0.0, "theta": 0.0}]
    assert client.post(f"/api/matches/{played}/poses", json={"poses": poses}).status_code == 201
    assert "live</span>" in client.get(f"/matches/{played}/monitor").text
    for status in ("live", "finished"):
        assert client.patch(f"/api/matches/{played}", json={"status": status}).status_code == 200
    page = client.get(f"/matches/{played}/monitor").text
    assert "90.0 s" in page and "the end</span>" in page and "live</span>" not in page


def _score(page: str) -> str:
    found = re.search(r'<div id="score">(.*?)</div>', page, re.S)
    assert found, "no scoreboard"
    return html.unescape(re.sub(r"<[^>]+>", " ", found.group(1))).split(None, 1)[1].strip()


def _display_goals(page: str) -> list[str]:
    return re.findall(r'<span class="goals">([^<]*)</span>', page)


def _event(t, actor, act, args, source="api"):
    return {"t": t, "actor": actor, "act": act, "args": args, "source": source}


@pytest.mark.parametrize("htmx", [False, True])
def test_the_scoreboard_names_the_teams_and_their_goals(client, played, htmx_headers, htmx):
    goal = _event(70, "h1", "inform", {"receiver": "society", "content": "gameSituation(GoalScored, away)"})
    assert client.post(f"/api/matches/{played}/events", json={"events": [goal]}).status_code == 201
    headers = htmx_headers if htmx else {}
    assert _score(client.get(f"/matches/{played}/monitor", headers=headers).text) == "B-Human 0 – 1 HTWK Robots"
    assert _score(client.get(f"/matches/{played}/monitor?t=65", headers=headers).text) == "B-Human 0 – 0 HTWK Robots"


def test_a_record_of_status_messages_does_not_claim_a_score(client, played, app):
    """The robots' status messages tell the game's states but no goal: their record shows no score, until a goal
    is recorded. The kick-off is stored as the status-message import stores it (the API sets its own source)."""
    from sqlmodel import Session

    from webapp import store
    from webapp.ingest import spl_status
    from webapp.models import EventCreate

    kick_off = EventCreate(
        t=1, actor="h4", act="inform", args={"receiver": "Robots", "content": "'playing'"}, source=spl_status.SOURCE
    )
    with Session(app.state.engine) as session:
        store.append_events(session, played, [kick_off], loc=("csv",))
        session.commit()
    assert _score(client.get(f"/matches/{played}/monitor").text) == "not in the record"
    assert _display_goals(client.get(f"/matches/{played}/display").text) == ["–", "–"]
    goal = _event(70, "h1", "inform", {"receiver": "society", "content": "gameSituation(GoalScored, home)"})
    client.post(f"/api/matches/{played}/events", json={"events": [goal]})
    assert _score(client.get(f"/matches/{played}/monitor").text) == "B-Human 1 – 0 HTWK Robots"
    assert _display_goals(client.get(f"/matches/{played}/display").text) == ["1", "0"]


@pytest.mark.parametrize("htmx", [False, True])
def test_console_lists_the_acts_of_the_role_and_what_it_owes(client, played, htmx_headers, htmx):
    r = client.get(f"/matches/{played}/console?agent=h2", headers=htmx_headers if htmx else {})
    assert r.status_code == 200 and ("<html" in r.text) is (not htmx)
    assert 'id="act-apply-penalty"' in r.text and 'id="act-decide-penalty"' not in r.text  # an a-ref does not decide
    assert "Owed now" in r.text and 'name="arg_robot" value="b3"' in r.text
    href = client.get(f"/matches/{played}/console?agent=h1").text
    assert 'id="act-decide-penalty"' in href and 'id="act-apply-penalty"' not in href


@pytest.mark.parametrize("htmx", [False, True])
def test_console_records_an_act_and_shows_refusals(client, played, htmx_headers, htmx):
    ok = client.post(
        f"/matches/{played}/console",
        headers=htmx_headers if htmx else {},
        follow_redirects=False,
        data={
            "agent": "h2",
            "act": "apply-penalty",
            "t": "65",
            "arg_robot": "b3",
            "arg_penalty": "standardRemovalPenalty",
        },
    )
    assert ok.status_code == (200 if htmx else 303)
    events = client.get(f"/api/matches/{played}/events").json()
    assert events[-1]["act"] == "apply-penalty" and events[-1]["source"] == "console" and events[-1]["actor"] == "h2"
    bad = client.post(
        f"/matches/{played}/console",
        headers=htmx_headers if htmx else {},
        data={"agent": "h1", "act": "decide-penalty", "t": "70", "arg_robot": "b3", "arg_violation": "Dancing"},
    )
    assert bad.status_code == 422 and "'Dancing' is not one of" in html.unescape(bad.text)
    assert len(client.get(f"/api/matches/{played}/events").json()) == len(events)


def test_the_console_records_bound_acts_and_offers_the_receivers_who_enact_the_role(client, played):
    """The head referee owes the request to an assistant: a button per a-ref agent, each recording its key."""
    page = client.get(f"/matches/{played}/console?agent=h1").text
    owed = page[page.index("Owed now") : page.index('id="presses"')]
    for agent in ("h2", "h3"):
        assert f"Record request({agent}, apply-penalty(b3, standardRemovalPenalty))" in owed
        assert f'name="arg_receiver" value="{agent}"' in owed
    assert "Robots" not in owed and "(B" not in owed  # no placeholder is offered
    assert '<option value="h2" >h2 (a-ref)</option>' in page.replace(
        "selected", ""
    )  # the request form names agents with roles
    assert "Record decide-penalty" in page and "It happened earlier" in page  # now, or late by choice
    r = client.post(
        f"/matches/{played}/console",
        data={
            "agent": "h1",
            "act": "inform",
            "t": "63",
            "arg_receiver": "society",
            "arg_content": "decide-penalty(Robots, Pushing, standardRemovalPenalty)",
        },
    )
    assert r.status_code == 422 and "names &#39;Robots&#39; as its robot, which is no agent of this match" in r.text


def test_the_monitor_reads_in_words_lists_each_instance_once_and_filters(client, played):
    page = client.get(f"/matches/{played}/monitor").text
    board = page[page.index('id="obligations"') : page.index('id="owed"')]
    ids = re.findall(r'data-id="([^"]+)"', board)
    assert ids and len(ids) == len(set(ids))  # each instance once
    assert (
        "<code>IF DONE(h-ref, decide-penalty(B, V, P)) THEN OBLIGED(a-ref, apply-penalty(B, P) BEFORE "
        "$applyDeadline)</code>" in board
    )
    assert page.index('id="obligations-section"') < page.index('id="robots"')  # beside the scenes, above the rest
    mine = client.get(f"/matches/{played}/monitor?agent=h2").text
    mine_board = mine[mine.index('id="obligations"') : mine.index('id="owed"')]
    assert "h2 or h3 must apply" in mine_board and "b6 must not" not in mine_board
    violated = client.get(f"/matches/{played}/monitor?state=violated").text
    only = violated[violated.index('id="obligations"') : violated.index('id="owed"')]
    assert "Violated" in only and "<h3>Active" not in only and "b6 must not communicate with b2 (direct)" in only
    assert client.get(f"/matches/{played}/monitor?state=sleeping").status_code == 422


def test_the_scoreboard_shows_a_shoot_out_and_an_illegal_communication_apart_from_the_score(client):
    """GameController 3 (goal.rs, team_message.rs): shoot-out goals are the shots', not the match's; a team's
    illegal communication puts its score at 0 for good. The scoreboard shows both for what they are."""
    from tests.helpers import make_match

    match = make_match(
        client,
        ["b1", "b2", "o1", "o2", "h1", "h4"],
        name="Final",
        home_team="B-Human",
        away_team="HTWK Robots",
        rule_set="spl-2023",
    )
    mid = match["id"]
    say = lambda t, content: _event(t, "h4", "inform", {"receiver": "society", "content": content})  # noqa: E731
    state = lambda t, s: _event(t, "h4", "inform", {"receiver": "Robots", "content": f"'{s}'"})  # noqa: E731
    events = [
        state(1, "playing"),
        say(10, "gameSituation(GoalScored, home)"),
        say(20, "gameSituation(GoalScored, away)"),
        say(30, "gameSituation(IllegalCommunication, away)"),
        state(1200, "finished"),
        say(1200, "gamePhase(penaltyShootout)"),
        say(1201, "gameSituation(KickOff, home)"),
        state(1202, "playing"),
        say(1210, "gameSituation(GoalScored, home)"),
        state(1210, "finished"),
        say(1230, "gameSituation(KickOff, away)"),
        state(1231, "playing"),
    ]
    assert client.post(f"/api/matches/{mid}/events", json={"events": events}).status_code == 201
    page = client.get(f"/matches/{mid}/monitor?t=1240").text
    assert _score(page).startswith("B-Human 1 – 0 HTWK Robots")
    assert "HTWK Robots: illegal communication, score 0" in page
    shootout = re.search(r'<div id="shootout">(.*?)</div>', page, re.S)
    assert shootout is not None
    text = " ".join(html.unescape(re.sub(r"<[^>]+>", " ", shootout.group(1))).split())
    assert text == "Shoot-out 1 – 0 (shots 1 – 1; HTWK Robots shooting, 21 s)"
    assert "penaltyShootout" in page
    before = client.get(f"/matches/{mid}/monitor?t=25").text
    assert _score(before) == "B-Human 1 – 1 HTWK Robots" and 'id="shootout"' not in before


def test_a_finished_match_shows_no_obligation_as_still_running(client, played):
    """At the end of a finished match an open obligation stopped with it: no countdown, said as such."""
    live = client.get(f"/matches/{played}/monitor").text
    assert "s left</span>" in live and "Open when the match ended" not in live
    for status in ("live", "finished"):
        assert client.patch(f"/api/matches/{played}", json={"status": status}).status_code == 200
    page = client.get(f"/matches/{played}/monitor").text
    board = page[page.index('id="obligations"') :]
    assert "Open when the match ended" in board and "the match ended first, 6.0 s before its deadline" in board
    assert 'class="countdown"' not in board and "<h3>Active" not in board
    past = client.get(f"/matches/{played}/monitor?t=63").text  # a time before the end still shows it running
    assert "<h3>Active" in past
