"""The queue, the coach's page and the display, with and without htmx."""

import pytest


@pytest.fixture
def queued(client, match):
    mid = match["id"]
    client.post(f"/api/matches/{mid}/formation", json={"formation": "offensive"})
    client.post(f"/api/matches/{mid}/coach-messages", json={"team": "home", "text": "press left", "t": 10})
    client.post(f"/api/matches/{mid}/coach-messages", json={"team": "home", "text": "pass to 3", "t": 30})
    return mid


@pytest.mark.parametrize("htmx", [False, True])
def test_queue_page(client, queued, htmx_headers, htmx):
    r = client.get(f"/matches/{queued}/coach-queue", headers=htmx_headers if htmx else {})
    assert r.status_code == 200 and ("<html" in r.text) is (not htmx)
    assert "press left" in r.text and "the norm obliges the GC-op to drop it" in r.text and "override" in r.text


@pytest.mark.parametrize("htmx", [False, True])
def test_forward_from_the_queue_page(client, queued, htmx_headers, htmx):
    messages = client.get(f"/api/matches/{queued}/coach-messages").json()
    r = client.post(
        f"/matches/{queued}/coach-queue/{messages[0]['id']}",
        data={"decision": "forward"},
        headers=htmx_headers if htmx else {},
        follow_redirects=False,
    )
    assert r.status_code == (200 if htmx else 303)
    refused = client.post(
        f"/matches/{queued}/coach-queue/{messages[1]['id']}",
        data={"decision": "forward"},
        headers=htmx_headers if htmx else {},
    )
    assert refused.status_code == 422 and "takes override with a reason" in refused.text
    assert [m["status"] for m in client.get(f"/api/matches/{queued}/coach-messages").json()] == ["forwarded", "pending"]


@pytest.mark.parametrize("htmx", [False, True])
def test_coach_page(client, queued, htmx_headers, htmx):
    r = client.get(f"/matches/{queued}/coach", headers=htmx_headers if htmx else {})
    assert r.status_code == 200 and ("<html" in r.text) is (not htmx)
    assert "pass to 3" in r.text and "✗ noNumbers" in r.text and 'id="next-allowed"' in r.text


def test_display_is_public_and_shows_only_the_match(anon, client, queued):
    messages = client.get(f"/api/matches/{queued}/coach-messages").json()
    client.post(f"/api/matches/{queued}/coach-messages/{messages[0]['id']}/forward", json={"t": 12})
    r = anon.get(f"/matches/{queued}/display")
    assert r.status_code == 200 and "press left" in r.text and "pass to 3" not in r.text
    assert "Log out" not in r.text and "/matches/" not in r.text.replace(f"/matches/{queued}/display", "")
    assert (
        anon.get(f"/matches/{queued}/coach-queue", follow_redirects=False).status_code == 303
    )  # the queue is not public


def test_people_who_may_not_decide_or_send_are_not_offered_the_buttons(app, client, queued):
    from fastapi.testclient import TestClient
    from sqlmodel import Session

    from webapp.auth import accounts

    with Session(app.state.engine) as s:
        user = accounts.add_user(s, "referee", "a-password-9")
        accounts.link_agent(s, "referee", queued, "h1")
        token = accounts.create_token(s, "referee-token", user=user)
    with TestClient(app, headers={"Authorization": f"Bearer {token}"}) as referee:
        queue = referee.get(f"/matches/{queued}/coach-queue").text
        assert 'value="forward"' not in queue and "Only the GC operator (h4) forwards or drops it." in queue
        page = referee.get(f"/matches/{queued}/coach").text
        assert "Send to the GC operator" not in page and "Only our coach (b6) sends messages." in page
    assert 'value="forward"' in client.get(f"/matches/{queued}/coach-queue").text  # an admin may


