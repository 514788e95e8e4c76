import threading

import httpx
import pytest

from webapp.models import MAX_EVENT_BATCH


def _ev(**over):
    ev = {"t": 12.3, "actor": "h1", "act": "decide-penalty", "args": {"robot": "b3", "violation": "Pushing"}}
    ev.update(over)
    return ev


def test_a_batch_is_stored_with_seq_in_order(client, match):
    mid = match["id"]
    apply = _ev(t=14.0, actor="h2", act="apply-penalty", args={"robot": "b3", "penalty": "standardRemovalPenalty"})
    r = client.post(f"/api/matches/{mid}/events", json={"events": [_ev(), apply]})
    assert r.status_code == 201, r.text
    stored = r.json()["events"]
    assert [e["seq"] for e in stored] == [1, 2]
    # the library's default sanction fills the penalty left out (Appendix D, Pushing)
    assert stored[0]["args"] == {"robot": "b3", "violation": "Pushing", "penalty": "standardRemovalPenalty"}
    assert stored[0]["source"] == "api"
    r = client.post(f"/api/matches/{mid}/events", json={"events": [_ev(t=20)]})
    assert r.json()["events"][0]["seq"] == 3
    listed = client.get(f"/api/matches/{mid}/events").json()
    assert [e["seq"] for e in listed] == [1, 2, 3]
    assert [e["seq"] for e in client.get(f"/api/matches/{mid}/events?after_seq=1&limit=1").json()] == [2]
    assert client.get(f"/api/matches/{mid}").json()["last_seq"] == 3


def test_the_same_idempotency_key_stores_one_copy_and_answers_the_same(client, match):
    mid = match["id"]
    body = {"events": [_ev(), _ev(t=13)]}
    first = client.post(f"/api/matches/{mid}/events", json=body, headers={"Idempotency-Key": "batch-7"})
    again = client.post(f"/api/matches/{mid}/events", json=body, headers={"Idempotency-Key": "batch-7"})
    assert first.status_code == again.status_code == 201
    assert first.json() == again.json()
    assert len(client.get(f"/api/matches/{mid}/events").json()) == 2
    other = client.post(f"/api/matches/{mid}/events", json=body, headers={"Idempotency-Key": "batch-8"})
    assert [e["seq"] for e in other.json()["events"]] == [3, 4]


def test_a_reused_key_with_another_body_is_refused_and_stores_nothing(client, match):
    mid = match["id"]
    client.post(f"/api/matches/{mid}/events", json={"events": [_ev()]}, headers={"Idempotency-Key": "k"})
    r = client.post(f"/api/matches/{mid}/events", json={"events": [_ev(t=99)]}, headers={"Idempotency-Key": "k"})
    assert r.status_code == 422 and r.json()["detail"][0]["loc"] == ["header", "Idempotency-Key"]
    assert len(client.get(f"/api/matches/{mid}/events").json()) == 1


def test_a_failed_keyed_batch_leaves_the_key_free(client, match):
    mid = match["id"]
    bad = client.post(
        f"/api/matches/{mid}/events", json={"events": [_ev(actor="b9")]}, headers={"Idempotency-Key": "k2"}
    )
    assert bad.status_code == 422
    good = client.post(f"/api/matches/{mid}/events", json={"events": [_ev()]}, headers={"Idempotency-Key": "k2"})
    assert good.status_code == 201 and good.json()["events"][0]["seq"] == 1


@pytest.mark.parametrize(
    ("event", "field", "reason"),
    [
        (_ev(t=-0.1), "t", "greater than or equal to 0"),
        (_ev(t="soon"), "t", "valid number"),
        (_ev(t=None), "t", "valid number"),
        ({"actor": "h1", "act": "x"}, "t", "Field required"),
        (_ev(actor="b9"), "actor", "unknown agent 'b9'"),
        (_ev(actor=""), "actor", "at least 1 character"),
        (_ev(actor=7), "actor", "valid string"),
        (_ev(act=""), "act", "at least 1 character"),
        (_ev(act="9lives"), "act", "should match pattern"),
        (_ev(act="a b"), "act", "should match pattern"),
        (_ev(args=[1, 2]), "args", "should be an object"),
        (_ev(args={"blob": "x" * 5000}), "args", "at most 4096 bytes"),
        (_ev(source=""), "source", "at least 1 character"),
        (_ev(corrects_seq=0), "corrects_seq", "greater than or equal to 1"),
        (_ev(corrects_seq=5), "corrects_seq", "does not exist yet"),
        (_ev(seq=3), "seq", "Extra inputs"),
    ],
)
def test_bad_event_fields_are_named_and_nothing_is_stored(client, match, event, field, reason):
    mid = match["id"]
    r = client.post(f"/api/matches/{mid}/events", json={"events": [_ev(t=1.0), event]})
    assert r.status_code == 422, r.text
    problems = r.json()["detail"]
    assert any(
        p["loc"][:3] == ["body", "events", 1] and p["loc"][-1] == field and reason in p["msg"] for p in problems
    ), problems
    assert client.get(f"/api/matches/{mid}/events").json() == []
    assert client.get(f"/api/matches/{mid}").json()["last_seq"] == 0


@pytest.mark.parametrize(
    "raw",
    [
        b'{"events": [{"t": NaN, "actor": "h1", "act": "x"}]}',
        b'{"events": [{"t": Infinity, "actor": "h1", "act": "x"}]}',
        b'{"events": [{"t": 1e999, "actor": "h1", "act": "x"}]}',
    ],
)
def test_non_finite_times_are_refused(client, match, raw):
    r = client.post(f"/api/matches/{match['id']}/events", content=raw, headers={"content-type": "application/json"})
    assert r.status_code == 422 and r.json()["detail"][0]["loc"][-1] == "t"


