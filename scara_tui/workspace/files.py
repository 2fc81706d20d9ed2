"""File management inside a workspace (no Textual here): list, new, copy, rename, delete, preview.

Every path goes through :meth:`Workspace.resolve`, so nothing here reaches outside the
workspace folder (no ``..``, no absolute paths, no symlink that leads out, no link loop). New
names are plain file names (no folders, no separators). System errors become
:class:`~scara_tui.workspace.folder.WorkspaceError` with the reason in plain words.

Reading never waits and is always bounded: the editor's text comes through
:func:`scara_tui.core.fileio.read_bounded` (regular files only, at most :func:`edit_limit`
bytes: 1 MB for a program, 2 MB for points and other text, 1 MB for robot and workcell
files), the preview reads at most :data:`PREVIEW_BYTES` of a regular file, and a FIFO, a
device or a socket is named as such instead of being opened.
"""

from __future__ import annotations

import errno
import os
import shutil
import stat
from dataclasses import dataclass
from pathlib import Path, PurePosixPath

from scara_tui.core.errors import ScaraError
from scara_tui.core.fileio import UnreadableFile, read_bounded, read_prefix
from scara_tui.core.text import without_byte_order_mark
from scara_tui.core.yaml_files import MAX_YAML_BYTES
from scara_tui.language.points import MAX_POINTS_BYTES
from scara_tui.workspace.folder import (
    POINTS_FILE,
    PROGRAM_SUFFIX,
    RESULTS_FOLDER,
    ROBOT_FILE,
    WORKCELL_FILE,
    Workspace,
    WorkspaceError,
)

#: Most bytes of a file the preview pane reads and shows (the start of a longer file).
PREVIEW_BYTES = 20_000
PREVIEW_CHARS = PREVIEW_BYTES   # the former name
#: Largest program the editor opens (bytes): the bound of ``scara_tui.runs.inputs.MAX_PROGRAM_BYTES``
#: (runs sit above this layer; tests/workspace checks that both agree).
MAX_PROGRAM_BYTES = 1_000_000
#: Largest other text file the editor opens (bytes), as large as a points file may be.
MAX_TEXT_BYTES = 2_000_000
#: The editor's bound per kind of file (bytes); other kinds get :data:`MAX_TEXT_BYTES`.
EDIT_LIMITS = {"program": MAX_PROGRAM_BYTES, "points": MAX_POINTS_BYTES,
               "robot": MAX_YAML_BYTES, "workcell": MAX_YAML_BYTES}
_WHAT = {"program": "a program", "points": "a points file", "robot": "a robot file",
         "workcell": "a workcell file"}

KINDS = ("folder", "program", "points", "robot", "workcell", "result", "text", "other",
         "outside link")

_NEW_PROGRAM = """' {name}
' Points come from points.yaml (taught in TEACH); units: mm, degrees.
SPEED 50
HOME
"""

_REASONS = {
    errno.EACCES: "permission denied",
    errno.EPERM: "the system does not allow it (permission)",
    errno.ENOSPC: "the disk is full",
    errno.EDQUOT: "the disk quota is exhausted",
    errno.EROFS: "the file system is read-only",
    errno.EEXIST: "a file with that name already exists",
    errno.ENOENT: "it does not exist (any more)",
    errno.ENOTEMPTY: "the folder is not empty",
    errno.EISDIR: "it is a folder",
    errno.ENOTDIR: "it is not a folder",
    errno.ENAMETOOLONG: "the name is too long",
    errno.EBUSY: "it is in use",
    errno.EIO: "an input/output error occurred on the disk",
}


def plain_reason(exc: OSError | ScaraError) -> str:
    """What an OSError means, in words a user can act on (a ScaraError's own message as is)."""
    if not isinstance(exc, OSError):
        return str(exc)
    if exc.errno in _REASONS:
        return _REASONS[exc.errno]
    return (exc.strerror or str(exc)).lower()


def edit_limit(relative: str | PurePosixPath) -> int:
    """The largest size (bytes) :func:`read_text` accepts for this file, by its kind."""
    return EDIT_LIMITS.get(classify(relative), MAX_TEXT_BYTES)


def _is_link_loop(path: str | os.PathLike[str]) -> bool:
    """True when ``path`` is a symbolic link that never reaches a file (a loop)."""
    try:
        os.stat(path)
    except OSError as exc:
        return exc.errno == errno.ELOOP
    return False


