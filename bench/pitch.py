"""Streaming benchmark: the real SPL match (14 robots) replayed at 30 frames per second to three connected
websocket clients, against the same frames sent as one scene node per robot, in the same run.

Reported: the server's cost per frame for the batched meshes and for the per-robot baseline, their ratio
(batched / per-robot, lower is better), the server process's share of one core while streaming (CPU time over
wall time; the clients run in processes of their own, so it is the server's alone; goal at most 15%), and the
bytes per second each client receives. First, a real half's `.viser` recording: the time to build it, and to
serve it once built (goal: ready in at most 1 s from the request). Run: `make bench` or
`.venv/bin/python bench/pitch.py`.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import socket
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import viser
from report import write_result  # bench/ is on the path when a benchmark runs as a script
from websockets.sync.client import connect

from webapp.demo import REAL_DATA
from webapp.ingest import spl_status
from webapp.pitch import geometry as g
from webapp.pitch.scene import TEAM_COLOURS, PitchScene
from webapp.society.spec import load_society

ROOT = Path(__file__).resolve().parents[1]
CSV = REAL_DATA  # the shipped half (webapp/demo_data), as the product loads it
FPS = 30


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def client(port: int, ready, stop, out) -> None:
    """A websocket client speaking viser's protocol version, in a process of its own; counts what it receives."""
    ws = connect(f"ws://127.0.0.1:{port}", subprotocols=[f"viser-v{viser.__version__}"], max_size=None)
    ready.set()
    counted = 0
    while True:
        try:
            message = ws.recv(timeout=0.2)
        except TimeoutError:
            message = None
        except Exception:  # noqa: BLE001  the socket closed in any way: stop counting
            break
        if message is not None and stop.value == 0:
            counted += len(message)  # only while streaming: not the initial scene
        if stop.value == 2:
            break
    out.put(counted)
    ws.close()


class PerRobotScene(PitchScene):
    """The baseline: each robot its own mesh node, moved one by one."""

    def _build_static(self) -> None:
        super()._build_static()
        vertices, faces = g.nao_mesh()
        for team, agents in self.teams.items():
            if f"/robots/{team}" in self.handles:
                self.handles.pop(f"/robots/{team}").remove()
            for agent in agents:
                self.handles[f"/robot/{agent}"] = self.server.scene.add_mesh_simple(
                    f"/robot/{agent}", vertices, faces, color=TEAM_COLOURS[team]
                )

    def _show_robots(self, states: dict) -> None:
        for agent, (pos, wxyz, _) in states.items():
            handle = self.handles[f"/robot/{agent}"]
            handle.position, handle.wxyz = pos, wxyz
        self._show_labels(states)


def run(scene_class, poses, params, seconds: float, start: float, clients: int) -> dict:
    port = free_port()
    server = viser.ViserServer(host="127.0.0.1", port=port, verbose=False)
    ctx = mp.get_context("spawn")
    phase, out = ctx.Value("i", 1), ctx.Queue()  # 1: connecting, 0: streaming, 2: done
    try:
        scene = scene_class(server, params, poses)
        readies = [ctx.Event() for _ in range(clients)]
        procs = [ctx.Process(target=client, args=(port, r, phase, out), daemon=True) for r in readies]
        for p in procs:
            p.start()
        for r in readies:
            r.wait(60)
        time.sleep(1.5)  # the initial scene reaches every client
        phase.value = 0
        costs, frames = [], int(seconds * FPS)
        cpu0, t0 = time.process_time(), time.perf_counter()
        for i in range(frames):
            began = time.perf_counter()
            scene.show(start + i / FPS)
            costs.append(time.perf_counter() - began)
            wait = t0 + (i + 1) / FPS - time.perf_counter()
            if wait > 0:
                time.sleep(wait)
        time.sleep(0.3)  # the last frames leave the server's send loop
        cpu, wall = time.process_time() - cpu0, time.perf_counter() - t0
        phase.value = 2
        received = [out.get(timeout=30) for _ in procs]
        for p in procs:
            p.join(10)
        return {
            "robots": sum(len(a) for a in scene.teams.values()),
            "frames": frames,
            "frame_ms_median": statistics.median(costs) * 1000,
            "frame_ms_p95": float(np.percentile(costs, 95)) * 1000,
            "achieved_fps": frames / (wall - 0.3),
            "core_share": cpu / wall,
            "bytes_per_s_per_client": [r / wall for r in received],
        }
    finally:
        server.stop()


