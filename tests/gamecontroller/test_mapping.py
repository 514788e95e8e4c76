"""Control data into acts, read from the spec's table: each change once, whatever repeats, restarts or reorders."""

import json

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.gamecontroller import wire
from webapp.gamecontroller import packets as pk
from webapp.gamecontroller.mapping import View, compile_mapping, mapping_for, match_time, translate
from webapp.gamecontroller.streams import PacketOrder
from webapp.society.spec import load_society

SIDES = {35: "home", 23: "away"}
MAPPING = mapping_for("thesis")


def packet_9(**kw) -> pk.ControlData:
    teams = kw.pop("teams", ({"number": 35}, {"number": 23}))
    return pk.parse_control(wire.control_9(teams=teams, **kw))


def acts(changes) -> list[tuple[str, dict]]:
    return [a for c in changes for a in c.acts]


def run(packets, view=None):
    view = view or View()
    out = []
    for p in packets:
        view, changes = translate(MAPPING, view, p, SIDES)
        out.append(changes)
    return view, out


def test_every_rule_set_has_a_checked_mapping():
    for name in ("thesis", "spl-2014"):
        mapping = compile_mapping(load_society(name))
        assert mapping.actor == "GC-op" and {"state", "penalty_started", "goal"} <= mapping.changes.keys()
        assert mapping.penalty(9, 2).violation == "Pushing" and mapping.penalty(9, 14).substitute
        assert mapping.penalty(18, 8).name == "local game stuck"


def test_a_broken_mapping_is_refused_with_its_reasons():
    society = load_society("thesis")
    raw = society.gamecontroller.model_dump()
    raw["changes"][0]["acts"][0]["act"] = "shout"
    raw["penalties"][9][2]["violation"] = "Kicking"
    broken = type(society.gamecontroller).model_validate(raw)
    import dataclasses

    try:
        compile_mapping(dataclasses.replace(society, gamecontroller=broken))
    except ValueError as exc:
        text = str(exc)
    else:
        raise AssertionError("the broken mapping compiled")
    assert "unknown act 'shout'" in text and "'Kicking' is not a violation" in text


def test_the_2015_sequence_becomes_the_thesis_acts():
    def teams(score=0, b3=(0, 0), seq=0, msg=b""):
        return (
            {
                "number": 35,
                "score": score,
                "coach_sequence": seq,
                "coach_message": msg,
                "players": [(0, 0), (0, 0), b3],
            },
            {"number": 23},
        )

    view, changes = run(
        [
            packet_9(state=0, teams=teams()),
            packet_9(state=1, kick_off_team=35, teams=teams()),
            packet_9(state=2, kick_off_team=35, teams=teams()),
            packet_9(state=3, kick_off_team=35, secs_remaining=590, teams=teams()),
            packet_9(state=3, kick_off_team=35, secs_remaining=580, teams=teams(b3=(2, 45))),
            packet_9(state=3, kick_off_team=35, secs_remaining=546, teams=teams(b3=(2, 11))),
            packet_9(state=3, kick_off_team=35, secs_remaining=545, teams=teams(b3=(2, 10))),
            packet_9(state=3, kick_off_team=35, secs_remaining=535, teams=teams(b3=(0, 0))),
            packet_9(state=1, kick_off_team=23, secs_remaining=500, teams=teams(score=1)),
            packet_9(state=1, kick_off_team=23, secs_remaining=500, teams=teams(score=1, seq=1, msg=b"push up")),
        ]
    )
    contents = [a[1].get("content") or a[1].get("state") for a in acts(c for cs in changes for c in cs)]
    assert contents == [
        "'initial'",
        "'ready'",
        "gameSituation(KickOff, home)",
        "'set'",
        "'playing'",
        "'penalized'",
        "timed-penalty-started",
        "timed-penalty-10sec-left",
        "timed-penalty-ended",
        "'ready'",
        "gameSituation(KickOff, away)",
        "gameSituation(GoalScored, home)",
        "'push up'",
    ]
    started = acts(changes[4])[1][1]
    assert started == {
        "state": "timed-penalty-started",
        "robot": "b3",
        "violation": "Pushing",
        "penalty": "standardRemovalPenalty",
        "remaining": 45,
    }
    assert acts(changes[4])[0][1] == {"receiver": "b3", "content": "'penalized'"}
    assert changes[5] == [] and view.t == 100.0


