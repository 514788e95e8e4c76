"""The match set-up page: agents by roles, formations, completeness, and the history of role switches."""

from fastapi import APIRouter, Request
from fastapi.responses import RedirectResponse
from pydantic import ValidationError

from webapp import agents as keys
from webapp import store
from webapp.acts.clock import match_now
from webapp.auth import accounts
from webapp.contracts import roster, rules
from webapp.contracts import store as contracts
from webapp.contracts.timeline import RoleTimeline
from webapp.errors import InputError
from webapp.models import (
    MATCH_TRANSITIONS,
    InteractionContractCreate,
    InteractionParty,
    MatchStatus,
)
from webapp.society.spec import load_society
from webapp.web.deps import HtmxDep, MatchId, SessionDep, render, render_part
from webapp.web.forms import FormDep
from webapp.web.security import AdminDep

router = APIRouter()


def setup_context(
    session,
    match,
    error_agent: str | None = None,
    error: str | None = None,
    formation_error: str | None = None,
    is_admin: bool = True,
    errors: dict[str, str] | None = None,
):
    society = load_society(match.rule_set)
    agents = contracts.agents_of(session, match.id)
    initial = contracts.initial_contracts(session, match.id)
    now = match_now(session, match)
    roles = contracts.timeline(session, match.id)
    model = rules.social_model(society, agents, dict(roles.at(now)), now)
    im = rules.interaction_model(society, [c.scene for c in contracts.interaction_contracts(session, match.id)])
    switches = roles.switches
    own = keys.in_order(a for a in agents if not keys.is_opponent(a))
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
        "timeline": role_drawing(society, roles, own, now),
        "editable": contracts.contracts_editable(match) and is_admin,
        "is_admin": is_admin,
        "error_agent": error_agent,
        "error": error,
        "formation_error": formation_error,
        "errors": errors or {},
        "next_statuses": MATCH_TRANSITIONS[match.status],
        "users": accounts.user_names(session) if is_admin else [],
        "links": accounts.links_of(session, match.id),
        "scripted": [s.id for s in society.scenes.values() if s.has_script],
        "contracts_im": contracts.interaction_contracts(session, match.id),
        "default_agents": roster.default_agents(society, agents),
    }


def role_drawing(society, roles: RoleTimeline, agents, now: float) -> dict:
    """Each switchable player's roles over match time, as segments [t0, t1) for drawing."""
    end = max([now] + [e.t for e in roles.switches]) or 1.0
    switchable = society.role_evolution.switchable
    players = [a for a in agents if roles.initial.get(a) in switchable]
    return {"end": end, "players": players, "segments": roles.segments(players, end)}


@router.get("/matches/{match_id}/setup")
def setup_page(request: Request, match_id: MatchId, session: SessionDep, htmx: HtmxDep):
    match = store.get_match(session, match_id)
    context = setup_context(session, match, is_admin=request.state.principal.is_admin)
    return render_part(request, htmx, "setup/panel.html", "setup/get.html", **context)


@router.post("/matches/{match_id}/setup/contract")
def set_role(request: Request, match_id: MatchId, session: SessionDep, htmx: HtmxDep, _admin: AdminDep, form: FormDep):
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
        return render(
            request, "setup/panel.html", status, **setup_context(session, match, agent if error else None, error)
        )
    if error:
        return render(request, "setup/get.html", status, **setup_context(session, match, agent, error))
    return RedirectResponse(f"/matches/{match_id}/setup", status_code=303)


@router.post("/matches/{match_id}/setup/formation")
def set_formation(
    request: Request, match_id: MatchId, session: SessionDep, htmx: HtmxDep, _admin: AdminDep, form: FormDep
):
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


SETUP_ACTIONS = ("status", "agents", "link", "interaction")


@router.post("/matches/{match_id}/setup/{action}")
def setup_action(
    request: Request,
    match_id: MatchId,
    action: str,
    session: SessionDep,
    htmx: HtmxDep,
    _admin: AdminDep,
    form: FormDep,
):
    """Set-up from the page: start, pause and finish; add the default agents; link an account; an interaction
    contract."""
    if action not in SETUP_ACTIONS:
        raise InputError.at(["path", "action"], f"'{action}' is no set-up action ({', '.join(SETUP_ACTIONS)})")
    match = store.get_match(session, match_id)
    society = load_society(match.rule_set)
    errors: dict[str, str] = {}
    try:
        if action == "status":
            try:
                status = MatchStatus(form.get("status", ""))
            except ValueError:
                raise InputError.at(["form", "status"], f"'{form.get('status', '')}' is no status of a match") from None
            store.change_status(session, match, status, loc=("form", "status"))
        elif action == "agents":
            missing = roster.default_agents(society, contracts.agents_of(session, match.id))
            if not missing:
                raise InputError.at(["form", "agents"], "every default agent is there already")
            store.add_agents(session, match, missing, ("form", "agents"))
            session.commit()
        elif action == "link":
            agent = form.get("agent", "")
            if agent not in contracts.agents_of(session, match.id):
                raise InputError.at(["form", "agent"], f"choose an agent of this match, not '{agent}'")
            accounts.link_agent(session, form.get("user", ""), match.id, agent)
        else:
            parties = []
            for part in filter(None, (p.strip() for p in form.get("parties", "").split(","))):
                agent, _, role = part.partition("=")
                if not role:
                    raise InputError.at(["form", "parties"], f"write each party as agent=role (b6=coach), not '{part}'")
                parties.append(InteractionParty(agent=agent.strip(), role=role.strip()))
            if not parties:
                raise InputError.at(["form", "parties"], "name the parties as agent=role, separated by commas")
            contracts.add_interaction_contract(
                session,
                society,
                match,
                InteractionContractCreate(scene=form.get("scene", ""), parties=parties, t=match_now(session, match)),
            )
    except InputError as exc:
        session.rollback()
        errors[action] = "; ".join(_said(p.get("loc", []), p["msg"]) for p in exc.problems)
        status_code = exc.status_code
    except ValidationError as exc:
        errors[action] = "; ".join(_said(e["loc"], e["msg"]) for e in exc.errors())
        status_code = 422
    else:
        status_code = 200
    session.refresh(match)
    context = setup_context(session, match, is_admin=True, errors=errors)
    if htmx:
        return render(request, "setup/panel.html", status_code, **context)
    if errors:
        return render(request, "setup/get.html", status_code, **context)
    return RedirectResponse(f"/matches/{match_id}/setup", status_code=303)


def _said(loc, msg: str) -> str:
    """A refusal in words, naming the field it is about (parties, scene, agent, ...)."""
    fields = [str(x) for x in loc if not isinstance(x, int) and x not in ("body", "form")]
    return f"{fields[-1]}: {msg}" if fields else msg
