"""The spec holds what the thesis defines: counts, names, results, parameters, rule sets."""

import pytest

from webapp.society import SPEC_DIR, patterns, rule_set_names
from webapp.society.export import is_part_of_closure, society_json
from webapp.society.spec import SpecError, load_path, load_society
from webapp.society.verification import achieved


@pytest.fixture(scope="module")
def thesis():
    return load_society("thesis")


def test_rule_sets():
    assert rule_set_names()[:5] == ("thesis", "spl-2014", "spl-2023", "spl-2023-shield", "spl-2025")
    hsl = tuple(f"hsl-2026-{d}-{level}" for d in ("large", "middle", "small") for level in ("advanced", "foundation"))
    assert rule_set_names()[5:] == hsl  # one a division of the HSL's GameController of 2026


def test_identifiers(thesis):
    sets = thesis.identifiers.sets
    assert sets["Agents"] == tuple(f"a{i}" for i in range(1, 12))
    assert sets["Robots"] == tuple(f"b{i}" for i in range(1, 7)) and sets["Humans"] == tuple(
        f"h{i}" for i in range(1, 6)
    )
    assert sets["Players"] == tuple(f"p{i}" for i in range(1, 6)) and sets["FieldPlayers"] == ("p2", "p3", "p4", "p5")
    assert sets["Roles_R"] == ("goalkeeper", "defender", "attacker", "coach")
    assert sets["Roles_H"] == ("h-ref", "a-ref", "GC-op", "h-tm")


def test_eight_roles_with_kind_type_and_cardinality(thesis):
    expected = {
        "coach": ("robot", "operational", 1, 1),
        "goalkeeper": ("robot", "operational", 1, 1),
        "defender": ("robot", "operational", 1, 4),
        "attacker": ("robot", "operational", 0, 3),
        "h-tm": ("human", "operational", 1, None),
        "h-ref": ("human", "institutional", 1, 1),
        "a-ref": ("human", "institutional", 2, 2),
        "GC-op": ("human", "institutional", 1, 1),
    }
    assert set(thesis.roles) == set(expected)
    for rid, (kind, rtype, lo, hi) in expected.items():
        role = thesis.roles[rid]
        assert (role.kind, role.type, role.cardinality.min, role.cardinality.max) == (kind, rtype, lo, hi), rid
        assert role.objectives, rid
    assert (
        thesis.roles["attacker"].cardinality.complement_of == "defender"
        and thesis.roles["attacker"].cardinality.together == 4
    )


def test_role_tables_have_their_objectives_rights_and_norms(thesis):
    coach = thesis.roles["coach"]
    assert [o.text.text for o in coach.objectives] == ["messaged-tactics", "followed-rules"]
    assert [s.id for s in coach.sub_objectives] == ["Πo1", "Πo1'"]  # the alternatives of 3.2.3
    assert [r.text for r in coach.rights] == ["message-via-GC-op", "decide-tactic(coach, Tactics)"]
    assert len(coach.norms) == 4
    counts = {rid: (len(r.objectives), len(r.rights), len(r.norms)) for rid, r in thesis.roles.items()}
    assert counts == {
        "coach": (2, 2, 4),
        "goalkeeper": (2, 3, 4),
        "attacker": (3, 0, 9),
        "defender": (3, 0, 9),
        "h-tm": (2, 3, 5),
        "a-ref": (2, 2, 3),
        "h-ref": (4, 3, 8),
        "GC-op": (3, 2, 8),
    }


def test_the_field_player_group(thesis):
    fp = thesis.groups["FP"]
    assert fp.roles == ("attacker", "defender") and len(fp.norms) == 6 and fp.table == "3.6"


