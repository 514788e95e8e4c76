"""The pitch scene for the real SPL match: the expected nodes, and robot positions read back through viser."""

import math
import time

import numpy as np
import pytest

from tests.helpers import free_port
from webapp.demo import REAL_DATA
from webapp.ingest import spl_status
from webapp.pitch import geometry as g
from webapp.pitch.scene import PitchScene
from webapp.society.spec import load_society

CSV = REAL_DATA  # the shipped half (webapp/demo_data), byte for byte the shared data's once decompressed
viser = pytest.importorskip("viser")


@pytest.fixture
def server():
    s = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    yield s
    s.stop()


def params():
    return {n: p.value for n, p in load_society().parameters.items()}


def test_frames():
    assert g.to_home_frame(1000, 500, 0.0, home=True) == (1.0, 0.5, 0.0)
    x, y, th = g.to_home_frame(1000, 500, 0.0, home=False)
    assert (x, y) == (-1.0, -0.5) and abs(abs(th) - math.pi) < 1e-9  # the away team faces our goal


def test_scene_of_the_real_match(server):
    poses = spl_status.poses(spl_status.read(CSV), home_team=5)
    scene = PitchScene(server, params(), poses)
    assert set(scene.handles) >= {"/robots/home", "/robots/away", "/labels/b1", "/labels/o7"}
    assert len(scene.teams["home"]) == 9 and scene.teams["away"] == ["o1", "o2", "o3", "o6", "o7"]
    t = 300.0
    scene.show(t)
    home = scene.handles["/robots/home"]
    positions = np.asarray(home.batched_positions)
    for i, agent in enumerate(scene.teams["home"]):
        last = max((p for p in poses if p.agent == agent and p.t <= t), key=lambda p: p.t)
        assert positions[i][0] == pytest.approx(last.x / 1000, abs=1e-3) and positions[i][1] == pytest.approx(
            last.y / 1000, abs=1e-3
        )
    away = np.asarray(scene.handles["/robots/away"].batched_positions)
    o1 = max((p for p in poses if p.agent == "o1" and p.t <= t), key=lambda p: p.t)
    assert away[0][0] == pytest.approx(-o1.x / 1000, abs=1e-3)  # turned into the home frame
    b9 = scene.robot_states(t)["b9"]
    assert b9[2] and b9[0][2] > 0  # the parked substitute lies fallen


def test_a_match_exports_as_a_viser_recording(client, match):
    mid = match["id"]
    client.post(
        f"/api/matches/{mid}/poses",
        json={"poses": [{"agent": "b1", "t": float(t), "x": -4000 + 100 * t, "y": 0, "theta": 0} for t in range(5)]},
    )
    r = client.get(f"/matches/{mid}/pitch.viser")
    assert r.status_code == 200 and r.headers["content-disposition"].endswith('.viser"')
    recording = _read_recording(r.content)
    assert recording["viserVersion"] == viser.__version__
    frames = sorted({round(t, 6) for t, _ in recording["messages"]})
    assert frames == [0.0, 1.0, 2.0, 3.0, 4.0]  # a frame for each second of the 4 s of poses
    nodes = {m.get("name") for _, m in recording["messages"]}
    assert {"/field/grass", "/robots/home", "/labels/b1"} <= nodes and "/robots/away" not in nodes
    (grass,) = [m for _, m in recording["messages"] if m.get("name") == "/field/grass" and "props" in m]
    assert grass["props"]["dimensions"][:2] == [9.0, 6.0]  # the rule set's field, in metres
    player = client.get(f"/matches/{mid}/pitch.viser?player=true")
    assert player.status_code == 200 and "<html" in player.text.lower()


