"""The console's act: a referee's or an operator's form, read against the act's arguments in the spec, checked
by the policy and stored as one event."""

from __future__ import annotations

import math
from collections.abc import Mapping

from pydantic import ValidationError
from sqlmodel import Session

from webapp import agents as agent_keys
from webapp import store
from webapp.acts import policy
from webapp.auth.accounts import Principal
from webapp.errors import Forbidden, InputError
from webapp.models import EventCreate, Match
from webapp.society.spec import Society, load_society
from webapp.society.vocabulary import allowed_values


def acting_agent(principal: Principal, match: Match, chosen: str) -> str:
    """Who the console records for: an admin chooses any agent; anyone else acts as the agent they are linked to,
    and only as that one, whatever they ask for."""
    return chosen if principal.is_admin else (principal.agent_in(match.id) or "")


def choices(society: Society, kinds: Mapping[str, str], roles: Mapping[str, str]) -> dict[str, list[tuple[str, str]]]:
    """What each of an act's arguments may be, as (value, label) pairs: the match's robots, its agents, and the
    values of the rule set's act types. A message goes to an agent (by key and role) or to everyone of a group
    (the `receiver` type's values), so an agent is a receiver only while it enacts a role."""
    order = agent_keys.in_order(kinds)
    label = {k: f"{k} ({roles[k]})" if k in roles else k for k in order}
    out: dict[str, list[tuple[str, str]]] = {
        "robot": [(k, label[k]) for k in order if kinds[k] == "robot"],
        "agent": [(k, label[k]) for k in order],
    }
    for type_name in society.act_types:
        out[type_name] = [(v, v) for v in allowed_values(society, type_name) or []]
    out["receiver"] = [(k, label[k]) for k in order if k in roles] + out.get("receiver", [])
    return out


def event_from_form(match: Match, agent: str, form: Mapping[str, str]) -> EventCreate:
    """The event a console form describes: act, match time and the act's arguments (a checkbox is a bool)."""
    act = form.get("act", "")
    spec = load_society(match.rule_set).acts.get(act)
    args: dict[str, object] = {}
    for arg in spec.args if spec else ():
        raw = form.get(f"arg_{arg.name}", "").strip()
        if raw != "":
            args[arg.name] = (raw == "true") if arg.type == "bool" else raw
    try:
        t = float(form.get("t", ""))
    except ValueError:
        raise InputError.at(["form", "t"], "the match time must be a number of seconds, 0 or more") from None
    if not math.isfinite(t) or t < 0:
        raise InputError.at(["form", "t"], "the match time must be a number of seconds, 0 or more")
    try:
        return EventCreate(t=t, actor=agent, act=act, args=args, source="console")
    except ValidationError as exc:
        raise InputError(
            [{"loc": ["form", *e["loc"]], "msg": e["msg"], "type": e["type"]} for e in exc.errors()]
        ) from None


def record(session: Session, principal: Principal, match: Match, agent: str, form: Mapping[str, str]) -> dict:
    """Store the form's act for `agent`, or refuse it (InputError, Forbidden) and store nothing."""
    if not agent:
        raise Forbidden(f"{principal.name} acts as no agent of this match: an admin links accounts to agents")
    event = event_from_form(match, agent, form)
    policy.authorize_acts(session, principal, match.id, [(event.actor, event.act, event.t)], loc=("form",))
    stored = store.append_events(session, match.id, [event], loc=("form",))
    session.commit()
    return stored[0]
