"""Penalty clocks as GameController 3 runs them, followed by the monitor from the control data alone.

A small GameController 3, stepped a second at a time as its own code does (RoboCup-SPL/GameController3):
- `timer.rs`: a penalty's timer runs under RunCondition::ReadyOrPlaying, in ready and playing only; the half's
  clock runs in playing, and in ready and set once the half has begun (not a "long" game);
- `actions/penalize.rs`: most penalties are clipped at 0 (BehaviorAtZero::Clip: the robot stays penalized until
  unpenalized); motion in set expires by itself (Expire: unpenalize); a pick-up of a penalized robot keeps its
  timer (plus what the pick-up's duration has over the previous penalty's: nothing at 45 s each);
- `actions/timeout.rs`: a timeout stops the game (sent as initial, gamePhase timeout), rewinds the half's clock and
  cancels every penalty's timer (Timer::Stopped: secsTillUnpenalised 0, the robot stays penalized);
- `actions/switch_half.rs`: switching halves lifts every penalty.
Its packets go through the bridge's step (mapping.translate) into events, and the monitor's state at each
packet's match time must show each robot's secsTillUnpenalised.
"""

from __future__ import annotations

import math

from tests.gamecontroller import wire
from webapp.gamecontroller import packets as pk
from webapp.gamecontroller.mapping import View, mapping_for, translate
from webapp.monitor.fold import EventView, Monitor
from webapp.society.spec import load_society

HOME, AWAY = 5, 13
INITIAL, READY, SET, PLAYING, FINISHED = 0, 1, 2, 3, 4
PUSHING, MOTION_IN_SET, INACTIVE, PICKED_UP = 2, 3, 4, 7
CLIP, EXPIRE, STOPPED = "clip", "expire", "stopped"


class GameController3:
    def __init__(self):
        self.state, self.phase, self.first_half, self.secs = INITIAL, 0, True, 600.0
        self.timers: dict[int, list] = {}  # player -> [code, remaining, behaviour at zero]

    def step(self) -> None:
        """One second of GameController 3's time."""
        begun = self.secs != 600
        if self.state == PLAYING or (self.state in (READY, SET) and begun and self.phase == 0):
            self.secs -= 1
        if self.state in (READY, PLAYING):
            for player, timer in list(self.timers.items()):
                timer[1] = max(0.0, timer[1] - 1)
                if timer[1] == 0 and timer[2] == EXPIRE:
                    del self.timers[player]

    def timeout(self) -> None:
        """timeout.rs: the game stops (sent as initial, gamePhase timeout), the half's clock is rewound to where
        the stoppage began, and every penalty's timer is cancelled: it reads 0 and the robot stays penalized."""
        self.state, self.phase, self.secs = INITIAL, 3, self.secs + 3
        for timer in self.timers.values():
            timer[1], timer[2] = 0.0, STOPPED

    def penalize(self, player: int, code: int, seconds: float, behaviour: str = CLIP) -> None:
        if code == PICKED_UP and player in self.timers:
            seconds = self.timers[player][1]  # penalize.rs: the previous timer is kept
        self.timers[player] = [code, seconds, behaviour]

    def packet(self, number: int) -> pk.ControlData:
        players = [(0, 0)] * 7
        for player, (code, remaining, _) in self.timers.items():
            players[player - 1] = (code, math.ceil(remaining))  # control_message.rs: get_duration rounds up
        return pk.parse_control(
            wire.control_18(
                version=15,
                header=b"RGTD",
                packet_number=number,
                state=self.state,
                game_phase=self.phase,
                first_half=self.first_half,
                kicking_team=HOME,
                secs_remaining=int(self.secs),
                teams=({"number": HOME, "players": players}, {"number": AWAY}),
            )
        )


