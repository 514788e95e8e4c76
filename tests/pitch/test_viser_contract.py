"""The one place the product reaches inside viser: the viewer's gate (webapp/pitch/service.py, PitchService._screen)
reads a websocket's handshake through viser's transport, which viser has no public API for. viser is pinned to the
minor range tested here (pyproject.toml); this test fails when an update moves what the gate reads."""

import threading

import pytest
from websockets.sync.client import connect

from tests.helpers import free_port

viser = pytest.importorskip("viser")


def test_the_transport_tells_each_connection_its_handshake_headers():
    server = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    seen: dict[str, str] = {}
    arrived = threading.Event()
    try:
        transport = server._websock_server  # what the gate hooks: viser's websocket server

        async def screen(handle) -> None:
            connection = transport._live_connections.get(handle.client_id)
            seen["header"] = connection.request.headers.get("X-Touchline-Relay", "")
            arrived.set()

        transport.on_client_connect(screen)
        url = f"ws://127.0.0.1:{server.get_port()}"
        with connect(url, subprotocols=[f"viser-v{viser.__version__}"], additional_headers={"X-Touchline-Relay": "s3"}):
            assert arrived.wait(10), "viser's transport never called the connect hook"
    finally:
        server.stop()
    assert seen == {"header": "s3"}


def test_viser_is_within_the_pinned_minor_range():
    from importlib.metadata import version

    major, minor = (int(x) for x in version("viser").split(".")[:2])
    assert (major, minor) == (1, 1), "viser moved past the tested range: rerun this contract, then widen the pin"


def test_a_recordings_server_lets_no_websocket_read_its_scene():
    """The temporary server a `.viser` recording is built on closes every websocket at its handshake (4403),
    before any of the scene is sent: a local process that finds its port reads nothing of the match."""
    from websockets.exceptions import ConnectionClosed

    from webapp.pitch.service import closed_server

    server = closed_server(viser)
    try:
        server.scene.add_box("/match/secret-robot", dimensions=(1, 1, 1))
        url = f"ws://127.0.0.1:{server.get_port()}"
        received: list[bytes] = []
        with (
            connect(url, subprotocols=[f"viser-v{viser.__version__}"]) as ws,
            pytest.raises(ConnectionClosed) as closed,
        ):
            while True:
                received.append(ws.recv(timeout=10))
        assert closed.value.rcvd is not None and closed.value.rcvd.code == 4403
        assert received == []  # not one message: the scene, the GUI and the theme stay unsent
    finally:
        server.stop()
