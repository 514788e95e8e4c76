"""Importing the real RoboCup 2023 status messages, as the product ships them (webapp/demo_data)."""

import gzip
import itertools
import math
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from sqlmodel import Session

from tests.helpers import make_match
from webapp.demo import REAL_DATA
from webapp.ingest import spl_status

CSV = REAL_DATA  # the shipped half (webapp/demo_data), byte for byte the shared data's once decompressed
RC23 = {"name": "RC23", "home_team": "B-Human", "away_team": "HTWK Robots", "rule_set": "spl-2023"}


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
    mid = make_match(client, **RC23)["id"]
    with Session(app.state.engine) as s:
        from webapp.store import get_match

        done = spl_status.import_file(s, CSV, get_match(s, mid), home_team=5)
    assert done.poses == 8956
    # Nobody enacts the GC-op, whose acts the game's states are: none is recorded, and each is named as left out.
    assert done.states == 0 and len(done.left) == 12 and all("nobody enacts GC-op" in c.why for c in done.left)
    assert client.get(f"/api/matches/{mid}/events").json() == []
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
    assert "(100 %)" in out and "imported 8956 poses and 12 game-state changes" in out


def test_an_import_of_2023_data_is_judged_by_the_2023_rules(db_url):
    """A match the import makes carries the rules of its data's year; hand-made matches keep the thesis's."""
    from sqlmodel import Session, create_engine, select

    from webapp.models import Match

    exe = str(Path(sys.executable).with_name("touchline"))
    env = {"TOUCHLINE_DATABASE_URL": db_url, "PATH": "/usr/bin:/bin"}
    subprocess.run([exe, "import", "spl-status-csv", str(CSV)], capture_output=True, text=True, env=env, check=True)
    with Session(create_engine(db_url)) as session:
        (match,) = session.exec(select(Match)).all()
    assert match.rule_set == "spl-2023" and match.status.value == "finished"


def _flag_turns(rows):
    """When the messages' flag turns, read straight from the rows: (t, playing) for each turn, and the start of a
    record that starts in play."""
    timed = list(spl_status.timed(rows))
    start = [(timed[0][0], True)] if timed and timed[0][1].playing else []
    return start + [(t, r.playing) for (_, a), (t, r) in itertools.pairwise(timed) if r.playing != a.playing]


def test_the_game_states_the_messages_tell():
    """Each turn of the flag is one change: to playing, or to ready (the clock ran on through all four stops);
    set comes at the latest it can have, 45 s into ready or at the kick-off, whichever is sooner; the record ends
    with the clock standing at 7 (129 messages, seven times a median second of play): the half was finished."""
    rows = spl_status.read(CSV)
    changes = spl_status.game_states(rows, ready_max=45.0)
    P, R, S, F = spl_status.PLAYING, spl_status.READY, spl_status.SET, spl_status.FINISHED
    assert [c.state for c in changes] == [P] + [R, S, P] * 3 + [R, F]
    assert changes[-1].t == 600 - 7
    turns = _flag_turns(rows)
    assert [(c.t, c.state == P) for c in changes if c.state not in (S, F)] == turns
    for ready, set_, playing in zip(changes[1::3], changes[2::3], changes[3::3], strict=False):
        assert set_.t == min(ready.t + 45.0, playing.t)
    # the last stop, at 578.4 s, lasts 15.6 s to the end of the record: ready, no set yet, then finished
    assert changes[-2].t > 578 and max(t for t, _ in spl_status.timed(rows)) - changes[-2].t < 45


def test_the_monitor_follows_the_imported_game(client, app):
    """Imported into a match whose GC-op is h4, the states are h4's acts: at every second of the half the monitor's
    phase is playing exactly where the messages say so, its clock shows the messages' secsRemaining, and no norm
    about the kick-off is broken."""
    mid = make_match(client, ["h4"], **RC23)["id"]
    assert client.post(f"/api/matches/{mid}/contracts", json={"agent": "h4", "role": "GC-op"}).status_code == 201
    with Session(app.state.engine) as s:
        from webapp.store import get_match

        done = spl_status.import_file(s, CSV, get_match(s, mid), home_team=5)
    assert done.states == 12 and done.left == []
    events = client.get(f"/api/matches/{mid}/events").json()
    assert len(events) == 12 and {(e["actor"], e["act"], e["source"]) for e in events} == {
        ("h4", "inform", "status messages")
    }
    rows = spl_status.read(CSV)
    flags = {}
    for t, r in spl_status.timed(rows):
        flags.setdefault(int(t), []).append((r.playing, r.secs_remaining))
    for second in range(2, 594, 7):  # every 7th second, a whole second away from the turns' fractions
        if second not in flags or len({p for p, _ in flags[second]}) > 1:
            continue
        state = client.get(f"/api/matches/{mid}/state?t={second + 0.5}").json()
        playing, secs = flags[second][0]
        assert (state["clock"]["phase"] == "playing") == playing, second
        assert abs(state["clock"]["remaining"] - (secs - 0.5)) <= 1.0, (second, state["clock"], secs)
        assert state["violations"] == [], second
    assert client.get(f"/api/matches/{mid}/state?t=590").json()["clock"]["phase"] == "ready"
    assert client.get(f"/api/matches/{mid}/state?t=594").json()["clock"]["phase"] == "finished"