def _failure(action: str, name: str, exc: OSError) -> WorkspaceError:
    return WorkspaceError(f"cannot {action} {name}: {plain_reason(exc)}")


@dataclass(frozen=True)
class Entry:
    """One row of the file manager.

    Attributes
    ----------
    name : str
        The file or folder name.
    relative : str
        Path relative to the workspace (POSIX separators).
    kind : str
        One of :data:`KINDS`.
    size : int or None
        Bytes (files only).
    modified : float or None
        Modification time, seconds since the epoch.
    """

    name: str
    relative: str
    kind: str
    size: int | None
    modified: float | None

    @property
    def is_folder(self) -> bool:
        return self.kind == "folder"

    @property
    def usable(self) -> bool:
        """False for links that lead outside the workspace."""
        return self.kind != "outside link"


def classify(relative: str | PurePosixPath, is_folder: bool = False) -> str:
    """The kind of a workspace file from its name and place."""
    if is_folder:
        return "folder"
    path = PurePosixPath(relative)
    name = path.name.lower()
    if name.endswith(PROGRAM_SUFFIX):
        return "program"
    if name == POINTS_FILE or name.endswith(".points.yaml"):
        return "points"
    if name == ROBOT_FILE or name.endswith(".robot.yaml"):
        return "robot"
    if name == WORKCELL_FILE or name.endswith(".workcell.yaml"):
        return "workcell"
    if path.parts[:1] == (RESULTS_FOLDER,) or name.endswith((".json", ".csv", ".svg")):
        return "result"
    if name.endswith((".yaml", ".yml", ".txt", ".md")):
        return "text"
    return "other"


def _folder_path(workspace: Workspace, folder: str) -> Path:
    path = workspace.resolve(folder) if folder else workspace.folder
    if not path.is_dir():
        raise WorkspaceError(f"{folder or '.'}: is not a folder in the workspace")
    return path


def list_folder(workspace: Workspace, folder: str = "") -> list[Entry]:
    """The entries of a workspace folder: folders first, then files, by name.

    Hidden entries (names starting with ``.``, e.g. recovery files and temporary files of
    atomic saves) are left out. Links leading outside the workspace are listed with kind
    ``"outside link"`` and cannot be used.
    """
    base = _folder_path(workspace, folder)
    entries: list[Entry] = []
    try:
        children = list(os.scandir(base))
    except OSError as exc:
        raise _failure("list", folder or "the workspace", exc) from None
    for child in children:
        if child.name.startswith("."):
            continue
        relative = f"{folder}/{child.name}" if folder else child.name
        try:
            workspace.resolve(relative)
        except WorkspaceError:
            if _is_link_loop(child.path):   # listed (and deletable); reading it says why not
                entries.append(Entry(child.name, relative, classify(relative), None, None))
            else:
                entries.append(Entry(child.name, relative, "outside link", None, None))
            continue
        try:
            info = os.stat(child.path)
        except OSError:
            entries.append(Entry(child.name, relative, "other", None, None))
            continue
        is_folder = child.is_dir()
        entries.append(Entry(child.name, relative, classify(relative, is_folder),
                             None if is_folder else info.st_size, info.st_mtime))
    entries.sort(key=lambda e: (not e.is_folder, e.name.lower()))
    return entries


def check_name(name: str) -> str:
    """A new file name, stripped; refuses names that are not one plain file name.

    Raises
    ------
    WorkspaceError
        For empty names, ``.``/``..``, separators, leading dots, control characters.
    """
    name = name.strip()
    if not name:
        raise WorkspaceError("the name is empty")
    if name in (".", ".."):
        raise WorkspaceError(f"'{name}' is not a file name")
    if "/" in name or "\\" in name:
        raise WorkspaceError(f"'{name}': give a plain file name, without folders or '/'")
    if name.startswith("."):
        raise WorkspaceError(f"'{name}': names starting with '.' are hidden and not allowed")
    if any(not ch.isprintable() for ch in name):
        raise WorkspaceError(f"{name!r}: the name contains control characters")
    if len(name.encode("utf-8")) > 255:
        raise WorkspaceError("the name is too long (at most 255 bytes)")
    return name


