"""The bridge in the running app, spoken to over loopback UDP in the GameController's own byte layouts."""

from __future__ import annotations

import socket
import time

import httpx
import pytest
from sqlmodel import Session

from tests.conftest import login
from tests.gamecontroller import wire
from tests.gamecontroller.network import bridge_settings
from tests.helpers import LiveServer, free_port
from webapp.app import create_app
from webapp.coach import udp
from webapp.models import Match, MatchStatus
from webapp.settings import Settings

BLUE, RED = 35, 23  # Blue Spider and Crude Scientists, as the 2015 GameController was seen with


@pytest.fixture
def fake_gc():
    """The GameController's own sockets: it receives monitor requests and coach messages here."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", 0))
    sock.settimeout(5)
    yield sock
    sock.close()


@pytest.fixture
def settings(db_url, fake_gc) -> Settings:
    port = fake_gc.getsockname()[1]
    return bridge_settings(
        db_url, f"{BLUE}:home,{RED}:away", gc_coach_port=port, gc_monitor_port=port, gc_delivery_seconds=1.0
    )


class Field:
    """The running app and what a GameController on its network does."""

    def __init__(self, server, app):
        self.server, self.app, self.url, self.headers = server, app, server.url, server.headers
        self.out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.number = 0

    @property
    def bridge(self):
        return self.app.state.gamecontroller

    def control(self, raw: bytes) -> None:
        self.out.sendto(raw, ("127.0.0.1", self.bridge.listener.control_port))

    def status(self, raw: bytes) -> None:
        self.out.sendto(raw, ("127.0.0.1", self.bridge.listener.status_port))

    def packet_9(self, repeat: int = 2, number: int | None = None, **kw) -> bytes:
        """Control data as the 2015 GameController sends it, twice (it repeats every half second)."""
        raw = b""
        for _ in range(repeat):
            if number is None:
                self.number += 1
            raw = wire.control_9(packet_number=self.number if number is None else number, **kw)
            self.control(raw)
        return raw

    def get(self, path: str, **params):
        r = httpx.get(f"{self.url}{path}", headers=self.headers, params=params, timeout=10)
        assert r.status_code == 200, r.text
        return r.json()

    def post(self, path: str, body: dict, status: int = 201):
        r = httpx.post(f"{self.url}{path}", headers=self.headers, json=body, timeout=10)
        assert r.status_code == status, r.text
        return r.json()

    def events(self, match_id: int) -> list[dict]:
        return self.get(f"/api/matches/{match_id}/events", limit=1000)

    def gc_events(self, match_id: int) -> list[dict]:
        return [e for e in self.events(match_id) if e["source"] == "gamecontroller"]

    def link(self) -> dict:
        return self.get("/api/gamecontroller/link")

    def settle(self, predicate=None, timeout: float = 5.0) -> None:
        """Wait until the bridge has stored what was sent (and `predicate` holds)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            quiet = self.bridge.idle()
            if quiet and (predicate is None or predicate()):
                time.sleep(0.15)
                if self.bridge.idle():
                    return
            time.sleep(0.05)
        raise AssertionError("the bridge did not get there in time")

    def new_match(self, live: bool = True) -> int:
        m = self.post(
            "/api/matches", {"name": "Round robin", "home_team": "Blue Spider", "away_team": "Crude Scientists"}
        )
        keys = [f"b{n}" for n in range(1, 7)] + [f"h{n}" for n in range(1, 6)] + [f"o{n}" for n in range(1, 6)]
        self.post(f"/api/matches/{m['id']}/agents", {"agents": [{"key": k} for k in keys]})
        for agent, role in (("h1", "h-ref"), ("h2", "a-ref"), ("h4", "GC-op"), ("b6", "coach")):
            self.post(f"/api/matches/{m['id']}/contracts", {"agent": agent, "role": role})
        if live:
            with Session(self.app.state.engine) as session:
                match = session.get(Match, m["id"])
                match.status = MatchStatus.live
                session.add(match)
                session.commit()
        return m["id"]


def teams(score=0, b3=(0, 0), seq=0, msg=b"", red_score=0):
    return (
        {
            "number": BLUE,
            "score": score,
            "coach_sequence": seq,
            "coach_message": msg,
            "players": [(0, 0), (0, 0), b3, (0, 0), (0, 0), (14, 0)],
        },
        {"number": RED, "score": red_score},
    )


