"""What to do about a motion the engine refuses: the hint of a planning diagnostic.

Hints are chosen from the error's machine-readable reason (``UnreachableError.reason``,
``PlanningError.reason`` and ``.cause``), never from its message: the message is for people
and may change wording; the reasons are a fixed vocabulary
(:data:`scara_tui.engine.errors.PLANNING_REASONS`).
"""

from __future__ import annotations

from scara_tui.engine.errors import PlanningError, UnreachableError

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
    """The hint for a target that cannot be reached, from ``error.reason``."""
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
