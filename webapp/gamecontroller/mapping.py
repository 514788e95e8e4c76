"""Control data into acts: the spec's `gamecontroller` table, and a pure step from (view, packet) to changes.

The GameController repeats its whole state twice a second; what Touchline records is each *change*, once.
`View` is what has been recorded for a match so far (kept in the store beside the events, so a restart of
Touchline resumes where it stopped); `translate` compares a packet with it and answers the changes, as acts
of the spec's vocabulary, and the view after them. Nothing here reads a clock or the network.

Match time (documented in the spec's `match_time`) is the time the GameController's clock has run: a period
starts where the one before it ended (at its nominal start at the earliest), and within it each fall of
secsRemaining adds to the match time. A rise (a timeout's rewind, extra time, a restarted GameController) adds
nothing and freezes nothing: the next fall goes on from there. A clock that overflows below 0 (GameController 3
until the half is finished) goes on past the half's length. It never goes back, so a reordered or restarted
GameController cannot move the match into the past.
"""

from __future__ import annotations

import re
import string
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

from webapp.agents import robot_key
from webapp.coach.store import quotable
from webapp.gamecontroller.packets import ControlData
from webapp.gamecontroller.versions import KICKING_NONE, dialect
from webapp.society.spec import Society, load_society
from webapp.society.vocabulary import check_value

PLACEHOLDERS = {"value", "team", "robot", "violation", "penalty", "remaining", "message"}
_WHOLE = re.compile(r"^\{([a-z]+)\}$")
SHOOTOUT, OVERTIME, TIMEOUT = 1, 2, 3


class MappingError(ValueError):
    def __init__(self, problems: list[str]):
        super().__init__("; ".join(problems))
        self.problems = problems


@dataclass(frozen=True)
class ActTemplate:
    act: str
    args: tuple[tuple[str, str], ...]

    def render(self, values: dict[str, Any]) -> dict | None:
        """The act's arguments with the packet's values, or None when a text needs a value that is unknown."""
        out: dict[str, Any] = {}
        for name, template in self.args:
            whole = _WHOLE.match(template)
            if whole:
                value = values.get(whole.group(1))
                if value is None:
                    continue  # an optional argument the packet cannot fill
                out[name] = value
                continue
            needed = {f for _, f, _, _ in string.Formatter().parse(template) if f}
            if any(values.get(f) is None for f in needed):
                return None
            out[name] = template.format_map(values)
        return out


@dataclass(frozen=True)
class ChangeRule:
    id: str
    packet: str
    source: str
    values: dict[int, str | None]
    acts: tuple[ActTemplate, ...]
    corrects: str | None = None
    below: int | None = None


@dataclass(frozen=True)
class PenaltyCode:
    code: int
    name: str
    violation: str | None
    penalty: str | None
    substitute: bool
    sent_off: bool = False


@dataclass(frozen=True)
class Mapping:
    rule_set: str
    actor: str
    source: str
    match_time: str
    changes: dict[str, ChangeRule]
    penalties: dict[int, dict[int, PenaltyCode]]  # version -> code -> what it is
    half: float
    overtime_half: float

    def penalty(self, version: int, code: int) -> PenaltyCode:
        known = self.penalties.get(version, {}).get(code)
        return known or PenaltyCode(code, f"penalty {code}", None, "HrefDecision", False)

    def acts_of(self, rule_id: str, values: dict[str, Any]) -> tuple[tuple[str, dict], ...]:
        """The acts that record one change of the table's rule, with the change's values filled in."""
        return tuple((a.act, args) for a in self.changes[rule_id].acts if (args := a.render(values)) is not None)

    def rows(self) -> list[dict]:
        """The table as the coverage page shows it."""
        return [
            {
                "id": c.id,
                "packet": c.packet,
                "source": c.source,
                "acts": [f"{a.act}({', '.join(f'{n}: {v}' for n, v in a.args)})" for a in c.acts],
                "values": dict(c.values.items()),
            }
            for c in self.changes.values()
        ]


