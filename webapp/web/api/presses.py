"""The presses an agent may make now: the console's typed list of concrete acts, each legal or not with why."""

from typing import Any

from fastapi import APIRouter, Query, Request

from webapp import store
from webapp.acts import console
from webapp.acts.clock import match_now
from webapp.errors import InputError
from webapp.gamecontroller.bridge import link_of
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
    if robot is not None and store.agent_kinds(session, match_id).get(robot) != "robot":
        raise InputError.at(["query", "robot"], f"{robot} is no robot of match {match_id}")
    monitor = monitors.get(session, match)
    now = match_now(session, match, monitor)
    link = link_of(request.app.state)
    attached = link.configured and link.match_id == match_id and (link.last_packet_age or 1e9) <= 3.0
    found = console.presses_now(session, match, acting, monitor.state(now), now, attached, robot)
    return [p.as_json() for p in found]
