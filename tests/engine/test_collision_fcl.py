"""An independent oracle: python-fcl's distances between the same boxes and cylinders.

A link's stadium prism is, for fcl, the union of a box and the two cylinders at its ends (the
distance to a union is the smallest of the distances to its parts).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from scara_tui.engine.bodies import BODY_NAMES
from scara_tui.engine.collision import CollisionWorld
from scara_tui.engine.workcell import Workcell, WorkcellObject

fcl = pytest.importorskip("fcl")


def _rotation(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _box(cx, cy, z0, z1, sx, sy, yaw):
    place = fcl.Transform(_rotation(yaw), np.array([cx, cy, (z0 + z1) / 2]))
    return fcl.CollisionObject(fcl.Box(sx, sy, z1 - z0), place)


def _cylinder(cx, cy, z0, z1, r):
    return fcl.CollisionObject(fcl.Cylinder(r, z1 - z0), fcl.Transform(np.eye(3), np.array([cx, cy, (z0 + z1) / 2])))


def _robot_parts(robot, q, body):
    """fcl objects whose union is the robot body at q (placed from the D-H frames)."""
    b = robot.bodies
    frames = robot.link_frames(q)
    elbow, wrist = frames[1][:2, 3], frames[2][:2, 3]
    flange, tcp = frames[3][2, 3], frames[4][2, 3]
    roll = float(robot.fk_path(q)[3])
    if body in ("link1", "link2"):
        a, c = (np.zeros(2), elbow) if body == "link1" else (elbow, wrist)
        r, (z0, z1) = (b.link1_radius, b.link1_z) if body == "link1" else (b.link2_radius, b.link2_z)
        d = c - a
        mid = (a + c) / 2
        return [_box(*mid, z0, z1, float(np.linalg.norm(d)), 2 * r, math.atan2(d[1], d[0])),
                _cylinder(*a, z0, z1, r), _cylinder(*c, z0, z1, r)]
    if body == "base":
        return [_cylinder(0.0, 0.0, 0.0, b.base_height, b.base_radius)]
    if body == "quill":
        return [_cylinder(*wrist, flange, flange + b.quill_length, b.quill_radius)]
    if body == "tool":
        return [_cylinder(*wrist, tcp, flange, b.tool_size[0] / 2)]
    return [_box(*wrist, tcp - b.payload_size[2], tcp, b.payload_size[0], b.payload_size[1], roll)]


def _fcl_object(obj):
    x, y, z = obj.position
    if obj.shape == "cylinder":
        return _cylinder(x, y, z, obj.top, obj.radius)
    return _box(x, y, z, obj.top, obj.size[0], obj.size[1], obj.yaw)


def _fcl_distance(parts, other) -> float:
    best = math.inf
    for part in parts:
        result = fcl.DistanceResult()
        best = min(best, fcl.distance(part, other, fcl.DistanceRequest(), result))
    return best


def _collides(parts, other) -> bool:
    return any(fcl.collide(part, other, fcl.CollisionRequest(), fcl.CollisionResult()) for part in parts)


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_every_robot_body_against_boxes_and_cylinders_agrees_with_fcl(robot, data):
    q = np.array([data.draw(st.floats(lo, hi)) for lo, hi in zip(robot.q_lower, robot.q_upper)])
    body = data.draw(st.sampled_from(BODY_NAMES))
    parts = _robot_parts(robot, q, body)
    centre = np.mean([p.getTranslation() for p in parts], axis=0)
    x, y = centre[:2] + np.array([data.draw(st.floats(-0.2, 0.2)), data.draw(st.floats(-0.2, 0.2))])
    z = centre[2] + data.draw(st.floats(-0.15, 0.05))
    height = data.draw(st.floats(0.005, 0.12))
    if data.draw(st.booleans()):
        obj = WorkcellObject("o", "box", "obstacle", (x, y, z),
                             (data.draw(st.floats(0.005, 0.3)), data.draw(st.floats(0.005, 0.3)), height),
                             yaw=data.draw(st.floats(-math.pi, math.pi)))
    else:
        r = data.draw(st.floats(0.005, 0.15))
        obj = WorkcellObject("o", "cylinder", "obstacle", (x, y, z), (2 * r, 2 * r, height))
    world = CollisionWorld(robot, Workcell("fcl", (obj,)))
    got = world.pair_distances(q, carrying=True)[0, BODY_NAMES.index(body)]
    other = _fcl_object(obj)
    if got > 1e-4:
        # fcl's GJK converges on cylinders to about 0.1 mm in aligned cases (where the support-
        # function oracle of test_collision_distances agrees with us to 0.002 mm)
        assert _fcl_distance(parts, other) == pytest.approx(got, abs=3e-4)
        assert not _collides(parts, other)
    elif got < -1e-4:
        assert _collides(parts, other)
