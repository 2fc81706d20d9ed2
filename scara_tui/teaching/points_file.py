"""A point book bound to the workspace's points file, guarding against concurrent edits.

Reading and writing go through the language's ``load_points``/``save_points``; this module adds
the file's stamp (mtime + SHA-256) so a save notices that someone else saved in between.

The file stays inside its folder (the workspace): before every read and write its name passes
:func:`scara_tui.core.paths.resolve_inside`, so a ``points.yaml`` that is a link leading outside
(or into a loop) is neither read nor overwritten. Reading is bounded: the stamp reads the file
through :func:`scara_tui.core.fileio.read_bounded` (a regular file of at most
:data:`~scara_tui.language.points.MAX_POINTS_BYTES`, 2 MB), so a FIFO is never waited on and a
device never read; and only a regular file (or a new one) is written.
"""

from __future__ import annotations

import hashlib
import json
import os
import stat
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from scara_tui.core.errors import RobotFileError
from scara_tui.core.fileio import UnreadableFile, read_bounded
from scara_tui.core.paths import PathOutside, resolve_inside
from scara_tui.language.points import FORMAT, MAX_POINTS_BYTES, Point, load_points, points_from_mapping, save_points
from scara_tui.teaching.merging import MergeResult, merge_points
from scara_tui.teaching.point_book import PointBook, TeachError


# ----------------------------------------------------------------------------- as JSON
def points_to_json(points: Mapping[str, Point]) -> str:
    """A table of points as one JSON document with the points file's structure (format and
    ``points: {name: {x, y, z, roll, hand, note}}``), for recovery files: written on every
    change, so fast for large tables (the YAML writer checks each name with the YAML parser).
    """
    table = {}
    for name, point in points.items():
        entry: dict[str, object] = {"x": point.x, "y": point.y, "z": point.z, "roll": point.roll}
        if point.hand is not None:
            entry["hand"] = point.hand
        if point.note:
            entry["note"] = point.note
        table[name] = entry
    return json.dumps({"format": FORMAT, "points": table})


def points_from_json(text: str, path: str = "<points>") -> dict[str, Point]:
    """The points of :func:`points_to_json`'s text, checked as a points file is.

    Raises
    ------
    RobotFileError
        For text that is not JSON, or points a points file could not hold (the message names
        ``path`` and the key).
    """
    try:
        data = json.loads(text)
    except ValueError as exc:
        raise RobotFileError(path, "", f"not a JSON points table: {exc}") from None
    return points_from_mapping(data, path)


# ----------------------------------------------------------------------------- the file
@dataclass(frozen=True)
class FileStamp:
    """What a file looked like when we last read or wrote it."""

    exists: bool
    mtime_ns: int = 0
    sha256: str = ""

    def same_content(self, other: "FileStamp") -> bool:
        return self.exists == other.exists and self.sha256 == other.sha256


#: The stamp of a file that could not be read: any later readable content counts as a change.
UNREADABLE = FileStamp(True, 0, "unreadable")


def file_stamp(path: str | os.PathLike[str]) -> FileStamp:
    """The file's modification time and content hash (``exists=False`` when missing).

    Raises
    ------
    TeachError
        When the file is not a regular file (a FIFO, a device), is larger than
        :data:`~scara_tui.language.points.MAX_POINTS_BYTES` or cannot be read; the message
        names the file.
    """
    target = Path(path)
    try:
        mtime = os.stat(target).st_mtime_ns
    except FileNotFoundError:
        return FileStamp(False)
    except OSError as exc:
        raise TeachError(f"{target}: cannot be read: {exc.strerror or exc}") from None
    try:
        data = read_bounded(target, MAX_POINTS_BYTES, "a points file")
    except UnreadableFile as exc:
        raise TeachError(f"{target}: {exc.message}") from None
    return FileStamp(True, mtime, hashlib.sha256(data).hexdigest())


