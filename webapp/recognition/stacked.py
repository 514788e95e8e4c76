"""Two regressions on windows, by L2-regularised multinomial logistic regression: the window regression reads a
window's summary numbers (webapp.recognition.features) alone; the chain with window features reads the Markov
chain's per-behaviour log-likelihoods beside them.

The chain scores how each move fits a behaviour in the cell it was made; it cannot see what a whole window shows
at once (a goalkeeper is the one who stays behind all its team-mates for 30 s; a robot faces where it walks and
walks to the ball). The regression weighs what it reads, and its posterior is the belief: one rule gives the answer
and its confidence (the likeliest behaviour when its belief reaches `min_belief`, else "undecided"), as for the
chain.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize

from webapp.recognition.features import depth, window_features
from webapp.recognition.model import Grid, MarkovChainClassifier, belief_needed, decided
from webapp.recognition.model import from_dict as chain_from_dict
from webapp.recognition.model import to_dict as chain_to_dict
from webapp.recognition.tracks import Track

C = 0.1  # the inverse strength of the L2 penalty: the windows overlap, so they are fewer than they look
PENALTIES = (0.1, 1.0)  # the strengths choice.choose tries on held-out windows, C among them
TEMPERATURES = np.geomspace(0.25, 16.0, 49)  # what `best_temperature` chooses from


@dataclass
class WindowRegression:
    """The regression on a window's summary numbers alone."""

    goal_x: float
    grid: Grid  # the field, as the chains have it: the stored model's page and the role answers read it
    kind: str  # of features.KINDS
    c: float = C
    min_belief: float = 0.5
    labels: list[str] = field(default_factory=list)
    centre: np.ndarray = field(default_factory=lambda: np.zeros(0))
    scale: np.ndarray = field(default_factory=lambda: np.ones(0))
    weights: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))  # (labels, inputs)
    intercept: np.ndarray = field(default_factory=lambda: np.zeros(0))
    # divides the regression's scores: set on held-out windows (`best_temperature`), as the scores of windows it
    # was fitted on are surer than those of new players
    belief_temperature: float = 1.0

    # what the stored model's page and the online answer read, as of the chains
    @property
    def context(self) -> tuple[str, ...]:
        return ("team",) if self.kind == "role" else ()

    @property
    def margin(self) -> float:
        return 0.0

    @property
    def temperature(self) -> float:
        """What its beliefs are read at, as a chain's are at its weight: the temperature dividing the scores."""
        return self.belief_temperature

    def inputs(self, track: Track) -> np.ndarray:
        return track.derived(("window inputs", self.goal_x, self.kind), self._window_inputs)

    def _window_inputs(self, track: Track) -> np.ndarray:
        extra = [window_features(track, self.goal_x, self.kind)]
        if self.kind == "role":
            extra.append(depth(track, self.goal_x))
        return np.nan_to_num(np.concatenate(extra))

    def fit(self, examples: list[tuple[Track, str]]) -> WindowRegression:
        examples = [(t, label) for t, label in examples if len(t) >= 2]
        self.labels = sorted({label for _, label in examples})
        x = np.array([self.inputs(t) for t, _ in examples])
        y = np.array([self.labels.index(label) for _, label in examples])
        self.centre = x.mean(axis=0)
        self.scale = np.where(x.std(axis=0) > 1e-9, x.std(axis=0), 1.0)
        self.weights, self.intercept = _fit_softmax((x - self.centre) / self.scale, y, len(self.labels), self.c)
        return self

    def _posterior(self, track: Track) -> np.ndarray:
        z = self.weights @ ((self.inputs(track) - self.centre) / self.scale) + self.intercept
        z = np.exp((z - z.max()) / self.belief_temperature)
        return z / z.sum()

    def beliefs(self, track: Track, window: int | None = None) -> dict[str, float]:
        """The posterior over behaviours from the newest `window` transitions (the whole track by default)."""
        if window is not None and len(track) > window + 1:
            track = track.slice(len(track) - window - 1, len(track))
        return {k: float(p) for k, p in zip(self.labels, self._posterior(track), strict=True)}

    def classify(self, track: Track) -> tuple[str, float]:
        """The answer by the one rule, and the gap between the two likeliest beliefs."""
        said, _, post = self.decide(track, len(track))
        ranked = sorted(post.values(), reverse=True)
        return said, (ranked[0] - ranked[1] if len(ranked) > 1 else float("inf"))

    def decide(self, track: Track, window: int = 10) -> tuple[str, float, dict[str, float]]:
        return decided(self.beliefs(track, window), self.min_belief)

    def calibrate_belief(self, tracks: list[Track], share: float, window: int | None = None) -> float:
        """The belief below which `share` of the training windows would be undecided (at least an even split)."""
        tops = [max(self.beliefs(t, window).values()) for t in tracks if len(t) >= 2]
        self.min_belief = belief_needed(tops, share, len(self.labels))
        return self.min_belief


