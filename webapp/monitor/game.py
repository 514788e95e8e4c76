"""The game as the GameController keeps it: the robots' states, the half and its clock, the score, penalties
with their timers, requests and decisions, and robot conditions timed against their bounds (a fallen robot,
a held ball). Which acts do what comes from the rule set (`game:` and `monitor.timers` in the spec).
"""

from __future__ import annotations

import heapq
import math
from collections import defaultdict
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from webapp import agents as agent_keys
from webapp.monitor import state as out
from webapp.monitor.game_rules import GameRules
from webapp.monitor.matching import parsed
from webapp.monitor.timeline import Log, Spans
from webapp.society import language as lang
from webapp.society.spec import Society, Timer

KICK_OFF = "KickOff"  # Appendix B's GameSituation of a kick-off (and of a shot in a shoot-out)
STOPPED = "(play stopped)"  # in the run phases: no state's clock runs while play is stopped


def run_time(phases: Log[str], runs: frozenset[str], start: float, end: float) -> float:
    """How long the game was in one of `runs` between start and end (the phases log holds when each began)."""
    i = phases.index_at(start)
    t, phase = start, phases.values[i] if i >= 0 else ""
    total = 0.0
    times = phases.times
    for j in range(i + 1, len(times)):
        if times[j] > end:
            break
        if phase in runs:
            total += times[j] - t
        t, phase = times[j], phases.values[j]
    if phase in runs:
        total += end - t
    return total


@dataclass(eq=False, slots=True)
class PenaltyRecord:
    robot: str
    names: Log[str]  # the penalty's name, which a later apply-penalty may give to a clock started first
    applied_at: float
    ends_at: float | None
    warning_at: float | None
    started_by: str  # the start act that began it; the other start act completes the same penalty
    ended_at: float | None = None
    warned_at: float | None = None
    # A clock that runs only in some states (GameController 3: ready and playing): `count` seconds at the start,
    # counted down while the game's phase is in `runs`; then `ends_at` is None and the remaining time is asked.
    phases: Log[str] | None = None
    runs: frozenset[str] = frozenset()
    count: float | None = None
    holds: bool = False  # at 0 it stays in force until it is ended
    warn_after: float | None = None  # of the clock's run, for a clock that runs in some states only
    # When its clock was stopped for good (GameController 3's timeout and mercy rule cancel every penalty's
    # timer): from then on it stands at 0 and the robot stays penalized until it is unpenalized.
    stopped_at: float | None = None

    def remaining_at(self, t: float) -> float | None:
        if self.stopped_at is not None and self.stopped_at <= t:
            return 0.0
        if self.phases is None:
            return None if self.ends_at is None else self.ends_at - t
        if self.count is None:
            return None
        return max(0.0, self.count - run_time(self.phases, self.runs, self.applied_at, t))

    def active(self, t: float) -> bool:
        if self.applied_at > t or (self.ended_at is not None and self.ended_at <= t):
            return False
        if self.stopped_at is not None and self.stopped_at <= t:
            return True
        if self.phases is None:
            return self.ends_at is None or t < self.ends_at
        if self.holds or self.count is None:
            return True
        left = self.remaining_at(t)
        return left is None or left > 0

    def warned_due(self, t: float) -> bool:
        """Whether its 10-s-left signal is due by t."""
        if self.stopped_at is not None and self.stopped_at <= t:
            return False
        if self.phases is None:
            return self.warning_at is not None and t >= self.warning_at
        left = self.remaining_at(t)
        return (
            self.warn_after is not None
            and self.count is not None
            and left is not None
            and (self.count - left >= self.warn_after)
        )

    def fields(self, t: float) -> dict:
        """Its `state.Penalty` at t, as the model's fields (a question validates many at once)."""
        active = self.active(t)
        left = self.remaining_at(t) if active else None
        return {
            "robot": self.robot,
            "penalty": self.names.at(t) or "",
            "applied_at": self.applied_at,
            "ends_at": self.ends_at,
            "ended_at": self.ended_at if self.ended_at is not None and self.ended_at <= t else None,
            "warned_at": self.warned_at if self.warned_at is not None and self.warned_at <= t else None,
            "active": active,
            "remaining": round(left, 3) if left is not None else None,
        }


