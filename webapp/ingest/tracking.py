"""Tracking data in the formats kloppy reads (SkillCorner, TRACAB, Second Spectrum, Sportec, Metrica EPTS) as
robot-like tracks in the SPL own-team frame.

kloppy turns the teams to a static orientation (the home team attacks +x in both periods) and normalises the pitch
to [0, 1] x [0, 1] (y downward); Touchline then scales it onto the rule set's field, in mm, with +y 90 degrees
counter-clockwise of +x. The away team's positions are turned half a circle so that each team's +x points at the
goal it attacks, as in the SPL's own-team frame. Players carry no heading: theta is the direction of travel
(kept while a player stands). Periods follow each other on one clock (period p starts at (p - 1) * 3000 s), so a
half-time break is a gap. Each player is b<jersey> (home) or o<jersey> (away); their lineup position code (GK, LCB,
CM, ST, ...) names the role.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from webapp.ingest.checks import FieldBounds, Refused

PERIOD_S = 3000.0  # clock offset between periods: longer than any half, so periods never overlap
MOVING_MM_S = 300.0  # slower than this, a player keeps the heading it had

PROVIDERS = ("skillcorner", "tracab", "secondspectrum", "sportec", "metrica")


@dataclass
class PlayerTrack:
    key: str  # b<jersey> / o<jersey>
    jersey: int
    name: str
    position: str  # the lineup position code kloppy gives (GK, LCB, ... ; UNK when it gives none)
    t: list[float] = field(default_factory=list)
    x: list[float] = field(default_factory=list)
    y: list[float] = field(default_factory=list)
    alive: list[bool] = field(default_factory=list)  # the ball was in play
    ball: list[tuple[float, float]] = field(default_factory=list)  # the ball on the field (nan when not tracked)
    theta: np.ndarray = field(default_factory=lambda: np.zeros(0))  # filled once the track is complete

    def ball_relative(self) -> np.ndarray:
        """(n, 2) the ball in the player's frame (+x along its heading), nan where the ball was not tracked."""
        b = np.array(self.ball, dtype=float).reshape(-1, 2)
        dx, dy = b[:, 0] - np.array(self.x), b[:, 1] - np.array(self.y)
        c, s = np.cos(self.theta), np.sin(self.theta)
        return np.column_stack([c * dx + s * dy, -s * dx + c * dy])


@dataclass
class TrackingData:
    home: str
    away: str
    players: dict[str, PlayerTrack]
    frames: int


def meta_beside(raw: Path) -> Path:
    """The meta-data file that goes with a raw-data file, by the providers' and kloppy's naming."""
    name = raw.name
    for a, b in (
        ("structured_data", "match_data"),
        ("raw_data", "meta_data"),
        ("_raw", "_meta"),
        ("positional", "meta"),
        ("tracking", "metadata"),
    ):
        if a in name:
            found = raw.with_name(name.replace(a, b))
            for candidate in (found, found.with_suffix(".json"), found.with_suffix(".xml")):
                if candidate.exists():
                    return candidate
    raise FileNotFoundError(f"no meta-data file found beside {raw}; name it with --meta")


def _loader(provider: str) -> Callable:
    if provider == "skillcorner":
        from kloppy import skillcorner

        return lambda meta, raw, **kw: skillcorner.load(meta_data=meta, raw_data=raw, include_empty_frames=False, **kw)
    if provider == "tracab":
        from kloppy import tracab

        return lambda meta, raw, **kw: tracab.load(meta_data=meta, raw_data=raw, **kw)
    if provider == "secondspectrum":
        from kloppy import secondspectrum

        return lambda meta, raw, **kw: secondspectrum.load(meta_data=meta, raw_data=raw, **kw)
    if provider == "sportec":
        from kloppy import sportec

        return lambda meta, raw, **kw: sportec.load_tracking(meta_data=meta, raw_data=raw, **kw)
    if provider == "metrica":
        from kloppy import metrica

        return lambda meta, raw, **kw: metrica.load_tracking_epts(meta_data=meta, raw_data=raw, **kw)
    raise ValueError(f"provider: {provider!r} is not one of {', '.join(PROVIDERS)}")


