"""The demo match: agents b1-b6 and h1-h5, the opponent's robots, a few minutes of events and poses.

Deterministic (a fixed seed, no clock reads in the content), so every new user sees the same first match.
"""

from __future__ import annotations

import functools
import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from sqlmodel import Session, select

from webapp import PROJECT_ROOT, store
from webapp.coach import store as coach
from webapp.contracts import store as contracts
from webapp.gamecontroller.matches import OPERATOR, open_match
from webapp.models import (
    AgentCreate,
    EventCreate,
    Match,
    MatchCreate,
    MatchStatus,
    PoseCreate,
    RoleSwitchCreate,
    TeamSide,
)
from webapp.society.spec import load_society

if TYPE_CHECKING:
    from webapp.recognition.labels import Window
    from webapp.recognition.online import Trained

DEMO_NAME = "Demo: Touchline Robots vs Edinferno"
DURATION = 180.0  # seconds of the demo half
POSE_RATE = 2.0  # poses per robot per second, as the SPL status messages come

HUMANS = [
    ("h1", "Head referee"),
    ("h2", "Assistant referee"),
    ("h3", "Assistant referee"),
    ("h4", "GameController operator"),
    ("h5", "Team member"),
]

# (t, actor, act, args): a kick-off, a pushing penalty played through, a pickup request, coach messages, two
# attackers helping each other; and what goes wrong: a penalty applied late, the coach talking to a robot
# directly, a robot holding the ball too long with no decision.
SCRIPT: list[tuple[float, str, str, dict]] = [
    (0.0, "h4", "inform", {"receiver": "Robots", "content": "'ready'"}),
    (4.0, "b1", "walk", {"to": "legalPos"}),
    (6.0, "b2", "walk", {"to": "legalPos"}),
    (8.0, "b3", "walk", {"to": "legalPos"}),
    (30.0, "h4", "inform", {"receiver": "Robots", "content": "'set'"}),
    (31.0, "h2", "place", {"object": "ball", "pos": "center"}),
    (35.0, "h1", "inform", {"receiver": "society", "content": "gameSituation(KickOff)"}),
    (35.0, "h4", "inform", {"receiver": "Robots", "content": "'playing'"}),
    (61.0, "h1", "check", {"robot": "b3", "violation": "Pushing"}),
    (62.0, "h1", "decide-penalty", {"robot": "b3", "violation": "Pushing", "penalty": "standardRemovalPenalty"}),
    (62.5, "h1", "inform", {"receiver": "society", "content": "decide-penalty(b3, Pushing, standardRemovalPenalty)"}),
    (63.0, "h1", "request", {"receiver": "h2", "content": "apply-penalty(b3, standardRemovalPenalty)"}),
    (66.0, "h2", "apply-penalty", {"robot": "b3", "penalty": "standardRemovalPenalty"}),
    (66.0, "h4", "inform", {"receiver": "b3", "content": "'penalized'"}),
    (66.0, "h4", "adjust-clock", {"state": "timed-penalty-started", "robot": "b3"}),
    (101.0, "h4", "adjust-clock", {"state": "timed-penalty-10sec-left", "robot": "b3"}),
    (101.0, "h4", "inform", {"receiver": "society", "content": "clockState(timed-penalty-10sec-left, b3)"}),
    (95.0, "b4", "fall", {}),
    (99.0, "b4", "get-up", {}),
    (111.0, "h4", "adjust-clock", {"state": "timed-penalty-ended", "robot": "b3"}),
    (111.0, "h4", "inform", {"receiver": "society", "content": "clockState(timed-penalty-ended, b3)"}),
    (111.0, "h2", "place", {"object": "b3", "pos": "returnPos"}),
    (120.0, "h5", "request", {"receiver": "h1", "content": "pickup(b4)"}),
    (124.0, "h1", "decide-request", {"applicant": "h5", "request": "pickup(b4)", "decision": "accept"}),
    (124.5, "h1", "inform", {"receiver": "society", "content": "decide-request(h5, pickup(b4), accept)"}),
    (125.0, "h1", "request", {"receiver": "h3", "content": "apply-request(h5, pickup(b4))"}),
    (129.0, "h3", "apply-request", {"applicant": "h5", "request": "pickup(b4)"}),
    (150.0, "h5", "repair", {"robot": "b4"}),
    (142.0, "b5", "gain-ballPossession", {"object": "ball"}),
    (143.0, "b2", "walk", {"to": "supportPos"}),
    (150.0, "b6", "decide-tactic", {"tactic": "keep the ball", "library": "Tactics"}),
    (155.0, "h1", "check", {"robot": "b5", "violation": "IllegalDefender"}),
    (155.5, "h1", "decide-penalty", {"robot": "b5", "violation": "IllegalDefender"}),
    (157.0, "h1", "request", {"receiver": "h3", "content": "apply-penalty(b5, standardRemovalPenalty)"}),
    (160.0, "b6", "communicate", {"receiver": "b2", "channel": "direct"}),
    (162.0, "b4", "hold-ball", {}),
    (168.0, "h3", "apply-penalty", {"robot": "b5", "penalty": "standardRemovalPenalty"}),
    (170.0, "h1", "inform", {"receiver": "society", "content": "gameSituation(GoalScored, home)"}),
    (175.0, "b4", "release-ball", {}),
    (180.0, "h4", "inform", {"receiver": "Robots", "content": "'finished'"}),
]


