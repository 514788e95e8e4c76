"""GameController 3 logs written by the tests, in the form GameController 3 writes them (log.rs, types.rs, timer.rs,
action.rs; serde_yaml): an item per entry, tagged entries and timers, the whole game state after each action.

`Game` keeps a game as GameController 3's types.rs has it (2023's tree or today's: standby, motion in standby, a
kicking side that may be none, fallback mode), or as the HSL GameController's has it (tree "hsl19" of April 2026 and
"hsl20" of RoboCup 2026: the division, `stopped`, cautions, free kicks and throw-ins), and `LogWriter` writes what
happens to it; the tests say what
happens, and what GameController 3's actions would change is done by their small helpers here, each naming the
action file it follows. Nothing here reads Touchline's code.
"""

from __future__ import annotations

import base64
import copy
import math
import struct
from pathlib import Path
from typing import Any

import yaml

PARAMS = Path(__file__).resolve().parents[2] / "webapp" / "society" / "competitions"  # GameController 3's files
STATUS = struct.Struct("<4sBBBB3ff2f")  # "RGrt" version 4 (status_message.rs, RoboCupGameControlData.h)


class Tagged(dict):
    def __init__(self, tag: str, *args, **kw):
        super().__init__(*args, **kw)
        self.tag = tag


class Expire(list):
    pass


class _Dumper(getattr(yaml, "CSafeDumper", yaml.SafeDumper)):  # type: ignore[misc]  # libyaml where installed
    pass


_Dumper.add_representer(Tagged, lambda d, v: d.represent_mapping(f"!{v.tag}", dict(v).items()))
_Dumper.add_representer(Expire, lambda d, v: d.represent_sequence("!expire", list(v)))


def duration(seconds: float) -> list[int]:
    """A SignedDuration as serde writes it: [secs, nanos], both carrying the sign (timer.rs)."""
    secs = int(seconds)  # toward zero
    nanos = round((seconds - secs) * 1e9)
    return [secs, nanos]


def started(seconds: float, run: str, at_zero: Any) -> Tagged:
    return Tagged("started", remaining=duration(seconds), runCondition=run, behaviorAtZero=at_zero)


def remaining(timer: Any) -> float:
    if not isinstance(timer, Tagged):
        return 0.0
    secs, nanos = timer["remaining"]
    return secs + nanos / 1e9


def status_datagram(team: int, player: int, x=0.0, y=0.0, theta=0.0, fallen=0, ball_age=-1.0, ball=(0.0, 0.0)) -> bytes:
    return STATUS.pack(b"RGrt", 4, player, team, fallen, x, y, theta, ball_age, *ball)


# control_message.rs: the names of types.rs as the control data's codes
STATE_CODES = {"initial": 0, "ready": 1, "set": 2, "playing": 3, "finished": 4, "standby": 5, "timeout": 0}
SET_PLAY_CODES = {
    "noSetPlay": 0,
    "kickOff": 0,
    "kickIn": 4,
    "goalKick": 1,
    "cornerKick": 3,
    "pushingFreeKick": 2,
    "penaltyKick": 5,
}
PENALTY_CODES = {
    "noPenalty": 0, "substitute": 14, "pickedUp": 7, "illegalPositionInSet": 9, "illegalPosition": 5, "motionInSet": 3,
    "fallenInactive": 4, "localGameStuck": 8, "ballHolding": 1, "playingWithArmsHands": 1, "playerStance": 10,
    "playerPushing": 2, "leavingTheField": 6, "motionInStandby": 11,
}  # fmt: skip


def get_duration(seconds: float, low: int, high: int) -> int:
    """control_message.rs: whole seconds, one more for a positive fraction, clamped."""
    whole = int(seconds)
    return max(low, min(high, whole + (1 if seconds - whole > 1e-9 else 0)))