class PointsChangedOnDisk(TeachError):
    """The points file changed on disk since it was loaded or saved here."""


class PointsFile:
    """A :class:`PointBook` bound to a points file, guarding against concurrent edits.

    Parameters
    ----------
    path : Path
        The points file (``session.workspace.points_path``). A missing file is an empty book.
    load : bool
        Read the file now (default). With False the book starts empty and the file's current
        state counts as seen (for a file that could not be read: only later changes count);
        this never raises.
    folder : Path, optional
        The folder the file must stay inside (default: the file's own folder, i.e. the
        workspace for ``points.yaml``).
    """

    def __init__(self, path: str | os.PathLike[str], load: bool = True,
                 folder: str | os.PathLike[str] | None = None) -> None:
        self.path = Path(path)
        self.folder = Path(folder) if folder is not None else self.path.parent
        self.book = PointBook()
        self.stamp = FileStamp(False)
        if load:
            self.load()
        else:
            try:
                self.stamp = self._stamp()
            except TeachError:
                self.stamp = UNREADABLE

    @property
    def name(self) -> str:
        return self.path.name

    def check(self) -> Path:
        """The file's resolved path, after checking that it stays inside :attr:`folder`.

        Raises
        ------
        TeachError
            When the name leads outside the folder (a link), into a link loop, or is too long.
        """
        try:
            return resolve_inside(self.folder, os.path.relpath(self.path, self.folder))
        except PathOutside as exc:
            raise TeachError(f"{self.name}: {exc}".replace("the folder", "the workspace")) from None

    def _stamp(self) -> FileStamp:
        self.check()
        return file_stamp(self.path)

    def load(self) -> None:
        """(Re)read the file, discarding unsaved changes.

        Raises
        ------
        RobotFileError
            When the file is malformed (the message names the file, line and key).
        TeachError
            When it leads outside the workspace, is not a regular file or is too large.
        """
        stamp = self._stamp()
        points = load_points(self.path) if stamp.exists else {}
        self.book.replace_all(points, points)
        self.stamp = stamp

    def changed_on_disk(self) -> bool:
        """True when the file's content differs from what we last loaded or saved."""
        return not self._stamp().same_content(self.stamp)

    def read_theirs(self) -> dict[str, Point]:
        """The points currently in the file (empty if it was deleted)."""
        self.check()
        return load_points(self.path) if self.path.exists() else {}

    def save(self, force: bool = False) -> None:
        """Write the book to the file.

        Raises
        ------
        PointsChangedOnDisk
            When someone else changed the file since we loaded or saved it (unless ``force``).
        TeachError
            When the file leads outside the workspace, is not a regular file (a FIFO, a
            device) or cannot be written.
        """
        if not force and self.changed_on_disk():
            raise PointsChangedOnDisk(f"{self.name} changed on disk since it was loaded here "
                                      "(another session or editor saved it)")
        target = self.check()
        try:
            status = os.stat(target)
        except FileNotFoundError:
            status = None
        except OSError as exc:
            raise TeachError(f"cannot write {self.path}: {exc.strerror or exc}") from None
        if status is not None and not stat.S_ISREG(status.st_mode):
            raise TeachError(f"cannot write {self.path}: it is not a regular file (a device, a FIFO or a socket)")
        try:
            save_points(self.path, self.book.as_dict())
        except OSError as exc:
            raise TeachError(f"cannot write {self.path}: {exc.strerror or exc}") from None
        self.book.mark_saved()
        self.stamp = self._stamp()

    def merge(self) -> MergeResult:
        """Merge the file's current points into the book (unsaved until :meth:`save`).

        Afterwards the file's content is the new baseline, so saving writes the merge.
        """
        stamp = self._stamp()
        theirs = self.read_theirs()
        result = merge_points(self.book.baseline, self.book.as_dict(), theirs)
        self.book.replace_all(result.points, theirs)
        self.stamp = stamp
        return result
