"""GameController 3's game, as the monitor plays it from recorded acts (a hand-recorded match, an imported log).

Each test cites the file of RoboCup-SPL/GameController3 (game_controller_core/src/) whose rule it follows; the
numbers come from the rule set's `params.yaml` (webapp/society/competitions/). The thesis's rule sets follow the
2014/2015 GameController instead (shared/design/gamecontroller.md), and each test says where they differ.
"""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from webapp.monitor.fold import EventView, fold
from webapp.society.spec import load_society

CONTRACTS = {
    "b1": "goalkeeper",
    "b2": "defender",
    "b3": "attacker",
    "o1": "goalkeeper",
    "o2": "defender",
    "h1": "h-ref",
    "h2": "a-ref",
    "h4": "GC-op",
}
AGENTS = {k: ("human" if k.startswith("h") else "robot") for k in CONTRACTS}
TEAMS = {k: ("home" if k.startswith("b") else "away") for k in CONTRACTS if k[0] in "bo"}
GC3 = ["spl-2023", "spl-2025"]


def state(text: str) -> tuple[str, str, dict]:
    return ("h4", "inform", {"receiver": "Robots", "content": f"'{text}'"})


def society_says(content: str) -> tuple[str, str, dict]:
    return ("h4", "inform", {"receiver": "society", "content": content})


def penalize(robot: str, penalty: str) -> tuple[str, str, dict]:
    return ("h4", "adjust-clock", {"state": "timed-penalty-started", "robot": robot, "penalty": penalty})


def goal(team: str) -> tuple[str, str, dict]:
    return society_says(f"gameSituation(GoalScored, {team})")


def play(rule_set: str, steps: list[tuple[float, tuple[str, str, dict]]]):
    events = [EventView(seq, float(t), a, act, args) for seq, (t, (a, act, args)) in enumerate(steps, 1)]
    return fold(load_society(rule_set), CONTRACTS, AGENTS, events, teams=TEAMS)


@pytest.mark.parametrize("rule_set", GC3)
def test_the_switch_of_halves_unpenalizes_every_robot(rule_set):
    """actions/switch_half.rs: every player that is not a substitute gets NoPenalty and a stopped timer."""
    monitor = play(
        rule_set,
        [
            (0, state("playing")),
            (590, penalize("b2", "playerPushing")),
            (595, penalize("o2", "inactivePlayer")),
            (600, state("finished")),
            (600, ("h4", "adjust-clock", {"state": "half-game"})),
        ],
    )
    before, after = monitor.state(599.5).robots, monitor.state(600).robots
    assert before["b2"].state == before["o2"].state == "penalized"
    assert after["b2"].state != "penalized" and after["o2"].state != "penalized"
    assert monitor.state(600).clock.half == 2


def test_the_thesis_keeps_a_penalty_across_the_switch_of_halves():
    """The thesis's GC-op ends a penalty with adjust-clock(timed-penalty-ended); the half does not."""
    monitor = play(
        "thesis",
        [
            (0, state("playing")),
            (590, ("h2", "apply-penalty", {"robot": "b2", "penalty": "standardRemovalPenalty"})),
            (600, ("h4", "adjust-clock", {"state": "half-game"})),
        ],
    )
    assert monitor.state(601).robots["b2"].state == "penalized"


@pytest.mark.parametrize("rule_set", GC3)
def test_a_timeout_cancels_every_penalty_timer_and_the_robot_stays_penalized(rule_set):
    """actions/timeout.rs: "Cancel all penalty timers" (Timer::Stopped: 0 remaining), the state becomes Timeout
    (sent as initial with gamePhase timeout) and the set play ends; the robot is penalized until unpenalized."""
    monitor = play(
        rule_set,
        [
            (0, state("playing")),
            (10, penalize("b2", "playerPushing")),
            (20, ("h4", "inform", {"receiver": "Robots", "content": "setPlay(kickIn, away)"})),
            (25, state("initial")),
            (25, society_says("gamePhase(timeout)")),
            (40, society_says("gamePhase(normal)")),
            (40, state("ready")),
            (50, state("playing")),
        ],
    )
    assert monitor.state(24).robots["b2"].remaining == 31  # 45 s, 14 s run in playing
    assert monitor.state(24).clock.set_play == "kickIn"
    during = monitor.state(30)
    assert during.robots["b2"].state == "penalized" and during.robots["b2"].remaining == 0
    assert during.clock.set_play is None and during.clock.game_phase == "timeout"
    later = monitor.state(200).robots["b2"]
    assert later.state == "penalized" and later.remaining == 0  # not counting again in ready or playing


