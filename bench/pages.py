"""Pages under load: `touchline serve` as on a match day, 8 logged-in clients, a full-size match (the real first
half's poses, B-Human vs HTWK Robots, and a scripted match of more than 1,000 events with every scene type).

Each client loads the match page, the society view, the console, the GC-op's coach queue, the coach page, the
display, the state API and the beliefs API in turn, one request every --pace seconds (0.8: 10 requests a second
from the 8, a match day's people reading and their pages polling). Figures per page: median and p95 (goal: p95
at most 100 ms), against an empty round trip (GET /api/health) timed by the same clients in the same run.
Then a login storm: 8 clients trying made-up user names without pause (the per-address throttle set out of the
way, so every try is a real argon2 check), and /api/health timed meanwhile (goal: p95 under 50 ms), against
/api/health timed on the quiet server in the same run.
Last, a crowd at once (bench/crowd.py, from a process of its own): 200 open live pages, 50 concurrent logins and
50 concurrent token requests, /api/health timed meanwhile (goal: p95 under 100 ms, nothing answers 500).
Run: `.venv/bin/python bench/pages.py`.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import httpx
from sqlmodel import Session

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from ingest import free_port
from report import write_result

from tests.serving import EXE, start_server
from webapp.demo import REAL_DATA

CSV = REAL_DATA  # the shipped half (webapp/demo_data), as the product loads it
PASSWORD = "bench-password-1"


def build_match(url: str, crowd_users: int) -> tuple[int, str]:
    """The real first half's poses and a scripted match of every scene type, with its contracts and a model."""
    from tests import synthetic
    from webapp import store
    from webapp.auth import accounts
    from webapp.contracts import store as contracts
    from webapp.db import make_engine, upgrade
    from webapp.ingest import spl_status
    from webapp.models import AgentCreate, EventCreate, MatchCreate, MatchStatus, SocialContractCreate
    from webapp.society.spec import load_society

    upgrade(url)
    engine = make_engine(url)
    with Session(engine) as session:
        match = store.create_match(
            session, MatchCreate(name="Round robin, full size", home_team="B-Human", away_team="HTWK Robots")
        )
        spl_status.import_file(session, CSV, match, home_team=5)
        have = store.agent_keys(session, match.id)
        store.add_agents(session, match, [AgentCreate(key=k) for k in synthetic.CONTRACTS if k not in have], ("bench",))
        society = load_society(match.rule_set)
        for agent, role in synthetic.CONTRACTS.items():
            contracts.add_contract(session, society, match, SocialContractCreate(agent=agent, role=role))
        scripted = synthetic.events(1300)
        squeeze = min(1.0, (society.match_time_limit - 60) / scripted[-1].t)  # the whole script inside one match's time
        rows = [
            EventCreate(t=round(e.t * squeeze, 2), actor=e.actor, act=e.act, args=e.args, source="bench")
            for e in scripted
        ]
        for start in range(0, len(rows), 500):
            store.append_events(session, match.id, rows[start : start + 500], loc=("bench",))
            session.commit()
        match.status = MatchStatus.live
        session.add(match)
        session.commit()
        bench = accounts.add_user(session, "bench", PASSWORD, admin=True)
        token = accounts.create_token(session, "bench-crowd", user=bench)
        for i in range(crowd_users):
            accounts.add_user(session, f"crowd-{i}", PASSWORD)
        match_id, events = match.id, len(rows)
    engine.dispose()
    subprocess.run(
        [EXE, "recognition", "train", "--task", "recognise", "--train", str(CSV), "--name", "bench"],
        env={**os.environ, "TOUCHLINE_DATABASE_URL": url},
        check=True,
        capture_output=True,
    )
    print(f"match {match_id}: {events} scripted events, the real first half's poses, a trained model")
    return match_id, token


