"""FIFOs, devices, huge files and symlink loops in a workspace: refused in plain words,
never waited on, never read whole, never a crash."""

from __future__ import annotations

import os
import stat
import subprocess
import sys
import textwrap

import pytest
from screen_support import make_workspace

from scara_tui.core.errors import ScaraError
from scara_tui.teaching import PointsFile, TeachError
from scara_tui.workspace.files import describe_contents, list_folder, preview, read_text
from scara_tui.workspace.folder import Workspace, WorkspaceError
from scara_tui.workspace.recovery import RecoveryStore


@pytest.fixture
def workspace(tmp_path) -> Workspace:
    return Workspace(make_workspace(tmp_path / "ws"))


def test_a_fifo_program_is_listed_and_refused_without_waiting(workspace, fifo_at):
    feeder = fifo_at(workspace.folder / "pipe.prg")
    assert "pipe.prg" in [e.name for e in list_folder(workspace)]
    assert "not a regular file" in preview(workspace, "pipe.prg")
    with pytest.raises(WorkspaceError, match="pipe.prg.*not a regular file"):
        read_text(workspace, "pipe.prg")
    assert describe_contents(workspace, "pipe.prg").startswith("pipe.prg")
    assert [p.name for p in workspace.programs()] == ["demo.prg", "other.prg"]
    assert feeder.opened == 0, "the FIFO was opened for reading"


def test_a_fifo_points_file_is_refused_without_waiting(workspace, fifo_at):
    workspace.points_path.unlink()
    feeder = fifo_at(workspace.points_path)
    with pytest.raises(TeachError, match="points.yaml.*not a regular file"):
        PointsFile(workspace.points_path)
    points = PointsFile(workspace.points_path, load=False)      # what TEACH opens instead
    assert points.book.names() == []
    with pytest.raises(ScaraError):
        points.save()
    assert feeder.opened == 0, "the FIFO was opened for reading"


def test_a_fifo_recovery_file_is_skipped_without_waiting(workspace, fifo_at):
    store = RecoveryStore(workspace.folder)
    store.folder.mkdir()
    feeder = fifo_at(store.path_for("demo.prg"))
    assert store.pending() == [] and store.load("demo.prg") is None
    assert feeder.opened == 0, "the FIFO was opened for reading"


def test_too_large_points_file_is_refused_before_reading(workspace):
    with open(workspace.points_path, "ab") as handle:
        handle.truncate(3_000_000)                     # sparse: 3 MB of nothing
    with pytest.raises(TeachError, match="points.yaml.*at most 2000000 bytes"):
        PointsFile(workspace.points_path)


_LIMITED_PROLOGUE = """
import os, resource, sys
resource.setrlimit(resource.RLIMIT_AS, (1_500_000_000, 1_500_000_000))
from pathlib import Path
from scara_tui.core.errors import ScaraError
from scara_tui.teaching import PointsFile
from scara_tui.workspace.files import preview, read_text
from scara_tui.workspace.folder import Workspace
from scara_tui.workspace.recovery import RecoveryStore

workspace = Workspace(Path(sys.argv[1]))
try:
    PointsFile(workspace.points_path)
except ScaraError as exc:
    print("points:", exc)
store = RecoveryStore(workspace.folder)
print("recovery:", store.pending(), store.load("demo.prg"))
"""


