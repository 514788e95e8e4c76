"""The society spec as objects: load a rule set's YAML, parse every piece of norm language, resolve names.

Loading fails (SpecError, listing every mistake with file:line:column) only where the spec cannot be read:
bad YAML shape, norm text that does not parse, a $parameter that does not exist. Whether the model is a good
OperA model is the verifier's question (verification.py), so a broken design still loads and gets reported.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping
from dataclasses import dataclass, field, fields, replace
from functools import cached_property, lru_cache
from pathlib import Path
from typing import Any

from webapp import agents as agent_keys
from webapp.society import SPEC_DIR, competition
from webapp.society import language as lang
from webapp.society import sections as sec
from webapp.society.derive import derive
from webapp.society.frozen import freeze
from webapp.society.source import Located, load_yaml

EXTENDABLE = {
    "rule_set",
    "extends",
    "title",
    "description",
    "source",
    "parameters",
    "added_parameters",
    "removed",
    "replaced",
    "competition",
}


class SpecError(ValueError):
    def __init__(self, problems: list[str]):
        self.problems = problems
        super().__init__("\n".join(problems))


def where(value: Any) -> str:
    if isinstance(value, Located):
        return f"{value.file}:{value.line}:{value.column}"
    return ""


@dataclass(frozen=True)
class Text:
    """A piece of the norm language from the spec: its text, its tree, and where it stands."""

    text: str
    tree: Any
    kind: str  # norm | formula | pattern
    at: str

    def semiformal(self, params: dict[str, str] | None = None) -> str:
        return lang.semiformal(self.tree, params)

    def formal(self, html: bool = False, params: dict[str, str] | None = None) -> str:
        return lang.formal(self.tree, html=html, params=params)


@dataclass(frozen=True)
class Parameter:
    name: str
    value: float
    unit: str
    source: str

    @property
    def display(self) -> str:
        number = int(self.value) if float(self.value).is_integer() else self.value
        return f"{number} {self.unit}" if self.unit not in ("count", "") else f"{number}"

    @property
    def seconds(self) -> float:
        return self.value * lang.UNIT_SECONDS.get(self.unit, 1.0)


@dataclass(frozen=True)
class Cardinality:
    min: int
    max: int | None
    text: str
    complement_of: str | None = None
    together: int | None = None


@dataclass(frozen=True)
class Objective:
    id: str
    text: Text


@dataclass(frozen=True)
class SubObjectives:
    id: str
    of: str
    items: tuple[Text, ...]
    note: str = ""


@dataclass(frozen=True)
class Dependency:
    objective: str
    on: tuple[str, ...]


@dataclass(frozen=True)
class Role:
    id: str
    name: str
    table: str
    kind: str  # robot | human
    type: str  # operational | institutional
    cardinality: Cardinality
    relation: str
    objectives: tuple[Objective, ...]
    sub_objectives: tuple[SubObjectives, ...]
    rights: tuple[Text, ...]
    norms: tuple[Text, ...]
    dependencies: tuple[Dependency, ...]
    note: str = ""
    at: str = ""

    def objective(self, oid: str) -> Objective | None:
        return next((o for o in self.objectives if o.id == oid), None)


@dataclass(frozen=True)
class Group:
    id: str
    name: str
    table: str
    roles: tuple[str, ...]
    norms: tuple[Text, ...]
    note: str = ""


@dataclass(frozen=True)
class SceneRole:
    role: str
    count: str


@dataclass(frozen=True)
class Result:
    id: str
    text: Text
    when: str = ""
    corresponds_to: sec.CorrespondsTo | None = None


@dataclass(frozen=True)
class Landmark:
    id: str
    label: str
    text: Text
    always: bool = False


@dataclass(frozen=True)
class Scene:
    id: str
    alias: str
    table: str
    description: str
    overview: sec.SceneOverview | None
    roles: tuple[SceneRole, ...]
    bindings: str
    results: tuple[Result, ...]
    landmarks: tuple[Landmark, ...]
    pattern: Text | None
    pattern_source: str
    norms: tuple[Text, ...]
    norms_of_roles: tuple[str, ...]
    special: bool
    example: sec.SceneExample | None
    realises: sec.Realises | None
    at: str = ""

    @property
    def has_script(self) -> bool:
        return bool(self.results or self.landmarks)


@dataclass(frozen=True)
class LibraryNorm:
    id: str
    norm: Text
    sanction: str = ""
    form: int | None = None
    name: str = ""
    note: str = ""
    count_rule: sec.CountRule | None = None

    @property
    def key(self) -> str:
        return f"{self.id}.{self.form}" if self.form else self.id


@dataclass(frozen=True)
class ArgSpec:
    name: str
    type: str
    optional: bool


@dataclass(frozen=True)
class ActSpec:
    """One act of the event vocabulary: its arguments and how the tables write it as a predicate."""

    name: str
    args: tuple[ArgSpec, ...]
    pattern: tuple[str, ...]
    right: str
    source: str
    conditions: dict
    words: str = ""  # the act said in words, with {argument} places: "apply {penalty} to {robot}"

    def arg(self, name: str) -> ArgSpec | None:
        return next((a for a in self.args if a.name == name), None)

    @property
    def pattern_types(self) -> tuple[tuple[str, str], ...]:
        """(argument, type) for each place of the predicate; "text" where the act records nothing there."""
        return tuple((n, a.type if (a := self.arg(n)) else "text") for n in self.pattern)


@dataclass(frozen=True)
class MonitoredNorm:
    id: str
    norm: Text
    source: str


@dataclass(frozen=True)
class Timer:
    id: str
    start: str
    stop: str
    after: float
    after_param: str
    violation: str
    penalty: str
    source: str


@dataclass(frozen=True, eq=False)
class Society:
    """A rule set, read once and shared by every request: frozen, its mappings and lists read-only (frozen.py).
    Compared and hashed by identity, so caches may key on it."""

    rule_set: str
    title: str
    description: str
    source: str
    file: str
    extends: str | None
    parameters: dict[str, Parameter]
    identifiers: sec.Identifiers
    coordination: sec.Coordination
    facilitation_roles: sec.FacilitationRoles
    stakeholders: sec.Stakeholders
    ontology: sec.Ontology
    axioms: tuple[Text, ...]
    sets: sec.Sets
    set_items: dict[str, tuple[Text, ...]]
    roles: dict[str, Role]
    groups: dict[str, Group]
    dependency_graph: sec.DependencyGraph
    scenes: dict[str, Scene]
    scene_role_letters: dict[str, str]
    structures: sec.Structures
    role_evolution: sec.RoleEvolution
    formations: tuple[sec.Formation, ...]
    social_contract_example: sec.SocialContractExample
    social_contract_example_clauses: tuple[Text, ...]
    interaction_contract_example: sec.InteractionContractExample
    protocols: tuple[sec.Protocol, ...]
    norm_analysis: tuple[sec.NormAnalysis, ...]
    norm_analysis_norms: dict[str, Text]
    predicates: tuple[sec.Predicate, ...]
    game_situations: tuple[LibraryNorm, ...]
    violations: tuple[LibraryNorm, ...]
    errata: tuple[sec.Erratum, ...]
    known_gaps: tuple[sec.KnownGap, ...]
    tactics: tuple[sec.Tactic, ...] = ()
    acts: dict[str, ActSpec] = field(default_factory=dict)
    act_types: dict[str, sec.ActType] = field(default_factory=dict)
    monitor_norms: tuple[MonitoredNorm, ...] = ()
    timers: tuple[Timer, ...] = ()
    gamecontroller: sec.GameController = field(default_factory=sec.GameController)  # see gamecontroller.mapping
    corrections: sec.Corrections = field(default_factory=sec.Corrections)  # see webapp.acts.policy
    game: sec.Game = field(default_factory=sec.Game)  # compiled in webapp.monitor.game_rules
    departures: tuple[sec.Departure, ...] = ()  # what a derived rule set took out of its base, and why
    # the fields of the GameController's competition parameters its parameters are read from (`competition:`)
    competition_fields: Mapping[str, str] = field(default_factory=dict)
    texts: list[Text] = field(default_factory=list)
    duplicates: dict[str, list[str]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for f in fields(self):
            object.__setattr__(self, f.name, freeze(getattr(self, f.name)))

    # ---- names
    @property
    def role_sets(self) -> dict[str, tuple[str, ...]]:
        return self.identifiers.role_sets

    @property
    def outside(self) -> dict[str, str]:
        return self.identifiers.outside

    def roles_of(self, name: str) -> set[str] | None:
        """The roles a name stands for: a role, a group, a role set, or a Table 3.7 letter; None if none."""
        if name in self.roles:
            return {name}
        if name in self.groups:
            return set(self.groups[name].roles)
        if name in self.role_sets:
            return set(self.role_sets[name])
        if name in self.scene_role_letters:
            return self.roles_of(self.scene_role_letters[name])
        return None

    @cached_property
    def constants(self) -> frozenset[str]:
        """The names that stand for themselves: the ontology's constants and categories, the sets' members, the
        act types' values, the parties outside, the parameters."""
        names = set(self.ontology.constants)
        for members in [*self.ontology.categories.values(), *self.ontology.other_sets.values()]:
            names |= set(members)
        for items in self.sets.members.values():
            names |= set(items)
        for spec in self.act_types.values():
            names |= {*spec.values, *spec.also}
        names |= set(self.outside) | set(self.parameters) | {"true", "false"}
        return frozenset(names)

    def is_variable(self, name: str, bound: Collection[str] = ()) -> bool:
        """Thesis 3.1.3, the one definition everywhere: a name is a variable when a quantifier binds it; or when
        it names no role, group or role set and no agent, and is capitalised or no constant of the society (so a
        norm's lowercase `b` is a variable, as the thesis writes them). A bound name that is a role stays one."""
        if self.roles_of(name) is not None:
            return False
        if name in bound:
            return True
        return not agent_keys.is_key(name) and (name[:1].isupper() or name not in self.constants)

    def param_display(self) -> dict[str, str]:
        return {name: p.display for name, p in self.parameters.items()}

    @cached_property
    def match_time_limit(self) -> float:
        """The latest match time the rule set allows: both halves, the break, overtime, the shoot-out and a
        timeout for each team. A later time is no time of this match (and would make replays unbounded)."""
        p = self.parameters
        return (
            2 * p["halfDuration"].seconds
            + p["halfTimeBreak"].seconds
            + 2 * p["overtimeHalfDuration"].seconds
            + p["penaltyShootoutMax"].seconds
            + 2 * p["timeoutMax"].seconds
        )

    @property
    def violation_ids(self) -> list[str]:
        return list(dict.fromkeys(v.id for v in self.violations))

    def violation(self, vid: str) -> LibraryNorm | None:
        return next((v for v in self.violations if v.id == vid), None)

    @property
    def penalties(self) -> list[str]:
        return list(self.sets.of("Penalty"))


