"""The bridge beside an HSL GameController (control data 19 and 20), over loopback UDP: it opens a match under the
division's rule set, records play stopped, set plays, cautions and goals, and the monitor and the link page show
them (RoboCupGameControlData.h and control_message.rs of RoboCup-HumanoidSoccerLeague/GameController)."""

from __future__ import annotations

import httpx
import pytest

from tests.gamecontroller import test_bridge, wire
from tests.gamecontroller.test_bridge import Field

# the running app beside the GameController's sockets, as the bridge's own tests have it
fake_gc, settings, field = test_bridge.fake_gc, test_bridge.settings, test_bridge.field

BLUE, RED = 35, 23  # the teams the bridge's settings name (test_bridge)


def hsl(field: Field, version: int, **kw) -> None:
    """One packet as the HSL GameController sends it to the players, twice (every half second)."""
    for _ in range(2):
        field.number += 1
        field.control(wire.control_hsl(version=version, packet_number=field.number, **kw))


def sides(blue_players=(), score=0, budget=12000):
    return (
        {"number": BLUE, "score": score, "message_budget": budget, "players": list(blue_players)},
        {"number": RED, "message_budget": 11990},
    )


def test_an_hsl_gamecontroller_of_robocup_2026_opens_a_match_and_its_game_is_recorded(field):
    hsl(field, 20, state=0, kicking_team=BLUE, teams=sides())
    hsl(field, 20, state=1, kicking_team=BLUE, teams=sides())
    field.settle(lambda: any(m["status"] == "live" for m in field.get("/api/matches")))
    (match,) = field.get("/api/matches")
    assert match["rule_set"] == "hsl-2026-middle-advanced"  # competitionType 1, five players
    assert match["name"].startswith("HSL GameController 7, RoboCup 2026 on")
    mid = match["id"]
    hsl(field, 20, state=3, kicking_team=BLUE, secs_remaining=600, teams=sides())
    hsl(field, 20, state=3, kicking_team=BLUE, secs_remaining=560, teams=sides())
    # a foul: a direct free kick for red, which stops play; the foul's robot cautioned (code 11, 30 s)
    hsl(
        field,
        20,
        state=3,
        stopped=1,
        set_play=1,
        kicking_team=RED,
        secs_remaining=558,
        teams=sides([(0, 0), (11, 30, 1)]),
    )
    field.settle(lambda: field.get(f"/api/matches/{mid}/state")["clock"]["stopped"])
    state = field.get(f"/api/matches/{mid}/state")
    assert state["clock"]["set_play"] == "directFreeKick" and state["clock"]["set_play_team"] == "away"
    assert state["robots"]["b2"]["cautions"] == 1 and state["robots"]["b2"]["penalty"] == "cautioned"
    monitor = httpx.get(f"{field.url}/matches/{mid}/monitor", headers=field.headers, timeout=10).text
    assert 'id="play-stopped"' in monitor and "directFreeKick (away" in monitor
    assert "cautioned" in monitor and ">caution<" in monitor  # b2's penalty and its caution
    link = field.link()
    assert link["division"] == "middle" and link["stopped"] is True and link["version"] == 20
    assert link["budgets"] == {"home": 12000, "away": 11990} and link["budget"]["messageBudget"] == 12000
    page = httpx.get(f"{field.url}/gamecontroller", headers=field.headers, timeout=10).text
    assert "Division: middle" in page and "play stopped" in page and "home 12,000, away 11,990 of 12,000 a team" in page
    # play resumes; later the robot's second caution sends it off; a goal for blue
    hsl(field, 20, state=3, set_play=1, kicking_team=RED, secs_remaining=558, teams=sides([(0, 0), (11, 30, 1)]))
    hsl(field, 20, state=3, kicking_team=RED, secs_remaining=540, teams=sides([(0, 0), (0, 0, 1)]))
    hsl(field, 20, state=3, kicking_team=RED, secs_remaining=500, teams=sides([(0, 0), (12, 0, 0)]))
    hsl(field, 20, state=1, kicking_team=RED, secs_remaining=480, teams=sides([(0, 0), (12, 0, 0)], score=1))
    field.settle(lambda: field.get(f"/api/matches/{mid}/state")["score"] == {"home": 1})
    state = field.get(f"/api/matches/{mid}/state")
    assert state["robots"]["b2"]["penalty"] == "sentOff" and state["robots"]["b2"]["cautions"] == 0
    assert not state["clock"]["stopped"] and state["clock"]["played"] == pytest.approx(120, abs=1)
    contents = [e["args"].get("content") for e in field.gc_events(mid) if e["act"] == "inform"]
    assert contents.count("'caution'") == 2 and contents.count("play(stopped)") == 1
    assert "setPlay(directFreeKick, away)" in contents and "play(resumed)" in contents and "setPlay(none)" in contents
    stored = len(field.events(mid))
    hsl(field, 20, state=1, kicking_team=RED, secs_remaining=480, teams=sides([(0, 0), (12, 0, 0)], score=1))
    field.settle()
    assert len(field.events(mid)) == stored  # the GameController repeats itself; nothing is stored twice


@pytest.mark.parametrize(
    ("version", "division", "players", "rules"),
    [
        (19, 0, 7, "hsl-2026-small-advanced"),
        (19, 0, 4, "hsl-2026-small-foundation"),
        (20, 1, 3, "hsl-2026-middle-foundation"),
        (20, 2, 5, "hsl-2026-large-advanced"),
        (20, 2, 3, "hsl-2026-large-foundation"),
    ],
)
def test_the_rule_set_follows_the_division_and_the_team_size(field, version, division, players, rules):
    hsl(field, version, state=1, competition_type=division, players_per_team=players, kicking_team=BLUE, teams=sides())
    field.settle(lambda: any(m["status"] == "live" for m in field.get("/api/matches")))
    (match,) = field.get("/api/matches")
    assert match["rule_set"] == rules


def test_version_19_warnings_and_its_codes_are_read_as_they_mean(field):
    """Version 19: RobotInfo of 4 bytes with warnings; pushing is code 9, sent off 10."""
    hsl(field, 19, state=3, competition_type=1, kicking_team=BLUE, teams=sides())
    field.settle(lambda: any(m["status"] == "live" for m in field.get("/api/matches")))
    (match,) = field.get("/api/matches")
    hsl(
        field,
        19,
        state=3,
        competition_type=1,
        kicking_team=BLUE,
        secs_remaining=590,
        teams=sides([(0, 0, 0, 1), (9, 30)]),
    )
    field.settle(lambda: field.get(f"/api/matches/{match['id']}/state")["robots"].get("b2", {}).get("penalty"))
    state = field.get(f"/api/matches/{match['id']}/state")
    assert state["robots"]["b2"]["penalty"] == "pushing" and state["robots"]["b1"]["warnings"] == 1
    assert field.link()["era"] == "HSL GameController 6, German Open 2026"
