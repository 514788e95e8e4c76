"""Geometry for the pitch, in metres, in the home team's frame (x towards the goal it attacks, z up).

Positions come in each team's own-team frame (millimetres): the away team's +x points at our goal, so its
poses turn by half a turn about the centre.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

MM = 0.001


def to_home_frame(x: float, y: float, theta: float, home: bool) -> tuple[float, float, float]:
    if home:
        return x * MM, y * MM, theta
    return -x * MM, -y * MM, math.atan2(math.sin(theta + math.pi), math.cos(theta + math.pi))


def yaw_wxyz(theta: float) -> tuple[float, float, float, float]:
    return (math.cos(theta / 2), 0.0, 0.0, math.sin(theta / 2))


def lying_wxyz(theta: float) -> tuple[float, float, float, float]:
    """Fallen: turned a quarter about the robot's own y axis, after its heading."""
    yaw = np.array(yaw_wxyz(theta))
    pitch = np.array((math.cos(math.pi / 4), 0.0, math.sin(math.pi / 4), 0.0))
    w1, x1, y1, z1 = yaw
    w2, x2, y2, z2 = pitch
    q = (
        w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
        w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
        w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
        w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
    )
    return float(q[0]), float(q[1]), float(q[2]), float(q[3])


def box_mesh(
    sx: float, sy: float, sz: float, cx: float = 0.0, cy: float = 0.0, cz: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    x, y, z = sx / 2, sy / 2, sz / 2
    corners = [[-x, -y, -z], [x, -y, -z], [x, y, -z], [-x, y, -z], [-x, -y, z], [x, -y, z], [x, y, z], [-x, y, z]]
    v = np.array(corners) + np.array([cx, cy, cz])
    f = np.array(
        [
            [0, 2, 1],
            [0, 3, 2],
            [4, 5, 6],
            [4, 6, 7],
            [0, 1, 5],
            [0, 5, 4],
            [1, 2, 6],
            [1, 6, 5],
            [2, 3, 7],
            [2, 7, 6],
            [3, 0, 4],
            [3, 4, 7],
        ]
    )
    return v.astype(np.float32), f.astype(np.uint32)


def merge(*meshes: tuple[np.ndarray, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    vertices: list[np.ndarray] = []
    faces: list[np.ndarray] = []
    offset = 0
    for v, f in meshes:
        vertices.append(v)
        faces.append(f + offset)
        offset += len(v)
    return np.concatenate(vertices).astype(np.float32), np.concatenate(faces).astype(np.uint32)


def nao_mesh() -> tuple[np.ndarray, np.ndarray]:
    """A NAO-sized figure (about 0.57 m tall): legs, torso, head, and a nose that shows its heading."""
    return merge(
        box_mesh(0.08, 0.05, 0.26, 0.0, 0.05, 0.13),
        box_mesh(0.08, 0.05, 0.26, 0.0, -0.05, 0.13),  # legs
        box_mesh(0.10, 0.18, 0.20, 0.0, 0.0, 0.36),  # torso
        box_mesh(0.04, 0.04, 0.18, 0.0, 0.12, 0.36),
        box_mesh(0.04, 0.04, 0.18, 0.0, -0.12, 0.36),  # arms
        box_mesh(0.12, 0.12, 0.11, 0.0, 0.0, 0.515),  # head
        box_mesh(0.05, 0.03, 0.03, 0.085, 0.0, 0.51),  # nose: the heading marker
    )


def circle(radius: float, segments: int = 64) -> np.ndarray:
    a = np.linspace(0, 2 * np.pi, segments + 1)
    return np.column_stack([radius * np.cos(a), radius * np.sin(a), np.zeros_like(a)])


def field_lines(p: dict[str, float]) -> np.ndarray:
    """(n, 2, 3) line segments of the field markings, from the rule set's parameters (mm)."""
    L, W = p["fieldLength"] * MM / 2, p["fieldWidth"] * MM / 2
    pa_l, pa_w = p["penaltyAreaLength"] * MM, p["penaltyAreaWidth"] * MM / 2
    ga_l, ga_w = p["goalAreaLength"] * MM, p["goalAreaWidth"] * MM / 2
    segs = [((-L, -W), (L, -W)), ((L, -W), (L, W)), ((L, W), (-L, W)), ((-L, W), (-L, -W)), ((0, -W), (0, W))]
    for s in (-1, 1):
        segs += [
            ((s * L, -pa_w), (s * (L - pa_l), -pa_w)),
            ((s * (L - pa_l), -pa_w), (s * (L - pa_l), pa_w)),
            ((s * (L - pa_l), pa_w), (s * L, pa_w)),
        ]
        if ga_l > 0 and ga_w > 0:  # the 2014 field had one box, no goal area
            segs += [
                ((s * L, -ga_w), (s * (L - ga_l), -ga_w)),
                ((s * (L - ga_l), -ga_w), (s * (L - ga_l), ga_w)),
                ((s * (L - ga_l), ga_w), (s * L, ga_w)),
            ]
    out = [[(a[0], a[1], 0.002), (b[0], b[1], 0.002)] for a, b in segs]
    ring = circle(p["centreCircleDiameter"] * MM / 2) + np.array([0, 0, 0.002])
    out += [[tuple(a), tuple(b)] for a, b in itertools.pairwise(ring)]
    return np.array(out, dtype=np.float32)