# ------------------------------------------------------------------------------------------------- loading


# The parameters the product's code reads by name (not through a `$name` in the spec): the field's drawing, the
# coach's message checks, the clock's and the match's bounds, the GameController's mapping. tests/society/
# test_parameters.py holds this list to the code's own string literals, so it cannot drift from what is read.
READ_BY_CODE = frozenset(
    {
        "borderStrip", "centreCircleDiameter", "coachMessageVersion", "fieldLength", "fieldWidth", "goalAreaLength",
        "goalAreaWidth", "goalDepth", "goalHeight", "goalPostDiameter", "goalWidth", "halfDuration", "halfTimeBreak",
        "kickoffReadyMax", "lateEntryMax", "lineWidth", "messageBudget", "messagesPerExtraMinute", "msgDelayMax",
        "msgDelayMin", "msgMaxBytes", "msgMinInterval", "overtimeHalfDuration", "penaltyAreaLength",
        "penaltyAreaWidth", "penaltyMarkDistance", "penaltyShootoutMax", "playersPerTeam", "timeoutMax",
    }
)  # fmt: skip


class _Reader:
    def __init__(self, file: str, parameters: dict[str, Parameter], problems: list[str]):
        self.file = file
        self.parameters = parameters
        self.problems = problems  # the load's one list: the texts' mistakes and the sections' alike
        self.texts: list[Text] = []
        self.sections = sec.SpecSections(file, problems)

    def text(self, value: Any, kind: str, what: str) -> Text | None:
        if not isinstance(value, str) or not value.strip():
            self.problems.append(f"{where(value) or self.file}: {what} must be a non-empty text")
            return None
        at = where(value)
        parse = {"norm": lang.parse_norm, "formula": lang.parse_formula, "pattern": lang.parse_pattern}[kind]
        try:
            tree = parse(str(value))
        except lang.NormSyntaxError as exc:
            line, column = (
                value.position(exc.line, exc.column) if isinstance(value, Located) else (exc.line, exc.column)
            )
            self.problems.append(f"{self.file}:{line}:{column}: {what}: {exc.reason}")
            return None
        for name in sorted(lang.params_used(tree)):
            if name not in self.parameters:
                offset = str(value).find("$" + name)
                line, column = value.position(1, offset + 1) if isinstance(value, Located) else (1, offset + 1)
                known = ", ".join(sorted(self.parameters))
                self.problems.append(f"{self.file}:{line}:{column}: {what}: unknown parameter ${name} (known: {known})")
                return None
        result = Text(str(value), tree, kind, at)
        self.texts.append(result)
        return result

    def texts_of(self, values: Any, kind: str, what: str) -> tuple[Text, ...]:
        if values is None:
            return ()
        if not isinstance(values, list):
            self.problems.append(f"{where(values) or self.file}: {what} must be a list")
            return ()
        out = []
        for i, v in enumerate(values, 1):
            t = self.text(v, kind, f"{what}[{i}]")
            if t is not None:
                out.append(t)
        return tuple(out)

    def need(self, data: dict, key: str, what: str, kind=str):
        value = data.get(key) if isinstance(data, dict) else None
        if value is None or (kind is not None and not isinstance(value, kind)):
            self.problems.append(f"{self.file}: {what} needs '{key}'")
            return kind() if kind in (str, list, dict) else None
        return value


