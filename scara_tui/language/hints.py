"""What to do about a motion the engine refuses, or one that collides: the hint of a diagnostic.

Hints of planning errors are chosen from the error's machine-readable reason
(``UnreachableError.reason``, ``PlanningError.reason`` and ``.cause``), never from its message: the
message is for people and may change wording; the reasons are a fixed vocabulary
(:data:`scara_tui.engine.errors.PLANNING_REASONS`). A GO that collides with the cell gets
:func:`go_collision_hint`: the JUMP that clears it, else a via point that does.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from scara_tui.core.units import MM_PER_M, fixed
from scara_tui.engine.collision import CollisionWorld, MotionCheck
from scara_tui.engine.errors import PlanningError, UnreachableError
from scara_tui.engine.robot import Robot
from scara_tui.engine.trajectory import joint_move
from scara_tui.language.jumps import Arch, JumpSpec, check_arch, check_piece, clears, lowest_clear_arch
from scara_tui.language.points import Point, format_number

#: Hint of each ``UnreachableError.reason`` (a target the inverse kinematics cannot reach).
UNREACHABLE_HINTS = {
    "outer_reach": "move the point closer to the base axis",
    "inner_dead_zone": "move the point away from the base axis",
    "stroke": "change the point's z",
    "joint_limit": "try the other hand (/L or /R) or another roll",
}

_AROUND = "add a via point around it, or use GO or JUMP"

#: Hint of each ``PlanningError.reason`` (see :data:`STRAIGHT_LINE_HINTS` for MOVE).
PLANNING_HINTS = {
    "workspace": "move the point into the workspace: away from the base axis and within the reach",
    "stroke": "keep z, and LIMZ for JUMP, within the quill's stroke",
    "joint_limit": "move the point or try the other hand (/L or /R)",
    "singularity": ("the arm is singular stretched out at the edge of the workspace; keep straight lines "
                    "away from the edge, or use GO"),
    "hand_change": "use GO or JUMP to change hands, then MOVE",
    "theta1_wrap": f"the straight line would turn joint 1 through ±180° behind the base; {_AROUND}",
    "joint_speed": "lower SPEEDS (mm/s) for straight lines, SPEED (%) for GO and JUMP",
    "joint_accel": "lower ACCELS (mm/s²) for straight lines, ACCEL (%) for GO and JUMP",
    "arm_turning_accel": "lower SPEEDS (mm/s): at this speed the arm's turning alone needs too much acceleration",
}

#: Hints that differ for a straight line (MOVE): there the problem is on the way, not at the target.
STRAIGHT_LINE_HINTS = {
    "workspace": ("the straight line leaves the workspace (the dead zone around the base or beyond the "
                  f"reach); {_AROUND}"),
    "joint_limit": f"the straight line needs a joint beyond its limit on the way; {_AROUND}",
}
#: Joint 2 (θ2) beyond its limit on a straight line: the arm folds up near the base.
_NEAR_BASE = f"the straight line needs a joint beyond its limit on the way (it passes too close to the base); {_AROUND}"


def unreachable_hint(error: UnreachableError) -> str | None:
    """The hint for a target that cannot be reached, from ``error.reason`` and what the error
    says would help (``radial_mm``, ``other_hand``): never advice that cannot help."""
    radial = error.radial_mm
    if radial is not None and abs(radial) > 0.0:
        way = "away from the base axis" if radial > 0 else "closer to the base axis"
        by = format_number(math.ceil(abs(radial) * 10.0) / 10.0)
        neither = "neither hand nor roll can reach it: " if error.reason == "joint_limit" else ""
        return f"{neither}move the point {way} by at least {by} mm"
    if error.reason == "joint_limit" and error.joint == 0:
        if error.other_hand is False:
            return ("neither hand reaches it within joint 1's limits (roll cannot help): move the point "
                    "round the base, away from behind it")
        return "use the other hand (/L or /R): roll cannot help joint 1"
    if error.reason == "joint_limit" and error.joint == 3:
        return "try another roll (or the other hand, /L or /R)"
    return UNREACHABLE_HINTS.get(error.reason)


def planning_hint(error: PlanningError, straight_line: bool = False) -> str | None:
    """The hint for a motion that cannot be planned.

    Parameters
    ----------
    error : PlanningError
        Its ``cause`` (a later problem that explains a joint rate over its limit) is what to
        fix when it has one, else its ``reason``.
    straight_line : bool
        The motion is a MOVE.

    Returns
    -------
    str or None
        None for reasons a program cannot cause (bad arguments, mismatched motions).
    """
    reason = error.cause or error.reason
    if not straight_line:
        return PLANNING_HINTS.get(reason)
    if reason == "joint_limit" and error.cause is None and error.joint == 1:
        return _NEAR_BASE
    return STRAIGHT_LINE_HINTS.get(reason, PLANNING_HINTS.get(reason))


#: Turns (degrees) of joints 1 and 2 away from a GO's halfway joints that :func:`go_collision_hint`
#: tries for a via point, nearest first.
VIA_TURNS_DEG = tuple(sorted(((a, b) for a in (-60, -45, -30, -20, -10, 10, 20, 30, 45, 60)
                              for b in (0, -20, 20, -40, 40)), key=lambda ab: math.hypot(*ab)))


def go_collision_hint(robot: Robot, world: CollisionWorld, q_start: ArrayLike, q_goal: ArrayLike, line: int, *,
                      target: str | None = None, speed_fraction: float = 0.5, accel_fraction: float = 0.5,
                      carrying: bool = False) -> str:
    """What to write instead of a GO that collides with the cell.

    Parameters
    ----------
    robot : Robot
    world : CollisionWorld
        The robot in its cell.
    q_start, q_goal : array_like (4,)
        The GO's joints at its start and at its target (rad, rad, m, rad).
    line : int
        The GO's source line.
    target : str, optional
        The target as the program wrote it (``pick``); default: its coordinates, ``XY(…) /R``.
    speed_fraction, accel_fraction : float
        SPEED and ACCEL of the GO as fractions (default: the language's initial 50 %).
    carrying : bool
        The tool carries a payload.

    Returns
    -------
    str
        ``use JUMP pick LIMZ 215 (clears the feeder by 5.2 mm)``: the JUMP whose gate (the lowest
        that clears, as LIMZ AUTO finds it, rounded up to a whole mm) clears the cell; else
        ``add a via point: GO XY(…) /R, then GO pick (clears …)``; else what to move.
    """
    q0, q1 = np.asarray(q_start, dtype=float), np.asarray(q_goal, dtype=float)
    hand = robot.hand_of(q1)
    goal = robot.fk(q1)
    written = target or _rounded(goal, hand, 0.1).describe()
    spec = JumpSpec(robot, q0, goal, hand, speed_fraction, accel_fraction, line, carrying)
    chosen, _ = lowest_clear_arch(world, spec)
    if chosen is not None:
        return f"use JUMP {written} LIMZ {_whole_mm_limz(world, spec, chosen)}"
    via = _via_point(robot, world, q0, q1, line, speed_fraction, accel_fraction, carrying)
    if via is not None:
        point, check = via
        return f"add a via point: GO {point.describe()}, then GO {written} ({_clears(check)})"
    return "no JUMP and no single via point clears it: move the point, or the obstacle"


def _whole_mm_limz(world: CollisionWorld, spec: JumpSpec, chosen: Arch) -> str:
    """``215 (clears the feeder by 5.2 mm)``: the lowest whole mm at or next to the chosen gate that
    clears (the chosen gate itself, to 0.1 mm, when neither does)."""
    mm = chosen.limz * MM_PER_M
    for whole in sorted({math.floor(mm), math.ceil(mm)}):
        if spec.lowest * MM_PER_M - 1e-9 <= whole <= spec.top * MM_PER_M + 1e-9:
            arch = check_arch(world, spec, whole / MM_PER_M)
            if arch.clear:
                return f"{whole} ({_clears(arch.check)})"
    return f"{format_number(round(mm, 1))} ({_clears(chosen.check)})"


def _clears(check: MotionCheck) -> str:
    return f"clears the {check.bodies[1]} by {fixed(check.min_clearance * MM_PER_M)} mm"


def _rounded(pose: NDArray[np.float64], hand: str, step_mm: float) -> Point:
    """The pose (m, rad) as a point rounded to ``step_mm`` (mm) and 0.1°."""
    point = Point.from_pose_si(pose, hand)  # type: ignore[arg-type]
    return Point(*(round(round(c / step_mm) * step_mm, 3) for c in point.coordinates()[:3]),
                 round(point.roll, 1), point.hand)


def _via_point(robot: Robot, world: CollisionWorld, q0: NDArray[np.float64], q1: NDArray[np.float64], line: int,
               speed_fraction: float, accel_fraction: float,
               carrying: bool) -> tuple[Point, MotionCheck] | None:
    """The nearest via point (of :data:`VIA_TURNS_DEG`, at the higher of the two ends, rounded to
    whole mm) through which two GOs clear the cell, with the closer of their two checks."""
    middle = 0.5 * (q0 + q1)
    middle[2] = min(q0[2], q1[2])   # d3 grows downwards: the higher of the two ends
    for turn in VIA_TURNS_DEG:
        q_via = middle + np.radians([turn[0], turn[1], 0.0, 0.0])
        if not robot.within_limits(q_via):
            continue
        point = _rounded(robot.fk(q_via), robot.hand_of(q_via), 1.0)
        try:
            q_via = robot.ik(point.pose_si(), robot.hand_of(q_via), q_ref=q_via)
            legs = [joint_move(robot, a, b, speed_fraction=speed_fraction, accel_fraction=accel_fraction, label=line)
                    for a, b in ((q0, q_via), (q_via, q1))]
        except (PlanningError, UnreachableError):
            continue
        checks = [check_piece(world, leg, line, carrying) for leg in legs]
        if all(clears(world, c) for c in checks):
            return point, min(checks, key=lambda c: c.min_clearance)
    return None
