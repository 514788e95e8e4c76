"""The offline evaluation of the recognition tasks (the report, `touchline recognition evaluate`): splits by player
(never by window: overlapping windows would leak), the product's model (webapp.recognition.choice) beside the
Touchline chain, the thesis's chain, the peers and the naive floor, all trained on the same split in the same run;
metrics, the margin distribution, the share of "undecided" answers, precision against how much of the window was
seen, and the goals of the issue checked against the pooled k-fold result. For one half of a match, also a split
by time: train on its first 60 %, test on the rest.
"""

import itertools
import math
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from webapp.recognition.choice import (
    CHAINS,
    TASKS,
    THESIS_CHAIN,
    TIME_SPLIT,
    UNDECIDED_SHARE,
    Model,
    Task,
    answer,
    chain_for,
    choose,
    classes_of,
    fit_model,
    robot_folds,
    robot_split,
    time_split,
)
from webapp.recognition.features import peer_kind_of
from webapp.recognition.labels import FIELD_PLAYER, GOALKEEPER, OPP, OWN, Window
from webapp.recognition.metrics import calibration, metrics
from webapp.recognition.model import UNDECIDED
from webapp.recognition.tracks import Track, states

THESIS = {"GoToOppGoal": 0.916, "GoToOwnGoal": 0.444}  # the thesis's published precision (5.5)


def naive(goal_x: float) -> Callable[[Track], str]:
    """The floor: the robot keeps going the way it just went."""

    def predict(track: Track) -> str:
        s = states(track, goal_x)
        d_own, d_opp = s[-1, 0] - s[0, 0], s[-1, 2] - s[0, 2]
        return OPP if d_opp < d_own else OWN

    return predict


def nearest_mean_position(train: Sequence[tuple[Track, str]]) -> Callable[[Track], str]:
    """The floor for roles: the class whose players' mean position is nearest the window's."""
    centre = {}
    for c in sorted({label for _, label in train}):
        centre[c] = np.mean([[t.x.mean(), t.y.mean()] for t, label in train if label == c], axis=0)
    return lambda t: min(centre, key=lambda c: float(np.hypot(t.x.mean() - centre[c][0], t.y.mean() - centre[c][1])))


def goal_distance(train: Sequence[tuple[Track, str]], goal_x: float) -> Callable[[Track], str]:
    """Goalkeeper when the mean distance to the own goal is below the midpoint of the roles' means."""
    d = {
        c: np.mean([_own_goal_distance(t, goal_x) for t, label in train if label == c])
        for c in (GOALKEEPER, FIELD_PLAYER)
    }
    threshold = (d[GOALKEEPER] + d[FIELD_PLAYER]) / 2
    return lambda t: GOALKEEPER if _own_goal_distance(t, goal_x) < threshold else FIELD_PLAYER


def _own_goal_distance(track: Track, goal_x: float) -> float:
    return float(states(track, goal_x)[:, 0].mean())


def _peers(task: str, goal_x: float):
    """The peers as (name, factory), or none when their libraries (the dev extra) are missing."""
    try:
        from webapp.recognition.peers import HmmPeer, LogisticPeer
    except ImportError:
        return []
    kind = peer_kind_of(task)
    return [
        ("gaussian_hmm", lambda: HmmPeer(goal_x, kind)),
        ("logistic_regression", lambda: LogisticPeer(goal_x, kind)),
    ]


@dataclass
class SplitAnswers:
    answers: dict[str, list[str]]  # per model, its answer to each test window
    margins: list[float]  # the Touchline chain's margin on each test window
    undecided_below: float  # the margin below which the chain answers undecided
    likeliest: list[str]  # the product's likeliest behaviour for each test window (its answer, unless undecided)
    confidence: list[float]  # the product's belief in it
    chosen: dict | None = None  # which model the product is on this split, and why (choose)
    moved: list[float] | None = None  # behaviours: how far each test window's view took its robot (`moved`)