def _parameters(raw: dict, file: str, problems: list[str]) -> dict[str, Parameter]:
    params: dict[str, Parameter] = {}
    if not isinstance(raw, dict):
        problems.append(f"{file}: parameters must be a mapping")
        return params
    for name, spec in raw.items():
        if not isinstance(spec, dict) or "value" not in spec or not isinstance(spec["value"], (int, float)):
            problems.append(f"{where(name) or file}: parameter {name} needs a numeric value")
            continue
        if not spec.get("source"):
            problems.append(f"{where(name) or file}: parameter {name} needs its source")
        params[str(name)] = Parameter(str(name), spec["value"], str(spec.get("unit", "")), str(spec.get("source", "")))
    return params


def _cardinality(raw: dict | None) -> Cardinality:
    raw = raw or {}
    return Cardinality(
        min=int(raw.get("min", 0)),
        max=None if raw.get("max") is None else int(raw["max"]),
        text=str(raw.get("text", "")),
        complement_of=raw.get("complement_of"),
        together=raw.get("together"),
    )


def _resolved(path: Path, problems: list[str], seen: tuple[str, ...] = ()) -> tuple[dict, list[dict], str | None]:
    """A rule set's spec data with what it extends applied (a chain: spl-2025 extends spl-2023 extends thesis),
    its departures from its base, and the base's name; a `competition:` (its own, else the base's) sets the
    parameters it names from the GameController's own parameters."""
    data = load_yaml(path)
    base_name = data.get("extends")
    departures: list[dict]
    if not base_name:
        merged, departures = data, []
    else:
        extra = set(map(str, data)) - EXTENDABLE
        if extra:
            problems.append(
                f"{path.name}: a rule set that extends another changes parameters, removes what no longer holds "
                f"and replaces whole sections only; found {', '.join(sorted(extra))}"
            )
        base_path = path.with_name(f"{base_name}.yaml")
        if not base_path.exists() or base_path.name in seen:
            raise SpecError([f"{path.name}: extends unknown rule set '{base_name}'"])
        base, _, _ = _resolved(base_path, problems, (*seen, path.name))
        merged, departures = derive(base, data, problems, path.name)
        own, inherited = data.get("competition"), base.get("competition")
        if own or inherited:
            # a competition of its own may name only its params.yaml: the fields read stay the base's
            fields = (own or {}).get("parameters") or (inherited or {}).get("parameters")
            merged["competition"] = {**(inherited or {}), **(own or {}), "parameters": fields}
    if merged.get("competition"):
        try:
            given = competition.load(merged["competition"])
        except competition.CompetitionError as exc:
            problems.append(f"{path.name}: {exc}")
        else:
            merged["parameters"] = {**(merged.get("parameters") or {}), **given}
    return merged, departures, str(base_name) if base_name else None


