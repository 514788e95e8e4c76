"""The monitor: a pure fold of (spec, contracts, events) into the state of a match at any time t.

No I/O and no clock reads: time advances only with the events' `t` and with the time a question names, so a
match replays exactly. Three parts keep one concern each, fed every event in match-time order:
- `norms.NormBook`: norms and their instances (obligations, prohibitions, violations);
- `scenes.SceneBook`: scenes and the landmarks they reach;
- `game.GameBook`: the clock, the robots' states, penalties and their timers, requests and decisions.
Each part keeps its records with their times, so the state at a past t is read off them, never replayed, and
depends on the events up to t only. The answer is a typed `state.MatchState`.
"""

from __future__ import annotations

import gc
from collections.abc import Iterable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass

from pydantic import TypeAdapter

from webapp.contracts.timeline import SWITCH_ACTS, RoleTimeline
from webapp.monitor import state as out
from webapp.monitor.game import GameBook
from webapp.monitor.game_rules import game_words
from webapp.monitor.matching import EventPlan, Matcher
from webapp.monitor.norms import NormBook
from webapp.monitor.rules import MonitorRules, compile_society, compiled_for
from webapp.monitor.scenes import SceneBook
from webapp.monitor.timeline import Log
from webapp.society.spec import Society, load_society


@dataclass(slots=True)
class EventView:
    """What the monitor reads of an event."""

    seq: int
    t: float
    actor: str
    act: str
    args: dict
    corrects_seq: int | None = None


class Monitor:
    """Feed events with `apply`, in match-time order; ask `state(t)`."""

    def __init__(
        self,
        society: Society,
        contracts: Mapping[str, str],
        agents: Mapping[str, str],
        rules: MonitorRules | None = None,
        teams: Mapping[str, str] | None = None,
    ):
        self.society = society
        self.rules = rules or _rules(society)
        self.matcher = Matcher(society)
        self.matcher.learn(
            [p for r in self.rules.rules for p in (r.trigger, r.deadline_event, *r.aims) if p is not None]
            + [p for s in self.rules.scenes for lm in s.landmarks for p in lm.patterns],
            agents,
            game_words(self.rules.game),
        )
        self.agents = dict(agents)
        self.timeline = RoleTimeline(contracts)
        self.roles = self.timeline.newest
        self.seq_log = Log[int](0)  # the newest seq among the events up to each time
        self.now = 0.0
        self.out_of_order_input = False
        self.norms = NormBook(self.rules, self.matcher)
        self.scenes = SceneBook(self.rules, self.matcher, self.agents)
        self.game = GameBook(society, self.rules.game, self.agents)
        self.teams = dict(teams or {})  # robot -> home or away; robots of no team count as the home team's
        self.game.teams = self.teams
        # The state at a time, for the events applied so far, is one answer: kept until the next event (callers
        # read it and never change it), so many viewers of one match cost one computation.
        self._answers: dict[tuple[float, int], out.MatchState] = {}
        self.version = 0  # events applied so far: an answer computed across an `apply` is not kept

    def apply(self, event: EventView) -> None:
        self.version += 1
        if self._answers:
            self._answers.clear()
        t = event.t
        if t < self.now:
            self.out_of_order_input = True  # the records stay valid in arrival order; a replay sorts by time
        else:
            self.now = t
        norms, game = self.norms, self.game
        if norms.next_deadline < t:
            norms.advance(t)
        if game.next_due <= t:
            for rec in game.due(t):
                norms.fire_timer(rec.timer, rec.robot, rec.started_at, rec.start_seq, self.roles)
        if event.act in SWITCH_ACTS:
            self.roles = self.timeline.add(event)
        roles = self.roles
        plan = self.matcher.plan(event, roles, self._plan)
        norms.apply(event, roles, plan)
        if event.act in norms.counted_acts:
            robot = str(event.args.get("robot", ""))
            entry = game.clock.values[-1]
            norms.count(event, self.teams.get(robot, "home"), entry.half, entry.phase)
        self.scenes.apply(event, roles, plan)
        game.apply(event, plan.game)
        seq_log = self.seq_log
        if event.seq > seq_log.values[-1]:
            seq_log.add(t, event.seq)

    def _plan(self, event: EventView, roles: Mapping[str, str]) -> EventPlan:
        return EventPlan(
            self.game.plan(event),
            self.norms.fits(event, roles),
            self.norms.triggers(event, roles),
            self.scenes.candidates(event, roles),
            self.scenes.about(event),
        )

    # ------------------------------------------------------------------------------------------ questions

    def clock_runs(self, t: float) -> bool:
        """Whether the half's clock runs at t (the state the GC-op announced last is one that runs it)."""
        return self.game.clock_at(t).running

    def clock_at(self, t: float) -> out.Clock:
        """The half, the game's state and its clock at t (the scoreboard's part of `state`, without the rest)."""
        return self.game.clock_at(t)

    def roles_at(self, t: float) -> dict[str, str]:
        return dict(self.timeline.at(t))

    def state(self, t: float | None = None, limit: int = 200) -> out.MatchState:
        """The state at match time t (default: the newest event's). The work grows with what is live around t
        and with `limit`, not with the length of the match; `limit` bounds each list after the choice by t (the
        active obligations are all listed)."""
        t = self.now if t is None else t
        answer = self._answers.get((t, limit))
        if answer is None:
            version = self.version
            answer = self._state(t, limit)
            if self.version == version:  # no event arrived meanwhile: the answer holds until the next one
                if len(self._answers) >= 64:
                    self._answers.clear()
                self._answers[t, limit] = answer
        return answer

    def _state(self, t: float, limit: int) -> out.MatchState:
        roles = self.roles_at(t)
        due = [
            self.norms.timer_instance(r.timer, r.robot, r.started_at, r.start_seq, self.roles, order=-1)
            for r in self.game.pending(t)
        ]
        board, violations, ob_counts = self.norms.at(t, limit, due)
        scenes, scene_counts = self.scenes.at(t, limit)
        game = self.game
        return out.MatchState(
            t=t,
            last_seq=self.seq_log.at(t) or 0,
            clock=game.clock_at(t),
            score=game.score_at(t),
            robots=game.robots_at(t, roles),
            contracts=roles,
            penalties=PENALTIES.validate_python([p.fields(t) for p in game.penalties.last(t, limit)]),
            decisions=game.decisions.last(t, limit),
            requests=REQUESTS.validate_python([r.fields(t) for r in game.requests.last(t, limit)]),
            scenes=scenes,
            counts=out.Counts(**ob_counts, **scene_counts),
            obligations=board,
            violations=violations,
            alerts=game.alerts_at(t),
        )

    def owed_by(self, agent: str, t: float | None = None) -> list[out.Obligation]:
        return self.state(t).owed_by(agent)


