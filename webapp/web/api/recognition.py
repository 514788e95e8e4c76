"""Each robot's recognised behaviour at a match time, from the newest trained model."""

import math

from fastapi import APIRouter, Query

from webapp import store
from webapp.contracts import store as contracts
from webapp.errors import InputError
from webapp.recognition import online
from webapp.society.spec import load_society
from webapp.web.deps import MatchId, SessionDep

router = APIRouter(prefix="/matches/{match_id}/beliefs", tags=["recognition"])


def match_beliefs(session, match, t: float | None) -> dict:
    at = contracts.current_time(session, match.id) if t is None else t
    row = online.newest_model(session)
    if row is None:
        raise InputError.at(
            ["path", "match_id"],
            "no recognition model is trained yet: run touchline recognition train",
            "no_model",
            status_code=409,
        )
    robots = online.beliefs(session, match.id, at, row)
    role_row = online.newest_model(session, "role")
    recognised = online.roles(session, match.id, at, role_row) if role_row is not None else {}
    roles = contracts.contracts_at(session, match.id, at)
    field_players = {a for a, r in roles.items() if r in ("defender", "attacker")}
    for agent, b in robots.items():
        b["role"] = roles.get(agent)
        b["recognised_role"] = recognised.get(agent)
    return {
        "t": at,
        "model": {"id": row.id, "name": row.name},
        "role_model": None if role_row is None else {"id": role_row.id, "name": role_row.name},
        "robots": robots,
        "suggestion": online.suggestion(load_society(match.rule_set), robots, field_players),
    }


@router.get("")
def get_beliefs(match_id: MatchId, session: SessionDep, t: float | None = Query(None, ge=0)):
    """Per robot: the posterior over behaviours from its newest poses, the answer (or undecided), its contracted
    role and its recognised role (posterior over roles from its newest 30 s, when a role model is trained); and a
    tactic the coach could send (a message that passes the requirements)."""
    if t is not None and not math.isfinite(t):
        raise InputError.at(["query", "t"], "must be a finite number")
    return match_beliefs(session, store.get_match(session, match_id), t)
