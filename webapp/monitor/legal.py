"""Which acts a role may take: the GameController's "legal actions", computed by the server from the spec.

A role may record an act when the act's right is among its rights (Appendix B), or when a landmark or a norm
names the role as the act's actor (DONE(role, act) or OBLIGED(role, act)). The acts it owes now come first,
filled in from its active obligations."""

from __future__ import annotations

from functools import lru_cache

from webapp.monitor.rules import compiled_for
from webapp.monitor.state import Obligation
from webapp.society import language as lang
from webapp.society.spec import load_society
from webapp.society.vocabulary import SWITCH_ACTS


@lru_cache
def acts_of_roles(rule_set: str) -> dict[str, list[str]]:
    society = load_society(rule_set)
    compiled = compiled_for(rule_set)
    out: dict[str, set[str]] = {rid: set() for rid in society.roles}
    for rid, role in society.roles.items():
        rights = {p for t in role.rights for p in _preds(t.tree)}
        out[rid] |= {a for a, spec in society.acts.items() if spec.right and spec.right in rights}
    patterns = [p for s in compiled.scenes for mark in s.landmarks for p in mark.patterns]
    patterns += [a for r in compiled.rules for a in r.aims] + [r.trigger for r in compiled.rules if r.trigger]
    for p in patterns:
        if isinstance(p.actor, lang.Name):
            for rid in society.roles_of(p.actor.text) or ():
                out[rid].add(p.act)
    return {rid: sorted(acts - set(SWITCH_ACTS)) for rid, acts in out.items()}


def _preds(tree) -> list[str]:
    if isinstance(tree, lang.Name):
        return [tree.text]
    if isinstance(tree, lang.Atom):
        return [tree.pred]
    return []


def legal_acts(rule_set: str, role: str | None, owed: list[Obligation]) -> dict:
    """The acts open to an agent now: what it owes (its active obligations' missing acts, with the arguments
    their bindings fix), then what its role may do."""
    society = load_society(rule_set)
    acts = acts_of_roles(rule_set).get(role or "", [])
    suggestions, seen = [], set()
    for ob in owed:
        for m in ob.missing:
            if m.act not in society.acts or (m.act, tuple(sorted(m.args.items()))) in seen:
                continue  # one button per act, however many obligations ask for it
            seen.add((m.act, tuple(sorted(m.args.items()))))
            needed = [a.name for a in society.acts[m.act].args if not a.optional and a.name not in m.args]
            choosable = [n for n in needed if m.among.get(n)]
            if len(needed) == 1 and choosable:
                # one argument left, a role the norm names: a button for each agent who enacts it
                arg = needed[0]
                for agent in m.among[arg]:
                    args = {**m.args, arg: agent}
                    shown = ", ".join(args[n] for n in society.acts[m.act].pattern if n in args)
                    suggestions.append(
                        {"act": m.act, "obligation": ob, "args": args, "needs": [], "text": f"{m.act}({shown})"}
                    )
                continue
            suggestions.append({"act": m.act, "obligation": ob, "args": m.args, "text": m.text, "needs": needed})
    return {"role": role, "acts": [society.acts[a] for a in acts], "owed": suggestions}
