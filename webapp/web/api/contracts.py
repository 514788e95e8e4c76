"""Social contracts, formations, role switches, the social model, interaction contracts (thesis 3.3-3.5)."""

from fastapi import APIRouter, Response

from webapp import agents as agent_keys
from webapp import store
from webapp.acts import policy
from webapp.acts.clock import at_or_now
from webapp.answers import InteractionModelPublic, SocialModelPublic
from webapp.contracts import rules
from webapp.contracts import store as contracts
from webapp.models import (
    EventPublic,
    FormationApply,
    InteractionContractCreate,
    InteractionContractPublic,
    RoleSwitchCreate,
    SocialContractCreate,
    SocialContractPublic,
)
from webapp.society.spec import load_society
from webapp.web.deps import AtDep, MatchId, SessionDep
from webapp.web.security import AdminDep, PrincipalDep

router = APIRouter(prefix="/matches/{match_id}", tags=["contracts"])


def _society(match):
    return load_society(match.rule_set)


@router.post("/contracts", status_code=201, response_model=SocialContractPublic)
def add_contract(match_id: MatchId, data: SocialContractCreate, session: SessionDep, _admin: AdminDep):
    """social-contract(agent, role, clauses); refused with a 422 that names the rule it would break."""
    match = store.get_match(session, match_id)
    return contracts.add_contract(session, _society(match), match, data)


@router.get("/contracts", response_model=list[SocialContractPublic])
def list_contracts(match_id: MatchId, session: SessionDep):
    """The initial social contracts (before any role switch)."""
    store.get_match(session, match_id)
    return contracts.initial_contracts(session, match_id)


@router.delete("/contracts/{agent}", status_code=204)
def remove_contract(match_id: MatchId, agent: str, session: SessionDep, _admin: AdminDep):
    """Only while the match is scheduled; during a match, roles change by role switches."""
    contracts.remove_contract(session, store.get_match(session, match_id), agent)
    return Response(status_code=204)


@router.post("/formation", response_model=list[SocialContractPublic])
def apply_formation(match_id: MatchId, data: FormationApply, session: SessionDep, _admin: AdminDep):
    """Apply one of the spec's formations (offensive, defensive) in a single step."""
    match = store.get_match(session, match_id)
    return contracts.apply_formation(session, _society(match), match, data.formation)


@router.post("/role-switches", status_code=201, response_model=EventPublic)
def record_switch(match_id: MatchId, data: RoleSwitchCreate, session: SessionDep, principal: PrincipalDep):
    """A player switches role, or two swap, at match time t; recorded as an event."""
    match = store.get_match(session, match_id)
    data = policy.authorize_role_switch(session, principal, match_id, data)
    return contracts.record_switch(session, _society(match), match, data)


@router.get("/role-switches", response_model=list[EventPublic])
def list_switches(match_id: MatchId, session: SessionDep):
    store.get_match(session, match_id)
    return contracts.switch_events(session, match_id)


@router.get("/social-model", response_model=SocialModelPublic)
def social_model(match_id: MatchId, session: SessionDep, t: AtDep):
    """The contracts in force at t (default: now), completeness, missing roles and findings (3.5.2)."""
    match = store.get_match(session, match_id)
    at = at_or_now(session, match, t)
    society = _society(match)
    in_force = contracts.contracts_at(session, match_id, at)
    model = rules.social_model(society, contracts.agents_of(session, match_id), in_force, at)
    clauses = {c.agent: c.clauses for c in contracts.initial_contracts(session, match_id)}
    return {
        "t": at,
        "contracts": [
            {"agent": a, "role": r, "clauses": clauses.get(a, [])}
            for a, r in sorted(in_force.items(), key=lambda x: agent_keys.order(x[0]))
        ],
        "complete": model.complete,
        "missing_roles": model.missing_roles,
        "fully_instantiated": model.fully_instantiated,
        "under_filled": model.under_filled,
        "unassigned_agents": model.unassigned_agents,
        "findings": model.findings,
    }


@router.post("/interaction-contracts", status_code=201, response_model=InteractionContractPublic)
def add_interaction_contract(match_id: MatchId, data: InteractionContractCreate, session: SessionDep, _admin: AdminDep):
    match = store.get_match(session, match_id)
    return contracts.add_interaction_contract(session, _society(match), match, data)


@router.get("/interaction-contracts", response_model=InteractionModelPublic)
def list_interaction_contracts(match_id: MatchId, session: SessionDep):
    """The match's interaction contracts and IM completeness (3.5.3)."""
    match = store.get_match(session, match_id)
    items = contracts.interaction_contracts(session, match_id)
    return {
        "contracts": [InteractionContractPublic.model_validate(c).model_dump(mode="json") for c in items],
        **rules.interaction_model(_society(match), [c.scene for c in items]),
    }
