"""The GameController's byte layouts: sizes from the field tables, what the 2015 GameController put on the wire,
and every malformed kind."""

import math
import struct

import pytest

from tests.gamecontroller import wire
from webapp.gamecontroller import packets as pk
from webapp.gamecontroller import versions

TEAMS = ({"number": 35, "players": [(0, 0), (0, 0), (2, 37), (0, 0), (0, 0), (14, 0)]}, {"number": 23})


def test_sizes_match_the_field_tables():
    assert pk.SIZE_9 == 244 and pk.TEAM_9_SIZE == 112
    assert pk.SIZE_18 == 118 and pk.TEAM_18_SIZE == 50
    assert pk.STATUS_4.size == 32 and pk.RETURN_2.size == 8
    assert len(wire.control_9(teams=TEAMS)) == 244 and len(wire.control_18(teams=TEAMS)) == 118


def test_what_the_2015_gamecontroller_sent_after_pushing_on_blue_3():
    raw = wire.control_9(packet_number=77, state=3, first_half=True, kick_off_team=35, secs_remaining=590, teams=TEAMS)
    packet = pk.parse_control(raw)
    assert (packet.header, packet.version, packet.packet_number) == ("RGme", 9, 77)
    assert (packet.state, packet.first_half, packet.kicking_team, packet.secs_remaining) == (3, True, 35, 590)
    blue = packet.team(35)
    assert blue.players[2] == pk.RobotInfo(2, 37) and blue.players[5] == pk.RobotInfo(14, 0)
    assert len(blue.players) == 11 and packet.team(23).players[2] == pk.RobotInfo(0, 0)


def test_coach_fields_of_version_9():
    teams = ({"number": 5, "coach_sequence": 4, "coach_message": b"push up\x00junk", "score": 2}, {"number": 13})
    blue = pk.parse_control(wire.control_9(teams=teams)).team(5)
    assert (blue.coach_sequence, blue.coach_message, blue.score) == (4, "push up", 2)


def test_gamecontroller_3_and_its_true_data():
    teams = (
        {"number": 13, "score": 1, "goalkeeper": 1, "message_budget": 1143, "players": [(0, 0), (5, 45)]},
        {"number": 5, "players": [(0, 0)] * 6 + [(14, 0)]},
    )
    for header in (b"RGme", b"RGTD"):
        packet = pk.parse_control(
            wire.control_18(
                header=header,
                packet_number=250,
                state=3,
                set_play=4,
                kicking_team=5,
                secs_remaining=-12,
                game_phase=2,
                teams=teams,
            )
        )
        assert (packet.header, packet.version, packet.packet_number) == (header.decode(), 18, 250)
        assert (packet.state, packet.set_play, packet.kicking_team, packet.secs_remaining, packet.game_phase) == (
            3,
            4,
            5,
            -12,
            2,
        )
        assert packet.teams[0].number == 13 and packet.team(13).message_budget == 1143
        assert packet.team(13).players[1] == pk.RobotInfo(5, 45) and packet.team(5).players[6] == pk.RobotInfo(14, 0)
        assert len(packet.team(5).players) == 20


def test_status_messages_forwarded_to_monitors():
    raw = wire.status_4("10.0.13.27", 13, 3, -1200.5, 830.25, 1.5, fallen=1, ball_age=0.25, ball=(400.0, -50.0))
    message = pk.parse_status(raw)
    assert (message.address, message.team, message.player, message.fallen) == ("10.0.13.27", 13, 3, True)
    assert math.isclose(message.x, -1200.5) and math.isclose(message.theta, 1.5, rel_tol=1e-6)
    assert (message.ball_age, message.ball_x, message.ball_y) == (0.25, 400.0, -50.0)
    assert pk.parse_status(wire.status_4("10.0.0.1", 13, 3, 0, 0, 0, fallen=255)).fallen is None


def test_return_data_of_2015():
    assert pk.parse_return(wire.return_2(35, 4)) == pk.ReturnData(35, 4, "alive")
    assert pk.parse_return(wire.return_2(35, 4, 0)).message == "penalise"


