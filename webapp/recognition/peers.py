"""Peers trained on the same split in the same run: a Gaussian HMM per class (hmmlearn) and logistic regression on
window features (scikit-learn). They are the yardsticks for the Markov chain, not parts of the product."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from webapp.recognition.tracks import Track, actions, states


def _features(track: Track, goal_x: float) -> np.ndarray:
    s = states(track, goal_x)
    a = actions(s)
    return np.concatenate([s[0], s[-1] - s[0], a.mean(axis=0), a.std(axis=0)])


class LogisticPeer:
    def __init__(self, goal_x: float):
        from sklearn.linear_model import LogisticRegression
        from sklearn.pipeline import make_pipeline
        from sklearn.preprocessing import StandardScaler

        self.goal_x = goal_x
        self.model = make_pipeline(StandardScaler(), LogisticRegression(max_iter=1000))

    def fit(self, examples: Sequence[tuple[Track, str]]) -> LogisticPeer:
        self.model.fit(np.array([_features(t, self.goal_x) for t, _ in examples]), [label for _, label in examples])
        return self

    def predict(self, track: Track) -> str:
        return str(self.model.predict(_features(track, self.goal_x)[None, :])[0])


class HmmPeer:
    """One Gaussian HMM per class over the action vectors; the class whose model scores higher wins."""

    def __init__(self, goal_x: float, states_n: int = 2, seed: int = 0):
        self.goal_x, self.states_n, self.seed = goal_x, states_n, seed
        self.models: dict[str, object] = {}

    def fit(self, examples: Sequence[tuple[Track, str]]) -> HmmPeer:
        from hmmlearn.hmm import GaussianHMM

        by: dict[str, list[np.ndarray]] = {}
        for track, label in examples:
            by.setdefault(label, []).append(actions(states(track, self.goal_x)))
        for label, seqs in by.items():
            model = GaussianHMM(n_components=self.states_n, covariance_type="diag", n_iter=20, random_state=self.seed)
            model.fit(np.concatenate(seqs), [len(s) for s in seqs])
            self.models[label] = model
        return self

    def predict(self, track: Track) -> str:
        a = actions(states(track, self.goal_x))
        return max(self.models, key=lambda label: self.models[label].score(a))
