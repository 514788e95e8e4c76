"""The HSL GameController's game, as the monitor plays it from recorded acts.

Each test cites the file of RoboCup-HumanoidSoccerLeague/GameController (game_controller_core/src/) whose rule it
follows; the numbers come from the division's `params.yaml` of April 2026 (webapp/society/competitions/hsl-2026-04/).
"""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.monitor.test_gc3_game import AGENTS, CONTRACTS, TEAMS, goal, penalize, society_says, state
from webapp.monitor.fold import EventView, fold
from webapp.society import rule_set_names
from webapp.society.spec import load_society

HSL = [n for n in rule_set_names() if n.startswith("hsl-")]
RULES = "hsl-2026-middle-advanced"


def robots_say(content: str) -> tuple[str, str, dict]:
    return ("h4", "inform", {"receiver": "Robots", "content": content})


def caution(robot: str) -> tuple[str, str, dict]:
    return ("h4", "inform", {"receiver": robot, "content": "'caution'"})


def play(steps, rule_set: str = RULES):
    events = [EventView(seq, float(t), a, act, args) for seq, (t, (a, act, args)) in enumerate(steps, 1)]
    return fold(load_society(rule_set), CONTRACTS, AGENTS, events, teams=TEAMS)


def test_six_divisions_each_with_its_own_rule_set():
    assert HSL == [
        "hsl-2026-large-advanced",
        "hsl-2026-large-foundation",
        "hsl-2026-middle-advanced",
        "hsl-2026-middle-foundation",
        "hsl-2026-small-advanced",
        "hsl-2026-small-foundation",
    ]


@pytest.mark.parametrize("rule_set", HSL)
def test_while_play_is_stopped_no_clock_runs(rule_set):
    """timer.rs: every run condition holds `!game.stopped` (the half's clock, a set play's, the penalties')."""
    monitor = play(
        [
            (0, state("playing")),
            (100, penalize("b2", "pushing")),
            (110, robots_say("play(stopped)")),
            (170, robots_say("play(resumed)")),
        ],
        rule_set,
    )
    at = monitor.state
    assert at(110).clock.played == pytest.approx(110) and at(169).clock.played == pytest.approx(110)
    assert at(169).clock.stopped and not at(169).clock.running and not at(171).clock.stopped
    assert at(180).clock.played == pytest.approx(120)
    assert at(169).robots["b2"].remaining == pytest.approx(20)  # 30 s of pushing, 10 run before the stop
    assert at(180).robots["b2"].remaining == pytest.approx(10)


def test_a_free_kick_stops_play_and_its_time_runs_only_once_play_resumes():
    """start_set_play.rs: a set play without a ready state stops play; its 45 s (params.yaml directFreeKick) run
    while play is not stopped (RunCondition::Always, which stands while stopped)."""
    monitor = play(
        [
            (0, state("playing")),
            (200, robots_say("play(stopped)")),
            (200, robots_say("setPlay(directFreeKick, away)")),
            (230, robots_say("play(resumed)")),
        ]
    )
    stopped, resumed = monitor.state(229).clock, monitor.state(240).clock
    assert stopped.set_play == "directFreeKick" and stopped.set_play_team == "away"
    assert stopped.set_play_remaining == pytest.approx(45) and resumed.set_play_remaining == pytest.approx(35)
    assert monitor.state(276).clock.set_play is None  # 45 s of play after the resumption


def test_a_penalty_kick_has_its_ready_and_set_first_and_its_time_from_playing():
    monitor = play(
        [
            (0, state("playing")),
            (100, robots_say("setPlay(penaltyKick, home)")),
            (100, state("ready")),
            (130, state("set")),
            (140, state("playing")),
        ]
    )
    assert monitor.state(139).clock.set_play_remaining == pytest.approx(60)
    assert monitor.state(150).clock.set_play_remaining == pytest.approx(50)


