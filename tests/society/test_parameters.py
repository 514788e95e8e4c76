"""Every parameter of a rule set means something: a norm, a rule of the game or the product's code reads it, and
verification warns of one that nothing reads."""

import ast
from pathlib import Path

import pytest

from webapp.society import SPEC_DIR
from webapp.society.spec import READ_BY_CODE, load_path, load_society
from webapp.society.verification import WARNING, parameters_read, verify

WEBAPP = Path(__file__).resolve().parents[2] / "webapp"
RULE_SETS = ("thesis", "spl-2014", "spl-2023")


def _named_in_code(names: set[str]) -> set[str]:
    """The parameters the product's code names as a string (`p["fieldLength"]`), the registry itself left out."""
    found = set()
    for path in WEBAPP.rglob("*.py"):
        tree = ast.parse(path.read_text())
        registry = [
            range(n.lineno, (n.end_lineno or n.lineno) + 1)
            for n in ast.walk(tree)
            if isinstance(n, ast.Assign) and any(isinstance(t, ast.Name) and t.id == "READ_BY_CODE" for t in n.targets)
        ]
        for node in ast.walk(tree):
            if isinstance(node, ast.Constant) and node.value in names and not any(node.lineno in r for r in registry):
                found.add(node.value)
    return found


def test_the_registry_of_what_code_reads_is_what_the_code_names():
    names = {n for rule_set in RULE_SETS for n in load_society(rule_set).parameters}
    assert _named_in_code(names) == set(READ_BY_CODE)


@pytest.mark.parametrize("rule_set", RULE_SETS)
def test_every_parameter_of_a_shipped_rule_set_is_read(rule_set):
    society = load_society(rule_set)
    assert set(society.parameters) <= parameters_read(society)
    assert [f for f in verify(society) if f.rule == "parameter-read"] == []


def test_a_parameter_nothing_reads_is_a_warning(tmp_path):
    text = (SPEC_DIR / "thesis.yaml").read_text()
    marker = "parameters:\n"
    assert marker in text
    text = text.replace(marker, marker + '  lunchBreak: {value: 30, unit: min, source: "a test of nothing"}\n', 1)
    (tmp_path / "thesis.yaml").write_text(text)
    society = load_path(tmp_path / "thesis.yaml")
    (finding,) = [f for f in verify(society) if f.rule == "parameter-read"]
    assert finding.subject == "lunchBreak" and finding.severity == WARNING and "read by nothing" in finding.message


def test_spl_2023_reads_its_timeout_from_the_gamecontroller_and_drops_the_pushing_count():
    spl = load_society("spl-2023")
    assert spl.parameters["timeoutMax"].seconds == 300 and "GameController 3" in spl.parameters["timeoutMax"].source
    assert "pushingFreeCount" not in spl.parameters and "pushingFreeCount" in load_society("thesis").parameters
    unread = {"teamMessageBudget", "teamMessageBudgetExtra", "timeoutDuration", "refereeTimeoutDuration"}
    assert not (unread | {"mercyRuleGoals", "delayedStateShown"}) & set(spl.parameters)
