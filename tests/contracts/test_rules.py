"""The rules of role enactment as pure functions."""

from types import SimpleNamespace

from tests.synthetic import AGENTS, CONTRACTS
from webapp.contracts import rules
from webapp.contracts.timeline import RoleTimeline
from webapp.society.spec import load_society

SOCIETY = load_society()
OFFENSIVE = CONTRACTS


def ev(t, seq, act, args):
    return SimpleNamespace(t=t, seq=seq, act=act, args=args)


def test_contracts_at_apply_switches_in_match_time_order():
    switches = [
        ev(90, 2, "swap-roles", {"agents": ["b2", "b3"], "roles": ["defender", "attacker"]}),
        ev(140, 3, "switch-role", {"agent": "b4", "from": "attacker", "to": "defender"}),
    ]
    roles = RoleTimeline(OFFENSIVE, switches)
    assert roles.at(89)["b2"] == "defender"
    at_90 = roles.at(90)
    assert (at_90["b2"], at_90["b3"]) == ("attacker", "defender")
    assert roles.at(200)["b4"] == "defender"
    assert RoleTimeline(OFFENSIVE, list(reversed(switches))).at(200) == roles.at(200)
    assert roles.holder("goalkeeper", 200) == "b1" and roles.role_of("b4", 139.9) == "attacker"
    assert roles.segments(["b2", "b4"], 300) == {
        "b2": [(0.0, 90, "defender"), (90, 300, "attacker")],
        "b4": [(0.0, 140, "attacker"), (140, 300, "defender")],
    }


def test_the_offensive_formation_is_a_complete_full_instantiation():
    model = rules.social_model(SOCIETY, AGENTS, OFFENSIVE)
    assert model.complete and model.fully_instantiated and model.findings == []
    partial = rules.social_model(SOCIETY, AGENTS, {k: v for k, v in OFFENSIVE.items() if k != "h3"})
    assert partial.complete and not partial.fully_instantiated and partial.under_filled == {"a-ref": "1 of 2"}


def test_a_swap_keeps_cardinalities_while_a_lone_switch_may_not():
    assert rules.check_switch(SOCIETY, OFFENSIVE, {"b1": "attacker", "b3": "goalkeeper"}, "coach") == []
    (refusal,) = rules.check_switch(SOCIETY, OFFENSIVE, {"b2": "attacker"}, "coach")
    assert refusal.rule == "cardinality" and "0 defender" in refusal.msg and "4 attacker" in refusal.msg


def test_clause_contradiction_names_the_pair():
    (refusal,) = rules.check_clauses(
        SOCIETY, "b1", "goalkeeper", ["PERMITTED(b1, move(b1, NOT (bipedal AND human-like)))"], ("clauses",)
    )
    assert "PROHIBITED(goalkeeper, move(goalkeeper, NOT (bipedal AND human-like)))" in refusal.msg
    assert (
        rules.check_clauses(
            SOCIETY, "h4", "GC-op", ["IF clockState(half-game) THEN PERMITTED(h4, leave-match)"], ("clauses",)
        )
        == []
    )


def test_protocol_p1_is_the_default_for_the_coach_scenes():
    assert rules.default_protocol(SOCIETY, "message-tactics") == "P1"
    assert rules.default_protocol(SOCIETY, "communicate-coach-message") == "P1"
    assert rules.default_protocol(SOCIETY, "apply-penalty") == "standard"