def test_a_second_import_of_the_file_is_refused_whole(client, app):
    """The states go in one transaction with the first poses: the file again stores no state twice."""
    mid = make_match(client, ["h4"], **RC23)["id"]
    client.post(f"/api/matches/{mid}/contracts", json={"agent": "h4", "role": "GC-op"})
    from webapp.store import get_match

    with Session(app.state.engine) as s:
        spl_status.import_file(s, CSV, get_match(s, mid), home_team=5)
    with Session(app.state.engine) as s, pytest.raises(ValueError, match="it was imported before"):
        spl_status.import_file(s, CSV, get_match(s, mid), home_team=5)
    assert len(client.get(f"/api/matches/{mid}/events").json()) == 12


def _rows(segments):
    """Status rows from (playing, seconds, clock runs in the stop, messages a second): the clock stands at 600 until
    the first kick-off, falls a second a second while playing, and in a stop only where it runs."""
    rows, secs, started = [], 600, False
    for playing, seconds, runs, per_second in segments:
        started = started or playing
        for _ in range(seconds):
            rows += [spl_status.StatusRow(playing, 2, 5, False, 0, 0, 0, -1, 0, 0, secs)] * per_second
            if secs > 0 and started and (playing or runs):
                secs -= 1
    return rows


def _clock_stood_at_the_end(rows) -> bool:
    """The record ends out of play, its last clock value held by more than twice the messages of a median second
    of play (counted here from the rows, as a person would count them)."""
    if not any(r.playing for r in rows) or rows[-1].playing:
        return False
    per_second = sorted(
        sum(1 for r in rows if r.playing and r.secs_remaining == v)
        for v in {r.secs_remaining for r in rows if r.playing}
    )
    mid = len(per_second) // 2
    median = per_second[mid] if len(per_second) % 2 else (per_second[mid - 1] + per_second[mid]) / 2
    tail = len(
        list(
            itertools.takewhile(lambda r: not r.playing and r.secs_remaining == rows[-1].secs_remaining, reversed(rows))
        )
    )
    return tail > 2 * median


segment = st.tuples(st.booleans(), st.integers(1, 70), st.booleans(), st.integers(1, 3))


@settings(max_examples=300, deadline=None)
@given(st.lists(segment, min_size=1, max_size=12))
def test_every_turn_of_the_flag_is_one_state_change(segments):
    rows = _rows(segments)
    changes = spl_status.game_states(rows, ready_max=45.0)
    P, R, S, F = spl_status.PLAYING, spl_status.READY, spl_status.SET, spl_status.FINISHED
    timed = list(spl_status.timed(rows))
    ends_finished = _clock_stood_at_the_end(rows)
    if ends_finished and changes and changes[-1].why.startswith("the record ends"):
        assert changes[-1].state == F and changes[-1].t <= timed[-1][0]
        changes = changes[:-1]
    else:
        assert not ends_finished or (changes and changes[-1].state == F)
    assert [(c.t, c.state == P) for c in changes if c.state != S] == _flag_turns(rows)
    assert [c.t for c in changes] == sorted(c.t for c in changes)
    for i, change in enumerate(changes):
        if change.state in (P, S):
            continue
        stop = [r for t, r in timed if t >= change.t]
        stop = stop[: next((k for k, r in enumerate(stop) if r.playing), len(stop))]
        clock_ran = stop[-1].secs_remaining < stop[0].secs_remaining
        assert change.state == (R if clock_ran else F if stop[0].secs_remaining <= 0 else None)
        following = changes[i + 1] if i + 1 < len(changes) else None
        resumes = next((c.t for c in changes[i + 1 :] if c.state == P), None)
        if change.state != R:
            assert following is None or following.state == P
            continue
        reaches = [t for t, _ in timed if t >= change.t][len(stop) - 1] >= change.t + 45.0
        if resumes is None and not reaches:
            assert following is None  # the record ends in ready: no set is known
        else:
            assert following is not None and following.state == S
            assert change.t <= following.t == min(change.t + 45.0, resumes if resumes is not None else math.inf)


