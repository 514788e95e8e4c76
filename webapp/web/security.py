"""Who is asking, and whether they may: bearer tokens, signed session cookies, CSRF, the society's rights.

Rights gate, norms judge: an act is refused (403) only when the actor's role lacks the right to it; an act
that breaks a norm is stored, and the monitor shows the violation.
"""

from __future__ import annotations

import contextlib
import hmac
from typing import Annotated

from fastapi import Depends, Request
from itsdangerous import BadSignature, URLSafeSerializer
from sqlmodel import Session

from webapp.auth import accounts
from webapp.auth.accounts import Principal
from webapp.errors import Forbidden, InputError
from webapp.web.deps import SessionDep, in_short_checkout

SESSION_COOKIE = "touchline_session"
CSRF_HEADER = "X-CSRF-Token"
CSRF_FIELD = "csrf_token"
UNSAFE = {"POST", "PUT", "PATCH", "DELETE"}


class Unauthorized(Exception):
    def __init__(self, reason: str):
        super().__init__(reason)
        self.reason = reason


def serializer(request, session: Session) -> URLSafeSerializer:
    key = getattr(request.app.state, "secret_key", None)
    if key is None:
        key = accounts.secret_key(session, request.app.state.settings.secret_key)
        request.app.state.secret_key = key
    return URLSafeSerializer(key, salt="touchline-session")


async def get_principal(request: Request, session: SessionDep) -> Principal:
    cached = getattr(request.state, "principal", None)
    if cached is not None:
        return cached
    auth = request.headers.get("Authorization", "")
    principal = Principal()
    if auth:
        scheme, _, token = auth.partition(" ")
        if scheme.lower() != "bearer" or not token:
            raise Unauthorized("the Authorization header takes 'Bearer <token>'")
        found = await in_short_checkout(session, lambda: accounts.principal_from_token(session, token.strip()))
        if found is None:
            raise Unauthorized("the bearer token is unknown or revoked")
        principal = found
    elif SESSION_COOKIE in request.cookies:
        from_cookie = await in_short_checkout(session, lambda: principal_from_cookie(request, session))
        principal = from_cookie or principal
    if principal.via == "session" and request.method in UNSAFE:
        await _check_csrf(request, principal)
    request.state.principal = principal
    return principal


def session_key(connection, session: Session) -> str | None:
    """The session key in a request's or a websocket's signed cookie, if the signature holds."""
    try:
        key = serializer(connection, session).loads(connection.cookies.get(SESSION_COOKIE, ""))
    except BadSignature:
        return None
    return key if isinstance(key, str) else None


class LiveSockets:
    """The websockets open under each session, so that ending the session (logout) closes them too."""

    def __init__(self):
        self._by_session: dict[str, set] = {}

    def add(self, key: str, websocket) -> None:
        self._by_session.setdefault(accounts.digest(key), set()).add(websocket)

    def discard(self, key: str, websocket) -> None:
        sockets = self._by_session.get(accounts.digest(key))
        if sockets is not None:
            sockets.discard(websocket)
            if not sockets:
                self._by_session.pop(accounts.digest(key), None)

    async def close_session(self, key: str, reason: str) -> int:
        sockets = self._by_session.pop(accounts.digest(key), set())
        for websocket in list(sockets):
            with contextlib.suppress(RuntimeError):  # closed meanwhile
                await websocket.close(code=4401, reason=reason)
        return len(sockets)


live_sockets = LiveSockets()


def principal_from_cookie(connection, session: Session, touch: bool = True) -> Principal | None:
    """The signed-in account of a request's or a websocket's session cookie, if it is valid."""
    key = session_key(connection, session)
    if key is None:
        return None
    settings = connection.app.state.settings
    return accounts.principal_from_session(
        session, key, settings.session_idle_seconds, settings.session_max_seconds, touch=touch
    )


async def _check_csrf(request: Request, principal: Principal) -> None:
    sent = request.headers.get(CSRF_HEADER)
    if sent is None and request.headers.get("content-type", "").startswith(
        ("application/x-www-form-urlencoded", "multipart/form-data")
    ):
        form = await request.form()
        value = form.get(CSRF_FIELD)
        sent = value if isinstance(value, str) else None
    if not sent:
        raise Forbidden(
            "the CSRF token is missing: forms and htmx requests send the page's token", ["header", CSRF_HEADER]
        )
    if not hmac.compare_digest(sent, principal.csrf_token or ""):
        raise Forbidden("the CSRF token is wrong for this session", ["header", CSRF_HEADER])


PrincipalDep = Annotated[Principal, Depends(get_principal)]


async def require_user(principal: PrincipalDep) -> Principal:
    if not principal.authenticated:
        raise Unauthorized("log in, or send a bearer token")
    return principal


async def require_admin(principal: PrincipalDep) -> Principal:
    if not principal.authenticated:
        raise Unauthorized("log in, or send a bearer token")
    if not principal.is_admin:
        raise Forbidden("only an admin creates matches, adds agents and assigns contracts")
    return principal


class LoginRequired(Exception):
    pass


async def require_page_user(request: Request, principal: PrincipalDep) -> Principal:
    if not principal.authenticated:
        raise LoginRequired()
    return principal


UserDep = Annotated[Principal, Depends(require_user)]
AdminDep = Annotated[Principal, Depends(require_admin)]


__all__ = [
    "AdminDep",
    "Forbidden",
    "InputError",
    "PrincipalDep",
    "Unauthorized",
    "UserDep",
    "get_principal",
]
