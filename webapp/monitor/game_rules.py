"""The game's rules of a rule set, read from its spec (`game:`): which acts change the robots' states, the
half, the score and the penalties' timers, and how long each timed penalty lasts.

Nothing of it is written in code: a rule set of another year changes them by writing its own section.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from webapp.society.spec import Society, SpecError


@dataclass(frozen=True)
class ActSelector:
    """An act with argument values the event must carry: adjust-clock with state = half-game."""

    act: str
    args: tuple[tuple[str, object], ...] = ()

    def matches(self, act: str, args: Mapping) -> bool:
        return act == self.act and all(args.get(k) == v for k, v in self.args)


@dataclass(frozen=True)
class TimedPenalty:
    duration: float
    warning: float | None  # when the 10-s-left signal is due, from the start
    increment: float  # added for each earlier penalty of the same kind of the robot's team in the half
    source: str


@dataclass(frozen=True)
class GameRules:
    state_act: str
    state_receivers: frozenset[str]
    states: tuple[str, ...]
    initial: str
    running: frozenset[str]
    next_half_from: str | None
    next_half_to: str | None
    half_next: tuple[ActSelector, ...]
    half_duration: float
    goal_act: str | None
    goal_situation: str
    decision_act: str | None
    penalty_start: tuple[ActSelector, ...]
    penalty_warn: ActSelector | None
    penalty_end: ActSelector | None
    timed: tuple[tuple[str, TimedPenalty], ...]
    request_ask: str | None
    request_decide: str | None
    request_apply: str | None
    stuck_after: float | None
    stuck_by: str
    set_play_act: str | None = None
    set_play_predicate: str = "setPlay"
    set_plays: tuple[tuple[str, float], ...] = ()  # name -> how long it lasts

    def set_play_duration(self, name: str) -> float | None:
        return next((d for n, d in self.set_plays if n == name), None)

    def timed_penalty(self, penalty: str | None) -> TimedPenalty | None:
        return next((p for name, p in self.timed if name == penalty), None)


def compile_game(society: Society) -> GameRules:
    """The `game:` section as rules; every unknown act, argument or parameter is named."""
    raw = society.game
    problems: list[str] = []

    def seconds(value, where: str, required: bool = True) -> float | None:
        if value is None and not required:
            return None
        if isinstance(value, (int, float)):
            return float(value)
        name = str(value).lstrip("$")
        if name not in society.parameters:
            problems.append(f"game.{where}: unknown parameter {value!r}")
            return None
        return society.parameters[name].seconds

    def act(name, where: str) -> str | None:
        if name is None:
            return None
        if str(name) not in society.acts:
            problems.append(f"game.{where}: '{name}' is not an act of the vocabulary")
            return None
        return str(name)

    def selector(entry, where: str) -> ActSelector | None:
        if not entry:
            return None
        name = act(entry.get("act"), f"{where}.act")
        if name is None:
            return None
        args = entry.get("args", {}) or {}
        known = {a.name for a in society.acts[name].args}
        for k in args:
            if k not in known:
                problems.append(f"game.{where}.args: '{k}' is not an argument of {name}")
        return ActSelector(name, tuple(sorted(args.items())))

    states = raw.states
    values = tuple(map(str, states.get("values", []) or []))
    initial = str(states.get("initial", values[0] if values else "initial"))
    running = frozenset(map(str, states.get("running", []) or []))
    for name in running | {initial}:
        if values and name not in values:
            problems.append(f"game.states: '{name}' is not one of the states {list(values)}")
    next_half = states.get("next_half") or {}
    half, goal, penalties = raw.half, raw.goal, raw.penalties
    timed = []
    for name, entry in (penalties.get("timed", {}) or {}).items():
        if str(name) not in society.penalties:
            problems.append(
                f"game.penalties.timed: '{name}' is not a penalty of the rule set ({', '.join(society.penalties)})"
            )
        duration = seconds(entry.get("duration"), f"penalties.timed.{name}.duration")
        timed.append(
            (
                str(name),
                TimedPenalty(
                    duration or 0.0,
                    seconds(entry.get("warning"), f"penalties.timed.{name}.warning", False),
                    seconds(entry.get("increment", 0), f"penalties.timed.{name}.increment") or 0.0,
                    str(entry.get("source", "")),
                ),
            )
        )
    requests, stuck, plays = raw.requests, raw.stuck, raw.set_plays
    set_plays = tuple(
        (str(n), d)
        for n, v in (plays.get("durations", {}) or {}).items()
        if (d := seconds(v, f"set_plays.durations.{n}")) is not None
    )
    rules = GameRules(
        state_act=act(states.get("act", "inform"), "states.act") or "inform",
        state_receivers=frozenset(map(str, states.get("receivers", []) or [])),
        states=values,
        initial=initial,
        running=running,
        next_half_from=str(next_half["from"]) if next_half.get("from") else None,
        next_half_to=str(next_half["to"]) if next_half.get("to") else None,
        half_next=tuple(
            s
            for i, e in enumerate(
                [half.get("next")] if isinstance(half.get("next"), dict) else half.get("next", []) or []
            )
            if (s := selector(e, f"half.next[{i}]")) is not None
        ),
        half_duration=seconds(half.get("duration", "$halfDuration"), "half.duration") or 0.0,
        goal_act=act(goal.get("act"), "goal.act"),
        goal_situation=str(goal.get("situation", "GoalScored")),
        decision_act=act(raw.decisions.get("act"), "decisions.act"),
        penalty_start=tuple(
            s
            for i, e in enumerate(penalties.get("start", []) or [])
            if (s := selector(e, f"penalties.start[{i}]")) is not None
        ),
        penalty_warn=selector(penalties.get("warn"), "penalties.warn"),
        penalty_end=selector(penalties.get("end"), "penalties.end"),
        timed=tuple(timed),
        request_ask=act(requests.get("ask"), "requests.ask"),
        request_decide=act(requests.get("decide"), "requests.decide"),
        request_apply=act(requests.get("apply"), "requests.apply"),
        stuck_after=seconds(stuck.get("after"), "stuck.after", False),
        stuck_by=str(stuck.get("by", "robot")),
        set_play_act=act(plays.get("act"), "set_plays.act") if plays else None,
        set_play_predicate=str(plays.get("predicate", "setPlay")),
        set_plays=set_plays,
    )
    if problems:
        raise SpecError(problems)
    return rules
