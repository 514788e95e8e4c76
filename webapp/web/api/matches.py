from fastapi import APIRouter, Query

from webapp import store
from webapp.models import MatchCreate, MatchPublic, MatchUpdate
from webapp.web.deps import MatchId, SessionDep
from webapp.web.security import AdminDep

router = APIRouter(prefix="/matches", tags=["matches"])


@router.post("", status_code=201, response_model=MatchPublic)
def create_match(data: MatchCreate, session: SessionDep, _admin: AdminDep):
    return store.create_match(session, data)


@router.get("", response_model=list[MatchPublic])
def list_matches(session: SessionDep, limit: int = Query(200, ge=1, le=1000)):
    return store.list_matches(session, limit)


@router.get("/{match_id}", response_model=MatchPublic)
def get_match(match_id: MatchId, session: SessionDep):
    return store.get_match(session, match_id)


@router.patch("/{match_id}", response_model=MatchPublic)
def update_match(match_id: MatchId, data: MatchUpdate, session: SessionDep, _admin: AdminDep):
    """Start (scheduled -> live), pause and resume (live <-> paused), or finish a match; admins only."""
    return store.change_status(session, store.get_match(session, match_id), data.status)
