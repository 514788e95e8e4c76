"""The match's event log: older pages for htmx, and new events live through server-sent events."""

from fastapi import APIRouter, Query, Request
from fastapi.responses import StreamingResponse
from sqlmodel import Session
from starlette.concurrency import run_in_threadpool

from webapp import store
from webapp.models import DB_INT_MAX
from webapp.web.deps import HtmxDep, MatchId, SessionDep, render, templates
from webapp.web.feeds import read_rows
from webapp.web.pages.matches import PAGE, match_page

router = APIRouter()


@router.get("/matches/{match_id}/events")
def event_rows(
    request: Request,
    match_id: MatchId,
    session: SessionDep,
    htmx: HtmxDep,
    before_seq: int | None = Query(None, ge=1, le=DB_INT_MAX),
):
    if not htmx:
        return match_page(request, match_id, session, before_seq)
    match = store.get_match(session, match_id)
    events = store.list_events(session, match_id, before_seq=before_seq, limit=PAGE, newest_first=True)
    return render(request, "events/rows.html", match=match, events=events)


def sse_message(event: str, html: str, ident: int | None = None) -> str:
    lines = [f"event: {event}"]
    if ident is not None:
        lines.append(f"id: {ident}")
    lines += [f"data: {line}" for line in html.splitlines() or [""]]
    return "\n".join(lines) + "\n\n"


def resume_point(last_event_id: str, after_seq: int) -> int:
    """Where a reconnecting stream resumes: a Last-Event-ID of plain ASCII digits within the seq range, else
    where the page started (any other header is ignored, never an error)."""
    if 0 < len(last_event_id) <= 19 and last_event_id.isascii() and last_event_id.isdigit():
        seq = int(last_event_id)
        if seq <= DB_INT_MAX:
            return seq
    return after_seq


@router.get("/matches/{match_id}/events/stream")
async def event_stream(request: Request, match_id: MatchId, after_seq: int = Query(0, ge=0, le=DB_INT_MAX)):
    """Server-sent events: each new event as a table row, from the match's one shared reader (webapp.web.feeds);
    the stream holds no connection, and one that fell behind catches up on short checkouts of its own."""
    engine = request.app.state.engine
    newest = await run_in_threadpool(_newest_seq, engine, match_id)  # 404 for no such match
    poll = request.app.state.settings.sse_poll_seconds
    # A reconnecting EventSource tells where it stopped; that wins over the page's starting point.
    cursor = resume_point(request.headers.get("Last-Event-ID", ""), after_seq)
    row = templates.get_template("events/row.html")
    feed = request.app.state.feeds.of(match_id, newest, lambda e: row.render(e=e))

    async def stream():
        nonlocal cursor
        feed.follow()
        try:
            yield ": connected\n\n"
            while not await request.is_disconnected():
                rows = feed.after(cursor)
                if rows is None:  # behind what the feed keeps: catch up alone
                    rows = await run_in_threadpool(read_rows, engine, match_id, cursor, lambda e: row.render(e=e))
                for seq, html in rows:
                    yield sse_message("event", html, seq)
                    cursor = seq
                if not rows:
                    await feed.arrival(poll)
        finally:
            feed.leave()

    return StreamingResponse(stream(), media_type="text/event-stream", headers={"Cache-Control": "no-store"})


def _newest_seq(engine, match_id: int) -> int:
    with Session(engine) as session:
        return store.get_match(session, match_id).last_seq
