"""What the match's now is: the one answer every page, the API and the coach channel stamp acts with.

The newest event's match time; while a live match's clock runs, plus the wall time since that event was
recorded (the GameController's clock runs between its packets). A finished match's now is the end of its record:
its newest event or its newest pose, whichever is later (a half imported from the robots' status messages ends in
poses: its last game state is seconds before its last message). While a match is played its poses do not move
now: a robot's pose stamped ahead would push the clock that every act is stamped with. The monitor itself never
reads a clock: this is the edge where wall time meets match time.
"""

from __future__ import annotations

from datetime import UTC, datetime

from sqlmodel import Session

from webapp import store
from webapp.models import Match, MatchStatus
from webapp.monitor.live import LiveMonitor, monitors


def match_now(session: Session, match: Match, monitor: LiveMonitor | None = None) -> float:
    monitor = monitor or monitors.get(session, match)
    t = monitor.now
    if match.status is MatchStatus.finished:
        t = max(t, store.newest_pose_time(session, match.id) or 0.0)
    elif match.status is MatchStatus.live and monitor.clock_runs(t):
        newest = store.list_events(session, match.id, limit=1, newest_first=True)
        if newest:
            recorded = newest[0].recorded_at
            recorded = recorded if recorded.tzinfo else recorded.replace(tzinfo=UTC)
            t += max(0.0, (datetime.now(UTC) - recorded).total_seconds())
    return round(t, 1)


def at_or_now(session: Session, match: Match, t: float | None) -> float:
    """The time a request gives, or now when it gives none."""
    return match_now(session, match) if t is None else t
