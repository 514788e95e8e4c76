"""A GameController 3 log into a match: the GameController's changes as the GC-op's events, the robots' status
messages as poses, the team messages, requests and Visual Referee Challenge datagrams counted, the SPL's
statistics, and the monitor held against every game state the log recorded.

The log is read entry by entry (`reader`) and stored in batches through the store's own path (the API's), in
one transaction: a log refused on the way (its metadata unreadable, acts the vocabulary refuses) leaves nothing
behind; damaged entries (cut off, unknown tags, actions or values, bad base64) are skipped and listed with their
line. Each game state becomes the control data GameController 3 sends of it (`game_state`) and goes through the
bridge's step (`mapping.translate`), so a log and the live link record the same acts at the same match time.
"""

from __future__ import annotations

import base64
import binascii
import hashlib
import math
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from sqlmodel import Session, col, select

from webapp import agents as agent_keys
from webapp import store
from webapp.contracts import store as contracts
from webapp.errors import InputError
from webapp.gamecontroller import packets as pk
from webapp.gamecontroller.mapping import View, mapping_for, translate
from webapp.gamecontroller.matches import open_match, rule_set_for
from webapp.gamecontroller.poses import MatchClock
from webapp.gc3log import reader
from webapp.gc3log.game_state import DIVISIONS, GameStateError, Teams, control_data
from webapp.gc3log.statistics import HSL_CALLS, HSL_SET_PLAYS, Statistics
from webapp.models import AgentCreate, EventCreate, GameControllerLog, Match, MatchCreate, PoseCreate
from webapp.monitor.fold import EventView, Monitor, fold
from webapp.society import competition as competition_params
from webapp.society.spec import Society, load_society

ACTIONS = {
    "addExtraTime",
    "finishHalf",
    "finishPenaltyShot",
    "finishSetPlay",
    "freePenaltyShot",
    "freeSetPlay",
    "globalGameStuck",
    "goal",
    "penalize",
    "selectPenaltyShotPlayer",
    "startPenaltyShootout",
    "startSetPlay",
    "substitute",
    "switchHalf",
    "switchTeamMode",
    "teamMessage",
    "timeout",
    "undo",
    "unpenalize",
    "waitForPenaltyShot",
    "waitForReady",
    "waitForSetPlay",
    "startHalf",
    "stopPlay",  # the HSL's (its action.rs of April 2026 on)
    "startExtraTime",
    "addAdditionalTime",
    "selectGoalkeeper",
}  # action.rs (VAction) of GameController 3 of 2023 and of today, and of the HSL GameController
SOURCES = ("user", "network", "timer")
BATCH_EVENTS = 500
BATCH_POSES = 2000
FINDINGS_KEPT = 200
DAMAGE_KEPT = 200
SEND_PERIOD = 0.5  # s: GameController 3 sends its control data twice a second (control_message_sender.rs)
REMAINING_SLACK = 1.0  # s: the log's timer against the monitor's count of whole seconds
COMPETITIONS = Path(__file__).resolve().parents[1] / "society" / "competitions"
TEAMS_FILE = COMPETITIONS / "gc3-2026-03" / "teams.yaml"
HSL_TEAMS_FILE = COMPETITIONS / "hsl-2026-04" / "teams.yaml"  # the HSL GameController's config/teams.yaml


class LogRefused(ValueError):
    def __init__(self, line: int, reason: str):
        super().__init__(f"line {line}: {reason}" if line else reason)
        self.line, self.reason = line, reason