def _command(db_url, *args):
    exe = str(Path(sys.executable).with_name("touchline"))
    env = {"TOUCHLINE_DATABASE_URL": db_url, "PATH": "/usr/bin:/bin"}
    return subprocess.run([exe, "import", "spl-status-csv", *args], capture_output=True, text=True, env=env)


def test_the_command_refuses_a_bad_file_or_a_second_import_and_changes_nothing(db_url, tmp_path):
    from sqlmodel import create_engine, func, select

    from webapp.models import Event, Match, Pose

    header, *lines = gzip.decompress(CSV.read_bytes()).decode().splitlines()[:4]
    files = {
        "columns.csv": "a,b\n1,2\n",
        "empty.csv": header + "\n",
        "number.csv": "\n".join([header, *lines[:2], lines[2].replace(lines[2].split(",")[4], "abc", 1)]) + "\n",
        "clock.csv": "\n".join([header, lines[0].rsplit(",", 2)[0] + ",700,True"]) + "\n",
    }
    reasons = {
        "columns.csv": "it has no column playing, player, team",
        "empty.csv": "it has no status message",
        "number.csv": "line 4: could not convert string to float: 'abc'",
        "clock.csv": "line 2: secsremaining 700 is more than a half's 600 s",
    }
    for name, text in files.items():
        (tmp_path / name).write_text(text)
        done = _command(db_url, str(tmp_path / name))
        assert done.returncode == 2 and reasons[name] in done.stderr and "Traceback" not in done.stderr, done.stderr
    assert _command(db_url, "--match", "9", str(CSV)).stderr.strip() == "no match 9"
    assert _command(db_url, str(CSV)).returncode == 0
    again = _command(db_url, "--match", "1", str(CSV))
    assert again.returncode == 2 and "poses of these robots at this file's times already" in again.stderr
    with Session(create_engine(db_url)) as session:
        counts = [session.exec(select(func.count()).select_from(table)).one() for table in (Match, Event, Pose)]
    assert counts == [1, 12, 8956]  # one match, its 12 states and its poses, each once


def _counts(db_url) -> list[int]:
    from sqlmodel import create_engine, func, select

    from webapp.models import Agent, Event, Match, Pose

    engine = create_engine(db_url)
    try:
        with Session(engine) as session:
            return [session.exec(select(func.count()).select_from(t)).one() for t in (Match, Agent, Event, Pose)]
    finally:
        engine.dispose()


def test_a_file_with_a_value_no_status_message_has_is_refused_whole_and_makes_no_match(db_url, tmp_path):
    """Every row is checked before anything is stored: a number that is not finite, a player number no
    GameController sends (GC 3: 1 to 20), a robot off the field and its border strip (spl-2023: 9 x 6 m and
    0.7 m), binary data; the refusal names the line and the reason, and no match is made, none changed."""
    header, *lines = gzip.decompress(CSV.read_bytes()).decode().splitlines()
    columns = header.split(",")

    def with_value(column: str, value: str, line: int = 3) -> str:
        cells = lines[line - 2].split(",")
        cells[columns.index(column)] = value
        return "\n".join([header, *lines[: line - 2], ",".join(cells), *lines[line - 1 :]]) + "\n"

    cases = {
        "nan.csv": (with_value("x", "nan"), "line 3: x is nan, not a finite number"),
        "inf.csv": (with_value("bally", "inf", 5), "line 5: bally is inf, not a finite number"),
        "zero.csv": (with_value("player", "0"), "line 3: player number 0 is not one a GameController sends"),
        "minus.csv": (with_value("player", "-3"), "line 3: player number -3 is not one"),
        "huge.csv": (with_value("player", "1e20"), "line 3: invalid literal for int()"),
        "far.csv": (with_value("x", "1e308", 7), "line 7: position (1e+308, "),
        "off.csv": (with_value("y", "3800"), "is off the field and its border strip (|x| <= 5200, |y| <= 3700)"),
    }
    assert _command(db_url, str(CSV), "--rule-set", "spl-2023").returncode == 0  # a match to import into
    before = _counts(db_url)
    for name, (text, reason) in cases.items():
        (tmp_path / name).write_text(text)
        for extra in ((), ("--match", "1")):
            done = _command(db_url, "--rule-set", "spl-2023", *extra, str(tmp_path / name))
            assert done.returncode == 2 and reason in done.stderr, (name, extra, done.stderr)
            assert "Traceback" not in done.stderr
    (tmp_path / "binary.csv").write_bytes(header.encode() + b"\n" + bytes(range(128, 256)) * 4)
    done = _command(db_url, str(tmp_path / "binary.csv"))
    assert done.returncode == 2 and "it is not text" in done.stderr and "Traceback" not in done.stderr
    assert _counts(db_url) == before  # no match made, the one there unchanged


