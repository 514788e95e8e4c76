import pytest

from tests.helpers import make_match


def _contract(client, mid, agent, role, clauses=None):
    return client.post(f"/api/matches/{mid}/contracts", json={"agent": agent, "role": role, "clauses": clauses or []})


@pytest.fixture
def formed(client, match):
    r = client.post(f"/api/matches/{match['id']}/formation", json={"formation": "offensive"})
    assert r.status_code == 200, r.text
    return match["id"]


def test_the_offensive_formation_is_one_action(client, match):
    mid = match["id"]
    r = client.post(f"/api/matches/{mid}/formation", json={"formation": "offensive"})
    assert r.status_code == 200
    assert {c["agent"]: c["role"] for c in r.json()} == {
        "b1": "goalkeeper",
        "b2": "defender",
        "b3": "attacker",
        "b4": "attacker",
        "b5": "attacker",
        "b6": "coach",
        "h1": "h-ref",
        "h2": "a-ref",
        "h3": "a-ref",
        "h4": "GC-op",
        "h5": "h-tm",
    }
    model = client.get(f"/api/matches/{mid}/social-model").json()
    assert model["complete"] and model["fully_instantiated"] and model["missing_roles"] == []
    r = client.post(f"/api/matches/{mid}/formation", json={"formation": "defensive"})
    assert [c["role"] for c in r.json() if c["agent"] in ("b3", "b4", "b5")] == ["defender", "defender", "attacker"]


def test_completeness_names_the_missing_roles(client, match):
    mid = match["id"]
    assert _contract(client, mid, "b1", "goalkeeper").status_code == 201
    assert _contract(client, mid, "h1", "h-ref").status_code == 201
    model = client.get(f"/api/matches/{mid}/social-model").json()
    assert not model["complete"] and not model["fully_instantiated"]
    assert set(model["missing_roles"]) == {"coach", "defender", "attacker", "h-tm", "a-ref", "GC-op"}
    assert "b2" in model["unassigned_agents"] and "o1" not in model["unassigned_agents"]
    assert any("role coach has no contract" in f for f in model["findings"])


@pytest.mark.parametrize(
    ("agent", "role", "field", "reason", "rule"),
    [
        ("b9", "goalkeeper", "agent", "unknown agent 'b9'", "unknown_agent"),
        ("b1", "striker", "role", "unknown role 'striker'", "unknown_role"),
        ("b2", "h-ref", "role", "b2 is a robot; h-ref is a human role", "kind"),
        ("h2", "attacker", "role", "h2 is a human; attacker is a robot role", "kind"),
        ("o1", "attacker", "agent", "Opponent's robot", "opponent"),
    ],
)
def test_refusals_name_the_rule(client, match, agent, role, field, reason, rule):
    r = _contract(client, match["id"], agent, role)
    assert r.status_code == 422
    (problem,) = r.json()["detail"]
    assert problem["loc"] == ["body", field] and reason in problem["msg"] and problem["type"] == rule
    assert client.get(f"/api/matches/{match['id']}/contracts").json() == []


def test_one_role_only_and_cardinalities(client, match):
    mid = match["id"]
    assert _contract(client, mid, "h1", "h-ref").status_code == 201
    r = _contract(client, mid, "h1", "a-ref")
    assert r.status_code == 422 and "one role and one role only" in r.json()["detail"][0]["msg"]
    r = _contract(client, mid, "h2", "h-ref")
    assert r.status_code == 422 and "a second h-ref is refused" in r.json()["detail"][0]["msg"]
    assert _contract(client, mid, "h2", "a-ref").status_code == 201
    assert _contract(client, mid, "h3", "a-ref").status_code == 201
    r = _contract(client, mid, "h4", "a-ref")
    assert r.status_code == 422 and "a third a-ref is refused" in r.json()["detail"][0]["msg"]
    for agent, role in (("b1", "defender"), ("b2", "defender"), ("b3", "attacker"), ("b4", "attacker")):
        assert _contract(client, mid, agent, role).status_code == 201
    r = _contract(client, mid, "b5", "attacker")
    assert r.status_code == 422 and "together are at most 4 field players" in r.json()["detail"][0]["msg"]


