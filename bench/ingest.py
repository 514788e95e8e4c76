"""Ingest benchmark: poses and events through the running app over HTTP, against the raw rate of sqlite3
executemany of the same rows into the same schema, in the same run.

Events go in batches of 500 (as an import or the GameController bridge sends them) and of 50 (where one HTTP
round trip per batch bounds the ratio near 0.2); by an admin's token (any actor) and by the GC operator's own
token, whose every act the policy checks against the GC-op role's rights at its time. Poses go in batches of
500. The figure is the ratio app/raw (goal: at least 0.4 at batches of 500). Each rate, the app's and the raw
baseline's alike, is the best of `--repeats` runs (3 by default, each into a match of its own): on a shared
machine one run's rate moves by a factor of two with what else runs, and the best is the steadiest estimate of
what the code costs. Run: `make bench` or `.venv/bin/python bench/ingest.py`.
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
        t = (i // len(ROBOTS)) * 0.3  # 100,000 poses of 11 robots fit in a match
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


def operator_rows(count: int) -> list[dict]:
    """The GC operator's own acts, as the GameController bridge records them."""
    kinds = [
        lambda i: ("h4", "adjust-clock", {"state": "timed-penalty-started", "robot": ROBOTS[i % 6]}),
        lambda i: ("h4", "inform", {"receiver": "Robots", "content": "'playing'"}),
    ]
    rows = []
    for i in range(count):
        actor, act, args = kinds[i % len(kinds)](i)
        rows.append({"t": i * 0.1, "actor": actor, "act": act, "args": args})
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


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _token(env: dict, *extra: str) -> str:
    exe = str(Path(sys.executable).with_name("touchline"))
    out = subprocess.run(
        [exe, "tokens", "create", "bench", "--user", "bench", *extra],
        env=env,
        check=True,
        capture_output=True,
        text=True,
    )
    return out.stdout.strip().splitlines()[-1]


def _admin_token(env: dict) -> str:
    exe = str(Path(sys.executable).with_name("touchline"))
    subprocess.run(
        [exe, "users", "add", "bench", "--admin", "--password", "bench-password"],
        env=env,
        check=True,
        capture_output=True,
    )
    return _token(env)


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


CONTRACTS = {"b1": "goalkeeper", "b2": "defender", "b3": "attacker", "b4": "attacker", "b5": "attacker"}
CONTRACTS |= {"b6": "coach", "h1": "h-ref", "h2": "a-ref", "h3": "a-ref", "h4": "GC-op", "h5": "h-tm"}
EVENT_BATCHES = (500, 50)


def through_app(
    db: Path, poses: list[dict], events: list[dict], operator: list[dict], clients: int, repeats: int = 3
) -> dict:
    port = free_port()
    env = {**os.environ, "TOUCHLINE_DATABASE_URL": f"sqlite:///{db}", "TOUCHLINE_COACH_UDP_PORT": "-1"}
    token = _admin_token(env)
    server = start_server(env, port)
    base = f"http://127.0.0.1:{port}"
    out: dict = {}
    try:
        with httpx.Client(base_url=base, timeout=60, headers={"Authorization": f"Bearer {token}"}) as c:

            def new_match(name: str) -> int:
                made = c.post("/api/matches", json={"name": name, "home_team": "A", "away_team": "B"})
                mid = made.json()["id"]
                c.post(f"/api/matches/{mid}/agents", json={"agents": [{"key": k} for k in AGENTS]}).raise_for_status()
                for agent, role in CONTRACTS.items():
                    c.post(f"/api/matches/{mid}/contracts", json={"agent": agent, "role": role}).raise_for_status()
                return mid

            # Bodies are encoded before the clock starts: the figure is the app's, not the client's.
            runs = [("poses_per_s", "poses", [json.dumps({"poses": b}).encode() for b in batches(poses, 500)], False)]
            for size in EVENT_BATCHES:
                bodies = [json.dumps({"events": b}).encode() for b in batches(events, size)]
                runs.append((f"events_per_s_batches_of_{size}", "events", bodies, False))
            for size in EVENT_BATCHES:
                bodies = [json.dumps({"events": b}).encode() for b in batches(operator, size)]
                runs.append((f"gc_op_events_per_s_batches_of_{size}", "events", bodies, True))
            planned = [
                (key, kind, bodies, as_operator, new_match(f"bench {key} {r}"))
                for r in range(repeats)
                for key, kind, bodies, as_operator in runs
            ]
        operator_tokens = {
            mid: _token(env, "--match", str(mid), "--agent", "h4") for *_, as_operator, mid in planned if as_operator
        }
        for key, kind, bodies, as_operator, mid in planned:  # each repeat of every figure, in turn
            rows = len(poses) if kind == "poses" else len(operator if as_operator else events)
            seconds = _post_all(
                port, f"/api/matches/{mid}/{kind}", bodies, clients, operator_tokens[mid] if as_operator else token
            )
            out[key] = max(out.get(key, 0.0), rows / seconds)
        out["health_round_trip_ms"] = _health_round_trip(port) * 1000
    finally:
        server.terminate()
        server.wait(timeout=10)
    return out


