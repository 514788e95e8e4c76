"""Ingest benchmark: poses (batches of 500) and events (batches of 50) through the running app over HTTP,
against the raw rate of sqlite3 executemany of the same rows into the same schema, in the same run.

The figure is the ratio app/raw (goal: at least 0.3). Run: `make bench` or `.venv/bin/python bench/ingest.py`.
"""

from __future__ import annotations

import argparse
import http.client
import json
import math
import os
import socket
import sqlite3
import subprocess
import sys
import tempfile
import threading
import time
from datetime import UTC, datetime
from pathlib import Path

import httpx
from report import write_result  # bench/ is on the path when a benchmark runs as a script

from webapp.db import upgrade

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from tests.serving import start_server

AGENTS = [f"b{n}" for n in range(1, 7)] + [f"o{n}" for n in range(1, 6)] + [f"h{n}" for n in range(1, 6)]
ROBOTS = AGENTS[:11]


def pose_rows(count: int) -> list[dict]:
    rows = []
    for i in range(count):
        agent = ROBOTS[i % len(ROBOTS)]
        t = (i // len(ROBOTS)) * 0.5
        rows.append(
            {
                "agent": agent,
                "t": t,
                "x": round(3000 * math.sin(i / 97), 1),
                "y": round(2000 * math.cos(i / 89), 1),
                "theta": round(math.sin(i / 13), 4),
                "fallen": i % 301 == 0,
            }
        )
    return rows


def event_rows(count: int) -> list[dict]:
    """Acts of the vocabulary, as a referee, an assistant and the GC operator record them."""
    kinds = [
        lambda i: ("h1", "check", {"robot": ROBOTS[i % 6], "violation": "Pushing"}),
        lambda i: (
            "h1",
            "decide-penalty",
            {"robot": ROBOTS[i % 6], "violation": "Pushing", "penalty": "standardRemovalPenalty"},
        ),
        lambda i: ("h2", "apply-penalty", {"robot": ROBOTS[i % 6], "penalty": "standardRemovalPenalty"}),
        lambda i: ("h4", "adjust-clock", {"state": "timed-penalty-started", "robot": ROBOTS[i % 6]}),
    ]
    rows = []
    for i in range(count):
        actor, act, args = kinds[i % len(kinds)](i)
        rows.append({"t": i * 0.1, "actor": actor, "act": act, "args": args})
    return rows


def batches(rows: list, size: int):
    for start in range(0, len(rows), size):
        yield rows[start : start + size]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _admin_token(env: dict) -> str:
    exe = str(Path(sys.executable).with_name("touchline"))
    subprocess.run(
        [exe, "users", "add", "bench", "--admin", "--password", "bench-password"],
        env=env,
        check=True,
        capture_output=True,
    )
    out = subprocess.run(
        [exe, "tokens", "create", "bench", "--user", "bench"], env=env, check=True, capture_output=True, text=True
    )
    return out.stdout.strip().splitlines()[-1]


def _post_all(port: int, path: str, bodies: list[bytes], clients: int, token: str) -> float:
    """POST every body (split across `clients` keep-alive connections); answer the seconds taken."""
    errors: list[str] = []

    def worker(chunk: list[bytes]) -> None:
        conn = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
        for body in chunk:
            conn.request(
                "POST",
                path,
                body=body,
                headers={"Content-Type": "application/json", "Authorization": f"Bearer {token}"},
            )
            response = conn.getresponse()
            answer = response.read()
            if response.status != 201:
                errors.append(answer.decode()[:200])
        conn.close()

    chunks = [bodies[i::clients] for i in range(clients)]
    threads = [threading.Thread(target=worker, args=(chunk,)) for chunk in chunks]
    start = time.perf_counter()
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    elapsed = time.perf_counter() - start
    if errors:
        raise RuntimeError(f"{len(errors)} batches refused, e.g. {errors[0]}")
    return elapsed


def through_app(db: Path, poses: list[dict], events: list[dict], clients: int) -> dict:
    port = _free_port()
    env = {**os.environ, "TOUCHLINE_DATABASE_URL": f"sqlite:///{db}", "TOUCHLINE_COACH_UDP_PORT": "-1"}
    token = _admin_token(env)
    server = start_server(env, port)
    base = f"http://127.0.0.1:{port}"
    # Bodies are encoded before the clock starts: the figure is the app's, not the client's.
    pose_bodies = [json.dumps({"poses": b}).encode() for b in batches(poses, 500)]
    event_bodies = [json.dumps({"events": b}).encode() for b in batches(events, 50)]
    try:
        with httpx.Client(base_url=base, timeout=60, headers={"Authorization": f"Bearer {token}"}) as c:
            mid = c.post("/api/matches", json={"name": "bench", "home_team": "A", "away_team": "B"}).json()["id"]
            c.post(f"/api/matches/{mid}/agents", json={"agents": [{"key": k} for k in AGENTS]}).raise_for_status()
        pose_s = _post_all(port, f"/api/matches/{mid}/poses", pose_bodies, clients, token)
        event_s = _post_all(port, f"/api/matches/{mid}/events", event_bodies, clients, token)
        floor_s = _health_round_trip(port)
    finally:
        server.terminate()
        server.wait(timeout=10)
    return {
        "poses_per_s": len(poses) / pose_s,
        "events_per_s": len(events) / event_s,
        "health_round_trip_ms": floor_s * 1000,
    }


def _health_round_trip(port: int, n: int = 300) -> float:
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
    start = time.perf_counter()
    for _ in range(n):
        conn.request("GET", "/api/health")
        conn.getresponse().read()
    conn.close()
    return (time.perf_counter() - start) / n


def raw_sqlite(db: Path, poses: list[dict], events: list[dict]) -> dict:
    upgrade(f"sqlite:///{db}")
    conn = sqlite3.connect(db)
    for pragma in ("journal_mode=WAL", "foreign_keys=ON", "synchronous=NORMAL"):
        conn.execute(f"PRAGMA {pragma}")
    now = datetime.now(UTC).isoformat()
    conn.execute(
        "INSERT INTO match (name, competition, field, home_team, away_team, rule_set, status, created_at, last_seq) "
        "VALUES ('bench', '', '', 'A', 'B', 'thesis', 'scheduled', ?, 0)",
        (now,),
    )
    conn.executemany(
        "INSERT INTO agent (match_id, key, kind, name) VALUES (1, ?, ?, '')",
        [(k, "HUMAN" if k.startswith("h") else "ROBOT") for k in AGENTS],
    )
    conn.commit()
    start = time.perf_counter()
    for batch in batches(poses, 500):
        conn.executemany(
            "INSERT INTO pose (match_id, agent, t, x, y, theta, fallen) VALUES (1, ?, ?, ?, ?, ?, ?)",
            [(p["agent"], p["t"], p["x"], p["y"], p["theta"], p["fallen"]) for p in batch],
        )
        conn.commit()
    pose_s = time.perf_counter() - start
    start = time.perf_counter()
    seq = 0
    for batch in batches(events, 50):
        rows = []
        for e in batch:
            seq += 1
            rows.append((seq, e["t"], now, e["actor"], e["act"], json.dumps(e["args"]), "api"))
        conn.execute("UPDATE match SET last_seq = ? WHERE id = 1", (seq,))
        conn.executemany(
            "INSERT INTO event (match_id, seq, t, recorded_at, actor, act, args, source) "
            "VALUES (1, ?, ?, ?, ?, ?, ?, ?)",
            rows,
        )
        conn.commit()
    event_s = time.perf_counter() - start
    conn.close()
    return {"poses_per_s": len(poses) / pose_s, "events_per_s": len(events) / event_s}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--poses", type=int, default=100_000)
    parser.add_argument("--events", type=int, default=20_000)
    parser.add_argument("--clients", type=int, nargs="+", default=[1, 4], help="concurrent connections to try")
    args = parser.parse_args()
    poses, events = pose_rows(args.poses), event_rows(args.events)
    result: dict = {"rows": {"poses": args.poses, "events": args.events}, "goal": 0.3, "runs": []}
    with tempfile.TemporaryDirectory() as tmp:
        raw = raw_sqlite(Path(tmp) / "raw.db", poses, events)
        result["raw_sqlite_executemany"] = raw
        print(
            f"raw sqlite3 executemany: poses {raw['poses_per_s']:,.0f}/s (batches of 500), "
            f"events {raw['events_per_s']:,.0f}/s (batches of 50)"
        )
        for clients in args.clients:
            app = through_app(Path(tmp) / f"app-{clients}.db", poses, events, clients)
            ratio = {k: app[k] / raw[k] for k in ("poses_per_s", "events_per_s")}
            result["runs"].append({"clients": clients, "app": app, "ratio": ratio})
            print(
                f"app, {clients} client(s): poses {app['poses_per_s']:,.0f}/s ratio {ratio['poses_per_s']:.2f}; "
                f"events {app['events_per_s']:,.0f}/s ratio {ratio['events_per_s']:.2f}; "
                f"an empty round trip (GET /api/health) takes {app['health_round_trip_ms']:.2f} ms"
            )
    write_result("ingest", result)
    print(f"goal: ratio >= {result['goal']}; written to bench/results/ingest.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
