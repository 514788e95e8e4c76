"""Recognition in the product: train and store a model, and each robot's beliefs at a match time.

Beliefs are computed from each robot's newest poses, and reused while nothing they read has changed: the same
match time, the same model, and the same poses in their window (their count and newest row, one indexed
query; poses are never changed, only added, so a pose that arrives late changes the key). Two models serve the
coach: the newest "recognise" model (what each robot is doing: the newest 3 s) and the newest "role" model
(goalkeeper or field player: the newest minute of play, each robot among its team-mates).
"""

from __future__ import annotations

import copy
import math
import threading
from collections import Counter, OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from sqlalchemy import func, or_
from sqlmodel import Session, col, select

from webapp.contracts import store as contracts
from webapp.db import database_key
from webapp.errors import InputError
from webapp.models import Match, Pose, RecognitionModel
from webapp.recognition import keeper, stacked, team
from webapp.recognition import model as chain_model
from webapp.recognition.choice import DESCRIBED, SEEN_S, TASKS, Model, choose, fit_model
from webapp.recognition.labels import ROLE_WINDOW_S, Window, parked, tracks_from_poses
from webapp.recognition.model import UNDECIDED
from webapp.recognition.tracks import STEP, Track
from webapp.society.spec import load_society

HISTORY_S = 6.0  # how far back a robot's track is read for its behaviour
SEEN_AT_S = 1.5  # a robot is seen at t when it has a pose this close before it (the messages come at 1-2 Hz)


@dataclass(frozen=True)
class Trained:
    model: Model
    chosen: dict  # which candidate it is and the figures it was chosen on (choice.choose)


def train(task: str, windows: Sequence[Window], goal_x: float, length: float, width: float) -> Trained:
    """The product's model for the task, chosen on the training windows as the evaluation chooses it, and trained
    on all of them; its temperature and undecided rule are those `choose` set on held-out windows."""
    name, chosen = choose(TASKS[task], windows, goal_x, length, width)
    examples = [(TASKS[task].view(w), w.label) for w in windows]
    model = fit_model(name, task, examples, goal_x, length, width, chosen)
    return Trained(model, chosen)


def parameters(model: Model) -> dict:
    if isinstance(model, stacked.WindowRegression):
        return stacked.to_dict(model)
    if isinstance(model, keeper.KeeperRule):
        return keeper.to_dict(model)
    return {"model": "markov_chain", **chain_model.to_dict(model)}


def from_parameters(data: dict) -> Model:
    """A stored model; rows written before the choice of models are chains."""
    if data.get("model") in ("chain_with_features", "window_regression"):
        return stacked.from_dict(data)
    if data.get("model") == "keeper_rule":
        return keeper.from_dict(data)
    return chain_model.from_dict(data)


def store_model(
    session: Session, name: str, task: str, trained: Trained, windows: Sequence[Window], sources: list[str]
) -> RecognitionModel:
    model = trained.model
    kind = trained.chosen["chosen"]
    row = RecognitionModel(
        name=name,
        task=task,
        parameters=parameters(model),
        training={
            "model": kind,
            "described": DESCRIBED[kind],
            "why": trained.chosen["why"],
            "choice": trained.chosen,
            "sources": sources,
            "windows": len(windows),
            "labels": dict(Counter(w.label for w in windows)),
            "robots": sorted({w.agent for w in windows}),
            "seen_seconds": SEEN_S if task == "recognise" else ROLE_WINDOW_S,
            "grid": [model.grid.nx, model.grid.ny],
            "margin": model.margin,
            "context": list(model.context),
            "temperature": model.temperature,
            "min_belief": model.min_belief,
        },
    )
    session.add(row)
    session.commit()
    session.refresh(row)
    return row


def stored_models(session: Session) -> list[RecognitionModel]:
    """Every trained model, the newest first."""
    return list(session.exec(select(RecognitionModel).order_by(col(RecognitionModel.id).desc())).all())


def newest_model(session: Session, task: str = "recognise") -> RecognitionModel | None:
    return session.exec(
        select(RecognitionModel).where(RecognitionModel.task == task).order_by(col(RecognitionModel.id).desc())
    ).first()


def _recent_tracks(session: Session, match_id: int, t: float, seconds: float, play_only: bool = False) -> list:
    """The tracks of the poses in the last `seconds` up to t, without the robots fallen in every one of them
    (parked substitutes), as the evaluation leaves them out of the teams it learns from; `play_only` leaves out
    the poses the record marks as out of play (`in_play_pose`)."""
    query = select(Pose).where(Pose.match_id == match_id, Pose.t <= t, Pose.t >= t - seconds)
    if play_only:
        query = query.where(in_play_pose())
    poses = session.exec(query.order_by(col(Pose.agent), col(Pose.t))).all()
    out = parked(poses)
    return tracks_from_poses((p for p in poses if p.agent not in out), playing_only=False)


