"""Trajectory values: sampling semantics, immutability, segments, concatenation, dwell."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.engine import PlanningError, ScaraError, load_robot
from scara_tui.engine.trajectory import (
    MotionArgumentError,
    Trajectory,
    concatenate,
    dwell,
    joint_move,
    jump_move,
    linear_path,
)

ROBOT = load_robot()
HOME = ROBOT.home()


def program():
    """A small mixed program: joint move, linear path, jump, dwell."""
    p = np.array([0.38, 0.05, 0.3, 0.4])
    m1 = joint_move(ROBOT, HOME, ROBOT.ik(p, q_ref=HOME), label=1)
    m2 = linear_path(ROBOT, [p, p + [0.05, -0.08, -0.02, 0.3], p + [0.1, 0.0, 0.0, 0.0]],
                     q_start=m1.end_q(), label=2)
    m3 = jump_move(ROBOT, m2.end_q(), [0.25, 0.35, 0.2, 0.0], clearance_z=0.33, label=3)
    m4 = dwell(m3.end_q(), 0.5, robot=ROBOT, label=4)
    return [m1, m2, m3, m4]


PARTS = program()
WHOLE = concatenate(PARTS)


def test_concatenation_shifts_times_and_keeps_each_motion():
    assert WHOLE.duration == pytest.approx(sum(p.duration for p in PARTS))
    assert [s.label for s in WHOLE.segments] == [1, 2, 3, 4]
    assert [s.kind for s in WHOLE.segments] == ["joint", "linear", "jump", "dwell"]
    offset = 0.0
    for i, part in enumerate(PARTS):
        seg = WHOLE.segments[i]
        assert seg.start == pytest.approx(offset) and seg.end == pytest.approx(offset + part.duration)
        t = np.linspace(0.0, part.duration, 57)[1:-1]
        mine, whole = part.sample(t), WHOLE.sample(t + offset)
        for name in ("q", "qd", "qdd", "pose", "pose_d", "pose_dd"):
            np.testing.assert_allclose(getattr(whole, name), getattr(mine, name), atol=1e-9, err_msg=name)
        assert np.all(whole.segment == i)
        offset += part.duration
    # then() is the same as concatenate
    chained = PARTS[0].then(PARTS[1]).then(PARTS[2]).then(PARTS[3])
    assert chained.duration == pytest.approx(WHOLE.duration)


def test_whole_program_is_continuous():
    t = np.arange(0.0, WHOLE.duration, 1e-3)
    s = WHOLE.sample(t)
    assert np.abs(np.diff(s.q, axis=0)).max(axis=0) @ (1 / ROBOT.qd_max) < 4 * 1e-3 * 1.01
    assert np.all(np.abs(np.diff(s.qd, axis=0)) <= ROBOT.qdd_max * 1e-3 * 1.05 + 1e-9)
    # pose roll is exactly θ1 + θ2 − θ4 (unwrapped, continuous)
    np.testing.assert_allclose(s.pose[:, 3], s.q[:, 0] + s.q[:, 1] - s.q[:, 3], atol=1e-12)
    np.testing.assert_allclose(ROBOT.fk(s.q)[:, :3], s.pose[:, :3], atol=1e-9)


def test_then_refuses_a_jump_in_the_joints():
    a = joint_move(ROBOT, HOME, HOME + [0.2, 0, 0, 0])
    b = joint_move(ROBOT, HOME + [0.2, 0.1, 0, 0], HOME)
    with pytest.raises(PlanningError, match=r"joint 2 jumps") as info:
        a.then(b)
    assert info.value.joint == 1
    assert info.value.time == pytest.approx(a.duration)
    assert f"t = {a.duration:.3f} s" in str(info.value)


def test_sample_vectorised_matches_one_at_a_time():
    t = np.array([0.0, 0.37, 1.1, 2.5, WHOLE.duration])
    batch = WHOLE.sample(t)
    for i, ti in enumerate(t):
        one = WHOLE.sample(ti)
        assert one.q.shape == (1, 4)
        np.testing.assert_allclose(one.q[0], batch.q[i], atol=1e-15)
        np.testing.assert_allclose(one.qdd[0], batch.qdd[i], atol=1e-12)
        assert one.segment[0] == batch.segment[i]


def test_times_outside_are_clipped_and_still():
    s = WHOLE.sample([-1.0, WHOLE.duration + 3.0])
    np.testing.assert_allclose(s.q[0], WHOLE.start_q(), atol=1e-15)
    np.testing.assert_allclose(s.q[1], WHOLE.end_q(), atol=1e-15)
    np.testing.assert_array_equal(s.qd, 0.0)
    np.testing.assert_array_equal(s.qdd, 0.0)
    np.testing.assert_array_equal(s.segment, [0, len(WHOLE.segments) - 1])
    np.testing.assert_array_equal(s.t, [-1.0, WHOLE.duration + 3.0])
    with pytest.raises(MotionArgumentError):
        WHOLE.sample([float("nan")])


def test_trajectories_are_immutable():
    with pytest.raises(AttributeError):
        WHOLE.duration = 3.0
    with pytest.raises(AttributeError):
        WHOLE._path = None
    with pytest.raises(ValueError):
        WHOLE.path.coef[0, 0, 0] = 1.0
    q = WHOLE.end_q()
    q[0] = 99.0                        # a copy: the trajectory is unchanged
    assert WHOLE.end_q()[0] != 99.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        WHOLE.segments[0].label = 5


@settings(max_examples=50)
@given(st.floats(0.0, 5.0))
def test_dwell_holds_still(duration):
    q = np.array([0.1, -0.5, 0.1, 1.0])
    traj = dwell(q, duration, robot=ROBOT, label="wait")
    assert traj.duration == duration
    s = traj.sample(np.linspace(0, duration, 11))
    np.testing.assert_array_equal(s.q, np.broadcast_to(q, (11, 4)))
    np.testing.assert_array_equal(s.qd, 0.0)
    np.testing.assert_array_equal(s.pose_d, 0.0)
    assert traj.segments == (traj.segments[0],) and traj.segments[0].kind == "dwell"


def test_dwell_refusals():
    with pytest.raises(MotionArgumentError, match="≥ 0"):
        dwell(HOME, -1.0, robot=ROBOT)
    with pytest.raises(MotionArgumentError, match="finite"):
        dwell([0, float("nan"), 0, 0], 1.0, robot=ROBOT)
    with pytest.raises(PlanningError, match="joint 3"):
        dwell([0.0, 1.0, 0.5, 0.0], 1.0, robot=ROBOT)


def test_errors_are_scara_errors():
    assert issubclass(MotionArgumentError, ScaraError)
    assert issubclass(MotionArgumentError, ValueError)
    with pytest.raises(MotionArgumentError):
        concatenate([])


def test_different_robot_is_refused():
    other = ROBOT.with_payload(2.0)
    a = joint_move(ROBOT, HOME, HOME + 0.1)
    b = joint_move(other, HOME + 0.1, HOME)
    with pytest.raises(PlanningError, match="different robot"):
        a.then(b)
    assert isinstance(a.then(joint_move(ROBOT, HOME + 0.1, HOME)), Trajectory)


LEFT = linear_path(ROBOT, [[0.3, -0.2, 0.25, 0.0], [0.35, 0.1, 0.2, 1.0]], hand="left")


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(-1.0, WHOLE.duration + 1.0), min_size=1, max_size=60), st.integers(1, 50))
def test_sample_joints_equals_sample_in_any_chunking(times, chunk):
    from scara_tui.engine.trajectory import base
    t = np.array(times + list(WHOLE.path.breaks))       # also exactly at every piece boundary
    full = WHOLE.sample(t)
    old, base.JOINT_CHUNK = base.JOINT_CHUNK, chunk
    try:
        joints = WHOLE.sample_joints(t)
        left = LEFT.sample_joints(np.linspace(0, LEFT.duration, 101))
    finally:
        base.JOINT_CHUNK = old
    for name in ("q", "qd", "qdd"):
        np.testing.assert_allclose(getattr(joints, name), getattr(full, name), rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(joints.segment, full.segment)
    expected = LEFT.sample(np.linspace(0, LEFT.duration, 101))
    np.testing.assert_allclose(left.q, expected.q, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(left.qdd, expected.qdd, rtol=1e-12, atol=1e-12)
    assert np.all(left.q[:, 1] < 0)                      # the left hand's joints


def test_sample_joints_refuses_bad_times():
    with pytest.raises(MotionArgumentError):
        WHOLE.sample_joints([0.0, float("nan")])
