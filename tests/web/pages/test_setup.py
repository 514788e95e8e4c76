"""The set-up page, with and without htmx: roles by agent, formations, completeness, switches."""

import re

import pytest

from tests.helpers import make_match


@pytest.mark.parametrize("htmx", [False, True])
def test_setup_page_full_and_fragment(client, match, htmx_headers, htmx):
    r = client.get(f"/matches/{match['id']}/setup", headers=htmx_headers if htmx else {})
    assert r.status_code == 200 and ("<html" in r.text) is (not htmx)
    assert 'id="setup"' in r.text and "social model incomplete" in r.text
    assert 'id="agent-b1"' in r.text and 'id="agent-o1"' not in r.text  # the opponent enacts no role of ours


@pytest.mark.parametrize("htmx", [False, True])
def test_formation_button(client, match, htmx_headers, htmx):
    r = client.post(
        f"/matches/{match['id']}/setup/formation",
        data={"formation": "offensive"},
        headers=htmx_headers if htmx else {},
        follow_redirects=False,
    )
    if htmx:
        assert r.status_code == 200 and "social model complete" in r.text and "fully instantiated" in r.text
    else:
        assert r.status_code == 303
    assert len(client.get(f"/api/matches/{match['id']}/contracts").json()) == 11


@pytest.mark.parametrize("htmx", [False, True])
def test_a_refused_choice_says_why_inline(client, match, htmx_headers, htmx):
    mid = match["id"]
    client.post(f"/matches/{mid}/setup/contract", data={"agent": "h1", "role": "h-ref"})
    r = client.post(
        f"/matches/{mid}/setup/contract", data={"agent": "h2", "role": "h-ref"}, headers=htmx_headers if htmx else {}
    )
    assert r.status_code == 422 and ("<html" in r.text) is (not htmx)
    row = re.search(r'<tr id="agent-h2" class="refused">.*?</tr>', r.text, re.S).group(0)
    assert "a second h-ref is refused" in row
    assert {c["agent"]: c["role"] for c in client.get(f"/api/matches/{mid}/contracts").json()} == {"h1": "h-ref"}


def test_changing_a_role_in_set_up_replaces_it(client, match):
    mid = match["id"]
    client.post(f"/matches/{mid}/setup/formation", data={"formation": "offensive"})
    r = client.post(f"/matches/{mid}/setup/contract", data={"agent": "b3", "role": "defender"}, follow_redirects=False)
    assert r.status_code == 303
    roles = {c["agent"]: c["role"] for c in client.get(f"/api/matches/{mid}/contracts").json()}
    assert roles["b3"] == "defender"
    client.post(f"/matches/{mid}/setup/contract", data={"agent": "b3", "role": ""})
    assert "b3" not in {c["agent"] for c in client.get(f"/api/matches/{mid}/contracts").json()}


def test_switch_history_on_a_timeline(client, match):
    mid = match["id"]
    client.post(f"/api/matches/{mid}/formation", json={"formation": "offensive"})
    client.post(f"/api/matches/{mid}/role-switches", json={"t": 90, "swap": ["b2", "b3"], "decided_by": "coach"})
    page = client.get(f"/matches/{mid}/setup").text
    assert "b2 (defender) ⇄ b3 (attacker)" in page
    assert page.count('class="role-') >= 7  # 5 players, two of them in two roles


@pytest.mark.parametrize("htmx", [False, True])
def test_a_match_is_set_up_started_paused_and_finished_on_the_pages(client, htmx_headers, htmx):
    mid = make_match(client, name="Semi", home_team="B-Human", away_team="rUNSWift")["id"]
    headers = htmx_headers if htmx else {}
    page = client.get(f"/matches/{mid}/setup").text
    assert "Add the default agents (b1, b2, b3, b4, b5, b6, h1, h2, h3, h4, h5, o1" in page
    r = client.post(f"/matches/{mid}/setup/agents", headers=headers, follow_redirects=True)
    assert r.status_code == 200 and "Every default agent is there (17 agents)" in r.text
    agents = {a["key"]: a for a in client.get(f"/api/matches/{mid}/agents").json()}
    assert agents["b3"]["team"] == "home" and agents["o2"]["team"] == "away" and agents["h4"]["kind"] == "human"
    client.post(f"/matches/{mid}/setup/formation", data={"formation": "offensive"})
    r = client.post(
        f"/matches/{mid}/setup/link", headers=headers, data={"user": "admin", "agent": "h4"}, follow_redirects=True
    )
    assert r.status_code == 200 and "admin → <code>h4</code>" in r.text
    bad = client.post(
        f"/matches/{mid}/setup/interaction",
        headers=headers,
        data={"scene": "communicate-coach-message", "parties": "b6 coach"},
    )
    assert bad.status_code == 422 and "parties: write each party as agent=role" in bad.text
    ok = client.post(
        f"/matches/{mid}/setup/interaction",
        headers=headers,
        follow_redirects=True,
        data={"scene": "communicate-coach-message", "parties": "b6=coach, h4=GC-op"},
    )
    assert ok.status_code == 200 and "communicate-coach-message: b6 as coach, h4 as GC-op" in ok.text
    assert client.post(f"/matches/{mid}/setup/status", headers=headers, data={"status": "finished"}).status_code == 409
    for status, button in (
        ("live", "Pause the match"),
        ("paused", "Resume the match"),
        ("live", "Finish the match"),
        ("finished", "It is over"),
    ):
        r = client.post(f"/matches/{mid}/setup/status", headers=headers, data={"status": status}, follow_redirects=True)
        assert r.status_code == 200 and f"The match is {status}" in r.text and button in r.text
    assert client.get(f"/api/matches/{mid}").json()["status"] == "finished"


def test_the_status_over_the_api_admins_only(client, match, app):
    mid = match["id"]
    r = client.patch(f"/api/matches/{mid}", json={"status": "finished"})
    assert r.status_code == 409 and "it can become live, not finished" in r.text
    assert client.patch(f"/api/matches/{mid}", json={"status": "live"}).json()["status"] == "live"
    assert client.patch(f"/api/matches/{mid}", json={"status": "asleep"}).status_code == 422
    from sqlmodel import Session

    from webapp.auth import accounts

    with Session(app.state.engine) as session:
        user = accounts.add_user(session, "ref", "referee-password-1", admin=False)
        referee = accounts.create_token(session, "ref-token", user=user)
    r = client.patch(f"/api/matches/{mid}", json={"status": "paused"}, headers={"Authorization": f"Bearer {referee}"})
    assert r.status_code == 403 and client.get(f"/api/matches/{mid}").json()["status"] == "live"