def test_the_thesis_penalty_clock_is_not_stopped_by_a_game_phase():
    monitor = play(
        "thesis",
        [
            (0, state("playing")),
            (10, ("h2", "apply-penalty", {"robot": "b2", "penalty": "standardRemovalPenalty"})),
            (25, society_says("gamePhase(timeout)")),
        ],
    )
    assert monitor.state(30).robots["b2"].remaining == 25


@pytest.mark.parametrize("rule_set", GC3)
def test_the_mercy_rule_stops_every_penalty_timer(rule_set):
    """actions/goal.rs: at the mercy rule's difference every player's penalty_timer is Timer::Stopped."""
    steps = [(0, state("playing")), (5, penalize("o2", "inactivePlayer"))]
    steps += [(10 + i, goal("home")) for i in range(10)]
    monitor = play(rule_set, steps)
    assert monitor.state(18.5).robots["o2"].remaining == 31.5  # 45 s from 5 s; the 10th goal comes at 19 s
    end = monitor.state(30)
    assert end.clock.phase == "finished" and end.robots["o2"].remaining == 0 and end.robots["o2"].state == "penalized"


@pytest.mark.parametrize("rule_set", GC3)
def test_a_shoot_out_has_its_own_goals_shots_and_30_s_a_shot(rule_set):
    """params.yaml: penaltyShots 3, suddenDeathPenaltyShots 3, penaltyShotDuration 30 s; actions/goal.rs: in the
    penalty shoot-out a goal marks the shot (penalty_shot_mask) and finishes it, and is not a match goal; the shot's
    timer runs in playing only (timer.rs: no ready or set run in the shoot-out)."""
    steps = [(0, state("playing")), (100, goal("home")), (1200, state("finished"))]
    steps.append((1200, society_says("gamePhase(penaltyShootout)")))
    t = 1200.0
    shooters = ["home", "away"] * 4  # 3 shots each, then sudden death
    scored = {0: True, 1: False, 2: True, 3: True, 4: False, 5: False, 6: True, 7: False}
    for i, team in enumerate(shooters):
        steps += [(t, society_says(f"gameSituation(KickOff, {team})")), (t, state("set")), (t + 5, state("playing"))]
        if scored[i]:
            steps.append((t + 5 + 12, goal(team)))
        steps.append((t + 5 + (12 if scored[i] else 30), state("finished")))
        t += 60
    monitor = play(rule_set, steps)
    first = monitor.state(1200 + 5 + 10).clock.shootout
    assert first is not None and first.shot_team == "home" and first.shot_remaining == 20
    assert first.shots == {"home": 1} and not first.sudden_death
    standing = monitor.state(1200 + 4).clock.shootout  # in set before the first shot: no shot has begun
    assert standing is not None and standing.shots == {} and standing.shot_remaining is None
    after_three = monitor.state(1200 + 6 * 60 - 1)
    assert after_three.clock.shootout.shots == {"home": 3, "away": 3}
    assert after_three.clock.shootout.goals == {"home": 2, "away": 1} and not after_three.clock.shootout.sudden_death
    end = monitor.state(t + 100)
    assert end.clock.shootout.sudden_death and end.clock.shootout.goals == {"home": 3, "away": 1}
    assert end.score == {"home": 1}  # the match's own goal only


def test_the_thesis_counts_every_goal_as_the_matchs():
    monitor = play(
        "thesis",
        [(0, state("playing")), (5, society_says("gamePhase(penaltyShootout)")), (10, goal("home"))],
    )
    assert monitor.state(20).score == {"home": 1} and monitor.state(20).clock.shootout is None


