"""A log's `!gameState` (the whole true game after an action) as the control data the GameController sends of it.

GameController 3 builds its control data from the same game state (`game_controller_msgs/src/control_message.rs`),
so a log replays through the bridge's own step (`mapping.translate`) and records what the live link would
have: the same acts at the same match time. The names are those of `game_controller_core/src/types.rs`, of 2023
(control data 15) and of today (standby, motion in standby, a kicking side that may be none: 18), and those of the
HSL GameController's (RoboCup-HumanoidSoccerLeague/GameController, the same core rebranded: `stopped`, the halves of
extra time, free kicks and throw-ins, cautions; control data 19 of April 2026 and 20 of RoboCup 2026).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from webapp.gamecontroller.packets import ControlData, RobotInfo, TeamInfo
from webapp.gamecontroller.versions import HSL_VERSIONS

# control_message.rs: State::Initial | State::Timeout -> STATE_INITIAL (a timeout is gamePhase TIMEOUT)
STATES = {"initial": 0, "ready": 1, "set": 2, "playing": 3, "finished": 4, "standby": 5, "timeout": 0}
SET_PLAYS = {
    "noSetPlay": 0,
    "kickOff": 0,  # control_message.rs: a kick-off is no set play in the control data
    "kickIn": 4,
    "goalKick": 1,
    "cornerKick": 3,
    "pushingFreeKick": 2,
    "penaltyKick": 5,
}
PENALTIES = {
    "noPenalty": 0,
    "substitute": 14,
    "pickedUp": 7,
    "illegalPositionInSet": 9,
    "illegalPosition": 5,
    "motionInSet": 3,
    "fallenInactive": 4,
    "localGameStuck": 8,
    "ballHolding": 1,
    "playingWithArmsHands": 1,  # PENALTY_SPL_ILLEGAL_BALL_CONTACT for both
    "playerStance": 10,
    "playerPushing": 2,
    "leavingTheField": 6,
    "motionInStandby": 11,  # 2024 on (control data 17, 18)
    "motionInInitial": 11,  # 2024 (control data 16)
}
PHASES = ("firstHalf", "secondHalf", "penaltyShootout")
GAME_PHASE_NORMAL, GAME_PHASE_SHOOTOUT, GAME_PHASE_EXTRA, GAME_PHASE_TIMEOUT = 0, 1, 2, 3

# The HSL's (types.rs and control_message.rs of its GameController): a kick-off is set play 0 on the wire
SET_PLAYS_HSL = {
    "noSetPlay": 0,
    "kickOff": 0,
    "directFreeKick": 1,
    "indirectFreeKick": 2,
    "penaltyKick": 3,
    "throwIn": 4,
    "goalKick": 5,
    "cornerKick": 6,
}
PENALTIES_HSL = {
    19: {
        "noPenalty": 0,
        "illegalPositioning": 1,
        "motionInSet": 2,
        "localGameStuck": 3,
        "incapableRobot": 4,
        "pickedUp": 5,
        "ballHolding": 6,
        "leavingTheField": 7,
        "playingWithArmsHands": 8,
        "pushing": 9,
        "sentOff": 10,
        "substitute": 11,
    },
    20: {
        "noPenalty": 0,
        "illegalPositioning": 1,
        "motionInSet": 2,
        "motionInStop": 3,
        "localGameStuck": 4,
        "incapableRobot": 5,
        "pickedUp": 6,
        "ballHolding": 7,
        "leavingTheField": 8,
        "playingWithArmsHands": 9,
        "pushing": 10,
        "cautioned": 11,
        "sentOff": 12,
        "substitute": 13,
    },
}
PHASES_HSL = ("firstHalf", "secondHalf", "firstExtraHalf", "secondExtraHalf", "penaltyShootout")
DIVISIONS = {"small": 0, "middle": 1, "large": 2}  # COMPETITION_TYPE_SMALL, _MIDDLE, _LARGE
KICKING_NONE = 255


class GameStateError(ValueError):
    pass


def seconds(timer: Any) -> float | None:
    """A timer's remaining seconds (`stopped`: None); both parts of `remaining` carry the sign (timer.rs)."""
    if timer == "stopped" or timer is None:
        return None
    remaining = timer.get("remaining") if isinstance(timer, dict) else None
    if not (isinstance(remaining, list) and len(remaining) == 2 and all(isinstance(v, int) for v in remaining)):
        raise GameStateError(f"a timer that is neither stopped nor started with a remaining [secs, nanos]: {timer!r}")
    return remaining[0] + remaining[1] / 1e9


def whole(value: float | None, low: int, high: int) -> int:
    """control_message.rs get_duration: the whole seconds, one more for a positive fraction, clamped."""
    if value is None:
        return 0
    secs = int(value)  # whole_seconds(): toward zero
    nanos = round((value - secs) * 1e9)
    return max(low, min(high, secs + (1 if nanos > 0 else 0)))


@dataclass(frozen=True)
class Teams:
    """The log's metadata: the teams' numbers by side, whether the game is long (a play-off), the half's length."""

    home: int
    away: int
    players_per_team: int
    long: bool
    half: float = 600.0
    division: str | None = None  # the HSL's: small, middle, large (its control data's competitionType)


def runs(timer: Any, state: dict, teams: Teams) -> bool:
    """timer.rs: whether a started timer counts down in this game state (EvaluatedRunConditions)."""
    if not isinstance(timer, dict) or state.get("stopped") is True:
        return False  # the HSL's timer.rs: no timer runs while play is stopped
    condition, now = timer.get("runCondition"), state.get("state")
    if condition == "always":
        return True
    if condition == "readyOrPlaying":
        return now in ("ready", "playing")
    primary = seconds(state.get("primaryTimer")) if isinstance(state.get("primaryTimer"), dict) else None
    return now == "playing" or (
        now in ("ready", "set") and state.get("phase") != "penaltyShootout" and not teams.long and primary != teams.half
    )