def test_every_scene_of_table_3_7_and_appendix_c_with_its_result_predicates(thesis):
    expected = {
        "penalty-decision": [["decide-penalty"], ["request"]],
        "apply-penalty": [["apply-penalty"]],
        "maintain-robots": [["request"], ["repair"]],
        "request-decision": [["decide-request"], ["request"]],
        "apply-request": [["apply-request"]],
        "message-tactics": [["send-message"]],
        "communicate-coach-message": [["inform", "display"], ["drop"]],
        "help-FP": [["help"]],
        "kick-off": [["inform"]],
        "standard-removal-penalty": [["apply-penalty"]],
        "help-defend-goal": [],
        "block-player": [],
        "score-goal": [],
        "defend-goal": [],
    }
    assert set(thesis.scenes) == set(expected)
    for sid, results in expected.items():
        assert [achieved(r.text.tree) for r in thesis.scenes[sid].results] == results, sid
    assert thesis.scenes["kick-off"].special and thesis.scenes["standard-removal-penalty"].special
    overview_ids = {s.id for s in thesis.scenes.values() if s.overview}
    assert len(overview_ids) == 12  # Table 3.7's rows


def test_landmark_patterns_are_partial_orders(thesis):
    order = {sid: patterns.order_edges(s.pattern.tree) for sid, s in thesis.scenes.items() if s.pattern}
    assert order["penalty-decision"] == {("l1", "l2"), ("l2", "l3")}  # λ1 ≤ λ2 ≤ λ3 (Figure 3.3)
    assert order["help-FP"] == {("l1", "l2"), ("l1", "l3")}  # λ1 ≤ (λ2 ∨ λ3) (Figure 3.4)
    rd = thesis.scenes["request-decision"].pattern.tree
    assert patterns.alternatives(rd) == [{"l1", "l2", "l3", "l4"}, {"l1", "l5", "l6"}]  # accept or reject
    assert patterns.complete(rd, {"l1", "l5", "l6"}) and not patterns.complete(rd, {"l1", "l2", "l3"})


def test_structures_and_role_evolution(thesis):
    connections = {tuple(c) for st in thesis.structures.list for c in st.connections}
    assert {("penalty-decision", "apply-penalty"), ("message-tactics", "communicate-coach-message")} <= connections
    assert thesis.role_evolution.switchable == ("goalkeeper", "defender", "attacker")
    assert set(thesis.role_evolution.fixed) == {"coach", "h-ref", "a-ref", "GC-op", "h-tm"}


def test_timing_parameters_each_with_a_source(thesis):
    p = thesis.parameters
    assert (p["srpDuration"].seconds, p["srpWarningAt"].seconds, p["kickoffReadyMax"].seconds) == (45, 35, 45)
    assert (p["gameStuck"].seconds, p["timeoutMax"].seconds, p["readyToPlayMax"].seconds) == (15, 300, 120)
    assert (
        p["ballHoldingMax"].seconds,
        p["fallenGetUp"].seconds,
        p["fallenDefiniteRemoval"].seconds,
        p["inactiveAfter"].seconds,
    ) == (10, 5, 20, 10)
    assert (p["msgMaxBytes"].value, p["msgMinInterval"].seconds) == (20, 10)
    assert all(param.source for param in p.values())


def test_spl_2014_overrides_only_the_coach_message_parameters(thesis):
    spl = load_society("spl-2014")
    changed = {n for n in thesis.parameters if thesis.parameters[n] != spl.parameters[n]}
    assert changed == {"msgMaxBytes", "msgDelayMin", "msgDelayMax", "coachMessageVersion"}
    assert (thesis.parameters["coachMessageVersion"].value, spl.parameters["coachMessageVersion"].value) == (3, 2)
    assert (
        spl.parameters["msgMaxBytes"].value,
        spl.parameters["msgDelayMin"].value,
        spl.parameters["msgDelayMax"].value,
    ) == (40, 3, 6)
    assert spl.roles.keys() == thesis.roles.keys() and spl.extends == "thesis"


