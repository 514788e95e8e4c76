"""The coach channel over HTTP: checks on submission, the GC operator's forward and drop, the override."""

import pytest
from fastapi.testclient import TestClient
from sqlmodel import Session

from webapp.auth import accounts


@pytest.fixture
def channel(client, app, match):
    mid = match["id"]
    client.post(f"/api/matches/{mid}/formation", json={"formation": "offensive"})
    with Session(app.state.engine) as s:
        coach = accounts.create_token(s, "coach", match_id=mid, agent="b6")
        user = accounts.add_user(s, "operator", "operator-password")
        accounts.link_agent(s, "operator", mid, "h4")
        operator = accounts.create_token(s, "operator-token", user=user)
    return mid, coach, operator


def _as(app, token):
    return TestClient(app, headers={"Authorization": f"Bearer {token}"})


def test_submit_answers_the_checks_each_with_a_reason(app, client, channel):
    mid, coach_token, _ = channel
    with _as(app, coach_token) as coach:
        r = coach.post(f"/api/matches/{mid}/coach-messages", json={"team": "home", "text": "two up front", "t": 30})
    assert r.status_code == 201
    body = r.json()
    assert body["id"] and body["status"] == "pending" and not body["passed"]
    names = {c["name"]: c for c in body["checks"]}
    assert set(names) == {"human-readable", "noNumbers", "size", "interval"}
    assert not names["noNumbers"]["verdict"] and "two" in names["noNumbers"]["reason"]
    verdicts = {name: c["verdict"] for name, c in names.items()}
    assert verdicts == {"human-readable": True, "noNumbers": False, "size": True, "interval": True}
    assert all(c["reason"] for c in body["checks"])
    events = client.get(f"/api/matches/{mid}/events").json()
    assert events[-1]["act"] == "send-message" and events[-1]["actor"] == "b6"


def test_forward_records_the_acts_and_a_failing_one_needs_an_override(app, client, channel):
    mid, coach_token, operator_token = channel
    with _as(app, coach_token) as coach:
        good = coach.post(
            f"/api/matches/{mid}/coach-messages", json={"team": "home", "text": "press left", "t": 10}
        ).json()
        bad = coach.post(
            f"/api/matches/{mid}/coach-messages", json={"team": "home", "text": "pass to 3", "t": 30}
        ).json()
    with _as(app, operator_token) as op:
        r = op.post(f"/api/matches/{mid}/coach-messages/{good['id']}/forward", json={"t": 12})
        assert r.status_code == 200 and r.json()["status"] == "forwarded"
        refused = op.post(f"/api/matches/{mid}/coach-messages/{bad['id']}/forward", json={})
        assert refused.status_code == 422 and "norm obliges the GC-op to drop it" in refused.json()["detail"][0]["msg"]
        no_reason = op.post(f"/api/matches/{mid}/coach-messages/{bad['id']}/forward", json={"override": True})
        assert no_reason.status_code == 422 and no_reason.json()["detail"][0]["loc"] == ["body", "reason"]
        forced = op.post(
            f"/api/matches/{mid}/coach-messages/{bad['id']}/forward",
            json={"override": True, "reason": "the h-ref allowed it", "t": 33},
        )
        assert forced.status_code == 200 and forced.json()["override"]
        again = op.post(f"/api/matches/{mid}/coach-messages/{bad['id']}/drop", json={"reason": "late"})
        assert again.status_code == 409
    acts = [e["act"] for e in client.get(f"/api/matches/{mid}/events").json()]
    assert acts.count("inform") == 2 and acts.count("display") == 2 and acts.count("check-coach-message") == 2
    violations = client.get(f"/api/matches/{mid}/state").json()["violations"]
    assert [(v["norm"], v["holders"], v["violated_at"]) for v in violations] == [("drop-failing-message", ["h4"], 33)]


def test_drop_with_a_reason(app, client, channel):
    mid, coach_token, operator_token = channel
    with _as(app, coach_token) as coach:
        m = coach.post(f"/api/matches/{mid}/coach-messages", json={"team": "home", "text": "\x07\x07", "t": 5}).json()
    with _as(app, operator_token) as op:
        assert (
            op.post(f"/api/matches/{mid}/coach-messages/{m['id']}/drop", json={}).status_code == 422
        )  # needs a reason
        r = op.post(f"/api/matches/{mid}/coach-messages/{m['id']}/drop", json={"reason": "binary"})
    assert r.status_code == 200 and r.json()["status"] == "dropped" and r.json()["reason"] == "binary"
    assert [m["status"] for m in client.get(f"/api/matches/{mid}/coach-messages?status=dropped").json()] == ["dropped"]
    state = client.get(f"/api/matches/{mid}/state").json()
    assert [o["norm"] for o in state["obligations"]["fulfilled"] if o["norm"] == "check-each-message"]


def test_only_the_coach_sends_and_only_the_gc_op_decides(app, channel):
    mid, coach_token, operator_token = channel
    with _as(app, operator_token) as op:
        r = op.post(f"/api/matches/{mid}/coach-messages", json={"team": "home", "text": "go"})
        assert r.status_code == 403 and "only our coach (b6)" in r.json()["detail"][0]["msg"]
    with _as(app, coach_token) as coach:
        m = coach.post(f"/api/matches/{mid}/coach-messages", json={"team": "home", "text": "go"}).json()
        r = coach.post(f"/api/matches/{mid}/coach-messages/{m['id']}/forward", json={})
        assert r.status_code == 403 and "only the GC-op (h4)" in r.json()["detail"][0]["msg"]


def test_the_interval_counts_from_the_last_message_that_passed_it(app, channel):
    mid, coach_token, _ = channel
    with _as(app, coach_token) as coach:

        def post(t):
            return {
                c["name"]: c["verdict"]
                for c in coach.post(
                    f"/api/matches/{mid}/coach-messages", json={"team": "home", "text": "go", "t": t}
                ).json()["checks"]
            }

        assert post(100)["interval"]
        assert not post(109.9)["interval"]
        assert post(110.0)["interval"]  # 10 s after 100: the 109.9 one failed the check, so it does not count


def test_bad_input(client, channel):
    mid, _, _ = channel
    for body, field in (
        ({"team": "left", "text": "x"}, "team"),
        ({"team": "home"}, "text"),
        ({"team": "home", "text": "x", "t": -1}, "t"),
    ):
        r = client.post(f"/api/matches/{mid}/coach-messages", json=body)
        assert r.status_code == 422 and r.json()["detail"][0]["loc"][-1] == field
    assert client.post(f"/api/matches/{mid}/coach-messages/999/forward", json={}).status_code == 404
