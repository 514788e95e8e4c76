"""Preprocessing, the parameterized Markov chain, its optional terms, labels, metrics and splits, on made tracks."""

import json

import numpy as np
import pytest

from webapp.recognition import tracks as T
from webapp.recognition.choice import robot_folds, robot_split
from webapp.recognition.labels import OPP, OWN, Window, window_label
from webapp.recognition.metrics import metrics
from webapp.recognition.model import UNDECIDED, Grid, MarkovChainClassifier, belief_needed, decided


def walk(start_x, end_x, seconds=10.0, y=0.0, noise=0.0, seed=0, agent="b2"):
    rng = np.random.default_rng(seed)
    t = np.arange(0, seconds, 0.5)
    x = np.linspace(start_x, end_x, len(t)) + rng.normal(0, noise, len(t))
    theta = np.zeros(len(t)) if end_x > start_x else np.full(len(t), np.pi)
    return T.resample(agent, t, x, np.full(len(t), y), theta)[0]


def test_resampling_smoothing_and_gaps():
    t = np.array([0, 0.5, 1.0, 1.5, 10.0, 10.5, 11.0])
    tracks = T.resample("b1", t, t * 100, t * 0, t * 0)
    assert len(tracks) == 2 and np.allclose(np.diff(tracks[0].t), 0.3)
    short = T.savgol(np.array([1.0, 2.0, 3.0, 10.0, 5.0]))
    assert len(short) == 5  # the window shrank below 13


def test_features_in_the_spl_frame():
    track = T.Track("b1", np.array([0.0, 0.3]), np.array([0.0, 300.0]), np.array([0.0, 0.0]), np.array([0.0, 0.0]))
    s = T.states(track, 4500.0)
    assert s[0].tolist() == [4500.0, np.pi, 4500.0, 0.0]  # facing the opponent goal, the own goal behind
    a = T.actions(s)
    assert a[0, 0] == pytest.approx(300) and a[0, 2] == pytest.approx(-300)
    assert T.wrap(np.array([np.pi, -np.pi, 3 * np.pi / 2])).tolist() == pytest.approx([np.pi, np.pi, -np.pi / 2])


def test_labels():
    assert window_label(walk(-2000, 1000), 4500.0) == OPP
    assert window_label(walk(1000, -2000), 4500.0) == OWN
    assert window_label(walk(0, 500), 4500.0) is None  # less than 1000 mm


def test_the_chain_tells_the_directions_apart_and_abstains_on_a_small_margin():
    train = [(walk(-3000 + 300 * i, 0 + 300 * i, seed=i, noise=30), OPP) for i in range(6)]
    train += [(walk(2000 - 300 * i, -1000 - 300 * i, seed=10 + i, noise=30, agent="b3"), OWN) for i in range(6)]
    model = MarkovChainClassifier(4500.0, Grid(4, 2, 9000.0, 6000.0)).fit(train)
    assert model.classify(walk(-1000, 2000, seed=99, noise=30))[0] == OPP
    assert model.classify(walk(1500, -1500, seed=98, noise=30))[0] == OWN
    beliefs = model.beliefs(walk(-1000, 2000, seed=97, noise=30))
    assert beliefs[OPP] > 0.9 and sum(beliefs.values()) == pytest.approx(1)
    cautious = MarkovChainClassifier(4500.0, Grid(4, 2, 9000.0, 6000.0), margin=1e9).fit(train)
    assert cautious.classify(walk(-1000, 2000, seed=99))[0] == UNDECIDED


def test_metrics():
    m = metrics([OPP, OPP, OWN, OWN], [OPP, OWN, OWN, UNDECIDED])
    assert m["classes"][OPP] == {"precision": 1.0, "recall": 0.5, "f1": pytest.approx(2 / 3), "support": 2}
    assert m["classes"][OWN]["precision"] == 0.5 and m["undecided"] == 0.25


