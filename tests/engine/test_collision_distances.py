"""Exact distances between the robot's bodies and the cell's: closed forms, a support-function
oracle for every footprint pair, and point clouds for the 3-D distance (tests/engine/collision_oracles.py)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from collision_oracles import (
    Prism,
    cloud_distance,
    object_prism,
    prism_distance,
    rectangle,
    robot_prisms,
    separation_2d,
)
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from scara_tui.engine.bodies import BODY_NAMES
from scara_tui.engine.collision import CollisionWorld, geometry
from scara_tui.engine.workcell import Workcell, WorkcellObject, load_workcell

SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])

coordinate = st.floats(-0.4, 0.4)
size = st.floats(0.002, 0.3)
angle = st.floats(-math.pi, math.pi)


@st.composite
def footprints(draw):
    """A rounded convex core: a point (circle), a segment (stadium) or a rectangle, any yaw."""
    kind = draw(st.sampled_from(("point", "segment", "rectangle")))
    cx, cy = draw(coordinate), draw(coordinate)
    radius = draw(st.floats(0.0, 0.1)) if kind != "rectangle" else draw(st.sampled_from((0.0, 0.02)))
    if kind == "point":
        return Prism(np.array([[cx, cy]]), radius, 0, 1)
    if kind == "segment":
        a, length = draw(angle), draw(size)
        return Prism(np.array([[cx, cy], [cx + length * math.cos(a), cy + length * math.sin(a)]]), radius, 0, 1)
    return Prism(rectangle(cx, cy, draw(size), draw(size), draw(angle)), radius, 0, 1)


@SETTINGS
@given(footprints(), footprints())
def test_every_footprint_pair_has_the_support_function_signed_distance(a, b):
    got = geometry.core_distance(a.core, len(a.core), b.core, len(b.core)) - a.radius - b.radius
    # 10^5 directions: the oracle is below the truth by at most diameter · π / 10^5
    assert got == pytest.approx(separation_2d(a, b), abs=5e-5)
    swapped = geometry.core_distance(b.core, len(b.core), a.core, len(a.core)) - a.radius - b.radius
    assert swapped == pytest.approx(got, abs=1e-12)


def test_two_crossing_segments_overlap_by_the_parallelogram_depth():
    a = np.array([[-1.0, 0.0], [1.0, 0.0]])
    b = np.array([[0.0, -0.3], [0.0, 0.5]])
    # the Minkowski difference is a rectangle 2 x 0.8 around (0, -0.1): the origin is 0.3 from its edge
    assert geometry.core_distance(a, 2, b, 2) == pytest.approx(-0.3)
    assert geometry.core_distance(a, 2, b + (0.0, 0.4), 2) == pytest.approx(0.1)      # beside: apart by 0.1


@pytest.mark.parametrize(("sd2", "a", "b", "expected"), [
    (0.3, (0, 1), (1.4, 2), math.hypot(0.3, 0.4)),      # apart both ways: Euclidean
    (0.3, (0, 1), (0.5, 2), 0.3),                        # z intervals overlap: the horizontal distance
    (-0.2, (0, 1), (1.1, 2), 0.1),                       # footprints overlap: the vertical gap
    (-0.2, (0, 1), (0.95, 2), -0.05),                    # inside: the shallower of the 2-D depth and z overlap
    (-0.02, (0, 1), (0.5, 2), -0.02),
])
def test_prisms_combine_the_horizontal_and_vertical_separation(sd2, a, b, expected):
    assert geometry.prism_distance(sd2, *a, *b) == pytest.approx(expected)


# ---------------------------------------------------------------- the robot's bodies
def _world(robot, *objects):
    return CollisionWorld(robot, Workcell("test", tuple(objects)))


def _column(world, body, obj_index=0):
    return BODY_NAMES.index(body) * len(world.cell_body_names) + obj_index


@st.composite
def poses_and_objects(draw, robot):
    q = np.array([draw(st.floats(lo, hi)) for lo, hi in zip(robot.q_lower, robot.q_upper)])
    body = draw(st.sampled_from(BODY_NAMES))
    prisms = robot_prisms(robot, q)
    near = prisms[body].core.mean(axis=0)
    x, y = near + np.array([draw(st.floats(-0.15, 0.15)), draw(st.floats(-0.15, 0.15))])
    z = draw(st.floats(prisms[body].z0 - 0.1, prisms[body].z1))
    if draw(st.booleans()):
        obj = WorkcellObject("o", "box", "obstacle", (x, y, z), (draw(size), draw(size), draw(st.floats(0.002, 0.1))),
                             yaw=draw(angle))
    else:
        r = draw(st.floats(0.002, 0.12))
        obj = WorkcellObject("o", "cylinder", "obstacle", (x, y, z), (2 * r, 2 * r, draw(st.floats(0.002, 0.1))))
    return q, body, obj


@SETTINGS
@given(data=st.data())
def test_each_robot_body_against_a_box_or_cylinder_matches_the_oracles(robot, data):
    q, body, obj = data.draw(poses_and_objects(robot))
    world = _world(robot, obj)
    got = world.pair_distances(q, carrying=True)[0, _column(world, body)]
    a, b = robot_prisms(robot, q)[body], object_prism(obj)
    assert got == pytest.approx(prism_distance(a, b), abs=5e-5)
    if got > 0.003:
        # the cloud is an upper bound, within the spacing of its points
        cloud = cloud_distance(a, b, spacing=0.004)
        assert got - 1e-9 <= cloud <= got + 0.004


def test_the_quill_against_a_cylinder_is_the_closed_form(robot):
    q = np.array([0.3, 1.2, 0.1, 0.0])
    wrist = robot.link_frames(q)[2][:2, 3]
    flange = robot.base_height - 0.1
    rq = robot.bodies.quill_radius
    for distance, z_gap in [(0.03, 0.0), (0.03, 0.02), (-0.004, -0.05)]:
        r = 0.05
        centre = wrist + np.array([1.0, 0.0]) * (rq + r + distance)
        top = flange - z_gap if z_gap > 0 else flange + 0.05
        obj = WorkcellObject("post", "cylinder", "obstacle", (*centre, top - 0.2), (2 * r, 2 * r, 0.2))
        world = _world(robot, obj)
        got = world.pair_distances(q)[0, _column(world, "quill")]
        expected = math.hypot(distance, z_gap) if z_gap > 0 else distance
        assert got == pytest.approx(expected, abs=1e-12)


def test_link1_beside_a_turned_box_is_the_gap_to_its_near_face(robot):
    q = np.array([0.0, 1.0, 0.0, 0.0])                       # link 1 along +x
    r1 = robot.bodies.link1_radius
    z0, z1 = robot.bodies.link1_z
    box = WorkcellObject("crate", "box", "obstacle", (0.15, r1 + 0.02 + 0.05, z0), (0.1, 0.2, z1 - z0), yaw=math.pi / 2)
    world = _world(robot, box)
    # turned a quarter, the box's 0.1 m side lies along y: its near face is 0.05 from its centre
    assert world.pair_distances(q)[0, _column(world, "link1")] == pytest.approx(0.02, abs=1e-12)


def test_the_tool_above_a_box_is_the_vertical_gap_and_inside_the_shallower_depth(robot):
    pose = np.array([0.40, 0.10, 0.20, 0.3])
    q = robot.ik(pose)
    for top in (0.18, 0.205):
        box = WorkcellObject("block", "box", "obstacle", (0.40, 0.10, top - 0.05), (0.2, 0.2, 0.05), yaw=0.4)
        world = _world(robot, box)
        got = world.pair_distances(q)[0, _column(world, "tool")]
        assert got == pytest.approx(0.20 - top, abs=1e-12)


@SETTINGS
@given(alpha=angle, q=st.tuples(st.floats(-1.0, 1.0), st.floats(-2.4, 2.4), st.floats(0.0, 0.25), angle))
def test_turning_the_cell_and_joint_1_together_changes_no_distance(robot, alpha, q):
    cell = load_workcell()
    c, s = math.cos(alpha), math.sin(alpha)
    turned = tuple(replace(o, position=(c * o.position[0] - s * o.position[1], s * o.position[0] + c * o.position[1],
                                        o.position[2]), yaw=o.yaw + alpha) for o in cell.objects)
    q = np.array(q)
    before = CollisionWorld(robot, cell).pair_distances(q, carrying=True)
    after = CollisionWorld(robot, replace(cell, objects=turned)).pair_distances(q + (alpha, 0, 0, 0), carrying=True)
    np.testing.assert_allclose(after, before, atol=1e-9)


# --------------------------------------------------------------- what is checked
def test_the_payload_counts_only_while_carried_and_allowed_contacts_only_over_the_footprint(robot):
    world = CollisionWorld(robot, load_workcell())
    pick = np.array([0.35, 0.30, 0.178, 0.0])
    q = robot.ik(pick)
    part = world.cell_body_names.index("part")
    free = world.clearance(q)
    assert world.body_pair(int(free.robot_body[0]), int(free.cell_body[0])) == ("tool", "part")
    assert free.distance[0] == pytest.approx(-0.002)
    allowed = world.objects_at(pick[:3])
    assert allowed == {"part", "feeder"}
    assert world.clearance(q, allowed=allowed).distance[0] > 0.0
    assert np.isinf(world.pair_distances(q)[0, _column(world, "payload", part)])
    carried = world.pair_distances(q, carrying=True)[0, _column(world, "payload", part)]
    assert carried == pytest.approx(-0.018)                 # 20 mm box from 158 to 178 mm in the part (160-180)
    # 20 mm to the side the axis is off the part's 30 mm footprint: the contact counts again
    beside = robot.ik(pick + (0.0, 0.020, 0.0, 0.0))
    assert world.clearance(beside, allowed=allowed).distance[0] < 0.0


def test_objects_at_a_target_are_the_topmost_under_it_and_what_that_stands_on(robot):
    world = CollisionWorld(robot, load_workcell())
    assert world.objects_at((0.35, 0.30, 0.178)) == {"part", "feeder"}
    assert world.objects_at((0.346667, -0.196667, 0.142)) == {"pallet", "table"}     # a pocket, part held above
    assert world.objects_at((0.30, 0.15, 0.12)) == {"table"}          # within the payload and margin of its top
    assert world.objects_at((0.30, 0.15, 0.30)) == frozenset()


def test_keep_out_zones_are_never_allowed(robot):
    zone = WorkcellObject("zone", "box", "keep_out", (0.4, 0.0, 0.1), (0.2, 0.2, 0.2), keep_out=True)
    world = _world(robot, zone)
    q = robot.ik(np.array([0.4, 0.0, 0.2, 0.0]))
    assert world.objects_at((0.4, 0.0, 0.2)) == frozenset()
    assert world.clearance(q, allowed=frozenset({"zone"})).distance[0] < 0.0


def test_the_bundled_robot_has_no_self_pair_and_a_wide_tall_base_brings_link2_in(robot):
    assert CollisionWorld(robot, None).self_pairs == ()
    bulky = replace(robot, bodies=replace(robot.bodies, base_radius=0.2, base_height=0.47))
    world = CollisionWorld(bulky, None)
    assert ("link2", "base") in world.self_pairs and ("quill", "base") in world.self_pairs
    folded = world.clearance(np.array([[0.0, math.radians(140), 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]]))
    pair = world.body_pair(int(folded.robot_body[0]), int(folded.cell_body[0]))
    assert folded.distance[0] < 0.0 and pair[1] == "base"
    prisms = robot_prisms(bulky, np.array([0.0, math.radians(140), 0.0, 0.0]))
    assert folded.distance[0] == pytest.approx(min(prism_distance(prisms[a], prisms[b]) for a, b in world.self_pairs),
                                               abs=5e-5)


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), carrying=st.booleans(),
       allowed=st.sets(st.sampled_from(("part", "feeder", "pallet"))))
def test_culling_changes_no_result_and_the_smallest_is_the_pair_matrix_minimum(robot, seed, carrying, allowed):
    world = CollisionWorld(robot, load_workcell())
    rng = np.random.default_rng(seed)
    q = rng.uniform(robot.q_lower, robot.q_upper, (300, 4))
    motion = np.zeros(len(q), np.int64)
    mask = world.allowed_mask(frozenset(allowed))[None, :]
    fast = world.evaluate(q, motion, np.array([carrying]), mask)
    plain = world.evaluate(q, motion, np.array([carrying]), mask, cull=False)
    # the same distances and safety values (the pair may differ only where two pairs tie)
    np.testing.assert_array_equal(fast[0], plain[0])
    np.testing.assert_array_equal(fast[3], plain[3])
    matrix = world.pair_distances(q, carrying=carrying, allowed=frozenset(allowed))
    np.testing.assert_array_equal(fast[0], matrix.min(axis=1))
    np.testing.assert_array_equal(fast[0], matrix[np.arange(len(q)), fast[1] * len(world.cell_body_names) + fast[2]])


def test_the_kernel_is_rebuilt_when_a_distance_function_changes(monkeypatch):
    from scara_tui.engine.collision import kernel

    # numba's cache of kernel.py does not see an edit of geometry.py: the fingerprint does
    assert kernel._compiled_fingerprint() == geometry.FINGERPRINT == geometry._fingerprint()
    function = geometry.prism_distance.py_func
    monkeypatch.setattr(function, "__code__", function.__code__.replace(co_consts=function.__code__.co_consts + (1.5,)))
    assert geometry._fingerprint() != geometry.FINGERPRINT


def test_joints_that_are_not_finite_have_no_distance(robot):
    world = CollisionWorld(robot, load_workcell())
    q = np.array([robot.home(), [np.nan, 0.0, 0.0, 0.0], [0.0, 0.0, np.inf, 0.0]])
    clearance = world.clearance(q)
    assert np.isfinite(clearance.distance[0]) and np.isnan(clearance.distance[1:]).all()
    assert (clearance.robot_body[1:] == -1).all()
    assert np.isnan(world.pair_distances(q)[1:]).all()
