from fastapi import APIRouter

from webapp import store
from webapp.models import AgentBatch, AgentPublic
from webapp.web.deps import MatchId, SessionDep
from webapp.web.security import AdminDep

router = APIRouter(prefix="/matches/{match_id}/agents", tags=["agents"])


@router.post("", status_code=201, response_model=list[AgentPublic])
def add_agents(match_id: MatchId, batch: AgentBatch, session: SessionDep, _admin: AdminDep):
    match = store.get_match(session, match_id)
    return store.add_agents(session, match, batch.agents, loc=("body", "agents"))


@router.get("", response_model=list[AgentPublic])
def list_agents(match_id: MatchId, session: SessionDep):
    store.get_match(session, match_id)
    return store.list_agents(session, match_id)
