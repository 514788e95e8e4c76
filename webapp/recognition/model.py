"""The parameterized Markov chain of thesis 5.4-5.5, with what 5.6 asks for.

Per behaviour, the field is cut into grid cells (4 x 2 by default); per cell a diagonal Gaussian of the action
vectors seen from states in that cell, and a field-wide Gaussian for cells with too little data. A trajectory's
log-likelihood under a behaviour is the sum of its transitions' log densities; Bayes' rule with priors decides,
and a margin below a threshold answers "undecided". An optional occupancy term scores where on the field the
behaviour is. Online beliefs: the posterior over behaviours over a sliding window of the newest transitions.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from webapp.recognition.tracks import Track, actions, states

UNDECIDED = "undecided"
MIN_VAR = 1e-3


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


@dataclass
class MarkovChainClassifier:
    goal_x: float
    grid: Grid
    min_samples: int = 5
    use_priors: bool = True
    use_occupancy: bool = False
    margin: float = 0.0  # log-likelihood margin below which the answer is "undecided"
    behaviours: dict[str, BehaviourModel] = field(default_factory=dict)
    log_prior: dict[str, float] = field(default_factory=dict)

    def _prepare(self, track: Track) -> tuple[np.ndarray, np.ndarray]:
        s = states(track, self.goal_x)
        return actions(s), self.grid.cell(track.x[:-1], track.y[:-1])

    def fit(self, examples: list[tuple[Track, str]]) -> MarkovChainClassifier:
        by_label: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {}
        for track, label in examples:
            if len(track) >= 2:
                by_label.setdefault(label, []).append(self._prepare(track))
        total = sum(len(v) for v in by_label.values())
        for label, parts in by_label.items():
            a = np.concatenate([p[0] for p in parts])
            c = np.concatenate([p[1] for p in parts])
            mean_all, var_all = a.mean(axis=0), np.maximum(a.var(axis=0), MIN_VAR)
            mean = np.tile(mean_all, (self.grid.cells, 1))
            var = np.tile(var_all, (self.grid.cells, 1))
            fallback = np.ones(self.grid.cells, dtype=bool)
            counts = np.bincount(c, minlength=self.grid.cells)
            for g in np.flatnonzero(counts >= self.min_samples):
                rows = a[c == g]
                mean[g], var[g], fallback[g] = rows.mean(axis=0), np.maximum(rows.var(axis=0), MIN_VAR), False
            occupancy = np.log((counts + 1) / (counts.sum() + self.grid.cells))
            self.behaviours[label] = BehaviourModel(mean, var, fallback, occupancy, len(a))
            self.log_prior[label] = float(np.log(len(parts) / total))
        return self

    def transition_loglik(self, track: Track) -> dict[str, np.ndarray]:
        """Per behaviour, the log density of each transition of the track."""
        a, c = self._prepare(track)
        out = {}
        for label, m in self.behaviours.items():
            mu, var = m.mean[c], m.var[c]
            ll = -0.5 * (np.log(2 * np.pi * var) + (a - mu) ** 2 / var).sum(axis=1)
            if self.use_occupancy:
                ll = ll + m.occupancy[c]
            out[label] = ll
        return out

    def scores(self, track: Track) -> dict[str, float]:
        ll = self.transition_loglik(track)
        return {label: float(v.sum()) + (self.log_prior[label] if self.use_priors else 0.0) for label, v in ll.items()}

    def classify(self, track: Track) -> tuple[str, float]:
        """The behaviour by Bayes' rule, or "undecided" when the margin is below the threshold; and the margin."""
        ranked = sorted(self.scores(track).items(), key=lambda kv: kv[1], reverse=True)
        margin = ranked[0][1] - ranked[1][1] if len(ranked) > 1 else float("inf")
        return (ranked[0][0] if margin >= self.margin else UNDECIDED), margin

    def beliefs(self, track: Track, window: int = 10) -> dict[str, float]:
        """The posterior over behaviours from the newest `window` transitions (online, 5.6)."""
        ll = self.transition_loglik(track)
        total = {k: float(v[-window:].sum()) + (self.log_prior[k] if self.use_priors else 0.0) for k, v in ll.items()}
        top = max(total.values())
        z = sum(np.exp(v - top) for v in total.values())
        return {k: float(np.exp(v - top) / z) for k, v in total.items()}


def to_dict(model: MarkovChainClassifier) -> dict:
    return {
        "goal_x": model.goal_x,
        "grid": {"nx": model.grid.nx, "ny": model.grid.ny, "length": model.grid.length, "width": model.grid.width},
        "min_samples": model.min_samples, "use_priors": model.use_priors, "use_occupancy": model.use_occupancy,
        "margin": model.margin, "log_prior": model.log_prior,
        "behaviours": {k: {"mean": m.mean.tolist(), "var": m.var.tolist(), "fallback": m.fallback.tolist(),
                           "occupancy": m.occupancy.tolist(), "samples": m.samples} for k, m in model.behaviours.items()},
    }


def from_dict(data: dict) -> MarkovChainClassifier:
    model = MarkovChainClassifier(data["goal_x"], Grid(**data["grid"]), data["min_samples"], data["use_priors"],
                                  data["use_occupancy"], data["margin"])
    model.log_prior = dict(data["log_prior"])
    for k, m in data["behaviours"].items():
        model.behaviours[k] = BehaviourModel(np.array(m["mean"]), np.array(m["var"]), np.array(m["fallback"], dtype=bool),
                                             np.array(m["occupancy"]), m["samples"])
    return model
