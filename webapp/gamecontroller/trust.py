"""Who speaks for the GameController, and what a packet may bring: the bridge's two guards.

`Trust` decides which addresses are heard at all; `implausible` refuses a packet from a heard address whose view
no match can have (spoofed or replayed data on the field network).
"""

from __future__ import annotations

import ipaddress
import logging
import socket
from collections import Counter

from webapp.gamecontroller.mapping import View

log = logging.getLogger("touchline.gamecontroller")
MERCY_DIFFERENCE = 10  # SPL rules: a game ends when one team leads by 10 goals, so no score differs by more


class Trust:
    """Which addresses speak for the GameController: TOUCHLINE_GC_NETWORK when set, else TOUCHLINE_GC_ADDRESS,
    else the first address that sent control data of the match's teams (and only it, from then on). Anyone
    else on the field network is counted and shown, never heard."""

    def __init__(self, address: str, network: str):
        self.network = ipaddress.ip_network(network, strict=False) if network else None
        self.address = _resolved(address) if address and self.network is None else None
        self.first: str | None = None
        self.refused: Counter = Counter()  # address -> datagrams not taken

    @property
    def rule(self) -> str:
        if self.network is not None:
            return f"the network {self.network}"
        if self.address is not None:
            return f"the address {self.address}"
        return f"the first GameController heard ({self.first})" if self.first else "the first GameController heard"

    def admits(self, host: str) -> bool:
        if self.network is not None:
            try:
                return ipaddress.ip_address(host) in self.network
            except ValueError:
                return False
        if self.address is not None:
            return host == self.address
        return self.first is None or host == self.first

    def heard(self, host: str) -> None:
        """A control packet of the match's teams came from `host`: without a configured address, it is the one."""
        if self.network is None and self.address is None and self.first is None:
            self.first = host
            log.info("the GameController is at %s: only it is heard from now on", host)


def _resolved(address: str) -> str:
    try:
        return socket.gethostbyname(address)
    except OSError:
        return address


def implausible(view: View, new: View, limit: float, half: float, elapsed: float | None, fresh: bool) -> str | None:
    """Why the view a packet brings cannot be the match's (None: it can): past the rule set's end; match time
    moved by more than a half beyond the wall time since the last packet adopted (no clock runs faster than
    the wall; a half is the most a stopped or replayed clock can make up at once); more than one goal at once
    (or, on a first sight, a score no game reaches). Such a packet is refused, counted and shown, never adopted."""
    if new.t > limit:
        return "past the end of the match"
    if elapsed is not None and new.t - view.t > elapsed + half:
        return "a jump of match time"
    scores = [new.scores.get(side, 0) for side in ("home", "away")]
    if fresh:
        if abs(scores[0] - scores[1]) > MERCY_DIFFERENCE:
            return "a score no game reaches"
    elif any(new.scores.get(side, 0) - view.scores.get(side, 0) > 1 for side in ("home", "away")):
        return "more than one goal at once"
    return None
