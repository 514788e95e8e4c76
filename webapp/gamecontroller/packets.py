"""The GameController's datagrams, byte for byte (RoboCupGameControlData.h of the 2015 GC, of GC 3 and of the HSL's).

Control data "RGme" version 9 (2015, 244 bytes), versions 15 to 18 (GC 3, 118 bytes, one layout; what their
values mean per version is in `versions`), 19 (the HSL GameController of April 2026, 198 bytes) and 20 (the HSL's
of RoboCup 2026, 158 bytes); "RGTD", the true data to monitors, has the same layout. Status data
"RGrt" version 2 (2015 return data, 8 bytes) and
version 4 (GC 3, 32 bytes; forwarded to monitors on port 3940 behind the sender's IPv4 address). All integers
little-endian, no padding. A datagram of the wrong size, header or version raises `Malformed` with its kind,
so that listeners count it and carry on.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

from webapp.coach.udp import Malformed  # one kind of error for every datagram of the field network
from webapp.gamecontroller.versions import GC3_VERSIONS, HSL_VERSIONS

CONTROL_HEADERS = (b"RGme", b"RGTD")
STATUS_HEADER = b"RGrt"
MONITOR_REQUEST = b"RGTr" + bytes([0])  # GC 3: "send me the true data and the status messages"

# Control data, version 9: header, version u16, packetNumber, playersPerTeam, gameType, state, firstHalf,
# kickOffTeam, secondaryState, dropInTeam, dropInTime u16, secsRemaining u16, secondaryTime u16.
CONTROL_9 = struct.Struct("<4sHBBBBBBBBHHH")
ROBOT_9 = struct.Struct("<BB")  # penalty, secsTillUnpenalised
TEAM_9 = struct.Struct(
    "<BBBBHB81s"
)  # teamNumber, teamColour, score, penaltyShot, singleShots, coachSequence, coachMessage
PLAYERS_9 = 11
TEAM_9_SIZE = TEAM_9.size + ROBOT_9.size * (1 + PLAYERS_9)  # the coach's RobotInfo, then the players'
SIZE_9 = CONTROL_9.size + 2 * TEAM_9_SIZE

# Control data, versions 15 to 18: header, version u8, packetNumber, playersPerTeam, competitionPhase,
# competitionType, gamePhase, state, setPlay, firstHalf, kickingTeam, secsRemaining i16, secondaryTime i16.
CONTROL_18 = struct.Struct("<4sBBBBBBBBBBhh")
TEAM_18 = struct.Struct(
    "<BBBBBBHH"
)  # teamNumber, fieldPlayerColour, goalkeeperColour, goalkeeper, score, penaltyShot, singleShots, messageBudget
ROBOT_18 = ROBOT_9
PLAYERS_18 = 20
TEAM_18_SIZE = TEAM_18.size + ROBOT_18.size * PLAYERS_18
SIZE_18 = CONTROL_18.size + 2 * TEAM_18_SIZE

# Control data, versions 19 and 20 (the HSL's): header, version u8, packetNumber, playersPerTeam, competitionType
# (the division), stopped, gamePhase, state, setPlay, firstHalf, kickingTeam, secsRemaining i16, secondaryTime i16;
# TeamInfo as in 18; RobotInfo penalty, secsTillUnpenalised, warnings, cautions (19) or without warnings (20).
CONTROL_HSL = struct.Struct("<4sBBBBBBBBBBhh")
ROBOT_19 = struct.Struct("<BBBB")
ROBOT_20 = struct.Struct("<BBB")
ROBOTS_HSL = {19: ROBOT_19, 20: ROBOT_20}
SIZES_HSL = {v: CONTROL_HSL.size + 2 * (TEAM_18.size + r.size * PLAYERS_18) for v, r in ROBOTS_HSL.items()}

RETURN_2 = struct.Struct("<4sBBBB")  # header, version, team, player, message
STATUS_4 = struct.Struct("<4sBBBB3ff2f")  # header, version, playerNum, teamNum, fallen, pose, ballAge, ball
RETURN_MESSAGES = {0: "penalise", 1: "unpenalise", 2: "alive"}
VRC_VERSION = 255  # "RGrt" version 255: a Visual Referee Challenge message (a robot's reading of a referee signal)
MAX_DATAGRAM = 512  # nothing the GameController sends is larger; a larger datagram is refused unread


@dataclass(frozen=True)
class RobotInfo:
    penalty: int
    secs_till_unpenalised: int
    cautions: int = 0  # the HSL's (19, 20): yellow cards
    warnings: int = 0  # version 19 only


@dataclass(frozen=True)
class TeamInfo:
    number: int
    score: int
    players: tuple[RobotInfo, ...]
    coach_sequence: int | None = None  # version 9 only
    coach_message: str | None = None
    goalkeeper: int | None = None  # GC 3 only
    message_budget: int | None = None
    penalty_shot: int = 0  # version 18 outside a shoot-out: the team's fallback mode


@dataclass(frozen=True)
class ControlData:
    header: str  # RGme, or RGTD (GC 3's true data)
    version: int
    packet_number: int
    players_per_team: int
    state: int
    first_half: bool
    kicking_team: int  # version 9: kickOffTeam; GC 3: kickingTeam (255 from version 18: none)
    game_phase: int  # version 9: secondaryState; GC 3: gamePhase
    set_play: int  # GC 3 only (0 otherwise)
    secs_remaining: int
    secondary_time: int
    teams: tuple[TeamInfo, TeamInfo]
    competition_phase: int = 0  # version 9: gameType; GC 3: competitionPhase (1: play-off)
    competition_type: int = (
        0  # GC 3: the challenge or leaderboard; the HSL's: the division (0 small, 1 middle, 2 large)
    )
    stopped: bool = False  # the HSL's: play is stopped (every clock stands)

    def team(self, number: int) -> TeamInfo | None:
        return next((t for t in self.teams if t.number == number), None)


@dataclass(frozen=True)
class ReturnData:
    """2015 return data: a robot saying it is alive, or asking to be (un)penalised by hand."""

    team: int
    player: int
    message: str


@dataclass(frozen=True)
class StatusMessage:
    """GC 3 status data as forwarded to monitors: the sender's address and what the robot reports."""

    address: str
    team: int
    player: int
    fallen: bool | None  # None: unset (255) or a value that is neither 0 nor 1
    x: float
    y: float
    theta: float
    ball_age: float
    ball_x: float
    ball_y: float


