"""Login and logout. A login starts a new session (a new key: no fixation), in a signed, HttpOnly cookie."""

from __future__ import annotations

import secrets
import threading
import time
from collections import defaultdict, deque

from fastapi import APIRouter, Request
from fastapi.responses import RedirectResponse

from webapp.auth import accounts
from webapp.web.deps import SessionDep, render
from webapp.web.forms import form_dict
from webapp.web.security import SESSION_COOKIE, serializer

router = APIRouter()
LOGIN_CSRF_COOKIE = "touchline_login_csrf"


class Throttle:
    """Failed logins per (user, address) in a sliding window: past the limit, a pause (429)."""

    def __init__(self):
        self._failures: dict[tuple[str, str], deque] = defaultdict(deque)
        self._lock = threading.Lock()

    def wait(self, key: tuple[str, str], limit: int, window: float) -> float:
        now = time.monotonic()
        with self._lock:
            q = self._failures[key]
            while q and now - q[0] > window:
                q.popleft()
            return window - (now - q[0]) if len(q) >= limit else 0.0

    def fail(self, key: tuple[str, str]) -> None:
        with self._lock:
            self._failures[key].append(time.monotonic())

    def clear(self, key: tuple[str, str]) -> None:
        with self._lock:
            self._failures.pop(key, None)


throttle = Throttle()


def _safe_next(target: str | None) -> str:
    return target if target and target.startswith("/") and not target.startswith("//") else "/matches"


@router.get("/login")
def login_page(request: Request, next: str | None = None):
    token = request.cookies.get(LOGIN_CSRF_COOKIE) or secrets.token_urlsafe(24)
    response = render(request, "auth/login.html", next=_safe_next(next), login_csrf=token, error=None)
    response.set_cookie(LOGIN_CSRF_COOKIE, token, httponly=True, samesite="lax", secure=request.url.scheme == "https")
    return response


@router.post("/login")
async def login(request: Request, session: SessionDep):
    form = await form_dict(request)
    name, password = form.get("username", ""), form.get("password", "")
    nxt = _safe_next(form.get("next"))
    cookie_token = request.cookies.get(LOGIN_CSRF_COOKIE, "")
    if not cookie_token or not secrets.compare_digest(cookie_token, form.get("csrf_token", "")):
        return render(request, "auth/login.html", 403, next=nxt, login_csrf=cookie_token or secrets.token_urlsafe(24),
                      error="The form has expired; please log in again.")
    settings = request.app.state.settings
    key = (name, request.client.host if request.client else "")
    wait = throttle.wait(key, settings.login_attempts, settings.login_window_seconds)
    if wait > 0:
        return render(request, "auth/login.html", 429, headers={"Retry-After": str(int(wait) + 1)}, next=nxt,
                      login_csrf=cookie_token, error=f"Too many failed logins; try again in {int(wait) + 1} s.")
    user = accounts.check_password(session, name, password)
    if user is None:
        throttle.fail(key)
        return render(request, "auth/login.html", 401, next=nxt, login_csrf=cookie_token, error="Wrong user name or password.")
    throttle.clear(key)
    old = request.cookies.get(SESSION_COOKIE)
    if old:
        try:
            accounts.end_session(session, serializer(request, session).loads(old))
        except Exception:  # a forged or stale cookie: it is replaced below anyway
            pass
    key_, _csrf = accounts.start_session(session, user)
    response = RedirectResponse(nxt, status_code=303)
    response.set_cookie(SESSION_COOKIE, serializer(request, session).dumps(key_), httponly=True, samesite="lax",
                        secure=request.url.scheme == "https")
    response.delete_cookie(LOGIN_CSRF_COOKIE)
    return response


@router.post("/logout")
async def logout(request: Request, session: SessionDep):
    from webapp.web.security import get_principal

    await get_principal(request, session)  # a logout is a state change: it needs the session's CSRF token
    cookie = request.cookies.get(SESSION_COOKIE)
    if cookie:
        try:
            accounts.end_session(session, serializer(request, session).loads(cookie))
        except Exception:
            pass
    response = RedirectResponse("/login", status_code=303)
    response.delete_cookie(SESSION_COOKIE)
    return response