HSL_SET_PLAY_CODES = {
    "noSetPlay": 0, "kickOff": 0, "directFreeKick": 1, "indirectFreeKick": 2, "penaltyKick": 3, "throwIn": 4,
    "goalKick": 5, "cornerKick": 6,
}  # fmt: skip
HSL_PENALTY_CODES = {
    "hsl19": {
        "noPenalty": 0, "illegalPositioning": 1, "motionInSet": 2, "localGameStuck": 3, "incapableRobot": 4,
        "pickedUp": 5, "ballHolding": 6, "leavingTheField": 7, "playingWithArmsHands": 8, "pushing": 9, "sentOff": 10,
        "substitute": 11,
    },
    "hsl20": {
        "noPenalty": 0, "illegalPositioning": 1, "motionInSet": 2, "motionInStop": 3, "localGameStuck": 4,
        "incapableRobot": 5, "pickedUp": 6, "ballHolding": 7, "leavingTheField": 8, "playingWithArmsHands": 9,
        "pushing": 10, "cautioned": 11, "sentOff": 12, "substitute": 13,
    },
}  # fmt: skip


def hsl_control_datagram(game: dict, home: int, away: int, tree: str) -> bytes:
    """The true data the HSL GameController sends (its control_message.rs): version 19 (198 bytes) or 20 (158)."""
    robot = 4 if tree == "hsl19" else 3
    size = 10 + 20 * robot
    order = ("home", "away") if game["sides"] == "homeDefendsLeftGoal" else ("away", "home")
    numbers = {"home": home, "away": away}
    out = bytearray(18 + 2 * size)
    out[0:4] = b"RGTD"
    out[4], out[5], out[6], out[7], out[8] = (19 if tree == "hsl19" else 20), 0, 5, 1, int(game["stopped"])
    phase = game["phase"]
    out[9] = (
        3
        if game["state"] == "timeout"
        else 1
        if phase == "penaltyShootout"
        else 2
        if phase in ("firstExtraHalf", "secondExtraHalf")
        else 0
    )
    kicking = numbers.get(game["kickingSide"], 255) if game["kickingSide"] else 255
    out[10], out[11] = STATE_CODES[game["state"]], HSL_SET_PLAY_CODES[game["setPlay"]]
    out[12], out[13] = int(phase in ("firstHalf", "firstExtraHalf")), kicking
    struct.pack_into("<hh", out, 14, get_duration(remaining(game["primaryTimer"]), -32768, 32767), 0)
    for base, side in zip((18, 18 + size), order, strict=True):
        team = game["teams"][side]
        out[base], out[base + 3], out[base + 4] = numbers[side], team["goalkeeper"] or 0, team["score"]
        out[base + 5] = team["penaltyShot"]
        struct.pack_into("<HH", out, base + 6, team["penaltyShotMask"], team["messageBudget"])
        for i, player in enumerate(team["players"]):
            at = base + 10 + robot * i
            out[at] = HSL_PENALTY_CODES[tree][player["penalty"]]
            out[at + 1] = get_duration(remaining(player["penaltyTimer"]), 0, 255)
            if tree == "hsl19":
                out[at + 2], out[at + 3] = player["warnings"], player["cautions"]
            else:
                out[at + 2] = player["cautions"]
    return bytes(out)


def control_datagram(game: dict, home: int, away: int, tree: str) -> bytes:
    """The true data GameController 3 sends of a game (control_message.rs), version 15 or 18, 118 bytes."""
    if tree.startswith("hsl"):
        return hsl_control_datagram(game, home, away, tree)
    order = ("home", "away") if game["sides"] == "homeDefendsLeftGoal" else ("away", "home")
    numbers = {"home": home, "away": away}
    out = bytearray(118)
    out[0:4] = b"RGTD"
    out[4], out[5], out[6], out[7], out[8] = (15 if tree == "2023" else 18), 0, 7, 0, 0
    phase = 3 if game["state"] == "timeout" else 1 if game["phase"] == "penaltyShootout" else 0
    kicking = numbers.get(game["kickingSide"], 255) if game["kickingSide"] else 255
    out[9], out[10], out[11] = phase, STATE_CODES[game["state"]], SET_PLAY_CODES[game["setPlay"]]
    out[12], out[13] = int(game["phase"] == "firstHalf"), kicking
    struct.pack_into("<hh", out, 14, get_duration(remaining(game["primaryTimer"]), -32768, 32767), 0)
    for base, side in zip((18, 68), order, strict=True):
        team = game["teams"][side]
        out[base], out[base + 3], out[base + 4] = numbers[side], team["goalkeeper"] or 0, team["score"]
        out[base + 5] = team["penaltyShot"]
        struct.pack_into("<HH", out, base + 6, team["penaltyShotMask"], team["messageBudget"])
        for i, player in enumerate(team["players"]):
            out[base + 10 + 2 * i] = PENALTY_CODES[player["penalty"]]
            out[base + 11 + 2 * i] = get_duration(remaining(player["penaltyTimer"]), 0, 255)
    return bytes(out)


