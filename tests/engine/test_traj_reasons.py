"""Every refusal of a planner says why in ``PlanningError.reason`` (a fixed vocabulary)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from scara_tui.engine import PlanningError, load_robot
from scara_tui.engine.errors import PLANNING_REASONS
from scara_tui.engine.trajectory import MotionArgumentError, Trajectory, dwell, joint_move, jump_move, linear_path
from scara_tui.engine.trajectory.checks import check_joint_accelerations

ROBOT = load_robot()
HOME = ROBOT.home()
LEFT = ROBOT.ik([0.4, 0.1, 0.3, 0.0], "left")
#: ROBOT with joint 1 free to turn all the way round (so a straight line can wrap θ1).
FREE_THETA1 = replace(ROBOT, joints=(replace(ROBOT.joints[0], lower=-2 * math.pi, upper=2 * math.pi),)
                      + ROBOT.joints[1:])


def behind_the_base() -> list[np.ndarray]:
    """A short right-handed line across θ1 = 180° (tangent to the circle it lies on)."""
    pose = ROBOT.fk([math.pi, 1.0, 0.1, 0.0])
    tangent = np.array([-pose[1], pose[0]]) / math.hypot(pose[0], pose[1]) * 0.05
    a, b = pose.copy(), pose.copy()
    a[:2] += tangent
    b[:2] -= tangent
    return [a, b]


def refusal(plan) -> PlanningError:
    with pytest.raises(PlanningError) as info:
        plan()
    return info.value


def brisk_jump() -> Trajectory:
    """A gate motion planned for 4x the acceleration limits, claimed for ROBOT."""
    brisk = replace(ROBOT, joints=tuple(replace(j, max_acceleration=4 * j.max_acceleration) for j in ROBOT.joints))
    fast = jump_move(brisk, ROBOT.ik([0.4, -0.2, 0.15, 0.0]), [0.3, 0.3, 0.15, 1.0], clearance_z=0.25)
    return Trajectory(ROBOT, fast.path, fast.segments)


#: reason -> (a motion refused for it, the joint at fault)
CASES = {
    "workspace": (lambda: jump_move(ROBOT, ROBOT.ik([0.4, 0.0, 0.2, 0.0]), [0.7, 0.0, 0.15, 0.0],
                                    clearance_z=0.3), None),
    "stroke": (lambda: linear_path(ROBOT, [[0.4, 0.0, 0.3, 0.0], [0.4, 0.0, 0.05, 0.0]]), 2),
    "joint_limit": (lambda: joint_move(ROBOT, HOME, HOME + [3.0, 0, 0, 0]), 0),
    "singularity": (lambda: linear_path(ROBOT, [[0.598, -0.03, 0.2, 0.0], [0.59995, 0.0, 0.2, 0.0],
                                                [0.598, 0.03, 0.2, 0.0]], speed=0.02), 1),
    "hand_change": (lambda: linear_path(ROBOT, [ROBOT.fk(LEFT), [0.45, 0.1, 0.3, 0.0]], q_start=LEFT, hand="right"), 1),
    "theta1_wrap": (lambda: linear_path(FREE_THETA1, behind_the_base(), speed=0.05, accel=0.5), 0),
    "joint_speed": (lambda: linear_path(ROBOT, [[0.4, 0.0, 0.35, 0.0], [0.4, 0.0, 0.12, 0.0]], speed=2.0,
                                        accel=0.99 * ROBOT.qdd_max[2]), 2),
    "joint_accel": (lambda: linear_path(ROBOT, [[0.35, 0.0, 0.2, 0.0], [0.35, 0.06, 0.2, 0.0]], speed=0.5,
                                        accel=50.0), 0),
    "arm_turning_accel": (lambda: linear_path(ROBOT, [[0.2, -0.45, 0.2, 0.0], [0.2, 0.45, 0.2, 0.0]], speed=1.2,
                                              accel=5.0, roll_speed=0.5 * ROBOT.qd_max[3],
                                              roll_accel=0.5 * ROBOT.qdd_max[3]), None),
    "discontinuity": (lambda: joint_move(ROBOT, HOME, HOME + [0.2, 0, 0, 0]).then(
        joint_move(ROBOT, HOME + [0.2, 0.1, 0, 0], HOME)), 1),
    "robot_mismatch": (lambda: joint_move(ROBOT, HOME, HOME + 0.1).then(
        joint_move(ROBOT.with_payload(2.0), HOME + 0.1, HOME)), None),
    "argument": (lambda: dwell(HOME, -1.0, robot=ROBOT), None),
}


def test_every_reason_has_a_case():
    assert set(CASES) == set(PLANNING_REASONS)


@pytest.mark.parametrize("reason", sorted(CASES))
def test_each_refusal_carries_its_reason(reason):
    plan, joint = CASES[reason]
    err = refusal(plan)
    assert err.reason == reason, str(err)
    assert err.cause is None
    if joint is not None:
        assert err.joint == joint


def test_other_raise_sites_carry_their_reasons():
    q0 = ROBOT.ik([0.4, 0.0, 0.2, 0.0])
    assert refusal(lambda: jump_move(ROBOT, q0, [0.4, 0.0, 0.05, 0.0], clearance_z=0.3)).reason == "stroke"
    assert refusal(lambda: jump_move(ROBOT, q0, [0.3, 0.3, 0.15, 0.0], clearance_z=1.0)).reason == "stroke"
    assert refusal(lambda: linear_path(ROBOT, [[0.7, 0, 0.2, 0], [0.65, 0, 0.2, 0]])).reason == "workspace"
    assert refusal(lambda: dwell([0.0, 1.0, 0.5, 0.0], 1.0, robot=ROBOT)).reason == "joint_limit"
    inner = refusal(lambda: linear_path(ROBOT, [[0.15, 0.26, 0.3, 0.0], [0.15, -0.26, 0.3, 0.0]]))
    assert (inner.reason, inner.joint) == ("joint_limit", 1)
    jump = refusal(lambda: check_joint_accelerations(brisk_jump(), what="jump move"))
    assert jump.reason == "joint_accel"
    tool = refusal(lambda: linear_path(ROBOT, [[0.2, -0.45, 0.2, 0.0], [0.2, 0.45, 0.2, 0.0]], speed=1.2, accel=8.0,
                                       roll_speed=0.5 * ROBOT.qd_max[3], roll_accel=0.5 * ROBOT.qdd_max[3]))
    assert tool.reason == "joint_accel" and "tool's acceleration" in str(tool)


def test_a_rate_that_blows_up_before_a_singularity_names_it_as_the_cause():
    err = refusal(lambda: linear_path(ROBOT, [[0.40, 0.0, 0.3, 0.0], [0.62, 0.0, 0.3, 0.0]], speed=0.1))
    assert err.reason in ("joint_speed", "joint_accel", "arm_turning_accel")
    assert err.cause == "singularity" and "later" in str(err)


def test_bad_arguments_are_reason_argument():
    err = refusal(lambda: linear_path(ROBOT, [[0.4, 0.0, 0.3, 0.0]]))
    assert isinstance(err, MotionArgumentError) and err.reason == "argument"


def test_the_vocabulary_is_fixed():
    with pytest.raises(ValueError, match="unknown planning reason"):
        PlanningError("somewhere", reason="too far")
    with pytest.raises(ValueError, match="unknown planning reason"):
        PlanningError("somewhere", reason="joint_speed", cause="bad luck")