def _text(raw: bytes) -> str:
    return raw.split(b"\x00", 1)[0].decode("utf-8", errors="replace")


def _robots(data: bytes, offset: int, count: int) -> tuple[RobotInfo, ...]:
    return tuple(RobotInfo(*ROBOT_9.unpack_from(data, offset + i * ROBOT_9.size)) for i in range(count))


def _sized(data: bytes, size: int, what: str) -> None:
    if len(data) != size:
        kind = "truncated" if len(data) < size else "oversized"
        raise Malformed(kind, f"{len(data)} bytes; {what} has {size}")


def parse_control(data: bytes) -> ControlData:
    if len(data) > MAX_DATAGRAM:
        raise Malformed("oversized", f"{len(data)} bytes; no control data is larger than {SIZE_9}")
    if len(data) < 6:
        raise Malformed("truncated", f"{len(data)} bytes: too short for a header and a version")
    header = data[:4]
    if header not in CONTROL_HEADERS:
        raise Malformed("header", f"header {header!r}, not RGme or RGTD")
    if data[4] == 9 and data[5] == 0 and header == b"RGme":
        _sized(data, SIZE_9, "control data version 9")
        return _control_9(data)
    if data[4] in GC3_VERSIONS:
        _sized(data, SIZE_18, f"control data version {data[4]}")
        return _control_18(data)
    if data[4] in HSL_VERSIONS:
        _sized(data, SIZES_HSL[data[4]], f"control data version {data[4]}")
        return _control_hsl(data)
    version = struct.unpack_from("<H", data, 4)[0] if data[5] == 0 else data[4]
    raise Malformed(
        "version",
        f"control data version {version}; known: 9 (2015), 15 to 18 (GameController 3, 2023-2025) and 19, 20 "
        "(the HSL GameController, 2026)",
    )


def _control_9(data: bytes) -> ControlData:
    (
        _,
        version,
        number,
        per_team,
        game_type,
        state,
        first_half,
        kick_off,
        secondary,
        _drop_team,
        _drop_time,
        secs,
        secondary_time,
    ) = CONTROL_9.unpack_from(data)
    teams = []
    for side in range(2):
        offset = CONTROL_9.size + side * TEAM_9_SIZE
        team_number, _colour, score, _shot, _single, coach_sequence, coach_message = TEAM_9.unpack_from(data, offset)
        players = _robots(data, offset + TEAM_9.size + ROBOT_9.size, PLAYERS_9)  # past the coach's RobotInfo
        teams.append(TeamInfo(team_number, score, players, coach_sequence, _text(coach_message)))
    return ControlData(
        "RGme",
        version,
        number,
        per_team,
        state,
        bool(first_half),
        kick_off,
        secondary,
        0,
        secs,
        secondary_time,
        (teams[0], teams[1]),
        game_type,
    )


def _control_18(data: bytes) -> ControlData:
    (
        header,
        version,
        number,
        per_team,
        competition_phase,
        competition_type,
        game_phase,
        state,
        set_play,
        first_half,
        kicking,
        secs,
        secondary_time,
    ) = CONTROL_18.unpack_from(data)
    teams = _teams(data, CONTROL_18.size, ROBOT_18, lambda penalty, secs: RobotInfo(penalty, secs))
    return ControlData(
        header.decode(),
        version,
        number,
        per_team,
        state,
        bool(first_half),
        kicking,
        game_phase,
        set_play,
        secs,
        secondary_time,
        teams,
        competition_phase,
        competition_type,
    )


