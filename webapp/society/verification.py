"""Verification of the society design (thesis 3.5.1, plus the design checks OperettA makes).

Each rule is a small function yielding findings. A finding the spec lists under `known_gaps` (a gap the thesis
itself admits or shows) is a warning carrying that source; any other problem is an error. Nothing is hidden:
a listed gap that verification no longer finds is reported too.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Callable, Iterator
from dataclasses import asdict, dataclass, fields

from webapp import agents as agent_keys
from webapp.society import language as lang
from webapp.society.spec import READ_BY_CODE, Society, Text

ERROR, WARNING, INFO = "error", "warning", "info"


@dataclass
class Finding:
    rule: str
    subject: str
    message: str
    source: str  # where to look: a thesis table or section, or a spec position
    severity: str = ERROR
    admitted_by: str = ""

    def as_dict(self) -> dict:
        return asdict(self)


RULES: dict[str, tuple[str, Callable[[Society], Iterator[Finding]]]] = {}


def rule(rule_id: str, title: str):
    def register(fn):
        RULES[rule_id] = (title, fn)
        return fn

    return register


# ------------------------------------------------------------------------------------------- helpers


def stems(word: str) -> set[str]:
    w = word.lower()
    out = {w}
    if w.endswith("ied"):
        out.add(w[:-3] + "y")
    elif w.endswith("ed"):
        out |= {w[:-2], w[:-1]}
    return out


def same_predicate(a: str, b: str) -> bool:
    """decided-penalty ~ decide-penalty, messaged-tactics ~ message-tactics: the same act in another tense."""
    pa, pb = a.split("-"), b.split("-")
    return len(pa) == len(pb) and all(stems(x) & stems(y) for x, y in zip(pa, pb, strict=False))


def top_predicates(tree) -> list[str]:
    """Predicates of a formula that are not arguments of other predicates (names count as 0-ary ones)."""
    found: list[str] = []

    def go(node):
        if isinstance(node, lang.Atom):
            found.append(node.pred)
        elif isinstance(node, lang.Name):
            found.append(node.text)
        elif isinstance(node, lang.Done):
            go(node.form)
        elif isinstance(node, lang.Quantified):
            go(node.body)
        else:
            for child in lang.children(node):
                go(child)

    go(tree)
    return found


def unwrap_handle(tree):
    """handle(penalty-decision(...)) is the objective of handling that scene: look inside."""
    if isinstance(tree, lang.Atom) and tree.pred == "handle" and tree.args:
        return tree.args[0]
    return tree


def achieved(tree) -> list[str]:
    """The predicates a result's DONE expressions achieve."""
    return [top_predicates(n.form)[0] for n in lang.walk(tree) if isinstance(n, lang.Done) and top_predicates(n.form)]


def scene_roles(society: Society, scene) -> set[str]:
    names = [r.role for r in scene.roles] + list(scene.overview.roles if scene.overview else ())
    out: set[str] = set()
    for name in names:
        out |= society.roles_of(str(name)) or set()
    return out


def role_items(role) -> list[tuple[str, str]]:
    """(predicate, label) of the role's objectives and sub-objectives."""
    items = [(p, f"{o.id}") for o in role.objectives for p in top_predicates(unwrap_handle(o.text.tree))]
    for sub in role.sub_objectives:
        for text in sub.items:
            items += [(p, sub.id) for p in top_predicates(text.tree)]
    return items


# ------------------------------------------------------------------------------------------- OM 1-4 (3.5.1)


@rule("om1-scene-roles-exist", "OM property 1: the roles of every scene exist")
def _om1(society: Society):
    for scene in society.scenes.values():
        names = [r.role for r in scene.roles] + list(scene.overview.roles if scene.overview else ())
        for name in dict.fromkeys(names):
            if society.roles_of(name) is not None:
                continue
            if name in society.outside:
                message = f"scene {scene.id} has '{name}' among its roles, which is outside the society"
            else:
                message = f"scene {scene.id} names role '{name}', which no role, group or role set defines"
            yield Finding("om1-scene-roles-exist", f"{scene.id}:{name}", message, scene.table or scene.at)


