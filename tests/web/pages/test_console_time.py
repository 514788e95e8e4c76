"""The console's acts are stamped at the match's now by the server: a page loaded earlier cannot move the match's
clock; a late entry is an explicit choice, marked late and bounded by the rule set's $lateEntryMax; a finished
match takes no act; every press answers with a receipt."""

from __future__ import annotations

import html
import re

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tests.web.pages.test_monitor import played  # noqa: F401 (the fixture)

APPLY = {"agent": "h2", "act": "apply-penalty", "arg_robot": "b3", "arg_penalty": "standardRemovalPenalty"}


def post(client, mid, **form):
    return client.post(f"/matches/{mid}/console", data={**APPLY, **form}, headers={"HX-Request": "true"})


def events(client, mid):
    return client.get(f"/api/matches/{mid}/events").json()


def test_an_act_is_stamped_at_now_whatever_the_page_sent(client, played):  # noqa: F811
    """The played match stands at its newest event (66 s): a stale or a future `t` from the page changes nothing."""
    for stale in ("20", "500", ""):
        r = post(client, played, t=stale)
        assert r.status_code == 200, r.text
        newest = events(client, played)[-1]
        assert newest["t"] == 66.0 and newest["source"] == "console"
        assert f"Recorded #{newest['seq']} at 1:06.0: apply-penalty(h2, b3, standardRemovalPenalty)" in r.text
    assert client.get(f"/api/matches/{played}/state").json()["t"] == 66.0  # the clock did not move


def test_a_late_entry_is_at_the_time_it_happened_and_marked_late(client, played):  # noqa: F811
    r = post(client, played, late="1:02.5")
    assert r.status_code == 200, r.text
    newest = events(client, played)[-1]
    assert newest["t"] == 62.5 and newest["source"] == "console, late at 1:06.0"
    assert "at 1:02.5 (entered late): apply-penalty" in r.text
    assert post(client, played, late="64").status_code == 200 and events(client, played)[-1]["t"] == 64.0
    log = client.get(f"/matches/{played}/events").text
    assert "console, late at 1:06.0" in log  # the event log shows it as late


def test_a_late_entry_ahead_of_now_or_too_far_back_or_unreadable_is_refused_in_words(client, played):  # noqa: F811
    stored = len(events(client, played))
    ahead = post(client, played, late="1:30")
    assert ahead.status_code == 422 and "1:30.0 is ahead of the match's now (1:06.0)" in html.unescape(ahead.text)
    client.post(
        f"/api/matches/{played}/events",
        json={"events": [{"t": 300, "actor": "h1", "act": "check", "args": {"robot": "b2", "violation": "Pushing"}}]},
    )
    back = post(client, played, late="2:00")
    text = html.unescape(back.text)
    assert back.status_code == 422 and "180 s before now (5:00.0)" in text and "by 120 s at most" in text
    for bad in ("soon", "1:75", "-3", "nan"):
        r = post(client, played, late=bad)
        assert r.status_code == 422 and "write the match time as 1:12 or as seconds" in html.unescape(r.text)
    assert len(events(client, played)) == stored + 1  # only the check posted over the API


def test_a_refused_form_keeps_its_own_values_only(client, played):  # noqa: F811
    r = post(client, played, late="9:00", arg_robot="b4")
    page = r.text
    own = page[page.index('id="act-apply-penalty"') :]
    own = own[: own.index("</form>")]
    assert 'value="9:00"' in own and '<option value="b4" selected' in own
    forms = re.findall(r'<form[^>]*class="act" id="act-([a-z-]+)".*?</form>', page, re.S)
    assert len(forms) >= 2  # the a-ref's other acts
    for other in re.findall(r'<form[^>]*class="act" id="act-(?!apply-penalty")[a-z-]+".*?</form>', page, re.S):
        assert 'value="b4" selected' not in other and 'value="9:00"' not in other


def test_a_finished_match_refuses_acts_in_words(client, played):  # noqa: F811
    for status in ("live", "finished"):
        assert client.patch(f"/api/matches/{played}", json={"status": status}).status_code == 200
    stored = len(events(client, played))
    r = post(client, played)
    assert r.status_code == 409 and "is finished: no act is recorded after its end" in html.unescape(r.text)
    assert len(events(client, played)) == stored
    page = client.get(f"/matches/{played}/console?agent=h2").text
    assert 'id="finished"' in page and 'id="act-apply-penalty"' not in page


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.one_of(st.floats(-1e6, 1e6, allow_nan=False).map(str), st.text(max_size=6)), max_size=5))
def test_whatever_times_the_pages_send_the_match_s_now_never_goes_back(client, played, stale):  # noqa: F811
    """State at t depends on what happened up to t, and now is the server's: presses carrying any `t` at all
    leave every act at or after the one before it, and the match's now where it was."""
    before = client.get(f"/api/matches/{played}/state").json()["t"]
    for t in stale:
        post(client, played, t=t)
    ts = [e["t"] for e in events(client, played)]
    assert ts == sorted(ts) and client.get(f"/api/matches/{played}/state").json()["t"] == before


