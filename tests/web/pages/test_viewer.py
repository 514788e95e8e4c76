"""The 3D viewer through the dashboard's own origin: the page and the relayed websocket need the login; viewers
through the relay get scenes of their own, and a closed one is released."""

import re
from pathlib import Path

import httpx
import pytest
from websockets.exceptions import InvalidStatus
from websockets.sync.client import connect

from tests.helpers import logged_in
from webapp.pitch.client_page import with_nonce

viser = pytest.importorskip("viser")


def test_the_viewer_page_needs_the_login(served):
    _app, server = served
    anonymous = httpx.get(f"{server.url}/viewer/", follow_redirects=False)
    assert anonymous.status_code in (302, 303) and "/login" in anonymous.headers["location"]
    c = logged_in(server.url)
    page = c.get("/viewer/")
    c.close()
    assert page.status_code == 200 and page.headers["content-type"].startswith("text/html")
    policy = page.headers["content-security-policy"]
    nonce = re.search(r"'nonce-([^']+)'", policy).group(1)
    original = (Path(viser.__file__).parent / "client" / "build" / "index.html").read_text(encoding="utf-8")
    assert page.text == with_nonce(original, nonce)  # viser's own page, its loader under this answer's nonce
    assert page.text.replace(nonce, "").count("nonce") == original.count("nonce") + 4
    assert "frame-ancestors 'self'" in policy and "unsafe-inline" not in policy


def test_the_websocket_is_relayed_for_a_signed_in_viewer_only(served):
    _app, server = served
    ws_url = server.url.replace("http://", "ws://") + "/viewer"
    protocol = f"viser-v{viser.__version__}"
    with pytest.raises(InvalidStatus) as refused:
        connect(ws_url, subprotocols=[protocol])
    assert refused.value.response.status_code == 403
    c = logged_in(server.url)
    cookie = f"touchline_session={c.cookies['touchline_session']}"
    c.close()
    with connect(ws_url, subprotocols=[protocol], additional_headers={"Cookie": cookie}, max_size=None) as ws:
        assert ws.subprotocol == protocol
        messages = [ws.recv(timeout=10)]  # viser's scene and panel, through the relay
        try:
            while True:
                messages.append(ws.recv(timeout=2))
        except TimeoutError:
            pass
        assert all(isinstance(m, bytes) for m in messages) and sum(map(len, messages)) > 100
        # viser counts a client as a viewer once it reports its camera; the browser test (tests/pitch) shows
        # that way through the relay: the robots it finds in the pixels are drawn only for a registered viewer


def _camera_message() -> bytes:
    """What a browser's viser client sends first: its camera; viser counts the client as a viewer from then on."""
    import msgspec

    return msgspec.msgpack.encode(
        {
            "type": "ViewerCameraMessage",
            "wxyz": [1.0, 0.0, 0.0, 0.0],
            "position": [0.0, -8.0, 6.0],
            "fov": 1.0,
            "near": 0.01,
            "far": 100.0,
            "image_height": 480,
            "image_width": 640,
            "look_at": [0.0, 0.0, 0.0],
            "up_direction": [0.0, 0.0, 1.0],
        }
    )


def _wait_for(condition, seconds: float = 10.0) -> None:
    import time

    deadline = time.monotonic() + seconds
    while not condition():
        assert time.monotonic() < deadline, "timed out"
        time.sleep(0.05)


def test_two_viewers_watch_different_matches_and_a_closed_one_is_released(served):
    app, server = served
    c = logged_in(server.url)
    csrf = re.search(r'"X-CSRF-Token": "([^"]+)"', c.get("/matches").text).group(1)
    ids = []
    for name, agents in (("first", ("b1", "o1")), ("second", ("b1", "b2", "b3", "o1"))):
        mid = c.post(
            "/api/matches", json={"name": name, "home_team": "A", "away_team": "B"}, headers={"X-CSRF-Token": csrf}
        ).json()["id"]
        c.post(
            f"/api/matches/{mid}/agents", json={"agents": [{"key": k} for k in agents]}, headers={"X-CSRF-Token": csrf}
        )
        c.post(
            f"/api/matches/{mid}/poses",
            headers={"X-CSRF-Token": csrf},
            json={
                "poses": [{"agent": a, "t": 0.0, "x": 500.0 * i, "y": 0.0, "theta": 0.0} for i, a in enumerate(agents)]
            },
        )
        ids.append(mid)
    cookie = f"touchline_session={c.cookies['touchline_session']}"
    c.close()
    ws_url = server.url.replace("http://", "ws://") + "/viewer"
    protocol = f"viser-v{viser.__version__}"
    pitch = app.state.pitch
    sockets = [
        connect(ws_url, subprotocols=[protocol], additional_headers={"Cookie": cookie}, max_size=None) for _ in range(2)
    ]
    for ws in sockets:
        ws.send(_camera_message())
    _wait_for(lambda: len(pitch.viewers) == 2)
    first, second = pitch.viewers.values()
    assert first.scene is not None and first.match_id == ids[1]  # the newest match opens first
    first.match.value = next(o for o in first.match.options if o.startswith(f"{ids[0]}:"))
    _wait_for(lambda: first.match_id == ids[0])
    assert second.match_id == ids[1]  # one viewer's choice leaves the other's scene alone
    assert first.scene.teams["home"] == ["b1"] and second.scene.teams["home"] == ["b1", "b2", "b3"]
    before = dict(pitch.viewers)
    sockets[0].close()
    _wait_for(lambda: len(pitch.viewers) == 1)
    (gone,) = [v for k, v in before.items() if k not in pitch.viewers]
    (kept,) = pitch.viewers.values()
    assert gone.stop.is_set() and not kept.stop.is_set()  # the closed viewer's playback thread ends
    gone.thread.join(timeout=5)
    assert not gone.thread.is_alive()
    sockets[1].close()
