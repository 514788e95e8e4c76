"""The field network: Touchline beside a real GameController.

Control data in (port 3838: "RGme" 2015 and GC 3, "RGTD" true data, and 2015 return data "RGrt" v2), status
data in (GC 3 forwards every robot's status message to monitors on 3940, behind the sender's address), monitor
requests out ("RGTr" to 3636 every second), approved coach messages out (SPLC to the GameController's coach
port). Sockets bind with SO_REUSEADDR, so the bridge runs beside a GameController on one machine.

The event loop only parses and counts; one worker thread writes, in arrival order: each control packet is
compared with what was recorded (mapping.translate) and its changes are stored as events together with the
new view, in one transaction; status messages are stored as poses in batches. Packet numbers tell repeats
and reordered packets from a GameController that restarted; a change is recorded once whatever repeats.
"""

from __future__ import annotations

import asyncio
import functools
import ipaddress
import logging
import queue
import socket
import threading
import time
from collections import Counter
from dataclasses import dataclass

from sqlalchemy import func
from sqlmodel import Session, col, select

from webapp import agents as agent_keys
from webapp import store
from webapp.acts import policy
from webapp.agents import robot_key
from webapp.coach import udp
from webapp.contracts import store as contracts
from webapp.contracts.store import assign_role
from webapp.errors import Forbidden, InputError
from webapp.gamecontroller import packets as pk
from webapp.gamecontroller.mapping import TIMEOUT, MappingError, View, mapping_for, translate
from webapp.models import (
    AgentCreate,
    CoachMessage,
    EventCreate,
    GameControllerLink,
    GameControllerView,
    Match,
    MatchCreate,
    MatchStatus,
    Pose,
    PoseCreate,
    utcnow,
)
from webapp.settings import Settings
from webapp.society.spec import load_society

log = logging.getLogger("touchline.gamecontroller")
POSE_BATCH = 500
POSE_FLUSH_SECONDS = 0.2
TRUE_DATA_HOLD = 3.0  # while GC 3's true data arrives, the players' (delayed) control data is not read
PLAYING = 3
SAME_TIME_SLACK = 0.05  # s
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


class PacketOrder:
    """Packet numbers (one byte, wrapping) per stream: new, a repeat, a reordered straggler, or a restart.

    A number behind the last one is a straggler, unless three in a row come behind it and count up among
    themselves: then the GameController restarted, and its numbering is taken as the new one."""

    def __init__(self, restart_after: int = 3):
        self.last: dict[str, int] = {}
        self.behind: dict[str, list[int]] = {}
        self.restart_after = restart_after

    def accept(self, stream: str, number: int) -> str:
        last = self.last.get(stream)
        if last is None:
            self.last[stream] = number
            return "new"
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
class _Clock:
    """The fed match's GameController clock, for stamping status messages between two control packets."""

    match_id: int
    t: float
    running: bool
    ticked_at: float  # monotonic time at which t last changed
    playing: bool

    def at(self, when: float) -> float:
        # secsRemaining has whole seconds: while the clock runs, a status message is placed within the second
        return self.t + (min(max(when - self.ticked_at, 0.0), 0.999) if self.running else 0.0)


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
        }


