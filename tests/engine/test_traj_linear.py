"""linear_path: straight lines in world coordinates with parabolic blends, through the robot."""

from __future__ import annotations

import math
import re
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from scara_tui.engine import PlanningError, load_robot
from scara_tui.engine.kinematics import wrap_angle
from scara_tui.engine.trajectory import SINGULARITY_THRESHOLD, MotionArgumentError, linear_path
from scara_tui.engine.trajectory.trapezoid import fastest_trapezoid

ROBOT = load_robot()


@st.composite
def safe_pose(draw):
    """A pose in a sector of the annulus whose chords avoid the dead zone and singularities.

    Radii 0.30-0.50 m at azimuths within ±40°: every chord stays ≥ 0.30·cos 40° = 0.23 m from
    the base (> inner reach 0.187 m) and inside 0.5 m (|sin θ2| > 0.9 there).
    """
    r = draw(st.floats(0.30, 0.50))
    phi = math.radians(draw(st.floats(-40.0, 40.0)))
    z = draw(st.floats(0.13, 0.34))
    roll = draw(st.floats(-math.pi, math.pi))
    return np.array([r * math.cos(phi), r * math.sin(phi), z, roll])


def distinct(poses):
    return all(np.linalg.norm(np.diff(poses[:, :3], axis=0), axis=1) > 1e-3)


via_lists = st.lists(safe_pose(), min_size=2, max_size=5).map(np.array)


@settings(max_examples=60, deadline=None)
@given(via_lists, st.floats(0.05, 0.5), st.floats(0.2, 3.0), st.sampled_from(["right", "left"]))
def test_linear_path_limits_continuity_and_round_trip(poses, speed, accel, hand):
    assume(distinct(poses))
    traj = linear_path(ROBOT, poses, hand=hand, speed=speed, accel=accel)
    t = np.linspace(0.0, traj.duration, 3001)
    s = traj.sample(t)
    dt = t[1] - t[0]
    # the tool's acceleration magnitude never exceeds the limit; its speed neither
    assert np.all(np.linalg.norm(s.pose_dd[:, :3], axis=1) <= accel * (1 + 1e-9))
    assert np.all(np.linalg.norm(s.pose_d[:, :3], axis=1) <= speed * (1 + 1e-9))
    # velocity continuous everywhere (changes at most a·dt between samples)
    assert np.all(np.linalg.norm(np.diff(s.pose_d[:, :3], axis=0), axis=1) <= accel * dt * (1 + 1e-6))
    # start and end at rest on the first and last pose
    np.testing.assert_allclose(s.pose_d[[0, -1]], 0.0, atol=1e-9)
    np.testing.assert_allclose(s.pose[0, :3], poses[0, :3], atol=1e-12)
    np.testing.assert_allclose(s.pose[-1, :3], poses[-1, :3], atol=1e-9)
    np.testing.assert_allclose(np.cos(s.pose[[0, -1], 3] - poses[[0, -1], 3]), 1.0, atol=1e-12)
    # forward kinematics of q_d gives the pose back; the hand is held; θ4 is continuous
    fk = ROBOT.fk(s.q)
    np.testing.assert_allclose(fk[:, :3], s.pose[:, :3], atol=1e-9)
    np.testing.assert_allclose(wrap_angle(fk[:, 3] - s.pose[:, 3]), 0.0, atol=1e-9)
    assert np.all(np.sign(s.q[:, 1]) == (1 if hand == "right" else -1))
    assert np.all(np.abs(np.diff(s.q, axis=0)) <= np.abs(s.qd).max(axis=0) * dt * 1.01 + 1e-9)
    assert np.all(ROBOT.within_limits(s.q))


