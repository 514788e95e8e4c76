"""The live monitor under concurrency: one lock per match, and no answer read from a monitor mid-apply."""

from __future__ import annotations

import threading
import time

import pytest
from sqlmodel import Session

from tests.helpers import make_match
from webapp import store
from webapp.contracts import store as contracts
from webapp.db import database_key
from webapp.models import Match
from webapp.monitor.fold import EventView, fold
from webapp.monitor.live import monitors
from webapp.society.spec import load_society


@pytest.mark.store
def test_a_replay_of_one_match_never_makes_another_wait(app, client):
    a = make_match(client, ["h1", "h2"], name="A")["id"]
    b = make_match(client, ["h1", "h2"], name="B")["id"]
    for mid in (a, b):
        r = client.post(
            f"/api/matches/{mid}/events",
            json={"events": [{"t": 5, "actor": "h1", "act": "inform", "args": {"receiver": "h2", "content": "'x'"}}]},
        )
        assert r.status_code == 201
    with Session(app.state.engine) as session:
        match_a, match_b = session.get(Match, a), session.get(Match, b)
        monitors.get(session, match_a)
        monitors.get(session, match_b)
        key = database_key(session)
    held = monitors._entries[(key, a)].lock
    answered: dict[str, float] = {}

    def ask(mid: int, name: str) -> None:
        with Session(app.state.engine) as s:
            monitors.get(s, s.get(Match, mid)).state(5.0)
        answered[name] = time.monotonic()

    with held:  # match A busy (a long replay, an apply): its questions wait, B's do not
        asking_a = threading.Thread(target=ask, args=(a, "a"))
        asking_b = threading.Thread(target=ask, args=(b, "b"))
        asking_a.start()
        asking_b.start()
        asking_b.join(timeout=10)
        assert "b" in answered and "a" not in answered
        released = time.monotonic()
    asking_a.join(timeout=10)
    assert answered["a"] >= released  # A's question was answered only once its monitor was free


@pytest.mark.store
def test_an_answer_is_never_read_while_events_are_applied(app, client):
    """Many threads ask while events arrive: every answer is one the fold gives for some prefix of the events
    (its last_seq names it), never a mix; the last answer is the whole match's."""
    mid = make_match(client, ["h1", "h2"], name="C")["id"]
    stop = threading.Event()
    seen: list = []
    errors: list[BaseException] = []

    def reader() -> None:
        while not stop.is_set():
            try:
                with Session(app.state.engine) as s:
                    state = monitors.get(s, s.get(Match, mid)).state(1000.0)
                seen.append(state)
            except BaseException as exc:  # noqa: BLE001 - any failure is the finding
                errors.append(exc)

    readers = [threading.Thread(target=reader) for _ in range(4)]
    for r in readers:
        r.start()
    for i in range(40):
        r = client.post(
            f"/api/matches/{mid}/events",
            json={"events": [{"t": i, "actor": "h1", "act": "inform", "args": {"receiver": "h2", "content": "'x'"}}]},
        )
        assert r.status_code == 201
    stop.set()
    for r in readers:
        r.join()
    assert not errors, errors[:3]
    assert len(seen) > 10
    # each answer is the pure fold's for the events up to its last_seq
    with Session(app.state.engine) as s:
        match = s.get(Match, mid)
        events = [
            EventView(e.seq, e.t, e.actor, e.act, e.args, e.corrects_seq) for e in store.list_events(s, mid, limit=1000)
        ]
        inputs = (contracts.initial_map(s, mid), contracts.agents_of(s, mid), contracts.teams_of(s, mid))
        assert monitors.get(s, match).state(1000.0).last_seq == 40
    society = load_society(match.rule_set)
    reference = {}
    for state in seen:
        k = state.last_seq
        if k not in reference:
            reference[k] = fold(society, inputs[0], inputs[1], events[:k], teams=inputs[2]).state(1000.0)
        assert state == reference[k], k


@pytest.mark.store
def test_a_correction_on_a_long_match_is_folded_from_its_checkpoint(app, client, monkeypatch):
    """Past CHECKPOINT_FROM events the live monitor keeps a checkpoint (made in a thread of its own); a
    correction of a recent act is then folded from it, and answers as a replay from the start would."""
    from webapp.monitor import live

    monkeypatch.setattr(live, "CHECKPOINT_FROM", 50)
    mid = make_match(client, ["h1", "h2"], name="Long")["id"]
    informs = [
        {"t": i, "actor": "h1", "act": "inform", "args": {"receiver": "h2", "content": "'x'"}} for i in range(300)
    ]
    assert client.post(f"/api/matches/{mid}/events", json={"events": informs}).status_code == 201
    with Session(app.state.engine) as s:
        monitors.get(s, s.get(Match, mid))
        key = database_key(s)
    entry = monitors._entries[(key, mid)]
    deadline = time.monotonic() + 30
    while entry.monitor.checkpoint is None and time.monotonic() < deadline:
        time.sleep(0.02)
    assert entry.monitor.checkpoint is not None and entry.monitor.checkpoint_t <= 299 - entry.monitor.lag
    fix = {"t": 299, "actor": "h1", "act": "inform", "args": {"receiver": "h2", "content": "'y'"}, "corrects_seq": 300}
    assert client.post(f"/api/matches/{mid}/events", json={"events": [fix]}).status_code == 201
    with Session(app.state.engine) as s:
        answer = monitors.get(s, s.get(Match, mid)).state(299.0)
        events = [
            EventView(e.seq, e.t, e.actor, e.act, e.args, e.corrects_seq) for e in store.list_events(s, mid, limit=1000)
        ]
        inputs = (contracts.initial_map(s, mid), contracts.agents_of(s, mid), contracts.teams_of(s, mid))
        society = load_society(s.get(Match, mid).rule_set)
    assert entry.monitor.from_checkpoint == 1 and entry.monitor.replays == 1  # the first load, then no replay
    assert answer == fold(society, inputs[0], inputs[1], events, teams=inputs[2]).state(299.0)