@rule("om2-result-is-objective", "OM property 2: every scene result is an (sub-)objective of a role in the scene")
def _om2(society: Society):
    for scene in society.scenes.values():
        roles = scene_roles(society, scene)
        for result in scene.results:
            if result.corresponds_to:
                yield from _check_correspondence(society, scene, result, roles)
                continue
            for pred in dict.fromkeys(achieved(result.text.tree)):
                if not any(same_predicate(pred, p) for r in roles for p, _ in role_items(society.roles[r])):
                    yield Finding(
                        "om2-result-is-objective",
                        f"{scene.id}.{result.id}:{pred}",
                        f"result {result.id} of {scene.id} achieves {pred}, which is no objective or "
                        f"sub-objective of its roles ({', '.join(sorted(roles))})",
                        scene.table,
                    )


def _check_correspondence(society: Society, scene, result, roles):
    link = result.corresponds_to
    role = society.roles.get(link.role)
    items = [t.text for sub in role.sub_objectives for t in sub.items] if role else []
    if role is None or role.id not in roles or link.item not in items:
        yield Finding(
            "om2-result-is-objective",
            f"{scene.id}.{result.id}",
            f"result {result.id} of {scene.id} names {link.role}: {link.item}, which is not a "
            "sub-objective of a role in the scene",
            scene.table,
        )


def _realised_by(society: Society, role, objective) -> list[str]:
    inner = unwrap_handle(objective.text.tree)
    preds = top_predicates(inner)
    scenes = []
    for scene in society.scenes.values():
        if role.id not in scene_roles(society, scene) or not scene.has_script:
            continue
        realises = scene.realises
        if realises is not None and realises.role == role.id and realises.objective == objective.id:
            scenes.append(scene.id)
            continue
        names = [scene.id] + ([scene.alias] if scene.alias else [])
        if any(same_predicate(p, n) for p in preds[:1] for n in names):
            scenes.append(scene.id)
            continue
        if any(same_predicate(p, a) for p in preds[:1] for r in scene.results for a in achieved(r.text.tree)):
            scenes.append(scene.id)
    return scenes


@rule("om3-objective-has-scene", "OM property 3: every role objective is the result of some scene")
def _om3(society: Society):
    for role in society.roles.values():
        for objective in role.objectives:
            if not _realised_by(society, role, objective):
                yield Finding(
                    "om3-objective-has-scene",
                    f"{role.id}.{objective.id}",
                    f"objective {objective.id} of {role.id} ({objective.text.text}) is the result of no scene "
                    "the role enacts",
                    f"Table {role.table}",
                )


@rule("om4-group-norms-consistent", "OM property 4: a group's norms are consistent with its roles' norms")
def _om4(society: Society):
    for group in society.groups.values():
        for rid in group.roles:
            role = society.roles.get(rid)
            if role is None:
                yield Finding(
                    "om4-group-norms-consistent",
                    f"{group.id}:{rid}",
                    f"group {group.id} names unknown role {rid}",
                    f"Table {group.table}",
                )
                continue
            for g_norm, r_norm in itertools.product(group.norms, role.norms):
                clash = conflict(society, g_norm, r_norm, {group.id: rid})
                if clash:
                    yield Finding(
                        "om4-group-norms-consistent",
                        f"{group.id}/{rid}",
                        f"group {group.id}'s norm '{g_norm.text}' clashes with {rid}'s '{r_norm.text}': {clash}",
                        f"Table {group.table}, Table {role.table}",
                    )


# ------------------------------------------------------------------------------------------- design checks


def parameters_read(society: Society) -> set[str]:
    """The parameters something reads: a `$name` in any part of the spec (its texts, the game's rules, the timers,
    the count rules, ...), or the product's code by name (`READ_BY_CODE`)."""
    found = set(READ_BY_CODE)
    for part in fields(society):
        if part.name != "parameters":
            found |= set(re.findall(r"\$([A-Za-z]\w*)", repr(getattr(society, part.name))))
    return found


@rule("parameter-read", "Every parameter is read by a norm, a rule of the game or the product's code")
def _parameter_read(society: Society):
    read = parameters_read(society)
    for name, p in society.parameters.items():
        if name not in read:
            yield Finding(
                "parameter-read",
                name,
                f"parameter ${name} is read by nothing: no norm, rule of the game or code names it, so its value "
                "changes nothing",
                p.source or society.file,
                WARNING,
            )


@rule("corrections-roles", "The corrections section names roles of the society")
def _corrections_roles(society: Society):
    rules = society.corrections
    named = [*rules.by_role, *(r for of in rules.by_role.values() for r in of), *rules.gamecontroller]
    for role in dict.fromkeys(named):
        if role not in society.roles:
            yield Finding(
                "corrections-roles",
                role,
                f"corrections name {role}, which is no role of this society: nobody gets that right",
                rules.source or society.file,
            )


