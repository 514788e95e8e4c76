from fastapi import APIRouter, Query, Request
from fastapi.responses import RedirectResponse

from webapp import store
from webapp.errors import InputError
from webapp.gamecontroller.bridge import link_of
from webapp.gc3log.importer import logs_of
from webapp.models import DB_INT_MAX, MatchCreate, Pose
from webapp.society import rule_set_names
from webapp.web.deps import HtmxDep, MatchId, SessionDep, render
from webapp.web.forms import FormDep, parse_form
from webapp.web.security import AdminDep

router = APIRouter()
PAGE = 15  # the newest events a page shows at first: about two phone screens; older ones a press away


def _list_context(session, form=None, errors=None, created=None, created_match=None):
    return {
        "matches": store.list_matches(session),
        "form": form or {},
        "errors": errors or {},
        "rule_sets": rule_set_names(),
        "created": created,
        "created_match": created_match,
    }


@router.get("/matches")
def matches_page(
    request: Request, session: SessionDep, htmx: HtmxDep, created: int | None = Query(None, ge=1, le=DB_INT_MAX)
):
    if htmx:
        return render(request, "matches/table.html", matches=store.list_matches(session), created=created)
    return render(request, "matches/list.html", **_list_context(session, created=created))


@router.post("/matches")
def create_match(request: Request, session: SessionDep, htmx: HtmxDep, _admin: AdminDep, form: FormDep):
    data, errors = parse_form(
        MatchCreate, {k: v for k, v in form.items() if k in MatchCreate.model_fields and k != "csrf_token"}
    )
    match = None
    if data is not None:
        try:
            match = store.create_match(session, data)
        except InputError as exc:
            errors = {str(p["loc"][-1]): p["msg"] for p in exc.problems}
    if match is None:
        if htmx:
            return render(request, "matches/create.html", 422, form=form, errors=errors, rule_sets=rule_set_names())
        return render(request, "matches/list.html", 422, **_list_context(session, form, errors))
    if htmx:
        # A fresh form, plus the table swapped out of band so the new match shows without a reload.
        context = _list_context(session, created=match.id, created_match=match)
        return render(request, "matches/create_ok.html", 201, oob=True, **context)
    return RedirectResponse(f"/matches?created={match.id}", status_code=303)


@router.get("/matches/{match_id}")
def match_page(
    request: Request,
    match_id: MatchId,
    session: SessionDep,
    before_seq: int | None = Query(None, ge=1, le=DB_INT_MAX),
):
    match = store.get_match(session, match_id)
    events = store.list_events(session, match_id, before_seq=before_seq, limit=PAGE, newest_first=True)
    pitch = getattr(request.app.state, "pitch", None)
    viewer = "/viewer/" if pitch is not None else None  # the viewer through the dashboard's own origin
    return render(
        request,
        "matches/get.html",
        viewer=viewer,
        match=match,
        agents=store.list_agents(session, match_id),
        events=events,
        pose_count=store.count_rows(session, Pose, match_id),
        link=link_of(request.app.state),
        gc3_logs=logs_of(session, match_id),
    )


@router.get("/matches/{match_id}/pitch.viser")
def pitch_recording(request: Request, match_id: MatchId, session: SessionDep, player: bool = Query(False)):
    """The match's poses as a viser recording for offline playback; `?player=true` gives a standalone player."""
    from fastapi.responses import HTMLResponse, Response

    from webapp.pitch.client_page import STYLE_HASHES, player_with_nonce
    from webapp.pitch.service import recordings
    from webapp.web.headers import new_nonce, nonce_policy

    match = store.get_match(session, match_id)
    if player:
        # The player page is viser's own, with its scripts inline: they run under a nonce of this answer's.
        nonce = new_nonce()
        html = player_with_nonce(str(recordings.get(request.app.state.engine, match.id, as_html=True)), nonce)
        return HTMLResponse(
            html,
            headers={
                "X-Touchline-Player": "viser",
                "Content-Security-Policy": nonce_policy(nonce, False, STYLE_HASHES),
            },
        )
    data = recordings.get(request.app.state.engine, match.id)
    return Response(
        data,
        media_type="application/octet-stream",
        headers={"Content-Disposition": f'attachment; filename="match-{match.id}.viser"'},
    )