def _teams(data: bytes, start: int, robot: struct.Struct, read) -> tuple[TeamInfo, TeamInfo]:
    """The two TeamInfo of GC 3's layout (and the HSL's) from `start`: each RobotInfo is `robot`, read by `read`."""
    size = TEAM_18.size + robot.size * PLAYERS_18
    teams = []
    for side in range(2):
        offset = start + side * size
        number, _fp, _gk_colour, goalkeeper, score, shot, _single, budget = TEAM_18.unpack_from(data, offset)
        players = tuple(
            read(*robot.unpack_from(data, offset + TEAM_18.size + i * robot.size)) for i in range(PLAYERS_18)
        )
        teams.append(TeamInfo(number, score, players, goalkeeper=goalkeeper, message_budget=budget, penalty_shot=shot))
    return teams[0], teams[1]


def _control_hsl(data: bytes) -> ControlData:
    (
        header,
        version,
        number,
        per_team,
        competition_type,
        stopped,
        game_phase,
        state,
        set_play,
        first_half,
        kicking,
        secs,
        secondary_time,
    ) = CONTROL_HSL.unpack_from(data)
    if version == 19:  # penalty, secsTillUnpenalised, warnings, cautions
        teams = _teams(data, CONTROL_HSL.size, ROBOT_19, lambda p, secs, w, c: RobotInfo(p, secs, c, w))
    else:  # penalty, secsTillUnpenalised, cautions
        teams = _teams(data, CONTROL_HSL.size, ROBOT_20, lambda p, secs, c: RobotInfo(p, secs, c))
    return ControlData(
        header.decode(),
        version,
        number,
        per_team,
        state,
        bool(first_half),
        kicking,
        game_phase,
        set_play,
        secs,
        secondary_time,
        teams,
        0,
        competition_type,
        stopped=bool(stopped),
    )


def is_vrc(data: bytes, offset: int = 0) -> bool:
    """A Visual Referee Challenge message ("RGrt" version 255): no status message, and no malformed one either."""
    return len(data) > offset + 4 and data[offset : offset + 4] == STATUS_HEADER and data[offset + 4] == VRC_VERSION


def parse_return(data: bytes) -> ReturnData:
    """2015 return data (version 2); GC 3's status data goes through `parse_status`."""
    if len(data) < 5 or data[:4] != STATUS_HEADER:
        raise Malformed("header" if len(data) >= 4 else "truncated", "not return data")
    if data[4] != 2:
        raise Malformed("version", f"return data version {data[4]}; this port takes version 2 (2015)")
    _sized(data, RETURN_2.size, "return data version 2")
    _, _, team, player, message = RETURN_2.unpack(data)
    return ReturnData(team, player, RETURN_MESSAGES.get(message, f"message {message}"))


def parse_status(data: bytes) -> StatusMessage:
    """A forwarded status message: the sender's IPv4 address (4 bytes), then "RGrt" version 4."""
    if len(data) > MAX_DATAGRAM:
        raise Malformed("oversized", f"{len(data)} bytes; a forwarded status message has {4 + STATUS_4.size}")
    if len(data) < 9:
        raise Malformed("truncated", f"{len(data)} bytes: too short for an address, a header and a version")
    return status_datagram(".".join(str(b) for b in data[:4]), data[4:])


def status_datagram(address: str, data: bytes) -> StatusMessage:
    """A robot's status message as it sent it ("RGrt" version 4, 32 bytes), from `address` (a forwarded one, or
    a GameController 3 log's statusMessage entry: host and data)."""
    if len(data) < 5:
        raise Malformed("truncated", f"{len(data)} bytes: too short for a header and a version")
    if data[:4] != STATUS_HEADER:
        raise Malformed("header", f"header {data[:4]!r}, not {STATUS_HEADER!r}")
    if data[4] != 4:
        raise Malformed("version", f"status data version {data[4]}; known: 4 (GameController 3)")
    _sized(data, STATUS_4.size, "a status message")
    _, _, player, team, fallen, x, y, theta, ball_age, ball_x, ball_y = STATUS_4.unpack_from(data, 0)
    values = (x, y, theta, ball_age, ball_x, ball_y)
    if any(v != v or v in (float("inf"), float("-inf")) for v in values):
        raise Malformed("value", "a pose or ball value is not a finite number")
    # fallen is 1 (fallen) or 0 (can play); 255 is the constructor's "unset", and any other value tells nothing
    return StatusMessage(
        address, team, player, None if fallen > 1 else bool(fallen), x, y, theta, ball_age, ball_x, ball_y
    )