class LogWriter:
    def __init__(
        self,
        tree: str = "2023",
        home: int = 5,
        away: int = 13,
        players: int = 7,
        long: bool = False,
        half: float = 600.0,
        messages: int = 1200,
    ):
        self.tree, self.home, self.away, self.half = tree, home, away, half
        self.now = 0.0
        self.items: list[dict] = []
        # what GameController 3 put on the network meanwhile: (time, "control" | "status", datagram), when asked
        self.wire: list[tuple[float, str, bytes]] | None = None
        self.status_second = -1  # the last whole second the robots sent their status in
        # the competition's own params.yaml, as the GameController puts it into the log's metadata
        self.hsl = tree.startswith("hsl")
        if self.hsl:  # the HSL GameController's division (params.yaml of April 2026)
            file = PARAMS / "hsl-2026-04" / "middle_advanced" / "params.yaml"
        else:
            file = PARAMS / ("gc3-2023-07" if tree == "2023" else "gc3-2026-03") / "champions_cup" / "params.yaml"
        competition: dict[str, Any] = yaml.safe_load(file.read_text())
        if tree == "hsl20":  # types.rs of RoboCup 2026: every penalty of the enum has its parameters
            zero = {"secs": 0, "nanos": 0}
            competition["penalties"]["motionInStop"] = {"duration": {"secs": 15, "nanos": 0}, "incremental": False}
            competition["penalties"]["cautioned"] = {"duration": {"secs": 30, "nanos": 0}, "incremental": False}
            competition["penalties"].setdefault("sentOff", {"duration": zero, "incremental": False})
        competition.update(
            playersPerTeam=players, halfDuration={"secs": int(half), "nanos": 0}, messagesPerTeam=messages
        )
        game_params: dict[str, Any] = {
            "teams": {
                "home": {"number": home, "fieldPlayerColor": "black", "goalkeeperColor": "blue"},
                "away": {"number": away, "fieldPlayerColor": "red", "goalkeeperColor": "yellow"},
            },
            "long": long,
            "kickOffSide": "home",
            "sideMapping": "homeDefendsLeftGoal",
        }
        if self.hsl:
            del game_params["long"]  # the HSL's GameParams (types.rs) have no long game
        versions = {"2023": "4.0.0", "2025": "4.4.0", "hsl19": "6.0.0", "hsl20": "7.0.0"}
        when = {"2023": "2023-07-08", "2025": "2025-07-18", "hsl19": "2026-04-17", "hsl20": "2026-07-02"}
        self.item(
            Tagged(
                "metadata",
                creator="GameController",
                version=versions[tree],
                timestamp=f"{when[tree]}T10:00:00.000000000Z",
                params={"competition": competition, "game": game_params},
            )
        )
        team = {
            "goalkeeper": 1,
            "score": 0,
            "penaltyCounter": 0,
            "timeoutBudget": 1,
            "messageBudget": messages,
            "illegalCommunication": False,
            "penaltyShot": 0,
            "penaltyShotMask": 0,
            "players": [{"penalty": "noPenalty", "penaltyTimer": "stopped"} for _ in range(20)],
        }
        if tree == "2025":
            team["fallbackMode"] = False
        if self.hsl:
            for player in team["players"]:
                player["cautions"] = 0
                if tree == "hsl19":
                    player["warnings"] = 0
        for n in range(players + 1, 21):
            team["players"][n - 1]["penalty"] = "substitute"
        self.game: dict[str, Any] = {
            "sides": "homeDefendsLeftGoal",
            "phase": "firstHalf",
            "state": "initial",
            "setPlay": "noSetPlay",
            "kickingSide": "home",
            "primaryTimer": started(half, "playing", "overflow"),
            "secondaryTimer": "stopped",
            "timeoutRewindTimer": "stopped",
            "teams": {"home": copy.deepcopy(team), "away": copy.deepcopy(team)},
        }
        if self.hsl:
            self.game["stopped"] = False

    # ---------------------------------------------------------------------------------------------- writing

    def item(self, entry: Any) -> None:
        secs = int(self.now)
        self.items.append({"timestamp": {"secs": secs, "nanos": round((self.now - secs) * 1e9)}, "entry": entry})

    def write(self, path: Path, end: bool = True) -> Path:
        if end:
            self.item("end")
        with path.open("w") as f:
            for item in self.items:  # one item at a time, as the GameController's logger appends them
                f.write(yaml.dump([item], Dumper=_Dumper, sort_keys=False, default_flow_style=False))
        return path

    def action(self, kind: str, args: Any = None, source: str = "user") -> None:
        self.item(Tagged("action", source=source, action={"type": kind, "args": args}))

    def state(self) -> None:
        self.item(Tagged("gameState", copy.deepcopy(self.game)))
        self.send()

    def send(self) -> None:
        """The control data of the game now (control_message.rs), when the wire is recorded."""
        if self.wire is not None:
            self.wire.append((self.now, "control", control_datagram(self.game, self.home, self.away, self.tree)))

    def status(self, team: int, player: int, host: str = "10.0.5.1", **kw) -> None:
        datagram = status_datagram(team, player, **kw)
        self.item(Tagged("statusMessage", host=host, data=base64.b64encode(datagram).decode()))
        if self.wire is not None:  # forwarded to a monitor: the sender's address, then the datagram (lib.rs)
            self.wire.append((self.now, "status", bytes(int(b) for b in host.split(".")) + datagram))

    def team_message(self, side: str, illegal: bool = False) -> None:
        """A team message: the datagram, then the action the runtime makes of it (team_message.rs)."""
        number = self.home if side == "home" else self.away
        self.item(Tagged("teamMessage", team=number, host="10.0.5.1", data=base64.b64encode(b"\x00" * 8).decode()))
        self.action("teamMessage", {"side": side, "illegal": illegal}, source="network")
        team = self.game["teams"][side]
        if team["messageBudget"] == 0 or illegal:
            team["illegalCommunication"] = True
            team["score"] = 0
        if team["messageBudget"] > 0:
            team["messageBudget"] -= 1
        self.state()

    def monitor_request(self) -> None:
        self.item(Tagged("monitorRequest", host="10.0.0.9", data=base64.b64encode(b"RGTr\x00").decode()))

    # ---------------------------------------------------------------------------------------------- time

    def run(self, seconds: float, step: float = 0.5, status: bool = False) -> None:
        """Time passes as timer.rs counts it: the primary timer in playing (and in ready and set once the half
        began, unless long); penalty timers in ready and playing; robots send status messages each second."""
        left = seconds
        while left > 1e-9:
            dt = min(step, left)
            self.now += dt
            left -= dt
            g = self.game
            if g.get("stopped"):  # the HSL's timer.rs: nothing runs while play is stopped
                self.send()
                continue
            begun = remaining(g["primaryTimer"]) != self.half
            runs = g["state"] == "playing" or (
                g["state"] in ("ready", "set") and g["phase"] != "penaltyShootout" and begun and not self.long_game
            )
            if runs and isinstance(g["primaryTimer"], Tagged):
                g["primaryTimer"]["remaining"] = duration(remaining(g["primaryTimer"]) - dt)
            secondary = g["secondaryTimer"]
            if isinstance(secondary, Tagged) and secondary["runCondition"] == "always":
                secondary["remaining"] = duration(remaining(secondary) - dt)
            if g["state"] in ("ready", "playing"):
                for team in g["teams"].values():
                    for player in team["players"]:
                        timer = player["penaltyTimer"]
                        if isinstance(timer, Tagged):
                            timer["remaining"] = duration(max(0.0, remaining(timer) - dt))
            self.send()
            second = math.floor(self.now + 1e-9)
            if status and second > self.status_second:  # a status message a second from each robot
                self.status_second = second
                for number in (self.home, self.away):
                    for p in range(1, 8):
                        self.status(number, p, x=100.0 * p + self.now, y=-50.0 * p)

    @property
    def long_game(self) -> bool:
        return bool(self.items[0]["entry"]["params"]["game"].get("long", False))

    # ---------------------------------------------------------------------------------------------- actions

    def set_state(self, state: str, kind: str = "waitForSetPlay", args: Any = None, source: str = "user") -> None:
        self.action(kind, args, source)
        self.game["state"] = state
        self.state()

    def penalize(self, side: str, player: int, call: str, penalty: str, seconds: float) -> None:
        """penalize.rs: the penalty with its timer (clip at 0; motion in set expires)."""
        self.action("penalize", {"side": side, "player": player, "call": call})
        at_zero: Any = (
            Expire([{"type": "unpenalize", "args": {"side": side, "player": player}}])
            if penalty == "motionInSet"
            else "clip"
        )
        team = self.game["teams"][side]
        kept = {k: v for k, v in team["players"][player - 1].items() if k in ("cautions", "warnings")}
        # penalize.rs of the HSL of RoboCup 2026: no timer but motion in set's (unpenalize.rs starts it later)
        waits = self.tree == "hsl20" and penalty != "motionInSet"
        team["players"][player - 1] = {
            "penalty": penalty,
            "penaltyTimer": "stopped" if waits else started(seconds, "readyOrPlaying", at_zero),
            **kept,
        }
        if penalty in ("playerPushing", "illegalPosition", "ballHolding"):
            team["penaltyCounter"] += 1
        self.state()

    def unpenalize(self, side: str, player: int, source: str = "user") -> None:
        self.action("unpenalize", {"side": side, "player": player}, source)
        self.game["teams"][side]["players"][player - 1].update(penalty="noPenalty", penaltyTimer="stopped")
        self.state()

    # the HSL's actions ---------------------------------------------------------------------------------------

    def start_penalty_timer(self, side: str, player: int, seconds: float) -> None:
        """unpenalize.rs (HSL of RoboCup 2026): the first unpenalize of a penalized robot starts its timer."""
        self.action("unpenalize", {"side": side, "player": player, "force": False})
        self.game["teams"][side]["players"][player - 1]["penaltyTimer"] = started(seconds, "readyOrPlaying", "clip")
        self.state()

    def stop_play(self, resume: bool = False) -> None:
        """stop_play.rs: play stopped, or resumed."""
        self.action("stopPlay", {"resume": resume})
        self.game["stopped"] = not resume
        self.state()

    def free_kick(self, side: str, play: str, seconds: float = 45) -> None:
        """start_set_play.rs (HSL): a set play without a ready state stops play; its time runs always (not while
        stopped) and finishes it at 0."""
        self.action("startSetPlay", {"side": side, "setPlay": play})
        self.game.update(setPlay=play, kickingSide=side, stopped=True)
        self.game["secondaryTimer"] = started(seconds, "always", Expire([{"type": "finishSetPlay", "args": None}]))
        self.state()

    def caution(self, side: str, player: int) -> None:
        """penalize.rs (HSL, RoboCup 2026): a caution counts; the second sends the robot off, its cautions to 0.
        In the tree of April 2026 a caution is counted only; in RoboCup 2026's it removes the robot (cautioned)."""
        self.action("penalize", {"side": side, "player": player, "call": "caution"})
        robot = self.game["teams"][side]["players"][player - 1]
        robot["cautions"] += 1
        if robot["cautions"] >= 2:
            robot.update(cautions=0, penalty="sentOff", penaltyTimer="stopped")
        elif self.tree == "hsl20":
            robot.update(penalty="cautioned", penaltyTimer="stopped")
        self.state()

    def goal(self, side: str) -> None:
        """goal.rs: a goal (outside the shoot-out: the other team's kick-off, ready)."""
        self.action("goal", {"side": side})
        team = self.game["teams"][side]
        if self.game["phase"] == "penaltyShootout":
            if not team["illegalCommunication"]:
                team["score"] += 1
            self.game["state"] = "finished"
        else:
            if not team["illegalCommunication"]:
                team["score"] += 1
            self.game.update(state="ready", setPlay="kickOff", kickingSide="away" if side == "home" else "home")
        self.state()

    def start_set_play(self, side: str, play: str) -> None:
        """start_set_play.rs: a set play without a ready state goes on in playing with its 30 s."""
        self.action("startSetPlay", {"side": side, "setPlay": play})
        self.game.update(setPlay=play, kickingSide=side)
        self.game["secondaryTimer"] = started(30, "always", Expire([{"type": "finishSetPlay", "args": None}]))
        self.state()

    def finish_set_play(self) -> None:
        self.action("finishSetPlay", None, source="timer")
        self.game.update(setPlay="noSetPlay")
        self.game["secondaryTimer"] = "stopped"
        self.state()

    def timeout(self, side: str, rewind: float) -> None:
        """timeout.rs: every penalty timer cancelled, the primary timer rewound, the next kick-off the other's."""
        self.action("timeout", {"side": side})
        for team in self.game["teams"].values():
            for player in team["players"]:
                player["penaltyTimer"] = "stopped"
        self.game["primaryTimer"]["remaining"] = duration(remaining(self.game["primaryTimer"]) + rewind)
        self.game.update(state="timeout", setPlay="noSetPlay", kickingSide="away" if side == "home" else "home")
        self.game["teams"][side]["timeoutBudget"] -= 1
        self.state()

    def finish_half(self) -> None:
        self.set_state("finished", "finishHalf")

    def switch_half(self) -> None:
        """switch_half.rs: everyone unpenalized (not substitutes), second half, initial, the other kick-off."""
        self.action("switchHalf", None, source="timer")
        for team in self.game["teams"].values():
            for player in team["players"]:
                if player["penalty"] != "substitute":
                    player.update(penalty="noPenalty", penaltyTimer="stopped")
        self.game.update(
            sides="homeDefendsRightGoal", phase="secondHalf", state="initial", kickingSide="away", setPlay="noSetPlay"
        )
        self.game["primaryTimer"] = started(self.half, "playing", "overflow")
        self.state()

    def undo(self, states: int, restore: dict) -> None:
        """undo.rs: the game as it was before the last `states` user actions (the test gives that game)."""
        self.action("undo", {"states": states})
        self.game = copy.deepcopy(restore)
        self.state()

    def shootout(self) -> None:
        self.action("startPenaltyShootout", {"sides": "homeDefendsLeftGoal"})
        self.game.update(phase="penaltyShootout", state="initial", setPlay="noSetPlay")
        self.game["primaryTimer"] = started(30, "playing", "clip")
        self.state()

    def shot(self, side: str, scored: bool) -> None:
        """wait_for_penalty_shot.rs, free_penalty_shot.rs, goal.rs / finish_penalty_shot.rs."""
        self.game["teams"][side]["penaltyShot"] += 1
        self.game["kickingSide"] = side
        self.game["primaryTimer"] = started(30, "playing", "clip")
        self.set_state("set", "waitForPenaltyShot")
        self.set_state("playing", "freePenaltyShot")
        self.run(10)
        if scored:
            self.goal(side)
        else:
            self.set_state("finished", "finishPenaltyShot")


