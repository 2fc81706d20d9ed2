"""SCARA forward and inverse kinematics, Jacobian and its derivative (seed §4).

Conventions are those of :mod:`scara_tui.engine.robot`: ``q = (θ1, θ2, d3, θ4)`` with d3
the downward quill stroke, pose ``(x, y, z, roll)`` with ``roll = θ1 + θ2 - θ4`` and
``z = d1 - d3 - d4``. All functions are vectorised over leading axes.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from scara_tui.core.units import JOINT_NAMES, JOINT_SCALE, JOINT_SUFFIXES, distinct_digits, fixed, pose_text
from scara_tui.engine.errors import UnreachableError

if TYPE_CHECKING:
    from scara_tui.engine.robot import Robot

#: Reason codes of :func:`ik_raw` (0 = reachable).
REASONS = {
    0: "reachable",
    1: "outer_reach",
    2: "inner_dead_zone",
    3: "stroke",
    4: "joint_limit",
}


def wrap_angle(angle: ArrayLike) -> NDArray[np.float64]:
    """Wrap angle(s) to (-π, π]."""
    a = np.asarray(angle, dtype=float)
    return np.pi - np.mod(np.pi - a, 2 * np.pi)


def inner_radius(l1: float, l2: float, theta2_min: float, theta2_max: float) -> float:
    """Smallest reachable radius (m) given joint 2's limits: |θ2| as large as allowed."""
    widest = min(max(abs(theta2_min), abs(theta2_max)), math.pi)
    return math.sqrt(max(l1 * l1 + l2 * l2 + 2 * l1 * l2 * math.cos(widest), 0.0))


def dh_matrix(theta: ArrayLike, alpha: float, a: float, d: ArrayLike) -> NDArray[np.float64]:
    """Standard D-H link matrix A_i^{i-1} = Rz(θ) Tz(d) Tx(a) Rx(α), shape (..., 4, 4)."""
    theta = np.asarray(theta, dtype=float)
    d = np.broadcast_to(np.asarray(d, dtype=float), theta.shape)
    ct, st = np.cos(theta), np.sin(theta)
    ca, sa = math.cos(alpha), math.sin(alpha)
    m = np.zeros(theta.shape + (4, 4))
    m[..., 0, 0] = ct
    m[..., 0, 1] = -ca * st
    m[..., 0, 2] = sa * st
    m[..., 0, 3] = a * ct
    m[..., 1, 0] = st
    m[..., 1, 1] = ca * ct
    m[..., 1, 2] = -sa * ct
    m[..., 1, 3] = a * st
    m[..., 2, 1] = sa
    m[..., 2, 2] = ca
    m[..., 2, 3] = d
    m[..., 3, 3] = 1.0
    return m


def link_frames(robot: "Robot", q: ArrayLike) -> NDArray[np.float64]:
    """Frames 0..4 in world coordinates as products of D-H matrices (seed eq. 3).

    Returns
    -------
    ndarray, shape (..., 5, 4, 4)
        Frame 0: base at (0, 0, d1); 1: joint-2 axis; 2: quill axis; 3: flipped frame at the
        quill flange; 4: tool centre point.
    """
    q = np.asarray(q, dtype=float)
    batch = q.shape[:-1]
    base = np.broadcast_to(np.eye(4), batch + (4, 4)).copy()
    base[..., 2, 3] = robot.base_height
    zero = np.zeros(batch)
    a1 = dh_matrix(q[..., 0], 0.0, robot.link1, zero)
    a2 = dh_matrix(q[..., 1], 0.0, robot.link2, zero)
    # D-H row 3: θ = 0, α = 180°, a = 0, d = -d3 (our d3 is the downward stroke).
    a3 = dh_matrix(zero, math.pi, 0.0, -q[..., 2])
    # D-H row 4: θ4 about the flipped z axis, d4 along it (downward in the world).
    a4 = dh_matrix(q[..., 3], 0.0, 0.0, np.full(batch, robot.tool_length))
    f1 = base @ a1
    f2 = f1 @ a2
    f3 = f2 @ a3
    f4 = f3 @ a4
    return np.stack([base, f1, f2, f3, f4], axis=-3)


