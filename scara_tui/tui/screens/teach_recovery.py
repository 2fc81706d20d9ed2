"""TEACH's recovery: unsaved taught points survive a crash, a kill or a dropped SSH connection.

On every change to a book that differs from the points file (record, overwrite, rename,
delete, an edit, undo, redo, a merge) the whole table is written (as JSON:
:func:`~scara_tui.teaching.points_file.points_to_json`), atomically, to a recovery
file in the workspace's ``.scara-recovery/`` folder (:class:`~scara_tui.workspace.recovery.RecoveryStore`
with TEACH's own suffix, so it never meets the editor's recovery of the same file). Nothing
is left to flush when the connection drops. A book back at the file's content (saved,
reloaded, undone) removes the file. The next time TEACH opens, a recovery that differs from
the file is offered back, naming the points; declining removes it.
:class:`PointsRecoveryControls` is mixed into :class:`~scara_tui.tui.screens.teach.TeachScreen`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from textual.markup import escape

from scara_tui.engine import ScaraError
from scara_tui.language.points import Point
from scara_tui.teaching import PointsFile, same_point
from scara_tui.teaching.history import EditHistory
from scara_tui.teaching.point_book import same_tables
from scara_tui.teaching.points_file import points_from_json, points_to_json
from scara_tui.tui.screens.dialogs import ConfirmScreen
from scara_tui.tui.screens.teach_edits import first_difference
from scara_tui.workspace.files import plain_reason
from scara_tui.workspace.folder import Workspace
from scara_tui.workspace.recovery import POINTS_SUFFIX, Recovery, RecoveryStore

if TYPE_CHECKING:
    from scara_tui.tui.screens.base import ScaraScreen

    _Base = ScaraScreen
else:
    _Base = object

#: How many point names the recovery offer lists before "and N more".
NAMES_SHOWN = 8


def points_store(workspace_folder) -> RecoveryStore:  # type: ignore[no-untyped-def]
    """The store of TEACH's recovery files in a workspace."""
    return RecoveryStore(workspace_folder, POINTS_SUFFIX)


def points_recovery_pending(workspace: Workspace) -> bool:
    """True when the workspace holds TEACH's recovery of its points file (to offer on start)."""
    store = points_store(workspace.folder)
    try:
        relative = store.relative_name(workspace.points_path)
    except (ValueError, OSError):
        return False
    return store.load(relative) is not None


def describe_changes(file_points: dict[str, Point], recovered: dict[str, Point]) -> str:
    """``new: E2E, P4; changed: P1; deleted: P2``: how the recovered table differs from the file's."""
    def names(found: list[str]) -> str:
        shown = ", ".join(found[:NAMES_SHOWN])
        return shown + (f" and {len(found) - NAMES_SHOWN} more" if len(found) > NAMES_SHOWN else "")

    upper_file = {n.upper(): p for n, p in file_points.items()}
    upper_recovered = {n.upper() for n in recovered}
    new = [n for n in recovered if n.upper() not in upper_file]
    changed = [n for n, p in recovered.items() if n.upper() in upper_file and not same_point(p, upper_file[n.upper()])]
    deleted = [n for n in file_points if n.upper() not in upper_recovered]
    parts = [f"{label}: {names(found)}" for label, found in (("new", new), ("changed", changed),
                                                               ("deleted", deleted)) if found]
    return "; ".join(parts) or "the same points in another order"


class PointsRecoveryControls(_Base):
    """The recovery file of TEACH's unsaved points."""

    points: PointsFile | None
    history: EditHistory
    _recovery_ready: bool
    _recovery_warned: bool

    if TYPE_CHECKING:              # provided by TeachScreen
        def say(self, text: str, severity: str = "information") -> None: ...
        def refresh_points(self, select: str | None = None) -> None: ...

    @property
    def points_store(self) -> RecoveryStore:
        return points_store(self.session.workspace.folder)

    def _recovery_name(self) -> str | None:
        assert self.points is not None
        try:
            return self.points_store.relative_name(self.points.path)
        except (ValueError, OSError):
            return None

    def points_changed(self, select: str | None = None) -> None:
        """Show the points and write (or remove) the recovery file: call after every change."""
        self.refresh_points(select=select)
        self.autosave_points()

    def autosave_points(self) -> None:
        """Write the unsaved book to its recovery file, or remove the file when nothing is unsaved.

        Not before the recovery found at start has been offered (it must not be overwritten
        or removed while the question is open).
        """
        if self.points is None or not self._recovery_ready:
            return
        relative = self._recovery_name()
        if relative is None:
            return
        store = self.points_store
        if not self.points.book.modified:
            store.discard(relative)
            return
        try:
            store.save(relative, points_to_json(self.points.book.as_dict()), self.points.stamp.sha256 or None)
        except (OSError, ScaraError, ValueError) as exc:
            if not self._recovery_warned:
                self._recovery_warned = True
                self.notify(f"cannot write TEACH's recovery file: {plain_reason(exc)}", severity="warning", timeout=8)
            return
        self._recovery_warned = False

    def offer_points_recovery(self) -> None:
        """Offer back the unsaved points found from an earlier session (then start autosaving)."""
        relative = self._recovery_name() if self.points is not None else None
        recovery = self.points_store.load(relative) if relative is not None else None
        recovered = self._recovered_points(recovery) if recovery is not None else None
        if recovery is None or recovered is None or self.points is None \
                or same_tables(recovered, self.points.book.as_dict()):
            if recovery is not None and recovered is not None:
                self.points_store.discard(recovery.relative)       # nothing in it that the file lacks
            self._recovery_ready = True
            self.autosave_points()
            return
        changes = describe_changes(self.points.book.as_dict(), recovered)
        question = (f"Unsaved taught points for {recovery.relative} from {recovery.describe_age()} were "
                    f"recovered ({len(recovered)} points):\n  {changes}\nTEACH was closed without saving them "
                    "(a crash, a kill, a lost connection, or quitting without saving).")
        if recovery.base_digest is not None and recovery.base_digest != self.points.stamp.sha256:
            question += "\nThe points file has changed since then."
        question += "\nRestore the recovered points?"

        def answered(yes: bool | None) -> None:
            self._recovery_ready = True
            if self.points is None:
                return
            if yes:
                before = self.points.book.as_dict()
                self.points.book.replace_all(recovered)
                self.history.clear()
                self.points_changed(select=first_difference(before, recovered))
                self.say(f"Restored {len(recovered)} recovered points ({changes}); Ctrl+S saves them.", "warning")
            else:
                self.points_store.discard(recovery.relative)
                self.say("Discarded the recovered points.")

        self.app.push_screen(ConfirmScreen(escape(question), yes="Restore", no="Discard them"), answered)

    def _recovered_points(self, recovery: Recovery) -> dict[str, Point] | None:
        try:
            return points_from_json(recovery.text, str(recovery.path))
        except ScaraError as exc:
            self.notify(f"TEACH's recovery file cannot be read and was left alone: {plain_reason(exc)}",
                        severity="warning", timeout=10)
            return None
