"""Recordings read straight from files into labelled tracks, for training and evaluation.

A recording is an SPL GameController status-message CSV (`*.csv`, or gzip-compressed `*.csv.gz`) or tracking
data in a format kloppy reads (the raw-data file, its meta-data file found beside it); `kloppy:skillcorner` names
the SkillCorner open-data match that kloppy's wheel ships (Bayern Munich vs Borussia Dortmund, 2019, broadcast
tracking at 10 Hz).
Agents are named after their recording (`first-half:b3`) so that players of different files stay apart.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from webapp.recognition import team
from webapp.recognition.labels import (
    BROADCAST_ROLE_WINDOW_S,
    POSITION_ROLES,
    ROLE_WINDOW_S,
    parked,
    role_of,
    tracks_from_poses,
)
from webapp.recognition.tracks import Track, resample

# Broadcast tracking loses players whenever they leave the camera's view; spells off camera up to this long are
# bridged (interpolated) so that 30-s role windows exist at all, goalkeepers included.
TRACKING_MAX_GAP_S = 10.0
KLOPPY_SAMPLES = {
    "kloppy:skillcorner": ("skillcorner", "skillcorner_structured_data.json", "skillcorner_match_data.json")
}


@dataclass
class Recording:
    """One file's players as tracks ready for labelling."""

    name: str
    tracks: list[Track]
    roles: dict[str, str | None]  # agent -> role label, None for players without one (substitutes without a position)
    kind: str  # "spl-status" or the tracking provider

    @property
    def role_window_s(self) -> float:
        """How long its role windows are: a minute of robots' own tracks, 30 s of broadcast tracking."""
        return ROLE_WINDOW_S if self.kind == "spl-status" else BROADCAST_ROLE_WINDOW_S


def resolve(spec: str, provider: str = "skillcorner") -> tuple[str, Path, Path | None]:
    """(kind, raw path, meta path or None) of a recording named on the command line."""
    if spec in KLOPPY_SAMPLES:
        import kloppy

        kind, raw, meta = KLOPPY_SAMPLES[spec]
        files = Path(kloppy.__file__).parent / "tests" / "files"
        return kind, files / raw, files / meta
    path = Path(spec)
    return ("spl-status", path, None) if path.name.lower().endswith((".csv", ".csv.gz")) else (provider, path, None)


def read(
    spec: str,
    home_team: int = 5,
    length: float = 9000.0,
    width: float = 6000.0,
    provider: str = "skillcorner",
    progress=sys.stderr,
    frames: int | None = None,
) -> Recording:
    """The recording's tracks (each with its team context) and roles; `frames` reads only that many frames of
    tracking data."""
    kind, raw, meta = resolve(spec, provider)
    if not raw.exists():
        raise FileNotFoundError(f"no such file: {raw}")
    print(f"reading {spec}", file=progress, flush=True)
    name = spec.split(":", 1)[1] if spec in KLOPPY_SAMPLES else raw.name.split(".")[0]
    if kind == "spl-status":
        from webapp.ingest import spl_status

        rows = spl_status.poses(spl_status.read(raw), home_team)
        substitutes = parked(rows)
        tracks = tracks_from_poses(p for p in rows if p.agent not in substitutes)
        roles: dict[str, str | None] = {t.agent: role_of(t.agent) for t in tracks}
    else:
        from webapp.ingest import tracking

        rec = tracking.read(
            kind,
            raw,
            meta,
            length,
            width,
            limit=frames,
            progress=lambda done, total: print(f"  {done}/{total} frames", file=progress, flush=True),
        )
        tracks, roles = [], {}
        for p in rec.players.values():
            tracks += resample(p.key, p.t, p.x, p.y, p.theta, max_gap=TRACKING_MAX_GAP_S)
            roles[p.key] = POSITION_ROLES.get(p.position)
    for t in tracks:
        t.agent = f"{name}:{t.agent}"
    team.attach(tracks, length / 2)
    return Recording(name, tracks, {f"{name}:{k}": v for k, v in roles.items()}, kind)


def windows_of(specs: list[str], label: Callable[[Recording], list], **kwargs) -> list:
    """The labelled windows of every recording (label: recording -> windows)."""
    out = []
    for spec in specs:
        out += label(read(spec, **kwargs))
    return out
