"""The parameterized Markov chain of thesis 5.4-5.5, with what 5.6 asks for.

Per behaviour, the field is cut into grid cells (4 x 2 by default); per cell a diagonal Gaussian of the action
vectors seen from states in that cell, and a field-wide Gaussian for cells with too little data. A trajectory's
log-likelihood under a behaviour is the sum of its transitions' log densities; Bayes' rule with priors decides,
and a margin below a threshold answers "undecided". An optional occupancy term scores where on the field the
behaviour is. Optional context terms score, per cell, the states the actions start from: "heading" (the
cosine and sine of the relative angle to each goal: a robot on its way faces where it goes) and "ball" (the ball
as the robot saw it, relative to the robot on the field; states without a recent sighting add nothing) and
"team" (where the player is among its team-mates: webapp.recognition.team).
Online beliefs: the posterior over behaviours over a sliding window of the newest transitions.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.special import log_softmax

from webapp.recognition.tracks import Track, actions, states

UNDECIDED = "undecided"
MIN_VAR = 1e-3
CONTEXTS = ("heading", "ball", "team")
WEIGHTS = np.geomspace(1e-3, 1.0, 31)  # the temperatures fit_temperature chooses from


def context_features(track: Track, state: np.ndarray, kinds: tuple[str, ...]) -> np.ndarray:
    """(n - 1, k): the context of each transition's starting state; nan where it is unknown."""
    cols = []
    if "heading" in kinds:
        for a in (state[:-1, 1], state[:-1, 3]):
            cols += [np.cos(a), np.sin(a)]
    if "ball" in kinds:
        ball = track.ball if track.ball is not None else np.full((len(track), 2), np.nan)
        cols += [ball[:-1, 0] - track.x[:-1], ball[:-1, 1] - track.y[:-1]]
    if "team" in kinds:
        team = track.team if track.team is not None else np.full((len(track), 3), np.nan)
        cols += [team[:-1, k] for k in range(3)]  # where it is among them; not how near the nearest comes
    return np.column_stack(cols) if cols else np.empty((len(track) - 1, 0))


