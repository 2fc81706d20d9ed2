"""Jogging: one axis by one step in joint or world mode, stopping at limits with a reason.

A joint jog (θ1, θ2, d3, θ4) that would pass a limit stops at the limit; a world jog (X, Y, Z,
roll R) follows the straight line with the arm's hand and stops where it leaves the workspace.
Either way the :class:`JogResult` says what stopped it. Given a collision world, either jog
also stops where a robot body touches a workcell object or another robot body, and says which
(:func:`scara_tui.teaching.contact.travel_before_contact`). Also the hand (elbow) switch and the
eased interpolation used for animated moves. Joints are SI; steps are mm and degrees.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from scara_tui.core.units import JOINT_NAMES, JOINT_SCALE, JOINT_SUFFIXES, fixed
from scara_tui.engine import Robot, UnreachableError
from scara_tui.teaching.contact import pose_contact, travel_before_contact

if TYPE_CHECKING:
    from scara_tui.engine.collision import CollisionWorld

JogMode = Literal["joint", "world"]
Hand = Literal["right", "left"]

JOINT_AXES = JOINT_NAMES
WORLD_AXES = ("X", "Y", "Z", "R")
#: Step sizes offered by the pendant, fine to coarse: mm for lengths, degrees for angles.
STEP_LEVELS = (0.1, 1.0, 5.0, 10.0, 50.0)

_PRISMATIC_JOINT = 2
_LINEAR_WORLD = (True, True, True, False)
_PATH_RESOLUTION_M = 0.001          # a world jog's straight line is checked every 1 mm ...
_PATH_RESOLUTION_RAD = math.radians(1.0)   # ... or every 1° of roll


# ----------------------------------------------------------------------------- steps
@dataclass(frozen=True)
class StepSize:
    """One jog increment: ``value`` mm for lengths and ``value`` degrees for angles."""

    value: float

    @property
    def linear(self) -> float:
        """The step for lengths (m)."""
        return self.value / 1000.0

    @property
    def angular(self) -> float:
        """The step for angles (rad)."""
        return math.radians(self.value)

    @property
    def label(self) -> str:
        text = f"{self.value:g}"
        return f"{text} mm/°"


STEPS = tuple(StepSize(v) for v in STEP_LEVELS)


def axis_names(mode: JogMode) -> tuple[str, str, str, str]:
    """The four axis names of a jog mode."""
    return JOINT_AXES if mode == "joint" else WORLD_AXES  # type: ignore[return-value]


def step_increment(mode: JogMode, axis: int, step: StepSize) -> float:
    """The SI increment of one step on ``axis`` (m for d3, X, Y, Z; rad otherwise)."""
    _check_axis(axis)
    linear = axis == _PRISMATIC_JOINT if mode == "joint" else _LINEAR_WORLD[axis]
    return step.linear if linear else step.angular


def step_text(mode: JogMode, axis: int, step: StepSize) -> str:
    """The step on one axis with its unit: ``50 mm`` or ``50°``."""
    linear = axis == _PRISMATIC_JOINT if mode == "joint" else _LINEAR_WORLD[axis]
    return f"{step.value:g} mm" if linear else f"{step.value:g}°"


# ----------------------------------------------------------------------------- formatting
def joint_text(axis: int, value: float) -> str:
    """A joint value as people read it: ``12.3°`` or ``100.0 mm``."""
    return f"{fixed(value * JOINT_SCALE[axis])}{JOINT_SUFFIXES[axis]}"


def world_text(axis: int, value: float) -> str:
    """A world coordinate as people read it: ``350.0 mm`` or ``90.0°``."""
    if _LINEAR_WORLD[axis]:
        return f"{fixed(value * 1000.0)} mm"
    return f"{fixed(math.degrees(value))}°"


def limit_fractions(robot: Robot, q: ArrayLike) -> NDArray[np.float64]:
    """Where each joint sits between its limits: 0 at the lower, 1 at the upper, shape (4,)."""
    q = np.asarray(q, dtype=float)
    span = robot.q_upper - robot.q_lower
    return np.clip((q - robot.q_lower) / span, 0.0, 1.0)


# ----------------------------------------------------------------------------- jogging
@dataclass(frozen=True)
class JogResult:
    """What a jog did.

    Attributes
    ----------
    q : ndarray, shape (4,)
        The joints after the jog (SI); equal to the start when nothing moved.
    fraction : float
        Share of the requested step actually made, 0..1.
    message : str or None
        Why the jog stopped short (which limit, the inverse kinematics' reason, or which
        bodies touch); None when the whole step was made.
    contact : tuple (robot body, other body) or None
        The bodies that stopped the jog when a contact did.
    """

    q: NDArray[np.float64]
    fraction: float
    message: str | None = None
    contact: tuple[str, str] | None = None

    @property
    def complete(self) -> bool:
        return self.message is None

    @property
    def moved(self) -> bool:
        return self.fraction > 0.0


def jog(robot: Robot, q: ArrayLike, mode: JogMode, axis: int, direction: int, step: StepSize,
        hand: Hand | None = None, world: CollisionWorld | None = None) -> JogResult:
    """Jog one axis by one step in ``direction`` (+1 or -1); see :func:`jog_joint`, :func:`jog_world`.

    ``world`` (the robot's collision world, optional) stops the jog at contact.
    """
    if mode == "joint":
        return jog_joint(robot, q, axis, direction, step, world)
    if mode == "world":
        return jog_world(robot, q, axis, direction, step, hand, world)
    raise ValueError(f"jog mode must be 'joint' or 'world', not {mode!r}")


def jog_joint(robot: Robot, q: ArrayLike, axis: int, direction: int, step: StepSize,
              world: CollisionWorld | None = None) -> JogResult:
    """Move one joint by one step, stopping at its limit (and, with ``world``, at contact).

    Parameters
    ----------
    q : array_like, shape (4,)
        Start joints (SI).
    axis : int
        Joint index 0-3 (θ1, θ2, d3, θ4).
    direction : {+1, -1}
    step : StepSize
    world : CollisionWorld, optional
        The robot's bodies and the workcell: the jog stops where two bodies touch.

    Returns
    -------
    JogResult
        With a message naming the limit (or the bodies that touch) when the step was cut short.
    """
    _check_axis(axis)
    sign = _sign(direction)
    start = np.asarray(q, dtype=float).copy()
    lower, upper = float(robot.q_lower[axis]), float(robot.q_upper[axis])
    increment = step_increment("joint", axis, step)
    wanted = start[axis] + sign * increment
    reached = min(max(wanted, lower), upper)
    result = start.copy()
    result[axis] = reached
    fraction = abs(reached - start[axis]) / increment if increment > 0 else 0.0
    if world is not None and fraction > 0.0:
        stopped = _stop_at_contact(world, lambda s: start + np.outer(s, result - start), fraction, increment,
                                   f"{JOINT_AXES[axis]}{'+' if sign > 0 else '−'}",
                                   lambda share: joint_text(axis, share * increment))
        if stopped is not None:
            return stopped
    if reached == wanted:
        return JogResult(result, 1.0)
    name = JOINT_AXES[axis]
    which, limit = ("upper", upper) if sign > 0 else ("lower", lower)
    limit_text = joint_text(axis, limit)
    if fraction <= 1e-12:
        message = f"{name} is at its {which} limit {limit_text}: it cannot jog further {'+' if sign > 0 else '−'}"
        return JogResult(start, 0.0, message)
    message = f"{name}{'+' if sign > 0 else '−'} stopped at the {which} limit of joint {axis + 1}: {limit_text}"
    return JogResult(result, float(min(fraction, 1.0)), message)


def jog_world(robot: Robot, q: ArrayLike, axis: int, direction: int, step: StepSize,
              hand: Hand | None = None, world: CollisionWorld | None = None) -> JogResult:
    """Move the tool along one world axis (X, Y, Z or roll R), keeping the other three.

    The straight line is followed with the arm's current hand (or ``hand``); where it leaves
    the workspace or would need a joint beyond its limits, the jog stops at the boundary and
    the message gives the inverse kinematics' reason. With ``world``, it also stops where two
    bodies touch, naming them.

    Parameters
    ----------
    q : array_like, shape (4,)
        Start joints (SI).
    axis : int
        0-3 for X, Y, Z, R.
    direction : {+1, -1}
    step : StepSize
    hand : {"right", "left"}, optional
        Default: the hand of ``q``.
    world : CollisionWorld, optional
    """
    _check_axis(axis)
    sign = _sign(direction)
    start = np.asarray(q, dtype=float).copy()
    hand = hand or robot.hand_of(start)
    increment = step_increment("world", axis, step)
    pose0 = robot.fk_path(start)
    delta = np.zeros(4)
    delta[axis] = sign * increment
    result = _jog_world_to_limit(robot, start, axis, sign, increment, pose0, delta, hand)
    if world is None or not result.moved:
        return result
    stopped = _stop_at_contact(
        world, lambda s: _path_ik(robot, pose0 + np.outer(s * result.fraction, delta), hand, start)[0],
        result.fraction, increment, f"{WORLD_AXES[axis]}{'+' if sign > 0 else '−'}",
        lambda share: world_text(axis, share * increment))
    return result if stopped is None else stopped


def _jog_world_to_limit(robot: Robot, start: NDArray[np.float64], axis: int, sign: int, increment: float,
                        pose0: NDArray[np.float64], delta: NDArray[np.float64], hand: Hand) -> JogResult:
    """:func:`jog_world` without the contact check: as far as the workspace and the limits allow."""
    resolution = _PATH_RESOLUTION_M if _LINEAR_WORLD[axis] else _PATH_RESOLUTION_RAD
    count = max(1, math.ceil(increment / resolution - 1e-9))
    fractions = np.linspace(0.0, 1.0, count + 1)[1:]
    poses = pose0 + fractions[:, None] * delta
    qs, problems = _path_ik(robot, poses, hand, start)
    bad = np.flatnonzero(problems)
    if bad.size == 0:
        return JogResult(qs[-1], 1.0)
    first = int(bad[0])
    good_fraction = 0.0 if first == 0 else float(fractions[first - 1])
    bad_fraction = float(fractions[first])
    for _ in range(40):
        middle = 0.5 * (good_fraction + bad_fraction)
        _, problem = _path_ik(robot, (pose0 + middle * delta)[None, :], hand, start)
        if problem[0]:
            bad_fraction = middle
        else:
            good_fraction = middle
    reason = _reason(robot, pose0 + bad_fraction * delta, hand, start)
    name = f"{WORLD_AXES[axis]}{'+' if sign > 0 else '−'}"
    if good_fraction * increment < 1e-7:
        return JogResult(start, 0.0, f"{name} cannot move: {reason}")
    q_reached, _ = _path_ik(robot, (pose0 + good_fraction * delta)[None, :], hand, start)
    moved = world_text(axis, good_fraction * increment)
    return JogResult(q_reached[0], float(good_fraction), f"{name} stopped after {moved}: {reason}")


def _stop_at_contact(world: CollisionWorld, path, fraction: float, increment: float,  # type: ignore[no-untyped-def]
                     name: str, moved_text) -> JogResult | None:
    """The jog cut at the first contact along ``path`` (shares 0..1 of the ``fraction`` of the
    step, ``increment`` SI, that the limits allow), or None when the path is clear.
    ``moved_text(share of the step)`` says how far it went."""
    travelled, contact = travel_before_contact(world, path)
    if contact is None:
        return None
    start = np.asarray(path(np.zeros(1)), dtype=float).reshape(4)
    reason = contact.stop_reason(pose_contact(world, start).inside)
    share = travelled * fraction
    if share * increment < 1e-7:
        return JogResult(start, 0.0, f"{name} cannot move: {reason}", contact.bodies)
    reached = np.asarray(path(np.array([travelled])), dtype=float).reshape(4)
    return JogResult(reached, float(share), f"{name} stopped after {moved_text(share)}: {reason}", contact.bodies)


def _path_ik(robot: Robot, poses: NDArray[np.float64], hand: Hand,
             q_start: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """IK along a path with θ4 kept continuous (no 360° flips); True where a pose fails."""
    qs, code = robot.ik_mask(poses, hand, q_start)
    qs = qs.copy()
    qs[:, 3] = qs[:, 0] + qs[:, 1] - poses[:, 3]
    theta4_bad = (qs[:, 3] < robot.q_lower[3] - 1e-9) | (qs[:, 3] > robot.q_upper[3] + 1e-9)
    return qs, (code != 0) | theta4_bad


def _reason(robot: Robot, pose: NDArray[np.float64], hand: Hand, q_ref: NDArray[np.float64]) -> str:
    """The inverse kinematics' explanation of why ``pose`` cannot be reached."""
    try:
        robot.ik(pose, hand, q_ref)
    except UnreachableError as exc:
        return str(exc)
    q = robot.ik(pose, hand, q_ref)
    theta4 = q[0] + q[1] - pose[3]
    which, limit = ("upper", robot.q_upper[3]) if theta4 > robot.q_upper[3] else ("lower", robot.q_lower[3])
    return f"the roll would take joint 4 (θ4) past its {which} limit {math.degrees(limit):.1f}°"


def other_hand(hand: Hand) -> Hand:
    return "left" if hand == "right" else "right"


def switch_hand(robot: Robot, q: ArrayLike) -> JogResult:
    """The same tool pose reached with the other elbow (hand).

    Returns
    -------
    JogResult
        ``fraction`` 1 and the new joints, or 0 with a message saying why the other hand
        cannot reach the pose (or that the arm is stretched and both hands coincide).
    """
    start = np.asarray(q, dtype=float).copy()
    current = robot.hand_of(start)
    target_hand = other_hand(current)
    if abs(math.sin(start[1])) < 1e-9 and abs(start[1]) < 1.0:
        return JogResult(start, 0.0, "the arm is stretched out (θ2 = 0): both hands are the same pose")
    pose = robot.fk_path(start)
    try:
        result = robot.ik(pose, target_hand, start)
    except UnreachableError as exc:
        return JogResult(start, 0.0, f"the {target_hand} hand cannot reach this pose: {exc}")
    return JogResult(result, 1.0)


def ease(s: float) -> float:
    """Smooth 0..1 progress (zero speed at both ends) for animated moves."""
    s = min(max(float(s), 0.0), 1.0)
    return 0.5 - 0.5 * math.cos(math.pi * s)


def interpolate_joints(q_start: ArrayLike, q_goal: ArrayLike, s: float) -> NDArray[np.float64]:
    """Joints a share ``s`` (0..1, eased) of the way from ``q_start`` to ``q_goal``, shape (4,)."""
    a = np.asarray(q_start, dtype=float)
    b = np.asarray(q_goal, dtype=float)
    return a + ease(s) * (b - a)


def _check_axis(axis: int) -> None:
    if axis not in (0, 1, 2, 3):
        raise ValueError(f"axis must be 0-3, not {axis!r}")


def _sign(direction: int) -> int:
    if direction not in (1, -1):
        raise ValueError(f"direction must be +1 or -1, not {direction!r}")
    return direction
