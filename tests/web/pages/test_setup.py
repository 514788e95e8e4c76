"""The set-up page, with and without htmx: roles by agent, formations, completeness, switches."""

import re

import pytest


@pytest.mark.parametrize("htmx", [False, True])
def test_setup_page_full_and_fragment(client, match, htmx_headers, htmx):
    r = client.get(f"/matches/{match['id']}/setup", headers=htmx_headers if htmx else {})
    assert r.status_code == 200 and ("<html" in r.text) is (not htmx)
    assert 'id="setup"' in r.text and "social model incomplete" in r.text
    assert 'id="agent-b1"' in r.text and 'id="agent-o1"' not in r.text  # the opponent enacts no role of ours


@pytest.mark.parametrize("htmx", [False, True])
def test_formation_button(client, match, htmx_headers, htmx):
    r = client.post(f"/matches/{match['id']}/setup/formation", data={"formation": "offensive"},
                    headers=htmx_headers if htmx else {}, follow_redirects=False)
    if htmx:
        assert r.status_code == 200 and "social model complete" in r.text and "fully instantiated" in r.text
    else:
        assert r.status_code == 303
    assert len(client.get(f"/api/matches/{match['id']}/contracts").json()) == 11


@pytest.mark.parametrize("htmx", [False, True])
def test_a_refused_choice_says_why_inline(client, match, htmx_headers, htmx):
    mid = match["id"]
    client.post(f"/matches/{mid}/setup/contract", data={"agent": "h1", "role": "h-ref"})
    r = client.post(f"/matches/{mid}/setup/contract", data={"agent": "h2", "role": "h-ref"}, headers=htmx_headers if htmx else {})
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
