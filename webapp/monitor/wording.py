"""The monitor's words for its norms: what a rule asks with its bindings (aims, the acts they owe, its trigger),
the sentence an obligation reads as, an event as text, a clock time. The bookkeeping (webapp.monitor.norms) keeps
instances; this module only writes them out."""

from __future__ import annotations

import string
from collections.abc import Mapping, Sequence

from webapp.monitor import state as out
from webapp.monitor.matching import WILD, ActPattern, Matcher
from webapp.monitor.rules import Rule
from webapp.society import language as lang


def rule_texts(
    matcher: Matcher, rule: Rule, bindings: Mapping[str, str], roles: Mapping[str, str] | None
) -> tuple[list[str], list[out.OwedAct], str]:
    """What a rule asks with these bindings, in words: its aims, the acts they owe, and its trigger."""
    return (
        [lang.semiformal(lang.Done(bound_term(a.actor, bindings), aim_tree(a, bindings))) for a in rule.aims],
        [owed_act(matcher, a, bindings, rule.variables, roles or {}) for a in rule.aims],
        lang.semiformal(bound_term(trigger_tree(rule), bindings)),
    )


def filled_texts(
    matcher: Matcher, rule: Rule, bindings: Mapping[str, str], roles: Mapping[str, str] | None, texts: dict
) -> tuple[list[str], list[out.OwedAct], str]:
    """`rule_texts`, written once per rule, bound names and contracts with a slot for each value, then filled in.

    Most bindings are met once (every coach message has its own text), and writing the texts takes far longer
    than filling slots. A bound name is printed as its text and the words of an act only respace them, so a value
    in its slot reads as it would have been written, for a value with no runs of spaces and no edges of space.
    Any other value, or words that format their arguments, are written out directly."""
    if not (all(_slot_safe(v) for v in bindings.values()) and _plain_words(matcher, rule, texts)):
        return rule_texts(matcher, rule, bindings, roles)
    slots = {k: f"\x02{k}\x03" for k in bindings}
    key = ("slots", id(rule), tuple(slots), id(roles))
    known = texts.get(key)
    if known is None or known[0] is not rule or known[1] is not roles:
        known = texts[key] = (rule, roles, *rule_texts(matcher, rule, slots, roles))
    _, _, aims, owed, described = known
    pairs = [(slots[k], v) for k, v in bindings.items()]

    def fill(text: str) -> str:
        for slot, value in pairs:
            text = text.replace(slot, value)
        return text

    return (
        [fill(a) for a in aims],
        [
            out.OwedAct(
                act=o.act,
                actor=fill(o.actor),
                args={k: fill(v) for k, v in o.args.items()},
                among=o.among,
                text=fill(o.text),
                words=fill(o.words),
            )
            for o in owed
        ],
        fill(described),
    )


def _slot_safe(value: str) -> bool:
    return bool(value) and "\x02" not in value and "\x03" not in value and " ".join(value.split()) == value


def _plain_words(matcher: Matcher, rule: Rule, texts: dict) -> bool:
    """Whether the words of every act the rule asks name their arguments plainly ({robot}, not {robot!r})."""
    for aim in rule.aims:
        key = ("plain words", aim.act)
        known = texts.get(key)
        if known is None:
            spec = matcher.society.acts.get(aim.act)
            fields = list(string.Formatter().parse(spec.words)) if spec is not None and spec.words else []
            known = texts[key] = all(not fmt and conv is None for _, _, fmt, conv in fields)
        if not known:
            return False
    return True


def bound_term(term, bindings: Mapping[str, str]):
    return lang.substitute(term, dict(bindings)) if term is not None else None


def owed_act(
    matcher: Matcher,
    pattern: ActPattern,
    bindings: Mapping[str, str],
    variables: frozenset[str],
    roles: Mapping[str, str],
) -> out.OwedAct:
    """The act a pattern asks for with what the bindings fix: agents and values, never a placeholder. Where it
    names a role (request(h-ref, a-ref, ...)), the agents who enact that role are the choices."""
    args: dict[str, str] = {}
    among: dict[str, list[str]] = {}
    shown = []
    for (name, _type), term in zip(matcher.types(pattern.act), pattern.args, strict=False):
        if term is None or isinstance(term, WILD):
            continue
        filled = bound_term(term, bindings)
        shown.append(lang.semiformal(filled))
        if not matcher.is_placeholder(term, bindings, variables):
            args[name] = filled.text if isinstance(filled, (lang.Name, lang.Str)) else lang.semiformal(filled)
        elif isinstance(term, lang.Name) and (agents := matcher.enacting(term.text, roles)):
            among[name] = agents
    actor = bound_term(pattern.actor, bindings)
    actor_text = lang.semiformal(actor) if actor is not None else ""
    spec = matcher.society.acts.get(pattern.act)
    words = ""
    if spec is not None and spec.words:
        words = filled_words(
            spec.words, {a.name: args.get(a.name) or " or ".join(among.get(a.name, [])) for a in spec.args}
        )
    return out.OwedAct(
        act=pattern.act,
        actor=actor_text,
        args=args,
        among=among,
        text=f"{pattern.act}({', '.join(shown)})",
        words=words or f"{pattern.act}({', '.join(shown)})",
    )


def filled_words(template: str, values: Mapping[str, object]) -> str:
    """An act's words (the spec's `words`) with its arguments; a missing one is left blank."""
    return " ".join(template.format_map(_Blank({k: "" if v is None else v for k, v in values.items()})).split())


class _Blank(dict):
    def __missing__(self, key: str) -> str:
        return ""


def clock_text(seconds: float) -> str:
    m, s = divmod(max(0.0, seconds), 60)
    return f"{int(m)}:{s:04.1f}"


def sentence(holders: Sequence[str], kind: str, owed: list[out.OwedAct], deadline: float | None, status: str) -> str:
    who = " or ".join(holders) or "nobody"
    what = " and ".join(o.words for o in owed) or "nothing more"
    if kind == "prohibition":
        return f"{who} must not {what}"
    when = f" by {clock_text(deadline)}" if deadline is not None else ""
    verb = {"fulfilled": "did", "violated": "had to"}.get(status, "must")
    return f"{who} {verb} {what}{when}"


def ordinal(n: int) -> str:
    return f"{n}{'th' if 10 <= n % 100 <= 20 else {1: 'st', 2: 'nd', 3: 'rd'}.get(n % 10, 'th')}"


def trigger_tree(rule: Rule):
    p = rule.trigger
    return (
        lang.Done(p.actor, lang.Atom(p.act, tuple(a for a in p.args if a is not None)))
        if p is not None
        else lang.Name("")
    )


def aim_tree(pattern: ActPattern, bindings: Mapping[str, str]):
    return lang.Atom(pattern.act, tuple(bound_term(a, bindings) for a in pattern.args if a is not None))


def event_text(event) -> str:
    return act_text(event.act, event.actor, event.args)


def act_text(act: str, actor: str, args: Mapping[str, object]) -> str:
    """An act as the record writes it: decide-penalty(h1, b3, Pushing, standardRemovalPenalty)."""
    shown = ", ".join(str(v) for v in args.values())
    return f"{act}({actor}{', ' if shown else ''}{shown})"
