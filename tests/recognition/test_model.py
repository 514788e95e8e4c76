"""Preprocessing, the parameterized Markov chain, labels and the evaluation, on made and on real data."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tests.conftest import SHARED_DATA
from webapp.recognition import tracks as T
from webapp.recognition.evaluate import metrics, robot_folds, robot_split
from webapp.recognition.labels import OPP, OWN, Window, window_label
from webapp.recognition.model import UNDECIDED, Grid, MarkovChainClassifier

CSV = SHARED_DATA / "spl-rc2023-bhuman-htwk" / "first-half.csv"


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


@pytest.mark.skipif(not CSV.exists(), reason=f"the match data is absent: {CSV} (shared/data)")
def test_evaluate_on_the_real_first_half():
    exe = str(Path(sys.executable).with_name("touchline"))
    out = subprocess.run([exe, "recognition", "evaluate", "--task", "recognise", "--train", str(CSV), "--json"],
                         capture_output=True, text=True, check=True).stdout
    report = json.loads(out)
    assert report["windows"] > 500
    split = report["runs"]["80/20 by robot"]
    assert split["test_windows"] > 30 and split["train_windows"] > split["test_windows"]
    for model in ("markov_chain", "naive_floor"):
        assert 0.5 < split[model]["classes"][OPP]["precision"] <= 1.0
    assert len([k for k in report["runs"] if k.startswith("fold")]) == 5


def test_role_labels_from_the_jersey():
    from webapp.recognition.labels import FIELD_PLAYER, GOALKEEPER, role_of, role_windows

    assert role_of("b1") == GOALKEEPER and role_of("first-half:o1") == GOALKEEPER
    assert role_of("b11") == FIELD_PLAYER and role_of("o3") == FIELD_PLAYER
    t = np.arange(0, 40, T.STEP)
    track = T.Track("b1", t, np.full_like(t, -4000.0), np.zeros_like(t), np.zeros_like(t))
    found = role_windows([track])
    assert found and all(w.label == GOALKEEPER and len(w.track) == 101 for w in found)
    assert [w.start for w in found[:2]] == pytest.approx([0.0, 3.0])


@pytest.mark.skipif(not CSV.exists(), reason=f"the match data is absent: {CSV} (shared/data)")
def test_role_evaluation_on_the_real_first_half():
    exe = str(Path(sys.executable).with_name("touchline"))
    out = subprocess.run([exe, "recognition", "evaluate", "--task", "role", "--train", str(CSV), "--json"],
                         capture_output=True, text=True, check=True).stdout
    report = json.loads(out)
    assert report["split"] == "leave one robot out" and len(report["robots"]) == 14
    for model in ("markov_chain", "goal_distance", "naive_floor"):
        classes = report[model]["classes"]
        assert classes["goalkeeper"]["support"] > 50 and classes["field-player"]["support"] > 500
        assert sum(v["support"] for v in classes.values()) == report["windows"]
    # the goal-distance threshold finds most goalkeeper windows, on robots it never saw
    assert report["goal_distance"]["classes"]["goalkeeper"]["recall"] > 0.9
