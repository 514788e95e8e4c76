"""Hostile input and heavy use: each hole closed, each with a test that fails without its fix."""

from __future__ import annotations

import asyncio
import contextlib
import re
import threading
import time
from datetime import timedelta

import httpx
import pytest
from sqlmodel import Session, select
from websockets.exceptions import ConnectionClosed, InvalidStatus
from websockets.sync.client import connect

from tests.helpers import csrf_of, logged_in, make_match
from webapp.app import create_app
from webapp.auth import accounts
from webapp.models import UserSession, utcnow
from webapp.settings import Settings
from webapp.web.pages.auth import Throttle
from webapp.web.pages.events import resume_point

# --- logins --------------------------------------------------------------------------------------------------


def test_password_checks_run_off_the_event_loop_one_at_a_time(live_server, monkeypatch):
    """The slow argon2 check never runs on the loop's thread (it would stall every other request), and never
    two at once (a storm would take both cores). The figure, health's p95 during a storm, is in bench/pages.py."""

    loop_threads, check_threads, running, overlaps = set(), [], [0], [0]
    lock = threading.Lock()
    original = accounts.verify_password

    def watched(password, stored):
        with lock:
            running[0] += 1
            overlaps[0] = max(overlaps[0], running[0])
            check_threads.append(threading.get_ident())
            with contextlib.suppress(RuntimeError):  # no loop on this thread: as it should be
                loop_threads.add(threading.get_ident() if asyncio.get_running_loop() else None)
        try:
            return original(password, stored)
        finally:
            with lock:
                running[0] -= 1

    monkeypatch.setattr(accounts, "verify_password", watched)

    def storm(n: int) -> None:
        with httpx.Client(base_url=live_server.url, timeout=30) as c:
            token = csrf_of(c)
            for i in range(3):
                assert (
                    c.post(
                        "/login", data={"username": f"nobody-{n}-{i}", "password": "x" * 12, "csrf_token": token}
                    ).status_code
                    == 401
                )

    threads = [threading.Thread(target=storm, args=(n,)) for n in range(6)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(check_threads) == 18  # every login was a real password check
    assert loop_threads == set()  # none of them on a thread that runs an event loop
    assert overlaps[0] == 1  # one at a time


def _failed(throttle: Throttle, keys: list[str]) -> None:
    assert throttle.begin(dict.fromkeys(keys, 10_000), 300) == 0
    throttle.finish(keys, failed=True)


def test_the_throttle_counts_per_user_and_per_address_in_bounded_memory():
    throttle = Throttle(max_keys=100)
    for i in range(5_000):
        _failed(throttle, [f"user:made-up-{i}", "address:10.0.0.9"])
    assert len(throttle) <= 100
    assert throttle.begin({"address:10.0.0.9": 30}, 300) > 0  # one address trying many names is paused
    assert throttle.begin({"user:someone-else": 5, "address:10.0.0.7": 30}, 300) == 0
    throttle.finish(["user:someone-else", "address:10.0.0.7"], failed=False)
    for _ in range(5):
        _failed(throttle, ["user:admin", "address:10.0.0.7"])
    assert throttle.begin({"user:admin": 5, "address:10.0.0.8": 30}, 300) > 0  # and one name from many addresses


def test_attempts_in_flight_count_against_the_limit_atomically():
    """14 guesses at once for one user with a limit of 5: only 5 are let through to a password check (the
    others are asked to retry once those are done), and each one finished frees its place."""
    throttle = Throttle()
    keys = {"user:admin": 5}
    granted = [throttle.begin(keys, 300) == 0 for _ in range(14)]
    assert granted.count(True) == 5
    throttle.finish(keys, failed=False)  # one succeeded: its place is free again
    assert throttle.begin(keys, 300) == 0
    for _ in range(5):
        throttle.finish(keys, failed=True)
    assert throttle.begin(keys, 300) > 1  # five failed in the window: a pause of the window's length


def test_concurrent_wrong_passwords_for_one_user_are_checked_at_most_the_limit(live_server, monkeypatch):
    """Over HTTP, 14 concurrent wrong passwords for one user: at most 5 reach argon2, the rest are 429."""
    checks = []
    original = accounts.verify_password

    def slow(password, stored):
        checks.append(password)
        time.sleep(0.05)  # a check in flight while the others arrive
        return original(password, stored)

    monkeypatch.setattr(accounts, "verify_password", slow)
    codes: list[int] = []

    def guess(i: int) -> None:
        with httpx.Client(base_url=live_server.url, timeout=30) as c:
            token = csrf_of(c)
            codes.append(
                c.post("/login", data={"username": "admin", "password": f"guess-{i}", "csrf_token": token}).status_code
            )

    threads = [threading.Thread(target=guess, args=(i,)) for i in range(14)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(checks) <= 5
    assert sorted(set(codes)) == [401, 429]
    assert codes.count(401) == len(checks)


def test_one_address_trying_many_names_is_paused(live_server):
    with httpx.Client(base_url=live_server.url) as c:
        token = csrf_of(c)
        codes = [
            c.post(
                "/login", data={"username": f"guess-{i}", "password": "wrong-password", "csrf_token": token}
            ).status_code
            for i in range(32)
        ]
    assert codes[:30] == [401] * 30 and codes[30:] == [429, 429]


def test_sessions_end_when_idle_or_too_old(app, live_server):
    c = logged_in(live_server.url)
    assert c.get("/matches").status_code == 200
    with Session(app.state.engine) as session:
        row = session.exec(select(UserSession).where(UserSession.ended_at.is_(None))).one()
        row.last_seen_at = utcnow() - timedelta(seconds=app.state.settings.session_idle_seconds + 5)
        session.add(row)
        session.commit()
    r = c.get("/matches", follow_redirects=False)
    assert r.status_code == 303 and "/login" in r.headers["location"]
    c = logged_in(live_server.url)
    with Session(app.state.engine) as session:
        row = session.exec(select(UserSession).where(UserSession.ended_at.is_(None))).one()
        row.created_at, row.last_seen_at = utcnow() - timedelta(days=8), utcnow()
        session.add(row)
        session.commit()
    assert c.get("/matches", follow_redirects=False).status_code == 303
    with Session(app.state.engine) as session:
        assert all(s.ended_at is not None for s in session.exec(select(UserSession)).all())


# --- event streams, the console, idempotency ---------------------------------------------------------------------


@pytest.mark.parametrize(
    ("header", "expected"),
    [
        ("17", 17),
        ("", 3),
        ("١٢٣", 3),
        ("9" * 5000, 3),
        ("9" * 20, 3),
        ("-5", 3),
        ("4611686018427387905", 3),
        ("2147483648", 3),
        ("12a", 3),
    ],
)
def test_any_last_event_id_is_used_or_ignored(header, expected):
    assert resume_point(header, 3) == expected


def test_a_stream_with_a_strange_last_event_id_still_streams(live_server, match):
    url = f"{live_server.url}/matches/{match['id']}/events/stream"
    for header in ("١٢٣", "9" * 5000, "9" * 20):
        with httpx.stream(
            "GET", url, headers={**live_server.headers, "Last-Event-ID": header.encode()}, timeout=10
        ) as r:
            assert r.status_code == 200
            assert next(r.iter_text()).startswith(": connected")


def test_the_console_refuses_an_unlinked_user_with_403(app, client, match, live_server):
    with Session(app.state.engine) as session:
        accounts.add_user(session, "visitor", "visitor-password-1")
    c = logged_in(live_server.url, "visitor", "visitor-password-1")
    page = c.get(f"/matches/{match['id']}/console")
    csrf = re.search(r'name="csrf_token" value="([^"]+)"', page.text).group(1)
    r = c.post(f"/matches/{match['id']}/console", data={"csrf_token": csrf, "act": "check", "arg_robot": "b1"})
    assert r.status_code == 403 and "acts as no agent of this match" in r.text
    assert client.get(f"/api/matches/{match['id']}/events").json() == []


def test_idempotency_keys_belong_to_their_caller(app, client, match):
    with Session(app.state.engine) as session:
        other = accounts.create_token(session, "second-admin", user=accounts.user_named(session, "admin"))
    body = {"events": [{"t": 5, "actor": "h1", "act": "check", "args": {"robot": "b1"}}]}
    first = client.post(f"/api/matches/{match['id']}/events", json=body, headers={"Idempotency-Key": "k-1"})
    again = client.post(f"/api/matches/{match['id']}/events", json=body, headers={"Idempotency-Key": "k-1"})
    theirs = client.post(
        f"/api/matches/{match['id']}/events",
        json=body,
        headers={"Idempotency-Key": "k-1", "Authorization": f"Bearer {other}"},
    )
    assert first.status_code == again.status_code == theirs.status_code == 201
    assert again.json() == first.json()  # the same caller's retry: the first answer
    assert theirs.json()["events"][0]["seq"] != first.json()["events"][0]["seq"]  # another caller's own write
    assert len(client.get(f"/api/matches/{match['id']}/events").json()) == 2


# --- what a request may carry -------------------------------------------------------------------------------------


def test_json_routes_refuse_other_content_types_with_415(client):
    r = client.post(
        "/api/matches",
        content=b'{"name": "x", "home_team": "a", "away_team": "b"}',
        headers={"Content-Type": "text/plain"},
    )
    assert r.status_code == 415 and r.json()["detail"][0]["loc"] == ["header", "Content-Type"]
    assert client.get("/api/matches").json() == []


def test_a_body_past_the_limit_is_refused_before_it_is_parsed(db_url, admin_token_for):
    app = create_app(Settings(database_url=db_url, viewer_port=-1, coach_udp_port=-1, max_body_bytes=64 * 1024))
    token = admin_token_for(app)
    from fastapi.testclient import TestClient

    with TestClient(app, headers={"Authorization": f"Bearer {token}"}) as c:
        mid = make_match(c, ["b1"])["id"]
        big = b'{"poses": [' + b",".join([b'{"agent": "b1", "t": 1, "x": 0, "y": 0, "theta": 0}'] * 3000) + b"]}"
        r = c.post(f"/api/matches/{mid}/poses", content=big, headers={"Content-Type": "application/json"})
        assert r.status_code == 413 and r.json()["detail"][0]["type"] == "body_too_large"

        def chunks():
            for i in range(0, len(big), 4096):
                yield big[i : i + 4096]

        r = c.post(f"/api/matches/{mid}/poses", content=chunks(), headers={"Content-Type": "application/json"})
        assert r.status_code == 413
        assert c.get(f"/api/matches/{mid}/poses").json() == []


def test_poses_are_for_robots_only(client, match):
    r = client.post(
        f"/api/matches/{match['id']}/poses", json={"poses": [{"agent": "h1", "t": 1, "x": 0, "y": 0, "theta": 0}]}
    )
    assert r.status_code == 422 and r.json()["detail"][0]["loc"] == ["body", "poses", 0, "agent"]
    assert "h1 is a human" in r.json()["detail"][0]["msg"]


def test_match_time_is_bounded_by_the_rule_set(client, match):
    r = client.post(
        f"/api/matches/{match['id']}/poses", json={"poses": [{"agent": "b1", "t": 100000, "x": 0, "y": 0, "theta": 0}]}
    )
    assert r.status_code == 422 and r.json()["detail"][0]["loc"] == ["body", "poses", 0, "t"]
    assert "3600 s" in r.json()["detail"][0]["msg"]
    r = client.post(
        f"/api/matches/{match['id']}/events",
        json={"events": [{"t": 3600.5, "actor": "h1", "act": "check", "args": {"robot": "b1"}}]},
    )
    assert r.status_code == 422 and r.json()["detail"][0]["loc"] == ["body", "events", 0, "t"]
    ok = client.post(
        f"/api/matches/{match['id']}/events",
        json={"events": [{"t": 3600, "actor": "h1", "act": "check", "args": {"robot": "b1"}}]},
    )
    assert ok.status_code == 201


def test_a_recording_is_bounded_whatever_the_poses(app, client, match, monkeypatch):
    pytest.importorskip("viser")
    from webapp import store
    from webapp.models import PoseCreate
    from webapp.pitch import service

    with Session(app.state.engine) as session:  # an import of longer tracking data is not bounded by the rule set
        store.add_poses(
            session,
            match["id"],
            [PoseCreate(agent="b1", t=t, x=0, y=0, theta=0) for t in (0.0, 100000.0)],
            bounded=False,
        )
        session.commit()
    shown = []
    original = service.PitchScene.show
    monkeypatch.setattr(service.PitchScene, "show", lambda self, t: shown.append(t) or original(self, t))
    monkeypatch.setattr(service, "MAX_RECORDING_FRAMES", 50)
    assert client.get(f"/matches/{match['id']}/pitch.viser").status_code == 200
    # 50 frames, evenly spread over the whole 100,000 s track: one every 2,000 s, the last within a step of its end
    assert shown == pytest.approx([2000.0 * i for i in range(50)])


# --- the 3D viewer ------------------------------------------------------------------------------------------------


def test_the_viewer_port_refuses_what_did_not_come_through_the_relay(served):
    import viser

    app, _ = served
    direct = f"ws://127.0.0.1:{app.state.pitch.port}"
    with (
        connect(direct, subprotocols=[f"viser-v{viser.__version__}"], max_size=None) as ws,
        pytest.raises(ConnectionClosed) as closed,
    ):
        while True:
            ws.recv(timeout=10)
    assert closed.value.rcvd.code == 4403
    assert app.state.pitch.viewers == {}  # no scene was built, no match was read for it


def test_the_relay_checks_the_origin_and_logout_closes_its_sockets(served):
    import viser

    _app, server = served
    ws_url = server.url.replace("http://", "ws://") + "/viewer"
    c = logged_in(server.url)
    cookie = f"touchline_session={c.cookies['touchline_session']}"
    protocol = f"viser-v{viser.__version__}"
    with pytest.raises(InvalidStatus) as refused:
        connect(ws_url, subprotocols=[protocol], additional_headers={"Cookie": cookie, "Origin": "http://evil.example"})
    assert refused.value.response.status_code == 403
    host = server.url.removeprefix("http://")
    with connect(
        ws_url,
        subprotocols=[protocol],
        additional_headers={"Cookie": cookie, "Origin": f"http://{host}"},
        max_size=None,
    ) as ws:
        ws.recv(timeout=10)  # the scene arrives
        token = re.search(r'"X-CSRF-Token": "([^"]+)"', c.get("/matches").text).group(1)
        assert c.post("/logout", headers={"X-CSRF-Token": token}).status_code == 303
        with pytest.raises(ConnectionClosed) as closed:
            while True:
                ws.recv(timeout=10)
    assert closed.value.rcvd.code == 4401
    c.close()


def test_a_viewer_closes_when_its_session_expires(db_url, admin_token_for):
    """An open 3D viewer does not keep its session alive: idle past TOUCHLINE_SESSION_IDLE_SECONDS (2 s here),
    the session ends and the viewer's websocket is closed (4401), as the pages would send it to the login."""
    import time

    import viser

    from tests.helpers import LiveServer
    from webapp.app import create_app
    from webapp.settings import Settings

    app = create_app(Settings(database_url=db_url, viewer_port=0, coach_udp_port=-1, session_idle_seconds=2.0))
    admin_token_for(app)
    with LiveServer(app) as server:
        c = logged_in(server.url)
        cookie = f"touchline_session={c.cookies['touchline_session']}"
        host = server.url.removeprefix("http://")
        opened = time.monotonic()
        with connect(
            server.url.replace("http://", "ws://") + "/viewer",
            subprotocols=[f"viser-v{viser.__version__}"],
            additional_headers={"Cookie": cookie, "Origin": f"http://{host}"},
            max_size=None,
        ) as ws:
            ws.recv(timeout=10)  # the scene arrives: the viewer is open
            with pytest.raises(ConnectionClosed) as closed:
                while True:
                    ws.recv(timeout=15)
        assert closed.value.rcvd.code == 4401 and "session has ended" in closed.value.rcvd.reason
        assert time.monotonic() - opened >= 2.0  # not before the session's idle time
        assert c.get("/matches", follow_redirects=False).status_code == 303  # the pages agree: log in again
        c.close()


@pytest.mark.parametrize("trusted", ["", "127.0.0.1"])
def test_forwarded_headers_name_the_client_only_behind_a_configured_proxy(db_url, trusted):
    """`touchline serve` as deployed: 36 wrong logins from 127.0.0.1, each claiming another X-Forwarded-For.
    Unconfigured, the header is not believed: the per-address limit (30) pauses the 31st. Behind a proxy named
    in TOUCHLINE_FORWARDED_ALLOW_IPS, each forwarded address counts on its own."""
    import os

    from tests.helpers import free_port
    from tests.serving import start_server

    port = free_port()
    env = {**os.environ, "TOUCHLINE_DATABASE_URL": db_url, "TOUCHLINE_COACH_UDP_PORT": "-1"}
    env["TOUCHLINE_FORWARDED_ALLOW_IPS"] = trusted
    server = start_server(env, port)
    try:
        with httpx.Client(base_url=f"http://127.0.0.1:{port}", timeout=30) as c:
            token = csrf_of(c)
            codes = [
                c.post(
                    "/login",
                    data={"username": f"guess-{i}", "password": "wrong-password", "csrf_token": token},
                    headers={"X-Forwarded-For": f"10.1.{i // 250}.{i % 250}"},
                ).status_code
                for i in range(36)
            ]
    finally:
        server.terminate()
        server.wait(timeout=30)
    if trusted:
        assert codes == [401] * 36
    else:
        assert codes[:30] == [401] * 30 and codes[30:] == [429] * 6
