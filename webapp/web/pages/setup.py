"""The match set-up page: agents by roles, formations, completeness, and the history of role switches."""

from fastapi import APIRouter, Request
from fastapi.responses import RedirectResponse

from webapp import store
from webapp.contracts import rules
from webapp.contracts import store as contracts
from webapp.errors import InputError
from webapp.models import MatchStatus
from webapp.society.spec import load_society
from webapp.web.deps import HtmxDep, MatchId, SessionDep, render
from webapp.web.forms import form_dict
from webapp.web.security import AdminDep

router = APIRouter()


def setup_context(session, match, error_agent: str | None = None, error: str | None = None, formation_error: str | None = None,
                  is_admin: bool = True):
    society = load_society(match.rule_set)
    agents = contracts.agents_of(session, match.id)
    initial = contracts.initial_contracts(session, match.id)
    now = contracts.current_time(session, match.id)
    model = rules.social_model(society, agents, contracts.contracts_at(session, match.id, now), now)
    im = rules.interaction_model(society, [c.scene for c in contracts.interaction_contracts(session, match.id)])
    switches = contracts.switch_events(session, match.id)
    own = sorted((a for a in agents if not rules.is_opponent(a)), key=rules._key_order)
    roles_for = {kind: [r.id for r in society.roles.values() if r.kind == kind] for kind in ("robot", "human")}
    return {
        "match": match,
        "society": society,
        "agents": agents,
        "own_agents": own,
        "initial": {c.agent: c for c in initial},
        "roles_for": roles_for,
        "model": model,
        "im": im,
        "switches": switches,
        "timeline": timeline(society, {c.agent: c.role for c in initial}, switches, own, now),
        "editable": match.status is MatchStatus.scheduled and is_admin,
        "error_agent": error_agent,
        "error": error,
        "formation_error": formation_error,
    }


def timeline(society, initial: dict, switches, agents, now: float) -> dict:
    """Each player's roles over match time, as segments [t0, t1) for drawing."""
    end = max([now] + [e.t for e in switches]) or 1.0
    players = [a for a in agents if initial.get(a) in society.role_evolution.get("switchable", [])]
    segments = {a: [] for a in players}
    roles = dict(initial)
    start = {a: 0.0 for a in players}
    for e in switches:
        for agent, role in rules.switch_changes(e.act, e.args).items():
            if agent in segments:
                segments[agent].append((start[agent], e.t, roles[agent]))
                roles[agent], start[agent] = role, e.t
    for a in players:
        segments[a].append((start[a], end, roles[a]))
    return {"end": end, "players": players, "segments": segments}


@router.get("/matches/{match_id}/setup")
def setup_page(request: Request, match_id: MatchId, session: SessionDep, htmx: HtmxDep):
    match = store.get_match(session, match_id)
    name = "setup/panel.html" if htmx else "setup/get.html"
    return render(request, name, **setup_context(session, match, is_admin=request.state.principal.is_admin))


@router.post("/matches/{match_id}/setup/contract")
async def set_role(request: Request, match_id: MatchId, session: SessionDep, htmx: HtmxDep, _admin: AdminDep):
    form = await form_dict(request)
    agent, role = form.get("agent", ""), form.get("role", "")
    clauses = [c.strip() for c in form.get("clauses", "").splitlines() if c.strip()]
    match = store.get_match(session, match_id)
    error = None
    try:
        contracts.assign_role(session, load_society(match.rule_set), match, agent, role or None, clauses)
    except InputError as exc:
        error = "; ".join(p["msg"] for p in exc.problems)
        status = exc.status_code
    else:
        status = 200
    if htmx:
        return render(request, "setup/panel.html", status, **setup_context(session, match, agent if error else None, error))
    if error:
        return render(request, "setup/get.html", status, **setup_context(session, match, agent, error))
    return RedirectResponse(f"/matches/{match_id}/setup", status_code=303)


@router.post("/matches/{match_id}/setup/formation")
async def set_formation(request: Request, match_id: MatchId, session: SessionDep, htmx: HtmxDep, _admin: AdminDep):
    form = await form_dict(request)
    match = store.get_match(session, match_id)
    error = None
    try:
        contracts.apply_formation(session, load_society(match.rule_set), match, form.get("formation", ""))
    except InputError as exc:
        error = "; ".join(p["msg"] for p in exc.problems)
    status = 422 if error else 200
    if htmx:
        return render(request, "setup/panel.html", status, **setup_context(session, match, formation_error=error))
    if error:
        return render(request, "setup/get.html", status, **setup_context(session, match, formation_error=error))
    return RedirectResponse(f"/matches/{match_id}/setup", status_code=303)
