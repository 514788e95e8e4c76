"""The product's model of recognition, chosen on the training windows only (`choose`), from the candidates simplest
first: the keeper rule (webapp.recognition.keeper; the goalkeeper question only), the window regression, the
Touchline chain, the chain with window features (webapp.recognition.stacked); a candidate replaces a simpler one
where it lowers the log loss on inner splits of the training windows by players by at least 5 %. Also what the
choice and the offline report share: the tasks, the splits by player and by time, the models' settings.

Tasks:
- recognise: the first 3 s of a 10-s GoToOppGoal / GoToOwnGoal window (the plan is named before it is done);
- anticipate: the 5 s before such a window, the ball as the robot saw it included (where will it go next?);
- role: a window of a player's track (a minute of a robot's, 30 s of broadcast tracking); the player's role.
"""

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.special import log_softmax

from webapp.recognition.features import kind_of, kinds_of
from webapp.recognition.keeper import KeeperRule
from webapp.recognition.labels import FIELD_PLAYER, GOALKEEPER, OPP, OWN, Window
from webapp.recognition.metrics import metrics
from webapp.recognition.model import Grid, MarkovChainClassifier, belief_needed, best_weight
from webapp.recognition.stacked import (
    PENALTIES,
    C,
    ChainWithFeatures,
    WindowRegression,
    best_temperature,
    tempered,
)
from webapp.recognition.tracks import STEP, Track

SEEN_S = 3.0  # recognise: the classifier sees the window's first 3 s
# Each model's undecided rule is set so that this share of its training windows is undecided: it abstains on the
# closest calls only, as a close call named anyway is a coin toss the coach should not act on (thesis 5.6), while
# every abstention is a window whose plan goes unnamed.
UNDECIDED_SHARE = 0.02

# The product's chain per task (chosen on the first half by k-fold by robot; see docs/recognition.md) and the thesis's.
CHAINS = {
    "recognise": {"grid": (4, 2), "angles": False, "shrinkage": 300.0},
    "anticipate": {"grid": (4, 2), "angles": False, "shrinkage": 1000.0, "context": ("ball",)},
    "role": {"grid": (6, 4), "use_actions": False, "use_occupancy": True, "context": ("team",), "var_floor": 0.3},
}
THESIS_CHAIN = {"grid": (4, 2), "angles": True, "shrinkage": 0.0}


@dataclass(frozen=True)
class Task:
    name: str
    default_share: float  # of the view the classifier sees by default
    curve: tuple[float, ...]  # shares for the precision-against-seen curve

    def view(self, w: Window, share: float | None = None) -> Track:
        """What the classifier sees of a window: the same track each time it is asked, so that what is worked out
        from it is worked out once over all the splits and models of an evaluation."""
        share = self.default_share if share is None else share
        if self.name == "anticipate":
            if w.before is None:
                raise ValueError(f"window {w.agent}@{w.start} has nothing before it to anticipate from")
            n = len(w.before)
            k = max(3, round(share * (n - 1)) + 1)
            return w.before.derived(("view", n - k, n), lambda tr: tr.slice(n - k, n))  # the newest part of the 5 s
        k = max(3, round(share * (len(w.track) - 1)) + 1)
        return w.track.derived(("view", 0, k), lambda tr: tr.slice(0, k))

    def usable(self, windows: Sequence[Window]) -> list[Window]:
        return [w for w in windows if w.before is not None] if self.name == "anticipate" else list(windows)


TASKS = {
    "recognise": Task("recognise", SEEN_S / 10.0, (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0)),
    "anticipate": Task("anticipate", 1.0, (0.2, 0.4, 0.6, 0.8, 1.0)),
    "role": Task("role", 1.0, (0.1, 0.2, 0.4, 0.7, 1.0)),
}


# --- splits -----------------------------------------------------------------------------------------


def _kind_of(windows: Sequence[Window]) -> dict[str, str]:
    """Each player's commonest label: its kind, for stratifying."""
    counts: dict[str, Counter] = {}
    for w in windows:
        counts.setdefault(w.agent, Counter())[w.label] += 1
    return {a: c.most_common(1)[0][0] for a, c in counts.items()}


def _players_in_order(label: dict[str, str], seed: int) -> list[str]:
    """Players shuffled, then grouped by kind so that every split and fold gets its share of each kind of player
    (two goalkeepers among fourteen robots must not land in one fold)."""
    shuffled = list(np.random.default_rng(seed).permutation(sorted(label)))
    return sorted(shuffled, key=lambda a: label[a])  # stable: shuffled within each kind