@pytest.fixture
def field(app, admin_token):
    with LiveServer(app, free_port()) as server:
        server.headers = {"Authorization": f"Bearer {admin_token}"}
        yield Field(server, app)


def play_2015_first_minutes(field: Field) -> None:
    field.packet_9(state=0, teams=teams())
    field.packet_9(state=1, kick_off_team=BLUE, teams=teams())
    field.packet_9(state=2, kick_off_team=BLUE, teams=teams())
    field.packet_9(state=3, kick_off_team=BLUE, secs_remaining=590, teams=teams())
    field.packet_9(state=3, kick_off_team=BLUE, secs_remaining=580, teams=teams(b3=(2, 45)))  # pushing on blue 3


def test_a_2015_sequence_becomes_events_once_and_the_monitor_follows_it(field):
    match_id = field.new_match()
    play_2015_first_minutes(field)
    field.settle(lambda: len(field.gc_events(match_id)) >= 7)
    events = field.gc_events(match_id)
    assert [(e["t"], e["actor"], e["act"], e["args"].get("content") or e["args"].get("state")) for e in events] == [
        (0.0, "h4", "inform", "'initial'"),
        (0.0, "h4", "inform", "'ready'"),
        (0.0, "h4", "inform", "gameSituation(KickOff, home)"),
        (0.0, "h4", "inform", "'set'"),
        (10.0, "h4", "inform", "'playing'"),
        (20.0, "h4", "inform", "'penalized'"),
        (20.0, "h4", "adjust-clock", "timed-penalty-started"),
    ]
    assert events[-1]["args"] == {
        "state": "timed-penalty-started",
        "robot": "b3",
        "violation": "Pushing",
        "penalty": "standardRemovalPenalty",
        "remaining": 45,
    }
    state = field.get(f"/api/matches/{match_id}/state", t=30)
    assert state["robots"]["b3"]["state"] == "penalized" and state["robots"]["b3"]["remaining"] == 35
    assert state["clock"]["phase"] == "playing" and state["robots"]["b1"]["state"] == "playing"

    # the penalty's 10 s left, its end, and a goal; each packet twice, one straggler from the past, one repeat
    field.packet_9(state=3, kick_off_team=BLUE, secs_remaining=546, teams=teams(b3=(2, 11)))
    field.packet_9(state=3, kick_off_team=BLUE, secs_remaining=545, teams=teams(b3=(2, 10)))
    field.packet_9(
        repeat=1, number=field.number - 5, state=3, kick_off_team=BLUE, secs_remaining=580, teams=teams(b3=(2, 45))
    )
    field.packet_9(state=3, kick_off_team=BLUE, secs_remaining=535, teams=teams())
    field.packet_9(state=1, kick_off_team=RED, secs_remaining=500, teams=teams(score=1))
    field.packet_9(repeat=1, number=field.number, state=1, kick_off_team=RED, secs_remaining=500, teams=teams(score=1))
    field.settle(lambda: len(field.gc_events(match_id)) >= 12)
    later = [(e["t"], e["args"].get("content") or e["args"].get("state")) for e in field.gc_events(match_id)[7:]]
    assert later == [
        (55.0, "timed-penalty-10sec-left"),
        (65.0, "timed-penalty-ended"),
        (100.0, "'ready'"),
        (100.0, "gameSituation(KickOff, away)"),
        (100.0, "gameSituation(GoalScored, home)"),
    ]
    state = field.get(f"/api/matches/{match_id}/state")
    assert state["score"] == {"home": 1} and state["robots"]["b3"]["state"] == "ready"
    counts = field.link()["counts"]
    assert counts["reordered"] == 1 and counts["repeated"] == 1 and counts["events recorded"] == 12
    assert counts["control datagrams"] == 20  # most states twice: the repeats with new numbers change nothing

    # the operator's undo of the goal corrects it; nothing else changes
    field.packet_9(state=1, kick_off_team=RED, secs_remaining=500, teams=teams(score=0))
    field.settle(lambda: len(field.gc_events(match_id)) >= 13)
    undo = field.gc_events(match_id)[-1]
    assert undo["args"]["content"] == "'notGoalScored'" and undo["corrects_seq"] == field.gc_events(match_id)[-2]["seq"]
    assert field.get(f"/api/matches/{match_id}/state")["score"] == {}