def sha256_of(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            digest.update(chunk)
    return digest.hexdigest()


def team_names(path: Path = TEAMS_FILE) -> dict[int, str]:
    """config/teams.yaml of GameController 3 (the tree of March 2026), or of the HSL's: number -> name."""
    rows = yaml.safe_load(path.read_text()) or []
    return {int(r["number"]): str(r["name"]) for r in rows if isinstance(r, dict) and "number" in r}


@dataclass(frozen=True)
class Metadata:
    line: int
    creator: str
    version: str
    timestamp: str
    competition: dict
    teams: Teams
    colours: dict[str, dict[str, str]]
    kick_off_side: str
    # the control data this tree sends: GameController 3's 15 (2023) or 18 (2024 on), the HSL's 19 or 20
    control_version: int


def metadata(entry: reader.Entry | reader.Damage | None) -> Metadata:
    if entry is None:
        raise LogRefused(0, "an empty file: no GameController 3 log")
    if isinstance(entry, reader.Damage):
        raise LogRefused(entry.line, f"the first entry, the log's metadata, is unreadable: {entry.what}")
    if entry.kind != "metadata":
        raise LogRefused(entry.line, f"the first entry is {entry.kind}, not the log's metadata")
    body = entry.body
    params = body.get("params")
    if not isinstance(params, dict):
        raise LogRefused(entry.line, "the metadata has no params")
    comp, game = params.get("competition"), params.get("game")
    if not isinstance(comp, dict) or not isinstance(game, dict):
        raise LogRefused(entry.line, "the metadata's params need competition and game")
    teams: Any = game.get("teams")
    try:
        numbers = {side: int(teams[side]["number"]) for side in ("home", "away")}
        colours = {
            side: {
                "field_player": str(teams[side].get("fieldPlayerColor", "")),
                "goalkeeper": str(teams[side].get("goalkeeperColor", "")),
            }
            for side in ("home", "away")
        }
        players = int(comp["playersPerTeam"])
    except (KeyError, TypeError, ValueError) as exc:
        raise LogRefused(entry.line, f"the metadata's teams or playersPerTeam are unreadable ({exc})") from exc
    if numbers["home"] == numbers["away"] or not all(0 <= n <= 255 for n in numbers.values()):
        raise LogRefused(entry.line, f"the teams' numbers {numbers} are not two SPL team numbers")
    penalties: Any = comp.get("penalties") if isinstance(comp.get("penalties"), dict) else {}
    division = comp.get("division")
    if division is not None:
        # the HSL GameController's (types.rs: CompetitionParams.division); motion in stop and cautioned came with
        # its control data 20 (RoboCup 2026)
        if division not in DIVISIONS:
            raise LogRefused(entry.line, f"the metadata's division {division!r} is none of {', '.join(DIVISIONS)}")
        control = 20 if "motionInStop" in penalties or "cautioned" in penalties else 19
    else:
        # types.rs: motion in standby (and the hidden kicking side) came with the GameController 3 of 2024
        control = 18 if "motionInStandby" in penalties or "hideKickingSide" in comp else 15
    return Metadata(
        entry.line,
        str(body.get("creator", "")),
        str(body.get("version", "")),
        str(body.get("timestamp", "")),
        comp,
        Teams(
            numbers["home"],
            numbers["away"],
            players,
            bool(game.get("long", False)),
            _half(comp),
            str(division) if division is not None else None,
        ),
        colours,
        str(game.get("kickOffSide", "")),
        control,
    )


def _half(competition: dict) -> float:
    value = competition.get("halfDuration")
    if isinstance(value, dict) and isinstance(value.get("secs"), int):
        return value["secs"] + int(value.get("nanos") or 0) / 1e9
    return 600.0


@dataclass
class Summary:
    file: str
    metadata: dict = field(default_factory=dict)
    entries: Counter = field(default_factory=Counter)
    actions: dict[str, Counter] = field(default_factory=dict)
    damage: list[dict] = field(default_factory=list)
    damaged: int = 0
    findings: list[dict] = field(default_factory=list)
    found: int = 0
    parameters: list[dict] = field(default_factory=list)  # where the log's own parameters are not the rule set's
    checked: int = 0
    team_messages: dict[str, dict] = field(default_factory=dict)
    status: Counter = field(default_factory=Counter)
    intact: bool = False
    statistics: dict = field(default_factory=dict)
    events: int = 0
    poses: int = 0

    def skip(self, line: int, what: str) -> None:
        self.damaged += 1
        if len(self.damage) < DAMAGE_KEPT:
            self.damage.append({"line": line, "what": what})

    def finding(self, line: int, t: float, what: str) -> None:
        self.found += 1
        if len(self.findings) < FINDINGS_KEPT:
            self.findings.append({"line": line, "t": round(t, 3), "what": what})

    def as_json(self) -> dict:
        return {
            "file": self.file,
            "metadata": self.metadata,
            "entries": dict(self.entries),
            "actions": {k: dict(v) for k, v in sorted(self.actions.items())},
            "damage": self.damage,
            "damaged": self.damaged,
            "intact": self.intact,
            "findings": self.findings,
            "found": self.found,
            "parameters": self.parameters,
            "checked": self.checked,
            "team_messages": self.team_messages,
            "status": dict(self.status),
            "statistics": self.statistics,
            "events": self.events,
            "poses": self.poses,
        }


class _Import:
    """One log's way into one match (the state of a single import; `run` drives it)."""

    def __init__(self, session: Session, match: Match, society: Society, meta: Metadata, summary: Summary):
        self.session, self.match, self.society, self.meta, self.summary = session, match, society, meta, summary
        self.mapping = mapping_for(match.rule_set)
        self.sides = {meta.teams.home: "home", meta.teams.away: "away"}
        self.numbers = {"home": meta.teams.home, "away": meta.teams.away}
        self.view = View()
        self.clock: MatchClock | None = None  # stamps the status messages, as the bridge's does
        self.events: list[EventCreate] = []
        self.poses: list[PoseCreate] = []
        self.first_line = 0
        operator = contracts.timeline(session, match.id).holder(self.mapping.actor, 0.0)
        if operator is None:
            raise LogRefused(0, f"match {match.id}: no agent enacts {self.mapping.actor} to record the log's acts")
        self.operator = operator
        self.next_seq = match.last_seq + 1
        self.known = set(store.agent_kinds(session, match.id))
        robots = {agent_keys.robot_key(side, n): "robot" for side in ("home", "away") for n in range(1, 21)}
        self.crew = ({operator: self.mapping.actor}, {operator: "human", **robots})
        self.teams = {k: "home" if k.startswith("b") else "away" for k in robots}
        self.monitor = Monitor(society, *self.crew, teams=self.teams)
        self.folded: list[EventView] = []  # what the monitor has folded, to fold again after a correction
        hsl = meta.teams.division is not None
        self.statistics = Statistics(self.numbers, HSL_CALLS, HSL_SET_PLAYS) if hsl else Statistics(self.numbers)
        self.source = ""  # of the action before a game state ("" before any: the game as the log opens)
        self.user_marks: list[int] = []  # the first seq each user action could record (an undo takes them back)
        self.undone_from: int | None = None  # after an undo: its events from this seq on are taken back
        self.started: dict[str, int] = {}  # robot -> the seq of the act that started its penalty
        self.last_state: dict | None = None  # the last game state logged, when, and the packets sent since
        self.last_at = 0.0
        self.sent = 0
        self.packets = 0
        self.budget = {side: int(meta.competition.get("messagesPerTeam", 0) or 0) for side in ("home", "away")}
        self.messages: Counter = Counter()
        self.illegal_messages: Counter = Counter()
        self.last_pose_t: dict[str, float] = {}

    # -------------------------------------------------------------------------------------------- entries

    def entry(self, e: reader.Entry) -> None:
        self.advance(e.at, e.line)
        handler = getattr(self, f"_{e.kind}", None)
        if handler is None:
            self.summary.skip(e.line, f"a second {e.kind}")
            return
        handler(e)

    def _metadata(self, e: reader.Entry) -> None:
        self.summary.skip(e.line, "a second metadata entry: only the first names the game")

    def _end(self, e: reader.Entry) -> None:
        self.summary.intact = True

    def _monitorRequest(self, e: reader.Entry) -> None:
        self.summary.status["monitor requests"] += 1

    def _action(self, e: reader.Entry) -> None:
        body = e.body
        action = body.get("action")
        kind = action.get("type") if isinstance(action, dict) else None
        source = body.get("source")
        if kind not in ACTIONS:
            self.summary.skip(e.line, f"an action GameController 3 does not have: {kind!r}")
            return
        if source not in SOURCES:
            self.summary.skip(e.line, f"an action of an unknown source {source!r}")
            return
        self.summary.actions.setdefault(kind, Counter())[source] += 1
        self.source = source
        self.statistics.action(body)
        if kind == "undo" and isinstance(action, dict):
            # undo.rs: the game as it was before the last `states` user actions; what they recorded is corrected
            args = action.get("args") or {}
            states = args.get("states", 0) if isinstance(args, dict) else 0
            states = states if isinstance(states, int) and states > 0 else 0
            taken = self.user_marks[-states:] if states else []
            self.undone_from = taken[0] if taken else None
            del self.user_marks[len(self.user_marks) - len(taken) :]
        elif source == "user":
            self.user_marks.append(self.next_seq + len(self.events))  # the first seq an action may record
        if kind == "teamMessage" and isinstance(action, dict):
            args = action.get("args") or {}
            side = args.get("side") if isinstance(args, dict) else None
            if side in ("home", "away") and args.get("illegal"):
                self.illegal_messages[side] += 1

    def _teamMessage(self, e: reader.Entry) -> None:
        team = e.body.get("team")
        side = self.sides.get(team) if isinstance(team, int) else None
        self.messages[side or "other"] += 1
        if not _base64(e.body.get("data")):
            self.summary.skip(e.line, "a team message whose data is not base64")

    def _statusMessage(self, e: reader.Entry) -> None:
        raw = _base64(e.body.get("data"))
        if raw is None:
            self.summary.skip(e.line, "a status message whose data is not base64")
            return
        if pk.is_vrc(raw):
            self.summary.status["Visual Referee Challenge"] += 1
            return
        try:
            message = pk.status_datagram(str(e.body.get("host", "")), raw)
        except pk.Malformed as exc:
            self.summary.status[f"malformed: {exc.kind}"] += 1
            return
        self.statistics.status(e.at, message.team, message.player)
        side = self.sides.get(message.team)
        if side is None or not 1 <= message.player <= 20:
            self.summary.status["foreign"] += 1
            return
        if self.clock is None:
            self.summary.status["before the first game state"] += 1
            return
        key = agent_keys.robot_key(side, message.player)
        t = round(self.clock.at(e.at), 3)
        t = max(t, round(self.last_pose_t.get(key, -1.0) + 0.001, 3))  # one robot's poses keep their order
        self.last_pose_t[key] = t
        self.poses.append(
            PoseCreate(
                agent=key,
                t=t,
                x=message.x,
                y=message.y,
                theta=message.theta,
                fallen=bool(message.fallen),
                playing=self.clock.playing,
                ball_age=message.ball_age,
                ball_x=message.ball_x,
                ball_y=message.ball_y,
            )
        )
        self.summary.status["poses"] += 1
        self._mark(e.line)
        if len(self.poses) >= BATCH_POSES:
            self.flush()

    def _gameState(self, e: reader.Entry) -> None:
        state = e.body
        try:
            packet = control_data(state, self.meta.teams, self.meta.control_version, self.packets)
        except GameStateError as exc:
            self.summary.skip(e.line, f"a game state GameController 3 cannot have: {exc}")
            return
        self.statistics.game_state(e.at, state)
        self._step(packet, e.at, e.line)
        self.undone_from = None  # the game state after an undo is the one it restored
        self.last_state, self.last_at, self.sent = state, e.at, 0
        self._check(e.line, self.view.t, state, packet)
        if len(self.events) >= BATCH_EVENTS:
            self.flush()

    def advance(self, at: float, line: int) -> None:
        """The control data GameController 3 sent between two logged game states (twice a second): the last state
        with its timers run on (timer.rs), so the clock's falls, the penalties' last 10 s and the status messages'
        match time come at their own time, as on the live link."""
        state = self.last_state
        if state is None:
            return
        source, self.source = self.source, "timer"  # what changes in between, the timers change
        while (dt := (self.sent + 1) * SEND_PERIOD) <= at - self.last_at + 1e-9:  # what was sent by `at`
            self.sent += 1
            packet = control_data(state, self.meta.teams, self.meta.control_version, self.packets, dt)
            self._step(packet, self.last_at + dt, line)
        self.source = source

    def _step(self, packet: pk.ControlData, at: float, line: int) -> None:
        """One control data through the bridge's step: its changes as the GC-op's events, folded by the monitor."""
        self.packets += 1
        new, changes = translate(self.mapping, self.view, packet, self.sides)
        corrected = False
        for change in changes:
            corrects = change.corrects
            undone = self.started.get(change.robot or "") if change.rule == "penalty_ended" else None
            if undone is not None and self.undone_from is not None and undone >= self.undone_from:
                corrects = undone  # an undone penalty: its start is taken back, as if it was never called
            for act, args in change.acts:
                event = EventCreate(
                    t=new.t,
                    actor=self.operator,
                    act=act,
                    args=args,
                    source=f"gc3-log {self.source}".strip(),
                    corrects_seq=corrects,
                )
                seq = self.next_seq + len(self.events)
                if change.rule == "penalty_started" and args.get("state") == "timed-penalty-started":
                    self.started[str(args.get("robot"))] = seq
                self.events.append(event)
                view = EventView(seq, event.t, event.actor, event.act, event.args, event.corrects_seq)
                self.folded.append(view)
                if event.corrects_seq is None:
                    self.monitor.apply(view)
                corrected |= event.corrects_seq is not None
                if change.rule == "goal" and change.team is not None:
                    slots = [i for i, s in enumerate(new.goals[change.team]) if s is None]
                    if slots:
                        new.goals[change.team][slots[0]] = seq
        if corrected:  # an undo: the monitor folds the record again, the corrected acts left out (fold.py)
            self.monitor = fold(self.society, *self.crew, self.folded, teams=self.teams)
        if changes:
            self._mark(line)
        self.view = new
        self.clock = MatchClock.after(self.clock, self.match.id, new.t, packet, at)

    # -------------------------------------------------------------------------------------------- checks

    def _check(self, line: int, t: float, state: dict, packet: pk.ControlData) -> None:
        """The monitor's game at t against the log's game state: state, score, penalties and their seconds."""
        self.summary.checked += 1
        game = self.monitor.game
        clock = game.clock_at(t)
        values = self.mapping.changes["state"].values
        expected = values.get(packet.state)
        if expected is not None and clock.phase != expected:
            self.summary.finding(line, t, f"the log's state is {state.get('state')}, the monitor's {clock.phase}")
        score = game.score_at(t)
        if clock.shootout is not None:  # goal.rs: the GameController's score counts the shoot-out's goals too
            score = {s: score.get(s, 0) + clock.shootout.goals.get(s, 0) for s in ("home", "away")}
        for team in packet.teams:
            side = self.sides[team.number]
            if score.get(side, 0) != team.score:
                self.summary.finding(
                    line, t, f"{side}'s score: the log's {team.score}, the monitor's {score.get(side, 0)}"
                )
        robots = game.robots_at(t, {})
        for team in packet.teams:
            side = self.sides[team.number]
            for number, robot in enumerate(team.players, 1):
                key = agent_keys.robot_key(side, number)
                shown = robots.get(key)
                code = self.mapping.penalty(packet.version, robot.penalty) if robot.penalty else None
                penalized = code is not None and not code.substitute
                if shown is None:
                    continue
                if penalized != (shown.state == "penalized"):
                    said = "penalized" if penalized else "not penalized"
                    self.summary.finding(line, t, f"{key}: the log has it {said}, the monitor {shown.state}")
                elif (
                    penalized
                    and shown.remaining is not None
                    and abs(math.ceil(shown.remaining - 1e-9) - robot.secs_till_unpenalised) > REMAINING_SLACK
                ):
                    self.summary.finding(
                        line,
                        t,
                        f"{key}: {robot.secs_till_unpenalised} s of its penalty left in the log, "
                        f"{shown.remaining:g} s by the monitor",
                    )

    # -------------------------------------------------------------------------------------------- storing

    def _mark(self, line: int) -> None:
        if not self.first_line:
            self.first_line = line

    def flush(self) -> None:
        events, poses, line = self.events, self.poses, self.first_line
        self.events, self.poses, self.first_line = [], [], 0
        # the robots the events name (a penalty's robot, a caution's receiver) and the poses', enrolled first
        named = {v for e in events for k in ("robot", "receiver") if isinstance(v := e.args.get(k), str)}
        keys = {k for k in named if agent_keys.is_key(k) and agent_keys.kind(k) == "robot"} | {p.agent for p in poses}
        missing = sorted(k for k in keys if k not in self.known)
        if missing:
            store.add_agents(
                self.session,
                self.match,
                [AgentCreate(key=k, jersey=agent_keys.number(k)) for k in missing],
                ("gc3-log",),
                commit=False,  # with the events and poses: all of the log, or nothing
            )
            self.known |= set(missing)
        try:
            if events:
                rows = store.append_events(self.session, self.match.id, events, loc=("gc3-log", f"line {line}"))
                if rows[0]["seq"] != self.next_seq:
                    raise LogRefused(line, "another writer stored events into the match during the import")
                self.next_seq += len(rows)
            if poses:
                store.add_poses(self.session, self.match.id, poses, loc=("gc3-log", f"line {line}"))
        except InputError as exc:
            why = "; ".join(p["msg"] for p in exc.problems[:3])
            raise LogRefused(line, f"the store refused what the entries from here bring: {why}") from exc
        self.summary.events += len(events)
        self.summary.poses += len(poses)

    def finish(self) -> None:
        self.flush()
        for side in ("home", "away"):
            self.summary.team_messages[side] = {
                "team": self.numbers[side],
                "messages": self.messages[side],
                "budget": self.budget[side],
                "over_budget": max(0, self.messages[side] - self.budget[side]),
                "illegal": self.illegal_messages[side],
            }
        if self.messages["other"]:
            self.summary.team_messages["other"] = {"messages": self.messages["other"]}
        self.summary.statistics = self.statistics.result()


def _base64(data: Any) -> bytes | None:
    if not isinstance(data, str):
        return None
    try:
        return base64.b64decode(data, validate=True)
    except (binascii.Error, ValueError):
        return None


def _parameters(society: Society, meta: Metadata, summary: Summary) -> None:
    """The log's own competition parameters against the rule set's: each difference is listed (the monitor judges
    by the rule set)."""
    fields = dict(society.competition_fields)
    if not fields:
        return
    for name, path in fields.items():
        try:
            given = competition_params.parameters_from(meta.competition, {name: path}, "the log")[name]["value"]
        except competition_params.CompetitionError as exc:
            summary.parameters.append({"line": meta.line, "name": name, "what": f"the log's parameters: {exc}"})
            continue
        rule = society.parameters.get(name)
        if rule is not None and float(rule.value) != float(given):
            summary.parameters.append(
                {
                    "line": meta.line,
                    "name": name,
                    "what": f"the log's {path} is {given:g}, the rule set {society.rule_set}'s {name} {rule.value:g} "
                    f"{rule.unit}: the monitor judges by the rule set",
                }
            )


def import_log(
    session: Session,
    path: Path,
    match: Match | None = None,
    rule_set: str | None = None,
    progress: Callable[[int, int], None] | None = None,
    every: int = 5000,
) -> tuple[Match, dict]:
    """Import one log (into `match`, else a new one); commit and answer the match and the import's summary.
    `progress(entries read, line)` is told every `every` entries. LogRefused (with the line) leaves the store as
    it was."""
    digest = sha256_of(path)
    known = session.exec(select(GameControllerLog).where(GameControllerLog.sha256 == digest)).first()
    if known is not None:
        raise LogRefused(0, f"{path.name} is already imported, into match {known.match_id}")
    entries = reader.entries(path)
    meta = metadata(next(entries, None))
    names = team_names(HSL_TEAMS_FILE if meta.teams.division is not None else TEAMS_FILE)
    summary = Summary(path.name)
    summary.metadata = {
        "creator": meta.creator,
        "version": meta.version,
        "timestamp": meta.timestamp,
        "competition": str(meta.competition.get("name", "")),
        "control_data": meta.control_version,
        "long": meta.teams.long,
        "division": meta.teams.division,
        "kick_off_side": meta.kick_off_side,
        "teams": {
            side: {"number": number, "name": names.get(number, f"team {number}"), **meta.colours[side]}
            for side, number in (("home", meta.teams.home), ("away", meta.teams.away))
        },
    }
    made = match is None
    try:
        if match is None:
            division = DIVISIONS.get(meta.teams.division or "", 1)
            chosen = rule_set or rule_set_for(meta.control_version, meta.teams.players_per_team, "", division)
            home, away = (names.get(n, f"team {n}") for n in (meta.teams.home, meta.teams.away))
            match = open_match(
                session,
                MatchCreate(
                    name=f"{home} v {away} ({meta.timestamp[:10] or path.stem})"[:200],
                    competition=str(meta.competition.get("name", ""))[:200],
                    home_team=home[:100],
                    away_team=away[:100],
                    rule_set=chosen,
                ),
                "GameController operator",
                ("gc3-log",),
            )
        society = load_society(match.rule_set)
        _parameters(society, meta, summary)
        work = _Import(session, match, society, meta, summary)
        read = 0
        for entry in entries:
            read += 1
            if isinstance(entry, reader.Damage):
                summary.skip(entry.line, entry.what)
                continue
            summary.entries[entry.kind] += 1
            if summary.intact and entry.kind != "end":
                summary.skip(entry.line, "an entry after the log's end")
                continue
            work.entry(entry)
            if progress is not None and read % every == 0:
                progress(read, entry.line)
        work.finish()
        if not summary.intact:
            summary.skip(0, "no end entry: the log was cut off (what it holds up to there is imported)")
        session.add(
            GameControllerLog(match_id=match.id, file_name=path.name[:300], sha256=digest, summary=summary.as_json())
        )
        session.commit()
    except BaseException:
        session.rollback()
        if match is not None:
            store.forget_agents(session, match.id)  # robots added in the rolled-back transaction are gone
        if made and match is not None:
            store.discard_match(session, match.id)  # the match made for the log goes with it
        raise
    return match, summary.as_json()


def logs_of(session: Session, match_id: int) -> list[GameControllerLog]:
    return list(
        session.exec(
            select(GameControllerLog).where(GameControllerLog.match_id == match_id).order_by(col(GameControllerLog.id))
        )
    )