def in_play_pose():
    """A pose in play: one the record does not mark as sent outside the game state playing (a pose without the
    mark, as robots and scripts post them, counts as play)."""
    return or_(col(Pose.playing).is_(None), col(Pose.playing).is_(True))


def play_began_at(session: Session, match_id: int, t: float) -> float | None:
    """When the stretch of play going on at t began, as `tracks.stretches_of_play` reads it from all the match's
    poses: the first pose in play after the newest pose out of play up to t; None in a stoppage, or when no pose
    up to t is out of play (the poses do not tell when play began)."""
    # newest first down the (match_id, t) index: it stops at the newest pose out of play
    stopped = session.exec(
        select(Pose.t)
        .where(Pose.match_id == match_id, Pose.t <= t, col(Pose.playing).is_(False))
        .order_by(col(Pose.t).desc())
        .limit(1)
    ).first()
    if stopped is None:
        return None
    return session.exec(
        select(func.min(Pose.t)).where(Pose.match_id == match_id, Pose.t > stopped, Pose.t <= t, in_play_pose())
    ).one()


def end_of_play(session: Session, match_id: int, t: float) -> float | None:
    """The match time of the newest pose in play up to t: t itself while the robots play, the moment play stopped
    during a stoppage (ready, set, a half's end), None before any play."""
    # newest first down the (match_id, t) index: it stops at the first pose in play, however long the match
    return session.exec(
        select(Pose.t)
        .where(Pose.match_id == match_id, Pose.t <= t, in_play_pose())
        .order_by(col(Pose.t).desc())
        .limit(1)
    ).first()


def _newest(tracks: list, t: float, at_least: int, reaching_t: bool = True) -> dict:
    """Each robot's newest track that is long enough, of the robots seen up to t (give or take a message);
    `reaching_t` asks that this track itself reaches t, else it may end before a gap in the robot's messages."""
    seen = {track.agent for track in tracks if track.t[-1] >= t - SEEN_AT_S}
    out: dict[str, Track] = {}
    for track in tracks:
        if (
            track.agent in seen
            and len(track) >= at_least
            and (track.t[-1] >= t - SEEN_AT_S or not reaching_t)
            and (track.agent not in out or track.t[-1] > out[track.agent].t[-1])
        ):
            out[track.agent] = track
    return out


_reused: OrderedDict[tuple, dict] = OrderedDict()
_models: dict[tuple, Model] = {}
_lock = threading.Lock()
REUSED_MAX = 256


def _window_key(session: Session, kind: str, match_id: int, t: float, since: float, row: RecognitionModel) -> tuple:
    count, newest = session.exec(
        select(func.count(), func.max(Pose.id)).where(Pose.match_id == match_id, Pose.t <= t, Pose.t >= since)
    ).one()
    return (kind, database_key(session), match_id, t, row.id, count, newest)


def _reuse(key: tuple, compute) -> dict[str, dict]:
    with _lock:
        hit = _reused.get(key)
        if hit is not None:
            _reused.move_to_end(key)
    if hit is None:
        hit = compute()
        with _lock:
            _reused[key] = hit
            while len(_reused) > REUSED_MAX:
                _reused.popitem(last=False)
    return copy.deepcopy(hit)  # callers add to the answer; the kept one stays as computed


def _model(session: Session, row: RecognitionModel) -> Model:
    key = (database_key(session), row.id)  # a stored model is never changed
    if key not in _models:
        _models[key] = from_parameters(row.parameters)
    return _models[key]


def beliefs(session: Session, match_id: int, t: float, row: RecognitionModel) -> dict[str, dict]:
    """Per robot: the posterior over behaviours from its newest transitions, the answer, and its confidence."""
    # a pose out of play added before the window can change when play began, and so the answers
    began = play_began_at(session, match_id, t)
    return _reuse(
        (*_window_key(session, "beliefs", match_id, t, t - HISTORY_S, row), began),
        lambda: beliefs_afresh(session, match_id, t, row, began),
    )


_UNASKED = object()  # `beliefs_afresh` asks the store when play began unless told


def beliefs_afresh(
    session: Session, match_id: int, t: float, row: RecognitionModel, began: float | object | None = _UNASKED
) -> dict[str, dict]:
    """The beliefs computed anew, without the reuse `beliefs` gives; the tracks know when the play going on at t
    began (`play_began_at`, unless the caller has asked already), which models reading how lately play began need."""
    model = _model(session, row)
    seen_n = round(SEEN_S / STEP)
    if began is _UNASKED:
        began = play_began_at(session, match_id, t)
    play = None if began is None else np.array([[began, np.inf]])
    out = {}
    for agent, track in _newest(_recent_tracks(session, match_id, t, HISTORY_S), t, 4).items():
        track.play = play
        label, confidence, post = model.decide(track, window=seen_n)
        out[agent] = {
            "behaviour": label,
            **shown(label, confidence, model.min_belief),
            "likeliest": max(post, key=lambda k: post[k]),
            "beliefs": {k: round(v, 3) for k, v in post.items()},
            "at": float(track.t[-1]),
        }
    return out


