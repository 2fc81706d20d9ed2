"""Unit conversions at the boundary between people (mm, degrees) and the engine (SI).

The engine works in m, rad, kg, s, N and N·m. Files written for people and screens use
millimetres and degrees; convert exactly once, where the value crosses that boundary.
:data:`JOINTS` is the one table of the joints' names, units and efforts; the tuples below it
are its columns.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

MM_PER_M = 1000.0
DEG_PER_RAD = 180.0 / math.pi


class JointUnits(NamedTuple):
    """How one joint of q = (θ1, θ2, d3, θ4) is named and measured for people.

    Attributes
    ----------
    name : str
        For people: ``"θ1"``.
    ident : str
        ASCII id for file columns and JSON keys: ``"theta1"``.
    unit : str
        ASCII unit of the position for people, ``"deg"`` or ``"mm"`` (of the rate: ``unit/s``).
    symbol : str
        The unit as written after a number: ``"°"`` or ``"mm"`` (with a space before it).
    scale : float
        Human value = SI value (rad or m) x scale.
    effort : str
        What the actuator gives: ``"torque"`` or ``"force"``.
    effort_unit : str
        ``"N·m"`` or ``"N"``.
    effort_unit_ascii : str
        ``"N*m"`` or ``"N"``.
    effort_ident : str
        ASCII id of the effort unit for file columns and JSON keys: ``"nm"`` or ``"n"``.
    """

    name: str
    ident: str
    unit: str
    symbol: str
    scale: float
    effort: str
    effort_unit: str
    effort_unit_ascii: str
    effort_ident: str


#: The joints in the order of the joint vector q = (θ1, θ2, d3, θ4) (rad, rad, m, rad).
JOINTS: tuple[JointUnits, JointUnits, JointUnits, JointUnits] = (
    JointUnits("θ1", "theta1", "deg", "°", DEG_PER_RAD, "torque", "N·m", "N*m", "nm"),
    JointUnits("θ2", "theta2", "deg", "°", DEG_PER_RAD, "torque", "N·m", "N*m", "nm"),
    JointUnits("d3", "d3", "mm", "mm", MM_PER_M, "force", "N", "N", "n"),
    JointUnits("θ4", "theta4", "deg", "°", DEG_PER_RAD, "torque", "N·m", "N*m", "nm"),
)

#: The columns of :data:`JOINTS`, one entry per joint.
JOINT_NAMES = tuple(j.name for j in JOINTS)
JOINT_IDS = tuple(j.ident for j in JOINTS)
JOINT_UNITS = tuple(j.unit for j in JOINTS)
JOINT_RATE_UNITS = tuple(f"{j.unit}/s" for j in JOINTS)
#: What follows a joint value written for people: ``"°"`` (no space) or ``" mm"``.
JOINT_SUFFIXES = tuple(j.symbol if j.symbol == "°" else f" {j.symbol}" for j in JOINTS)
#: SI joint vector x JOINT_SCALE = (deg, deg, mm, deg), shape (4,).
JOINT_SCALE = np.array([j.scale for j in JOINTS])
EFFORT_NAMES = tuple(j.effort for j in JOINTS)
EFFORT_UNITS = tuple(j.effort_unit for j in JOINTS)
EFFORT_UNITS_ASCII = tuple(j.effort_unit_ascii for j in JOINTS)
EFFORT_IDS = tuple(j.effort_ident for j in JOINTS)

#: SI pose (x, y, z, roll) x POSE_SCALE = (mm, mm, mm, deg), shape (4,).
POSE_SCALE = np.array([MM_PER_M, MM_PER_M, MM_PER_M, DEG_PER_RAD])


def joints_to_human(q: ArrayLike) -> NDArray[np.float64]:
    """Joint vector(s) (rad, rad, m, rad) to (deg, deg, mm, deg). Shape (..., 4) preserved."""
    return np.asarray(q, dtype=float) * JOINT_SCALE


def joints_from_human(q: ArrayLike) -> NDArray[np.float64]:
    """Joint vector(s) (deg, deg, mm, deg) to (rad, rad, m, rad). Shape (..., 4) preserved."""
    return np.asarray(q, dtype=float) / JOINT_SCALE


def pose_to_human(pose: ArrayLike) -> NDArray[np.float64]:
    """Pose(s) (x, y, z [m], roll [rad]) to (mm, mm, mm, deg). Shape (..., 4) preserved."""
    return np.asarray(pose, dtype=float) * POSE_SCALE


def pose_from_human(pose: ArrayLike) -> NDArray[np.float64]:
    """Pose(s) (mm, mm, mm, deg) to (x, y, z [m], roll [rad]). Shape (..., 4) preserved."""
    return np.asarray(pose, dtype=float) / POSE_SCALE


def pose_text(pose: ArrayLike) -> str:
    """``pose (x=350.0 mm, y=0.0 mm, z=200.0 mm, roll=0.0°)`` of a pose in SI, the roll shown
    within (-180°, 180°]: how messages name a pose."""
    x, y, z, roll = (float(v) for v in np.asarray(pose, dtype=float)[:4])
    shown = -math.degrees(math.remainder(-roll, 2.0 * math.pi))
    return (f"pose (x={fixed(x * MM_PER_M)} mm, y={fixed(y * MM_PER_M)} mm, z={fixed(z * MM_PER_M)} mm, "
            f"roll={fixed(shown)}°)")


def position_text(pose_mm_deg: ArrayLike) -> str:
    """``X 350.0 Y 0.0 Z 200.0 U 0.0`` of a pose in mm and degrees: how readouts show one."""
    x, y, z, u = (float(v) for v in np.asarray(pose_mm_deg, dtype=float)[:4])
    return f"X {fixed(x)} Y {fixed(y)} Z {fixed(z)} U {fixed(u)}"


def fixed(value: float, digits: int = 1, width: int = 0) -> str:
    """``value`` with ``digits`` decimals (right-aligned in ``width`` characters), as every
    message and readout shows a number: never ``-0.0`` (a value that rounds to zero shows as
    ``0.0``, whatever its sign)."""
    text = f"{float(value):.{digits}f}"
    if text.startswith("-") and not text.strip("-0."):
        text = text[1:]
    return text.rjust(width)


def distinct_digits(value: float, *others: float, digits: int = 1, most: int = 9) -> int:
    """The fewest decimals (at least ``digits``, at most ``most``) at which ``value`` does not
    read as any of ``others``: ``145.0004`` beside a limit ``145.0`` needs 4, so a message
    never says "145.0° is outside its limits −145.0..145.0°"."""
    for n in range(digits, most + 1):
        shown = fixed(value, n)
        if all(shown != fixed(other, n) for other in others):
            return n
    return most
