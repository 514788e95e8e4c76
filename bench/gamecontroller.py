"""GameController bridge benchmark: status messages through the bridge into the store while pages are served,
and the delay from a control packet to the state API showing it.

`touchline serve` runs as in the field (the bridge on its own ports), a fake GameController sends control data
twice a second, four clients load the match page, the society view and the state API without pause, and a
sender offers GC 3 status messages of 20 robots at rising rates. Figures: the rate stored and the share lost at
each offered rate (goal: at least 2,000 messages/s sustained, 50 times a full GC 3 match of 20 robots at 2 Hz),
the raw rate of sqlite3 executemany of the same poses (the store's ceiling, same run), the delay from a
penalty in the control data to /state showing it (goal: p95 under 1 s), against an empty round trip
(GET /api/health) in the same run, and the share of GC 3's true data used over the whole run (at least
`--true-data-seconds`) from a sender that restarts its numbering on every request, as GC 3's runtime does
(goal: at least 99 %, and the players' delayed data never read meanwhile).
Run: `.venv/bin/python bench/gamecontroller.py`.
"""

from __future__ import annotations

import argparse
import os
import socket
import sqlite3
import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path

import httpx

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from ingest import _admin_token, _health_round_trip, free_port
from report import write_result

from tests.gamecontroller import wire
from tests.gamecontroller.gc3 import GC3Runtime
from tests.serving import start_server

HOME, AWAY = 5, 13
ROBOTS = [(team, player) for team in (HOME, AWAY) for player in range(1, 11)]  # 20 robots


class FakeGame:
    """The game a GameController 3 plays: its clock running in playing; `penalty` puts a robot's penalty into it.
    Sent by `GC3Runtime`, which behaves as GC 3's runtime on the network (true data restarted on each request)."""

    def __init__(self):
        self.started, self.penalty = time.monotonic(), None

    def packet(self, header: bytes, number: int) -> bytes:
        home = {"number": HOME, "players": [(0, 0)] * 10}
        if self.penalty is not None:
            home["players"][self.penalty - 1] = (2, 45)
        return wire.control_18(
            header=header,
            packet_number=number,
            state=3,
            kicking_team=HOME,
            secs_remaining=600 - int(time.monotonic() - self.started),
            teams=(home, {"number": AWAY}),
            players_per_team=10,
        )


def page_load(base: str, token: str, match_id: int, stop: threading.Event, counts: list[int]) -> None:
    paths = [f"/matches/{match_id}", f"/matches/{match_id}/monitor", f"/api/matches/{match_id}/state"]
    with httpx.Client(base_url=base, headers={"Authorization": f"Bearer {token}"}, timeout=30) as c:
        i = 0
        while not stop.is_set():
            try:
                r = c.get(paths[i % len(paths)])
                counts.append((paths[i % len(paths)], r.status_code))
            except httpx.TransportError as exc:
                if not stop.is_set():
                    counts.append((paths[i % len(paths)], type(exc).__name__))
            i += 1