def roles(session: Session, match_id: int, t: float, row: RecognitionModel) -> dict[str, dict]:
    """Per robot in play: the posterior over roles from its newest minute of play among its team-mates, the
    answer, its confidence (a robot fallen all that time, such as a parked substitute, has none). In a stoppage
    the robots walk to their kick-off places, which is not how they play their roles: the minute read is the one
    up to the moment play stopped."""
    end = end_of_play(session, match_id, t)
    if end is None:
        return {}
    return _reuse(
        _window_key(session, "roles", match_id, t, end - ROLE_WINDOW_S, row),
        lambda: _roles(session, match_id, end, row),
    )


def _roles(session: Session, match_id: int, end: float, row: RecognitionModel) -> dict[str, dict]:
    model = _model(session, row)
    tracks = _recent_tracks(session, match_id, end, ROLE_WINDOW_S, play_only=True)
    team.attach(tracks, model.grid.length / 2)
    out = {}
    # a few seconds without messages split a track but do not hide a minute's role: each robot seen when the
    # minute ends is read from its newest stretch of 10 s or more in it
    for agent, track in _newest(tracks, end, round(10.0 / STEP), reaching_t=False).items():
        label, confidence, post = model.decide(track, window=len(track))
        out[agent] = {
            "role": label,
            **shown(label, confidence, model.min_belief),
            "beliefs": {k: round(v, 3) for k, v in post.items()},
            "until": end,  # the end of the minute of play read
        }
    return out


def shown(label: str, confidence: float, min_belief: float) -> dict[str, float]:
    """The confidence and the belief the model decides from, to three places, rounded apart so that an undecided
    answer's confidence never reads as what it needs (0.5479 against 0.5481 is not 0.548 against 0.548), and a
    decided one's never below it."""
    needs = round(min_belief, 3)
    if label == UNDECIDED:
        said = min(math.floor(confidence * 1000) / 1000, round(needs - 0.001, 3))
    else:
        said = max(round(confidence, 3), needs)
    return {"confidence": said, "needs": needs}


def suggestion(society, robot_beliefs: dict[str, dict], field_players: set[str]) -> dict | None:
    """A tactic from the library for what most field players are recognised to do."""
    # only decided players count: an undecided one says nothing of what the team does
    counts = Counter(
        b["behaviour"] for a, b in robot_beliefs.items() if a in field_players and b["behaviour"] != UNDECIDED
    )
    if not society.tactics:
        return None
    ranked = counts.most_common(2)
    # "most field players head for ..." needs more of them doing it than anything else: a tie is no clear movement
    clear = ranked and (len(ranked) == 1 or ranked[0][1] > ranked[1][1])
    situation = ranked[0][0] if clear else UNDECIDED
    tactic = next((t for t in society.tactics if t.when == situation), None) or next(
        (t for t in society.tactics if t.when == UNDECIDED), None
    )
    return None if tactic is None else {**tactic.model_dump(), "counts": dict(counts)}


def match_beliefs(session: Session, match: Match, at: float) -> dict:
    """What the coach reads at match time `at`: each robot's belief with its contracted and recognised role, and
    a tactic for what the decided field players do. 409 when no model is trained yet."""
    row = newest_model(session)
    if row is None:
        raise InputError.at(
            ["path", "match_id"],
            "no recognition model is trained yet: run touchline recognition train",
            "no_model",
            status_code=409,
        )
    robots = beliefs(session, match.id, at, row)
    role_row = newest_model(session, "role")
    recognised = roles(session, match.id, at, role_row) if role_row is not None else {}
    play_ended = min((r["until"] for r in recognised.values()), default=None)
    society = load_society(match.rule_set)
    in_force = contracts.timeline(session, match.id).at(at)
    field_players = {a for a, r in in_force.items() if r in society.role_sets.get("FieldPlayers", ())}
    for agent, b in robots.items():
        b["role"] = in_force.get(agent)
        b["recognised_role"] = recognised.get(agent)
    return {
        "t": at,
        "model": {"id": row.id, "name": row.name},
        "role_model": None if role_row is None else {"id": role_row.id, "name": role_row.name},
        "robots": robots,
        # in a stoppage the roles are those of the minute before play stopped: when that was, else None
        "roles_until": play_ended if play_ended is not None and play_ended < at - SEEN_AT_S else None,
        "suggestion": suggestion(society, robots, field_players),
    }