@settings(max_examples=40, deadline=None)
@given(via_lists, st.floats(0.05, 0.5), st.floats(0.2, 3.0))
def test_joint_rates_are_derivatives_of_the_joint_path(poses, speed, accel):
    assume(distinct(poses))
    traj = linear_path(ROBOT, poses, speed=speed, accel=accel)
    h = 1e-5
    t = np.linspace(h, traj.duration - h, 400)
    q_minus, q_mid, q_plus = (traj.sample(t + d) for d in (-h, 0.0, h))
    fd_qd = (q_plus.q - q_minus.q) / (2 * h)
    qdd_scale = np.abs(q_mid.qdd).max(axis=0) + 1e-9
    breaks = traj.path.breaks
    away = np.min(np.abs(t[:, None] - breaks[None, :]), axis=1) > 2 * h
    np.testing.assert_allclose(q_mid.qd[away], fd_qd[away], atol=1e-6 + 1e-6 * qdd_scale.max())
    # within h of a blend boundary q̈ jumps: the central difference is off by up to h·max|q̈|
    np.testing.assert_allclose(q_mid.qd, fd_qd, atol=1e-6 + 2 * h * qdd_scale.max())
    # q̈ against a difference of q̇, away from the blend boundaries where q̈ jumps
    fd_qdd = (q_plus.qd - q_minus.qd) / (2 * h)
    np.testing.assert_allclose(q_mid.qdd[away], fd_qdd[away], atol=1e-4 * (1 + qdd_scale.max()))
    # and J q̇ = ẋ, J q̈ + J̇ q̇ = ẍ
    jac = ROBOT.jacobian(q_mid.q)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", jac, q_mid.qd), q_mid.pose_d, atol=1e-12)
    jd = ROBOT.jacobian_dot(q_mid.q, q_mid.qd)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", jac, q_mid.qdd) + np.einsum("nij,nj->ni", jd, q_mid.qd),
                               q_mid.pose_dd, atol=1e-9)


def assert_straight_between_vias(traj, poses) -> int:
    """Every sample outside the blends lies on a segment between consecutive via points;
    returns how many samples were straight."""
    t = np.linspace(0.0, traj.duration, 2001)
    s = traj.sample(t)
    xyz = ROBOT.fk(s.q)[:, :3]               # where the robot's joints really put the tool
    straight = np.linalg.norm(s.pose_dd[:, :3], axis=1) < 1e-12
    on_some_line = np.zeros(len(t), bool)
    for k in range(len(poses) - 1):
        a, b = poses[k, :3], poses[k + 1, :3]
        d = b - a
        u = (xyz - a) @ d / (d @ d)
        dist = np.linalg.norm(a + np.clip(u, 0, 1)[:, None] * d - xyz, axis=1)
        on_some_line |= dist < 1e-9
    assert np.all(on_some_line[straight])
    return int(straight.sum())


@settings(max_examples=40, deadline=None)
@given(via_lists, st.floats(0.05, 0.5), st.floats(0.2, 3.0))
def test_straight_portions_are_on_the_lines_between_via_points(poses, speed, accel):
    assume(distinct(poses))
    assert_straight_between_vias(linear_path(ROBOT, poses, speed=speed, accel=accel), poses)


def test_a_zigzag_has_straight_portions_on_its_lines():
    poses = np.array([[0.35, -0.15, 0.3, 0.0], [0.45, -0.05, 0.3, 0.0],
                      [0.35, 0.05, 0.2, 0.5], [0.45, 0.15, 0.3, 0.0]])
    traj = linear_path(ROBOT, poses, speed=0.2, accel=2.0)
    assert assert_straight_between_vias(traj, poses) > 1000
    # the blends round the corners: the tool passes near, not through, the inner via points
    xyz = traj.sample(np.linspace(0, traj.duration, 4001)).pose[:, :3]
    for k in (1, 2):
        gap = np.linalg.norm(xyz - poses[k, :3], axis=1).min()
        assert 1e-4 < gap < 0.02


def test_two_point_move_is_a_trapezoid_along_the_line():
    p0 = np.array([0.35, -0.1, 0.3, 0.0])
    p1 = np.array([0.45, 0.2, 0.2, 0.0])
    length = np.linalg.norm(p1[:3] - p0[:3])
    traj = linear_path(ROBOT, [p0, p1], speed=0.2, accel=1.0)
    assert traj.duration == pytest.approx(length / 0.2 + 0.2 / 1.0)
    s = traj.sample(np.linspace(0, traj.duration, 1001))
    assert np.linalg.norm(s.pose_d[:, :3], axis=1).max() == pytest.approx(0.2)


def test_roll_goes_the_short_way_and_theta4_stays_continuous():
    p0 = np.array([0.4, 0.0, 0.3, math.radians(170)])
    p1 = np.array([0.4, 0.05, 0.3, math.radians(-170)])
    traj = linear_path(ROBOT, [p0, p1], speed=0.1, accel=1.0)
    s = traj.sample(np.linspace(0, traj.duration, 500))
    turned = s.pose[-1, 3] - s.pose[0, 3]
    assert turned == pytest.approx(math.radians(20), abs=1e-9)
    assert np.abs(np.diff(s.q[:, 3])).max() < 0.01


