"""The society spec is shared by every request: no caller can change it, and a deep copy is the caller's own."""

import copy
import dataclasses
import json

import pytest

from webapp.society.spec import load_society


@pytest.mark.parametrize("rule_set", ["thesis", "spl-2014", "spl-2023"])
def test_no_caller_changes_the_cached_spec(rule_set):
    society = load_society(rule_set)
    before = json.dumps(society.gamecontroller, sort_keys=True, default=str)
    with pytest.raises(dataclasses.FrozenInstanceError):
        society.rule_set = "mine"  # type: ignore[misc]
    changes = [
        lambda: society.parameters.__setitem__("halfDuration", None),
        lambda: society.roles.pop("goalkeeper"),
        lambda: society.acts.update({}),
        lambda: society.formations.append({}),
        lambda: society.gamecontroller.setdefault("x", 1),
        lambda: next(iter(society.acts.values())).conditions.clear(),
        lambda: society.role_sets["Robots"].append("mascot"),
        lambda: society.game.clear(),
    ]
    for change in changes:
        with pytest.raises(TypeError, match="cannot be changed"):
            change()
    assert "goalkeeper" in society.roles and "Robots" in society.role_sets
    assert json.dumps(society.gamecontroller, sort_keys=True, default=str) == before
    assert load_society(rule_set) is society


def test_a_deep_copy_is_plain_and_changeable_and_equal():
    society = load_society("thesis")
    mine = copy.deepcopy(society.gamecontroller)
    assert type(mine) is dict and mine == society.gamecontroller
    mine["changes"] = {}
    assert society.gamecontroller["changes"]
    assert society.formations == list(society.formations) and isinstance(society.formations, list)
