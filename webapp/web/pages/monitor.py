"""The match's society view and console: scenes, obligations and violations live; the acts each role may take."""

import math
from datetime import UTC, datetime
from typing import Literal

from fastapi import APIRouter, Query, Request
from fastapi.responses import RedirectResponse
from pydantic import ValidationError

from webapp import store
from webapp.contracts import store as contracts
from webapp.errors import InputError
from webapp.gamecontroller.mapping import coverage_rows
from webapp.models import EventCreate, MatchStatus
from webapp.monitor import legal
from webapp.monitor.live import monitors
from webapp.monitor.rules import compiled_for
from webapp.society.spec import load_society
from webapp.society.vocabulary import allowed_values
from webapp.web.deps import HtmxDep, MatchId, SessionDep, render
from webapp.web.forms import form_dict
from webapp.web.security import Forbidden, PrincipalDep, check_acts

router = APIRouter()
PAGE_LIMIT = 50  # the newest of each list on the page; the counts are whole, the state API gives more


def live_time(session, match, monitor) -> float:
    """Match time now: the newest event's time, plus the wall time since it when the clock runs in a live match."""
    t = monitor.now
    if match.status is MatchStatus.live and monitor.clock_runs(t):
        newest = store.list_events(session, match.id, limit=1, newest_first=True)
        if newest:
            recorded = newest[0].recorded_at
            recorded = recorded if recorded.tzinfo else recorded.replace(tzinfo=UTC)
            t += max(0.0, (datetime.now(UTC) - recorded).total_seconds())
    return round(t, 1)


@router.get("/matches/{match_id}/monitor/coverage")
def coverage_page(request: Request, match_id: MatchId, session: SessionDep):
    """What the monitor checks of the rule set, and how the GameController's packets become its acts."""
    match = store.get_match(session, match_id)
    compiled = compiled_for(match.rule_set)
    return render(
        request,
        "monitor/coverage.html",
        match=match,
        items=compiled.coverage,
        permissions=compiled.permissions,
        gamecontroller=coverage_rows(match.rule_set),
    )


def _context(session, match, t: float | None, agent: str | None = None, status: str | None = None):
    monitor = monitors.get(session, match)
    now = live_time(session, match, monitor)
    at = now if t is None else t
    state = monitor.state(at, limit=PAGE_LIMIT)
    owed: dict[str, list] = {}
    for ob in state.obligations.active:
        for h in ob.holders:
            owed.setdefault(h, []).append(ob)
    board = state.obligations
    if agent:
        board = type(board)(
            **{k: [o for o in getattr(board, k) if agent in o.holders] for k in ("active", "violated", "fulfilled")}
        )
    return {
        "match": match,
        "state": state,
        "t": at,
        "now": now,
        "live": t is None,
        "owed": owed,
        "shown": board,
        "filters": {"agent": agent, "state": status},
        "society": load_society(match.rule_set),
    }


@router.get("/matches/{match_id}/monitor")
def monitor_page(
    request: Request,
    match_id: MatchId,
    session: SessionDep,
    htmx: HtmxDep,
    t: float | None = Query(None, ge=0),
    agent: str | None = Query(None, max_length=3),
    state: Literal["", "active", "violated", "fulfilled"] | None = None,
):
    if t is not None and not math.isfinite(t):
        raise InputError.at(["query", "t"], "must be a finite number")
    match = store.get_match(session, match_id)
    context = _context(session, match, t, agent or None, state or None)
    return render(request, "monitor/panel.html" if htmx else "monitor/get.html", **context)


@router.get("/matches/{match_id}/console")
def console_page(
    request: Request,
    match_id: MatchId,
    session: SessionDep,
    htmx: HtmxDep,
    principal: PrincipalDep,
    agent: str | None = Query(None, max_length=3),
    error: str | None = None,
    part: Literal["owed"] | None = Query(None, description="owed: only what the agent owes now, for live updates"),
):
    match = store.get_match(session, match_id)
    if not principal.is_admin:
        agent = principal.agent_in(match_id)  # a person acts as the agent they are linked to, and only as that one
    context = console_context(session, match, agent, error)
    context["choose_agent"] = principal.is_admin
    if part == "owed":
        return render(request, "console/owed.html", **context)
    return render(request, "console/panel.html" if htmx else "console/get.html", **context)


