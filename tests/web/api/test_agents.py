import pytest

from tests.helpers import make_match


def _match(client):
    return make_match(client)["id"]


def test_agents_get_their_kind_and_team_from_the_key(client):
    mid = _match(client)
    r = client.post(
        f"/api/matches/{mid}/agents",
        json={"agents": [{"key": "b1", "jersey": 1}, {"key": "o3", "jersey": 3}, {"key": "h1", "name": "Stewart"}]},
    )
    assert r.status_code == 201, r.text
    by_key = {a["key"]: a for a in client.get(f"/api/matches/{mid}/agents").json()}
    assert by_key["b1"]["kind"] == "robot" and by_key["b1"]["team"] == "home"
    assert by_key["o3"]["kind"] == "robot" and by_key["o3"]["team"] == "away"
    assert by_key["h1"]["kind"] == "human" and by_key["h1"]["team"] is None and by_key["h1"]["name"] == "Stewart"


@pytest.mark.parametrize(
    ("agent", "field", "reason"),
    [
        ({"key": "x1"}, "key", "b<n>"),
        ({"key": "b0"}, "key", "b<n>"),
        ({"key": "b100"}, "key", "at most 3 characters"),
        ({"key": "b1", "kind": "human"}, "agents", "names a robot"),
        ({"key": "b1", "jersey": 0}, "jersey", "greater than or equal to 1"),
        ({"key": "b1", "team": "left"}, "team", "home"),
    ],
)
def test_bad_agents_are_named(client, agent, field, reason):
    mid = _match(client)
    r = client.post(f"/api/matches/{mid}/agents", json={"agents": [agent]})
    assert r.status_code == 422
    assert any(field in map(str, p["loc"]) and reason in p["msg"] for p in r.json()["detail"]), r.json()
    assert client.get(f"/api/matches/{mid}/agents").json() == []


def test_duplicate_agents_refuse_the_whole_batch(client):
    mid = _match(client)
    assert client.post(f"/api/matches/{mid}/agents", json={"agents": [{"key": "b1"}]}).status_code == 201
    r = client.post(f"/api/matches/{mid}/agents", json={"agents": [{"key": "b2"}, {"key": "b1"}]})
    assert r.status_code == 422 and r.json()["detail"][0]["loc"] == ["body", "agents", 1, "key"]
    r = client.post(f"/api/matches/{mid}/agents", json={"agents": [{"key": "b3"}, {"key": "b3"}]})
    assert r.status_code == 422
    assert [a["key"] for a in client.get(f"/api/matches/{mid}/agents").json()] == ["b1"]
