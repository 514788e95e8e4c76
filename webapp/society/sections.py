"""The spec file's descriptive sections as frozen, typed models: each section is read by one small function.

The norm language (roles, scenes, the norm library, the monitor's norms) is read in spec.py, where its texts are
parsed; the game's and the GameController's sections are compiled against the vocabulary where they are used
(webapp.monitor.game_rules, webapp.gamecontroller.mapping), from the typed sections below. Everything else the
thesis writes as tables and prose is here. A key the model does not know is a mistake in the spec, reported with
its path, so a misspelt `switchable:` cannot silently empty the role evolution.
"""

from __future__ import annotations

from typing import Any, Literal, TypeVar, cast

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

Names = tuple[str, ...]


class Section(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid", populate_by_name=True)


# ------------------------------------------------------------------------------------- 3.1: who is who


class Identifiers(Section):
    """3.1.3: the sets of agents and roles, which agent is which, and the parties outside the society."""

    source: str = ""
    sets: dict[str, Names] = {}
    agents_are: dict[str, str] = {}
    players_are: str = ""
    role_sets: dict[str, Names] = {}
    outside: dict[str, str] = {}


class Relation(Section):
    """A dependency type of the coordination type: among roles (network) or from one role to others."""

    type: str
    among: Names = ()
    from_: str = Field("", alias="from")
    to: str = ""
    axiom: str = ""
    meaning: str = ""
    source: str = ""


class ProseRelation(Section):
    """A dependency the thesis states in words, to be matched by a typed relation."""

    type: str
    between: Names = ()
    source: str = ""


class Coordination(Section):
    """3.2.1: the coordination type (RSCT) and the dependency types it combines."""

    type: str = ""
    name: str = ""
    combines: Names = ()
    source: str = ""
    description: str = ""
    relations: tuple[Relation, ...] = ()
    prose: tuple[ProseRelation, ...] = ()


class FacilitationRole(Section):
    role: str
    opera_role: str = ""
    objectives: Names = ()
    abstract_norms: Names = ()


class FacilitationRoles(Section):
    source: str = ""
    opera_counterparts: str = ""
    roles: tuple[FacilitationRole, ...] = ()


class StakeholderObjective(Section):
    objective: str
    dependencies: Names = ()


class Stakeholder(Section):
    name: str
    objectives: tuple[StakeholderObjective, ...] = ()


class Stakeholders(Section):
    """Table 3.2."""

    source: str = ""
    list: tuple[Stakeholder, ...] = ()


class Ontology(Section):
    """3.1.2: the domain's constants, predicates, categories and part-of relation (axioms are parsed in spec.py)."""

    source: str = ""
    constants: Names = ()
    predicates: Names = ()
    categories: dict[str, Names] = {}
    is_part_of: tuple[tuple[str, str], ...] = ()
    axioms: Names = ()
    other_sets: dict[str, Names] = {}


class Sets(Section):
    """Appendix B's sets (ClockState, Penalty, ...): each set's members as the tables write them."""

    source: str = ""
    note: str = ""
    abbreviations: dict[str, str] = {}
    members: dict[str, Names] = {}

    def of(self, name: str) -> Names:
        return self.members.get(name, ())


# ------------------------------------------------------------------------------------- 3.2: structure


class DependencyGraph(Section):
    source: str = ""
    omitted_objectives: dict[str, str] = {}


class Transition(Section):
    from_: Names = Field((), alias="from")
    to: Names = ()
    when: str = ""


class Structure(Section):
    """3.2.3 and Appendix C: scenes connected into a structure, with the transitions between them."""

    id: str
    source: str = ""
    scenes: Names = ()
    connections: tuple[Names, ...] = ()
    transitions: tuple[Transition, ...] = ()


class Structures(Section):
    source: str = ""
    list: tuple[Structure, ...] = ()


class RoleEvolution(Section):
    """3.2.3, Evolution: which roles may be switched during a match, and by whom."""

    source: str = ""
    switchable: Names = ()
    fixed: Names = ()
    deciders: Names = ()
    note: str = ""


class Formation(Section):
    """A whole team's social contracts in one step (offensive, defensive)."""

    id: str
    source: str = ""
    contracts: dict[str, str] = {}


class SocialContractExample(Section):
    source: str = ""
    agent: str = ""
    role: str = ""
    clauses: Names = ()


class InteractionContractExample(Section):
    source: str = ""
    parties: dict[str, str] = {}
    scene: str = ""
    clauses: Names = ()
    protocol: str = ""


class ProtocolStep(Section):
    from_: str = Field(alias="from")
    to: str
    act: str
    when: str = ""


class Protocol(Section):
    """Appendix E: an interaction protocol, step by step."""

    id: str
    source: str = ""
    scenes: Names = ()
    steps: tuple[ProtocolStep, ...] = ()


class Responsibilities(Section):
    initiation: Names = ()
    action: Names = ()


class Triggers(Section):
    pre: str = ""
    post: str = ""


class NormAnalysis(Section):
    """3.3.1: one norm's analysis, from its description to its norm (the norm is parsed in spec.py)."""

    id: str
    description: str = ""
    responsibilities: Responsibilities = Responsibilities()
    resources: Names = ()
    triggers: Triggers = Triggers()
    specification: str = ""
    norm: str = ""


class Predicate(Section):
    predicate: str
    parameters: str = ""


class Erratum(Section):
    """Where the spec departs from the thesis's text, and why."""

    where: str
    thesis: str = ""
    spec: str = ""
    why: str = ""
    line: int | None = None


class KnownGap(Section):
    """A verifier finding the thesis itself leaves open: it is reported as admitted, not as an error."""

    rule: str
    subjects: Names = ()
    source: str = ""


class Tactic(Section):
    """A coach message for a situation the plan recognition sees."""

    id: str
    when: str = ""
    message: str = ""
    meaning: str = ""


class ActType(Section):
    """An argument type of the vocabulary: the members of a set, fixed values, and further names."""

    set: str | None = None
    values: Names = ()
    also: Names = ()


class Departure(Section):
    """What a derived rule set took out of its base or replaced, and why."""

    what: str
    id: str
    why: str
    also: Names = ()


# ------------------------------------------------------------------------------------- parts of scenes, norms


class SceneOverview(Section):
    """Table 3.7: a scene's roles and connections."""

    roles: Names = ()
    connected_to: Names = ()
    source: str = ""


class SceneExample(Section):
    table: str = ""
    description: str = ""
    roles: Names = ()
    results: Names = ()


class Realises(Section):
    """The role objective a scene's results achieve."""

    role: str
    objective: str
    source: str = ""


class CorrespondsTo(Section):
    """The sub-objective of a role that a scene's result is."""

    role: str
    item: str
    source: str = ""


class CountRule(Section):
    """Appendix D's count of a violation: when the next one of a half escalates the sanction."""

    act: str = ""
    free: str | int = 0
    every: int | None = None
    up_to: int | None = None
    per: str = ""
    in_states: Names = ()  # the game states in which a decision counts (the 2014 GameController: playing only)
    escalated: str = ""
    text: str = ""
    note: str = ""


# ------------------------------------------------------------------------------------- the game's tables

Seconds = str | float  # a $parameter, or seconds


class ChangeAct(Section):
    """An act a packet change records, its arguments templates over the packet ({robot}, {remaining}, ...)."""

    act: str
    args: dict[str, str] = {}


class Change(Section):
    """One change of the GameController's packet, and the acts it is recorded as."""

    id: str
    packet: str = ""
    values: dict[int, str | None] = {}
    acts: tuple[ChangeAct, ...] = ()
    source: str = ""
    corrects: str | None = None
    below: int | None = None


class PenaltyCodeEntry(Section):
    """What a penalty code of a packet version stands for: the violation and the penalty of the rule set."""

    name: str = ""
    violation: str | None = None
    penalty: str | None = None
    substitute: bool = False
    sent_off: bool = False  # the HSL's sent off: a second caution turns into it (penalize.rs)


class Corrections(Section):
    """Who may correct (or undo) a recorded act: its author, within a window; a role over the acts of others;
    the roles that correct what the GameController recorded. Touchline's rule of the record: the thesis gives
    the head referee the last word on the game (Table B.7), and the GC-op keeps the GameController's record."""

    source: str = ""
    undo_window: float = Field(default=0.0, ge=0)  # match seconds after its own act an author may still correct it
    by_role: dict[str, Names] = {}  # a role -> the roles whose acts it corrects, whenever
    gamecontroller: Names = ()  # the roles that correct the acts the GameController recorded
    note: str = ""


class GameController(Section):
    """How control data becomes acts: the packet changes and the penalty codes per packet version (compiled in
    webapp.gamecontroller.mapping against the vocabulary)."""

    source: str = ""
    actor: str = ""
    match_time: str = ""
    changes: tuple[Change, ...] = ()
    penalties: dict[int, dict[int, PenaltyCodeEntry]] = {}


class ActWithArgs(Section):
    """An act, and the arguments an event of it must carry to count."""

    act: str
    args: dict[str, str] = {}
    source: str = ""


class HalfSwitch(Section):
    from_: str = Field(alias="from")
    to: str


class CompetitionPhase(Section):
    """The competition's phase as the GC-op announces it (`competitionPhase(playOff)`), and the one in which the
    clock stands in the states that run it once the half has been played (a play-off: a "long" game)."""

    predicate: str = "competitionPhase"
    long: str = "playOff"
    source: str = ""


class GameStates(Section):
    """The game states the GC-op announces, which of them run the clock (always, or once the half has been played:
    ready and set after a goal, but not in a long game), and the switch to the next half."""

    act: str = "inform"
    receivers: Names = ()
    values: Names = ()
    initial: str | None = None
    running: Names = ()
    running_once_played: Names = ()
    next_half: HalfSwitch | None = None
    competition_phase: CompetitionPhase | None = None
    source: str = ""


class GamePhases(Section):
    """The game's phase as the GC-op announces it (`gamePhase(timeout)`): which phase is a timeout, and whether it
    stops every penalty's clock (the robot stays penalized at 0 until it is unpenalized)."""

    act: str = "inform"
    predicate: str = "gamePhase"
    timeout: str | None = None
    timeout_stops_penalties: bool = False
    source: str = ""


class Shootout(Section):
    """The penalty shoot-out: its phase, the shots a team takes before sudden death and the shots of sudden death,
    each shot's time from playing, and whether its goals are apart from the match's."""

    phase: str
    shots: Seconds  # a $parameter (a count), or a number
    sudden_death: Seconds = 0
    shot: Seconds | None = None
    goals_apart: bool = True
    source: str = ""


class Half(Section):
    next: tuple[ActWithArgs, ...] = ()
    duration: Seconds = "$halfDuration"
    lifts_penalties: bool = False  # the switch of halves unpenalizes every robot (GameController 3)
    source: str = ""

    @field_validator("next", mode="before")
    @classmethod
    def _one_or_many(cls, value: Any) -> Any:
        return [value] if isinstance(value, dict) else value


class Mercy(Section):
    """The mercy rule: a goal that makes the difference this big ends the game, in this state."""

    difference: Seconds
    state: str = "finished"
    stops_penalties: bool = False
    source: str = ""


class IllegalCommunication(Section):
    """A team's illegal communication (`gameSituation(IllegalCommunication, team)`): its score becomes 0 and its
    later goals do not count."""

    situation: str = "IllegalCommunication"
    source: str = ""


class Goal(Section):
    act: str | None = None
    situation: str = "GoalScored"
    mercy: Mercy | None = None
    illegal_communication: IllegalCommunication | None = None
    source: str = ""


class Decisions(Section):
    act: str | None = None
    source: str = ""


class TimedPenaltyEntry(Section):
    duration: Seconds
    warning: Seconds | None = None
    increment: Seconds = 0.0
    source: str = ""


class PenaltyClock(Section):
    """When a penalty's clock runs, and what it does at 0 (no clock: it runs from its start to its end)."""

    runs: tuple[str, ...] = ()  # the game states in which it counts down
    at_zero: Literal["ends", "holds"] = "ends"  # holds: the robot stays penalized until the penalty is ended
    source: str = ""


class GamePenalties(Section):
    """Which acts start, warn of and end a penalty, and the penalties that run for a time."""

    start: tuple[ActWithArgs, ...] = ()
    warn: ActWithArgs | None = None
    end: ActWithArgs | None = None
    timed: dict[str, TimedPenaltyEntry] = {}
    clock: PenaltyClock | None = None
    # penalties that keep the timer of a penalty the robot already has, plus what their duration has over it
    keeps_timer: tuple[str, ...] = ()
    source: str = ""


class Requests(Section):
    ask: str | None = None
    decide: str | None = None
    apply: str | None = None
    source: str = ""


class Stuck(Section):
    after: Seconds | None = None
    by: str = "robot"
    source: str = ""


class SetPlays(Section):
    """Set plays (`setPlay(kickIn, home)`), how long each lasts, which count their time from the next playing (a
    set play with a ready and a set state first), and the name of its end (`setPlay(none)`)."""

    act: str | None = None
    predicate: str = "setPlay"
    durations: dict[str, Seconds] = {}
    from_playing: Names = ()
    end: str | None = None
    source: str = ""


class PlayStopped(Section):
    """Play stopped and resumed, apart from the game state (the HSL's `stopped`, `play(stopped)` and
    `play(resumed)`): every clock stands while play is stopped (the half's, a set play's, the penalties')."""

    act: str = "inform"
    predicate: str = "play"
    stop: str = "stopped"
    resume: str = "resumed"
    source: str = ""


class Cautions(Section):
    """Cautions (yellow cards) a robot is given (`inform(GC-op, b3, 'caution')`): how many make a sending-off, and
    the penalty that is (it lasts for the game); warnings, where the rules have them, are counted only."""

    act: str = "inform"
    caution: str = "caution"
    warning: str | None = None
    sending_off: int = Field(default=2, ge=1)
    penalty: str = "sentOff"
    source: str = ""


class Game(Section):
    """How acts change the game's state (compiled in webapp.monitor.game_rules against the vocabulary)."""

    source: str = ""
    states: GameStates = GameStates()
    half: Half = Half()
    goal: Goal = Goal()
    decisions: Decisions = Decisions()
    penalties: GamePenalties = GamePenalties()
    requests: Requests = Requests()
    stuck: Stuck = Stuck()
    set_plays: SetPlays | None = None
    phases: GamePhases | None = None
    shootout: Shootout | None = None
    stopped: PlayStopped | None = None
    cautions: Cautions | None = None


M = TypeVar("M", bound=Section)


class SpecSections:
    """Reads sections, collecting every mistake as "file: section.path: reason" instead of stopping at one."""

    def __init__(self, file: str, problems: list[str]):
        self.file = file
        self.problems = problems

    def one(self, model: type[M], raw: Any, where: str) -> M:
        try:
            return model.model_validate({} if raw is None else raw)
        except ValidationError as exc:
            self._report(exc, where)
            return cast(M, model.model_construct())  # an empty section, so the load goes on to report the rest

    def many(self, model: type[M], raw: Any, where: str) -> tuple[M, ...]:
        if raw is None:
            return ()
        if not isinstance(raw, list):
            self.problems.append(f"{self.file}: {where}: must be a list")
            return ()
        out = []
        for i, item in enumerate(raw):
            try:
                out.append(model.model_validate(item))
            except ValidationError as exc:
                self._report(exc, f"{where}[{i}]")
        return tuple(out)

    def optional(self, model: type[M], raw: Any, where: str) -> M | None:
        return None if raw is None else self.one(model, raw, where)

    def sets(self, raw: Any) -> Sets:
        """The sets section: its source, note and abbreviations, and every other key a set of members."""
        raw = raw or {}
        if not isinstance(raw, dict):
            self.problems.append(f"{self.file}: sets: must be a mapping")
            return Sets()
        described = {"source", "note", "abbreviations"}
        members = {k: v for k, v in raw.items() if k not in described}
        return self.one(Sets, {**{k: v for k, v in raw.items() if k in described}, "members": members}, "sets")

    def listed(self, model: type[M], raw: Any, where: str) -> tuple[str, tuple[M, ...]]:
        """A section written as {source, list: [...]}: its source and its entries."""
        raw = raw or {}
        if not isinstance(raw, dict):
            self.problems.append(f"{self.file}: {where}: must be a mapping")
            return "", ()
        extra = set(raw) - {"source", "list"}
        if extra:
            self.problems.append(f"{self.file}: {where}: unknown keys {', '.join(sorted(map(str, extra)))}")
        return str(raw.get("source", "")), self.many(model, raw.get("list"), f"{where}.list")

    def _report(self, exc: ValidationError, where: str) -> None:
        for error in exc.errors():
            path = ".".join(str(p) for p in error["loc"])
            self.problems.append(f"{self.file}: {where}{'.' + path if path else ''}: {error['msg']}")
