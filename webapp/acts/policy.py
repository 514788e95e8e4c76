"""Who may record what: the one answer to "may this principal record this act at t" (thesis 3.2.1, Appendix B).

Rights gate, norms judge: an act is refused (403) only when the actor's role at t lacks the right to it, or the
principal does not act as that agent; an authorised act that breaks a norm is stored, and the monitor shows the
violation. A principal is an account signed in (it acts as the agent an admin linked to it), a machine's token
(it acts as its one agent), or the field network (the UDP listeners act as the agent that enacts the role the
GameController or a coach speaks for). Admins may record for any agent.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache

from sqlmodel import Session

from webapp import store
from webapp.auth.accounts import Principal
from webapp.contracts import store as contracts
from webapp.contracts.timeline import RoleTimeline
from webapp.errors import Forbidden, InputError, Loc
from webapp.models import Match, RoleSwitchCreate, TeamSide
from webapp.monitor.legal import acts_of_roles
from webapp.society.sections import Corrections
from webapp.society.spec import load_society

Act = tuple[str, str, float]  # (actor, act, t)
Corrected = tuple[str, str, float, str]  # a corrected event's (actor, act, t, source)


TAKE_BACK = "withdraw"  # the act of a correction that takes an act back, recorded only as a correction


def field_network(match_id: int, agent: str) -> Principal:
    """The UDP listeners' principal: it acts as one agent of one match, as a machine's token does."""
    return Principal(via="field", links={match_id: agent})


def check_acts(
    principal: Principal,
    match_id: int,
    rule_set: str,
    acts: Sequence[Act],
    roles: RoleTimeline,
    loc: Loc,
    restated: frozenset[int] = frozenset(),
) -> None:
    """Each (actor, act, t) must be the principal's own agent, whose role at t has the right to the act (but for
    the acts at the indexes `restated`: corrections that restate the act they correct, by right of correction).
    Pure: the caller reads the role timeline once, however many acts there are."""
    if principal.is_admin:
        return
    own = principal.agent_in(match_id)
    if own is None:
        raise Forbidden(f"{principal.name} acts as no agent of match {match_id}")
    capable = acts_of_roles(rule_set)
    rights = _rights(rule_set)
    allowed: set[tuple[str, int]] = set()  # (act, contracts in force) found right: a batch repeats its acts
    for i, (actor, act, t) in enumerate(acts):
        if actor != own:
            raise Forbidden(f"{principal.name} acts as {own}, not as {actor}", [*loc, i, "actor"])
        in_force = roles.at(t)
        if (act, id(in_force)) in allowed or i in restated:
            continue
        role = in_force.get(actor)
        if role is None:
            raise Forbidden(
                f"{actor} enacts no role at t={t}: without a social contract it has no rights", [*loc, i, "actor"]
            )
        if act not in rights.get(role, ()):
            spec = load_society(rule_set).acts.get(act)
            right = spec.right if spec and spec.right else act
            holders = [r for r, acts_ in capable.items() if act in acts_]
            raise Forbidden(
                f"{actor} enacts {role}, which lacks the right {right}"
                + (f" (the society gives it to {', '.join(holders)})" if holders else ""),
                [*loc, i, "act"],
            )
        allowed.add((act, id(in_force)))  # the timeline keeps each state alive while it is read


@lru_cache
def _rights(rule_set: str) -> dict[str, frozenset[str]]:
    """acts_of_roles as sets, for the per-act check."""
    return {role: frozenset(acts) for role, acts in acts_of_roles(rule_set).items()}


def check_corrections(
    principal: Principal,
    rules: Corrections,
    acts: Sequence[Act],
    corrects: Sequence[int | None],
    corrected: dict[int, Corrected],
    roles: RoleTimeline,
    loc: Loc,
) -> frozenset[int]:
    """Each correction (an act naming the seq of an earlier one) must be the rule set's right: the act's own
    author within the undo window, a role over the corrected actor's role (the head referee over the referees'),
    a role that keeps the GameController's record over what the GameController recorded; admins correct
    anything. Answers the indexes of corrections that restate the act they correct (the corrector needs no
    right to that act: correcting it is the right). Pure."""
    restated: set[int] = set()
    for i, ((actor, act, t), seq) in enumerate(zip(acts, corrects, strict=True)):
        if seq is None or principal.is_admin:
            continue
        old = corrected.get(seq)
        if old is None:
            continue  # the store refuses a correction of no event, with its own message
        old_actor, old_act, old_t, old_source = old
        role = roles.role_of(actor, t)
        if actor == old_actor and t - old_t <= rules.undo_window:
            why = "its own act"
        elif role is not None and roles.role_of(old_actor, old_t) in rules.by_role.get(role, ()):
            why = "the act of a role it corrects"
        elif role is not None and _of_the_gamecontroller(old_source) and role in rules.gamecontroller:
            why = "the GameController's act"
        else:
            own = "its own act only within" if actor == old_actor else "another's act only by right, or within"
            raise Forbidden(
                f"{actor} ({role or 'no role'}) may not correct event {seq} ({old_act} by {old_actor} at t={old_t}):"
                f" an author corrects {own} {rules.undo_window:g} s; "
                + "; ".join(f"{r} corrects the acts of {', '.join(of)}" for r, of in rules.by_role.items())
                + (f"; {', '.join(rules.gamecontroller)} the GameController's" if rules.gamecontroller else ""),
                [*loc, i, "corrects_seq"],
            )
        if act == TAKE_BACK or (act == old_act and why != "its own act"):
            restated.add(i)  # the take-back, or the act restated: correcting it is the right
    return frozenset(restated)


def authorize_acts(
    session: Session,
    principal: Principal,
    match_id: int,
    acts: Sequence[Act],
    loc: Loc = ("body", "events"),
    corrects: Sequence[int | None] = (),
) -> None:
    """check_acts and check_corrections with the match's rule set, its role timeline and the corrected events
    read from the store (once, and not at all for an admin); an unknown match is a 404. `corrects`, when given,
    holds each act's corrects_seq."""
    if principal.is_admin:
        return
    rule_set = store.rule_set_of(session, match_id)
    roles = contracts.timeline(session, match_id)
    restated: frozenset[int] = frozenset()
    if any(seq is not None for seq in corrects):
        corrected = store.corrected_events(session, match_id, [s for s in corrects if s is not None])
        rules = load_society(rule_set).corrections
        restated = check_corrections(principal, rules, acts, corrects, corrected, roles, loc)
    check_acts(principal, match_id, rule_set, acts, roles, loc, restated)


