"""Which norms and landmarks of the spec the monitor can check, compiled once per rule set.

A norm IF DONE(x, φ) THEN OBLIGED(y, ψ [BEFORE δ]) is monitored when φ and ψ are acts of the vocabulary;
FORBIDDEN(y, ψ) when ψ is. Everything else (standing obligations, conditions on states no act records) is
listed in the coverage report with the reason, not silently dropped.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from functools import lru_cache

from webapp.monitor.game_rules import GameRules, compile_game
from webapp.monitor.matching import ActPattern, compile_formula
from webapp.society import language as lang
from webapp.society import patterns as pat
from webapp.society.spec import Society, Text, load_society

_BINDING = re.compile(r"(?:forall|exists)\s+([A-Za-z][A-Za-z0-9_]*)|([A-Za-z][A-Za-z0-9_]*)\s*=")
_DOMAIN = re.compile(r"(?:forall|exists)\s+([A-Za-z][A-Za-z0-9_]*)\s+in\s+([A-Za-z][A-Za-z0-9_-]*)")


@dataclass(frozen=True)
class Rule:
    id: str
    kind: str  # obligation | prohibition
    text: str
    source: str
    holder: object
    trigger: ActPattern | None
    aims: tuple[ActPattern, ...]
    deadline_seconds: float | None
    deadline_event: ActPattern | None
    deadline_text: str
    variables: frozenset[str]
    aim_variables: tuple[str, ...]
    domains: dict = field(default_factory=dict)


@dataclass(frozen=True)
class LandmarkRule:
    id: str
    label: str
    patterns: tuple[ActPattern, ...]
    unobservable: tuple[str, ...]
    always: bool


@dataclass(frozen=True)
class SceneRule:
    id: str
    pattern: object
    landmarks: tuple[LandmarkRule, ...]
    variables: frozenset[str]
    entries: frozenset[str]
    follows: tuple[str, ...]  # scenes this one follows (Figure 3.5 connections)
    domains: dict  # variable -> the roles its agent must enact (exists a1 in Attackers)
    assumed: frozenset[str]  # landmarks no act records: taken as reached (agents' internals, thesis 3.2.3)
    before: dict  # landmark -> every landmark the pattern puts before it


@dataclass(frozen=True)
class CountRule:
    """A violation whose sanction escalates with the team's count of it (Appendix D, Pushing): the decision at
    an escalating count must name the escalated sanction."""

    id: str
    violation: str
    act: str
    free: int
    every: int
    up_to: int | None
    per_half: bool
    escalated: str
    text: str
    source: str
    in_states: frozenset[str] = frozenset()  # counted only in these game states (none: in every state)

    def escalates(self, n: int) -> bool:
        return n >= self.free and (n - self.free) % self.every == 0 and (self.up_to is None or n <= self.up_to)


def compile_counts(society: Society) -> tuple[list[CountRule], list[dict]]:
    rules, coverage = [], []
    for v in society.violations:
        raw = v.count_rule
        if not raw:
            continue
        ident = f"{v.key}.count"
        if raw.every is None:
            coverage.append(
                {
                    "id": ident,
                    "text": raw.text,
                    "source": "Appendix D",
                    "monitored": False,
                    "why": "the count does not say what it changes",
                }
            )
            continue
        free = society.parameters[raw.free.lstrip("$")].value if isinstance(raw.free, str) else raw.free
        rules.append(
            CountRule(
                ident,
                v.id,
                raw.act or "decide-penalty",
                int(free),
                raw.every,
                raw.up_to,
                raw.per == "half",
                raw.escalated,
                raw.text,
                f"Appendix D, {v.id}",
                frozenset(raw.in_states),
            )
        )
        coverage.append(
            {
                "id": ident,
                "text": raw.text,
                "source": f"Appendix D, {v.id}",
                "monitored": True,
                "why": "",
            }
        )
    return rules, coverage


@dataclass
class MonitorRules:
    """The spec as the monitor reads it: the norms it checks, the scenes it follows, the game's rules."""

    game: GameRules
    rules: list[Rule] = field(default_factory=list)
    scenes: list[SceneRule] = field(default_factory=list)
    coverage: list[dict] = field(default_factory=list)
    permissions: list[dict] = field(default_factory=list)
    counts: list[CountRule] = field(default_factory=list)


def _norm_sources(society: Society):
    for role in society.roles.values():
        for i, n in enumerate(role.norms, 1):
            yield f"{role.id}.norms[{i}]", n, f"Table {role.table}"
    for group in society.groups.values():
        for i, n in enumerate(group.norms, 1):
            yield f"{group.id}.norms[{i}]", n, f"Table {group.table}"
    for scene in society.scenes.values():
        for i, n in enumerate(scene.norms, 1):
            yield f"{scene.id}.norms[{i}]", n, f"Table {scene.table}"
    for m in society.monitor_norms:
        yield m.id, m.norm, m.source


