"""The bodies' files: the robot file's ``bodies`` and the workcell's ``margin_mm`` and
``keep_out``, with located errors; and the drawn robot is exactly the checked bodies."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
import yaml
from collision_oracles import footprint_distance, robot_prisms
from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.core.errors import RobotFileError
from scara_tui.engine.bodies import default_bodies
from scara_tui.engine.robot_file import default_robot_text, robot_from_mapping
from scara_tui.engine.workcell import DEFAULT_MARGIN, KEEP_OUT_ROLE, load_workcell, workcell_from_mapping
from scara_tui.graphics import RobotDrawing


def _robot(**bodies):
    data = yaml.safe_load(default_robot_text())
    if bodies:
        data["bodies"] = bodies
    else:
        data.pop("bodies")
    return robot_from_mapping(data, "arm.yaml")


def test_the_bundled_robot_declares_its_bodies_in_mm(robot):
    b = robot.bodies
    assert (b.base_radius, b.base_height) == pytest.approx((0.070, 0.420))
    assert b.link1_z == pytest.approx((0.420, 0.454)) and b.link2_z == pytest.approx((0.454, 0.488))
    assert (b.quill_radius, b.quill_length) == pytest.approx((0.014, 0.330))
    assert b.tool_shape == "cylinder" and b.tool_size == pytest.approx((0.05, 0.05))
    assert b.payload_size == pytest.approx((0.030, 0.030, 0.020))


def test_a_file_without_bodies_gets_proportions_and_each_body_its_own_defaults():
    bare = _robot()
    assert bare.bodies == default_bodies(bare.base_height, bare.link1, bare.link2, bare.joints[2].upper)
    partial = _robot(tool={"shape": "box", "size_mm": [40, 20]}, link1={"radius_mm": 50})
    assert partial.bodies.tool_shape == "box" and partial.bodies.tool_size == pytest.approx((0.04, 0.02))
    assert partial.bodies.link1_radius == pytest.approx(0.05)
    assert partial.bodies.link1_z == bare.bodies.link1_z and partial.bodies.quill_length == bare.bodies.quill_length


@pytest.mark.parametrize(("bodies", "key", "words"), [
    ({"link1": {"z_mm": [454, 420]}}, "bodies.link1.z_mm", "bottom below top"),
    ({"link2": {"z_mm": [454]}}, "bodies.link2.z_mm", "list of 2 numbers"),
    ({"quill": {"radius_mm": -3}}, "bodies.quill.radius_mm", "greater than 0"),
    ({"tool": {"shape": "box"}}, "bodies.tool.size_mm", "missing"),
    ({"tool": {"shape": "cylinder", "size_mm": [4, 4]}}, "bodies.tool.size_mm", "radius_mm"),
    ({"tool": {"shape": "cone"}}, "bodies.tool.shape", "cone"),
    ({"payload": {"size_mm": [30, 30]}}, "bodies.payload.size_mm", "list of 3 numbers"),
    ({"gripper": {}}, "bodies.gripper", "unknown"),
    ({"base": {"radius_mm": 70, "colour": "red"}}, "bodies.base.colour", "unknown"),
])
def test_bad_bodies_are_located_errors(bodies, key, words):
    with pytest.raises(RobotFileError) as caught:
        _robot(**bodies)
    assert caught.value.key == key and words in str(caught.value), str(caught.value)


def test_margins_default_to_the_cells_and_keep_out_zones_are_objects_no_contact_is_allowed_with():
    text = {
        "margin_mm": 8,
        "objects": [{"name": "table", "shape": "box", "position_mm": [400, 0, 0], "size_mm": [300, 600, 100]},
                    {"name": "post", "shape": "cylinder", "position_mm": [300, 300, 0], "radius_mm": 20,
                     "height_mm": 300, "margin_mm": 2}],
        "keep_out": [{"name": "door", "shape": "box", "position_mm": [0, -600, 0], "size_mm": [800, 200, 900],
                      "yaw_deg": 10}],
    }
    cell = workcell_from_mapping(text, "cell.yaml")
    assert cell.margin == pytest.approx(0.008)
    assert [(o.name, o.margin, o.keep_out) for o in cell.objects] == [
        ("table", pytest.approx(0.008), False), ("post", pytest.approx(0.002), False),
        ("door", pytest.approx(0.008), True)]
    assert cell.object("door").role == KEEP_OUT_ROLE and cell.object("door").yaw == pytest.approx(math.radians(10))
    assert load_workcell().margin == DEFAULT_MARGIN


@pytest.mark.parametrize(("change", "key", "words"), [
    ({"margin_mm": -1}, "margin_mm", "at least 0"),
    ({"keep_out": [{"name": "z", "shape": "box", "role": "table", "position_mm": [0, 0, 0], "size_mm": [1, 1, 1]}]},
     "keep_out[0].role", "unknown"),
    ({"keep_out": [{"name": "z", "shape": "box", "position_mm": [0, 0, 0], "size_mm": [1, 1, 1], "grid": [2, 2]}]},
     "keep_out[0].grid", "unknown"),
    ({"keep_out": [{"name": "table", "shape": "cylinder", "position_mm": [0, 0, 0], "radius_mm": 5,
                    "height_mm": 5}]}, "keep_out[0].name", "duplicate"),
    ({"keep_out": {"name": "z"}}, "keep_out", "expected a list"),
])
def test_bad_margins_and_zones_are_located_errors(change, key, words):
    data = {"objects": [{"name": "table", "shape": "box", "position_mm": [400, 0, 0], "size_mm": [300, 600, 100],
                         "margin_mm": 3}], **change}
    with pytest.raises(RobotFileError) as caught:
        workcell_from_mapping(data, "cell.yaml")
    assert caught.value.key == key and words in str(caught.value), str(caught.value)


configs = st.tuples(st.floats(-2.3, 2.3), st.floats(-2.5, 2.5), st.floats(0.0, 0.25), st.floats(-3.0, 3.0))


@settings(max_examples=30, deadline=None)
@given(q=configs, box_tool=st.booleans())
def test_the_drawn_robot_is_exactly_its_checked_bodies(robot, q, box_tool):
    """Every vertex of the drawn base, links, quill and tool lies on its checked prism's surface."""
    if box_tool:
        robot = replace(robot, bodies=replace(robot.bodies, tool_shape="box", tool_size=(0.04, 0.02)))
    q = np.array(q)
    parts = RobotDrawing(robot).parts(q)
    prisms = robot_prisms(robot, q)
    for name in ("base", "link1", "link2", "quill", "tool"):
        pts = parts[name].vertices
        p = prisms[name]
        horizontal = footprint_distance(p, pts[:, :2])
        on_side = np.isclose(horizontal, 0.0, atol=1e-9) & (pts[:, 2] >= p.z0 - 1e-9) & (pts[:, 2] <= p.z1 + 1e-9)
        on_cap = (horizontal <= 1e-9) & (np.isclose(pts[:, 2], p.z0, atol=1e-9)
                                         | np.isclose(pts[:, 2], p.z1, atol=1e-9))
        if name == "tool":
            # the roll mark is drawn on the flange, out beyond the body on purpose
            mark = np.isclose(pts[:, 2], p.z1 - 0.006, atol=1e-9)
            on_side |= mark
        assert np.all(on_side | on_cap), name
