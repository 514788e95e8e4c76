"""Shared fixtures: a real SQLite file per test, the real app over HTTP, a live server, and Chromium."""

from __future__ import annotations

import os
import shutil
import socket
import threading
import time
import uuid
from contextlib import contextmanager
from pathlib import Path

import pytest
import uvicorn
from fastapi.testclient import TestClient

from webapp.app import create_app
from webapp.settings import Settings

CHROMIUM = os.environ.get("TOUCHLINE_CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-gpu",
    "--no-first-run",
]
SHARED_DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data"


POSTGRES = os.environ.get("TOUCHLINE_TEST_POSTGRES")  # set: every test runs on a database of its own there


@contextmanager
def fresh_database(folder: Path):
    """A new, empty match store: a SQLite file in `folder`, or a database of its own on the PostgreSQL server."""
    if not POSTGRES:
        yield f"sqlite:///{folder / 'touchline.db'}"
        return
    from sqlalchemy import create_engine, text
    from sqlalchemy.engine import make_url

    name = f"touchline_test_{uuid.uuid4().hex[:16]}"
    server = create_engine(POSTGRES, isolation_level="AUTOCOMMIT")
    with server.connect() as connection:
        connection.execute(text(f'CREATE DATABASE "{name}"'))
    try:
        yield make_url(POSTGRES).set(database=name).render_as_string(hide_password=False)
    finally:
        for attempt in range(5):  # a server process may still be leaving the database
            try:
                with server.connect() as connection:
                    connection.execute(text(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)'))
                break
            except Exception:
                if attempt == 4:
                    raise
                time.sleep(0.5)
        server.dispose()


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """On PostgreSQL, the tests that open a match store (through `db_url`, or marked `store`) run again; a test
    that opens none runs the same on either server and ran on SQLite already."""
    if not POSTGRES:
        return
    opens = [i for i in items if "db_url" in getattr(i, "fixturenames", ()) or i.get_closest_marker("store")]
    if len(opens) < len(items):
        config.hook.pytest_deselected(items=[i for i in items if i not in opens])
        items[:] = opens


@pytest.fixture
def db_url(tmp_path: Path):
    with fresh_database(tmp_path) as url:
        yield url


@pytest.fixture
def settings(db_url: str) -> Settings:
    return Settings(database_url=db_url, sse_poll_seconds=0.1, viewer_port=-1, coach_udp_port=-1)


@pytest.fixture
def app(settings: Settings):
    return create_app(settings)


ADMIN_PASSWORD = "admin-password-1"


def _make_admin(app) -> str:
    from sqlmodel import Session

    from webapp.auth import accounts
    from webapp.db import upgrade

    upgrade(app.state.settings.database_url)
    with Session(app.state.engine) as session:
        user = accounts.add_user(session, "admin", ADMIN_PASSWORD, admin=True)
        return accounts.create_token(session, "admin-token", user=user)


@pytest.fixture
def admin_token(app) -> str:
    """An admin user (password ADMIN_PASSWORD) and a bearer token with its rights."""
    return _make_admin(app)


@pytest.fixture
def admin_token_for():
    """The same for an app a test makes itself."""
    return _make_admin


@pytest.fixture
def anon(app):
    """The app over HTTP with no credentials."""
    with TestClient(app) as c:
        yield c


@pytest.fixture
def client(app, admin_token):
    """The app over HTTP as an admin (bearer token)."""
    with TestClient(app, headers={"Authorization": f"Bearer {admin_token}"}) as c:
        yield c


def login(page, base_url: str, username: str = "admin", password: str = ADMIN_PASSWORD) -> None:
    page.goto(f"{base_url}/login")
    page.fill("input[name=username]", username)
    page.fill("input[name=password]", password)
    page.click("#login-form button[type=submit]")
    page.wait_for_url(lambda url: "/login" not in url)


@pytest.fixture
def htmx_headers() -> dict[str, str]:
    return {"HX-Request": "true"}


@pytest.fixture
def match(client) -> dict:
    r = client.post("/api/matches", json={"name": "Final", "home_team": "B-Human", "away_team": "HTWK Robots"})
    assert r.status_code == 201, r.text
    m = r.json()
    keys = [f"b{n}" for n in range(1, 7)] + [f"h{n}" for n in range(1, 6)] + ["o1"]
    r = client.post(f"/api/matches/{m['id']}/agents", json={"agents": [{"key": k} for k in keys]})
    assert r.status_code == 201, r.text
    return m


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class LiveServer:
    def __init__(self, app, port: int):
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


@pytest.fixture
def live_server(app, admin_token):
    with LiveServer(app, free_port()) as server:
        server.token = admin_token
        server.headers = {"Authorization": f"Bearer {admin_token}"}
        yield server


@pytest.fixture(scope="session")
def _playwright():
    if not Path(CHROMIUM).exists() or shutil.which(CHROMIUM) is None:
        message = f"Chromium not found at {CHROMIUM}; install it with: apt-get update && apt-get install -y chromium"
        if os.environ.get("CI") == "true":
            pytest.fail(message + " (under CI every browser test must run)")
        pytest.skip(message)
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        yield p


@pytest.fixture(scope="session")
def browser(_playwright):
    browser = _playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True)
    yield browser
    browser.close()


@pytest.fixture
def page(browser, live_server):
    """A browser page, logged in as the admin."""
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    page = context.new_page()
    login(page, live_server.url)
    yield page
    context.close()
