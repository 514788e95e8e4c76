"""The society as JSON: every text with its semi-formal and formal print, for the API and for tools."""

from __future__ import annotations

from typing import Any

from webapp.society import patterns
from webapp.society.sections import Section
from webapp.society.spec import Society, Text
from webapp.society.verification import dependency_edges, summary, verify


def text(t: Text) -> dict:
    return {"text": t.text, "semiformal": t.semiformal(), "formal": t.formal(), "at": t.at}


def text_or_none(t: Text | None) -> dict | None:
    return None if t is None else text(t)


def _plain(section: Section) -> dict[str, Any]:
    """A section as the spec file writes it (`from`, not `from_`)."""
    return section.model_dump(mode="json", by_alias=True)


def _texts(items) -> list[dict]:
    return [text(t) for t in items]


def society_json(s: Society) -> dict[str, Any]:
    return {
        "rule_set": s.rule_set,
        "title": s.title,
        "description": s.description,
        "extends": s.extends,
        "source": s.source,
        "parameters": {n: {"value": p.value, "unit": p.unit, "source": p.source} for n, p in s.parameters.items()},
        "identifiers": _plain(s.identifiers),
        "coordination": _plain(s.coordination),
        "facilitation_roles": _plain(s.facilitation_roles),
        "stakeholders": _plain(s.stakeholders),
        "ontology": {**_plain(s.ontology), "is_part_of_closure": sorted(map(list, is_part_of_closure(s)))},
        "sets": _plain(s.sets),
        "roles": [
            {
                "id": r.id,
                "name": r.name,
                "table": r.table,
                "kind": r.kind,
                "type": r.type,
                "cardinality": {
                    "min": r.cardinality.min,
                    "max": r.cardinality.max,
                    "text": r.cardinality.text,
                    "complement_of": r.cardinality.complement_of,
                    "together": r.cardinality.together,
                },
                "relation": r.relation,
                "note": r.note,
                "objectives": [{"id": o.id, **text(o.text)} for o in r.objectives],
                "sub_objectives": [
                    {"id": so.id, "of": so.of, "note": so.note, "items": _texts(so.items)} for so in r.sub_objectives
                ],
                "rights": _texts(r.rights),
                "norms": _texts(r.norms),
                "dependencies": [{"objective": d.objective, "on": list(d.on)} for d in r.dependencies],
            }
            for r in s.roles.values()
        ],
        "groups": [
            {"id": g.id, "name": g.name, "table": g.table, "roles": list(g.roles), "norms": _texts(g.norms)}
            for g in s.groups.values()
        ],
        "dependencies": dependency_edges(s),
        "scenes": [
            {
                "id": sc.id,
                "alias": sc.alias,
                "table": sc.table,
                "description": sc.description,
                "special": sc.special,
                "overview": _plain(sc.overview) if sc.overview else None,
                "has_script": sc.has_script,
                "roles": [{"role": r.role, "count": r.count} for r in sc.roles],
                "bindings": sc.bindings,
                "results": [{"id": r.id, "when": r.when, **text(r.text)} for r in sc.results],
                "landmarks": [
                    {"id": mark.id, "label": mark.label, "always": mark.always, **text(mark.text)}
                    for mark in sc.landmarks
                ],
                "pattern": text_or_none(sc.pattern),
                "order": sorted(map(list, patterns.order_edges(sc.pattern.tree))) if sc.pattern else [],
                "norms": _texts(sc.norms),
                "norms_of_roles": list(sc.norms_of_roles),
            }
            for sc in s.scenes.values()
        ],
        "structures": _plain(s.structures),
        "role_evolution": _plain(s.role_evolution),
        "formations": [_plain(f) for f in s.formations],
        "norm_analysis": [
            {**_plain(a), "norm": text_or_none(s.norm_analysis_norms.get(a.id))} for a in s.norm_analysis
        ],
        "norm_library": {
            "predicates": [_plain(p) for p in s.predicates],
            "game_situations": [
                {"id": g.id, "name": g.name, "note": g.note, "norm": text(g.norm)} for g in s.game_situations
            ],
            "violations": [
                {"id": v.id, "form": v.form, "sanction": v.sanction, "note": v.note, "norm": text(v.norm)}
                for v in s.violations
            ],
        },
        "protocols": [_plain(p) for p in s.protocols],
        "errata": [_plain(e) for e in s.errata],
    }


def verification_json(s: Society) -> dict[str, Any]:
    findings = verify(s)
    return {"rule_set": s.rule_set, "summary": summary(findings), "findings": [f.as_dict() for f in findings]}


def is_part_of_closure(s: Society) -> set[tuple[str, str]]:
    pairs = set(s.ontology.is_part_of)
    while True:
        more = {(a, d) for a, b in pairs for c, d in pairs if b == c} - pairs
        if not more:
            return pairs
        pairs |= more
