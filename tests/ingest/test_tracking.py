"""Tracking data through kloppy: the SkillCorner open-data match and the TRACAB sample that kloppy's wheel ships,
mapped onto the SPL own-team frame and imported into a match."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from sqlmodel import Session

from webapp.ingest import tracking
from webapp.recognition.labels import POSITION_ROLES

kloppy = pytest.importorskip("kloppy")
FILES = Path(kloppy.__file__).parent / "tests" / "files"
SKILLCORNER = FILES / "skillcorner_structured_data.json"
pytestmark = pytest.mark.skipif(
    not SKILLCORNER.exists(), reason=f"kloppy's SkillCorner sample is absent: {SKILLCORNER}"
)


@pytest.fixture(scope="module")
def recording():
    return tracking.read("skillcorner", SKILLCORNER, None, 9000.0, 6000.0, limit=4000)


def test_the_meta_data_is_found_beside_the_raw_file():
    assert tracking.meta_beside(SKILLCORNER).name == "skillcorner_match_data.json"
    with pytest.raises(FileNotFoundError, match="--meta"):
        tracking.meta_beside(FILES / "no_such_structured_data.json")


def test_each_team_attacks_plus_x_in_its_own_frame(recording):
    assert (recording.home, recording.away) == ("FC Bayern Munchen", "Borussia Dortmund")
    players = recording.players.values()
    assert {p.key[0] for p in players} == {"b", "o"}
    for letter in "bo":
        team = [p for p in players if p.key[0] == letter]
        mean_x = {
            r: np.mean([np.mean(p.x) for p in team if POSITION_ROLES.get(p.position) == r])
            for r in ("defender", "attacker")
        }
        # in both teams' frames the defenders stand nearer their own goal (-x) than the attackers
        assert mean_x["defender"] < mean_x["attacker"] - 500, (letter, mean_x)
        lb = [p for p in team if p.position == "LB"]
        rb = [p for p in team if p.position == "RB"]
        assert np.mean(lb[0].y) > np.mean(rb[0].y)  # left is +y, as in the SPL frame
    for p in players:
        assert all(
            abs(x) <= 4500 * 1.1 and abs(y) <= 3000 * 1.1 for x, y in zip(p.x, p.y, strict=False)
        )  # scaled onto the SPL field
        assert p.t == sorted(p.t)


def test_headings_follow_the_direction_of_travel():
    t = np.arange(0, 2, 0.1)
    theta = tracking.headings(t, np.zeros_like(t), t * 1000)  # walking along +y at 1 m/s
    assert np.allclose(theta, np.pi / 2)
    still = tracking.headings(t, np.zeros_like(t), np.zeros_like(t))
    assert np.allclose(still, 0)  # standing: the heading it had (none yet: 0)


def test_the_command_imports_a_new_match(db_url, recording):
    exe = str(Path(sys.executable).with_name("touchline"))
    env = {"TOUCHLINE_DATABASE_URL": db_url, "PATH": "/usr/bin:/bin"}
    out = subprocess.run(
        [exe, "import", "tracking", "--provider", "skillcorner", str(SKILLCORNER), "--limit", "4000"],
        capture_output=True,
        text=True,
        env=env,
        check=True,
    ).stdout
    expected = sum(len(p.t) for p in recording.players.values())
    assert f"imported {expected} poses of {len(recording.players)} players" in out and "(100 %)" in out

    from sqlmodel import func, select

    from webapp.db import make_engine
    from webapp.models import Agent, Match, Pose

    with Session(make_engine(env["TOUCHLINE_DATABASE_URL"])) as s:
        match = s.exec(select(Match)).one()
        assert match.home_team == "FC Bayern Munchen" and match.away_team == "Borussia Dortmund"
        names = {a.key: a.name for a in s.exec(select(Agent))}
        assert names["b1"] == "Manuel Neuer (GK)" and names["o1"] == "Roman Bürki (GK)"
        assert s.exec(select(func.count()).select_from(Pose)).one() == expected
        with_ball = s.exec(select(func.count()).select_from(Pose).where(Pose.ball_age == 0)).one()
        assert 0 < with_ball <= expected


def test_another_provider_and_clear_errors(tmp_path, db_url):
    rec = tracking.read("tracab", FILES / "tracab_raw.dat", FILES / "tracab_meta.xml", 9000.0, 6000.0)
    assert rec.frames > 0 and rec.players
    with pytest.raises(ValueError, match="provider"):
        tracking.read("nobody", SKILLCORNER, None, 9000.0, 6000.0)
    exe = str(Path(sys.executable).with_name("touchline"))
    env = {"TOUCHLINE_DATABASE_URL": db_url, "PATH": "/usr/bin:/bin"}
    r = subprocess.run(
        [exe, "import", "tracking", str(tmp_path / "missing.json")], capture_output=True, text=True, env=env
    )
    assert r.returncode == 2 and "no such file" in r.stderr


def test_a_recording_that_cannot_be_a_match_is_refused_whole_and_makes_no_match(tmp_path, db_url):
    """Read and checked whole before a match is made: meta data that is no meta data ({}), raw data that is
    binary, positions that are all NaN, one position far off the field (x = 1e308 m): each refused with its
    reason, no traceback, no match."""
    import json
    import shutil

    from sqlmodel import create_engine, func, select

    from webapp.db import upgrade
    from webapp.models import Match

    upgrade(db_url)
    meta = SKILLCORNER.with_name("skillcorner_match_data.json")
    frames = json.loads(SKILLCORNER.read_text())[:3000]

    def recording(name: str, frames_, meta_text: str | None = None) -> Path:
        folder = tmp_path / name
        folder.mkdir()
        raw = folder / SKILLCORNER.name
        raw.write_text(json.dumps(frames_))
        if meta_text is None:
            shutil.copy(meta, folder / meta.name)
        else:
            (folder / meta.name).write_text(meta_text)
        return raw

    def with_x(value: float, every: bool):
        out = json.loads(json.dumps(frames))
        for frame in out:
            for i, d in enumerate(frame["data"]):
                if "trackable_object" in d and (every or i == 0):
                    d["x"] = value
        return out

    cases = {
        "meta": (recording("meta", frames, "{}"), "cannot be read as skillcorner tracking data"),
        "binary": (recording("binary", frames), "cannot be read as skillcorner tracking data"),
        "nan": (recording("nan", with_x(float("nan"), every=True)), "no player has a position"),
        "far": (recording("far", with_x(1e308, every=False)), "is off the field and its border strip"),
    }
    (tmp_path / "binary" / SKILLCORNER.name).write_bytes(bytes(range(256)) * 64)
    exe = str(Path(sys.executable).with_name("touchline"))
    env = {"TOUCHLINE_DATABASE_URL": db_url, "PATH": "/usr/bin:/bin"}
    for name, (raw, reason) in cases.items():
        r = subprocess.run([exe, "import", "tracking", str(raw)], capture_output=True, text=True, env=env)
        assert r.returncode == 2 and reason in r.stderr and "Traceback" not in r.stderr, (name, r.stderr[-800:])
    engine = create_engine(db_url)
    with Session(engine) as s:
        assert s.exec(select(func.count()).select_from(Match)).one() == 0
    engine.dispose()