def test_nan_inside_args_is_refused(client, match):
    raw = b'{"events": [{"t": 1, "actor": "h1", "act": "x", "args": {"v": NaN}}]}'
    r = client.post(f"/api/matches/{match['id']}/events", content=raw, headers={"content-type": "application/json"})
    assert r.status_code == 422 and r.json()["detail"][0]["loc"][-1] == "args"


@pytest.mark.parametrize(
    ("body", "reason"),
    [
        ({"events": []}, "at least 1 item"),
        ({"events": [_ev()] * (MAX_EVENT_BATCH + 1)}, f"at most {MAX_EVENT_BATCH} items"),
        ({}, "Field required"),
        ({"events": "all"}, "valid array"),
    ],
)
def test_empty_missing_and_oversized_batches_are_refused(client, match, body, reason):
    r = client.post(f"/api/matches/{match['id']}/events", json=body)
    assert r.status_code == 422 and reason in r.json()["detail"][0]["msg"]
    assert r.json()["detail"][0]["loc"] == ["body", "events"]


def test_bad_paging_is_422(client, match):
    mid = match["id"]
    for query in ("after_seq=-1", "limit=0", "limit=5000", f"after_seq={2**70}", "after_seq=x"):
        assert client.get(f"/api/matches/{mid}/events?{query}").status_code == 422, query


def test_a_bad_idempotency_key_is_refused(client, match):
    r = client.post(
        f"/api/matches/{match['id']}/events", json={"events": [_ev()]}, headers={"Idempotency-Key": "k" * 201}
    )
    assert r.status_code == 422 and r.json()["detail"][0]["loc"] == ["header", "Idempotency-Key"]


def test_corrections_name_an_earlier_event(client, match):
    mid = match["id"]
    client.post(f"/api/matches/{mid}/events", json={"events": [_ev()]})
    r = client.post(
        f"/api/matches/{mid}/events",
        json={"events": [_ev(corrects_seq=1, args={"robot": "b4", "violation": "Pushing"})]},
    )
    assert r.status_code == 201 and r.json()["events"][0]["corrects_seq"] == 1


def test_there_is_no_update_or_delete_path_for_events(client, match):
    mid = match["id"]
    client.post(f"/api/matches/{mid}/events", json={"events": [_ev()]})
    for method in ("put", "patch", "delete"):
        assert getattr(client, method)(f"/api/matches/{mid}/events").status_code == 405
        assert getattr(client, method)(f"/api/matches/{mid}/events/1").status_code in (404, 405)
    assert len(client.get(f"/api/matches/{mid}/events").json()) == 1


def test_concurrent_writers_get_distinct_gapless_seqs(live_server, match):
    mid = match["id"]
    errors: list[str] = []

    def writer(n: int):
        with httpx.Client(base_url=live_server.url, headers=live_server.headers) as c:
            for i in range(10):
                r = c.post(
                    f"/api/matches/{mid}/events",
                    json={"events": [_ev(t=float(n * 100 + i))] * 3},
                    headers={"Idempotency-Key": f"w{n}-{i}"},
                )
                if r.status_code != 201:
                    errors.append(r.text)

    threads = [threading.Thread(target=writer, args=(n,)) for n in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert errors == []
    seqs = [
        e["seq"]
        for e in httpx.get(
            headers=live_server.headers, url=f"{live_server.url}/api/matches/{mid}/events?limit=1000"
        ).json()
    ]
    assert seqs == list(range(1, 121))


@pytest.mark.parametrize("path", ["events", "poses"])
def test_writing_to_an_unknown_match_is_404(client, path):
    item = _ev() if path == "events" else {"agent": "b1", "t": 1, "x": 0, "y": 0, "theta": 0}
    r = client.post(f"/api/matches/77/{path}", json={path: [item]})
    assert r.status_code == 404 and "match 77" in r.json()["detail"]


def test_an_agent_added_later_is_accepted(client, match):
    mid = match["id"]
    assert client.post(f"/api/matches/{mid}/events", json={"events": [_ev(actor="o2")]}).status_code == 422
    client.post(f"/api/matches/{mid}/agents", json={"agents": [{"key": "o2"}]})
    assert client.post(f"/api/matches/{mid}/events", json={"events": [_ev(actor="o2")]}).status_code == 201


@pytest.mark.parametrize(
    ("event", "field", "reason"),
    [
        (_ev(act="decide-penalti"), "act", "closest are decide-penalty"),
        (_ev(act="aply-penalty"), "act", "closest are apply-penalty"),
        (_ev(args={"robot": "b3"}), "violation", "decide-penalty needs 'violation'"),
        (_ev(args={"robot": "b3", "violation": "Dancing"}), "violation", "'Dancing' is not one of Locomotion"),
        (_ev(args={"robot": "h2", "violation": "Pushing"}), "robot", "'h2' is not a robot of this match"),
        (_ev(args={"robot": "b3", "violation": "Pushing", "colour": "red"}), "colour", "takes no argument 'colour'"),
        (
            _ev(act="request", args={"receiver": "h2", "content": "apply-penalty(b3"}),
            "content",
            "not a formula of the norm language",
        ),
        (
            _ev(act="decide-request", args={"applicant": "h5", "request": "pickup(b4)", "decision": "maybe"}),
            "decision",
            "accept, reject",
        ),
        (_ev(act="switch-role", args={}), "act", "/role-switches"),
    ],
)
def test_acts_are_checked_against_the_vocabulary(client, match, event, field, reason):
    r = client.post(f"/api/matches/{match['id']}/events", json={"events": [event]})
    assert r.status_code == 422, r.text
    problem = r.json()["detail"][0]
    assert problem["loc"][-1] == field and reason in problem["msg"], problem
    assert client.get(f"/api/matches/{match['id']}/events").json() == []
