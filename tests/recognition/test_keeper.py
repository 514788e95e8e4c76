"""The keeper rule: the player of each team who came nearest its own goal, on made teams; its beliefs are the shares
of right answers in its training windows; it is stored and read back unchanged, and the choice keeps it, as the
simplest candidate, where the training windows hold one goalkeeper."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from webapp.recognition import choice, online, team
from webapp.recognition.features import came_nearest
from webapp.recognition.keeper import ALONE, NEAREST, NOT_NEAREST, KeeperRule
from webapp.recognition.labels import FIELD_PLAYER, GOALKEEPER, role_of, role_windows
from webapp.recognition.model import Grid
from webapp.recognition.tracks import Track

GOAL_X, LENGTH, WIDTH = 4500.0, 9000.0, 6000.0


def track(agent: str, x, y, t0: float = 0.0) -> Track:
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    return Track(agent, t0 + np.arange(len(x)) * 0.3, x, y, np.zeros(len(x)))


coordinate = st.floats(-4400, 4400, allow_nan=False)
path = st.lists(st.tuples(coordinate, st.floats(-2900, 2900, allow_nan=False)), min_size=3, max_size=3)


@settings(max_examples=60, deadline=None)
@given(st.lists(path, min_size=2, max_size=5), path)
def test_of_each_team_the_one_who_came_nearest(paths, opponent):
    """True for exactly the players whose least distance to their own goal is the team's least; the other team's
    robots, whoever stands nearest, change nothing."""
    players = [track(f"m:b{i + 1}", *zip(*p, strict=True)) for i, p in enumerate(paths)]
    other = track("m:o1", *zip(*opponent, strict=True))
    team.attach([*players, other], GOAL_X)
    least = [float(np.hypot(p.x + GOAL_X, p.y).min()) for p in players]
    best = min(least)
    for p, d in zip(players, least, strict=True):
        if d > best + 1e-6:
            assert came_nearest(p, GOAL_X) is False
        elif sum(o <= best + 1e-6 for o in least) == 1:  # ties closer than rounding may go either way
            assert came_nearest(p, GOAL_X) is True
    assert came_nearest(other, GOAL_X) is None  # nobody of its team to compare with


def made_team_windows(keepers: int = 2, seconds: float = 180.0):
    """Two teams of four: each keeper stays near its own goal but runs out now and then, the field players roam
    the field (one of them drops deep for a while)."""
    rng = np.random.default_rng(3)
    n = round(seconds / 0.3) + 1
    tracks = []
    for side in "bo"[:keepers]:
        t = np.arange(n) * 0.3
        out = np.where((t % 40) > 30, 1800.0, 0.0)  # the keeper's runs out
        tracks.append(track(f"m:{side}1", -4200 + out + rng.normal(0, 60, n), rng.normal(0, 200, n)))
        for k in range(2, 5):
            x = -1500 + 1200 * (k - 2) + 1500 * np.sin(t / (5 + k)) + rng.normal(0, 80, n)
            tracks.append(track(f"m:{side}{k}", x, 2000 * np.cos(t / (7 + k)) + rng.normal(0, 80, n)))
    team.attach(tracks, GOAL_X)
    return role_windows(tracks, role_of)


def test_its_beliefs_are_the_shares_of_right_answers():
    windows = made_team_windows()
    examples = [(choice.TASKS["role"].view(w), w.label) for w in windows]
    rule = choice.fit_model("keeper_rule", "role", examples, GOAL_X, LENGTH, WIDTH)
    assert isinstance(rule, KeeperRule) and rule.min_belief == 0.5
    readings = [rule.reading(v) for v, _ in examples]
    for reading in (NEAREST, NOT_NEAREST):
        labels = [label for r, (_, label) in zip(readings, examples, strict=True) if r == reading]
        keepers = labels.count(GOALKEEPER)
        assert rule.table[reading][GOALKEEPER] == pytest.approx((keepers + 1) / (len(labels) + 2))
        assert sum(rule.table[reading].values()) == pytest.approx(1)
    assert rule.table[ALONE][GOALKEEPER] == pytest.approx((readings.count(NEAREST) + 1) / (len(examples) + 2))
    said = [rule.classify(v)[0] for v, _ in examples]
    right = np.mean([s == label for s, (_, label) in zip(said, examples, strict=True)])
    assert right > 0.9  # the made keepers come back nearest their goal
    alone = track("m:b1", [-4000, -4000, -4000], [0, 0, 0])  # no team-mate: the training share of each role
    assert rule.decide(alone)[2] == rule.table[ALONE] and rule.decide(alone)[0] == FIELD_PLAYER


def test_stored_and_read_back_unchanged():
    windows = made_team_windows()
    rule = KeeperRule(GOAL_X, Grid(1, 1, LENGTH, WIDTH)).fit([(w.track, w.label) for w in windows])
    again = online.from_parameters(json.loads(json.dumps(online.parameters(rule))))
    assert isinstance(again, KeeperRule) and again.table == rule.table
    assert [again.decide(w.track) for w in windows[:20]] == [rule.decide(w.track) for w in windows[:20]]


def test_it_answers_the_goalkeeper_question_only():
    assert KeeperRule.applies({GOALKEEPER, FIELD_PLAYER}) and not KeeperRule.applies({GOALKEEPER, "defender"})
    assert choice.candidates([GOALKEEPER, FIELD_PLAYER])[0] == "keeper_rule"
    assert "keeper_rule" not in choice.candidates([GOALKEEPER, "defender", "midfielder", "attacker"])
    windows = made_team_windows(keepers=1)
    with pytest.raises(ValueError, match="knows the roles"):
        KeeperRule(GOAL_X, Grid(1, 1, LENGTH, WIDTH)).fit([(windows[0].track, "defender")])


def test_one_goalkeeper_to_learn_from_keeps_the_simplest():
    """With one goalkeeper in the training windows the inner split is by time, which cannot show how a model
    carries over to another team's keeper: the keeper rule is kept, whatever its log loss there."""
    windows = [w for w in made_team_windows() if w.agent != "m:o1"]  # the other team's keeper held out
    name, chosen = choice.choose(choice.TASKS["role"], windows, GOAL_X, LENGTH, WIDTH)
    assert chosen["split"] == choice.BY_TIME and name == "keeper_rule" == chosen["chosen"]
    assert (
        set(chosen["log_loss"]) == set(choice.CANDIDATES) and "kept, as held-out windows of the same" in chosen["why"]
    )
    # both keepers: inner folds by player, and a candidate replaces the rule only for a clear gain over it
    name, chosen = choice.choose(choice.TASKS["role"], made_team_windows(), GOAL_X, LENGTH, WIDTH)
    assert chosen["split"].endswith("folds by player")
    losses = chosen["log_loss"]
    # these made keepers run out on a fixed seed, which the keeper rule (who came nearest the own goal) reads
    # less surely than the chain, whose held-out log loss is all but 0: a clear gain, so the chain replaces it
    assert name == "markov_chain" == chosen["chosen"] and losses["markov_chain"] < 0.001 < losses["keeper_rule"]
    assert 1 - losses[name] / losses["keeper_rule"] >= choice.CLEAR_GAIN and "it saves" in chosen["why"]
