"""Coach messages in the store: submitted (always stored, with their checks), then forwarded or dropped by the
GameController operator. For our team each step is an event, so the monitor plays message-tactics and
communicate-coach-message and judges the GC-op's choices, and the events are the record of a message's fate
(webapp.coach.fate); the opponent's messages, outside our society, keep their fate in their rows."""

from __future__ import annotations

from collections.abc import Callable

from sqlmodel import Session, col, select

from webapp import store
from webapp.acts import policy
from webapp.acts.clock import at_or_now, match_now
from webapp.auth.accounts import Principal
from webapp.coach import checks as msg_checks
from webapp.coach import fate as fates
from webapp.contracts import store as contracts
from webapp.errors import InputError, NotFound
from webapp.models import CoachMessage, CoachMessageStatus, CoachMessageView, EventCreate, Match, TeamSide, utcnow
from webapp.monitor.state import MatchState, Obligation
from webapp.society.spec import Society

# Sends a forwarded message on to the robots (the GameController bridge's relay); it records how that went.
Relay = Callable[[Session, Match, CoachMessage], None]


CHECK_ACT = "check-coach-message"  # the GC-op's check of a message (Tables B.8 and C.5)


def awaiting_check(state: MatchState) -> list[Obligation]:
    """The messages the GC-op still owes a check: every active obligation that asks for one, by whichever norm of
    the rule set asks it."""
    return state.owed_acts(CHECK_ACT)


def quotable(text: str) -> str:
    """A message's text made harmless inside a quoted constant of the norm language: no quotes, no line breaks."""
    return "".join(c if c.isprintable() else "?" for c in text).replace("'", "’").replace('"', "”")


def ref(message: CoachMessage) -> str:
    """How events name a message: its id and its quotable text."""
    return f"#{message.id} {quotable(message.text)}"[:150]


def messages(
    session: Session, match_id: int, status: CoachMessageStatus | None = None, team: TeamSide | None = None
) -> list[CoachMessageView]:
    """The match's messages in the order sent, each with its fate; `status` keeps those with that fate."""
    query = select(CoachMessage).where(CoachMessage.match_id == match_id)
    if team is not None:
        query = query.where(CoachMessage.team == team)
    rows = session.exec(query.order_by(col(CoachMessage.t), col(CoachMessage.id))).all()
    found = fates.fates(session, match_id, rows)
    shown = [fates.view(m, found[m.id]) for m in rows]
    return [m for m in shown if status is None or m.status is status]


def view(session: Session, message: CoachMessage) -> CoachMessageView:
    return fates.view(message, fates.fates(session, message.match_id, [message])[message.id])


def get(session: Session, match_id: int, message_id: int) -> CoachMessage:
    message = session.get(CoachMessage, message_id)
    if message is None or message.match_id != match_id:
        raise NotFound(f"coach message {message_id}")
    return message


def last_passing_interval(session: Session, match_id: int, team: TeamSide, before: float) -> float | None:
    """The time of the team's previous message that passed the interval check."""
    times = [
        m.t
        for m in messages(session, match_id, team=team)
        if m.t <= before and any(c["name"] == "interval" and c["verdict"] for c in m.checks)
    ]
    return max(times) if times else None


def submit(
    session: Session,
    society: Society,
    match: Match,
    team: TeamSide,
    text: str,
    t: float | None,
    principal: Principal | None = None,
    source: str = "api",
    by: str = "",
) -> CoachMessage:
    """Store a message with its checks, whatever its fate; our team's is also the coach's send-message act,
    which the principal (by default the field network, acting as the coach) must have the right to record."""
    if "coach" not in society.roles or "send-message" not in society.acts:
        gone = next((d.why for d in society.departures if d.what == "role" and d.id == "coach"), "it has no coach role")
        raise InputError.at(
            ["path", "match_id"],
            f"the match is played under {society.rule_set}, which has no coach and no coach messages: {gone}",
            "no_coach",
            status_code=409,
        )
    text = msg_checks.cut_at_nul(text)
    if not text.strip():
        raise InputError.at(["body", "text"], "an empty message says nothing: write a tip for the players, in words")
    at = at_or_now(session, match, t)
    found = msg_checks.check_message(society, text, at, last_passing_interval(session, match.id, team, at))
    message = CoachMessage(
        match_id=match.id,
        team=team,
        text=text,
        t=at,
        source=source,
        submitted_by=by,
        checks=[c.as_dict() for c in found],
        passed=msg_checks.passed(found),
    )
    session.add(message)
    session.flush()
    roles = contracts.timeline(session, match.id)
    coach, operator = roles.holder("coach", at), roles.holder("GC-op", at)
    if team is TeamSide.home and coach and operator:
        # The society is our team's: our coach's message is an act the monitor follows (Table C.4).
        acting = principal or policy.field_network(match.id, coach)
        policy.authorize_acts(session, acting, match.id, [(coach, "send-message", at)], loc=("body",))
        store.append_events(
            session,
            match.id,
            [
                EventCreate(
                    t=at,
                    actor=coach,
                    act="send-message",
                    source=f"coach-{source}",
                    args={"receiver": operator, "message": ref(message)},
                )
            ],
            loc=("body",),
        )
    session.commit()
    session.refresh(message)
    return message