def fk(robot: "Robot", q: ArrayLike) -> NDArray[np.float64]:
    """Closed-form forward kinematics: pose(s) (x, y, z, roll), shape (..., 4), roll in (-π, π]."""
    out = fk_path(robot, q)
    out[..., 3] = wrap_angle(out[..., 3])
    return out


def fk_path(robot: "Robot", q: ArrayLike) -> NDArray[np.float64]:
    """Forward kinematics with the roll left unwrapped: ``roll = θ1 + θ2 − θ4`` exactly.

    Along a path whose joints move continuously the roll is continuous too (no ±π jumps),
    which is what straight-line motion and jogging in world coordinates need.

    Parameters
    ----------
    q : array_like, shape (N, 4) (or (4,), or any leading axes)
        Joint vectors along the path (rad, rad, m, rad).

    Returns
    -------
    ndarray, shape of ``q``
        Poses (x, y, z, roll) in (m, m, m, rad); the roll differs from :func:`fk`'s by a
        multiple of 2π.
    """
    q = np.asarray(q, dtype=float)
    t1, t2, d3, t4 = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    t12 = t1 + t2
    out = np.empty(q.shape)
    out[..., 0] = robot.link1 * np.cos(t1) + robot.link2 * np.cos(t12)
    out[..., 1] = robot.link1 * np.sin(t1) + robot.link2 * np.sin(t12)
    out[..., 2] = robot.base_height - d3 - robot.tool_length
    out[..., 3] = t12 - t4
    return out


def pose_from_matrix(frame: ArrayLike) -> NDArray[np.float64]:
    """(x, y, z, roll) of a tool frame whose z axis points down, shape (..., 4)."""
    frame = np.asarray(frame, dtype=float)
    out = np.empty(frame.shape[:-2] + (4,))
    out[..., :3] = frame[..., :3, 3]
    out[..., 3] = np.arctan2(frame[..., 1, 0], frame[..., 0, 0])
    return out


def ik_raw(robot: "Robot", pose: ArrayLike, hand: str = "right",
           q_ref: ArrayLike | None = None) -> tuple[NDArray[np.float64], NDArray[np.int8]]:
    """Inverse kinematics that never raises.

    Returns
    -------
    q : ndarray, shape (..., 4)
        Joints (NaN-free: unreachable radii are clamped to the nearest boundary).
    code : ndarray of int8, shape (...)
        0 if reachable, else a key of :data:`REASONS`.
    """
    if hand not in ("right", "left"):
        raise ValueError(f"hand must be 'right' or 'left', not {hand!r}")
    pose = np.asarray(pose, dtype=float)
    x, y, z, roll = pose[..., 0], pose[..., 1], pose[..., 2], pose[..., 3]
    l1, l2 = robot.link1, robot.link2
    r2 = x * x + y * y
    c2 = (r2 - l1 * l1 - l2 * l2) / (2 * l1 * l2)
    code = np.zeros(pose.shape[:-1], dtype=np.int8)
    code = np.where(c2 > 1 + 1e-12, 1, code).astype(np.int8)
    code = np.where(c2 < -1 - 1e-12, 2, code).astype(np.int8)
    c2 = np.clip(c2, -1.0, 1.0)
    sign = 1.0 if hand == "right" else -1.0
    s2 = sign * np.sqrt(1.0 - c2 * c2)
    t2 = np.arctan2(s2, c2)
    t1 = np.arctan2(y, x) - np.arctan2(l2 * s2, l1 + l2 * c2)
    t1 = wrap_angle(t1)
    d3 = robot.base_height - robot.tool_length - z
    t4 = t1 + t2 - roll
    ref = np.zeros(pose.shape[:-1]) if q_ref is None else np.broadcast_to(
        np.asarray(q_ref, dtype=float)[..., 3], pose.shape[:-1])
    t4 = _nearest_equivalent(t4, ref, robot.joints[3].lower, robot.joints[3].upper)
    q = np.stack([t1, t2, d3, t4], axis=-1)

    lower, upper = robot.q_lower, robot.q_upper
    tol = 1e-9
    stroke_bad = (d3 < lower[2] - tol) | (d3 > upper[2] + tol)
    code = np.where((code == 0) & stroke_bad, 3, code).astype(np.int8)
    limit_bad = np.any((q < lower - tol) | (q > upper + tol), axis=-1)
    code = np.where((code == 0) & limit_bad, 4, code).astype(np.int8)
    return q, code