def test_splits_are_by_robot():
    ws = [Window(a, walk(0, 2000), OPP, float(i)) for i, a in enumerate(["b1", "b2", "b3", "b4", "b5"] * 3)]
    train, test = robot_split(ws)
    assert {w.agent for w in train}.isdisjoint({w.agent for w in test})
    for tr, te in robot_folds(ws, k=5):
        assert {w.agent for w in tr}.isdisjoint({w.agent for w in te}) and te


def test_role_labels_from_the_jersey():
    from webapp.recognition.labels import FIELD_PLAYER, GOALKEEPER, role_of, role_windows

    assert role_of("b1") == GOALKEEPER and role_of("first-half:o1") == GOALKEEPER
    assert role_of("b11") == FIELD_PLAYER and role_of("o3") == FIELD_PLAYER
    t = np.arange(0, 70, T.STEP)
    track = T.Track("b1", t, np.full_like(t, -4000.0), np.zeros_like(t), np.zeros_like(t))
    found = role_windows([track])  # a robot's: a minute each
    assert found and all(w.label == GOALKEEPER and len(w.track) == 201 for w in found)
    assert [w.start for w in found[:2]] == pytest.approx([0.0, 3.0])
    assert {len(w.track) for w in role_windows([track], seconds=30.0)} == {101}  # broadcast tracking's: 30 s


def test_position_codes_name_roles_and_unknown_players_are_left_out():
    from webapp.recognition.labels import POSITION_ROLES, role_windows

    assert [POSITION_ROLES[c] for c in ("GK", "LWB", "DM", "CF")] == [
        "goalkeeper",
        "defender",
        "midfielder",
        "attacker",
    ]
    assert "UNK" not in POSITION_ROLES
    t = np.arange(0, 70, T.STEP)
    tracks = [T.Track(a, t, np.zeros_like(t), np.zeros_like(t), np.zeros_like(t)) for a in ("b4", "b30")]
    found = role_windows(tracks, {"b4": "defender", "b30": None}.get)
    assert found and {w.agent for w in found} == {"b4"}


def test_the_confusion_matrix_has_a_column_for_undecided():
    m = metrics([OPP, OPP, OWN], [OPP, UNDECIDED, OPP])
    assert m["confusion"] == {"rows": [OWN, OPP], "columns": [OWN, OPP, UNDECIDED], "counts": [[0, 1, 0], [0, 1, 1]]}


def test_anticipate_windows_carry_the_five_seconds_before():
    from webapp.recognition.labels import windows

    track = walk(-3000, 3000, seconds=30.0)
    found = windows([track], 4500.0)
    assert found and found[0].before is None  # the first window starts with the track: nothing before it
    later = [w for w in found if w.before is not None]
    assert later and all(
        w.before.t[-1] == pytest.approx(w.start) and w.before.t[-1] - w.before.t[0] == pytest.approx(5.1) for w in later
    )


def test_context_terms_count_only_what_is_known_and_round_trip():
    from webapp.recognition.model import from_dict, to_dict

    def with_ball(track, side):
        ball = np.column_stack([track.x + side * 800, track.y])
        ball[::3] = np.nan  # unseen now and then
        track.ball = ball
        return track

    # the same motion, told apart only by where the ball is: ahead (+x) or behind
    train = [(with_ball(walk(0, 100, seed=i, noise=20), +1), OPP) for i in range(8)]
    train += [(with_ball(walk(0, 100, seed=20 + i, noise=20), -1), OWN) for i in range(8)]
    model = MarkovChainClassifier(4500.0, Grid(2, 1, 9000.0, 6000.0), context=("ball",)).fit(train)
    assert model.classify(with_ball(walk(0, 100, seed=50, noise=20), +1))[0] == OPP
    assert model.classify(with_ball(walk(0, 100, seed=51, noise=20), -1))[0] == OWN
    blind = walk(0, 100, seed=52, noise=20)  # no ball at all: the context adds nothing, still an answer
    assert np.isfinite(sum(v.sum() for v in model.transition_loglik(blind).values()))
    again = from_dict(json.loads(json.dumps(to_dict(model))))
    assert again.context == ("ball",) and again.scores(train[0][0]) == pytest.approx(model.scores(train[0][0]))
    with pytest.raises(ValueError, match="unknown terms"):
        MarkovChainClassifier(4500.0, Grid(2, 1, 9000.0, 6000.0), context=("weather",)).fit(train)