def test_the_displays_delay_elapses_by_the_wall_clock_while_the_match_clock_stands(client, app):
    """Under the 2014 rules a forwarded message reaches the players 3-6 s later: with no new event and the clock
    standing, it appears once that much wall time has passed."""
    import time

    mid = client.post(
        "/api/matches", json={"name": "m", "home_team": "A", "away_team": "B", "rule_set": "spl-2014"}
    ).json()["id"]
    keys = [f"b{n}" for n in range(1, 7)] + [f"h{n}" for n in range(1, 6)]
    client.post(f"/api/matches/{mid}/agents", json={"agents": [{"key": k} for k in keys]})
    client.post(f"/api/matches/{mid}/formation", json={"formation": "offensive"})
    message = client.post(
        f"/api/matches/{mid}/coach-messages", json={"team": "home", "text": "keep the shape", "t": 10}
    ).json()
    assert client.post(f"/api/matches/{mid}/coach-messages/{message['id']}/forward", json={"t": 10}).status_code == 200
    assert "keep the shape" not in client.get(f"/matches/{mid}/display").text  # 3-6 s still to go
    deadline = time.monotonic() + 10
    while "keep the shape" not in client.get(f"/matches/{mid}/display").text:
        assert time.monotonic() < deadline, "the message never reached the display"
        time.sleep(0.5)


def test_an_empty_message_is_refused_in_words_and_nothing_is_stored(client, queued):
    before = len(client.get(f"/api/matches/{queued}/coach-messages").json())
    for blank in ("", "   "):
        r = client.post(f"/matches/{queued}/coach", data={"text": blank}, headers={"HX-Request": "true"})
        assert r.status_code == 422 and "an empty message says nothing" in r.text
    api = client.post(f"/api/matches/{queued}/coach-messages", json={"team": "home", "text": " ", "t": 40})
    assert api.status_code == 422 and api.json()["detail"][0]["loc"] == ["body", "text"]
    assert len(client.get(f"/api/matches/{queued}/coach-messages").json()) == before


def test_the_checks_and_the_bytes_as_the_coach_types(client, queued):
    """The same checks the queue shows, at now (30 s: the team's last passing message was at 10 s)."""
    r = client.get(f"/matches/{queued}/coach/check", params={"text": "go 4 now"}, headers={"HX-Request": "true"})
    assert r.status_code == 200 and "8 of 20 bytes" in r.text
    assert "✗ noNumbers: it holds the digit 4" in r.text and "✓ human-readable" in r.text
    long = client.get(f"/matches/{queued}/coach/check", params={"text": "keep the ball wide and low"}).text
    assert "26 of 20 bytes · 6 too many" in long and "✗ size: it takes 26 bytes" in long
    assert "An empty message is not sent" in client.get(f"/matches/{queued}/coach/check", params={"text": " "}).text


def test_send_waits_with_its_seconds_left_and_reasons_show_without_hover(client, queued):
    """The interval counts from the team's last message that passed it ("pass to 3" at 30 s; now is 30 s)."""
    page = client.get(f"/matches/{queued}/coach").text
    assert 'id="send-button" disabled aria-disabled="true">Send in 10 s' in page
    later = {"t": 45, "actor": "h1", "act": "check", "args": {"robot": "b2", "violation": "Pushing"}}
    assert client.post(f"/api/matches/{queued}/events", json={"events": [later]}).status_code == 201
    assert 'id="send-button">Send to the GC operator' in client.get(f"/matches/{queued}/coach").text
    sent = client.post(f"/matches/{queued}/coach", data={"text": "press right"}, headers={"HX-Request": "true"})
    assert 'id="send-button" disabled aria-disabled="true">Send in 10 s' in sent.text
    assert "✗ noNumbers: it holds the digit 3" in sent.text  # "pass to 3": its reason, not in a tooltip
    assert 'title="' not in sent.text[sent.text.index('id="my-messages"') :]


def test_the_queue_marks_new_and_stale_messages(client, queued):
    """At 30 s the message of 30 s is new; the one of 10 s waits longer than the 10 s between messages."""
    page = client.get(f"/matches/{queued}/coach-queue").text
    assert "1 new" in page and "1 waiting longer than 10 s" in page
    first = page[page.index("press left") :]
    assert "stale: waiting longer than 10 s" in first[: first.index("</article>")]
    assert 'aria-live="polite" id="queue-news"' in page