@rule("role-has-objective", "Each role has at least one objective")
def _role_objective(society: Society):
    for role in society.roles.values():
        if not role.objectives:
            yield Finding("role-has-objective", role.id, f"role {role.id} has no objective", f"Table {role.table}")


@rule("role-identity", "Different roles have different objectives")
def _role_identity(society: Society):
    seen: dict[frozenset, str] = {}
    for role in society.roles.values():
        key = frozenset(o.text.text for o in role.objectives)
        if key and key in seen:
            yield Finding(
                "role-identity",
                f"{seen[key]}={role.id}",
                f"roles {seen[key]} and {role.id} have the same objectives",
                f"Table {role.table}",
            )
        seen.setdefault(key, role.id)


@rule("unique-ids", "Roles, scenes, objectives, results and landmarks have unique ids")
def _unique(society: Society):
    for kind, ids in society.duplicates.items():
        for dup in ids:
            yield Finding("unique-ids", dup, f"two {kind} have the id {dup}", society.file)
    for role in society.roles.values():
        for dup in _dups(o.id for o in role.objectives):
            yield Finding(
                "unique-ids", f"{role.id}.{dup}", f"role {role.id} has two objectives {dup}", f"Table {role.table}"
            )
    for scene in society.scenes.values():
        for dup in _dups(r.id for r in scene.results):
            yield Finding("unique-ids", f"{scene.id}.{dup}", f"scene {scene.id} has two results {dup}", scene.table)
        for dup in _dups(mark.id for mark in scene.landmarks):
            yield Finding("unique-ids", f"{scene.id}.{dup}", f"scene {scene.id} has two landmarks {dup}", scene.table)


def _dups(ids) -> list[str]:
    seen, dups = set(), []
    for i in ids:
        if i in seen:
            dups.append(i)
        seen.add(i)
    return dups


@rule("scene-results", "Scene results are non-empty and distinct between scenes")
def _scene_results(society: Society):
    seen: dict[frozenset, str] = {}
    for scene in society.scenes.values():
        if scene.has_script and not scene.results:
            yield Finding("scene-results", scene.id, f"scene {scene.id} has a script but no result", scene.table)
            continue
        key = frozenset(lang.semiformal(r.text.tree) for r in scene.results)
        if key and key in seen:
            yield Finding(
                "scene-results",
                f"{seen[key]}={scene.id}",
                f"scenes {seen[key]} and {scene.id} have the same results",
                scene.table,
            )
        if key:
            seen.setdefault(key, scene.id)


@rule("scene-has-script", "Every scene of the overview has a script")
def _scene_script(society: Society):
    for scene in society.scenes.values():
        if not scene.has_script:
            yield Finding(
                "scene-has-script",
                scene.id,
                f"scene {scene.id} is in the overview (Table 3.7) but has no script",
                scene.overview.source if scene.overview and scene.overview.source else "Table 3.7",
            )


@rule("landmark-connected", "Every landmark stands in its scene's pattern, and the pattern names only landmarks")
def _landmarks(society: Society):
    for scene in society.scenes.values():
        if not scene.landmarks:
            continue
        if scene.pattern is None:
            yield Finding("landmark-connected", scene.id, f"scene {scene.id} has landmarks but no pattern", scene.table)
            continue
        refs = lang.landmark_refs(scene.pattern.tree)
        defined = {mark.id for mark in scene.landmarks}
        for lid in sorted(defined - set(refs)):
            yield Finding(
                "landmark-connected",
                f"{scene.id}.{lid}",
                f"landmark {lid} of {scene.id} is not in its pattern",
                scene.pattern.at or scene.table,
            )
        for ref in sorted(set(refs) - defined):
            yield Finding(
                "landmark-connected",
                f"{scene.id}.{ref}",
                f"the pattern of {scene.id} names {ref}, which is no landmark",
                scene.pattern.at or scene.table,
            )
        for dup in sorted({r for r in refs if refs.count(r) > 1}):
            yield Finding(
                "landmark-connected",
                f"{scene.id}.{dup}",
                f"the pattern of {scene.id} names {dup} twice",
                scene.pattern.at or scene.table,
            )


@rule("role-enacted", "Every role is enacted in some scene")
def _role_enacted(society: Society):
    enacted = set().union(*(scene_roles(society, s) for s in society.scenes.values())) if society.scenes else set()
    for role in society.roles.values():
        if role.id not in enacted:
            yield Finding("role-enacted", role.id, f"role {role.id} is enacted in no scene", f"Table {role.table}")