def test_a_double_press_records_once(client, played):  # noqa: F811
    """A press carries its token: the second of two presses gets the first one's receipt and stores nothing."""
    before = len(events(client, played))
    press = {
        "agent": "h4",
        "act": "inform",
        "arg_receiver": "Robots",
        "arg_content": "'ready'",
        "token": "abc-game-ready",
    }
    first = client.post(f"/matches/{played}/console", data=press, headers={"HX-Request": "true"})
    second = client.post(f"/matches/{played}/console", data=press, headers={"HX-Request": "true"})
    assert first.status_code == second.status_code == 200
    stored = events(client, played)
    assert len(stored) == before + 1 and stored[-1]["args"]["content"] == "'ready'"
    receipt = f"Recorded #{stored[-1]['seq']} at 1:06.0: inform(h4, Robots, &#39;ready&#39;)"
    assert receipt in first.text and receipt in second.text


def test_an_act_is_undone_by_its_author_within_the_window_and_the_monitor_follows(client, played):  # noqa: F811
    """corrections: an author takes its own act back within 30 s of match time (a withdraw that corrects it);
    the monitor folds the record without it."""
    r = post(client, played)  # apply-penalty(h2, b3, ...) at 66 s
    applied = events(client, played)[-1]
    assert f'name="corrects" value="{applied["seq"]}"' in r.text and "Undo" in r.text
    assert client.get(f"/api/matches/{played}/state").json()["robots"]["b3"]["state"] == "penalized"
    undo = {"agent": "h2", "act": "withdraw", "corrects": str(applied["seq"]), "arg_reason": "undone by its author"}
    done = client.post(f"/matches/{played}/console", data=undo, headers={"HX-Request": "true"})
    assert done.status_code == 200 and f"Took back #{applied['seq']} at 1:06.0" in done.text
    taken = events(client, played)[-1]
    assert taken["act"] == "withdraw" and taken["corrects_seq"] == applied["seq"]
    assert client.get(f"/api/matches/{played}/state").json()["robots"]["b3"]["state"] != "penalized"
    assert 'id="undo"' not in done.text  # nothing more of h2's to undo
    no_reason = client.post(
        f"/matches/{played}/console", data={**undo, "arg_reason": " "}, headers={"HX-Request": "true"}
    )
    assert no_reason.status_code == 422 and "say why the act is taken back" in no_reason.text


def test_taking_back_follows_the_corrections_rights(app, client, played, live_server):  # noqa: F811
    """A linked a-ref may not take back the h-ref's decision (403, the rule in words); the h-ref takes back the
    a-ref's act from the event log's link, with its reason."""
    from sqlmodel import Session

    from tests.web.test_hardening import logged_in
    from webapp.auth import accounts

    post(client, played)
    applied = events(client, played)[-1]
    decided = next(e for e in events(client, played) if e["act"] == "decide-penalty")
    with Session(app.state.engine) as s:
        accounts.add_user(s, "assistant", "assistant-password-1")
        accounts.add_user(s, "referee", "referee-password-1")
    for name, agent in (("assistant", "h2"), ("referee", "h1")):
        assert client.post(f"/api/matches/{played}/links", json={"user": name, "agent": agent}).status_code == 201
    later = {"t": 120, "actor": "h1", "act": "check", "args": {"robot": "b2", "violation": "Pushing"}}
    client.post(f"/api/matches/{played}/events", json={"events": [later]})  # the 30 s have passed
    log = client.get(f"/matches/{played}/events").text
    assert f'href="/matches/{played}/console?take_back={applied["seq"]}"' in log
    assistant = logged_in(live_server.url, "assistant", "assistant-password-1")
    form = assistant.get(f"/matches/{played}/console?take_back={decided['seq']}").text
    assert 'id="take-back"' in form
    import re

    csrf = re.search(r'name="csrf_token" value="([^"]+)"', form).group(1)
    refused = assistant.post(
        f"/matches/{played}/console",
        data={"csrf_token": csrf, "act": "withdraw", "corrects": str(decided["seq"]), "arg_reason": "wrong robot"},
    )
    assert refused.status_code == 403 and "may not correct event" in html.unescape(refused.text)
    referee = logged_in(live_server.url, "referee", "referee-password-1")
    page = referee.get(f"/matches/{played}/console?take_back={applied['seq']}").text
    csrf = re.search(r'name="csrf_token" value="([^"]+)"', page).group(1)
    done = referee.post(
        f"/matches/{played}/console",
        data={"csrf_token": csrf, "act": "withdraw", "corrects": str(applied["seq"]), "arg_reason": "wrong robot"},
        headers={"HX-Request": "true"},
    )
    assert done.status_code == 200 and f"Took back #{applied['seq']}" in html.unescape(done.text)
    assert events(client, played)[-1]["args"] == {"reason": "wrong robot"}
