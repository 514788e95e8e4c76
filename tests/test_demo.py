from sqlmodel import Session

from webapp.db import make_engine, upgrade
from webapp.demo import DEMO_NAME, load_demo, poses


def test_the_demo_is_deterministic_and_loaded_once(db_url, client):
    engine = make_engine(db_url)
    with Session(engine) as session:
        match, created = load_demo(session)
        again, created_again = load_demo(session)
    engine.dispose()
    assert created and not created_again and again.id == match.id
    assert [m["name"] for m in client.get("/api/matches").json()] == [DEMO_NAME]
    agents = {a["key"] for a in client.get(f"/api/matches/{match.id}/agents").json()}
    assert {f"b{n}" for n in range(1, 7)} | {f"h{n}" for n in range(1, 6)} <= agents
    events = client.get(f"/api/matches/{match.id}/events?limit=1000").json()
    assert len(events) >= 20 and events[-1]["t"] >= 120  # a few minutes of play
    assert {"decide-penalty", "apply-penalty", "decide-request", "send-message"} <= {e["act"] for e in events}
    stored = client.get(f"/api/matches/{match.id}/poses?agent=b1&limit=100000").json()
    assert len(stored) == 360 and stored[0]["t"] == 0.0
    assert poses() == poses()  # same seed, same trajectories
    model = client.get(f"/api/matches/{match.id}/social-model?t=0").json()
    assert model["complete"] and model["fully_instantiated"]
    switches = client.get(f"/api/matches/{match.id}/role-switches").json()
    assert [s["act"] for s in switches] == ["swap-roles", "switch-role"]
    assert {c["agent"]: c["role"] for c in client.get(f"/api/matches/{match.id}/social-model?t=150").json()["contracts"]}["b4"] == "defender"
    # coach messages of every fate: forwarded, dropped for each failed check, overridden
    messages = client.get(f"/api/matches/{match.id}/coach-messages").json()
    failed = {c["name"] for m in messages if m["status"] == "dropped" for c in m["checks"] if not c["verdict"]}
    assert failed == {"human-readable", "noNumbers", "interval"}
    assert any(m["override"] and not m["passed"] for m in messages) and any(m["status"] == "forwarded" and m["passed"] for m in messages)
    # the monitor at work: every scene type played, and violations
    state = client.get(f"/api/matches/{match.id}/state").json()
    assert {"kick-off", "penalty-decision", "apply-penalty", "standard-removal-penalty", "maintain-robots", "request-decision",
            "apply-request", "help-FP", "communicate-coach-message"} <= {s["scene"] for s in state["scenes"] if s["status"] == "complete"}
    assert {v["norm"] for v in state["violations"]} == {"N1", "coach.norms[2]", "drop-failing-message"}


def test_demo_page_is_not_empty(db_url, client):
    upgrade(db_url)
    engine = make_engine(db_url)
    with Session(engine) as session:
        match, _ = load_demo(session)
    engine.dispose()
    page = client.get(f"/matches/{match.id}")
    assert "decide-penalty" in page.text and "poses stored" in page.text
