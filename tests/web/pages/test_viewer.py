"""The 3D viewer through the dashboard's own origin: the page and the relayed websocket need the login."""

import re
from pathlib import Path

import httpx
import pytest
from websockets.exceptions import InvalidStatus
from websockets.sync.client import connect

from tests.conftest import ADMIN_PASSWORD, LiveServer, _free_port
from webapp.app import create_app
from webapp.settings import Settings

viser = pytest.importorskip("viser")


@pytest.fixture
def served(db_url, admin_token_for):
    app = create_app(Settings(database_url=db_url, viewer_port=0, coach_udp_port=-1))
    admin_token_for(app)
    with LiveServer(app, _free_port()) as server:
        yield app, server


def _logged_in(url: str) -> httpx.Client:
    c = httpx.Client(base_url=url)
    token = re.search(r'name="csrf_token" value="([^"]+)"', c.get("/login").text).group(1)
    r = c.post("/login", data={"username": "admin", "password": ADMIN_PASSWORD, "csrf_token": token, "next": "/matches"})
    assert r.status_code in (200, 303)
    return c


def test_the_viewer_page_needs_the_login(served):
    app, server = served
    anonymous = httpx.get(f"{server.url}/viewer/", follow_redirects=False)
    assert anonymous.status_code in (302, 303) and "/login" in anonymous.headers["location"]
    c = _logged_in(server.url)
    page = c.get("/viewer/")
    c.close()
    assert page.status_code == 200 and page.headers["content-type"].startswith("text/html")
    assert page.content == (Path(viser.__file__).parent / "client" / "build" / "index.html").read_bytes()
    assert "frame-ancestors 'none'" not in page.headers.get("content-security-policy", "")


def test_the_websocket_is_relayed_for_a_signed_in_viewer_only(served):
    app, server = served
    ws_url = server.url.replace("http://", "ws://") + "/viewer"
    protocol = f"viser-v{viser.__version__}"
    with pytest.raises(InvalidStatus) as refused:
        connect(ws_url, subprotocols=[protocol])
    assert refused.value.response.status_code == 403
    c = _logged_in(server.url)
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
