"""The match's society view and console: scenes, obligations and violations live; the acts each role may take."""

import hashlib
import secrets
from typing import Literal

from fastapi import APIRouter, Query, Request
from fastapi.responses import RedirectResponse

from webapp import agents as agent_keys
from webapp import store
from webapp.acts import console
from webapp.acts.clock import match_now
from webapp.contracts import store as contracts
from webapp.errors import Forbidden, InputError
from webapp.gamecontroller.bridge import feeds
from webapp.gamecontroller.mapping import coverage_rows
from webapp.ingest import spl_status
from webapp.models import DB_INT_MAX
from webapp.monitor import legal
from webapp.monitor.live import monitors
from webapp.monitor.rules import compiled_for
from webapp.society.spec import load_society
from webapp.web.deps import AtDep, HtmxDep, MatchId, SessionDep, refusal, render, render_part
from webapp.web.forms import FormDep
from webapp.web.security import PrincipalDep

router = APIRouter()
PAGE_LIMIT = 4  # the newest of each list on the page (a phone's screen or two); the counts are whole, the API has all
FILTERED_LIMIT = 50  # with a filter chosen, the newest of what it keeps: the filter is applied to these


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
    now = match_now(session, match, monitor)
    at = now if t is None else t
    state = monitor.state(at, limit=FILTERED_LIMIT if agent or status else PAGE_LIMIT)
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
        "score_untold": spl_status.score_untold(session, match.id, state.score),
        # a finished match seen at its end: what is still open stopped with the match, nothing runs any more
        "ended": match.status.value == "finished" and at >= now,
    }


@router.get("/matches/{match_id}/monitor")
def monitor_page(
    request: Request,
    match_id: MatchId,
    session: SessionDep,
    htmx: HtmxDep,
    t: AtDep,
    agent: str | None = Query(None, max_length=3),
    state: Literal["", "active", "violated", "fulfilled"] | None = None,
):
    match = store.get_match(session, match_id)
    context = _context(session, match, t, agent or None, state or None)
    return render_part(request, htmx, "monitor/panel.html", "monitor/get.html", **context)


# Acts a press must confirm before they are recorded: they cannot be taken back by playing on
CONFIRM = {"forfeit": "Record a forfeit? The team gives up the match."}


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
    robot: str | None = Query(None, max_length=3, description="the robot chosen for a penalty decision"),
    take_back: int | None = Query(None, ge=1, le=DB_INT_MAX, description="an event to take back, with a reason"),
):
    match = store.get_match(session, match_id)
    attached = feeds(request.app.state, match.id)
    context = console_context(
        session, match, console.acting_agent(principal, match, agent or ""), error, gamecontroller=attached, robot=robot
    )
    context["choose_agent"] = principal.is_admin
    if take_back is not None:
        found = store.corrected_events(session, match.id, [take_back]).get(take_back)
        if found is None:
            raise InputError.at(["query", "take_back"], f"match {match.id} has no event #{take_back}")
        context["take_back"] = {"seq": take_back, "actor": found[0], "act": found[1], "t": found[2]}
    if part == "owed":
        return render(request, "console/owed.html", **context)
    return render_part(request, htmx, "console/panel.html", "console/get.html", **context)


def console_context(
    session,
    match,
    agent: str | None,
    error: str | None = None,
    form: dict | None = None,
    receipt: str | None = None,
    gamecontroller: bool = False,
    robot: str | None = None,
):
    monitor = monitors.get(session, match)
    now = match_now(session, match, monitor)
    roles = contracts.contracts_at(session, match.id, now)
    agents = agent_keys.in_order(roles)
    agent = agent if agent in roles else None
    state = monitor.state(now)
    owed = state.owed_by(agent) if agent else []
    missed = state.missed_by(agent) if agent else []
    options = legal.legal_acts(match.rule_set, roles.get(agent), owed) if agent else None
    kinds = contracts.agents_of(session, match.id)
    choices = console.choices(load_society(match.rule_set), kinds, roles)
    robot = robot if robot and kinds.get(robot) == "robot" else None
    presses = console.presses_now(match, roles.get(agent) if agent else None, kinds, state, gamecontroller, robot)
    return {
        "presses": presses,
        "undo": console.undoable(session, match, agent, now),
        "press_token": secrets.token_urlsafe(12),  # this render's; with a press's key, its idempotency key
        "robot": robot,
        "gamecontroller": gamecontroller,
        "robots": [k for k in agent_keys.in_order(kinds) if kinds[k] == "robot"],
        "match": match,
        "agents": agents,
        "roles": roles,
        "agent": agent,
        "options": options,
        "now": now,
        "choices": choices,
        "error": error,
        "form": form or {},
        "missed": missed,
        "receipt": receipt,
        "finished": match.status.value == "finished",
        "late_max": load_society(match.rule_set).parameters["lateEntryMax"].seconds,
        "confirm": CONFIRM,
    }


@router.post("/matches/{match_id}/console")
def console_act(
    request: Request, match_id: MatchId, session: SessionDep, htmx: HtmxDep, principal: PrincipalDep, form: FormDep
):
    match = store.get_match(session, match_id)
    agent = console.acting_agent(principal, match, form.get("agent", ""))
    error, status, receipt = None, 200, None
    token = form.get("token") or None  # a press's: a second press of the same one records nothing more
    try:

        def produce():
            # the server's now: a page loaded earlier never moves the match's clock
            stored = console.record(session, principal, match, agent, form, match_now(session, match))
            return 201, stored

        digest = hashlib.sha256(
            repr(sorted((k, v) for k, v in form.items() if k not in ("csrf_token", "token"))).encode()
        ).hexdigest()
        _, stored = store.idempotent(session, match.id, f"console:{principal.identity}", token, digest, produce)
        receipt = console.receipt(stored)
    except (InputError, Forbidden) as exc:
        error, status = refusal(exc, with_field=True)
    context = console_context(
        session,
        match,
        agent,
        error,
        form if error else None,
        receipt,
        gamecontroller=feeds(request.app.state, match.id),
    )
    context["choose_agent"] = principal.is_admin
    if htmx:
        return render(request, "console/panel.html", status, **context)
    if error:
        return render(request, "console/get.html", status, **context)
    return RedirectResponse(f"/matches/{match_id}/console?agent={agent}", status_code=303)
