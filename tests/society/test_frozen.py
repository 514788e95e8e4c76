"""The society spec is shared by every request: no caller can change it, and a deep copy is the caller's own."""

import copy
import dataclasses
import json

import pytest
from pydantic import ValidationError

from webapp.society.spec import load_society


def _dump(society) -> str:
    return json.dumps(
        [society.gamecontroller.model_dump(mode="json"), society.game.model_dump(mode="json")], sort_keys=True
    )


@pytest.mark.parametrize("rule_set", ["thesis", "spl-2014", "spl-2023"])
def test_no_caller_changes_the_cached_spec(rule_set):
    society = load_society(rule_set)
    before = _dump(society)
    with pytest.raises(dataclasses.FrozenInstanceError):
        society.rule_set = "mine"  # type: ignore[misc]
    with pytest.raises(ValidationError, match="frozen"):
        society.role_evolution.switchable = ("coach",)  # type: ignore[misc]
    changes = [
        lambda: society.parameters.__setitem__("halfDuration", None),
        lambda: society.roles.pop("goalkeeper"),
        lambda: society.acts.update({}),
        lambda: society.formations[0].contracts.__setitem__("b1", "coach"),
        lambda: society.gamecontroller.changes[0].values.setdefault(9, "x"),
        lambda: society.gamecontroller.penalties.clear(),
        lambda: next(iter(society.acts.values())).conditions.clear(),
        lambda: society.identifiers.role_sets.pop("Robots"),
        lambda: society.game.penalties.timed.clear(),
        lambda: society.sets.members.__setitem__("Penalty", ()),
    ]
    for change in changes:
        with pytest.raises(TypeError, match="cannot be changed"):
            change()
    assert "goalkeeper" in society.roles and "Robots" in society.role_sets
    assert society.formations[0].contracts["b1"] != "coach" and society.sets.of("Penalty")
    assert _dump(society) == before
    assert load_society(rule_set) is society


def test_a_deep_copy_is_plain_and_changeable_and_equal():
    society = load_society("thesis")
    mine = copy.deepcopy(society.gamecontroller)
    assert mine == society.gamecontroller and type(mine.penalties) is dict
    mine.penalties.clear()
    assert society.gamecontroller.penalties and not mine.penalties
    contracts = copy.deepcopy(society.formations[0].contracts)
    contracts["b1"] = "coach"
    assert society.formations[0].contracts["b1"] != "coach"
