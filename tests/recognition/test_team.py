"""Where a player is among its team-mates, per sample."""

import numpy as np
import pytest

from webapp.recognition import team
from webapp.recognition.tracks import Track


def line(agent, x, t0=0.0, n=10, y=0.0):
    t = t0 + np.arange(n) * 0.3
    return Track(agent, t, np.full(n, float(x)), np.full(n, float(y)), np.zeros(n))


def test_team_letters_after_the_recording_name():
    assert team.team_of("b3") == ":b" and team.team_of("first-half:o7") == "first-half:o"
    assert team.team_of("a:b2") != team.team_of("c:b2")  # same number, another recording


def test_rank_and_offsets_among_team_mates():
    keeper, back, forward = line("b1", -4000), line("b2", -1000, y=1200), line("b3", 2000, y=-600)
    opponent = line("o1", -4400)
    team.attach([keeper, back, forward, opponent], 4500.0)
    # the deepest; the team's centre at x -1000, y 200
    assert keeper.team[0, :3].tolist() == pytest.approx([0.0, -4000 - (-1000), 200.0])
    assert back.team[0, 0] == pytest.approx(0.5) and forward.team[0, 0] == pytest.approx(1.0)
    assert back.team[0, 2] == pytest.approx(1000.0) and forward.team[0, 2] == pytest.approx(800.0)  # distance in y
    # the team-mate nearest the own goal (-4500, 0): the keeper, for both others; for the keeper, the back
    assert back.team[0, 3] == pytest.approx(500.0) and forward.team[0, 3] == pytest.approx(500.0)
    assert keeper.team[0, 3] == pytest.approx(np.hypot(3500.0, 1200.0))
    assert np.isnan(opponent.team).all()  # alone in its team: unknown, not zero


def test_team_mates_count_only_while_they_are_tracked():
    a = line("b2", 0, n=20)
    b1 = line("b3", 1000, t0=0.0, n=5)  # tracked for the first 1.2 s
    b2 = line("b3", 3000, t0=4.5, n=5)  # and again after a gap
    team.attach([a, b1, b2], 4500.0)
    during_gap = (a.t > 1.2) & (a.t < 4.5)
    assert np.isnan(a.team[during_gap]).all()  # never interpolated across the gap
    assert a.team[0, 0] == 0.0 and a.team[-4, 1] == pytest.approx(-1500.0)