def script(gc: GameController3) -> list[pk.ControlData]:
    """A half with every case: motion in set across the kick-off and lifted by itself, pushing across a timeout
    and set, a pick-up of the pushed robot, a robot held at 0, the half's end and the switch of halves."""
    packets = []

    def second(action=None) -> None:
        if action is not None:
            action()
        packets.append(gc.packet(len(packets)))
        gc.step()

    def glance() -> None:
        """A packet at the same instant (GC 3 sends twice a second: the state just before an action is seen)."""
        packets.append(gc.packet(len(packets)))

    def to(**kw) -> None:
        for k, v in kw.items():
            setattr(gc, k, v)

    second(lambda: to(state=READY))  # the kick-off's ready: the half's clock stands at 600
    second(lambda: to(state=SET))
    second(lambda: gc.penalize(3, MOTION_IN_SET, 15, EXPIRE))  # stands in set
    second()
    second(lambda: to(state=PLAYING))
    for _ in range(3):
        second()
    second(lambda: gc.penalize(2, PUSHING, 45))
    second(lambda: gc.penalize(4, INACTIVE, 45))
    for _ in range(12):  # b3's motion in set runs out in playing and is lifted by itself
        second()
    second(lambda: gc.penalize(5, PUSHING, 45))
    second()
    glance()
    second(gc.timeout)  # timeout.rs: the half's clock is rewound, every penalty's timer is cancelled
    for _ in range(4):
        second()
    second(lambda: to(state=READY, phase=0))
    for _ in range(3):
        second()
    second(lambda: to(state=SET))
    second()
    second(lambda: to(state=PLAYING))
    second(lambda: gc.penalize(2, PICKED_UP, 45))  # picked up while penalized: it keeps its (cancelled) timer
    second(lambda: gc.timers.pop(5))  # the operator unpenalizes b5, held at 0 since the timeout
    second(lambda: gc.penalize(6, INACTIVE, 45))
    for _ in range(50):  # b6's inactivity reaches 0 and holds
        second()
    second(lambda: (gc.timers.pop(4), gc.timers.pop(6)))  # the operator unpenalizes b4 and b6
    second(lambda: to(state=FINISHED))  # the half's end: the clocks stand
    for _ in range(3):
        second()
    second(lambda: (to(state=INITIAL, first_half=False, secs=600.0), gc.timers.clear()))  # switch_half.rs
    second()
    return packets


def test_the_monitor_shows_gamecontroller_3s_penalty_clocks_at_every_packet():
    mapping, society = mapping_for("spl-2023"), load_society("spl-2023")
    agents = {"h4": "human", **{f"b{n}": "robot" for n in range(1, 8)}, **{f"o{n}": "robot" for n in range(1, 8)}}
    monitor = Monitor(society, {"h4": "GC-op"}, agents)
    view, seq, checks = View(), 0, []
    gc = GameController3()
    for packet in script(gc):
        view, changes = translate(mapping, view, packet, {HOME: "home", AWAY: "away"})
        for change in changes:
            for act, args in change.acts:
                seq += 1
                monitor.apply(EventView(seq, view.t, "h4", act, args))
        checks.append((view.t, packet))
    # packets while the match clock stands share one match time: the state there is that of the last of them
    last = dict(checks)
    held_at_zero = 0
    for t, packet in last.items():
        robots = monitor.state(t).robots
        for player, robot in enumerate(packet.teams[0].players[:7], start=1):
            shown = robots[f"b{player}"]
            if robot.penalty == 0:
                assert shown.state != "penalized", (t, player)
                continue
            assert shown.state == "penalized" and shown.remaining == robot.secs_till_unpenalised, (t, player, shown)
            held_at_zero += robot.secs_till_unpenalised == 0
    stood = sum(p.state in (INITIAL, SET, FINISHED) and any(r.penalty for r in p.teams[0].players) for _, p in checks)
    cancelled = sum(p.game_phase == 3 and p.teams[0].players[4].penalty == PUSHING for _, p in checks)
    lifted = [p.teams[0].players[2].penalty for _, p in checks]
    # the sequence did hold robots at 0, stop clocks, cancel a timer in a timeout and lift motion in set by itself
    assert held_at_zero >= 8 and stood >= 8 and cancelled >= 4
    assert MOTION_IN_SET in lifted and lifted[-1] == 0 and lifted.index(0, lifted.index(MOTION_IN_SET)) < 30
