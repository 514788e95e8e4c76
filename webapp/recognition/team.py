"""Where a player is among its team-mates at each moment: the coach sees its whole team, and a role is a place in
the formation more than a place on the field (a goalkeeper is the one nearest its own goal, defenders are behind
the midfield, wherever the play is).

Per sample, four numbers: the share of the team-mates tracked at that moment that are deeper (nearer the own goal)
than the player (0: the deepest, 1: the most advanced), the player's offset in x from the team's centre (the mean
of everyone tracked at that moment, the player included), its distance in y from that centre (sides do not
decide a role: a left back and a right back are both defenders), and the distance to the own goal of the team-mate
nearest to it (a keeper who runs out to clear the ball is still the one who comes back nearest the goal). nan when
no team-mate is tracked.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from webapp.recognition.tracks import Track


def team_of(agent: str) -> str:
    """The team letter of an agent key (b: home, o: away), after the recording's name when there is one."""
    recording, _, key = agent.rpartition(":")
    return f"{recording}:{key[0]}"


class _Positions:
    """One player's tracks joined, to ask where it was at given times (only inside a track, never across a gap)."""

    def __init__(self, tracks: Sequence[Track]):
        tracks = sorted(tracks, key=lambda tr: tr.t[0])
        self.t = np.concatenate([tr.t for tr in tracks])
        self.x = np.concatenate([tr.x for tr in tracks])
        self.y = np.concatenate([tr.y for tr in tracks])
        self.segment = np.concatenate([np.full(len(tr), i) for i, tr in enumerate(tracks)])

    def at(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        i = np.clip(np.searchsorted(self.t, q), 1, len(self.t) - 1)
        lo, hi = i - 1, i
        inside = (self.segment[lo] == self.segment[hi]) & (self.t[lo] <= q) & (q <= self.t[hi])
        span = np.maximum(self.t[hi] - self.t[lo], 1e-9)
        w = np.clip((q - self.t[lo]) / span, 0, 1)
        x = np.where(inside, self.x[lo] + w * (self.x[hi] - self.x[lo]), np.nan)
        y = np.where(inside, self.y[lo] + w * (self.y[hi] - self.y[lo]), np.nan)
        return x, y


COLUMNS = 4


def attach(tracks: Sequence[Track], goal_x: float, team: Callable[[str], str] = team_of) -> None:
    """Fill each track's `team` context from the other tracks of its team (the own goal at (-goal_x, 0))."""
    by_player: dict[str, list[Track]] = {}
    for tr in tracks:
        if len(tr):
            by_player.setdefault(tr.agent, []).append(tr)
    where = {agent: _Positions(trs) for agent, trs in by_player.items()}
    for tr in tracks:
        mates = [a for a in where if a != tr.agent and team(a) == team(tr.agent)]
        if not mates or not len(tr):
            tr.team = np.full((len(tr), COLUMNS), np.nan)
            continue
        xs, ys = zip(*(where[a].at(tr.t) for a in mates), strict=False)
        mx, my = np.array(xs), np.array(ys)  # (mates, n)
        seen = np.isfinite(mx)
        n = seen.sum(axis=0)
        deeper = (np.where(seen, mx, np.inf) < tr.x).sum(axis=0)
        cx = (np.where(seen, mx, 0).sum(axis=0) + tr.x) / (n + 1)
        cy = (np.where(seen, my, 0).sum(axis=0) + tr.y) / (n + 1)
        alone = n == 0
        nearest = np.where(seen, np.hypot(mx + goal_x, my), np.inf).min(axis=0)
        tr.team = np.column_stack(
            [
                np.where(alone, np.nan, deeper / np.maximum(n, 1)),
                np.where(alone, np.nan, tr.x - cx),
                np.where(alone, np.nan, np.abs(tr.y - cy)),
                np.where(alone, np.nan, nearest),
            ]
        )