def test_a_derived_rule_set_changes_parameters_removes_and_replaces_only(tmp_path):
    (tmp_path / "thesis.yaml").write_text((SPEC_DIR / "thesis.yaml").read_text())
    (tmp_path / "odd.yaml").write_text(
        "rule_set: odd\nextends: thesis\nroles: []\nparameters:\n  shoeSize: {value: 3, unit: count, source: x}\n"
        "added_parameters:\n  srpDuration: {value: 3, unit: s, source: x}\n"
        "removed:\n  - {what: role, id: juggler, why: none}\n  - {what: scene, id: kick-off}\n"
        "replaced:\n  nowhere: {why: x, with: 1}\n"
    )
    with pytest.raises(SpecError) as info:
        load_path(tmp_path / "odd.yaml")
    problems = info.value.problems
    assert any("replaces whole sections only; found roles" in p for p in problems)
    assert any("overrides parameter shoeSize, which thesis does not define" in p for p in problems)
    assert any("adds parameter srpDuration, which thesis defines already" in p for p in problems)
    assert any("removes role juggler, which thesis does not have" in p for p in problems)
    assert any("needs what" in p and "kick-off" in p for p in problems)  # a removal without why
    assert any("replaces nowhere, which thesis does not have" in p for p in problems)


def test_spl_2023_takes_the_coach_out_with_everything_formal_that_names_it(thesis):
    today = load_society("spl-2023")
    assert set(thesis.roles) - set(today.roles) == {"coach"}
    assert "message-tactics" not in today.scenes and "kick-off" in today.scenes
    assert today.formations and all("coach" not in f.contracts.values() for f in today.formations)
    assert not [n for n in today.roles["GC-op"].norms if "coach" in n.text]
    assert {m.id for m in thesis.monitor_norms} - {m.id for m in today.monitor_norms} == {
        "check-each-message",
        "drop-failing-message",
    }


def test_norm_library(thesis):
    assert thesis.violation_ids == list(thesis.sets.of("Violations"))
    assert {v.key: v.sanction for v in thesis.violations} == {
        "Locomotion": "HrefDecision",
        "BallHolding": "standardRemovalPenalty",
        "Jamming": "disqualification OR HrefDecision",
        "IllegalDefender": "standardRemovalPenalty",
        "Pushing": "standardRemovalPenalty",
        "ArmPlay": "standardRemovalPenalty",
        "LeavingField": "standardRemovalPenalty",
        "DamagingField": "standardRemovalPenalty",
        "CoachMotion": "disqualification",
        "Inactive.1": "standardRemovalPenalty",
        "Inactive.2": "definiteRemoval",
    }
    assert [g.id for g in thesis.game_situations] == ["GoalSaved", "GoalScored", "GoalScoredNotCounted", "GameStuck"]
    pushing = thesis.violation("Pushing")
    assert pushing is not None and pushing.count_rule is not None and pushing.count_rule.free == "$pushingFreeCount"
    assert len(thesis.predicates) == 17


def test_ontology_and_sets(thesis):
    closure = is_part_of_closure(thesis)
    assert ("ownPenaltyArea", "field") in closure and ("oppGoalArea", "field") in closure  # transitive
    assert ("ownPenaltyArea", "oppHalf") not in closure
    assert thesis.sets.of("RobotState") == ("ready", "set", "playing", "penalized", "finished")
    assert thesis.penalties == ["standardRemovalPenalty", "pickup-removal-noreturn", "disqualification"]
    assert [t.text for t in thesis.set_items["Msg-Requirements"]][:2] == ["human-readable", "noNumbers"]


def test_norm_analysis_examples(thesis):
    assert [a.id for a in thesis.norm_analysis] == ["coach-message", "apply-request", "goalkeeper-privilege"]
    assert thesis.norm_analysis_norms["goalkeeper-privilege"].formal() == "P_goalkeeper(in(goalkeeper, ownPenaltyArea))"


def test_json_export_carries_both_notations(thesis):
    data = society_json(thesis)
    role = next(r for r in data["roles"] if r["id"] == "a-ref")
    assert role["norms"][0]["formal"].startswith("D_h-ref request(h-ref, a-ref, apply-request")
    assert len(data["scenes"]) == 14 and data["dependencies"]
