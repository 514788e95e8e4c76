import math

from fastapi import APIRouter, Query
from fastapi.responses import JSONResponse

from webapp import store
from webapp.acts import policy
from webapp.errors import InputError
from webapp.models import PoseBatch, PoseBatchAccepted, PosePublic
from webapp.web.api.events import IdempotencyKey
from webapp.web.body import ParsedBody, body_doc, json_rows
from webapp.web.deps import MatchId, SessionDep
from webapp.web.security import PrincipalDep

router = APIRouter(prefix="/matches/{match_id}/poses", tags=["poses"])


@router.post("", status_code=201, response_model=PoseBatchAccepted, openapi_extra=body_doc(PoseBatch))
def add_poses(
    match_id: MatchId,
    session: SessionDep,
    principal: PrincipalDep,
    body: ParsedBody[dict] = json_rows(PoseBatch),
    idempotency_key: IdempotencyKey = None,
):
    """Store a batch of poses, all or nothing: a robot's token stores its own, an admin any."""
    poses = body.value["poses"]
    policy.authorize_poses(principal, match_id, [p["agent"] for p in poses])

    def produce():
        return 201, {"stored": store.add_poses(session, match_id, poses)}

    status, answer = store.idempotent(
        session, match_id, f"poses:{principal.identity}", idempotency_key, body.digest, produce
    )
    return JSONResponse(answer, status_code=status)


@router.get("", response_model=list[PosePublic])
def list_poses(
    match_id: MatchId,
    session: SessionDep,
    agent: str | None = Query(None, max_length=3),
    t0: float | None = Query(None, ge=0),
    t1: float | None = Query(None, ge=0),
    limit: int = Query(10_000, ge=1, le=100_000),
):
    for name, value in (("t0", t0), ("t1", t1)):
        if value is not None and not math.isfinite(value):
            raise InputError.at(["query", name], "must be a finite number")
    if t0 is not None and t1 is not None and t1 < t0:
        raise InputError.at(["query", "t1"], "t1 must not be before t0")
    store.get_match(session, match_id)
    if agent is not None and agent not in store.agent_keys(session, match_id):
        raise InputError.at(["query", "agent"], f"unknown agent '{agent}' in match {match_id}", "unknown_agent")
    return store.list_poses(session, match_id, agent, t0, t1, limit)
