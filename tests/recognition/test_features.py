"""Where a robot is heading at the end of a view: its moves, which way it faces, and the ball it saw."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from webapp.recognition.features import (
    SINCE_PLAY_BEGAN_S,
    heading,
    kind_of,
    kinds_of,
    peer_kind_of,
    since_play_began,
    window_features,
)
from webapp.recognition.tracks import Track

GOAL_X = 4500.0
N = 11


def walk(x0: float, speed: float, facing: float, ball: tuple[float, float] | None = None) -> Track:
    t = np.arange(N) * 0.3
    x = x0 + speed * t
    b = None if ball is None else np.tile(np.array(ball, dtype=float), (N, 1))
    return Track("m:b2", t, x, np.zeros(N), np.full(N, facing), b)


@settings(max_examples=60, deadline=None)
@given(
    x0=st.floats(-3000, 3000),
    speed=st.floats(100, 400),
    ball=st.none() | st.tuples(st.floats(-4500, 4500), st.floats(-3000, 3000)),
)
def test_heading_says_which_goal_the_robot_closes_on_and_where_it_saw_the_ball(x0, speed, ball):
    ahead, back = heading(walk(x0, speed, 0.0, ball), GOAL_X), heading(walk(x0, -speed, np.pi, ball), GOAL_X)
    # towards the opponent goal: its distance shrinks and the own goal's grows, over the view and its newest moves
    assert ahead[0] < 0 < back[0] and ahead[2] < 0 < back[2] and ahead[1] > 0 > back[1]
    assert ahead[4] < 0 < back[4] and ahead[3] > 0 > back[3]
    assert ahead[5] == 1.0 and back[5] == -1.0  # it faces where it walks
    if ball is None:
        assert list(ahead[11:]) == [0.0, 0.0, 0.0, 0.0]  # no ball seen: zeros and a flag of 0
    else:
        end = x0 + speed * 0.3 * (N - 1)
        want = [ball[0] - end, ball[1], ball[0], 1.0]  # relative to the robot, on the field, seen
        assert np.allclose(ahead[11:], want, atol=1e-6)


def test_the_product_reads_heading_and_the_peers_the_thesis_states():
    track = walk(0.0, 300.0, 0.0, (1000.0, 0.0))
    assert kind_of("recognise") == kind_of("anticipate") == "heading" and kind_of("role") == "role"
    assert (peer_kind_of("recognise"), peer_kind_of("anticipate"), peer_kind_of("role")) == ("motion", "ball", "role")
    assert np.array_equal(window_features(track, GOAL_X, "heading"), heading(track, GOAL_X))
    assert len(window_features(track, GOAL_X, "motion")) != len(heading(track, GOAL_X))


def test_the_product_may_read_how_lately_play_began_to_recognise_only():
    assert kinds_of("recognise") == ("heading", "heading_play")
    assert kinds_of("anticipate") == ("heading",) and kinds_of("role") == ("role",)
    track = walk(0.0, 300.0, 0.0)
    assert np.array_equal(window_features(track, GOAL_X, "heading_play")[:-1], heading(track, GOAL_X))


@settings(max_examples=60, deadline=None)
@given(began=st.floats(-60, 2.5), stopped=st.none() | st.floats(3.1, 60))
def test_how_lately_play_began_is_one_then_falls_off_and_zero_where_unknown(began, stopped):
    track = walk(0.0, 300.0, 0.0)  # its view ends at 3 s
    assert since_play_began(track) == 0.0  # the poses do not tell
    track.play = np.array([[began, np.inf if stopped is None else stopped]])
    value = since_play_began(track)
    assert np.isclose(value, np.exp(-(3.0 - began) / SINCE_PLAY_BEGAN_S))
    assert window_features(track, GOAL_X, "heading_play")[-1] == value
    track.play = np.array([[began, 2.5]])  # play stopped before the view's end: a stoppage
    assert since_play_began(track) == 0.0
    newer = walk(0.0, 300.0, 0.0)
    newer.play = np.array([[began + 0.5, np.inf]])
    assert since_play_began(newer) > value  # play that began later began more lately
