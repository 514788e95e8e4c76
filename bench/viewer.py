"""The 3D view as a person waits for it: `touchline serve` with a real half (B-Human vs HTWK Robots, finished),
Chromium with software WebGL, as the tests run it.

Figures: a real half's `.viser` recording asked for the moment the server answers (it may still be being built
ahead: the wait a request has then), and asked again once built (goal: ready in at most 1 s); the viewer's panel
(its match, time slider and markers) ready after opening `/viewer/` in a new tab (goal: at most 2 s), against
the matches page opened the same way by the same browser in the same run.
Run: `.venv/bin/python bench/viewer.py`.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import httpx
from sqlmodel import Session

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from ingest import free_port
from pitch import import_half
from report import write_result

from tests.serving import start_server

PASSWORD = "bench-password-1"
CHROMIUM = os.environ.get("TOUCHLINE_CHROMIUM", "/usr/bin/chromium")
ARGS = [
    "--no-sandbox",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--ignore-gpu-blocklist",
]


def build(url: str, rows: int | None) -> int:
    """The real half as a finished match (bench/pitch.py's), and an admin to log in as."""
    from webapp.auth import accounts
    from webapp.db import make_engine

    match_id = import_half(url, rows)
    engine = make_engine(url)
    with Session(engine) as session:
        accounts.add_user(session, "bench", PASSWORD, admin=True)
    engine.dispose()
    return match_id


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="times the viewer is opened")
    parser.add_argument("--rows", type=int, default=None, help="status messages of the half (default: all)")
    args = parser.parse_args()
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as tmp:
        url = f"sqlite:///{tmp}/viewer.db"
        match_id = build(url, args.rows)
        port = free_port()
        env = {**os.environ, "TOUCHLINE_DATABASE_URL": url, "TOUCHLINE_COACH_UDP_PORT": "-1"}
        env["TOUCHLINE_VIEWER_PORT"] = "0"
        server = start_server(env, port)
        base = f"http://127.0.0.1:{port}"
        try:
            with httpx.Client(base_url=base, timeout=120) as c:
                token = c.get("/login").text.split('name="csrf_token" value="')[1].split('"')[0]
                c.post("/login", data={"username": "bench", "password": PASSWORD, "csrf_token": token})
                start = time.perf_counter()
                first = c.get(f"/matches/{match_id}/pitch.viser")
                first_s = time.perf_counter() - start
                again = []
                for _ in range(3):
                    start = time.perf_counter()
                    c.get(f"/matches/{match_id}/pitch.viser")
                    again.append(time.perf_counter() - start)
            assert first.status_code == 200, first.status_code
            with sync_playwright() as p:
                browser = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=ARGS)
                context = browser.new_context(viewport={"width": 1280, "height": 900})
                page = context.new_page()
                page.goto(f"{base}/login")
                page.fill("input[name=username]", "bench")
                page.fill("input[name=password]", PASSWORD)
                page.click("#login-form button[type=submit]")
                page.wait_for_url(lambda u: "/login" not in u)
                page.close()
                panel, empty = [], []
                for _ in range(args.repeats):  # each opening in a tab of its own, as a person opens a link
                    page = context.new_page()
                    start = time.perf_counter()
                    page.goto(f"{base}/matches")
                    page.locator("main").first.wait_for()
                    empty.append(time.perf_counter() - start)
                    page.close()
                    page = context.new_page()
                    start = time.perf_counter()
                    page.goto(f"{base}/viewer/")
                    page.get_by_text("Markers").first.wait_for(timeout=60_000)
                    page.get_by_text("Match time (s)").first.wait_for(timeout=60_000)
                    panel.append(time.perf_counter() - start)
                    page.close()
                browser.close()
        finally:
            server.terminate()
            server.wait(timeout=30)
    served = statistics.median(again)
    result = {
        "poses": args.rows or "all",
        "recording_bytes": len(first.content),
        "recording_first_ask_s": first_s,
        "recording_once_built_s": served,
        "goal_recording_s": 1.0,
        "panel_s_median": statistics.median(panel),
        "panel_s_max": max(panel),
        "empty_page_s_median": statistics.median(empty),
        "panel_over_empty_page": statistics.median(panel) / statistics.median(empty),
        "goal_panel_s": 2.0,
    }
    print(
        f"a real half's recording ({len(first.content) / 1e6:.2f} MB): asked the moment the server answers "
        f"{first_s:.2f} s (built ahead meanwhile, or waited for), once built {served * 1000:.1f} ms "
        f"(goal: ready in at most 1 s: {'met' if served <= 1.0 else 'MISSED'})"
    )
    print(
        f"the viewer's panel ready after opening /viewer/: median {result['panel_s_median']:.2f} s, max "
        f"{result['panel_s_max']:.2f} s over {args.repeats} openings, {result['panel_over_empty_page']:.1f}x the "
        f"matches page ({result['empty_page_s_median'] * 1000:.0f} ms) (goal at most 2 s: "
        f"{'met' if result['panel_s_median'] <= 2.0 else 'MISSED'})"
    )
    write_result("viewer", result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