def _inside(workspace: Workspace, relative: str) -> Path:
    """The path of ``relative`` as named (a link stays a link), after checking it stays inside."""
    workspace.resolve(relative)
    return workspace.folder / relative


def parent_folder(relative: str) -> str:
    """The folder holding ``relative`` ("" for the workspace itself)."""
    parent = str(PurePosixPath(relative).parent)
    return "" if parent == "." else parent


def _target(workspace: Workspace, folder_relative: str, name: str) -> tuple[str, Path]:
    name = check_name(name)
    relative = f"{folder_relative}/{name}" if folder_relative else name
    path = _inside(workspace, relative)
    if path.exists() or path.is_symlink():
        raise WorkspaceError(f"{relative}: a file with that name already exists")
    return relative, path


def new_file(workspace: Workspace, folder: str, name: str, text: str | None = None) -> Path:
    """Create a new file (``.prg`` added to names without a suffix) and return its path.

    A new program gets a short commented template unless ``text`` is given.
    """
    name = check_name(name)
    if "." not in name:
        name += PROGRAM_SUFFIX
    _folder_path(workspace, folder)
    relative, path = _target(workspace, folder, name)
    if text is None:
        text = _NEW_PROGRAM.format(name=name) if name.endswith(PROGRAM_SUFFIX) else ""
    try:
        with open(path, "x", encoding="utf-8", newline="") as handle:
            handle.write(text)
    except OSError as exc:
        try:
            if path.exists() and path.stat().st_size == 0 and text:
                path.unlink()
        except OSError:
            pass
        raise _failure("create", relative, exc) from None
    return path


def source_suffix(name: str) -> str:
    """The whole suffix of a file name (``.robot.yaml`` for ``fara.robot.yaml``; "" for none)."""
    stem, dot, rest = name.lstrip(".").partition(".")
    return f".{rest}" if dot and stem and rest else ""


def _keeping_suffix(source: Path, new_name: str) -> str:
    """``new_name`` with the suffix of the file ``source`` added when it has none of its own."""
    if source.is_dir() or "." in new_name:
        return new_name
    return new_name + source_suffix(source.name)


def copy_file(workspace: Workspace, relative: str, new_name: str) -> Path:
    """Copy a file (or a folder with its contents) beside itself under a new name.

    A file copied under a name without a suffix keeps the source's suffix (all of it:
    ``fara.robot.yaml`` copied as ``mine`` becomes ``mine.robot.yaml``), as New adds ``.prg``.
    """
    source = workspace.resolve(relative)
    if not source.exists():
        raise WorkspaceError(f"{relative}: it does not exist (any more)")
    if not source.is_dir() and not source.is_file():
        raise WorkspaceError(f"cannot copy {relative}: it is not a regular file (a device, a FIFO or a socket)")
    new_name = _keeping_suffix(source, check_name(new_name))
    _target_relative, target = _target(workspace, parent_folder(relative), new_name)
    try:
        # Both paths passed Workspace.resolve; links inside a copied folder are copied as
        # links, never followed, and only regular files are copied (no FIFO, no device).
        if source.is_dir():
            shutil.copytree(source, target, symlinks=True, copy_function=_copy_regular)
        else:
            shutil.copy2(source, target)
    except OSError as exc:
        raise _failure("copy", relative, exc) from None
    except shutil.Error as exc:  # copytree collects per-file errors
        raise WorkspaceError(f"cannot copy {relative}: {exc.args[0][0][2] if exc.args and exc.args[0] else exc}") from None
    return target


def _copy_regular(source: str, target: str) -> str:
    """copytree's copy of one file: regular files only (a FIFO would wait, a device never end)."""
    if not stat.S_ISREG(os.stat(source).st_mode):
        raise OSError(errno.EINVAL, "it is not a regular file (a device, a FIFO or a socket)", source)
    return shutil.copy2(source, target)


def rename_file(workspace: Workspace, relative: str, new_name: str) -> Path:
    """Rename a file or folder in place (same folder).

    A file renamed to a name without a suffix keeps its suffix, as a copy does (``cell_b``
    for ``cell_a.prg`` is ``cell_b.prg``).
    """
    source = _inside(workspace, relative)
    if not (source.exists() or source.is_symlink()):
        raise WorkspaceError(f"{relative}: it does not exist (any more)")
    new_name = _keeping_suffix(source, check_name(new_name))
    _target_relative, target = _target(workspace, parent_folder(relative), new_name)
    try:
        os.rename(source, target)
    except OSError as exc:
        raise _failure("rename", relative, exc) from None
    return target