def test_the_variance_floor_keeps_a_one_player_behaviour_open():
    still = [(walk(-4000, -3990, seed=i, noise=1, agent="b1"), "goalkeeper") for i in range(4)]
    moving = [(walk(-2000 + 100 * i, 2000, seed=10 + i, noise=200), "field-player") for i in range(4)]
    other_keeper = walk(-4000, -3700, seed=99, noise=40)  # a goalkeeper who moves a little more
    strict = MarkovChainClassifier(4500.0, Grid(1, 1, 9000.0, 6000.0), angles=False).fit(still + moving)
    floored = MarkovChainClassifier(4500.0, Grid(1, 1, 9000.0, 6000.0), angles=False, var_floor=0.3).fit(still + moving)
    assert strict.classify(other_keeper)[0] == "field-player"
    assert floored.classify(other_keeper)[0] == "goalkeeper"


def test_shrinkage_pulls_a_thin_cell_towards_the_field():
    train = [(walk(-3000, 3000, seed=i, noise=30), OPP) for i in range(3)]
    loose = MarkovChainClassifier(4500.0, Grid(4, 1, 9000.0, 6000.0), angles=False).fit(train)
    shrunk = MarkovChainClassifier(4500.0, Grid(4, 1, 9000.0, 6000.0), angles=False, shrinkage=1e6).fit(train)
    field = np.concatenate([T.actions(T.states(t, 4500.0))[:, [0, 2]] for t, _ in train]).mean(axis=0)
    assert np.allclose(shrunk.behaviours[OPP].mean, field, atol=1e-3)
    assert not np.allclose(loose.behaviours[OPP].mean, field, atol=1.0)


def test_stratified_splits_hold_out_each_kind_of_player():
    ws = [Window(f"b{n}", walk(0, 10), "goalkeeper" if n in (1, 11) else "field-player", 0.0) for n in range(1, 15)]
    train, test = robot_split(ws)
    assert {w.label for w in test} == {"goalkeeper", "field-player"} and {w.label for w in train} == {
        "goalkeeper",
        "field-player",
    }
    for tr, _te in robot_folds(ws, k=5):
        assert "goalkeeper" in {w.label for w in tr}  # no fold takes both goalkeepers away from training


def test_the_undecided_rule_never_asks_more_than_the_closest_calls_and_never_less_than_an_even_split():
    tops = [0.3, 0.35, 0.4, 0.6, 0.9, 0.95, 0.97, 0.99]
    # four roles: the threshold is the share's quantile of the top beliefs, not an even split of two
    four = belief_needed(tops, 0.2, 4)
    assert four == pytest.approx(float(np.quantile(tops, 0.2))) and 0.25 < four < 0.5
    assert sum(t < four for t in tops) == 2  # the 20 % closest calls (of 8) fall below it
    assert belief_needed(tops, 0.2, 2) == 0.5 and belief_needed(tops, 0.0, 4) == 0.25
    assert belief_needed([], 0.1, 2) == 0.5
    said, confidence, _ = decided({"a": 0.45, "b": 0.34, "c": 0.11, "d": 0.1}, four)
    assert said == "a" and confidence == 0.45
    said, confidence, _ = decided({"a": 0.3, "b": 0.3, "c": 0.3, "d": 0.1}, four)
    assert said == UNDECIDED and confidence == 0.3 < four


def test_role_windows_are_a_minute_of_a_robots_track_and_30_s_of_broadcast_tracking():
    from webapp.recognition.recordings import Recording

    assert Recording("first-half", [], {}, "spl-status").role_window_s == 60.0
    assert Recording("skillcorner", [], {}, "skillcorner").role_window_s == 30.0
