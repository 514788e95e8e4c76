"""Linking users to the agents they act as in a match (admins only)."""

from fastapi import APIRouter

from webapp import store
from webapp.auth import accounts
from webapp.errors import InputError
from webapp.models import AgentLinkCreate
from webapp.web.deps import MatchId, SessionDep
from webapp.web.security import AdminDep

router = APIRouter(prefix="/matches/{match_id}/links", tags=["accounts"])


@router.post("", status_code=201)
def link_user(match_id: MatchId, data: AgentLinkCreate, session: SessionDep, _admin: AdminDep) -> dict:
    """The user acts in this match as the agent, through the agent's social contract."""
    store.get_match(session, match_id)
    if data.agent not in store.agent_keys(session, match_id):
        raise InputError.at(["body", "agent"], f"unknown agent '{data.agent}' in match {match_id}", "unknown_agent")
    link = accounts.link_agent(session, data.user, match_id, data.agent)
    return {"user": data.user, "match_id": link.match_id, "agent": link.agent}
