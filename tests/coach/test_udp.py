"""SPL coach datagrams built byte for byte from the struct layouts, and the listener that never stops."""

import asyncio
import socket
import struct
import threading
import time

import pytest

from webapp.coach import udp
from webapp.settings import Settings


def test_version_2_of_2014():
    raw = b"SPLC" + bytes([2, 5]) + b"go left".ljust(40, b"\x00")
    assert len(raw) == 46
    assert udp.parse(raw) == udp.CoachDatagram(2, 5, None, "go left")


def test_version_3_of_2015():
    raw = b"SPLC" + bytes([3, 13, 7]) + b"defend\x00junk".ljust(81, b"\x00")
    assert len(raw) == 88
    assert udp.parse(raw) == udp.CoachDatagram(3, 13, 7, "defend")
    assert udp.build(3, 13, b"defend\x00junk", 7) == raw


@pytest.mark.parametrize(
    ("raw", "kind"),
    [
        (b"", "truncated"),
        (b"SPL", "truncated"),
        (b"XXXX" + bytes([2, 5]) + bytes(40), "header"),
        (b"SPLC" + bytes([9, 5]) + bytes(40), "version"),
        (b"SPLC" + bytes([2, 5]) + bytes(39), "truncated"),
        (b"SPLC" + bytes([3, 5, 1]) + bytes(82), "oversized"),
    ],
)
def test_malformed_datagrams(raw, kind):
    with pytest.raises(udp.Malformed) as info:
        udp.parse(raw)
    assert info.value.kind == kind


def test_the_listener_counts_drops_and_keeps_going():
    received = []

    async def scenario():
        listener = await udp.start("127.0.0.1", 0, lambda m: received.append(m) or "accepted")
        port = listener.port
        sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        for raw in (
            b"garbage",
            udp.build(2, 5, b"first".ljust(40, b"\x00")),
            b"SPLC\x09",
            udp.build(3, 13, b"second".ljust(81, b"\x00"), 1),
        ):
            sender.sendto(raw, ("127.0.0.1", port))
        deadline = time.monotonic() + 5
        while len(received) < 2 and time.monotonic() < deadline:
            await asyncio.sleep(0.02)
        await asyncio.sleep(0.05)
        sender.close()
        listener.transport.close()
        return listener.stats

    stats = _in_a_loop_of_its_own(scenario)
    assert [m.text for m in received] == ["first", "second"]
    assert stats["received"] == 4 and stats["malformed:version"] == 1 and stats["malformed:header"] == 1
    assert stats["accepted"] == 2


def _in_a_loop_of_its_own(scenario):
    """asyncio.run in a thread: the main thread may hold another loop (Playwright's, after a browser test)."""
    out = {}
    thread = threading.Thread(target=lambda: out.setdefault("result", asyncio.run(scenario())))
    thread.start()
    thread.join(30)
    return out["result"]


def test_struct_layouts_match_the_gamecontroller():
    assert udp.LAYOUTS[2].size == struct.calcsize("<4sBB40s") == 46
    assert udp.LAYOUTS[3].size == struct.calcsize("<4sBBB81s") == 88


RECEIVE_BUFFER = Settings.model_fields["coach_udp_buffer"].default  # TOUCHLINE_COACH_UDP_BUFFER


def test_a_burst_of_a_thousand_datagrams_is_received_whole():
    received = []

    def slow_store(message):  # the store takes its time; the burst waits in the socket's receive buffer
        time.sleep(0.002)
        received.append(message)
        return "accepted"

    async def scenario():
        listener = await udp.start("127.0.0.1", 0, slow_store, receive_buffer=RECEIVE_BUFFER)
        sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        for i in range(1000):
            sender.sendto(
                udp.build(3, 13, f"message {i}".encode().ljust(81, b"\x00"), i % 256), ("127.0.0.1", listener.port)
            )
        deadline = time.monotonic() + 30
        while len(received) < 1000 and time.monotonic() < deadline:
            await asyncio.sleep(0.05)
        sender.close()
        listener.transport.close()
        return listener.stats

    stats = _in_a_loop_of_its_own(scenario)
    assert stats["received"] == 1000 and len(received) == 1000
    assert sorted(int(m.text.split()[1]) for m in received) == list(range(1000))


@pytest.mark.parametrize(("rule_set", "taken", "refused"), [("thesis", 3, 2), ("spl-2014", 2, 3)])
def test_a_match_takes_the_coach_message_version_of_its_gamecontrollers_year(db_url, rule_set, taken, refused):
    """shared/design/gamecontroller.md: the 2015 GameController takes coach messages of version 3 only (88 bytes);
    the 2014 one took version 2 (SPLCoachMessage.h of each). The other version is counted and dropped, unstored."""
    from fastapi.testclient import TestClient

    from tests.helpers import SOCIETY_AGENTS, make_match
    from webapp.app import coach_delivery, create_app

    settings = Settings(database_url=db_url, viewer_port=-1, coach_udp_port=-1, spl_teams="5:home,13:away")
    app = create_app(settings)
    with TestClient(app) as client:
        from tests.conftest import _make_admin

        client.headers["Authorization"] = f"Bearer {_make_admin(app)}"
        match = make_match(client, [*SOCIETY_AGENTS, "o1"], rule_set=rule_set)
        assert client.patch(f"/api/matches/{match['id']}", json={"status": "live"}).status_code == 200
        deliver = coach_delivery(app)
        assert deliver(udp.CoachDatagram(refused, 5, 1, "go left")) == f"wrong version {refused}"
        assert deliver(udp.CoachDatagram(taken, 5, 2, "go left")) == "accepted"
        messages = client.get(f"/api/matches/{match['id']}/coach-messages").json()
        assert [m["text"] for m in messages] == ["go left"]