def predict_split(
    task: Task,
    train: Sequence[Window],
    test: Sequence[Window],
    goal_x: float,
    length: float,
    width: float,
    share: float | None = None,
    peers: bool = True,
) -> SplitAnswers:
    """Every model trained on `train`, and its answers on `test`; without peers, the chain and the floor only."""
    examples = [(task.view(w, share), w.label) for w in train]
    views = [task.view(w, share) for w in test]
    out: dict[str, list[str]] = {}
    chain = fit_model("markov_chain", task.name, examples, goal_x, length, width)
    answers = [chain.classify(v) for v in views]
    out["markov_chain"] = [a for a, _ in answers]
    chosen = None
    product: Model = chain
    if peers:
        name, chosen = choose(task, train, goal_x, length, width)
        product = fit_model(name, task.name, examples, goal_x, length, width, chosen)
    said = [answer(product, v) for v in views]
    out["touchline"] = [a for a, _, _ in said]
    if task.name != "role":
        thesis = chain_for(task.name, goal_x, length, width, THESIS_CHAIN).fit(examples)
        out["markov_chain_thesis"] = [thesis.classify(v)[0] for v in views]
        floor = naive(goal_x)
    else:
        floor = nearest_mean_position(examples)
        if {label for _, label in examples} == {GOALKEEPER, FIELD_PLAYER}:
            out["goal_distance"] = list(map(goal_distance(examples, goal_x), views))
    out["naive_floor"] = list(map(floor, views))
    for name, make in _peers(task.name, goal_x) if peers else []:
        peer = make().fit(examples)
        out[name] = [peer.predict(v) for v in views]
    margins = [m for _, m in answers if np.isfinite(m)]
    moves = [moved(v, goal_x) for v in views] if peers and task.name != "role" else None
    return SplitAnswers(out, margins, chain.margin, [k for _, k, _ in said], [c for _, _, c in said], chosen, moves)


# --- metrics ----------------------------------------------------------------------------------------

MOVED_MM = (150.0, 300.0, 600.0)  # the edges of the bands `by_movement` reports


def moved(view: Track, goal_x: float) -> float:
    """How far what is seen took the robot towards or away from a goal: the larger change of its distances to the
    two goals over the view, in mm (the measure the label reads over the whole window)."""
    s = states(view, goal_x)
    return float(np.abs(s[-1, [0, 2]] - s[0, [0, 2]]).max())


def by_movement(
    truth: Sequence[str],
    moves: Sequence[float],
    answers: dict[str, list[str]],
    likeliest: Sequence[str],
    confidence: Sequence[float],
    classes: Sequence[str],
) -> list[dict]:
    """The product and the floor on the test windows in bands of how far the robot moved in what was seen
    (`moved`): where it hardly moved, what it does after the view decides the window's label, and the view cannot
    tell it. Per band and model, how many windows it gave each answer and how many of those were right; and the
    product's mean confidence against how often its likeliest answer was right."""
    out = []
    for low, high in itertools.pairwise((0.0, *MOVED_MM, math.inf)):
        at = [i for i, m in enumerate(moves) if low <= m < high]
        if not at:
            continue
        models = {}
        for name in ("touchline", "naive_floor"):
            said = [answers[name][i] for i in at]
            models[name] = {
                c: {
                    "said": sum(a == c for a in said),
                    "right": sum(a == c == truth[i] for a, i in zip(said, at, strict=True)),
                }
                for c in classes
            } | {"undecided": sum(a == UNDECIDED for a in said)}
        out.append(
            {
                "low": low,
                "high": None if math.isinf(high) else high,
                "windows": len(at),
                "share": len(at) / len(truth),
                "models": models,
                "confidence": float(np.mean([confidence[i] for i in at])),
                "right": float(np.mean([likeliest[i] == truth[i] for i in at])),
            }
        )
    return out


def _all_metrics(truth: Sequence[str], predictions: dict[str, list[str]], classes: Sequence[str]) -> dict:
    return {name: metrics(truth, p, classes) for name, p in predictions.items()}


# --- the run ----------------------------------------------------------------------------------------


