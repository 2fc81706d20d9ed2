"""File operations of the file manager (no screen): confinement and plain-word errors."""

from __future__ import annotations

import errno
import os

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from screen_support import make_workspace

from scara_tui.workspace.files import (
    check_name,
    classify,
    copy_file,
    delete_file,
    list_folder,
    new_file,
    plain_reason,
    preview,
    read_text,
    rename_file,
)
from scara_tui.workspace.folder import Workspace, WorkspaceError


@pytest.fixture
def workspace(tmp_path):
    return Workspace(make_workspace(tmp_path / "ws"))


def test_listing_puts_folders_first_and_hides_dot_files(workspace):
    (workspace.folder / ".scara-recovery").mkdir()
    (workspace.folder / ".demo.prg.123.tmp").write_text("partial")
    names = [e.name for e in list_folder(workspace)]
    assert names == ["results", "demo.prg", "other.prg", "points.yaml"]
    kinds = {e.name: e.kind for e in list_folder(workspace)}
    assert kinds == {"results": "folder", "demo.prg": "program", "other.prg": "program",
                     "points.yaml": "points"}
    assert [e.relative for e in list_folder(workspace, "results")] == ["results/run1.csv"]
    assert list_folder(workspace, "results")[0].kind == "result"


def test_kinds_by_name():
    assert classify("robot.yaml") == "robot" and classify("big.robot.yaml") == "robot"
    assert classify("workcell.yaml") == "workcell" and classify("notes.txt") == "text"
    assert classify("results/x.yaml") == "result" and classify("a.bin") == "other"


def test_links_leading_outside_are_listed_but_unusable(workspace, tmp_path):
    outside = tmp_path / "secret.txt"
    outside.write_text("secret")
    os.symlink(outside, workspace.folder / "leak.prg")
    os.symlink(tmp_path, workspace.folder / "up")
    entries = {e.name: e for e in list_folder(workspace)}
    assert entries["leak.prg"].kind == "outside link" and not entries["leak.prg"].usable
    assert entries["up"].kind == "outside link"
    for operation in (lambda: read_text(workspace, "leak.prg"),
                      lambda: preview(workspace, "leak.prg"),
                      lambda: copy_file(workspace, "leak.prg", "mine.prg"),
                      lambda: rename_file(workspace, "leak.prg", "x.prg"),
                      lambda: delete_file(workspace, "leak.prg"),
                      lambda: list_folder(workspace, "up"),
                      lambda: new_file(workspace, "up", "x.prg")):
        with pytest.raises(WorkspaceError, match="outside"):
            operation()
    assert outside.read_text() == "secret"


@pytest.mark.parametrize("bad", ["", "  ", ".", "..", "../x.prg", "a/b.prg", "/etc/passwd",
                                 "a\\b", ".hidden", "tab\there", "x" * 300])
def test_names_that_are_not_one_plain_file_name_are_refused(workspace, bad):
    with pytest.raises(WorkspaceError):
        check_name(bad)
    with pytest.raises(WorkspaceError):
        new_file(workspace, "", bad)
    with pytest.raises(WorkspaceError):
        rename_file(workspace, "demo.prg", bad)
    assert (workspace.folder / "demo.prg").exists()


@pytest.mark.parametrize("folder", ["..", "/tmp", "../ws", "results/../.."])
def test_folders_outside_are_refused(workspace, folder):
    with pytest.raises(WorkspaceError):
        list_folder(workspace, folder)


@settings(max_examples=100, deadline=None)
@given(st.text(max_size=40))
def test_no_name_ever_creates_a_file_outside(tmp_path_factory, name):
    root = tmp_path_factory.mktemp("root")
    workspace = Workspace(root / "ws")
    try:
        created = new_file(workspace, "", name)
    except WorkspaceError:
        created = None
    if created is not None:
        assert created.parent == workspace.folder
    outside = [p for p in root.iterdir() if p.name != "ws"]
    assert outside == []


