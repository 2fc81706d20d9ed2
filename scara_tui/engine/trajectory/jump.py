"""The SCARA gate ("arch", JUMP) motion: up to a clearance height, across, down.

Design (as SCARA controllers do, e.g. Epson's JUMP): everything is planned in joint space.

* The vertical phases move only the quill (d3), so they are exactly vertical in the world:
  a rise from the start height to ``clearance_z`` and a descent to the goal height, each a
  time-optimal trapezoid within joint 3's (scaled) limits.
* The across phase is a synchronised point-to-point move of θ1, θ2 and θ4 (like
  :func:`joint_move`), so the tool's path across is a joint-interpolated curve, not a line.
* The corners are blended by overlapping the phases in time: the across phase starts while the
  quill is still rising, once it is within ``arch`` (m) of the clearance height, and ends when
  the descent has gone down ``arch``. When the across phase is too short to span that, it is
  centred on the top of the arch. Horizontal motion therefore only happens within ``arch``
  below the clearance height, the tool never stops at a corner, and it never goes below the
  start or goal height in between (d3 is monotonic in each vertical phase).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from numpy.typing import ArrayLike

from scara_tui.engine.errors import PlanningError, UnreachableError
from scara_tui.engine.trajectory.base import Segment, Trajectory
from scara_tui.engine.trajectory.checks import check_joint_accelerations, check_within_limits, describe_at
from scara_tui.engine.trajectory.errors import MotionArgumentError, argument_number
from scara_tui.engine.trajectory.joint import check_fraction, check_joints, synchronised_profile
from scara_tui.engine.trajectory.piecewise import Piecewise, join, merge
from scara_tui.engine.trajectory.trapezoid import fastest_trapezoid

if TYPE_CHECKING:
    from scara_tui.engine.robot import Robot

#: Default vertical distance (m) below the clearance height within which the tool moves across.
DEFAULT_ARCH = 0.030
_HORIZONTAL = [0, 1, 3]
#: PlanningError reason of each UnreachableError reason (an unreachable goal).
_UNREACHABLE_REASON = {"outer_reach": "workspace", "inner_dead_zone": "workspace", "stroke": "stroke",
                       "joint_limit": "joint_limit"}


def jump_move(robot: "Robot", q_start: ArrayLike, pose_goal: ArrayLike, *, hand: str = "right",
              clearance_z: float, speed_fraction: float = 1.0, accel_fraction: float = 1.0,
              arch: float | None = None, label: object = None) -> Trajectory:
    """Gate motion: rise to ``clearance_z``, move across, descend onto ``pose_goal``.

    Parameters
    ----------
    robot : Robot
    q_start : array_like (4,)
        Current joints (rad, rad, m, rad).
    pose_goal : array_like (4,)
        Goal pose (x, y, z, roll) in (m, m, m, rad); reached with ``hand``, θ4 nearest the
        start's.
    hand : {"right", "left"}
        Hand at the goal (the across phase is in joint space, so it may differ from the start).
    clearance_z : float
        Absolute height (m) of the top of the arch; at least the start and goal heights and
        within the quill's stroke.
    speed_fraction, accel_fraction : float
        Fractions in (0, 1] of the joints' speed and acceleration limits.
    arch : float, optional
        Vertical distance (m) below ``clearance_z`` within which the across phase runs
        (default :data:`DEFAULT_ARCH`, limited to each vertical phase's length).
    label : object, optional
        Tag of the single ``"jump"`` segment.

    Raises
    ------
    PlanningError
        Goal unreachable, clearance above the quill's stroke, start outside the limits.
    MotionArgumentError
        Bad arguments (NaN, clearance below the start or goal, fractions outside (0, 1]).
    """
    what = "jump move"
    where = what if label is None else f"{what} ({label})"
    q0 = check_joints("q_start", q_start)
    goal = check_joints("pose_goal", pose_goal)
    if hand not in ("right", "left"):
        raise MotionArgumentError(f"hand must be 'right' or 'left', not {hand!r}")
    sf = check_fraction("speed_fraction", speed_fraction)
    af = check_fraction("accel_fraction", accel_fraction)
    clearance = argument_number("clearance_z", clearance_z, "a height in m")
    arch = DEFAULT_ARCH if arch is None else float(arch)
    if not (math.isfinite(clearance) and math.isfinite(arch) and arch >= 0.0):
        raise MotionArgumentError(f"clearance_z and arch must be finite (arch ≥ 0), got {clearance_z!r}, {arch!r}")
    check_within_limits(robot, q0, what=what, label=label, name="(start)")

    try:
        q1 = robot.ik(goal, hand, q_ref=q0)
    except UnreachableError as exc:
        raise PlanningError(f"{where}: the goal cannot be reached: {exc}", reason=_UNREACHABLE_REASON[exc.reason],
                            joint=exc.joint) from None
    z0, z1 = robot.fk(q0)[2], goal[2]
    if clearance < max(z0, z1) - 1e-9:
        raise MotionArgumentError(
            f"{where}: clearance height {clearance * 1000:.1f} mm is below the "
            f"{'start' if z0 >= z1 else 'goal'} height {max(z0, z1) * 1000:.1f} mm")
    top = robot.base_height - robot.tool_length
    d3_clear = top - clearance
    if d3_clear < robot.joints[2].lower - 1e-9:
        raise PlanningError(
            f"{describe_at(what, label, 0.0, robot.fk(q0))}: clearance height "
            f"{clearance * 1000:.1f} mm is above the quill's reach "
            f"({(top - robot.joints[2].lower) * 1000:.1f} mm): joint 3 (d3) would pass its limit",
            reason="stroke", time=0.0, joint=2)
    d3_clear = min(d3_clear, q0[2], q1[2])

    v_max, a_max = robot.qd_max * sf, robot.qdd_max * af
    rise = fastest_trapezoid(d3_clear - q0[2], v_max[2], a_max[2])
    descent = fastest_trapezoid(q1[2] - d3_clear, v_max[2], a_max[2])
    across = synchronised_profile(q0[_HORIZONTAL], q1[_HORIZONTAL], v_max[_HORIZONTAL], a_max[_HORIZONTAL])

    rise_len, descent_len = abs(rise.distance), abs(descent.distance)
    up = rise.duration - rise.time_to_cover(rise_len - min(arch, rise_len))
    down = descent.time_to_cover(min(arch, descent_len))
    t_across = rise.duration - up
    t_descent = t_across + across.duration - down
    if t_descent < rise.duration:   # short across: centre it on the top of the arch
        t_descent = rise.duration
        share = up / (up + down) if up + down > 0 else 1.0
        t_across = rise.duration - across.duration * share
    vertical = join([rise.piecewise(q0[2]), Piecewise.constant([d3_clear], t_descent - rise.duration),
                     descent.piecewise(d3_clear)])
    total = t_descent + descent.duration
    path = merge([(vertical, 0.0, [2]), (across, t_across, _HORIZONTAL)], 4, total)
    traj = Trajectory(robot, path, [Segment(0.0, path.duration, "jump", label)])
    check_joint_accelerations(traj, what=what, label=label)
    return traj
