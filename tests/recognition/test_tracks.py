"""The stretches of play that poses tell: when the play going on at a time began, from the poses up to it only."""

from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from webapp.recognition.features import window_features
from webapp.recognition.labels import tracks_from_poses
from webapp.recognition.model import Grid, MarkovChainClassifier
from webapp.recognition.tracks import STEP, Track, play_began, states, stretches_of_play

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


def _track(rng: np.random.Generator, n: int, play: np.ndarray | None) -> Track:
    t = np.arange(n) * STEP
    return Track("b2", t, *(rng.uniform(-4000, 4000, size=(2, n))), rng.uniform(-3, 3, n), play=play)


def _fresh(track: Track) -> Track:
    """The same fields in a track that has worked nothing out yet."""
    return Track(track.agent, track.t, track.x, track.y, track.theta, track.ball, track.team, track.play)


def _read(track: Track) -> list[np.ndarray]:
    """What the models read of a track: the states, the features of each kind, what the chain reads."""
    chain = MarkovChainClassifier(4500.0, Grid(4, 2, 9000.0, 6000.0), angles=False, context=("team",))
    return [
        states(track, 4500.0),
        *(window_features(track, 4500.0, kind) for kind in ("heading", "heading_play", "role")),
        *chain._prepare(track),
    ]


@settings(max_examples=60, deadline=None)
@given(
    seed=st.integers(0, 2**16),
    changes=st.lists(st.sampled_from(["x", "theta", "play", "team", "view"]), min_size=1, max_size=6),
)
def test_what_a_track_works_out_is_what_a_fresh_track_with_its_fields_works_out(seed, changes):
    """Worked out once and kept: after a field is set, what is read is worked out afresh, never the old answer."""
    rng = np.random.default_rng(seed)
    track = _track(rng, 12, np.array([[0.0, np.inf]]))
    for change in changes:
        _read(track)  # worked out, and kept
        if change == "view":
            view = track.derived(("view", 0, 8), lambda tr: tr.slice(0, 8))
            assert track.derived(("view", 0, 8), lambda tr: tr.slice(0, 8)) is view  # asked again: the same one
            track = view
        elif change == "play":
            track.play = None if track.play is not None else np.array([[float(rng.uniform(0, 3)), np.inf]])
        elif change == "team":
            track.team = rng.uniform(-1, 1, size=(len(track), 4))
        else:
            setattr(track, change, rng.uniform(-3000, 3000, len(track)))
        for found, expected in zip(_read(track), _read(_fresh(track)), strict=True):
            np.testing.assert_array_equal(found, expected)


def test_what_is_worked_out_is_read_only_as_every_reader_shares_it():
    track = _track(np.random.default_rng(0), 12, None)
    s = states(track, 4500.0)
    with pytest.raises(ValueError, match="read-only"):
        s[0, 0] = 0.0
    assert states(track, 4500.0) is s and states(track, -4500.0) is not s
