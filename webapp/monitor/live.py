"""Feeding the pure monitor from the store: one monitor per match, kept and fed the events that arrive.

This is the only part of the monitor room that reads the store; the fold itself stays pure. A correction, or
an event whose time is earlier than the newest one, is folded from the match's checkpoint when it lands after
it (webapp.monitor.checkpoints: the cost of the last two minutes of the match, not of the match), else by a
replay from the start; a used checkpoint is made again in a thread of its own, off the request path. Each match
has a lock of its own: a replay of one match never makes another's questions wait, and a question is answered
while no event is being applied to the monitor it reads (`LiveMonitor`).
"""

from __future__ import annotations

import logging
import threading
from dataclasses import dataclass, field

from sqlmodel import Session, col, select

from webapp.contracts import store as contracts
from webapp.db import database_key
from webapp.models import Event, Match
from webapp.monitor import state as out
from webapp.monitor.checkpoints import CheckpointedMonitor
from webapp.monitor.fold import EventView, Monitor
from webapp.society.spec import load_society

log = logging.getLogger("touchline.monitor")
CHECKPOINT_FROM = 2_000  # events: a shorter match replays from the start in a few tens of milliseconds


@dataclass
class _Entry:
    monitor: CheckpointedMonitor | None = None
    last_seq: int = 0
    fingerprint: tuple = ()
    lock: threading.Lock = field(default_factory=threading.Lock)
    rebuilding: bool = False


class LiveMonitor:
    """The questions the web layer asks a match's monitor, each under the match's lock, so an answer is never
    read from a monitor half-way through an `apply`."""

    def __init__(self, monitor: CheckpointedMonitor, lock: threading.Lock):
        self._monitor, self._lock = monitor, lock

    @property
    def now(self) -> float:
        return self._monitor.live.now

    def state(self, t: float | None = None, limit: int = 200) -> out.MatchState:
        with self._lock:
            return self._monitor.live.state(t, limit)

    def clock_at(self, t: float) -> out.Clock:
        with self._lock:
            return self._monitor.live.clock_at(t)

    def clock_runs(self, t: float) -> bool:
        with self._lock:
            return self._monitor.live.clock_runs(t)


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
            if entry.monitor is None or entry.fingerprint != fingerprint:
                events = [_view(e) for e in self._after(session, match, 0)]
                entry.monitor, entry.fingerprint = CheckpointedMonitor(self._maker(session, match), events), fingerprint
            else:
                events = [_view(e) for e in self._after(session, match, entry.last_seq)]
                entry.monitor.feed(events)
            entry.last_seq = events[-1].seq if events else entry.last_seq
            if len(entry.monitor) < CHECKPOINT_FROM:
                entry.monitor.take_retired()  # a short match's monitor is freed in a moment
            elif entry.monitor.checkpoint is None:
                self._rebuild_soon(entry)  # which frees the replaced monitors too
            return LiveMonitor(entry.monitor, entry.lock)

    @staticmethod
    def _maker(session: Session, match: Match):
        society = load_society(match.rule_set)
        inputs = (
            contracts.initial_map(session, match.id),
            contracts.agents_of(session, match.id),
            contracts.teams_of(session, match.id),
        )
        return lambda: Monitor(society, inputs[0], inputs[1], teams=inputs[2])

    @staticmethod
    def _after(session: Session, match: Match, seq: int) -> list[Event]:
        return list(
            session.exec(
                select(Event).where(Event.match_id == match.id, Event.seq > seq).order_by(col(Event.seq))
            ).all()
        )

    @staticmethod
    def _rebuild_soon(entry: _Entry) -> None:
        """A new checkpoint for the entry, folded in a thread of its own (the caller holds the entry's lock)."""
        if entry.rebuilding or entry.monitor is None:
            return
        entry.rebuilding = True
        monitor = entry.monitor
        events, horizon = monitor.snapshot()

        def fold_it() -> None:
            try:
                with entry.lock:
                    retired = monitor.take_retired()
                del retired  # a replaced monitor is freed here, not on the request that replaced it
                made = monitor.fold_checkpoint(events, horizon)
                with entry.lock:
                    if entry.monitor is monitor:  # not replaced meanwhile (new contracts, agents)
                        monitor.install(*made)
            except Exception:  # a checkpoint is an optimisation: without one, a correction replays from the start
                log.exception("a checkpoint of the live monitor could not be made")
            finally:
                with entry.lock:
                    entry.rebuilding = False

        threading.Thread(target=fold_it, name="monitor-checkpoint", daemon=True).start()


def _view(e: Event) -> EventView:
    return EventView(e.seq, e.t, e.actor, e.act, e.args, e.corrects_seq)


monitors = MonitorCache()
