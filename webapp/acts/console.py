"""The console's act: a referee's or an operator's form, read against the act's arguments in the spec, checked
by the policy and stored as one event."""

from __future__ import annotations

import math
from collections.abc import Mapping

from pydantic import ValidationError
from sqlmodel import Session

from webapp import store
from webapp.acts import policy
from webapp.auth.accounts import Principal
from webapp.errors import Forbidden, InputError
from webapp.models import EventCreate, Match
from webapp.society.spec import load_society


def acting_agent(principal: Principal, match: Match, chosen: str) -> str:
    """Who the console records for: an admin chooses any agent; anyone else acts as their own."""
    return chosen if principal.is_admin else (principal.agent_in(match.id) or "")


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
