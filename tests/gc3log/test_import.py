"""`touchline import gc3-log`: GameController 3 logs written by the tests (both trees' forms), through the real
store, the real command line and the real pages; the monitor held against every game state of the log."""

from __future__ import annotations

import base64
import json
import subprocess
import sys
from pathlib import Path

import pytest
from sqlmodel import Session, select

from tests.gc3log.logs import LogWriter, Tagged, whole_game
from webapp import store
from webapp.db import make_engine, upgrade
from webapp.gc3log.importer import LogRefused, import_log
from webapp.models import Event, GameControllerLog, Match, Pose
from webapp.monitor.fold import EventView, fold
from webapp.society.spec import load_society


@pytest.fixture
def session(db_url):
    upgrade(db_url)
    with Session(make_engine(db_url)) as s:
        yield s


def import_command(db_url: str, path: Path) -> subprocess.CompletedProcess:
    """`touchline import gc3-log PATH` in a process of its own, against the test's store."""
    return subprocess.run(
        [sys.executable, "-m", "webapp.cli", "import", "gc3-log", str(path)],
        capture_output=True,
        text=True,
        env={"TOUCHLINE_DATABASE_URL": db_url, "PATH": "/usr/bin:/bin"},
        timeout=300,
        check=False,
    )


def _events(session, match_id) -> list[Event]:
    return list(session.exec(select(Event).where(Event.match_id == match_id).order_by(Event.seq)))


def _replayed(session, match):
    society = load_society(match.rule_set)
    agents = store.agent_kinds(session, match.id)
    events = [EventView(e.seq, e.t, e.actor, e.act, e.args, e.corrects_seq) for e in _events(session, match.id)]
    teams = {k: "home" if k.startswith("b") else "away" for k in agents if k[0] in "bo"}
    return fold(society, {"h4": "GC-op"}, agents, events, teams=teams)


@pytest.mark.parametrize(("tree", "rule_set"), [("2023", "spl-2023"), ("2025", "spl-2025")])
def test_a_whole_game_is_imported_and_the_monitor_follows_every_game_state(session, tmp_path, tree, rule_set):
    """Every entry kind and action type (logs.whole_game): the match gets the teams, the rule set of the log's
    GameController, the GC-op's events, the robots' poses; the monitor agrees with each game state logged."""
    path = tmp_path / f"log_{tree}-07-08_10-00-00_B-Human_HTWK.yaml"
    whole_game(tree, path, messages=40)
    match, summary = import_log(session, path)
    assert (match.home_team, match.away_team, match.rule_set) == ("B-Human", "HTWK Robots", rule_set)
    assert summary["metadata"]["teams"]["home"] == {
        "number": 5,
        "name": "B-Human",
        "field_player": "black",
        "goalkeeper": "blue",
    }
    assert summary["intact"] and summary["damaged"] == 0
    assert summary["found"] == 0
    # this game's budget of 40 team messages is not the rule set's (params.yaml: 1200): listed, not a finding
    (differs,) = summary["parameters"]
    assert differs["name"] == "messageBudget" and "messagesPerTeam is 40" in differs["what"]
    assert summary["checked"] == summary["entries"]["gameState"] > 80
    assert set(summary["actions"]) >= {
        "addExtraTime", "finishHalf", "finishPenaltyShot", "finishSetPlay", "freePenaltyShot", "freeSetPlay",
        "globalGameStuck", "goal", "penalize", "selectPenaltyShotPlayer", "startPenaltyShootout", "startSetPlay",
        "substitute", "switchHalf", "switchTeamMode", "teamMessage", "timeout", "undo", "unpenalize",
        "waitForPenaltyShot", "waitForSetPlay",
    }  # fmt: skip
    assert summary["status"]["monitor requests"] == 1 and summary["status"]["Visual Referee Challenge"] == 1
    assert summary["team_messages"]["home"] == {"team": 5, "messages": 41, "budget": 40, "over_budget": 1, "illegal": 0}
    events = _events(session, match.id)
    contents = [e.args.get("content") for e in events]
    assert "gameSituation(IllegalCommunication, home)" in contents  # team_message.rs: over the budget
    assert "clockRaised(8)" in contents  # the timeout's rewind (timeout.rs)
    undone = {e.seq: e for e in events if e.corrects_seq is not None}
    taken_back = [next(e for e in events if e.seq == u.corrects_seq) for u in undone.values()]
    assert [(e.act, e.args.get("content") or e.args.get("robot")) for e in taken_back] == [
        ("inform", "gameSituation(GoalScored, away)"),  # undo.rs: the goal was not one ...
        ("adjust-clock", "o4"),  # ... nor the call of o4: its penalty's start is taken back
    ]
    assert {e.source for e in events} <= {"gc3-log", "gc3-log user", "gc3-log timer", "gc3-log network"}
    # the first half's clock ran 614 s: 600, the 8 s a timeout gave back, the 1 s and 2 s two undos took back with
    # the games they restored (undo.rs), and 3 s overflowing below 0 until the half was finished
    half = next(e for e in events if e.act == "adjust-clock" and e.args.get("state") == "half-game")
    assert half.t == 614
    state = _replayed(session, match).state(half.t + 700)
    assert state.score == {} and state.clock.illegal_communication == ["home"]  # 2 goals of home: now 0
    shootout = state.clock.shootout
    assert shootout is not None and shootout.goals == {"away": 1} and shootout.shots == {"home": 1, "away": 1}
    poses = session.exec(select(Pose).where(Pose.match_id == match.id)).all()
    assert len(poses) == summary["poses"] == summary["status"]["poses"] > 10_000
    assert {p.agent for p in poses} == {f"b{n}" for n in range(1, 8)} | {f"o{n}" for n in range(1, 8)}
    stats = summary["statistics"]
    assert stats["home"]["goals"] == 2 and stats["away"]["goals"] == 0 and stats["away"]["timeouts"] == 1