REQUIRED = (
    "state",
    "half",
    "game_phase",
    "set_play",
    "kick_off",
    "goal",
    "goal_undone",
    "penalty_started",
    "penalty_warning",
    "penalty_ended",
    "coach_message",
)


def compile_mapping(society: Society) -> Mapping:
    """Read and check the spec's table: known acts, known arguments, known placeholders, every change named."""
    raw = society.gamecontroller
    problems: list[str] = []
    if not raw.changes:
        raise MappingError([f"rule set {society.rule_set} has no gamecontroller section"])
    actor = raw.actor
    if actor not in society.roles:
        problems.append(f"gamecontroller.actor '{actor}' is not a role")
    changes: dict[str, ChangeRule] = {}
    for entry in raw.changes:
        cid = entry.id
        acts = []
        for a in entry.acts:
            spec = society.acts.get(a.act)
            if spec is None:
                problems.append(f"gamecontroller.{cid}: unknown act '{a.act}'")
                continue
            args = tuple(a.args.items())
            known = {x.name for x in spec.args}
            for k, v in args:
                if k not in known:
                    problems.append(f"gamecontroller.{cid}: {a.act} takes no argument '{k}'")
                unknown = {f for _, f, _, _ in string.Formatter().parse(v) if f} - PLACEHOLDERS
                if unknown:
                    problems.append(f"gamecontroller.{cid}: unknown placeholder {', '.join(sorted(unknown))}")
            acts.append(ActTemplate(a.act, args))
        changes[cid] = ChangeRule(
            cid, entry.packet, entry.source, dict(entry.values), tuple(acts), entry.corrects, entry.below
        )
    for cid in REQUIRED:
        if cid not in changes:
            problems.append(f"gamecontroller: no change '{cid}'")
    penalties: dict[int, dict[int, PenaltyCode]] = {}
    for version, codes in raw.penalties.items():
        table = penalties.setdefault(version, {})
        for code, what in codes.items():
            if what.violation is not None and check_value(society, "violation", what.violation, {}):
                problems.append(
                    f"gamecontroller.penalties.{version}.{code}: '{what.violation}' is not a violation of the norm "
                    "library"
                )
            if what.penalty is not None and check_value(society, "penalty", what.penalty, {}):
                problems.append(f"gamecontroller.penalties.{version}.{code}: '{what.penalty}' is not a penalty")
            table[code] = PenaltyCode(
                code, what.name or str(code), what.violation, what.penalty, what.substitute, what.sent_off
            )
    if problems:
        raise MappingError(problems)
    params = society.parameters
    return Mapping(
        society.rule_set,
        actor,
        raw.source,
        raw.match_time,
        changes,
        penalties,
        params["halfDuration"].seconds,
        params["overtimeHalfDuration"].seconds,
    )


@lru_cache
def mapping_for(rule_set: str) -> Mapping:
    return compile_mapping(load_society(rule_set))


def coverage_rows(rule_set: str) -> dict:
    """The table as the monitor's coverage shows it: which packet field becomes which acts, or why none can."""
    try:
        mapping = mapping_for(rule_set)
    except MappingError as exc:
        return {"actor": None, "source": "", "match_time": "", "changes": [], "problems": exc.problems}
    return {
        "actor": mapping.actor,
        "source": mapping.source,
        "match_time": mapping.match_time,
        "changes": mapping.rows(),
        "penalties": {
            version: {
                code: {"name": c.name, "violation": c.violation, "penalty": c.penalty, "substitute": c.substitute}
                for code, c in codes.items()
            }
            for version, codes in mapping.penalties.items()
        },
        "problems": [],
    }


# --- the recorded view and the step --------------------------------------------------------------------