PENALTIES = TypeAdapter(list[out.Penalty])
REQUESTS = TypeAdapter(list[out.Request])


def _rules(society: Society) -> MonitorRules:
    try:
        if load_society(society.rule_set) is society:
            return compiled_for(society.rule_set)
    except KeyError:
        pass
    return compile_society(society)


def replay_order(events: Iterable[EventView]) -> list[EventView]:
    """The events as the monitor folds them: by match time, then seq; an event a later one corrects is left out."""
    events = list(events)
    corrected = {e.corrects_seq for e in events if e.corrects_seq is not None}
    return [e for e in sorted(events, key=lambda e: (e.t, e.seq)) if e.seq not in corrected]


@contextmanager
def collector_paused() -> Iterator[None]:
    """The cyclic collector paused while a burst of small objects is built that hold no reference cycles (a
    replay's records, a question's answer): its passes could free none of them, and are only overhead. Whoever
    found it running starts it again, so overlapping pauses in two threads leave it running."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


@contextmanager
def long_lived() -> Iterator[None]:
    """For offline folds only (a command, a benchmark; never a request: the collector is the process's).

    A replay builds hundreds of thousands of records that live as long as the match: the cyclic collector
    would scan them again and again (its passes grow with the heap, so late events would cost more than early
    ones). It pauses during the replay, and what the replay built is moved out of its sight afterwards; the
    records hold no reference cycles, so they are freed by reference counting when the monitor goes."""
    with collector_paused():
        try:
            yield
        finally:
            gc.freeze()


def fold(
    society: Society,
    contracts: Mapping[str, str],
    agents: Mapping[str, str],
    events: Iterable[EventView],
    teams: Mapping[str, str] | None = None,
) -> Monitor:
    """The monitor after all events, replayed in match-time order; corrected events are replaced."""
    monitor = Monitor(society, contracts, agents, teams=teams)
    with long_lived():
        for e in replay_order(events):
            monitor.apply(e)
    return monitor