def test_a_log_is_imported_once(session, tmp_path):
    path = whole_game("2023", tmp_path / "log.yaml", messages=40, status=False) and tmp_path / "log.yaml"
    match, _ = import_log(session, path)
    before = len(_events(session, match.id))
    with pytest.raises(LogRefused, match=f"already imported, into match {match.id}"):
        import_log(session, path)
    assert len(session.exec(select(Match)).all()) == 1 and len(_events(session, match.id)) == before


def _minimal(tmp_path: Path, name: str = "log.yaml") -> LogWriter:
    w = LogWriter("2023")
    w.state()
    w.set_state("ready", "startSetPlay", {"side": "home", "setPlay": "kickOff"})
    w.run(3, status=True)
    w.set_state("set")
    w.set_state("playing", "freeSetPlay")
    w.run(3, status=True)
    return w


def test_a_damaged_log_imports_what_is_sound_and_says_what_it_skipped_and_where(session, tmp_path):
    """A cut-off end, an unknown tag, an unknown action, bad base64, a state GameController 3 has not: each is
    skipped with its line; everything else is imported."""
    w = _minimal(tmp_path)
    w.item(Tagged("statusMessage", host="10.0.5.1", data="not base64!"))
    w.action("teleportBall", {"side": "home"})
    w.game["state"] = "dancing"
    w.state()
    w.game["state"] = "playing"
    w.goal("home")
    path = w.write(tmp_path / "log.yaml", end=False)
    text = path.read_text()
    text += "- timestamp:\n    secs: 99\n    nanos: 0\n  entry: !wizard\n    spell: 1\n"
    text += "- timestamp:\n    secs: 100\n    nanos: 0\n  entry: !gameState\n    phase: [unclosed\n"
    path.write_text(text)
    lines = text.splitlines()
    match, summary = import_log(session, path)
    damage = {d["what"].split(":")[0]: d["line"] for d in summary["damage"]}
    data_line = next(i for i, line in enumerate(lines) if "not base64!" in line)
    item_line = max(i for i in range(data_line) if lines[i].startswith("- ")) + 1  # the item's first line, 1-based
    assert damage["a status message whose data is not base64"] == item_line
    assert "an action GameController 3 does not have" in damage
    assert "a game state GameController 3 cannot have" in damage
    assert damage["unknown tag !wizard"] == 1 + next(i for i, line in enumerate(lines) if "!wizard" in line)
    assert any(k.startswith("not YAML the GameController writes") for k in damage)
    assert any(k.startswith("no end entry") for k in damage) and not summary["intact"]
    contents = [e.args.get("content") for e in _events(session, match.id)]
    assert "gameSituation(GoalScored, home)" in contents  # what came after the damage is imported
    row = session.exec(select(GameControllerLog)).one()
    assert row.summary["damaged"] == len(summary["damage"]) == 6


