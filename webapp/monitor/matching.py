"""Landmarks and norms read as patterns over events.

A formula such as DONE(h-ref, request(h-ref, a-ref, apply-penalty(b, P))) becomes an ActPattern: the act
`request`, an actor that enacts h-ref, a receiver that enacts a-ref, and a content that is apply-penalty of
whatever b and P are bound to. Matching an event against a pattern extends a set of bindings, or fails.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any, TypeVar

from webapp import agents as agent_keys
from webapp.society import language as lang
from webapp.society.spec import Society

E = TypeVar("E")  # an event, as a part of the monitor reads it

WILD = (lang.Bracket, lang.Bound, lang.Duration, lang.Param, lang.Number)


@dataclass(frozen=True)
class ActPattern:
    actor: Any  # a term: a role, a role set, a variable or an agent key
    act: str
    args: tuple  # pattern terms in the order of the act's `pattern`; None where the formula gives none
    conditions: tuple = ()  # (argument, value) from [X] = value next to the DONE
    text: str = ""


@dataclass
class FormulaPatterns:
    patterns: list[ActPattern] = field(default_factory=list)
    unobservable: list[str] = field(default_factory=list)  # conjuncts no act records, as text


def compile_formula(society: Society, formula, actor=None) -> FormulaPatterns:
    """The observable conjuncts of a formula: DONE(x, act(...)) and, for a holder, act(...) itself."""
    out = FormulaPatterns()
    conditions: list[tuple[object, object]] = []
    items = list(formula.items) if isinstance(formula, lang.And) else [formula]
    for item in items:
        item = lang.strip_brackets(item) if not isinstance(item, lang.Compare) else item
        if isinstance(item, lang.Compare) and isinstance(item.left, lang.Bracket):
            conditions.append((item.left.inner, item.right))
            continue
        if isinstance(item, lang.Done):
            inner = lang.strip_brackets(item.form)
            pattern = _atom_pattern(society, item.agent, inner)
        elif isinstance(item, lang.Atom) and actor is not None:
            pattern = _atom_pattern(society, actor, item)
        elif isinstance(item, lang.Name) and actor is not None and item.text in society.acts:
            pattern = _atom_pattern(society, actor, lang.Atom(item.text, ()))
        else:
            pattern = None
        if pattern is None:
            out.unobservable.append(lang.semiformal(item))
        else:
            out.patterns.append(pattern)
    for target, value in conditions:
        name = target.text if isinstance(target, lang.Name) else lang.semiformal(target)
        for i, p in enumerate(out.patterns):
            arg = society.acts[p.act].conditions.get(name)
            if arg:
                expected = {"true": True, "false": False}.get(getattr(value, "text", ""), getattr(value, "text", None))
                out.patterns[i] = ActPattern(p.actor, p.act, p.args, (*p.conditions, (arg, expected)), p.text)
                break
        else:
            out.unobservable.append(f"[{name}] = {lang.semiformal(value)}")
    return out


def _atom_pattern(society: Society, agent, atom) -> ActPattern | None:
    if isinstance(atom, lang.Name):
        atom = lang.Atom(atom.text, ())
    if not isinstance(atom, lang.Atom) or atom.pred not in society.acts:
        return None
    spec = society.acts[atom.pred]
    args = list(atom.args)
    n = len(spec.pattern)
    if len(args) == n + 1:
        args = args[1:]  # the tables repeat the actor as the first argument: decide-penalty(h-ref, b, ...)
    if len(args) > n:
        return None
    args += [None] * (n - len(args))
    text = lang.semiformal(lang.Done(agent, atom))
    return ActPattern(agent, atom.pred, tuple(args), (), text)


QUOTED = re.compile(r"'[^'\n]*'")  # the grammar's single-quoted STRING


@lru_cache(maxsize=4096)
def parsed(value: str):
    if QUOTED.fullmatch(value):
        return lang.Str(value[1:-1])  # a quoted text (a coach message, a state): what the parser would make of it
    try:
        return lang.parse_formula(value)
    except lang.NormSyntaxError:
        return lang.Str(value)


def _value_text(term) -> str:
    if isinstance(term, (lang.Name,)):
        return term.text
    if isinstance(term, lang.Str):
        return term.text
    return lang.semiformal(term)


@dataclass(frozen=True, slots=True)
class EventPlan:
    """What an event of one abstract shape could be, under one set of contracts, for each part of the monitor:
    worked out once per shape, since none of it depends on when the event happens or on what came before."""

    game: tuple  # the game's steps: what it changes in the clock, the penalties, the requests and the timers
    fits: frozenset[int]  # the norms' aims and deadline events it could be an instance of, by identity
    triggers: tuple  # the norms it triggers: (rule, bindings, key, holders), with tokens for opaque values
    scenes: tuple  # the scenes and conjuncts it could be an instance of, and how it begins one: (scene, entries, start)
    about: frozenset[str]  # the agents it is about, in its arguments (never an opaque value)


class Matcher:
    """Matches events against patterns, reading roles through the contracts in force."""

    def __init__(self, society: Society):
        self.society = society
        self.constants = society.constants
        self.roles = set(society.roles)
        self.role_sets = dict(society.role_sets)
        self.groups = set(society.groups)
        self._members = {n: frozenset(society.roles_of(n) or ()) for n in list(self.role_sets) + list(self.groups)}
        self._static_var: dict[str, bool] = {}
        self._types = {name: spec.pattern_types for name, spec in society.acts.items()}
        self._memo: dict[tuple, tuple] = {}
        # an event's actor, act and arguments -> the number of its abstract shape, the tokens both ways, and its
        # plan under the contracts it met last
        self._shapes: dict[tuple, list] = {}
        self._known: list | None = None  # the entry of the event matched last
        self._abstracts: dict[tuple, int] = {}  # the shape with opaque values as tokens, as a small number
        self._plans: dict[int, tuple[Mapping[str, str], EventPlan]] = {}  # abstract shape -> (contracts, plan)
        self._words: frozenset[str] | None = None  # set by `learn`; until then every value stands for itself
        self._forward: dict[str, str] = {}
        self._back: dict[str, str] = {}
        self._event: object = None
        self._event_key: int | None = None

    def types(self, act: str) -> tuple:
        return self._types[act]

    def is_placeholder(self, term, bindings: Mapping[str, str], variables: frozenset[str]) -> bool:
        """Whether a pattern term names no one value under the bindings: a role, a set, an unbound variable, a
        duration, or a formula with one of them inside."""
        for node in lang.walk(term):
            if isinstance(node, WILD):
                return True
            if (
                isinstance(node, lang.Name)
                and node.text not in bindings
                and (node.text in self.roles or node.text in self._members or self.is_var(node.text, variables))
            ):
                return True
        return False

    def enacting(self, name: str, roles: Mapping[str, str]) -> list[str]:
        """The agents who enact a role, or a role of a set or group, under the contracts."""
        wanted = {name} if name in self.roles else self._members.get(name)
        return sorted((a for a, r in roles.items() if r in wanted), key=agent_keys.order) if wanted else []

    def is_var(self, name: str, variables: frozenset[str]) -> bool:
        if name in variables:
            return self.society.is_variable(name, variables)
        static = self._static_var.get(name)
        if static is None:
            static = self._static_var[name] = self.society.is_variable(name)
        return static

    def agent(
        self,
        term,
        key: str,
        roles: Mapping[str, str],
        bindings: dict,
        variables: frozenset[str],
        domains: Mapping[str, frozenset[str]] | None = None,
    ) -> bool:
        if not isinstance(term, lang.Name):
            return True
        name = term.text
        if name in self.roles:
            return roles.get(key) == name
        if name in self._members:
            return roles.get(key) in self._members[name]
        if self.is_var(name, variables):
            bound = bindings.get(name)
            if bound is not None and bound in self._members:
                # bound to a set (the GC-op informs "Robots"): any member acts for it
                return roles.get(key) in self._members[bound]
            if domains and name in domains and roles.get(key) not in domains[name]:
                return False  # exists a1 in Attackers: a1 must enact attacker
            return self._bind(bindings, name, key)
        return key == name

    def _bind(self, bindings: dict, name: str, value: str) -> bool:
        if name in bindings:
            return bindings[name] == value
        bindings[name] = value
        return True

    def value(
        self, term, value, arg_type: str, roles: Mapping[str, str], bindings: dict, variables: frozenset[str]
    ) -> bool:
        if term is None or isinstance(term, WILD):
            return True
        if value is None:
            return isinstance(term, lang.Name) and self.is_var(term.text, variables) and term.text not in bindings
        if isinstance(term, lang.SetOf):
            return any(self.value(item, value, arg_type, roles, dict(bindings), variables) for item in term.items)
        if arg_type == "formula" and isinstance(value, str):
            return self.term(term, parsed(value), roles, bindings, variables)
        if isinstance(term, lang.Atom):
            return True  # a predicate where the act records a plain value: the value stands for it
        return self.term(
            term,
            lang.Name(str(value)) if not isinstance(value, bool) else lang.Name(str(value).lower()),
            roles,
            bindings,
            variables,
        )

    def term(self, pattern, value, roles: Mapping[str, str], bindings: dict, variables: frozenset[str]) -> bool:
        pattern = lang.strip_brackets(pattern)
        if isinstance(pattern, WILD):
            return True
        if isinstance(pattern, lang.SetOf):
            return any(self.term(i, value, roles, dict(bindings), variables) for i in pattern.items)
        if isinstance(pattern, lang.Name):
            name = pattern.text
            text = _value_text(value)
            if name in self.roles:
                return text == name or roles.get(text) == name
            if name in self._members:
                if text == name:
                    return True  # the set itself: said to all of them
                if roles.get(text) not in self._members[name]:
                    return False
                # a member where the norm names the set (decide-penalty(Robots, ...)): the norm is about that one,
                # so the set name binds to it like a variable, and the obligation names the robot, not the set
                return self._bind(bindings, name, text)
            if self.is_var(name, variables):
                return self._bind(bindings, name, text)
            return text == name
        if isinstance(pattern, lang.Str):
            return _value_text(value) == pattern.text
        if isinstance(pattern, lang.Atom):
            if not isinstance(value, lang.Atom) or value.pred != pattern.pred or len(value.args) != len(pattern.args):
                return False
            return all(
                self.term(p, v, roles, bindings, variables) for p, v in zip(pattern.args, value.args, strict=False)
            )
        return lang.semiformal(pattern) == _value_text(value)

    def match(
        self,
        pattern: ActPattern,
        event,
        roles: Mapping[str, str],
        bindings: Mapping[str, str],
        variables: frozenset[str],
        domains: Mapping[str, frozenset[str]] | None = None,
    ) -> dict | None:
        """The bindings extended by this event, or None when the event is not an instance of the pattern.

        A pure function of the pattern, the event's actor and arguments, the contracts and the bindings: its
        answers are remembered, since a match repeats the same acts by the same agents over and over. The
        contracts are told apart by identity (the monitor makes a new mapping for every change of roles)."""
        if event.act != pattern.act:
            return None
        if (self._event_key if event is self._event else self.shape(event)) is None:
            return self._match(pattern, event, roles, bindings, variables, domains)
        # Values no pattern names (a coach message's text) stand for themselves only: the answer for one is the
        # answer for any other in the same places, so they are remembered as tokens and put back after.
        forward, back = self._forward, self._back
        words = self._words
        if not bindings:
            items: tuple = ()
        elif not forward and words is not None and words.issuperset(bindings.values()):
            items = tuple(bindings.items())  # bindings of words only, and no opaque value in the event: as they are
        else:
            listed = []
            for k, v in bindings.items():
                token = forward.get(v)
                if token is None and words is not None and v not in words and "\x00" not in v:
                    if back is self._back:
                        forward, back = dict(forward), dict(back)
                    token = forward[v] = f"\x01{len(back)}"
                    back[token] = v
                listed.append((k, token if token is not None else v))
            items = tuple(listed)
        key = (id(pattern), self._event_key, id(roles), items, domains is None)
        known = self._memo.get(key)
        if known is not None and known[0] is pattern and known[1] is roles:
            found = known[2]
            if found is None or not back:
                return found  # answers are read, never changed, so a remembered one is handed out as it is
            return {k: back.get(v, v) for k, v in found.items()}
        found = self._match(pattern, event, roles, bindings, variables, domains)
        if len(self._memo) >= 200_000:
            self._memo.clear()
            self._plans.clear()
            self._shapes.clear()
            self._abstracts.clear()
            self._event = None
        self._memo[key] = (
            pattern,
            roles,
            {k: forward.get(v, v) for k, v in found.items()} if found is not None and forward else found,
        )
        return found

    def could_match(self, pattern: ActPattern, event, roles: Mapping[str, str], variables: frozenset[str]) -> bool:
        """Whether the event is an instance of the pattern under some bindings: matching with no bindings (and
        no domains) only ever accepts more than matching with them."""
        return self.match(pattern, event, roles, {}, variables, None) is not None

    def plan(self, event: E, roles: Mapping[str, str], make: Callable[[E, Mapping[str, str]], EventPlan]) -> EventPlan:
        """The event's plan (`make` works it out), remembered for every event of the same abstract shape under
        the same contracts: what an event could match does not depend on when it happens, and a plan written
        with the event's tokens for its opaque values (`tokens`) holds for every event that differs only in them
        (every coach message's text). Contracts change rarely in a match, so each concrete shape also keeps the
        plan it was handed last, with the contracts it holds under, and is answered without a second lookup."""
        if event is not self._event:
            self.shape(event)
        known = self._known
        if known is None:
            return make(event, roles)
        if known[3] is roles:
            return known[4]
        key = known[0]
        kept = self._plans.get(key)
        if kept is not None and kept[0] is roles:
            plan = kept[1]
        else:
            if len(self._plans) >= 100_000:
                self._plans.clear()
            plan = make(event, roles)
            self._plans[key] = (roles, plan)
        known[3], known[4] = roles, plan
        return plan

    def tokens(self, event) -> tuple[dict[str, str], dict[str, str]]:
        """The event's opaque values and the tokens they stand for, both ways: an answer with tokens for them is
        the answer for every event of the same abstract shape."""
        if event is not self._event:
            self.shape(event)
        return self._forward, self._back

    def shape(self, event) -> int | None:
        """The number of the event's abstract shape (actor, act and arguments, opaque values as tokens), or None
        for an event with an argument that is a list, which no plan or remembered match covers."""
        if event is not self._event:
            self._event = event
            shape = (event.actor, event.act, tuple(event.args.items()))
            try:
                known = self._shapes.get(shape)
            except TypeError:
                self._known = self._event_key = None
                return None
            if known is None:
                key, forward, back = self._abstract(event)
                # [number, tokens forward, tokens back, contracts, plan under them]
                known = [key, forward, back, None, None]
                if not forward:
                    self._shapes[shape] = known  # one with opaque values (a message's text) is hardly met again
            self._known = known
            self._event_key, self._forward, self._back = known[0], known[1], known[2]
        return self._event_key

    def learn(self, patterns, agents, named: Iterable[str] = ()) -> None:
        """The names the patterns and the match use, and those other parts of a plan read (`named`): any other
        value is opaque to matching."""
        words = set(self.constants) | self.roles | set(self._members) | set(self.society.outside) | set(agents)
        words |= set(named)
        for p in patterns:
            for node in [p.actor, *p.args, *(v for _, v in p.conditions)]:
                if node is not None and not isinstance(node, (str, bool)):
                    words |= {n.text for n in lang.walk(node) if isinstance(n, (lang.Name, lang.Str))}
                elif isinstance(node, str):
                    words.add(node)
        self._words = frozenset(words)
        self._shapes.clear()  # what is opaque has changed
        self._plans.clear()
        self._event = None

    def _opaque(self, value) -> bool:
        return self._words is not None and isinstance(value, str) and value not in self._words and "\x00" not in value

    def _abstract(self, event) -> tuple[int, dict[str, str], dict[str, str]]:
        """The event with its opaque values as tokens: its number, and the tokens both ways."""
        words = self._words
        args = event.args
        forward: dict[str, str] = {}
        items = []
        compound = None
        for k, v in args.items():
            if isinstance(v, str) and words is not None and "(" not in v:
                quoted = len(v) > 1 and v[0] == "'" == v[-1] and "'" not in v[1:-1]
                plain = v[1:-1] if quoted else v
                if (quoted or v not in words) and self._opaque(plain):
                    if compound is None:
                        compound = [c for c in args.values() if isinstance(c, str) and "(" in c]
                    if not any(plain in c for c in compound):
                        token = forward.setdefault(plain, f"\x00{len(forward)}")
                        v = token if plain is v else f"'{token}'"
            items.append((k, v))
        key = self._abstracts.setdefault((event.actor, event.act, tuple(items)), len(self._abstracts))
        return key, forward, {t: v for v, t in forward.items()}

    def _match(
        self,
        pattern: ActPattern,
        event,
        roles: Mapping[str, str],
        bindings: Mapping[str, str],
        variables: frozenset[str],
        domains: Mapping[str, frozenset[str]] | None = None,
    ) -> dict | None:
        found = dict(bindings)
        if not self.agent(pattern.actor, event.actor, roles, found, variables, domains):
            return None
        args = event.args
        for (name, arg_type), term in zip(self._types[event.act], pattern.args, strict=False):
            if term is not None and not self.value(term, args.get(name), arg_type, roles, found, variables):
                return None
        for arg, expected in pattern.conditions:
            if event.args.get(arg) != expected:
                return None
        return found

    def holders(
        self, term, roles: Mapping[str, str], bindings: Mapping[str, str], variables: frozenset[str]
    ) -> list[str]:
        """The agents that hold a norm whose holder is `term`, through the contracts in force."""
        if not isinstance(term, lang.Name):
            return []
        name = term.text
        if name in self.society.roles or name in self.society.role_sets or name in self.society.groups:
            allowed = self.society.roles_of(name) or set()
            return sorted((a for a, r in roles.items() if r in allowed), key=agent_keys.order)
        if name in bindings:
            return [bindings[name]]
        if self.is_var(name, variables) and not agent_keys.is_key(name):
            return []
        return [name]