@pytest.mark.parametrize("rule_set", GC3)
def test_a_penalty_kick_gets_its_30_s_at_playing_and_a_set_play_ends_when_the_gamecontroller_says(rule_set):
    """actions/start_set_play.rs and free_set_play.rs: a penalty kick has a ready (30 s) and a set state; its
    duration (setPlays.penaltyKick.duration, 30 s) starts with playing. actions/finish_set_play.rs: a set play ends
    before its time when the ball moves (setPlay returns to none)."""
    monitor = play(
        rule_set,
        [
            (0, state("playing")),
            (50, ("h4", "inform", {"receiver": "Robots", "content": "setPlay(penaltyKick, home)"})),
            (50, state("ready")),
            (70, state("set")),
            (80, state("playing")),
            (200, ("h4", "inform", {"receiver": "Robots", "content": "setPlay(kickIn, away)"})),
            (207, ("h4", "inform", {"receiver": "Robots", "content": "setPlay(none)"})),
        ],
    )
    in_ready = monitor.state(60).clock
    assert in_ready.set_play == "penaltyKick" and in_ready.set_play_remaining == 30  # stands until playing
    assert monitor.state(90).clock.set_play_remaining == 20
    assert monitor.state(111).clock.set_play is None
    assert monitor.state(205).clock.set_play == "kickIn" and monitor.state(205).clock.set_play_remaining == 25
    assert monitor.state(207).clock.set_play is None


@pytest.mark.parametrize("rule_set", GC3)
def test_illegal_communication_sets_the_score_to_0_and_later_goals_do_not_count(rule_set):
    """actions/team_message.rs: a message over the budget (or an illegal one) sets illegal_communication and the
    score to 0; actions/goal.rs: such a team's goal does not raise its score, nor does it count for the mercy rule."""
    steps = [(0, state("playing")), (10, goal("home")), (20, goal("home")), (25, goal("away"))]
    steps.append((30, society_says("gameSituation(IllegalCommunication, home)")))
    steps += [(40 + i, goal("home")) for i in range(12)]
    monitor = play(rule_set, steps)
    assert monitor.state(29).score == {"home": 2, "away": 1}
    after = monitor.state(100)
    assert after.score == {"away": 1} and after.clock.illegal_communication == ["home"]
    assert after.clock.phase == "playing"  # twelve uncounted goals: no mercy rule


@pytest.mark.parametrize("rule_set", GC3)
def test_a_play_off_clock_stands_in_ready_and_set(rule_set):
    """timer.rs: RunCondition::Playing runs in ready and set only when the game is not long (a play-off), and
    never before the half has begun."""
    steps = [
        (0, state("ready")),
        (45, state("set")),
        (50, state("playing")),
        (150, goal("home")),
        (150, state("ready")),
        (180, state("set")),
        (190, state("playing")),
    ]
    round_robin = play(rule_set, steps)
    playoff = play(rule_set, [(0, society_says("competitionPhase(playOff)")), *steps])
    assert round_robin.state(40).clock.played == 0 and playoff.state(40).clock.played == 0
    assert round_robin.state(190).clock.played == 140  # 100 s of playing, then ready and set ran it
    assert playoff.state(190).clock.played == 100 and playoff.state(190).clock.long
    assert playoff.state(200).clock.played == 110


def test_the_2015_gamecontroller_ran_the_clock_in_ready_and_set_except_in_a_play_off():
    """shared/design/gamecontroller.md: 2014 and 2015, preliminaries kept the clock running in ready and set after
    the first kick-off, play-offs stopped it (RoboCupGameControlData.h version 9: gameType)."""
    steps = [(0, state("playing")), (100, goal("home")), (100, state("ready")), (130, state("playing"))]
    assert play("thesis", steps).state(130).clock.played == 130
    assert play("thesis", [(0, society_says("competitionPhase(playOff)")), *steps]).state(130).clock.played == 100