def _read_recording(data: bytes) -> dict:
    """A .viser file as viser writes it (viser/infra/_infra.py, StateSerializer.serialize): the inner size (8
    bytes, little-endian), then zstd of the msgpack's length (8 bytes) and the msgpack of the messages."""
    import msgspec
    import zstandard

    size = int.from_bytes(data[:8], "little")
    inner = zstandard.ZstdDecompressor().decompress(data[8:], max_output_size=size)
    n = int.from_bytes(inner[:8], "little")
    return msgspec.msgpack.decode(inner[8 : 8 + n])


def test_live_poses_extend_the_scene(server):
    from types import SimpleNamespace as P

    scene = PitchScene(server, params(), [P(agent="b1", t=0.0, x=-4000.0, y=0.0, theta=0.0, fallen=False)])
    scene.extend([P(agent="b1", t=2.0, x=-3000.0, y=100.0, theta=0.5, fallen=False)])
    scene.show(2.0)
    assert np.asarray(scene.handles["/robots/home"].batched_positions)[0][0] == pytest.approx(-3.0)


def test_ball_and_trails_from_the_real_match(server):
    poses = spl_status.poses(spl_status.read(CSV), home_team=5)
    scene = PitchScene(server, params(), poses)
    seen = [t for t in range(60, 600, 20) if scene.ball_at(float(t)) is not None]
    assert len(seen) > 10  # the robots see the ball most of the time
    x, y = scene.ball_at(float(seen[0]))
    assert -5.5 < x < 5.5 and -3.7 < y < 3.7  # on the carpet
    segs, colours = scene.trails(300.0)
    assert segs.shape[1:] == (2, 3) and len(segs) > 20 and colours.shape == segs.shape
    scene.show(300.0)
    assert scene.handles["/ball"].visible and scene.handles["/trails"] is not None


def test_a_recording_is_built_once_per_version_of_the_match(client, match):
    """A second download of an unchanged match is the recording already built; a new pose makes it anew."""
    from webapp.pitch.service import recordings

    mid = match["id"]
    poses = [{"agent": "b1", "t": float(t), "x": -4000 + 100 * t, "y": 0, "theta": 0} for t in range(3)]
    client.post(f"/api/matches/{mid}/poses", json={"poses": poses})
    before = recordings.builds
    first = client.get(f"/matches/{mid}/pitch.viser").content
    again = client.get(f"/matches/{mid}/pitch.viser").content
    assert recordings.builds == before + 1 and again == first
    more = [{"agent": "b1", "t": 5.0, "x": -3000, "y": 0, "theta": 0}]
    assert client.post(f"/api/matches/{mid}/poses", json={"poses": more}).status_code == 201
    longer = _read_recording(client.get(f"/matches/{mid}/pitch.viser").content)
    assert recordings.builds == before + 2 and round(max(t for t, _ in longer["messages"])) == 5


def test_a_finished_matchs_recording_is_built_ahead_of_the_first_download(client, match, app):
    """The builder of recordings (started with the app when the 3D viewer is on) builds a finished match's
    recording and its player page in one build; the first download is then served as built."""
    import threading

    from webapp.pitch.service import Recordings

    mid = match["id"]
    poses = [{"agent": "b1", "t": float(t), "x": -4000 + 100 * t, "y": 0, "theta": 0} for t in range(3)]
    client.post(f"/api/matches/{mid}/poses", json={"poses": poses})
    for status in ("live", "finished"):
        assert client.patch(f"/api/matches/{mid}", json={"status": status}).status_code == 200
    ahead, stop = Recordings(), threading.Event()
    builder = threading.Thread(target=ahead.ahead, args=(app.state.engine, stop, 0.05))
    builder.start()
    try:
        deadline = time.monotonic() + 30
        while ahead.builds == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
    finally:
        stop.set()
        builder.join(timeout=30)
    assert ahead.builds == 1
    data, html = ahead.both(app.state.engine, mid)
    assert ahead.builds == 1  # served as built: no second build, for the file or the player page
    assert _read_recording(data)["messages"] and "<html" in html.lower()
    import base64

    assert base64.b64encode(data).decode() in html  # the player page plays the very same recording
