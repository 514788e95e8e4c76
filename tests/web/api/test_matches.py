import pytest


def test_health(client):
    r = client.get("/api/health")
    assert r.status_code == 200
    assert r.json() == {"status": "ok", "database": "ok"}


def test_create_list_and_get_a_match(client):
    r = client.post(
        "/api/matches",
        json={
            "name": " Final ",
            "home_team": "B-Human",
            "away_team": "HTWK Robots",
            "competition": "RoboCup 2023",
            "field": "Field A",
        },
    )
    assert r.status_code == 201, r.text
    created = r.json()
    assert created["name"] == "Final" and created["rule_set"] == "thesis" and created["status"] == "scheduled"
    assert created["last_seq"] == 0 and created["created_at"]
    listed = client.get("/api/matches").json()
    assert [m["id"] for m in listed] == [created["id"]]
    assert client.get(f"/api/matches/{created['id']}").json() == created


@pytest.mark.parametrize(
    ("body", "field", "reason"),
    [
        ({"home_team": "A", "away_team": "B"}, "name", "Field required"),
        ({"name": "", "home_team": "A", "away_team": "B"}, "name", "at least 1 character"),
        ({"name": "x" * 201, "home_team": "A", "away_team": "B"}, "name", "at most 200 characters"),
        ({"name": 5, "home_team": "A", "away_team": "B"}, "name", "valid string"),
        ({"name": "m", "away_team": "B"}, "home_team", "Field required"),
        ({"name": "m", "home_team": "A", "away_team": "B", "status": "asleep"}, "status", "scheduled"),
        ({"name": "m", "home_team": "A", "away_team": "B", "colour": "red"}, "colour", "Extra inputs"),
    ],
)
def test_bad_match_fields_are_named(client, body, field, reason):
    r = client.post("/api/matches", json=body)
    assert r.status_code == 422
    problems = r.json()["detail"]
    assert any(p["loc"][-1] == field and reason in p["msg"] for p in problems), problems
    assert client.get("/api/matches").json() == []


def test_same_teams_and_unknown_rule_set_are_refused(client):
    r = client.post("/api/matches", json={"name": "m", "home_team": "HTWK", "away_team": "htwk"})
    assert (
        r.status_code == 422
        and r.json()["detail"][0]["loc"][-1] == "away_team"
        and "another team" in r.json()["detail"][0]["msg"]
    )
    r = client.post("/api/matches", json={"name": "m", "home_team": "A", "away_team": "B", "rule_set": "spl-1999"})
    assert r.status_code == 422
    assert r.json()["detail"][0]["loc"] == ["body", "rule_set"] and "spl-2014" in r.json()["detail"][0]["msg"]
    assert client.get("/api/matches").json() == []


@pytest.mark.parametrize(
    "path", ["/api/matches/999", "/api/matches/999/agents", "/api/matches/999/events", "/api/matches/999/poses"]
)
def test_unknown_match_is_404(client, path):
    r = client.get(path)
    assert r.status_code == 404 and "match 999" in r.json()["detail"]


@pytest.mark.parametrize("match_id", ["0", "-3", "abc", str(2**70)])
def test_bad_match_ids_are_422_not_500(client, match_id):
    r = client.get(f"/api/matches/{match_id}")
    assert r.status_code == 422 and r.json()["detail"][0]["loc"] == ["path", "match_id"]


def test_malformed_json_is_422(client):
    r = client.post("/api/matches", content=b"{not json", headers={"content-type": "application/json"})
    assert r.status_code == 422


def test_openapi_is_served(client):
    schema = client.get("/openapi.json").json()
    assert "/api/matches/{match_id}/events" in schema["paths"]
    assert client.get("/docs").status_code == 200
