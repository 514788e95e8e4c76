"""The pitch scene of one match in a viser server: field, goals, robots (one batched mesh per team), ball.

Scene nodes are named by path: /field/..., /goals/home, /robots/home, /robots/away, /labels/b3, /ball.
Updating the robots is one batched update per team inside `server.atomic()`.
"""

from __future__ import annotations

import bisect
from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

from webapp.pitch import geometry as g

FIELD_GREEN, BORDER_GREEN, WHITE = (40, 130, 60), (28, 96, 44), (245, 245, 245)
TEAM_COLOURS = {"home": (30, 80, 200), "away": (210, 40, 40)}


@dataclass
class PoseSeries:
    """One robot's poses in time order, for the pose at any t."""

    agent: str
    t: list[float] = field(default_factory=list)
    rows: list[tuple] = field(default_factory=list)  # (x, y, theta, fallen)

    def at(self, t: float) -> tuple | None:
        i = bisect.bisect_right(self.t, t) - 1
        return self.rows[i] if i >= 0 else None


def series(poses: Iterable) -> dict[str, PoseSeries]:
    out: dict[str, PoseSeries] = {}
    for p in sorted(poses, key=lambda p: (p.agent, p.t)):
        s = out.setdefault(p.agent, PoseSeries(p.agent))
        s.t.append(p.t)
        s.rows.append((p.x, p.y, p.theta, p.fallen))
    return out


class PitchScene:
    def __init__(self, server, parameters: dict[str, float], poses: Iterable, penalized_at=None):
        self.server = server
        self.p = parameters
        self.series = series(poses)
        self.teams = {"home": sorted(a for a in self.series if a.startswith("b")), "away": sorted(a for a in self.series if a.startswith("o"))}
        self.penalized_at = penalized_at or (lambda agent, t: False)
        self.handles: dict[str, object] = {}
        self._build_static()

    def _build_static(self) -> None:
        p, scene = self.p, self.server.scene
        L, W = p["fieldLength"] * g.MM, p["fieldWidth"] * g.MM
        border = p["borderStrip"] * g.MM
        scene.add_box("/field/border", dimensions=(L + 2 * border, W + 2 * border, 0.01), color=BORDER_GREEN, position=(0, 0, -0.006))
        scene.add_box("/field/grass", dimensions=(L, W, 0.002), color=FIELD_GREEN, position=(0, 0, -0.001))
        scene.add_line_segments("/field/lines", points=g.field_lines(p), colors=WHITE, thickness=3.0, thickness_units="screen")
        mark = p["penaltyMarkDistance"] * g.MM
        for side, sx in (("own", -1), ("opp", 1)):
            scene.add_box(f"/field/penalty-mark-{side}", dimensions=(0.1, 0.1, 0.004), color=WHITE, position=(sx * (L / 2 - mark), 0, 0.002))
            self._goal(side, sx)
        vertices, faces = g.nao_mesh()
        for team, agents in self.teams.items():
            if not agents:
                continue
            n = len(agents)
            self.handles[f"/robots/{team}"] = scene.add_batched_meshes_simple(
                f"/robots/{team}", vertices, faces, batched_wxyzs=np.tile((1.0, 0, 0, 0), (n, 1)),
                batched_positions=np.zeros((n, 3)), batched_colors=np.tile(TEAM_COLOURS[team], (n, 1)).astype(np.uint8))
            for agent in agents:
                self.handles[f"/labels/{agent}"] = scene.add_label(f"/labels/{agent}", text=agent[1:], position=(0, 0, 0.75))

    def _goal(self, side: str, sx: int) -> None:
        p, scene = self.p, self.server.scene
        x = sx * p["fieldLength"] * g.MM / 2
        half, height, depth = p["goalWidth"] * g.MM / 2, p["goalHeight"] * g.MM, p["goalDepth"] * g.MM
        post = p["goalPostDiameter"] * g.MM
        for y in (-half, half):
            scene.add_box(f"/goals/{side}/post{'L' if y > 0 else 'R'}", dimensions=(post, post, height), color=WHITE, position=(x + sx * post / 2, y, height / 2))
        scene.add_box(f"/goals/{side}/crossbar", dimensions=(post, 2 * half, post), color=WHITE, position=(x + sx * post / 2, 0, height))
        scene.add_box(f"/goals/{side}/net", dimensions=(depth, 2 * half, height), color=(220, 220, 220), opacity=0.25,
                      position=(x + sx * (post + depth / 2), 0, height / 2))

    def extend(self, poses: Iterable) -> None:
        """Newer poses of the robots already in the scene (live)."""
        for p in sorted(poses, key=lambda p: (p.agent, p.t)):
            s = self.series.get(p.agent)
            if s is not None and (not s.t or p.t > s.t[-1]):
                s.t.append(p.t)
                s.rows.append((p.x, p.y, p.theta, p.fallen))

    def robot_states(self, t: float) -> dict[str, tuple[tuple, tuple, bool]]:
        """(position, wxyz, fallen) of each robot at t, in the home frame; penalized robots stand at the sideline."""
        out = {}
        W = self.p["fieldWidth"] * g.MM / 2
        for team, agents in self.teams.items():
            for i, agent in enumerate(agents):
                row = self.series[agent].at(t)
                if row is None or self.penalized_at(agent, t):
                    side = -1 if team == "home" else 1
                    out[agent] = ((side * (0.5 + 0.4 * i), -W - 0.35, 0.0), g.yaw_wxyz(np.pi / 2), False)
                    continue
                x, y, theta = g.to_home_frame(row[0], row[1], row[2], team == "home")
                fallen = bool(row[3])
                out[agent] = ((x, y, 0.06 if fallen else 0.0), g.lying_wxyz(theta) if fallen else g.yaw_wxyz(theta), fallen)
        return out

    def show(self, t: float) -> None:
        states = self.robot_states(t)
        with self.server.atomic():
            for team, agents in self.teams.items():
                if not agents:
                    continue
                handle = self.handles[f"/robots/{team}"]
                handle.batched_positions = np.array([states[a][0] for a in agents], dtype=np.float32)
                handle.batched_wxyzs = np.array([states[a][1] for a in agents], dtype=np.float32)
                for a in agents:
                    pos = states[a][0]
                    self.handles[f"/labels/{a}"].position = (pos[0], pos[1], 0.75)