def _nearest_equivalent(angle: NDArray[np.float64], ref: NDArray[np.float64],
                        lower: float, upper: float) -> NDArray[np.float64]:
    """angle + 2πk nearest ``ref``, preferring values inside [lower, upper]."""
    two_pi = 2 * np.pi
    base = angle + two_pi * np.round((ref - angle) / two_pi)
    best = base.copy()
    best_cost = np.where((base >= lower - 1e-9) & (base <= upper + 1e-9), np.abs(base - ref), np.inf)
    for k in (-2, -1, 1, 2):
        cand = base + k * two_pi
        cost = np.where((cand >= lower - 1e-9) & (cand <= upper + 1e-9), np.abs(cand - ref), np.inf)
        take = cost < best_cost
        best = np.where(take, cand, best)
        best_cost = np.where(take, cost, best_cost)
    return best


def ik(robot: "Robot", pose: ArrayLike, hand: str = "right",
       q_ref: ArrayLike | None = None) -> NDArray[np.float64]:
    """Inverse kinematics; raises :class:`UnreachableError` for the first unreachable pose."""
    pose_arr = np.asarray(pose, dtype=float)
    if pose_arr.shape[-1:] != (4,):
        raise ValueError(f"pose must have shape (..., 4), got {pose_arr.shape}")
    if not np.all(np.isfinite(pose_arr)):
        raise UnreachableError("pose contains a non-finite value", reason="outer_reach")
    q, code = ik_raw(robot, pose_arr, hand, q_ref)
    bad = np.flatnonzero(code.ravel())
    if bad.size:
        index = int(bad[0])
        flat_pose = pose_arr.reshape(-1, 4)[index]
        flat_q = q.reshape(-1, 4)[index]
        raise _unreachable(robot, flat_pose, flat_q, int(code.ravel()[index]), hand,
                           index if pose_arr.ndim > 1 else None)
    return q


def _unreachable(robot: "Robot", pose: NDArray[np.float64], q: NDArray[np.float64], code: int,
                 hand: str, index: int | None) -> UnreachableError:
    where = pose_text(pose)
    r = math.hypot(pose[0], pose[1])
    if code == 1:
        msg = (f"{where} is beyond the outer reach: radius {fixed(r * 1000)} mm > "
               f"L1 + L2 = {fixed(robot.reach * 1000)} mm")
        return UnreachableError(msg, "outer_reach", None, index, radial_mm=(robot.reach - r) * 1000)
    if code == 2:
        return UnreachableError(f"{where} is {_dead_zone_text(robot, r)}", "inner_dead_zone", None, index,
                                radial_mm=(robot.inner_reach - r) * 1000)
    if code == 3:
        lo, hi = robot.z_range
        msg = (f"{where}: height outside the quill's stroke (z must be within "
               f"{fixed(lo * 1000)} .. {fixed(hi * 1000)} mm)")
        return UnreachableError(msg, "stroke", 2, index)
    lower, upper = robot.q_lower, robot.q_upper
    for j in range(4):
        if q[j] < lower[j] - 1e-9 or q[j] > upper[j] + 1e-9:
            value, lo, hi = (v * JOINT_SCALE[j] for v in (q[j], lower[j], upper[j]))
            unit = JOINT_SUFFIXES[j]
            n = distinct_digits(value, lo, hi)
            msg = (f"{where} needs joint {j + 1} ({JOINT_NAMES[j]}) = {fixed(value, n)}{unit}, outside "
                   f"its limits {fixed(lo, n)} .. {fixed(hi, n)}{unit} with the {hand} hand")
            if j == 1 and r < robot.inner_reach:
                msg += f": it is {_dead_zone_text(robot, r)}"
                return UnreachableError(msg, "joint_limit", j, index, radial_mm=(robot.inner_reach - r) * 1000,
                                        other_hand=False)
            other = "left" if hand == "right" else "right"
            reaches = int(ik_raw(robot, pose, other, None)[1]) == 0
            return UnreachableError(msg, "joint_limit", j, index, other_hand=reaches)
    return UnreachableError(f"{where} is unreachable", "joint_limit", None, index)  # pragma: no cover


