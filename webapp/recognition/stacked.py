"""The chain with window features: the Markov chain's per-behaviour log-likelihoods and a window's summary numbers
(webapp.recognition.features) read together by an L2-regularised multinomial logistic regression.

The chain scores how each move fits a behaviour in the cell it was made; it cannot see what a whole window shows
at once (a goalkeeper is the one who stays behind all its team-mates for 30 s). The regression weighs both, and
its posterior is the belief: one rule gives the answer and its confidence (the likeliest behaviour when its belief
reaches `min_belief`, else "undecided"), as for the chain.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize

from webapp.recognition.features import depth, window_features
from webapp.recognition.model import UNDECIDED, Grid, MarkovChainClassifier
from webapp.recognition.model import from_dict as chain_from_dict
from webapp.recognition.model import to_dict as chain_to_dict
from webapp.recognition.tracks import Track

C = 0.1  # the inverse strength of the L2 penalty: the windows overlap, so they are fewer than they look
TEMPERATURES = np.geomspace(0.25, 16.0, 49)  # what `best_temperature` chooses from


@dataclass
class ChainWithFeatures:
    chain: MarkovChainClassifier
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

    # what the stored model's page and the online answer read, as of the chain
    @property
    def grid(self) -> Grid:
        return self.chain.grid

    @property
    def context(self) -> tuple[str, ...]:
        return self.chain.context

    @property
    def margin(self) -> float:
        return self.chain.margin

    @property
    def temperature(self) -> float:
        """What its beliefs are read at, as a chain's are at its weight: the temperature dividing the scores."""
        return self.belief_temperature

    def inputs(self, track: Track) -> np.ndarray:
        ll = self.chain.transition_loglik(track)
        prior = self.chain.log_prior
        part = [ll[k].mean() for k in self.labels] + [ll[k].sum() + prior[k] for k in self.labels]
        extra = [window_features(track, self.chain.goal_x, self.kind)]
        if self.kind == "role":
            extra.append(depth(track, self.chain.goal_x))
        return np.nan_to_num(np.concatenate([np.array(part), *extra]))

    def fit(self, examples: list[tuple[Track, str]]) -> ChainWithFeatures:
        """The chain, then the regression on the same windows (the chain's scores seen in-sample)."""
        examples = [(t, label) for t, label in examples if len(t) >= 2]
        self.chain.fit(examples)
        self.labels = sorted(self.chain.behaviours)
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
        post = self.beliefs(track)
        ranked = sorted(post.values(), reverse=True)
        top = max(post, key=lambda k: post[k])
        gap = ranked[0] - ranked[1] if len(ranked) > 1 else float("inf")
        return (top if post[top] >= self.min_belief else UNDECIDED), gap

    def decide(self, track: Track, window: int = 10) -> tuple[str, float, dict[str, float]]:
        post = self.beliefs(track, window)
        top = max(post, key=lambda k: post[k])
        return (top if post[top] >= self.min_belief else UNDECIDED), post[top], post

    def calibrate_belief(self, tracks: list[Track], share: float, window: int | None = None) -> float:
        """The belief below which `share` of the training windows would be undecided (at least an even split)."""
        tops = [max(self.beliefs(t, window).values()) for t in tracks if len(t) >= 2]
        self.min_belief = max(0.5, float(np.quantile(tops, share))) if tops and share > 0 else 0.5
        return self.min_belief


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


def to_dict(model: ChainWithFeatures) -> dict:
    return {
        "model": "chain_with_features",
        "chain": chain_to_dict(model.chain),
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


def from_dict(data: dict) -> ChainWithFeatures:
    return ChainWithFeatures(
        chain_from_dict(data["chain"]),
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
