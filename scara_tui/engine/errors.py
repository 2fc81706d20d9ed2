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
    """

    def __init__(self, message: str, reason: str, joint: int | None = None,
                 index: int | None = None) -> None:
        self.reason = reason
        self.joint = joint
        self.index = index
        super().__init__(message)


class PlanningError(ScaraError):
    """A motion cannot be planned (singularity, workspace, limits); the message says where."""

    def __init__(self, message: str, time: float | None = None, joint: int | None = None) -> None:
        self.time = time
        self.joint = joint
        super().__init__(message)


class SimulationError(ScaraError):
    """A simulation diverged or was asked for something impossible; the message gives the time."""

    def __init__(self, message: str, time: float | None = None) -> None:
        self.time = time
        super().__init__(message)