class Bridge:
    def __init__(self, engine, settings: Settings):
        self.engine, self.settings = engine, settings
        self.sides = settings.team_sides()
        self.stats = LinkStats()
        self.trust = Trust(settings.gc_address, settings.gc_network)
        self.adopted_at: dict[int, float] = {}  # match -> when its view last took a packet (monotonic)
        self.unstored: dict[int, str] = {}  # match -> why the GameController's newest changes wait to be stored
        self.order = PacketOrder()
        self.inbox: queue.Queue = queue.Queue(maxsize=200_000)
        self.views: dict[int, View] = {}
        self.clock: _Clock | None = None
        self.poses: list[tuple[int, PoseCreate]] = []
        self.poses_since: float | None = None
        self.last_pose_t: dict[int, dict[str, float]] = {}
        self.last_true_data: float | None = None
        self.last_delivery: dict[str, float] = {}
        self.coach_sequence: Counter = Counter()
        self.awaiting_delivery = True  # look once for messages sent before a restart
        self.fed: tuple[int, str] | None = None
        self.fed_checked = 0.0
        self.warned: set[str] = set()
        self.transports: list = []
        self.control_port: int | None = None
        self.status_port: int | None = None
        self.sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.stop = threading.Event()
        self.worker = threading.Thread(target=self._run, name="gamecontroller-bridge", daemon=True)
        self.requests: asyncio.Task | None = None

    # --- lifecycle (on the event loop) ------------------------------------------------------------------

    async def start(self) -> None:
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
        self.worker.start()
        if s.gc_address and s.gc_status_port >= 0:
            self.requests = asyncio.create_task(self._ask_for_monitor_data())

    async def close(self) -> None:
        if self.requests is not None:
            self.requests.cancel()
        for transport in self.transports:
            transport.close()
        self.stop.set()
        if self.worker.is_alive():
            await asyncio.to_thread(self.worker.join, 5)
        self.sender.close()

    async def _ask_for_monitor_data(self) -> None:
        """GC 3 sends true data and status messages to monitors that asked within the last seconds."""
        while True:
            try:
                self.sender.sendto(pk.MONITOR_REQUEST, (self.settings.gc_address, self.settings.gc_monitor_port))
                self.stats.counts["monitor requests"] += 1
            except OSError as exc:
                self.stats.counts["monitor request failed"] += 1
                if "monitor-request" not in self.warned:
                    self.warned.add("monitor-request")
                    log.warning(
                        "cannot ask the GameController at %s for monitor data: %s", self.settings.gc_address, exc
                    )
            await asyncio.sleep(1.0)

    # --- receiving (on the event loop: parse, count, hand over) ----------------------------------------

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

    # --- the worker ------------------------------------------------------------------------------------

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
                if self.poses and (
                    len(self.poses) >= POSE_BATCH
                    or now - (self.poses_since or now) >= POSE_FLUSH_SECONDS
                    or self.stop.is_set()
                ):
                    self._flush_poses()
                if now - last_check >= 1.0:
                    last_check = now
                    self._check_deliveries()
            except Exception:  # a fault in one packet's consequences never stops the bridge
                self.stats.counts["failed"] += 1
                log.exception("the GameController bridge could not store a packet")

    def _handle(self, item) -> None:
        kind, payload, at = item
        if kind == "control":
            self._control(payload, at)
        else:
            self._status(payload, at)

    def _fed_match(self, session: Session) -> tuple[int, str] | None:
        now = time.monotonic()
        if self.fed is None or now - self.fed_checked > 1.0:
            match = store.fed_match(session, self.settings.gc_match)
            self.fed = None if match is None else (match.id, match.rule_set)
            self.fed_checked = now
        return self.fed

    def _control(self, packet: pk.ControlData, at: float) -> None:
        verdict = self.order.accept(packet.header, packet.packet_number)
        if verdict in ("duplicate", "stale"):
            self.stats.counts["repeated" if verdict == "duplicate" else "reordered"] += 1
            return
        if verdict == "restart":
            self.stats.counts["restarts"] += 1
            log.warning("the GameController's packet numbers went back (%s): it restarted", packet.packet_number)
        if packet.header == "RGTD":
            self.last_true_data = at
        elif self.last_true_data is not None and at - self.last_true_data < TRUE_DATA_HOLD:
            self.stats.counts["players' data while true data arrives"] += 1
            return
        stats = self.stats
        stats.control_rate.tick(at)
        stats.last_control, stats.last_version, stats.last_header = at, packet.version, packet.header
        stats.versions[f"{packet.header} v{packet.version}"] += 1
        if not {t.number for t in packet.teams} <= self.sides.keys():
            stats.counts["foreign"] += 1
            return
        with Session(self.engine) as session:
            fed = self._fed_match(session)
            if (
                fed is None
                and packet.version == pk.VERSION_GC3
                and self.settings.gc_open_match
                and self.settings.gc_match is None
            ):
                fed = self._open_match(session)
            if fed is None:
                stats.counts["no match to feed"] += 1
                return
            match_id, rule_set = fed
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
            self._tick(match_id, new, packet, at)
            if not changes and _without_time(new) == _without_time(view):
                return
            self._record(session, match_id, mapping, new, changes)

    def _tick(self, match_id: int, view: View, packet: pk.ControlData, at: float) -> None:
        previous = self.clock
        ticked = at if previous is None or previous.match_id != match_id or previous.t != view.t else previous.ticked_at
        running = packet.state == PLAYING and packet.game_phase != TIMEOUT
        self.clock = _Clock(match_id, view.t, running, ticked, packet.state == PLAYING)

    def _view(self, session: Session, match_id: int) -> View:
        if match_id not in self.views:
            row = session.get(GameControllerView, match_id)
            self.views[match_id] = View.from_json(row.view if row else None)
        return self.views[match_id]

    def _record(self, session: Session, match_id: int, mapping, new: View, changes) -> None:
        robots = sorted({c.robot for c in changes if c.robot})
        self._ensure_robots(session, match_id, robots)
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
            if change.rule == "coach_message":
                self.last_delivery[change.team] = time.time()
                if self._delivered(session, match_id, change.team, change.message or "", new.t):
                    continue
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

    def _open_match(self, session: Session) -> tuple[int, str]:
        """A GameController 3 started and nothing is live: a live match under the rules it applies, with an
        operator agent enacting the GC-op, so its changes are recorded from the first packet."""
        by_side = {side: number for number, side in self.sides.items()}
        rule_set = self.settings.gc3_rule_set
        match = store.create_match(
            session,
            MatchCreate(
                name=f"GameController 3: team {by_side.get('home')} v team {by_side.get('away')}",
                competition="",
                home_team=f"team {by_side.get('home')}",
                away_team=f"team {by_side.get('away')}",
                rule_set=rule_set,
            ),
        )
        store.add_agents(session, match, [AgentCreate(key="h1", name="GameController operator")], ("gamecontroller",))
        assign_role(session, load_society(rule_set), match, "h1", mapping_for(rule_set).actor)
        match.status = MatchStatus.live  # set up, then started: contracts are made before a match starts
        session.add(match)
        session.commit()
        self.stats.counts["matches opened"] += 1
        log.info("opened match %s (%s) for the GameController 3 on the field network", match.id, rule_set)
        self.fed, self.fed_checked = (match.id, rule_set), time.monotonic()
        return self.fed

    def _ensure_robots(self, session: Session, match_id: int, keys) -> None:
        """The GameController is the authority on who plays: a robot it names joins the match's agents."""
        missing = [k for k in keys if k not in store.agent_kinds(session, match_id, keys)]
        if missing:
            match = store.get_match(session, match_id)
            store.add_agents(
                session, match, [AgentCreate(key=k, jersey=agent_keys.number(k)) for k in missing], ("gamecontroller",)
            )
            self.stats.counts["robots added"] += len(missing)

    # --- status messages ---------------------------------------------------------------------------------

    def _status(self, message: pk.StatusMessage, at: float) -> None:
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
        if not self.poses:
            self.poses_since = at
        self.poses.append((clock.match_id, pose))

    def _flush_poses(self) -> None:
        batch, self.poses, self.poses_since = self.poses, [], None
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
                self._ensure_robots(session, match_id, sorted({p.agent for p in kept}))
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

    # --- coach messages out ------------------------------------------------------------------------------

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
        elif self.stats.last_version == 18:
            message.relay_status, message.relay_note = (
                "not sent",
                "GameController 3 carries no coach messages (the coach left the rules in 2018)",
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

    def _delivered(self, session: Session, match_id: int, side: str, text: str, t: float) -> bool:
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
        for message in sent:
            if message.text.encode("utf-8")[:80].decode("utf-8", errors="ignore") == text[:80] or message.text == text:
                message.relay_status = "delivered"
                message.relay_note = f"delivered to the players by the GameController at {t:g} s"
                session.add(message)
                self.stats.counts["coach messages delivered"] += 1
                return True
        return False

    def _check_deliveries(self) -> None:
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
        if stats.last_version == 18:
            return "GameController 3 carries no coach messages"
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

    # --- what the pages show -------------------------------------------------------------------------------

    def link(self) -> dict:
        s = self.settings
        out = self.stats.as_dict(time.monotonic())
        out.update(
            {
                "control_port": self.control_port,
                "status_port": self.status_port,
                "gc_address": s.gc_address or None,
                "trusted": self.trust.rule,
                "unstored": {str(m): why for m, why in self.unstored.items()},
                "untrusted": dict(self.trust.refused.most_common(10)),
                "coach_port": s.gc_coach_port if s.gc_address else None,
                "teams": {str(n): side for n, side in sorted(self.sides.items())},
                "match_id": self.fed[0] if self.fed else None,
                "queued": self.inbox.qsize(),
            }
        )
        return out


class _Protocol(asyncio.DatagramProtocol):
    def __init__(self, handler):
        self.handler = handler

    def datagram_received(self, data: bytes, addr) -> None:
        try:
            self.handler(data, addr)
        except Exception:  # a datagram never stops a listener
            log.exception("a GameController datagram from %s could not be read", addr)


def _without_time(view: View) -> dict:
    return {k: v for k, v in view.as_json().items() if k != "t"}


def link_of(app_state) -> GameControllerLink:
    """The link as the pages and the API show it."""
    bridge = getattr(app_state, "gamecontroller", None)
    if bridge is None:
        return GameControllerLink(configured=False)
    return GameControllerLink(configured=True, **bridge.link())


def relay_for(app_state):
    """The bridge's coach relay, or None when no bridge runs (the coach queue's routes pass it on)."""
    bridge = getattr(app_state, "gamecontroller", None)
    return bridge.relay if bridge is not None else None
