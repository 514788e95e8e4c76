"""The pitch scene of one match in a viser server: field, goals, robots (one batched mesh per team), ball.

Scene nodes are named by path: /field/..., /goals/home, /robots/home, /robots/away, /labels/b3, /ball.
Updating the robots is one batched update per team inside `server.atomic()`.
"""

from __future__ import annotations

import bisect
import itertools
import zlib
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from webapp import agents as agent_keys
from webapp.frames import ball_on_field
from webapp.pitch import geometry as g

FIELD_GREEN, BORDER_GREEN, WHITE = (40, 130, 60), (28, 96, 44), (245, 245, 245)
TRAIL_S = 5.0  # s of fading trail behind each robot
BALL_MAX_AGE = 3.0  # s: an older sighting does not place the ball
TEAM_COLOURS = {"home": (30, 80, 200), "away": (210, 40, 40)}
# a behaviour's colour comes from its name, so it stays the same across matches and models
BEHAVIOUR_PALETTE = [(250, 210, 40), (170, 60, 220), (40, 200, 200), (250, 130, 180), (140, 230, 90), (255, 255, 255)]
UNDECIDED_COLOUR = (120, 120, 120)


def behaviour_colour(behaviour: str) -> tuple[int, int, int]:
    if behaviour == "undecided":
        return UNDECIDED_COLOUR
    return BEHAVIOUR_PALETTE[zlib.crc32(behaviour.encode()) % len(BEHAVIOUR_PALETTE)]


@dataclass
class PoseSeries:
    """One robot's poses in time order, for the pose at any t."""

    agent: str
    t: list[float] = field(default_factory=list)
    rows: list[tuple] = field(default_factory=list)  # (x, y, theta, fallen, ball_age, ball_x, ball_y)

    def at(self, t: float) -> tuple | None:
        i = bisect.bisect_right(self.t, t) - 1
        return self.rows[i] if i >= 0 else None


def series(poses: Iterable) -> dict[str, PoseSeries]:
    out: dict[str, PoseSeries] = {}
    for p in sorted(poses, key=lambda p: (p.agent, p.t)):
        s = out.setdefault(p.agent, PoseSeries(p.agent))
        s.t.append(p.t)
        s.rows.append(_row(p))
    return out


def _row(p) -> tuple:
    return (
        p.x,
        p.y,
        p.theta,
        p.fallen,
        getattr(p, "ball_age", None),
        getattr(p, "ball_x", None),
        getattr(p, "ball_y", None),
    )