def delete_file(workspace: Workspace, relative: str) -> None:
    """Delete a file, or a folder with everything in it (links inside are removed, not followed).

    A symbolic link loop (in a folder of the workspace) is deleted as the link it is.
    """
    if not relative or relative in (".", "/"):
        raise WorkspaceError("the workspace folder itself cannot be deleted")
    try:
        path = _inside(workspace, relative)
    except WorkspaceError:
        path = workspace.resolve(parent_folder(relative) or ".") / PurePosixPath(relative).name
        if not (path.is_symlink() and _is_link_loop(path)):
            raise
    else:
        if path.resolve() == workspace.folder:
            raise WorkspaceError("the workspace folder itself cannot be deleted")
    try:
        if path.is_dir() and not path.is_symlink():
            shutil.rmtree(path)
        else:
            path.unlink()
    except FileNotFoundError:
        raise WorkspaceError(f"cannot delete {relative}: it does not exist (any more)") from None
    except OSError as exc:
        raise _failure("delete", relative, exc) from None


def describe_contents(workspace: Workspace, relative: str) -> str:
    """What a delete would remove, for the confirmation: ``"demo.prg (1.2 kB)"``, ``"results/ (3 files)"``."""
    path = workspace.resolve(relative)
    if path.is_dir():
        count = sum(len(files) for _root, _dirs, files in os.walk(path))
        return f"the folder {relative}/ and the {count} file(s) in it"
    try:
        size = path.stat().st_size
    except OSError:
        return relative
    return f"{relative} ({format_size(size)})"


def format_size(size: int | None) -> str:
    """``"512 B"``, ``"1.2 kB"``, ``"3.4 MB"``."""
    if size is None:
        return ""
    if size < 1000:
        return f"{size} B"
    if size < 1_000_000:
        return f"{size / 1000:.1f} kB"
    return f"{size / 1_000_000:.1f} MB"


def read_text(workspace: Workspace, relative: str) -> str:
    """The whole text of a workspace file (for the editor), without a UTF-8 byte-order mark
    (the editor saves UTF-8 without one).

    Raises
    ------
    WorkspaceError
        For folders, binary files, unreadable or missing files, FIFOs and devices, files
        larger than :func:`edit_limit`, names leading outside the workspace or into a loop.
    """
    path = workspace.resolve(relative)
    if path.is_dir():
        raise WorkspaceError(f"{relative}: is a folder, not a file")
    kind = classify(relative)
    try:
        data = read_bounded(path, edit_limit(relative), _WHAT.get(kind, "a text file the editor opens"))
    except UnreadableFile as exc:
        reason = "it does not exist (any more)" if exc.message == "file not found" else exc.message
        raise WorkspaceError(f"cannot read {relative}: {reason}") from None
    if b"\x00" in data[:8192]:
        raise WorkspaceError(f"{relative}: is a binary file, not text")
    try:
        return without_byte_order_mark(data.decode("utf-8"))
    except UnicodeDecodeError:
        raise WorkspaceError(f"{relative}: is not a UTF-8 text file") from None


def preview(workspace: Workspace, relative: str) -> str:
    """A text preview of a file or folder for the SHOW pane: at most :data:`PREVIEW_BYTES` of
    a regular file; a FIFO, device or socket is never opened.

    Raises
    ------
    WorkspaceError
        Only for the name (leading outside the workspace, into a link loop); never for the
        file's content, which is described instead.
    """
    path = workspace.resolve(relative)
    if path.is_dir():
        entries = list_folder(workspace, relative)
        if not entries:
            return f"{relative}/ is empty"
        return "\n".join(f"{e.name}{'/' if e.is_folder else ''}  {format_size(e.size)}" for e in entries)
    try:
        data, size = read_prefix(path, PREVIEW_BYTES + 1)
    except UnreadableFile as exc:
        return f"cannot read {relative}: {exc.message}"
    if b"\x00" in data[:8192]:
        return f"{relative}: binary file, {format_size(size)}"
    text = data[:PREVIEW_BYTES].decode("utf-8", errors="replace")
    if len(data) > PREVIEW_BYTES:
        text += "\n… (preview truncated)"
    return text