@rule("norm-holder-in-role", "A role's norms bind that role")
def _norm_holder(society: Society):
    for role in society.roles.values():
        for i, norm in enumerate(role.norms, 1):
            for deontic, _, quantifiers in lang.deontics(norm.tree):
                holder = lang.strip_brackets(deontic.holder)
                name = holder.text if isinstance(holder, lang.Name) else lang.semiformal(holder)
                bound = {q[1] for q in quantifiers}
                roles = society.roles_of(name)
                if name in bound or (roles is not None and role.id in roles):
                    continue
                yield Finding(
                    "norm-holder-in-role",
                    f"{role.id}.norms[{i}]",
                    f"norm {i} of {role.id} ('{norm.text}') binds {name}, not {role.id}",
                    f"Table {role.table}",
                )


@rule("role-obliged-and-forbidden", "No role is both obliged (or permitted) and forbidden the same thing")
def _obliged_and_forbidden(society: Society):
    for role in society.roles.values():
        norms = list(role.norms)
        for group in society.groups.values():
            if role.id in group.roles:
                norms += list(group.norms)
        mapping = {g.id: role.id for g in society.groups.values() if role.id in g.roles}
        for a, b in itertools.combinations(norms, 2):
            clash = conflict(society, a, b, mapping)
            if clash:
                yield Finding(
                    "role-obliged-and-forbidden",
                    role.id,
                    f"{role.id}: '{a.text}' and '{b.text}': {clash}",
                    f"Table {role.table}",
                )


@rule("sanction-in-penalty-set", "The norm library's default sanctions are penalties of the Penalty set")
def _sanctions(society: Society):
    penalties = set(society.penalties) | {"HrefDecision"}  # a decision instance, no default (3.2.3, Locomotion)
    for violation in society.violations:
        for part in (p.strip() for p in violation.sanction.split(" OR ")):
            if part and part not in penalties:
                yield Finding(
                    "sanction-in-penalty-set",
                    f"{violation.key}:{part}",
                    f"violation {violation.key} has default sanction {part}, which is not in the Penalty set",
                    "Appendix D",
                )


def rsct_type(society: Society, source: str, target: str) -> str | None:
    """The type RSCT gives "source depends on target" (3.2.3), read as the definition is written: network
    among the players either way; hierarchy when the head referee depends on another role; market when a
    human team member depends on the head referee. None for every other pair."""
    for relation in society.coordination.relations:
        kind = relation.type
        if kind == "network" and {source, target} <= set(relation.among):
            return kind
        to = relation.to
        if (
            kind in ("hierarchy", "market")
            and source == relation.from_
            and (to == target or (to == "*" and target != source))
        ):
            return kind
    return None


def dependency_edges(society: Society) -> list[dict]:
    """Table 3.3's dependencies among roles, typed by RSCT; Figure 3.2 leaves some objectives out."""
    omitted = society.dependency_graph.omitted_objectives
    edges = []
    for role in society.roles.values():
        for dep in role.dependencies:
            for name in dep.on:
                targets = society.roles_of(name)
                if not targets:
                    continue
                for target in sorted(targets):
                    if target == role.id:
                        continue
                    edges.append(
                        {
                            "from": role.id,
                            "to": target,
                            "objective": dep.objective,
                            "via": name,
                            "type": rsct_type(society, role.id, target),
                            "in_figure": dep.objective not in omitted,
                        }
                    )
    return edges


@rule("dependency-targets-exist", "Dependencies name roles, role sets or parties outside the society")
def _dependency_targets(society: Society):
    for role in society.roles.values():
        for dep in role.dependencies:
            for name in dep.on:
                if society.roles_of(name) is None and name not in society.outside:
                    yield Finding(
                        "dependency-targets-exist",
                        f"{role.id}->{name}",
                        f"{role.id} depends on '{name}' for {dep.objective}: no role, group or set of that name",
                        "Table 3.3",
                    )


@rule("dependency-typed-by-rsct", "Every dependency has a type under the coordination type (RSCT)")
def _dependency_typed(society: Society):
    seen = set()
    for edge in dependency_edges(society):
        key = f"{edge['from']}->{edge['to']}"
        if edge["type"] is None and key not in seen:
            seen.add(key)
            yield Finding(
                "dependency-typed-by-rsct",
                key,
                f"{edge['from']} depends on {edge['to']} ({edge['objective']}), a pair RSCT gives no type",
                "Table 3.3; 3.2.3",
            )