def test_a_restart_of_touchline_or_of_the_gamecontroller_records_nothing_twice(field, settings, admin_token):
    match_id = field.new_match()
    play_2015_first_minutes(field)
    field.settle(lambda: len(field.gc_events(match_id)) >= 7)
    field.server.__exit__(None, None, None)  # Touchline stops mid-match ...
    app = create_app(settings)
    with LiveServer(app, free_port()) as server:  # ... and comes back, on the same store
        server.headers = {"Authorization": f"Bearer {admin_token}"}
        again = Field(server, app)
        again.packet_9(state=3, kick_off_team=BLUE, secs_remaining=579, teams=teams(b3=(2, 44)), number=11)
        again.settle()
        assert len(again.gc_events(match_id)) == 7
        # the GameController restarts: its packet numbers start again from 0, with the same state
        for n in range(6):
            again.packet_9(repeat=1, number=n, state=3, kick_off_team=BLUE, secs_remaining=578, teams=teams(b3=(2, 43)))
        again.settle()
        assert len(again.gc_events(match_id)) == 7
        assert again.link()["counts"]["restarts"] == 1
        # ... and what it sends next is recorded again
        again.packet_9(repeat=1, number=7, state=3, kick_off_team=BLUE, secs_remaining=570, teams=teams(score=1))
        again.settle(lambda: len(again.gc_events(match_id)) == 9)
        assert [e["args"].get("state") or e["args"].get("content") for e in again.gc_events(match_id)[7:]] == [
            "gameSituation(GoalScored, home)",
            "timed-penalty-ended",
        ]


def test_bad_datagrams_are_counted_and_never_stored(field):
    match_id = field.new_match()
    for raw in (
        b"",
        b"garbage",
        wire.control_9(teams=teams())[:200],
        wire.control_9(teams=teams()) + b"x",
        b"RGme" + bytes([7, 0]) + bytes(238),
        bytes(2000),
    ):
        field.control(raw)
    for raw in (
        b"\x0a\x00\x00\x01RGme" + bytes(28),
        wire.status_4("10.0.0.1", BLUE, 2, 0, 0, 0)[:30],
        b"\x0a\x00\x00\x01RGrt\x03" + bytes(27),
        b"\x0a\x00\x00\x01RGrt\xff" + bytes(27),  # a Visual Referee Challenge message: counted as such
    ):
        field.status(raw)
    field.control(b"RGrt\xff" + bytes(27))
    foreign = ({"number": 99}, {"number": RED})
    field.packet_9(state=3, teams=foreign)
    field.status(wire.status_4("10.0.0.9", 99, 2, 0, 0, 0))
    for _ in range(3):  # 2015 return data: robots saying they are alive, to the GameController's port
        field.control(wire.return_2(BLUE, 4))
    field.control(wire.return_2(RED, 2, 0))
    field.control(wire.return_2(77, 1))
    field.packet_9(state=1, teams=teams())  # the listeners still work
    field.settle(lambda: len(field.gc_events(match_id)) == 1)
    link = field.link()
    assert link["alive"] == {"b4 alive": 3, "o2 penalise": 1}
    assert link["malformed"] == {
        "control:truncated": 2,
        "control:oversized": 2,
        "control:version": 1,
        "control:header": 1,
        "status:header": 1,
        "status:truncated": 1,
        "status:version": 1,
    }
    assert link["counts"]["foreign"] == 3 and link["counts"]["status: foreign"] == 1
    assert link["counts"]["Visual Referee Challenge messages"] == 2
    assert [e["args"]["content"] for e in field.gc_events(match_id)] == ["'ready'"]
    assert field.get(f"/api/matches/{match_id}/poses") == []


