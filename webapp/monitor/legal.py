"""Which acts a role may take: the GameController's "legal actions", computed by the server from the spec.

A role may record an act when the act's right is among its rights (Appendix B), or when a landmark or a norm
names the role as the act's actor (DONE(role, act) or OBLIGED(role, act)). The acts it owes now come first,
filled in from its active obligations."""

from __future__ import annotations

from functools import lru_cache

from webapp.monitor.rules import compiled_for
from webapp.society import language as lang
from webapp.society.spec import load_society


@lru_cache
def acts_of_roles(rule_set: str) -> dict[str, list[str]]:
    society = load_society(rule_set)
    compiled = compiled_for(rule_set)
    out: dict[str, set[str]] = {rid: set() for rid in society.roles}
    for rid, role in society.roles.items():
        rights = {p for t in role.rights for p in _preds(t.tree)}
        out[rid] |= {a for a, spec in society.acts.items() if spec.right and spec.right in rights}
    patterns = [p for s in compiled.scenes for l in s.landmarks for p in l.patterns]
    patterns += [a for r in compiled.rules for a in r.aims] + [r.trigger for r in compiled.rules if r.trigger]
    for p in patterns:
        if isinstance(p.actor, lang.Name):
            for rid in society.roles_of(p.actor.text) or ():
                out[rid].add(p.act)
    internal = {"switch-role", "swap-roles"}
    return {rid: sorted(acts - internal) for rid, acts in out.items()}


def _preds(tree) -> list[str]:
    if isinstance(tree, lang.Name):
        return [tree.text]
    if isinstance(tree, lang.Atom):
        return [tree.pred]
    return []


def legal_acts(rule_set: str, role: str | None, owed: list[dict]) -> dict:
    """The acts open to an agent now: what it owes (from its active obligations), then what its role may do."""
    society = load_society(rule_set)
    acts = acts_of_roles(rule_set).get(role or "", [])
    suggestions = []
    for ob in owed:
        for aim in ob["missing"]:
            tree = lang.parse_formula(aim)
            if isinstance(tree, lang.Done) and isinstance(tree.form, lang.Atom) and tree.form.pred in society.acts:
                suggestions.append({"act": tree.form.pred, "obligation": ob, "args": _prefill(society, tree.form, ob["bindings"])})
    return {"role": role, "acts": [society.acts[a] for a in acts], "owed": suggestions}


def _prefill(society, atom, bindings: dict) -> dict:
    spec = society.acts[atom.pred]
    args = list(atom.args)
    if len(args) == len(spec.pattern) + 1:
        args = args[1:]
    out = {}
    for name, term in zip(spec.pattern, args):
        if spec.arg(name) is None:
            continue
        if isinstance(term, lang.Name):
            out[name] = bindings.get(term.text, term.text if not term.is_variable else "")
        elif isinstance(term, lang.Str):
            out[name] = term.text
        elif isinstance(term, lang.Atom):
            out[name] = lang.semiformal(lang.substitute(term, bindings))
    return {k: v for k, v in out.items() if v}
