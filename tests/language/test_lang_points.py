"""Points file: round trips, stable diff-friendly text, located errors, SI conversion."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.core.errors import RobotFileError
from scara_tui.language.points import (
    Point,
    load_points,
    load_points_text,
    point_name_problem,
    points_to_text,
    save_points,
)

_coord = st.floats(-2000, 2000, allow_nan=False).map(lambda v: round(v, 3))
_points = st.builds(Point, _coord, _coord, _coord, _coord,
                    st.sampled_from(["right", "left", None]),
                    st.text(max_size=12))
_names = st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,8}", fullmatch=True).filter(lambda n: point_name_problem(n) is None)


@settings(max_examples=100, deadline=None)
@given(st.dictionaries(_names, _points, max_size=8).map(
    lambda d: {k: v for k, v in {n.upper(): (n, p) for n, p in d.items()}.values()}))
def test_text_round_trip_keeps_values_and_order(points):
    back = load_points_text(points_to_text(points))
    assert list(back) == list(points)
    for name, point in points.items():
        assert back[name] == point


@pytest.mark.parametrize("name", ["NO", "yes", "Y", "n", "null", "True", "e1", "inf"])
def test_names_yaml_would_misread_are_quoted(name):
    text = points_to_text({name: Point(1, 2, 3)})
    assert list(load_points_text(text)) == [name]


def test_save_and_load_file(tmp_path):
    path = tmp_path / "points.yaml"
    pts = {"P1": Point(350, 0, 200, 0, "right"), "pick": Point(300.5, -150, 150, 90, None, "feeder")}
    save_points(path, pts)
    assert load_points(path) == pts
    assert not [p for p in tmp_path.iterdir() if p.name != "points.yaml"]


def test_changing_one_point_changes_one_line():
    pts = {f"P{i}": Point(300 + i, i, 200, 0, "right") for i in range(1, 8)}
    before = points_to_text(pts).splitlines()
    pts["P4"] = Point(999, 4, 200, 0, "right")
    after = points_to_text(pts).splitlines()
    changed = [i for i, (a, b) in enumerate(zip(before, after)) if a != b]
    assert len(before) == len(after) and len(changed) == 1 and "P4" in after[changed[0]]


def test_numbers_are_fixed_point_so_yaml_reads_them_back_as_numbers():
    text = points_to_text({"big": Point(99_999.9999, 1e-7, -0.0, -1e5, None)})
    entry = text.split("big:")[1]
    assert "e" not in entry.lower()
    assert load_points_text(text)["big"].coordinates() == (100_000.0, 0.0, 0.0, -100_000.0)


def test_the_writer_refuses_what_the_reader_would_refuse():
    with pytest.raises(ValueError, match="100000"):
        points_to_text({"far": Point(1e16, 0.0, 0.0)})
    with pytest.raises(ValueError, match="100000"):
        points_to_text({"spun": Point(0.0, 0.0, 0.0, -1e6)})


def test_pose_si_conversion_once():
    pose = Point(350.0, -20.0, 200.0, 90.0).pose_si()
    assert np.allclose(pose, [0.35, -0.02, 0.2, math.pi / 2])
    assert Point.from_pose_si(pose).coordinates() == pytest.approx((350.0, -20.0, 200.0, 90.0))


@pytest.mark.parametrize("text, key", [
    ("points:\n  P1: {x: 1, y: 2}\n", "points.P1.z"),
    ("points:\n  P1: {x: 1, y: 2, z: a}\n", "points.P1.z"),
    ("points:\n  P1: {x: 1, y: 2, z: 3, hand: up}\n", "points.P1.hand"),
    ("points:\n  P1: {x: 1, y: 2, z: 3, hnd: left}\n", "points.P1.hnd"),
    ("points:\n  MOVE: {x: 1, y: 2, z: 3}\n", "points.MOVE"),
    ("points:\n  p1: {x: 1, y: 2, z: 3}\n  P1: {x: 1, y: 2, z: 3}\n", "points.P1"),
    ("points:\n  3: {x: 1, y: 2, z: 3}\n", "points.3"),
    ("format: scara-points/9\n", "format"),
    ("points: [1, 2]\n", "points"),
])
def test_errors_name_the_key(text, key):
    with pytest.raises(RobotFileError) as info:
        load_points_text(text, "cell.yaml")
    assert info.value.key == key and str(info.value).startswith("cell.yaml: ")


def test_yaml_syntax_error_has_line_and_column():
    with pytest.raises(RobotFileError) as info:
        load_points_text("points:\n  P1: {x: 1, y: 2\n", "cell.yaml")
    assert "line" in info.value.key and "column" in info.value.key


def test_missing_file(tmp_path):
    with pytest.raises(RobotFileError, match="file not found"):
        load_points(tmp_path / "nope.yaml")


def test_empty_file_has_no_points():
    assert load_points_text("") == {} and load_points_text("points:\n") == {}


def test_writer_refuses_bad_names():
    with pytest.raises(ValueError):
        points_to_text({"1bad": Point(0, 0, 0)})
    with pytest.raises(ValueError):
        points_to_text({"a": Point(0, 0, 0), "A": Point(0, 0, 0)})


def test_a_points_file_over_the_bound_is_refused_with_the_bound(tmp_path):
    from scara_tui.language.points import MAX_POINTS_BYTES

    path = tmp_path / "huge.yaml"
    path.write_text("points:\n" + "#" * MAX_POINTS_BYTES)
    with pytest.raises(RobotFileError) as info:
        load_points(path)
    assert str(MAX_POINTS_BYTES) in info.value.message and info.value.path == str(path)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs on this system")
def test_a_fifo_in_place_of_the_default_points_file_is_reported_not_ignored(tmp_path):
    from scara_tui.engine import load_robot
    from scara_tui.language.diagnostics import ProgramError
    from scara_tui.language.interpreter import Interpreter

    os.mkfifo(tmp_path / "points.yaml")
    interpreter = Interpreter(load_robot(), folder=tmp_path)
    with pytest.raises(ProgramError) as info:
        interpreter.execute_program("GO P1\n", "t.prg")
    assert "is not a regular file" in str(info.value)


# ------------------------------------------------------------------ bounds
@pytest.mark.parametrize(("field", "value", "words"), [
    ("x", "100001.0", "at most 100000"), ("y", "-100000.5", "at least -100000"),
    ("z", "1.0e+300", "at most 100000"), ("roll", "-1.0e+6", "at least -100000"),
])
def test_coordinates_beyond_the_languages_bounds_are_located_errors_with_the_bound(field, value, words):
    from scara_tui.language.points import MAX_COORDINATE_MM, MAX_ROLL_DEG
    from scara_tui.runs.check import check_text

    assert MAX_COORDINATE_MM == 100_000.0 and MAX_ROLL_DEG == 100_000.0
    fields = {"x": "1.0", "y": "2.0", "z": "3.0", "roll": "0.0", field: value}
    text = "points:\n  P0: {x: 1.0, y: 2.0, z: 3.0}\n  P1: {" + ", ".join(f"{k}: {v}" for k, v in fields.items()) + "}\n"
    with pytest.raises(RobotFileError) as info:
        load_points_text(text, "cell.yaml")
    assert info.value.key == f"points.P1.{field}" and words in info.value.message
    (d,) = check_text(text, "points.yaml")
    assert d.line == 3 and d.column == text.splitlines()[2].index(f"{field}:") + 1


def test_coordinates_at_the_bounds_are_accepted():
    text = "points:\n  P1: {x: 100000.0, y: -100000.0, z: 0.0, roll: -100000.0}\n"
    assert load_points_text(text)["P1"].coordinates() == (100_000.0, -100_000.0, 0.0, -100_000.0)


def test_the_language_refuses_computed_points_at_the_same_bound():
    from scara_tui.language import compiler, points

    assert compiler.MAX_COORDINATE_MM is points.MAX_COORDINATE_MM
    assert compiler.MAX_ROLL_DEG is points.MAX_ROLL_DEG


# ------------------------------------------------------------- parse once
def _count_points_parses(monkeypatch):
    """Count the YAML parses of points files (texts in the points format)."""
    import yaml

    parsed = []
    real = yaml.load

    def counting(stream, Loader):
        if isinstance(stream, str) and "scara-points/1" in stream:
            parsed.append(len(stream))
        return real(stream, Loader=Loader)

    monkeypatch.setattr(yaml, "load", counting)
    return parsed


def _workspace(tmp_path, count=2000):
    save_points(tmp_path / "points.yaml", {f"P{i}": Point(300.0 + i % 50, i % 40, 200.0, 0.0)
                                           for i in range(count)})
    program = tmp_path / "prog.prg"
    program.write_text("GO P1\nPOINTS \"points.yaml\"\nGO P7\n")
    return program


def test_scara_tui_check_parses_the_points_file_once(tmp_path, monkeypatch, capsys):
    from scara_tui.cli.main import main

    program = _workspace(tmp_path)
    parsed = _count_points_parses(monkeypatch)
    assert main(["check", str(program)]) == 0, capsys.readouterr()
    assert len(parsed) == 1


def test_an_interpreter_parses_an_unchanged_points_file_once_for_every_program(tmp_path, monkeypatch):
    from scara_tui.engine import load_robot
    from scara_tui.language.interpreter import Interpreter

    program = _workspace(tmp_path)
    parsed = _count_points_parses(monkeypatch)
    interpreter = Interpreter(load_robot(), folder=tmp_path)
    for _ in range(3):
        interpreter.check_program(program.read_text(), "prog.prg")
        interpreter.execute_program(program.read_text(), "prog.prg")
    assert len(parsed) == 1


def test_a_changed_points_file_is_read_again_even_with_the_same_size_and_time(tmp_path, monkeypatch):
    path = tmp_path / "points.yaml"
    save_points(path, {"P1": Point(300.0, 0.0, 200.0, 0.0)})
    before = os.stat(path)
    assert load_points(path)["P1"].x == 300.0
    path.write_text(path.read_text().replace("300.0", "301.0"))
    os.utime(path, ns=(before.st_atime_ns, before.st_mtime_ns))
    assert os.stat(path).st_size == before.st_size
    assert load_points(path)["P1"].x == 301.0


def test_the_points_of_a_cached_file_are_the_callers_own(tmp_path):
    path = tmp_path / "points.yaml"
    save_points(path, {"P1": Point(300.0, 0.0, 200.0, 0.0)})
    first = load_points(path)
    first["P2"] = Point(1, 2, 3)
    del first["P1"]
    assert list(load_points(path)) == ["P1"]


def test_a_malformed_points_file_is_parsed_once_and_always_refused_naming_itself(tmp_path, monkeypatch):
    path = tmp_path / "points.yaml"
    path.write_text("format: scara-points/1\npoints:\n  P1: {x: 1.0, y: 2.0, z: nope}\n")
    parsed = _count_points_parses(monkeypatch)
    for name in (path, str(path), path):
        with pytest.raises(RobotFileError) as info:
            load_points(name)
        assert info.value.path == str(path) and info.value.key == "points.P1.z"
    assert len(parsed) == 1
