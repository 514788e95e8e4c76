"""The rules of role enactment, as pure functions of the society spec and the contracts in force.

Each refusal names its rule and its source, so a person at the set-up page reads why a choice is refused.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

from webapp import agents as agent_keys
from webapp.society import language as lang
from webapp.society.spec import Society, Text
from webapp.society.verification import conflict, scene_roles


@dataclass(frozen=True)
class Refusal:
    loc: tuple
    msg: str
    rule: str

    def problem(self) -> dict:
        return {"loc": list(self.loc), "msg": self.msg, "type": self.rule}


def parse_clause(text: str, where: str = "") -> Text:
    return Text(text, lang.parse_norm(text), "norm", where)


def count_roles(contracts: Mapping[str, str]) -> Counter:
    return Counter(contracts.values())


def cardinality_refusal(society: Society, counts: Counter, role: str, loc: tuple) -> Refusal | None:
    """Whether one more `role` would break its cardinality (Table 3.3)."""
    spec = society.roles[role].cardinality
    n = counts[role] + 1
    if spec.max is not None and n > spec.max:
        word = {1: "a second", 2: "a third", 3: "a fourth", 4: "a fifth"}.get(n - 1, f"a {n}th")
        if spec.complement_of:
            other = society.roles[spec.complement_of].cardinality
            why = (
                f"there are {spec.text} {role}s, x being the {spec.complement_of}s ({other.text}), "
                f"so at most {spec.max}"
            )
        else:
            why = f"the society has {spec.text} {role}"
        return Refusal(loc, f"{word} {role} is refused: {why} (Table 3.3)", "cardinality")
    if spec.complement_of and spec.together is not None:
        total = n + counts[spec.complement_of]
        if total > spec.together:
            return Refusal(
                loc,
                f"{role}s and {spec.complement_of}s together are at most {spec.together} field players "
                f"({role}: {spec.text}, Table 3.3); this would make {total}",
                "cardinality",
            )
    for peer in society.roles.values():
        c = peer.cardinality
        if c.complement_of == role and c.together is not None and n + counts[peer.id] > c.together:
            return Refusal(
                loc,
                f"{role}s and {peer.id}s together are at most {c.together} field players "
                f"(Table 3.3); this would make {n + counts[peer.id]}",
                "cardinality",
            )
    return None


def check_social_contract(
    society: Society,
    agents: Mapping[str, str],
    contracts: Mapping[str, str],
    agent: str,
    role: str,
    clauses: Sequence[str],
    loc: tuple = ("body",),
) -> list[Refusal]:
    """Why social-contract(agent, role, clauses) may not be made now; [] when it may."""
    if agent not in agents:
        return [
            Refusal(
                (*loc, "agent"),
                f"unknown agent '{agent}': this match's agents are {', '.join(sorted(agents)) or 'none yet'}",
                "unknown_agent",
            )
        ]
    if role not in society.roles:
        return [
            Refusal((*loc, "role"), f"unknown role '{role}'; the roles are {', '.join(society.roles)}", "unknown_role")
        ]
    spec = society.roles[role]
    if agent_keys.is_opponent(agent):
        return [
            Refusal(
                (*loc, "agent"),
                f"{agent} is the Opponent's robot; the society's roles are for the own team (3.2.2)",
                "opponent",
            )
        ]
    if agent in contracts:
        return [
            Refusal(
                (*loc, "agent"),
                f"{agent} already enacts {contracts[agent]}; every agent enacts one role and one role only (3.2.2)",
                "one_role",
            )
        ]
    kind = agents[agent]
    if kind != spec.kind:
        return [
            Refusal(
                (*loc, "role"),
                f"{agent} is a {kind}; {role} is a {spec.kind} role, and {kind}s enact only {kind} roles (3.5.2)",
                "kind",
            )
        ]
    refusal = cardinality_refusal(society, count_roles(contracts), role, (*loc, "role"))
    if refusal:
        return [refusal]
    return check_clauses(society, agent, role, clauses, (*loc, "clauses"))


def check_clauses(society: Society, agent: str, role: str, clauses: Sequence[str], loc: tuple) -> list[Refusal]:
    refusals = []
    for i, text in enumerate(clauses):
        try:
            clause = parse_clause(text)
        except lang.NormSyntaxError as exc:
            refusals.append(
                Refusal(
                    (*loc, i),
                    f"clause {i + 1} does not parse at {exc.line}:{exc.column}: {exc.reason}",
                    "clause_syntax",
                )
            )
            continue
        norms = list(society.roles[role].norms) + [
            n for g in society.groups.values() if role in g.roles for n in g.norms
        ]
        for norm in norms:
            why = conflict(
                society, clause, norm, {agent: role, **{g.id: role for g in society.groups.values() if role in g.roles}}
            )
            if why:
                refusals.append(
                    Refusal(
                        (*loc, i),
                        f"clause '{text}' contradicts the {role} norm '{norm.text}': {why}",
                        "clause_contradicts_norm",
                    )
                )
                break
    return refusals


# ---------------------------------------------------------------------------------------------- completeness


@dataclass
class SocialModel:
    t: float
    contracts: dict[str, str]
    complete: bool
    missing_roles: list[str]
    fully_instantiated: bool
    under_filled: dict[str, str]
    unassigned_agents: list[str]
    findings: list[str] = field(default_factory=list)


def social_model(
    society: Society, agents: Mapping[str, str], contracts: Mapping[str, str], t: float = 0.0
) -> SocialModel:
    """Completeness (3.5.2): a contract for every role; full instantiation: every role within its cardinality."""
    counts = count_roles(contracts)
    missing = [r for r in society.roles if counts[r] == 0]
    under = {}
    for rid, role in society.roles.items():
        c = role.cardinality
        if counts[rid] < c.min:
            under[rid] = f"{counts[rid]} of {c.text}"
        elif c.max is not None and counts[rid] > c.max:
            under[rid] = f"{counts[rid]}, more than {c.text}"
    unassigned = sorted(
        (a for a in agents if a not in contracts and not agent_keys.is_opponent(a)), key=agent_keys.order
    )
    findings = [f"role {r} has no contract: the social model is not complete (3.5.2)" for r in missing]
    findings += [f"{r}: {why} (Table 3.3)" for r, why in under.items() if r not in missing]
    findings += [f"agent {a} enacts no role; every agent enacts one role (3.2.2)" for a in unassigned]
    return SocialModel(t, dict(contracts), not missing, missing, not missing and not under, under, unassigned, findings)


# ---------------------------------------------------------------------------------------------- role evolution


def check_switch(
    society: Society,
    contracts: Mapping[str, str],
    changes: Mapping[str, str],
    decided_by: str,
    loc: tuple = ("body",),
) -> list[Refusal]:
    """Whether players may take the new roles in `changes` (agent -> role) at once (3.2.3, 3.3.4)."""
    evolution = society.role_evolution
    switchable = set(evolution.switchable)
    deciders = evolution.deciders
    if decided_by not in deciders:
        return [
            Refusal(
                (*loc, "decided_by"),
                f"a role switch is decided by {' or '.join(deciders)} (3.2.3), not '{decided_by}'",
                "decider",
            )
        ]
    for agent, role in changes.items():
        field_name = "swap" if len(changes) > 1 else "agent"
        if agent not in contracts:
            return [Refusal((*loc, field_name), f"{agent} enacts no role, so it has none to switch", "no_contract")]
        current = contracts[agent]
        if current not in switchable:
            return [
                Refusal(
                    (*loc, field_name),
                    f"{agent} enacts {current}, which never evolves during a match: only "
                    f"{', '.join(sorted(switchable))} switch (3.3.4)",
                    "role_fixed",
                )
            ]
        if role not in society.roles:
            return [Refusal((*loc, "role"), f"unknown role '{role}'", "unknown_role")]
        if role not in switchable:
            return [
                Refusal(
                    (*loc, "role" if len(changes) == 1 else "swap"),
                    f"{agent} cannot switch to {role}: only "
                    f"{', '.join(sorted(switchable))} switch during a match (3.2.3)",
                    "role_fixed",
                )
            ]
        if role == current and len(changes) == 1:
            return [Refusal((*loc, "role"), f"{agent} already enacts {role}", "no_change")]
    counts = count_roles({**contracts, **changes})
    broken = [
        f"{counts[rid]} {rid} (allowed: {society.roles[rid].cardinality.text})"
        for rid in society.roles
        if rid in switchable and not _within(society.roles[rid].cardinality, counts[rid])
    ]
    if broken:
        return [
            Refusal(
                (*loc, "role" if len(changes) == 1 else "swap"),
                f"after this switch the team would have {' and '.join(broken)} (Table 3.3)",
                "cardinality",
            )
        ]
    return []


def _within(cardinality, n: int) -> bool:
    return n >= cardinality.min and (cardinality.max is None or n <= cardinality.max)


# ---------------------------------------------------------------------------------------------- interaction


def default_protocol(society: Society, scene: str) -> str:
    for protocol in society.protocols:
        if scene in protocol.scenes:
            return protocol.id
    return "standard"


def check_interaction_contract(
    society: Society,
    contracts: Mapping[str, str],
    scene_id: str,
    parties: Sequence[tuple[str, str]],
    clauses: Sequence[str],
    loc: tuple = ("body",),
) -> list[Refusal]:
    scene = society.scenes.get(scene_id)
    if scene is None:
        return [
            Refusal(
                (*loc, "scene"),
                f"unknown scene '{scene_id}'; scenes with scripts: "
                f"{', '.join(s.id for s in society.scenes.values() if s.has_script)}",
                "unknown_scene",
            )
        ]
    if not scene.has_script:
        return [
            Refusal(
                (*loc, "scene"),
                f"scene {scene_id} has no script (Table 3.7 only), so there is nothing to contract",
                "no_script",
            )
        ]
    allowed = scene_roles(society, scene)
    for i, (agent, role) in enumerate(parties):
        if contracts.get(agent) != role:
            enacts = f"enacts {contracts[agent]}" if agent in contracts else "enacts no role"
            return [
                Refusal(
                    (*loc, "parties", i),
                    f"{agent} {enacts}, not {role}: a party is a role-enacting agent, rea({agent}, {role}, "
                    f"{scene_id}) (3.3.2)",
                    "not_rea",
                )
            ]
        if role not in allowed:
            return [
                Refusal(
                    (*loc, "parties", i, "role"),
                    f"{role} takes no part in {scene_id} (its roles: {', '.join(sorted(allowed))})",
                    "role_not_in_scene",
                )
            ]
    refusals = []
    for i, text in enumerate(clauses):
        try:
            parse_clause(text)
        except lang.NormSyntaxError as exc:
            refusals.append(
                Refusal(
                    (*loc, "clauses", i),
                    f"clause {i + 1} does not parse at {exc.line}:{exc.column}: {exc.reason}",
                    "clause_syntax",
                )
            )
    return refusals


def interaction_model(society: Society, contracted_scenes: Iterable[str]) -> dict:
    """IM completeness (3.5.3): an interaction contract for every scene script of the OM."""
    scripted = [s.id for s in society.scenes.values() if s.has_script]
    have = set(contracted_scenes)
    missing = [s for s in scripted if s not in have]
    return {"complete": not missing, "missing_scenes": missing, "scenes_with_scripts": scripted}
