"""Feasibility checks of planned motions: workspace, singularities, joint position, speed and
acceleration.

Checks sample the motion densely (every :data:`CHECK_STEP` s plus every piece boundary) in one
vectorised evaluation (one inverse-kinematics call over the whole path), and raise
:class:`~scara_tui.engine.errors.PlanningError` for the earliest problem, with its time (s,
since the start of the motion), the pose (mm, degrees) and the joint (``.joint``, 0-based).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from numpy.typing import NDArray

from scara_tui.core.units import JOINT_NAMES, distinct_digits, fixed, pose_text
from scara_tui.engine.errors import PlanningError
from scara_tui.engine.trajectory.jacobian import solve_jacobian

if TYPE_CHECKING:
    from scara_tui.engine.robot import Robot
    from scara_tui.engine.trajectory.base import Sample, Trajectory

#: A Cartesian path is refused where |sin θ2| (``Robot.singularity_measure``) drops below this:
#: within about 2.9° of the stretched-out (θ2 = 0) or folded (θ2 = ±180°) arm, where J is
#: singular and the joint rates of a straight line blow up.
SINGULARITY_THRESHOLD = 0.05

#: Sampling step (s) of the dense checks.
CHECK_STEP = 1e-3
#: Most samples one check uses (the step grows for very long motions).
MAX_CHECK_SAMPLES = 40_001

#: Inverse-kinematics codes of a pose outside the workspace: (reason, what the message says).
_WORKSPACE = {
    1: ("workspace", "it leaves the workspace beyond the outer reach"),
    2: ("workspace", "it enters the inner dead zone of the workspace"),
    3: ("stroke", "the height is outside the quill's stroke"),
}
_POSITION_TOL = 1e-9
_SPEED_TOL = 1e-6
_ACCEL_TOL = 1e-6


def describe_pose(pose: NDArray[np.float64]) -> str:
    """'pose (x=… mm, y=… mm, z=… mm, roll=…°)' of a pose in SI (roll wrapped for display)."""
    return pose_text(pose)


def describe_joint_value(joint: int, value: float, rate: bool = False, accel: bool = False,
                         digits: int = 1) -> str:
    """A joint value (or rate, or acceleration) in mm or degrees with its unit (``digits`` decimals)."""
    unit = ("mm" if joint == 2 else "°") + ("/s²" if accel else "/s" if rate else "")
    shown = fixed(value * _joint_scale(joint), digits)
    return f"{shown} {unit}" if joint == 2 else f"{shown}{unit}"


def _joint_scale(joint: int) -> float:
    return 1000.0 if joint == 2 else math.degrees(1.0)


def _joint(j: int) -> str:
    return f"joint {j + 1} ({JOINT_NAMES[j]})"


def _prefix(what: str, label: object) -> str:
    return what if label is None else f"{what} ({label})"


def describe_at(what: str, label: object, time: float, pose: NDArray[np.float64]) -> str:
    """'what (label): at t = … s, pose (…)': where along a motion a problem is."""
    return f"{_prefix(what, label)}: at t = {time:.3f} s, {describe_pose(pose)}"


def _outside_limits(robot: "Robot", j: int, value: float) -> str:
    """``joint 2 (θ2) = 145.0004° is outside its limits -145.0000° .. 145.0000°``: as many
    decimals as it takes for the value not to read as a limit."""
    lower, upper = robot.q_lower[j], robot.q_upper[j]
    scale = _joint_scale(j)
    n = distinct_digits(value * scale, lower * scale, upper * scale)
    return (f"{_joint(j)} = {describe_joint_value(j, value, digits=n)} is outside its limits "
            f"{describe_joint_value(j, lower, digits=n)} .. {describe_joint_value(j, upper, digits=n)}")


def _over_accel(qdd: NDArray[np.float64], qdd_max: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Where |q̈| exceeds its limit; "not (a <= b)" also catches a NaN acceleration."""
    return ~(np.abs(qdd) <= qdd_max * (1.0 + _ACCEL_TOL) + 1e-12)


def _over_accel_text(j: int, value: float, limit: float) -> str:
    return (f"{_joint(j)} acceleration {describe_joint_value(j, abs(value), accel=True)} "
            f"exceeds its limit {describe_joint_value(j, limit, accel=True)}")


def check_within_limits(robot: "Robot", q: NDArray[np.float64], *, what: str, label: object = None,
                        time: float = 0.0, name: str = "") -> None:
    """Refuse a joint vector outside the position limits (``name`` says which point it is)."""
    lower, upper = robot.q_lower, robot.q_upper
    bad = np.flatnonzero((q < lower - _POSITION_TOL) | (q > upper + _POSITION_TOL))
    if bad.size:
        j = int(bad[0])
        where = f" {name}" if name else ""
        raise PlanningError(f"{describe_at(what, label, time, robot.fk(q))}{where}: "
                            f"{_outside_limits(robot, j, q[j])}",
                            reason="joint_limit", time=time, joint=j)