def robot_split(windows: Sequence[Window], test_share: float = 0.2, seed: int = 0) -> tuple[list[Window], list[Window]]:
    """`test_share` of the players of each kind (at least one of every kind that has two) held out."""
    label = _kind_of(windows)
    order = _players_in_order(label, seed)
    test: set[str] = set()
    for kind in sorted(set(label.values())):
        group = [a for a in order if label[a] == kind]
        n = round(test_share * len(group)) or (1 if len(group) >= 2 else 0)
        test.update(group[:n])
    test = test or {order[0]}
    return [w for w in windows if w.agent not in test], [w for w in windows if w.agent in test]


def robot_folds(windows: Sequence[Window], k: int = 5, seed: int = 0) -> list[tuple[list[Window], list[Window]]]:
    order = _players_in_order(_kind_of(windows), seed)
    groups = [set(order[i::k]) for i in range(k)]
    return [([w for w in windows if w.agent not in g], [w for w in windows if w.agent in g]) for g in groups if g]


def _extent(w: Window) -> tuple[float, float]:
    """The match time a window's model reads: from the part before it (anticipate) to its end."""
    first = w.before.t[0] if w.before is not None else w.track.t[0]
    return float(first), float(w.track.t[-1])


def time_split(windows: Sequence[Window], train_share: float = 0.6) -> tuple[list[Window], list[Window]]:
    """Train on the windows wholly in the first `train_share` of the time the windows span, test on those wholly
    after it; a window across the cut is in neither (its samples would be on both sides)."""
    spans = [_extent(w) for w in windows]
    start, end = min(a for a, _ in spans), max(b for _, b in spans)
    cut = start + train_share * (end - start)
    train = [w for w, (_, b) in zip(windows, spans, strict=True) if b <= cut]
    test = [w for w, (a, _) in zip(windows, spans, strict=True) if a >= cut]
    return train, test


# --- models -----------------------------------------------------------------------------------------


def chain_for(
    task: str, goal_x: float, length: float, width: float, config: dict | None = None
) -> MarkovChainClassifier:
    c = dict(CHAINS[task] if config is None else config)
    nx, ny = c.pop("grid")
    if "context" in c:
        c["context"] = tuple(c["context"])
    return MarkovChainClassifier(goal_x, Grid(nx, ny, length, width), **c)


def calibrate_margin(model: MarkovChainClassifier, tracks: Sequence[Track], share: float) -> float:
    """The margin below which `share` of the training windows would be undecided."""
    margins = [m for m in (model.classify(t)[1] for t in tracks) if np.isfinite(m)]
    model.margin = float(np.quantile(margins, share)) if margins and share > 0 else 0.0
    return model.margin


# --- the product's model ------------------------------------------------------------------------------

Model = KeeperRule | MarkovChainClassifier | WindowRegression
CANDIDATES = ("keeper_rule", "window_regression", "markov_chain", "chain_with_features")  # fewest weights first
INNER_FOLDS = 3
CLEAR_GAIN = 0.05  # the share of the held-out log loss of the model chosen so far a more complex one must save
TIME_SPLIT = "first 60 % / last 40 % of the half"
BY_TIME = "a split by time (a class has one player)"  # how the choice splits when it cannot split by player
APPLIES = {"keeper_rule": KeeperRule.applies}  # the candidates that answer some questions only
REGRESSIONS = ("window_regression", "chain_with_features")


def settings_of(name: str, task: str) -> list[dict]:
    """What `choose` tries of a candidate: a regression at each penalty, on each set of features it may read."""
    if name not in REGRESSIONS:
        return [{}]
    return [{"c": c, "kind": kind} for kind in kinds_of(task) for c in PENALTIES]


FEATURES_READ = {
    "heading": "where the robot is heading",
    "heading_play": "where the robot is heading and how lately play began",
}
DESCRIBED = {
    "keeper_rule": "keeper rule",
    "window_regression": "window regression",
    "markov_chain": "Touchline chain",
    "chain_with_features": "chain with window features",
}


