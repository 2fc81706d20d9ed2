"""Typed targets for the teach pendant: a pose (x, y, z, roll, hand) or four joint values.

What the operator types is read here (numbers in mm and degrees, a hand ``right``/``left``)
and turned into the joints to move to, checked as a jog is checked: every joint within its
limits and the pose reachable (outer reach, the inner dead zone, the quill's stroke), with the
reason when it is not; and, in a workcell, :func:`move_refusal` refuses a move whose target is
inside a body or whose way there enters one. Joints are SI (rad, rad, m, rad); the typed
values are mm and degrees.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from scara_tui.core.units import JOINT_NAMES, JOINT_SUFFIXES, joints_from_human, joints_to_human
from scara_tui.engine import Robot, UnreachableError
from scara_tui.language.points import MAX_COORDINATE_MM, MAX_ROLL_DEG, Point, format_number
from scara_tui.teaching.contact import pose_contact, travel_before_contact
from scara_tui.teaching.jogging import Hand
from scara_tui.teaching.point_book import TeachError, q_for_point, rounded_point

if TYPE_CHECKING:
    from scara_tui.engine.collision import CollisionWorld

#: The fields of a typed pose, with their units.
POSE_FIELDS = (("x", "mm"), ("y", "mm"), ("z", "mm"), ("roll", "°"))
#: The fields of typed joints, with their units.
JOINT_FIELDS = tuple((name, suffix.strip()) for name, suffix in zip(JOINT_NAMES, JOINT_SUFFIXES))

_HANDS: dict[str, Hand | None] = {"": None, "r": "right", "right": "right", "l": "left", "left": "left"}
#: The pose fields that set what stops a pose (the inverse kinematics' reason, a joint's limit).
_POSE_FIELDS_AT_FAULT = {"outer_reach": ("x", "y"), "inner_dead_zone": ("x", "y"), "stroke": ("z",)}
_JOINT_POSE_FIELDS = (("x", "y"), ("x", "y"), ("z",), ("roll",))


class TargetError(TeachError):
    """A typed target that cannot be taken; ``fields`` names the fields at fault."""

    def __init__(self, message: str, fields: tuple[str, ...] = ()) -> None:
        super().__init__(message)
        self.fields = fields


def read_number(name: str, text: str, bound: float = MAX_COORDINATE_MM) -> float:
    """The number typed in field ``name``.

    Raises
    ------
    TargetError
        For text that is not a finite number, or one beyond ``bound`` (in magnitude); the
        message names the field.
    """
    stripped = text.strip().replace("−", "-")
    try:
        value = float(stripped)
    except ValueError:
        raise TargetError(f"{name}: {text.strip()!r} is not a number" if stripped
                          else f"{name}: type a number", (name,)) from None
    if not math.isfinite(value) or abs(value) > bound:
        raise TargetError(f"{name}: {text.strip()} is not a number within ±{format_number(bound)}", (name,))
    return 0.0 if value == 0 else value


def read_hand(text: str) -> Hand | None:
    """``right``/``r``, ``left``/``l`` (any case), or None for an empty field (keep the arm's).

    Raises
    ------
    TargetError
        For anything else.
    """
    key = text.strip().lower()
    if key not in _HANDS:
        raise TargetError(f"hand: {text.strip()!r} is not right (r) or left (l)", ("hand",))
    return _HANDS[key]


def read_point(texts: Sequence[str], hand_text: str, note: str = "") -> Point:
    """The point typed as x, y, z (mm), roll (degrees) and a hand, at the file's resolution."""
    x, y, z = (read_number(name, text) for (name, _), text in zip(POSE_FIELDS[:3], texts))
    roll = read_number("roll", texts[3], MAX_ROLL_DEG)
    return rounded_point(Point(x, y, z, roll, read_hand(hand_text), note))


def pose_goal(robot: Robot, point: Point, q_ref: ArrayLike) -> NDArray[np.float64]:
    """The joints reaching ``point`` (its hand, or the hand of ``q_ref``), shape (4,).

    Raises
    ------
    TargetError
        When the pose cannot be reached, with the inverse kinematics' reason (outer reach,
        dead zone, stroke, which joint limit) and the fields that set it.
    """
    try:
        return q_for_point(robot, point, q_ref)
    except UnreachableError as exc:
        fields = _POSE_FIELDS_AT_FAULT.get(exc.reason, ())
        if exc.reason == "joint_limit" and exc.joint is not None:
            fields = _JOINT_POSE_FIELDS[exc.joint]
        raise TargetError(str(exc), fields) from None


def read_joints(robot: Robot, texts: Sequence[str]) -> NDArray[np.float64]:
    """The joints typed as θ1, θ2 (degrees), d3 (mm), θ4 (degrees), in SI, shape (4,).

    Raises
    ------
    TargetError
        For a field that is not a number, or a joint outside its limits (the message gives
        the typed value and the limits in the units typed).
    """
    typed = [read_number(name, text) for (name, _), text in zip(JOINT_FIELDS, texts)]
    lower, upper = joints_to_human(robot.q_lower), joints_to_human(robot.q_upper)
    for j, value in enumerate(typed):
        if not lower[j] - 1e-9 <= value <= upper[j] + 1e-9:
            unit = JOINT_SUFFIXES[j]
            raise TargetError(f"joint {j + 1} ({JOINT_NAMES[j]}) = {format_number(value)}{unit} is outside "
                              f"its limits {format_number(lower[j])}{unit} .. {format_number(upper[j])}{unit}",
                              (JOINT_FIELDS[j][0],))
    return np.clip(joints_from_human(np.array(typed)), robot.q_lower, robot.q_upper)


def joint_field_texts(q: ArrayLike) -> list[str]:
    """The joints ``q`` (SI) as the typed fields show them (0.001 mm or degree)."""
    return [format_number(round(float(v), 3)) for v in joints_to_human(np.asarray(q, dtype=float))]


def pose_field_texts(point: Point) -> list[str]:
    """A point's x, y, z, roll as the typed fields show them."""
    return [format_number(v) for v in point.coordinates()]


def move_refusal(world: CollisionWorld | None, q_start: ArrayLike, q_goal: ArrayLike) -> str | None:
    """Why TEACH's move from ``q_start`` to ``q_goal`` (SI, shape (4,)) must not be made, or None.

    The move is the joint-space straight line TEACH animates (eased in time, the same path).
    Refused when the target has a robot body inside a workcell object or another robot body
    (the grip from above allowed, as for a jog), or when a body enters another on the way;
    ``world`` None (no workcell) refuses nothing.
    """
    if world is None:
        return None
    start, goal = np.asarray(q_start, dtype=float), np.asarray(q_goal, dtype=float)
    at_goal = pose_contact(world, goal)
    if at_goal.inside:
        return f"the target is not free: {at_goal.describe()}"
    share, contact = travel_before_contact(world, lambda s: start + np.asarray(s, dtype=float)[:, None] * (goal - start))
    if contact is None:
        return None
    return (f"the way there is not free: {contact.robot_body} meets {contact.other_body} "
            f"after {share * 100:.0f} % of the move (jog around it, or go there in steps)")
