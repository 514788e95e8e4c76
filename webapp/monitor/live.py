"""Feeding the pure monitor from the store: one monitor per match, kept and fed the events that arrive.

This is the only part of the monitor room that reads the store; the fold itself stays pure. A correction, or
an event whose time is earlier than the newest one, makes the next question replay the match from scratch.
Each match has a lock of its own: a replay of one match never makes another's questions wait, and a question is
answered while no event is being applied to the monitor it reads (`LiveMonitor`).
"""

from __future__ import annotations

import threading
from dataclasses import dataclass, field

from sqlmodel import Session, col, select

from webapp.contracts import store as contracts
from webapp.db import database_key
from webapp.models import Event, Match
from webapp.monitor import state as out
from webapp.monitor.fold import EventView, Monitor, replay_order
from webapp.society.spec import load_society


@dataclass
class _Entry:
    monitor: Monitor | None = None
    last_seq: int = 0
    last_t: float = 0.0
    fingerprint: tuple = ()
    lock: threading.Lock = field(default_factory=threading.Lock)


class LiveMonitor:
    """The questions the web layer asks a match's monitor, each under the match's lock, so an answer is never
    read from a monitor half-way through an `apply`."""

    def __init__(self, monitor: Monitor, lock: threading.Lock):
        self._monitor, self._lock = monitor, lock

    @property
    def now(self) -> float:
        return self._monitor.now

    def state(self, t: float | None = None, limit: int = 200) -> out.MatchState:
        with self._lock:
            return self._monitor.state(t, limit)

    def clock_at(self, t: float) -> out.Clock:
        with self._lock:
            return self._monitor.clock_at(t)

    def clock_runs(self, t: float) -> bool:
        with self._lock:
            return self._monitor.clock_runs(t)


class MonitorCache:
    def __init__(self):
        self._entries: dict[tuple[str, int], _Entry] = {}
        self._lock = threading.Lock()  # guards the dict only, for a moment; each entry has its own

    def get(self, session: Session, match: Match) -> LiveMonitor:
        key = (database_key(session), match.id)
        # The initial contracts and the agents are the fold's inputs too: a change to either starts afresh.
        fingerprint = (
            tuple(sorted(contracts.initial_map(session, match.id).items())),
            tuple(sorted(contracts.agents_of(session, match.id).items())),
            tuple(sorted(contracts.teams_of(session, match.id).items())),
        )
        with self._lock:
            entry = self._entries.setdefault(key, _Entry())
        with entry.lock:
            if entry.monitor is not None and entry.fingerprint == fingerprint and entry.last_seq == match.last_seq:
                return LiveMonitor(entry.monitor, entry.lock)
            fresh = entry.monitor is None or entry.fingerprint != fingerprint
            new = [] if fresh else self._after(session, match, entry.last_seq)
            if fresh or any(e.corrects_seq is not None or e.t < entry.last_t for e in new):
                self._replay(session, match, fingerprint, entry)
            else:
                assert entry.monitor is not None
                for e in new:
                    entry.monitor.apply(_view(e))
                    entry.last_t = max(entry.last_t, e.t)
                entry.last_seq = new[-1].seq if new else entry.last_seq
            assert entry.monitor is not None
            return LiveMonitor(entry.monitor, entry.lock)

    @staticmethod
    def _after(session: Session, match: Match, seq: int) -> list[Event]:
        return list(
            session.exec(
                select(Event).where(Event.match_id == match.id, Event.seq > seq).order_by(col(Event.seq))
            ).all()
        )

    def _replay(self, session: Session, match: Match, fingerprint: tuple, entry: _Entry) -> None:
        society = load_society(match.rule_set)
        events = self._after(session, match, 0)
        monitor = Monitor(
            society,
            contracts.initial_map(session, match.id),
            contracts.agents_of(session, match.id),
            teams=contracts.teams_of(session, match.id),
        )
        for e in replay_order(_view(e) for e in events):
            monitor.apply(e)
        entry.monitor, entry.fingerprint = monitor, fingerprint
        entry.last_seq = events[-1].seq if events else 0
        entry.last_t = max((e.t for e in events), default=0.0)


def _view(e: Event) -> EventView:
    return EventView(e.seq, e.t, e.actor, e.act, e.args, e.corrects_seq)


monitors = MonitorCache()