def authorize_poses(principal: Principal, match_id: int, agents: Sequence[str], loc: Loc = ("body", "poses")) -> None:
    """A robot's token stores its own poses; an admin any."""
    if principal.is_admin:
        return
    own = principal.agent_in(match_id)
    for i, agent in enumerate(agents):
        if agent != own:
            raise Forbidden(
                f"{principal.name} reports the poses of {own or 'no agent'}, not of {agent}", [*loc, i, "agent"]
            )


def authorize_role_switch(
    session: Session, principal: Principal, match_id: int, data: RoleSwitchCreate
) -> RoleSwitchCreate:
    """A switch is the switching player's own act, or the coach's when the coach decided (thesis 3.2.3); the
    answer names the principal's agent as the actor."""
    if principal.is_admin:
        return data
    own = principal.agent_in(match_id)
    if data.actor:
        allowed = {data.actor}
    elif data.decided_by == "coach":
        allowed = {"coach"}
    else:
        allowed = set(data.swap or ([data.agent] if data.agent else []))
    role = contracts.timeline(session, match_id).role_of(own, data.t) if own else None
    if own is None or not (own in allowed or role in allowed):
        raise Forbidden(
            f"a role switch decided by {data.decided_by} is recorded by "
            f"{'the coach' if data.decided_by == 'coach' else 'the switching player'}, not by {principal.name}"
        )
    return data.model_copy(update={"actor": own})


def may_act_as(session: Session, principal: Principal, match: Match, role: str, t: float) -> tuple[bool, str | None]:
    """Whether the principal may take the acts of a role at t (admins may), and who enacts it."""
    agent = contracts.timeline(session, match.id).holder(role, t)
    return principal.is_admin or (agent is not None and principal.agent_in(match.id) == agent), agent


def coach_sender(session: Session, principal: Principal, match: Match, team: TeamSide, t: float) -> str:
    """Who sends a coach message: our coach for our team (Table B.1: message-via-GC-op); an admin for either."""
    if principal.is_admin:
        return principal.name
    coach = contracts.timeline(session, match.id).holder("coach", t)
    if team is not TeamSide.home or principal.agent_in(match.id) != coach:
        raise Forbidden(
            f"only our coach ({coach or 'nobody yet'}) sends our team's messages; {principal.name} acts as "
            f"{principal.agent_in(match.id) or 'no agent'} (Table B.1: message-via-GC-op)"
        )
    return principal.name


def gc_operator(session: Session, principal: Principal, match: Match, t: float) -> str:
    """The GC-op at t, who alone forwards or drops coach messages (Table B.8); 409 when nobody enacts it."""
    operator = contracts.timeline(session, match.id).holder("GC-op", t)
    if operator is None:
        raise InputError.at(
            ["path", "match_id"],
            "the match has no GameController operator: give an agent the GC-op role",
            "no_operator",
            status_code=409,
        )
    if not principal.is_admin and principal.agent_in(match.id) != operator:
        raise Forbidden(
            f"only the GC-op ({operator}) forwards or drops coach messages (Table B.8: check-coach-message)"
        )
    return operator


def _of_the_gamecontroller(source: str) -> bool:
    """An event the GameController recorded: from its link, or from its log (`gc3-log user` and the like)."""
    return source == "gamecontroller" or source.startswith("gc3-log")