def test_match_time_runs_over_halves_and_overtime():
    assert match_time(MAPPING, packet_9(secs_remaining=600), 0) == 0
    assert match_time(MAPPING, packet_9(secs_remaining=10, first_half=False), 1) == 1190
    assert match_time(MAPPING, packet_9(secs_remaining=100, secondary_state=2), 2) == 1400
    # no overtime was played: the shoot-out comes right after the second half (no SPL GameController since 2014
    # plays overtime), not after two halves of overtime that never were
    assert match_time(MAPPING, packet_9(secondary_state=1), 4) == 1200
    view, changes = run([packet_9(state=4, secs_remaining=0), packet_9(state=0, first_half=False, secs_remaining=600)])
    assert [a[1].get("state") or a[1].get("content") for a in acts(changes[1])] == ["half-game", "'initial'"]
    assert view.t == 600 and view.period == 1
    # a restarted GameController showing the first half again moves the match neither back nor to a new half
    view, changes = translate(MAPPING, view, packet_9(state=0, first_half=True, secs_remaining=600), SIDES)
    assert view.t == 600 and view.period == 1 and changes == []


def gc3(secs, state=3, first_half=True, game_phase=0):
    return pk.parse_control(
        wire.control_18(
            version=15,
            state=state,
            first_half=first_half,
            game_phase=game_phase,
            secs_remaining=secs,
            teams=({"number": 35}, {"number": 23}),
        )
    )


def test_an_overflowing_half_goes_on_past_its_length_and_the_next_starts_where_it_ended():
    """GameController 3's half clock overflows below 0 until the operator finishes the half (timer.rs,
    behaviorAtZero overflow; finish_half.rs): the match clock goes on, and the second half begins after it."""
    view, _ = run([gc3(600, state=1), gc3(2), gc3(0), gc3(-1), gc3(-30), gc3(-30, state=4)])
    assert view.t == 630
    view, _ = run([gc3(600, state=0, first_half=False), gc3(600, state=1, first_half=False)], view)
    assert view.t == 630 and view.period == 1
    view, _ = run([gc3(590, first_half=False)], view)
    assert view.t == 640  # not frozen until 1,210: it runs on from where the first half ended


def test_a_timeouts_rewind_or_extra_time_neither_moves_time_back_nor_freezes_it():
    """timeout.rs: a timeout rewinds the half's clock (timeoutRewindTimer); secsRemaining rises."""
    view, changes = run([gc3(600, state=1), gc3(500), gc3(500, state=0, game_phase=3), gc3(530, state=0, game_phase=3)])
    assert view.t == 100
    assert [a[1]["content"] for a in acts(changes[3])] == ["clockRaised(30)"]  # the rewind is shown as such
    view, changes = run([gc3(530, state=1), gc3(529)], view)
    assert view.t == 101 and all(c.rule != "clock_rise" for step in changes for c in step)


def test_the_shoot_out_sits_after_the_second_half_each_shot_at_its_own_time():
    view, _ = run([gc3(600, state=1, first_half=False), gc3(0, first_half=False), gc3(0, state=4, first_half=False)])
    assert view.t == 600 + 600
    shots = [
        gc3(30, state=2, game_phase=1),
        gc3(20, game_phase=1),
        gc3(30, state=2, game_phase=1),
        gc3(5, game_phase=1),
    ]
    view, changes = run(shots, view)
    assert view.period == 4 and view.t == 1200 + 10 + 25
    assert all(c.rule != "clock_rise" for step in changes for c in step)  # each shot's 30 s: no rewind


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.integers(-40, 600), st.booleans()), min_size=1, max_size=40))
def test_match_time_never_goes_back_and_is_the_sum_of_the_clocks_falls(steps):
    """Within a half, whatever secsRemaining does (falls, rises, jumps), the match time after each packet is its
    first reading plus every fall since; no rise takes any back."""
    packets = [gc3(secs, state=3 if playing else 1) for secs, playing in steps]
    view, expected, last, times = View(), None, None, []
    for p in packets:
        view, _ = translate(MAPPING, view, p, SIDES)
        times.append(view.t)
        if expected is None:
            expected = float(min(max(600 - p.secs_remaining, 0), 600 + 3600))
        else:
            expected += max(0, last - p.secs_remaining)
        last = p.secs_remaining
        assert view.t == expected
    assert times == sorted(times)