class PitchScene:
    def __init__(self, server, parameters: dict[str, float], poses: Iterable, penalized_at=None):
        self.server = server
        self.p = parameters
        self.series = series(poses)
        self.teams = {
            side: agent_keys.in_order(a for a in self.series if agent_keys.team(a) == side)
            for side in (agent_keys.HOME, agent_keys.AWAY)
        }
        self.penalized_at = penalized_at or (lambda agent, t: False)
        self.handles: dict[str, Any] = {}  # viser's handles, one kind per node
        self._trail_key: int | None = None
        self._pad_colours: np.ndarray | None = None
        self._build_static()

    def _build_static(self) -> None:
        p, scene = self.p, self.server.scene
        L, W = p["fieldLength"] * g.MM, p["fieldWidth"] * g.MM
        border = p["borderStrip"] * g.MM
        scene.add_box(
            "/field/border",
            dimensions=(L + 2 * border, W + 2 * border, 0.01),
            color=BORDER_GREEN,
            position=(0, 0, -0.006),
        )
        scene.add_box("/field/grass", dimensions=(L, W, 0.002), color=FIELD_GREEN, position=(0, 0, -0.001))
        scene.add_line_segments(
            "/field/lines",
            points=g.field_lines(p),
            colors=WHITE,
            thickness=p["lineWidth"] * g.MM,
            thickness_units="world",
        )
        mark = p["penaltyMarkDistance"] * g.MM
        for side, sx in (("own", -1), ("opp", 1)):
            scene.add_box(
                f"/field/penalty-mark-{side}",
                dimensions=(0.1, 0.1, 0.004),
                color=WHITE,
                position=(sx * (L / 2 - mark), 0, 0.002),
            )
            self._goal(side, sx)
        vertices, faces = g.nao_mesh()
        for team, agents in self.teams.items():
            if not agents:
                continue
            n = len(agents)
            self.handles[f"/robots/{team}"] = scene.add_batched_meshes_simple(
                f"/robots/{team}",
                vertices,
                faces,
                batched_wxyzs=np.tile((1.0, 0, 0, 0), (n, 1)),
                batched_positions=np.zeros((n, 3)),
                batched_colors=np.tile(TEAM_COLOURS[team], (n, 1)).astype(np.uint8),
            )
            for agent in agents:
                self.handles[f"/labels/{agent}"] = scene.add_label(
                    f"/labels/{agent}", text=agent[1:], position=(0, 0, 0.75)
                )
        self.handles["/ball"] = scene.add_icosphere(
            "/ball", radius=0.05, color=(255, 140, 0), position=(0, 0, 0.05), visible=False
        )
        self.handles["/trails"] = None
        everyone = [a for agents in self.teams.values() for a in agents]
        if everyone:
            pad_v, pad_f = g.box_mesh(0.36, 0.36, 0.006, cz=0.004)
            self.handles["/behaviours"] = scene.add_batched_meshes_simple(
                "/behaviours",
                pad_v,
                pad_f,
                batched_wxyzs=np.tile((1.0, 0, 0, 0), (len(everyone), 1)),
                batched_positions=np.zeros((len(everyone), 3)),
                batched_colors=np.tile(UNDECIDED_COLOUR, (len(everyone), 1)).astype(np.uint8),
                visible=False,
            )
        self.behaviours: dict[str, tuple[str, float]] = {}  # agent: (recognised behaviour, confidence)

    def _goal(self, side: str, sx: int) -> None:
        p, scene = self.p, self.server.scene
        x = sx * p["fieldLength"] * g.MM / 2
        half, height, depth = p["goalWidth"] * g.MM / 2, p["goalHeight"] * g.MM, p["goalDepth"] * g.MM
        post = p["goalPostDiameter"] * g.MM
        for y in (-half, half):
            scene.add_box(
                f"/goals/{side}/post{'L' if y > 0 else 'R'}",
                dimensions=(post, post, height),
                color=WHITE,
                position=(x + sx * post / 2, y, height / 2),
            )
        scene.add_box(
            f"/goals/{side}/crossbar",
            dimensions=(post, 2 * half, post),
            color=WHITE,
            position=(x + sx * post / 2, 0, height),
        )
        scene.add_box(
            f"/goals/{side}/net",
            dimensions=(depth, 2 * half, height),
            color=(220, 220, 220),
            opacity=0.25,
            position=(x + sx * (post + depth / 2), 0, height / 2),
        )

    def extend(self, poses: Iterable) -> None:
        """Newer poses of the robots already in the scene (live)."""
        for p in sorted(poses, key=lambda p: (p.agent, p.t)):
            s = self.series.get(p.agent)
            if s is not None and (not s.t or p.t > s.t[-1]):
                s.t.append(p.t)
                s.rows.append(_row(p))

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
                out[agent] = (
                    (x, y, 0.06 if fallen else 0.0),
                    g.lying_wxyz(theta) if fallen else g.yaw_wxyz(theta),
                    fallen,
                )
        return out

    def ball_at(self, t: float) -> tuple[float, float] | None:
        """Where the ball is, by the robot that saw it last: its position plus the ball turned by its heading."""
        best = None
        for team, agents in self.teams.items():
            for agent in agents:
                row = self.series[agent].at(t)
                if row is None or row[4] is None or row[4] < 0 or row[3]:
                    continue
                age = row[4] + (t - self.series[agent].t[bisect.bisect_right(self.series[agent].t, t) - 1])
                if best is None or age < best[0]:
                    bx, by = ball_on_field(row[0], row[1], row[2], row[5], row[6])
                    hx, hy, _ = g.to_home_frame(float(bx), float(by), 0.0, team == "home")
                    best = (age, hx, hy)
        return None if best is None or best[0] > BALL_MAX_AGE else (best[1], best[2])

    def trails(self, t: float, seconds: float = TRAIL_S) -> tuple[np.ndarray, np.ndarray]:
        """(n, 2, 3) segments of each robot's recent positions, for a fading trail."""
        segs, colours = [], []
        for team, agents in self.teams.items():
            for agent in agents:
                s = self.series[agent]
                lo, hi = bisect.bisect_left(s.t, t - seconds), bisect.bisect_right(s.t, t)
                pts = [g.to_home_frame(r[0], r[1], r[2], team == "home")[:2] for r in s.rows[lo:hi]]
                for k, (a, b) in enumerate(itertools.pairwise(pts)):
                    fade = (k + 1) / max(1, len(pts) - 1)
                    segs.append([(a[0], a[1], 0.01), (b[0], b[1], 0.01)])
                    base = np.array(TEAM_COLOURS[team])
                    colours.append([tuple((base * fade + 40 * (1 - fade)).astype(int))] * 2)
        return np.array(segs, dtype=np.float32).reshape(-1, 2, 3), np.array(colours, dtype=np.uint8).reshape(-1, 2, 3)

    def show(self, t: float) -> None:
        states = self.robot_states(t)
        with self.server.atomic():
            self._show_ball_and_trails(t)
            self._show_robots(states)

    def _show_ball_and_trails(self, t: float) -> None:
        ball = self.ball_at(t)
        handle = self.handles["/ball"]
        handle.visible = ball is not None
        if ball is not None:
            handle.position = (ball[0], ball[1], 0.05)
        segs, colours = self.trails(t)
        key = hash((segs.tobytes(), colours.tobytes()))
        if key == self._trail_key:
            return  # the poses between frames did not change: nothing to resend
        self._trail_key = key
        if self.handles["/trails"] is not None:
            self.handles["/trails"].remove()
            self.handles["/trails"] = None
        if len(segs):
            self.handles["/trails"] = self.server.scene.add_line_segments(
                "/trails", points=segs, colors=colours, thickness=2.0, thickness_units="screen"
            )

    def _show_robots(self, states: dict) -> None:
        for team, agents in self.teams.items():
            if not agents:
                continue
            handle = self.handles[f"/robots/{team}"]
            handle.batched_positions = np.array([states[a][0] for a in agents], dtype=np.float32)
            handle.batched_wxyzs = np.array([states[a][1] for a in agents], dtype=np.float32)
        self._show_labels(states)
        self._show_behaviour_pads(states)

    def _show_behaviour_pads(self, states: dict) -> None:
        """A pad under each robot in its recognised behaviour's colour (hidden with no recognition)."""
        pads = self.handles.get("/behaviours")
        if pads is None:
            return
        pads.visible = bool(self.behaviours)
        if not self.behaviours:
            return
        agents = [a for team in self.teams.values() for a in team]
        pads.batched_positions = np.array([(states[a][0][0], states[a][0][1], 0.0) for a in agents], dtype=np.float32)
        colours = np.array(
            [behaviour_colour(self.behaviours[a][0]) if a in self.behaviours else UNDECIDED_COLOUR for a in agents],
            dtype=np.uint8,
        )
        if self._pad_colours is None or not np.array_equal(colours, self._pad_colours):
            pads.batched_colors = colours
            self._pad_colours = colours

    def _show_labels(self, states: dict) -> None:
        for a, (pos, _, _) in states.items():
            label = self.handles[f"/labels/{a}"]
            label.position = (pos[0], pos[1], 0.75)
            text = a[1:] + (f" {self.behaviours[a][0]} {self.behaviours[a][1]:.0%}" if a in self.behaviours else "")
            if label.text != text:
                label.text = text
