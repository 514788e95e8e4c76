"""Shared dependencies of the routers: the session, the settings, templates, and htmx detection."""

from __future__ import annotations

import math
from collections.abc import AsyncIterator, Callable
from typing import Annotated, TypeVar

from fastapi import Depends, Path, Query, Request
from fastapi.templating import Jinja2Templates
from sqlmodel import Session
from starlette.concurrency import run_in_threadpool

from webapp import PROJECT_ROOT
from webapp.errors import Forbidden, InputError
from webapp.models import DB_INT_MAX
from webapp.settings import Settings

T = TypeVar("T")
templates = Jinja2Templates(directory=str(PROJECT_ROOT / "templates"))


async def get_session(request: Request) -> AsyncIterator[Session]:
    # async: made and closed on the event loop, not in a worker thread each (opening a Session does no I/O; the
    # connection is taken when the route first uses it, in a worker thread, and closing it is a rollback at
    # most); a batch from a robot saves two thread hops. Its scope is the route function: the connection goes
    # back to the pool when the route returns, not after a slow client has read the answer.
    with Session(request.app.state.engine) as session:
        yield session


async def in_short_checkout(session: Session, work: Callable[[], T]) -> T:
    """Store work of an async route, in a worker thread (a pool checkout may wait, never on the event loop),
    with the connection given back when it is done: the request may yet wait (for its body, for a password
    check), and holds no connection meanwhile. The session stays usable; its next use checks out again."""

    def run() -> T:
        try:
            return work()
        finally:
            session.close()

    return await run_in_threadpool(run)


def get_settings(request: Request) -> Settings:
    return request.app.state.settings


def is_htmx(request: Request) -> bool:
    return request.headers.get("HX-Request") == "true"


SessionDep = Annotated[Session, Depends(get_session, scope="function")]
SettingsDep = Annotated[Settings, Depends(get_settings)]
HtmxDep = Annotated[bool, Depends(is_htmx)]
MatchId = Annotated[int, Path(ge=1, le=DB_INT_MAX, description="the match's id")]


def match_time(t: float | None = Query(None, ge=0, description="match time in seconds (default: the match's now)")):
    """The match time a request asks about, or None for the match's now (webapp.acts.clock.at_or_now)."""
    if t is not None and not math.isfinite(t):
        raise InputError.at(["query", "t"], "must be a finite number")
    return t


AtDep = Annotated[float | None, Depends(match_time)]


def render(request: Request, name: str, status_code: int = 200, headers: dict | None = None, **context):
    return templates.TemplateResponse(request, name, context, status_code=status_code, headers=headers)


def render_part(request: Request, htmx: bool, fragment: str, page: str, status_code: int = 200, **context):
    """An htmx request gets the fragment it swaps in; a full load gets the page around it."""
    return render(request, fragment if htmx else page, status_code, **context)


def refusal(exc: InputError | Forbidden, with_field: bool = False) -> tuple[str, int]:
    """A refused act as a page shows it inline: the reasons in words, and the status the answer carries."""
    if isinstance(exc, Forbidden):
        return exc.reason, 403
    if with_field:
        return "; ".join(f"{p['loc'][-1]}: {p['msg']}" for p in exc.problems), exc.status_code
    return "; ".join(p["msg"] for p in exc.problems), exc.status_code


# The base layout's navigation; each area adds its own entry where its router is defined.
NAV: list[tuple[str, str]] = [("/matches", "Matches")]
templates.env.globals["nav_links"] = lambda: NAV


def _csrf_token(request) -> str:
    principal = getattr(request.state, "principal", None)
    return principal.csrf_token if principal is not None and principal.csrf_token else ""


def _principal(request):
    return getattr(request.state, "principal", None)


templates.env.globals["csrf_token"] = _csrf_token
templates.env.globals["principal"] = _principal