def test_a_compressed_file_may_not_expand_without_bound(tmp_path):
    bomb = tmp_path / "bomb.csv.gz"
    with gzip.open(bomb, "wb") as f:
        f.write(b",".join(c.encode() for c in spl_status.COLUMNS) + b"\n")
        for _ in range(64):
            f.write(b" " * (1 << 20))  # 64 MiB of blanks, a few hundred kB compressed
    assert bomb.stat().st_size < 1 << 20
    from webapp.ingest import checks

    with pytest.raises(ValueError, match="expands past 16 MiB"), checks.bounded(bomb, limit=16 << 20) as f:
        while f.read(1 << 16):
            pass


def test_a_match_opened_for_a_file_has_its_gc_op_and_ends_finished(client, app):
    """The import's flow, as the command runs it: a new match with an agent enacting the GameController's actor,
    the file's states recorded as that agent's acts, then the match played and over."""
    from webapp.gamecontroller.mapping import mapping_for
    from webapp.models import MatchCreate, MatchStatus

    rows = spl_status.read(CSV)
    with Session(app.state.engine) as s:
        match = spl_status.open_match(
            s, MatchCreate(name="RC23", home_team="B-Human", away_team="HTWK Robots", rule_set="spl-2023")
        )
        assert match.status is MatchStatus.scheduled
        done = spl_status.import_into(s, rows, match, 5, opened=True)
        s.refresh(match)
        from webapp.contracts.store import initial_map

        roles = initial_map(s, match.id)
        assert match.status is MatchStatus.finished and roles["h4"] == mapping_for("spl-2023").actor == "GC-op"
    assert done.poses == 8956 and done.states == 12 and done.left == []


def _overflowing_half(path: Path) -> Path:
    """The shipped half as GameController 3 runs a half out (timer.rs: behaviorAtZero overflow): its clock after
    the kick-off 10 s lower, so play goes on past 0 and the half ends, finished by hand, with the clock at -3."""
    header, *lines = gzip.decompress(CSV.read_bytes()).decode().splitlines()
    out, played = [header], False
    for line in filter(None, lines):
        cells = line.split(",")
        played = played or cells[0] == "true"
        if played:
            cells[10] = str(int(cells[10]) - 10)
        out.append(",".join(cells))
    path.write_text("\n".join(out) + "\n")
    return path


def test_a_half_whose_clock_runs_below_0_is_read_and_goes_on_past_its_length():
    rows = spl_status.read(_overflowing_half(Path(__file__).with_name("overflow.csv")))
    Path(__file__).with_name("overflow.csv").unlink()
    assert min(r.secs_remaining for r in rows) == -3
    changes = spl_status.game_states(rows, ready_max=45.0)
    assert changes[-1].state == spl_status.FINISHED and changes[-1].t == 600 + 3
    assert max(t for t, _ in spl_status.timed(rows)) > 603  # the match clock goes on past the half's 600 s


def test_the_command_imports_a_second_half_after_the_first(db_url, tmp_path):
    """`--half 2 --match N`: the second half begins after what the match holds of the first (600 s at least), and
    its clock below 0 goes on past 1,200 s, until it is finished."""
    from sqlmodel import create_engine, select

    from webapp.models import Event, Pose

    assert _command(db_url, str(CSV)).returncode == 0
    done = _command(db_url, str(_overflowing_half(tmp_path / "second-half.csv")), "--match", "1", "--half", "2")
    assert done.returncode == 0, done.stderr
    with Session(create_engine(db_url)) as s:
        times = s.exec(select(Pose.t).where(Pose.match_id == 1)).all()
        states = [(e.t, e.args["content"]) for e in s.exec(select(Event).where(Event.match_id == 1)).all()]
    assert len(times) == 2 * 8956 and max(times) > 1200
    assert (593.0, "'finished'") in states and (1203.0, "'finished'") in states
    assert min(t for t, c in states if t >= 600) > 600  # the second half's first state after the first's finish
    again = _command(db_url, str(tmp_path / "second-half.csv"), "--match", "1", "--half", "2")
    assert again.returncode == 2 and "imported before" in again.stderr