def import_half(url: str, rows: int | None = None) -> int:
    """A new store at `url` holding the real half (its first `rows` status messages) as a finished match."""
    from sqlmodel import Session

    from webapp.db import make_engine, upgrade
    from webapp.models import MatchCreate

    upgrade(url)
    engine = make_engine(url)
    with Session(engine) as session:
        match = spl_status.open_match(session, MatchCreate(name="half", home_team="B-Human", away_team="HTWK"))
        read = spl_status.read(CSV)
        spl_status.import_into(session, read[:rows] if rows else read, match, 5, opened=True)
        match_id = match.id
    engine.dispose()
    return match_id


def recording_wait(rows: int | None) -> dict:
    """A real half's `.viser` recording: the build itself (what a request waits that comes while its match is
    built), and the answer once built (what the first download of a finished match gets, the recording built
    ahead when the server started: webapp.pitch.service.Recordings.ahead). Against a store of its own."""
    import tempfile

    from webapp.db import make_engine
    from webapp.pitch.service import Recordings

    with tempfile.TemporaryDirectory() as tmp:
        url = f"sqlite:///{tmp}/pitch.db"
        match_id = import_half(url, rows)
        engine = make_engine(url)
        built = Recordings()
        start = time.perf_counter()
        data, _html = built.both(engine, match_id)
        build_s = time.perf_counter() - start
        served = []
        for _ in range(5):
            start = time.perf_counter()
            built.get(engine, match_id)
            served.append(time.perf_counter() - start)
        engine.dispose()
    return {
        "poses": rows or len(spl_status.read(CSV)),
        "bytes": len(data),
        "build_s": build_s,
        "served_once_built_s": statistics.median(served),
        "goal_ready_s": 1.0,
        "builds": built.builds,
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--clients", type=int, default=3)
    parser.add_argument("--recording-rows", type=int, default=None, help="status messages of the half recorded")
    args = parser.parse_args()
    download = recording_wait(args.recording_rows)
    print(
        f"a real half's 3D recording ({download['poses']:,} poses, {download['bytes'] / 1e6:.2f} MB): built in "
        f"{download['build_s']:.2f} s (the wait of a request during its build), once per version of the match "
        f"({download['builds']} build for 6 asks); served once built (ahead, at the server's start, for a finished "
        f"match) in {download['served_once_built_s'] * 1000:.1f} ms (goal: ready in at most 1 s: "
        f"{'met' if download['served_once_built_s'] <= 1.0 else 'MISSED'})"
    )
    poses = spl_status.poses(spl_status.read(CSV), home_team=5)
    params = {n: p.value for n, p in load_society().parameters.items()}
    batched = run(PitchScene, poses, params, args.seconds, 300.0, args.clients)
    per_robot = run(PerRobotScene, poses, params, args.seconds, 300.0, args.clients)
    for name, r in (("batched meshes", batched), ("per-robot nodes", per_robot)):
        print(
            f"{name:16s} {r['robots']} robots, {r['frames']} frames to {args.clients} clients: frame median "
            f"{r['frame_ms_median']:.2f} ms, p95 {r['frame_ms_p95']:.2f} ms, {r['achieved_fps']:.1f} fps, "
            f"{r['core_share']:.1%} of one core, "
            f"per client {', '.join(f'{b / 1024:.0f}' for b in r['bytes_per_s_per_client'])} KiB/s"
        )
    print(f"ratio batched/per-robot frame cost: {batched['frame_ms_median'] / per_robot['frame_ms_median']:.2f}")
    print(f"the server's share of one core while streaming (goal at most 15%): {batched['core_share']:.1%}")
    result = {
        "clients": args.clients,
        "fps": FPS,
        "batched": batched,
        "per_robot": per_robot,
        "ratio_batched_per_robot": batched["frame_ms_median"] / per_robot["frame_ms_median"],
        "core_share": batched["core_share"],
        "goal_core_share": 0.15,
        "recording": download,
    }
    print(f"written to {write_result('pitch', result)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
