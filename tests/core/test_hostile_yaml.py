"""Every YAML kind the project reads (robot, points, workcell, keymap) gives a located error
and never an internal one, whatever a user (or a broken editor) writes into it."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from scara_tui.core.errors import ScaraError
from scara_tui.core.yaml_files import MAX_YAML_DEPTH, load_yaml_text
from scara_tui.engine.robot_file import PLAUSIBLE, load_robot
from scara_tui.engine.workcell import load_workcell
from scara_tui.language.points import load_points
from scara_tui.workspace.folder import Workspace, demo_folder

DATA = Path(demo_folder()).parent
SOURCES = {
    "robot": (DATA / "fara.robot.yaml").read_text(encoding="utf-8"),
    "workcell": (DATA / "default.workcell.yaml").read_text(encoding="utf-8"),
    "points": (Path(demo_folder()) / "points.yaml").read_text(encoding="utf-8"),
    "keymap": '{app.view: "f12", teach.record: "space"}\n',
}


def _load(kind: str, folder: Path, text: str) -> object:
    names = {"robot": "robot.yaml", "workcell": "workcell.yaml", "points": "points.yaml", "keymap": "keymap.yaml"}
    path = folder / names[kind]
    path.write_text(text, encoding="utf-8")
    if kind == "robot":
        return load_robot(path)
    if kind == "workcell":
        return load_workcell(path)
    if kind == "points":
        return load_points(path)
    return Workspace(folder).keymap()


HOSTILE = st.sampled_from([
    "[" * 5000 + "]" * 5000, "{" * 300 + "}" * 300, "9" * 400, "-" + "9" * 400, "1e-320", "1.0e+300",
    ".nan", "-.inf", "!!python/object/apply:os.system ['true']", "&a [*a]", "~", "''", "\0", "\ufeff",
    "\x1b[2J", "- - - -", ": :", "? [a]", "<<: *x", "0x" + "f" * 80, "{a: 1, a: 2}", "[1, 2", "'",
])


@st.composite
def mutated(draw: st.DrawFn, kind: str) -> str:
    lines = SOURCES[kind].splitlines()
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(lines) - 1))
        action = draw(st.sampled_from(["value", "insert", "delete", "duplicate", "text"]))
        if action == "value" and ":" in lines[i]:
            key, _, _ = lines[i].partition(":")
            lines[i] = f"{key}: {draw(HOSTILE)}"
        elif action == "insert":
            lines.insert(i, draw(HOSTILE))
        elif action == "delete" and len(lines) > 1:
            del lines[i]
        elif action == "duplicate":
            lines.insert(i, lines[i])
        else:
            lines[i] = draw(st.text(max_size=40))
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("kind", sorted(SOURCES))
@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_a_mutated_file_loads_or_gives_a_located_error(kind, data, tmp_path_factory):
    folder = tmp_path_factory.mktemp(kind)
    text = data.draw(mutated(kind))
    try:
        _load(kind, folder, text)
    except ScaraError as exc:
        assert str(exc).startswith(str(folder)), f"the error names the file: {exc}"


@pytest.mark.parametrize("kind", sorted(SOURCES))
def test_a_key_given_twice_is_refused_with_both_lines(kind, tmp_path):
    lines = SOURCES[kind].splitlines()
    top_keys = [i for i, line in enumerate(lines) if line[:1].isalpha() and ":" in line]
    if kind == "keymap":
        text = '{app.view: "f12",\n app.view: "f11"}\n'
        first, second = 1, 2
    else:
        i = top_keys[-1]
        text = "\n".join(lines + [lines[i] if lines[i].rstrip().endswith(":") is False else lines[i] + " {}"]) + "\n"
        first, second = i + 1, len(lines) + 1
    with pytest.raises(ScaraError, match=rf"line {second}, column \d+: the key .* is given twice \(first at line {first}\)"):
        _load(kind, tmp_path, text)


def test_a_points_file_with_the_same_point_twice_loses_nothing_silently(tmp_path):
    text = "format: scara-points/1\npoints:\n  P1: {x: 300, y: 0, z: 100}\n  P1: {x: 0, y: 300, z: 100}\n"
    with pytest.raises(ScaraError, match="line 4.*'P1' is given twice"):
        _load("points", tmp_path, text)


def test_nesting_is_bounded_without_recursion():
    deep = "[" * (MAX_YAML_DEPTH + 1) + "]" * (MAX_YAML_DEPTH + 1)
    with pytest.raises(ScaraError, match=f"deeper than {MAX_YAML_DEPTH}"):
        load_yaml_text(deep, "deep.yaml")
    ok = "[" * (MAX_YAML_DEPTH - 1) + "]" * (MAX_YAML_DEPTH - 1)
    assert load_yaml_text(ok, "ok.yaml") is not None


@pytest.mark.parametrize("value, message", [
    ("9" * 400, "too large a number"), ("1.0e-320", "must be 0 or at least 1e-06"),
    ("1.0e+300", "must be at most 10000"),
])
def test_absurd_masses_are_refused_with_the_range(tmp_path, value, message):
    text = re.sub(r"mass_kg: [0-9.]+", f"mass_kg: {value}", SOURCES["robot"], count=1)
    with pytest.raises(ScaraError, match=message):
        _load("robot", tmp_path, text)


def test_every_plausible_range_is_ordered():
    for quantity, (smallest, largest) in PLAUSIBLE.items():
        assert 0.0 <= smallest < largest, quantity


def test_the_bundled_files_load_as_they_are(tmp_path):
    for kind in SOURCES:
        assert _load(kind, tmp_path, SOURCES[kind])
    shutil.rmtree(tmp_path)
