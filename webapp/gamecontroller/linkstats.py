"""What the link page shows of the field network: versions, rates, ages, drops by kind, robots reporting."""

from __future__ import annotations

import logging
import threading
from collections import Counter

from webapp.gamecontroller import packets as pk
from webapp.gamecontroller.streams import TrueDataShare
from webapp.gamecontroller.versions import era

log = logging.getLogger("touchline.gamecontroller")


class RateMeter:
    """Events per second over the last `window` seconds, counted per whole second (safe across threads)."""

    def __init__(self, window: int = 10):
        self.window = window
        self.counts: Counter = Counter()
        self.lock = threading.Lock()

    def tick(self, now: float) -> None:
        second = int(now)
        with self.lock:
            self.counts[second] += 1
            if len(self.counts) > self.window + 2:
                for old in [s for s in self.counts if s < second - self.window]:
                    del self.counts[old]

    def rate(self, now: float) -> float:
        with self.lock:
            total = sum(c for s, c in self.counts.items() if now - s <= self.window)
        return round(total / self.window, 1)


class LinkStats:
    """What the link page shows: versions, rates, ages, drops by kind, robots reporting."""

    def __init__(self):
        self.counts: Counter = Counter()
        self.malformed: Counter = Counter()
        self.versions: Counter = Counter()
        self.alive: Counter = Counter()
        self.control_rate = RateMeter()
        self.status_rate = RateMeter()
        self.last_control: float | None = None
        self.last_version: int | None = None
        self.last_header: str | None = None
        self.robots: dict[str, dict] = {}
        self.true_data = TrueDataShare()
        self.rule_set: str | None = None  # the rule set of the match the packets feed
        # the teams' team messages left, as the last control data said, against the rule set's budget
        self.budgets: dict[str, int] = {}
        self.budget: dict[str, float] = {}  # messageBudget, messagesPerExtraMinute of the rule set
        self.stopped: bool | None = None  # the HSL's: play stopped, as the last control data said
        self.division: str | None = None  # the HSL's: the division its competitionType names
        self.lock = threading.Lock()

    def malformed_datagram(self, where: str, exc: pk.Malformed, addr) -> None:
        key = f"{where}:{exc.kind}"
        self.malformed[key] += 1
        if self.malformed[key] in (1, 10, 100) or self.malformed[key] % 1000 == 0:
            log.warning(
                "dropped a malformed %s datagram from %s (%s; %d so far): %s",
                where,
                addr,
                exc.kind,
                self.malformed[key],
                exc,
            )

    def as_dict(self, now: float) -> dict:
        with self.lock:
            robots = [
                {"agent": k, "age": round(now - r["at"], 1), "fallen": r["fallen"]}
                for k, r in sorted(self.robots.items())
            ]
        return {
            "version": self.last_version,
            "era": era(self.last_version),
            "rule_set": self.rule_set,
            **self.true_data.as_dict(),
            "header": self.last_header,
            "versions": dict(self.versions),
            "control_per_second": self.control_rate.rate(now),
            "status_per_second": self.status_rate.rate(now),
            "last_packet_age": None if self.last_control is None else round(now - self.last_control, 1),
            "counts": dict(self.counts),
            "malformed": dict(self.malformed),
            "robots": robots,
            "robots_reporting": sum(1 for r in robots if r["age"] <= 5.0),
            "alive": dict(self.alive),
            "budgets": dict(self.budgets),
            "budget": dict(self.budget),
            "stopped": self.stopped,
            "division": self.division,
        }
