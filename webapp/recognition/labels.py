"""Behaviour labels derived from real tracks, deterministically (no hand labels exist in the data).

GoToOppGoal / GoToOwnGoal on 10-s windows of a robot's track while playing, a window starting every 0.9 s:
GoToOppGoal where over the window the distance to the opponent goal shrinks by at least 1000 mm while the
distance to the own goal grows; GoToOwnGoal for the reverse; other windows are unlabelled.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from webapp.recognition.tracks import STEP, Track, resample, states

OPP, OWN = "GoToOppGoal", "GoToOwnGoal"
WINDOW_S, EVERY_S, SHRINK_MM = 10.0, 0.9, 1000.0


@dataclass(frozen=True)
class Window:
    agent: str
    track: Track  # the whole window
    label: str
    start: float


def window_label(track: Track, goal_x: float) -> str | None:
    s = states(track, goal_x)
    d_own, d_opp = s[:, 0], s[:, 2]
    if d_opp[0] - d_opp[-1] >= SHRINK_MM and d_own[-1] > d_own[0]:
        return OPP
    if d_own[0] - d_own[-1] >= SHRINK_MM and d_opp[-1] > d_opp[0]:
        return OWN
    return None


def windows(tracks: Iterable[Track], goal_x: float) -> list[Window]:
    size, every = int(round(WINDOW_S / STEP)) + 1, int(round(EVERY_S / STEP))
    out = []
    for track in tracks:
        for start in range(0, len(track) - size + 1, every):
            w = track.slice(start, start + size)
            label = window_label(w, goal_x)
            if label:
                out.append(Window(track.agent, w, label, float(w.t[0])))
    return out


def tracks_from_poses(poses: Iterable, playing_only: bool = True) -> list[Track]:
    """Tracks per agent from pose rows (attributes agent, t, x, y, theta, playing)."""
    by_agent: dict[str, list] = {}
    for p in poses:
        if playing_only and not getattr(p, "playing", True):
            continue
        by_agent.setdefault(p.agent, []).append(p)
    out = []
    for agent, rows in sorted(by_agent.items()):
        t = np.array([r.t for r in rows])
        out += resample(agent, t, [r.x for r in rows], [r.y for r in rows], [r.theta for r in rows])
    return out


GOALKEEPER, FIELD_PLAYER = "goalkeeper", "field-player"
ROLE_WINDOW_S, ROLE_EVERY_S = 30.0, 3.0


def role_of(agent: str) -> str:
    """SPL: jersey 1 is the goalkeeper, every other number a field player (an agent key is a team letter and
    its number, optionally after the recording's name and a colon)."""
    return GOALKEEPER if agent.rsplit(":", 1)[-1][1:] == "1" else FIELD_PLAYER


def role_windows(tracks: Iterable[Track]) -> list[Window]:
    """30-s windows of each robot's play, one starting every 3 s, labelled with the robot's role."""
    size, every = int(round(ROLE_WINDOW_S / STEP)) + 1, int(round(ROLE_EVERY_S / STEP))
    return [Window(track.agent, track.slice(start, start + size), role_of(track.agent), float(track.t[start]))
            for track in tracks for start in range(0, len(track) - size + 1, every)]