def _dead_zone_text(robot: "Robot", r: float) -> str:
    """``inside the inner dead zone: radius 120.0 mm < 187.0 mm, the inner reach joint 2's
    limits (±145.0°) leave``: the real inner radius, not |L1 − L2|."""
    inner = robot.inner_reach * 1000
    widest = math.degrees(min(max(abs(robot.q_lower[1]), abs(robot.q_upper[1])), math.pi))
    n = distinct_digits(r * 1000, inner)
    return (f"inside the inner dead zone: radius {fixed(r * 1000, n)} mm < {fixed(inner, n)} mm, the inner "
            f"reach joint 2's limits (±{fixed(widest)}°) leave")


def jacobian(robot: "Robot", q: ArrayLike) -> NDArray[np.float64]:
    """J(q) = ∂(x, y, z, roll)/∂(θ1, θ2, d3, θ4), shape (..., 4, 4).

    det J = L1·L2·sin θ2.
    """
    q = np.asarray(q, dtype=float)
    t1, t12 = q[..., 0], q[..., 0] + q[..., 1]
    l1, l2 = robot.link1, robot.link2
    j = np.zeros(q.shape[:-1] + (4, 4))
    j[..., 0, 0] = -l1 * np.sin(t1) - l2 * np.sin(t12)
    j[..., 0, 1] = -l2 * np.sin(t12)
    j[..., 1, 0] = l1 * np.cos(t1) + l2 * np.cos(t12)
    j[..., 1, 1] = l2 * np.cos(t12)
    j[..., 2, 2] = -1.0
    j[..., 3, 0] = 1.0
    j[..., 3, 1] = 1.0
    j[..., 3, 3] = -1.0
    return j


def jacobian_dot(robot: "Robot", q: ArrayLike, qd: ArrayLike) -> NDArray[np.float64]:
    """dJ/dt along joint velocity ``qd``, shape (..., 4, 4)."""
    q = np.asarray(q, dtype=float)
    qd = np.asarray(qd, dtype=float)
    t1, t12 = q[..., 0], q[..., 0] + q[..., 1]
    w1, w12 = qd[..., 0], qd[..., 0] + qd[..., 1]
    l1, l2 = robot.link1, robot.link2
    jd = np.zeros(np.broadcast_shapes(q.shape, qd.shape)[:-1] + (4, 4))
    jd[..., 0, 0] = -l1 * np.cos(t1) * w1 - l2 * np.cos(t12) * w12
    jd[..., 0, 1] = -l2 * np.cos(t12) * w12
    jd[..., 1, 0] = -l1 * np.sin(t1) * w1 - l2 * np.sin(t12) * w12
    jd[..., 1, 1] = -l2 * np.sin(t12) * w12
    return jd


def singularity_measure(q: ArrayLike) -> NDArray[np.float64] | float:
    """|sin θ2|: 0 at the stretched or folded arm, 1 at a right-angle elbow."""
    q = np.asarray(q, dtype=float)
    value = np.abs(np.sin(q[..., 1]))
    return float(value) if value.ndim == 0 else value