@rule("rsct-prose-agrees", "The prose account of RSCT agrees with its definition")
def _rsct_prose(society: Society):
    relations = {r.type: r for r in society.coordination.relations}
    for statement in society.coordination.prose:
        kind, between = statement.type, set(statement.between)
        relation = relations.get(kind)
        if relation is None:
            yield Finding(
                "rsct-prose-agrees",
                str(kind),
                f"the prose names a {kind} relation the definition lacks",
                statement.source or "3.2.3",
            )
            continue
        defined = set(relation.among) or {relation.from_, relation.to}
        if "*" not in defined and not between <= defined:
            yield Finding(
                "rsct-prose-agrees",
                str(kind),
                f"the prose puts the {kind} relation between {' and '.join(sorted(between))}; the definition "
                f"between {' and '.join(sorted(d for d in defined if d))}",
                statement.source or "3.2.3",
            )


@rule("formations-valid", "Formations bind each agent to one role within the role cardinalities")
def _formations(society: Society):
    for formation in society.formations:
        counts: dict[str, int] = {}
        for agent, rid in formation.contracts.items():
            role = society.roles.get(rid)
            if role is None:
                yield Finding(
                    "formations-valid",
                    f"{formation.id}:{agent}",
                    f"formation {formation.id} gives {agent} unknown role {rid}",
                    formation.source,
                )
                continue
            kind = agent_keys.kind(agent)
            if role.kind != kind:
                yield Finding(
                    "formations-valid",
                    f"{formation.id}:{agent}",
                    f"formation {formation.id} gives {kind} {agent} the {role.kind} role {rid}",
                    formation.source,
                )
            counts[role.id] = counts.get(role.id, 0) + 1
        for role in society.roles.values():
            n = counts.get(role.id, 0)
            c = role.cardinality
            if n < c.min or (c.max is not None and n > c.max):
                yield Finding(
                    "formations-valid",
                    f"{formation.id}:{role.id}",
                    f"formation {formation.id} has {n} {role.id} (allowed: {c.text})",
                    formation.source,
                )


# ------------------------------------------------------------------------------------------- norm conflicts


def _norm_pred(pred: str) -> str:
    return "in" if pred in ("in", "is-in") else pred


def _stands_for_any(society: Society, name: str, wild: set[str]) -> bool:
    """A variable, a quantified name, or a set of roles standing for any of its members."""
    return name in wild or society.is_variable(name) or name in society.role_sets or name in society.groups


def _unify(society: Society, a, b, wild: set[str]) -> bool:
    a, b = lang.strip_brackets(a), lang.strip_brackets(b)
    if isinstance(a, lang.Name) and _stands_for_any(society, a.text, wild):
        return True
    if isinstance(b, lang.Name) and _stands_for_any(society, b.text, wild):
        return True
    if isinstance(a, lang.Name) and isinstance(b, lang.Name):
        return a.text.lower() == b.text.lower()
    if isinstance(a, lang.Atom) and isinstance(b, lang.Atom):
        if _norm_pred(a.pred) != _norm_pred(b.pred):
            return False
        args_a, args_b = list(a.args), list(b.args)
        if len(args_a) != len(args_b):
            return False
        return all(_unify(society, x, y, wild) for x, y in zip(args_a, args_b, strict=False))
    if type(a) is not type(b):
        return False
    ca, cb = lang.children(a), lang.children(b)
    if not ca and not cb:
        return a == b
    return len(ca) == len(cb) and all(_unify(society, x, y, wild) for x, y in zip(ca, cb, strict=False))


def _literals(society: Society, condition) -> list[tuple[bool, object]]:
    """The conjuncts of a condition as (polarity, atom); quantifiers over role sets are instantiated."""
    out: list[tuple[bool, object]] = []

    def go(node, positive: bool, subst: dict[str, str]):
        node = lang.strip_brackets(node)
        if isinstance(node, lang.And) and positive:
            for item in node.items:
                go(item, positive, subst)
        elif isinstance(node, lang.Done):
            go(node.form, positive, subst)
        elif isinstance(node, lang.Not):
            go(node.form, not positive, subst)
        elif isinstance(node, lang.Atom):
            out.append((positive, lang.substitute(node, subst)))
        elif isinstance(node, lang.Quantified) and node.kind == "forall" and positive:
            domain = node.domain.text if isinstance(node.domain, lang.Name) else ""
            for member in sorted(society.roles_of(domain) or []):
                go(node.body, positive, {**subst, node.var: member})

    go(condition, True, {})
    return out


