"""A rule set's numbers from the GameController's own competition parameters, not retyped.

A rule set's `competition:` names a `params.yaml` of GameController 3 (shipped under `competitions/` with its MIT
notice) and, for each parameter of the rule set it gives, the field it is read from:

    competition:
      params: gc3-2023-07/champions_cup/params.yaml
      source: "GameController 3 of RoboCup 2023 (785860b), config/champions_cup/params.yaml"
      parameters:
        halfDuration: halfDuration                           # {secs, nanos}: seconds
        kickoffReadyMax: setPlays.kickOff.readyDuration
        playersPerTeam: playersPerTeam                       # a number: a count
        incrementBallHolding: penalties.ballHolding.incremental ? penaltyDurationIncrement

`a ? b`: b when a is true, else 0 (an incremental penalty's increment). An imported log carries the same fields in
its metadata (`params.competition`): `parameters_from` reads either.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

COMPETITIONS = Path(__file__).resolve().parent / "competitions"


class CompetitionError(ValueError):
    pass


def _field(params: dict, path: str) -> Any:
    value: Any = params
    for key in path.split("."):
        if not isinstance(value, dict) or key not in value:
            raise CompetitionError(f"the competition's parameters have no {path}")
        value = value[key]
    return value


def _number(value: Any, path: str) -> tuple[float, str]:
    if isinstance(value, dict) and set(value) == {"secs", "nanos"}:
        return value["secs"] + value["nanos"] / 1e9, "s"
    if isinstance(value, bool):
        return float(value), "flag"
    if isinstance(value, (int, float)):
        return value, "count"
    raise CompetitionError(f"{path} is not a number or a duration: {value!r}")


def parameters_from(params: dict, fields: dict[str, str], source: str) -> dict[str, dict]:
    """The rule set's parameters ({value, unit, source}) from a competition's parameters (params.yaml's fields)."""
    out: dict[str, dict] = {}
    for name, path in fields.items():
        path = str(path)
        condition, _, then = (p.strip() for p in path.partition("?"))
        if then:
            value, unit = _number(_field(params, then), then) if bool(_field(params, condition)) else (0, "s")
        else:
            value, unit = _number(_field(params, condition), condition)
        value = int(value) if float(value).is_integer() else value
        out[str(name)] = {"value": value, "unit": unit, "source": f"{source}: {path}"}
    return out


def load(section: dict) -> dict[str, dict]:
    """The parameters a rule set's `competition:` section gives."""
    if not isinstance(section, dict) or not section.get("params") or not isinstance(section.get("parameters"), dict):
        raise CompetitionError("competition needs 'params' (a params.yaml under competitions/) and 'parameters'")
    path = (COMPETITIONS / str(section["params"])).resolve()
    if COMPETITIONS not in path.parents or not path.is_file():
        raise CompetitionError(f"no competition parameters {section['params']} under competitions/")
    params = yaml.safe_load(path.read_text())
    source = str(section.get("source") or f"GameController 3's {section['params']}")
    return parameters_from(params, section["parameters"], source)