def test_roll_only_move_takes_the_roll_limits():
    p0 = np.array([0.4, 0.0, 0.3, 0.0])
    p1 = np.array([0.4, 0.0, 0.3, 1.0])
    traj = linear_path(ROBOT, [p0, p1], roll_speed=2.0, roll_accel=4.0)
    assert traj.duration == pytest.approx(1.0 / 2.0 + 2.0 / 4.0)   # trapezoid in roll
    s = traj.sample(np.linspace(0, traj.duration, 200))
    np.testing.assert_allclose(s.pose[:, :3], np.broadcast_to(p0[:3], (200, 3)), atol=1e-15)
    np.testing.assert_allclose(s.qd[:, :3], 0.0, atol=1e-12)


def test_q_start_fixes_the_turn_of_theta4():
    q_start = np.array([0.2, 1.2, 0.05, 1.0 - 2 * math.pi])      # θ4 one turn down
    p0 = ROBOT.fk(q_start)
    p1 = p0 + np.array([0.05, 0.02, -0.03, 0.2])
    traj = linear_path(ROBOT, [p0, p1], q_start=q_start)
    np.testing.assert_allclose(traj.start_q(), q_start, atol=1e-12)
    np.testing.assert_allclose(traj.end_q()[3], q_start[3] + (traj.end_q()[0] + traj.end_q()[1]
                                                             - q_start[0] - q_start[1]) - 0.2, atol=1e-9)


def test_durations_and_labels_per_segment():
    poses = np.array([[0.35, -0.15, 0.3, 0.0], [0.45, -0.05, 0.3, 0.0],
                      [0.45, 0.10, 0.25, 0.3], [0.35, 0.15, 0.3, 0.0]])
    traj = linear_path(ROBOT, poses, durations=[1.0, 1.5, 1.0], accel=2.0, label=["a", "b", "c"])
    assert traj.duration == pytest.approx(3.5)
    assert [seg.label for seg in traj.segments] == ["a", "b", "c"]
    np.testing.assert_allclose([seg.start for seg in traj.segments], [0.0, 1.0, 2.5])
    s = traj.sample([0.5, 1.2, 3.0])
    np.testing.assert_array_equal(s.segment, [0, 1, 2])
    # K labels: the first one (the start pose's) is dropped
    traj2 = linear_path(ROBOT, poses, durations=[1.0, 1.5, 1.0], accel=2.0, label=[0, 1, 2, 3])
    assert [seg.label for seg in traj2.segments] == [1, 2, 3]


def test_durations_too_short_are_refused():
    poses = [[0.35, -0.15, 0.3, 0.0], [0.45, 0.15, 0.3, 0.0]]
    with pytest.raises(MotionArgumentError, match="too short"):
        linear_path(ROBOT, poses, durations=[0.1], accel=1.0)


# ------------------------------------------------------------------------- refusals
def test_refuses_a_path_through_the_stretched_out_singularity():
    p0 = np.array([0.40, 0.0, 0.3, 0.0])
    p1 = np.array([0.62, 0.0, 0.3, 0.0])      # beyond reach: passes |sin θ2| → 0 first
    with pytest.raises(PlanningError, match="singularity") as info:
        linear_path(ROBOT, [p0, p1], speed=0.02, label="line 4")
    err = info.value
    assert err.joint == 1 and err.time is not None and 0 < err.time
    assert "line 4" in str(err) and "mm" in str(err) and f"t = {err.time:.3f} s" in str(err)
    # the reported time is where the measure crosses the threshold: just before, it is above
    ok = linear_path(ROBOT, [p0, p0 + (p1 - p0) * 0.5], speed=0.02)
    assert np.all(ROBOT.singularity_measure(ok.sample(np.linspace(0, ok.duration, 200)).q)
                  >= SINGULARITY_THRESHOLD)
    # faster, the joint rates and accelerations blow up before the threshold is reached: both
    # the first limit passed and the singularity are named
    with pytest.raises(PlanningError, match=r"joint 2 \(θ2\) (speed|acceleration) .* later, .* singularity") as info:
        linear_path(ROBOT, [p0, p1], speed=0.1)
    assert info.value.joint == 1


def test_refuses_a_path_into_the_inner_dead_zone():
    p0 = np.array([0.15, 0.26, 0.3, 0.0])
    p1 = np.array([0.15, -0.26, 0.3, 0.0])    # the chord passes 0.15 m from the base
    with pytest.raises(PlanningError, match=r"joint 2 \(θ2\).*outside its limits") as info:
        linear_path(ROBOT, [p0, p1])
    assert info.value.joint == 1
    # where the message says, θ2 has just reached its limit (the path is a 0.25 m/s trapezoid)
    profile = fastest_trapezoid(0.52, 0.25, 1.0)
    assert 0 < info.value.time < profile.duration / 2
    y = 0.26 - profile.distance_at(info.value.time)
    q, _ = ROBOT.ik_mask([0.15, y, 0.3, 0.0], "right")
    assert q[1] == pytest.approx(ROBOT.q_upper[1], abs=math.radians(0.5))