def test_gamecontroller_3_true_data_and_status_messages_feed_poses(field, fake_gc):
    match_id = field.new_match()
    field_sides = (
        {"number": RED},
        {"number": BLUE, "players": [(0, 0), (0, 0), (0, 0), (0, 0), (0, 0), (0, 0), (0, 0)]},
    )
    request = fake_gc.recvfrom(64)[0]  # the bridge asks the GameController for monitor data
    assert request == b"RGTr\x00"
    # GC 3 shows the players the previous state for a while; the true data is what Touchline reads
    for n, (header, state, secs) in enumerate(
        [(b"RGTD", 1, 600), (b"RGme", 0, 600), (b"RGTD", 3, 600), (b"RGTD", 3, 599), (b"RGme", 1, 599)]
    ):
        field.control(
            wire.control_18(
                header=header, packet_number=n, state=state, kicking_team=BLUE, secs_remaining=secs, teams=field_sides
            )
        )
        time.sleep(0.02)
    for i in range(20):
        for player in (1, 7):
            field.status(
                wire.status_4(
                    f"10.0.35.{player}",
                    BLUE,
                    player,
                    -4000.0 + 10 * i,
                    50.0 * player,
                    0.1 * i,
                    ball_age=0.5,
                    ball=(300.0, 0.0),
                )
            )
        field.status(wire.status_4("10.0.23.2", RED, 2, 1000.0, -500.0, 3.1, fallen=1))
        time.sleep(0.01)
    field.settle(lambda: len(field.get(f"/api/matches/{match_id}/poses")) > 0)
    events = field.gc_events(match_id)
    assert [e["args"]["content"] for e in events] == ["'ready'", "gameSituation(KickOff, home)", "'playing'"]
    poses = field.get(f"/api/matches/{match_id}/poses")
    agents = {p["agent"] for p in poses}
    assert agents == {"b1", "b7", "o2"}  # b7 joined the match: GC 3 teams have seven players
    b7 = [p for p in poses if p["agent"] == "b7"]
    assert [p["t"] for p in b7] == sorted({p["t"] for p in b7}) and all(1.0 <= p["t"] < 2.0 for p in b7)
    assert b7[0]["y"] == 350.0 and b7[0]["ball_x"] == 300.0 and b7[0]["playing"] is True
    assert all(p["fallen"] for p in poses if p["agent"] == "o2")
    link = field.link()
    assert link["version"] == 18 and link["header"] == "RGTD" and link["robots_reporting"] == 3
    assert link["counts"]["players' data while true data arrives"] == 2 and link["counts"]["monitor requests"] >= 1


def test_an_approved_coach_message_reaches_the_gamecontroller_and_is_delivered(field, fake_gc):
    match_id = field.new_match()
    field.packet_9(state=3, secs_remaining=590, teams=teams())
    field.settle(lambda: len(field.gc_events(match_id)) == 1)
    message = field.post(f"/api/matches/{match_id}/coach-messages", {"team": "home", "text": "push up"})
    forwarded = field.post(f"/api/matches/{match_id}/coach-messages/{message['id']}/forward", {}, status=200)
    assert forwarded["relay_status"] == "sent"
    datagram = fake_gc.recvfrom(128)[0]
    while datagram[:4] != b"SPLC":  # past the monitor requests
        datagram = fake_gc.recvfrom(128)[0]
    assert udp.parse(datagram) == udp.CoachDatagram(3, BLUE, 1, "push up")
    # the GameController delivers it: the next control data carries it
    field.packet_9(state=3, secs_remaining=585, teams=teams(seq=1, msg=b"push up"))
    field.settle(lambda: field.get(f"/api/matches/{match_id}/coach-messages")[0]["relay_status"] == "delivered")
    # a message sent within the GameController's 10 s is never delivered, and says why
    second = field.post(f"/api/matches/{match_id}/coach-messages", {"team": "home", "text": "keep the shape", "t": 30})
    field.post(
        f"/api/matches/{match_id}/coach-messages/{second['id']}/forward",
        {"override": True, "reason": "test"},
        status=200,
    )

    def still_playing_then_not_delivered():  # the GameController goes on sending, without the second message
        field.packet_9(repeat=1, state=3, secs_remaining=584, teams=teams(seq=1, msg=b"push up"))
        return field.get(f"/api/matches/{match_id}/coach-messages")[1]["relay_status"] == "not delivered"

    field.settle(still_playing_then_not_delivered, timeout=6)
    note = field.get(f"/api/matches/{match_id}/coach-messages")[1]["relay_note"]
    assert "one message per team every 10 s" in note
    # a message the coach sent to the GameController past the queue becomes the GC-op's inform
    field.packet_9(state=3, secs_remaining=570, teams=teams(seq=2, msg=b"spread out wide"))
    field.settle(lambda: field.gc_events(match_id)[-1]["args"].get("content") == "'spread out wide'")
    delivered_events = [
        e for e in field.events(match_id) if e["act"] == "inform" and e["args"].get("receiver") == "Players"
    ]
    assert len(delivered_events) == 3  # the two forwards (recorded when sent) and the one past the queue


