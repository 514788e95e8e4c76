"""Status messages into poses: stamped with the fed match's clock, batched, stored on the worker thread."""

from __future__ import annotations

import logging
from dataclasses import dataclass

from sqlalchemy import func
from sqlmodel import Session, select

from webapp import store
from webapp.agents import robot_key
from webapp.errors import InputError
from webapp.gamecontroller import packets as pk
from webapp.gamecontroller.linkstats import LinkStats
from webapp.gamecontroller.mapping import TIMEOUT
from webapp.models import Pose, PoseCreate

log = logging.getLogger("touchline.gamecontroller")
POSE_BATCH = 500
POSE_FLUSH_SECONDS = 0.2
PLAYING = 3
SAME_TIME_SLACK = 0.05  # s


@dataclass
class MatchClock:
    """A match's GameController clock, for stamping status messages between two control packets (the bridge's,
    and an imported log's: webapp.gc3log)."""

    match_id: int
    t: float
    running: bool
    ticked_at: float  # when t last changed (the bridge: monotonic time; a log: its own timestamps)
    playing: bool

    def at(self, when: float) -> float:
        # secsRemaining has whole seconds: while the clock runs, a status message is placed within the second
        return self.t + (min(max(when - self.ticked_at, 0.0), 0.999) if self.running else 0.0)

    @classmethod
    def after(
        cls, previous: MatchClock | None, match_id: int, t: float, packet: pk.ControlData, at: float
    ) -> MatchClock:
        """The clock once a control packet of match time t was taken at `at`."""
        same = previous is not None and previous.match_id == match_id and previous.t == t
        ticked = previous.ticked_at if same and previous is not None else at
        running = packet.state == PLAYING and packet.game_phase != TIMEOUT
        return cls(match_id, t, running, ticked, packet.state == PLAYING)


class PoseBatcher:
    """The robots' status messages as poses of the fed match. `enrol(session, match_id, keys)` adds the robots a
    batch names to the match's agents (the GameController is the authority on who plays)."""

    def __init__(self, engine, sides: dict[int, str], stats: LinkStats, enrol):
        self.engine, self.sides, self.stats, self.enrol = engine, sides, stats, enrol
        self.clock: MatchClock | None = None
        self.pending: list[tuple[int, PoseCreate]] = []
        self.since: float | None = None
        self.last_pose_t: dict[int, dict[str, float]] = {}

    def tick(self, match_id: int, t: float, packet: pk.ControlData, at: float) -> None:
        """A control packet was adopted: the clock that stamps the status messages until the next one."""
        self.clock = MatchClock.after(self.clock, match_id, t, packet, at)

    def due(self, now: float, stopping: bool) -> bool:
        return bool(self.pending) and (
            len(self.pending) >= POSE_BATCH or now - (self.since or now) >= POSE_FLUSH_SECONDS or stopping
        )

    def status(self, message: pk.StatusMessage, at: float) -> None:
        side = self.sides.get(message.team)
        if side is None:
            self.stats.counts["status: foreign"] += 1
            return
        if not 1 <= message.player <= 20:
            self.stats.malformed["status:player"] += 1
            return
        key = robot_key(side, message.player)
        with self.stats.lock:
            self.stats.robots[key] = {"at": at, "fallen": message.fallen}
        clock = self.clock
        if clock is None:
            self.stats.counts["status: no control data yet"] += 1
            return
        pose = PoseCreate(
            agent=key,
            t=round(clock.at(at), 3),
            x=message.x,
            y=message.y,
            theta=message.theta,
            fallen=bool(message.fallen),  # left unset (255): not known to be fallen
            playing=clock.playing,
            ball_age=message.ball_age,
            ball_x=message.ball_x,
            ball_y=message.ball_y,
        )
        if not self.pending:
            self.since = at
        self.pending.append((clock.match_id, pose))

    def flush(self) -> None:
        batch, self.pending, self.since = self.pending, [], None
        by_match: dict[int, list[PoseCreate]] = {}
        for match_id, pose in batch:
            by_match.setdefault(match_id, []).append(pose)
        with Session(self.engine) as session:
            for match_id, poses in by_match.items():
                last = self._last_pose_times(session, match_id)
                kept = []
                for pose in poses:
                    # Messages of one robot read in one burst (the loop was busy) are placed 1 ms apart, at most
                    # SAME_TIME_SLACK after their arrival; a robot that reports faster than that is thinned.
                    t = max(pose.t, round(last.get(pose.agent, -1.0) + 0.001, 3))
                    if t - pose.t <= SAME_TIME_SLACK:
                        last[pose.agent] = t
                        kept.append(pose if t == pose.t else pose.model_copy(update={"t": t}))
                self.stats.counts["status: same match time"] += len(poses) - len(kept)
                if not kept:
                    continue
                self.enrol(session, match_id, sorted({p.agent for p in kept}))
                try:
                    store.add_poses(session, match_id, kept, loc=("gamecontroller",))
                    session.commit()
                except InputError as exc:
                    session.rollback()
                    self.last_pose_t.pop(match_id, None)
                    self.stats.counts["status: not stored"] += len(kept)
                    log.error("match %s: poses from the GameController not stored: %s", match_id, exc.problems)
                    continue
                self.stats.counts["poses stored"] += len(kept)

    def _last_pose_times(self, session: Session, match_id: int) -> dict[str, float]:
        if match_id not in self.last_pose_t:
            rows = session.exec(
                select(Pose.agent, func.max(Pose.t)).where(Pose.match_id == match_id).group_by(Pose.agent)
            ).all()
            self.last_pose_t[match_id] = {agent: float(t) for agent, t in rows}
        return self.last_pose_t[match_id]
