"""The bridge's ears, on the event loop: the sockets, parsing and counting each datagram, handing it over.

Control data in on port 3838 ("RGme" of 2015 and GC 3, "RGTD" true data, 2015 return data "RGrt" v2), status data
in on 3940 (GC 3 forwards every robot's status message to monitors, behind the sender's address), monitor
requests out ("RGTr" to 3636) whenever no true data has come for a second. Sockets bind with SO_REUSEADDR, so the
bridge runs beside a GameController on one machine. Nothing here touches the store.
"""

from __future__ import annotations

import asyncio
import functools
import logging
import queue
import socket
import time

from webapp.agents import robot_key
from webapp.coach import udp
from webapp.gamecontroller import packets as pk
from webapp.gamecontroller.linkstats import LinkStats
from webapp.gamecontroller.streams import ASK_AFTER, TRUE_DATA, PacketOrder
from webapp.gamecontroller.trust import Trust
from webapp.settings import Settings

log = logging.getLogger("touchline.gamecontroller")
REQUEST_CHECK = 0.25  # s between looks at whether true data has stopped


class Listener:
    def __init__(self, settings: Settings, sides: dict[int, str], stats: LinkStats, order: PacketOrder):
        self.settings, self.sides, self.stats, self.order = settings, sides, stats, order
        self.trust = Trust(settings.gc_address, settings.gc_network)
        self.inbox: queue.Queue = queue.Queue(maxsize=200_000)
        self.transports: list = []
        self.control_port: int | None = None
        self.status_port: int | None = None
        self.sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.requests: asyncio.Task | None = None
        self.warned: set[str] = set()

    async def start(self) -> None:
        """Bind the listeners (and ask for monitor data when the GameController's address is known)."""
        loop = asyncio.get_running_loop()
        s = self.settings
        if not self.sides:
            log.warning(
                "no SPL team numbers (TOUCHLINE_SPL_TEAMS, e.g. '5:home,13:away'): every packet counts as foreign"
            )
        for port, handler, name in (
            (s.gc_control_port, self._control_datagram, "control"),
            (s.gc_status_port, self._status_datagram, "status"),
        ):
            if port < 0:
                continue
            try:
                sock = udp.bind_udp(s.gc_host, port, s.gc_receive_buffer, reuse=True)
            except OSError as exc:
                log.error("the GameController %s listener could not bind %s:%s: %s", name, s.gc_host, port, exc)
                continue
            transport, _ = await loop.create_datagram_endpoint(functools.partial(_Protocol, handler), sock=sock)
            self.transports.append(transport)
            bound = transport.get_extra_info("sockname")[1]
            if name == "control":
                self.control_port = bound
            else:
                self.status_port = bound
            log.info("GameController %s data on %s:%s", name, s.gc_host, bound)
        if (
            s.gc_address
            and s.coach_udp_port == s.gc_coach_port
            and s.coach_udp_host in ("127.0.0.1", "0.0.0.0", s.gc_address)
        ):
            log.warning(
                "Touchline's coach listener uses port %s, the GameController's coach port: move it "
                "(TOUCHLINE_COACH_UDP_PORT) "
                "or turn it off (-1) when the GameController runs on this machine",
                s.coach_udp_port,
            )
        if s.gc_address and s.gc_status_port >= 0:
            self.requests = asyncio.create_task(self._ask_for_monitor_data())

    async def close(self) -> None:
        if self.requests is not None:
            self.requests.cancel()
        for transport in self.transports:
            transport.close()

    def ask(self, now: float) -> None:
        """One monitor request: GC 3 (re)starts its true-data sender for this host, numbered from 0."""
        share = self.stats.true_data
        try:
            self.sender.sendto(pk.MONITOR_REQUEST, (self.settings.gc_address, self.settings.gc_monitor_port))
        except OSError as exc:
            self.stats.counts["monitor request failed"] += 1
            if "monitor-request" not in self.warned:
                self.warned.add("monitor-request")
                log.warning("cannot ask the GameController at %s for monitor data: %s", self.settings.gc_address, exc)
            share.asked(now)
            return
        self.stats.counts["monitor requests"] += 1
        share.asked(now)
        self.order.expect_restart(TRUE_DATA, now)

    async def _ask_for_monitor_data(self) -> None:
        """Ask when no true data has come for ASK_AFTER seconds (as the SPL's monitor does): asking while it flows
        would restart GC 3's sender each time, and its numbering with it."""
        while True:
            now = time.monotonic()
            if self.stats.true_data.should_ask(now):
                self.ask(now)
            await asyncio.sleep(min(REQUEST_CHECK, ASK_AFTER))

    def _untrusted(self, addr) -> bool:
        host = addr[0] if addr else ""
        if self.trust.admits(host):
            return False
        self.stats.counts["refused: not the GameController's address"] += 1
        if len(self.trust.refused) < 1000 or host in self.trust.refused:
            self.trust.refused[host] += 1
        return True

    def _control_datagram(self, data: bytes, addr) -> None:
        now = time.monotonic()
        self.stats.counts["control datagrams"] += 1
        if self._untrusted(addr):
            return
        try:
            if pk.is_vrc(data):
                self.stats.counts["Visual Referee Challenge messages"] += 1
                return
            if data[:4] == pk.STATUS_HEADER:
                ret = pk.parse_return(data)
                side = self.sides.get(ret.team)
                if side is None:
                    self.stats.counts["foreign"] += 1
                elif 1 <= ret.player <= 20:
                    self.stats.alive[f"{robot_key(side, ret.player)} {ret.message}"] += 1
                return
            packet = pk.parse_control(data)
        except pk.Malformed as exc:
            self.stats.malformed_datagram("control", exc, addr)
            return
        if {t.number for t in packet.teams} <= self.sides.keys():
            self.trust.heard(addr[0] if addr else "")
        if packet.header == TRUE_DATA:
            self.stats.true_data.heard(now)
        self._hand_over(("control", packet, now))

    def _status_datagram(self, data: bytes, addr) -> None:
        now = time.monotonic()
        self.stats.counts["status datagrams"] += 1
        # GC 3 forwards the robots' status messages itself: they come from its address, like its control data
        if self.trust.first is None and self.trust.address is None and self.trust.network is None:
            self.stats.counts["status: before the GameController is known"] += 1
            return
        if self._untrusted(addr):
            return
        if pk.is_vrc(data, 4):  # forwarded behind the sender's address like a status message
            self.stats.counts["Visual Referee Challenge messages"] += 1
            return
        try:
            message = pk.parse_status(data)
        except pk.Malformed as exc:
            self.stats.malformed_datagram("status", exc, addr)
            return
        self.stats.status_rate.tick(now)
        self._hand_over(("status", message, now))

    def _hand_over(self, item) -> None:
        try:
            self.inbox.put_nowait(item)
        except queue.Full:
            self.stats.counts["dropped: worker behind"] += 1


class _Protocol(asyncio.DatagramProtocol):
    def __init__(self, handler):
        self.handler = handler

    def datagram_received(self, data: bytes, addr) -> None:
        try:
            self.handler(data, addr)
        except Exception:  # a datagram never stops a listener
            log.exception("a GameController datagram from %s could not be read", addr)
