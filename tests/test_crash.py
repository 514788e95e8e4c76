"""The served app killed with SIGKILL while a client streams pose and event batches: after a restart every
acknowledged batch is stored exactly once, and the batches retried with their Idempotency-Key are stored once."""

from __future__ import annotations

import os
import signal
import subprocess
import threading

import httpx

from tests.helpers import free_port
from tests.serving import EXE, start_server

BATCHES = 40
POSES_PER_BATCH = 50
EVENTS_PER_BATCH = 10


def batch_body(kind: str, i: int) -> dict:
    if kind == "poses":
        return {
            "poses": [
                {"agent": f"b{j % 5 + 1}", "t": i * 10 + (j // 5) * 0.1, "x": float(j), "y": float(i), "theta": 0.0}
                for j in range(POSES_PER_BATCH)
            ]
        }
    return {
        "events": [
            {"t": i * 10 + j * 0.5, "actor": "h1", "act": "check", "args": {"robot": f"b{j % 5 + 1}"}}
            for j in range(EVENTS_PER_BATCH)
        ]
    }


def test_a_killed_server_loses_no_acknowledged_batch_and_stores_a_retry_once(db_url, tmp_path):
    env = {
        **os.environ,
        "TOUCHLINE_DATABASE_URL": db_url,
        "TOUCHLINE_VIEWER_PORT": "-1",
        "TOUCHLINE_COACH_UDP_PORT": "-1",
    }
    subprocess.run(
        [EXE, "users", "add", "streamer", "--admin", "--password", "streamer-password"],
        env=env,
        check=True,
        capture_output=True,
    )
    token = (
        subprocess.run(
            [EXE, "tokens", "create", "stream", "--user", "streamer"],
            env=env,
            check=True,
            capture_output=True,
            text=True,
        )
        .stdout.strip()
        .splitlines()[-1]
    )
    headers = {"Authorization": f"Bearer {token}"}
    port = free_port()
    server = start_server(env, port)
    base = f"http://127.0.0.1:{port}"
    mid = httpx.post(
        f"{base}/api/matches", headers=headers, json={"name": "crash", "home_team": "A", "away_team": "B"}
    ).json()["id"]
    httpx.post(
        f"{base}/api/matches/{mid}/agents",
        headers=headers,
        json={"agents": [{"key": k} for k in ("b1", "b2", "b3", "b4", "b5", "h1")]},
    ).raise_for_status()
    acknowledged: set[tuple[str, int]] = set()
    twenty = threading.Event()

    def stream(start: int) -> list[tuple[str, int]]:
        """Send batches in order, both kinds; answer those not acknowledged when the connection broke."""
        with httpx.Client(base_url=base, headers=headers, timeout=10) as c:
            for i in range(start, BATCHES):
                for kind in ("poses", "events"):
                    try:
                        r = c.post(
                            f"/api/matches/{mid}/{kind}",
                            json=batch_body(kind, i),
                            headers={"Idempotency-Key": f"{kind}-{i}"},
                        )
                    except httpx.TransportError:
                        return [
                            (k, n) for n in range(i, BATCHES) for k in ("poses", "events") if (k, n) not in acknowledged
                        ]
                    assert r.status_code == 201, r.text
                    acknowledged.add((kind, i))
                    if len(acknowledged) >= 20:
                        twenty.set()
        return []

    result: dict = {}
    client = threading.Thread(target=lambda: result.setdefault("left", stream(0)))
    client.start()
    assert twenty.wait(60), "the client did not get going"
    os.kill(server.pid, signal.SIGKILL)  # mid-stream: a batch is on its way
    server.wait(10)
    client.join(60)
    left = result["left"]
    assert 20 <= len(acknowledged) < 2 * BATCHES and left, "the kill came after the stream had ended"

    server = start_server(env, port)  # a restart on the same store
    try:
        with httpx.Client(base_url=base, headers=headers, timeout=30) as c:
            for kind, i in left:  # the client retries what it has no answer for, with the same keys
                r = c.post(
                    f"/api/matches/{mid}/{kind}", json=batch_body(kind, i), headers={"Idempotency-Key": f"{kind}-{i}"}
                )
                assert r.status_code == 201, r.text
            first = left[0]
            again = c.post(
                f"/api/matches/{mid}/{first[0]}",
                json=batch_body(*first),
                headers={"Idempotency-Key": f"{first[0]}-{first[1]}"},
            )
            assert again.status_code == 201  # a second retry: answered, not stored again
            poses = c.get(f"/api/matches/{mid}/poses", params={"limit": 100000}).json()
            events = []
            after = 0
            while True:
                page = c.get(f"/api/matches/{mid}/events", params={"after_seq": after, "limit": 1000}).json()
                if not page:
                    break
                events += page
                after = page[-1]["seq"]
    finally:
        server.terminate()
        server.wait(10)
    assert len(poses) == BATCHES * POSES_PER_BATCH  # every batch, acknowledged or retried, exactly once
    assert len({(p["agent"], p["t"]) for p in poses}) == len(poses)
    assert len(events) == BATCHES * EVENTS_PER_BATCH
    assert len({e["t"] for e in events}) == len(events)  # no event stored twice
    assert [e["seq"] for e in events] == list(range(1, len(events) + 1))  # and no gap in the order of arrival