def run(
    task_name: str,
    windows: Sequence[Window],
    goal_x: float,
    length: float,
    width: float,
    test: Sequence[Window] | None = None,
    folds: int = 5,
    curve: bool = True,
    progress: Callable[[str], None] = lambda _: None,
    by_time: bool = False,
) -> dict:
    """The whole evaluation of one task as one JSON-able report; `by_time` adds the split by time (the windows
    are of one half)."""
    task = TASKS[task_name]
    windows = task.usable(windows)
    test = None if test is None else task.usable(test)
    every = list(windows) + list(test or [])
    classes = classes_of(every)
    report: dict[str, Any] = {
        "task": task_name,
        "classes": classes,
        "windows": len(every),
        "players": len({w.agent for w in every}),
        "labels": dict(Counter(w.label for w in every)),
        "chain": {k: list(v) if isinstance(v, tuple) else v for k, v in CHAINS[task_name].items()},
        "undecided_share_in_training": UNDECIDED_SHARE,
        "splits": {},
    }
    if task_name == "recognise":
        report["thesis"] = THESIS
    if test is not None:
        progress("train/test")
        report["splits"]["train/test"] = _split(task, windows, test, classes, goal_x, length, width, curve)
        headline = "train/test"
    else:
        progress("80/20 by player")
        report["splits"]["80/20 by player"] = _split(task, *robot_split(windows), classes, goal_x, length, width, curve)
        headline = f"{folds}-fold by player"
        truth: list[str] = []
        pooled: dict[str, list[str]] = {}
        per_fold: dict[str, list[float]] = {}
        margins: list[float] = []
        thresholds: list[float] = []
        likeliest: list[str] = []
        confidence: list[float] = []
        chosen: list[dict | None] = []
        moves: list[float] = []
        for i, (tr, te) in enumerate(robot_folds(windows, folds)):
            progress(f"fold {i + 1}/{folds}")
            found = predict_split(task, tr, te, goal_x, length, width)
            truth += [w.label for w in te]
            margins += found.margins
            thresholds.append(found.undecided_below)
            likeliest += found.likeliest
            confidence += found.confidence
            chosen.append(found.chosen)
            moves += found.moved or []
            for name, p in found.answers.items():
                pooled.setdefault(name, []).extend(p)
                per_fold.setdefault(name, []).append(metrics([w.label for w in te], p, classes)["macro_f1"])
        report["splits"][headline] = {
            "models": _all_metrics(truth, pooled, classes),
            "margins": margins,
            "calibration": calibration(truth, likeliest, confidence),
            "undecided_below": float(np.median(thresholds)),
            "per_fold_macro_f1": per_fold,
            "folds": folds,
            "chosen": chosen,
        }
        if task_name != "role":
            report["splits"][headline]["by_movement"] = by_movement(
                truth, moves, pooled, likeliest, confidence, classes
            )
    if by_time:
        progress(TIME_SPLIT)
        report["splits"][TIME_SPLIT] = _split(task, *time_split(windows), classes, goal_x, length, width, False)
    report["headline"] = headline
    report["goals"] = [
        {**g, "split": name}
        for name, split in report["splits"].items()
        if name in (headline, TIME_SPLIT)
        for g in goals(task_name, classes, split["models"], split["calibration"]["ece"])
    ]
    return report


def _split(task: Task, train, test, classes, goal_x, length, width, curve: bool) -> dict:
    found = predict_split(task, train, test, goal_x, length, width)
    truth = [w.label for w in test]
    out: dict[str, Any] = {
        "models": _all_metrics(truth, found.answers, classes),
        "margins": found.margins,
        "undecided_below": found.undecided_below,
        "calibration": calibration(truth, found.likeliest, found.confidence),
        "chosen": found.chosen,
        "train_players": sorted({w.agent for w in train}),
        "test_players": sorted({w.agent for w in test}),
    }
    if found.moved is not None:
        out["by_movement"] = by_movement(truth, found.moved, found.answers, found.likeliest, found.confidence, classes)
    if curve:
        out["seen_curve"] = []
        for share in task.curve:
            at = predict_split(task, train, test, goal_x, length, width, share=share, peers=False).answers
            row: dict[str, Any] = {"share": share}
            for name in ("markov_chain", "naive_floor"):
                m = metrics(truth, at[name], classes)
                row[name] = {
                    "precision": {c: v["precision"] for c, v in m["classes"].items()},
                    "macro_f1": m["macro_f1"],
                    "undecided": m["undecided"],
                }
            out["seen_curve"].append(row)
    return out


def goals(task: str, classes: Sequence[str], models: dict, ece: float) -> list[dict]:
    """The issue's goals for the task, each with the value reached and whether it is met; `ece` is the expected
    calibration error of the product's confidence. The peers are every model but the product and the Touchline
    chain (one of the product's candidates: when chosen, its answers are the product's)."""
    chain = models["touchline"]
    out = []

    def goal(what: str, value: float, target: float, at_least: bool = True, strictly: bool = False) -> None:
        rule = (">" if strictly else ">=") if at_least else "<="
        met = {">": value > target, ">=": value >= target, "<=": value <= target}[rule]
        out.append({"what": what, "value": value, "target": target, "rule": rule, "met": met})

    best_peer = max((m["macro_f1"], name) for name, m in models.items() if name not in ("touchline", "markov_chain"))
    if task in ("recognise", "anticipate"):
        floor_p = 0.95 if task == "recognise" else 0.85
        for c in classes:
            goal(f"{c} precision", chain["classes"][c]["precision"], floor_p)
        goal("macro-F1", chain["macro_f1"], 0.94 if task == "recognise" else 0.82)
        goal(f"macro-F1 ahead of every peer (best: {best_peer[1]})", chain["macro_f1"], best_peer[0], strictly=True)
    elif set(classes) == {GOALKEEPER, FIELD_PLAYER}:
        gk = chain["classes"][GOALKEEPER]
        goal("goalkeeper recall", gk["recall"], 0.95)
        goal("goalkeeper precision", gk["precision"], 0.95)
    else:
        goal(f"macro-F1 ahead of every peer by 0.02 (best: {best_peer[1]})", chain["macro_f1"], best_peer[0] + 0.02)
    goal("undecided share", chain["undecided"], 0.10, at_least=False)
    goal("calibration error (ECE) of the confidence", ece, 0.05, at_least=False)
    return out
