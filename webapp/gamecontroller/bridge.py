"""The field network: Touchline beside a real GameController, in parts with one job each.

- `listener.Listener` (event loop): the sockets, parsing and counting, monitor requests; hands packets over.
- `recorder.Recorder` (worker): control packets into events, with the view they leave (`mapping.translate`),
  guarded by `trust` and read in order by `streams`; opens a match when a GameController 3 starts (`matches`).
- `poses.PoseBatcher` (worker): status messages into poses, in batches.
- `relay.CoachRelay`: approved coach messages out to the 2015 GameController, and whether they arrived.
- `linkstats.LinkStats`: what the link page shows.

One worker thread writes, in arrival order, so a change is recorded once whatever repeats.
"""

from __future__ import annotations

import asyncio
import logging
import queue
import threading
import time

from sqlmodel import Session

from webapp import agents as agent_keys
from webapp import store
from webapp.gamecontroller.linkstats import LinkStats
from webapp.gamecontroller.listener import Listener
from webapp.gamecontroller.poses import POSE_BATCH, PoseBatcher
from webapp.gamecontroller.recorder import Recorder
from webapp.gamecontroller.relay import CoachRelay
from webapp.gamecontroller.streams import PacketOrder
from webapp.models import AgentCreate, GameControllerLink
from webapp.settings import Settings

log = logging.getLogger("touchline.gamecontroller")


class Bridge:
    def __init__(self, engine, settings: Settings):
        self.engine, self.settings = engine, settings
        self.sides = settings.team_sides()
        self.stats = LinkStats()
        self.poses = PoseBatcher(engine, self.sides, self.stats, self.enrol)
        order = PacketOrder()  # the listener's requests restart the true-data numbering the recorder reads
        self.listener = Listener(settings, self.sides, self.stats, order)
        self.coach = CoachRelay(engine, settings, self.sides, self.stats, self.listener.sender)
        self.recorder = Recorder(engine, settings, self.stats, order, self.poses, self.coach)
        self.stop = threading.Event()
        self.worker = threading.Thread(target=self._run, name="gamecontroller-bridge", daemon=True)

    @property
    def inbox(self) -> queue.Queue:
        return self.listener.inbox

    # --- lifecycle (on the event loop) ------------------------------------------------------------------

    async def start(self) -> None:
        await self.listener.start()
        self.worker.start()

    async def close(self) -> None:
        await self.listener.close()
        self.stop.set()
        if self.worker.is_alive():
            await asyncio.to_thread(self.worker.join, 5)
        self.listener.sender.close()

    # --- the worker ------------------------------------------------------------------------------------

    def idle(self) -> bool:
        """Nothing waits to be handled or stored (tests wait for this)."""
        return self.inbox.empty() and not self.poses.pending

    def _run(self) -> None:
        last_check = 0.0
        while not self.stop.is_set() or not self.inbox.empty():
            try:
                item = self.inbox.get(timeout=0.05)
            except queue.Empty:
                item = None
            try:
                if item is not None:
                    self._handle(item)
                    # Status messages queue up behind a write: take what is waiting into the same batch.
                    for _ in range(POSE_BATCH * 4):
                        try:
                            self._handle(self.inbox.get_nowait())
                        except queue.Empty:
                            break
                now = time.monotonic()
                if self.poses.due(now, self.stop.is_set()):
                    self.poses.flush()
                if now - last_check >= 1.0:
                    last_check = now
                    self.coach.check_deliveries()
            except Exception:  # a fault in one packet's consequences never stops the bridge
                self.stats.counts["failed"] += 1
                log.exception("the GameController bridge could not store a packet")

    def _handle(self, item) -> None:
        kind, payload, at = item
        if kind == "control":
            self.recorder.control(payload, at)
        else:
            self.poses.status(payload, at)

    def enrol(self, session: Session, match_id: int, keys) -> None:
        """The GameController is the authority on who plays: a robot it names joins the match's agents."""
        missing = [k for k in keys if k not in store.agent_kinds(session, match_id, keys)]
        if missing:
            match = store.get_match(session, match_id)
            store.add_agents(
                session, match, [AgentCreate(key=k, jersey=agent_keys.number(k)) for k in missing], ("gamecontroller",)
            )
            self.stats.counts["robots added"] += len(missing)

    # --- what the pages show -------------------------------------------------------------------------------

    def relay(self, session, match, message) -> None:
        self.coach.relay(session, match, message)

    def link(self) -> dict:
        s = self.settings
        out = self.stats.as_dict(time.monotonic())
        out.update(
            {
                "control_port": self.listener.control_port,
                "status_port": self.listener.status_port,
                "gc_address": s.gc_address or None,
                "trusted": self.listener.trust.rule,
                "unstored": {str(m): why for m, why in self.recorder.unstored.items()},
                "untrusted": dict(self.listener.trust.refused.most_common(10)),
                "coach_port": s.gc_coach_port if s.gc_address else None,
                "teams": {str(n): side for n, side in sorted(self.sides.items())},
                "match_id": self.recorder.fed[0] if self.recorder.fed else None,
                "queued": self.inbox.qsize(),
            }
        )
        return out


def link_of(app_state) -> GameControllerLink:
    """The link as the pages and the API show it."""
    bridge = getattr(app_state, "gamecontroller", None)
    if bridge is None:
        return GameControllerLink(configured=False)
    return GameControllerLink(configured=True, **bridge.link())


def feeds(app_state, match_id: int) -> bool:
    """Whether a GameController feeds this match now (then it records the game, and the console does not)."""
    link = link_of(app_state)
    return link.configured and link.match_id == match_id and (link.last_packet_age or 1e9) <= 3.0


def relay_for(app_state):
    """The bridge's coach relay, or None when no bridge runs (the coach queue's routes pass it on)."""
    bridge = getattr(app_state, "gamecontroller", None)
    return bridge.relay if bridge is not None else None