@dataclass
class View:
    """What has been recorded of a match's GameController so far (stored as JSON beside the events)."""

    t: float = 0.0
    period: int = 0  # 0, 1 the halves; 2, 3 the halves of overtime; 4 the penalty shoot-out
    state: int | None = None
    game_phase: int | None = None
    competition_phase: int | None = None
    set_play: int | None = None
    kicking: int | None = None
    goals: dict[str, list[int | None]] = field(
        default_factory=lambda: {"home": [], "away": []}
    )  # seqs of uncorrected goals
    score_offset: dict[str, int] = field(default_factory=lambda: {"home": 0, "away": 0})
    scores: dict[str, int] = field(default_factory=dict)  # as the GameController last said
    penalties: dict[str, list] = field(default_factory=dict)  # robot -> [code, secs, warned]
    cards: dict[str, list[int]] = field(default_factory=dict)  # robot -> [cautions, warnings] (the HSL's)
    stopped: bool | None = None  # the HSL's: play stopped, as last recorded
    coach_sequence: dict[str, int] = field(default_factory=dict)
    secs: int | None = None  # the period's secsRemaining in the packet last adopted (None: none seen yet)

    def as_json(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}

    @classmethod
    def from_json(cls, data: dict | None) -> View:
        view = cls()
        for k, v in (data or {}).items():
            if k in cls.__dataclass_fields__:
                setattr(view, k, v)
        return view


@dataclass(frozen=True)
class Change:
    """One change of the GameController, as the acts that record it."""

    rule: str
    acts: tuple[tuple[str, dict], ...]
    team: str | None = None
    robot: str | None = None
    message: str | None = None  # coach_message: the text the players got
    corrects: int | None = None  # goal_undone: the seq of the side's newest goal, which it corrects


def period_of(packet: ControlData, previous: int) -> int:
    if packet.game_phase == SHOOTOUT:
        return 4
    if packet.game_phase == OVERTIME:
        return 2 if packet.first_half else 3
    if packet.game_phase == TIMEOUT:
        return previous
    return 0 if packet.first_half else 1


def _lengths(mapping: Mapping) -> tuple[float, float, float, float]:
    return (mapping.half, mapping.half, mapping.overtime_half, mapping.overtime_half)


def period_start(mapping: Mapping, period: int) -> float:
    """Where a period starts at the earliest: the halves, the halves of overtime, then the shoot-out, which comes
    right after the second half when no overtime was played (no SPL GameController since 2014 plays one)."""
    return float(sum(_lengths(mapping)[: min(period, 2) if period >= 4 else period]))


def _run(mapping: Mapping, packet: ControlData, period: int) -> float:
    """What a period's clock has run by the packet (a clock overflows below 0; the shoot-out's is not counted)."""
    if period >= 4:
        return 0.0
    length = _lengths(mapping)[period]
    return min(max(length - packet.secs_remaining, 0.0), length + 3600)


def match_time(mapping: Mapping, packet: ControlData, period: int) -> float:
    """The match time a packet tells on its own (a first sight): the period's start plus what its clock has run."""
    return period_start(mapping, period) + _run(mapping, packet, period)


def clock_step(mapping: Mapping, view: View, packet: ControlData, period: int) -> float:
    """The match time after `packet` (see the module's docstring)."""
    if view.secs is None or view.state is None:
        return max(view.t, match_time(mapping, packet, period))
    if period != view.period:
        return max(view.t, period_start(mapping, period)) + _run(mapping, packet, period)
    return view.t + max(0, view.secs - packet.secs_remaining)


