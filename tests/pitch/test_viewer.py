"""A viewer's controls against a real viser server and the demo match: behaviours under the robots, one robot's
beliefs, the match time moving the scene."""

import numpy as np
import pytest
from sqlmodel import Session

from webapp.demo import load_demo
from webapp.pitch.scene import UNDECIDED_COLOUR, behaviour_colour
from webapp.pitch.service import PitchService, Viewer, belief_markdown

viser = pytest.importorskip("viser")


@pytest.fixture
def viewer(client, app):
    with Session(app.state.engine) as s:
        match, _ = load_demo(s)
    service = PitchService(app.state.engine, "127.0.0.1", 0)
    # the server's own gui and scene stand in for one client's: the same handles, broadcast to every client
    v = Viewer(service, service.server)
    v.match.value = f"{match.id}: {match.name}"  # the scripted demo match (the real one, newer, is listed first)
    yield v, match.id
    v.stop.set()
    service.close()


def test_recognised_behaviours_follow_the_match_time(viewer):
    v, match_id = viewer
    assert v.match_id == match_id
    v.t.value = 60.0
    early = dict(v.scene.behaviours)
    assert {"b1", "b2", "b3", "b4", "b5"} <= set(early)
    for behaviour, confidence in early.values():
        assert behaviour in ("GoToOwnGoal", "GoToOppGoal", "undecided") and 0 <= confidence <= 1
    behaviour, confidence = early["b3"]
    assert v.scene.handles["/labels/b3"].text == f"3 {behaviour} {confidence:.0%}"
    pads = v.scene.handles["/behaviours"]
    everyone = [a for team in v.scene.teams.values() for a in team]
    assert pads.visible
    colours = np.asarray(pads.batched_colors)
    for i, agent in enumerate(everyone):  # each pad in its robot's behaviour colour, under the robot
        expected = behaviour_colour(early[agent][0]) if agent in early else UNDECIDED_COLOUR
        assert tuple(colours[i]) == expected
    home = np.asarray(v.scene.handles["/robots/home"].batched_positions)
    assert np.allclose(np.asarray(pads.batched_positions)[: len(home), :2], home[:, :2])
    v.t.value = 60.5  # within the same match second: the beliefs are not recomputed
    assert v.beliefs_t == 60.0
    v.t.value = 150.0
    assert v.beliefs_t == 150.0 and v.scene.behaviours != early


def test_one_robots_beliefs_and_switching_recognition_off(viewer):
    v, _ = viewer
    v.t.value = 60.0
    v.robot.value = "b3"
    text = v.belief_text.content
    assert text.startswith("**b3**") and "GoToOwnGoal" in text and "GoToOppGoal" in text
    for t in (61.0, 62.0, 63.0):
        v.t.value = t
    assert [h[0] for h in v.history] == [60.0, 61.0, 62.0, 63.0]
    times, *series = v.plot.data
    assert list(times) == [60.0, 61.0, 62.0, 63.0] and len(series) == 2
    assert all(
        abs(a + b - 1) < 0.01 for a, b in zip(*series, strict=False)
    )  # beliefs over the two behaviours sum to one
    v.t.value = 120.0  # a jump starts the plot afresh
    assert len(v.history) == 1 and v.plot is None
    v.recognise.value = False
    assert v.scene.behaviours == {} and v.belief_text.content == ""
    assert v.scene.handles["/labels/b3"].text == "3" and not v.scene.handles["/behaviours"].visible


def test_the_viewer_shows_the_game_at_the_time_shown(viewer, client):
    """The half, the game's state and the clock, as the monitor keeps them (and the state API answers them), on
    the scripted match and on the real one, whose states the status messages tell."""
    v, match_id = viewer
    for t in (20.0, 60.0, 175.0):
        v.t.value = t
        clock = client.get(f"/api/matches/{match_id}/state?t={t}").json()["clock"]
        assert v.game_text.content.startswith(f"**Half {clock['half']}** · {clock['phase']} · ")
    (real,) = [m for m in client.get("/api/matches").json() if m["name"].startswith("Demo (real data)")]
    v.match.value = f"{real['id']}: {real['name']}"
    v.t.value = 100.0
    assert v.game_text.content == "**Half 1** · ready · 8:20 left"  # the messages' secsRemaining at 100 s: 500
    v.t.value = 400.0
    assert v.game_text.content == "**Half 1** · playing · 3:20 left"


def test_without_a_model_the_viewer_says_so():
    assert "No recognition model" in belief_markdown("b3", {}, have_model=False)
    assert "no recent track" in belief_markdown("b3", {}, have_model=True)


def test_the_demo_models_behaviours_have_colours_of_their_own():
    colours = {behaviour_colour(b) for b in ("GoToOwnGoal", "GoToOppGoal", "undecided")}
    assert len(colours) == 3
