"""The workspace never reaches outside its folder; the demo installs without overwriting."""

from __future__ import annotations

import os

import pytest

from scara_tui.workspace.folder import Workspace, WorkspaceError, demo_folder


def test_resolve_refuses_escapes(tmp_path):
    ws = Workspace(tmp_path / "ws")
    outside = tmp_path / "secret.txt"
    outside.write_text("x")
    os.symlink(outside, ws.folder / "link.txt")
    for bad in ("../secret.txt", str(outside), "sub/../../secret.txt", "link.txt"):
        with pytest.raises(WorkspaceError):
            ws.resolve(bad)
    assert ws.resolve("a.prg") == ws.folder / "a.prg"


def test_empty_folder_offers_demo_and_install_never_overwrites(tmp_path):
    ws = Workspace(tmp_path / "new")
    assert ws.is_empty() and ws.default_program() is None
    (ws.folder / "demo.prg").write_text("' mine\n")
    copied = ws.install_demo()
    assert (ws.folder / "demo.prg").read_text() == "' mine\n"
    shipped = {p.name for p in demo_folder().iterdir() if p.is_file() and not p.name.startswith((".", "_"))}
    assert {p.name for p in copied} == (shipped | {"workcell.yaml"}) - {"demo.prg"}
    assert ws.default_program() == ws.folder / "demo.prg"
    # the offer says it copies the workcell: the bundled cell, to edit, used from then on
    from scara_tui.engine.workcell import default_workcell_text

    assert (ws.folder / "workcell.yaml").read_text(encoding="utf-8") == default_workcell_text()
    assert ws.workcell_path == ws.folder / "workcell.yaml"


def test_workspace_robot_file_is_used(tmp_path):
    from scara_tui.engine.robot_file import default_robot_text

    text = default_robot_text().replace("link2_mm: 275", "link2_mm: 300")
    (tmp_path / "robot.yaml").write_text(text)
    assert Workspace(tmp_path).robot.link2 == pytest.approx(0.300)


def test_a_file_is_not_a_workspace(tmp_path):
    (tmp_path / "f").write_text("")
    with pytest.raises(WorkspaceError, match="not a folder"):
        Workspace(tmp_path / "f")


def test_opening_a_workspace_removes_the_halves_of_killed_saves_only(tmp_path):
    folder = tmp_path / "ws"
    (folder / "results").mkdir(parents=True)
    leftovers = [folder / ".points.yaml.k3j_x9q2.tmp", folder / "results" / ".demo_1.json.a1b2c3d4.tmp"]
    kept = [folder / ".demo.prg.swp", folder / "notes.tmp", folder / "demo.prg"]
    for path in leftovers + kept:
        path.write_text("x")
    Workspace(folder)
    assert not any(p.exists() for p in leftovers)
    assert all(p.exists() for p in kept)
