"""A GameController 3 on the network, as its runtime behaves (for tests and the bridge benchmark).

`game_controller_runtime/src/lib.rs` (RoboCup-SPL/GameController3, commit 7d965fa of 2023): control data to the
players twice a second; a valid monitor request ("RGTr" + version 0, 5 bytes) from a host cancels the host's
true-data sender, if any, and starts a new one (`ControlMessageSender::new(host, ..., true)`), which numbers its
packets from 0 (`game_controller_net/src/control_message_sender.rs`), sends at once, then every half second, to
the host's port 3838 (here: `control_port` on loopback). The sender runs until the GameController stops.
"""

from __future__ import annotations

import select
import socket
import threading
import time
from collections.abc import Callable

MONITOR_REQUEST = b"RGTr" + bytes([0])
PERIOD = 0.5


class GC3Runtime:
    """`packet(header, number)` builds the datagram (header b"RGme" to the players, b"RGTD" to monitors)."""

    def __init__(self, control_port: int, packet: Callable[[bytes, int], bytes], players: bool = True):
        self.control_port, self.packet, self.players = control_port, packet, players
        self.monitor = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.monitor.bind(("127.0.0.1", 0))
        self.monitor_port = self.monitor.getsockname()[1]
        self.out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.lock = threading.Lock()
        self.senders: dict[str, list[float]] = {}  # host -> [next packet number, when it is due]
        self.requests = 0
        self.true_sent = 0
        self.players_sent = 0
        self.serving = True  # False: the true-data senders fall silent (a GameController that stopped sending)
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)

    def start(self) -> GC3Runtime:
        self.thread.start()
        return self

    def close(self) -> None:
        self.stop.set()
        self.thread.join(5)
        self.monitor.close()
        self.out.close()

    def send_true(self, host: str) -> None:
        """One true-data packet to `host` now, numbered by its sender."""
        with self.lock:
            number = int(self.senders[host][0])
            self.senders[host][0] = (number + 1) % 256
            self.true_sent += 1
        self.out.sendto(self.packet(b"RGTD", number), (host, self.control_port))

    def _run(self) -> None:
        start = time.monotonic()
        players_due, players_number = start, 0
        while not self.stop.is_set():
            now = time.monotonic()
            due = [players_due] + [s[1] for s in self.senders.values()]
            ready, _, _ = select.select([self.monitor], [], [], max(0.0, min(min(due) - now, 0.05)))
            if ready:
                data, (host, _) = self.monitor.recvfrom(64)
                if data == MONITOR_REQUEST:
                    with self.lock:
                        self.requests += 1
                        self.senders[host] = [0, time.monotonic()]  # a new sender: from 0, at once
            now = time.monotonic()
            if self.players and now >= players_due:
                self.out.sendto(self.packet(b"RGme", players_number), ("127.0.0.1", self.control_port))
                players_number, players_due = (players_number + 1) % 256, players_due + PERIOD
                self.players_sent += 1
            for host, sender in list(self.senders.items()):
                if now >= sender[1]:
                    sender[1] += PERIOD
                    if self.serving:
                        self.send_true(host)