def aged(timer: Any, state: dict, teams: Teams, dt: float) -> float | None:
    """A timer's remaining seconds `dt` after the game state was logged, nothing else happening (timer.rs seek:
    an overflowing timer goes below 0, the others stop at 0; an expiry is an action of its own in the log)."""
    left = seconds(timer)
    if left is None or dt <= 0 or not runs(timer, state, teams):
        return left
    left -= dt
    return left if timer.get("behaviorAtZero") == "overflow" else max(0.0, left)


def _name(value: Any, table: dict[str, int], what: str) -> int:
    if value not in table:
        raise GameStateError(f"{what} {value!r} is none GameController 3 has")
    return table[value]


def _count(value: Any, what: str) -> int:
    if value is None:
        return 0
    if not isinstance(value, int) or not 0 <= value <= 255:
        raise GameStateError(f"{what} is not a count: {value!r}")
    return value


def _team(
    number: int, team: Any, side: str, state: dict, teams: Teams, dt: float, penalties: dict[str, int]
) -> TeamInfo:
    if not isinstance(team, dict):
        raise GameStateError(f"teams.{side} is not a team")
    players = team.get("players")
    if not isinstance(players, list):
        raise GameStateError(f"teams.{side}.players is not a list")
    robots = []
    for i, player in enumerate(players):
        if not isinstance(player, dict):
            raise GameStateError(f"teams.{side}.players[{i}] is not a player")
        code = _name(player.get("penalty"), penalties, f"teams.{side}.players[{i}].penalty")
        robots.append(
            RobotInfo(
                code,
                whole(aged(player.get("penaltyTimer"), state, teams, dt), 0, 255),
                _count(player.get("cautions"), f"teams.{side}.players[{i}].cautions"),
                _count(player.get("warnings"), f"teams.{side}.players[{i}].warnings"),
            )
        )
    score = team.get("score")
    if not isinstance(score, int) or not 0 <= score <= 255:
        raise GameStateError(f"teams.{side}.score is not a score: {score!r}")
    return TeamInfo(
        number,
        score,
        tuple(robots),
        goalkeeper=team.get("goalkeeper") if isinstance(team.get("goalkeeper"), int) else 0,
        message_budget=int(team.get("messageBudget", 0)),
        penalty_shot=int(team.get("penaltyShot", 0)),
    )


def control_data(state: dict, teams: Teams, version: int, number: int, dt: float = 0.0) -> ControlData:
    """The true data (RGTD) GameController 3 sends of this game state `dt` seconds after it was logged (its timers
    run on; nothing else changes until the next action), as `version` of its control data."""
    hsl = version in HSL_VERSIONS
    phase = state.get("phase")
    if phase not in (PHASES_HSL if hsl else PHASES):
        raise GameStateError(f"phase {phase!r} is none {'the HSL GameController' if hsl else 'GameController 3'} has")
    raw_state = state.get("state")
    code = _name(raw_state, STATES, "state")
    if raw_state == "standby" and (hsl or version < 17):
        if hsl:
            raise GameStateError("state 'standby' is none the HSL GameController has")
        version = 17  # a standby state: a GameController of 2024 on, whatever the metadata said
    stopped = state.get("stopped", False)
    if not isinstance(stopped, bool):
        raise GameStateError(f"stopped is not true or false: {stopped!r}")
    game_phase = (
        GAME_PHASE_TIMEOUT
        if raw_state == "timeout"
        else GAME_PHASE_SHOOTOUT
        if phase == "penaltyShootout"
        else GAME_PHASE_EXTRA
        if phase in ("firstExtraHalf", "secondExtraHalf")
        else GAME_PHASE_NORMAL
    )
    kicking = state.get("kickingSide")
    kicking_team = {"home": teams.home, "away": teams.away}.get(kicking, KICKING_NONE) if kicking else KICKING_NONE
    sides = state.get("sides")
    if sides not in ("homeDefendsLeftGoal", "homeDefendsRightGoal"):
        raise GameStateError(f"sides {sides!r} is no side mapping")
    raw = state.get("teams")
    if not isinstance(raw, dict):
        raise GameStateError("teams is not the two teams")
    penalties = PENALTIES_HSL[version] if hsl else PENALTIES
    home = _team(teams.home, raw.get("home"), "home", state, teams, dt, penalties)
    away = _team(teams.away, raw.get("away"), "away", state, teams, dt, penalties)
    ordered = (home, away) if sides == "homeDefendsLeftGoal" else (away, home)
    return ControlData(
        header="RGTD",
        version=version,
        packet_number=number % 256,
        players_per_team=teams.players_per_team,
        state=code,
        first_half=phase in ("firstHalf", "firstExtraHalf"),
        kicking_team=kicking_team,
        game_phase=game_phase,
        set_play=_name(state.get("setPlay"), SET_PLAYS_HSL if hsl else SET_PLAYS, "setPlay"),
        secs_remaining=whole(aged(state.get("primaryTimer"), state, teams, dt), -32768, 32767),
        secondary_time=whole(aged(state.get("secondaryTimer"), state, teams, dt), -32768, 32767),
        teams=ordered,
        competition_phase=0 if hsl else (1 if teams.long else 0),
        competition_type=DIVISIONS.get(teams.division or "", 1) if hsl else 0,
        stopped=stopped,
    )
