from typing import Annotated

import orjson
from fastapi import APIRouter, Header, Query, Response

from webapp import store
from webapp.acts import policy
from webapp.errors import InputError
from webapp.models import DB_INT_MAX, EventBatch, EventBatchPublic, EventPublic
from webapp.web.body import ParsedBody, body_doc, json_body
from webapp.web.deps import MatchId, SessionDep
from webapp.web.security import PrincipalDep

router = APIRouter(prefix="/matches/{match_id}/events", tags=["events"])
SOURCE = "api"  # what the store records as the events' source; the console, the bridge and imports set their own

IdempotencyKey = Annotated[
    str | None,
    Header(
        alias="Idempotency-Key", description="a retried request with the same key is stored once and answered the same"
    ),
]


@router.post("", status_code=201, response_model=EventBatchPublic, openapi_extra=body_doc(EventBatch))
def append_events(
    match_id: MatchId,
    session: SessionDep,
    principal: PrincipalDep,
    body: ParsedBody[EventBatch] = json_body(EventBatch),
    idempotency_key: IdempotencyKey = None,
):
    """Append a batch of events, all or nothing; answers the stored events with their seq. Each actor must be
    the caller's own agent, whose role has the right to the act (403 names the missing right); admins may record
    for any agent. A correction (corrects_seq) is a right of the rule set (its author within the undo window,
    the head referee for the referees' acts, the GC-op for the GameController's; admins); the corrected act and
    the correction both stay in the log. The source is this API's, set by the server."""
    events = body.value.events
    for i, e in enumerate(events):
        if e.source != SOURCE:
            raise InputError.at(
                ["body", "events", i, "source"], f"is set by the server ('{SOURCE}' for this API), not by the caller"
            )
    acts = [(e.actor, e.act, e.t) for e in events]
    policy.authorize_acts(session, principal, match_id, acts, corrects=[e.corrects_seq for e in events])

    def produce():
        return 201, {"events": store.append_events(session, match_id, body.value.events)}

    status, answer = store.idempotent(
        session, match_id, f"events:{principal.identity}", idempotency_key, body.digest, produce
    )
    # orjson: a batch of hundreds of stored events encodes several times faster than with the json module
    return Response(orjson.dumps(answer), status_code=status, media_type="application/json")


@router.get("", response_model=list[EventPublic])
def list_events(
    match_id: MatchId,
    session: SessionDep,
    after_seq: int = Query(0, ge=0, le=DB_INT_MAX),
    limit: int = Query(100, ge=1, le=1000),
):
    store.get_match(session, match_id)
    return store.list_events(session, match_id, after_seq=after_seq, limit=limit)
