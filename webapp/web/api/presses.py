"""The presses an agent may make now: the console's typed list of concrete acts, each legal or not with why."""

from typing import Any

from fastapi import APIRouter, Query, Request

from webapp import store
from webapp.acts import console
from webapp.acts.clock import match_now
from webapp.contracts import store as contracts
from webapp.errors import InputError
from webapp.gamecontroller.bridge import feeds
from webapp.monitor.live import monitors
from webapp.web.deps import MatchId, SessionDep
from webapp.web.security import PrincipalDep

router = APIRouter(prefix="/matches/{match_id}", tags=["console"])


@router.get("/presses")
def list_presses(
    request: Request,
    match_id: MatchId,
    session: SessionDep,
    principal: PrincipalDep,
    agent: str = Query("", max_length=3, description="an admin's choice; anyone else gets their own agent's"),
    robot: str | None = Query(None, max_length=3, description="the robot chosen for a penalty decision"),
) -> list[dict[str, Any]]:
    """What the agent may record at the match's now, as the console shows it: each press's act and bound
    arguments, its words, whether it is legal now and why not, and what it still needs chosen."""
    match = store.get_match(session, match_id)
    acting = console.acting_agent(principal, match, agent)
    if not acting:
        raise InputError.at(["query", "agent"], "name an agent of this match (an admin), or be linked to one")
    kinds = contracts.agents_of(session, match_id)
    if robot is not None and kinds.get(robot) != "robot":
        raise InputError.at(["query", "robot"], f"{robot} is no robot of match {match_id}")
    monitor = monitors.get(session, match)
    now = match_now(session, match, monitor)
    role = contracts.contracts_at(session, match_id, now).get(acting)
    found = console.presses_now(match, role, kinds, monitor.state(now), feeds(request.app.state, match_id), robot)
    return [p.as_json() for p in found]
