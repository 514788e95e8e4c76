"""Verification: the thesis spec has exactly its real gaps; each rule trips on a spec broken for it."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from webapp.society.spec import load_path, load_society
from webapp.society.verification import ERROR, RULES, WARNING, summary, verify

# The gaps the thesis admits or shows (each with its source in thesis.yaml's known_gaps).
REAL_GAPS = (
    {("om1-scene-roles-exist", s) for s in ("block-player:Opponent", "score-goal:Opponent", "kick-off:Opponents")}
    | {
        ("om2-result-is-objective", "communicate-coach-message.r1:display"),
        ("norm-holder-in-role", "a-ref.norms[3]"),
        ("sanction-in-penalty-set", "Inactive.2:definiteRemoval"),
        ("rsct-prose-agrees", "market"),
    }
    | {
        ("om3-objective-has-scene", s)
        for s in (
            "goalkeeper.o1",
            "attacker.o1",
            "defender.o1",
            "defender.o2",
            "GC-op.o1",
            "h-ref.o4",
            "coach.o2",
            "goalkeeper.o2",
            "attacker.o3",
            "defender.o3",
            "h-tm.o2",
            "h-ref.o1",
            "GC-op.o2",
        )
    }
    | {("scene-has-script", s) for s in ("help-defend-goal", "block-player", "score-goal", "defend-goal")}
    | {
        ("dependency-typed-by-rsct", s)
        for s in (
            "GC-op->attacker",
            "GC-op->coach",
            "GC-op->defender",
            "GC-op->goalkeeper",
            "GC-op->h-ref",
            "a-ref->attacker",
            "a-ref->coach",
            "a-ref->defender",
            "a-ref->goalkeeper",
            "a-ref->h-ref",
            "attacker->h-ref",
            "coach->GC-op",
            "coach->h-ref",
            "defender->h-ref",
            "goalkeeper->h-ref",
            "h-tm->a-ref",
            "h-tm->attacker",
            "h-tm->coach",
            "h-tm->defender",
            "h-tm->goalkeeper",
        )
    }
)


@pytest.mark.parametrize("rule_set", ["thesis", "spl-2014"])
def test_the_spec_reports_exactly_the_real_gaps(rule_set):
    findings = verify(load_society(rule_set))
    assert summary(findings)[ERROR] == 0, [f.message for f in findings if f.severity == ERROR]
    assert {(f.rule, f.subject) for f in findings} == REAL_GAPS
    assert all(f.severity == WARNING and f.admitted_by and f.source for f in findings)


WARNS = {"parameter-read"}  # the rules whose findings are warnings by nature: the spec still loads and runs


def _errors(path: Path, rule: str) -> list:
    severity = WARNING if rule in WARNS else ERROR
    findings = [f for f in verify(load_path(path)) if f.rule == rule and f.severity == severity]
    assert findings, f"{rule} did not trip"
    return findings


CASES = {
    "om1-scene-roles-exist": [
        (
            '      - {role: GC-op, count: "1"}\n      - {role: coach, count: "1"}',
            '      - {role: GC-op, count: "1"}\n      - {role: referee, count: "1"}',
        )
    ],
    "om2-result-is-objective": [
        ('text: "DONE(a-ref, apply-penalty(Robots, Penalty))"}', 'text: "DONE(a-ref, celebrate(Robots, Penalty))"}')
    ],
    "om3-objective-has-scene": [
        (
            '      - {id: o2, text: "apply-penalty(Robots, Penalty)"}',
            '      - {id: o2, text: "apply-penalty(Robots, Penalty)"}\n      - {id: o3, text: "danced(a-ref)"}',
        )
    ],
    "om4-group-norms-consistent": [
        ('      - "PROHIBITED(FP, push(Opponent))"', '      - "PERMITTED(FP, damage(Field))"')
    ],
    "role-has-objective": [
        (
            '    objectives:\n      - {id: o1, text: "maintained-robots"}\n      - {id: o2, text: "followed-rules"}',
            "    objectives: []",
        )
    ],
    "role-identity": [
        (
            '      - {id: o1, text: "helped-defend-goal(defender, ownGoal)"}\n      - '
            '{id: o2, text: "blocked-player(defender, Opponents)"}\n      - {id: o3, text: "followed-rules"}',
            '      - {id: o1, text: "scored-goal(attacker, oppGoal)"}\n      - '
            '{id: o2, text: "helped(attacker, FieldPlayers)"}\n      - {id: o3, text: "followed-rules"}',
        )
    ],
    "unique-ids": [
        (
            '{id: l2, label: "λ2", text: "DONE(a-ref, apply-penalty(b, p))"}',
            '{id: l1, label: "λ2", text: "DONE(a-ref, apply-penalty(b, p))"}',
        )
    ],
    "scene-results": [
        (
            'text: "DONE(a-ref, apply-request(h-tm, pickup(Robots)))"}',
            'text: "DONE(a-ref, apply-penalty(Robots, Penalty))"}',
        )
    ],
    "scene-has-script": [
        (
            "  - id: defend-goal\n",
            "  - id: cheer\n    overview: {roles: [coach], connected_to: [], source: x}\n  - id: defend-goal\n",
        )
    ],
    "landmark-connected": [
        (
            'pattern: "l1 BEFORE l2 BEFORE l3"\n    pattern_source: "Figure 3.3',
            'pattern: "l1 BEFORE l2"\n    pattern_source: "Figure 3.3',
        )
    ],
    "role-enacted": [
        (
            "groups:\n",
            "  - id: mascot\n    name: Mascot\n    kind: robot\n    type: operational\n    objectives:\n      "
            '- {id: o1, text: "entertained(society)"}\ngroups:\n',
        )
    ],
    "norm-holder-in-role": [
        (
            '      - "PERMITTED(coach, have-clothes(anyColor, anyPattern))"',
            '      - "PERMITTED(GC-op, have-clothes(anyColor, anyPattern))"',
        )
    ],
    "role-obliged-and-forbidden": [
        (
            '      - "PERMITTED(coach, have-clothes(anyColor, anyPattern))"',
            '      - "PERMITTED(coach, move(NOT (head AND arms)))"',
        )
    ],
    "parameter-read": [
        ("  lineWidth: {value: 50,", "  lunchBreak: {value: 30, unit: min, source: x}\n  lineWidth: {value: 50,")
    ],
    "sanction-in-penalty-set": [("      sanction: disqualification\n", "      sanction: yellowCard\n")],
    "dependency-targets-exist": [
        (
            "{objective: maintain-robots, depends_on: [Robots, h-ref, a-ref]}",
            "{objective: maintain-robots, depends_on: [Robots, h-ref, a-ref, Spectators]}",
        )
    ],
    "dependency-typed-by-rsct": [('"GC-op->attacker", ', "")],
    "rsct-prose-agrees": [
        ("{type: network, between: [attacker, defender, goalkeeper]", "{type: network, between: [attacker, coach]")
    ],
    "corrections-roles": [("    h-ref: [h-ref, a-ref]\n", "    h-ref: [h-ref, a-referee]\n")],
    "formations-valid": [
        (
            "contracts: {b1: goalkeeper, b2: defender, b3: attacker,",
            "contracts: {b1: goalkeeper, b2: h-ref, b3: attacker,",
        )
    ],
}


def test_every_rule_has_a_broken_fixture():
    assert set(CASES) == set(RULES)


@pytest.mark.parametrize("rule", sorted(CASES))
def test_each_rule_trips_on_a_spec_broken_for_it(broken_spec, rule):
    findings = _errors(broken_spec(*CASES[rule]), rule)
    assert all(f.message and f.subject for f in findings)


def test_a_listed_gap_that_is_no_longer_found_is_reported(broken_spec):
    path = broken_spec(
        (
            "subjects: [help-defend-goal, block-player, score-goal, defend-goal]",
            "subjects: [help-defend-goal, block-player, score-goal, defend-goal, penalty-decision]",
        )
    )
    findings = [f for f in verify(load_path(path)) if f.rule == "known-gap-found"]
    assert [f.subject for f in findings] == ["scene-has-script:penalty-decision"]


def test_touchline_verify_exit_codes_and_json(broken_spec):
    exe = str(Path(sys.executable).with_name("touchline"))
    ok = subprocess.run([exe, "verify", "--json"], capture_output=True, text=True)
    assert ok.returncode == 0
    report = json.loads(ok.stdout)
    assert report["summary"] == {"error": 0, "warning": len(REAL_GAPS), "info": 0}
    broken = broken_spec(*CASES["role-enacted"])
    bad = subprocess.run([exe, "verify", "--file", str(broken)], capture_output=True, text=True)
    assert bad.returncode == 1 and "role-enacted" in bad.stdout and "mascot" in bad.stdout
    unreadable = broken_spec(
        ('"PROHIBITED(coach, communicate(coach, Robots, direct))"', '"PROHIBITED(coach, communicate(coach"')
    )
    syntax = subprocess.run([exe, "verify", "--file", str(unreadable)], capture_output=True, text=True)
    assert syntax.returncode == 2 and "broken.yaml:" in syntax.stderr and "ends too early" in syntax.stderr
    unknown = subprocess.run([exe, "verify", "--rule-set", "spl-1999"], capture_output=True, text=True)
    assert unknown.returncode == 2 and "unknown rule set" in unknown.stderr