def _health_round_trip(port: int, n: int = 300) -> float:
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
    start = time.perf_counter()
    for _ in range(n):
        conn.request("GET", "/api/health")
        conn.getresponse().read()
    conn.close()
    return (time.perf_counter() - start) / n


def raw_sqlite(db: Path, poses: list[dict], events: list[dict], repeats: int = 3) -> dict:
    upgrade(f"sqlite:///{db}")
    conn = sqlite3.connect(db)
    for pragma in ("journal_mode=WAL", "foreign_keys=ON", "synchronous=NORMAL"):
        conn.execute(f"PRAGMA {pragma}")
    now = datetime.now(UTC).isoformat()
    out: dict[str, float] = {}

    def best(key: str, rate: float) -> None:
        out[key] = max(out.get(key, 0.0), rate)

    for _ in range(repeats):  # each repeat into a match of its own, as the app's
        mid = conn.execute(
            "INSERT INTO match (name, competition, field, home_team, away_team, rule_set, status, created_at, "
            "last_seq) VALUES ('bench', '', '', 'A', 'B', 'thesis', 'scheduled', ?, 0)",
            (now,),
        ).lastrowid
        conn.executemany(
            "INSERT INTO agent (match_id, key, kind, name) VALUES (?, ?, ?, '')",
            [(mid, k, "HUMAN" if k.startswith("h") else "ROBOT") for k in AGENTS],
        )
        conn.commit()
        start = time.perf_counter()
        for batch in batches(poses, 500):
            conn.executemany(
                "INSERT INTO pose (match_id, agent, t, x, y, theta, fallen) VALUES (?, ?, ?, ?, ?, ?, ?)",
                [(mid, p["agent"], p["t"], p["x"], p["y"], p["theta"], p["fallen"]) for p in batch],
            )
            conn.commit()
        best("poses_per_s", len(poses) / (time.perf_counter() - start))
        seq = 0
        for size in EVENT_BATCHES:
            start = time.perf_counter()
            for batch in batches(events, size):
                rows = []
                for e in batch:
                    seq += 1
                    rows.append((mid, seq, e["t"], now, e["actor"], e["act"], json.dumps(e["args"]), "api"))
                conn.execute("UPDATE match SET last_seq = ? WHERE id = ?", (seq, mid))
                conn.executemany(
                    "INSERT INTO event (match_id, seq, t, recorded_at, actor, act, args, source) "
                    "VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                    rows,
                )
                conn.commit()
            best(f"events_per_s_batches_of_{size}", len(events) / (time.perf_counter() - start))
    conn.close()
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--poses", type=int, default=100_000)
    parser.add_argument("--events", type=int, default=20_000)
    parser.add_argument("--clients", type=int, nargs="+", default=[1, 4], help="concurrent connections to try")
    parser.add_argument("--repeats", type=int, default=3, help="runs of each figure; the best is reported")
    args = parser.parse_args()
    poses, events, operator = pose_rows(args.poses), event_rows(args.events), operator_rows(args.events)
    result: dict = {
        "rows": {"poses": args.poses, "events": args.events},
        "goal": 0.4,
        "repeats": args.repeats,
        "runs": [],
    }
    with tempfile.TemporaryDirectory() as tmp:
        raw = raw_sqlite(Path(tmp) / "raw.db", poses, events, args.repeats)
        result["raw_sqlite_executemany"] = raw
        print(
            f"raw sqlite3 executemany: poses {raw['poses_per_s']:,.0f}/s (batches of 500), events "
            + ", ".join(f"{raw[f'events_per_s_batches_of_{n}']:,.0f}/s (batches of {n})" for n in EVENT_BATCHES)
        )
        for clients in args.clients:
            app = through_app(Path(tmp) / f"app-{clients}.db", poses, events, operator, clients, args.repeats)
            ratio = {"poses_per_s": app["poses_per_s"] / raw["poses_per_s"]}
            for n in EVENT_BATCHES:
                raw_n = raw[f"events_per_s_batches_of_{n}"]
                ratio[f"events_batches_of_{n}"] = app[f"events_per_s_batches_of_{n}"] / raw_n
                ratio[f"gc_op_events_batches_of_{n}"] = app[f"gc_op_events_per_s_batches_of_{n}"] / raw_n
            result["runs"].append({"clients": clients, "app": app, "ratio": ratio})
            print(f"app, {clients} client(s): poses {app['poses_per_s']:,.0f}/s ratio {ratio['poses_per_s']:.2f}")
            for n in EVENT_BATCHES:
                print(
                    f"  events in batches of {n}: admin {app[f'events_per_s_batches_of_{n}']:,.0f}/s "
                    f"ratio {ratio[f'events_batches_of_{n}']:.2f}; the GC-op's own token (rights checked) "
                    f"{app[f'gc_op_events_per_s_batches_of_{n}']:,.0f}/s "
                    f"ratio {ratio[f'gc_op_events_batches_of_{n}']:.2f}"
                )
            print(f"  an empty round trip (GET /api/health) takes {app['health_round_trip_ms']:.2f} ms")
    path = write_result("ingest", result)
    print(f"goal: ratio >= {result['goal']}; each rate the best of {args.repeats} runs; written to {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
