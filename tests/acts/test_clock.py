"""What now is for a match (webapp.acts.clock), as the API answers it: the social model without a time is the one
at now."""


def _now(client, mid: int) -> float:
    return client.get(f"/api/matches/{mid}/social-model").json()["t"]


def _poses(client, mid: int, ts: list[float]) -> None:
    poses = [{"agent": "b2", "t": t, "x": 0.0, "y": 0.0, "theta": 0.0} for t in ts]
    assert client.post(f"/api/matches/{mid}/poses", json={"poses": poses}).status_code == 201


def test_a_finished_record_of_poses_ends_at_its_newest_pose(client, match):
    """A half imported from the robots' status messages has poses and no events: finished, its now is its end,
    so the pages that read now show the match as it ended, not as it began."""
    mid = match["id"]
    _poses(client, mid, [10.0, 20.0, 42.5])
    assert _now(client, mid) == 0.0  # not played yet: nothing happened
    assert client.patch(f"/api/matches/{mid}", json={"status": "live"}).status_code == 200
    assert _now(client, mid) == 0.0  # played: a robot's pose does not move the clock every act is stamped with
    assert client.patch(f"/api/matches/{mid}", json={"status": "finished"}).status_code == 200
    assert _now(client, mid) == 42.5
    beliefs = client.get(f"/api/matches/{mid}/beliefs")  # what reads now answers: no model is trained here
    assert beliefs.status_code == 409 and "recognition train" in beliefs.json()["detail"][0]["msg"]


def test_a_finished_match_ends_at_its_newest_event_when_that_is_later(client, match):
    mid = match["id"]
    _poses(client, mid, [5.0])
    event = {"t": 30.0, "actor": "h4", "act": "inform", "args": {"receiver": "Robots", "content": "'ready'"}}
    assert client.post(f"/api/matches/{mid}/events", json={"events": [event]}).status_code == 201
    assert client.patch(f"/api/matches/{mid}", json={"status": "live"}).status_code == 200
    assert client.patch(f"/api/matches/{mid}", json={"status": "finished"}).status_code == 200
    assert _now(client, mid) == 30.0
