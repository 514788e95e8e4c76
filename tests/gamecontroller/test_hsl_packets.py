"""The HSL GameController's control data (versions 19 and 20), read as it means, and its changes as acts.

The layouts and codes follow RoboCup-HumanoidSoccerLeague/GameController's own headers:
`game_controller_msgs/headers/RoboCupGameControlData.h` (version 19 of April 2026, 30a47f8: RobotInfo penalty,
secsTillUnpenalised, warnings, cautions; version 20 of RoboCup 2026: penalty, secsTillUnpenalised, cautions, codes
moved by motion in stop and cautioned) and `game_controller_msgs/src/control_message.rs` (a kick-off sent as set
play 0, a timeout as initial with the game phase timeout, the kicking team 255 when none, `stopped`).
"""

from __future__ import annotations

import pytest

from tests.gamecontroller import wire
from webapp.gamecontroller import packets as pk
from webapp.gamecontroller.mapping import View, mapping_for, translate
from webapp.gamecontroller.matches import rule_set_for
from webapp.gamecontroller.versions import dialect

RULES = "hsl-2026-middle-advanced"
SIDES = {5: "home", 13: "away"}


def packet(version: int = 20, **kw) -> pk.ControlData:
    teams = kw.pop("teams", ({"number": 5}, {"number": 13}))
    return pk.parse_control(wire.control_hsl(version=version, teams=teams, **kw))


def run(packets: list[pk.ControlData]) -> tuple[View, list[list]]:
    view, out = View(), []
    for p in packets:
        view, changes = translate(mapping_for(RULES), view, p, SIDES)
        out.append(changes)
    return view, out


def contents(changes) -> list[str]:
    return [args.get("content") for c in changes for _, args in c.acts if "content" in args]


@pytest.mark.parametrize(("version", "size"), [(19, 198), (20, 158)])
def test_each_version_has_its_layout(version, size):
    """RobotInfo of 4 bytes (19) or 3 (20): TeamInfo 90 or 70 bytes; 18 bytes of header."""
    assert pk.SIZES_HSL[version] == size
    players = [(0, 0), (9 if version == 19 else 10, 27, 1), (0, 0, 0, 2)]
    raw = wire.control_hsl(
        version=version,
        header=b"RGTD",
        packet_number=300,
        players_per_team=5,
        competition_type=2,
        stopped=1,
        game_phase=2,
        state=3,
        set_play=4,
        first_half=False,
        kicking_team=13,
        secs_remaining=-17,
        secondary_time=-3,
        teams=({"number": 5, "score": 2, "message_budget": 11234, "players": players}, {"number": 13}),
    )
    assert len(raw) == size
    p = pk.parse_control(raw)
    assert (p.header, p.version, p.packet_number, p.players_per_team, p.competition_type) == ("RGTD", version, 44, 5, 2)
    assert (p.stopped, p.game_phase, p.state, p.set_play, p.first_half, p.kicking_team) == (True, 2, 3, 4, False, 13)
    assert (p.secs_remaining, p.secondary_time) == (-17, -3)  # int16: below 0 is read as it is
    home = p.team(5)
    assert (home.score, home.message_budget, len(home.players)) == (2, 11234, 20)
    assert home.players[1].secs_till_unpenalised == 27 and home.players[1].cautions == 1
    assert home.players[2].warnings == (2 if version == 19 else 0)  # only 19 has warnings
    assert dialect(version).penalty(home.players[1].penalty) == "pushing"  # 9 in 19, 10 in 20
    assert dialect(version).set_plays[4] == "throw-in" and dialect(version).competition_types[2] == "large"


@pytest.mark.parametrize("version", [19, 20])
def test_a_wrong_size_or_an_unknown_version_is_refused_in_words(version):
    raw = wire.control_hsl(version=version, teams=({"number": 5}, {"number": 13}))
    for bad in (raw[:-1], raw + b"\x00"):
        with pytest.raises(pk.Malformed) as exc:
            pk.parse_control(bad)
        assert exc.value.kind in ("truncated", "oversized") and f"version {version}" in str(exc.value)
    with pytest.raises(pk.Malformed) as exc:
        pk.parse_control(raw[:4] + bytes([21]) + raw[5:])
    assert exc.value.kind == "version" and "19, 20" in str(exc.value)


def test_every_value_the_format_allows_is_read():
    """A reader takes every value the format allows: a penalty code no version names, a stopped byte above 1, a
    division the header does not list, 255 as the kicking team."""
    p = packet(
        stopped=7,
        competition_type=9,
        kicking_team=255,
        teams=({"number": 5, "players": [(200, 255, 255)]}, {"number": 13}),
    )
    assert p.stopped is True and p.competition_type == 9 and p.kicking_team == 255
    assert dialect(20).penalty(200) == "penalty 200" and p.team(5).players[0].cautions == 255
    _, changes = run([p])
    assert "gameSituation(KickOff" not in " ".join(contents(changes[0]))  # 255: no team kicks off
    assert rule_set_for(20, 5, "", 9) == RULES  # an unknown division: the rule set of the middle division


