"""Forward and inverse kinematics, Jacobian: round trips and closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.engine import UnreachableError, load_robot
from scara_tui.engine.kinematics import dh_matrix, pose_from_matrix, wrap_angle

ROBOT = load_robot()


def joint_configs(hand: str | None = None, margin: float = 1e-3):
    """Configurations strictly inside the limits (θ2 of the given hand, away from 0)."""
    lo, hi = ROBOT.q_lower + margin, ROBOT.q_upper - margin
    t2 = {
        None: st.floats(lo[1], hi[1]).filter(lambda v: abs(math.sin(v)) > 0.02),
        "right": st.floats(0.05, hi[1]),
        "left": st.floats(lo[1], -0.05),
    }[hand]
    return st.tuples(st.floats(lo[0], hi[0]), t2, st.floats(lo[2], hi[2]),
                     st.floats(lo[3], hi[3])).map(np.array)


@settings(max_examples=200, deadline=None)
@given(joint_configs())
def test_dh_product_equals_closed_form(q):
    frame = ROBOT.fk_matrix(q)
    np.testing.assert_allclose(pose_from_matrix(frame)[:3], ROBOT.fk(q)[:3], atol=1e-12)
    assert math.isclose(wrap_angle(pose_from_matrix(frame)[3] - ROBOT.fk(q)[3]), 0.0, abs_tol=1e-12)
    # the tool frame points down and is a proper rotation
    np.testing.assert_allclose(frame[:3, 2], [0, 0, -1], atol=1e-12)
    np.testing.assert_allclose(frame[:3, :3] @ frame[:3, :3].T, np.eye(3), atol=1e-12)
    assert np.linalg.det(frame[:3, :3]) == pytest.approx(1.0)


def test_dh_matrix_matches_textbook_definition():
    theta, alpha, a, d = 0.3, 0.7, 0.2, 0.1
    rz = np.array([[math.cos(theta), -math.sin(theta), 0, 0], [math.sin(theta), math.cos(theta), 0, 0],
                   [0, 0, 1, 0], [0, 0, 0, 1]])
    tz = np.eye(4); tz[2, 3] = d
    tx = np.eye(4); tx[0, 3] = a
    rx = np.array([[1, 0, 0, 0], [0, math.cos(alpha), -math.sin(alpha), 0],
                   [0, math.sin(alpha), math.cos(alpha), 0], [0, 0, 0, 1]])
    np.testing.assert_allclose(dh_matrix(theta, alpha, a, d), rz @ tz @ tx @ rx, atol=1e-15)


@pytest.mark.parametrize("hand", ["right", "left"])
@settings(max_examples=200, deadline=None)
@given(data=st.data())
def test_ik_fk_round_trip_both_hands(hand, data):
    q = data.draw(joint_configs(hand))
    pose = ROBOT.fk(q)
    q_back = ROBOT.ik(pose, hand=hand, q_ref=q)
    np.testing.assert_allclose(q_back, q, atol=1e-9)
    np.testing.assert_allclose(ROBOT.fk(q_back), pose, atol=1e-9)
    assert ROBOT.hand_of(q_back) == hand


def test_ik_is_vectorised_and_matches_single_calls():
    rng = np.random.default_rng(1)
    q = rng.uniform(ROBOT.q_lower * 0.9, ROBOT.q_upper * 0.9, size=(50, 4))
    q[:, 1] = np.abs(q[:, 1]) + 0.1
    poses = ROBOT.fk(q)
    batch = ROBOT.ik(poses, hand="right", q_ref=q)
    single = np.array([ROBOT.ik(p, hand="right", q_ref=r) for p, r in zip(poses, q)])
    np.testing.assert_allclose(batch, single, atol=1e-12)
    assert ROBOT.fk(q).shape == (50, 4) and ROBOT.jacobian(q).shape == (50, 4, 4)


def test_the_seed_prismatic_sign_convention():
    """Our d3 is the downward stroke: z = d1 - d3 - d4 (seed eq. 4.c with the tool length)."""
    q = ROBOT.home().copy()
    z0 = ROBOT.fk(q)[2]
    q[2] += 0.1
    assert ROBOT.fk(q)[2] == pytest.approx(z0 - 0.1)
    assert z0 == pytest.approx(ROBOT.base_height - ROBOT.tool_length)


def test_roll_convention_seed_4d():
    q = np.array([0.2, 0.5, 0.05, 0.1])
    assert ROBOT.fk(q)[3] == pytest.approx(0.2 + 0.5 - 0.1)


def test_roll_unwraps_to_nearest_equivalent_within_limits():
    q = np.array([0.1, 1.0, 0.02, 2 * math.pi - 0.5])  # a full turn away from the wrapped value
    pose = ROBOT.fk(q)
    near = ROBOT.ik(pose, q_ref=q)
    assert near[3] == pytest.approx(q[3])
    default = ROBOT.ik(pose)
    assert abs(default[3]) <= math.pi + 1e-9


@pytest.mark.parametrize(
    "pose, reason, joint",
    [
        ((0.7, 0.0, 0.2, 0.0), "outer_reach", None),
        ((0.02, 0.0, 0.2, 0.0), "inner_dead_zone", None),
        ((0.4, 0.1, 0.50, 0.0), "stroke", 2),
        ((0.4, 0.1, 0.01, 0.0), "stroke", 2),
        ((-0.45, -0.05, 0.2, 0.0), "joint_limit", 0),   # behind the robot: θ1 beyond ±132°
        ((0.10, 0.0, 0.2, 0.0), "joint_limit", 1),      # closer than joint 2's limit allows
    ],
)
def test_unreachable_poses_say_why(pose, reason, joint):
    with pytest.raises(UnreachableError) as info:
        ROBOT.ik(np.array(pose))
    assert info.value.reason == reason
    assert info.value.joint == joint
    assert "mm" in str(info.value)


def test_unreachable_in_batch_names_the_index():
    poses = np.array([[0.4, 0.1, 0.2, 0.0], [0.9, 0.0, 0.2, 0.0]])
    with pytest.raises(UnreachableError) as info:
        ROBOT.ik(poses)
    assert info.value.index == 1


def test_ik_mask_never_raises_and_codes_each_pose():
    poses = np.array([[0.4, 0.1, 0.2, 0.0], [0.9, 0.0, 0.2, 0.0], [0.4, 0.1, 0.9, 0.0]])
    _, codes = ROBOT.ik_mask(poses)
    assert codes.tolist() == [0, 1, 3]


@settings(max_examples=150, deadline=None)
@given(joint_configs(), st.lists(st.floats(-1, 1), min_size=4, max_size=4).map(np.array))
def test_jacobian_matches_finite_differences(q, direction):
    h = 1e-6
    numeric = (ROBOT.fk(q + h * direction) - ROBOT.fk(q - h * direction)) / (2 * h)
    numeric[3] = wrap_angle(numeric[3] * 2 * h) / (2 * h)
    np.testing.assert_allclose(ROBOT.jacobian(q) @ direction, numeric, atol=1e-7)


@settings(max_examples=150, deadline=None)
@given(joint_configs(), st.lists(st.floats(-2, 2), min_size=4, max_size=4).map(np.array))
def test_jacobian_dot_is_time_derivative(q, qd):
    h = 1e-6
    numeric = (ROBOT.jacobian(q + h * qd) - ROBOT.jacobian(q - h * qd)) / (2 * h)
    np.testing.assert_allclose(ROBOT.jacobian_dot(q, qd), numeric, atol=1e-7)


@settings(max_examples=100, deadline=None)
@given(joint_configs())
def test_singularity_measure_is_normalised_determinant(q):
    det = np.linalg.det(ROBOT.jacobian(q))
    assert abs(det) / (ROBOT.link1 * ROBOT.link2) == pytest.approx(ROBOT.singularity_measure(q), abs=1e-12)


def test_singularities_stretched_and_folded():
    stretched = np.array([0.3, 0.0, 0.0, 0.0])
    assert ROBOT.singularity_measure(stretched) == pytest.approx(0.0)
    assert abs(np.linalg.det(ROBOT.jacobian(stretched))) < 1e-12
    assert ROBOT.singularity_measure(ROBOT.home()) == pytest.approx(1.0)


def test_workspace_radii():
    assert ROBOT.reach == pytest.approx(0.6)
    lim = ROBOT.joints[1].upper
    expected = math.sqrt(ROBOT.link1**2 + ROBOT.link2**2 + 2 * ROBOT.link1 * ROBOT.link2 * math.cos(lim))
    assert ROBOT.inner_reach == pytest.approx(expected)


def test_fk_path_keeps_the_roll_continuous():
    """Along a path turning the tool 1.5 times the roll is θ1 + θ2 − θ4, not wrapped to (−π, π]."""
    s = np.linspace(0.0, 1.0, 301)[:, None]
    q = ROBOT.home() + s * np.array([0.4, -0.3, 0.1, -3.0 * math.pi])
    path = ROBOT.fk_path(q)
    assert path.shape == (301, 4)
    np.testing.assert_array_equal(path[:, 3], q[:, 0] + q[:, 1] - q[:, 3])
    assert np.max(np.abs(np.diff(path[:, 3]))) < 0.05
    wrapped = ROBOT.fk(q)
    np.testing.assert_array_equal(path[:, :3], wrapped[:, :3])
    np.testing.assert_array_equal(wrap_angle(path[:, 3]), wrapped[:, 3])
    assert ROBOT.fk_path(q[-1]).shape == (4,)
    np.testing.assert_array_equal(ROBOT.fk_path(q[-1]), path[-1])