def logged_in(base: str) -> httpx.Client:
    c = httpx.Client(base_url=base, timeout=60)
    token = re.search(r'name="csrf_token" value="([^"]+)"', c.get("/login").text).group(1)
    r = c.post("/login", data={"username": "bench", "password": PASSWORD, "csrf_token": token})
    assert r.status_code == 303, r.text
    return c


def health_times(base: str, n: int = 60) -> list[float]:
    out = []
    with httpx.Client(base_url=base, timeout=30) as c:
        for _ in range(n):
            start = time.perf_counter()
            c.get("/api/health")
            out.append(time.perf_counter() - start)
            time.sleep(0.05)
    return sorted(out)


def login_storm(base: str, clients: int) -> dict:
    quiet = health_times(base)
    stop, tries = threading.Event(), []

    def storm(n: int) -> None:
        with httpx.Client(base_url=base, timeout=60) as c:
            token = re.search(r'name="csrf_token" value="([^"]+)"', c.get("/login").text).group(1)
            i = 0
            while not stop.is_set():
                tries.append(
                    c.post(
                        "/login",
                        data={"username": f"nobody-{n}-{i}", "password": "wrong-password", "csrf_token": token},
                    ).status_code
                )
                i += 1

    threads = [threading.Thread(target=storm, args=(n,)) for n in range(clients)]
    for t in threads:
        t.start()
    time.sleep(1.0)
    during = health_times(base)
    stop.set()
    for t in threads:
        t.join()
    p95 = lambda ts: ts[int(0.95 * (len(ts) - 1))]  # noqa: E731
    return {
        "logins_tried": len(tries),
        "refused_401": sum(1 for c in tries if c == 401),
        "quiet_p95_ms": round(p95(quiet) * 1000, 1),
        "storm_p95_ms": round(p95(during) * 1000, 1),
        "storm_over_quiet": round(p95(during) / p95(quiet), 1),
        "goal_ms": 50,
        "met": p95(during) < 0.05,
    }


