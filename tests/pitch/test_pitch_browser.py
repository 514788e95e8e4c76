"""In Chromium with software WebGL: the match page's 3D view shows the field's green, both team colours, the
white lines."""

import httpx
import numpy as np
import pytest

from tests.conftest import CHROMIUM, CHROMIUM_ARGS, login
from tests.helpers import LiveServer, free_port
from webapp.app import create_app
from webapp.settings import Settings

pytestmark = pytest.mark.browser


def test_the_3d_view_renders_the_pitch(_playwright, db_url, tmp_path, admin_token_for):
    from PIL import Image

    app = create_app(Settings(database_url=db_url, viewer_port=0, coach_udp_port=-1))
    token = admin_token_for(app)
    with LiveServer(app, free_port()) as server:
        h = {"Authorization": f"Bearer {token}"}
        mid = httpx.post(
            f"{server.url}/api/matches", headers=h, json={"name": "m", "home_team": "A", "away_team": "B"}
        ).json()["id"]
        httpx.post(
            f"{server.url}/api/matches/{mid}/agents",
            headers=h,
            json={"agents": [{"key": k} for k in ("b1", "b2", "o1", "o2")]},
        )
        poses = [
            {"agent": a, "t": 0.0, "x": x, "y": y, "theta": 0.0}
            for a, x, y in (("b1", -3000, 0), ("b2", -1000, 800), ("o1", -2000, 500), ("o2", 0, -900))
        ]
        httpx.post(f"{server.url}/api/matches/{mid}/poses", headers=h, json={"poses": poses})
        browser = _playwright.chromium.launch(
            executable_path=CHROMIUM,
            headless=True,
            args=[*CHROMIUM_ARGS, "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"],
        )
        page = browser.new_page(viewport={"width": 1280, "height": 1100})
        login(page, server.url, "admin", "admin-password-1")
        page.goto(f"{server.url}/matches/{mid}")
        frame = page.locator("#pitch-frame")
        frame.scroll_into_view_if_needed()
        assert frame.get_attribute("src") == "/viewer/"  # one origin: the viewer's websocket goes through the app
        page.frame_locator("#pitch-frame").locator("canvas").first.wait_for(timeout=30_000)
        page.wait_for_timeout(6000)
        shot = tmp_path / "pitch.png"
        frame.screenshot(path=str(shot))
        # the match's recording, played in the same viewer
        page.click("#play-recording")
        page.wait_for_timeout(1000)
        assert "playbackPath=" in page.frame("pitch-view").url
        page.frame_locator("#pitch-frame").locator("canvas").first.wait_for(timeout=30_000)
        page.wait_for_timeout(6000)
        replay = tmp_path / "replay.png"
        frame.screenshot(path=str(replay))
        browser.close()
    for image in (shot, replay):
        _check_pitch_pixels(Image.open(image))


def _check_pitch_pixels(image):
    pixels = np.asarray(image.convert("RGB")).reshape(-1, 3).astype(int)
    greens = ((pixels[:, 1] > pixels[:, 0] + 30) & (pixels[:, 1] > pixels[:, 2] + 20)).mean()
    blues = ((pixels[:, 2] > pixels[:, 0] + 60) & (pixels[:, 2] > pixels[:, 1] + 30)).mean()
    reds = ((pixels[:, 0] > pixels[:, 1] + 60) & (pixels[:, 0] > pixels[:, 2] + 60)).mean()
    whites = (pixels.min(axis=1) > 200).mean()
    assert greens > 0.05, "the field's green"
    assert blues > 0.0005 and reds > 0.0005, "both team colours"
    assert whites > 0.001, "the white lines"