def test_clauses_must_parse_and_not_contradict_the_role(client, match):
    mid = match["id"]
    ok = _contract(client, mid, "h4", "GC-op", ["IF clockState(half-game) THEN PERMITTED(h4, leave-match)"])
    assert ok.status_code == 201 and ok.json()["clauses"] == [
        "IF clockState(half-game) THEN PERMITTED(h4, leave-match)"
    ]
    bad = _contract(client, mid, "b6", "coach", ["PERMITTED(b6, communicate(b6, Robots, direct))"])
    assert bad.status_code == 422
    problem = bad.json()["detail"][0]
    assert problem["loc"] == ["body", "clauses", 0] and problem["type"] == "clause_contradicts_norm"
    assert "PROHIBITED(coach, communicate(coach, Robots, direct))" in problem["msg"]
    syntax = _contract(client, mid, "b6", "coach", ["PERMITTED(b6, leave"])
    assert (
        syntax.status_code == 422
        and syntax.json()["detail"][0]["type"] == "clause_syntax"
        and "1:20" in syntax.json()["detail"][0]["msg"]
    )


def test_role_switches_are_events_and_contracts_at_t(client, formed):
    mid = formed
    r = client.post(f"/api/matches/{mid}/role-switches", json={"t": 90, "swap": ["b2", "b3"], "decided_by": "coach"})
    assert r.status_code == 201, r.text
    event = r.json()
    assert (
        event["act"] == "swap-roles" and event["actor"] == "b6" and event["args"]["roles"] == ["defender", "attacker"]
    )
    r = client.post(
        f"/api/matches/{mid}/role-switches",
        json={"t": 140, "agent": "b4", "role": "defender", "decided_by": "dynamic-role-switching"},
    )
    assert r.status_code == 201 and r.json()["actor"] == "b4"

    def roles(t):
        return {c["agent"]: c["role"] for c in client.get(f"/api/matches/{mid}/social-model?t={t}").json()["contracts"]}

    assert roles(89.9)["b2"] == "defender" and roles(90)["b2"] == "attacker" and roles(90)["b3"] == "defender"
    assert roles(139)["b4"] == "attacker" and roles(140)["b4"] == "defender"
    assert [e["act"] for e in client.get(f"/api/matches/{mid}/events").json()] == ["swap-roles", "switch-role"]


@pytest.mark.parametrize(
    ("body", "field", "reason"),
    [
        ({"t": 10, "agent": "b6", "role": "attacker", "decided_by": "coach"}, "agent", "coach, which never evolves"),
        ({"t": 10, "agent": "h1", "role": "a-ref", "decided_by": "coach"}, "agent", "h-ref, which never evolves"),
        (
            {"t": 10, "agent": "b3", "role": "coach", "decided_by": "coach"},
            "role",
            "only attacker, defender, goalkeeper switch",
        ),
        ({"t": 10, "agent": "b1", "role": "attacker", "decided_by": "coach"}, "role", "would have 0 goalkeeper"),
        (
            {"t": 10, "agent": "b3", "role": "goalkeeper", "decided_by": "referee"},
            "decided_by",
            "decided by dynamic-role-switching or coach",
        ),
        (
            {"t": 10, "agent": "b3", "role": "defender", "decided_by": "coach", "actor": "b3"},
            "actor",
            "the coach is b6",
        ),
        ({"t": 10, "swap": ["b3", "b3"], "decided_by": "coach"}, "swap", "two different players"),
        ({"t": 10, "agent": "b3", "decided_by": "coach"}, "body", "give agent and role"),
    ],
)
def test_role_evolution_refusals(client, formed, body, field, reason):
    r = client.post(f"/api/matches/{formed}/role-switches", json=body)
    assert r.status_code == 422, r.text
    problem = r.json()["detail"][0]
    assert problem["loc"][-1] == field and reason in problem["msg"], problem
    assert client.get(f"/api/matches/{formed}/events").json() == []


