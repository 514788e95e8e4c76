"""The event vocabulary: every recorded act is checked against its signature in the spec.

An unknown act gets the closest names; each argument is checked against its type (a robot of the match, a
violation of the norm library, a penalty, a formula of the norm language, ...). The library's default
sanction fills a penalty left out of decide-penalty.
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping, Sequence
from functools import lru_cache
from typing import Any

from webapp.society import language as lang
from webapp.society.spec import ActSpec, Society

# The role switches (thesis 3.2.3): acts of the contracts, recorded through their own endpoint, which checks the
# role rules a signature cannot.
SWITCH_ACTS = ("switch-role", "swap-roles")
OWN_ENDPOINT = dict.fromkeys(SWITCH_ACTS, "/role-switches")


def closest(society: Society, act: str, n: int = 4) -> list[str]:
    names = list(society.acts)
    near = difflib.get_close_matches(act, names, n=n, cutoff=0.4)
    return near or sorted(names)[:n]


@lru_cache(maxsize=256)
def allowed_values(society: Society, type_name: str) -> tuple[str, ...] | None:
    """The values an argument type allows, or None when any text of the type does (a frozen spec: cached)."""
    spec = society.act_types.get(type_name)
    if not spec:
        return None
    return (*spec.values, *(society.sets.of(spec.set) if spec.set else ()), *spec.also)


def check_value(society: Society, type_name: str, value: Any, agents: Mapping[str, str]) -> str | None:
    """Why a value does not fit its type, or None."""
    if type_name == "bool":
        return None if isinstance(value, bool) else "must be true or false"
    if type_name == "seconds":
        ok = isinstance(value, (int, float)) and not isinstance(value, bool) and 0 <= value <= 1e6
        return None if ok else "must be a number of seconds from 0"
    if type_name in ("agents", "roles"):
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            return "must be a list of names"
        return None
    if not isinstance(value, str) or not value:
        return "must be a non-empty text"
    if len(value) > 200:
        return "must be at most 200 characters"
    if type_name == "robot":
        return None if agents.get(value) == "robot" else f"'{value}' is not a robot of this match"
    if type_name == "agent":
        return None if value in agents else f"'{value}' is not an agent of this match"
    if type_name == "role":
        return None if value in society.roles else f"'{value}' is not a role"
    if type_name == "receiver":
        if value in agents or value in society.roles or value in society.role_sets:
            return None
        receivers: tuple[str, ...] = allowed_values(society, "receiver") or ()
        return None if value in receivers else f"'{value}' is no agent, role or group ({', '.join(receivers)})"
    if type_name == "formula":
        return _formula_problem(value) or _placeholder_in(society, value, agents)
    allowed = allowed_values(society, type_name)
    if allowed is not None and value not in allowed:
        return f"'{value}' is not one of {', '.join(allowed)}"
    return None


def _placeholder_in(society: Society, value: str, agents: Mapping[str, str]) -> str | None:
    """An act inside a formula that names a role, a set or a variable where it needs an agent of the match:
    what was recorded would not say who (decide-penalty(Robots, ...))."""
    if not agents:
        return None
    for node in _walked(value):
        if not isinstance(node, lang.Atom) or node.pred not in society.acts:
            continue
        spec = society.acts[node.pred]
        args = list(node.args)[1:] if len(node.args) == len(spec.pattern) + 1 else list(node.args)
        for name, term in zip(spec.pattern, args, strict=False):
            arg = spec.arg(name)
            if arg is None or arg.type not in ("robot", "agent") or not isinstance(term, lang.Name):
                continue
            if term.text not in agents:
                keys = sorted(k for k, kind in agents.items() if arg.type == "agent" or kind == "robot")
                return (
                    f"{node.pred} in '{value}' names '{term.text}' as its {name}, which is no agent of this match: "
                    f"record the agent's key ({', '.join(keys[:8])}, ...)"
                )
    return None


@lru_cache(maxsize=8192)
def _walked(value: str) -> tuple:
    return tuple(lang.walk(lang.parse_formula(value)))


@lru_cache(maxsize=8192)
def _formula_problem(value: str) -> str | None:
    # Acts repeat their contents (apply-penalty(b3, ...)): parse each text once.
    try:
        lang.parse_formula(value)
    except lang.NormSyntaxError as exc:
        return f"is not a formula of the norm language ({exc.line}:{exc.column}: {exc.reason})"
    return None


def check_event(
    society: Society, act: str, args: dict, agents: Mapping[str, str], loc: Sequence
) -> tuple[list[dict], dict]:
    """Problems of one event (FastAPI's shape) and its args with defaults filled in."""
    if act in OWN_ENDPOINT:
        return [
            {
                "loc": [*loc, "act"],
                "msg": f"record {act} through POST /api/matches/{{id}}{OWN_ENDPOINT[act]}, which checks the role rules",
                "type": "own_endpoint",
            }
        ], args
    spec: ActSpec | None = society.acts.get(act)
    if spec is None:
        return [
            {
                "loc": [*loc, "act"],
                "msg": f"unknown act '{act}'; the closest are {', '.join(closest(society, act))}",
                "type": "unknown_act",
                "ctx": {"closest": closest(society, act)},
            }
        ], args
    problems = []
    known = {a.name for a in spec.args}
    for name in args:
        if name not in known:
            listed = ", ".join(sorted(known)) or "none"
            problems.append(
                {
                    "loc": [*loc, "args", name],
                    "msg": f"{act} takes no argument '{name}'; its arguments are {listed}",
                    "type": "unknown_argument",
                }
            )
    filled = dict(args)
    if act == "decide-penalty" and "penalty" not in filled and isinstance(filled.get("violation"), str):
        default = default_sanction(society, filled["violation"])
        if default:
            filled["penalty"] = default
    for arg in spec.args:
        if arg.name not in filled:
            if not arg.optional:
                problems.append(
                    {
                        "loc": [*loc, "args", arg.name],
                        "msg": f"{act} needs '{arg.name}' ({arg.type})",
                        "type": "missing",
                    }
                )
            continue
        why = check_value(society, arg.type, filled[arg.name], agents)
        if why:
            problems.append({"loc": [*loc, "args", arg.name], "msg": why, "type": "invalid_argument"})
    return problems, filled


def default_sanction(society: Society, violation: str) -> str | None:
    """The norm library's default penalty for a violation, when it names exactly one."""
    entry = society.violation(violation)
    if entry and " OR " not in entry.sanction and entry.sanction in set(society.penalties) | {"definiteRemoval"}:
        return entry.sanction
    return None