@pytest.mark.parametrize(
    ("first", "why"),
    [
        ("- timestamp:\n    secs: 0\n    nanos: 0\n  entry: end\n", "the first entry is end, not the log's metadata"),
        ("- timestamp:\n    secs: 0\n    nanos: 0\n  entry: !metadata\n    creator: x\n", "the metadata has no params"),
        ("no log at all\n", "the first entry, the log's metadata, is unreadable"),
    ],
)
def test_a_log_without_its_metadata_is_refused_with_the_line_and_leaves_nothing(session, tmp_path, first, why):
    path = tmp_path / "log.yaml"
    path.write_text(first + "- timestamp:\n    secs: 1\n    nanos: 0\n  entry: end\n")
    with pytest.raises(LogRefused, match=why) as info:
        import_log(session, path)
    assert info.value.line == 1
    assert session.exec(select(Match)).all() == [] and session.exec(select(GameControllerLog)).all() == []


def test_a_refusal_half_way_leaves_nothing_behind(session, tmp_path, monkeypatch):
    """The store refuses a batch in the middle of the log (here: the match time limit made tiny): the match made
    for the log, its robots, events and poses all go; the refusal names the line."""
    w = _minimal(tmp_path)
    w.run(100, status=True)
    w.goal("home")
    path = w.write(tmp_path / "log.yaml")
    import webapp.gc3log.importer as importer

    monkeypatch.setattr(importer, "BATCH_POSES", 50)
    original = store.add_poses

    def refusing(session_, match_id, poses, loc=("body",), bounded=True):
        if any(p.t > 50 for p in poses):
            from webapp.errors import InputError

            raise InputError.at([*loc, 0, "t"], "beyond what this test lets a match hold", "too_late")
        return original(session_, match_id, poses, loc, bounded)

    monkeypatch.setattr(store, "add_poses", refusing)
    with pytest.raises(LogRefused, match="beyond what this test lets a match hold") as info:
        import_log(session, path)
    assert info.value.line > 1
    for table in (Match, Event, Pose, GameControllerLog):
        assert session.exec(select(table)).all() == [], table


def test_a_log_imports_into_a_given_match_after_what_it_holds(session, tmp_path):
    w = _minimal(tmp_path)
    path = w.write(tmp_path / "log.yaml")
    from webapp.gamecontroller.matches import open_match
    from webapp.models import MatchCreate

    target = open_match(
        session, MatchCreate(name="final", home_team="B-Human", away_team="HTWK", rule_set="spl-2023"), "GC op", ("t",)
    )
    match, summary = import_log(session, path, target)
    assert match.id == target.id and summary["events"] > 0
    assert [e.seq for e in _events(session, match.id)] == list(range(1, summary["events"] + 1))


