"""Control data into the store: each packet compared with what was recorded, its changes stored as events.

Runs on the bridge's worker thread only. Which packets are read (`streams`), whose (`trust`), what they change
(`mapping.translate`), whether the view they bring can be the match's (`trust.implausible`), then the changes
as the GC-op's events, with the new view, in one transaction.
"""

from __future__ import annotations

import logging
import time

from sqlmodel import Session

from webapp import store
from webapp.acts import policy
from webapp.contracts import store as contracts
from webapp.errors import Forbidden, InputError
from webapp.gamecontroller import packets as pk
from webapp.gamecontroller.linkstats import LinkStats
from webapp.gamecontroller.mapping import MappingError, View, mapping_for, translate
from webapp.gamecontroller.matches import open_match, rule_set_for
from webapp.gamecontroller.poses import PoseBatcher
from webapp.gamecontroller.relay import CoachRelay
from webapp.gamecontroller.streams import PacketOrder
from webapp.gamecontroller.trust import implausible
from webapp.gamecontroller.versions import LINE_VERSIONS, dialect, era
from webapp.models import EventCreate, GameControllerView, MatchCreate, MatchStatus, utcnow
from webapp.settings import Settings
from webapp.society.spec import load_society

log = logging.getLogger("touchline.gamecontroller")


