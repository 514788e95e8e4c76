"""A coach message's fate is recorded once: our team's in the GC-op's events, the opponent's in its row."""

from alembic import command
from sqlmodel import Session, select

from webapp import store
from webapp.coach import fate
from webapp.coach import store as coach
from webapp.db import alembic_config, make_engine, upgrade
from webapp.models import CoachMessage, CoachMessageStatus, Event, EventCreate, TeamSide
from webapp.society.spec import load_society


def _match(client, match) -> int:
    client.post(f"/api/matches/{match['id']}/formation", json={"formation": "offensive"}).raise_for_status()
    return match["id"]


def test_our_message_s_fate_is_its_events_and_its_row_keeps_none(app, client, match):
    mid = _match(client, match)
    society = load_society()
    with Session(app.state.engine) as s:
        match = store.get_match(s, mid)
        sent = coach.submit(s, society, match, TeamSide.home, "keep the ball", 10.0)
        shown = coach.forward(s, match, sent, "h4", False, "", 12.0)
        row = s.get(CoachMessage, sent.id)
        assert row is not None and row.status is CoachMessageStatus.pending and row.decided_at is None  # no copy
        assert shown.status is CoachMessageStatus.forwarded and shown.decided_at == 12.0 and shown.decided_by == "h4"
        display = s.exec(select(Event).where(Event.match_id == mid, Event.act == "display")).one()
        assert fate.message_id(display.args["message"]) == sent.id and shown.decided_wall_at == display.recorded_at
        failing = coach.submit(s, society, match, TeamSide.home, "go 2", 30.0)
        forced = coach.forward(s, match, failing, "h4", True, "the h-ref allowed it", 31.0)
        assert forced.override and forced.reason == "the h-ref allowed it"  # read back from the display event
        dropped = coach.drop(s, match, coach.submit(s, society, match, TeamSide.home, "run", 50.0), "h4", "late", 52.0)
        assert dropped.status is CoachMessageStatus.dropped and dropped.reason == "late"
    listed = client.get(f"/api/matches/{mid}/coach-messages").json()
    assert [m["status"] for m in listed] == ["forwarded", "forwarded", "dropped"]
    assert [m["id"] for m in client.get(f"/api/matches/{mid}/coach-messages?status=dropped").json()] == [dropped.id]


def test_a_decision_recorded_as_an_event_is_the_fate_and_a_correction_takes_it_back(app, client, match):
    mid = _match(client, match)
    with Session(app.state.engine) as s:
        match = store.get_match(s, mid)
        sent = coach.submit(s, load_society(), match, TeamSide.home, "keep the ball", 10.0)
    name = coach.ref(sent)
    drop = client.post(
        f"/api/matches/{mid}/events",
        json={"events": [{"t": 11, "actor": "h4", "act": "drop", "args": {"message": name, "reason": "noise"}}]},
    ).json()["events"][0]
    (m,) = client.get(f"/api/matches/{mid}/coach-messages").json()
    assert m["status"] == "dropped" and m["decided_at"] == 11 and m["reason"] == "noise"
    again = client.post(f"/api/matches/{mid}/coach-messages/{sent.id}/forward", json={"t": 12})
    assert again.status_code == 409 and "dropped already at 11 s" in again.json()["detail"][0]["msg"]
    # the drop was a slip: corrected by a check, the message waits for the GC-op again
    client.post(
        f"/api/matches/{mid}/events",
        json={
            "events": [
                {
                    "t": 11,
                    "actor": "h4",
                    "act": "check-coach-message",
                    "args": {"message": name, "verdict": True},
                    "corrects_seq": drop["seq"],
                }
            ]
        },
    ).raise_for_status()
    assert client.get(f"/api/matches/{mid}/coach-messages").json()[0]["status"] == "pending"
    forwarded = client.post(f"/api/matches/{mid}/coach-messages/{sent.id}/forward", json={"t": 13})
    assert forwarded.status_code == 200 and forwarded.json()["status"] == "forwarded"


def test_the_opponent_s_message_keeps_its_fate_in_its_row(app, client, match):
    mid = _match(client, match)
    with Session(app.state.engine) as s:
        match = store.get_match(s, mid)
        theirs = coach.submit(s, load_society(), match, TeamSide.away, "keep the ball", 10.0)
        shown = coach.forward(s, match, theirs, "h4", False, "", 12.0, by="operator")
        row = s.get(CoachMessage, theirs.id)
        assert row is not None and row.status is CoachMessageStatus.forwarded and row.decided_by == "operator"
        assert shown.status is CoachMessageStatus.forwarded
        decisions = s.exec(select(Event).where(Event.match_id == mid, Event.act.in_(["display", "drop"]))).all()
        assert decisions == []  # no act of our society: the opponent's channel is outside it


def test_the_migration_moves_the_fate_out_of_our_rows_and_back(db_url):
    url = db_url
    cfg = alembic_config(url)
    upgrade(url)
    engine = make_engine(url)
    with Session(engine) as s:
        from webapp.models import Agent, Match

        match = Match(name="m", home_team="A", away_team="B")
        s.add(match)
        s.commit()
        s.add(Agent(match_id=match.id, key="h4", kind="human"))
        message = CoachMessage(match_id=match.id, team=TeamSide.home, text="keep", t=10.0, passed=True)
        s.add(message)
        s.commit()
        store.append_events(
            s,
            match.id,
            [EventCreate(t=12.0, actor="h4", act="display", args={"message": f"#{message.id} keep"})],
        )
        s.commit()
        mid, message_id = match.id, message.id
    engine.dispose()
    command.downgrade(cfg, "0010")  # as the rows were: our message's fate copied in its row
    engine = make_engine(url)
    with Session(engine) as s:
        row = s.get(CoachMessage, message_id)
        assert row is not None and row.status is CoachMessageStatus.forwarded and row.decided_at == 12.0
        assert row.decided_by == "h4" and not row.override
    engine.dispose()
    command.upgrade(cfg, "head")
    engine = make_engine(url)
    with Session(engine) as s:
        row = s.get(CoachMessage, message_id)
        assert row is not None and row.status is CoachMessageStatus.pending and row.decided_at is None
        (shown,) = coach.messages(s, mid)
        assert shown.status is CoachMessageStatus.forwarded and shown.decided_at == 12.0
    engine.dispose()
