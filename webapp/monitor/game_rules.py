"""The game's rules of a rule set, read from its spec (`game:`): which acts change the robots' states, the
half, the score and the penalties' timers, and how long each timed penalty lasts.

Nothing of it is written in code: a rule set of another year changes them by writing its own section.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from webapp.society import sections as sec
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
    running_once_played: frozenset[str]  # they run the clock once the half has been played (after a goal)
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
    penalty_runs: frozenset[str] | None = None  # the states a penalty's clock runs in (None: it always runs)
    penalty_holds: bool = False  # at 0 the robot stays penalized until the penalty is ended
    mercy_difference: float | None = None  # a goal that makes the score differ by this much ends the game
    mercy_state: str = "finished"
    mercy_stops_penalties: bool = False
    half_lifts_penalties: bool = False  # a new half unpenalizes every robot
    set_play_from_playing: frozenset[str] = frozenset()  # set plays whose time runs from the next playing
    set_play_end: str | None = None  # the set play's name that ends the one under way
    competition_predicate: str | None = None  # competitionPhase(...): a long game stops the clock in ready, set
    competition_long: str = "playOff"
    phase_act: str | None = None
    phase_predicate: str = "gamePhase"
    timeout_phase: str | None = None
    timeout_stops_penalties: bool = False
    shootout_phase: str | None = None
    shots: int = 0  # a team's shots before sudden death
    sudden_death: int = 0  # a team's shots of sudden death
    shot_duration: float | None = None  # each shot's time, from playing
    shootout_goals_apart: bool = False
    illegal_situation: str | None = None  # gameSituation(IllegalCommunication, team)
    keeps_timer: frozenset[str] = frozenset()  # a pick-up of a penalized robot keeps its timer (penalize.rs)
    stop_act: str | None = None  # play(stopped), play(resumed): every clock stands while play is stopped
    stop_predicate: str = "play"
    stop_value: str = "stopped"
    resume_value: str = "resumed"
    caution_act: str | None = None  # inform(GC-op, robot, 'caution')
    caution_content: str = "caution"
    warning_content: str | None = None
    sending_off_after: int = 2  # cautions that make a sending-off
    sending_off_penalty: str = "sentOff"

    def clock_runs(self, phase: str, played: float, long: bool = False, stopped: bool = False) -> bool:
        """Whether the half's clock runs in a state entered with `played` seconds of the half behind it (in a long
        game, a play-off, only the states that always run it do; while play is stopped, none does)."""
        if stopped:
            return False
        return phase in self.running or (played > 0 and not long and phase in self.running_once_played)

    def set_play_duration(self, name: str) -> float | None:
        return next((d for n, d in self.set_plays if n == name), None)

    def timed_penalty(self, penalty: str | None) -> TimedPenalty | None:
        return next((p for name, p in self.timed if name == penalty), None)


def game_words(rules: GameRules) -> set[str]:
    """The argument values the game's rules read (states, receivers, selectors' values, penalties, set plays):
    matching must never take them for opaque, since the game's part of an event's plan depends on them."""
    found = set(rules.states) | set(rules.state_receivers) | {rules.initial, rules.goal_situation}
    found |= {rules.set_play_predicate, "gameSituation"} | {n for n, _ in rules.set_plays} | {n for n, _ in rules.timed}
    found |= {rules.phase_predicate, rules.competition_long, "KickOff"}  # the kick-off's team (game.py)
    found |= {
        w
        for w in (
            rules.set_play_end,
            rules.competition_predicate,
            rules.timeout_phase,
            rules.shootout_phase,
            rules.illegal_situation,
            rules.warning_content,
        )
        if w
    }
    if rules.stop_act is not None:
        found |= {rules.stop_predicate, rules.stop_value, rules.resume_value}
    if rules.caution_act is not None:
        found |= {rules.caution_content, rules.sending_off_penalty}
    for s in (*rules.half_next, *rules.penalty_start, rules.penalty_warn, rules.penalty_end):
        if s is not None:
            found |= {v for _, v in s.args if isinstance(v, str)}
    return found


def compile_game(society: Society) -> GameRules:
    """The `game:` section (typed in webapp.society.sections) as rules; every unknown act, argument or parameter
    is named."""
    raw = society.game
    problems: list[str] = []

    def seconds(value: str | float | None, where: str) -> float | None:
        if value is None or isinstance(value, (int, float)):
            return None if value is None else float(value)
        name = value.lstrip("$")
        if name not in society.parameters:
            problems.append(f"game.{where}: unknown parameter {value!r}")
            return None
        return society.parameters[name].seconds

    def act(name: str | None, where: str) -> str | None:
        if name is None:
            return None
        if name not in society.acts:
            problems.append(f"game.{where}: '{name}' is not an act of the vocabulary")
            return None
        return name

    def selector(entry: sec.ActWithArgs | None, where: str) -> ActSelector | None:
        if entry is None:
            return None
        name = act(entry.act, f"{where}.act")
        if name is None:
            return None
        known = {a.name for a in society.acts[name].args}
        for k in entry.args:
            if k not in known:
                problems.append(f"game.{where}.args: '{k}' is not an argument of {name}")
        return ActSelector(name, tuple(sorted(entry.args.items())))

    def selectors(entries: tuple[sec.ActWithArgs, ...], where: str) -> tuple[ActSelector, ...]:
        return tuple(s for i, e in enumerate(entries) if (s := selector(e, f"{where}[{i}]")) is not None)

    states = raw.states
    values = states.values
    initial = states.initial or (values[0] if values else "initial")
    running = frozenset(states.running)
    running_once_played = frozenset(states.running_once_played)
    for name in running | running_once_played | {initial}:
        if values and name not in values:
            problems.append(f"game.states: '{name}' is not one of the states {list(values)}")
    timed = []
    for name, entry in raw.penalties.timed.items():
        if name not in society.penalties:
            problems.append(
                f"game.penalties.timed: '{name}' is not a penalty of the rule set ({', '.join(society.penalties)})"
            )
        timed.append(
            (
                name,
                TimedPenalty(
                    seconds(entry.duration, f"penalties.timed.{name}.duration") or 0.0,
                    seconds(entry.warning, f"penalties.timed.{name}.warning"),
                    seconds(entry.increment, f"penalties.timed.{name}.increment") or 0.0,
                    entry.source,
                ),
            )
        )
    for name in raw.penalties.keeps_timer:
        if name not in raw.penalties.timed:
            problems.append(f"game.penalties.keeps_timer: '{name}' is not a timed penalty")
    mercy = raw.goal.mercy
    if mercy is not None and values and mercy.state not in values:
        problems.append(f"game.goal.mercy.state: '{mercy.state}' is not one of the states {list(values)}")
    clock = raw.penalties.clock
    if clock is not None:
        for name in clock.runs:
            if values and name not in values:
                problems.append(f"game.penalties.clock.runs: '{name}' is not one of the states {list(values)}")
    phases, shootout = raw.phases, raw.shootout
    if phases is not None and phases.act:
        act(phases.act, "phases.act")
    long = states.competition_phase

    def count(value: str | float | None, where: str) -> int:
        if value is None or isinstance(value, (int, float)):
            return int(value or 0)
        name = value.lstrip("$")
        if name not in society.parameters:
            problems.append(f"game.{where}: unknown parameter {value!r}")
            return 0
        return int(society.parameters[name].value)

    if shootout is not None and (phases is None or not phases.act):
        problems.append("game.shootout: its phase is announced as a game phase; the rule set has no game.phases")
    illegal = raw.goal.illegal_communication
    plays = raw.set_plays
    if plays is not None:
        for name in plays.from_playing:
            if name not in plays.durations:
                problems.append(f"game.set_plays.from_playing: '{name}' is not a set play of durations")
    set_plays = tuple(
        (n, d)
        for n, v in (plays.durations.items() if plays else ())
        if (d := seconds(v, f"set_plays.durations.{n}")) is not None
    )
    stopped, cautions = raw.stopped, raw.cautions
    if cautions is not None and cautions.penalty not in society.penalties:
        problems.append(f"game.cautions.penalty: '{cautions.penalty}' is not a penalty of the rule set")
    rules = GameRules(
        state_act=act(states.act, "states.act") or "inform",
        state_receivers=frozenset(states.receivers),
        states=values,
        initial=initial,
        running=running,
        running_once_played=running_once_played,
        next_half_from=states.next_half.from_ if states.next_half else None,
        next_half_to=states.next_half.to if states.next_half else None,
        half_next=selectors(raw.half.next, "half.next"),
        half_duration=seconds(raw.half.duration, "half.duration") or 0.0,
        goal_act=act(raw.goal.act, "goal.act"),
        goal_situation=raw.goal.situation,
        decision_act=act(raw.decisions.act, "decisions.act"),
        penalty_start=selectors(raw.penalties.start, "penalties.start"),
        penalty_warn=selector(raw.penalties.warn, "penalties.warn"),
        penalty_end=selector(raw.penalties.end, "penalties.end"),
        timed=tuple(timed),
        request_ask=act(raw.requests.ask, "requests.ask"),
        request_decide=act(raw.requests.decide, "requests.decide"),
        request_apply=act(raw.requests.apply, "requests.apply"),
        stuck_after=seconds(raw.stuck.after, "stuck.after"),
        stuck_by=raw.stuck.by,
        set_play_act=act(plays.act, "set_plays.act") if plays else None,
        set_play_predicate=plays.predicate if plays else "setPlay",
        set_plays=set_plays,
        penalty_runs=frozenset(clock.runs) if clock is not None else None,
        penalty_holds=clock is not None and clock.at_zero == "holds",
        mercy_difference=seconds(mercy.difference, "goal.mercy.difference") if mercy is not None else None,
        mercy_state=mercy.state if mercy is not None else "finished",
        mercy_stops_penalties=mercy is not None and mercy.stops_penalties,
        half_lifts_penalties=raw.half.lifts_penalties,
        set_play_from_playing=frozenset(plays.from_playing) if plays else frozenset(),
        set_play_end=plays.end if plays else None,
        competition_predicate=long.predicate if long is not None else None,
        competition_long=long.long if long is not None else "playOff",
        phase_act=phases.act if phases is not None else None,
        phase_predicate=phases.predicate if phases is not None else "gamePhase",
        timeout_phase=phases.timeout if phases is not None else None,
        timeout_stops_penalties=phases is not None and phases.timeout_stops_penalties,
        shootout_phase=shootout.phase if shootout is not None else None,
        shots=count(shootout.shots, "shootout.shots") if shootout is not None else 0,
        sudden_death=count(shootout.sudden_death, "shootout.sudden_death") if shootout is not None else 0,
        shot_duration=seconds(shootout.shot, "shootout.shot") if shootout is not None else None,
        shootout_goals_apart=shootout is not None and shootout.goals_apart,
        illegal_situation=illegal.situation if illegal is not None else None,
        keeps_timer=frozenset(raw.penalties.keeps_timer),
        stop_act=act(stopped.act, "stopped.act") if stopped is not None else None,
        stop_predicate=stopped.predicate if stopped is not None else "play",
        stop_value=stopped.stop if stopped is not None else "stopped",
        resume_value=stopped.resume if stopped is not None else "resumed",
        caution_act=act(cautions.act, "cautions.act") if cautions is not None else None,
        caution_content=cautions.caution if cautions is not None else "caution",
        warning_content=cautions.warning if cautions is not None else None,
        sending_off_after=cautions.sending_off if cautions is not None else 2,
        sending_off_penalty=cautions.penalty if cautions is not None else "sentOff",
    )
    if problems:
        raise SpecError(problems)
    return rules
