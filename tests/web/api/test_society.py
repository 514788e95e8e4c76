def test_society_json(client):
    data = client.get("/api/society").json()
    assert data["rule_set"] == "thesis" and len(data["roles"]) == 8 and len(data["scenes"]) == 14
    coach = next(r for r in data["roles"] if r["id"] == "coach")
    assert coach["norms"][1]["formal"] == "F_coach(communicate(coach, Robots, direct))"
    assert client.get("/api/society?rule_set=spl-2014").json()["parameters"]["msgMaxBytes"]["value"] == 40


def test_verification_json(client):
    report = client.get("/api/society/verification").json()
    assert report["summary"]["error"] == 0 and report["summary"]["warning"] > 0
    assert all({"rule", "subject", "message", "source", "severity"} <= f.keys() for f in report["findings"])


def test_rule_sets(client):
    names = [r["rule_set"] for r in client.get("/api/society/rule-sets").json()]
    # the thesis first, then by their year: the SPL's, then the HSL's divisions of 2026
    assert names[:5] == ["thesis", "spl-2014", "spl-2023", "spl-2023-shield", "spl-2025"]
    assert names[5:] == [
        f"hsl-2026-{d}-{level}" for d in ("large", "middle", "small") for level in ("advanced", "foundation")
    ]


def test_unknown_rule_set_is_422_naming_the_field(client):
    r = client.get("/api/society?rule_set=spl-1999")
    assert r.status_code == 422 and r.json()["detail"][0]["loc"] == ["query", "rule_set"]
    assert client.get("/api/society/verification?rule_set=x").status_code == 422
