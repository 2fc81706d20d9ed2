"""Framing: a camera that shows the robot's workspace filling the view, at any size and aspect.

The workspace's bounds are points on the reach circle (on the floor and at the robot's top)
plus the corners of every workcell object. :func:`fit_camera` keeps a camera's direction
(θ, φ) and projection, looks at the bounds' centre from a distance proportional to their size,
and picks the zoom D so that their picture fills a fraction ``fill`` of the viewport along
its limiting side.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from scara_tui.engine.robot import Robot
from scara_tui.engine.workcell import Workcell
from scara_tui.graphics.camera import D_RANGE, RHO_RANGE, Camera
from scara_tui.graphics.projection import Viewport
from scara_tui.graphics.proportions import RobotProportions

#: Fraction of the viewport's limiting side the workspace fills.
DEFAULT_FILL = 0.88
#: Eye distance in units of the bounds' radius: far enough for a mild perspective.
RHO_PER_RADIUS = 3.5


def robot_height(robot: Robot, quill_length: float | None = None) -> float:
    """The top of the drawn robot (m): the quill's top with the quill fully up."""
    length = RobotProportions.of(robot).quill_length if quill_length is None else quill_length
    return robot.base_height + length


def workspace_bounds(robot: Robot, workcell: Workcell | None = None, n: int = 32) -> NDArray[np.float64]:
    """Points (K, 3) in m enclosing what the view should show: the reach cylinder and the workcell.

    The reach circle (radius L1 + L2 about joint 1's axis) is sampled with ``n`` points on the
    floor and at the robot's top; each workcell object adds the 8 corners of its bounding box.
    """
    a = np.linspace(0.0, 2 * math.pi, n, endpoint=False)
    ring = np.column_stack([robot.reach * np.cos(a), robot.reach * np.sin(a)])
    top = robot_height(robot)
    pts = [np.column_stack([ring, np.zeros(n)]), np.column_stack([ring, np.full(n, top)])]
    if workcell is not None:
        for obj in workcell.objects:
            lo, hi = obj.aabb()
            corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
            pts.append(corners)
    return np.vstack(pts)


def fit_camera(camera: Camera, points: ArrayLike, viewport: Viewport, fill: float = DEFAULT_FILL,
               keep_rho: bool = False) -> Camera:
    """``camera`` turned the same way, moved and zoomed so that ``points`` fill the viewport.

    Parameters
    ----------
    camera : Camera
        Gives θ, φ and the projection (kept).
    points : array_like, shape (K, 3)
        World points (m) to frame, e.g. :func:`workspace_bounds`.
    viewport : Viewport
        The drawing surface (its aspect decides which side limits).
    fill : float
        Fraction (0, 1] of the limiting side the points' picture spans.
    keep_rho : bool
        Keep the camera's ρ instead of choosing one from the points' size.

    Returns
    -------
    Camera
        The target at the picture's centre, ρ = :data:`RHO_PER_RADIUS` x the points' radius
        (unless ``keep_rho``), D such that the picture spans ``fill`` of the limiting side.
        The camera unchanged if there are no finite points or the viewport is empty.
    """
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    p = p[np.all(np.isfinite(p), axis=1)]
    if len(p) == 0 or viewport.width <= 0 or viewport.height <= 0:
        return camera
    fill = min(max(float(fill), 0.05), 1.0)
    lo, hi = p.min(axis=0), p.max(axis=0)
    centre = (lo + hi) / 2.0
    radius = max(float(np.max(np.linalg.norm(p - centre, axis=1))), 1e-3)
    rho = camera.rho if keep_rho else float(np.clip(RHO_PER_RADIUS * radius, *RHO_RANGE))
    cam = camera.with_(target=tuple(centre), rho=rho)
    half_w = viewport.width * viewport.dot_width / 2.0
    half_h = viewport.height * viewport.dot_height / 2.0
    for _ in range(4):
        u, v = _normalised_picture(cam, p)
        if u is None:
            break
        shift_u, shift_v = (u.max() + u.min()) / 2.0, (v.max() + v.min()) / 2.0
        if abs(shift_u) + abs(shift_v) < 1e-4:
            break
        # Move the target across the line of sight so the picture's centre lands on the screen's.
        rot = cam.matrix[:3, :3]
        move = (shift_u * rot[0] + shift_v * rot[1]) * cam.rho
        cam = cam.with_(target=tuple(np.asarray(cam.target) + move))
    cam = cam.with_(target=tuple(round(float(t), 4) for t in cam.target))   # 0.1 mm: tidy numbers
    u, v = _normalised_picture(cam, p)
    if u is None:
        return cam
    span_u = max(float(np.max(np.abs(u))), 1e-6)
    span_v = max(float(np.max(np.abs(v))), 1e-6)
    # The picture's half-extent in cell widths is D · focal_unit · span.
    d = fill * min(half_w / span_u, half_h / span_v) / viewport.focal_unit
    return cam.with_(D=float(np.clip(d, *D_RANGE)))


def _normalised_picture(cam: Camera, p: NDArray[np.float64]
                        ) -> tuple[NDArray[np.float64], NDArray[np.float64]] | tuple[None, None]:
    """Screen positions of ``p`` divided by the focal length: Xe/Ze, Ye/Ze (or /ρ)."""
    a = cam.matrix
    eye = p @ a[:3, :3].T + a[:3, 3]
    if cam.projection == "perspective":
        front = eye[:, 2] > 1e-3
        if not front.any():
            return None, None
        eye = eye[front]
        return eye[:, 0] / eye[:, 2], eye[:, 1] / eye[:, 2]
    return eye[:, 0] / cam.rho, eye[:, 1] / cam.rho
