"""Shared fixtures: a real SQLite file per test, the real app over HTTP, a live server, and Chromium."""

from __future__ import annotations

import os
import shutil
import time
import uuid
from contextlib import contextmanager
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from tests.helpers import ADMIN_PASSWORD, SOCIETY_AGENTS, LiveServer, make_match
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
    """A match of the thesis's agents (b1-b6, h1-h5) and one opponent, made through the API."""
    return make_match(client, [*SOCIETY_AGENTS, "o1"], name="Final", home_team="B-Human", away_team="HTWK Robots")


@pytest.fixture
def served(db_url, admin_token_for):
    """The app with its 3D viewer (viser on a port of its own) served live, and an admin to log in as."""
    pytest.importorskip("viser")
    app = create_app(Settings(database_url=db_url, viewer_port=0, coach_udp_port=-1))
    admin_token_for(app)
    with LiveServer(app) as server:
        yield app, server


@pytest.fixture
def live_server(app, admin_token):
    with LiveServer(app) as server:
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