def test_no_operator_means_the_changes_wait_for_one(field):
    m = field.post("/api/matches", {"name": "Friendly", "home_team": "Blue Spider", "away_team": "Crude Scientists"})
    field.post(f"/api/matches/{m['id']}/agents", {"agents": [{"key": k} for k in ("b1", "h4")]})
    field.app.state.settings.gc_match = m["id"]
    field.bridge.recorder.fed = None
    field.packet_9(state=1, teams=teams())
    field.settle()
    assert field.gc_events(m["id"]) == [] and field.link()["counts"]["no GC-op to record"] >= 1
    field.post(f"/api/matches/{m['id']}/contracts", {"agent": "h4", "role": "GC-op"})
    field.packet_9(state=1, teams=teams())
    field.settle(lambda: len(field.gc_events(m["id"])) == 1)
    assert field.gc_events(m["id"])[0]["args"]["content"] == "'ready'"


def test_the_pitch_draws_the_robots_the_gamecontroller_penalized_at_the_sideline(field):
    viser = pytest.importorskip("viser")
    from webapp.pitch.scene import PitchScene
    from webapp.pitch.service import Penalized
    from webapp.society.spec import load_society

    match_id = field.new_match()
    play_2015_first_minutes(field)  # pushing on b3 at 20 s, for 45 s
    field.packet_9(state=3, kick_off_team=BLUE, secs_remaining=535, teams=teams())  # ... which ends at 65 s
    field.settle(lambda: len(field.gc_events(match_id)) == 8)
    field.post(
        f"/api/matches/{match_id}/poses",
        {"poses": [{"agent": "b3", "t": t, "x": 1000.0, "y": 200.0, "theta": 0.0} for t in (10.0, 30.0, 70.0)]},
    )
    with Session(field.app.state.engine) as session:
        match = session.get(Match, match_id)
        from sqlmodel import select

        from webapp.models import Pose

        poses = session.exec(select(Pose).where(Pose.match_id == match_id)).all()
    penalized = Penalized(field.app.state.engine, match)
    assert [penalized("b3", t) for t in (10, 20, 30, 64.9, 65, 70)] == [False, True, True, True, False, False]
    server = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    try:
        scene = PitchScene(server, {n: p.value for n, p in load_society().parameters.items()}, poses, penalized)
        sideline = -load_society().parameters["fieldWidth"].value / 2000 - 0.35
        assert scene.robot_states(30)["b3"][0][1] == pytest.approx(sideline)
        assert scene.robot_states(70)["b3"][0][:2] == pytest.approx((1.0, 0.2))
    finally:
        server.stop()


@pytest.mark.browser
def test_the_monitor_page_updates_from_packets_alone(field, browser):
    match_id = field.new_match()
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    view = context.new_page()
    login(view, field.url)
    view.goto(f"{field.url}/matches/{match_id}/monitor")
    view.wait_for_function("() => window.htmx !== undefined")
    assert "penalized" not in view.locator("#robots").inner_text()
    field.packet_9(state=1, kick_off_team=BLUE, teams=teams())
    field.packet_9(state=2, kick_off_team=BLUE, teams=teams())
    field.packet_9(state=3, kick_off_team=BLUE, secs_remaining=590, teams=teams())
    field.packet_9(state=3, kick_off_team=BLUE, secs_remaining=580, teams=teams(b3=(2, 45)))
    row = view.locator("#robots tr", has_text="b3")
    row.filter(has_text="penalized").wait_for(timeout=10_000)
    assert "s left" in row.inner_text()
    assert "playing" in view.locator("#robots tr", has_text="b1").inner_text()
    field.packet_9(state=3, kick_off_team=BLUE, secs_remaining=535, teams=teams(score=1))
    view.locator("#robots tr", has_text="b3").filter(has_text="playing").wait_for(timeout=10_000)
    # the match page shows the link: version, rate, the fed match
    page = context.new_page()
    page.goto(f"{field.url}/matches/{match_id}")
    link = page.locator("#gc-link")
    assert "RGme version 9 (2015 GameController)" in link.inner_text() and "receiving" in link.inner_text()
    context.close()