def check_times(duration: float, breaks: NDArray[np.float64]) -> NDArray[np.float64]:
    """Dense check times over [0, duration], shape (N,), including every piece boundary."""
    n = int(min(max(math.ceil(duration / CHECK_STEP), 100), MAX_CHECK_SAMPLES - 1)) + 1
    return np.union1d(np.linspace(0.0, duration, n), breaks)


class _Problem(NamedTuple):
    """A problem found along a motion: its sample, joint, reason, message and later cause."""

    index: int
    joint: int | None
    reason: str
    detail: str
    cause: str | None = None


def check_trajectory(trajectory: "Trajectory", *, what: str, label: object = None,
                     cartesian: bool = False) -> None:
    """Refuse a planned motion that leaves the workspace or a joint's limits.

    Parameters
    ----------
    trajectory : Trajectory
        A single motion (times from its start).
    what : str
        Name of the motion for the message, e.g. ``"linear move"``.
    label : object
        The caller's tag, quoted in the message (default: the label of the segment where the
        problem is).
    cartesian : bool
        Also refuse singularities (|sin θ2| < :data:`SINGULARITY_THRESHOLD`), hand flips (θ2
        changing sign) and θ1 wrapping through ±180° — for paths planned in world coordinates.

    Joint speeds and accelerations are checked against ``robot.qd_max`` and ``robot.qdd_max``
    (on a world-space path q̈ = J⁻¹(ẍ − J̇q̇) grows with both the tool's acceleration and,
    through J̇q̇, its speed).

    Raises
    ------
    PlanningError
        For the earliest problem along the motion.
    """
    robot = trajectory.robot
    times = check_times(trajectory.duration, trajectory.path.breaks)
    sample, codes = trajectory._evaluate(times)
    q, qd, qdd = sample.q, sample.qd, sample.qdd
    found: list[_Problem] = []

    def first(mask: NDArray[np.bool_]) -> int | None:
        hits = np.flatnonzero(mask)
        return int(hits[0]) if hits.size else None

    # codes 1-3: outside the workspace (the joints there are clamped, meaningless); code 4
    # (a joint limit) is left to the position check below, which sees the θ4 actually used
    i = first((codes != 0) & (codes != 4))
    if i is not None:
        code = int(codes[i])
        reason, detail = _WORKSPACE[code]
        if code == 1:
            detail += f" (radius {fixed(math.hypot(*sample.pose[i, :2]) * 1000)} mm > {fixed(robot.reach * 1000)} mm)"
        elif code == 2:
            detail += (f" (radius {fixed(math.hypot(*sample.pose[i, :2]) * 1000)} mm < "
                       f"{fixed(robot.inner_reach * 1000)} mm, the inner reach)")
        found.append(_Problem(i, 2 if code == 3 else None, reason, detail))
        valid = np.arange(times.size) < i
    else:
        valid = np.ones(times.size, bool)

    outside = ((q < robot.q_lower - _POSITION_TOL) | (q > robot.q_upper + _POSITION_TOL)) & valid[:, None]
    i = first(np.any(outside, axis=1))
    if i is not None:
        j = int(np.flatnonzero(outside[i])[0])
        found.append(_Problem(i, j, "joint_limit", _outside_limits(robot, j, q[i, j])))
    if cartesian:
        found.extend(_cartesian_problems(robot, q, valid))
    structural = min(found, key=lambda f: f.index) if found else None

    def rate_problem(mask: NDArray[np.bool_], describe: Callable[[int, int], tuple[str, str]]) -> None:
        i = first(np.any(mask & valid[:, None], axis=1))
        if i is None:
            return
        j = int(np.flatnonzero(mask[i])[0])
        reason, detail = describe(i, j)
        if structural is not None and structural.index > i:
            # near a singularity the rates blow up before it is reached: name the cause too
            detail += f"; later, at t = {times[structural.index]:.3f} s, {structural.detail}"
            found.append(_Problem(i, j, reason, detail, structural.reason))
        else:
            found.append(_Problem(i, j, reason, detail))

    qd_max, qdd_max = robot.qd_max, robot.qdd_max

    def speed_problem(i: int, j: int) -> tuple[str, str]:
        return "joint_speed", (f"{_joint(j)} speed {describe_joint_value(j, abs(qd[i, j]), rate=True)} "
                               f"exceeds its limit {describe_joint_value(j, qd_max[j], rate=True)}")

    def accel_problem(i: int, j: int) -> tuple[str, str]:
        reason, why = _acceleration_cause(robot, sample, i, j)
        return reason, _over_accel_text(j, qdd[i, j], qdd_max[j]) + why

    rate_problem(np.abs(qd) > qd_max * (1.0 + _SPEED_TOL) + 1e-12, speed_problem)
    rate_problem(_over_accel(qdd, qdd_max), accel_problem)

    if found:
        problem = min(found, key=lambda f: f.index)
        t = float(times[problem.index])
        if label is None:   # name the segment (e.g. the program line) where it happens
            label = trajectory.segments[int(sample.segment[problem.index])].label
        raise PlanningError(f"{describe_at(what, label, t, sample.pose[problem.index])}: {problem.detail}",
                            reason=problem.reason, time=t, joint=problem.joint, cause=problem.cause)