@pytest.mark.parametrize(
    ("raw", "kind"),
    [
        (b"", "truncated"),
        (b"RGme\x09", "truncated"),
        (b"XXXX" + bytes(240), "header"),
        (wire.control_9(teams=TEAMS)[:-1], "truncated"),
        (wire.control_9(teams=TEAMS) + b"\x00", "oversized"),
        (b"RGme" + struct.pack("<H", 7) + bytes(238), "version"),
        (b"RGme" + bytes([12]) + bytes(113), "version"),
        (wire.control_18(teams=TEAMS)[:100], "truncated"),
        (bytes(1000), "oversized"),
    ],
)
def test_malformed_control_data(raw, kind):
    with pytest.raises(pk.Malformed) as info:
        pk.parse_control(raw)
    assert info.value.kind == kind


@pytest.mark.parametrize(
    ("raw", "kind"),
    [
        (b"\x0a\x00\x00\x01RGr", "truncated"),
        (b"\x0a\x00\x00\x01" + b"RGme" + bytes(28), "header"),
        (b"\x0a\x00\x00\x01RGrt" + bytes([3]) + bytes(27), "version"),
        (wire.status_4("10.0.0.1", 1, 1, 0, 0, 0)[:-2], "truncated"),
        (wire.status_4("10.0.0.1", 1, 1, float("nan"), 0, 0), "value"),
        (wire.status_4("10.0.0.1", 1, 1, 0, 0, 0) + bytes(600), "oversized"),
    ],
)
def test_malformed_status_data(raw, kind):
    with pytest.raises(pk.Malformed) as info:
        pk.parse_status(raw)
    assert info.value.kind == kind


@pytest.mark.parametrize("version", [15, 16, 17, 18])
def test_every_version_gamecontroller_3_has_sent_is_read(version):
    """GC 3 sent 15 at RoboCup 2023, 16 and 17 in 2024, 18 from July 2024: one layout (RoboCupGameControlData.h,
    game_controller_msgs/src/control_message.rs of RoboCup-SPL/GameController3)."""
    raw = wire.control_18(
        version=version, state=2, set_play=3, kicking_team=5, competition_phase=1, teams=({"number": 5}, {"number": 13})
    )
    packet = pk.parse_control(raw)
    assert (packet.version, packet.state, packet.set_play, packet.kicking_team) == (version, 2, 3, 5)
    assert packet.competition_phase == 1  # a play-off


def test_each_version_means_its_own_values():
    """control_message.rs: standby (state 5) from 17; code 11 is motion in initial in 16, in standby from 17;
    kickingTeam 255 (KICKING_TEAM_NONE) names no team from 18 only."""
    assert versions.dialect(15).state(5) == "state 5" and versions.dialect(17).state(5) == "standby"
    assert versions.dialect(15).penalty(11) == "penalty 11"
    assert versions.dialect(16).penalty(11) == "illegal motion in initial"
    assert versions.dialect(18).penalty(11) == "illegal motion in standby"
    assert versions.dialect(18).kicking_none and not versions.dialect(17).kicking_none
    assert versions.dialect(15).competition_types[1] != versions.dialect(18).competition_types[1]


def test_a_visual_referee_message_is_told_from_a_status_message():
    vrc = b"\x0a\x00\x00\x01RGrt" + bytes([255]) + bytes(27)
    assert pk.is_vrc(vrc, 4) and not pk.is_vrc(wire.status_4("10.0.0.1", 1, 1, 0, 0, 0), 4)


@pytest.mark.parametrize(("fallen", "read"), [(0, False), (1, True), (2, None), (255, None)])
def test_a_fallen_flag_above_1_tells_nothing(fallen, read):
    """RoboCupGameControlData.h: 1 fallen, 0 can play; the constructor's 255 is unset, and so is any other value."""
    assert pk.parse_status(wire.status_4("10.0.0.1", 1, 1, 0, 0, 0, fallen=fallen)).fallen is read
