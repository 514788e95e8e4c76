"""Login and logout. A login starts a new session (a new key: no fixation), in a signed, HttpOnly cookie."""

from __future__ import annotations

import asyncio
import contextlib
import secrets
import threading
import time
from collections import OrderedDict, deque
from concurrent.futures import ThreadPoolExecutor

from fastapi import APIRouter, Query, Request
from fastapi.responses import RedirectResponse
from itsdangerous import BadData

from webapp.auth import accounts
from webapp.web.deps import SessionDep, in_short_checkout, render
from webapp.web.forms import FormDep
from webapp.web.security import SESSION_COOKIE, PrincipalDep, live_sockets, serializer, session_key

router = APIRouter()
LOGIN_CSRF_COOKIE = "touchline_login_csrf"


class Throttle:
    """Failed logins in a sliding window, counted per user name and per address: past either limit, a pause
    (429). Memory is bounded: the oldest keys are forgotten first, so a storm of made-up names cannot grow it."""

    def __init__(self, max_keys: int = 10_000):
        self._failures: OrderedDict[str, deque] = OrderedDict()
        self._in_flight: dict[str, int] = {}
        self._lock = threading.Lock()
        self.max_keys = max_keys

    def _recent(self, key: str, now: float, window: float) -> deque | None:
        q = self._failures.get(key)
        while q and now - q[0] > window:
            q.popleft()
        if q is not None and not q:
            del self._failures[key]
            return None
        return q

    def begin(self, keys: dict[str, int], window: float) -> float:
        """One login attempt asks to go ahead, given each key with its limit: seconds to wait (past a limit), or
        0 and the attempt is counted in flight until `finish`. Failures and attempts in flight count together,
        under one lock, so a burst of concurrent guesses gets no more checks than the limit."""
        now = time.monotonic()
        with self._lock:
            waits = []
            for key, limit in keys.items():
                q = self._recent(key, now, window)
                failed = len(q) if q is not None else 0
                if failed >= limit and q is not None:
                    waits.append(window - (now - q[0]))
                elif failed + self._in_flight.get(key, 0) >= limit:
                    waits.append(1.0)  # the checks in flight may yet fail: ask again when they are done
            if waits:
                return max(waits)
            for key in keys:
                self._in_flight[key] = self._in_flight.get(key, 0) + 1
            return 0.0

    def finish(self, keys, failed: bool) -> None:
        """An attempt `begin` let go ahead is done; a failed one counts in the window."""
        now = time.monotonic()
        with self._lock:
            for key in keys:
                left = self._in_flight.pop(key, 1) - 1
                if left > 0:
                    self._in_flight[key] = left
                if failed:
                    q = self._failures.pop(key, None) or deque(maxlen=1000)
                    q.append(now)
                    self._failures[key] = q  # most recently failed last
            while len(self._failures) > self.max_keys:
                self._failures.popitem(last=False)

    def clear(self, key: str) -> None:
        with self._lock:
            self._failures.pop(key, None)

    def __len__(self) -> int:
        return len(self._failures)


PASSWORD_CHECKS = ThreadPoolExecutor(max_workers=1, thread_name_prefix="password-check")


def _safe_next(target: str | None) -> str:
    return target if target and target.startswith("/") and not target.startswith("//") else "/matches"


@router.get("/login")
def login_page(request: Request, next: str | None = None, why: str | None = Query(None, max_length=20)):
    token = request.cookies.get(LOGIN_CSRF_COOKIE) or secrets.token_urlsafe(24)
    target = _safe_next(next)
    reason = None
    if why == "expired":
        reason = f"Your session has ended (logged out, or idle too long): log in again to open {target}."
    elif why == "login" or (next and target != "/matches"):
        reason = f"{target} is for signed-in users: log in to open it."
    response = render(request, "auth/login.html", next=target, login_csrf=token, error=None, reason=reason)
    response.set_cookie(LOGIN_CSRF_COOKIE, token, httponly=True, samesite="lax", secure=request.url.scheme == "https")
    return response


@router.post("/login")
async def login(request: Request, session: SessionDep, form: FormDep):
    """A login never holds a pooled connection while it waits: the stored hash is read in a short checkout,
    the password is checked in line with the others, and the session is started in another short checkout."""
    name, password = form.get("username", ""), form.get("password", "")
    nxt = _safe_next(form.get("next"))
    cookie_token = request.cookies.get(LOGIN_CSRF_COOKIE, "")
    if not cookie_token or not secrets.compare_digest(cookie_token, form.get("csrf_token", "")):
        return render(
            request,
            "auth/login.html",
            403,
            next=nxt,
            login_csrf=cookie_token or secrets.token_urlsafe(24),
            error="The form has expired; please log in again.",
        )
    settings = request.app.state.settings
    address = request.client.host if request.client else ""
    keys = {f"user:{name[:200]}": settings.login_attempts, f"address:{address}": settings.login_attempts_per_address}
    throttle = request.app.state.login_throttle
    wait = throttle.begin(keys, settings.login_window_seconds)
    if wait > 0:
        return render(
            request,
            "auth/login.html",
            429,
            headers={"Retry-After": str(int(wait) + 1)},
            next=nxt,
            login_csrf=cookie_token,
            error=f"Too many failed logins; try again in {int(wait) + 1} s.",
        )
    failed = True
    try:
        stored = await in_short_checkout(session, lambda: accounts.password_hash_of(session, name))
        # argon2 takes tens of milliseconds of CPU on purpose: off the event loop, and one at a time, so a storm
        # of logins waits in line while the server keeps a core for answering everything else
        if not await asyncio.get_running_loop().run_in_executor(
            PASSWORD_CHECKS, accounts.verify_password, password, stored
        ):
            return render(
                request, "auth/login.html", 401, next=nxt, login_csrf=cookie_token, error="Wrong user name or password."
            )
        failed = False
    finally:
        throttle.finish(keys, failed)
    throttle.clear(f"user:{name[:200]}")
    old = request.cookies.get(SESSION_COOKIE)

    def start():
        user = accounts.user_named(session, name)
        if user is None:  # removed between the two reads
            return None
        if old:
            with contextlib.suppress(BadData):  # a forged or stale cookie: it is replaced below anyway
                accounts.end_session(session, serializer(request, session).loads(old))
        key_, _csrf = accounts.start_session(session, user)
        return serializer(request, session).dumps(key_)

    signed = await in_short_checkout(session, start)
    if signed is None:
        return render(request, "auth/login.html", 401, next=nxt, login_csrf=cookie_token, error="No such user.")
    response = RedirectResponse(nxt, status_code=303)
    response.set_cookie(SESSION_COOKIE, signed, httponly=True, samesite="lax", secure=request.url.scheme == "https")
    response.delete_cookie(LOGIN_CSRF_COOKIE)
    return response


@router.post("/logout")
async def logout(request: Request, session: SessionDep, _principal: PrincipalDep):
    # the principal dependency checks the session's CSRF token: a logout is a state change
    def end():
        key = session_key(request, session)
        if key is not None:
            accounts.end_session(session, key)
        return key

    key = await in_short_checkout(session, end)
    if key is not None:
        await live_sockets.close_session(key, "logged out")
    response = RedirectResponse("/login", status_code=303)
    response.delete_cookie(SESSION_COOKIE)
    return response