def translate(
    mapping: Mapping, view: View, packet: ControlData, sides: dict[int, str], restarted: bool = False
) -> tuple[View, list[Change]]:
    """The changes `packet` brings against `view`, and the view after recording them. `sides` maps the match's
    SPL team numbers to home and away; the caller has checked that both of the packet's teams are in it."""
    new = View.from_json({k: _copy(v) for k, v in view.as_json().items()})
    changes: list[Change] = []
    rules = mapping.changes

    def emit(rule_id: str, values: dict[str, Any], **extra) -> None:
        rendered = mapping.acts_of(rule_id, values)
        if rendered:
            changes.append(Change(rule_id, rendered, **extra))

    period = max(view.period, period_of(packet, view.period))
    rise = packet.secs_remaining - view.secs if view.secs is not None and period == view.period else 0
    if rise > 0 and period < 4 and not restarted and view.state is not None and "clock_rise" in rules:
        # a timeout's rewind (timeout.rs) or extra time (add_extra_time.rs): shown as such; time goes on (clock_step)
        emit("clock_rise", {"value": rise})
    new.t = clock_step(mapping, view, packet, period)
    new.period, new.secs = period, packet.secs_remaining
    if period > view.period and period in (1, 3) and view.state is not None:
        emit("half", {})
    if packet.game_phase != view.game_phase:
        if view.game_phase is not None or packet.game_phase != 0:
            emit(
                "game_phase", {"value": rules["game_phase"].values.get(packet.game_phase, f"phase{packet.game_phase}")}
            )
        new.game_phase = packet.game_phase
    meaning = dialect(packet.version)  # what this version's values mean (versions.py)
    if packet.competition_phase != view.competition_phase and "competition_phase" in rules:
        if view.competition_phase is not None or packet.competition_phase != 0:  # a round robin goes unsaid
            known = packet.competition_phase in meaning.competition_phases
            value = rules["competition_phase"].values.get(packet.competition_phase) if known else None
            emit("competition_phase", {"value": value or f"phase{packet.competition_phase}"})
        new.competition_phase = packet.competition_phase
    if meaning.league == "hsl" and packet.stopped != view.stopped:
        # stop_play.rs: play stopped (a free kick's start stops it too) or resumed; every clock stands meanwhile
        if (view.stopped is not None or packet.stopped) and "stopped" in rules:
            emit("stopped", {"value": rules["stopped"].values.get(int(packet.stopped))})
        new.stopped = packet.stopped
    if packet.state != view.state:
        known = packet.state in meaning.states  # a code of another version (standby before 17) is not read as it
        value = rules["state"].values.get(packet.state) if known else None
        emit("state", {"value": value or f"state{packet.state}"})
        new.state = packet.state
    none = meaning.kicking_none and packet.kicking_team == KICKING_NONE
    kicking_side = None if none else sides.get(packet.kicking_team)
    if meaning.set_plays and packet.set_play != view.set_play:  # GC 3's set plays; 2015 had none
        name = rules["set_play"].values.get(packet.set_play) if packet.set_play in meaning.set_plays else None
        if name is not None and kicking_side is not None:
            emit("set_play", {"value": name, "team": kicking_side})
        elif packet.set_play == 0 and view.set_play not in (None, 0) and "set_play_ended" in rules:
            emit("set_play_ended", {})  # finish_set_play.rs: its time ran out or the ball moved
        new.set_play = packet.set_play
    # Version 9 names the kick-off team; GC 3 names the kicking team of whatever comes next, which is a kick-off
    # only outside set plays and before play.
    is_kick_off = not meaning.set_plays or (packet.set_play == 0 and packet.state != 3)
    if packet.kicking_team != view.kicking and is_kick_off and kicking_side is not None:
        emit("kick_off", {"team": kicking_side})
    new.kicking = packet.kicking_team
    for team in packet.teams:
        side = sides[team.number]
        if restarted:
            # A GameController that came back from a restart counts from its own start: keep the goals recorded.
            new.score_offset[side] = max(0, len(new.goals[side]) - team.score)
        effective = team.score + new.score_offset[side]
        recorded = len(new.goals[side])
        if _illegal_communication(team, effective, recorded) and "illegal_communication" in rules:
            # team_message.rs: the score is 0 for good, not the operator's undo of each goal
            emit("illegal_communication", {"team": side}, team=side)
            new.goals[side], new.score_offset[side], recorded = [], 0, 0
            effective = team.score
        for _ in range(effective - recorded):
            emit("goal", {"team": side}, team=side)
            new.goals[side].append(None)  # the writer puts the stored event's seq here
        for _ in range(recorded - effective):
            emit("goal_undone", {"team": side}, team=side, corrects=new.goals[side].pop())
        new.scores[side] = team.score
        _penalties(mapping, packet, meaning.league == "hsl", team.players, side, view, new, emit)
        if team.coach_sequence is not None:
            seen = view.coach_sequence.get(side)
            if seen is not None and seen != team.coach_sequence and team.coach_message:
                emit(
                    "coach_message",
                    {"message": quotable(team.coach_message)[:150]},
                    team=side,
                    message=team.coach_message,
                )
            new.coach_sequence[side] = team.coach_sequence
    return new, changes