# Coach messages of every fate: (sent at, text, decision, decided at, reason, override).
COACH_MESSAGES = [
    (80.0, "press left wing", "forward", 83.0, "", False),
    (100.0, "pass to 3", "drop", 102.0, "noNumbers: a digit", False),
    (112.0, "two up front", "drop", 113.0, "noNumbers: a number word", False),
    (124.0, "\x07\x07", "drop", 125.0, "not human-readable", False),
    (136.0, "attack along the left wing now", "forward", 138.0, "the head referee allowed the longer tip", True),
    (140.0, "shoot", "drop", 141.0, "interval: too soon after the last one", False),
    (151.0, "keep the ball", "forward", 156.0, "", False),
]

# The coach swaps defender and attacker; later b4 drops back by dynamic role switching.
SWITCHES = [
    RoleSwitchCreate(t=90.0, swap=["b2", "b3"], decided_by="coach"),
    RoleSwitchCreate(t=140.0, agent="b4", role="defender", decided_by="dynamic-role-switching"),
]


def agents() -> list[AgentCreate]:
    robots = [AgentCreate(key=f"b{n}", jersey=n) for n in range(1, 7)]
    opponents = [AgentCreate(key=f"o{n}", jersey=n) for n in range(1, 6)]
    humans = [AgentCreate(key=k, name=name) for k, name in HUMANS]
    return robots + opponents + humans


def poses(seed: int = 2014) -> list[PoseCreate]:
    """Smooth, seeded trajectories in each team's own frame: keepers near their goal, the rest roaming."""
    rng = np.random.default_rng(seed)
    ts = np.arange(0.0, DURATION, 1.0 / POSE_RATE)
    out: list[PoseCreate] = []
    for team in ("b", "o"):
        for n in range(1, 6):
            phase, speed = rng.uniform(0, 2 * math.pi), rng.uniform(0.06, 0.12)
            if n == 1:
                x = -4200 + 150 * np.sin(speed * ts + phase)
                y = 600 * np.sin(0.5 * speed * ts + phase)
            else:
                # the defender never comes within 1.1 m of its goal line, where only a keeper stands (the keeper
                # keeps within 0.75 m of its goal): the one nearest its goal is the goalkeeper all match
                base_x, reach = {2: (-2000, 1400), 3: (-800, 1800), 4: (600, 1800), 5: (1500, 1800)}[n]
                x = base_x + reach * np.sin(speed * ts + phase)
                y = 2200 * np.sin(0.7 * speed * ts + 2 * phase)
            x = x + rng.normal(0, 15, ts.size)
            y = y + rng.normal(0, 15, ts.size)
            theta = np.arctan2(np.gradient(y), np.gradient(x))
            fallen = np.zeros(ts.size, dtype=bool)
            if n == 4:
                fallen[(ts >= 95) & (ts < 99)] = True
            out += [
                PoseCreate(
                    agent=f"{team}{n}",
                    t=float(t),
                    x=round(float(xx), 1),
                    y=round(float(yy), 1),
                    theta=round(float(th), 4),
                    fallen=bool(f),
                    playing=bool(35 <= t < 180),
                )
                for t, xx, yy, th, f in zip(ts, x, y, theta, fallen, strict=False)
            ]
    return out


DEMO_USERS = [
    ("admin", None),
    ("referee", "h1"),
    ("assistant", "h2"),
    ("assistant2", "h3"),
    ("operator", "h4"),
    ("teammember", "h5"),
]
DEFAULT_DEMO_PASSWORD = "touchline-demo"


def load_demo_users(session: Session, match: Match, password: str) -> list[str]:
    """Demo accounts: an admin, and one person per human role of the demo match (each linked to its agent)."""
    from webapp.auth import accounts
    from webapp.models import User

    made = []
    for name, agent in DEMO_USERS:
        if session.exec(select(User).where(User.name == name)).first() is None:
            accounts.add_user(session, name, password, admin=agent is None)
            made.append(name)
        if agent:
            accounts.link_agent(session, name, match.id, agent)
    return made


REAL_NAME = "Demo (real data): B-Human vs HTWK Robots, RoboCup 2023, first half"
REAL_DATA = PROJECT_ROOT / "webapp" / "demo_data" / "spl-rc2023-bhuman-htwk" / "first-half.csv.gz"
REAL_HOME_TEAM = 5  # B-Human's SPL team number: its robots are b1, b2, ...
ACKNOWLEDGMENT = "This product includes software developed by SPQR Team (http://spqr.diag.uniroma1.it/)."


