"""One short scripted match played under each rule set, and where their verdicts differ: the team's 6th push,
a coach message where there is no coach, a penalty's duration and its increment."""

import pytest

from webapp.monitor.fold import EventView, fold
from webapp.society.spec import load_society

RULE_SETS = ["thesis", "spl-2014", "spl-2023"]
CONTRACTS = {
    "b1": "goalkeeper",
    "b2": "defender",
    "b3": "attacker",
    "b4": "attacker",
    "b5": "attacker",
    "h1": "h-ref",
    "h2": "a-ref",
    "h3": "a-ref",
    "h4": "GC-op",
    "h5": "h-tm",
}
AGENTS = {k: ("human" if k.startswith("h") else "robot") for k in CONTRACTS}
TEAMS = {k: "home" for k in CONTRACTS if k.startswith("b")}
SRP = "standardRemovalPenalty"


def script() -> list[EventView]:
    steps = [(0, "h4", "inform", {"receiver": "Robots", "content": "'playing'"})]
    robots = ["b2", "b3", "b4", "b5", "b2", "b3"]
    for i, robot in enumerate(robots, 1):  # six pushes of the home team in the first half; the 6th is sanctioned right
        steps.append(
            (
                10 * i,
                "h1",
                "decide-penalty",
                {"robot": robot, "violation": "Pushing", "penalty": "disqualification" if i == 6 else SRP},
            )
        )
    steps += [
        (100, "h2", "apply-penalty", {"robot": "b2", "penalty": SRP}),
        (100, "h2", "apply-penalty", {"robot": "b3", "penalty": "playerPushing"}),
        (101, "h2", "apply-penalty", {"robot": "b4", "penalty": "playerPushing"}),
    ]
    return [EventView(seq, float(t), actor, act, args) for seq, (t, actor, act, args) in enumerate(steps, 1)]


def _state(rule_set: str, t: float):
    return fold(load_society(rule_set), CONTRACTS, AGENTS, script(), teams=TEAMS).state(t, limit=1000)


def _counts(state):
    rows = [
        o
        for group in (state.obligations.active, state.obligations.violated, state.obligations.fulfilled)
        for o in group
    ]
    return sorted((o.bindings["count"], o.status) for o in rows if o.norm == "Pushing.count")


@pytest.mark.parametrize("rule_set", ["thesis", "spl-2014"])
def test_the_teams_4th_and_6th_push_escalate_under_the_2014_rules(rule_set):
    state = _state(rule_set, 70)
    assert _counts(state) == [
        ("4", "violated"),
        ("6", "fulfilled"),
    ]  # the 4th got the SRP, the 6th the escalated sanction
    (violation,) = [v for v in state.violations if v.norm == "Pushing.count"]
    assert violation.violated_at == 40 and violation.violated_by == 5 and violation.bindings["B"] == "b5"
    assert violation.missing[0].text == "decide-penalty(b5, Pushing, disqualification)"


def test_pushing_does_not_escalate_under_the_2023_rules():
    assert _counts(_state("spl-2023", 70)) == []


def test_a_penalty_lasts_what_the_rule_set_says_and_grows_with_the_team_in_2023():
    thesis, today = _state("thesis", 101), _state("spl-2023", 101)
    assert thesis.robots["b2"].remaining == 44 and today.robots["b2"].remaining == 44  # 45 s in both
    assert today.robots["b3"].remaining == 44 and today.robots["b4"].remaining == 55  # the team's second pushing: +10 s
    assert (
        thesis.robots["b4"].state == "penalized" and thesis.robots["b4"].remaining is None
    )  # no such timed penalty in 2014
    # GameController 3 clips a penalty's timer at 0 and keeps the robot penalized until it is unpenalized
    # (actions/penalize.rs: BehaviorAtZero::Clip); the thesis's penalty ends with its 45 s
    assert _state("spl-2023", 146).robots["b4"].remaining == 10
    held = _state("spl-2023", 156).robots["b4"]
    assert held.state == "penalized" and held.remaining == 0
    assert _state("thesis", 146).robots["b2"].state != "penalized"