@dataclass
class ChainWithFeatures(WindowRegression):
    """The regression on the chain's scores of the window beside its summary numbers."""

    chain: MarkovChainClassifier = field(kw_only=True)  # keyword-only, as the fields above have defaults

    @classmethod
    def around(cls, chain: MarkovChainClassifier, kind: str, c: float = C) -> ChainWithFeatures:
        return cls(chain.goal_x, chain.grid, kind, c, chain=chain)

    @property
    def context(self) -> tuple[str, ...]:
        return self.chain.context

    @property
    def margin(self) -> float:
        return self.chain.margin

    def inputs(self, track: Track) -> np.ndarray:
        ll = self.chain.transition_loglik(track)
        prior = self.chain.log_prior
        part = [ll[k].mean() for k in self.labels] + [ll[k].sum() + prior[k] for k in self.labels]
        return np.concatenate([np.nan_to_num(np.array(part)), super().inputs(track)])

    def fit(self, examples: list[tuple[Track, str]]) -> ChainWithFeatures:
        """The chain, then the regression on the same windows (the chain's scores seen in-sample)."""
        self.chain.fit([(t, label) for t, label in examples if len(t) >= 2])
        super().fit(examples)
        return self


def best_temperature(beliefs: np.ndarray, truth: np.ndarray) -> float:
    """The temperature of TEMPERATURES that, dividing the log beliefs (n windows x behaviours) of a model with
    temperature 1, gives the true behaviours the lowest mean negative log posterior."""
    rows = np.arange(len(truth))
    losses = [float(np.mean(-np.log(tempered(beliefs, t)[rows, truth] + 1e-300))) for t in TEMPERATURES]
    return float(TEMPERATURES[int(np.argmin(losses))])


def tempered(beliefs: np.ndarray, temperature: float) -> np.ndarray:
    """Beliefs (n windows x behaviours) of a model with temperature 1, as they are under `temperature`."""
    z = np.log(np.clip(beliefs, 1e-12, 1.0)) / temperature
    z = np.exp(z - z.max(axis=1, keepdims=True))
    return z / z.sum(axis=1, keepdims=True)


def _fit_softmax(x: np.ndarray, y: np.ndarray, k: int, c: float) -> tuple[np.ndarray, np.ndarray]:
    """Weights and intercepts minimising the summed log loss plus ||W||^2 / (2c) (L-BFGS; intercepts free)."""
    d = x.shape[1]
    onehot = np.eye(k)[y]

    def loss(theta: np.ndarray) -> tuple[float, np.ndarray]:
        w, b = theta[: k * d].reshape(k, d), theta[k * d :]
        z = x @ w.T + b
        z -= z.max(axis=1, keepdims=True)
        log_p = z - np.log(np.exp(z).sum(axis=1, keepdims=True))
        p = np.exp(log_p)
        value = -float((onehot * log_p).sum()) + float((w**2).sum()) / (2 * c)
        g = p - onehot
        return value, np.concatenate([(g.T @ x + w / c).ravel(), g.sum(axis=0)])

    found = minimize(loss, np.zeros(k * d + k), jac=True, method="L-BFGS-B", options={"maxiter": 2000})
    return found.x[: k * d].reshape(k, d), found.x[k * d :]


def to_dict(model: WindowRegression) -> dict:
    out = {
        "model": "chain_with_features" if isinstance(model, ChainWithFeatures) else "window_regression",
        "goal_x": model.goal_x,
        "grid": [model.grid.nx, model.grid.ny, model.grid.length, model.grid.width],
        "kind": model.kind,
        "c": model.c,
        "min_belief": model.min_belief,
        "labels": model.labels,
        "centre": model.centre.tolist(),
        "scale": model.scale.tolist(),
        "weights": model.weights.tolist(),
        "intercept": model.intercept.tolist(),
        "belief_temperature": model.belief_temperature,
    }
    if isinstance(model, ChainWithFeatures):
        out["chain"] = chain_to_dict(model.chain)
    return out


def from_dict(data: dict) -> WindowRegression:
    """A stored regression; rows written before the regression alone was a candidate are chains with features,
    whose field is their chain's."""
    chain = chain_from_dict(data["chain"]) if "chain" in data else None
    grid = Grid(*data["grid"]) if "grid" in data else (chain.grid if chain else None)
    goal_x = data.get("goal_x", chain.goal_x if chain else None)
    if grid is None or goal_x is None:
        raise ValueError("a stored window regression needs its field")
    fields = (
        goal_x,
        grid,
        data["kind"],
        data["c"],
        data["min_belief"],
        list(data["labels"]),
        np.array(data["centre"]),
        np.array(data["scale"]),
        np.array(data["weights"]),
        np.array(data["intercept"]),
        data.get("belief_temperature", 1.0),
    )
    return ChainWithFeatures(*fields, chain=chain) if chain is not None else WindowRegression(*fields)
