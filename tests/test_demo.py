import hashlib
import os
import subprocess
import sys

from sqlmodel import Session, select

from webapp import PROJECT_ROOT
from webapp.db import make_engine, upgrade
from webapp.demo import ACKNOWLEDGMENT, DEMO_NAME, REAL_DATA, REAL_NAME, load_demo, poses
from webapp.models import RecognitionModel


def test_the_demo_is_deterministic_and_loaded_once(db_url, client):
    engine = make_engine(db_url)
    with Session(engine) as session:
        match, created = load_demo(session)
        again, created_again = load_demo(session)
    engine.dispose()
    assert created and not created_again and again.id == match.id
    assert [m["name"] for m in client.get("/api/matches").json()] == [REAL_NAME, DEMO_NAME] and match.id == 1
    agents = {a["key"] for a in client.get(f"/api/matches/{match.id}/agents").json()}
    assert {f"b{n}" for n in range(1, 7)} | {f"h{n}" for n in range(1, 6)} <= agents
    events = client.get(f"/api/matches/{match.id}/events?limit=1000").json()
    assert len(events) >= 20 and events[-1]["t"] >= 120  # a few minutes of play
    assert {"decide-penalty", "apply-penalty", "decide-request", "send-message"} <= {e["act"] for e in events}
    stored = client.get(f"/api/matches/{match.id}/poses?agent=b1&limit=100000").json()
    assert len(stored) == 360 and stored[0]["t"] == 0.0
    assert [(p.t, p.x, p.y) for p in poses() if p.agent == "b1"] == [(s["t"], s["x"], s["y"]) for s in stored]
    model = client.get(f"/api/matches/{match.id}/social-model?t=0").json()
    assert model["complete"] and model["fully_instantiated"]
    switches = client.get(f"/api/matches/{match.id}/role-switches").json()
    assert [s["act"] for s in switches] == ["swap-roles", "switch-role"]
    assert {
        c["agent"]: c["role"] for c in client.get(f"/api/matches/{match.id}/social-model?t=150").json()["contracts"]
    }["b4"] == "defender"
    # coach messages of every fate: forwarded, dropped for each failed check, overridden
    messages = client.get(f"/api/matches/{match.id}/coach-messages").json()
    failed = {c["name"] for m in messages if m["status"] == "dropped" for c in m["checks"] if not c["verdict"]}
    assert failed == {"human-readable", "noNumbers", "interval"}
    assert any(m["override"] and not m["passed"] for m in messages) and any(
        m["status"] == "forwarded" and m["passed"] for m in messages
    )
    # the monitor at work: every scene type played, and violations
    state = client.get(f"/api/matches/{match.id}/state").json()
    assert {
        "kick-off",
        "penalty-decision",
        "apply-penalty",
        "standard-removal-penalty",
        "maintain-robots",
        "request-decision",
        "apply-request",
        "help-FP",
        "communicate-coach-message",
    } <= {s["scene"] for s in state["scenes"] if s["status"] == "complete"}
    assert {v["norm"] for v in state["violations"]} == {"N1", "coach.norms[2]", "drop-failing-message"}


def test_demo_page_is_not_empty(db_url, client):
    upgrade(db_url)
    engine = make_engine(db_url)
    with Session(engine) as session:
        match, _ = load_demo(session)
    engine.dispose()
    page = client.get(f"/matches/{match.id}")
    # the newest events first, the older ones a press away and counted
    assert "check-coach-message" in page.text and "more, not shown" in page.text and "poses stored" in page.text


def test_the_real_first_half_ships_with_its_licence_and_is_the_second_demo_match(db_url, client):
    """The RoboCup 2023 half, compressed, with its LICENSE and the acknowledgment it asks for; loaded by the demo
    under the rules of its year, and the demo's recognition models are trained on it."""
    assert REAL_DATA.exists() and REAL_DATA.stat().st_size < 300_000
    licence = (REAL_DATA.parent / "LICENSE").read_text()
    assert "SPQR Team" in licence and "Redistribution" in licence
    assert (
        ACKNOWLEDGMENT in (PROJECT_ROOT / "README.md").read_text()
        and ACKNOWLEDGMENT in (REAL_DATA.parent / "README.md").read_text()
    )
    engine = make_engine(db_url)
    with Session(engine) as session:
        load_demo(session)
        models = session.exec(select(RecognitionModel)).all()
    engine.dispose()
    assert {m.task for m in models} == {"recognise", "role"} and all("real first half" in m.name for m in models)
    (real,) = [m for m in client.get("/api/matches").json() if m["name"] == REAL_NAME]
    assert real["rule_set"] == "spl-2023" and real["status"] == "finished"
    agents = {a["key"]: a for a in client.get(f"/api/matches/{real['id']}/agents").json()}
    assert {f"b{n}" for n in range(1, 10)} | {"o1", "o2", "o3", "o6", "o7"} <= set(agents)
    poses = client.get(f"/api/matches/{real['id']}/poses?limit=100000").json()
    assert len(poses) == 8956 and any(p["ball_x"] is not None for p in poses) and any(p["playing"] for p in poses)
    contracts = {
        c["agent"]: c["role"] for c in client.get(f"/api/matches/{real['id']}/social-model?t=0").json()["contracts"]
    }
    assert contracts["b1"] == "goalkeeper" and "coach" not in contracts.values()
    # the game's states, as the messages tell them, are the GC-op's acts: the monitor follows the real game
    events = client.get(f"/api/matches/{real['id']}/events").json()
    assert len(events) == 12 and {(e["actor"], e["source"]) for e in events} == {("h4", "status messages")}
    stop, play = (client.get(f"/api/matches/{real['id']}/state?t={t}").json()["clock"] for t in (100, 400))
    assert stop["phase"] == "ready" and play["phase"] == "playing" and abs(play["remaining"] - 200) < 1


def test_the_demo_trajectories_are_the_same_in_every_process():
    """Seeded, not drawn from the process: another interpreter, with another hash seed, makes the same poses."""
    script = "import hashlib; from webapp.demo import poses; print(hashlib.sha256(repr(poses()).encode()).hexdigest())"
    other = subprocess.run(
        [sys.executable, "-c", script], env={**os.environ, "PYTHONHASHSEED": "12345"}, capture_output=True, text=True
    )
    assert other.returncode == 0, other.stderr
    assert other.stdout.strip() == hashlib.sha256(repr(poses()).encode()).hexdigest()
