"""Contracts in the match store: initial social contracts, role switches as events, interaction contracts."""

from __future__ import annotations

from collections.abc import Sequence

from sqlalchemy import bindparam
from sqlmodel import Session, col, select

from webapp import store
from webapp.contracts import rules
from webapp.contracts.timeline import SWITCH_ACTS, RoleTimeline, Switch
from webapp.errors import InputError, NotFound
from webapp.models import (
    Agent,
    Event,
    EventCreate,
    InteractionContract,
    InteractionContractCreate,
    Match,
    MatchStatus,
    RoleSwitchCreate,
    SocialContract,
    SocialContractCreate,
)
from webapp.society.spec import Society


def _refuse(refusals: list[rules.Refusal], status_code: int = 422) -> InputError:
    return InputError([r.problem() for r in refusals], status_code=status_code)


def agents_of(session: Session, match_id: int) -> dict[str, str]:
    return {a.key: a.kind.value for a in session.exec(select(Agent).where(Agent.match_id == match_id)).all()}


def teams_of(session: Session, match_id: int) -> dict[str, str]:
    """Agent key -> home or away, for the agents that belong to a team."""
    return {
        a.key: a.team.value
        for a in session.exec(select(Agent).where(Agent.match_id == match_id)).all()
        if a.team is not None
    }


def initial_contracts(session: Session, match_id: int) -> Sequence[SocialContract]:
    return session.exec(
        select(SocialContract).where(SocialContract.match_id == match_id).order_by(col(SocialContract.id))
    ).all()


# The role timeline is read for every batch a machine sends: its two queries are written once, and read only the
# columns the timeline keeps.
_INITIAL = (
    select(SocialContract.agent, SocialContract.role)
    .where(col(SocialContract.match_id) == bindparam("match_id"))
    .order_by(col(SocialContract.id))
)
_SWITCHES = (
    select(Event.t, Event.seq, Event.act, Event.args)
    .where(col(Event.match_id) == bindparam("match_id"), col(Event.act).in_(SWITCH_ACTS))
    .order_by(col(Event.t), col(Event.seq))
)


def initial_map(session: Session, match_id: int) -> dict[str, str]:
    return dict(session.exec(_INITIAL, params={"match_id": match_id}).all())


def switch_events(session: Session, match_id: int) -> Sequence[Event]:
    return session.exec(
        select(Event)
        .where(Event.match_id == match_id, col(Event.act).in_(SWITCH_ACTS))
        .order_by(col(Event.t), col(Event.seq))
    ).all()


def timeline(session: Session, match_id: int) -> RoleTimeline:
    """The match's role timeline, read once (two queries); ask it for the roles at any t."""
    switches = [Switch(*row) for row in session.exec(_SWITCHES, params={"match_id": match_id}).all()]
    return RoleTimeline(initial_map(session, match_id), switches)


def contracts_at(session: Session, match_id: int, t: float) -> dict[str, str]:
    return dict(timeline(session, match_id).at(t))


def contracts_editable(match: Match) -> bool:
    """Initial contracts change only before the match starts; during it players change roles by a role switch."""
    return match.status is MatchStatus.scheduled


def _require_set_up(match: Match) -> None:
    if not contracts_editable(match):
        raise InputError.at(
            ["path", "match_id"],
            f"the match is {match.status.value}: initial contracts change only before it starts; "
            "during a match players change roles by a role switch",
            "match_started",
            status_code=409,
        )


def add_contract(session: Session, society: Society, match: Match, data: SocialContractCreate) -> SocialContract:
    store.lock_match(session, match.id)
    refusals = rules.check_social_contract(
        society, agents_of(session, match.id), initial_map(session, match.id), data.agent, data.role, data.clauses
    )
    if refusals:
        session.rollback()
        raise _refuse(refusals)
    contract = SocialContract(match_id=match.id, agent=data.agent, role=data.role, clauses=list(data.clauses))
    session.add(contract)
    session.commit()
    session.refresh(contract)
    return contract


def assign_role(
    session: Session, society: Society, match: Match, agent: str, role: str | None, clauses: Sequence[str] = ()
) -> None:
    """Set-up: give an agent a role (replacing the one it had), or none; checked as one change."""
    _require_set_up(match)
    store.lock_match(session, match.id)
    current = {c.agent: c for c in initial_contracts(session, match.id)}
    others = {a: c.role for a, c in current.items() if a != agent}
    if role:
        refusals = rules.check_social_contract(
            society, agents_of(session, match.id), others, agent, role, clauses, loc=("form",)
        )
        if refusals:
            session.rollback()
            raise _refuse(refusals)
    if agent in current:
        session.delete(current[agent])
        session.flush()
    if role:
        session.add(SocialContract(match_id=match.id, agent=agent, role=role, clauses=list(clauses)))
    session.commit()


def remove_contract(session: Session, match: Match, agent: str) -> None:
    _require_set_up(match)
    contract = session.exec(
        select(SocialContract).where(SocialContract.match_id == match.id, SocialContract.agent == agent)
    ).first()
    if contract is None:
        raise NotFound(f"contract of {agent}")
    session.delete(contract)
    session.commit()


