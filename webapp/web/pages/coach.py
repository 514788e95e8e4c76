"""The GC operator's queue, the coach's page, and the public display (like the GameStateVisualizer)."""

from datetime import UTC, datetime

from fastapi import APIRouter, Path, Query, Request
from fastapi.responses import RedirectResponse

from webapp import store
from webapp.acts import policy
from webapp.acts.clock import match_now
from webapp.coach import checks as msg_checks
from webapp.coach import store as coach
from webapp.errors import Forbidden, InputError
from webapp.gamecontroller.bridge import link_of, relay_for
from webapp.ingest import spl_status
from webapp.models import DB_INT_MAX, CoachMessageStatus, TeamSide
from webapp.monitor.live import monitors
from webapp.recognition import online
from webapp.society.spec import load_society
from webapp.web.deps import AtDep, HtmxDep, MatchId, SessionDep, refusal, render, render_part
from webapp.web.forms import FormDep
from webapp.web.security import PrincipalDep

router = APIRouter()
public = APIRouter()


NEW_WITHIN = 5.0  # s of match time: a message this recent is marked new in the GC-op's queue


def queue_context(session, match, principal, error: str | None = None, error_id: int | None = None):
    monitor = monitors.get(session, match)
    now = match_now(session, match, monitor)
    may_decide, operator = policy.may_act_as(session, principal, match, "GC-op", now)
    society = load_society(match.rule_set)
    pending = coach.messages(session, match.id, CoachMessageStatus.pending)
    decided = [m for m in coach.messages(session, match.id) if m.status is not CoachMessageStatus.pending][-20:]
    checks = coach.awaiting_check(monitor.state(now))
    return {
        "match": match,
        "pending": pending,
        "decided": list(reversed(decided)),
        "now": now,
        "error": error,
        "error_id": error_id,
        "waiting": checks,
        "society": society,
        "may_decide": may_decide,
        "operator": operator,
        # a message waiting longer than the interval between messages is stale: the next may already be there
        "stale_after": society.parameters["msgMinInterval"].seconds,
        "new_within": NEW_WITHIN,
    }


@router.get("/matches/{match_id}/coach-queue")
def queue_page(request: Request, match_id: MatchId, session: SessionDep, htmx: HtmxDep):
    match = store.get_match(session, match_id)
    return render_part(
        request,
        htmx,
        "coach/queue_panel.html",
        "coach/queue.html",
        **queue_context(session, match, request.state.principal),
        link=link_of(request.app.state),
    )


@router.post("/matches/{match_id}/coach-queue/{message_id}")
def decide(
    request: Request,
    match_id: MatchId,
    session: SessionDep,
    htmx: HtmxDep,
    principal: PrincipalDep,
    form: FormDep,
    message_id: int = Path(ge=1, le=DB_INT_MAX),
):
    match = store.get_match(session, match_id)
    error, status = None, 200
    try:
        message = coach.get(session, match_id, message_id)
        operator = policy.gc_operator(session, principal, match, message.t)
        if form.get("decision") == "forward":
            coach.forward(
                session,
                match,
                message,
                operator,
                form.get("override") == "yes",
                form.get("reason", ""),
                by=principal.name,
                relay=relay_for(request.app.state),
                principal=principal,
            )
        elif form.get("decision") == "drop":
            coach.drop(
                session,
                match,
                message,
                operator,
                form.get("reason", "") or "dropped by the GC-op",
                by=principal.name,
                principal=principal,
            )
        else:
            raise InputError.at(["form", "decision"], "choose forward or drop")
    except (InputError, Forbidden) as exc:
        error, status = refusal(exc)
    if htmx:
        return render(
            request, "coach/queue_panel.html", status, **queue_context(session, match, principal, error, message_id)
        )
    if error:
        return render(
            request,
            "coach/queue.html",
            status,
            **queue_context(session, match, principal, error, message_id),
            link=link_of(request.app.state),
        )
    return RedirectResponse(f"/matches/{match_id}/coach-queue", status_code=303)


