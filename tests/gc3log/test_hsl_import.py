"""HSL GameController logs (the same format as GameController 3's: its core is the same code) through the same
command: the division's rule set, the HSL's actions and penalty names, play stopped, free kicks, cautions and the
sending-off, and the monitor held against every game state the log recorded.

The games are written by the tests (logs.LogWriter, trees "hsl19" of April 2026 and "hsl20" of RoboCup 2026) as the
HSL GameController's core writes them: types.rs (Game.stopped, Player.cautions, the Phase of extra time),
actions/stop_play.rs, start_set_play.rs, penalize.rs of RoboCup-HumanoidSoccerLeague/GameController.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from sqlmodel import Session, select

from tests.gc3log.logs import LogWriter, remaining
from tests.gc3log.test_import import import_command
from webapp.db import make_engine, upgrade
from webapp.gc3log.importer import import_log
from webapp.models import Event, Match


@pytest.fixture
def session(db_url):
    upgrade(db_url)
    with Session(make_engine(db_url)) as s:
        yield s


def hsl_game(tree: str, path: Path) -> LogWriter:
    """Kick-off, a pushing call, a direct free kick that stops play, a caution, play stopped and resumed by the
    referee, the second caution (a sending-off), a throw-in whose time runs out, a goal, the half's end."""
    w = LogWriter(tree, home=5, away=4, players=5, messages=12000)
    w.state()
    w.run(2, status=True)
    w.set_state("ready", "startSetPlay", {"side": "home", "setPlay": "kickOff"})
    w.run(30, status=True)
    w.set_state("set", "waitForSetPlay")
    w.run(2)
    w.set_state("playing", "freeSetPlay")
    w.run(20, status=True)
    w.penalize("away", 2, "pushing", "pushing", 30)
    w.run(5, status=True)
    if tree == "hsl20":  # the robot is off the field: the operator starts its timer (unpenalize.rs)
        w.start_penalty_timer("away", 2, 30)
        w.run(2, status=True)
    w.free_kick("home", "directFreeKick")
    w.run(10, status=True)  # play stopped: the half's clock, the free kick's and the penalty's stand
    w.stop_play(resume=True)
    w.run(12, status=True)
    w.finish_set_play()  # the ball moved
    w.run(3)
    w.caution("away", 3)
    w.run(5, status=True)
    w.stop_play()
    w.run(4)
    w.stop_play(resume=True)
    w.run(4)
    w.caution("away", 3)  # the second: sent off
    w.run(5, status=True)
    w.free_kick("away", "throwIn")
    w.stop_play(resume=True)
    w.run(45)  # its 45 s run out
    w.finish_set_play()
    w.run(5)
    w.goal("home")
    w.run(10)
    w.set_state("set", "waitForSetPlay")
    w.set_state("playing", "freeSetPlay")
    w.run(10)
    w.finish_half()
    w.write(path)
    return w


@pytest.mark.parametrize(("tree", "version"), [("hsl19", 19), ("hsl20", 20)])
def test_an_hsl_log_is_imported_under_its_divisions_rules(session, tmp_path, tree, version):
    path = tmp_path / f"log_{tree}_B-Human_Berlin-United.yaml"
    w = hsl_game(tree, path)
    match, summary = import_log(session, path)
    assert match.rule_set == "hsl-2026-middle-advanced"  # params.yaml's division middle, five players a team
    assert (match.home_team, match.away_team) == ("B-Human", "Berlin United")  # the HSL's config/teams.yaml
    assert summary["metadata"]["control_data"] == version and summary["metadata"]["division"] == "middle"
    assert summary["intact"] and summary["damaged"] == 0
    assert summary["found"] == 0 and summary["checked"] == summary["entries"]["gameState"] > 15
    assert {"stopPlay", "startSetPlay", "penalize", "finishSetPlay"} <= set(summary["actions"])
    events = list(session.exec(select(Event).where(Event.match_id == match.id).order_by(Event.seq)))
    contents = [e.args.get("content") for e in events]
    assert contents.count("play(stopped)") == 3 and contents.count("play(resumed)") == 3
    assert "setPlay(directFreeKick, home)" in contents and "setPlay(throwIn, away)" in contents
    assert contents.count("'caution'") == 2
    penalties = [e.args.get("penalty") for e in events if e.args.get("state") == "timed-penalty-started"]
    assert "pushing" in penalties and "sentOff" in penalties and ("cautioned" in penalties) == (version == 20)
    # the HSL's statistics columns: its calls and set plays
    stats = summary["statistics"]
    assert stats["away"]["penalties"]["caution"] == 2 and stats["away"]["penalties"]["pushing"] == 1
    assert stats["home"]["set_plays_for"]["directFreeKick"] == 1 and stats["away"]["set_plays_for"]["throwIn"] == 1
    # the monitor's half clock stood while play was stopped, as the GameController's did
    from tests.gc3log.test_import import _replayed

    monitor = _replayed(session, match)
    last = max(e.t for e in events)
    ran = w.half - remaining(w.game["primaryTimer"])
    assert monitor.state(last).clock.played == pytest.approx(ran, abs=1.0)
    assert last < ran + 0.5  # match time is the GameController's clock, which stood 22 s of the game
    robots = monitor.state(last).robots
    assert robots["o3"].penalty == "sentOff" and robots["o3"].cautions == 0


def test_an_hsl_log_goes_through_the_same_command(db_url, tmp_path):
    path = tmp_path / "log_hsl.yaml"
    hsl_game("hsl20", path)
    run = import_command(db_url, path)
    assert run.returncode == 0, run.stderr
    assert "0 differences from the monitor" in run.stdout
    with Session(make_engine(db_url)) as s:
        (match,) = s.exec(select(Match)).all()
        assert match.rule_set == "hsl-2026-middle-advanced"


def test_an_hsl_game_state_with_a_value_it_cannot_have_is_skipped_with_its_line(session, tmp_path):
    """types.rs: `stopped` is a bool and a robot's cautions a u8; anything else in a game state is listed as
    skipped (the game states around it are imported)."""
    w = LogWriter("hsl20", home=5, away=4, players=5, messages=12000)
    w.state()
    w.game["stopped"] = "yes"
    w.state()
    w.game["stopped"] = False
    w.game["teams"]["home"]["players"][0]["cautions"] = 300
    w.state()
    w.game["teams"]["home"]["players"][0]["cautions"] = 1
    w.state()
    _, summary = import_log(session, w.write(tmp_path / "log.yaml"))
    whats = [d["what"] for d in summary["damage"]]
    assert summary["damaged"] == 2 and summary["checked"] == 2
    assert any("stopped is not true or false" in x for x in whats)
    assert any("cautions is not a count: 300" in x for x in whats)