def console_context(session, match, agent: str | None, error: str | None = None, form: dict | None = None):
    monitor = monitors.get(session, match)
    now = live_time(session, match, monitor)
    roles = contracts.contracts_at(session, match.id, now)
    agents = sorted(roles, key=lambda k: (k[0], int(k[1:])))
    agent = agent if agent in roles else None
    state = monitor.state(now)
    owed = state.owed_by(agent) if agent else []
    missed = [o for o in state.violations if agent in o.holders][-5:] if agent else []
    options = legal.legal_acts(match.rule_set, roles.get(agent), owed) if agent else None
    society = load_society(match.rule_set)
    kinds = contracts.agents_of(session, match.id)
    order = sorted(kinds, key=lambda k: (k[0], int(k[1:]) if k[1:].isdigit() else 0))
    label = {k: f"{k} ({roles[k]})" if k in roles else k for k in order}
    choices: dict[str, list[tuple[str, str]]] = {
        "robot": [(k, label[k]) for k in order if kinds[k] == "robot"],
        "agent": [(k, label[k]) for k in order],
    }
    for type_name in society.act_types:
        choices[type_name] = [(v, v) for v in allowed_values(society, type_name) or []]
    # a message goes to an agent (the assistant, by key and role) or to everyone of a group
    choices["receiver"] = [(k, label[k]) for k in order if k in roles] + choices.get("receiver", [])
    return {
        "match": match,
        "agents": agents,
        "roles": roles,
        "agent": agent,
        "options": options,
        "now": now,
        "choices": choices,
        "error": error,
        "form": form or {},
        "missed": list(reversed(missed)),
    }


@router.post("/matches/{match_id}/console")
async def console_act(request: Request, match_id: MatchId, session: SessionDep, htmx: HtmxDep, principal: PrincipalDep):
    form = await form_dict(request)
    match = store.get_match(session, match_id)
    agent, act = form.get("agent", ""), form.get("act", "")
    if not principal.is_admin:
        agent = principal.agent_in(match_id) or ""
    society = load_society(match.rule_set)
    spec = society.acts.get(act)
    args = {}
    if spec:
        for arg in spec.args:
            raw = form.get(f"arg_{arg.name}", "").strip()
            if raw == "":
                continue
            args[arg.name] = (raw == "true") if arg.type == "bool" else raw
    error, status = None, 200
    try:
        if not agent:
            raise Forbidden(f"{principal.name} acts as no agent of this match: an admin links accounts to agents")
        try:
            t = float(form.get("t", ""))
        except ValueError:
            raise InputError.at(["form", "t"], "the match time must be a number of seconds, 0 or more") from None
        if not math.isfinite(t) or t < 0:
            raise InputError.at(["form", "t"], "the match time must be a number of seconds, 0 or more")
        try:
            event = EventCreate(t=t, actor=agent, act=act, args=args, source="console")
        except ValidationError as exc:
            raise InputError(
                [{"loc": ["form", *e["loc"]], "msg": e["msg"], "type": e["type"]} for e in exc.errors()]
            ) from None
        check_acts(session, principal, match, [(agent, act, t)], loc=("form",))
        store.append_events(session, match.id, [event], loc=("form",))
        session.commit()
    except InputError as exc:
        error, status = "; ".join(f"{p['loc'][-1]}: {p['msg']}" for p in exc.problems), exc.status_code
    except Forbidden as exc:
        error, status = exc.reason, 403
    context = console_context(session, match, agent, error, form if error else None)
    context["choose_agent"] = principal.is_admin
    if htmx:
        return render(request, "console/panel.html", status, **context)
    if error:
        return render(request, "console/get.html", status, **context)
    return RedirectResponse(f"/matches/{match_id}/console?agent={agent}", status_code=303)