def test_an_undo_corrects_the_newest_goal_and_a_restart_keeps_the_goals():
    two = ({"number": 35, "score": 2}, {"number": 23})
    one = ({"number": 35, "score": 1}, {"number": 23})
    view, changes = run([packet_9(teams=two)])
    assert [c.rule for c in changes[0]] == ["state", "goal", "goal"] and view.goals["home"] == [None, None]
    view.goals["home"] = [11, 12]  # the seqs the bridge stored
    view, changes = translate(MAPPING, view, packet_9(teams=one), SIDES)
    assert [c.rule for c in changes] == ["goal_undone"] and changes[0].corrects == 12
    assert view.goals["home"] == [11]
    fresh = ({"number": 35, "score": 0}, {"number": 23})
    view, changes = translate(MAPPING, view, packet_9(teams=fresh), SIDES, restarted=True)
    assert changes == [] and view.score_offset["home"] == 1
    view, changes = translate(MAPPING, view, packet_9(teams=({"number": 35, "score": 1}, {"number": 23})), SIDES)
    assert [c.rule for c in changes] == ["goal"]


def test_gamecontroller_3_set_plays_and_kick_off_by_team_number():
    def p(**kw):
        teams = kw.pop("teams", ({"number": 23}, {"number": 35}))  # the away team on the left this half
        return pk.parse_control(wire.control_18(teams=teams, **kw))

    _view, changes = run(
        [
            p(state=1, kicking_team=23),
            p(state=3, kicking_team=23),
            p(state=3, set_play=4, kicking_team=35),
            p(state=3, set_play=0, kicking_team=35),
            p(state=3, teams=({"number": 23}, {"number": 35, "players": [(0, 0), (8, 45)]})),
        ]
    )
    assert [a[1]["content"] for a in acts(changes[0])] == ["'ready'", "gameSituation(KickOff, away)"]
    assert [a[1]["content"] for a in acts(changes[2])] == ["setPlay(kickIn, home)"]
    assert [a[1]["content"] for a in acts(changes[3])] == ["setPlay(none)"]  # finish_set_play.rs: its end
    assert acts(changes[4])[1][1]["violation"] == "Inactive" and acts(changes[4])[1][1]["robot"] == "b2"


def gc3_packet(**kw) -> pk.ControlData:
    teams = kw.pop("teams", ({"number": 35}, {"number": 23}))
    return pk.parse_control(wire.control_18(version=kw.pop("version", 15), teams=teams, **kw))


def test_illegal_communication_is_recorded_as_such_not_as_undone_goals():
    """actions/team_message.rs: a message over the budget (messageBudget 0) or an illegal one sets the team's score
    to 0; goal.rs: later goals do not raise it. An undo of one goal (score down by one, budget left) stays an undo."""
    two = ({"number": 35, "score": 2}, {"number": 23})
    view, changes = run([gc3_packet(state=3, teams=two)])
    view.goals["home"] = [11, 12]
    spent = ({"number": 35, "score": 0, "message_budget": 0}, {"number": 23})
    after, changes = translate(MAPPING, view, gc3_packet(state=3, teams=spent), SIDES)
    assert [c.rule for c in changes] == ["illegal_communication"] and changes[0].team == "home"
    assert acts(changes)[0][1]["content"] == "gameSituation(IllegalCommunication, home)"
    assert after.goals["home"] == []
    _, later = translate(MAPPING, after, gc3_packet(state=3, teams=spent), SIDES)
    assert later == []  # the score stays 0: nothing more to record
    wiped = ({"number": 35, "score": 0}, {"number": 23})  # two goals gone at once with budget left: illegal message
    wiped_changes = translate(MAPPING, view, gc3_packet(state=3, teams=wiped), SIDES)[1]
    assert [c.rule for c in wiped_changes] == ["illegal_communication"]
    one = ({"number": 35, "score": 1}, {"number": 23})
    assert [c.rule for c in translate(MAPPING, view, gc3_packet(state=3, teams=one), SIDES)[1]] == ["goal_undone"]
    nine = ({"number": 35, "score": 0}, {"number": 23})  # version 9 has no budget: two goals gone are undone
    assert [c.rule for c in translate(MAPPING, view, packet_9(teams=nine), SIDES)[1]].count("goal_undone") == 2


