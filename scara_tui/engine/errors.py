"""Exceptions raised by the engine (their base, :class:`ScaraError`, is in :mod:`scara_tui.core.errors`).

Every error a user can cause derives from :class:`ScaraError` and carries a message that
names where the problem is (file and key, time and pose, joint). Front ends catch
``ScaraError`` and show its message; anything else is a bug.
"""

from __future__ import annotations

from scara_tui.core.errors import ScaraError


class UnreachableError(ScaraError):
    """A pose the inverse kinematics cannot reach.

    Attributes
    ----------
    reason : str
        One of ``"outer_reach"``, ``"inner_dead_zone"``, ``"stroke"``, ``"joint_limit"``.
    joint : int or None
        Index (0-3) of the joint at fault for ``"joint_limit"`` and ``"stroke"``.
    index : int or None
        For batched calls, the flat index of the first offending pose.
    radial_mm : float or None
        How far (mm) the point must move along its radius to be reachable: > 0 outward (the
        dead zone), < 0 inward (beyond the reach); None when the radius is not the problem.
    other_hand : bool or None
        Whether the other hand reaches the pose (None when not tried).
    """

    def __init__(self, message: str, reason: str, joint: int | None = None,
                 index: int | None = None, *, radial_mm: float | None = None,
                 other_hand: bool | None = None) -> None:
        self.reason = reason
        self.joint = joint
        self.index = index
        self.radial_mm = radial_mm
        self.other_hand = other_hand
        super().__init__(message)


#: Why a motion cannot be planned: the values of :attr:`PlanningError.reason`.
PLANNING_REASONS = {
    "workspace": "the path leaves the workspace (beyond the outer reach, or into the inner dead zone)",
    "stroke": "a height is outside the quill's stroke",
    "joint_limit": "a joint is outside its position limits",
    "singularity": "a straight line crosses a singularity (the arm stretched out or folded)",
    "hand_change": "a straight line would change the arm's hand",
    "theta1_wrap": "a straight line would take joint 1 through ±180°",
    "joint_speed": "a joint's speed exceeds its limit",
    "joint_accel": "a joint's acceleration exceeds its limit (from the tool's acceleration)",
    "arm_turning_accel": "a joint's acceleration exceeds its limit, mostly from the tool's speed "
                         "(the arm turning)",
    "discontinuity": "a motion does not start where the previous one ends",
    "robot_mismatch": "motions planned for different robots are joined",
    "argument": "a motion was asked for with invalid arguments",
}


class PlanningError(ScaraError):
    """A motion cannot be planned (singularity, workspace, limits); the message says where.

    Attributes
    ----------
    reason : str
        Why, one of the keys of :data:`PLANNING_REASONS` (for front ends to choose what to
        suggest; the message is for people).
    time : float or None
        Time (s, from the start of the motion) of the problem, when it has one.
    joint : int or None
        Index (0-3) of the joint at fault, when there is one.
    cause : str or None
        For a joint's speed or acceleration that exceeds its limit before a later problem on
        the same motion (its rates blow up on the way to a singularity): that problem's
        reason, which the message names too. None otherwise.
    """

    def __init__(self, message: str, *, reason: str, time: float | None = None,
                 joint: int | None = None, cause: str | None = None) -> None:
        for value in (reason, cause):
            if value is not None and value not in PLANNING_REASONS:
                raise ValueError(f"unknown planning reason {value!r}")
        self.reason = reason
        self.time = time
        self.joint = joint
        self.cause = cause
        super().__init__(message)


class SimulationError(ScaraError):
    """A simulation diverged or was asked for something impossible; the message gives the time."""

    def __init__(self, message: str, time: float | None = None) -> None:
        self.time = time
        super().__init__(message)
