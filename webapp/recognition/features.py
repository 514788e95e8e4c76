"""What a window-level model sees of a track: summary numbers of the whole window, per task.

"motion": where the robot started relative to both goals, how that changed, and the mean and spread of its moves;
"ball": the same and where the robot last saw the ball, relative to itself; "role": where on the field and among
its team-mates the player is, and how it moves; "heading": where the robot is heading at the end of the view
(`heading`); "heading_play": that and how lately play began (`since_play_began`). `depth` adds, for roles, how
often the player was its team's deepest and how near its own goal it stayed: a goalkeeper is the one who stays
behind everyone.

The product's regression (webapp.recognition.stacked) reads "heading" or "heading_play" for behaviours, as
choice.choose finds on the training windows, and "role" for roles (`kinds_of`); the peers read the thesis's
states and actions, with the ball where the task is to anticipate (`peer_kind_of`).
"""

from __future__ import annotations

import numpy as np

from webapp.recognition import team
from webapp.recognition.tracks import Track, actions, play_began, states

KINDS = ("motion", "ball", "role", "heading", "heading_play")
BEHAVIOUR_KINDS = ("heading", "heading_play")  # what the product's regression may read for behaviours (`kinds_of`)
SINCE_PLAY_BEGAN_S = 15.0  # the scale of `since_play_began`: the span of a kick-off (its 10 s and the first runs)


def kind_of(task: str) -> str:
    """The features the product's regression reads for a task unless told (of `kinds_of`)."""
    return "role" if task == "role" else "heading"


def kinds_of(task: str) -> tuple[str, ...]:
    """The features the product's regression may read for a task, which choice.choose chooses between. To
    anticipate, the regression reads where the robot is heading only: with how lately play began its confidence
    overstated how often it is right (expected calibration error 0.055 over 5 folds by player on the shared half,
    against 0.037 without), for a macro-F1 of 0.715 against 0.713."""
    return {"role": ("role",), "recognise": BEHAVIOUR_KINDS}.get(task, ("heading",))


def peer_kind_of(task: str) -> str:
    """The features the peers read for a task."""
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
    return track.derived(("features", goal_x, kind), lambda tr: _window_features(tr, goal_x, kind))


def _window_features(track: Track, goal_x: float, kind: str) -> np.ndarray:
    if kind == "heading":
        return heading(track, goal_x)
    if kind == "heading_play":
        return np.append(window_features(track, goal_x, "heading"), since_play_began(track))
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


RECENT = 3  # states: the newest moves `heading` reads besides the whole view's (0.9 s)


def heading(track: Track, goal_x: float) -> np.ndarray:
    """Where the robot is heading at the end of what is seen: how its distances to both goals changed over the view
    and over its newest moves, which way it faces, where it stands, and where it last saw the ball (relative to
    itself and on the field; zeros, and a flag of 0, when it saw none). Robots walk facing where they go, and go
    for the ball: the two tell a turn coming before the moves show it."""
    s = states(track, goal_x)
    whole, recent = s[-1] - s[0], s[-1] - s[max(0, len(s) - 1 - RECENT)]
    facing = track.theta[-1]
    ball = last_ball(track)
    ball_x = ball[0] + track.x[-1] if ball[2] else 0.0
    return np.array(
        [
            whole[2] - whole[0],
            whole[0],
            whole[2],
            recent[0],
            recent[2],
            np.cos(facing),
            np.sin(facing),
            track.x[-1],
            track.y[-1],
            track.x[-1] - track.x[0],
            track.y[-1] - track.y[0],
            *ball[:2],
            ball_x,
            ball[2],
        ]
    )


def since_play_began(track: Track) -> float:
    """How lately play began (a kick-off, play resumed) at the end of what is seen: 1 then, falling off over
    SINCE_PLAY_BEGAN_S, 0 where the poses do not tell. After its kick-off a team goes forward; a robot standing
    still then is waiting for the ball to come into play, not about to fall back."""
    began = play_began(track.play, float(track.t[-1]))
    return 0.0 if began is None else float(np.exp(-(track.t[-1] - began) / SINCE_PLAY_BEGAN_S))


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
