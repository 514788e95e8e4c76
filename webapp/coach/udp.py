"""The SPL coach message over UDP, received as the GameController did (SPLCoachMessage.h).

Version 2 (2014): "SPLC", version, team, 40 message bytes. Version 3 (2015): "SPLC", version, team, sequence,
81 message bytes. The text ends at its first NUL. Malformed, truncated or wrong-version datagrams are counted,
logged and dropped; they never stop the listener, and the store is written off the event loop.
"""

from __future__ import annotations

import asyncio
import logging
import socket
import struct
from collections import Counter
from dataclasses import dataclass

log = logging.getLogger("touchline.coach.udp")

HEADER = b"SPLC"
LAYOUTS = {
    2: struct.Struct("<4sBB40s"),  # header, version, team, message
    3: struct.Struct("<4sBBB81s"),  # header, version, team, sequence, message
}


def _log_failure(future: asyncio.Future) -> None:
    if future.exception() is not None:
        log.error("coach datagram not stored: %s", future.exception())


class Malformed(ValueError):
    def __init__(self, kind: str, detail: str):
        super().__init__(detail)
        self.kind = kind


@dataclass(frozen=True)
class CoachDatagram:
    version: int
    team: int
    sequence: int | None
    text: str


def parse(datagram: bytes) -> CoachDatagram:
    if len(datagram) < 5:
        raise Malformed("truncated", f"{len(datagram)} bytes: too short for a header and a version")
    if datagram[:4] != HEADER:
        raise Malformed("header", f"header {datagram[:4]!r}, not {HEADER!r}")
    version = datagram[4]
    layout = LAYOUTS.get(version)
    if layout is None:
        raise Malformed("version", f"version {version}; known: {', '.join(map(str, LAYOUTS))}")
    if len(datagram) != layout.size:
        kind = "truncated" if len(datagram) < layout.size else "oversized"
        raise Malformed(kind, f"{len(datagram)} bytes; version {version} has {layout.size}")
    fields = layout.unpack(datagram)
    if version == 2:
        _, _, team, raw = fields
        sequence = None
    else:
        _, _, team, sequence, raw = fields
    text = raw.split(b"\x00", 1)[0].decode("utf-8", errors="replace")
    return CoachDatagram(version, team, sequence, text)


def build(version: int, team: int, text: bytes, sequence: int = 0) -> bytes:
    """A datagram as a coach robot sends it (for tests and tools)."""
    if version == 2:
        return LAYOUTS[2].pack(HEADER, 2, team, text)
    return LAYOUTS[3].pack(HEADER, 3, team, sequence, text)


class CoachListener(asyncio.DatagramProtocol):
    """Counts and hands each good datagram to `deliver` (called in a worker thread)."""

    def __init__(self, deliver):
        self.deliver = deliver
        self.stats: Counter = Counter()
        self.transport = None

    def connection_made(self, transport) -> None:
        self.transport = transport

    def datagram_received(self, data: bytes, addr) -> None:
        self.stats["received"] += 1
        try:
            message = parse(data)
        except Malformed as exc:
            self.stats[f"malformed:{exc.kind}"] += 1
            log.warning("dropped a coach datagram from %s: %s", addr, exc)
            return
        loop = asyncio.get_running_loop()
        future = loop.run_in_executor(None, self._deliver, message)
        future.add_done_callback(_log_failure)

    def _deliver(self, message: CoachDatagram) -> None:
        try:
            outcome = self.deliver(message)
            self.stats[outcome or "accepted"] += 1
        except Exception as exc:  # noqa: BLE001  a bad datagram's consequences never stop the listener
            self.stats["failed"] += 1
            log.error("coach datagram not stored: %s", exc)

    @property
    def port(self) -> int | None:
        return self.transport.get_extra_info("sockname")[1] if self.transport else None


def bind_udp(host: str, port: int, receive_buffer: int = 4 << 20, reuse: bool = False) -> socket.socket:
    """A bound datagram socket with a receive buffer large enough for bursts; `reuse` shares the port with a
    GameController on the same machine (SO_REUSEADDR)."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        if reuse:
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:  # past the kernel's cap (net.core.rmem_max) where the process may (root): a burst must fit
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUFFORCE, receive_buffer)  # type: ignore[attr-defined]  # Linux only
        except (AttributeError, PermissionError):
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, receive_buffer)
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_BROADCAST, 1)
        sock.bind((host, port))
        sock.setblocking(False)
    except OSError:
        sock.close()
        raise
    return sock


async def start(host: str, port: int, deliver, receive_buffer: int = 4 << 20) -> CoachListener | None:
    loop = asyncio.get_running_loop()
    try:
        sock = bind_udp(host, port, receive_buffer)
        _, protocol = await loop.create_datagram_endpoint(lambda: CoachListener(deliver), sock=sock)
    except OSError as exc:
        log.error("the coach listener could not bind %s:%s: %s", host, port, exc)
        return None
    return protocol
