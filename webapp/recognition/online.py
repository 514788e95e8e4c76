"""Recognition in the product: train and store a model, and each robot's beliefs at a match time.

Beliefs are computed from each robot's newest poses (the last few seconds while playing) every time they are
asked for, so they follow the poses as they arrive; nothing is cached that a new pose could make stale.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

from sqlmodel import Session, col, select

from webapp.models import Pose, RecognitionModel
from webapp.recognition.evaluate import SEEN_S, seen
from webapp.recognition.labels import Window, tracks_from_poses
from webapp.recognition.model import UNDECIDED, Grid, MarkovChainClassifier, from_dict, to_dict

HISTORY_S = 6.0  # how far back a robot's track is read for its beliefs


def train(windows: Sequence[Window], goal_x: float, length: float, width: float, grid=(4, 2), margin: float = 2.0) -> MarkovChainClassifier:
    return MarkovChainClassifier(goal_x, Grid(grid[0], grid[1], length, width), margin=margin).fit([(seen(w), w.label) for w in windows])


def store_model(session: Session, name: str, model: MarkovChainClassifier, windows: Sequence[Window], sources: list[str]) -> RecognitionModel:
    row = RecognitionModel(name=name, task="recognise", parameters=to_dict(model), training={
        "sources": sources, "windows": len(windows), "labels": dict(Counter(w.label for w in windows)),
        "robots": sorted({w.agent for w in windows}), "seen_seconds": SEEN_S, "grid": [model.grid.nx, model.grid.ny],
        "margin": model.margin})
    session.add(row)
    session.commit()
    session.refresh(row)
    return row


def newest_model(session: Session) -> RecognitionModel | None:
    return session.exec(select(RecognitionModel).order_by(col(RecognitionModel.id).desc())).first()


def beliefs(session: Session, match_id: int, t: float, row: RecognitionModel) -> dict[str, dict]:
    """Per robot: the posterior over behaviours from its newest transitions, the answer, and its confidence."""
    model = from_dict(row.parameters)
    poses = session.exec(select(Pose).where(Pose.match_id == match_id, Pose.t <= t, Pose.t >= t - HISTORY_S)
                         .order_by(Pose.agent, Pose.t)).all()
    out = {}
    for track in tracks_from_poses(poses, playing_only=False):
        if len(track) < 4 or track.t[-1] < t - 1.5:
            continue  # too little of it, or a stretch that ended before t
        post = model.beliefs(track, window=int(SEEN_S / 0.3))
        label, margin = model.classify(track.slice(max(0, len(track) - 11), len(track)))
        best = max(post, key=post.get)
        out[track.agent] = {"behaviour": label if label != UNDECIDED else UNDECIDED, "confidence": round(post[best], 3),
                            "beliefs": {k: round(v, 3) for k, v in post.items()}, "margin": round(margin, 2), "at": float(track.t[-1])}
    return out


def suggestion(society, robot_beliefs: dict[str, dict], field_players: set[str]) -> dict | None:
    """A tactic from the library for what most field players are recognised to do."""
    counts = Counter(b["behaviour"] for a, b in robot_beliefs.items() if a in field_players)
    if not society.tactics:
        return None
    situation = counts.most_common(1)[0][0] if counts else UNDECIDED
    tactic = next((t for t in society.tactics if t.get("when") == situation), None) or next(
        (t for t in society.tactics if t.get("when") == UNDECIDED), None)
    return None if tactic is None else {**tactic, "counts": dict(counts)}