def load_path(path: Path) -> Society:
    problems: list[str] = []
    data, departures, base_name = _resolved(path, problems)
    society = _build(data, path.name, problems)
    return replace(
        society,
        extends=base_name,
        departures=sec.SpecSections(path.name, problems).many(sec.Departure, departures, "departures"),
        competition_fields=dict((data.get("competition") or {}).get("parameters") or {}),
    )


def _roles(r: _Reader, data: dict) -> tuple[dict[str, Role], list[str]]:
    """Tables 3.3-3.5 and Appendix B: each role with its objectives, rights, norms and dependencies."""
    roles: dict[str, Role] = {}
    duplicate_roles: list[str] = []
    for raw in data.get("roles", []) or []:
        rid = str(r.need(raw, "id", "a role"))
        what = f"role {rid}"
        objectives = tuple(
            Objective(str(o.get("id", "")), t)
            for o in raw.get("objectives", []) or []
            if (t := r.text(o.get("text"), "formula", f"{what} objective {o.get('id')}")) is not None
        )
        subs = tuple(
            SubObjectives(
                str(s.get("id", "")),
                str(s.get("of", "")),
                r.texts_of(s.get("items"), "formula", f"{what} {s.get('id')}"),
                str(s.get("note", "")),
            )
            for s in raw.get("sub_objectives", []) or []
        )
        deps = tuple(
            Dependency(str(d.get("objective", "")), tuple(map(str, d.get("depends_on", []) or [])))
            for d in raw.get("dependencies", []) or []
        )
        role = Role(
            id=rid,
            name=str(raw.get("name", rid)),
            table=str(raw.get("table", "")),
            kind=str(raw.get("kind", "")),
            type=str(raw.get("type", "")),
            cardinality=_cardinality(raw.get("cardinality")),
            relation=str(raw.get("relation", "")),
            objectives=objectives,
            sub_objectives=subs,
            rights=r.texts_of(raw.get("rights"), "formula", f"{what} rights"),
            norms=r.texts_of(raw.get("norms"), "norm", f"{what} norms"),
            dependencies=deps,
            note=str(raw.get("note", "")),
            at=where(raw.get("id")),
        )
        if rid in roles:
            duplicate_roles.append(rid)
        roles[rid] = role

    return roles, duplicate_roles


