"""Peers trained on the same split in the same run: a Gaussian HMM per class (hmmlearn) and logistic regression on
window features (scikit-learn). They are the yardsticks for the Markov chain, not parts of the product.

What they see depends on the task (webapp.recognition.features): "motion" (the states and actions of the thesis),
"ball" (the same and where the robot last saw the ball, relative to itself), "role" (where on the field and among
its team-mates the player is, and how it moves). The logistic peer reads the window features without the chain's
scores or the depth numbers that Touchline's chain with window features adds.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from webapp.recognition.features import team_context, window_features
from webapp.recognition.tracks import Track, actions, states

if TYPE_CHECKING:
    from hmmlearn.hmm import GaussianHMM


def _observations(track: Track, goal_x: float, kind: str) -> np.ndarray:
    a = actions(states(track, goal_x))
    if kind == "role":
        return np.column_stack([track.x[1:], track.y[1:], a[:, [0, 2]], np.nan_to_num(team_context(track)[1:, :3])])
    return a


class LogisticPeer:
    def __init__(self, goal_x: float, kind: str = "motion"):
        from sklearn.linear_model import LogisticRegression
        from sklearn.pipeline import make_pipeline
        from sklearn.preprocessing import StandardScaler

        self.goal_x, self.kind = goal_x, kind
        self.model = make_pipeline(StandardScaler(), LogisticRegression(max_iter=2000))

    def fit(self, examples: Sequence[tuple[Track, str]]) -> LogisticPeer:
        self.model.fit(
            np.array([window_features(t, self.goal_x, self.kind) for t, _ in examples]),
            [label for _, label in examples],
        )
        return self

    def predict(self, track: Track) -> str:
        return str(self.model.predict(window_features(track, self.goal_x, self.kind)[None, :])[0])


class HmmPeer:
    """One Gaussian HMM per class; the class whose model scores the window higher wins.

    Baum-Welch is slow on many long sequences, and windows overlap (a 60-s role window every 3 s holds each sample
    twenty times over), so each class's HMM learns from at most `max_sequences` windows spread evenly over its
    training windows: the same samples, without the repeats."""

    def __init__(self, goal_x: float, kind: str = "motion", states_n: int = 2, seed: int = 0, max_sequences: int = 400):
        self.goal_x, self.kind, self.states_n, self.seed, self.max_sequences = (
            goal_x,
            kind,
            states_n,
            seed,
            max_sequences,
        )
        self.models: dict[str, GaussianHMM] = {}

    def fit(self, examples: Sequence[tuple[Track, str]]) -> HmmPeer:
        from hmmlearn.hmm import GaussianHMM

        by: dict[str, list[np.ndarray]] = {}
        for track, label in examples:
            by.setdefault(label, []).append(_observations(track, self.goal_x, self.kind))
        for label, seqs in by.items():
            if len(seqs) > self.max_sequences:
                seqs = [seqs[i] for i in np.linspace(0, len(seqs) - 1, self.max_sequences).astype(int)]
            model = GaussianHMM(n_components=self.states_n, covariance_type="diag", n_iter=20, random_state=self.seed)
            model.fit(np.concatenate(seqs), [len(s) for s in seqs])
            self.models[label] = model
        return self

    def predict(self, track: Track) -> str:
        obs = _observations(track, self.goal_x, self.kind)
        return max(self.models, key=lambda label: self.models[label].score(obs))
