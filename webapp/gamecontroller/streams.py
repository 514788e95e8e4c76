"""Which control packets are read: packet numbers per stream, and GameController 3's true data against the
players' delayed data.

GameController 3 sends a monitor that asked ("RGTr" to port 3636) the true game state ("RGTD"); the players'
"RGme" shows some changes late (15 s after a goal, up to 45 s after ready in 2025) and hides the kicking team of
a set play. Each request from a host it already serves cancels that host's true-data sender and starts a new one
at packet number 0 (`game_controller_runtime/src/lib.rs`; `game_controller_net/src/control_message_sender.rs`),
and the sender then runs until GameController 3 stops: so Touchline asks only when no true data has come for a
second, as the SPL's own monitor does, and tells the numbering its own request restarted from a stale packet.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

TRUE_DATA = "RGTD"
ASK_AFTER = 1.0  # s without true data before asking (again)
TRUE_DATA_HOLD = 3.0  # s: while true data came within this, the players' delayed data is not read
RESTART_WINDOW = 2.0  # s after a request in which a low packet number is the restarted sender, not a straggler
RESTART_NUMBERS = 3  # the new sender counts 0, 1, 2, ...: one of these (a lost first packet) starts it


class PacketOrder:
    """Packet numbers (one byte, wrapping) per stream: new, a repeat, a reordered straggler, or a restart.

    A number behind the last one is a straggler, unless three in a row come behind it and count up among
    themselves: then the GameController restarted, and its numbering is taken as the new one. `expect_restart`
    says that a stream's sender restarts at 0 by request: its next low number begins the new numbering at once."""

    def __init__(self, restart_after: int = 3):
        self.last: dict[str, int] = {}
        self.behind: dict[str, list[int]] = {}
        self.restart_after = restart_after
        self.requested: dict[str, float] = {}  # stream -> when a restart was asked for
        self.retired: dict[str, tuple[int, float]] = {}  # stream -> (the old numbering's last, when it ended)

    def expect_restart(self, stream: str, at: float) -> None:
        self.requested[stream] = at

    def accept(self, stream: str, number: int, at: float = 0.0) -> str:
        last = self.last.get(stream)
        asked = self.requested.get(stream)
        if asked is not None and at - asked > RESTART_WINDOW:
            self.requested.pop(stream, None)
            asked = None
        if last is None:
            self.last[stream] = number
            self.requested.pop(stream, None)
            return "new"
        retired = self.retired.get(stream)
        if retired is not None:
            old, ended = retired
            if at - ended > RESTART_WINDOW:
                del self.retired[stream]
            elif (number - old) % 256 <= RESTART_NUMBERS and not 0 <= (number - last) % 256 <= 2 * RESTART_NUMBERS:
                return "stale"  # sent by the old sender before the request cancelled it, and late
        if asked is not None and number < RESTART_NUMBERS:
            self.requested.pop(stream, None)
            self.retired[stream] = (last, at)
            self.last[stream] = number
            self.behind.pop(stream, None)
            return "requested"
        step = (number - last) % 256
        if step == 0:
            return "duplicate"
        if step < 128:
            self.last[stream] = number
            self.behind.pop(stream, None)
            return "new"
        run = self.behind.get(stream, [])
        run = [*run, number] if run and 0 < (number - run[-1]) % 256 < 128 else [number]
        if len(run) >= self.restart_after:
            self.last[stream] = number
            self.behind.pop(stream, None)
            return "restart"
        self.behind[stream] = run
        return "stale"


@dataclass
class TrueDataShare:
    """How much of what was read came as true data, and when to ask for it."""

    last_true: float | None = None  # the newest true data read (the worker)
    heard_true: float | None = None  # the newest true data that arrived (the listener, as it arrives)
    last_request: float | None = None
    read: Counter = field(default_factory=Counter)  # "true" / "delayed" -> packets read

    def heard(self, at: float) -> None:
        """True data arrived: said on arrival, so a worker that is behind does not make the bridge ask again (which
        would restart the numbering of packets still waiting to be read)."""
        self.heard_true = at

    def should_ask(self, now: float) -> bool:
        """No true data for ASK_AFTER seconds, and no request within it either."""
        newest = max((t for t in (self.last_true, self.heard_true) if t is not None), default=None)
        quiet = newest is None or now - newest >= ASK_AFTER
        return quiet and (self.last_request is None or now - self.last_request >= ASK_AFTER)

    def asked(self, now: float) -> None:
        self.last_request = now

    def takes(self, header: str, at: float) -> bool:
        """Whether a control packet is read: true data always; the players' data only while no true data flows."""
        if header == TRUE_DATA:
            self.last_true = at
            self.read["true"] += 1
            return True
        if self.last_true is not None and at - self.last_true < TRUE_DATA_HOLD:
            return False
        self.read["delayed"] += 1
        return True

    def as_dict(self) -> dict:
        total = self.read["true"] + self.read["delayed"]
        return {
            "true_data": self.read["true"],
            "delayed_data": self.read["delayed"],
            "true_share": None if total == 0 else round(self.read["true"] / total, 4),
        }
