"""A synthetic match for benchmarks and cross-checks: every scene type, again and again, with violations.

Deterministic (seeded): each round plays a kick-off, a penalty (sometimes applied late, sometimes never), the
standard removal penalty's clock, a pickup request accepted or rejected, a coach message forwarded or dropped,
two attackers helping each other, a robot falling, and now and then the coach talking to a robot directly.
"""

from __future__ import annotations

import random
from collections.abc import Iterator

from webapp import agents as agent_keys
from webapp.monitor.fold import EventView
from webapp.society.spec import load_society

# The offensive formation of the spec (3.3.4): the synthetic match's initial contracts.
CONTRACTS = dict(next(f for f in load_society("thesis").formations if f.id == "offensive").contracts)
AGENTS = {k: agent_keys.kind(k) for k in CONTRACTS}
SRP = "standardRemovalPenalty"


def rounds(seed: int = 7) -> Iterator[list[tuple]]:
    rng = random.Random(seed)
    n = 0
    while True:
        n += 1
        robot = rng.choice(["b2", "b3", "b4", "b5"])
        helper = "b4" if robot != "b4" else "b5"
        late = rng.random() < 0.2
        missing = rng.random() < 0.1
        steps: list[tuple[float, str, str, dict[str, object]]] = [
            (0, "h4", "inform", {"receiver": "Robots", "content": "'ready'"}),
            (2, "b1", "walk", {"to": "legalPos"}),
            (20, "h4", "inform", {"receiver": "Robots", "content": "'set'"}),
            (21, "h2", "place", {"object": "ball", "pos": "center"}),
            (25, "h1", "inform", {"receiver": "society", "content": "gameSituation(KickOff)"}),
            (25, "h4", "inform", {"receiver": "Robots", "content": "'playing'"}),
            (30, "b3", "gain-ballPossession", {"object": "ball"}),
            (31, "b4", "walk", {"to": "supportPos"}),
            (40, "h1", "check", {"robot": robot, "violation": "Pushing"}),
            (41, "h1", "decide-penalty", {"robot": robot, "violation": "Pushing", "penalty": SRP}),
            (42, "h1", "inform", {"receiver": "society", "content": f"decide-penalty({robot}, Pushing, {SRP})"}),
            (42, "h1", "request", {"receiver": "h2", "content": f"apply-penalty({robot}, {SRP})"}),
        ]
        if not missing:
            t_apply = 55 if late else 45
            steps += [
                (t_apply, "h2", "apply-penalty", {"robot": robot, "penalty": SRP}),
                (t_apply, "h4", "inform", {"receiver": robot, "content": "'penalized'"}),
                (t_apply, "h4", "adjust-clock", {"state": "timed-penalty-started", "robot": robot}),
                (t_apply + 35, "h4", "adjust-clock", {"state": "timed-penalty-10sec-left", "robot": robot}),
                (
                    t_apply + 35,
                    "h4",
                    "inform",
                    {"receiver": "society", "content": f"clockState(timed-penalty-10sec-left, {robot})"},
                ),
                (t_apply + 45, "h4", "adjust-clock", {"state": "timed-penalty-ended", "robot": robot}),
                (
                    t_apply + 45,
                    "h4",
                    "inform",
                    {"receiver": "society", "content": f"clockState(timed-penalty-ended, {robot})"},
                ),
                (t_apply + 45, "h2", "place", {"object": robot, "pos": "returnPos"}),
            ]
        accept = rng.random() < 0.7
        steps += [
            (60, "h5", "request", {"receiver": "h1", "content": f"pickup({helper})"}),
            (
                62,
                "h1",
                "decide-request",
                {"applicant": "h5", "request": f"pickup({helper})", "decision": "accept" if accept else "reject"},
            ),
            (
                62,
                "h1",
                "inform",
                {
                    "receiver": "society",
                    "content": f"decide-request(h5, pickup({helper}), '{'accept' if accept else 'reject'}')",
                },
            ),
        ]
        if accept:
            steps += [
                (63, "h1", "request", {"receiver": "h3", "content": f"apply-request(h5, pickup({helper}))"}),
                (66, "h3", "apply-request", {"applicant": "h5", "request": f"pickup({helper})"}),
                (80, "h5", "repair", {"robot": helper}),
            ]
        message = f"tip {n}"
        good = rng.random() < 0.8
        steps += [
            (70, "b6", "decide-tactic", {"tactic": message, "library": "Tactics"}),
            (71, "b6", "send-message", {"receiver": "h4", "message": message}),
            (73, "h4", "check-coach-message", {"message": message, "verdict": good}),
        ]
        steps += (
            [
                (74, "h4", "inform", {"receiver": "Players", "content": f"'{message}'"}),
                (74, "h4", "display", {"message": message}),
            ]
            if good
            else [(74, "h4", "drop", {"message": message, "reason": "noNumbers"})]
        )
        steps += [(75, "b2", "fall", {}), (78, "b2", "get-up", {})]
        if rng.random() < 0.1:
            steps.append((79, "b6", "communicate", {"receiver": "b3", "channel": "direct"}))
        steps.append((120, "h4", "inform", {"receiver": "Robots", "content": "'finished'"}))
        yield sorted(steps, key=lambda s: s[0])


def events(count: int, seed: int = 7) -> list[EventView]:
    out: list[EventView] = []
    offset = 0.0
    for steps in rounds(seed):
        for dt, actor, act, args in steps:
            out.append(EventView(len(out) + 1, offset + dt, actor, act, dict(args)))
            if len(out) == count:
                return out
        offset += 130.0
    return out