def read(
    provider: str,
    raw: Path,
    meta: Path | None,
    length: float,
    width: float,
    sample_rate: float | None = None,
    limit: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    border: float | None = None,
) -> TrackingData:
    """Every player's positions in its own-team frame on a `length` x `width` mm field. The whole recording is
    read and checked before anything is stored: a file the provider's reader cannot read, a position off the
    field and its `border` strip (when one is given: an import into a match), two players of a team with one
    number, or no position at all is refused (Refused, a ValueError) with what is wrong."""
    from kloppy.domain import BallState, Orientation

    meta = meta or meta_beside(raw)
    loader = _loader(provider)
    try:
        dataset = loader(str(meta), str(raw), coordinates="kloppy", sample_rate=sample_rate, limit=limit)
        dataset = dataset.transform(to_orientation=Orientation.STATIC_HOME_AWAY)
        home_team, away_team = dataset.metadata.teams
    except FileNotFoundError:
        raise
    except Exception as exc:  # noqa: BLE001 - kloppy's readers raise what their parsers raise on a foreign file
        raise Refused(f"{raw.name} (with {meta.name}) cannot be read as {provider} tracking data: {exc!r}") from None
    bounds = FieldBounds.around(length, width, border) if border is not None else FieldBounds(np.inf, np.inf)
    players: dict[str, PlayerTrack] = {}
    for team, letter in ((home_team, "b"), (away_team, "o")):
        for p in team.players:
            if p.jersey_no is None or not 1 <= int(p.jersey_no) <= 99:
                continue
            code = p.starting_position.code if p.starting_position is not None else "UNK"
            players[p.player_id] = PlayerTrack(
                f"{letter}{int(p.jersey_no)}", int(p.jersey_no), p.name or "", code or "UNK"
            )
    away_ids = {p.player_id for p in away_team.players}
    total = len(dataset.records)
    for i, frame in enumerate(dataset.records):
        t = (frame.period.id - 1) * PERIOD_S + frame.timestamp.total_seconds()
        alive = frame.ball_state is None or frame.ball_state == BallState.ALIVE
        b = frame.ball_coordinates
        ball = (
            ((b.x - 0.5) * length, (0.5 - b.y) * width)
            if b is not None and b.x is not None and b.y is not None
            else (np.nan, np.nan)
        )
        for player, data in frame.players_data.items():
            c = data.coordinates
            track = players.get(player.player_id)
            if c is None or track is None or c.x is None or c.y is None or not (np.isfinite(c.x) and np.isfinite(c.y)):
                continue
            x, y = (c.x - 0.5) * length, (0.5 - c.y) * width
            bounds.position(f"frame {i + 1}: player {track.key}", x, y)
            bx, by = ball
            if player.player_id in away_ids:
                x, y, bx, by = -x, -y, -bx, -by
            track.t.append(round(t, 3))
            track.x.append(float(x))
            track.y.append(float(y))
            track.alive.append(alive)
            track.ball.append((bx, by))
        if progress and (i + 1) % 5000 == 0:
            progress(i + 1, total)
    for track in players.values():
        track.theta = headings(np.array(track.t), np.array(track.x), np.array(track.y))
    found = {k: v for k, v in players.items() if v.t}
    if not found:
        raise Refused(f"{raw.name}: no player has a position in any of its {total} frames")
    keys = [p.key for p in found.values()]
    if len(set(keys)) != len(keys):
        raise Refused(f"{raw.name}: two players of one team wear the same number")
    return TrackingData(home_team.name, away_team.name, found, total)


def headings(t: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The direction of travel at each sample; a player slower than MOVING_MM_S keeps the heading it had."""
    theta = np.zeros(len(t))
    if len(t) < 2:
        return theta
    dt = np.maximum(np.diff(t), 1e-6)
    vx, vy = np.diff(x) / dt, np.diff(y) / dt
    moving = np.hypot(vx, vy) >= MOVING_MM_S
    step = np.where(moving, np.arctan2(vy, vx), np.nan)
    last = 0.0
    for i, a in enumerate(step):
        if not np.isnan(a):
            last = a
        theta[i + 1] = last
    theta[0] = theta[1]
    return theta


def poses(track: PlayerTrack) -> list:
    """The player's samples as pose rows (the ball, where tracked, in the player's frame and seen just now)."""
    from webapp.models import PoseCreate

    rel = track.ball_relative()
    out = []
    for i, t in enumerate(track.t):
        seen = bool(np.isfinite(rel[i, 0]))
        out.append(
            PoseCreate(
                agent=track.key,
                t=t,
                x=track.x[i],
                y=track.y[i],
                theta=float(track.theta[i]),
                playing=track.alive[i],
                ball_age=0.0 if seen else -1.0,
                ball_x=float(rel[i, 0]) if seen else None,
                ball_y=float(rel[i, 1]) if seen else None,
            )
        )
    return out


def import_recording(
    session, recording: TrackingData, match, progress: Callable[[int, int], None] | None = None, batch: int = 5000
) -> int:
    """Add the recording's players as agents and their samples as poses; answer the number of poses stored."""
    from webapp import store
    from webapp.models import AgentCreate

    have = store.agent_keys(session, match.id)
    tracks = sorted(recording.players.values(), key=lambda p: p.key)
    keys = [p.key for p in tracks]
    if len(set(keys)) != len(keys):
        raise ValueError("two players of one team wear the same number")
    missing = [p for p in tracks if p.key not in have]
    if missing:
        store.add_agents(
            session,
            match,
            [AgentCreate(key=p.key, jersey=p.jersey, name=f"{p.name} ({p.position})"[:100]) for p in missing],
            loc=("tracking",),
        )
    total = sum(len(p.t) for p in tracks)
    done = 0
    for p in tracks:
        rows = poses(p)
        for start in range(0, len(rows), batch):
            store.add_poses(session, match.id, rows[start : start + batch], loc=("tracking", p.key), bounded=False)
            session.commit()
            done += len(rows[start : start + batch])
        if progress:
            progress(done, total)
    return done
