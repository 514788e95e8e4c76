"""A log's game state as the control data GameController 3 sends of it (game_controller_msgs/src/control_message.rs
of RoboCup-SPL/GameController3), in both trees' forms (types.rs of 2023 and of today), and the invariant that
what an import records up to an entry depends on the log up to that entry only."""

from __future__ import annotations

import copy
import gzip

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from sqlmodel import Session, select

from tests.gc3log.logs import LogWriter, duration, started
from webapp.db import make_engine, upgrade
from webapp.gc3log import reader
from webapp.gc3log.game_state import GameStateError, Teams, control_data, whole
from webapp.gc3log.importer import import_log
from webapp.models import Event

TEAMS = Teams(5, 13, 7, False, 600.0)


def _game(tree: str = "2023") -> dict:
    return copy.deepcopy(LogWriter(tree).game)


@pytest.mark.parametrize(
    ("seconds", "secs"),
    [(12.0, 12), (12.000001, 13), (0.5, 1), (0.0, 0), (-0.5, 0), (-1.5, -1), (-3.0, -3), (-40000.0, -32768)],
)
def test_a_timer_is_sent_in_whole_seconds_as_get_duration_rounds_it(seconds, secs):
    """control_message.rs get_duration: whole_seconds() (toward zero), one more for a positive fraction, clamped
    to the field's type (secsRemaining is an i16: the half clock overflows below 0 until the half is finished)."""
    assert whole(seconds, -32768, 32767) == secs


def test_names_become_the_control_datas_codes():
    g = _game()
    g.update(state="playing", setPlay="kickIn", kickingSide="away", sides="homeDefendsRightGoal")
    g["primaryTimer"] = started(-2.25, "playing", "overflow")
    home = g["teams"]["home"]["players"]
    home[1] = {"penalty": "playingWithArmsHands", "penaltyTimer": started(30.2, "readyOrPlaying", "clip")}
    home[2] = {"penalty": "ballHolding", "penaltyTimer": "stopped"}
    home[3] = {"penalty": "pickedUp", "penaltyTimer": started(0, "readyOrPlaying", "clip")}
    packet = control_data(g, TEAMS, 15, 7)
    assert (packet.header, packet.version, packet.packet_number) == ("RGTD", 15, 7)
    assert (packet.state, packet.set_play, packet.kicking_team, packet.secs_remaining) == (3, 4, 13, -2)
    assert [t.number for t in packet.teams] == [13, 5]  # the home team defends the right goal: listed second
    robots = packet.teams[1].players
    assert [(r.penalty, r.secs_till_unpenalised) for r in robots[:4]] == [(0, 0), (1, 31), (1, 0), (7, 0)]
    assert robots[7].penalty == 14  # players 8 to 20: substitutes


def test_a_timeout_a_shoot_out_and_standby_are_sent_as_the_gamecontroller_sends_them():
    g = _game("2025")
    g["state"] = "timeout"
    timeout = control_data(g, TEAMS, 18, 0)
    assert (timeout.state, timeout.game_phase) == (0, 3)  # State::Timeout -> STATE_INITIAL, GAME_PHASE_TIMEOUT
    g.update(state="set", phase="penaltyShootout")
    assert control_data(g, TEAMS, 18, 0).game_phase == 1
    g.update(state="standby", phase="firstHalf", kickingSide=None)  # today's tree: no kicking side
    standby = control_data(g, TEAMS, 15, 0)
    assert (standby.state, standby.version, standby.kicking_team) == (5, 17, 255)