def _groups(r: _Reader, data: dict) -> dict[str, Group]:
    """Role groups (the field players) and their norms."""
    return {
        str(g["id"]): Group(
            str(g["id"]),
            str(g.get("name", "")),
            str(g.get("table", "")),
            tuple(map(str, g.get("roles", []))),
            r.texts_of(g.get("norms"), "norm", f"group {g['id']} norms"),
            str(g.get("note", "")),
        )
        for g in data.get("groups", []) or []
        if isinstance(g, dict) and "id" in g
    }


def _scenes(r: _Reader, data: dict) -> tuple[dict[str, Scene], list[str]]:
    """Appendix C: each scene with its roles, results, landmarks, pattern and norms."""
    scenes: dict[str, Scene] = {}
    duplicate_scenes: list[str] = []
    for raw in data.get("scenes", []) or []:
        sid = str(r.need(raw, "id", "a scene"))
        what = f"scene {sid}"
        results = tuple(
            Result(
                str(x.get("id", "")),
                t,
                str(x.get("when", "")),
                r.sections.optional(sec.CorrespondsTo, x.get("corresponds_to"), f"{what} result corresponds_to"),
            )
            for x in raw.get("results", []) or []
            if (t := r.text(x.get("text"), "formula", f"{what} result {x.get('id')}")) is not None
        )
        landmarks = tuple(
            Landmark(str(x.get("id", "")), str(x.get("label", x.get("id", ""))), t, bool(x.get("always", False)))
            for x in raw.get("landmarks", []) or []
            if (t := r.text(x.get("text"), "formula", f"{what} landmark {x.get('id')}")) is not None
        )
        pattern = r.text(raw["pattern"], "pattern", f"{what} pattern") if raw.get("pattern") else None
        scene = Scene(
            id=sid,
            alias=str(raw.get("alias", "")),
            table=str(raw.get("table", "")),
            description=str(raw.get("description", "")),
            overview=r.sections.optional(sec.SceneOverview, raw.get("overview"), f"{what} overview"),
            roles=tuple(SceneRole(str(x.get("role", "")), str(x.get("count", ""))) for x in raw.get("roles", []) or []),
            bindings=str(raw.get("bindings", "")),
            results=results,
            landmarks=landmarks,
            pattern=pattern,
            pattern_source=str(raw.get("pattern_source", "")),
            norms=r.texts_of(raw.get("norms"), "norm", f"{what} norms"),
            norms_of_roles=tuple(map(str, raw.get("norms_of_roles", []) or [])),
            special=bool(raw.get("special", False)),
            example=r.sections.optional(sec.SceneExample, raw.get("example"), f"{what} example"),
            realises=r.sections.optional(sec.Realises, raw.get("realises"), f"{what} realises"),
            at=where(raw.get("id")),
        )
        if sid in scenes:
            duplicate_scenes.append(sid)
        scenes[sid] = scene

    return scenes, duplicate_scenes


