"""Independent references for the collision tests: bodies placed by the kinematics (not the
kernel), support-function separations and point clouds against closed-form point distances."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

DIRECTIONS = 100_000
_ANGLES = np.linspace(0.0, 2 * math.pi, DIRECTIONS, endpoint=False)
_U = np.column_stack([np.cos(_ANGLES), np.sin(_ANGLES)])


@dataclass(frozen=True)
class Prism:
    """A rounded convex footprint (core vertices (k, 2), radius) over a z interval (m)."""

    core: np.ndarray
    radius: float
    z0: float
    z1: float


def separation_2d(a: Prism, b: Prism) -> float:
    """max over unit u of (min over B of u·x − max over A of u·x): the signed distance of two
    convex sets (the distance apart, minus the penetration depth inside), over 10^5 directions."""
    ha = (a.core @ _U.T).max(axis=0) + a.radius
    lb = (b.core @ _U.T).min(axis=0) - b.radius
    return float((lb - ha).max())


def prism_distance(a: Prism, b: Prism) -> float:
    """The vertical prisms' signed distance from the 2-D separation and the z gap."""
    sd = separation_2d(a, b)
    gap = max(a.z0 - b.z1, b.z0 - a.z1)
    return math.hypot(sd, gap) if sd > 0 and gap > 0 else max(sd, gap)


def rectangle(cx: float, cy: float, sx: float, sy: float, yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    local = np.array([[sx, sy], [-sx, sy], [-sx, -sy], [sx, -sy]]) / 2
    return local @ np.array([[c, s], [-s, c]]) + (cx, cy)


def robot_prisms(robot, q) -> dict[str, Prism]:
    """The robot's bodies at ``q`` from its D-H frames (``Robot.link_frames``), by name."""
    b = robot.bodies
    frames = robot.link_frames(np.asarray(q, dtype=float))
    elbow, wrist = frames[1][:2, 3], frames[2][:2, 3]
    flange, tcp = frames[3][2, 3], frames[4][2, 3]
    roll = float(robot.fk_path(q)[3])
    point = wrist[None, :]
    if b.tool_shape == "box":
        tool = Prism(rectangle(*wrist, *b.tool_size, roll), 0.0, tcp, flange)
    else:
        tool = Prism(point, b.tool_size[0] / 2, tcp, flange)
    return {
        "base": Prism(np.zeros((1, 2)), b.base_radius, 0.0, b.base_height),
        "link1": Prism(np.array([[0.0, 0.0], elbow]), b.link1_radius, *b.link1_z),
        "link2": Prism(np.array([elbow, wrist]), b.link2_radius, *b.link2_z),
        "quill": Prism(point, b.quill_radius, flange, flange + b.quill_length),
        "tool": tool,
        "payload": Prism(rectangle(*wrist, b.payload_size[0], b.payload_size[1], roll), 0.0,
                         tcp - b.payload_size[2], tcp),
    }


def object_prism(obj) -> Prism:
    """A workcell object as a prism."""
    x, y, z = obj.position
    if obj.shape == "cylinder":
        return Prism(np.array([[x, y]]), obj.radius, z, obj.top)
    return Prism(rectangle(x, y, obj.size[0], obj.size[1], obj.yaw), 0.0, z, obj.top)


def surface_points(p: Prism, spacing: float) -> np.ndarray:
    """Points (K, 3) on a prism's surface, no two neighbours farther apart than about ``spacing``."""
    outline = _outline(p, spacing)
    levels = np.linspace(p.z0, p.z1, max(int(math.ceil((p.z1 - p.z0) / spacing)), 1) + 1)
    sides = np.column_stack([np.repeat(outline, len(levels), axis=0), np.tile(levels, len(outline))])
    face = _fill(p, outline, spacing)
    caps = np.vstack([np.column_stack([face, np.full(len(face), z)]) for z in (p.z0, p.z1)])
    return np.vstack([sides, caps])


def _outline(p: Prism, spacing: float) -> np.ndarray:
    """Points on the footprint's boundary: the core's edges pushed out by the radius along their
    normals, and the arcs about the core's vertices (support point + r·u for every direction u)."""
    core, r = p.core, p.radius
    k = len(core)
    pts = []
    for i in range(k if k > 2 else (1 if k == 2 else 0)):
        a, b = core[i], core[(i + 1) % k]
        n = max(int(math.ceil(np.linalg.norm(b - a) / spacing)), 1)
        edge = a + (b - a) * np.linspace(0, 1, n + 1)[:, None]
        if r > 0.0:
            t = (b - a) / max(np.linalg.norm(b - a), 1e-300)
            normal = np.array([-t[1], t[0]])
            pts += [edge + r * normal, edge - r * normal]
        else:
            pts.append(edge)
    if r > 0.0:
        m = max(int(math.ceil(2 * math.pi * r / spacing)), 16)
        u = np.column_stack([np.cos(np.linspace(0, 2 * math.pi, m, endpoint=False)),
                             np.sin(np.linspace(0, 2 * math.pi, m, endpoint=False))])
        support = core[np.argmax(u @ core.T, axis=1)]
        pts.append(support + r * u)
    return np.vstack(pts)


def _fill(p: Prism, outline: np.ndarray, spacing: float) -> np.ndarray:
    lo, hi = outline.min(axis=0), outline.max(axis=0)
    xs = np.arange(lo[0], hi[0] + spacing, spacing)
    ys = np.arange(lo[1], hi[1] + spacing, spacing)
    grid = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
    return np.vstack([grid[inside_2d(p, grid)], outline])


def inside_2d(p: Prism, xy: np.ndarray) -> np.ndarray:
    """Whether points (K, 2) are in the prism's footprint."""
    return footprint_distance(p, xy) <= 0.0


def footprint_distance(p: Prism, xy: np.ndarray) -> np.ndarray:
    """Signed distance (K,) of points to the footprint (negative inside), in closed form."""
    core = p.core
    if len(core) == 1:
        return np.hypot(*(xy - core[0]).T) - p.radius
    if len(core) == 2:
        a, b = core
        d = b - a
        t = np.clip(((xy - a) @ d) / max(d @ d, 1e-300), 0, 1)
        return np.hypot(*(xy - a - t[:, None] * d).T) - p.radius
    centre = core.mean(axis=0)
    ex, ey = (core[0] - core[1]) / 2, (core[1] - core[2]) / 2
    hx, hy = np.linalg.norm(ex), np.linalg.norm(ey)
    local = np.column_stack([(xy - centre) @ (ex / hx), (xy - centre) @ (ey / hy)])
    outside = np.hypot(np.maximum(np.abs(local[:, 0]) - hx, 0), np.maximum(np.abs(local[:, 1]) - hy, 0))
    inside = np.minimum(hx - np.abs(local[:, 0]), hy - np.abs(local[:, 1]))
    return np.where(outside > 0, outside, -inside) - p.radius


def point_distance(p: Prism, pts: np.ndarray) -> np.ndarray:
    """Distance (K,) of 3-D points outside the prism to it (0 inside), in closed form."""
    horizontal = np.maximum(footprint_distance(p, pts[:, :2]), 0.0)
    vertical = np.maximum(np.maximum(p.z0 - pts[:, 2], pts[:, 2] - p.z1), 0.0)
    return np.hypot(horizontal, vertical)


def cloud_distance(a: Prism, b: Prism, spacing: float = 0.002) -> float:
    """The smallest distance from a's surface points to b (an upper bound on the true distance
    of separated prisms, within about ``spacing``)."""
    return float(point_distance(b, surface_points(a, spacing)).min())
