"""Behaviour labels derived from real tracks, deterministically (no hand labels exist in the data).

GoToOppGoal / GoToOwnGoal on 10-s windows of a robot's track while playing, a window starting every 0.9 s:
GoToOppGoal where over the window the distance to the opponent goal shrinks by at least 1000 mm while the
distance to the own goal grows; GoToOwnGoal for the reverse; other windows are unlabelled.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass

import numpy as np

from webapp.frames import ball_on_field
from webapp.recognition.tracks import STEP, Track, resample, states, stretches_of_play

OPP, OWN = "GoToOppGoal", "GoToOwnGoal"
WINDOW_S, EVERY_S, SHRINK_MM = 10.0, 0.9, 1000.0


BEFORE_S = 5.0  # anticipate: the classifier sees the 5 s before the window
BALL_FRESH_S = 2.0  # a sighting older than this does not place the ball


@dataclass(frozen=True)
class Window:
    agent: str
    track: Track  # the whole window
    label: str
    start: float
    before: Track | None = None  # the 5 s of the same track before the window, when the track has them


def window_label(track: Track, goal_x: float) -> str | None:
    s = states(track, goal_x)
    d_own, d_opp = s[:, 0], s[:, 2]
    if d_opp[0] - d_opp[-1] >= SHRINK_MM and d_own[-1] > d_own[0]:
        return OPP
    if d_own[0] - d_own[-1] >= SHRINK_MM and d_opp[-1] > d_opp[0]:
        return OWN
    return None


def windows(tracks: Iterable[Track], goal_x: float) -> list[Window]:
    size, every, back = round(WINDOW_S / STEP) + 1, round(EVERY_S / STEP), round(BEFORE_S / STEP)
    out = []
    for track in tracks:
        for start in range(0, len(track) - size + 1, every):
            w = track.slice(start, start + size)
            label = window_label(w, goal_x)
            if label:
                before = track.slice(start - back, start + 1) if start >= back else None
                out.append(Window(track.agent, w, label, float(w.t[0]), before))
    return out


def tracks_from_poses(poses: Iterable, playing_only: bool = True) -> list[Track]:
    """Tracks per agent from pose rows (attributes agent, t, x, y, theta, playing, and optionally fallen, ball_age,
    ball_x, ball_y): the ball on the field where the robot saw it lately and stood, else unknown (nan); each track
    knows the stretches of play all the poses tell (`stretches_of_play`)."""
    by_agent: dict[str, list] = {}
    times, marks = [], []
    for p in poses:
        times.append(p.t)
        marks.append(getattr(p, "playing", None))
        if playing_only and not getattr(p, "playing", True):
            continue
        by_agent.setdefault(p.agent, []).append(p)
    play = stretches_of_play(times, marks)
    out = []
    for agent, rows in sorted(by_agent.items()):
        t = np.array([r.t for r in rows])
        x, y, theta = (np.array([getattr(r, k) for r in rows], dtype=float) for k in ("x", "y", "theta"))
        out += resample(agent, t, x, y, theta, _ball(rows, x, y, theta))
    for track in out:
        track.play = play
    return out


def parked(poses: Iterable) -> set[str]:
    """Robots fallen in every pose given (rows with agent and fallen): substitutes parked beside the field, or
    robots down the whole time; in no role, and no team-mate to compare with."""
    fallen: dict[str, bool] = {}
    for p in poses:
        fallen[p.agent] = fallen.get(p.agent, True) and bool(getattr(p, "fallen", False))
    return {a for a, f in fallen.items() if f}


def _ball(rows: list, x: np.ndarray, y: np.ndarray, theta: np.ndarray) -> np.ndarray:
    age = np.array([_num(getattr(r, "ball_age", None)) for r in rows])
    bx, by = (np.array([_num(getattr(r, k, None)) for r in rows]) for k in ("ball_x", "ball_y"))
    fallen = np.array([bool(getattr(r, "fallen", False)) for r in rows])
    fx, fy = ball_on_field(x, y, theta, bx, by)
    seen = (age >= 0) & (age <= BALL_FRESH_S) & ~fallen
    return np.column_stack([np.where(seen, fx, np.nan), np.where(seen, fy, np.nan)])


def _num(v) -> float:
    return np.nan if v is None else float(v)


GOALKEEPER, FIELD_PLAYER = "goalkeeper", "field-player"
# A role is what a player does over a minute, not a moment: a goalkeeper runs out for a spell and comes back (in
# the shared half HTWK's keeper twice reached the half-way line while a team-mate stood in the goal). Robots track
# themselves without a break, so their role windows are a minute long; broadcast tracking loses players whenever
# they leave the camera, and a minute on camera is rare for a goalkeeper, so its windows stay 30 s.
ROLE_WINDOW_S, BROADCAST_ROLE_WINDOW_S, ROLE_EVERY_S = 60.0, 30.0, 3.0


def role_of(agent: str) -> str:
    """SPL: jersey 1 is the goalkeeper, every other number a field player (an agent key is a team letter and
    its number, optionally after the recording's name and a colon)."""
    return GOALKEEPER if agent.rsplit(":", 1)[-1][1:] == "1" else FIELD_PLAYER


DEFENDER, MIDFIELDER, ATTACKER = "defender", "midfielder", "attacker"
POSITION_ROLES = {
    "GK": GOALKEEPER,
    **dict.fromkeys(("LCB", "RCB", "CB", "LB", "RB", "LWB", "RWB"), DEFENDER),
    **dict.fromkeys(("CM", "DM", "AM", "LM", "RM"), MIDFIELDER),
    **dict.fromkeys(("LW", "RW", "CF", "ST"), ATTACKER),
}  # the lineup position codes of tracking data; UNK (substitutes without one) is left out


def role_windows(
    tracks: Iterable[Track], role: Callable[[str], str | None] = role_of, seconds: float = ROLE_WINDOW_S
) -> list[Window]:
    """Windows of `seconds` of each player's play, one starting every 3 s, labelled with the player's role
    (players whose role is None are left out)."""
    size, every = round(seconds / STEP) + 1, round(ROLE_EVERY_S / STEP)
    out = []
    for track in tracks:
        label = role(track.agent)
        if label is None:
            continue
        out += [
            Window(track.agent, track.slice(start, start + size), label, float(track.t[start]))
            for start in range(0, len(track) - size + 1, every)
        ]
    return out