def _clock(rule_set: str, states: list[tuple[float, str]], t: float):
    events = [
        EventView(seq, at, "h4", "inform", {"receiver": "Robots", "content": f"'{name}'"})
        for seq, (at, name) in enumerate(states, 1)
    ]
    return fold(load_society(rule_set), CONTRACTS, AGENTS, events, teams=TEAMS).state(t).clock


def test_the_2023_clock_runs_in_ready_and_set_once_the_half_has_been_played():
    """Before the half's kick-off ready and set leave the clock standing; after a goal they run it, as the
    GameController's did in 2023, and as the 2014 and 2015 GameControllers did outside the play-offs
    (shared/design/gamecontroller.md); the thesis's rule sets follow those (test_gc3_game.py has the play-off)."""
    game = [(0, "ready"), (30, "set"), (40, "playing"), (100, "ready"), (140, "set"), (145, "playing")]
    stands = _clock("spl-2023", game, 35)
    assert stands.played == 0 and not stands.running and stands.phase == "set"
    after_goal = _clock("spl-2023", game, 120)
    assert after_goal.running and after_goal.played == 80 and after_goal.remaining == 520
    assert _clock("spl-2023", game, 150).played == 110  # the 45 s of ready and set counted, as the GC counts them
    thesis = _clock("thesis", game, 150)
    assert thesis.played == 110 and _clock("thesis", game, 120).running
    assert _clock("thesis", game, 35).played == 0  # nor before the first kick-off


@pytest.mark.parametrize("rule_set", RULE_SETS)
def test_a_stuck_game_is_told_from_the_robots_acts_and_only_where_they_are_recorded(rule_set):
    """GameStuck: no robot act for longer than $gameStuck while playing. A record without robots' acts (what the
    GameController and the robots' status messages give) tells nothing of it, so it raises no alert."""
    kick_off = EventView(1, 0.0, "h4", "inform", {"receiver": "Robots", "content": "'playing'"})
    act = EventView(2, 10.0, "b2", "communicate", {"receiver": "b3", "channel": "direct"})
    after = load_society(rule_set).parameters["gameStuck"].seconds

    def stuck(events, t):
        state = fold(load_society(rule_set), CONTRACTS, AGENTS, events, teams=TEAMS).state(t)
        return [a for a in state.alerts if a.kind == "game-stuck"]

    assert stuck([kick_off], 10 + after + 30) == []
    assert stuck([kick_off, act], 10 + after - 0.5) == []
    (alert,) = stuck([kick_off, act], 10 + after + 0.5)
    assert alert.since == 10.0


def test_every_rule_set_loads_its_game_and_the_2023_one_lists_its_departures():
    for rule_set in RULE_SETS:
        assert load_society(rule_set).game.penalties.timed
    society = load_society("spl-2023")
    assert "coach" not in society.roles and "send-message" not in society.acts
    gone = {(d.what, d.id): d for d in society.departures}
    assert "2018" in gone["role", "coach"].why
    assert any(a == "formations[offensive].contracts.b6" for a in gone["role", "coach"].also)
    assert ("count-rule", "Pushing") in gone and ("section", "game") in gone
    assert (
        society.parameters["penaltyAreaLength"].value == 1650
        and load_society("thesis").parameters["penaltyAreaLength"].value == 600
    )


def test_a_coach_message_under_a_rule_set_without_a_coach_is_refused_with_a_reason(client):
    made = client.post(
        "/api/matches",
        json={"name": "Today", "home_team": "B-Human", "away_team": "HTWK Robots", "rule_set": "spl-2023"},
    )
    assert made.status_code == 201, made.text
    mid = made.json()["id"]
    r = client.post(f"/api/matches/{mid}/coach-messages", json={"team": "home", "text": "push up", "t": 5})
    assert r.status_code == 409, r.text
    assert "spl-2023" in r.text and "no coach" in r.text and "2018" in r.text
    assert client.get(f"/api/matches/{mid}/coach-messages").json() == []
    thesis = client.post(
        "/api/matches", json={"name": "Then", "home_team": "B-Human", "away_team": "HTWK Robots"}
    ).json()
    assert (
        client.post(
            f"/api/matches/{thesis['id']}/coach-messages", json={"team": "home", "text": "push up", "t": 5}
        ).status_code
        == 201
    )


