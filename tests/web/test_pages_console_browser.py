"""In Chromium: every page loads under its content security policy with no console error (a blocked script or
style is one), the 3D viewer and the standalone player included."""

import pytest
from sqlmodel import Session

from tests.conftest import CHROMIUM, CHROMIUM_ARGS, login
from tests.helpers import LiveServer, free_port
from webapp.app import create_app
from webapp.settings import Settings

pytestmark = pytest.mark.browser


def test_no_page_logs_an_error(_playwright, db_url, admin_token_for):
    from webapp.demo import load_demo

    app = create_app(Settings(database_url=db_url, viewer_port=0, coach_udp_port=-1))
    admin_token_for(app)
    with Session(app.state.engine) as session:
        match_id = load_demo(session)[0].id
    pages = [
        "/matches",
        f"/matches/{match_id}",
        f"/matches/{match_id}/setup",
        f"/matches/{match_id}/monitor",
        f"/matches/{match_id}/monitor/coverage",
        f"/matches/{match_id}/console",
        f"/matches/{match_id}/coach-queue",
        f"/matches/{match_id}/coach",
        f"/matches/{match_id}/display",
        "/society",
        "/society/roles",
        "/society/dependencies",
        "/society/scenes",
        "/recognition",
        "/gamecontroller",
        "/docs",
        "/viewer/",
        f"/matches/{match_id}/pitch.viser?player=true",
    ]
    with LiveServer(app, free_port()) as server:
        browser = _playwright.chromium.launch(
            executable_path=CHROMIUM,
            headless=True,
            args=[*CHROMIUM_ARGS, "--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
        )
        try:
            page = browser.new_page(viewport={"width": 1280, "height": 900})
            login(page, server.url)
            problems: list[str] = []
            current = {"path": ""}
            page.on("console", lambda m: m.type == "error" and problems.append(f"{current['path']}: {m.text}"))
            page.on("pageerror", lambda e: problems.append(f"{current['path']}: {e}"))
            for path in pages:
                current["path"] = path
                response = page.goto(f"{server.url}{path}")
                assert response.status == 200, path
                assert response.headers.get("content-security-policy"), f"{path} has no content security policy"
                assert "unsafe-inline" not in response.headers["content-security-policy"]
                page.wait_for_load_state("networkidle")
                if path == "/docs":
                    page.wait_for_selector(
                        ".swagger-ui .info .title", timeout=15_000
                    )  # the explorer rendered the schema
                if path.startswith("/viewer/") or "player=true" in path:
                    page.wait_for_selector("canvas", timeout=30_000)  # viser's client ran
                page.wait_for_timeout(500)
            assert problems == [], "\n".join(p[:300] for p in problems)
        finally:
            browser.close()
