"""TEACH against the workcell: a jog into a body stops at contact naming it, a pose inside a body
is not recorded, the tool may enter the part it grips from above only."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from scara_tui.engine import load_robot
from scara_tui.engine.collision import CollisionWorld
from scara_tui.engine.workcell import load_workcell
from scara_tui.language.points import load_points
from scara_tui.teaching import STEPS, jog, q_for_point
from scara_tui.teaching.contact import (
    INSIDE_TOLERANCE,
    grip_allowed,
    pose_contact,
    pose_contacts,
    record_refusal,
    travel_before_contact,
)
from scara_tui.workspace.folder import demo_folder

BIG = STEPS[-1]          # 50 mm / 50°


@pytest.fixture(scope="module")
def robot():
    return load_robot()


@pytest.fixture(scope="module")
def cell():
    return load_workcell()


@pytest.fixture(scope="module")
def world(robot, cell):
    return CollisionWorld(robot, cell)


@pytest.fixture(scope="module")
def pick(robot):
    return q_for_point(robot, load_points(demo_folder() / "points.yaml")["pick"], robot.home())


def _tool_z(robot, q):
    return float(robot.fk(q)[2])


@pytest.mark.parametrize("mode, axis, direction", [("world", 2, -1), ("joint", 2, 1)])
def test_jog_down_from_pick_stops_on_the_feeder_and_says_so(robot, cell, world, pick, mode, axis, direction):
    feeder_top = cell.object("feeder").top
    start_z = _tool_z(robot, pick)
    # without the world the jog goes 50 mm down, through the part and into the feeder
    assert _tool_z(robot, jog(robot, pick, mode, axis, direction, BIG).q) == pytest.approx(start_z - 0.05)
    result = jog(robot, pick, mode, axis, direction, BIG, world=world)
    assert result.contact == ("tool", "feeder")
    assert "feeder" in result.message and "stopped after 18.0 mm" in result.message
    # the tool's body ends at the tool centre point: it stops with the TCP on the feeder's top
    assert _tool_z(robot, result.q) == pytest.approx(feeder_top, abs=1e-6)
    assert result.fraction == pytest.approx((start_z - feeder_top) / 0.05, abs=1e-6)
    assert not pose_contact(world, result.q).inside
    # at contact it cannot go on, but it can go back up
    again = jog(robot, result.q, mode, axis, direction, BIG, world=world)
    assert again.fraction == 0.0 and "cannot move" in again.message and "feeder" in again.message
    np.testing.assert_array_equal(again.q, result.q)
    back = jog(robot, result.q, mode, axis, -direction, STEPS[2], world=world)
    assert back.complete and _tool_z(robot, back.q) == pytest.approx(feeder_top + 0.005)


def test_the_tool_sweeping_sideways_into_the_part_stops_at_its_side(robot, cell, world, pick):
    part = cell.object("part")
    z = part.position[2] + 0.5 * part.size[2]                 # half way up the part
    start = robot.ik(np.array([0.30, part.position[1], z, 0.0]), "right", pick)
    result = jog(robot, start, "world", 0, 1, BIG, world=world)
    assert result.contact == ("tool", "part") and "part" in result.message
    side = part.position[0] - 0.5 * part.size[0]
    tool_radius = robot.bodies.tool_radius
    assert float(robot.fk(result.q)[0]) == pytest.approx(side - tool_radius, abs=1e-6)


def test_the_grip_is_allowed_from_above_only(robot, world, pick):
    assert grip_allowed(world) == {"part"}
    raw = pose_contact(world, pick, allowed=frozenset())
    assert raw.bodies == ("tool", "part") and raw.inside            # the pick point is 2 mm in the part
    assert not pose_contact(world, pick).inside
    assert record_refusal(world, pick) is None


def test_recording_inside_a_body_is_refused_with_the_reason(robot, cell, world, pick):
    feeder = cell.object("feeder")
    inside = robot.ik(np.array([*feeder.position[:2], feeder.top - 0.03, 0.0]), "right", pick)
    reason = record_refusal(world, inside)
    assert reason is not None and "tool is 30.0 mm inside feeder" in reason
    assert record_refusal(None, inside) is None                       # no world, no refusal
    # a jog that starts inside may get out, never deeper
    down = jog(robot, inside, "world", 2, -1, STEPS[1], world=world)
    assert down.fraction == 0.0 and "deeper" in down.message
    up = jog(robot, inside, "world", 2, 1, BIG, world=world)
    assert up.complete and record_refusal(world, up.q) is None


def _clear_start(robot, world, q):
    q = np.clip(np.asarray(q, dtype=float), robot.q_lower, robot.q_upper)
    assume(pose_contact(world, q).distance > 1e-4)
    return q


@settings(max_examples=60, deadline=None)
@given(st.tuples(*[st.floats(0.0, 1.0)] * 4), st.integers(0, 3), st.sampled_from([1, -1]),
       st.sampled_from(STEPS[2:]))
def test_a_joint_jog_never_ends_or_passes_inside_a_body(robot, world, share, axis, direction, step):
    q = _clear_start(robot, world, robot.q_lower + np.array(share) * (robot.q_upper - robot.q_lower))
    result = jog(robot, q, "joint", axis, direction, step, world=world)
    path = q + np.linspace(0.0, 1.0, 4001)[:, None] * (result.q - q)
    assert min(c.distance for c in pose_contacts(world, path)) >= -INSIDE_TOLERANCE
    if result.contact is not None:
        # stopped at contact: a little further along the same axis is inside
        further = result.q.copy()
        further[axis] += direction * 1e-4 * (1.0 if axis == 2 else 0.5)
        assert pose_contact(world, further).distance < 0.0


@settings(max_examples=30, deadline=None)
@given(st.floats(0.25, 0.55), st.floats(-0.35, 0.35), st.floats(0.115, 0.3), st.integers(0, 2),
       st.sampled_from([1, -1]))
def test_a_world_jog_stops_where_the_clearance_reaches_zero(robot, world, pick, x, y, z, axis, direction):
    try:
        q = robot.ik(np.array([x, y, z, 0.0]), "right", pick)
    except Exception:  # noqa: BLE001 - outside the workspace: not a start
        assume(False)
    q = _clear_start(robot, world, q)
    result = jog(robot, q, "world", axis, direction, BIG, world=world)
    assert not pose_contact(world, result.q).inside
    if result.contact is not None and result.moved:
        assert pose_contact(world, result.q).distance == pytest.approx(0.0, abs=1e-6)


def test_travel_before_contact_on_a_clear_path_is_the_whole_path(robot, world):
    home = robot.home()
    fraction, contact = travel_before_contact(world, lambda s: home + np.outer(s, [0.1, 0.0, 0.0, 0.0]))
    assert fraction == 1.0 and contact is None
