"""Importing the real RoboCup 2023 status messages (shared/data); skipped where the data is absent."""

import subprocess
import sys
from pathlib import Path

import pytest
from sqlmodel import Session

from tests.conftest import SHARED_DATA
from webapp.ingest import spl_status

CSV = SHARED_DATA / "spl-rc2023-bhuman-htwk" / "first-half.csv"
pytestmark = pytest.mark.skipif(not CSV.exists(), reason=f"the match data is absent: {CSV} (shared/data)")


def test_rows_times_and_agents():
    rows = spl_status.read(CSV)
    assert len(rows) == 8956
    poses = spl_status.poses(rows, home_team=5)
    assert len(poses) == len(rows)
    assert {p.agent for p in poses} == {f"b{n}" for n in range(1, 10)} | {"o1", "o2", "o3", "o6", "o7"}
    times = [p.t for p in poses]
    assert times == sorted(times) and times[0] == 0 and times[-1] < 601
    assert len({(p.agent, p.t) for p in poses}) == len(poses)  # one pose per robot and time
    parked = [p for p in poses if p.agent == "b9"]
    assert all(p.fallen for p in parked) and abs(parked[0].x + 3900) < 1  # the substitutes stay parked, fallen


def test_import_into_a_match_over_the_api(client, app, tmp_path):
    mid = client.post("/api/matches", json={"name": "RC23", "home_team": "B-Human", "away_team": "HTWK Robots"}).json()[
        "id"
    ]
    with Session(app.state.engine) as s:
        from webapp.store import get_match

        n = spl_status.import_file(s, CSV, get_match(s, mid), home_team=5)
    assert n == 8956
    keeper = client.get(f"/api/matches/{mid}/poses?agent=b1&limit=100000").json()
    assert len(keeper) > 400 and all(p["ball_age"] is not None for p in keeper)
    assert sum(p["playing"] for p in keeper) > 300
    assert sum(1 for p in keeper if p["x"] < -3000) / len(keeper) > 0.8  # the goalkeeper stays near its own goal


def test_the_command_shows_progress(db_url):
    exe = str(Path(sys.executable).with_name("touchline"))
    env = {"TOUCHLINE_DATABASE_URL": db_url, "PATH": "/usr/bin:/bin"}
    out = subprocess.run(
        [exe, "import", "spl-status-csv", str(CSV)], capture_output=True, text=True, env=env, check=True
    ).stdout
    assert "(100 %)" in out and "imported 8956 poses" in out


def test_an_import_of_2023_data_is_judged_by_the_2023_rules(db_url):
    """A match the import makes carries the rules of its data's year; hand-made matches keep the thesis's."""
    from sqlmodel import Session, create_engine, select

    from webapp.models import Match

    exe = str(Path(sys.executable).with_name("touchline"))
    env = {"TOUCHLINE_DATABASE_URL": db_url, "PATH": "/usr/bin:/bin"}
    subprocess.run([exe, "import", "spl-status-csv", str(CSV)], capture_output=True, text=True, env=env, check=True)
    with Session(create_engine(db_url)) as session:
        (match,) = session.exec(select(Match)).all()
    assert match.rule_set == "spl-2023"