def fit_model(
    name: str,
    task: str,
    examples: list[tuple[Track, str]],
    goal_x: float,
    length: float,
    width: float,
    settings: dict | None = None,
) -> Model:
    """A candidate trained on the examples, its undecided rule set on them (thesis 5.6: abstain on a close call).
    `settings` are what `choose` set on held-out windows: the regression's penalty `c`, the `temperature` of either
    candidate's beliefs (else the chain's is fitted on its training windows) and the `min_belief` of its undecided
    rule (else set on its training windows)."""
    settings = settings or {}
    tracks = [t for t, _ in examples]
    share = UNDECIDED_SHARE
    model: Model
    if name == "keeper_rule":
        model = KeeperRule(goal_x, Grid(1, 1, length, width)).fit(examples)
    elif name == "markov_chain":
        chain = chain_for(task, goal_x, length, width).fit(examples)
        calibrate_margin(chain, tracks, share)
        if "temperature" in settings:
            chain.temperature = settings["temperature"]
        else:
            chain.fit_temperature(examples)
        model = chain
    elif name in REGRESSIONS:
        chain = chain_for(task, goal_x, length, width)
        if name == "chain_with_features":
            model = ChainWithFeatures.around(chain, settings.get("kind", kind_of(task)), settings.get("c", C))
        else:
            model = WindowRegression(goal_x, chain.grid, settings.get("kind", kind_of(task)), settings.get("c", C))
        model.fit(examples)
        model.belief_temperature = settings.get("temperature", model.belief_temperature)
    else:
        raise ValueError(f"model: unknown candidate {name!r} (known: {', '.join(CANDIDATES)})")
    if "min_belief" in settings:
        model.min_belief = settings["min_belief"]
    else:
        model.calibrate_belief(tracks, share, round(SEEN_S / STEP) if task != "role" else None)
    return model


def answer(model: Model, view: Track) -> tuple[str, str, float]:
    """A model's answer to a window by the rule the product answers by (`decide`, on the whole view), the likeliest
    behaviour (the answer, unless undecided) and the belief in it: the confidence the coach's page shows."""
    said, confidence, post = model.decide(view, len(view))
    return said, max(post, key=lambda k: post[k]), confidence


def candidates(classes: Sequence[str]) -> list[str]:
    """The candidates for these classes, simplest first (the keeper rule answers the goalkeeper question only)."""
    return [n for n in CANDIDATES if APPLIES.get(n, lambda _: True)(set(classes))]


def kept_by_time(names: Sequence[str]) -> str:
    """The candidate kept where the inner split is by time, which cannot choose between models as it holds out no
    new player: the model the thesis proposes, the chain, or the keeper rule where it answers (the society's one
    goalkeeper per team), not a regression whose weights only a choice on other players could justify."""
    return next((n for n in names if n not in REGRESSIONS), names[0])


def inner_splits(train: Sequence[Window]) -> tuple[str, list[tuple[list[Window], list[Window]]]]:
    """How the training windows are split to choose a model: k folds by player, k at most INNER_FOLDS and at most
    the fewest players of a class (each class keeps a player to learn from in every fold); by time when a class
    has one player only (the first 60 % of their time against the rest), a split of the same players that cannot
    show how a model carries over to new ones."""
    players: dict[str, set[str]] = {}
    for w in train:
        players.setdefault(w.label, set()).add(w.agent)
    k = min(INNER_FOLDS, *(len(p) for p in players.values()))
    if k >= 2:
        return f"{k} folds by player", robot_folds(train, k, seed=1)
    first, rest = time_split(train)
    return BY_TIME, [(first, rest)] if first and rest else []


