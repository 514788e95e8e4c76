"""Trajectories as the thesis prepares them (5.3): resampled to 0.3 s, split at gaps, Savitzky-Golay smoothed,
then each state described by its distance and relative angle to both goals; actions are the differences of
consecutive states.

Frames: the SPL own-team frame (origin at the centre, +x towards the goal the team attacks, own goal at
(-L/2, 0), opponent goal at (+L/2, 0), theta = 0 facing the opponent goal). The thesis text gives its goal
coordinates the other way round from its own orientation convention (5.3.2); Touchline follows the SPL's.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Hashable
from dataclasses import dataclass, field
from typing import Any, TypeVar

import numpy as np
from scipy.signal import savgol_filter

T = TypeVar("T")

STEP = 0.3  # s between states (5.2)
MAX_GAP = (
    3.5  # s without a message: the track is split there (the status messages come at 1-2 Hz; 99% of gaps are shorter)
)
WINDOW, ORDER = 13, 3  # the thesis's Savitzky-Golay window and polynomial order


def wrap(angle):
    """Angles into (-pi, pi]."""
    a = np.mod(np.asarray(angle, dtype=float) + np.pi, 2 * np.pi) - np.pi
    return np.where(a == -np.pi, np.pi, a)


@dataclass
class Track:
    """One robot's resampled, smoothed stretch of play."""

    agent: str
    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    ball: np.ndarray | None = None  # (n, 2) field positions of the ball as the robot saw it, nan when unseen
    team: np.ndarray | None = None  # (n, 4) the player among its team-mates (webapp.recognition.team), nan when alone
    play: np.ndarray | None = None  # (m, 2) the match's stretches of play (`stretches_of_play`), None when unknown
    # what has been worked out from the fields (`derived`): an evaluation reads each window under many models and
    # settings, and works each out once; setting a field forgets them all
    _derived: dict[Hashable, Any] = field(default_factory=dict, init=False, repr=False, compare=False)

    def __setattr__(self, name: str, value: Any) -> None:
        object.__setattr__(self, name, value)
        if name != "_derived" and "_derived" in self.__dict__:
            self._derived.clear()

    def derived(self, key: Hashable, make: Callable[[Track], T]) -> T:
        """`make(self)`, worked out once per `key` (which names everything besides the fields it reads). Arrays come
        back read-only, as every later reader shares them."""
        if key not in self._derived:
            found = make(self)
            for part in found if isinstance(found, tuple) else (found,):
                if isinstance(part, np.ndarray):
                    part.flags.writeable = False
            self._derived[key] = found
        return self._derived[key]

    def __len__(self) -> int:
        return len(self.t)

    def slice(self, start: int, stop: int) -> Track:
        return Track(
            self.agent,
            self.t[start:stop],
            self.x[start:stop],
            self.y[start:stop],
            self.theta[start:stop],
            None if self.ball is None else self.ball[start:stop],
            None if self.team is None else self.team[start:stop],
            self.play,
        )


def segments(t: np.ndarray, max_gap: float = MAX_GAP) -> list[slice]:
    if len(t) == 0:
        return []
    cuts = np.flatnonzero(np.diff(t) > max_gap) + 1
    bounds = [0, *cuts.tolist(), len(t)]
    return [slice(a, b) for a, b in itertools.pairwise(bounds) if b - a >= 2]


def resample(
    agent: str, t, x, y, theta, ball=None, step: float = STEP, max_gap: float = MAX_GAP, smooth: bool = True
) -> list[Track]:
    """Tracks on a regular 0.3 s grid, one per stretch without gaps."""
    t, x, y, theta = (np.asarray(v, dtype=float) for v in (t, x, y, theta))
    order = np.argsort(t, kind="stable")
    t, x, y, theta = t[order], x[order], y[order], np.unwrap(theta[order])
    ball = None if ball is None else np.asarray(ball, dtype=float)[order]
    out = []
    for seg in segments(t, max_gap):
        ts = t[seg]
        grid = np.arange(ts[0], ts[-1] + 1e-9, step)
        if len(grid) < 2:
            continue
        xs, ys, th = (np.interp(grid, ts, v[seg]) for v in (x, y, theta))
        bs = None
        if ball is not None:
            bs = np.column_stack([np.interp(grid, ts, ball[seg, k]) for k in range(2)])
        if smooth:
            xs, ys, th = (savgol(v) for v in (xs, ys, th))
        out.append(Track(agent, grid, xs, ys, wrap(th), bs))
    return out


def stretches_of_play(t, playing) -> np.ndarray:
    """(m, 2) the stretches of play that poses tell, by match time: each begins at the first pose in play after a
    pose out of play (a kick-off, play resumed after a stoppage) and ends at the next pose out of play (inf while
    play goes on). A pose without the mark (None) counts as in play, as `online.in_play_pose` has it; play that is
    on from the first pose has no known beginning and is left out."""
    t = np.asarray(t, dtype=float)
    out_of_play = np.array([p is False for p in playing], dtype=bool)
    t_out, t_in = np.sort(t[out_of_play]), np.sort(t[~out_of_play])
    after = np.searchsorted(t_in, t_out, side="right")
    begins = np.unique(t_in[after[after < len(t_in)]])
    ends_at = np.searchsorted(t_out, begins, side="left")
    ends = np.where(ends_at < len(t_out), t_out[np.minimum(ends_at, max(len(t_out) - 1, 0))], np.inf)
    kept = begins < ends  # a pose in play and one out of play at the same time make no stretch
    return np.column_stack([begins[kept], ends[kept]])


def play_began(play: np.ndarray | None, t: float) -> float | None:
    """When the stretch of play going on at t began; None in a stoppage, or when the poses do not tell."""
    if play is None or not len(play):
        return None
    k = int(np.searchsorted(play[:, 0], t, side="right")) - 1
    return float(play[k, 0]) if k >= 0 and t < play[k, 1] else None


def savgol(values: np.ndarray, window: int = WINDOW, order: int = ORDER) -> np.ndarray:
    """Savitzky-Golay smoothing; the window shrinks (odd, above the order) for short tracks."""
    n = len(values)
    w = min(window, n if n % 2 else n - 1)
    if w <= order:
        return values
    return savgol_filter(values, w, order)


def states(track: Track, goal_x: float) -> np.ndarray:
    """(n, 4): distance to the own goal, relative angle to it, distance to the opponent goal, angle to it."""
    return track.derived(("states", goal_x), lambda tr: _states(tr, goal_x))


def _states(track: Track, goal_x: float) -> np.ndarray:
    own = np.array([-goal_x, 0.0])
    opp = np.array([goal_x, 0.0])
    cols = []
    for g in (own, opp):
        dx, dy = g[0] - track.x, g[1] - track.y
        cols += [np.hypot(dx, dy), wrap(np.arctan2(dy, dx) - track.theta)]
    return np.column_stack(cols)


def actions(state: np.ndarray) -> np.ndarray:
    """Differences of consecutive states (angles wrapped): the moves the robot made."""
    a = np.diff(state, axis=0)
    a[:, 1] = wrap(a[:, 1])
    a[:, 3] = wrap(a[:, 3])
    return a
