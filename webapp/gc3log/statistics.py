"""The SPL's own statistics of a game, from its GameController 3 log, as `game_controller_logs/src/statistics.rs`
defines them (the tree of today; the 2023 log has the same entries).

Per team: goals (not in the penalty shoot-out, nor while the team's communication was illegal), timeouts taken,
penalties per call (pushing counts pushing, foul and penalty kick), set plays for and against (a foul gives the
other team a pushing free kick, a penalty-kick call a penalty kick), and the time of active players: for each
span between two game states in ready, set or playing (not in the shoot-out), the span times the team's players
that are unpenalized and sent a status message within 4 s of the last time the game stood. An undo takes back
the actions up to its `states`-th user action (actions of the network and of timers are taken back with them).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

CALLS = (
    "requestForPickUp",
    "illegalPosition",
    "motionInStandby",
    "motionInSet",
    "fallenInactive",
    "localGameStuck",
    "ballHolding",
    "playerStance",
    "pushing",
    "playingWithArmsHands",
    "leavingTheField",
)
SET_PLAYS = ("kickIn", "goalKick", "cornerKick", "pushingFreeKick", "penaltyKick")
# The HSL GameController's calls and set plays (its types.rs: PenaltyCall, SetPlay), counted the same way
HSL_CALLS = (
    "illegalPosition",
    "motionInSet",
    "motionInStop",
    "localGameStuck",
    "incapableRobot",
    "requestForPickUp",
    "ballHolding",
    "leavingTheField",
    "playingWithArmsHands",
    "pushing",
    "caution",
    "sendOff",
)
HSL_SET_PLAYS = ("directFreeKick", "indirectFreeKick", "penaltyKick", "throwIn", "goalKick", "cornerKick")
PUSHING_CALLS = ("pushing", "foul", "penaltyKick")  # statistics.rs: one column for the three
ACTIVE_WITHIN = 4.0  # s: a player is active while it sent a status message this recently
RUNNING = ("ready", "set", "playing")
SIDES = ("home", "away")


@dataclass(frozen=True)
class _Action:
    user: bool
    kind: str
    side: str | None
    detail: str | None  # the penalty call, the set play
    shootout: bool  # the game state before it was in the penalty shoot-out
    illegal: bool  # the acting side's communication was illegal in the game state before it


@dataclass
class TeamStatistics:
    goals: int = 0
    timeouts: int = 0
    penalties: Counter = field(default_factory=Counter)
    set_plays_for: Counter = field(default_factory=Counter)
    set_plays_against: Counter = field(default_factory=Counter)
    active_players: float = 0.0  # s (player-seconds)
    ready_set_playing: float = 0.0  # s
    playing: float = 0.0  # s

    def as_json(self, calls: tuple[str, ...] = CALLS, set_plays: tuple[str, ...] = SET_PLAYS) -> dict:
        return {
            "goals": self.goals,
            "timeouts": self.timeouts,
            "penalties": {call: self.penalties[call] for call in calls},
            "set_plays_for": {play: self.set_plays_for[play] for play in set_plays},
            "set_plays_against": {play: self.set_plays_against[play] for play in set_plays},
            "active_players_ms": round(self.active_players * 1000),
            "ready_set_playing_ms": round(self.ready_set_playing * 1000),
            "playing_ms": round(self.playing * 1000),
        }


class Statistics:
    """Fed the log's entries in order (`action`, `game_state`, `status`); `result()` answers per team."""

    def __init__(self, numbers: dict[str, int], calls: tuple[str, ...] = CALLS, set_plays: tuple[str, ...] = SET_PLAYS):
        self.numbers = numbers
        self.calls, self.set_plays = calls, set_plays  # the columns: GameController 3's, or the HSL's
        self.teams = {side: TeamStatistics() for side in SIDES}
        self.actions: list[_Action] = []
        self.aliveness: dict[tuple[str, int], float] = {}
        self.last_state: dict | None = None
        self.last_at = 0.0
        self.last_stopped_at = 0.0

    def action(self, body: dict) -> None:
        action = body.get("action") or {}
        kind, args = action.get("type"), action.get("args") or {}
        user = body.get("source") == "user"
        if kind == "undo":
            states = args.get("states", 0) if isinstance(args, dict) else 0
            undone = 0
            while undone < states and self.actions:
                if self.actions.pop().user:
                    undone += 1
            return
        side = args.get("side") if isinstance(args, dict) else None
        detail = None
        if kind == "penalize":
            detail = args.get("call")
        elif kind == "startSetPlay":
            detail = args.get("setPlay")
        last = self.last_state
        shootout = last is not None and last.get("phase") == "penaltyShootout"
        illegal = bool(last and side in SIDES and (last.get("teams") or {}).get(side, {}).get("illegalCommunication"))
        self.actions.append(_Action(user, str(kind), side, detail, shootout, illegal))

    def game_state(self, at: float, state: dict) -> None:
        last = self.last_state
        if last is not None:
            if last.get("phase") != "penaltyShootout" and last.get("state") in RUNNING:
                dt = at - self.last_at
                for side in SIDES:
                    players = ((last.get("teams") or {}).get(side) or {}).get("players") or []
                    active = sum(
                        1
                        for number, player in enumerate(players, 1)
                        if player.get("penalty") == "noPenalty"
                        and (seen := self.aliveness.get((side, number))) is not None
                        and seen + ACTIVE_WITHIN >= self.last_stopped_at
                    )
                    team = self.teams[side]
                    team.active_players += dt * active
                    team.ready_set_playing += dt
                    if last.get("state") == "playing":
                        team.playing += dt
            else:
                self.last_stopped_at = at
        self.last_state = state
        self.last_at = at

    def status(self, at: float, team_number: int, player: int) -> None:
        for side, number in self.numbers.items():
            if number == team_number:
                self.aliveness[side, player] = at

    def result(self) -> dict[str, dict]:
        for a in self.actions:
            if a.shootout or a.side not in SIDES:
                continue
            side, other = a.side, ("away" if a.side == "home" else "home")
            if a.kind == "goal":
                if not a.illegal:
                    self.teams[side].goals += 1
            elif a.kind == "penalize" and a.detail:
                call = "pushing" if a.detail in PUSHING_CALLS else a.detail
                self.teams[side].penalties[call] += 1
                given = {"foul": "pushingFreeKick", "penaltyKick": "penaltyKick"}.get(a.detail)
                if given:
                    self.teams[other].set_plays_for[given] += 1
                    self.teams[side].set_plays_against[given] += 1
            elif a.kind == "startSetPlay" and a.detail:
                self.teams[side].set_plays_for[a.detail] += 1
                self.teams[other].set_plays_against[a.detail] += 1
            elif a.kind == "timeout":
                self.teams[side].timeouts += 1
        self.actions = []  # counted once
        return {
            side: {"team": self.numbers[side], **self.teams[side].as_json(self.calls, self.set_plays)} for side in SIDES
        }
