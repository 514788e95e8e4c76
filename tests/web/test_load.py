"""A match day at once (issue: no freeze): 200 open live pages, 50 concurrent logins and 50 concurrent token
requests against one server whose store pool is starved on purpose (3 connections), the crowd run from another
process (bench/crowd.py) so that it does not share the server's interpreter.

What must hold is structural, not timed: no connection is ever checked out on the event loop (a full pool then
makes a request wait in a worker thread, never the whole server), nothing answers 500, every login and token
request is answered, and every live page gets the event recorded meanwhile (one shared reader per match).
Health's p95 during the crowd is a figure, reported by bench/pages.py against its goal (100 ms)."""

from __future__ import annotations

import json
import subprocess
import sys
import threading
from pathlib import Path

import pytest
from sqlalchemy import event
from sqlmodel import Session

from tests.helpers import ADMIN_PASSWORD, LiveServer, make_match
from webapp.app import create_app
from webapp.auth import accounts
from webapp.settings import Settings

CROWD = Path(__file__).resolve().parents[2] / "bench" / "crowd.py"


@pytest.mark.store
def test_a_crowd_at_once_freezes_nothing(db_url, admin_token_for, tmp_path):
    app = create_app(
        Settings(
            database_url=db_url,
            viewer_port=-1,
            coach_udp_port=-1,
            sse_poll_seconds=0.2,
            database_pool=3,
            login_attempts_per_address=1000,  # the crowd logs in from one address, as behind a venue's NAT
        )
    )
    token = admin_token_for(app)
    checkouts, on_loop = [0], []
    lock = threading.Lock()
    loop_thread: list[threading.Thread] = []  # the server's: uvicorn runs its event loop in the LiveServer's thread

    @event.listens_for(app.state.engine, "checkout")
    def _watch(*_):
        with lock:
            checkouts[0] += 1
            if threading.current_thread() in loop_thread:
                on_loop.append(threading.current_thread().name)

    with Session(app.state.engine) as session:
        for i in range(50):
            accounts.add_user(session, f"crowd-{i}", ADMIN_PASSWORD)
    with LiveServer(app) as server:
        import httpx

        loop_thread.append(server.thread)

        with httpx.Client(base_url=server.url, headers={"Authorization": f"Bearer {token}"}) as c:
            match = make_match(c, ["h1", "h2"], name="Crowd")
        done = subprocess.run(
            [
                sys.executable,
                str(CROWD),
                "--url",
                server.url,
                "--match",
                str(match["id"]),
                "--token",
                token,
                "--password",
                ADMIN_PASSWORD,
                "--live",
                "200",
                "--logins",
                "50",
                "--tokens",
                "50",
            ],
            capture_output=True,
            text=True,
            timeout=300,
        )
    assert done.returncode == 0, done.stderr[-3000:]
    figures = json.loads(done.stdout)
    print(figures)
    assert on_loop == [], f"{len(on_loop)} of {checkouts[0]} checkouts ran on the event loop"
    assert checkouts[0] > 100  # the crowd did reach the store
    assert figures["answered_500"] == 0, figures
    assert figures["statuses"]["login"] == {"303": 50}, figures
    assert figures["statuses"]["token"] == {"200": 50}, figures
    assert figures["event_recorded"] == 201, figures
    assert figures["pages_got_the_event"] == 200, figures
    assert figures["statuses"]["live"] == {"200": 200}, figures
