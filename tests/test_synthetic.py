"""The synthetic match the monitor's tests and benchmarks fold is a match the store accepts: every event of it
passes the store's own checks (agents, vocabulary, applicants), so each figure is measured on input a real match
could have."""

from sqlmodel import Session

from tests.synthetic import CONTRACTS, events
from webapp import store
from webapp.db import make_engine, upgrade
from webapp.models import AgentCreate, EventCreate, MatchCreate
from webapp.society.spec import load_society


def test_every_synthetic_event_is_accepted_by_the_store(db_url):
    upgrade(db_url)
    engine = make_engine(db_url)
    limit = load_society().match_time_limit  # the longest match the store takes (3,600 s)
    made = [e for e in events(2000) if e.t <= limit]  # a match's worth of rounds: every act the script plays
    assert len(made) > 500
    with Session(engine) as session:
        match = store.create_match(session, MatchCreate(name="synthetic", home_team="A", away_team="B"))
        store.add_agents(session, match, [AgentCreate(key=k) for k in CONTRACTS], loc=("test",))
        rows = [EventCreate(t=e.t, actor=e.actor, act=e.act, args=e.args, source="test") for e in made]
        for start in range(0, len(rows), 500):
            store.append_events(session, match.id, rows[start : start + 500], loc=("test",))
            session.commit()
        stored = store.list_events(session, match.id, limit=len(rows) + 1)
    engine.dispose()
    assert len(stored) == len(made) and {e.act for e in made} >= {"decide-request", "apply-request", "request"}
