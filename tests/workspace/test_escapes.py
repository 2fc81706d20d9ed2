"""Links leading outside the workspace are neither read nor written by any workspace or
teaching module (points, results, recovery, keymap, robot, workcell, demo, programs)."""

from __future__ import annotations

import json
import os

import pytest
from screen_support import make_workspace

from scara_tui.core.errors import ScaraError
from scara_tui.language.points import Point, points_to_text
from scara_tui.teaching import PointsFile, TeachError
from scara_tui.workspace.folder import Workspace, WorkspaceError
from scara_tui.workspace.recovery import SCHEMA, Autosaver, RecoveryStore

OUTSIDE_POINTS = points_to_text({"SECRET": Point(1.0, 2.0, 3.0, 0.0, "right")})


@pytest.fixture
def workspace(tmp_path) -> Workspace:
    return Workspace(make_workspace(tmp_path / "ws"))


@pytest.fixture
def outside(tmp_path):
    folder = tmp_path / "outside"
    folder.mkdir()
    return folder


def test_points_linked_outside_are_neither_read_nor_overwritten(workspace, outside):
    target = outside / "points.yaml"
    target.write_text(OUTSIDE_POINTS)
    workspace.points_path.unlink()
    os.symlink(target, workspace.points_path)
    with pytest.raises(TeachError, match="outside the workspace"):
        PointsFile(workspace.points_path)
    points = PointsFile(workspace.points_path, load=False)    # what TEACH opens after the refusal
    assert points.book.names() == []
    points.book.record("P1", Point(300.0, 0.0, 100.0, 0.0, "right"))
    with pytest.raises(TeachError, match="outside the workspace"):
        points.save(force=True)
    with pytest.raises(TeachError, match="outside the workspace"):
        points.merge()
    assert target.read_text() == OUTSIDE_POINTS


def test_points_linked_inside_are_still_followed(workspace):
    (workspace.folder / "sub").mkdir()
    workspace.points_path.rename(workspace.folder / "sub" / "shared.yaml")
    os.symlink("sub/shared.yaml", workspace.points_path)
    points = PointsFile(workspace.points_path)
    assert points.book.names() == ["P1"]
    points.book.record("P2", Point(300.0, 0.0, 100.0, 0.0, "right"))
    points.save()
    assert workspace.points_path.is_symlink()
    assert "P2" in (workspace.folder / "sub" / "shared.yaml").read_text()


def test_results_folder_linked_outside_is_refused_and_left_alone(tmp_path, outside):
    folder = make_workspace(tmp_path / "ws")
    (folder / "results" / "run1.csv").unlink()
    (folder / "results").rmdir()
    os.symlink(outside, folder / "results")
    stale = outside / ".run.csv.abcdefgh.tmp"      # looks like a killed save's temporary
    stale.write_text("someone else's file")
    workspace = Workspace(folder)
    assert stale.exists()
    with pytest.raises(WorkspaceError, match="results.*outside the workspace"):
        workspace.export_folder()
    assert list(outside.iterdir()) == [stale]


def test_results_folder_inside_is_the_export_folder(workspace):
    assert workspace.export_folder() == workspace.folder / "results"
    (workspace.folder / "results" / "run1.csv").unlink()
    (workspace.folder / "results").rmdir()
    assert workspace.export_folder() == workspace.folder / "results"   # created by the export


def _record(relative: str) -> str:
    return json.dumps({"schema": SCHEMA, "file": relative, "saved_at": 1.0,
                       "base_sha256": None, "text": "' recovered\n"})


def test_recovery_folder_linked_outside_gets_no_autosave_and_is_not_read(workspace, outside):
    (outside / "demo.prg.recovery").write_text(_record("demo.prg"))
    os.symlink(outside, workspace.folder / ".scara-recovery")
    store = RecoveryStore(workspace.folder)
    assert store.pending() == []
    assert store.load("demo.prg") is None
    with pytest.raises(ScaraError, match="outside the workspace"):
        store.save("demo.prg", "HOME\n", None)
    saver = Autosaver(store, lambda: "demo.prg", lambda: "HOME\n", lambda: True, lambda: None)
    assert saver.maybe_save() is False
    assert "outside the workspace" in str(saver.last_error)
    store.discard("demo.prg")
    assert sorted(p.name for p in outside.iterdir()) == ["demo.prg.recovery"]
    assert (outside / "demo.prg.recovery").read_text() == _record("demo.prg")


def test_recovery_file_linked_outside_is_not_read_nor_written(workspace, outside):
    (outside / "secret.json").write_text(_record("demo.prg"))
    store = RecoveryStore(workspace.folder)
    store.folder.mkdir()
    os.symlink(outside / "secret.json", store.path_for("demo.prg"))
    assert store.pending() == [] and store.load("demo.prg") is None
    with pytest.raises(ScaraError, match="outside the workspace"):
        store.save("demo.prg", "HOME\n", None)
    assert (outside / "secret.json").read_text() == _record("demo.prg")


def test_recovery_round_trip_inside(workspace):
    store = RecoveryStore(workspace.folder)
    store.save("demo.prg", "HOME\n", None)
    assert store.load("demo.prg").text == "HOME\n"
    assert [r.relative for r in store.pending()] == ["demo.prg"]
    store.discard("demo.prg")
    assert store.pending() == [] and not store.folder.exists()


def test_keymap_robot_and_workcell_linked_outside_are_refused(tmp_path, outside):
    folder = make_workspace(tmp_path / "ws")
    (outside / "keymap.yaml").write_text("menu.teach: f12\n")
    os.symlink(outside / "keymap.yaml", folder / "keymap.yaml")
    (outside / "workcell.yaml").write_text("format: nothing\n")
    os.symlink(outside / "workcell.yaml", folder / "workcell.yaml")
    workspace = Workspace(folder)
    with pytest.raises(WorkspaceError, match="keymap.yaml.*outside the workspace"):
        workspace.keymap()
    with pytest.raises(WorkspaceError, match="workcell.yaml.*outside the workspace"):
        workspace.workcell_file()
    assert workspace.workcell_path is None        # the bundled workcell, never the outside file
    from scara_tui.engine.robot_file import default_robot_text

    (outside / "robot.yaml").write_text(default_robot_text())
    os.symlink(outside / "robot.yaml", folder / "robot.yaml")
    with pytest.raises(WorkspaceError, match="robot.yaml.*outside the workspace"):
        Workspace(folder)


def test_demo_is_never_copied_through_a_link(tmp_path, outside):
    folder = tmp_path / "ws"
    folder.mkdir()
    os.symlink(outside / "demo.prg", folder / "demo.prg")         # dangling, leading outside
    workspace = Workspace(folder)
    copied = workspace.install_demo()
    assert not (outside / "demo.prg").exists()
    assert (folder / "demo.prg") not in copied and copied
    assert (folder / "points.yaml").is_file()


def test_programs_leave_out_links_leading_outside_and_loops(workspace, outside):
    (outside / "evil.prg").write_text("HOME\n")
    os.symlink(outside / "evil.prg", workspace.folder / "evil.prg")
    os.symlink("loop.prg", workspace.folder / "loop.prg")
    assert [p.name for p in workspace.programs()] == ["demo.prg", "other.prg"]