def test_a_broken_game_section_is_refused_with_every_reason():
    import dataclasses

    from webapp.monitor.game_rules import compile_game
    from webapp.society.spec import SpecError

    society = load_society("thesis")
    raw = society.game.model_dump(by_alias=True)
    raw["goal"]["act"] = "celebrate"
    raw["penalties"]["warn"]["args"] = {"colour": "red"}
    raw["penalties"]["timed"]["yellowCard"] = {"duration": "$cardDuration"}
    broken = type(society.game).model_validate(raw)
    with pytest.raises(SpecError) as info:
        compile_game(dataclasses.replace(society, game=broken))
    problems = "\n".join(info.value.problems)
    assert "game.goal.act: 'celebrate' is not an act of the vocabulary" in problems
    assert "game.penalties.warn.args: 'colour' is not an argument of adjust-clock" in problems
    assert "game.penalties.timed: 'yellowCard' is not a penalty of the rule set" in problems
    assert "game.penalties.timed.yellowCard.duration: unknown parameter '$cardDuration'" in problems
    assert compile_game(society).timed  # the section as it is compiles


def test_the_coverage_lists_every_norm_library_entry_with_what_judges_it():
    """Appendix D's entries are in the coverage report: monitored where a count or a timer stands for them (the
    thesis's Pushing count; its fallen and ball-holding timers), the others with why not."""
    from webapp.monitor.rules import compile_society

    thesis = load_society("thesis")
    rows = {r["id"]: r for r in compile_society(thesis).coverage if r["id"].startswith("norm_library.")}
    expected = {f"norm_library.{v.key}" for v in thesis.violations} | {
        f"norm_library.{g.id}" for g in thesis.game_situations
    }
    assert set(rows) == expected and "norm_library.GoalScored" in rows
    monitored = {k for k, r in rows.items() if r["monitored"]}
    assert monitored == {
        "norm_library.Pushing",
        "norm_library.BallHolding",
        "norm_library.Inactive.1",
        "norm_library.Inactive.2",
    }
    assert (
        "Pushing.count" in rows["norm_library.Pushing"]["why"]
        and "ball-holding" in rows["norm_library.BallHolding"]["why"]
    )
    assert "no act records" in rows["norm_library.ArmPlay"]["why"]
    spl = {r["id"]: r for r in compile_society(load_society("spl-2023")).coverage}
    assert spl["norm_library.Pushing"]["monitored"] is False  # the 2023 rules have no Pushing count


@pytest.mark.parametrize(("rule_set", "ends"), [("spl-2023", True), ("spl-2025", True), ("thesis", False)])
def test_the_mercy_rule_finishes_the_game_at_ten_goals_under_gamecontroller_3(rule_set, ends):
    """GameController 3's actions/goal.rs: a goal that makes the difference mercyRuleScoreDifference (10 in
    config/champions_cup/params.yaml) finishes the game; the thesis's rules have no mercy rule."""
    goal = {"receiver": "society", "content": "gameSituation(GoalScored, home)"}
    steps = [(0, "h4", "inform", {"receiver": "Robots", "content": "'playing'"})]
    steps += [(10 * i, "h1", "inform", goal) for i in range(1, 11)]
    events = [EventView(seq, float(t), a, act, args) for seq, (t, a, act, args) in enumerate(steps, 1)]
    monitor = fold(load_society(rule_set), CONTRACTS, AGENTS, events, teams=TEAMS)
    assert monitor.state(95).clock.phase == "playing"  # nine up: the game goes on
    assert (monitor.state(100).clock.phase == "finished") is ends
    assert monitor.state(100).score == {"home": 10}