def coach_context(
    session, match, team: TeamSide, principal, error: str | None = None, text: str = "", t: float | None = None
):
    """The coach's page at now, its players as recognised at `t` when a reviewer asks for a time (messages go at
    now whatever the time reviewed, so no suggestion is offered to send from another time)."""
    monitor = monitors.get(session, match)
    now = match_now(session, match, monitor)
    at = now if t is None else t
    may_send, coach_agent = policy.may_act_as(session, principal, match, "coach", now)
    society = load_society(match.rule_set)
    mine = list(reversed(coach.messages(session, match.id, team=team)))
    try:
        recognised = online.match_beliefs(session, match, at)
    except InputError as exc:
        recognised = {"robots": {}, "suggestion": None, "missing": exc.problems[0]["msg"]}
    return {
        "match": match,
        "messages": mine,
        "now": now,
        "at": at,
        "review": t is not None,
        "last_pose": None if recognised["robots"] else store.newest_pose_time(session, match.id, at),
        "team": team,
        "error": error,
        "text": text,
        "wait": coach.next_allowed(session, society, match.id, team, now),
        "society": society,
        "recognised": recognised,
        "may_send": may_send and "coach" in society.roles,
        "coach_agent": coach_agent,
    }


@router.get("/matches/{match_id}/coach")
def coach_page(request: Request, match_id: MatchId, session: SessionDep, htmx: HtmxDep, t: AtDep):
    match = store.get_match(session, match_id)
    return render_part(
        request,
        htmx,
        "coach/coach_panel.html",
        "coach/coach.html",
        **coach_context(session, match, TeamSide.home, request.state.principal, t=t),
    )


@router.get("/matches/{match_id}/coach/check")
def coach_check(request: Request, match_id: MatchId, session: SessionDep, text: str = Query("", max_length=2000)):
    """The message's checks as the coach types it: the same checks the GC-op's queue shows, at now."""
    match = store.get_match(session, match_id)
    society = load_society(match.rule_set)
    now = match_now(session, match)
    text = msg_checks.cut_at_nul(text)
    previous = coach.last_passing_interval(session, match.id, TeamSide.home, now)
    found = msg_checks.check_message(society, text, now, previous) if text.strip() else []
    return render(
        request,
        "coach/checks.html",
        checks=found,
        used=len(text.encode("utf-8")),
        limit=int(society.parameters["msgMaxBytes"].value),
        empty=not text.strip(),
    )


@router.post("/matches/{match_id}/coach")
def coach_send(
    request: Request, match_id: MatchId, session: SessionDep, htmx: HtmxDep, principal: PrincipalDep, form: FormDep
):
    match = store.get_match(session, match_id)
    text = form.get("text", "")
    error, status = None, 200
    try:
        now = match_now(session, match)
        by = policy.coach_sender(session, principal, match, TeamSide.home, now)
        coach.submit(
            session, load_society(match.rule_set), match, TeamSide.home, text, now, principal, source="form", by=by
        )
    except (InputError, Forbidden) as exc:
        error, status = refusal(exc)
    context = coach_context(session, match, TeamSide.home, principal, error, text if error else "")
    if htmx:
        return render(request, "coach/coach_panel.html", status, **context)
    if error:
        return render(request, "coach/coach.html", status, **context)
    return RedirectResponse(f"/matches/{match_id}/coach", status_code=303)


def _aware(moment: datetime) -> datetime:
    return moment if moment.tzinfo else moment.replace(tzinfo=UTC)


def display_context(session, match):
    monitor = monitors.get(session, match)
    now = match_now(session, match, monitor)
    state = monitor.state(now)
    society = load_society(match.rule_set)
    shown = []
    for m in reversed(coach.messages(session, match.id, CoachMessageStatus.forwarded)):
        delay = msg_checks.delivery_delay(society, m.id)
        # the delay runs in match time while the clock runs, and by the wall clock when it stands (set, a timeout)
        waited = (datetime.now(UTC) - _aware(m.decided_wall_at)).total_seconds() if m.decided_wall_at else 0.0
        if m.decided_at is not None and (m.decided_at + delay <= now or waited >= delay):
            shown.append(m)
        if len(shown) == 3:
            break
    untold = spl_status.score_untold(session, match.id, state.score)
    return {"match": match, "state": state, "messages": shown, "now": now, "score_untold": untold}


@public.get("/matches/{match_id}/display")
def display_page(request: Request, match_id: MatchId, session: SessionDep, htmx: HtmxDep):
    """Public by design: score, clock, robot states and the latest forwarded coach messages, nothing else."""
    match = store.get_match(session, match_id)
    return render_part(
        request, htmx, "coach/display_panel.html", "coach/display.html", **display_context(session, match)
    )