def offer_status(port: int, rate: int, seconds: float) -> tuple[int, float, float]:
    """Send status messages at `rate` per second for `seconds`; answer (sent, first send, last send)."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    chunk = max(1, rate // 200)  # send in small bursts, 200 times a second
    start = time.perf_counter()
    sent, i = 0, 0
    while True:
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            break
        due = int(elapsed * rate)
        while sent < due:
            for _ in range(min(chunk, due - sent)):
                team, player = ROBOTS[i % len(ROBOTS)]
                sock.sendto(
                    wire.status_4(
                        f"10.0.{team}.{player}",
                        team,
                        player,
                        float(i % 4500),
                        float(i % 3000),
                        0.5,
                        ball_age=0.3,
                        ball=(200.0, 10.0),
                    ),
                    ("127.0.0.1", port),
                )
                sent, i = sent + 1, i + 1
        time.sleep(0.005)
    sock.close()
    return sent, start, time.perf_counter()


def link(c: httpx.Client) -> dict:
    return c.get("/api/gamecontroller/link").json()


def wait_stored(c: httpx.Client, before: int, timeout: float = 30.0) -> tuple[int, float]:
    """Wait until the stored count stops rising; answer (stored since `before`, when the last one was seen)."""
    last_value, last_change, deadline = -1, time.perf_counter(), time.perf_counter() + timeout
    while time.perf_counter() < deadline:
        counts = link(c)["counts"]
        value = counts.get("poses stored", 0) + counts.get("status: same match time", 0)
        if value != last_value:
            last_value, last_change = value, time.perf_counter()
        elif time.perf_counter() - last_change > 1.5 and link(c)["queued"] == 0:
            break
        time.sleep(0.1)
    return last_value - before, last_change


def raw_sqlite_poses(n: int) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        from webapp.db import upgrade

        db = Path(tmp) / "raw.db"
        upgrade(f"sqlite:///{db}")
        conn = sqlite3.connect(db)
        conn.execute("PRAGMA journal_mode=WAL")
        conn.execute(
            "INSERT INTO match (name, competition, field, home_team, away_team, rule_set, status, created_at, "
            "last_seq) "
            "VALUES ('bench', '', '', 'A', 'B', 'thesis', 'live', '2026-01-01', 0)"
        )
        conn.executemany(
            "INSERT INTO agent (match_id, key, kind, name) VALUES (1, ?, 'ROBOT', '')",
            [(f"b{i}",) for i in range(1, 21)],
        )
        conn.commit()
        rows = [(f"b{i % 20 + 1}", i * 0.001, 1.0, 2.0, 0.5, 0, 0.3, 200.0, 10.0) for i in range(n)]
        start = time.perf_counter()
        for k in range(0, n, 500):
            conn.executemany(
                "INSERT INTO pose (match_id, agent, t, x, y, theta, fallen, ball_age, ball_x, ball_y) "
                "VALUES (1, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                rows[k : k + 500],
            )
            conn.commit()
        elapsed = time.perf_counter() - start
        conn.close()
    return n / elapsed


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--rates", type=int, nargs="+", default=[2000, 4000, 8000])
    parser.add_argument("--seconds", type=float, default=8.0)
    parser.add_argument("--latency-samples", type=int, default=20)
    parser.add_argument("--true-data-seconds", type=float, default=60.0, help="the least time true data is measured")
    args = parser.parse_args()
    result: dict = {
        "goal": {"status_per_s": 2000, "latency_p95_s": 1.0, "true_data_used": 0.99, "delayed_read_meanwhile": 0},
        "rates": [],
    }
    with tempfile.TemporaryDirectory() as tmp:
        control, status, port = free_port(), free_port(), free_port()
        game = FakeGame()
        gc = GC3Runtime(control, game.packet)
        env = {
            **os.environ,
            "TOUCHLINE_DATABASE_URL": f"sqlite:///{tmp}/gc.db",
            "TOUCHLINE_COACH_UDP_PORT": "-1",
            "TOUCHLINE_VIEWER_PORT": "-1",
            "TOUCHLINE_GC_HOST": "127.0.0.1",
            "TOUCHLINE_GC_CONTROL_PORT": str(control),
            "TOUCHLINE_GC_STATUS_PORT": str(status),
            "TOUCHLINE_SPL_TEAMS": f"{HOME}:home,{AWAY}:away",
            "TOUCHLINE_GC_MATCH": "1",
            "TOUCHLINE_GC_ADDRESS": "127.0.0.1",
            "TOUCHLINE_GC_MONITOR_PORT": str(gc.monitor_port),
        }
        token = _admin_token(env)
        server_log = open(Path(tmp) / "server.log", "w+")  # noqa: SIM115  closed in the finally below, after its tail is read
        server = start_server(env, port, stderr=server_log)
        base = f"http://127.0.0.1:{port}"
        stop_pages = threading.Event()
        statuses: list[int] = []
        try:
            with httpx.Client(base_url=base, timeout=60, headers={"Authorization": f"Bearer {token}"}) as c:
                mid = c.post("/api/matches", json={"name": "bench", "home_team": "A", "away_team": "B"}).json()["id"]
                keys = [f"b{i}" for i in range(1, 11)] + [f"o{i}" for i in range(1, 11)] + ["h1", "h2", "h4"]
                c.post(f"/api/matches/{mid}/agents", json={"agents": [{"key": k} for k in keys]}).raise_for_status()
                c.post(f"/api/matches/{mid}/contracts", json={"agent": "h4", "role": "GC-op"}).raise_for_status()
                gc.start()
                deadline = time.monotonic() + 10
                while link(c)["true_data"] == 0 and time.monotonic() < deadline:
                    time.sleep(0.1)
                first = link(c)
                true_from = (time.monotonic(), gc.true_sent, first["true_data"], first["delayed_data"], gc.requests)
                time.sleep(1.5)
                pages = [
                    threading.Thread(target=page_load, args=(base, token, mid, stop_pages, statuses), daemon=True)
                    for _ in range(4)
                ]
                for t in pages:
                    t.start()
                time.sleep(1.0)
                for rate in args.rates:
                    before = link(c)["counts"]
                    handled_before = before.get("poses stored", 0) + before.get("status: same match time", 0)
                    sent, first, last_sent = offer_status(status, rate, args.seconds)
                    handled, last_stored = wait_stored(c, handled_before)
                    after = link(c)["counts"]
                    received = after.get("status datagrams", 0) - before.get("status datagrams", 0)
                    stored = after.get("poses stored", 0) - before.get("poses stored", 0)
                    row = {
                        "offered_per_s": rate,
                        "sent": sent,
                        "received": received,
                        "stored": stored,
                        "same_match_time": handled - stored,
                        "lost_in_kernel": sent - received,
                        "stored_per_s": round(stored / (max(last_stored, last_sent) - first), 1),
                        "drain_after_last_send_s": round(max(0.0, last_stored - last_sent), 2),
                    }
                    result["rates"].append(row)
                    print(
                        f"offered {rate:,}/s for {args.seconds:g} s: sent {sent:,}, received {received:,}, "
                        f"stored {stored:,} "
                        f"({row['stored_per_s']:,.0f}/s), same match time {row['same_match_time']:,}, lost "
                        f"{row['lost_in_kernel']:,}, "
                        f"drained {row['drain_after_last_send_s']} s after the last"
                    )
                # latency: a penalty in the control data until /state shows it, with status at 2,000/s and pages served
                streaming = threading.Thread(
                    target=offer_status, args=(status, 2000, args.latency_samples * 2.0 + 2), daemon=True
                )
                streaming.start()
                delays = []
                with httpx.Client(base_url=base, timeout=30, headers={"Authorization": f"Bearer {token}"}) as watcher:
                    for i in range(args.latency_samples):
                        robot = i % 10 + 1
                        game.penalty = robot
                        sent_at = time.perf_counter()
                        gc.send_true("127.0.0.1")
                        while time.perf_counter() - sent_at < 5:
                            robots = watcher.get(f"/api/matches/{mid}/state").json()["robots"]
                            if robots.get(f"b{robot}", {}).get("state") == "penalized":
                                break
                        delays.append(time.perf_counter() - sent_at)
                        game.penalty = None
                        gc.send_true("127.0.0.1")
                        time.sleep(1.0)
                streaming.join()
                time.sleep(max(0.0, true_from[0] + args.true_data_seconds - time.monotonic()))
                time.sleep(0.6)  # the last packet sent arrives
                last = link(c)
                sent_true = gc.true_sent - true_from[1]
                used = last["true_data"] - true_from[2]
                result["true_data"] = {
                    "seconds": round(time.monotonic() - true_from[0], 1),
                    "sent": sent_true,
                    "used": used,
                    "share_used": round(used / sent_true, 4) if sent_true else None,
                    "delayed_read_meanwhile": last["delayed_data"] - true_from[3],
                    "requests_meanwhile": gc.requests - true_from[4],
                    "reordered": last["counts"].get("reordered", 0),
                }
                td = result["true_data"]
                print(
                    f"true data over {td['seconds']} s: {used:,} of {sent_true:,} packets used ({td['share_used']}; "
                    f"goal 0.99), delayed data read meanwhile {td['delayed_read_meanwhile']} (goal 0), requests "
                    f"{td['requests_meanwhile']}"
                )
                health = _health_round_trip(port, 200)
                delays.sort()
                p95 = delays[min(len(delays) - 1, round(0.95 * (len(delays) - 1)))]
                result["latency"] = {
                    "samples": len(delays),
                    "median_s": round(statistics.median(delays), 4),
                    "p95_s": round(p95, 4),
                    "max_s": round(delays[-1], 4),
                    "health_round_trip_s": round(health, 5),
                    "p95_over_health": round(p95 / health, 1),
                }
                print(
                    f"control packet to /state: median {result['latency']['median_s'] * 1000:.0f} ms, p95 "
                    f"{p95 * 1000:.0f} ms "
                    f"(goal < 1000 ms), {result['latency']['p95_over_health']}x an empty round trip "
                    f"({health * 1000:.2f} ms)"
                )
        finally:
            stop_pages.set()
            gc.close()
            time.sleep(0.5)  # let the page clients finish their last request
            server.terminate()
            server.wait(timeout=30)
            server_log.seek(0)
            result["server_log_tail"] = server_log.read().splitlines()[-40:]
            server_log.close()
    result["pages_served"] = len(statuses)
    failed = [f"{path}: {status}" for path, status in statuses if status != 200]
    result["pages_failed"] = len(failed)
    result["pages_failed_examples"] = failed[:5]
    raw = raw_sqlite_poses(100_000)
    result["raw_sqlite_poses_per_s"] = round(raw, 1)
    best = (
        max(r["stored_per_s"] for r in result["rates"] if r["lost_in_kernel"] == 0)
        if any(r["lost_in_kernel"] == 0 for r in result["rates"])
        else 0.0
    )
    result["sustained_per_s"] = best
    result["sustained_over_raw"] = round(best / raw, 3)
    print(
        f"pages served meanwhile: {result['pages_served']:,} ({result['pages_failed']} failed); raw sqlite3 "
        "executemany "
        f"{raw:,.0f} poses/s; sustained without loss {best:,.0f}/s = {result['sustained_over_raw']} of raw "
        "(goal: 2,000/s)"
    )
    write_result("gamecontroller", result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
