"""A coach message's fate (pending, forwarded or dropped, when, by whom, why), read from the one place it is
recorded.

Our team's messages are acts of the society: the GC-op's decision on one is its events (Table C.5: the check,
then display, or drop, each naming the message as `#id text`), so the fate is read off the match's events, the
first decision by match time counting; a decision event that a later one corrects does not count. The opponent's
channel is outside our society (the thesis models one team), so no act of ours records its messages' fates:
their rows hold them.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from datetime import datetime

from sqlalchemy import or_
from sqlmodel import Session, col, select

from webapp.models import CoachMessage, CoachMessageStatus, CoachMessageView, Event, TeamSide

DECISIONS = {"display": CoachMessageStatus.forwarded, "drop": CoachMessageStatus.dropped}
_REF = re.compile(r"^#(\d+) ")


@dataclass(frozen=True)
class Fate:
    status: CoachMessageStatus = CoachMessageStatus.pending
    decided_at: float | None = None
    decided_by: str | None = None
    decided_wall_at: datetime | None = None
    reason: str = ""


PENDING = Fate()


def message_id(ref: object) -> int | None:
    """The id in an event's reference to a message (`#12 keep the ball`), if it is one."""
    found = _REF.match(ref) if isinstance(ref, str) else None
    return int(found.group(1)) if found else None


def from_events(events: Iterable[Event]) -> dict[int, Fate]:
    """Per message id, the first decision among the events (display: forwarded; drop: dropped)."""
    events = list(events)
    corrected = {e.corrects_seq for e in events if e.corrects_seq is not None}
    out: dict[int, Fate] = {}
    for e in sorted(events, key=lambda e: (e.t, e.seq)):
        status = DECISIONS.get(e.act)
        mid = message_id(e.args.get("message"))
        if status is None or mid is None or mid in out or e.seq in corrected:
            continue
        out[mid] = Fate(status, e.t, e.actor, e.recorded_at, str(e.args.get("reason") or ""))
    return out


def decision_events(session: Session, match_id: int) -> Sequence[Event]:
    """The match's display and drop events, and its corrections (which may correct one of them)."""
    return session.exec(
        select(Event).where(
            Event.match_id == match_id,
            or_(col(Event.act).in_(list(DECISIONS)), col(Event.corrects_seq).is_not(None)),
        )
    ).all()


def fates(session: Session, match_id: int, messages: Sequence[CoachMessage]) -> dict[int, Fate]:
    """The fate of each message: ours from the events (one query), the opponent's from its row."""
    ours = from_events(decision_events(session, match_id)) if any(m.team is TeamSide.home for m in messages) else {}
    return {m.id: ours.get(m.id, PENDING) if m.team is TeamSide.home else row_fate(m) for m in messages}


def row_fate(message: CoachMessage) -> Fate:
    return Fate(message.status, message.decided_at, message.decided_by, message.decided_wall_at, message.reason)


def view(message: CoachMessage, fate: Fate) -> CoachMessageView:
    """The message as the API and the pages show it, with its fate; an override is a forward of a failed one."""
    forwarded = fate.status is CoachMessageStatus.forwarded
    return CoachMessageView.model_validate(
        message,
        update={
            "status": fate.status,
            "decided_at": fate.decided_at,
            "decided_by": fate.decided_by,
            "decided_wall_at": fate.decided_wall_at,
            "reason": fate.reason,
            "override": forwarded and not message.passed,
        },
    )
