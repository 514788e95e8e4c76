"""The norm monitor's answers: the state of a match at a time, and what the monitor covers."""

from fastapi import APIRouter, Query
from fastapi.responses import Response

from webapp import store
from webapp.acts.clock import at_or_now
from webapp.answers import CoveragePublic
from webapp.gamecontroller.mapping import coverage_rows
from webapp.monitor.live import monitors
from webapp.monitor.rules import compiled_for
from webapp.monitor.state import MatchState
from webapp.web.deps import AtDep, MatchId, SessionDep

router = APIRouter(prefix="/matches/{match_id}", tags=["monitor"])


def match_state(session, match_id: int, t: float | None, limit: int = 200) -> MatchState:
    match = store.get_match(session, match_id)
    return monitors.get(session, match).state(at_or_now(session, match, t), limit=limit)


@router.get("/state", response_model=MatchState)
def get_state(
    match_id: MatchId,
    session: SessionDep,
    t: AtDep,
    limit: int = Query(
        200,
        ge=1,
        le=5000,
        description="at most this many of each list, the newest at t: scenes (in progress first, then ended ones), "
        "violated and fulfilled obligations, violations, penalties, decisions, requests; active obligations are all "
        "listed",
    ),
):
    """Scenes with their landmark progress, obligations, violations, robots, clock and penalties at match time t."""
    # The typed answer, encoded once by pydantic (the generic encoder would validate and walk it again)
    return Response(match_state(session, match_id, t, limit).model_dump_json(), media_type="application/json")


@router.get("/monitor/coverage", response_model=CoveragePublic)
def coverage(match_id: MatchId, session: SessionDep):
    """Which norms and landmarks of the rule set the monitor checks, and why the others are not."""
    match = store.get_match(session, match_id)
    compiled = compiled_for(match.rule_set)
    return {
        "rule_set": match.rule_set,
        "items": compiled.coverage,
        "permissions": compiled.permissions,
        "gamecontroller": coverage_rows(match.rule_set),
    }
