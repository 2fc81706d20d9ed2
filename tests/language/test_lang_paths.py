"""Confinement of file names to a folder (scara_tui.core.paths.resolve_inside) and POINTS's use
of it: every refusal is a PathOutside naming the name, POINTS turns it into a located error,
and no relative name -- with '..', '/', links in and out of the folder -- ever resolves
outside or raises anything else."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from scara_tui.core.errors import ScaraError
from scara_tui.core.paths import PathOutside, resolve_inside
from scara_tui.engine import load_robot
from scara_tui.language.diagnostics import ProgramError
from scara_tui.language.interpreter import Interpreter
from scara_tui.language.points import Point, save_points

ROBOT = load_robot()


@pytest.fixture
def folder(tmp_path):
    """A folder with a points file, a subfolder, links inside and out, and a link loop."""
    inside = tmp_path / "work"
    (inside / "sub").mkdir(parents=True)
    save_points(inside / "points.yaml", {"P1": Point(350, 0, 200, 0)})
    save_points(inside / "sub" / "cell.yaml", {"P2": Point(300, 0, 200, 0)})
    save_points(tmp_path / "secret.yaml", {"S": Point(300, 0, 200, 0)})
    os.symlink(inside / "sub" / "cell.yaml", inside / "good_link.yaml")
    os.symlink(tmp_path / "secret.yaml", inside / "bad_link.yaml")
    os.symlink(tmp_path, inside / "up")
    os.symlink(inside / "loop", inside / "loop")
    os.symlink(inside / "ping", inside / "pong")
    os.symlink(inside / "pong", inside / "ping")
    return inside


def test_names_inside_resolve_to_their_real_path(folder):
    assert resolve_inside(folder, "points.yaml") == (folder / "points.yaml").resolve()
    assert resolve_inside(str(folder), Path("sub/cell.yaml")) == (folder / "sub" / "cell.yaml").resolve()
    assert resolve_inside(folder, "good_link.yaml") == (folder / "sub" / "cell.yaml").resolve()
    assert resolve_inside(folder, "sub/./cell.yaml") == (folder / "sub" / "cell.yaml").resolve()
    assert resolve_inside(folder, "not_yet.yaml") == folder.resolve() / "not_yet.yaml"
    assert resolve_inside(folder, ".") == folder.resolve()


def test_a_folder_reached_through_a_link_is_compared_by_its_real_path(folder, tmp_path):
    os.symlink(folder, tmp_path / "alias")
    assert resolve_inside(tmp_path / "alias", "points.yaml") == (folder / "points.yaml").resolve()


@pytest.mark.parametrize(("name", "words"), [
    ("/etc/passwd", "absolute"),
    ("../secret.yaml", ".."),
    ("sub/../../secret.yaml", ".."),
    ("sub/../points.yaml", ".."),
    ("a\0b", "NUL"),
    ("a" * 256, "255 bytes"),
    ("é" * 128, "255 bytes"),                 # 256 bytes in UTF-8
    ("/".join(["a" * 200] * 21), "4096 bytes"),
    ("loop", "loop of symbolic links"),
    ("loop/x.yaml", "loop of symbolic links"),
    ("ping", "loop of symbolic links"),
    ("bad_link.yaml", "outside"),
    ("up/secret.yaml", "outside"),
    ("up", "outside"),
    ("\udcff\ud800", "not a valid file name"),
])
def test_every_refusal_is_a_path_outside_naming_the_name(folder, name, words):
    with pytest.raises(PathOutside) as caught:
        resolve_inside(folder, name)
    message = str(caught.value)
    assert words in message
    assert name[:20].replace("\0", "\\x00").encode("utf-8", "replace").decode("utf-8") in message \
        or name.startswith("\udcff")
    assert isinstance(caught.value, ScaraError)


def test_the_longest_names_allowed_are_allowed(folder):
    assert resolve_inside(folder, "a" * 255).name == "a" * 255
    assert resolve_inside(folder, "é" * 127 + "a").name == "é" * 127 + "a"


def test_the_message_shows_a_long_name_shortened_and_control_characters_escaped(folder):
    with pytest.raises(PathOutside) as caught:
        resolve_inside(folder, "x" * 3000)
    assert len(str(caught.value)) < 300
    with pytest.raises(PathOutside) as caught:
        resolve_inside(folder, "a\0\x1b[2Jb")
    assert "\x1b" not in str(caught.value) and "\\x1b" in str(caught.value)


# --------------------------------------------------------------------------- POINTS
def error_of(text, folder):
    with pytest.raises(ProgramError) as caught:
        Interpreter(ROBOT, folder=folder).execute_program(text, "t.prg")
    return caught.value.first


@pytest.mark.parametrize(("name", "words"), [
    ("a\\0b", "NUL"),                          # the program holds a real NUL (written below)
    ("loop", "loop of symbolic links"),
    ("a" * 300, "255 bytes"),
    ("bad_link.yaml", "outside"),
    ("../secret.yaml", ".."),
    ("/etc/passwd", "absolute"),
])
def test_points_statement_refusals_are_located_program_errors(folder, name, words):
    name = name.replace("\\0", "\0")
    d = error_of(f'HOME\n  POINTS "{name}"\n', folder)
    assert (d.file, d.line, d.column) == ("t.prg", 2, 3)
    assert d.message.startswith("POINTS") and words in d.message
    assert "Error" not in d.message           # a plain reason, not an exception's repr


def test_points_statement_through_a_link_inside_the_folder_works(folder):
    plan = Interpreter(ROBOT, folder=folder).execute_program('POINTS "good_link.yaml"\nGO P2\n', "t.prg")
    assert plan.motions == 1


def test_points_with_a_name_too_long_for_the_system_is_located(folder):
    # every part short, the whole too long for the operating system once joined to the folder
    name = "/".join(["abcdefgh"] * 450)
    d = error_of(f'POINTS "{name}"', folder)
    assert (d.line, d.column) == (1, 1) and d.message.startswith("POINTS")


# ------------------------------------------------------------------------ property
_parts = st.sampled_from(["..", ".", "sub", "up", "good_link.yaml", "bad_link.yaml", "loop", "ping",
                          "points.yaml", "x", "", "a" * 40, "new", "in_link", "out_link"])


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(parts=st.lists(_parts, min_size=1, max_size=12), lead=st.sampled_from(["", "/", "//", "./"]),
       links=st.lists(st.tuples(st.sampled_from(["in_link", "out_link", "sub/deep"]),
                                st.sampled_from([".", "..", "sub", "../..", "/", "up/work", "loop"])),
                      max_size=3))
def test_no_relative_name_resolves_outside_or_raises_anything_else(folder, parts, lead, links):
    made = []
    try:
        for link, target in links:
            where = folder / link
            if not os.path.lexists(where):
                os.symlink(target, where)
                made.append(where)
        name = lead + "/".join(parts)
        real = folder.resolve()
        try:
            result = resolve_inside(folder, name)
        except PathOutside as refused:
            assert str(refused)
        else:
            assert result == real or real in result.parents
            assert result.is_absolute()
    finally:
        for where in made:
            where.unlink()


def test_a_folder_that_cannot_be_resolved_is_a_path_outside_too(tmp_path):
    os.symlink(tmp_path / "here", tmp_path / "here")
    with pytest.raises(PathOutside, match="points.yaml"):
        resolve_inside(tmp_path / "here", "points.yaml")
    with pytest.raises(PathOutside, match="cannot be resolved"):
        resolve_inside(str(tmp_path) + "\0", "points.yaml")


def test_points_in_a_runaway_loop_is_refused_by_the_points_it_loads(tmp_path, monkeypatch):
    from scara_tui.language import compiler

    monkeypatch.setattr(compiler, "MAX_POINTS_LOADED", 50)
    save_points(tmp_path / "cell.yaml", {f"P{i}": Point(300, i, 200, 0) for i in range(10)})
    interpreter = Interpreter(ROBOT, folder=tmp_path)
    interpreter.check_program('FOR I = 1 TO 5\n  POINTS "cell.yaml"\nNEXT I\n', "t.prg")
    with pytest.raises(ProgramError) as caught:
        interpreter.check_program('FOR I = 1 TO 6\n  POINTS "cell.yaml"\nNEXT I\n', "t.prg")
    d = caught.value.first
    assert (d.line, d.column) == (2, 3) and "more than 50 points" in d.message and "before the loop" in d.hint