def _library(r: _Reader, library: dict) -> tuple[tuple[LibraryNorm, ...], tuple[LibraryNorm, ...]]:
    """Appendix D: the game situations and the violations of the norm library, with their sanctions."""
    game_situations = tuple(
        LibraryNorm(str(g["id"]), t, name=str(g.get("name", g["id"])), note=str(g.get("note", "")))
        for g in library.get("game_situations", []) or []
        if (t := r.text(g.get("norm"), "norm", f"game situation {g.get('id')}")) is not None
    )
    violations = tuple(
        LibraryNorm(
            str(v["id"]),
            t,
            sanction=str(v.get("sanction", "")),
            form=v.get("form"),
            note=str(v.get("note", "")),
            count_rule=r.sections.optional(sec.CountRule, v.get("count_rule"), f"violation {v.get('id')} count_rule"),
        )
        for v in library.get("violations", []) or []
        if (t := r.text(v.get("norm"), "norm", f"violation {v.get('id')}")) is not None
    )
    return game_situations, violations


def _build(data: dict, file: str, problems: list[str]) -> Society:
    """The spec file's sections, each read by a small function (here or in sections.py) into frozen, typed parts."""
    parameters = _parameters(data.get("parameters", {}), file, problems)
    r = _Reader(file, parameters, problems)
    read = r.sections
    roles, duplicate_roles = _roles(r, data)
    groups = _groups(r, data)
    scenes, duplicate_scenes = _scenes(r, data)
    library = data.get("norm_library", {}) or {}
    game_situations, violations = _library(r, library)
    raw_ontology = data.get("ontology", {}) or {}
    raw_sets = data.get("sets", {}) or {}
    sets = read.sets(raw_sets)
    set_items = {name: r.texts_of(raw_sets[name], "formula", f"set {name}") for name in sets.members}
    _, analysis = read.listed(sec.NormAnalysis, data.get("norm_analysis"), "norm_analysis")
    example = read.one(sec.SocialContractExample, data.get("social_contract_example"), "social_contract_example")
    acts, act_types = _acts(read, data.get("acts", {}) or {})
    monitor_norms, timers = _monitor(r, data.get("monitor", {}) or {}, parameters, file, problems)
    _, tactics = read.listed(sec.Tactic, data.get("tactics"), "tactics")
    society = Society(
        rule_set=str(data.get("rule_set", Path(file).stem)),
        title=str(data.get("title", "")),
        description=str(data.get("description", "")),
        source=str(data.get("source", "")),
        file=file,
        extends=None,
        parameters=parameters,
        identifiers=read.one(sec.Identifiers, data.get("identifiers"), "identifiers"),
        coordination=read.one(sec.Coordination, data.get("coordination"), "coordination"),
        facilitation_roles=read.one(sec.FacilitationRoles, data.get("facilitation_roles"), "facilitation_roles"),
        stakeholders=read.one(sec.Stakeholders, data.get("stakeholders"), "stakeholders"),
        ontology=read.one(sec.Ontology, raw_ontology, "ontology"),
        axioms=r.texts_of(raw_ontology.get("axioms"), "formula", "ontology axioms"),
        sets=sets,
        set_items=set_items,
        roles=roles,
        groups=groups,
        dependency_graph=read.one(sec.DependencyGraph, data.get("dependency_graph"), "dependency_graph"),
        scenes=scenes,
        scene_role_letters={str(k): str(v) for k, v in (data.get("scene_role_letters", {}) or {}).items()},
        structures=read.one(sec.Structures, data.get("structures"), "structures"),
        role_evolution=read.one(sec.RoleEvolution, data.get("role_evolution"), "role_evolution"),
        formations=read.many(sec.Formation, data.get("formations"), "formations"),
        social_contract_example=example,
        social_contract_example_clauses=r.texts_of(list(example.clauses), "norm", "social contract example clauses"),
        interaction_contract_example=read.one(
            sec.InteractionContractExample, data.get("interaction_contract_example"), "interaction_contract_example"
        ),
        protocols=read.many(sec.Protocol, data.get("protocols"), "protocols"),
        norm_analysis=analysis,
        norm_analysis_norms={
            a.id: t for a in analysis if (t := r.text(a.norm, "norm", f"norm analysis {a.id}")) is not None
        },
        predicates=read.many(sec.Predicate, library.get("predicates"), "norm_library.predicates"),
        game_situations=game_situations,
        violations=violations,
        errata=read.many(sec.Erratum, data.get("errata"), "errata"),
        known_gaps=read.many(sec.KnownGap, data.get("known_gaps"), "known_gaps"),
        texts=r.texts,
        duplicates={"roles": duplicate_roles, "scenes": duplicate_scenes},
        acts=acts,
        act_types=act_types,
        tactics=tactics,
        gamecontroller=read.one(sec.GameController, data.get("gamecontroller"), "gamecontroller"),
        corrections=read.one(sec.Corrections, data.get("corrections"), "corrections"),
        game=read.one(sec.Game, data.get("game"), "game"),
        monitor_norms=monitor_norms,
        timers=timers,
    )
    if problems:
        raise SpecError(problems)
    return society