def test_refusal_names_the_segment_label():
    poses = [[0.4, 0.0, 0.3, 0.0], [0.45, 0.0, 0.3, 0.0], [0.45, 0.0, 0.05, 0.0]]
    with pytest.raises(PlanningError, match=r"linear move \(line 12\)"):
        linear_path(ROBOT, poses, label=["line 11", "line 12"])


def test_refuses_a_path_below_the_stroke():
    with pytest.raises(PlanningError, match="stroke") as info:
        linear_path(ROBOT, [[0.4, 0.0, 0.3, 0.0], [0.4, 0.0, 0.05, 0.0]])
    assert info.value.joint == 2


def test_refuses_joint_speed_over_the_limit():
    # within the quill's acceleration limit, but the stroke is long enough to pass its speed limit
    accel = 0.99 * ROBOT.qdd_max[2]
    with pytest.raises(PlanningError, match=r"joint 3 \(d3\) speed") as info:
        linear_path(ROBOT, [[0.4, 0.0, 0.35, 0.0], [0.4, 0.0, 0.12, 0.0]], speed=2.0, accel=accel)
    assert info.value.joint == 2


def relaxed(factor):
    """The robot with every joint's speed and acceleration limit multiplied by ``factor``."""
    return replace(ROBOT, joints=tuple(replace(j, max_velocity=j.max_velocity * factor,
                                               max_acceleration=j.max_acceleration * factor)
                                       for j in ROBOT.joints))


#: ROBOT's default roll limits, given explicitly so that a relaxed robot plans the same path
ROLL = {"roll_speed": 0.5 * ROBOT.qd_max[3], "roll_accel": 0.5 * ROBOT.qdd_max[3]}


def reported_acceleration(message):
    """The acceleration (SI) quoted in a refusal: '... acceleration 8185.1°/s² exceeds ...'."""
    match = re.search(r"acceleration ([0-9.]+) ?(°|mm)/s² exceeds", message)
    value = float(match.group(1))
    return value / 1000.0 if match.group(2) == "mm" else math.radians(value)


def test_refuses_joint_acceleration_over_the_limit():
    """SPEEDS 500 / ACCELS 50000 / GO XY(350,0,200,0) / MOVE XY(350,60,200,0): θ1 needs ~7x its limit."""
    poses = [[0.35, 0.0, 0.2, 0.0], [0.35, 0.06, 0.2, 0.0]]
    with pytest.raises(PlanningError, match=r"joint 1 \(θ1\) acceleration") as info:
        linear_path(ROBOT, poses, speed=0.5, accel=50.0, label="line 4", **ROLL)
    err = info.value
    message = str(err)
    assert err.joint == 0 and err.time is not None and f"t = {err.time:.3f} s" in message
    assert "line 4" in message and "x=350.0 mm" in message and "ACCELS" in message
    # the same path planned for a robot with looser limits: its q̈ there is what was reported
    loose = linear_path(relaxed(100.0), poses, speed=0.5, accel=50.0, **ROLL)
    qdd = loose.sample([err.time]).qdd[0]
    assert abs(qdd[0]) > ROBOT.qdd_max[0]
    assert reported_acceleration(message) == pytest.approx(abs(qdd[0]), rel=1e-3)
    # ... and it is the derivative of the joint rates (q̈ = J⁻¹(ẍ − J̇q̇) is not a formula slip)
    h = 1e-6
    rates = loose.sample([err.time + h, err.time + 2 * h]).qd
    assert (rates[1, 0] - rates[0, 0]) / h == pytest.approx(qdd[0], rel=1e-3)
    # gentler, the same line plans
    assert linear_path(ROBOT, poses, speed=0.5, accel=3.0).duration > 0