@dataclass
class Grid:
    nx: int
    ny: int
    length: float
    width: float

    def cell(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        i = np.clip(((np.asarray(x) + self.length / 2) / self.length * self.nx).astype(int), 0, self.nx - 1)
        j = np.clip(((np.asarray(y) + self.width / 2) / self.width * self.ny).astype(int), 0, self.ny - 1)
        return i * self.ny + j

    @property
    def cells(self) -> int:
        return self.nx * self.ny


@dataclass
class BehaviourModel:
    mean: np.ndarray  # (cells, 4)
    var: np.ndarray  # (cells, 4)
    fallback: np.ndarray  # (cells,) bool: the field-wide Gaussian stands in
    occupancy: np.ndarray  # (cells,) log p(cell | behaviour)
    samples: int
    context_mean: np.ndarray | None = None  # (cells, k)
    context_var: np.ndarray | None = None  # (cells, k)


@dataclass
class MarkovChainClassifier:
    goal_x: float
    grid: Grid
    min_samples: int = 5
    use_priors: bool = True
    use_occupancy: bool = False
    margin: float = 0.0  # log-likelihood margin below which the answer is "undecided"
    context: tuple[str, ...] = ()  # of CONTEXTS
    shrinkage: float = 0.0  # pseudo-samples of the field-wide Gaussian added to each cell's
    angles: bool = True  # the relative angle changes are part of the action vector (the thesis's 4-d actions)
    use_actions: bool = True  # score the actions (off: the occupancy and context terms alone decide)
    # no behaviour's variance below this share of the variance over all behaviours: a behaviour learnt from one
    # player (a goalkeeper who hardly moves) must not rule out another who plays it differently
    var_floor: float = 0.0
    # the beliefs weigh the log posterior (summed log-likelihood and log prior) by this: transitions are not
    # independent (smoothing, overlapping moves), so the raw posterior is far too sure of itself; weighing the
    # prior too keeps the likeliest behaviour the one Bayes' rule names. fit_temperature sets it on training windows
    temperature: float = 1.0
    # the online answer's one rule: the likeliest behaviour when its calibrated belief reaches this, else
    # "undecided"; the confidence shown is that same belief (calibrate_belief sets it on the training windows)
    min_belief: float = 0.5
    behaviours: dict[str, BehaviourModel] = field(default_factory=dict)
    log_prior: dict[str, float] = field(default_factory=dict)

    def _prepare(self, track: Track) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The actions, the cell each is made in and its context terms: what the chain reads of a track, the same
        for every chain of this field and these terms."""
        g = self.grid
        key = ("chain", self.goal_x, g.nx, g.ny, g.length, g.width, self.angles, tuple(self.context))
        return track.derived(key, self._prepare_afresh)

    def _prepare_afresh(self, track: Track) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        s = states(track, self.goal_x)
        a = actions(s)
        return (
            (a if self.angles else a[:, [0, 2]]),
            self.grid.cell(track.x[:-1], track.y[:-1]),
            context_features(track, s, self.context),
        )

    def fit(self, examples: list[tuple[Track, str]]) -> MarkovChainClassifier:
        unknown = set(self.context) - set(CONTEXTS)
        if unknown:
            raise ValueError(f"context: unknown terms {sorted(unknown)} (known: {', '.join(CONTEXTS)})")
        by_label: dict[str, list[tuple[np.ndarray, np.ndarray, np.ndarray]]] = {}
        for track, label in examples:
            if len(track) >= 2:
                by_label.setdefault(label, []).append(self._prepare(track))
        total = sum(len(v) for v in by_label.values())
        pooled = [np.concatenate([p[k] for parts in by_label.values() for p in parts]) for k in (0, 2)]
        floor_a, floor_z = (
            self.var_floor * np.nan_to_num(np.nanvar(v, axis=0)) if len(v) and v.shape[1] else 0.0 for v in pooled
        )
        for label, parts in by_label.items():
            a, c, z = (np.concatenate([p[k] for p in parts]) for k in range(3))
            mean, var, fallback = self._cell_gaussians(a, c, floor_a)
            counts = np.bincount(c, minlength=self.grid.cells)
            occupancy = np.log((counts + 1) / (counts.sum() + self.grid.cells))
            model = BehaviourModel(mean, var, fallback, occupancy, len(a))
            if z.shape[1]:
                model.context_mean, model.context_var, _ = self._cell_gaussians(z, c, floor_z)
            self.behaviours[label] = model
            self.log_prior[label] = float(np.log(len(parts) / total))
        return self

    def _cell_gaussians(
        self, values: np.ndarray, cells: np.ndarray, floor=0.0
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per cell the mean and variance of each column over its known (finite) values, the field-wide ones
        where a cell has fewer than min_samples; and which cells fell back. No variance goes below `floor`."""
        k = values.shape[1]
        known = np.isfinite(values)
        mean_all = np.array([values[known[:, j], j].mean() if known[:, j].any() else 0.0 for j in range(k)])
        var_all = np.array([values[known[:, j], j].var() if known[:, j].sum() > 1 else 1.0 for j in range(k)])
        mean = np.tile(mean_all, (self.grid.cells, 1))
        var = np.tile(np.maximum(var_all, MIN_VAR), (self.grid.cells, 1))
        fallback = np.ones(self.grid.cells, dtype=bool)
        for g in range(self.grid.cells):
            in_cell = cells == g
            for j in range(k):
                col = values[in_cell & known[:, j], j]
                n = len(col)
                if n >= self.min_samples:
                    # shrunk towards the field-wide Gaussian by `shrinkage` pseudo-samples: a cell seen a
                    # little (or by few robots) is not trusted as much as a cell seen a lot
                    w = n / (n + self.shrinkage)
                    m = w * col.mean() + (1 - w) * mean_all[j]
                    v = w * (col.var() + (col.mean() - m) ** 2) + (1 - w) * (var_all[j] + (mean_all[j] - m) ** 2)
                    mean[g, j], var[g, j] = m, max(v, MIN_VAR)
                    fallback[g] = False
        return mean, np.maximum(var, floor), fallback

    def transition_loglik(self, track: Track) -> dict[str, np.ndarray]:
        """Per behaviour, the log density of each transition of the track."""
        a, c, z = self._prepare(track)
        out = {}
        for label, m in self.behaviours.items():
            ll = _log_density(a, m.mean[c], m.var[c]) if self.use_actions else np.zeros(len(c))
            if self.use_occupancy:
                ll = ll + m.occupancy[c]
            if m.context_mean is not None and m.context_var is not None:
                ll = ll + _log_density(z, m.context_mean[c], m.context_var[c])
            out[label] = ll
        return out

    def scores(self, track: Track) -> dict[str, float]:
        ll = self.transition_loglik(track)
        return {label: float(v.sum()) + (self.log_prior[label] if self.use_priors else 0.0) for label, v in ll.items()}

    def fit_temperature(self, examples: list[tuple[Track, str]]) -> float:
        """The weight of the log-likelihood that makes the beliefs best calibrated on these labelled tracks (the
        lowest mean negative log posterior of the true label), from a fixed grid."""
        rows = self.temperature_rows(examples)
        if rows is None:
            return self.temperature
        self.temperature = best_weight(*rows)
        return self.temperature

    def temperature_rows(self, examples: list[tuple[Track, str]]) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """What the weight is fitted on, per labelled track: the summed log-likelihood of each behaviour (in
        `sorted(behaviours)` order), the log priors the beliefs add, and the true behaviour's place; None for none."""
        labels = sorted(self.behaviours)
        rows = [(self.transition_loglik(t), label) for t, label in examples if len(t) >= 2 and label in self.behaviours]
        if not rows:
            return None
        ll = np.array([[float(r[k].sum()) for k in labels] for r, _ in rows])  # (n, behaviours)
        prior = np.array([self.log_prior[k] if self.use_priors else 0.0 for k in labels])
        truth = np.array([labels.index(label) for _, label in rows])
        return ll, np.broadcast_to(prior, ll.shape), truth

    def classify(self, track: Track) -> tuple[str, float]:
        """The behaviour by Bayes' rule, or "undecided" when the margin is below the threshold; and the margin."""
        ranked = sorted(self.scores(track).items(), key=lambda kv: kv[1], reverse=True)
        margin = ranked[0][1] - ranked[1][1] if len(ranked) > 1 else float("inf")
        return (ranked[0][0] if margin >= self.margin else UNDECIDED), margin

    def decide(self, track: Track, window: int = 10) -> tuple[str, float, dict[str, float]]:
        """The answer, its confidence and the beliefs, by one rule: the calibrated posterior of the newest `window`
        transitions names the likeliest behaviour, which is the answer when its belief reaches `min_belief`;
        an undecided answer's confidence is that of the likeliest, so always below `min_belief`."""
        return decided(self.beliefs(track, window), self.min_belief)

    def calibrate_belief(self, tracks: list[Track], share: float, window: int | None = None) -> float:
        """The belief below which `share` of the training windows would be undecided (at least an even split)."""
        tops = [max(self.beliefs(t, window or len(t)).values()) for t in tracks if len(t) >= 2]
        self.min_belief = belief_needed(tops, share, len(self.behaviours))
        return self.min_belief

    def beliefs(self, track: Track, window: int = 10) -> dict[str, float]:
        """The posterior over behaviours from the newest `window` transitions (online, 5.6)."""
        ll = self.transition_loglik(track)
        total = {
            k: self.temperature * (float(v[-window:].sum()) + (self.log_prior[k] if self.use_priors else 0.0))
            for k, v in ll.items()
        }
        top = max(total.values())
        z = sum(np.exp(v - top) for v in total.values())
        return {k: float(np.exp(v - top) / z) for k, v in total.items()}


def decided(post: dict[str, float], min_belief: float) -> tuple[str, float, dict[str, float]]:
    """The one rule of every model: the likeliest behaviour is the answer when its belief reaches `min_belief`,
    else "undecided"; the confidence is the likeliest's belief either way (so an undecided one's is below it)."""
    top = max(post, key=lambda k: post[k])
    return (top if post[top] >= min_belief else UNDECIDED), post[top], post


def belief_needed(tops: list[float], share: float, labels: int) -> float:
    """The belief below which `share` of these top beliefs fall, and never below an even split of the `labels`
    answers (one in four of four roles: a likeliest role at 0.45 is no close call)."""
    even = 1 / max(labels, 1)
    return max(even, float(np.quantile(tops, share))) if tops and share > 0 else even


def _log_density(values: np.ndarray, mean: np.ndarray, var: np.ndarray) -> np.ndarray:
    """Per row, the diagonal Gaussian log density over the row's known columns (unknown ones add nothing)."""
    terms = -0.5 * (np.log(2 * np.pi * var) + (values - mean) ** 2 / var)
    return np.where(np.isfinite(terms), terms, 0.0).sum(axis=1)


def best_weight(ll: np.ndarray, prior: np.ndarray, truth: np.ndarray) -> float:
    """The weight of WEIGHTS under which the beliefs (weight * (log-likelihood + log prior), per row) give the true
    behaviours the lowest mean negative log posterior."""
    rows = np.arange(len(truth))
    losses = [-float(np.mean(log_softmax(weight * (ll + prior), axis=1)[rows, truth])) for weight in WEIGHTS]
    return float(WEIGHTS[int(np.argmin(losses))])


def to_dict(model: MarkovChainClassifier) -> dict:
    return {
        "goal_x": model.goal_x,
        "grid": {"nx": model.grid.nx, "ny": model.grid.ny, "length": model.grid.length, "width": model.grid.width},
        "min_samples": model.min_samples,
        "use_priors": model.use_priors,
        "use_occupancy": model.use_occupancy,
        "margin": model.margin,
        "log_prior": model.log_prior,
        "context": list(model.context),
        "shrinkage": model.shrinkage,
        "angles": model.angles,
        "use_actions": model.use_actions,
        "var_floor": model.var_floor,
        "temperature": model.temperature,
        "min_belief": model.min_belief,
        "behaviours": {
            k: {
                "mean": m.mean.tolist(),
                "var": m.var.tolist(),
                "fallback": m.fallback.tolist(),
                "occupancy": m.occupancy.tolist(),
                "samples": m.samples,
                "context_mean": None if m.context_mean is None else m.context_mean.tolist(),
                "context_var": None if m.context_var is None else m.context_var.tolist(),
            }
            for k, m in model.behaviours.items()
        },
    }


def from_dict(data: dict) -> MarkovChainClassifier:
    model = MarkovChainClassifier(
        data["goal_x"],
        Grid(**data["grid"]),
        data["min_samples"],
        data["use_priors"],
        data["use_occupancy"],
        data["margin"],
        tuple(data.get("context", ())),
        data.get("shrinkage", 0.0),
        data.get("angles", True),
        data.get("use_actions", True),
        data.get("var_floor", 0.0),
        data.get("temperature", 1.0),
        data.get("min_belief", 0.5),
    )
    model.log_prior = dict(data["log_prior"])
    for k, m in data["behaviours"].items():
        model.behaviours[k] = BehaviourModel(
            np.array(m["mean"]),
            np.array(m["var"]),
            np.array(m["fallback"], dtype=bool),
            np.array(m["occupancy"]),
            m["samples"],
            *(None if m.get(f) is None else np.array(m[f]) for f in ("context_mean", "context_var")),
        )
    return model