def test_the_timers_run_on_between_two_logged_game_states_as_timer_rs_counts_them():
    """Between two actions the log holds nothing: GameController 3's timers run on (timer.rs) and its control data
    shows it; the primary timer in playing (and in ready and set once the half has begun, not in a long game),
    penalty timers in ready and playing, clipped at 0."""
    g = _game()
    g["state"] = "ready"
    g["teams"]["away"]["players"][0] = {
        "penalty": "playerPushing",
        "penaltyTimer": started(5, "readyOrPlaying", "clip"),
    }
    before_kick_off = control_data(g, TEAMS, 15, 0, dt=10)
    assert before_kick_off.secs_remaining == 600 and before_kick_off.teams[1].players[0].secs_till_unpenalised == 0
    g["primaryTimer"]["remaining"] = duration(300)
    g["state"] = "set"
    after = control_data(g, TEAMS, 15, 0, dt=10)
    assert after.secs_remaining == 290 and after.teams[1].players[0].secs_till_unpenalised == 5  # set: it stands
    long_game = Teams(5, 13, 7, True, 600.0)
    assert control_data(g, long_game, 15, 0, dt=10).secs_remaining == 300


@pytest.mark.parametrize(
    ("change", "why"),
    [
        ({"state": "dancing"}, "state 'dancing'"),
        ({"phase": "thirdHalf"}, "phase 'thirdHalf'"),
        ({"setPlay": "throwIn"}, "setPlay 'throwIn'"),
        ({"sides": "both"}, "sides 'both'"),
        ({"primaryTimer": {"remaining": "soon"}}, "a timer that is neither stopped nor started"),
    ],
)
def test_a_game_state_gamecontroller_3_cannot_have_is_named(change, why):
    g = _game()
    g.update(change)
    with pytest.raises(GameStateError, match=why):
        control_data(g, TEAMS, 15, 0)


def test_a_gzip_compressed_log_is_read_as_it_is(tmp_path):
    w = LogWriter("2023")
    w.state()
    plain = w.write(tmp_path / "log.yaml")
    packed = tmp_path / "log.yaml.gz"
    packed.write_bytes(gzip.compress(plain.read_bytes()))
    assert (
        [e.kind for e in reader.entries(packed)]
        == [e.kind for e in reader.entries(plain)]
        == [
            "metadata",
            "gameState",
            "end",
        ]
    )


def _log(tmp_path, steps: list[int]) -> LogWriter:
    w = LogWriter("2023")
    w.state()
    w.set_state("ready", "startSetPlay", {"side": "home", "setPlay": "kickOff"})
    w.run(2)
    w.set_state("playing", "freeSetPlay")
    for i, step in enumerate(steps):
        w.run(1 + step % 7)
        kind = step % 5
        if kind == 0:
            w.penalize("away" if i % 2 else "home", 2 + i % 4, "pushing", "playerPushing", 45)
        elif kind == 1:
            w.goal("home" if i % 2 else "away")
            w.set_state("playing", "freeSetPlay")
        elif kind == 2:
            w.start_set_play("home", "kickIn")
        elif kind == 3:
            w.finish_set_play()
        else:
            w.timeout("away", 3)
            w.set_state("playing", "freeSetPlay")
    return w


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.integers(0, 34), min_size=1, max_size=8), st.data())
def test_what_an_import_records_up_to_an_entry_depends_on_the_log_up_to_it_only(tmp_path_factory, steps, data):
    """Import the whole log, and the log cut after some entry: the cut log's events are the first events of the
    whole one, the same acts at the same match time (nothing after the cut changes what was recorded before)."""
    folder = tmp_path_factory.mktemp("cut")
    w = _log(folder, steps)
    whole_path = w.write(folder / "whole.yaml", end=False)
    items = whole_path.read_text().split("\n- ")
    cut = data.draw(st.integers(2, len(items)))
    cut_path = folder / "cut.yaml"
    cut_path.write_text("\n- ".join(items[:cut]) + ("\n" if cut < len(items) else ""))
    recorded = []
    for path in (whole_path, cut_path):
        url = f"sqlite:///{folder / (path.stem + '.db')}"
        upgrade(url)
        with Session(make_engine(url)) as session:
            match, _ = import_log(session, path)
            recorded.append(
                [
                    (e.t, e.act, e.args, e.corrects_seq)
                    for e in session.exec(select(Event).where(Event.match_id == match.id).order_by(Event.seq))
                ]
            )
    whole_events, cut_events = recorded
    assert cut_events == whole_events[: len(cut_events)]
