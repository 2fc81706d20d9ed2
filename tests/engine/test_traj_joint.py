"""joint_move: synchronised trapezoids in joint space, checked against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.engine import PlanningError, load_robot
from scara_tui.engine.trajectory import MotionArgumentError, joint_move, joint_move_time

ROBOT = load_robot()
LOWER, UPPER = ROBOT.q_lower, ROBOT.q_upper


@st.composite
def joint_vectors(draw):
    return np.array([draw(st.floats(lo, hi)) for lo, hi in zip(LOWER, UPPER)])


fractions = st.floats(0.05, 1.0)


def min_time(distance: float, v: float, a: float) -> float:
    """Textbook rest-to-rest minimum time: triangle 2√(d/a) or trapezoid d/v + v/a."""
    d = abs(distance)
    return 2 * math.sqrt(d / a) if d < v * v / a else d / v + v / a


@settings(max_examples=120)
@given(joint_vectors(), joint_vectors(), fractions, fractions)
def test_joint_move_limits_timing_and_endpoints(q0, q1, sf, af):
    traj = joint_move(ROBOT, q0, q1, speed_fraction=sf, accel_fraction=af)
    v, a = ROBOT.qd_max * sf, ROBOT.qdd_max * af
    times = [min_time(d, vj, aj) for d, vj, aj in zip(q1 - q0, v, a)]
    # the slowest joint defines the time
    assert traj.duration == pytest.approx(max(times), rel=1e-12, abs=1e-15)
    assert traj.duration == pytest.approx(joint_move_time(ROBOT, q0, q1, speed_fraction=sf, accel_fraction=af))
    t = np.linspace(0.0, traj.duration, 2001)
    s = traj.sample(t)
    np.testing.assert_allclose(s.q[0], q0, atol=1e-12)
    np.testing.assert_allclose(s.q[-1], q1, atol=1e-12)
    np.testing.assert_allclose(traj.start_q(), q0, atol=1e-12)
    np.testing.assert_allclose(traj.end_q(), q1, atol=1e-12)
    np.testing.assert_allclose(s.qd[[0, -1]], 0.0, atol=1e-9)
    assert np.all(np.abs(s.qd) <= v * (1 + 1e-9))
    assert np.all(np.abs(s.qdd) <= a * (1 + 1e-9))
    # each joint moves monotonically towards its goal: no overshoot past the limits
    step = np.diff(s.q, axis=0) * np.sign(q1 - q0)
    assert np.all(step >= -1e-12)
    if traj.duration > 0:
        # velocity continuous: between samples it changes by at most a·dt
        dt = t[1] - t[0]
        assert np.all(np.abs(np.diff(s.qd, axis=0)) <= a * dt * (1 + 1e-6) + 1e-12)
        # q̇ is the derivative of q: the trapezoid rule integrates the piecewise-linear q̇ exactly
        # except in the steps holding one of the (at most 2 per joint) breaks of q̈, each off by
        # at most |Δq̈|·dt²/8 ≤ a·dt²/4
        integral = q0 + np.concatenate([np.zeros((1, 4)), np.cumsum((s.qd[1:] + s.qd[:-1]) / 2 * dt, axis=0)])
        np.testing.assert_allclose(integral, s.q, rtol=0, atol=a.max() * dt * dt / 2 + 1e-12)


@settings(max_examples=60)
@given(joint_vectors(), joint_vectors())
def test_joint_move_sample_pose_is_forward_kinematics(q0, q1):
    traj = joint_move(ROBOT, q0, q1)
    s = traj.sample(np.linspace(0, traj.duration, 101))
    fk = ROBOT.fk(s.q)
    np.testing.assert_allclose(s.pose[:, :3], fk[:, :3], atol=1e-12)
    np.testing.assert_allclose(np.cos(s.pose[:, 3] - fk[:, 3]), 1.0, atol=1e-12)
    np.testing.assert_allclose(s.pose[:, 3], s.q[:, 0] + s.q[:, 1] - s.q[:, 3], atol=1e-12)
    # pose_d is J·q̇ (compare with a finite difference of the pose)
    h = 1e-6
    tm = np.linspace(0.01, traj.duration - 0.01, 37) if traj.duration > 0.03 else np.array([traj.duration / 2])
    fd = (traj.sample(tm + h).pose - traj.sample(tm - h).pose) / (2 * h)
    # (near a break of q̈ the central difference is off by up to h·|Δq̈|)
    np.testing.assert_allclose(traj.sample(tm).pose_d, fd, atol=2 * h * ROBOT.qdd_max.max() + 1e-6)


def test_triangular_when_short_and_trapezoidal_when_long():
    q0 = ROBOT.home()
    short = q0 + np.array([0.01, 0, 0, 0])
    far = q0 + np.array([2.0, 0, 0, 0])
    v, a = ROBOT.qd_max[0], ROBOT.qdd_max[0]
    tr_short = joint_move(ROBOT, q0, short)
    assert tr_short.duration == pytest.approx(2 * math.sqrt(0.01 / a))
    assert np.abs(tr_short.sample(np.linspace(0, tr_short.duration, 501)).qd[:, 0]).max() < v
    tr_far = joint_move(ROBOT, q0, far)
    qd = tr_far.sample(np.linspace(0, tr_far.duration, 2001)).qd[:, 0]
    assert qd.max() == pytest.approx(v)
    assert tr_far.duration == pytest.approx(2.0 / v + v / a)


def test_other_joints_are_stretched_to_the_slowest():
    q0 = ROBOT.home()
    q1 = q0 + np.array([2.0, 0.1, 0.01, 0.2])
    traj = joint_move(ROBOT, q0, q1)
    s = traj.sample(np.linspace(0, traj.duration, 3001))
    for j in range(4):
        moving = np.flatnonzero(np.abs(s.qd[:, j]) > 1e-12)
        assert moving[0] <= 1 and moving[-1] >= len(s.t) - 2   # moves over the whole time


def test_zero_move_is_instant_and_still():
    q = ROBOT.home()
    traj = joint_move(ROBOT, q, q, label="L")
    assert traj.duration == 0.0
    s = traj.sample([0.0, 1.0])
    np.testing.assert_array_equal(s.q, [q, q])
    np.testing.assert_array_equal(s.qd, 0.0)
    assert traj.segments[0].label == "L"


@pytest.mark.parametrize("kwargs", [{"speed_fraction": 0.0}, {"speed_fraction": 1.5},
                                    {"accel_fraction": -0.1}, {"speed_fraction": float("nan")}])
def test_bad_fractions_are_refused(kwargs):
    with pytest.raises(MotionArgumentError, match="fraction"):
        joint_move(ROBOT, ROBOT.home(), ROBOT.home() + 0.1, **kwargs)


def test_bad_joint_vectors_are_refused():
    with pytest.raises(MotionArgumentError, match="non-finite"):
        joint_move(ROBOT, ROBOT.home(), [0.0, float("nan"), 0.0, 0.0])
    with pytest.raises(MotionArgumentError, match="4 values"):
        joint_move(ROBOT, ROBOT.home(), [0.0, 0.0])


def test_goal_outside_limits_names_the_joint():
    goal = ROBOT.home().copy()
    goal[0] = UPPER[0] + 0.1
    with pytest.raises(PlanningError, match=r"joint 1 \(θ1\)") as info:
        joint_move(ROBOT, ROBOT.home(), goal, label=7)
    assert info.value.joint == 0
    assert "(7)" in str(info.value) and "goal" in str(info.value)