def the_crowd(base: str, match_id: int, token: str, args) -> dict:
    """bench/crowd.py from a process of its own: the live pages, logins and token requests at once."""
    done = subprocess.run(
        [
            sys.executable,
            str(Path(__file__).with_name("crowd.py")),
            "--url",
            base,
            "--match",
            str(match_id),
            "--token",
            token,
            "--admin",
            "bench",
            "--password",
            PASSWORD,
            "--live",
            str(args.live),
            "--logins",
            str(args.crowd_logins),
            "--tokens",
            str(args.crowd_tokens),
        ],
        capture_output=True,
        text=True,
        check=True,
        timeout=600,
    )
    figures = json.loads(done.stdout)
    figures["goal_health_p95_ms"] = 100
    figures["met"] = figures["health_p95_ms"] < 100 and figures["answered_500"] == 0
    return figures


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--clients", type=int, default=8)
    parser.add_argument("--rounds", type=int, default=25, help="times each client loads every page")
    parser.add_argument("--pace", type=float, default=0.8, help="seconds between one client's requests")
    parser.add_argument("--live", type=int, default=200, help="the crowd's open live pages")
    parser.add_argument("--crowd-logins", type=int, default=50, help="the crowd's concurrent logins")
    parser.add_argument("--crowd-tokens", type=int, default=50, help="the crowd's concurrent token requests")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        url = f"sqlite:///{tmp}/pages.db"
        match_id, token = build_match(url, args.crowd_logins)
        pages = {
            "match page": f"/matches/{match_id}",
            "society view": f"/matches/{match_id}/monitor",
            "console": f"/matches/{match_id}/console?agent=h4",
            "coach queue": f"/matches/{match_id}/coach-queue",
            "coach page": f"/matches/{match_id}/coach",
            "display": f"/matches/{match_id}/display",
            "set-up": f"/matches/{match_id}/setup",
            "coverage": f"/matches/{match_id}/monitor/coverage",
            "events": f"/matches/{match_id}/events",
            "matches": "/matches",
            "society": "/society",
            "models": "/recognition",
            "state API": f"/api/matches/{match_id}/state",
            "beliefs API": f"/api/matches/{match_id}/beliefs",
            "health": "/api/health",
        }
        port = free_port()
        env = {
            **os.environ,
            "TOUCHLINE_DATABASE_URL": url,
            "TOUCHLINE_COACH_UDP_PORT": "-1",
            "TOUCHLINE_LOGIN_ATTEMPTS": "1000000",
            "TOUCHLINE_LOGIN_ATTEMPTS_PER_ADDRESS": "1000000",
        }
        server = start_server(env, port)
        base = f"http://127.0.0.1:{port}"
        times: dict[str, list[float]] = {name: [] for name in pages}
        failures: list[str] = []
        try:
            clients = [logged_in(base) for _ in range(args.clients)]
            for c in clients:  # one warm-up load of each page: the first answers build caches
                for path in pages.values():
                    c.get(path)

            def load(c: httpx.Client, offset: int) -> None:
                names = list(pages)
                time.sleep(offset * args.pace / len(clients))  # the clients spread over the pace
                for _r in range(args.rounds):
                    for k in range(len(names)):
                        name = names[(k + offset) % len(names)]
                        start = time.perf_counter()
                        response = c.get(pages[name])
                        took = time.perf_counter() - start
                        times[name].append(took)
                        if response.status_code != 200:
                            failures.append(f"{name}: {response.status_code}")
                        time.sleep(max(0.0, args.pace - took))

            threads = [threading.Thread(target=load, args=(c, i)) for i, c in enumerate(clients)]
            start = time.perf_counter()
            for t in threads:
                t.start()
            for t in threads:
                t.join()
            elapsed = time.perf_counter() - start
            storm = login_storm(base, args.clients)
            crowd = the_crowd(base, match_id, token, args)
        finally:
            server.terminate()
            server.wait(timeout=30)
    health_p95 = sorted(times["health"])[int(0.95 * (len(times["health"]) - 1))]
    result = {
        "clients": args.clients,
        "rounds": args.rounds,
        "pace_s": args.pace,
        "seconds": round(elapsed, 1),
        "goal_p95_s": 0.1,
        "failures": failures[:10],
        "pages": {},
    }
    print(
        f"{args.clients} clients, {sum(map(len, times.values())):,} requests in {elapsed:.1f} s; {len(failures)} failed"
    )
    for name, ts in times.items():
        ts.sort()
        p95 = ts[int(0.95 * (len(ts) - 1))]
        result["pages"][name] = {
            "median_ms": round(statistics.median(ts) * 1000, 1),
            "p95_ms": round(p95 * 1000, 1),
            "p95_over_health": round(p95 / health_p95, 1),
            "met": p95 <= 0.1,
        }
        print(
            f"  {name:13s} median {statistics.median(ts) * 1000:6.1f} ms  p95 {p95 * 1000:6.1f} ms  "
            f"({p95 / health_p95:5.1f}x health)  {'met' if p95 <= 0.1 else 'MISSED'}"
        )
    result["login_storm"] = storm
    print(
        f"login storm: {storm['logins_tried']} logins tried ({storm['refused_401']} real password checks refused); "
        f"/api/health p95 {storm['storm_p95_ms']} ms during it against {storm['quiet_p95_ms']} ms quiet "
        f"({storm['storm_over_quiet']}x; goal < 50 ms: {'met' if storm['met'] else 'MISSED'})"
    )
    result["crowd"] = crowd
    print(
        f"a crowd at once: {crowd['live_pages']} live pages ({crowd['pages_got_the_event']} got the event), "
        f"{crowd['logins']} logins, {crowd['token_requests']} token requests; {crowd['answered_500']} answered 500; "
        f"/api/health p95 {crowd['health_p95_ms']} ms (median {crowd['health_median_ms']} ms; goal < 100 ms: "
        f"{'met' if crowd['met'] else 'MISSED'})"
    )
    write_result("pages", result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
