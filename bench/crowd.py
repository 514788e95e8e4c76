"""A match day's crowd at once, against a running server: open live pages (server-sent events), concurrent
logins and concurrent token requests, with /api/health timed every 20 ms meanwhile.

The live pages all follow one match; once every one is connected, one event is recorded through the API and
each page must receive it. Prints one JSON object: the statuses answered, how many pages got the event, and
health's median and p95 during the crowd (goal: p95 under 100 ms, nothing 500).
Run by bench/pages.py (at 200 live pages, 50 logins, 50 token requests) and by tests/web/test_load.py; on its
own: `.venv/bin/python bench/crowd.py --url URL --match ID --token TOKEN --password PW --users N`.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import re
import statistics
import sys
import time

import httpx

MARKER = "crowd-check"


async def _login(base: str, name: str, password: str) -> int:
    async with httpx.AsyncClient(base_url=base, timeout=120) as c:
        page = await c.get("/login")
        token = re.search(r'name="csrf_token" value="([^"]+)"', page.text).group(1)
        r = await c.post("/login", data={"username": name, "password": password, "csrf_token": token})
        return r.status_code


async def _live_page(c: httpx.AsyncClient, path: str, connected: asyncio.Event, got: list, want: int) -> int:
    async with c.stream("GET", path) as r:
        if r.status_code != 200:
            connected.set()
            return r.status_code
        async for line in r.aiter_lines():
            if line.startswith(": connected"):
                got[1] += 1
                if got[1] == want:
                    connected.set()
            if MARKER in line:
                got[0] += 1
                return 200
    return 200


async def crowd(args) -> dict:
    base = args.url
    bearer = {"Authorization": f"Bearer {args.token}"}
    statuses: dict[str, list[int]] = {"live": [], "login": [], "token": [], "health": []}
    limits = httpx.Limits(max_connections=args.live + 10, max_keepalive_connections=args.live + 10)
    async with httpx.AsyncClient(base_url=base, timeout=120, limits=limits) as viewer:
        page = await viewer.get("/login")
        csrf = re.search(r'name="csrf_token" value="([^"]+)"', page.text).group(1)
        await viewer.post("/login", data={"username": args.admin, "password": args.password, "csrf_token": csrf})
        start = (await viewer.get(f"/api/matches/{args.match}", headers=bearer)).json()["last_seq"]
        connected, got = asyncio.Event(), [0, 0]
        path = f"/matches/{args.match}/events/stream?after_seq={start}"
        pages = [asyncio.create_task(_live_page(viewer, path, connected, got, args.live)) for _ in range(args.live)]
        await asyncio.wait_for(connected.wait(), 120)

        health_times: list[float] = []
        done = asyncio.Event()

        async def health() -> None:
            async with httpx.AsyncClient(base_url=base, timeout=120) as h:
                while not done.is_set():
                    t0 = time.perf_counter()
                    r = await h.get("/api/health")
                    health_times.append(time.perf_counter() - t0)
                    statuses["health"].append(r.status_code)
                    await asyncio.sleep(0.02)

        async def token_get() -> int:
            async with httpx.AsyncClient(base_url=base, timeout=120, headers=bearer) as c:
                return (await c.get(f"/api/matches/{args.match}/state")).status_code

        timer = asyncio.create_task(health())
        await asyncio.sleep(0.2)  # a few quiet samples first
        t0 = time.perf_counter()
        logins = [asyncio.create_task(_login(base, f"{args.prefix}{i}", args.password)) for i in range(args.logins)]
        tokens = [asyncio.create_task(token_get()) for _ in range(args.tokens)]
        event = {"t": 1.0, "actor": "h1", "act": "inform", "args": {"receiver": "h2", "content": f"'{MARKER}'"}}
        recorded = await viewer.post(f"/api/matches/{args.match}/events", json={"events": [event]}, headers=bearer)
        statuses["login"] = list(await asyncio.gather(*logins))
        statuses["token"] = list(await asyncio.gather(*tokens))
        busy = time.perf_counter() - t0
        try:
            statuses["live"] = list(await asyncio.wait_for(asyncio.gather(*pages), 60))
        except TimeoutError:
            for p in pages:
                p.cancel()
        done.set()
        await timer
    ordered = sorted(health_times)
    return {
        "live_pages": args.live,
        "logins": args.logins,
        "token_requests": args.tokens,
        "event_recorded": recorded.status_code,
        "pages_got_the_event": got[0],
        "statuses": {k: {str(s): v.count(s) for s in sorted(set(v))} for k, v in statuses.items()},
        "answered_500": sum(s >= 500 for v in statuses.values() for s in v),
        "busy_s": round(busy, 2),
        "health_samples": len(ordered),
        "health_median_ms": round(statistics.median(ordered) * 1000, 1),
        "health_p95_ms": round(ordered[int(0.95 * (len(ordered) - 1))] * 1000, 1),
        "health_max_ms": round(ordered[-1] * 1000, 1),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--url", required=True)
    parser.add_argument("--match", type=int, required=True)
    parser.add_argument("--token", required=True, help="an admin's bearer token")
    parser.add_argument("--admin", default="admin", help="the admin's user name (the live pages log in as it)")
    parser.add_argument("--password", required=True, help="the admin's password, and every crowd user's")
    parser.add_argument("--prefix", default="crowd-", help="the crowd's user names: PREFIX0, PREFIX1, ...")
    parser.add_argument("--live", type=int, default=200)
    parser.add_argument("--logins", type=int, default=50)
    parser.add_argument("--tokens", type=int, default=50)
    args = parser.parse_args(argv)
    print(json.dumps(asyncio.run(crowd(args))))
    return 0


if __name__ == "__main__":
    sys.exit(main())