def test_a_play_off_is_recorded_once_and_a_round_robin_goes_unsaid():
    """RoboCupGameControlData.h: competitionPhase 1 is a play-off (GameController 3 sends it for a long game, the
    one whose clock stands in ready and set: timer.rs); version 9's gameType 1 is the 2015 play-off."""
    _, changes = run(
        [gc3_packet(state=1), gc3_packet(state=1, competition_phase=1), gc3_packet(state=2, competition_phase=1)]
    )
    assert [c.rule for c in changes[0]] == ["state"]
    assert [a[1]["content"] for a in acts(changes[1])] == ["competitionPhase(playOff)"]
    assert [c.rule for c in changes[2]] == ["state"]
    _, first = run([gc3_packet(competition_phase=1)])
    assert "competition_phase" in [c.rule for c in first[0]]
    _, nine = run([packet_9(game_type=1)])
    assert [a[1]["content"] for c in nine[0] for a in c.acts if c.rule == "competition_phase"] == [
        "competitionPhase(playOff)"
    ]


@pytest.mark.parametrize("version", [15, 16, 17, 18])
def test_each_gamecontroller_3_version_records_its_set_plays_and_kick_offs(version):
    """Versions 15 to 18 share the layout and the set-play codes (RoboCupGameControlData.h of GameController 3):
    a 2023 GameController's kick-in is recorded as a 2025 one's."""

    def p(**kw):
        return pk.parse_control(wire.control_18(version=version, teams=({"number": 23}, {"number": 35}), **kw))

    _view, changes = run([p(state=1, kicking_team=23), p(state=3, set_play=4, kicking_team=35)])
    assert [a[1]["content"] for a in acts(changes[0])] == ["'ready'", "gameSituation(KickOff, away)"]
    assert [a[1]["content"] for a in acts(changes[1])] == ["'playing'", "setPlay(kickIn, home)"]


def test_a_state_or_penalty_is_read_as_its_version_means_it():
    """control_message.rs of GameController 3: standby (5) from version 17; penalty 11 is motion in initial in 16
    and motion in standby from 17; kickingTeam 255 names no team from 18."""

    def p(version, **kw):
        return pk.parse_control(wire.control_18(version=version, **kw))

    teams = ({"number": 23}, {"number": 35})
    _v, standby = run([p(17, state=5, teams=teams)])
    _v, unknown = run([p(15, state=5, teams=teams)])
    assert acts(standby[0])[0][1]["content"] == "'standby'" and acts(unknown[0])[0][1]["content"] == "'state5'"
    mapping = mapping_for("spl-2023")
    assert mapping.penalty(16, 11).name.startswith("illegal motion in initial")
    assert mapping.penalty(17, 11).name.startswith("illegal motion in standby")
    assert mapping.penalty(15, 11).name == "penalty 11"
    # code 1 is ball holding or playing with arms/hands: no violation is claimed for it
    assert all(mapping.penalty(v, 1).violation is None for v in (15, 16, 17, 18))
    _v, none = run([p(18, state=1, kicking_team=255, teams=teams)])
    assert [a[1]["content"] for a in acts(none[0])] == ["'ready'"]


def test_substitutes_are_no_penalties():
    _view, changes = run(
        [
            packet_9(teams=({"number": 35, "players": [(0, 0)] * 5 + [(14, 0)]}, {"number": 23})),
            packet_9(teams=({"number": 35}, {"number": 23})),
        ]
    )
    assert [c.rule for c in changes[0]] == ["state"] and changes[1] == []