def whole_game(tree: str, path: Path, messages: int = 1200, status: bool = True) -> LogWriter:
    """A game with every entry kind and every action type: kick-off, penalties (motion in set expiring, a
    pushing held at 0, a pick-up), set plays and their end, goals and an undone one, a timeout, team messages until
    the home team's illegal communication, a half whose clock overflows below 0, the switch of halves, extra time,
    a global game stuck, a substitution, a switch of team mode, and a shoot-out."""
    w = LogWriter(tree, messages=messages)
    w.state()
    w.run(2, status=status)
    w.monitor_request()
    w.item(Tagged("statusMessage", host="10.0.5.9", data=base64.b64encode(b"RGrt\xff" + bytes(20)).decode()))  # VRC
    if tree == "2025":
        w.set_state("standby", "waitForReady")
    w.set_state("ready", "startSetPlay", {"side": "home", "setPlay": "kickOff"})
    w.run(40, status=status)
    w.set_state("set", "waitForSetPlay")
    w.penalize("away", 2, "motionInSet", "motionInSet", 15)
    w.run(3, status=status)
    w.set_state("playing", "freeSetPlay")
    w.run(15, status=status)  # motion in set runs out after 15 s of playing: expire -> unpenalize (timer)
    w.unpenalize("away", 2, source="timer")
    w.run(5, status=status)
    w.penalize("home", 3, "pushing", "playerPushing", 45)
    w.run(10, status=status)
    w.start_set_play("away", "kickIn")
    w.run(12, status=status)
    w.finish_set_play()  # the ball moved: the set play ends before its 30 s
    w.run(5, status=status)
    w.goal("home")
    w.run(10, status=status)
    w.set_state("set", "waitForSetPlay")
    w.run(2, status=status)
    w.set_state("playing", "freeSetPlay")
    w.run(10, status=status)
    before = copy.deepcopy(w.game)
    w.goal("away")
    w.run(1, status=status)
    w.undo(1, before)  # the goal was not one
    w.run(5, status=status)
    before = copy.deepcopy(w.game)
    w.penalize("away", 4, "fallenInactive", "fallenInactive", 45)
    w.run(2, status=status)
    w.undo(1, before)  # nor was the call
    w.action("selectPenaltyShotPlayer", {"side": "home", "player": 1, "goalkeeper": True})
    w.state()
    w.timeout("away", 8)  # the stoppage's 8 s are given back to the half
    w.run(20, status=status)
    w.set_state("ready", "startSetPlay", {"side": "home", "setPlay": "kickOff"})
    w.run(10, status=status)
    w.set_state("set", "waitForSetPlay")
    w.set_state("playing", "freeSetPlay")
    w.penalize("away", 5, "requestForPickUp", "pickedUp", 45)
    w.run(50, status=status)  # held at 0 after 45 s
    w.unpenalize("away", 5)
    for _ in range(4):
        w.team_message("home")
        w.team_message("away")
        w.run(1, status=status)
    w.action("globalGameStuck", None)
    w.game.update(state="ready", setPlay="kickOff", kickingSide="away")
    w.state()
    w.run(5, status=status)
    w.set_state("set", "waitForSetPlay")
    w.set_state("playing", "freeSetPlay")
    w.run(remaining(w.game["primaryTimer"]) + 3, status=status)  # the half's clock overflows below 0 ...
    w.finish_half()  # ... until the operator finishes the half
    w.run(3, status=status)
    w.switch_half()
    w.action("substitute", {"side": "home", "playerIn": 6, "playerOut": 7})
    w.state()
    w.action("switchTeamMode", {"side": "away", "mode": "fallback"})
    w.state()
    w.set_state("ready", "startSetPlay", {"side": "away", "setPlay": "kickOff"})
    w.run(10, status=status)
    w.set_state("set", "waitForSetPlay")
    w.set_state("playing", "freeSetPlay")
    w.run(20, status=status)
    w.goal("home")
    w.run(2, status=status)
    while w.game["teams"]["home"]["messageBudget"] > 0:
        w.team_message("home")
    w.team_message("home")  # over the budget: illegal communication, the score is 0 for good
    w.run(2, status=status)
    w.set_state("set", "waitForSetPlay")
    w.set_state("playing", "freeSetPlay")
    w.run(5, status=status)
    w.action("addExtraTime", None)
    w.game["primaryTimer"]["remaining"] = duration(remaining(w.game["primaryTimer"]) + 60)
    w.state()
    w.run(remaining(w.game["primaryTimer"]), status=status)
    w.finish_half()
    w.shootout()
    w.shot("home", False)
    w.shot("away", True)  # a shoot-out goal: the shot's, not the match's (goal.rs)
    w.write(path)
    return w
