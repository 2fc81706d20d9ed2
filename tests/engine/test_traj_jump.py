"""jump_move: the SCARA gate motion (rise, across, descend with blended corners)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from scara_tui.engine import PlanningError, load_robot
from scara_tui.engine.trajectory import DEFAULT_ARCH, MotionArgumentError, jump_move
from scara_tui.engine.trajectory.checks import check_times

ROBOT = load_robot()
Z_LOW, Z_HIGH = ROBOT.z_range


@st.composite
def table_pose(draw):
    r = draw(st.floats(0.25, 0.55))
    phi = math.radians(draw(st.floats(-110.0, 110.0)))
    z = draw(st.floats(Z_LOW + 0.005, Z_HIGH - 0.08))
    roll = draw(st.floats(-math.pi, math.pi))
    return np.array([r * math.cos(phi), r * math.sin(phi), z, roll])


def dense(traj):
    """Samples at 1 ms plus every piece boundary."""
    return traj.sample(check_times(traj.duration, traj.path.breaks))


@settings(max_examples=80, deadline=None)
@given(table_pose(), table_pose(), st.floats(0.0, 0.08), st.sampled_from(["right", "left"]),
       st.floats(0.2, 1.0), st.floats(0.2, 1.0))
def test_jump_reaches_clearance_never_dips_and_never_stops(start, goal, extra, hand, sf, af):
    assume(ROBOT.ik_mask(start, "right")[1] == 0 and ROBOT.ik_mask(goal, hand)[1] == 0)
    q0 = ROBOT.ik(start, "right")
    assume(np.linalg.norm(goal[:2] - start[:2]) > 0.01)
    clearance = min(max(start[2], goal[2]) + extra, Z_HIGH)
    traj = jump_move(ROBOT, q0, goal, hand=hand, clearance_z=clearance,
                     speed_fraction=sf, accel_fraction=af)
    s = dense(traj)
    z = s.pose[:, 2]
    assert z.max() == pytest.approx(clearance, abs=1e-12)               # reaches the top
    assert np.all(z <= clearance + 1e-12)
    assert np.all(z >= min(start[2], goal[2]) - 1e-12)                   # never dips below
    # before the top the tool only rises or holds, after it only descends or holds
    top = int(np.argmax(z >= clearance - 1e-12))
    assert np.all(np.diff(z[:top + 1]) >= -1e-12)
    last_top = len(z) - 1 - int(np.argmax(z[::-1] >= clearance - 1e-12))
    assert np.all(np.diff(z[last_top:]) <= 1e-12)
    # ends exactly at the goal, at rest; starts at q0
    np.testing.assert_allclose(traj.start_q(), q0, atol=1e-12)
    np.testing.assert_allclose(ROBOT.fk(traj.end_q())[:3], goal[:3], atol=1e-12)
    assert math.cos(ROBOT.fk(traj.end_q())[3] - goal[3]) == pytest.approx(1.0, abs=1e-12)
    assert ROBOT.hand_of(traj.end_q()) == hand
    np.testing.assert_allclose(s.qd[[0, -1]], 0.0, atol=1e-9)
    # the tool never stops on the way (in particular not at the corners)
    speed = np.linalg.norm(s.qd / ROBOT.qd_max, axis=1)
    assert np.all(speed[1:-1] > 0)
    # across motion only happens within the arch below the clearance
    arch = DEFAULT_ARCH
    across = np.any(np.abs(s.qd[:, [0, 1, 3]]) > 1e-12, axis=1)
    low = min(arch, clearance - start[2]), min(arch, clearance - goal[2])
    assert np.all(z[across] >= clearance - max(low) - 1e-9)
    # joint limits, speeds and accelerations (scaled) hold
    assert np.all(ROBOT.within_limits(s.q))
    assert np.all(np.abs(s.qd) <= ROBOT.qd_max * sf * (1 + 1e-9))
    assert np.all(np.abs(s.qdd) <= ROBOT.qdd_max * af * (1 + 1e-9))


def test_corners_are_cut_by_overlapping_phases():
    q0 = ROBOT.ik([0.4, -0.2, 0.15, 0.0])
    goal = np.array([0.3, 0.3, 0.15, 0.5])
    traj = jump_move(ROBOT, q0, goal, clearance_z=0.30, arch=0.04)
    s = dense(traj)
    vertical = np.abs(s.qd[:, 2]) > 1e-12
    across = np.any(np.abs(s.qd[:, [0, 1, 3]]) > 1e-12, axis=1)
    both = vertical & across
    assert both.any()
    # the overlap starts 40 mm below the top, during the rise, and ends 40 mm down the descent
    first, last = np.flatnonzero(across)[[0, -1]]
    assert s.pose[first, 2] == pytest.approx(0.26, abs=1e-3)
    assert s.pose[last, 2] == pytest.approx(0.26, abs=1e-3)
    # the pure vertical phases really are vertical: x, y constant while only d3 moves
    only_up = vertical & ~across & (s.t < s.t[first])
    np.testing.assert_allclose(s.pose[only_up, :2] - s.pose[0, :2], 0.0, atol=1e-12)


def test_short_across_is_centred_on_the_top():
    q0 = ROBOT.ik([0.4, 0.0, 0.15, 0.0])
    goal = np.array([0.4, 0.002, 0.15, 0.0])
    traj = jump_move(ROBOT, q0, goal, clearance_z=0.30)
    s = dense(traj)
    speed = np.linalg.norm(s.qd / ROBOT.qd_max, axis=1)
    assert np.all(speed[1:-1] > 0)
    across = np.flatnonzero(np.any(np.abs(s.qd[:, [0, 1, 3]]) > 1e-12, axis=1))
    top_time = s.t[np.argmax(s.pose[:, 2])]
    assert s.t[across[0]] < top_time < s.t[across[-1]]


def test_no_rise_when_already_at_clearance():
    start = np.array([0.4, 0.0, 0.25, 0.0])
    traj = jump_move(ROBOT, ROBOT.ik(start), [0.3, 0.3, 0.15, 0.0], clearance_z=0.25, label=9)
    s = dense(traj)
    assert np.all(s.pose[:, 2] <= 0.25 + 1e-12)
    assert traj.segments[0].kind == "jump" and traj.segments[0].label == 9


def test_refusals():
    q0 = ROBOT.ik([0.4, 0.0, 0.2, 0.0])
    with pytest.raises(MotionArgumentError, match="below the start"):
        jump_move(ROBOT, q0, [0.3, 0.3, 0.15, 0.0], clearance_z=0.18)
    with pytest.raises(PlanningError, match="above the quill") as info:
        jump_move(ROBOT, q0, [0.3, 0.3, 0.15, 0.0], clearance_z=Z_HIGH + 0.01)
    assert info.value.joint == 2
    with pytest.raises(PlanningError, match="cannot be reached"):
        jump_move(ROBOT, q0, [0.7, 0.0, 0.15, 0.0], clearance_z=0.3)
    with pytest.raises(MotionArgumentError, match="finite"):
        jump_move(ROBOT, q0, [0.3, 0.3, 0.15, 0.0], clearance_z=float("nan"))
    with pytest.raises(MotionArgumentError, match="fraction"):
        jump_move(ROBOT, q0, [0.3, 0.3, 0.15, 0.0], clearance_z=0.3, speed_fraction=0)


def test_joint_space_acceleration_check_refuses_what_the_robot_cannot_do():
    """A gate motion planned for a robot with 4x the acceleration limits is refused for ROBOT."""
    from dataclasses import replace

    from scara_tui.engine.trajectory import Trajectory
    from scara_tui.engine.trajectory.checks import check_joint_accelerations
    brisk = replace(ROBOT, joints=tuple(replace(j, max_acceleration=4 * j.max_acceleration) for j in ROBOT.joints))
    q0 = ROBOT.ik([0.4, -0.2, 0.15, 0.0])
    fast = jump_move(brisk, q0, [0.3, 0.3, 0.15, 1.0], clearance_z=0.25, label="line 7")
    check_joint_accelerations(fast, what="jump move")              # fine for the robot it is for
    borrowed = Trajectory(ROBOT, fast.path, fast.segments)
    with pytest.raises(PlanningError, match="acceleration") as info:
        check_joint_accelerations(borrowed, what="jump move")
    err = info.value
    # it names the first moment the joint accelerates beyond its limit: before, all is within
    times = check_times(borrowed.duration, borrowed.path.breaks)
    before = borrowed.sample(times[times < err.time - 1e-9]).qdd
    assert np.all(np.abs(before) <= ROBOT.qdd_max * (1 + 1e-6))
    after = borrowed.sample([err.time + 1e-6]).qdd[0]
    assert err.joint is not None and abs(after[err.joint]) > ROBOT.qdd_max[err.joint]
    assert "line 7" in str(err) and f"t = {err.time:.3f} s" in str(err)
