"""The SPL GameController status-message CSV (RoboCup 2023, B-Human vs HTWK Robots) into a match's poses.

Each row is one status message a robot sent; `secsremaining` is the only time stamp (1 s): the messages of one
second are spread evenly inside it. Positions stay in each robot's own-team frame (origin at the centre, +x
towards the goal the team attacks), which is Touchline's frame too. The home team's robots are b<jersey>, the
other team's o<jersey>.
"""

from __future__ import annotations

import csv
import gzip
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from itertools import groupby
from pathlib import Path

from webapp.models import PoseCreate

TRUE = {"true", "True", "TRUE", "1"}


@dataclass(frozen=True)
class StatusRow:
    playing: bool
    player: int
    team: int
    fallen: bool
    x: float
    y: float
    theta: float
    ball_age: float
    ball_x: float
    ball_y: float
    secs_remaining: int


def read(path: Path) -> list[StatusRow]:
    """The rows of a status-message CSV (gzip-compressed when its name ends in .gz)."""
    with gzip.open(path, "rt", newline="") if path.suffix == ".gz" else path.open(newline="") as f:
        return [
            StatusRow(
                r["playing"] in TRUE,
                int(r["player"]),
                int(r["team"]),
                r["fallen"] in TRUE,
                float(r["x"]),
                float(r["y"]),
                float(r["theta"]),
                float(r["ballage"]),
                float(r["ballx"]),
                float(r["bally"]),
                int(r["secsremaining"]),
            )
            for r in csv.DictReader(f)
        ]


def timed(rows: list[StatusRow], half_seconds: int = 600) -> Iterator[tuple[float, StatusRow]]:
    """Match time for each row: the second it was sent in, plus its place among that second's messages."""
    for secs, group in groupby(rows, key=lambda r: r.secs_remaining):
        batch = list(group)
        base = half_seconds - secs
        for i, row in enumerate(batch):
            yield round(base + i / len(batch), 4), row


def agent_key(row: StatusRow, home_team: int) -> str:
    return f"{'b' if row.team == home_team else 'o'}{row.player}"


def poses(rows: list[StatusRow], home_team: int, half_seconds: int = 600) -> list[PoseCreate]:
    return [
        PoseCreate(
            agent=agent_key(r, home_team),
            t=t,
            x=r.x,
            y=r.y,
            theta=r.theta,
            fallen=r.fallen,
            playing=r.playing,
            ball_age=r.ball_age,
            ball_x=r.ball_x,
            ball_y=r.ball_y,
        )
        for t, r in timed(rows, half_seconds)
    ]


def import_file(
    session, path: Path, match, home_team: int, progress: Callable[[int, int], None] | None = None, batch: int = 5000
) -> int:
    """Add the file's robots as agents (when missing) and its poses; answer the number of poses stored."""
    from webapp import store
    from webapp.models import AgentCreate

    rows = read(path)
    found = poses(rows, home_team)
    have = store.agent_keys(session, match.id)
    jerseys = {agent_key(r, home_team): r.player for r in rows}
    missing = sorted(k for k in jerseys if k not in have)
    if missing:
        store.add_agents(session, match, [AgentCreate(key=k, jersey=jerseys[k]) for k in missing], loc=("csv",))
    for start in range(0, len(found), batch):
        store.add_poses(session, match.id, found[start : start + batch], loc=("csv",))
        session.commit()
        if progress:
            progress(min(start + batch, len(found)), len(found))
    return len(found)