def test_switches_come_in_time_order(client, formed):
    ok = client.post(
        f"/api/matches/{formed}/role-switches", json={"t": 50, "swap": ["b2", "b4"], "decided_by": "coach"}
    )
    assert ok.status_code == 201
    late = client.post(
        f"/api/matches/{formed}/role-switches", json={"t": 40, "swap": ["b2", "b5"], "decided_by": "coach"}
    )
    assert late.status_code == 422 and late.json()["detail"][0]["loc"] == ["body", "t"]


def test_initial_contracts_are_fixed_once_the_match_is_live(client, app, formed):
    from sqlmodel import Session

    from webapp.models import Match, MatchStatus

    with Session(app.state.engine) as s:
        m = s.get(Match, formed)
        m.status = MatchStatus.live
        s.add(m)
        s.commit()
    r = client.post(f"/api/matches/{formed}/formation", json={"formation": "defensive"})
    assert r.status_code == 409 and "role switch" in r.json()["detail"][0]["msg"]
    assert client.delete(f"/api/matches/{formed}/contracts/b2").status_code == 409


def test_a_contract_is_removed_during_set_up(client, formed):
    assert client.delete(f"/api/matches/{formed}/contracts/b2").status_code == 204
    assert "b2" not in {c["agent"] for c in client.get(f"/api/matches/{formed}/contracts").json()}
    assert client.delete(f"/api/matches/{formed}/contracts/b2").status_code == 404


def test_unknown_formation_and_missing_agents(client):
    mid = make_match(client)["id"]
    r = client.post(f"/api/matches/{mid}/formation", json={"formation": "offensive"})
    assert r.status_code == 422 and "lacks" in r.json()["detail"][0]["msg"]
    r = client.post(f"/api/matches/{mid}/formation", json={"formation": "diamond"})
    assert r.status_code == 422 and "offensive, defensive" in r.json()["detail"][0]["msg"]


def test_interaction_contracts_and_im_completeness(client, formed):
    mid = formed
    r = client.post(
        f"/api/matches/{mid}/interaction-contracts",
        json={
            "scene": "message-tactics",
            "parties": [
                {"agent": "b6", "role": "coach"},
                {"agent": "h4", "role": "GC-op"},
                {"agent": "b3", "role": "attacker"},
            ],
        },
    )
    assert r.status_code == 201 and r.json()["protocol"] == "P1"  # Appendix E's standard protocol
    r = client.post(
        f"/api/matches/{mid}/interaction-contracts",
        json={
            "scene": "apply-penalty",
            "parties": [
                {"agent": "h1", "role": "h-ref"},
                {"agent": "h2", "role": "a-ref"},
                {"agent": "b3", "role": "attacker"},
            ],
        },
    )
    assert r.status_code == 201 and r.json()["protocol"] == "standard"
    listing = client.get(f"/api/matches/{mid}/interaction-contracts").json()
    assert (
        not listing["complete"]
        and "penalty-decision" in listing["missing_scenes"]
        and "apply-penalty" not in listing["missing_scenes"]
    )
    bad = client.post(
        f"/api/matches/{mid}/interaction-contracts",
        json={"scene": "message-tactics", "parties": [{"agent": "b3", "role": "coach"}]},
    )
    assert bad.status_code == 422 and "rea(b3, coach, message-tactics)" in bad.json()["detail"][0]["msg"]
    bad = client.post(
        f"/api/matches/{mid}/interaction-contracts",
        json={"scene": "defend-goal", "parties": [{"agent": "b1", "role": "goalkeeper"}]},
    )
    assert bad.status_code == 422 and "no script" in bad.json()["detail"][0]["msg"]
    bad = client.post(
        f"/api/matches/{mid}/interaction-contracts",
        json={"scene": "message-tactics", "parties": [{"agent": "h1", "role": "h-ref"}]},
    )
    assert bad.status_code == 422 and "takes no part" in bad.json()["detail"][0]["msg"]