def test_a_gamecontroller_3_with_no_live_match_opens_one_under_the_2023_rules(field):
    """Control data version 15 is the GameController 3 of RoboCup 2023 (RoboCupGameControlData.h at its 2023
    commit): the match it opens is judged by spl-2023, whose numbers are that GameController's params.yaml."""
    sides = ({"number": RED}, {"number": BLUE})
    for n, state in enumerate([1, 1, 3]):
        field.control(
            wire.control_18(
                version=15, packet_number=n, state=state, kicking_team=BLUE, secs_remaining=600, teams=sides
            )
        )
        time.sleep(0.02)
    field.settle(lambda: any(m["status"] == "live" for m in field.get("/api/matches")))
    (match,) = field.get("/api/matches")
    assert match["rule_set"] == "spl-2023" and match["status"] == "live" and str(BLUE) in match["home_team"]
    agents = {a["key"]: a for a in field.get(f"/api/matches/{match['id']}/agents")}
    assert agents["h4"]["name"] == "GameController operator"  # the GC-op, as every import and the demo name it
    field.settle(lambda: len(field.gc_events(match["id"])) >= 2)
    assert [e["args"]["content"] for e in field.gc_events(match["id"]) if e["act"] == "inform"][:2] == [
        "'ready'",
        "gameSituation(KickOff, home)",
    ]
    assert field.link()["counts"]["matches opened"] == 1


@pytest.mark.parametrize(
    ("version", "players", "rules"), [(18, 7, "spl-2025"), (16, 7, "spl-2025"), (15, 5, "spl-2023-shield")]
)
def test_the_rules_of_an_opened_match_follow_the_version_and_the_team_size(field, version, players, rules):
    sides = ({"number": RED}, {"number": BLUE})
    field.control(wire.control_18(version=version, state=1, players_per_team=players, kicking_team=BLUE, teams=sides))
    field.settle(lambda: any(m["status"] == "live" for m in field.get("/api/matches")))
    (match,) = field.get("/api/matches")
    assert match["rule_set"] == rules


def test_a_2015_gamecontroller_waits_for_a_match_made_by_hand(field):
    field.packet_9(state=1, kick_off_team=BLUE, teams=teams())
    field.settle(lambda: field.link()["counts"].get("no match to feed", 0) >= 1)
    assert field.get("/api/matches") == []


def test_only_the_gamecontrollers_address_is_heard(field):
    """A forged penalty from another address on the field network (127.0.0.99) is counted, shown, never stored;
    the GameController (TOUCHLINE_GC_ADDRESS 127.0.0.1) is heard as before."""
    match_id = field.new_match()
    play_2015_first_minutes(field)
    field.settle(lambda: len(field.gc_events(match_id)) >= 7)
    stored = len(field.events(match_id))
    forger = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    forger.bind(("127.0.0.99", 0))
    try:
        for n in range(3):
            raw = wire.control_9(
                packet_number=field.number + 1 + n,
                state=3,
                kick_off_team=BLUE,
                secs_remaining=570,
                teams=teams(b3=(2, 45), red_score=1),
            )
            forger.sendto(raw, ("127.0.0.1", field.bridge.listener.control_port))
            status = wire.status_4("127.0.0.99", BLUE, 2, 1000.0, 0.0, 0.0)
            forger.sendto(status, ("127.0.0.1", field.bridge.listener.status_port))
    finally:
        forger.close()
    field.settle(lambda: field.link()["untrusted"].get("127.0.0.99") == 6)
    assert len(field.events(match_id)) == stored
    link = field.link()
    assert link["counts"]["refused: not the GameController's address"] == 6
    assert link["trusted"] == "the address 127.0.0.1"
    page = httpx.get(f"{field.url}/gamecontroller", headers=field.headers, timeout=10)
    assert page.status_code == 200 and "<code>127.0.0.99</code> 6" in page.text  # the link page shows who was refused
    field.packet_9(state=3, kick_off_team=BLUE, secs_remaining=570, teams=teams(score=1))
    field.settle(lambda: field.get(f"/api/matches/{match_id}/state")["score"] == {"home": 1})


