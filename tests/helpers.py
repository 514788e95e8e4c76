"""The helpers every test shares: a free loopback port, a live server, a logged-in HTTP client, a match made
through the API. One place, so a change to how a test logs in or makes a match is made once."""

from __future__ import annotations

import re
import socket
import threading
import time
from collections.abc import Iterable

import httpx
import uvicorn

ADMIN_PASSWORD = "admin-password-1"
# the thesis's agents (3.2.2): our robots b1-b6, the humans h1-h5, one opponent
SOCIETY_AGENTS = tuple(f"b{n}" for n in range(1, 7)) + tuple(f"h{n}" for n in range(1, 6))


def wait(predicate, timeout: float = 10.0) -> None:
    """Poll `predicate` until it holds; fail the test when it does not within `timeout` seconds."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.05)
    raise AssertionError("not in time")


def free_port() -> int:
    """A loopback TCP port nobody listens on now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class LiveServer:
    """The app served by uvicorn in a thread of the test, on a port of its own."""

    def __init__(self, app, port: int | None = None):
        port = free_port() if port is None else port
        self.url = f"http://127.0.0.1:{port}"
        config = uvicorn.Config(app, host="127.0.0.1", port=port, log_level="warning", lifespan="on")
        self.server = uvicorn.Server(config)
        self.thread = threading.Thread(target=self.server.run, daemon=True)

    def __enter__(self):
        self.thread.start()
        deadline = time.monotonic() + 20
        while not self.server.started:
            if time.monotonic() > deadline or not self.thread.is_alive():
                raise RuntimeError("the live server did not start")
            time.sleep(0.05)
        return self

    def __exit__(self, *exc):
        self.server.should_exit = True
        self.thread.join(timeout=10)


def csrf_of(client: httpx.Client, path: str = "/login") -> str:
    """The CSRF token a page's form carries."""
    return re.search(r'name="csrf_token" value="([^"]+)"', client.get(path).text).group(1)


def logged_in(url: str, name: str = "admin", password: str = ADMIN_PASSWORD) -> httpx.Client:
    """An HTTP client with a session cookie, logged in through the login form as a person is."""
    c = httpx.Client(base_url=url)
    r = c.post("/login", data={"username": name, "password": password, "csrf_token": csrf_of(c), "next": "/matches"})
    assert r.status_code == 303 and r.headers["location"] == "/matches", (r.status_code, r.text[:300])
    return c


def make_match(
    client,
    agents: Iterable[str] = (),
    formation: str | None = None,
    name: str = "m",
    home_team: str = "A",
    away_team: str = "B",
    **fields,
) -> dict:
    """A match made through the API (as admin), with the agents and the formation asked for; the API's answer."""
    r = client.post("/api/matches", json={"name": name, "home_team": home_team, "away_team": away_team, **fields})
    assert r.status_code == 201, r.text
    match = r.json()
    keys = list(agents)
    if keys:
        r = client.post(f"/api/matches/{match['id']}/agents", json={"agents": [{"key": k} for k in keys]})
        assert r.status_code == 201, r.text
    if formation:
        r = client.post(f"/api/matches/{match['id']}/formation", json={"formation": formation})
        assert r.status_code in (200, 201), r.text
    return match
