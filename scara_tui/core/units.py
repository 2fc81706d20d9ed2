"""Unit conversions at the boundary between people (mm, degrees) and the engine (SI).

The engine works in m, rad, kg, s, N and N·m. Files written for people and screens use
millimetres and degrees; convert exactly once, where the value crosses that boundary.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

MM_PER_M = 1000.0
DEG_PER_RAD = 180.0 / math.pi

#: Which joints are prismatic in the (θ1, θ2, d3, θ4) joint vector.
PRISMATIC = np.array([False, False, True, False])


def mm_to_m(value: ArrayLike) -> NDArray[np.float64] | float:
    """Millimetres to metres."""
    return np.asarray(value, dtype=float) / MM_PER_M if not np.isscalar(value) else float(value) / MM_PER_M


def m_to_mm(value: ArrayLike) -> NDArray[np.float64] | float:
    """Metres to millimetres."""
    return np.asarray(value, dtype=float) * MM_PER_M if not np.isscalar(value) else float(value) * MM_PER_M


def deg_to_rad(value: ArrayLike) -> NDArray[np.float64] | float:
    """Degrees to radians."""
    return np.deg2rad(value) if not np.isscalar(value) else math.radians(float(value))


def rad_to_deg(value: ArrayLike) -> NDArray[np.float64] | float:
    """Radians to degrees."""
    return np.rad2deg(value) if not np.isscalar(value) else math.degrees(float(value))


def joints_to_human(q: ArrayLike) -> NDArray[np.float64]:
    """Joint vector(s) (rad, rad, m, rad) to (deg, deg, mm, deg). Shape (..., 4) preserved."""
    q = np.asarray(q, dtype=float)
    return np.where(PRISMATIC, q * MM_PER_M, q * DEG_PER_RAD)


def joints_from_human(q: ArrayLike) -> NDArray[np.float64]:
    """Joint vector(s) (deg, deg, mm, deg) to (rad, rad, m, rad). Shape (..., 4) preserved."""
    q = np.asarray(q, dtype=float)
    return np.where(PRISMATIC, q / MM_PER_M, q / DEG_PER_RAD)


def pose_to_human(pose: ArrayLike) -> NDArray[np.float64]:
    """Pose(s) (x, y, z [m], roll [rad]) to (mm, mm, mm, deg). Shape (..., 4) preserved."""
    pose = np.asarray(pose, dtype=float)
    scale = np.array([MM_PER_M, MM_PER_M, MM_PER_M, DEG_PER_RAD])
    return pose * scale


def pose_from_human(pose: ArrayLike) -> NDArray[np.float64]:
    """Pose(s) (mm, mm, mm, deg) to (x, y, z [m], roll [rad]). Shape (..., 4) preserved."""
    pose = np.asarray(pose, dtype=float)
    scale = np.array([MM_PER_M, MM_PER_M, MM_PER_M, DEG_PER_RAD])
    return pose / scale
