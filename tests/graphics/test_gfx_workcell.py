"""Workcell files: the bundled default, and located errors for every kind of mistake."""

from __future__ import annotations

import math
import textwrap

import numpy as np
import pytest

from scara_tui.core.errors import RobotFileError
from scara_tui.engine.workcell import load_workcell, workcell_from_mapping
from scara_tui.graphics import Layer, object_geometry


def test_default_workcell_has_a_table_a_feeder_and_a_pallet_the_tool_can_work_on(robot):
    cell = load_workcell()
    roles = {o.role for o in cell.objects}
    assert {"table", "feeder", "pallet"} <= roles
    z_low, z_high = robot.z_range
    table = next(o for o in cell.objects if o.role == "table")
    assert table.top <= z_low + 1e-12, "the tool reaches down to the table top"
    for obj in cell.objects:
        if obj.role in ("feeder", "pallet", "part"):
            x, y = obj.position[:2]
            # the tool can stand just above the object's top centre, in either hand
            pose = np.array([x, y, min(max(obj.top, z_low), z_high), 0.0])
            q = robot.ik(pose, hand="right")
            np.testing.assert_allclose(robot.fk(q)[:3], pose[:3], atol=1e-9)
            lo, hi = obj.aabb()
            corners = np.array([[a, b] for a in (lo[0], hi[0]) for b in (lo[1], hi[1])])
            radii = np.hypot(corners[:, 0], corners[:, 1])
            assert radii.max() <= robot.reach and radii.min() >= robot.inner_reach, obj.name


def test_object_geometry_matches_its_description():
    cell = load_workcell()
    pallet = cell.object("pallet")
    g = object_geometry(pallet)
    assert set(g.layers.tolist()) == {Layer.WORKCELL}
    lo, hi = pallet.aabb()
    np.testing.assert_allclose(g.vertices.min(axis=0), lo, atol=1e-12)
    np.testing.assert_allclose(g.vertices.max(axis=0), hi, atol=1e-12)
    assert len(g.edges) == 12 + 4            # the box and its 3 x 3 pocket lines
    feeder = cell.object("feeder")
    r = np.hypot(*(object_geometry(feeder).vertices[:, :2] - feeder.position[:2]).T)
    np.testing.assert_allclose(r, feeder.radius)
    with pytest.raises(KeyError):
        cell.object("conveyor")


def test_yaw_turns_a_box_about_its_bottom_centre():
    data = {"objects": [{"name": "b", "shape": "box", "position_mm": [100, 0, 0], "size_mm": [200, 100, 50],
                         "yaw_deg": 90}]}
    obj = workcell_from_mapping(data, "cell.yaml").objects[0]
    assert obj.yaw == pytest.approx(math.pi / 2)
    v = object_geometry(obj).vertices
    np.testing.assert_allclose(v.min(axis=0), [0.05, -0.1, 0.0], atol=1e-12)
    np.testing.assert_allclose(v.max(axis=0), [0.15, 0.1, 0.05], atol=1e-12)
    lo, hi = obj.aabb()
    np.testing.assert_allclose([lo, hi], [[0.05, -0.1, 0.0], [0.15, 0.1, 0.05]], atol=1e-12)


BOX = {"name": "t", "shape": "box", "position_mm": [0, 0, 0], "size_mm": [1, 1, 1]}


@pytest.mark.parametrize("data, key, words", [
    ({"objects": [{**BOX, "name": ""}]}, "objects[0].name", "must not be empty"),
    ({"objects": [BOX, BOX]}, "objects[1].name", "duplicate object name 't'"),
    ({"objects": [{**BOX, "shape": "sphere"}]}, "objects[0].shape", "must be one of box, cylinder"),
    ({"objects": [{**BOX, "size_mm": [1, -1, 1]}]}, "objects[0].size_mm", "greater than 0"),
    ({"objects": [{**BOX, "size_mm": [1, 1]}]}, "objects[0].size_mm", "list of 3 numbers"),
    ({"objects": [{**BOX, "position_mm": [0, "a", 0]}]}, "objects[0].position_mm", "finite number"),
    ({"objects": [{**BOX, "szie_mm": [1, 1, 1]}]}, "objects[0].szie_mm", "did you mean size_mm"),
    ({"objects": [{**BOX, "radius_mm": 3}]}, "objects[0].radius_mm", "unknown key"),
    ({"objects": [{**BOX, "grid": [0, 3]}]}, "objects[0].grid", "[rows, columns]"),
    ({"objects": [{**BOX, "role": "robot"}]}, "objects[0].role", "must be one of"),
    ({"objects": [{"name": "c", "shape": "cylinder", "position_mm": [0, 0, 0], "radius_mm": 5}]},
     "objects[0].height_mm", "missing"),
    ({"objects": {"t": BOX}}, "objects", "expected a list"),
    ({"objects": ["table"]}, "objects[0]", "expected a mapping"),
    ({"format": "scara-workcell/9"}, "format", "unsupported format"),
    ({"objcts": []}, "objcts", "did you mean objects"),
])
def test_mistakes_are_reported_with_file_and_key(data, key, words):
    with pytest.raises(RobotFileError) as info:
        workcell_from_mapping(data, "cell.yaml")
    assert info.value.path == "cell.yaml" and info.value.key == key
    assert words in str(info.value)


def test_file_errors(tmp_path):
    with pytest.raises(RobotFileError, match="file not found"):
        load_workcell(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("objects:\n  - name: [unclosed\n", encoding="utf-8")
    with pytest.raises(RobotFileError, match=r"line \d+, column \d+"):
        load_workcell(bad)


def test_a_written_file_round_trips(tmp_path):
    path = tmp_path / "cell.yaml"
    path.write_text(textwrap.dedent("""\
        format: scara-workcell/1
        name: Two things
        objects:
          - {name: fixture, shape: box, role: fixture, position_mm: [300, 200, 0], size_mm: [50, 60, 70]}
          - {name: post, shape: cylinder, position_mm: [-300, 0, 0], radius_mm: 25, height_mm: 400}
        """), encoding="utf-8")
    cell = load_workcell(path)
    assert cell.name == "Two things" and cell.names == ("fixture", "post") and cell.source == path
    assert cell.object("post").role == "obstacle"
    assert cell.object("fixture").size == pytest.approx((0.05, 0.06, 0.07))
    assert load_workcell(path) == cell
