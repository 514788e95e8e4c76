"""The stretches of play that poses tell: when the play going on at a time began, from the poses up to it only."""

from types import SimpleNamespace

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from webapp.recognition.labels import tracks_from_poses
from webapp.recognition.tracks import play_began, stretches_of_play

# times on a coarse grid, so that poses in play and out of play often share a time
poses = st.lists(st.tuples(st.integers(0, 40).map(lambda k: k / 2), st.sampled_from([True, False, None])), max_size=40)


def began_by_definition(rows: list[tuple[float, bool | None]], t: float) -> float | None:
    """The first pose in play after the newest pose out of play up to t, read straight off the poses."""
    stopped = [s for s, playing in rows if s <= t and playing is False]
    if not stopped:
        return None
    after = [s for s, playing in rows if max(stopped) < s <= t and playing is not False]
    return min(after) if after else None


@settings(max_examples=300, deadline=None)
@given(rows=poses, t=st.integers(-1, 42).map(lambda k: k / 2 + 0.25 * (k % 3 == 0)))
def test_play_began_is_the_first_pose_in_play_after_the_newest_out_of_play(rows, t):
    play = stretches_of_play([s for s, _ in rows], [p for _, p in rows])
    assert play_began(play, t) == began_by_definition(rows, t)


@settings(max_examples=300, deadline=None)
@given(rows=poses, t=st.integers(0, 40).map(lambda k: k / 2))
def test_when_play_began_at_t_depends_only_on_the_poses_up_to_t(rows, t):
    up_to_t = [(s, p) for s, p in rows if s <= t]
    whole = stretches_of_play([s for s, _ in rows], [p for _, p in rows])
    known = stretches_of_play([s for s, _ in up_to_t], [p for _, p in up_to_t])
    assert play_began(whole, t) == play_began(known, t)


def test_a_half_with_a_stoppage_has_two_stretches_and_every_track_knows_them():
    def pose(agent: str, t: float, playing: bool) -> SimpleNamespace:
        return SimpleNamespace(agent=agent, t=t, x=100.0 * t, y=0.0, theta=0.0, playing=playing)

    rows = [pose(a, t / 2, 5 <= t / 2 < 40 or t / 2 >= 70) for a in ("b1", "b2") for t in range(200)]
    play = stretches_of_play([p.t for p in rows], [p.playing for p in rows])
    assert play.tolist() == [[5.0, 40.0], [70.0, np.inf]]
    assert play_began(play, 4.5) is None  # before the kick-off
    assert play_began(play, 20.0) == 5.0 and play_began(play, 39.9) == 5.0
    assert play_began(play, 55.0) is None  # the stoppage
    assert play_began(play, 99.5) == 70.0
    tracks = tracks_from_poses(rows)
    assert len(tracks) == 4  # each robot's play before and after the stoppage
    assert all(np.array_equal(track.play, play) for track in tracks)
    assert all(np.array_equal(track.slice(2, 5).play, play) for track in tracks)
    # poses without the mark count as play: nothing tells when it began
    assert stretches_of_play([0.0, 1.0], [None, None]).shape == (0, 2)