@dataclass(eq=False, slots=True)
class TimerRecord:
    timer: Timer
    robot: str
    started_at: float
    start_seq: int
    stopped_at: float | None = None

    @property
    def fire_at(self) -> float:
        return self.started_at + self.timer.after

    def running(self, t: float) -> bool:
        return self.started_at <= t and (self.stopped_at is None or self.stopped_at > t)


@dataclass(eq=False, slots=True)
class RequestRecord:
    seq: int
    t: float
    by: str
    text: str
    decision: str | None = None
    decided_at: float | None = None
    applied_at: float | None = None

    def fields(self, t: float) -> dict:
        """Its `state.Request` at t, as the model's fields (a question validates many at once)."""
        decided = self.decided_at is not None and self.decided_at <= t
        return {
            "seq": self.seq,
            "t": self.t,
            "by": self.by,
            "request": self.text,
            "decision": self.decision if decided else None,
            "decided_at": self.decided_at if decided else None,
            "applied_at": self.applied_at if self.applied_at is not None and self.applied_at <= t else None,
        }


@dataclass(frozen=True, slots=True)
class ClockEntry:
    t: float
    half: int
    phase: str
    played: float  # of the half, when this entry began
    long: bool = False  # a long game (a play-off): the clock stands where only a played half runs it
    stopped: bool = False  # play stopped (the HSL's `stopped`): the clock stands whatever the state


@dataclass(frozen=True, slots=True)
class SetPlayRecord:
    name: str
    team: str | None
    t: float
    duration: float
    from_playing: bool  # its time runs from the next playing (a penalty kick: ready and set first)
    ended: bool = False  # the end of the set play under way