def test_the_2014_gamecontroller_counted_pushes_in_playing_only():
    """shared/design/gamecontroller.md: the 2014 GameController counted each team's pushing penalties only in
    playing, per half; the thesis's count (Appendix D) counts every decision."""

    def pushes(rule_set: str) -> list[str]:
        steps: list = [(0, state("ready"))]
        steps += [
            (
                1 + i,
                ("h1", "decide-penalty", {"robot": "b2", "violation": "Pushing", "penalty": "standardRemovalPenalty"}),
            )
            for i in range(2)
        ]
        steps.append((10, state("playing")))
        steps += [
            (
                11 + i,
                ("h1", "decide-penalty", {"robot": "b3", "violation": "Pushing", "penalty": "standardRemovalPenalty"}),
            )
            for i in range(2)
        ]
        s = play(rule_set, steps).state(20, limit=1000)
        rows = [*s.obligations.active, *s.obligations.violated, *s.obligations.fulfilled]
        return sorted(o.bindings["count"] for o in rows if o.norm == "Pushing.count")

    assert pushes("thesis") == ["4"]  # the 4th decision escalates
    assert pushes("spl-2014") == []  # two in ready do not count: only the 2nd push in playing


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(
            st.integers(0, 400),
            st.sampled_from(
                [
                    state("playing"),
                    state("ready"),
                    state("set"),
                    state("finished"),
                    state("initial"),
                    goal("home"),
                    goal("away"),
                    society_says("gamePhase(timeout)"),
                    society_says("gamePhase(normal)"),
                    society_says("gamePhase(penaltyShootout)"),
                    society_says("gameSituation(KickOff, away)"),
                    society_says("gameSituation(IllegalCommunication, away)"),
                    society_says("competitionPhase(playOff)"),
                    ("h4", "inform", {"receiver": "Robots", "content": "setPlay(penaltyKick, home)"}),
                    ("h4", "inform", {"receiver": "Robots", "content": "setPlay(none)"}),
                    ("h4", "adjust-clock", {"state": "half-game"}),
                    penalize("b2", "playerPushing"),
                    penalize("o2", "inactivePlayer"),
                ]
            ),
        ),
        max_size=25,
    ),
    st.integers(0, 400),
)
def test_the_gamecontroller_3_game_at_t_depends_only_on_what_happened_up_to_t(steps, t):
    """Timeouts, shoot-outs, illegal communication, play-offs, set plays and switches of halves: the state at t of
    the whole record equals the state at t of the record cut at t."""
    steps = sorted(steps, key=lambda s: s[0])
    whole = play("spl-2025", steps).state(t)
    cut = play("spl-2025", [s for s in steps if s[0] <= t]).state(t)
    assert whole.clock == cut.clock and whole.score == cut.score and whole.robots == cut.robots


def test_a_penalty_the_2015_gamecontroller_gives_no_time_lasts_until_it_is_lifted():
    """shared/design/gamecontroller.md: the 2015 GameController gave motion in set 0 s (secsTillUnpenalised 0) and
    lifted it when play began; the monitor keeps the robot penalized until the GameController's end is recorded."""
    start = {"state": "timed-penalty-started", "robot": "b2", "penalty": "standardRemovalPenalty", "remaining": 0}
    monitor = play(
        "thesis",
        [
            (0, state("set")),
            (1, ("h4", "adjust-clock", start)),
            (5, state("playing")),
            (5, ("h4", "adjust-clock", {"state": "timed-penalty-ended", "robot": "b2"})),
        ],
    )
    assert monitor.state(3).robots["b2"].state == "penalized" and monitor.state(3).robots["b2"].remaining is None
    assert monitor.state(5).robots["b2"].state == "playing"


@pytest.mark.parametrize("rule_set", GC3)
def test_a_pick_up_of_a_penalized_robot_keeps_its_timer(rule_set):
    """actions/penalize.rs: picking up a player already penalized keeps the previous timer, plus what the pick-up's
    duration has over the previous penalty's (45 s each in params.yaml: nothing); an unpenalized one gets 45 s."""
    monitor = play(
        rule_set,
        [
            (0, state("playing")),
            (10, penalize("b2", "playerPushing")),
            (30, penalize("b2", "requestForPickup")),
            (30, penalize("o2", "requestForPickup")),
        ],
    )
    robots = monitor.state(40).robots
    assert robots["b2"].penalty == "requestForPickup" and robots["b2"].remaining == 15  # 45 - 20 - 10
    assert robots["o2"].remaining == 35