def apply_formation(session: Session, society: Society, match: Match, formation_id: str) -> list[SocialContract]:
    """Replace the contracts of the formation's agents in one step: all of it, or nothing."""
    _require_set_up(match)
    formation = next((f for f in society.formations if f.id == formation_id), None)
    if formation is None:
        known = ", ".join(f.id for f in society.formations)
        raise InputError.at(
            ["body", "formation"], f"unknown formation '{formation_id}'; known: {known}", "unknown_formation"
        )
    assignment = dict(formation.contracts)
    agents = agents_of(session, match.id)
    missing = [a for a in assignment if a not in agents]
    if missing:
        raise InputError.at(
            ["body", "formation"],
            f"the {formation_id} formation needs agents {', '.join(missing)}, which this match lacks",
            "missing_agents",
        )
    store.lock_match(session, match.id)
    kept = {c.agent: c.role for c in initial_contracts(session, match.id) if c.agent not in assignment}
    contracts: dict[str, str] = dict(kept)
    for agent, role in assignment.items():
        refusals = rules.check_social_contract(
            society, agents, contracts, agent, role, [], loc=("body", "formation", agent)
        )
        if refusals:
            session.rollback()
            raise _refuse(refusals)
        contracts[agent] = role
    for old in initial_contracts(session, match.id):
        if old.agent in assignment:
            session.delete(old)
    session.flush()
    for agent, role in assignment.items():
        session.add(SocialContract(match_id=match.id, agent=agent, role=role, clauses=[]))
    session.commit()
    return list(initial_contracts(session, match.id))


def record_switch(session: Session, society: Society, match: Match, data: RoleSwitchCreate) -> dict:
    store.lock_match(session, match.id)
    switches = switch_events(session, match.id)
    if switches and data.t < switches[-1].t:
        session.rollback()
        raise InputError.at(
            ["body", "t"],
            f"a role switch at {data.t} s comes before the last one (at {switches[-1].t} s): "
            "switches are recorded in the order of match time",
            "out_of_order",
        )
    now = dict(RoleTimeline(initial_map(session, match.id), switches).at(data.t))
    if data.swap is not None:
        a, b = data.swap
        if a == b:
            session.rollback()
            raise InputError.at(["body", "swap"], "a swap needs two different players", "same_agent")
        for key in (a, b):
            if key not in now:
                session.rollback()
                raise InputError.at(["body", "swap"], f"{key} enacts no role, so it has none to swap", "no_contract")
        changes = {a: now[b], b: now[a]}
    elif data.agent is not None and data.role is not None:
        changes = {data.agent: data.role}
    else:  # the model's validator asks for one or the other
        raise InputError.at(["body"], "give agent and role for a switch, or swap with two agents")
    refusals = rules.check_switch(society, now, changes, data.decided_by)
    if refusals:
        session.rollback()
        raise _refuse(refusals)
    actor = data.actor
    if data.decided_by == "coach":
        coach = next((a for a, r in now.items() if r == "coach"), None)
        actor = actor or coach
        if actor is None or actor != coach:
            session.rollback()
            raise InputError.at(
                ["body", "actor"],
                f"a switch the coach decides is the coach's act; the coach is {coach or 'nobody yet'}",
                "not_coach",
            )
    else:
        actor = actor or next(iter(changes))
        if actor is None or actor not in changes:
            session.rollback()
            raise InputError.at(
                ["body", "actor"], "dynamic role switching is the switching player's own act", "not_switching"
            )
    if data.swap is not None:
        a, b = data.swap
        event = EventCreate(
            t=data.t,
            actor=actor,
            act="swap-roles",
            source="contracts",
            args={"agents": [a, b], "roles": [now[a], now[b]], "decided_by": data.decided_by},
        )
    else:
        (agent,) = changes
        event = EventCreate(
            t=data.t,
            actor=actor,
            act="switch-role",
            source="contracts",
            args={"agent": agent, "from": now[agent], "to": changes[agent], "decided_by": data.decided_by},
        )
    stored = store.append_events(session, match.id, [event], own_endpoint=True)
    session.commit()
    return stored[0]


def add_interaction_contract(
    session: Session, society: Society, match: Match, data: InteractionContractCreate
) -> InteractionContract:
    now = contracts_at(session, match.id, data.t)
    parties = [(p.agent, p.role) for p in data.parties]
    refusals = rules.check_interaction_contract(society, now, data.scene, parties, data.clauses)
    if refusals:
        raise _refuse(refusals)
    contract = InteractionContract(
        match_id=match.id,
        scene=data.scene,
        parties=[{"agent": a, "role": r} for a, r in parties],
        clauses=list(data.clauses),
        protocol=data.protocol or rules.default_protocol(society, data.scene),
        t=data.t,
    )
    session.add(contract)
    session.commit()
    session.refresh(contract)
    return contract


def interaction_contracts(session: Session, match_id: int) -> Sequence[InteractionContract]:
    return session.exec(
        select(InteractionContract)
        .where(InteractionContract.match_id == match_id)
        .order_by(col(InteractionContract.id))
    ).all()
