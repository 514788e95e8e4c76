"""What a window-level model sees of a track: summary numbers of the whole window, per task.

"motion": where the robot started relative to both goals, how that changed, and the mean and spread of its moves;
"ball": the same and where the robot last saw the ball, relative to itself; "role": where on the field and among
its team-mates the player is, and how it moves. `depth` adds, for roles, how often the player was its team's
deepest and how near its own goal it stayed: a goalkeeper is the one who stays behind everyone.
"""

from __future__ import annotations

import numpy as np

from webapp.recognition import team
from webapp.recognition.tracks import Track, actions, states

KINDS = ("motion", "ball", "role")


def kind_of(task: str) -> str:
    """The features a task's window models read."""
    return "role" if task == "role" else ("ball" if task == "anticipate" else "motion")


def team_context(track: Track) -> np.ndarray:
    """The player among its team-mates (webapp.recognition.team); nan where unknown."""
    return track.team if track.team is not None else np.full((len(track), team.COLUMNS), np.nan)


def last_ball(track: Track) -> np.ndarray:
    """The newest sighting of the ball relative to the robot, and whether there was one."""
    if track.ball is not None:
        known = np.flatnonzero(np.isfinite(track.ball[:, 0]))
        if len(known):
            i = known[-1]
            return np.array([track.ball[i, 0] - track.x[i], track.ball[i, 1] - track.y[i], 1.0])
    return np.zeros(3)


def window_features(track: Track, goal_x: float, kind: str) -> np.ndarray:
    if kind == "role":
        speed = np.hypot(np.diff(track.x), np.diff(track.y))
        where = team_context(track)[:, :3]
        known = np.isfinite(where[:, 0])
        mates = where[known].mean(axis=0) if known.any() else np.zeros(3)
        return np.array(
            [track.x.mean(), track.y.mean(), np.abs(track.y).mean(), track.x.std(), track.y.std(), speed.mean(), *mates]
        )
    s = states(track, goal_x)
    a = actions(s)
    out = [s[0], s[-1] - s[0], a.mean(axis=0), a.std(axis=0)]
    if kind == "ball":
        out.append(last_ball(track))
    return np.concatenate(out)


def depth(track: Track, goal_x: float) -> np.ndarray:
    """How deep the player stays: its mean share of deeper team-mates, the share of the window it was the deepest,
    and its distance to its own goal (mean, least, most and 90th percentile)."""
    share = team_context(track)[:, 0]
    share = share[np.isfinite(share)]
    if not len(share):
        share = np.array([0.5])  # nobody to compare with: neither deepest nor most advanced
    own = states(track, goal_x)[:, 0]
    return np.array(
        [share.mean(), float((share == 0).mean()), own.mean(), own.min(), own.max(), float(np.percentile(own, 90))]
    )


def came_nearest(track: Track, goal_x: float) -> bool | None:
    """Whether, of its team, the player came nearest its own goal in the window (its least distance against the
    least of the team-mates tracked beside it); None when no team-mate was tracked."""
    context = team_context(track)
    known = np.isfinite(context[:, 3])
    if not known.any():
        return None
    own = states(track, goal_x)[known, 0]
    return bool(own.min() <= context[known, 3].min())
