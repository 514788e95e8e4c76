"""The SPL's statistics from a log, as game_controller_logs/src/statistics.rs defines them, on a log built here:
each expected number is worked out by hand from that definition in the comments beside it."""

from __future__ import annotations

import base64
import copy

from tests.gc3log.logs import LogWriter
from webapp.gc3log import reader
from webapp.gc3log.statistics import Statistics


def evaluate(path) -> dict:
    entries = [e for e in reader.entries(path) if isinstance(e, reader.Entry)]
    stats = Statistics({"home": 5, "away": 13})
    for e in entries:
        if e.kind == "action":
            stats.action(e.body)
        elif e.kind == "gameState":
            stats.game_state(e.at, e.body)
        elif e.kind == "statusMessage":
            raw = base64.b64decode(e.body["data"])
            stats.status(e.at, raw[6], raw[5])  # teamNum, playerNum of RGrt v4
    return stats.result()


def test_goals_timeouts_penalties_and_set_plays_as_statistics_rs_counts_them(tmp_path):
    w = LogWriter("2025", players=5)
    w.state()
    w.set_state("ready", "startSetPlay", {"side": "home", "setPlay": "kickOff"})  # a kick-off: not a column
    w.set_state("set")
    w.set_state("playing", "freeSetPlay")
    w.run(10)
    w.goal("home")  # home goal 1
    w.set_state("set")
    w.set_state("playing", "freeSetPlay")
    w.penalize("away", 2, "foul", "playerPushing", 45)  # away: pushing 1; home: pushing free kick for 1
    w.start_set_play("home", "pushingFreeKick")  # ... and its set play, counted as its own action: for 2
    w.penalize("home", 3, "penaltyKick", "playerPushing", 45)  # home: pushing 2; away: penalty kick for 1
    w.penalize("home", 4, "pushing", "playerPushing", 45)  # home: pushing 3
    w.penalize("away", 4, "playingWithArmsHands", "playingWithArmsHands", 45)  # away: arms/hands 1
    w.start_set_play("away", "kickIn")  # away: kick-in for 1; home: against 1
    before = copy.deepcopy(w.game)
    w.goal("away")  # undone below: not counted
    w.undo(1, before)
    w.set_state("ready", "timeout", {"side": "away"})  # not a real timeout action: counted by its type
    w.timeout("home", 0)  # home: timeout 1
    w.game["teams"]["home"]["illegalCommunication"] = True
    w.set_state("playing", "freeSetPlay")
    w.goal("home")  # illegal communication: not counted
    w.shootout()
    w.shot("home", True)  # shoot-out: not counted
    path = w.write(tmp_path / "log.yaml")
    home, away = (s := evaluate(path))["home"], s["away"]
    assert home["goals"] == 1 and away["goals"] == 0
    assert home["timeouts"] == 1 and away["timeouts"] == 1  # the away "timeout" action above counts as one
    assert home["penalties"]["pushing"] == 2 and away["penalties"]["pushing"] == 1
    assert away["penalties"]["playingWithArmsHands"] == 1 and home["penalties"]["playingWithArmsHands"] == 0
    assert home["set_plays_for"]["pushingFreeKick"] == 2 and away["set_plays_against"]["pushingFreeKick"] == 2
    assert away["set_plays_for"]["penaltyKick"] == 1 and home["set_plays_against"]["penaltyKick"] == 1
    assert away["set_plays_for"]["kickIn"] == 1 and home["set_plays_against"]["kickIn"] == 1
    assert home["team"] == 5 and away["team"] == 13


def test_an_undo_takes_back_its_user_actions_with_the_network_and_timer_actions_between(tmp_path):
    """statistics.rs: `undo {states: n}` pops actions until n of them were the user's."""
    w = LogWriter("2023")
    w.state()
    w.set_state("playing", "freeSetPlay")
    before = copy.deepcopy(w.game)
    w.goal("home")  # a user action ...
    w.team_message("home")  # ... a network one ...
    w.penalize("home", 2, "pushing", "playerPushing", 45)  # ... and a second user action
    w.undo(2, before)  # both user actions go, and the team message between them
    w.penalize("away", 2, "pushing", "playerPushing", 45)
    s = evaluate(w.write(tmp_path / "log.yaml"))
    assert s["home"]["goals"] == 0 and s["home"]["penalties"]["pushing"] == 0
    assert s["away"]["penalties"]["pushing"] == 1


def test_the_time_of_active_players(tmp_path):
    """statistics.rs: for each span between game states in ready, set or playing, the span times the players
    unpenalized whose last status message is at most 4 s before the last time the game stood (or later)."""
    w = LogWriter("2023", players=5)
    w.state()  # t=0, initial: the game stands; last_stopped = 0
    w.now = 1.0
    w.status(5, 1)  # home 1 alive at 1 (within 4 s of 0)
    w.status(13, 1)  # away 1 alive at 1
    w.now = 2.0
    w.set_state("ready", "startSetPlay", {"side": "home", "setPlay": "kickOff"})  # t=2; initial before: stood -> 2
    w.now = 12.0
    w.set_state("set")  # span 2..12 in ready: home 1 (1 + 4 >= 2), away 1: 10 s each
    w.now = 14.0
    w.penalize("away", 1, "pushing", "playerPushing", 45)  # span 12..14 in set: 2 s each
    w.now = 24.0
    w.set_state("playing", "freeSetPlay")  # span 14..24 in set: home 10 s, away 0 (penalized)
    w.now = 30.0
    w.finish_half()  # span 24..30 in playing: home 6 s, away 0
    s = evaluate(w.write(tmp_path / "log.yaml"))
    assert s["home"]["active_players_ms"] == (10 + 2 + 10 + 6) * 1000
    assert s["away"]["active_players_ms"] == (10 + 2) * 1000
    assert s["home"]["ready_set_playing_ms"] == 28_000 and s["home"]["playing_ms"] == 6_000