def test_acceleration_refusal_names_the_cause_and_its_advice_works():
    # a fast line passing the base: the arm's turning (J̇q̇, from the speed) needs the acceleration
    line = [[0.2, -0.45, 0.2, 0.0], [0.2, 0.45, 0.2, 0.0]]
    with pytest.raises(PlanningError, match="acceleration") as info:
        linear_path(ROBOT, line, speed=1.2, accel=5.0, **ROLL)
    assert "tool's speed" in str(info.value) and "SPEEDS" in str(info.value)
    with pytest.raises(PlanningError, match="tool's speed"):       # a gentler start does not help
        linear_path(ROBOT, line, speed=1.2, accel=5.0 / 4, **ROLL)
    assert linear_path(ROBOT, line, speed=0.7, accel=5.0, **ROLL).duration > 0   # a lower speed does
    # the same line accelerating harder: now the tool's acceleration is the cause
    with pytest.raises(PlanningError, match="tool's acceleration") as info:
        linear_path(ROBOT, line, speed=1.2, accel=8.0, **ROLL)
    assert "ACCELS" in str(info.value)
    with pytest.raises(PlanningError, match="tool's acceleration"):   # a lower speed does not help
        linear_path(ROBOT, line, speed=0.7, accel=8.0, **ROLL)
    # at the start of a hard-accelerating line the rates are zero: it is the tool's acceleration
    with pytest.raises(PlanningError, match="acceleration") as info:
        linear_path(ROBOT, [[0.35, 0.0, 0.2, 0.0], [0.35, 0.06, 0.2, 0.0]], speed=0.5, accel=50.0)
    assert "tool's acceleration" in str(info.value)
    # a roll too brisk for joint 4
    p0 = np.array([0.4, 0.0, 0.3, 0.0])
    with pytest.raises(PlanningError, match=r"joint 4 \(θ4\) acceleration") as info:
        linear_path(ROBOT, [p0, p0 + [0, 0, 0, 3.0]], roll_accel=10 * ROBOT.qdd_max[3])
    assert info.value.joint == 3 and info.value.time == pytest.approx(0.0)


@settings(max_examples=50, deadline=None)
@given(via_lists, st.floats(0.05, 1.5), st.floats(0.5, 30.0))
def test_planned_paths_respect_the_joint_acceleration_limits(poses, speed, accel):
    assume(distinct(poses))
    try:
        traj = linear_path(ROBOT, poses, speed=speed, accel=accel, **ROLL)
    except PlanningError as err:
        if "acceleration" not in str(err):
            return
        # a refusal for acceleration is real: the looser robot's q̈ there is over the limit
        loose = linear_path(relaxed(1000.0), poses, speed=speed, accel=accel, **ROLL)
        qdd = loose.sample([err.time]).qdd[0]
        assert abs(qdd[err.joint]) > ROBOT.qdd_max[err.joint]
        return
    s = traj.sample(np.linspace(0.0, traj.duration, 4001))
    # the check samples every millisecond: allow for a peak between two of its samples
    assert np.all(np.abs(s.qdd) <= ROBOT.qdd_max * 1.01)


def test_refuses_a_hand_flip_and_a_wrong_start():
    q_left = ROBOT.ik([0.4, 0.1, 0.3, 0.0], "left")
    p0 = ROBOT.fk(q_left)
    with pytest.raises(PlanningError, match="hand") as info:
        linear_path(ROBOT, [p0, p0 + [0.05, 0, 0, 0]], q_start=q_left, hand="right")
    assert info.value.joint == 1
    with pytest.raises(MotionArgumentError, match="not at the first pose"):
        linear_path(ROBOT, [p0 + [0.01, 0, 0, 0], p0], q_start=q_left, hand="left")


@pytest.mark.parametrize("poses,kwargs,match", [
    ([[0.4, 0.0, 0.3, 0.0]], {}, "at least 2 poses"),
    ([[0.4, 0.0, 0.3, 0.0], [0.4, float("nan"), 0.3, 0.0]], {}, "non-finite"),
    ([[0.4, 0.0, 0.3, 0.0], [0.45, 0.0, 0.3, 0.0]], {"speed": 0.0}, "speed must be a positive"),
    ([[0.4, 0.0, 0.3, 0.0], [0.45, 0.0, 0.3, 0.0]], {"accel": -1.0}, "accel must be a positive"),
    ([[0.4, 0.0, 0.3, 0.0], [0.45, 0.0, 0.3, 0.0]], {"hand": "up"}, "hand"),
    ([[0.4, 0.0, 0.3], [0.45, 0.0, 0.3]], {}, "shape"),
])
def test_bad_arguments_have_clear_messages(poses, kwargs, match):
    with pytest.raises(MotionArgumentError, match=match):
        linear_path(ROBOT, poses, **kwargs)


def test_repeated_poses_make_no_segment():
    p0 = [0.4, 0.0, 0.3, 0.0]
    p1 = [0.45, 0.05, 0.3, 0.0]
    traj = linear_path(ROBOT, [p0, p0, p1, p1])
    ref = linear_path(ROBOT, [p0, p1])
    assert traj.duration == pytest.approx(ref.duration)
    still = linear_path(ROBOT, [p0, p0])
    assert still.duration == 0.0
