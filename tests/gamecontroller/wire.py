"""Datagrams as a GameController and robots send them, packed field by field at the offsets of the field tables
in shared/design/gamecontroller.md (independently of the product's own layouts, which the tests check)."""

from __future__ import annotations

import struct


def control_9(
    *,
    packet_number=0,
    state=0,
    first_half=True,
    kick_off_team=255,
    secondary_state=0,
    secs_remaining=600,
    secondary_time=0,
    teams,
    players_per_team=5,
    game_type=0,
) -> bytes:
    """2015, version 9, 244 bytes. teams: two dicts (number, score, coach_sequence, coach_message, players)."""
    out = bytearray(244)
    out[0:4] = b"RGme"
    struct.pack_into("<H", out, 4, 9)
    out[6], out[7], out[8], out[9] = packet_number % 256, players_per_team, game_type, state
    out[10], out[11], out[12], out[13] = int(first_half), kick_off_team, secondary_state, 0
    struct.pack_into("<HHH", out, 14, 0xFFFF, secs_remaining, secondary_time)
    for base, team in zip((20, 132), teams, strict=False):
        out[base], out[base + 1], out[base + 2] = team["number"], team.get("colour", 0), team.get("score", 0)
        out[base + 3] = 0  # penaltyShot
        struct.pack_into("<H", out, base + 4, 0)  # singleShots
        out[base + 6] = team.get("coach_sequence", 0) % 256
        message = team.get("coach_message", b"")[:81]
        out[base + 7 : base + 7 + len(message)] = message
        # base + 88: the coach's RobotInfo, then 11 players' (penalty, secsTillUnpenalised)
        for i, (penalty, secs) in enumerate(team.get("players", [])):
            out[base + 90 + 2 * i], out[base + 91 + 2 * i] = penalty, secs
    return bytes(out)


def control_18(
    *,
    header=b"RGme",
    packet_number=0,
    state=0,
    first_half=True,
    kicking_team=255,
    game_phase=0,
    set_play=0,
    secs_remaining=600,
    secondary_time=0,
    teams,
    players_per_team=7,
    version=18,
    competition_phase=0,
    competition_type=0,
) -> bytes:
    """GC 3, versions 15 to 18 (one layout), 118 bytes. teams in the order of the field sides (left goal first)."""
    out = bytearray(118)
    out[0:4] = header
    out[4], out[5], out[6] = version, packet_number % 256, players_per_team
    out[7], out[8] = competition_phase, competition_type
    out[9], out[10], out[11], out[12], out[13] = game_phase, state, set_play, int(first_half), kicking_team
    struct.pack_into("<hh", out, 14, secs_remaining, secondary_time)
    for base, team in zip((18, 68), teams, strict=False):
        out[base], out[base + 1], out[base + 2], out[base + 3] = team["number"], 0, 1, team.get("goalkeeper", 1)
        out[base + 4], out[base + 5] = team.get("score", 0), 0
        struct.pack_into("<HH", out, base + 6, 0, team.get("message_budget", 1200))
        for i, (penalty, secs) in enumerate(team.get("players", [])):
            out[base + 10 + 2 * i], out[base + 11 + 2 * i] = penalty, secs
    return bytes(out)


def control_hsl(
    *,
    version=20,
    header=b"RGme",
    packet_number=0,
    players_per_team=5,
    competition_type=1,
    stopped=0,
    game_phase=0,
    state=0,
    set_play=0,
    first_half=True,
    kicking_team=255,
    secs_remaining=600,
    secondary_time=0,
    teams,
) -> bytes:
    """The HSL GameController, version 19 (198 bytes: RobotInfo penalty, secsTillUnpenalised, warnings, cautions)
    or 20 (158 bytes: no warnings), at the offsets of shared/design/gamecontroller.md ("The league since 2026").
    teams: two dicts (number, score, message_budget, players: (penalty, secs[, cautions[, warnings]]))."""
    robot = 4 if version == 19 else 3
    team_size = 10 + 20 * robot
    out = bytearray(18 + 2 * team_size)
    out[0:4] = header
    out[4], out[5], out[6], out[7] = version, packet_number % 256, players_per_team, competition_type
    out[8], out[9], out[10], out[11], out[12], out[13] = (
        stopped,
        game_phase,
        state,
        set_play,
        int(first_half),
        kicking_team,
    )
    struct.pack_into("<hh", out, 14, secs_remaining, secondary_time)
    for base, team in zip((18, 18 + team_size), teams, strict=False):
        out[base], out[base + 1], out[base + 2], out[base + 3] = team["number"], 0, 1, team.get("goalkeeper", 1)
        out[base + 4], out[base + 5] = team.get("score", 0), 0
        struct.pack_into("<HH", out, base + 6, 0, team.get("message_budget", 12000))
        for i, player in enumerate(team.get("players", [])):
            penalty, secs, cautions, warnings = (*player, 0, 0)[:4]
            at = base + 10 + robot * i
            out[at], out[at + 1] = penalty, secs
            if version == 19:
                out[at + 2], out[at + 3] = warnings, cautions
            else:
                out[at + 2] = cautions
    return bytes(out)


def return_2(team: int, player: int, message: int = 2) -> bytes:
    """2015 return data: header, version 2, team, player, message (2: alive)."""
    return b"RGrt" + bytes([2, team, player, message])


def status_4(
    address: str,
    team: int,
    player: int,
    x: float,
    y: float,
    theta: float,
    *,
    fallen: int = 0,
    ball_age: float = -1.0,
    ball=(0.0, 0.0),
) -> bytes:
    """A GC 3 status message as forwarded to monitors: the sender's IPv4, then RGrt version 4 (32 bytes)."""
    body = bytearray(32)
    body[0:4] = b"RGrt"
    body[4], body[5], body[6], body[7] = 4, player, team, fallen
    struct.pack_into("<3f", body, 8, x, y, theta)
    struct.pack_into("<f", body, 20, ball_age)
    struct.pack_into("<2f", body, 24, *ball)
    return bytes(int(p) for p in address.split(".")) + bytes(body)


def coach_3(team: int, sequence: int, text: bytes) -> bytes:
    return b"SPLC" + bytes([3, team, sequence]) + text[:81].ljust(81, b"\x00")
