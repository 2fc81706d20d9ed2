"""A point book bound to the workspace's points file, guarding against concurrent edits.

Reading and writing go through the language's ``load_points``/``save_points``; this module adds
the file's stamp (mtime + SHA-256) so a save notices that someone else saved in between.
"""

from __future__ import annotations

import hashlib
import os
from dataclasses import dataclass
from pathlib import Path

from scara_tui.language.points import Point, load_points, save_points
from scara_tui.teaching.merging import MergeResult, merge_points
from scara_tui.teaching.point_book import PointBook, TeachError


# ----------------------------------------------------------------------------- the file
@dataclass(frozen=True)
class FileStamp:
    """What a file looked like when we last read or wrote it."""

    exists: bool
    mtime_ns: int = 0
    sha256: str = ""

    def same_content(self, other: "FileStamp") -> bool:
        return self.exists == other.exists and self.sha256 == other.sha256


def file_stamp(path: str | os.PathLike[str]) -> FileStamp:
    """The file's modification time and content hash (``exists=False`` when missing)."""
    target = Path(path)
    try:
        data = target.read_bytes()
        mtime = target.stat().st_mtime_ns
    except FileNotFoundError:
        return FileStamp(False)
    except OSError as exc:
        raise TeachError(f"{target}: cannot be read: {exc.strerror or exc}") from None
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
        state counts as seen (for a file that could not be read: only later changes count).
    """

    def __init__(self, path: str | os.PathLike[str], load: bool = True) -> None:
        self.path = Path(path)
        self.book = PointBook()
        self.stamp = FileStamp(False)
        if load:
            self.load()
        else:
            self.stamp = file_stamp(self.path)

    @property
    def name(self) -> str:
        return self.path.name

    def load(self) -> None:
        """(Re)read the file, discarding unsaved changes.

        Raises
        ------
        RobotFileError
            When the file is malformed (the message names the file, line and key).
        """
        stamp = file_stamp(self.path)
        points = load_points(self.path) if stamp.exists else {}
        self.book.replace_all(points, points)
        self.stamp = stamp

    def changed_on_disk(self) -> bool:
        """True when the file's content differs from what we last loaded or saved."""
        return not file_stamp(self.path).same_content(self.stamp)

    def read_theirs(self) -> dict[str, Point]:
        """The points currently in the file (empty if it was deleted)."""
        return load_points(self.path) if self.path.exists() else {}

    def save(self, force: bool = False) -> None:
        """Write the book to the file.

        Raises
        ------
        PointsChangedOnDisk
            When someone else changed the file since we loaded or saved it (unless ``force``).
        """
        if not force and self.changed_on_disk():
            raise PointsChangedOnDisk(f"{self.name} changed on disk since it was loaded here "
                                      "(another session or editor saved it)")
        try:
            save_points(self.path, self.book.as_dict())
        except OSError as exc:
            raise TeachError(f"cannot write {self.path}: {exc.strerror or exc}") from None
        self.book.mark_saved()
        self.stamp = file_stamp(self.path)

    def merge(self) -> MergeResult:
        """Merge the file's current points into the book (unsaved until :meth:`save`).

        Afterwards the file's content is the new baseline, so saving writes the merge.
        """
        stamp = file_stamp(self.path)
        theirs = self.read_theirs()
        result = merge_points(self.book.baseline, self.book.as_dict(), theirs)
        self.book.replace_all(result.points, theirs)
        self.stamp = stamp
        return result
