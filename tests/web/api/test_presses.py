"""GET /api/matches/{id}/presses: the console's own list, served to HTTP clients."""

from tests.web.pages.test_monitor import played  # noqa: F401 (the fixture)


def test_the_presses_of_an_agent_as_the_console_has_them(client, played):  # noqa: F811
    operator = client.get(f"/api/matches/{played}/presses", params={"agent": "h4"})
    assert operator.status_code == 200
    keys = {p["key"]: p for p in operator.json()}
    assert keys["game-ready"]["legal"] and not keys["game-set"]["legal"]
    assert keys["game-set"]["why_not"] == "the game is in initial; set comes after ready"
    assert keys["game-ready"]["act"] == "inform" and keys["game-ready"]["args"]["content"] == "'ready'"
    referee = client.get(f"/api/matches/{played}/presses", params={"agent": "h1", "robot": "b3"}).json()
    pushing = next(p for p in referee if p["key"] == "penalty-Pushing")
    assert pushing["legal"] and pushing["args"] == {
        "robot": "b3",
        "violation": "Pushing",
        "penalty": "standardRemovalPenalty",
    }
    bad = client.get(f"/api/matches/{played}/presses", params={"agent": "h1", "robot": "h2"})
    assert bad.status_code == 422 and bad.json()["detail"][0]["loc"] == ["query", "robot"]


def test_no_agent_no_presses(anon, client, played):  # noqa: F811
    assert client.get(f"/api/matches/{played}/presses").status_code == 422  # an admin names the agent
    assert anon.get(f"/api/matches/{played}/presses", params={"agent": "h1"}).status_code == 401