def _decide(session: Session, match: Match, message: CoachMessage, t: float | None) -> float:
    now = fates.fates(session, match.id, [message])[message.id]
    if now.status is not CoachMessageStatus.pending:
        raise InputError.at(
            ["path", "message_id"],
            f"message {message.id} was {now.status.value} already at {now.decided_at or 0:g} s",
            "decided",
            status_code=409,
        )
    at = max(message.t, match_now(session, match)) if t is None else t
    if at < message.t:
        raise InputError.at(
            ["body", "t"], f"the message was sent at {message.t:g} s; it cannot be decided before", "too_early"
        )
    return at


def _settle(
    session: Session,
    principal: Principal | None,
    match: Match,
    message: CoachMessage,
    operator: str,
    at: float,
    status: CoachMessageStatus,
    acts: list[tuple[str, dict]],
    by: str,
    reason: str,
    override: bool = False,
) -> None:
    """The GC-op's decision where it is recorded once. Our team's message's as the GC-op's events, its record: the
    check (Table B.8), then `acts`; the principal (by default the field network, acting as the GC-op) must have
    the right to each. The opponent's in its row (their channel is outside our society: no act of ours records
    it)."""
    if message.team is TeamSide.home:
        check = (CHECK_ACT, {"message": ref(message), "verdict": message.passed})
        events = [
            EventCreate(t=at, actor=operator, act=act, args=args, source="coach-queue") for act, args in [check, *acts]
        ]
        acting = principal or policy.field_network(match.id, operator)
        policy.authorize_acts(session, acting, match.id, [(e.actor, e.act, e.t) for e in events], loc=("body",))
        store.append_events(session, match.id, events, loc=("body",))
        return
    message.status, message.decided_at, message.decided_by = status, at, by or operator
    message.decided_wall_at = utcnow()
    message.override, message.reason = override, reason.strip()
    session.add(message)


def forward(
    session: Session,
    match: Match,
    message: CoachMessage,
    operator: str,
    override: bool,
    reason: str,
    t: float | None = None,
    by: str = "",
    relay: Relay | None = None,
    principal: Principal | None = None,
) -> CoachMessageView:
    """Forward to the players: recorded as events, then handed to `relay` (a real GameController), if any."""
    at = _decide(session, match, message, t)
    if not message.passed and not override:
        failed = ", ".join(c["name"] for c in message.checks if not c["verdict"])
        raise InputError.at(
            ["body", "override"],
            f"the message fails {failed}: the norm obliges the GC-op to drop it (Table B.8); "
            "forwarding it anyway takes override with a reason",
            "norm_obliges_drop",
        )
    if override and not message.passed and not reason.strip():
        raise InputError.at(["body", "reason"], "an override needs a reason", "missing")
    name = ref(message)
    overridden = bool(override and not message.passed)
    shown = {"message": name, **({"reason": reason.strip()} if reason.strip() else {})}
    acts = [("inform", {"receiver": "Players", "content": f"'{name}'"}), ("display", shown)]
    forwarded = CoachMessageStatus.forwarded
    _settle(session, principal, match, message, operator, at, forwarded, acts, by, reason, overridden)
    session.commit()
    if relay is not None:
        relay(session, match, message)
    session.refresh(message)
    return view(session, message)


def drop(
    session: Session,
    match: Match,
    message: CoachMessage,
    operator: str,
    reason: str,
    t: float | None = None,
    by: str = "",
    principal: Principal | None = None,
) -> CoachMessageView:
    at = _decide(session, match, message, t)
    acts = [("drop", {"message": ref(message), "reason": reason.strip()})]
    _settle(session, principal, match, message, operator, at, CoachMessageStatus.dropped, acts, by, reason)
    session.commit()
    session.refresh(message)
    return view(session, message)


def next_allowed(session: Session, society: Society, match_id: int, team: TeamSide, now: float) -> float:
    """Seconds until the team may send a message that passes the interval check (0: now)."""
    last = last_passing_interval(session, match_id, team, now)
    if last is None:
        return 0.0
    return max(0.0, last + society.parameters["msgMinInterval"].seconds - now)