class Recorder:
    def __init__(
        self,
        engine,
        settings: Settings,
        stats: LinkStats,
        order: PacketOrder,
        poses: PoseBatcher,
        relay: CoachRelay,
    ):
        self.engine, self.settings, self.stats, self.poses, self.relay = engine, settings, stats, poses, relay
        self.sides = settings.team_sides()
        self.order = order
        self.views: dict[int, View] = {}
        self.adopted_at: dict[int, float] = {}  # match -> when its view last took a packet (monotonic)
        self.unstored: dict[int, str] = {}  # match -> why the GameController's newest changes wait to be stored
        self.fed: tuple[int, str] | None = None
        self.fed_checked = 0.0
        self.warned: set[str] = set()
        self.enrol = poses.enrol  # adds the robots a change names to the match's agents

    def _fed_match(self, session: Session) -> tuple[int, str] | None:
        now = time.monotonic()
        if self.fed is None or now - self.fed_checked > 1.0:
            match = store.fed_match(session, self.settings.gc_match)
            self.fed = None if match is None else (match.id, match.rule_set)
            self.fed_checked = now
        return self.fed

    def control(self, packet: pk.ControlData, at: float) -> None:
        verdict = self.order.accept(packet.header, packet.packet_number, at)
        if verdict in ("duplicate", "stale"):
            self.stats.counts["repeated" if verdict == "duplicate" else "reordered"] += 1
            return
        if verdict == "restart":
            self.stats.counts["restarts"] += 1
            log.warning("the GameController's packet numbers went back (%s): it restarted", packet.packet_number)
        elif verdict == "requested":
            self.stats.counts["true data restarted by a request"] += 1
        if not self.stats.true_data.takes(packet.header, at):
            self.stats.counts["players' data while true data arrives"] += 1
            return
        stats = self.stats
        stats.control_rate.tick(at)
        stats.last_control, stats.last_version, stats.last_header = at, packet.version, packet.header
        stats.versions[f"{packet.header} v{packet.version}"] += 1
        if not {t.number for t in packet.teams} <= self.sides.keys():
            stats.counts["foreign"] += 1
            return
        meaning = dialect(packet.version)
        if meaning.league == "hsl":
            stats.stopped, stats.division = packet.stopped, meaning.competition_types.get(packet.competition_type)
        if packet.version in LINE_VERSIONS:
            stats.budgets = {self.sides[t.number]: t.message_budget or 0 for t in packet.teams}
        with Session(self.engine) as session:
            fed = self._fed_match(session)
            if (
                fed is None
                and packet.version in LINE_VERSIONS
                and self.settings.gc_open_match
                and self.settings.gc_match is None
            ):
                fed = self._open_match(session, packet)
            if fed is None:
                stats.counts["no match to feed"] += 1
                return
            match_id, rule_set = fed
            if stats.rule_set != rule_set:
                stats.rule_set, params = rule_set, load_society(rule_set).parameters
                stats.budget = {
                    name: params[name].value for name in ("messageBudget", "messagesPerExtraMinute") if name in params
                }
            try:
                mapping = mapping_for(rule_set)
            except MappingError as exc:
                stats.counts["rule set without a mapping"] += 1
                if rule_set not in self.warned:
                    self.warned.add(rule_set)
                    log.error("rule set %s cannot be fed by the GameController: %s", rule_set, exc)
                return
            view = self._view(session, match_id)
            new, changes = translate(mapping, view, packet, self.sides, restarted=verdict == "restart")
            adopted = self.adopted_at.get(match_id)
            why = implausible(
                view,
                new,
                load_society(rule_set).match_time_limit,
                mapping.half,
                None if adopted is None else at - adopted,
                fresh=adopted is None,
            )
            if why is not None:
                stats.counts[f"refused: {why}"] += 1
                if why not in self.warned:
                    self.warned.add(why)
                    log.warning("match %s: refused a GameController packet: %s (t=%.1f)", match_id, why, new.t)
                return
            self.adopted_at[match_id] = at
            self.poses.tick(match_id, new.t, packet, at)
            if not changes and _without_time(new) == _without_time(view):
                return
            self._record(session, match_id, mapping, new, changes)

    def _view(self, session: Session, match_id: int) -> View:
        if match_id not in self.views:
            row = session.get(GameControllerView, match_id)
            self.views[match_id] = View.from_json(row.view if row else None)
        return self.views[match_id]

    def _record(self, session: Session, match_id: int, mapping, new: View, changes) -> None:
        robots = sorted({c.robot for c in changes if c.robot})
        self.enrol(session, match_id, robots)
        operator = contracts.timeline(session, match_id).holder(mapping.actor, new.t) if changes else None
        if changes and operator is None:
            self.stats.counts[f"no {mapping.actor} to record"] += 1
            if f"operator-{match_id}" not in self.warned:
                self.warned.add(f"operator-{match_id}")
                log.warning(
                    "match %s: no agent enacts %s, so the GameController's changes wait until one does",
                    match_id,
                    mapping.actor,
                )
            return  # the view stays: the changes are recorded once somebody enacts the role
        actor = operator or ""  # there are acts only when there are changes, and then an operator
        events: list[EventCreate] = []
        goals: list[tuple[int, str]] = []
        for change in changes:
            delivered = change.rule == "coach_message" and self.relay.delivered(
                session, match_id, change.team or "", change.message or "", new.t
            )
            if delivered:
                continue  # a message the GC-op's queue sent: its delivery is recorded on the message
            for act, args in change.acts:
                events.append(
                    EventCreate(
                        t=new.t,
                        actor=actor,
                        act=act,
                        args=args,
                        source="gamecontroller",
                        corrects_seq=change.corrects,
                    )
                )
                if change.rule == "goal":
                    goals.append((len(events) - 1, change.team))
        try:
            if events and operator is not None:
                acting, acts = policy.field_network(match_id, operator), [(e.actor, e.act, e.t) for e in events]
                corrects = [e.corrects_seq for e in events]
                policy.authorize_acts(session, acting, match_id, acts, ("gamecontroller",), corrects)
        except Forbidden as exc:
            self.stats.counts["refused by the rights"] += 1
            log.error("match %s: the GameController's acts lack a right of %s: %s", match_id, mapping.actor, exc)
            return
        try:
            rows = store.append_events(session, match_id, events, loc=("gamecontroller",)) if events else []
        except InputError as exc:
            session.rollback()
            self.stats.counts["refused by the vocabulary"] += 1
            why = "; ".join(p["msg"] for p in exc.problems[:3])
            if self.unstored.get(match_id) != why:
                log.error("match %s: the vocabulary refused the GameController's acts: %s", match_id, exc.problems)
            # the view stays where it was: the next packet brings the same changes again, and they are stored
            # once they can be; until then the link page shows what waits and why
            self.unstored[match_id] = why
            return
        for side in ("home", "away"):
            seqs = [rows[i]["seq"] for i, s in goals if s == side]
            slots = [i for i, seq in enumerate(new.goals[side]) if seq is None][-len(seqs) :] if seqs else []
            for slot, seq in zip(slots, seqs, strict=False):
                new.goals[side][slot] = seq
        row = session.get(GameControllerView, match_id)
        if row is None:
            session.add(GameControllerView(match_id=match_id, view=new.as_json()))
        else:
            row.view, row.updated_at = new.as_json(), utcnow()
            session.add(row)
        session.commit()
        self.views[match_id] = new
        self.unstored.pop(match_id, None)
        self.stats.counts["events recorded"] += len(rows)

    def _open_match(self, session: Session, packet: pk.ControlData) -> tuple[int, str]:
        """A GameController 3 started and nothing is live: a live match under the rules it applies, with an
        operator agent enacting the GC-op, so its changes are recorded from the first packet."""
        by_side = {side: number for number, side in self.sides.items()}
        version = packet.version
        rule_set = rule_set_for(version, packet.players_per_team, self.settings.gc3_rule_set, packet.competition_type)
        match = open_match(
            session,
            MatchCreate(
                name=f"{era(version)}: team {by_side.get('home')} v team {by_side.get('away')}",
                competition="",
                home_team=f"team {by_side.get('home')}",
                away_team=f"team {by_side.get('away')}",
                rule_set=rule_set,
            ),
            "GameController operator",
            ("gamecontroller",),
        )
        match.status = MatchStatus.live  # set up, then started: contracts are made before a match starts
        session.add(match)
        session.commit()
        self.stats.counts["matches opened"] += 1
        log.info("opened match %s (%s) for the GameController 3 on the field network", match.id, rule_set)
        self.fed, self.fed_checked = (match.id, rule_set), time.monotonic()
        return self.fed


def _without_time(view: View) -> dict:
    return {k: v for k, v in view.as_json().items() if k != "t"}
