"""A log and the live link agree (GameController 3 and the HSL GameController): what the GameController put on
the network during a game, replayed over loopback UDP into the running bridge, and the log it wrote of the same
game, imported into a second match. The monitor's state at every second (clock, state, penalties and their
seconds, score) is the same in both, and so are the robots' poses (each within the second the control data's whole
seconds can tell).

The datagrams come from the test's own encoder (logs.control_datagram, after control_message.rs), not from the
importer's, so the two ways in share nothing but the store and the monitor."""

from __future__ import annotations

import socket
import time

import httpx
import pytest

from tests.gamecontroller.network import bridge_settings
from tests.gc3log.logs import LogWriter
from tests.helpers import LiveServer, free_port, wait
from webapp.app import create_app
from webapp.gc3log.importer import import_log

HOME, AWAY = 5, 13


def gc3_game() -> LogWriter:
    w = LogWriter("2023", home=HOME, away=AWAY)
    w.wire = []
    w.state()
    w.set_state("ready", "startSetPlay", {"side": "home", "setPlay": "kickOff"})
    w.run(6, status=True)
    w.set_state("set", "waitForSetPlay")
    w.penalize("away", 2, "motionInSet", "motionInSet", 15)
    w.run(2, status=True)
    w.set_state("playing", "freeSetPlay")
    w.run(4, status=True)
    w.penalize("home", 3, "pushing", "playerPushing", 45)
    w.run(6, status=True)
    w.start_set_play("away", "kickIn")
    w.run(5, status=True)
    w.finish_set_play()
    w.run(5, status=True)
    w.unpenalize("away", 2, source="timer")  # motion in set ran out (15 s of playing)
    w.run(4, status=True)
    w.goal("home")
    w.run(8, status=True)
    w.set_state("set", "waitForSetPlay")
    w.run(2, status=True)
    w.set_state("playing", "freeSetPlay")
    w.run(40, status=True)  # pushing reaches its last 10 s, then 0, and holds
    w.unpenalize("home", 3)
    w.run(3, status=True)
    return w


def hsl_game() -> LogWriter:
    """The HSL GameController of RoboCup 2026 (control data 20): a free kick that stops play, the referee's stop,
    a caution, a penalty whose timer starts once the robot is off, the second caution."""
    w = LogWriter("hsl20", home=HOME, away=AWAY, players=5, messages=12000)
    w.wire = []
    w.state()
    w.set_state("ready", "startSetPlay", {"side": "home", "setPlay": "kickOff"})
    w.run(6, status=True)
    w.set_state("set", "waitForSetPlay")
    w.set_state("playing", "freeSetPlay")
    w.run(6, status=True)
    w.penalize("home", 3, "pushing", "pushing", 30)
    w.run(3, status=True)
    w.start_penalty_timer("home", 3, 30)
    w.run(4, status=True)
    w.free_kick("away", "directFreeKick")
    w.run(5, status=True)  # stopped: every clock stands
    w.stop_play(resume=True)
    w.run(6, status=True)
    w.finish_set_play()
    w.caution("away", 2)
    w.run(4, status=True)
    w.stop_play()
    w.run(3, status=True)
    w.stop_play(resume=True)
    w.run(30, status=True)  # the pushing reaches its last 10 s, then 0, and holds
    w.caution("away", 2)  # sent off
    w.run(4, status=True)
    w.goal("home")
    w.run(6, status=True)
    w.set_state("set", "waitForSetPlay")
    w.set_state("playing", "freeSetPlay")
    w.run(3, status=True)
    return w


@pytest.mark.parametrize("make", [gc3_game, hsl_game], ids=["gamecontroller-3", "hsl-gamecontroller"])
def test_the_state_and_the_poses_of_a_log_and_of_the_live_link_agree(db_url, tmp_path, admin_token_for, make):
    w = make()
    path = w.write(tmp_path / "log_2023-07-08_10-00-00_B-Human_HTWK-Robots.yaml")
    assert w.wire is not None
    app = create_app(bridge_settings(db_url, f"{HOME}:home,{AWAY}:away", gc_open_match=True))
    with LiveServer(app, free_port()) as server:
        token = admin_token_for(app)
        bridge = app.state.gamecontroller
        control, status = bridge.listener.control_port, bridge.listener.status_port
        sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        number = 0
        for _, kind, datagram in w.wire:
            if kind == "control":
                datagram = datagram[:5] + bytes([number % 256]) + datagram[6:]  # the sender numbers its packets
                number += 1
                sender.sendto(datagram, ("127.0.0.1", control))
                wait(
                    lambda n=number: bridge.stats.true_data.read["true"] + bridge.stats.counts["repeated"] >= n - 1,
                    20.0,
                )
            else:
                sender.sendto(datagram, ("127.0.0.1", status))
            time.sleep(0.002)
        sender.close()
        wait(lambda: bridge.stats.counts["poses stored"] >= sum(1 for _, k, _ in w.wire if k == "status"), 20.0)
        live_id = next(iter(bridge.recorder.views))
        from sqlmodel import Session

        with Session(app.state.engine) as session:
            match, summary = import_log(session, path)
            logged = match.id
        assert summary["found"] == 0
        headers = {"Authorization": f"Bearer {token}"}
        end = int(
            max(
                e["t"]
                for e in httpx.get(f"{server.url}/api/matches/{logged}/events?limit=1000", headers=headers).json()
            )
        )
        assert end >= 60
        assert httpx.get(f"{server.url}/api/matches/{live_id}", headers=headers).json()["rule_set"] == match.rule_set
        for t in range(end + 2):
            states = [
                httpx.get(f"{server.url}/api/matches/{m}/state", params={"t": t}, headers=headers).json()
                for m in (live_id, logged)
            ]
            live, log = ({"clock": s["clock"], "score": s["score"], "robots": s["robots"]} for s in states)
            assert live == log, t
        poses = [
            sorted(
                (p["agent"], p["x"], p["t"])
                for p in httpx.get(
                    f"{server.url}/api/matches/{m}/poses", params={"limit": 5000}, headers=headers
                ).json()
            )
            for m in (live_id, logged)
        ]
        assert len(poses[0]) == len(poses[1]) == summary["poses"] > 600
        for (agent_a, x_a, t_a), (agent_b, x_b, t_b) in zip(*poses, strict=True):
            assert (agent_a, x_a) == (agent_b, x_b) and abs(t_a - t_b) < 1.0
