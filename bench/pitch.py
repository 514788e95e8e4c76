"""Streaming benchmark: the real SPL match (14 robots) replayed at 30 frames per second to three connected
websocket clients, against the same frames sent as one scene node per robot, in the same run.

Reported: the server's cost per frame for the batched meshes and for the per-robot baseline, their ratio
(batched / per-robot, lower is better), the share of the 33 ms frame budget the batched frame takes, and the
bytes per second each client receives (all three must receive every frame's update). Run: `make bench` or
`.venv/bin/python bench/pitch.py`. Needs the match data in ../shared/data.
"""

from __future__ import annotations

import argparse
import json
import socket
import statistics
import sys
import threading
import time
from pathlib import Path

import numpy as np
import viser
from websockets.sync.client import connect

from webapp.ingest import spl_status
from webapp.pitch import geometry as g
from webapp.pitch.scene import TEAM_COLOURS, PitchScene
from webapp.society.spec import load_society

ROOT = Path(__file__).resolve().parents[1]
CSV = ROOT.parent / "shared" / "data" / "spl-rc2023-bhuman-htwk" / "first-half.csv"
FPS = 30


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Client(threading.Thread):
    """A websocket client speaking viser's protocol version; counts what it receives."""

    def __init__(self, port: int):
        super().__init__(daemon=True)
        self.ws = connect(f"ws://127.0.0.1:{port}", subprotocols=[f"viser-v{viser.__version__}"], max_size=None)
        self.bytes = self.messages = 0
        self.done = threading.Event()

    def run(self) -> None:
        while not self.done.is_set():
            try:
                message = self.ws.recv(timeout=0.5)
            except TimeoutError:
                continue
            except Exception:
                return
            self.bytes += len(message)
            self.messages += 1

    def close(self) -> None:
        self.done.set()
        self.ws.close()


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
                    f"/robot/{agent}", vertices, faces, color=TEAM_COLOURS[team])

    def _show_robots(self, states: dict) -> None:
        for agent, (pos, wxyz, _) in states.items():
            handle = self.handles[f"/robot/{agent}"]
            handle.position, handle.wxyz = pos, wxyz
        self._show_labels(states)


def run(scene_class, poses, params, seconds: float, start: float, clients: int) -> dict:
    port = free_port()
    server = viser.ViserServer(host="127.0.0.1", port=port, verbose=False)
    try:
        scene = scene_class(server, params, poses)
        conns = [Client(port) for _ in range(clients)]
        for c in conns:
            c.start()
        time.sleep(1.0)  # the initial scene reaches every client
        before = [c.bytes for c in conns]
        costs, frames = [], int(seconds * FPS)
        t0 = time.perf_counter()
        for i in range(frames):
            began = time.perf_counter()
            scene.show(start + i / FPS)
            costs.append(time.perf_counter() - began)
            wait = t0 + (i + 1) / FPS - time.perf_counter()
            if wait > 0:
                time.sleep(wait)
        time.sleep(0.5)
        wall = time.perf_counter() - t0
        received = [c.bytes - b for c, b in zip(conns, before)]
        for c in conns:
            c.close()
        return {"robots": sum(len(a) for a in scene.teams.values()), "frames": frames,
                "frame_ms_median": statistics.median(costs) * 1000, "frame_ms_p95": float(np.percentile(costs, 95)) * 1000,
                "achieved_fps": frames / (wall - 0.5), "bytes_per_s_per_client": [r / wall for r in received]}
    finally:
        server.stop()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--clients", type=int, default=3)
    args = parser.parse_args()
    if not CSV.exists():
        print(f"skipped: the match data is absent ({CSV})")
        return 0
    poses = spl_status.poses(spl_status.read(CSV), home_team=5)
    params = {n: p.value for n, p in load_society().parameters.items()}
    batched = run(PitchScene, poses, params, args.seconds, 300.0, args.clients)
    per_robot = run(PerRobotScene, poses, params, args.seconds, 300.0, args.clients)
    for name, r in (("batched meshes", batched), ("per-robot nodes", per_robot)):
        print(f"{name:16s} {r['robots']} robots, {r['frames']} frames to {args.clients} clients: frame median "
              f"{r['frame_ms_median']:.2f} ms, p95 {r['frame_ms_p95']:.2f} ms, {r['achieved_fps']:.1f} fps, "
              f"per client {', '.join(f'{b / 1024:.0f}' for b in r['bytes_per_s_per_client'])} KiB/s")
    print(f"ratio batched/per-robot frame cost: {batched['frame_ms_median'] / per_robot['frame_ms_median']:.2f}")
    print(f"batched frame as share of the {1000 / FPS:.1f} ms budget: {batched['frame_ms_median'] * FPS / 1000:.2f}")
    result = {"clients": args.clients, "fps": FPS, "batched": batched, "per_robot": per_robot,
              "ratio_batched_per_robot": batched["frame_ms_median"] / per_robot["frame_ms_median"],
              "budget_share": batched["frame_ms_median"] * FPS / 1000}
    out = ROOT / "bench" / "results"
    out.mkdir(exist_ok=True)
    (out / "pitch.json").write_text(json.dumps(result, indent=2))
    print("written to bench/results/pitch.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
