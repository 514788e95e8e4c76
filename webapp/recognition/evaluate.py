"""Evaluation: splits by robot (never by window: overlapping windows would leak), metrics, and the naive floor."""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Sequence

import numpy as np

from webapp.recognition.labels import OPP, OWN, Window
from webapp.recognition.model import UNDECIDED, Grid, MarkovChainClassifier
from webapp.recognition.tracks import STEP, Track, states

SEEN_S = 3.0  # recognise: the classifier sees the window's first 3 s


def robot_split(windows: Sequence[Window], test_share: float = 0.2, seed: int = 0) -> tuple[list[Window], list[Window]]:
    robots = sorted({w.agent for w in windows})
    rng = np.random.default_rng(seed)
    order = list(rng.permutation(robots))
    n_test = max(1, int(round(len(robots) * test_share)))
    test = set(order[:n_test])
    return [w for w in windows if w.agent not in test], [w for w in windows if w.agent in test]


def robot_folds(windows: Sequence[Window], k: int = 5, seed: int = 0) -> list[tuple[list[Window], list[Window]]]:
    robots = list(np.random.default_rng(seed).permutation(sorted({w.agent for w in windows})))
    groups = [set(robots[i::k]) for i in range(k)]
    return [([w for w in windows if w.agent not in g], [w for w in windows if w.agent in g]) for g in groups if g]


def seen(window: Window, seconds: float = SEEN_S) -> Track:
    return window.track.slice(0, int(round(seconds / STEP)) + 1)


def naive(goal_x: float) -> Callable[[Track], str]:
    """The floor: the robot keeps going the way it just went."""

    def predict(track: Track) -> str:
        s = states(track, goal_x)
        d_own, d_opp = s[-1, 0] - s[0, 0], s[-1, 2] - s[0, 2]
        return OPP if d_opp < d_own else OWN

    return predict


def metrics(truth: Sequence[str], predicted: Sequence[str], classes: Sequence[str] = (OWN, OPP)) -> dict:
    per = {}
    for c in classes:
        tp = sum(t == c and p == c for t, p in zip(truth, predicted))
        fp = sum(t != c and p == c for t, p in zip(truth, predicted))
        fn = sum(t == c and p != c for t, p in zip(truth, predicted))
        precision = tp / (tp + fp) if tp + fp else 0.0
        recall = tp / (tp + fn) if tp + fn else 0.0
        f1 = 2 * precision * recall / (precision + recall) if precision + recall else 0.0
        per[c] = {"precision": precision, "recall": recall, "f1": f1, "support": sum(t == c for t in truth)}
    confusion = Counter((t, p) for t, p in zip(truth, predicted))
    return {
        "classes": per,
        "macro_f1": float(np.mean([per[c]["f1"] for c in classes])),
        "undecided": sum(p == UNDECIDED for p in predicted) / max(1, len(predicted)),
        "confusion": {f"{t}->{p}": n for (t, p), n in sorted(confusion.items())},
        "n": len(truth),
    }


def evaluate_recognise(train: Sequence[Window], test: Sequence[Window], goal_x: float, length: float, width: float,
                       grid: tuple[int, int] = (4, 2), margin: float = 0.0) -> dict:
    model = MarkovChainClassifier(goal_x, Grid(grid[0], grid[1], length, width), margin=margin)
    model.fit([(seen(w), w.label) for w in train])
    truth = [w.label for w in test]
    ours = [model.classify(seen(w))[0] for w in test]
    floor = [naive(goal_x)(seen(w)) for w in test]
    margins = [model.classify(seen(w))[1] for w in test]
    peers = {}
    try:
        from webapp.recognition.peers import HmmPeer, LogisticPeer

        examples = [(seen(w), w.label) for w in train]
        for name, peer in (("gaussian_hmm", HmmPeer(goal_x)), ("logistic_regression", LogisticPeer(goal_x))):
            peer.fit(examples)
            peers[name] = metrics(truth, [peer.predict(seen(w)) for w in test])
    except ImportError:  # the peers are test and bench tools (the dev extra)
        peers = {}
    return {"markov_chain": metrics(truth, ours), "naive_floor": metrics(truth, floor), **peers,
            "margins": {"median": float(np.median(margins)) if margins else None},
            "train_windows": len(train), "test_windows": len(test),
            "test_robots": sorted({w.agent for w in test})}


def evaluate_role(windows: Sequence[Window], goal_x: float, length: float, width: float) -> dict:
    """Goalkeeper or field player from a 30-s window, leaving one robot out at a time (every robot, the two
    goalkeepers among them, is tested once by models that never saw it); the predictions of all folds are
    pooled into one set of metrics."""
    from webapp.recognition.labels import FIELD_PLAYER, GOALKEEPER

    classes = (GOALKEEPER, FIELD_PLAYER)
    truth, predicted = [], {"markov_chain": [], "goal_distance": [], "naive_floor": []}
    robots = sorted({w.agent for w in windows})
    for robot in robots:
        train = [w for w in windows if w.agent != robot]
        test = [w for w in windows if w.agent == robot]
        if not test or len({w.label for w in train}) < 2:
            continue
        chain = MarkovChainClassifier(goal_x, Grid(4, 2, length, width), use_occupancy=True)
        chain.fit([(w.track, w.label) for w in train])
        own = {c: [_own_goal_distance(w.track, goal_x) for w in train if w.label == c] for c in classes}
        threshold = (np.mean(own[GOALKEEPER]) + np.mean(own[FIELD_PLAYER])) / 2  # midway between the roles' means
        centre = {c: np.mean([[w.track.x.mean(), w.track.y.mean()] for w in train if w.label == c], axis=0) for c in classes}
        for w in test:
            truth.append(w.label)
            predicted["markov_chain"].append(chain.classify(w.track)[0])
            predicted["goal_distance"].append(GOALKEEPER if _own_goal_distance(w.track, goal_x) < threshold else FIELD_PLAYER)
            mean = np.array([w.track.x.mean(), w.track.y.mean()])
            predicted["naive_floor"].append(min(classes, key=lambda c: float(np.linalg.norm(mean - centre[c]))))
    return {**{name: metrics(truth, p, classes) for name, p in predicted.items()},
            "windows": len(windows), "robots": robots}


def _own_goal_distance(track: Track, goal_x: float) -> float:
    return float(states(track, goal_x)[:, 0].mean())
