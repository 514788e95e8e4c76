import pytest

from webapp.models import MAX_POSE_BATCH


def _pose(**over):
    pose = {"agent": "b1", "t": 1.0, "x": -4000.0, "y": 10.0, "theta": 0.1, "fallen": False}
    pose.update(over)
    return pose


def test_poses_are_stored_and_filtered(client, match):
    mid = match["id"]
    poses = [_pose(t=float(t)) for t in range(10)] + [_pose(agent="b2", t=float(t), x=0.0) for t in range(10)]
    r = client.post(f"/api/matches/{mid}/poses", json={"poses": poses})
    assert r.status_code == 201 and r.json() == {"stored": 20}
    assert len(client.get(f"/api/matches/{mid}/poses").json()) == 20
    b2 = client.get(f"/api/matches/{mid}/poses?agent=b2&t0=2&t1=4").json()
    assert [p["t"] for p in b2] == [2.0, 3.0, 4.0] and all(p["agent"] == "b2" and p["x"] == 0 for p in b2)


def test_pose_idempotency(client, match):
    mid = match["id"]
    body = {"poses": [_pose(t=float(t)) for t in range(5)]}
    a = client.post(f"/api/matches/{mid}/poses", json=body, headers={"Idempotency-Key": "p1"})
    b = client.post(f"/api/matches/{mid}/poses", json=body, headers={"Idempotency-Key": "p1"})
    assert a.status_code == b.status_code == 201 and a.json() == b.json()
    assert len(client.get(f"/api/matches/{mid}/poses").json()) == 5


def test_a_second_pose_at_the_same_time_is_refused_whole(client, match):
    mid = match["id"]
    client.post(f"/api/matches/{mid}/poses", json={"poses": [_pose(t=1.0)]})
    r = client.post(f"/api/matches/{mid}/poses", json={"poses": [_pose(t=2.0), _pose(t=1.0)]})
    assert r.status_code == 422 and r.json()["detail"][0]["loc"] == ["body", "poses", 1, "t"]
    assert "already has a pose" in r.json()["detail"][0]["msg"]
    r = client.post(f"/api/matches/{mid}/poses", json={"poses": [_pose(t=3.0), _pose(t=3.0)]})
    assert r.status_code == 422 and "two poses" in r.json()["detail"][0]["msg"]
    assert [p["t"] for p in client.get(f"/api/matches/{mid}/poses").json()] == [1.0]


@pytest.mark.parametrize(
    ("pose", "field", "reason"),
    [
        (_pose(agent="b9"), "agent", "unknown agent"),
        (_pose(t=-1), "t", "greater than or equal to 0"),
        (_pose(x="left"), "x", "valid number"),
        (_pose(theta=None), "theta", "valid number"),
        (_pose(fallen="maybe"), "fallen", "valid boolean"),
        ({"agent": "b1", "t": 1, "x": 0}, "y", "Field required"),
    ],
)
def test_bad_pose_fields_are_named(client, match, pose, field, reason):
    mid = match["id"]
    r = client.post(f"/api/matches/{mid}/poses", json={"poses": [_pose(t=0.5), pose]})
    assert r.status_code == 422
    assert any(
        p["loc"][:3] == ["body", "poses", 1] and p["loc"][-1] == field and reason in p["msg"]
        for p in r.json()["detail"]
    ), r.json()
    assert client.get(f"/api/matches/{mid}/poses").json() == []


def test_non_finite_coordinates_are_refused(client, match):
    raw = b'{"poses": [{"agent": "b1", "t": 1, "x": NaN, "y": 0, "theta": 0}]}'
    r = client.post(f"/api/matches/{match['id']}/poses", content=raw, headers={"content-type": "application/json"})
    assert r.status_code == 422 and r.json()["detail"][0]["loc"][-1] == "x"


def test_oversized_pose_batch_is_refused(client, match):
    r = client.post(
        f"/api/matches/{match['id']}/poses", json={"poses": [_pose(t=float(i)) for i in range(MAX_POSE_BATCH + 1)]}
    )
    assert r.status_code == 422 and r.json()["detail"][0]["loc"] == ["body", "poses"]


@pytest.mark.parametrize(
    ("query", "field"),
    [("t0=-1", "t0"), ("t0=5&t1=2", "t1"), ("agent=b9", "agent"), ("t0=nan", "t0"), ("limit=0", "limit")],
)
def test_bad_pose_queries_are_named(client, match, query, field):
    r = client.get(f"/api/matches/{match['id']}/poses?{query}")
    assert r.status_code == 422 and r.json()["detail"][0]["loc"][-1] == field