def test_a_second_caution_sends_the_robot_off_for_the_game():
    """penalize.rs (HSL): the second caution sends the robot off and its cautions start again from 0; a sending-off
    has no timer; the GameController's own record of it is the same penalty, not a second one."""
    monitor = play(
        [
            (0, state("playing")),
            (50, caution("b3")),
            (300, caution("b3")),
            (300, penalize("b3", "sentOff")),
        ]
    )
    one, off = monitor.state(100).robots["b3"], monitor.state(301).robots["b3"]
    assert one.cautions == 1 and one.state != "penalized"
    assert off.cautions == 0 and off.state == "penalized" and off.penalty == "sentOff"
    assert monitor.state(2000).robots["b3"].penalty == "sentOff"  # for the game: no timer ends it
    assert len([p for p in monitor.state(301).penalties if p.robot == "b3"]) == 1


def test_a_caution_of_a_penalized_robot_sends_it_off_in_place_of_its_penalty():
    monitor = play([(0, state("playing")), (10, caution("b2")), (20, penalize("b2", "pushing")), (25, caution("b2"))])
    b2 = monitor.state(26).robots["b2"]
    assert b2.penalty == "sentOff" and b2.remaining is None  # no timer: it lasts for the game


def test_a_goal_ends_the_set_play_and_the_mercy_rule_is_10():
    """goal.rs: the mercy rule at params.yaml's mercyRuleScoreDifference (10) finishes the game."""
    steps = [(0, state("playing")), (5, robots_say("setPlay(cornerKick, home)"))]
    steps += [(10 + i, goal("home")) for i in range(10)]
    monitor = play(steps)
    assert monitor.state(10).clock.set_play is None
    assert monitor.state(18.5).clock.phase == "playing" and monitor.state(19).clock.phase == "finished"


def test_the_division_s_own_numbers_apply():
    """params.yaml of the Small division, Advanced: seven players; its set plays and penalties as the Middle's."""
    society = load_society("hsl-2026-small-advanced")
    assert society.parameters["playersPerTeam"].value == 7
    assert society.roles["attacker"].cardinality.together == 6
    assert load_society("hsl-2026-large-foundation").parameters["playersPerTeam"].value == 3


@settings(max_examples=40, deadline=None)
@given(
    st.lists(
        st.tuples(
            st.floats(0, 600, allow_nan=False),
            st.sampled_from(
                [
                    state("playing"),
                    state("set"),
                    robots_say("play(stopped)"),
                    robots_say("play(resumed)"),
                    robots_say("setPlay(throwIn, home)"),
                    penalize("b2", "pushing"),
                    caution("b3"),
                    society_says("gamePhase(timeout)"),
                ]
            ),
        ),
        max_size=12,
    ),
    st.floats(0, 700, allow_nan=False),
)
def test_the_state_at_t_depends_only_on_what_happened_up_to_t(steps, t):
    """Stops, set plays, penalties and cautions after t change nothing of the state at t."""
    steps = sorted(steps, key=lambda s: s[0])
    before = [s for s in steps if s[0] <= t]
    whole, prefix = play(steps).state(t), play(before).state(t)
    assert whole.clock == prefix.clock and whole.robots == prefix.robots and whole.score == prefix.score


def test_a_penalty_whose_clock_starts_once_the_robot_is_off_counts_from_then():
    """penalize.rs (RoboCup 2026) gives no timer; unpenalize.rs starts it later: the second clock start of the same
    penalty (the bridge's penalty_clock) counts the GameController's seconds from then."""

    def clock(remaining):
        return (
            "h4",
            "adjust-clock",
            {"state": "timed-penalty-started", "robot": "b2", "penalty": "pushing", "remaining": remaining},
        )

    monitor = play([(0, state("playing")), (10, clock(0)), (20, clock(30))])
    waiting, running = monitor.state(19).robots["b2"], monitor.state(25).robots["b2"]
    assert waiting.state == "penalized" and waiting.remaining == pytest.approx(0)
    assert running.penalty == "pushing" and running.remaining == pytest.approx(25)
    assert monitor.state(51).robots["b2"].remaining == pytest.approx(0)  # clipped at 0, still penalized
    assert monitor.state(51).robots["b2"].state == "penalized"