def _seconds(society: Society, node) -> float | None:
    node = lang.strip_brackets(node)
    if isinstance(node, lang.Duration):
        return node.seconds
    if isinstance(node, lang.Param) and node.name in society.parameters:
        return society.parameters[node.name].seconds
    return None


def _variables_in(node) -> set[str]:
    return {n.text for n in lang.walk(node) if isinstance(n, lang.Name)}


def pattern_names(p: ActPattern) -> set[str]:
    names = _variables_in(p.actor) if p.actor is not None else set()
    for arg in p.args:
        if arg is not None:
            names |= _variables_in(arg)
    return names


def compile_norm(society: Society, rid: str, text: Text, source: str) -> tuple[list[Rule], list[dict], list[dict]]:
    rules, coverage, permissions = [], [], []
    for n, (deontic, conditions, quantifiers) in enumerate(lang.deontics(text.tree)):
        ident = rid if n == 0 else f"{rid}.{n + 1}"
        qvars = frozenset(q[1] for q in quantifiers)
        why = None
        if deontic.kind == "P":
            permissions.append(
                {
                    "id": ident,
                    "text": text.text,
                    "source": source,
                    "holder": lang.semiformal(deontic.holder),
                    "form": lang.semiformal(deontic.form),
                    "conditional": bool(conditions),
                }
            )
            why = "a permission: shown, never violated"
        elif len(conditions) > 1:
            why = "nested conditions"
        aims = compile_formula(society, lang.strip_brackets(deontic.form), actor=deontic.holder)
        trigger = None
        if why is None and conditions:
            cond = compile_formula(society, conditions[0])
            if cond.unobservable or len(cond.patterns) != 1:
                missing = ", ".join(cond.unobservable) or "a single act"
                why = f"its condition is not one recorded act ({missing})"
            else:
                trigger = cond.patterns[0]
        if why is None and (aims.unobservable or not aims.patterns):
            why = (
                f"what it asks is not a recorded act ({', '.join(aims.unobservable) or lang.semiformal(deontic.form)})"
            )
        if why is None and deontic.kind == "O" and trigger is None:
            why = "a standing obligation with no act to trigger it (the monitor checks its triggered forms)"
        if why is None and deontic.kind == "F" and trigger is not None:
            why = "a prohibition armed by an act (not monitored yet)"
        deadline_seconds = deadline_event = None
        deadline_text = ""
        if why is None and deontic.deadline is not None:
            deadline_text = lang.semiformal(deontic.deadline)
            deadline_seconds = _seconds(society, deontic.deadline)
            if deadline_seconds is None:
                d = compile_formula(society, deontic.deadline, actor=lang.Name("Anyone"))
                if len(d.patterns) != 1 or d.unobservable:
                    why = f"its deadline is neither a time nor a recorded act ({deadline_text})"
                else:
                    deadline_event = d.patterns[0]
        coverage.append({"id": ident, "text": text.text, "source": source, "monitored": why is None, "why": why or ""})
        if why is not None:
            continue
        variables = qvars | frozenset(v for v in _variables_in(text.tree) if society.is_variable(v, qvars))
        aim_vars = tuple(sorted(set().union(*(pattern_names(a) for a in aims.patterns))))
        domains = {
            q[1]: frozenset(society.roles_of(q[2].text) or ())
            for q in quantifiers
            if isinstance(q[2], lang.Name) and society.roles_of(q[2].text)
        }
        rules.append(
            Rule(
                ident,
                "obligation" if deontic.kind == "O" else "prohibition",
                text.text,
                source,
                deontic.holder,
                trigger,
                tuple(aims.patterns),
                deadline_seconds,
                deadline_event,
                deadline_text,
                variables,
                aim_vars,
                domains,
            )
        )
    return rules, coverage, permissions


def _ancestors(pattern) -> dict[str, frozenset[str]]:
    edges = pat.order_edges(pattern)
    parents: dict[str, set[str]] = {}
    for a, b in edges:
        parents.setdefault(b, set()).add(a)
    out: dict[str, frozenset[str]] = {}

    def up(node: str, seen: set[str]) -> set[str]:
        for p in parents.get(node, ()):
            if p not in seen:
                seen.add(p)
                up(p, seen)
        return seen

    for node in {x for e in edges for x in e}:
        out[node] = frozenset(up(node, set()))
    return out


