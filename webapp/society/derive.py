"""A rule set derived from another: the base's society, minus what no longer holds under the newer rules, with
sections written anew and parameters added or changed.

`removed` names roles, scenes, monitored norms, violations and acts, each with why. Everything formal that names
a removed thing goes with it (a norm that names the coach, a scene's objective, a formation's contract, a
structure of removed scenes); prose (sources, notes) is left as it is. Each removal is recorded with what went
with it, so the society pages list every difference from the base and why.
"""

from __future__ import annotations

import copy
import re
from typing import Any

# Fields that say something formal: a list item whose formal field names a removed thing goes with it.
FORMAL = {
    "id",
    "role",
    "roles",
    "objective",
    "objectives",
    "from",
    "to",
    "agent",
    "scene",
    "scenes",
    "text",
    "norm",
    "norms",
    "depends_on",
    "among",
    "between",
    "parties",
    "contracts",
    "subjects",
    "violation",
    "rights",
    "connections",
    "fixed",
    "switchable",
    "deciders",
    "when",
    "relations",
    "landmarks",
    "results",
    "pattern",
    "bindings",
}
WHERE = {
    "role": ("roles",),
    "scene": ("scenes",),
    "monitor-norm": ("monitor", "norms"),
    "violation": ("norm_library", "violations"),
    "act": ("acts", "list"),
}


def mentions(word: str, text: str) -> bool:
    return re.search(rf"(?<![\w-]){re.escape(word)}(?![\w-])", text) is not None


def _formal_mentions(word: str, node: Any) -> bool:
    if isinstance(node, str):
        return mentions(word, node)
    if isinstance(node, list):
        return any(_formal_mentions(word, i) for i in node)
    if isinstance(node, dict):
        return any(str(k) == word or (str(k) in FORMAL and _formal_mentions(word, v)) for k, v in node.items())
    return False


def _scrub(node: Any, word: str, taken: list[str], path: str) -> Any:
    """The node without the list items and mapping entries that name `word` formally."""
    if isinstance(node, list):
        kept = []
        for i, item in enumerate(node):
            label = item.get("id", i) if isinstance(item, dict) else i
            if isinstance(item, str) and mentions(word, item):
                taken.append(f"{path}: {item}")
            elif isinstance(item, dict) and any(
                str(k) in FORMAL and isinstance(v, str) and mentions(word, v) for k, v in item.items()
            ):
                taken.append(f"{path}[{label}]")
            elif isinstance(item, list) and _formal_mentions(word, item):
                taken.append(f"{path}: {item}")
            else:
                kept.append(_scrub(item, word, taken, f"{path}[{label}]"))
        return kept
    if isinstance(node, dict):
        out = {}
        for k, v in node.items():
            if str(k) == word or (isinstance(v, str) and v == word):
                taken.append(f"{path}.{k}")
                continue
            out[k] = _scrub(v, word, taken, f"{path}.{k}") if (str(k) in FORMAL or isinstance(v, (list, dict))) else v
        return out
    return node


def _remove_objective(spec: dict, ident: str, problems: list[str], name: str) -> list[str]:
    """A role's objective ("GC-op.o3") and the sub-objectives that refine it."""
    role_id, _, objective = ident.partition(".")
    role = next((r for r in spec.get("roles", []) if isinstance(r, dict) and str(r.get("id")) == role_id), None)
    if role is None or not any(str(o.get("id")) == objective for o in role.get("objectives", []) or []):
        problems.append(f"{name}: removes objective {ident}, which the base does not have")
        return []
    role["objectives"] = [o for o in role["objectives"] if str(o.get("id")) != objective]
    subs = [s for s in role.get("sub_objectives", []) or [] if str(s.get("of")) == objective]
    role["sub_objectives"] = [s for s in role.get("sub_objectives", []) or [] if str(s.get("of")) != objective]
    return [f"roles[{role_id}].sub_objectives[{s.get('id')}]" for s in subs]


def _has(spec: dict, where: tuple[str, ...], ident: str) -> bool:
    container: Any = spec
    for key in where:
        container = container.get(key, {}) if isinstance(container, dict) else {}
    if isinstance(container, list):
        return any(isinstance(i, dict) and str(i.get("id")) == ident for i in container)
    return isinstance(container, dict) and ident in container