def _cartesian_problems(robot: "Robot", q: NDArray[np.float64], valid: NDArray[np.bool_]) -> list[_Problem]:
    """The first singularity, hand change and θ1 wrap among the ``valid`` samples of a
    world-space path's joints ``q`` (N, 4)."""
    found: list[_Problem] = []
    measure = np.asarray(robot.singularity_measure(q))
    hits = np.flatnonzero((measure < SINGULARITY_THRESHOLD) & valid)
    if hits.size:
        i = int(hits[0])
        shape = "stretched out" if abs(q[i, 1]) < math.pi / 2 else "folded"
        found.append(_Problem(i, 1, "singularity",
                              f"the path crosses a singularity: the arm is {shape} (|sin θ2| = "
                              f"{measure[i]:.3f} < {SINGULARITY_THRESHOLD}, θ2 = {math.degrees(q[i, 1]):.1f}°)"))
    flips = np.flatnonzero((np.sign(q[1:, 1]) != np.sign(q[:-1, 1])) & valid[1:])
    if flips.size:
        found.append(_Problem(int(flips[0]) + 1, 1, "hand_change",
                              "θ2 changes sign: a straight line cannot change the hand (use a joint move)"))
    wraps = np.flatnonzero((np.abs(np.diff(q[:, 0])) > math.pi) & valid[1:])
    if wraps.size:
        found.append(_Problem(int(wraps[0]) + 1, 0, "theta1_wrap", "θ1 would wrap through ±180°"))
    return found


def _acceleration_cause(robot: "Robot", sample: "Sample", i: int, j: int) -> tuple[str, str]:
    """Which of the tool's acceleration and its speed makes joint j's q̈ too large at sample i.

    On a world-space path q̈ = J⁻¹ẍ − J⁻¹J̇q̇: the first part scales with the tool's
    acceleration, the second with the square of its speed. Returns the reason
    (``"arm_turning_accel"`` or ``"joint_accel"``) and the end of the message.
    """
    q, qd = sample.q[i:i + 1], sample.qd[i:i + 1]
    jac = robot.jacobian(q)
    from_accel = float(solve_jacobian(jac, sample.pose_dd[i:i + 1])[0, j])
    from_speed = float(-solve_jacobian(jac, np.einsum("nij,nj->ni", robot.jacobian_dot(q, qd), qd))[0, j])
    if not (math.isfinite(from_accel) and math.isfinite(from_speed)):
        return "joint_accel", ": lower the tool's acceleration (ACCELS) or speed (SPEEDS) on this path"
    if abs(from_speed) > abs(from_accel):
        return "arm_turning_accel", (": most of it comes from the tool's speed (the arm turning): lower the "
                                     "path's speed (SPEEDS), or its acceleration (ACCELS)")
    return "joint_accel", (": most of it comes from the tool's acceleration: lower the path's acceleration "
                           "(ACCELS), or its speed (SPEEDS)")


def check_joint_accelerations(trajectory: "Trajectory", *, what: str, label: object = None) -> None:
    """Refuse a joint-space motion whose joint accelerations exceed ``robot.qdd_max``.

    A joint-space piece is a quadratic in time, so its q̈ is constant: each piece is checked
    exactly, without sampling. World-space pieces are left to :func:`check_trajectory`.

    Raises
    ------
    PlanningError
        For the earliest piece over a limit, naming its start time, pose and joint.
    """
    robot = trajectory.robot
    path = trajectory.path
    qdd = 2.0 * path.coef[:, 2]
    qdd_max = robot.qdd_max
    hard = _over_accel(qdd, qdd_max) & ~trajectory._world[:, None]
    pieces = np.flatnonzero(np.any(hard, axis=1))
    if pieces.size == 0:
        return
    k = int(pieces[0])
    j = int(np.flatnonzero(hard[k])[0])
    t = float(path.breaks[k])
    sample = trajectory.sample([t])
    if label is None:
        label = trajectory.segments[int(sample.segment[0])].label
    raise PlanningError(f"{describe_at(what, label, t, sample.pose[0])}: "
                        f"{_over_accel_text(j, qdd[k, j], qdd_max[j])}: lower the acceleration (ACCEL)",
                        reason="joint_accel", time=t, joint=j)
