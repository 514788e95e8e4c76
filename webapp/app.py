"""The FastAPI application: routers, static files, error answers, and the store's lifecycle."""

from __future__ import annotations

import logging
import threading
from contextlib import asynccontextmanager
from urllib.parse import quote, urlsplit

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, JSONResponse, RedirectResponse, Response
from fastapi.staticfiles import StaticFiles
from sqlalchemy.exc import TimeoutError as PoolTimeout
from starlette.exceptions import HTTPException as StarletteHTTPException

from webapp import PROJECT_ROOT
from webapp.coach import udp
from webapp.db import make_engine, upgrade
from webapp.errors import InputError, NotFound
from webapp.settings import Settings, get_settings
from webapp.web.api import router as api_router
from webapp.web.body import register_body_schemas
from webapp.web.deps import render
from webapp.web.feeds import Feeds
from webapp.web.forms import in_words
from webapp.web.headers import SecurityHeaders
from webapp.web.limits import RequestLimits
from webapp.web.pages import router as pages_router
from webapp.web.pages.auth import Throttle
from webapp.web.security import SESSION_COOKIE, Forbidden, LoginRequired, Unauthorized


def coach_delivery(app: FastAPI):
    """Where a coach datagram goes: the configured (or newest live) match, the side its team number names."""
    from sqlmodel import Session

    from webapp import store
    from webapp.coach import store as coach
    from webapp.models import TeamSide
    from webapp.society.spec import load_society

    settings = app.state.settings
    sides = settings.team_sides()

    def deliver(message: udp.CoachDatagram) -> str:
        with Session(app.state.engine) as session:
            match = store.fed_match(session, settings.coach_udp_match)
            if match is None:
                return "no match"
            side = sides.get(message.team)
            if side is None:
                return "unknown team"
            society = load_society(match.rule_set)
            wanted = society.parameters.get("coachMessageVersion")
            if wanted is not None and message.version != int(wanted.value):
                # the GameController of the rule set's year takes its own version only (2015: SPLC 3)
                return f"wrong version {message.version}"
            coach.submit(
                session,
                society,
                match,
                TeamSide(side),
                message.text,
                None,
                source="udp",
                by=f"udp team {message.team}",
            )
            return "accepted"

    return deliver


def _wants_json(request: Request) -> bool:
    return request.url.path.startswith("/api/") or request.url.path in ("/openapi.json",)


def _login_url(request: Request) -> str:
    """Where a visitor without a valid session goes: the login page, told why and where they were going (the
    address with its query; for a fragment htmx asked for, the page it was asked from)."""
    why = "expired" if SESSION_COOKIE in request.cookies else "login"
    target = request.url.path + (f"?{request.url.query}" if request.url.query else "")
    page = urlsplit(request.headers.get("HX-Current-URL", ""))
    if request.headers.get("HX-Request") and page.path.startswith("/") and page.netloc in ("", request.url.netloc):
        target = page.path + (f"?{page.query}" if page.query else "")
    return f"/login?next={quote(target, safe='/')}&why={why}"


def _to_login(request: Request) -> Response:
    """A page's request without a session: the login page, as a whole page, never inside a fragment (htmx follows
    HX-Redirect with the browser itself)."""
    if request.headers.get("HX-Request"):
        return Response(status_code=401, headers={"HX-Redirect": _login_url(request)})
    return RedirectResponse(_login_url(request), status_code=303)


TITLES = {
    400: "Bad request",
    401: "Log in first",
    403: "Not allowed",
    404: "Not found",
    405: "Not allowed here",
    409: "Not now",
    413: "Too large",
    415: "Not a form",
    503: "Busy",
    422: "Not accepted",
}


def error_page(request: Request, status: int, problems: list[dict]):
    """A refusal for a person: the layout's error page, or for htmx a message shown where the action was taken
    (the page's alert region when the request's own target cannot show it)."""
    rows = [{"field": _field_name(p.get("loc", [])), "msg": in_words(p.get("msg", ""))} for p in problems]
    title = TITLES.get(status, "Refused")
    if request.headers.get("HX-Request"):
        response = render(request, "flash.html", status_code=status, title=title, problems=rows)
        response.headers["HX-Retarget"] = "#flash"
        response.headers["HX-Reswap"] = "innerHTML"
        return response
    return render(request, "error.html", status_code=status, title=title, problems=rows)


def _field_name(loc) -> str:
    parts = [str(x) for x in loc if x not in ("body", "form", "query", "path")]
    return ".".join(parts).replace("arg_", "")