def run_limited(folder, script: str) -> list[str]:
    """Run ``script`` (after opening the workspace ``folder``) in a process limited to 1.5 GB of
    address space, so a file read whole fails it instead of filling the machine's memory."""
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
    done = subprocess.run([sys.executable, "-c", _LIMITED_PROLOGUE + textwrap.dedent(script), str(folder)],
                          capture_output=True, text=True, env=env, check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    return done.stdout.splitlines()


def test_dev_zero_and_a_sparse_2gb_program_are_never_read_whole(tmp_path):
    folder = make_workspace(tmp_path / "ws")
    (folder / "points.yaml").unlink()
    os.symlink("/dev/zero", folder / "points.yaml")
    (folder / ".scara-recovery").mkdir()
    os.symlink("/dev/zero", folder / ".scara-recovery" / "demo.prg.recovery")
    with open(folder / "huge.prg", "wb") as handle:
        handle.truncate(2_000_000_000)
    lines = run_limited(folder, """
        try:
            read_text(workspace, "huge.prg")
        except ScaraError as exc:
            print("huge:", exc)
    """)
    assert lines[0].startswith("points: ") and "points.yaml" in lines[0]
    assert lines[1] == "recovery: [] None"
    assert lines[2].startswith("huge: cannot read huge.prg") and "at most" in lines[2]


@pytest.mark.skipif(os.geteuid() != 0, reason="making a device file needs root")
def test_a_device_inside_the_workspace_is_not_read(tmp_path):
    folder = make_workspace(tmp_path / "ws")
    (folder / "points.yaml").unlink()
    zero = stat.S_IFCHR | 0o600, os.makedev(1, 5)                 # /dev/zero's twin
    os.mknod(folder / "points.yaml", *zero)
    os.mknod(folder / "zero.prg", *zero)
    (folder / ".scara-recovery").mkdir()
    os.mknod(folder / ".scara-recovery" / "demo.prg.recovery", *zero)
    lines = run_limited(folder, """
        print("preview:", preview(workspace, "zero.prg"))
        try:
            read_text(workspace, "zero.prg")
        except ScaraError as exc:
            print("read:", exc)
    """)
    assert lines[0].startswith("points: ") and "not a regular file" in lines[0]
    assert lines[1] == "recovery: [] None"
    assert lines[2].startswith("preview: cannot read zero.prg") and "not a regular file" in lines[2]
    assert lines[3].startswith("read: cannot read zero.prg") and "not a regular file" in lines[3]


def test_a_sparse_huge_program_previews_its_start_only(workspace):
    with open(workspace.folder / "huge.prg", "wb") as handle:
        handle.write(b"' a big program\nHOME\n")
        handle.truncate(2_000_000_000)
    shown = preview(workspace, "huge.prg")
    assert "binary" in shown and "2000.0 MB" in shown


def test_a_long_text_previews_its_start(workspace):
    (workspace.folder / "long.txt").write_text("x" * 100_000)
    shown = preview(workspace, "long.txt")
    assert shown.startswith("xxx") and shown.endswith("(preview truncated)") and len(shown) < 30_000


def test_a_symlink_loop_is_listed_and_refused_in_plain_words(workspace):
    os.symlink("loop.prg", workspace.folder / "loop.prg")
    os.symlink("b.prg", workspace.folder / "a.prg")
    os.symlink("a.prg", workspace.folder / "b.prg")
    names = [e.name for e in list_folder(workspace)]
    assert {"loop.prg", "a.prg", "b.prg"} <= set(names)
    assert [p.name for p in workspace.programs()] == ["demo.prg", "other.prg"]
    for name in ("loop.prg", "a.prg"):
        with pytest.raises(WorkspaceError, match=f"{name}.*loop"):
            workspace.resolve(name)
        with pytest.raises(WorkspaceError, match=f"{name}.*loop"):
            read_text(workspace, name)
        with pytest.raises(WorkspaceError, match=f"{name}.*loop"):
            preview(workspace, name)


def test_a_symlink_loop_can_be_deleted_as_the_link_it_is(workspace):
    from scara_tui.workspace.files import delete_file

    os.symlink("loop.prg", workspace.folder / "loop.prg")
    delete_file(workspace, "loop.prg")
    assert not os.path.lexists(workspace.folder / "loop.prg")


def test_a_fifo_is_not_copied_neither_alone_nor_in_a_folder(workspace, fifo_at):
    from scara_tui.workspace.files import copy_file

    (workspace.folder / "cell").mkdir()
    (workspace.folder / "cell" / "a.prg").write_text("HOME\n")
    feeder = fifo_at(workspace.folder / "cell" / "pipe.prg")
    with pytest.raises(WorkspaceError, match="cannot copy cell/pipe.prg: it is not a regular file"):
        copy_file(workspace, "cell/pipe.prg", "copy.prg")
    with pytest.raises(WorkspaceError, match="cannot copy cell"):
        copy_file(workspace, "cell", "cell2")
    assert feeder.opened == 0, "the FIFO was opened for reading"


def test_the_editor_bounds_follow_the_kind_of_file(workspace):
    from scara_tui.runs.inputs import MAX_PROGRAM_BYTES
    from scara_tui.workspace import files

    assert files.MAX_PROGRAM_BYTES == MAX_PROGRAM_BYTES
    assert files.edit_limit("a.prg") == 1_000_000 and files.edit_limit("points.yaml") == 2_000_000
    (workspace.folder / "big.prg").write_text("' x\n" * 300_000)          # 1.2 MB
    (workspace.folder / "big.txt").write_text("' x\n" * 300_000)
    with pytest.raises(WorkspaceError, match="big.prg.*a program may be at most 1000000 bytes"):
        read_text(workspace, "big.prg")
    assert len(read_text(workspace, "big.txt")) == 1_200_000


def test_an_autosave_failure_reads_in_plain_words():
    from scara_tui.workspace.files import plain_reason

    assert plain_reason(WorkspaceError('"x" leads outside the workspace')) == '"x" leads outside the workspace'