class GameBook:
    def __init__(self, society: Society, rules: GameRules, agents: Mapping[str, str]):
        self.rules = rules
        self.agents = agents
        self.robots = sorted((k for k, kind in agents.items() if kind == "robot"), key=agent_keys.order)
        self.clock = Log[ClockEntry](ClockEntry(float("-inf"), 1, rules.initial, 0.0))
        self.phases = Log[str](rules.initial)  # when each state began
        # the same, and when play stopped (STOPPED) and resumed: what every clock that runs in some states reads
        self.run_phases = Log[str](rules.initial)
        self._states = frozenset(rules.states)  # a set play's time runs in any of them, not while play is stopped
        self.cautions: dict[str, Log[int]] = {}  # robot -> its cautions in force (0 again once sent off)
        self.warnings: dict[str, Log[int]] = {}
        self.goals: dict[str, Log[int]] = {}
        self.decisions = Log[out.Decision]()
        self.requests = Log[RequestRecord]()
        self._open_requests: dict[tuple[str, str], list[RequestRecord]] = defaultdict(list)
        self.penalties = Log[PenaltyRecord]()
        self._by_robot: dict[str, Log[PenaltyRecord]] = defaultdict(Log)
        self.player_acts = Log[float]()
        self.set_plays = Log[SetPlayRecord]()
        self.game_phases = Log[str]()  # the game's phase announced last (timeout, penaltyShootout, ...)
        self.kick_offs = Log[str]()  # the team of the kick-off (of the next shot in a shoot-out)
        self.shots: dict[str, Log[float]] = {}  # team -> when each of its shots began (in playing)
        self.shootout_goals: dict[str, Log[int]] = {}
        self.illegal: dict[str, float] = {}  # team -> when its illegal communication set its score to 0
        self._long = False
        self.teams: Mapping[str, str] = {}  # robot -> team, for the penalties that grow with the team's count
        self._incremental: dict[str, int] = defaultdict(int)
        self._starts: dict[str, list[Timer]] = defaultdict(list)
        self._stops: dict[str, list[Timer]] = defaultdict(list)
        for timer in society.timers:
            self._starts[timer.start].append(timer)
            self._stops[timer.stop].append(timer)
        self._running: dict[tuple[str, str], TimerRecord] = {}
        self._due: list[tuple[float, int, TimerRecord]] = []  # a heap of running timers by when they fire
        self.next_due = math.inf  # when the first of them fires: no timer fires before it
        self._timers = Spans[TimerRecord]()
        self._timer_count = 0

    # ------------------------------------------------------------------------------------------ folding

    def due(self, t: float) -> list[TimerRecord]:
        """The timers that fire by t, in the order they fire (each once); stopped ones are skipped."""
        fired = []
        while self._due and self._due[0][0] <= t:
            _, _, rec = heapq.heappop(self._due)
            if rec.stopped_at is None:
                fired.append(rec)
        self.next_due = self._due[0][0] if self._due else math.inf
        return fired

    def pending(self, t: float) -> list[TimerRecord]:
        """Timers due by t that no event has reached yet (a question about a time after the newest event)."""
        return sorted(
            (r for _, _, r in self._due if r.fire_at <= t and r.stopped_at is None),
            key=lambda r: (r.fire_at, r.start_seq),
        )

    def plan(self, event) -> tuple[tuple[Callable[[Any, Any], None], Any], ...]:
        """What the event changes in the game (a part of its plan): the steps to take, in order, each with what it
        needs. It reads only the act, the actor's kind and argument values the rules name (`game_words`), which
        matching never takes for opaque, so it holds for every event of the event's abstract shape."""
        rules, act, args = self.rules, event.act, event.args
        steps: list[tuple[Callable[[Any, Any], None], Any]] = []
        if self.agents.get(event.actor) == rules.stuck_by:
            steps.append((self._player_act, None))
        if act == rules.state_act and args.get("receiver") in rules.state_receivers:
            content = _content(args)
            if isinstance(content, (lang.Str, lang.Name)) and content.text in rules.states:
                steps.append((self._on_state, content.text))
        if act == rules.goal_act:
            content = _content(args)
            if isinstance(content, lang.Atom) and content.pred == "gameSituation" and len(content.args) > 1:
                situation, team = getattr(content.args[0], "text", ""), getattr(content.args[1], "text", "")
                if situation == rules.goal_situation:
                    steps.append((self._on_goal, team))
                elif situation == rules.illegal_situation:
                    steps.append((self._on_illegal, team))
                elif situation == KICK_OFF:
                    steps.append((self._on_kick_off, team))
        if act in (rules.phase_act, rules.state_act):
            content = _content(args)
            if isinstance(content, lang.Atom) and len(content.args) == 1:
                value = getattr(content.args[0], "text", "")
                if act == rules.phase_act and content.pred == rules.phase_predicate:
                    steps.append((self._on_phase, value))
                elif act == rules.state_act and content.pred == rules.competition_predicate:
                    steps.append((self._on_competition, value))
        if act == rules.stop_act:
            content = _content(args)
            if isinstance(content, lang.Atom) and content.pred == rules.stop_predicate and len(content.args) == 1:
                value = getattr(content.args[0], "text", "")
                if value in (rules.stop_value, rules.resume_value):
                    steps.append((self._on_stop, value == rules.stop_value))
        if act == rules.caution_act and self.agents.get(str(args.get("receiver"))) == "robot":
            content = _content(args)
            if isinstance(content, (lang.Str, lang.Name)):
                if content.text == rules.caution_content:
                    steps.append((self._on_caution, None))
                elif content.text == rules.warning_content:
                    steps.append((self._on_warning, None))
        if act == rules.set_play_act and rules.set_plays:
            content = _content(args)
            if isinstance(content, lang.Atom) and content.pred == rules.set_play_predicate and content.args:
                name = getattr(content.args[0], "text", "")
                team = getattr(content.args[1], "text", None) if len(content.args) > 1 else None
                duration = rules.set_play_duration(name)
                if duration is not None:
                    steps.append((self._on_set_play, (name, team, duration)))
                elif name == rules.set_play_end:
                    steps.append((self._on_set_play_end, None))
        if any(s.matches(act, args) for s in rules.half_next):
            steps.append((self._on_half, None))
        if act == rules.decision_act:
            steps.append((self._on_decision, None))
        if isinstance(args.get("robot"), str):
            if any(s.matches(act, args) for s in rules.penalty_start):
                steps.append((self._penalty_start, None))
            elif rules.penalty_warn is not None and rules.penalty_warn.matches(act, args):
                steps.append((self._penalty_warn, None))
            elif rules.penalty_end is not None and rules.penalty_end.matches(act, args):
                steps.append((self._penalty_end, None))
        if act == rules.request_ask:
            if _content(args) is not None:
                steps.append((self._ask, None))
        elif act in (rules.request_decide, rules.request_apply) and isinstance(args.get("request"), str):
            steps.append((self._answer, None))
        if act in self._starts or act in self._stops:
            steps.append((self._timer_events, None))
        return tuple(steps)

    def apply(self, event, steps: tuple[tuple[Callable[[Any, Any], None], Any], ...]) -> None:
        """Take the steps of the event's plan."""
        for step, needs in steps:
            step(event, needs)

    def _player_act(self, event, _) -> None:
        self.player_acts.add(event.t, event.t)

    def _on_state(self, event, phase: str) -> None:
        self._state(event.t, phase)

    def _on_goal(self, event, team: str) -> None:
        rules, t = self.rules, event.t
        if team in self.illegal:
            return  # team_message.rs, goal.rs: after illegal communication a team's goals do not count
        self._end_set_play(t)  # goal.rs: a goal ends the set play under way
        if rules.shootout_goals_apart and self.game_phases.at(t) == rules.shootout_phase:
            shootout = self.shootout_goals.setdefault(team, Log())
            shootout.add(t, len(shootout) + 1)  # goal.rs: a shoot-out's goal is a shot scored, not a match goal
            return
        log = self.goals.get(team)
        if log is None:
            log = self.goals[team] = Log()
        log.add(t, len(log) + 1)
        mercy = rules.mercy_difference
        if mercy is not None:
            others = max(
                (len(g) for side, g in self.goals.items() if side != team and side not in self.illegal), default=0
            )
            if len(log) - others >= mercy:  # GameController 3's goal.rs: the mercy rule finishes the game
                self._state(t, rules.mercy_state)
                if rules.mercy_stops_penalties:
                    self._stop_penalty_clocks(t)

    def _on_stop(self, event, stopped: bool) -> None:
        """stop_play.rs: play stopped or resumed; while it is stopped no clock runs (timer.rs: `!game.stopped`)."""
        t, now = event.t, self.clock.values[-1]
        if now.stopped == stopped:
            return
        self.clock.add(t, ClockEntry(t, now.half, now.phase, self._played(now, t), now.long, stopped))
        self.run_phases.add(t, STOPPED if stopped else now.phase)

    def _on_caution(self, event, _) -> None:
        """penalize.rs (HSL): a caution counts; the one that makes `sending_off_after` sends the robot off, and its
        count starts again from 0."""
        rules, t, robot = self.rules, event.t, str(event.args["receiver"])
        log = self.cautions.setdefault(robot, Log())
        count = (log.at(t) or 0) + 1
        if count >= rules.sending_off_after:
            log.add(t, 0)
            current = self._active(robot, t)
            if current is not None:
                current.ended_at = t  # the sending-off takes the place of the penalty in force
            self._add_penalty(robot, t, rules.sending_off_penalty, None, None, event.act)
        else:
            log.add(t, count)

    def _on_warning(self, event, _) -> None:
        robot = str(event.args["receiver"])
        log = self.warnings.setdefault(robot, Log())
        log.add(event.t, (log.at(event.t) or 0) + 1)

    def _on_illegal(self, event, team: str) -> None:
        self.illegal.setdefault(team, event.t)

    def _on_kick_off(self, event, team: str) -> None:
        self.kick_offs.add(event.t, team)

    def _on_phase(self, event, phase: str) -> None:
        rules, t = self.rules, event.t
        self.game_phases.add(t, phase)
        if phase == rules.timeout_phase:
            self._end_set_play(t)  # timeout.rs: the set play ends
            if rules.timeout_stops_penalties:
                self._stop_penalty_clocks(t)

    def _on_competition(self, event, value: str) -> None:
        long = value == self.rules.competition_long
        if long != self._long:
            self._long = long
            now = self.clock.values[-1]
            self.clock.add(
                event.t, ClockEntry(event.t, now.half, now.phase, self._played(now, event.t), long, now.stopped)
            )

    def _on_set_play(self, event, play: tuple[str, str | None, float]) -> None:
        name, team, duration = play
        self.set_plays.add(
            event.t, SetPlayRecord(name, team, event.t, duration, name in self.rules.set_play_from_playing)
        )

    def _on_set_play_end(self, event, _) -> None:
        self._end_set_play(event.t)

    def _end_set_play(self, t: float) -> None:
        play = self.set_plays.at(t)
        if self.rules.set_play_end is not None and play is not None and not play.ended:
            self.set_plays.add(t, SetPlayRecord(self.rules.set_play_end, None, t, 0.0, False, True))

    def _stop_penalty_clocks(self, t: float) -> None:
        """timeout.rs, goal.rs (mercy rule): every penalty's timer is cancelled; the robots stay penalized."""
        for robot in self.robots:
            rec = self._active(robot, t)
            if rec is not None and rec.stopped_at is None:
                rec.stopped_at = t

    def _lift_penalties(self, t: float) -> None:
        """switch_half.rs: the switch of halves unpenalizes every robot."""
        for robot in self.robots:
            rec = self._active(robot, t)
            if rec is not None:
                rec.ended_at = t

    def _on_half(self, event, _) -> None:
        self._half(event.t)

    def _on_decision(self, event, _) -> None:
        args = event.args
        self.decisions.add(
            event.t,
            out.Decision(
                seq=event.seq,
                t=event.t,
                robot=args.get("robot"),
                violation=args.get("violation"),
                penalty=args.get("penalty"),
                by=event.actor,
            ),
        )

    def _state(self, t: float, phase: str) -> None:
        rules = self.rules
        now = self.clock.values[-1]
        played = self._played(now, t)
        if rules.next_half_to == phase and now.phase == rules.next_half_from:
            self.clock.add(t, ClockEntry(t, now.half + 1, phase, 0.0, self._long, now.stopped))
            if rules.half_lifts_penalties:
                self._lift_penalties(t)
        else:
            self.clock.add(t, ClockEntry(t, now.half, phase, played, self._long, now.stopped))
        self.phases.add(t, phase)
        self.run_phases.add(t, STOPPED if now.stopped else phase)
        if (
            phase in rules.running
            and rules.shootout_phase is not None
            and self.game_phases.at(t) == rules.shootout_phase
        ):
            team = self.kick_offs.at(t)
            if team is not None:  # a shot begins: the shooting team is the kicking team
                self.shots.setdefault(team, Log()).add(t, t)

    def _half(self, t: float) -> None:
        now = self.clock.values[-1]
        self.clock.add(t, ClockEntry(t, now.half + 1, now.phase, 0.0, self._long, now.stopped))
        if self.rules.half_lifts_penalties:
            self._lift_penalties(t)

    def _played(self, entry: ClockEntry, t: float) -> float:
        runs = self.rules.clock_runs(entry.phase, entry.played, entry.long, entry.stopped)
        return entry.played + (max(0.0, t - entry.t) if runs else 0.0)

    def _penalty_start(self, event, _) -> None:
        rules, act, args = self.rules, event.act, event.args
        robot = args["robot"]
        current = self._active(robot, event.t)
        name = args.get("penalty")
        if current is not None and act != current.started_by:
            if isinstance(name, str) and name != current.names.values[-1]:
                current.names.add(event.t, name)  # the other half of one penalty: it names what the clock started
            return
        timed = rules.timed_penalty(name) if name else (rules.timed[0][1] if rules.timed else None)
        remaining = args.get("remaining")
        count: float | None
        if isinstance(remaining, (int, float)) and (remaining > 0 or rules.penalty_runs is not None):
            count = float(remaining)  # the GameController's own count
        elif isinstance(remaining, (int, float)):
            # A penalty the GameController gives no time (the 2015 one's motion in set, 0 s): it lasts until the
            # GameController lifts it (at playing), not a moment.
            count = None
        elif timed is not None and current is not None and name in rules.keeps_timer:
            # penalize.rs: a pick-up of a robot already penalized keeps its timer, at least the pick-up's time in all
            prior = rules.timed_penalty(current.names.at(event.t))
            left = current.remaining_at(event.t) or 0.0
            count = left + max(0.0, timed.duration - (prior.duration if prior is not None else 0.0))
        elif timed is not None:
            # incremental penalties grow by the increment for each earlier one of the robot's team (GC 3)
            team = self.teams.get(robot, robot)
            count = timed.duration + timed.increment * self._incremental[team]
            if timed.increment:
                self._incremental[team] += 1
        else:
            count = None
        if current is not None:
            current.ended_at = event.t  # a new penalty of the robot takes the place of the one in force
        label = str(name or (rules.timed[0][0] if rules.timed and timed else ""))
        self._add_penalty(robot, event.t, label, count, timed.warning if timed else None, act)

    def _add_penalty(
        self, robot: str, t: float, name: str, count: float | None, warning: float | None, act: str
    ) -> None:
        """A penalty of the robot from t: `count` seconds (None: until it is ended), its warning that far in."""
        rules = self.rules
        names: Log[str] = Log()
        names.add(t, name)
        if rules.penalty_runs is None:
            rec = PenaltyRecord(
                robot,
                names,
                t,
                None if count is None else t + count,
                None if warning is None else t + warning,
                act,
            )
        else:  # its clock runs in some states only: timer.rs of GameController 3, RunCondition::ReadyOrPlaying
            rec = PenaltyRecord(
                robot,
                names,
                t,
                None,
                None,
                act,
                phases=self.run_phases,
                runs=rules.penalty_runs,
                count=count,
                holds=rules.penalty_holds,
                warn_after=warning,
            )
        self.penalties.add(t, rec)
        self._by_robot[robot].add(t, rec)

    def _penalty_warn(self, event, _) -> None:
        current = self._active(event.args["robot"], event.t)
        if current is not None and current.warned_at is None:
            current.warned_at = event.t

    def _penalty_end(self, event, _) -> None:
        current = self._active(event.args["robot"], event.t)
        if current is not None:
            current.ended_at = event.t

    def _active(self, robot: str, t: float) -> PenaltyRecord | None:
        """The robot's penalty in force at t: the newest one applied by t that has not ended."""
        log = self._by_robot.get(robot)
        if log is None:
            return None
        for rec in reversed(log.last(t, 3)):
            if rec.active(t):
                return rec
        return None

    def _ask(self, event, _) -> None:
        rec = RequestRecord(event.seq, event.t, event.actor, _text(event.args["content"]))
        self.requests.add(event.t, rec)
        self._open_requests[rec.by, rec.text].append(rec)

    def _answer(self, event, _) -> None:
        """A decision on a request, or the request carried out: the newest open one of the applicant it names."""
        rules, act, args = self.rules, event.act, event.args
        records = self._open_requests.get((str(args.get("applicant")), _text(args["request"])), [])
        for rec in reversed(records):
            if act == rules.request_decide and rec.decision is None:
                rec.decision, rec.decided_at = args.get("decision"), event.t
                break
            if act == rules.request_apply and rec.applied_at is None:
                rec.applied_at = event.t
                records.remove(rec)  # applied: nothing more happens to it
                break

    def _timer_events(self, event, _) -> None:
        for timer in self._stops.get(event.act, ()):
            rec = self._running.pop((timer.id, event.actor), None)
            if rec is not None:
                rec.stopped_at = event.t
                self._timers.close(id(rec), event.t)
        for timer in self._starts.get(event.act, ()):
            if (timer.id, event.actor) in self._running:
                continue  # still down from before: the first start counts
            rec = TimerRecord(timer, event.actor, event.t, event.seq)
            self._running[timer.id, event.actor] = rec
            self._timer_count += 1
            heapq.heappush(self._due, (rec.fire_at, self._timer_count, rec))
            self.next_due = self._due[0][0]
            self._timers.open(id(rec), event.t, rec)

    # ------------------------------------------------------------------------------------------ questions

    def clock_at(self, t: float) -> out.Clock:
        rules = self.rules
        entry = self.clock.holding(t)
        played = self._played(entry, t)
        clock = out.Clock(
            half=entry.half,
            phase=entry.phase,
            running=rules.clock_runs(entry.phase, entry.played, entry.long, entry.stopped),
            stopped=entry.stopped,
            played=round(played, 3),
            remaining=round(max(0.0, rules.half_duration - played), 3),
            game_phase=self.game_phases.at(t),
            kick_off=self.kick_offs.at(t),
            long=entry.long,
            illegal_communication=sorted(team for team, since in self.illegal.items() if since <= t),
        )
        play = self.set_plays.at(t)
        if play is not None and not play.ended:
            left = self._set_play_left(play, t)
            if left > 0:
                clock.set_play, clock.set_play_team, clock.set_play_remaining = play.name, play.team, round(left, 3)
        if rules.shootout_phase is not None and clock.game_phase == rules.shootout_phase:
            clock.shootout = self._shootout_at(t)
        return clock

    def _set_play_left(self, play: SetPlayRecord, t: float) -> float:
        """A set play's time runs while play is not stopped (start_set_play.rs: RunCondition::Always, which stands
        while the HSL's play is stopped), from its start or, for one with a ready and a set state first, from the
        next playing (free_set_play.rs)."""
        phases, states = self.run_phases, self._states
        if not play.from_playing:
            return play.duration - run_time(phases, states, play.t, t)
        i = max(phases.index_at(play.t), 0)
        for j in range(i, len(phases.times)):
            if phases.times[j] > t:
                break
            if phases.values[j] in self.rules.running and phases.times[j] >= play.t:
                return play.duration - run_time(phases, states, phases.times[j], t)
        return play.duration

    def _shootout_at(self, t: float) -> out.Shootout:
        rules = self.rules
        shots = {team: n for team, log in self.shots.items() if (n := log.count(t))}
        answer = out.Shootout(
            goals={team: n for team, log in self.shootout_goals.items() if (n := log.count(t))},
            shots=shots,
            sudden_death=any(n > rules.shots for n in shots.values()),
        )
        starts = [(start, team) for team, log in self.shots.items() if (start := log.at(t)) is not None]
        if starts:
            start, team = max(starts)  # the shot under way: the latest begun
            answer.shot_team = team
            if rules.shot_duration is not None:
                ran = run_time(self.run_phases, rules.running, start, t)
                answer.shot_remaining = round(max(0.0, rules.shot_duration - ran), 3)
        return answer

    def score_at(self, t: float) -> dict[str, int]:
        # team_message.rs: a team's illegal communication sets its score to 0 for the rest of the game
        return {
            team: n
            for team, log in self.goals.items()
            if (n := log.count(t)) and not (team in self.illegal and self.illegal[team] <= t)
        }

    def robots_at(self, t: float, roles: Mapping[str, str]) -> dict[str, out.RobotState]:
        phase = self.phases.at(t) or self.rules.initial
        conditions: dict[str, dict[str, float]] = defaultdict(dict)
        for rec in self._timers.at(t):
            if rec.running(t):
                conditions[rec.robot][rec.timer.start] = round(t - rec.started_at, 3)
        answer = {}
        for key in self.robots:
            penalty = self._active(key, t)
            entry = out.RobotState(
                role=roles.get(key),
                state="penalized" if penalty else (phase if phase in self.rules.states else self.rules.initial),
            )
            if penalty is not None:
                entry.penalty = penalty.names.at(t)
                left = penalty.remaining_at(t)
                if left is not None:
                    entry.remaining = round(left, 3)
            cautions, warnings = self.cautions.get(key), self.warnings.get(key)
            entry.cautions = (cautions.at(t) or 0) if cautions is not None else 0
            entry.warnings = (warnings.at(t) or 0) if warnings is not None else 0
            entry.conditions = conditions.get(key, {})
            answer[key] = entry
        return answer

    def alerts_at(self, t: float) -> list[out.Alert]:
        alerts = []
        for rec in sorted(self._timers.at(t), key=lambda r: (r.started_at, r.start_seq)):
            if rec.running(t) and t >= rec.fire_at:
                tm = rec.timer
                alerts.append(
                    out.Alert(
                        kind=tm.id,
                        robot=rec.robot,
                        since=rec.started_at,
                        message=f"{rec.robot}: {tm.start} for {t - rec.started_at:.1f} s (> {tm.after:g} s): "
                        f"{tm.violation}, {tm.penalty} ({tm.source})",
                    )
                )
        for key in self.robots:
            p = self._active(key, t)
            if p is not None and p.warned_due(t) and (p.warned_at is None or p.warned_at > t):
                timed = self.rules.timed_penalty(p.names.at(t))
                alerts.append(
                    out.Alert(
                        kind="penalty-warning",
                        robot=key,
                        since=p.applied_at,
                        message=f"{key}: {p.remaining_at(t) or 0:.0f} s left of {p.names.at(t)}; the GC-op announces it"
                        f" ({timed.source if timed else ''})",
                    )
                )
        entry = self.clock.holding(t)
        last_act = self.player_acts.at(t)
        # A record that carries no robot's act yet (the GameController's and the status messages' carry none)
        # cannot tell a stuck game from robots that act unrecorded: the rule judges from the first robot act on.
        if entry.phase in self.rules.running and self.rules.stuck_after is not None and last_act is not None:
            i = self.phases.index_at(t)
            since = max(self.phases.times[i], last_act)
            if t - since > self.rules.stuck_after:
                alerts.append(
                    out.Alert(
                        kind="game-stuck",
                        since=since,
                        message=f"no player has acted for {t - since:.1f} s (> {self.rules.stuck_after:g} s): "
                        "the h-ref decides a penalty or a stoppage (Appendix D, GameStuck)",
                    )
                )
        return alerts


@lru_cache(maxsize=4096)
def _text(value: str) -> str:
    """A formula written as the monitor writes it, whatever its spacing."""
    return lang.semiformal(parsed(value))


def _content(args: Mapping):
    value = args.get("content")
    return parsed(value) if isinstance(value, str) else None
