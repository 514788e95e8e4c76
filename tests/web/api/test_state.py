"""GET /api/matches/{id}/state: the monitor's answer over the real store, and the coverage report."""


def _events(client, mid, *events):
    r = client.post(
        f"/api/matches/{mid}/events",
        json={"events": [{"t": t, "actor": a, "act": act, "args": args} for t, a, act, args in events]},
    )
    assert r.status_code == 201, r.text


def test_state_at_t_over_http(client, match):
    mid = match["id"]
    client.post(f"/api/matches/{mid}/formation", json={"formation": "offensive"})
    _events(
        client,
        mid,
        (0, "h4", "inform", {"receiver": "Robots", "content": "'playing'"}),
        (100, "h1", "decide-penalty", {"robot": "b3", "violation": "Pushing"}),
        (104, "h2", "apply-penalty", {"robot": "b3", "penalty": "standardRemovalPenalty"}),
    )
    state = client.get(f"/api/matches/{mid}/state?t=105").json()
    (n1,) = [o for o in state["obligations"]["fulfilled"] if o["norm"] == "N1"]
    assert n1["fulfilled_at"] == 104 and n1["holders"] == ["h2", "h3"]
    assert state["robots"]["b3"]["state"] == "penalized" and state["robots"]["b3"]["remaining"] == 44
    assert state["clock"]["phase"] == "playing" and state["clock"]["played"] == 105
    early = client.get(f"/api/matches/{mid}/state?t=102").json()
    assert [o["status"] for o in early["obligations"]["active"] if o["norm"] == "N1"] == ["active"]
    assert early["robots"]["b3"]["state"] == "playing"


def test_state_follows_new_events_and_corrections(client, match):
    mid = match["id"]
    client.post(f"/api/matches/{mid}/formation", json={"formation": "offensive"})
    _events(client, mid, (100, "h1", "decide-penalty", {"robot": "b3", "violation": "Pushing"}))
    assert client.get(f"/api/matches/{mid}/state?t=111").json()["counts"]["obligations_violated"] >= 1
    # the decision named the wrong robot: a correction replaces it, and the monitor replays
    r = client.post(
        f"/api/matches/{mid}/events",
        json={
            "events": [
                {
                    "t": 100,
                    "actor": "h1",
                    "act": "decide-penalty",
                    "args": {"robot": "b4", "violation": "Pushing"},
                    "corrects_seq": 1,
                }
            ]
        },
    )
    assert r.status_code == 201
    state = client.get(f"/api/matches/{mid}/state?t=111").json()
    robots = {o["bindings"].get("B") for o in state["violations"] if o["norm"] == "N1"}
    assert robots == {"b4"}


def test_bad_t_is_422(client, match):
    for q in ("t=-1", "t=nan", "t=abc", "limit=0"):
        assert client.get(f"/api/matches/{match['id']}/state?{q}").status_code == 422, q


def test_coverage_lists_what_is_not_monitored_and_why(client, match):
    items = client.get(f"/api/matches/{match['id']}/monitor/coverage").json()["items"]
    by_id = {i["id"]: i for i in items}
    assert by_id["N1"]["monitored"] and by_id["coach.norms[2]"]["monitored"]
    assert not by_id["coach.norms[1]"]["monitored"] and "not a recorded act" in by_id["coach.norms[1]"]["why"]
    assert all(i["why"] for i in items if not i["monitored"])


def test_the_state_is_a_typed_model_in_the_schema(client, match):
    """The answer's shape is the OpenAPI schema's MatchState, and every answer validates against it."""
    from webapp.monitor.state import MatchState

    schema = client.get("/openapi.json").json()
    answer = schema["paths"]["/api/matches/{match_id}/state"]["get"]["responses"]["200"]["content"]["application/json"][
        "schema"
    ]
    assert answer == {"$ref": "#/components/schemas/MatchState"}
    model = schema["components"]["schemas"]["MatchState"]
    assert {"clock", "robots", "obligations", "scenes", "counts", "alerts", "requests"} <= set(model["properties"])
    state = client.get(f"/api/matches/{match['id']}/state").json()
    assert MatchState.model_validate(state).t == state["t"]


def test_a_pickup_decided_later_is_undecided_before_over_http(client, match):
    mid = match["id"]
    client.post(f"/api/matches/{mid}/formation", json={"formation": "offensive"})
    _events(
        client,
        mid,
        (300, "h5", "request", {"receiver": "h1", "content": "pickup(b4)"}),
        (324, "h1", "decide-request", {"applicant": "h5", "request": "pickup(b4)", "decision": "accept"}),
    )
    (before,) = client.get(f"/api/matches/{mid}/state?t=321").json()["requests"]
    assert before["decision"] is None and before["decided_at"] is None
    (after,) = client.get(f"/api/matches/{mid}/state?t=330").json()["requests"]
    assert after["decision"] == "accept" and after["decided_at"] == 324