def test_play_stopped_and_resumed_and_a_free_kick_are_recorded():
    """start_set_play.rs: a free kick (no ready state) stops play and names the kicking team; stop_play.rs resumes
    it; finish_set_play.rs ends the set play (set play 0 again)."""
    _, changes = run(
        [
            packet(state=1, kicking_team=5),
            packet(state=3, kicking_team=5),
            packet(state=3, stopped=1, set_play=1, kicking_team=13),
            packet(state=3, stopped=0, set_play=1, kicking_team=13),
            packet(state=3, stopped=0, set_play=0, kicking_team=13),
            packet(state=3, stopped=1),
        ]
    )
    assert contents(changes[0]) == ["'ready'", "gameSituation(KickOff, home)"]
    assert contents(changes[1]) == ["'playing'"]
    assert contents(changes[2]) == ["play(stopped)", "setPlay(directFreeKick, away)"]
    assert contents(changes[3]) == ["play(resumed)"]
    assert contents(changes[4]) == ["setPlay(none)"]
    assert contents(changes[5]) == ["play(stopped)"]


@pytest.mark.parametrize(
    ("code", "name"), [(2, "indirectFreeKick"), (3, "penaltyKick"), (4, "throwIn"), (5, "goalKick"), (6, "cornerKick")]
)
def test_each_set_play_code_is_its_set_play(code, name):
    _, changes = run([packet(state=3), packet(state=3, stopped=1, set_play=code, kicking_team=5)])
    assert f"setPlay({name}, home)" in contents(changes[1])


def test_extra_time_is_a_game_phase_and_a_period_of_its_own():
    """Game phase 2 is the extra time (GAME_PHASE_EXTRA_TIME); its halves follow the two halves of the match."""
    view, changes = run(
        [
            packet(state=4, first_half=False, secs_remaining=0),
            packet(state=1, game_phase=2, first_half=True, secs_remaining=300),
            packet(state=3, game_phase=2, first_half=True, secs_remaining=290),
        ]
    )
    assert "gamePhase(extraTime)" in contents(changes[1])
    assert view.period == 2 and view.t == pytest.approx(1200 + 10)


@pytest.mark.parametrize("version", [19, 20])
def test_cautions_are_recorded_and_a_second_one_is_a_sending_off(version):
    """penalize.rs: a caution counts on the robot; at the second the GameController sends it off and its cautions
    go back to 0. Version 20 removes a cautioned robot for a time (code 11); both read the rise of
    RobotInfo.cautions."""
    sent_off = 10 if version == 19 else 12
    first = (11, 30, 1) if version == 20 else (0, 0, 1)

    def p(robot, **kw):
        return packet(version, state=3, teams=({"number": 5, "players": [(0, 0), robot]}, {"number": 13}), **kw)

    _, changes = run([p((0, 0, 0)), p(first), p((0, 0, 1)), p((sent_off, 0, 0))])
    assert [c.rule for c in changes[1]][:1] == ["caution"] and changes[1][0].robot == "b2"
    assert contents(changes[1])[0] == "'caution'"
    if version == 20:  # the caution's own removal, then its end
        assert [c.rule for c in changes[1]][1:] == ["penalty_started"]
        assert changes[1][1].acts[1][1]["penalty"] == "cautioned"
        assert [c.rule for c in changes[2]] == ["penalty_ended"]
    assert [c.rule for c in changes[3]] == ["caution", "penalty_started"]  # the second caution: sent off
    assert changes[3][1].acts[1][1]["penalty"] == "sentOff"


def test_warnings_of_version_19_are_recorded():
    def p(warnings):
        return packet(19, state=3, teams=({"number": 5, "players": [(0, 0, 0, warnings)]}, {"number": 13}))

    _, changes = run([p(0), p(1), p(1), p(2)])
    assert (
        [c.rule for c in changes[1]] == ["warning"] and changes[2] == [] and [c.rule for c in changes[3]] == ["warning"]
    )


@pytest.mark.parametrize(
    ("version", "code", "penalty", "violation"),
    [
        (19, 3, "localGameStuck", None),
        (19, 4, "incapableRobot", "Inactive"),
        (19, 8, "playingWithArmsHands", "ArmPlay"),
        (20, 3, "motionInStop", None),
        (20, 4, "localGameStuck", None),
        (20, 9, "playingWithArmsHands", "ArmPlay"),
        (20, 10, "pushing", "Pushing"),
    ],
)
def test_a_penalty_code_is_read_as_its_version_means_it(version, code, penalty, violation):
    _, changes = run([packet(version, state=3, teams=({"number": 5, "players": [(code, 30)]}, {"number": 13}))])
    (started,) = [c for c in changes[0] if c.rule == "penalty_started"]
    args = started.acts[1][1]
    assert args["penalty"] == penalty and args.get("violation") == violation and args["remaining"] == 30


def test_a_substitute_is_no_penalty():
    _, changes = run([packet(20, state=3, teams=({"number": 5, "players": [(13, 0)]}, {"number": 13}))])
    assert [c.rule for c in changes[0]] == ["state"]


def test_a_penalty_s_timer_started_once_the_robot_is_off_is_recorded_as_its_clock_start():
    """penalize.rs of RoboCup 2026 gives a penalty no timer; unpenalize.rs starts it (the operator's first click
    on the robot): secsTillUnpenalised rises from 0 with the same penalty, and that is the clock's start."""

    def p(robot):
        return packet(20, state=3, teams=({"number": 5, "players": [robot]}, {"number": 13}))

    _, changes = run([p((10, 0)), p((10, 0)), p((10, 30)), p((10, 29))])
    assert [c.rule for c in changes[0]] == ["state", "penalty_started"] and changes[1] == []
    (clock,) = changes[2]
    assert clock.rule == "penalty_clock"
    assert clock.acts == (
        (
            "adjust-clock",
            {
                "state": "timed-penalty-started",
                "robot": "b1",
                "violation": "Pushing",
                "penalty": "pushing",
                "remaining": 30,
            },
        ),
    )
    assert changes[3] == []
