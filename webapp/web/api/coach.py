"""The coach channel over HTTP: the coach submits, the GameController operator forwards or drops."""

from typing import Annotated

from fastapi import APIRouter, Path, Query, Request

from webapp import store
from webapp.coach import store as coach
from webapp.contracts import store as contracts
from webapp.errors import InputError
from webapp.gamecontroller.bridge import relay_for
from webapp.models import (
    DB_INT_MAX,
    CoachMessageCreate,
    CoachMessagePublic,
    CoachMessageStatus,
    DropRequest,
    ForwardRequest,
    TeamSide,
)
from webapp.society.spec import load_society
from webapp.web.deps import MatchId, SessionDep
from webapp.web.security import Forbidden, PrincipalDep

router = APIRouter(prefix="/matches/{match_id}/coach-messages", tags=["coach"])
MessageId = Annotated[int, Path(ge=1, le=DB_INT_MAX, description="the coach message's id")]


def submitter(session, principal, match, team: TeamSide, t: float) -> str:
    if principal.is_admin:
        return principal.name
    coach_agent = coach.agent_with_role(session, match.id, "coach", t)
    if team is not TeamSide.home or principal.agent_in(match.id) != coach_agent:
        raise Forbidden(
            f"only our coach ({coach_agent or 'nobody yet'}) sends our team's messages; {principal.name} acts as "
            f"{principal.agent_in(match.id) or 'no agent'} (Table B.1: message-via-GC-op)"
        )
    return principal.name


def operator_of(session, principal, match, t: float) -> str:
    operator = coach.agent_with_role(session, match.id, "GC-op", t)
    if operator is None:
        raise InputError.at(
            ["path", "match_id"],
            "the match has no GameController operator: give an agent the GC-op role",
            "no_operator",
            status_code=409,
        )
    if not principal.is_admin and principal.agent_in(match.id) != operator:
        raise Forbidden(
            f"only the GC-op ({operator}) forwards or drops coach messages (Table B.8: check-coach-message)"
        )
    return operator


@router.post("", status_code=201, response_model=CoachMessagePublic)
def submit(match_id: MatchId, data: CoachMessageCreate, session: SessionDep, principal: PrincipalDep):
    """Store a coach message with its checks against the rule set's Msg-Requirements, whatever its fate."""
    match = store.get_match(session, match_id)
    at = contracts.current_time(session, match_id) if data.t is None else data.t
    by = submitter(session, principal, match, data.team, at)
    return coach.submit(session, load_society(match.rule_set), match, data.team, data.text, at, source="api", by=by)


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
    operator = operator_of(session, principal, match, data.t if data.t is not None else message.t)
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
    )


@router.post("/{message_id}/drop", response_model=CoachMessagePublic)
def drop(match_id: MatchId, message_id: MessageId, data: DropRequest, session: SessionDep, principal: PrincipalDep):
    """Drop with a reason: recorded as check-coach-message and drop(GC-op, msg)."""
    match = store.get_match(session, match_id)
    message = coach.get(session, match_id, message_id)
    operator = operator_of(session, principal, match, data.t if data.t is not None else message.t)
    return coach.drop(session, match, message, operator, data.reason, data.t, by=principal.name)