def choose(task: Task, train: Sequence[Window], goal_x: float, length: float, width: float) -> tuple[str, dict]:
    """Which candidate the product is, chosen on `inner_splits` of the training windows, and the figures it was
    chosen on. The score is the mean log loss of the true answer under each candidate's beliefs on the held-out
    windows (a proper score of the whole belief, steadier on few windows than a count of right answers). Going
    through the candidates simplest first, one replaces the one chosen so far where it lowers that score by at
    least CLEAR_GAIN: a close call keeps the simpler model. The regression's penalty is chosen on the same windows
    (of PENALTIES, the lowest score), and it runs in the comparison at that penalty. Held-out windows of the same
    players (the split by time) cannot show how a model carries over to new players, which is what the product
    meets: there the thesis's model is kept (`kept_by_time`). The chosen model's temperature and undecided rule
    are then set on the held-out windows."""
    how, splits = inner_splits(train)
    classes = classes_of(train)
    names = candidates(classes)
    tried = [(n, settings) for n in names for settings in settings_of(n, task.name)]
    truth: list[str] = []
    said: list[list[str]] = [[] for _ in tried]
    loss: list[list[float]] = [[] for _ in tried]
    # what each candidate's temperature is fitted on: the chain's log-likelihoods and priors of the held-out
    # windows, the regression's beliefs in them (behaviours in sorted order, the same in every fold)
    chain_rows: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    held: list[list[list[float]]] = [[] for _ in tried]
    held_truth: list[list[int]] = [[] for _ in tried]
    for tr, te in splits:
        examples = [(task.view(w), w.label) for w in tr]
        views = [task.view(w) for w in te]
        truth += [w.label for w in te]
        for i, (name, settings) in enumerate(tried):
            model = fit_model(name, task.name, examples, goal_x, length, width, settings)
            decisions = [model.decide(v, len(v)) for v in views]
            said[i] += [d[0] for d in decisions]
            beliefs = [d[2] for d in decisions]
            loss[i] += [-float(np.log(max(b.get(w.label, 0.0), 1e-6))) for b, w in zip(beliefs, te, strict=True)]
            if isinstance(model, MarkovChainClassifier):
                rows = model.temperature_rows([(v, w.label) for v, w in zip(views, te, strict=True)])
                if rows is not None:
                    chain_rows.append(rows)
            elif isinstance(model, WindowRegression):
                held[i] += [[b[k] for k in model.labels] for b in beliefs]
                held_truth[i] += [model.labels.index(w.label) for w in te]
    if not truth:
        return names[0], {"chosen": names[0], "why": f"{DESCRIBED[names[0]]}: too few windows to compare"}
    mean_loss = [float(np.mean(x)) for x in loss]
    best = {n: min((i for i, (m, _) in enumerate(tried) if m == n), key=lambda i: mean_loss[i]) for n in names}
    scores = {n: round(metrics(truth, said[best[n]], classes)["macro_f1"], 4) for n in names}
    losses = {n: round(mean_loss[best[n]], 4) for n in names}
    chosen = kept_by_time(names) if how == BY_TIME else names[0]
    for n in names[1:] if how != BY_TIME else []:
        if losses[chosen] > 0 and 1 - losses[n] / losses[chosen] >= CLEAR_GAIN:
            chosen = n
    gain = 1 - losses[chosen] / losses[names[0]] if losses[names[0]] > 0 else 0.0
    order = sorted(names, key=lambda n: n != chosen)
    # the chosen model's beliefs made as sure as it is right on windows it has not seen (beliefs on a model's own
    # training windows are surer): the temperature with the lowest held-out log loss, and the undecided rule read
    # off the held-out beliefs under it; the keeper rule's beliefs are already shares of right answers
    fitted: dict[str, Any] = dict(tried[best[chosen]][1])
    tops: np.ndarray | None = None
    if chosen == "markov_chain" and chain_rows:
        ll, prior, truth_at = (np.concatenate(part) for part in zip(*chain_rows, strict=True))
        fitted["temperature"] = best_weight(ll, prior, truth_at)
        tops = np.exp(log_softmax(fitted["temperature"] * (ll + prior), axis=1)).max(axis=1)
    elif chosen in REGRESSIONS and held[best[chosen]]:
        held_beliefs = np.array(held[best[chosen]])
        fitted["temperature"] = best_temperature(held_beliefs, np.array(held_truth[best[chosen]]))
        tops = tempered(held_beliefs, fitted["temperature"]).max(axis=1)
    if tops is not None:
        fitted["min_belief"] = belief_needed(list(tops), UNDECIDED_SHARE, len(classes))
    where = (
        f"; the temperature of its beliefs, fitted on those held-out windows: {fitted['temperature']:.3g}"
        if "temperature" in fitted
        else ""
    )
    if "c" in fitted:
        where += f"; its penalty, chosen on them: C = {fitted['c']:g}"
    if len(kinds_of(task.name)) > 1 and "kind" in fitted:
        where += f"; what it reads, chosen on them: {FEATURES_READ[fitted['kind']]}"
    if how == BY_TIME:
        rule = "the thesis's model kept, as held-out windows of the same players cannot show how a model carries over"
    elif chosen == names[0]:
        rule = f"no other saves the {100 * CLEAR_GAIN:.0f} % of its log loss needed to replace it"
    else:
        rule = (
            f"it saves {100 * gain:.0f} % of the {DESCRIBED[names[0]]}'s log loss"
            f" ({100 * CLEAR_GAIN:.0f} % needed at each step)"
        )
    return chosen, {
        "chosen": chosen,
        "split": how,
        **fitted,
        "log_loss": losses,
        "gain": round(gain, 4),
        "macro_f1": scores,
        "why": f"{DESCRIBED[chosen]}: log loss "
        + " against ".join(f"{losses[n]:.3f} ({DESCRIBED[n]})" for n in order)
        + f": {rule}; macro-F1 "
        + " against ".join(f"{scores[n]:.3f}" for n in order)
        + f"; over {how} of the {len(train)} training windows"
        + where,
    }


def classes_of(windows: Sequence[Window]) -> list[str]:
    found = {w.label for w in windows}
    order = [OWN, OPP, GOALKEEPER, "defender", "midfielder", "attacker", FIELD_PLAYER]
    return [c for c in order if c in found] + sorted(found - set(order))