def _condition_literals(society: Society, conditions: tuple, quantifiers: tuple) -> list[tuple[bool, object]]:
    """A norm's conditions as literals; a norm under `forall v in S:` holds its condition for every member."""
    literals = [lit for c in conditions for lit in _literals(society, c)]
    for kind, var, domain in quantifiers:
        members = society.roles_of(domain.text) if kind == "forall" and isinstance(domain, lang.Name) else None
        if not members:
            continue
        expanded = []
        for positive, atom in literals:
            if var in {n.text for n in lang.walk(atom) if isinstance(n, lang.Name)}:
                expanded += [(positive, lang.substitute(atom, {var: m})) for m in sorted(members)]
            else:
                expanded.append((positive, atom))
        literals = expanded
    return literals


def exclusive(society: Society, conds_a: tuple, conds_b: tuple, quants_a: tuple = (), quants_b: tuple = ()) -> bool:
    """True when the two sets of conditions cannot hold together (one has L, the other NOT L)."""
    lits_a = _condition_literals(society, conds_a, quants_a)
    lits_b = _condition_literals(society, conds_b, quants_b)
    for (pa, atom_a), (pb, atom_b) in itertools.product(lits_a, lits_b):
        if pa != pb and _unify(society, atom_a, atom_b, set()) and _ground_equal(atom_a, atom_b):
            return True
    return False


def _ground_equal(a, b) -> bool:
    # Exclusivity needs the same ground fact, not just unifiable shapes.
    return lang.semiformal(_canon(a)) == lang.semiformal(_canon(b))


def _canon(node):
    if isinstance(node, lang.Atom):
        return lang.Atom(_norm_pred(node.pred), tuple(_canon(x) for x in node.args))
    return node


def conflict(society: Society, a: Text, b: Text, holder_map: dict[str, str]) -> str:
    """Why two norms clash (one forbids what the other obliges or permits, under conditions that can hold
    together), or '' when they do not."""
    for (da, ca, qa), (db, cb, qb) in itertools.product(lang.deontics(a.tree), lang.deontics(b.tree)):
        kinds = {da.kind, db.kind}
        if "F" not in kinds or kinds == {"F"}:
            continue
        ha = _holder_roles(society, da.holder, holder_map)
        hb = _holder_roles(society, db.holder, holder_map)
        if not (ha & hb):
            continue
        wild = {q[1] for q in qa + qb}
        form_a = lang.substitute(da.form, holder_map)
        form_b = lang.substitute(db.form, holder_map)
        if not _unify(society, form_a, form_b, wild):
            continue
        if exclusive(society, ca, cb, qa, qb):
            continue
        verb = {"O": "obliges", "P": "permits"}[(kinds - {"F"}).pop()]
        return f"one {verb} and the other forbids {lang.semiformal(da.form)}"
    return ""


def _holder_roles(society: Society, holder, holder_map: dict[str, str]) -> set[str]:
    holder = lang.strip_brackets(holder)
    if not isinstance(holder, lang.Name):
        return set()
    name = holder_map.get(holder.text, holder.text)
    return society.roles_of(name) or {name}


# ------------------------------------------------------------------------------------------- running


def verify(society: Society) -> list[Finding]:
    findings: list[Finding] = []
    for _, check in RULES.values():
        findings.extend(check(society))
    admitted: dict[tuple[str | None, str], str] = {}
    for gap in society.known_gaps:
        for subject in gap.subjects:
            admitted[(gap.rule, subject)] = gap.source
    found = set()
    for f in findings:
        key: tuple[str | None, str] = (f.rule, f.subject)
        if key in admitted:
            f.severity, f.admitted_by = WARNING, admitted[key]
            found.add(key)
    for key, source in admitted.items():
        if key not in found:
            findings.append(
                Finding(
                    "known-gap-found",
                    f"{key[0]}:{key[1]}",
                    f"the spec lists a gap ({key[0]}, {key[1]}) that verification does not find",
                    source,
                    WARNING,
                )
            )
    order = {ERROR: 0, WARNING: 1, INFO: 2}
    findings.sort(key=lambda f: (order[f.severity], f.rule, f.subject))
    return findings


def summary(findings: list[Finding]) -> dict[str, int]:
    return {s: sum(f.severity == s for f in findings) for s in (ERROR, WARNING, INFO)}