def _first_observable(pattern, assumed: frozenset[str]) -> set[str]:
    """The landmarks an instance can begin with: the pattern's first, past any that no act records."""
    first = set(pat.entries(pattern))
    edges = pat.order_edges(pattern)
    while first & assumed:
        skipped = first & assumed
        first = (first - skipped) | {b for a, b in edges if a in skipped}
    return first


def _scene_variables(bindings: str) -> set[str]:
    return {a or b for a, b in _BINDING.findall(bindings)}


def compile_scenes(society: Society) -> tuple[list[SceneRule], list[dict]]:
    connections: dict[str, list[str]] = {}
    for structure in society.structures.list:
        for source, target in structure.connections:
            connections.setdefault(target, []).append(source)
    out, coverage = [], []
    for scene in society.scenes.values():
        if scene.pattern is None:
            continue
        variables = frozenset(_scene_variables(scene.bindings))
        domains = {
            v: frozenset(society.roles_of(d) or ()) for v, d in _DOMAIN.findall(scene.bindings) if society.roles_of(d)
        }
        landmarks = []
        for mark in scene.landmarks:
            compiled = compile_formula(society, mark.text.tree)
            landmarks.append(
                LandmarkRule(mark.id, mark.label, tuple(compiled.patterns), tuple(compiled.unobservable), mark.always)
            )
            if compiled.unobservable:
                coverage.append(
                    {
                        "id": f"{scene.id}.{mark.id}",
                        "text": mark.text.text,
                        "source": f"Table {scene.table}",
                        "monitored": bool(compiled.patterns) or mark.always,
                        "why": (
                            "always holds"
                            if mark.always
                            else f"not recorded: {', '.join(compiled.unobservable)}"
                            + ("" if compiled.patterns else "; taken as reached")
                        ),
                    }
                )
        assumed = frozenset(mark.id for mark in landmarks if not mark.patterns)
        starts = _first_observable(scene.pattern.tree, assumed)
        out.append(
            SceneRule(
                scene.id,
                scene.pattern.tree,
                tuple(landmarks),
                variables,
                frozenset(starts),
                tuple(connections.get(scene.id, [])),
                domains,
                assumed,
                _ancestors(scene.pattern.tree),
            )
        )
    return out, coverage


@lru_cache
def compiled_for(rule_set: str) -> MonitorRules:
    return compile_society(load_society(rule_set))


def compile_society(society: Society) -> MonitorRules:
    out = MonitorRules(game=compile_game(society))
    seen: dict[str, str] = {}
    for rid, text, source in _norm_sources(society):
        key = lang.semiformal(text.tree)
        if key in seen:
            out.coverage.append(
                {
                    "id": rid,
                    "text": text.text,
                    "source": source,
                    "monitored": False,
                    "why": f"the same norm as {seen[key]}",
                }
            )
            continue
        seen[key] = rid
        rules, coverage, permissions = compile_norm(society, rid, text, source)
        out.rules += rules
        out.coverage += coverage
        out.permissions += permissions
    out.scenes, scene_coverage = compile_scenes(society)
    out.coverage += scene_coverage
    out.counts, count_coverage = compile_counts(society)
    out.coverage += count_coverage
    out.coverage += library_coverage(society, out.counts)
    return out


def library_coverage(society: Society, counts: list[CountRule]) -> list[dict]:
    """The norm library's entries (Appendix D) with what the monitor does of each. Their conditions are the robots'
    play (a push, a hand on the ball, where the ball went), which no act records; the monitor judges a violation
    where something recorded stands for it: a count of the decisions, or a timer of a robot's condition."""
    counted = {c.violation for c in counts}
    timed: dict[str, list[str]] = {}
    for timer in society.timers:
        timed.setdefault(timer.violation, []).append(timer.id)
    rows = []
    for v in society.violations:
        by = ([f"the count of its decisions ({v.key}.count)"] if v.id in counted else []) + [
            f"the timer {t}" for t in timed.get(v.id, [])
        ]
        rows.append(
            {
                "id": f"norm_library.{v.key}",
                "text": v.norm.text,
                "source": f"Appendix D, {v.id}",
                "monitored": bool(by),
                "why": "judged by " + " and ".join(by)
                if by
                else "its condition is the robots' play, which no act records: the h-ref's decision of it is "
                "judged by the penalty norms and scenes",
            }
        )
    for g in society.game_situations:
        rows.append(
            {
                "id": f"norm_library.{g.id}",
                "text": g.norm.text,
                "source": f"Appendix D, {g.id}",
                "monitored": False,
                "why": "its condition (where the ball is, who touched it) no act records: the h-ref tells the "
                "situation with an inform, which the scenes follow",
            }
        )
    return rows