def _acts(read: sec.SpecSections, raw: dict) -> tuple[dict[str, ActSpec], dict[str, sec.ActType]]:
    """The event vocabulary: each act's arguments, predicate pattern, right and words; the argument types."""
    acts = {}
    for name, spec in (raw.get("list", {}) or {}).items():
        args = tuple(
            ArgSpec(str(a), str(t).rstrip("?"), str(t).endswith("?")) for a, t in (spec.get("args", {}) or {}).items()
        )
        acts[str(name)] = ActSpec(
            str(name),
            args,
            tuple(map(str, spec.get("pattern", []) or [])),
            str(spec.get("right", "")),
            str(spec.get("source", "")),
            dict(spec.get("conditions", {}) or {}),
            str(spec.get("words", "")),
        )
    types = raw.get("types", {}) or {}
    return acts, {str(name): read.one(sec.ActType, spec, f"acts.types.{name}") for name, spec in types.items()}


def _monitor(
    r: _Reader, raw: dict, parameters: dict[str, Parameter], file: str, problems: list[str]
) -> tuple[tuple[MonitoredNorm, ...], tuple[Timer, ...]]:
    """The norms the monitor checks beyond the roles' and scenes', and the timers of robot conditions."""
    norms = tuple(
        MonitoredNorm(str(m.get("id")), t, str(m.get("source", "")))
        for m in raw.get("norms", []) or []
        if (t := r.text(m.get("norm"), "norm", f"monitor norm {m.get('id')}")) is not None
    )
    timers: list[Timer] = []
    for spec in raw.get("timers", []) or []:
        ref = str(spec.get("after", "")).lstrip("$")
        if ref not in parameters:
            problems.append(f"{where(spec.get('after')) or file}: timer {spec.get('id')}: unknown parameter ${ref}")
            continue
        timers.append(
            Timer(
                str(spec["id"]),
                str(spec["start"]),
                str(spec["stop"]),
                parameters[ref].seconds,
                ref,
                str(spec.get("violation", "")),
                str(spec.get("penalty", "")),
                str(spec.get("source", "")),
            )
        )
    return norms, tuple(timers)


@lru_cache
def load_society(rule_set: str = "thesis") -> Society:
    path = SPEC_DIR / f"{rule_set}.yaml"
    if not path.exists():
        raise KeyError(rule_set)
    return load_path(path)