def test_new_copy_rename_delete(workspace):
    path = new_file(workspace, "", "pick")
    assert path.name == "pick.prg" and "pick.prg" in path.read_text()
    with pytest.raises(WorkspaceError, match="already exists"):
        new_file(workspace, "", "pick.prg")
    copy = copy_file(workspace, "pick.prg", "pick2.prg")
    assert copy.read_text() == path.read_text()
    with pytest.raises(WorkspaceError, match="already exists"):
        copy_file(workspace, "pick.prg", "demo.prg")
    renamed = rename_file(workspace, "pick2.prg", "place.prg")
    assert renamed.exists() and not copy.exists()
    with pytest.raises(WorkspaceError, match="already exists"):
        rename_file(workspace, "place.prg", "demo.prg")
    assert (workspace.folder / "demo.prg").read_text().startswith("'")
    delete_file(workspace, "place.prg")
    assert not renamed.exists()
    with pytest.raises(WorkspaceError, match="does not exist"):
        delete_file(workspace, "place.prg")


def test_copy_under_a_bare_name_keeps_the_source_suffix(workspace):
    assert copy_file(workspace, "demo.prg", "demo2").name == "demo2.prg"
    assert classify("demo2.prg") == "program"
    (workspace.folder / "arm.robot.yaml").write_text("x: 1\n")
    assert copy_file(workspace, "arm.robot.yaml", "mine").name == "mine.robot.yaml"
    assert copy_file(workspace, "demo.prg", "notes.txt").name == "notes.txt"   # given suffix wins
    assert copy_file(workspace, "results", "results2").name == "results2"     # folders unchanged


def test_folders_copy_rename_and_delete_with_contents(workspace):
    copy_file(workspace, "results", "results_old")
    assert (workspace.folder / "results_old" / "run1.csv").exists()
    new_file(workspace, "results_old", "notes.txt", "hello")
    rename_file(workspace, "results_old", "archive")
    assert (workspace.folder / "archive" / "notes.txt").read_text() == "hello"
    delete_file(workspace, "archive")
    assert not (workspace.folder / "archive").exists()
    for itself in ("", "."):
        with pytest.raises(WorkspaceError):
            delete_file(workspace, itself)


def test_deleting_a_link_inside_removes_the_link_not_its_target(workspace):
    os.symlink(workspace.folder / "demo.prg", workspace.folder / "alias.prg")
    delete_file(workspace, "alias.prg")
    assert not (workspace.folder / "alias.prg").is_symlink()
    assert (workspace.folder / "demo.prg").exists()


def test_system_errors_are_told_in_plain_words(workspace, monkeypatch):
    import scara_tui.workspace.files as module

    def failing(*_args, **_kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(module.shutil, "copy2", failing)
    with pytest.raises(WorkspaceError, match="cannot copy demo.prg: the disk is full"):
        copy_file(workspace, "demo.prg", "x.prg")
    monkeypatch.setattr(module.os, "rename", lambda *a: (_ for _ in ()).throw(OSError(errno.EACCES, "x")))
    with pytest.raises(WorkspaceError, match="cannot rename demo.prg: permission denied"):
        rename_file(workspace, "demo.prg", "y.prg")
    assert plain_reason(OSError(errno.EROFS, "Read-only file system")) == "the file system is read-only"


def test_text_reading_refuses_binary_and_non_utf8(workspace):
    (workspace.folder / "blob.bin").write_bytes(b"\x00\x01\x02")
    (workspace.folder / "latin.txt").write_bytes("é".encode("latin-1"))
    with pytest.raises(WorkspaceError, match="binary"):
        read_text(workspace, "blob.bin")
    with pytest.raises(WorkspaceError, match="UTF-8"):
        read_text(workspace, "latin.txt")
    assert "binary file" in preview(workspace, "blob.bin")
    assert "run1.csv" in preview(workspace, "results")