def create_app(settings: Settings | None = None, migrate: bool = True) -> FastAPI:
    settings = settings or get_settings()

    @asynccontextmanager
    async def lifespan(app: FastAPI):
        if migrate:
            upgrade(settings.database_url)
        app.state.pitch = None
        if settings.viewer_port >= 0:
            from webapp.pitch.service import PitchService

            try:
                # on the loopback only: viewers reach it through the app's /viewer relay, behind the login
                app.state.pitch = PitchService(app.state.engine, "127.0.0.1", settings.viewer_port)
            except OSError as exc:
                logging.getLogger("touchline.pitch").error(
                    "the 3D viewer could not start on port %s: %s", settings.viewer_port, exc
                )
        ahead = threading.Event()  # set at shutdown: the builder of recordings stops
        if app.state.pitch is not None and settings.recordings_ahead:
            from webapp.pitch.service import recordings

            threading.Thread(
                target=recordings.ahead, args=(app.state.engine, ahead), name="recordings-ahead", daemon=True
            ).start()
        app.state.coach_listener = None
        if settings.coach_udp_port >= 0:
            app.state.coach_listener = await udp.start(
                settings.coach_udp_host, settings.coach_udp_port, coach_delivery(app), settings.coach_udp_buffer
            )
        app.state.gamecontroller = None
        if settings.gc_control_port >= 0 or settings.gc_status_port >= 0:
            from webapp.gamecontroller.bridge import Bridge

            app.state.gamecontroller = Bridge(app.state.engine, settings)
            await app.state.gamecontroller.start()
        yield
        ahead.set()
        if app.state.gamecontroller is not None:
            await app.state.gamecontroller.close()
        if app.state.coach_listener is not None and app.state.coach_listener.transport is not None:
            app.state.coach_listener.transport.close()
        if app.state.pitch is not None:
            app.state.pitch.close()
        app.state.engine.dispose()

    app = FastAPI(
        title="Touchline",
        summary="Matches, role contracts and events of RoboCup SPL matches, modelled as an OperA organisation.",
        version="0.1.0",
        lifespan=lifespan,
        docs_url=None,  # served by webapp.web.pages.docs from Swagger UI installed by the set-up step
        redoc_url=None,
    )
    app.state.settings = settings
    app.state.engine = make_engine(
        settings.database_url, pool_size=settings.database_pool, pool_timeout=settings.database_pool_timeout
    )
    app.state.login_throttle = Throttle()
    app.state.feeds = Feeds(app.state.engine, settings.sse_poll_seconds)

    @app.exception_handler(InputError)
    async def _input_error(request: Request, exc: InputError):
        if _wants_json(request):
            return JSONResponse({"detail": exc.problems}, status_code=exc.status_code)
        return error_page(request, exc.status_code, exc.problems)

    @app.exception_handler(NotFound)
    async def _not_found(request: Request, exc: NotFound):
        if _wants_json(request):
            return JSONResponse({"detail": f"{exc.what} not found"}, status_code=404)
        if request.headers.get("HX-Request"):
            return error_page(request, 404, [{"loc": [], "msg": f"there is no {exc.what}"}])
        return render(request, "not_found.html", status_code=404, what=exc.what)

    @app.exception_handler(StarletteHTTPException)
    async def _http_error(request: Request, exc: StarletteHTTPException):
        if _wants_json(request):
            return JSONResponse(
                {"detail": exc.detail}, status_code=exc.status_code, headers=getattr(exc, "headers", None)
            )
        if exc.status_code == 404:
            return render(request, "not_found.html", status_code=404, what=f"page {request.url.path}")
        return error_page(request, exc.status_code, [{"loc": [], "msg": str(exc.detail)}])

    @app.exception_handler(Unauthorized)
    async def _unauthorized(request: Request, exc: Unauthorized):
        if _wants_json(request):
            return JSONResponse({"detail": exc.reason}, status_code=401, headers={"WWW-Authenticate": "Bearer"})
        return _to_login(request)

    @app.exception_handler(LoginRequired)
    async def _login_required(request: Request, exc: LoginRequired):
        if request.method == "GET" or request.headers.get("HX-Request"):
            return _to_login(request)
        return render(request, "not_found.html", status_code=401, what="session: log in first")

    @app.exception_handler(Forbidden)
    async def _forbidden(request: Request, exc: Forbidden):
        if _wants_json(request):
            return JSONResponse({"detail": [{"loc": exc.loc, "msg": exc.reason, "type": "forbidden"}]}, status_code=403)
        if request.headers.get("HX-Request"):
            return error_page(request, 403, [{"loc": [], "msg": exc.reason}])
        return render(request, "forbidden.html", status_code=403, reason=exc.reason)

    @app.exception_handler(PoolTimeout)
    async def _pool_full(request: Request, exc: PoolTimeout):
        # every connection to the store stayed busy for the pool's timeout: a 503 to retry, never a hang
        detail = "the match store is busy; try again in a moment"
        if _wants_json(request):
            return JSONResponse({"detail": detail}, status_code=503, headers={"Retry-After": "2"})
        return error_page(request, 503, [{"loc": [], "msg": detail}])

    @app.exception_handler(RequestValidationError)
    async def _invalid(request: Request, exc: RequestValidationError):
        problems = [
            {"loc": list(e.get("loc", ())), "msg": e.get("msg", ""), "type": e.get("type", "value_error")}
            for e in exc.errors()
        ]
        if _wants_json(request):
            return JSONResponse({"detail": problems}, status_code=422)
        return error_page(request, 422, problems)

    app.add_middleware(RequestLimits, max_body_bytes=settings.max_body_bytes)
    app.add_middleware(SecurityHeaders)
    app.include_router(api_router)
    register_body_schemas(app)
    app.include_router(pages_router)
    app.mount("/static", StaticFiles(directory=str(PROJECT_ROOT / "static")), name="static")

    @app.get("/favicon.ico", include_in_schema=False)
    def favicon():
        return FileResponse(
            PROJECT_ROOT / "static" / "favicon.svg",
            media_type="image/svg+xml",
            headers={"Cache-Control": "public, max-age=86400"},
        )

    @app.get("/", include_in_schema=False)
    def index():
        return RedirectResponse("/matches", status_code=303)

    return app
