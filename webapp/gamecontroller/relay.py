"""Coach messages out: a message the GC-op forwarded, sent to the real GameController, and whether it arrived.

The 2015 GameController takes coach messages ("SPLC", port 3839) and puts them into its control data; GameController
3 carries none (the coach left the rules in 2018). Whether a sent message was delivered is read from the control
data (`delivered`, called by the recorder); a message not seen within TOUCHLINE_GC_DELIVERY_SECONDS is marked not
delivered, with the likeliest reason.
"""

from __future__ import annotations

import logging
import socket
import time
from collections import Counter

from sqlmodel import Session, col, select

from webapp.coach import udp
from webapp.gamecontroller.linkstats import LinkStats
from webapp.gamecontroller.versions import LINE_VERSIONS
from webapp.models import CoachMessage, Match, utcnow
from webapp.settings import Settings
from webapp.society.spec import load_society

log = logging.getLogger("touchline.gamecontroller")


class CoachRelay:
    def __init__(self, engine, settings: Settings, sides: dict[int, str], stats: LinkStats, sender: socket.socket):
        self.engine, self.settings, self.sides, self.stats, self.sender = engine, settings, sides, stats, sender
        self.last_delivery: dict[str, float] = {}
        self.coach_sequence: Counter = Counter()
        self.awaiting_delivery = True  # look once for messages sent before a restart

    def _gc3(self) -> bool:
        return self.stats.last_version in LINE_VERSIONS  # GameController 3 and its successor, the HSL's

    def relay(self, session: Session, match: Match, message: CoachMessage) -> None:
        """Send a message the GC-op forwarded to the real GameController, which delivers it to the robots."""
        s = self.settings
        if not s.gc_address:
            return
        number = next((n for n, side in self.sides.items() if side == message.team.value), None)
        version = int(load_society(match.rule_set).parameters["coachMessageVersion"].value)
        if number is None:
            message.relay_status, message.relay_note = (
                "not sent",
                f"no SPL team number for {message.team.value} (TOUCHLINE_SPL_TEAMS)",
            )
        elif self._gc3():
            message.relay_status, message.relay_note = (
                "not sent",
                "GameController 3 and the HSL's carry no coach messages (the coach left the SPL's rules in 2018)",
            )
        else:
            size = 40 if version == 2 else 81
            text = message.text.encode("utf-8")[: size - (0 if version == 2 else 1)]
            self.coach_sequence[message.team.value] += 1
            datagram = udp.build(
                version, number, text.ljust(size, b"\x00"), self.coach_sequence[message.team.value] % 256
            )
            try:
                self.sender.sendto(datagram, (s.gc_address, s.gc_coach_port))
                message.relay_status = "sent"
                message.relay_note = f"sent as SPLC version {version} to {s.gc_address}:{s.gc_coach_port}"
                self.stats.counts["coach messages sent"] += 1
                self.awaiting_delivery = True
            except OSError as exc:
                message.relay_status, message.relay_note = (
                    "not sent",
                    f"could not send to {s.gc_address}:{s.gc_coach_port}: {exc}",
                )
        message.relayed_at = utcnow()
        session.add(message)
        session.commit()

    def delivered(self, session: Session, match_id: int, side: str, text: str, t: float) -> bool:
        """A coach message in the control data: one the queue sent is now delivered (True); else it is news."""
        sent = session.exec(
            select(CoachMessage)
            .where(
                CoachMessage.match_id == match_id,
                CoachMessage.team == side,
                col(CoachMessage.relay_status).in_(("sent", "not delivered")),
            )
            .order_by(col(CoachMessage.id).desc())
        ).all()
        self.last_delivery[side] = time.time()
        for message in sent:
            if message.text.encode("utf-8")[:80].decode("utf-8", errors="ignore") == text[:80] or message.text == text:
                message.relay_status = "delivered"
                message.relay_note = f"delivered to the players by the GameController at {t:g} s"
                session.add(message)
                self.stats.counts["coach messages delivered"] += 1
                return True
        return False

    def check_deliveries(self) -> None:
        if not self.awaiting_delivery:
            return
        limit = self.settings.gc_delivery_seconds
        with Session(self.engine) as session:
            waiting = session.exec(select(CoachMessage).where(CoachMessage.relay_status == "sent")).all()
            self.awaiting_delivery = bool(waiting)
            now = utcnow()
            for message in waiting:
                if message.relayed_at is None:
                    continue
                sent_at = (
                    message.relayed_at if message.relayed_at.tzinfo else message.relayed_at.replace(tzinfo=now.tzinfo)
                )
                age = (now - sent_at).total_seconds()
                if age < limit:
                    continue
                message.relay_status, message.relay_note = (
                    "not delivered",
                    self._why_not_delivered(message.team.value, sent_at, limit),
                )
                session.add(message)
                self.stats.counts["coach messages not delivered"] += 1
            session.commit()

    def _why_not_delivered(self, side: str, sent_at, limit: float) -> str:
        stats = self.stats
        if self._gc3():
            return "GameController 3 and the HSL's carry no coach messages"
        if stats.last_control is None or time.monotonic() - stats.last_control > limit:
            return "no control data came from the GameController since it was sent: is Touchline on its network?"
        previous = self.last_delivery.get(side)
        sent = sent_at.timestamp()
        if previous is not None and 0 <= sent - previous < 10:
            return (
                f"the GameController takes one message per team every 10 s; it delivered this team's previous message "
                f"{sent - previous:.1f} s before this one was sent"
            )
        return (
            f"the GameController did not carry it within {limit:g} s (it drops a message less than 10 s after "
            "the team's "
            "previous one, from a team that is not playing, or while the coach is penalised)"
        )
