"""Every parameter of a rule set means something: a norm, a rule of the game or the product's code reads it, and
verification warns of one that nothing reads."""

import ast
from pathlib import Path

import pytest

from webapp.society import SPEC_DIR, rule_set_names
from webapp.society.spec import READ_BY_CODE, load_path, load_society
from webapp.society.verification import WARNING, parameters_read, verify

WEBAPP = Path(__file__).resolve().parents[2] / "webapp"
RULE_SETS = rule_set_names()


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


@pytest.mark.parametrize(
    ("rule_set", "params"),
    [
        ("spl-2023", "gc3-2023-07/champions_cup/params.yaml"),
        ("spl-2023-shield", "gc3-2023-07/challenge_shield/params.yaml"),
        ("spl-2025", "gc3-2026-03/champions_cup/params.yaml"),
    ],
)
def test_a_gamecontroller_3_rule_set_takes_its_numbers_from_the_gamecontrollers_params(rule_set, params):
    """config/<competition>/params.yaml of RoboCup-SPL/GameController3 (shipped under competitions/ with its MIT
    LICENSE): the rule set's numbers are that file's, read, not retyped."""
    import yaml

    from webapp.society.competition import COMPETITIONS

    raw = yaml.safe_load((COMPETITIONS / params).read_text())
    assert (COMPETITIONS / params).parents[1].joinpath("LICENSE").read_text().startswith("MIT License")
    p = load_society(rule_set).parameters
    assert p["halfDuration"].seconds == raw["halfDuration"]["secs"]
    assert p["halfTimeBreak"].seconds == raw["halfTimeBreakDuration"]["secs"]
    assert p["timeoutMax"].seconds == raw["timeoutDuration"]["secs"]
    assert p["kickoffReadyMax"].seconds == raw["setPlays"]["kickOff"]["readyDuration"]["secs"]
    assert p["playersPerTeam"].value == raw["playersPerTeam"]
    for name, penalty in (("BallHolding", "ballHolding"), ("PlayerPushing", "playerPushing")):
        assert p[f"penalty{name}"].seconds == raw["penalties"][penalty]["duration"]["secs"]
        increment = raw["penaltyDurationIncrement"]["secs"] if raw["penalties"][penalty]["incremental"] else 0
        assert p[f"increment{name}"].seconds == increment
    assert p["penaltyMotionInSet"].seconds == raw["penalties"]["motionInSet"]["duration"]["secs"]
    assert all(params.split("/", 1)[1] in p[n].source for n in ("halfDuration", "penaltyBallHolding"))
    if rule_set == "spl-2025":
        assert p["penaltyMotionInStandby"].seconds == raw["penalties"]["motionInStandby"]["duration"]["secs"]


HSL_DIVISIONS = [
    (f"hsl-2026-{d}-{level}", f"hsl-2026-04/{d}_{level}/params.yaml")
    for d in ("small", "middle", "large")
    for level in ("advanced", "foundation")
]


@pytest.mark.parametrize(("rule_set", "params"), HSL_DIVISIONS)
def test_an_hsl_division_takes_its_numbers_from_its_own_params(rule_set, params):
    """config/<division>/params.yaml of RoboCup-HumanoidSoccerLeague/GameController (30a47f8, April 2026, shipped
    under competitions/hsl-2026-04/ with its MIT LICENSE): each division's rule set reads its own file."""
    import yaml

    from webapp.society.competition import COMPETITIONS

    raw = yaml.safe_load((COMPETITIONS / params).read_text())
    assert (COMPETITIONS / params).parents[1].joinpath("LICENSE").read_text().startswith("MIT License")
    society = load_society(rule_set)
    p = society.parameters
    assert p["playersPerTeam"].value == raw["playersPerTeam"]
    assert society.roles["attacker"].cardinality.together == raw["playersPerTeam"] - 1  # beside the goalkeeper
    assert (
        p["halfDuration"].seconds == raw["halfDuration"]["secs"]
        and p["mercyRule"].value == raw["mercyRuleScoreDifference"]
    )
    assert p["messageBudget"].value == raw["messagesPerTeam"]
    for name, play in (("directFreeKick", "directFreeKick"), ("throwIn", "throwIn"), ("penaltyKick", "penaltyKick")):
        assert p[f"{name}Duration"].seconds == raw["setPlays"][play]["duration"]["secs"]
    for name, penalty in (
        ("Pushing", "pushing"),
        ("ArmsHands", "playingWithArmsHands"),
        ("IncapableRobot", "incapableRobot"),
    ):
        assert p[f"penalty{name}"].seconds == raw["penalties"][penalty]["duration"]["secs"]
    increment = raw["penaltyDurationIncrement"]["secs"]
    assert p["incrementPushing"].seconds == (increment if raw["penalties"]["pushing"]["incremental"] else 0)
    assert all(params.split("/")[1] in p[n].source for n in ("halfDuration", "penaltyPushing"))
    # what the HSL does not have is gone, each with why, and the rule set's page lists it
    gone = {d.id: d.why for d in society.departures if d.what == "parameter"}
    assert rule_set != "hsl-2026-middle-advanced" or {"kickInDuration", "penaltyPlayerStance"} <= gone.keys()
    assert "kickInDuration" not in p and "penaltyPlayerStance" not in p


def test_a_competition_field_that_does_not_exist_is_a_problem_of_the_load(tmp_path):
    from webapp.society.spec import SpecError

    text = (SPEC_DIR / "spl-2023.yaml").read_text().replace("halfDuration: halfDuration", "halfDuration: halfLength", 1)
    (tmp_path / "spl-2023.yaml").write_text(text)
    (tmp_path / "thesis.yaml").write_text((SPEC_DIR / "thesis.yaml").read_text())
    with pytest.raises(SpecError, match="have no halfLength"):
        load_path(tmp_path / "spl-2023.yaml")
