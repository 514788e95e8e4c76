"""The coach channel over HTTP: the coach submits, the GameController operator forwards or drops."""

from typing import Annotated

from fastapi import APIRouter, Path, Query, Request

from webapp import store
from webapp.acts import policy
from webapp.acts.clock import at_or_now
from webapp.coach import store as coach
from webapp.gamecontroller.bridge import relay_for
from webapp.models import (
    DB_INT_MAX,
    CoachMessageCreate,
    CoachMessagePublic,
    CoachMessageStatus,
    DropRequest,
    ForwardRequest,
)
from webapp.society.spec import load_society
from webapp.web.deps import MatchId, SessionDep
from webapp.web.security import PrincipalDep

router = APIRouter(prefix="/matches/{match_id}/coach-messages", tags=["coach"])
MessageId = Annotated[int, Path(ge=1, le=DB_INT_MAX, description="the coach message's id")]


@router.post("", status_code=201, response_model=CoachMessagePublic)
def submit(match_id: MatchId, data: CoachMessageCreate, session: SessionDep, principal: PrincipalDep):
    """Store a coach message with its checks against the rule set's Msg-Requirements, whatever its fate."""
    match = store.get_match(session, match_id)
    at = at_or_now(session, match, data.t)
    by = policy.coach_sender(session, principal, match, data.team, at)
    return coach.submit(
        session, load_society(match.rule_set), match, data.team, data.text, at, principal, source="api", by=by
    )


@router.get("", response_model=list[CoachMessagePublic])
def list_messages(match_id: MatchId, session: SessionDep, status: CoachMessageStatus | None = Query(None)):
    store.get_match(session, match_id)
    return coach.messages(session, match_id, status)


@router.post("/{message_id}/forward", response_model=CoachMessagePublic)
def forward(
    request: Request,
    match_id: MatchId,
    message_id: MessageId,
    data: ForwardRequest,
    session: SessionDep,
    principal: PrincipalDep,
):
    """Forward to the players and display: recorded as check-coach-message, inform(GC-op, Players, msg) and
    display(GC-op, msg). A message that fails a check needs {"override": true, "reason": ...}."""
    match = store.get_match(session, match_id)
    message = coach.get(session, match_id, message_id)
    operator = policy.gc_operator(session, principal, match, data.t if data.t is not None else message.t)
    return coach.forward(
        session,
        match,
        message,
        operator,
        data.override,
        data.reason,
        data.t,
        by=principal.name,
        relay=relay_for(request.app.state),
        principal=principal,
    )


@router.post("/{message_id}/drop", response_model=CoachMessagePublic)
def drop(match_id: MatchId, message_id: MessageId, data: DropRequest, session: SessionDep, principal: PrincipalDep):
    """Drop with a reason: recorded as check-coach-message and drop(GC-op, msg)."""
    match = store.get_match(session, match_id)
    message = coach.get(session, match_id, message_id)
    operator = policy.gc_operator(session, principal, match, data.t if data.t is not None else message.t)
    return coach.drop(session, match, message, operator, data.reason, data.t, by=principal.name, principal=principal)
