"""The matches pages, each with and without htmx: a full load gets the page, htmx the fragment."""

import re

import pytest

from tests.helpers import make_match


def _form(**over):
    data = {
        "name": "Semi-final",
        "home_team": "B-Human",
        "away_team": "Nao Devils",
        "competition": "RoboCup 2024",
        "field": "Field B",
        "rule_set": "thesis",
    }
    data.update(over)
    return data


def test_the_root_leads_to_the_matches(client):
    r = client.get("/", follow_redirects=False)
    assert r.status_code == 303 and r.headers["location"] == "/matches"


def test_matches_page_full_and_fragment(client, htmx_headers):
    make_match(client, name="Final")
    full = client.get("/matches")
    assert full.status_code == 200 and "<html" in full.text and "Final" in full.text and 'id="match-form"' in full.text
    fragment = client.get("/matches", headers=htmx_headers)
    assert fragment.status_code == 200 and "<html" not in fragment.text
    assert fragment.text.lstrip().startswith('<table id="matches-table"') and "Final" in fragment.text


def test_create_without_htmx_redirects_to_the_list(client):
    r = client.post("/matches", data=_form(), follow_redirects=False)
    assert r.status_code == 303
    listed = client.get(r.headers["location"])
    assert "Semi-final" in listed.text and 'class="created"' in listed.text
    assert client.get("/api/matches").json()[0]["competition"] == "RoboCup 2024"


def test_create_with_htmx_returns_a_fresh_form_and_the_table_out_of_band(client, htmx_headers):
    r = client.post("/matches", data=_form(), headers=htmx_headers)
    assert r.status_code == 201
    assert 'id="match-form"' in r.text and 'hx-swap-oob="true"' in r.text and "Semi-final" in r.text
    assert "<html" not in r.text


@pytest.mark.parametrize("htmx", [False, True])
@pytest.mark.parametrize(
    ("form", "field", "reason"),
    [
        (_form(name=""), "name", "cannot be empty"),
        (_form(home_team="HTWK", away_team="HTWK"), "away_team", "must be another team than the home team"),
        (_form(rule_set="spl-1999"), "rule_set", "unknown rule set"),
    ],
)
def test_inline_validation_errors(client, htmx_headers, htmx, form, field, reason):
    r = client.post("/matches", data=form, headers=htmx_headers if htmx else {})
    assert r.status_code == 422
    assert ("<html" in r.text) is (not htmx)
    assert reason in r.text
    if field != "__all__":
        assert re.search(rf'name="{field}"[^>]*aria-invalid="true"', r.text, re.S), r.text
    assert client.get("/api/matches").json() == []


def test_match_page_shows_agents_and_the_event_log_newest_first(client, match):
    mid = match["id"]
    client.post(
        f"/api/matches/{mid}/events",
        json={
            "events": [{"t": float(i), "actor": "h1", "act": "check", "args": {"robot": "b2"}} for i in range(1, 61)]
        },
    )
    page = client.get(f"/matches/{mid}")
    assert page.status_code == 200 and "<code>b1</code>" in page.text
    seqs = [int(s) for s in re.findall(r'data-seq="(\d+)"', page.text)]
    assert seqs == list(range(60, 45, -1))  # one page of 15, newest first
    assert f"/matches/{mid}/events?before_seq=46" in page.text and "(45 more, not shown)" in page.text
    assert f'sse-connect="/matches/{mid}/events/stream?after_seq=60"' in page.text


@pytest.mark.parametrize("htmx", [False, True])
def test_older_events_page(client, match, htmx_headers, htmx):
    mid = match["id"]
    client.post(
        f"/api/matches/{mid}/events",
        json={"events": [{"t": float(i), "actor": "b1", "act": "walk"} for i in range(60)]},
    )
    r = client.get(f"/matches/{mid}/events?before_seq=11", headers=htmx_headers if htmx else {})
    assert r.status_code == 200 and ("<html" in r.text) is (not htmx)
    assert [int(s) for s in re.findall(r'data-seq="(\d+)"', r.text)] == list(range(10, 0, -1))
    assert "Older events" not in r.text


def test_unknown_match_page_is_a_404_page(client):
    r = client.get("/matches/4242")
    assert r.status_code == 404 and "<html" in r.text and "match 4242" in r.text


def test_the_event_stream_sends_new_events_as_rows(live_server, match):
    import httpx

    mid = match["id"]
    httpx.post(
        headers=live_server.headers,
        url=f"{live_server.url}/api/matches/{mid}/events",
        json={"events": [{"t": 1.0, "actor": "h1", "act": "check", "args": {"robot": "b5"}}]},
    )
    with httpx.stream(
        "GET", headers=live_server.headers, url=f"{live_server.url}/matches/{mid}/events/stream?after_seq=1", timeout=10
    ) as stream:
        httpx.post(
            headers=live_server.headers,
            url=f"{live_server.url}/api/matches/{mid}/events",
            json={"events": [{"t": 2.0, "actor": "h4", "act": "adjust-clock", "args": {"state": "half-game"}}]},
        )
        received = ""
        for chunk in stream.iter_text():
            received += chunk
            if "\n\n" in received.split(": connected\n\n", 1)[-1]:
                break
    assert "event: event" in received and "id: 2" in received and "adjust-clock" in received and "b5" not in received
