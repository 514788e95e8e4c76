"""The presses: one typed, state-aware list of concrete acts, each legal now or not with why (the shape of
GameController 3's actions: game_controller_core/src/action.rs, each action's is_legal)."""

from __future__ import annotations

from types import SimpleNamespace

from hypothesis import given, settings
from hypothesis import strategies as st

from webapp.acts.presses import game_presses, penalty_presses, presses_for, request_presses, situation_presses
from webapp.monitor.fold import EventView, fold
from webapp.monitor.legal import acts_of_roles
from webapp.monitor.rules import compiled_for
from webapp.society.spec import load_society

SOCIETY = load_society("spl-2023")
RULES = compiled_for("spl-2023").game


def legal(presses) -> dict[str, bool]:
    return {p.key: p.legal for p in presses}


def test_each_game_state_is_legal_only_after_the_one_it_follows():
    initial = {p.key: p for p in game_presses(SOCIETY, RULES, "initial", None)}
    assert initial["game-ready"].legal and not initial["game-set"].legal and not initial["game-playing"].legal
    assert initial["game-set"].why_not == "the game is in initial; set comes after ready"
    assert legal(game_presses(SOCIETY, RULES, "ready", None))["game-set"]
    playing = legal(game_presses(SOCIETY, RULES, "playing", None))
    assert playing["game-ready"] and playing["game-finished"] and not playing["game-set"]  # ready: after a goal
    assert not playing["game-timeout"] and not playing["game-half"]
    assert legal(game_presses(SOCIETY, RULES, "finished", None))["game-half"]
    finish = next(p for p in game_presses(SOCIETY, RULES, "playing", None) if p.key == "game-finished")
    assert finish.confirm and finish.args == {"receiver": "Robots", "content": "'finished'"}
    standby = legal(game_presses(load_society("spl-2025"), compiled_for("spl-2025").game, "initial", None))
    assert standby["game-standby"] and not standby["game-ready"]  # GameController 3 of 2024 on: standby first


def test_kick_off_before_play_goals_in_play():
    before = legal(situation_presses(SOCIETY, RULES, "set", {"home": "B-Human", "away": "HTWK"}))
    assert before["kick-off-home"] and before["kick-off-away"] and not before["goal-home"]
    during = {p.key: p for p in situation_presses(SOCIETY, RULES, "playing", {"home": "B-Human", "away": "HTWK"})}
    assert during["goal-away"].legal and during["goal-away"].label == "Goal HTWK"
    assert during["goal-away"].args["content"] == "gameSituation(GoalScored, away)"
    assert not during["kick-off-home"].legal and "before play" in during["kick-off-home"].why_not


def test_a_penalty_is_a_robot_then_a_violation_with_the_rule_set_s_sanction():
    waiting = penalty_presses(SOCIETY, None, ["b2", "b3"])
    assert waiting and all(not p.legal and p.choose == {"robot": ["b2", "b3"]} for p in waiting)
    chosen = {p.args["violation"]: p for p in penalty_presses(SOCIETY, "b3", ["b2", "b3"])}
    assert chosen["Pushing"].legal and chosen["Pushing"].args == {
        "robot": "b3",
        "violation": "Pushing",
        "penalty": "playerPushing",  # spl-2023: GameController 3's penalty for pushing
    }
    thesis = {p.args["violation"]: p.args["penalty"] for p in penalty_presses(load_society("thesis"), "b3", ["b3"])}
    assert thesis["Pushing"] == "standardRemovalPenalty" and "Locomotion" not in thesis  # the h-ref's own decision


def test_requests_are_accepted_or_rejected_in_one_press():
    open_one = SimpleNamespace(seq=7, by="h5", request="pickup(b2)", decision=None)
    done = SimpleNamespace(seq=8, by="h5", request="pickup(b3)", decision="accept")
    found = request_presses(SOCIETY, [open_one, done])
    assert [p.key for p in found] == ["request-7-accept", "request-7-reject"]
    assert found[0].args == {"applicant": "h5", "request": "pickup(b2)", "decision": "accept"}


def test_each_role_gets_its_own_presses_and_a_gamecontroller_takes_the_game():
    state = SimpleNamespace(clock=SimpleNamespace(phase="initial", game_phase=None), requests=[])
    acts = acts_of_roles("spl-2023")
    teams = {"home": "A", "away": "B"}
    op = presses_for(SOCIETY, RULES, "GC-op", acts["GC-op"], state, ["b1"], teams, gamecontroller=False)
    assert {p.group for p in op} == {"game"}
    ref = presses_for(SOCIETY, RULES, "h-ref", acts["h-ref"], state, ["b1"], teams, gamecontroller=False)
    assert {p.group for p in ref} == {"situation", "penalty"}
    attached = presses_for(SOCIETY, RULES, "GC-op", acts["GC-op"], state, ["b1"], teams, gamecontroller=True)
    assert attached == []  # the GameController records the game
    ball = presses_for(SOCIETY, RULES, "a-ref", acts["a-ref"], state, ["b1"], teams, gamecontroller=False)
    assert [(p.key, p.args, p.legal) for p in ball] == [("ball-center", {"object": "ball", "pos": "center"}, False)]
    in_set = SimpleNamespace(clock=SimpleNamespace(phase="set", game_phase=None), requests=[])
    assert presses_for(SOCIETY, RULES, "a-ref", acts["a-ref"], in_set, ["b1"], teams, gamecontroller=False)[0].legal


AGENTS = {"h4": "human", "b1": "robot"}


@settings(max_examples=40, deadline=None)
@given(st.lists(st.integers(0, 10), max_size=12))
def test_a_legal_game_press_takes_the_game_where_it_says(choices):
    """From any state the presses reach, some press is legal, and the monitor's state after a legal press is the
    one it names (the server decides legality; the page only shows it)."""
    events, phase, t = [], RULES.initial, 0.0
    for i, choice in enumerate(choices, 1):
        presses = game_presses(SOCIETY, RULES, phase, None)
        assert any(p.legal for p in presses if p.group == "game" and p.key.startswith("game-")), phase
        states = [p for p in presses if p.legal and p.key not in ("game-half", "game-timeout")]
        press = states[choice % len(states)]
        t += 5.0
        events.append(EventView(i, t, "h4", press.act, press.args))
        phase = fold(SOCIETY, {"h4": "GC-op"}, AGENTS, events).state(t).clock.phase
        assert phase == press.args["content"].strip("'")