def derive(base: dict, data: dict, problems: list[str], name: str) -> tuple[dict, list[dict]]:
    """The merged spec and its departures from the base: [{what, id, why, also: [...]}]."""
    merged = copy.deepcopy(dict(base))
    for key in ("rule_set", "title", "description", "source"):
        if key in data:
            merged[key] = data[key]
    base_params = dict(base.get("parameters", {}) or {})
    for p in data.get("parameters", {}) or {}:
        if p not in base_params:
            problems.append(
                f"{name}: overrides parameter {p}, which {data.get('extends')} does not define (add it under "
                "added_parameters)"
            )
    for p in data.get("added_parameters", {}) or {}:
        if p in base_params:
            problems.append(
                f"{name}: adds parameter {p}, which {data.get('extends')} defines already (override it under "
                "parameters)"
            )
    merged["parameters"] = {**base_params, **(data.get("parameters") or {}), **(data.get("added_parameters") or {})}
    departures: list[dict] = []
    for section, entry in (data.get("replaced", {}) or {}).items():
        if not isinstance(entry, dict) or "why" not in entry or "with" not in entry:
            problems.append(f"{name}: replaced.{section} needs 'why' and 'with'")
            continue
        *parents, last = str(section).split(".")
        container: Any = merged
        for key in parents:
            name, _, ident = key.partition("[")
            container = container.setdefault(name, {})
            if ident:  # roles[defender]: the list item of that id
                container = next(
                    (i for i in container if isinstance(i, dict) and str(i.get("id")) == ident.rstrip("]")), {}
                )
        if not isinstance(container, dict) or last not in container:
            problems.append(f"{name}: replaces {section}, which {data.get('extends')} does not have")
            continue
        container[last] = entry["with"]
        departures.append({"what": "section", "id": str(section), "why": str(entry["why"]), "also": []})
    # Scenes, norms and acts go before roles: what a removed role takes with it is then what is left of it elsewhere.
    order = ["count-rule", "parameter", "objective", "scene", "monitor-norm", "act", "violation", "role"]
    removals = sorted(
        data.get("removed", []) or [],
        key=lambda e: order.index(str(e.get("what"))) if str(e.get("what")) in order else -1,
    )
    for entry in removals:
        what, ident, why = str(entry.get("what", "")), str(entry.get("id", "")), str(entry.get("why", ""))
        if what == "count-rule" and why:
            entry_v = next(
                (
                    v
                    for v in (merged.get("norm_library", {}) or {}).get("violations", []) or []
                    if isinstance(v, dict) and str(v.get("id")) == ident and v.get("count_rule")
                ),
                None,
            )
            if entry_v is None:
                problems.append(f"{name}: removes the count rule of {ident}, which has none in {data.get('extends')}")
                continue
            del entry_v["count_rule"]
            departures.append({"what": what, "id": ident, "why": why, "also": []})
            continue
        if what == "parameter" and why:
            parameters = merged.get("parameters", {}) or {}
            if ident not in parameters:
                problems.append(f"{name}: removes parameter {ident}, which {data.get('extends')} does not have")
                continue
            del parameters[ident]
            departures.append({"what": what, "id": ident, "why": why, "also": []})
            continue
        if what == "objective" and why:
            departures.append(
                {"what": what, "id": ident, "why": why, "also": _remove_objective(merged, ident, problems, name)}
            )
            continue
        if what not in WHERE or not ident or not why:
            problems.append(f"{name}: removed entry {dict(entry)} needs what (one of {', '.join(WHERE)}), id and why")
            continue
        if not _has(base, WHERE[what], ident):
            problems.append(f"{name}: removes {what} {ident}, which {data.get('extends')} does not have")
            continue
        if not _has(merged, WHERE[what], ident):
            earlier = next(
                (d["what"] + " " + d["id"] for d in departures if any(ident in a for a in d["also"])),
                "an earlier removal",
            )
            departures.append({"what": what, "id": ident, "why": why, "also": [f"(went already with {earlier})"]})
            continue
        container = merged
        for key in WHERE[what][:-1]:
            container = container.get(key, {}) or {}
        items = container.get(WHERE[what][-1])
        if isinstance(items, list):
            container[WHERE[what][-1]] = [i for i in items if not (isinstance(i, dict) and str(i.get("id")) == ident)]
        else:
            del items[ident]
        taken: list[str] = []
        for key in list(merged):
            if key not in ("errata", "parameters", "rule_set", "title", "description", "source", "replaced"):
                merged[key] = _scrub(merged[key], ident, taken, key)
        departures.append({"what": what, "id": ident, "why": why, "also": taken})
    return merged, departures