def test_a_packet_no_match_can_have_is_refused_and_the_real_one_goes_on(field):
    """255:255 (510 goals in one packet) and second overtime at secsRemaining -32768 (match time far past the
    rule set's end: a clock below 0 is real, GC 3 lets a half overflow until the operator ends it, but not by
    nine hours) are refused, counted and never adopted; the GameController's next real change is recorded."""
    match_id = field.new_match()
    play_2015_first_minutes(field)
    field.settle(lambda: len(field.gc_events(match_id)) >= 7)
    stored = len(field.events(match_id))
    field.packet_9(state=3, kick_off_team=BLUE, secs_remaining=575, teams=teams(score=255, red_score=255))
    field.packet_9(
        state=3, kick_off_team=BLUE, secondary_state=2, first_half=False, secs_remaining=-32768 % 65536, teams=teams()
    )
    field.settle(lambda: sum(v for k, v in field.link()["counts"].items() if k.startswith("refused:")) >= 4)
    counts = field.link()["counts"]
    assert counts["refused: more than one goal at once"] == 2
    # second overtime at t >= 1,500 s, from t = 20 s a moment ago: past the end, or a jump no clock makes
    assert counts.get("refused: past the end of the match", 0) + counts.get("refused: a jump of match time", 0) == 2
    assert len(field.events(match_id)) == stored
    state = field.get(f"/api/matches/{match_id}/state")
    assert state["score"] == {} and state["t"] < 100
    field.packet_9(state=3, kick_off_team=BLUE, secs_remaining=570, teams=teams(score=1))
    field.settle(lambda: field.get(f"/api/matches/{match_id}/state")["score"] == {"home": 1})
    assert 30.0 <= field.get(f"/api/matches/{match_id}/state")["t"] < 35  # 30 s, and the clock runs on since


def test_a_robot_first_named_by_a_packet_joins_before_its_changes_are_stored(field):
    """A goal and the first penalty of a robot the match does not know yet (b5): the robot joins the match,
    then both changes are stored; Touchline and the GameController agree, 1:0."""
    m = field.post("/api/matches", {"name": "Friendly", "home_team": "Blue Spider", "away_team": "Crude Scientists"})
    field.post(f"/api/matches/{m['id']}/agents", {"agents": [{"key": k} for k in ("b1", "h4")]})
    field.post(f"/api/matches/{m['id']}/contracts", {"agent": "h4", "role": "GC-op"})
    field.app.state.settings.gc_match = m["id"]
    field.bridge.recorder.fed = None
    field.packet_9(state=3, kick_off_team=BLUE, secs_remaining=590, teams=teams())
    players = [(0, 0), (0, 0), (0, 0), (0, 0), (2, 45), (14, 0)]
    field.packet_9(
        state=3,
        kick_off_team=BLUE,
        secs_remaining=589,
        teams=({"number": BLUE, "score": 1, "players": players}, {"number": RED}),
    )
    field.settle(lambda: any(e["args"].get("robot") == "b5" for e in field.gc_events(m["id"])))
    agents = {a["key"] for a in field.get(f"/api/matches/{m['id']}/agents")}
    assert "b5" in agents
    state = field.get(f"/api/matches/{m['id']}/state")
    assert state["score"] == {"home": 1} and state["robots"]["b5"]["state"] == "penalized"
    assert "refused by the vocabulary" not in field.link()["counts"]


def test_a_change_that_cannot_be_stored_waits_is_shown_and_is_stored_later(field, monkeypatch):
    """The store refuses the goal once (as it would refuse any act it cannot take): the bridge's view stays, the
    link page says what waits, and the GameController's next packet stores it; nothing is lost or doubled."""
    from webapp.errors import InputError
    from webapp.gamecontroller import bridge as bridge_module

    match_id = field.new_match()
    play_2015_first_minutes(field)
    field.settle(lambda: len(field.gc_events(match_id)) >= 7)
    real = bridge_module.store.append_events
    refusals = []

    def refuse_once(session, mid, events, **kw):
        if not refusals:
            refusals.append(len(events))
            raise InputError.at(["gamecontroller", 0, "act"], "refused for the test")
        return real(session, mid, events, **kw)

    monkeypatch.setattr(bridge_module.store, "append_events", refuse_once)
    field.packet_9(repeat=1, state=3, kick_off_team=BLUE, secs_remaining=570, teams=teams(score=1))
    field.settle(lambda: refusals)
    assert field.link()["unstored"] == {str(match_id): "refused for the test"}
    page = httpx.get(f"{field.url}/gamecontroller", headers=field.headers, timeout=10)
    assert "wait to be stored (refused for the test)" in page.text
    field.packet_9(repeat=2, state=3, kick_off_team=BLUE, secs_remaining=569, teams=teams(score=1))
    field.settle(lambda: field.get(f"/api/matches/{match_id}/state")["score"] == {"home": 1})
    goals = [e for e in field.gc_events(match_id) if "GoalScored" in str(e["args"].get("content"))]
    assert len(goals) == 1 and field.link()["unstored"] == {}
