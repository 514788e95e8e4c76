"""The console's act: a referee's or an operator's form, read against the act's arguments in the spec, checked
by the policy and stored as one event.

The console sends no time: the server stamps an act at the match's now (`acts.clock.match_now`), so a page
loaded earlier cannot move the match's clock. An act entered late is the official's explicit choice ("it happened
at 1:12"): it is stored at that time, marked late with the now it was entered at, and refused when it lies ahead
of now or further back than the rule set's `lateEntryMax`. A finished match takes no act."""

from __future__ import annotations

import math
import re
from collections.abc import Mapping

from pydantic import ValidationError
from sqlmodel import Session

from webapp import agents as agent_keys
from webapp import store
from webapp.acts import policy
from webapp.acts import presses as press_list
from webapp.auth.accounts import Principal
from webapp.errors import Forbidden, InputError
from webapp.models import EventCreate, Match, MatchStatus
from webapp.monitor import legal
from webapp.monitor.rules import compiled_for
from webapp.monitor.wording import act_text, clock_text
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


_CLOCK = re.compile(r"^(\d{1,3}):([0-5]?\d(?:\.\d+)?)$")
LATE = "console, late"  # the source of an act entered late; the now it was entered at follows


def late_time(text: str) -> float:
    """When an act entered late happened: match time as m:ss (1:12, 1:12.5) or in seconds (72)."""
    text = text.strip()
    clock = _CLOCK.match(text)
    try:
        t = int(clock.group(1)) * 60 + float(clock.group(2)) if clock else float(text)
    except ValueError:
        t = math.nan
    if not math.isfinite(t) or t < 0:
        raise InputError.at(
            ["form", "late"], f"when it happened: write the match time as 1:12 or as seconds (72), not {text!r}"
        )
    return t


def event_from_form(match: Match, agent: str, form: Mapping[str, str], now: float) -> EventCreate:
    """The event a console form describes: its act and arguments (a checkbox is a bool), at `now`, or at the time
    an act entered late happened."""
    act = form.get("act", "")
    society = load_society(match.rule_set)
    spec = society.acts.get(act)
    args: dict[str, object] = {}
    for arg in spec.args if spec else ():
        raw = form.get(f"arg_{arg.name}", "").strip()
        if raw != "":
            args[arg.name] = (raw == "true") if arg.type == "bool" else raw
    t, source = now, "console"
    if form.get("late", "").strip():
        t = late_time(form["late"])
        bound = society.parameters["lateEntryMax"].seconds
        if t > now:
            raise InputError.at(
                ["form", "late"],
                f"{clock_text(t)} is ahead of the match's now ({clock_text(now)}): an act is entered when it has "
                "happened, at now or late",
            )
        if now - t > bound:
            raise InputError.at(
                ["form", "late"],
                f"{clock_text(t)} is {now - t:.0f} s before now ({clock_text(now)}): an act may be entered late by "
                f"{bound:g} s at most ($lateEntryMax of {match.rule_set}); a correction from the event log fixes "
                "an older one",
            )
        if t < now:
            source = f"{LATE} at {clock_text(now)}"
    corrects = None
    if form.get("corrects", "").strip():
        if act != policy.TAKE_BACK:
            raise InputError.at(["form", "corrects"], "the console takes an act back with withdraw, and only so")
        try:
            corrects = int(form["corrects"])
        except ValueError:
            raise InputError.at(["form", "corrects"], "the act taken back is named by its number (seq)") from None
        if not str(args.get("reason", "")).strip():
            raise InputError.at(["form", "arg_reason"], "say why the act is taken back")
    try:
        return EventCreate(t=round(t, 3), actor=agent, act=act, args=args, source=source, corrects_seq=corrects)
    except ValidationError as exc:
        raise InputError(
            [{"loc": ["form", *e["loc"]], "msg": e["msg"], "type": e["type"]} for e in exc.errors()]
        ) from None


def record(
    session: Session, principal: Principal, match: Match, agent: str, form: Mapping[str, str], now: float
) -> dict:
    """Store the form's act for `agent` at `now` (or late, as the form says), or refuse it (InputError,
    Forbidden) and store nothing."""
    if not agent:
        raise Forbidden(f"{principal.name} acts as no agent of this match: an admin links accounts to agents")
    if match.status is MatchStatus.finished:
        raise InputError.at(
            ["form", "act"],
            f"match {match.id} is finished: no act is recorded after its end (a correction from the event log "
            "fixes its record)",
            "finished",
            status_code=409,
        )
    event = event_from_form(match, agent, form, now)
    policy.authorize_acts(
        session, principal, match.id, [(event.actor, event.act, event.t)], loc=("form",), corrects=[event.corrects_seq]
    )
    stored = store.append_events(session, match.id, [event], loc=("form",))
    session.commit()
    return stored[0]


def receipt(stored: Mapping) -> str:
    """What the console answers where the act was taken: its number, its time and the act in words."""
    args = stored.get("args") or {}
    at = clock_text(float(stored["t"]))
    if stored.get("corrects_seq") is not None and stored["act"] == policy.TAKE_BACK:
        reason = ", ".join(str(v) for v in args.values())
        return f"Took back #{stored['corrects_seq']} at {at} (#{stored['seq']}): {reason}"
    late = " (entered late)" if str(stored.get("source", "")).startswith(LATE) else ""
    return f"Recorded #{stored['seq']} at {at}{late}: {act_text(stored['act'], stored['actor'], args)}"


def undoable(session: Session, match: Match, agent: str | None, now: float) -> dict | None:
    """The agent's own newest act, if its author may still take it back (the corrections' undo window) and
    nothing took it back yet: what the console's Undo names."""
    if not agent or match.status is MatchStatus.finished:
        return None
    window = load_society(match.rule_set).corrections.undo_window
    recent = store.list_events(session, match.id, limit=200, newest_first=True)
    corrected = {e.corrects_seq for e in recent if e.corrects_seq is not None}
    for e in recent:
        if now - e.t > window:
            break
        if e.actor == agent and e.act != policy.TAKE_BACK and e.seq not in corrected and e.corrects_seq is None:
            return {"seq": e.seq, "text": act_text(e.act, e.actor, e.args), "left": round(window - (now - e.t), 1)}
    return None


def presses_now(
    match: Match,
    role: str | None,
    kinds: Mapping[str, str],
    state,
    gamecontroller: bool,
    robot: str | None = None,
) -> list[press_list.Press]:
    """The presses of an agent enacting `role` at now (`state`: the monitor's state at now, `kinds`: the match's
    agents); none once the match is over."""
    if role is None or match.status is MatchStatus.finished:
        return []
    society = load_society(match.rule_set)
    robots = [k for k in agent_keys.in_order(kinds) if kinds[k] == "robot"]
    teams = {"home": match.home_team, "away": match.away_team}
    acts = legal.acts_of_roles(match.rule_set).get(role or "", [])
    return press_list.presses_for(
        society, compiled_for(match.rule_set).game, role, acts, state, robots, teams, gamecontroller, robot
    )
