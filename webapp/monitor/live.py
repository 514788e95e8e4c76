"""Feeding the pure monitor from the store: one monitor per match, kept and fed the events that arrive.

This is the only part of the monitor room that reads the store; the fold itself stays pure. A correction, or
an event whose time is earlier than the newest one, makes the next question replay the match from scratch.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass

from sqlmodel import Session, col, select

from webapp.contracts import store as contracts
from webapp.db import database_key
from webapp.models import Event, Match
from webapp.monitor.fold import EventView, Monitor, long_lived, replay_order
from webapp.society.spec import load_society


@dataclass
class _Entry:
    monitor: Monitor
    last_seq: int
    last_t: float
    fingerprint: tuple


class MonitorCache:
    def __init__(self):
        self._entries: dict[tuple[str, int], _Entry] = {}
        self._lock = threading.Lock()

    def get(self, session: Session, match: Match) -> Monitor:
        key = (database_key(session), match.id)
        # The initial contracts and the agents are the fold's inputs too: a change to either starts afresh.
        fingerprint = (
            tuple(sorted(contracts.initial_map(session, match.id).items())),
            tuple(sorted(contracts.agents_of(session, match.id).items())),
            tuple(sorted(contracts.teams_of(session, match.id).items())),
        )
        with self._lock:
            entry = self._entries.get(key)
            if entry is not None and entry.fingerprint != fingerprint:
                entry = None
            if entry is not None and entry.last_seq == match.last_seq:
                return entry.monitor
            new = list(
                session.exec(
                    select(Event)
                    .where(Event.match_id == match.id, Event.seq > (entry.last_seq if entry else 0))
                    .order_by(col(Event.seq))
                ).all()
            )
            if entry is None or any(e.corrects_seq is not None or e.t < entry.last_t for e in new):
                entry = self._replay(session, match, fingerprint)
            else:
                for e in new:
                    entry.monitor.apply(_view(e))
                    entry.last_t = max(entry.last_t, e.t)
                entry.last_seq = new[-1].seq if new else entry.last_seq
            self._entries[key] = entry
            return entry.monitor

    def _replay(self, session: Session, match: Match, fingerprint: tuple) -> _Entry:
        society = load_society(match.rule_set)
        events = list(session.exec(select(Event).where(Event.match_id == match.id).order_by(col(Event.seq))).all())
        monitor = Monitor(
            society,
            contracts.initial_map(session, match.id),
            contracts.agents_of(session, match.id),
            teams=contracts.teams_of(session, match.id),
        )
        with long_lived():
            for e in replay_order(_view(e) for e in events):
                monitor.apply(e)
        return _Entry(monitor, events[-1].seq if events else 0, max((e.t for e in events), default=0.0), fingerprint)


def _view(e: Event) -> EventView:
    return EventView(e.seq, e.t, e.actor, e.act, e.args, e.corrects_seq)


monitors = MonitorCache()
