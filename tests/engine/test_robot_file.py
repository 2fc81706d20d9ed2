"""Robot file loading: the bundled default, SI conversion, and one located error per fault."""

from __future__ import annotations

import copy
import math

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.engine import RobotFileError, load_robot
from scara_tui.engine.robot_file import default_robot_text, robot_from_mapping

BASE = yaml.safe_load(default_robot_text())


def write(tmp_path, data, name="robot.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data) if not isinstance(data, str) else data, encoding="utf-8")
    return path


def test_default_robot_converts_to_si(robot):
    assert robot.link1 == pytest.approx(BASE["geometry"]["link1_mm"] / 1000)
    assert robot.joints[0].upper == pytest.approx(math.radians(BASE["joints"]["j1"]["max_deg"]))
    assert robot.joints[2].max_velocity == pytest.approx(BASE["joints"]["j3"]["max_velocity_mm_s"] / 1000)
    assert robot.joints[2].kind == "prismatic"
    assert "representative" in default_robot_text().lower()


def test_round_trip_through_a_file(tmp_path, robot):
    assert load_robot(write(tmp_path, BASE)) == robot


def mutated(path_keys, value):
    data = copy.deepcopy(BASE)
    node = data
    for key in path_keys[:-1]:
        node = node[key]
    if value is KeyError:
        del node[path_keys[-1]]
    else:
        node[path_keys[-1]] = value
    return data


@pytest.mark.parametrize(
    "keys, value, expected_key, words",
    [
        (("geometry", "link1_mm"), KeyError, "geometry.link1_mm", "missing"),
        (("geometry", "link2_mm"), "long", "geometry.link2_mm", "expected a number"),
        (("links", "link1", "mass_kg"), -3.0, "links.link1.mass_kg", "greater than 0"),
        (("links", "tool", "izz_kgm2"), -0.1, "links.tool.izz_kgm2", "at least 0"),
        (("joints", "j1", "min_deg"), 200, "joints.j1.min_deg", "below maximum"),
        (("joints", "j3", "type"), "revolute", "joints.j3.type", "prismatic"),
        (("joints", "j2", "max_torque_nm"), True, "joints.j2.max_torque_nm", "expected a number"),
        (("links", "link1", "mas_kg"), 3.0, "links.link1.mas_kg", "did you mean mass_kg"),
        (("joints",), [1, 2], "joints", "expected a mapping"),
        (("format",), "scara-robot/9", "format", "unsupported"),
    ],
)
def test_each_fault_gives_one_located_error(tmp_path, keys, value, expected_key, words):
    path = write(tmp_path, mutated(keys, value))
    with pytest.raises(RobotFileError) as info:
        load_robot(path)
    assert info.value.key == expected_key
    assert words in str(info.value)
    assert str(path) in str(info.value)


@pytest.mark.parametrize(
    "tensor, words",
    [
        ([[1, 0, 0], [0, 1, 0], [0, 0, -1]], "positive definite"),
        ([[1, 0.5, 0], [0, 1, 0], [0, 0, 1]], "symmetric"),
        ([[0.1, 0, 0], [0, 0.1, 0], [0, 0, 1.0]], "triangle inequality"),
        ([[1, 0], [0, 1]], "3x3"),
    ],
)
def test_inertia_tensor_is_validated(tmp_path, tensor, words):
    data = copy.deepcopy(BASE)
    del data["links"]["link2"]["izz_kgm2"]
    data["links"]["link2"]["inertia_kgm2"] = tensor
    with pytest.raises(RobotFileError, match=words) as info:
        load_robot(write(tmp_path, data))
    assert info.value.key == "links.link2.inertia_kgm2"


def test_valid_tensor_gives_its_zz(tmp_path):
    data = copy.deepcopy(BASE)
    del data["links"]["link2"]["izz_kgm2"]
    data["links"]["link2"]["inertia_kgm2"] = [[0.03, 0, 0], [0, 0.04, 0], [0, 0, 0.05]]
    assert load_robot(write(tmp_path, data)).link2_inertia.izz == pytest.approx(0.05)


def test_yaml_syntax_error_has_line_and_column(tmp_path):
    path = write(tmp_path, "geometry:\n  link1_mm: [1, 2\nlinks: {}\n")
    with pytest.raises(RobotFileError) as info:
        load_robot(path)
    assert "line" in info.value.key and "column" in info.value.key


def test_missing_file_and_unsafe_yaml(tmp_path):
    with pytest.raises(RobotFileError, match="file not found"):
        load_robot(tmp_path / "nope.yaml")
    unsafe = write(tmp_path, "!!python/object/apply:os.system ['echo pwned']\n")
    with pytest.raises(RobotFileError):
        load_robot(unsafe)


@settings(max_examples=150, deadline=None)
@given(st.recursive(st.none() | st.booleans() | st.floats(allow_nan=True) | st.integers() | st.text(max_size=5),
                    lambda children: st.lists(children, max_size=3) | st.dictionaries(st.text(max_size=8), children, max_size=4),
                    max_leaves=12))
def test_arbitrary_yaml_values_never_escape_as_tracebacks(data):
    try:
        robot_from_mapping(data, "fuzz.yaml")
    except RobotFileError as exc:
        assert str(exc).startswith("fuzz.yaml")


@settings(max_examples=150, deadline=None)
@given(st.sampled_from([("geometry", k) for k in BASE["geometry"]]
                       + [("joints", j, k) for j in BASE["joints"] for k in BASE["joints"][j]]
                       + [("links", l, k) for l in BASE["links"] for k in BASE["links"][l]]),
       st.one_of(st.none(), st.text(max_size=4), st.floats(allow_nan=True, allow_infinity=True),
                 st.lists(st.integers(), max_size=2), st.booleans()))
def test_mutating_any_key_is_valid_or_a_located_error(keys, value):
    try:
        robot_from_mapping(mutated(keys, value), "m.yaml")
    except RobotFileError as exc:
        if keys[:2] in (("geometry", "link1_mm"), ("geometry", "link2_mm")) and "centre of mass" in exc.message:
            # a shortened link can leave its (unchanged) centre of mass beyond its end: the error
            # names that centre of mass
            assert exc.key == f"links.{keys[1].removesuffix('_mm')}.com_mm" and "length" in exc.message
        else:
            assert exc.key.startswith(keys[0])


def test_devices_fifos_and_huge_files_are_refused_without_reading_them(tmp_path):
    import os

    fifo = tmp_path / "robot.fifo"
    os.mkfifo(fifo)
    with pytest.raises(RobotFileError, match="not a regular file"):
        load_robot(fifo)  # would block forever if it were opened for reading
    with pytest.raises(RobotFileError, match="not a regular file"):
        load_robot("/dev/zero")
    huge = tmp_path / "huge.yaml"
    huge.write_text("# " + "x" * 1_100_000 + "\n")
    with pytest.raises(RobotFileError, match="at most"):
        load_robot(huge)