def load_real_match(session: Session) -> tuple[Match, bool]:
    """The second demo match: the real first half (the robots' own status messages), judged by the rules of its
    year, with the robots' recorded poses, ball and game state; unless it exists."""
    from webapp.ingest import spl_status

    existing = session.exec(select(Match).where(Match.name == REAL_NAME)).first()
    if existing is not None:
        return existing, False
    match = open_match(
        session,
        MatchCreate(
            name=REAL_NAME,
            competition="RoboCup 2023 Bordeaux (data: GameController 3 log, extracted by the SPQR Team)",
            field="",
            home_team="B-Human",
            away_team="HTWK Robots",
            rule_set="spl-2023",
        ),
        dict(HUMANS)[OPERATOR],
        ("demo", "agents"),
    )
    crew = [AgentCreate(key=k, name=n) for k, n in HUMANS if k != OPERATOR]
    store.add_agents(session, match, crew, loc=("demo", "agents"))
    rows = spl_status.read(REAL_DATA)
    spl_status.add_robots(session, match, rows, REAL_HOME_TEAM)
    society = load_society(match.rule_set)
    for agent, role in (
        ("b1", "goalkeeper"),
        ("o1", None),
        ("h1", "h-ref"),
        ("h2", "a-ref"),
        ("h3", "a-ref"),
        ("h5", "h-tm"),
    ):
        if role:
            contracts.assign_role(session, society, match, agent, role)
    for key in ("b2", "b3", "b4", "b5", "b6", "b7"):  # the field players; b8 and b9 are substitutes, parked all half
        contracts.assign_role(session, society, match, key, "attacker" if int(key[1:]) % 2 else "defender")
    spl_status.import_rows(session, rows, match, REAL_HOME_TEAM)  # h4, the GC-op, records the game's states
    match.status = MatchStatus.finished
    session.add(match)
    session.commit()
    session.refresh(match)
    return match, True


def load_demo_matches(session: Session) -> list[tuple[Match, bool]]:
    """Create the demo matches unless they exist (the scripted one first, the real one beside it); answer each
    with whether it was created."""
    found = [_load_scripted(session), load_real_match(session)]
    for match, _ in found:
        session.refresh(match)
    return found


def load_demo(session: Session) -> tuple[Match, bool]:
    """The demo matches, created unless they exist; answers the scripted one and whether it was created."""
    return load_demo_matches(session)[0]


def _load_scripted(session: Session) -> tuple[Match, bool]:
    existing = session.exec(select(Match).where(Match.name == DEMO_NAME)).first()
    if existing is not None:
        return existing, False
    match = store.create_match(
        session,
        MatchCreate(
            name=DEMO_NAME,
            competition="Touchline demo",
            field="Field A",
            home_team="Touchline Robots",
            away_team="Edinferno",
            rule_set="thesis",
        ),
    )
    store.add_agents(session, match, agents(), loc=("demo", "agents"))
    society = load_society(match.rule_set)
    contracts.apply_formation(session, society, match, "offensive")
    match.status = MatchStatus.live
    session.add(match)
    session.commit()
    events = [EventCreate(t=t, actor=a, act=act, args=args, source="demo") for t, a, act, args in SCRIPT]
    store.append_events(session, match.id, events, loc=("demo", "events"))
    session.commit()
    for switch in SWITCHES:
        contracts.record_switch(session, society, match, switch)
    for sent, text, decision, decided, reason, override in COACH_MESSAGES:
        message = coach.submit(session, society, match, TeamSide.home, text, sent, source="demo", by="demo coach")
        if decision == "forward":
            coach.forward(session, match, message, "h4", override, reason, decided, by="demo operator")
        else:
            coach.drop(session, match, message, "h4", reason, decided, by="demo operator")
    all_poses = poses()
    for start in range(0, len(all_poses), 5000):
        store.add_poses(session, match.id, all_poses[start : start + 5000], loc=("demo", "poses"))
    session.commit()
    train_demo_model(session)
    session.refresh(match)
    return match, True


def train_demo_model(session: Session) -> None:
    """The demo's recognition models (behaviours and roles), trained on the real first half's robots (labels
    derived as for any real data, the half read as the evaluation reads it), so what the scripted demo shows is
    out of sample."""
    from webapp.recognition import online

    stat = REAL_DATA.stat()
    for task, trained, found in _demo_models(REAL_DATA, stat.st_size, stat.st_mtime_ns):
        online.store_model(
            session,
            f"demo {task} (trained on the real first half, RoboCup 2023)",
            task,
            trained,
            found,
            ["spl-rc2023-bhuman-htwk first half"],
        )


@functools.cache
def _demo_models(data: Path, size: int, mtime_ns: int) -> tuple[tuple[str, Trained, list[Window]], ...]:
    """The demo's models as trained on the half, once per process for each version of its file: training is
    deterministic, and every store the process fills (a test's, a second demo load) gets the same models."""
    import io

    from webapp.recognition import online, results

    society = load_society("spl-2023")
    length, width = society.parameters["fieldLength"].value, society.parameters["fieldWidth"].value
    out = []
    for task in ("recognise", "role"):
        found = results.task_windows(
            task, [str(data)], length / 2, length, width, progress=io.StringIO(), home_team=REAL_HOME_TEAM
        )
        if len({w.label for w in found}) == 2:
            out.append((task, online.train(task, found, length / 2, length, width), found))
    return tuple(out)