# --- properties -----------------------------------------------------------------------------------------

player = st.tuples(st.sampled_from([0, 0, 0, 1, 2, 4, 14, 15]), st.integers(0, 45))
team = st.fixed_dictionaries(
    {
        "score": st.integers(0, 4),
        "coach_sequence": st.integers(0, 3),
        "coach_message": st.sampled_from([b"", b"go left", b"push up"]),
        "players": st.lists(player, min_size=0, max_size=6),
    }
)
packet = st.builds(
    lambda state, half, phase, kick, secs, home, away: packet_9(
        state=state,
        first_half=half,
        secondary_state=phase,
        kick_off_team=kick,
        secs_remaining=secs,
        teams=({"number": 35, **home}, {"number": 23, **away}),
    ),
    st.integers(0, 4),
    st.booleans(),
    st.integers(0, 3),
    st.sampled_from([35, 23, 255]),
    st.integers(0, 600),
    team,
    team,
)


@settings(max_examples=150, deadline=None)
@given(st.lists(packet, min_size=1, max_size=12), st.data())
def test_each_change_is_recorded_once_whatever_repeats_or_restarts(packets, data):
    once_view, once = run(packets)
    # the same packets, each repeated 1-3 times, with Touchline restarting (its view stored and read back) anywhere
    view, again = View(), []
    for p in packets:
        for _ in range(data.draw(st.integers(1, 3))):
            if data.draw(st.booleans()):
                view = View.from_json(json.loads(json.dumps(view.as_json())))
            view, changes = translate(MAPPING, view, p, SIDES)
            again.append(changes)
    assert acts(c for cs in again for c in cs) == acts(c for cs in once for c in cs)
    assert view.as_json() == once_view.as_json()


@settings(max_examples=150, deadline=None)
@given(st.lists(packet, min_size=1, max_size=12))
def test_what_is_recorded_adds_up_to_what_the_gamecontroller_shows(packets):
    _view, changes = run(packets)
    flat = [c for cs in changes for c in cs]
    last = packets[-1]
    for side, number in (("home", 35), ("away", 23)):
        goals = sum(1 for c in flat if c.rule == "goal" and c.team == side)
        undone = sum(1 for c in flat if c.rule == "goal_undone" and c.team == side)
        assert goals - undone == last.team(number).score
        for i, robot in enumerate(last.team(number).players):
            key = ("b" if side == "home" else "o") + str(i + 1)
            started = sum(1 for c in flat if c.rule == "penalty_started" and c.robot == key)
            ended = sum(1 for c in flat if c.rule == "penalty_ended" and c.robot == key)
            assert started - ended == (1 if robot.penalty not in (0, 14) else 0)
    # time never goes back: the view's t after each prefix is non-decreasing
    stamps, v = [], View()
    for p in packets:
        v, _ = translate(MAPPING, v, p, SIDES)
        stamps.append(v.t)
    assert stamps == sorted(stamps)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.integers(0, 255), min_size=1, max_size=40), st.data())
def test_packet_order_takes_each_number_once_and_drops_stragglers(numbers, data):
    # a GameController counting up from any start, its packets repeated and some swapped with their neighbour
    start = numbers[0]
    sent = [(start + i) % 256 for i in range(len(numbers))]
    wire_order = []
    for n in sent:
        wire_order += [n] * data.draw(st.integers(1, 2))
    for i in range(len(wire_order) - 1):
        if data.draw(st.integers(0, 9)) == 0:
            wire_order[i], wire_order[i + 1] = wire_order[i + 1], wire_order[i]
    order = PacketOrder()
    taken = [n for n in wire_order if order.accept("RGme", n) in ("new", "restart")]
    assert len(taken) == len(set(taken))
    assert set(taken) <= set(sent) and taken[0] in sent[:2]
    assert len(taken) >= len(sent) // 2


def test_a_restarted_gamecontroller_counts_from_zero_again():
    order = PacketOrder()
    verdicts = [order.accept("RGme", n) for n in (100, 101, 101, 99, 102, 0, 1, 2, 3)]
    assert verdicts == ["new", "new", "duplicate", "stale", "new", "stale", "stale", "restart", "new"]