def test_a_log_the_monitor_cannot_follow_is_a_finding(session, tmp_path):
    """A log whose penalty timer says other than the monitor counts (here a robot's timer left standing while
    the game plays on): each such game state is reported with its line, match time and what differs."""
    w = _minimal(tmp_path)
    w.penalize("away", 2, "pushing", "playerPushing", 45)
    w.run(20)
    w.game["teams"]["away"]["players"][1]["penaltyTimer"]["remaining"] = [45, 0]  # not what timer.rs counts
    w.action("penalize", {"side": "home", "player": 3, "call": "pushing"})
    w.game["teams"]["home"]["players"][2] = {
        "penalty": "playerPushing",
        "penaltyTimer": w.game["teams"]["away"]["players"][1]["penaltyTimer"],
    }
    w.state()
    _, summary = import_log(session, w.write(tmp_path / "log.yaml"))
    assert summary["found"] >= 1
    finding = summary["findings"][0]
    assert finding["what"] == "o2: 45 s of its penalty left in the log, 25 s by the monitor"
    assert finding["line"] > 1 and finding["t"] == 23  # 3 s of playing, then 20: the match clock


def test_the_logs_own_parameters_against_the_rule_set_are_listed(session, tmp_path):
    w = LogWriter("2023", half=300)
    w.state()
    _, summary = import_log(session, w.write(tmp_path / "log.yaml"))
    assert summary["found"] == 0 and summary["parameters"][0]["what"] == (
        "the log's halfDuration is 300, the rule set spl-2023's halfDuration 600 s: the monitor judges by the rule set"
    )


def test_the_command_line_imports_a_log_with_progress_and_the_page_and_api_show_it(db_url, tmp_path, client):
    """`touchline import gc3-log FILE`: one match per log, progress on the terminal; then the match page shows the
    SPL's statistics and the API answers the summary."""
    path = tmp_path / "log_2023-07-08_10-00-00_B-Human_HTWK-Robots.yaml"
    whole_game("2023", path, messages=40)

    def command():
        return import_command(db_url, path)

    done = command()
    assert done.returncode == 0, done.stderr
    assert "entries read (line" in done.stdout and "0 differences from the monitor" in done.stdout
    assert "1 of the log's parameters not the rule set's" in done.stdout and "messagesPerTeam is 40" in done.stdout
    again = command()
    assert again.returncode == 2 and "already imported, into match 1" in again.stderr
    logs = client.get("/api/matches/1/gc3-logs").json()
    assert len(logs) == 1 and logs[0]["summary"]["statistics"]["home"]["goals"] == 2
    page = client.get("/matches/1").text
    assert 'id="gc3-statistics-1"' in page and "B-Human (5; black, goalkeeper blue)" in page
    assert '<td data-stat="goals">2</td>' in page and "41 of 40" in page


def test_a_status_message_of_the_log_is_a_pose_at_its_own_time(session, tmp_path):
    """The status message's time in the log, on the match clock: within the running second of the last control
    data, as the bridge stamps one (poses.py); the message's own values as sent (RGrt version 4)."""
    w = _minimal(tmp_path)
    w.now += 0.25
    w.status(5, 4, x=1234.5, y=-600.0, theta=0.5, fallen=1, ball_age=2.5, ball=(300.0, -20.0))
    match, _ = import_log(session, w.write(tmp_path / "log.yaml"))
    pose = session.exec(select(Pose).where(Pose.match_id == match.id, Pose.agent == "b4", Pose.x == 1234.5)).one()
    assert (pose.y, pose.theta, pose.fallen, pose.ball_age, pose.ball_x, pose.ball_y) == (
        -600.0,
        0.5,
        True,
        2.5,
        300.0,
        -20.0,
    )
    assert pose.t == pytest.approx(3.25, abs=0.01) and pose.playing


def test_raw_data_of_the_log_is_base64_of_the_datagram(tmp_path):
    """logger.rs writes the datagram's bytes as base64 (the writer here does the same): a guard on the writer."""
    w = _minimal(tmp_path)
    text = w.write(tmp_path / "log.yaml").read_text()
    data = next(line.split("data: ")[1] for line in text.splitlines() if "data: " in line)
    assert base64.b64decode(data)[:4] == b"RGrt" and json.dumps(data)