def _illegal_communication(team, effective: int, recorded: int) -> bool:
    """GameController 3 sets a team's score to 0 for illegal communication (team_message.rs): over the message
    budget (it reads 0) or an illegal message. The packet cannot tell the latter from undoing one goal, so a fall
    to 0 counts as illegal communication when the budget is spent or more than one goal goes at once."""
    if team.message_budget is None or team.score != 0 or effective >= recorded:
        return False
    return team.message_budget == 0 or recorded - effective >= 2


def _cards(mapping: Mapping, key: str, robot, code: PenaltyCode | None, view: View, new: View, emit) -> None:
    """The HSL's cautions (and version 19's warnings) of a robot: each one more is recorded once. A second caution
    is the GameController's sending-off (penalize.rs: the cautions go back to 0 and the robot is sent off), so a
    fall of the cautions with the robot sent off is that second caution."""
    cautions, warnings = view.cards.get(key, [0, 0])
    more = max(0, robot.cautions - cautions)
    if robot.cautions < cautions and code is not None and code.sent_off:
        more = 1
    for _ in range(more):
        if "caution" in mapping.changes:
            emit("caution", {"robot": key}, robot=key)
    for _ in range(max(0, robot.warnings - warnings)):
        if "warning" in mapping.changes:
            emit("warning", {"robot": key}, robot=key)
    if robot.cautions or robot.warnings:
        new.cards[key] = [robot.cautions, robot.warnings]
    else:
        new.cards.pop(key, None)


def _penalties(
    mapping: Mapping, packet: ControlData, hsl: bool, players, side: str, view: View, new: View, emit
) -> None:
    below = mapping.changes["penalty_warning"].below or 10
    for i, robot in enumerate(players):
        key = robot_key(side, i + 1)
        code = mapping.penalty(packet.version, robot.penalty) if robot.penalty else None
        if hsl:
            _cards(mapping, key, robot, code, view, new, emit)
        penalized = code is not None and not code.substitute
        before = view.penalties.get(key)
        prior_code = before[0] if before is not None else None
        prior = mapping.penalty(packet.version, prior_code) if prior_code else None
        was = prior is not None and not prior.substitute
        if was and (not penalized or prior_code != robot.penalty):
            emit("penalty_ended", {"robot": key}, robot=key)
        secs = robot.secs_till_unpenalised
        if code is not None and penalized and (not was or prior_code != robot.penalty):
            emit(
                "penalty_started",
                {"robot": key, "violation": code.violation, "penalty": code.penalty, "remaining": secs},
                robot=key,
            )
            new.penalties[key] = [robot.penalty, secs, secs <= below]
        elif (
            penalized
            and hsl
            and code is not None
            and before is not None
            and before[1] == 0
            and secs > 0
            and "penalty_clock" in mapping.changes
        ):
            # unpenalize.rs (HSL): the penalty's timer starts now, once the robot is off the field
            emit(
                "penalty_clock",
                {"robot": key, "violation": code.violation, "penalty": code.penalty, "remaining": secs},
                robot=key,
            )
            new.penalties[key] = [robot.penalty, secs, secs <= below]
        elif penalized:
            warned = before is not None and bool(before[2])
            if not warned and secs <= below:
                emit("penalty_warning", {"robot": key}, robot=key)
                warned = True
            new.penalties[key] = [robot.penalty, secs, warned]
        elif robot.penalty or before is not None:
            if robot.penalty:
                new.penalties[key] = [robot.penalty, secs, True]  # a substitute: off the field, no penalty
            else:
                new.penalties.pop(key, None)


def _copy(value):
    if isinstance(value, dict):
        return {k: _copy(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_copy(v) for v in value]
    return value
