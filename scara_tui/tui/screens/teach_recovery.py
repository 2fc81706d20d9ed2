"""TEACH's recovery: unsaved taught points survive a crash, a kill or a dropped SSH connection.

On every change to a book that differs from the points file (record, overwrite, rename,
delete, an edit, undo, redo, a merge) the whole table is written (as JSON:
:func:`~scara_tui.teaching.points_file.points_to_json`), atomically, to a recovery file in
the workspace's ``.scara-recovery/`` folder (:class:`~scara_tui.workspace.recovery.RecoveryStore`
with TEACH's own suffix, so it never meets the editor's recovery of the same file). Nothing
is left to flush when the connection drops. A book back at the file's content (saved,
reloaded, undone) removes the file.

Each TEACH session writes its own file, keyed ``points.yaml@<pid>-<token>``, so two sessions
teaching into one workspace never overwrite or remove each other's. A recovery whose session
is gone (its process ended, or, in this process, its screen was closed) is an orphan: the next
TEACH offers it back, naming the points, and merges an accepted one into its book (the
three-way merge of :func:`~scara_tui.teaching.merge_points`, so nothing is lost); declining
removes it. :class:`PointsRecoveryControls` is mixed into
:class:`~scara_tui.tui.screens.teach.TeachScreen`.
"""

from __future__ import annotations

import os
import secrets
from typing import TYPE_CHECKING

from textual.markup import escape

from scara_tui.engine import ScaraError
from scara_tui.language.points import Point
from scara_tui.teaching import PointsFile, merge_points, same_point
from scara_tui.teaching.history import EditHistory
from scara_tui.teaching.point_book import same_tables
from scara_tui.teaching.points_file import points_from_json, points_to_json
from scara_tui.tui.screens.dialogs import ConfirmScreen
from scara_tui.tui.screens.teach_edits import first_difference
from scara_tui.workspace.files import plain_reason
from scara_tui.workspace.folder import Workspace
from scara_tui.workspace.recovery import POINTS_SUFFIX, Recovery, RecoveryStore, process_running

if TYPE_CHECKING:
    from pathlib import Path

    from scara_tui.tui.screens.base import ScaraScreen

    _Base = ScaraScreen
else:
    _Base = object

#: How many point names the recovery offer lists before "and N more".
NAMES_SHOWN = 8
#: The recovery keys of the TEACH screens open in this process.
_LIVE: set[str] = set()


def points_store(workspace_folder: Path) -> RecoveryStore:
    """The store of TEACH's recovery files in a workspace."""
    return RecoveryStore(workspace_folder, POINTS_SUFFIX)


def session_key(relative: str) -> str:
    """A new session's recovery key for the points file ``relative``: ``points.yaml@<pid>-<token>``."""
    return f"{relative}@{os.getpid()}-{secrets.token_hex(4)}"


def orphaned(key: str) -> bool:
    """True when the session that wrote recovery ``key`` is gone (nobody writes it any more)."""
    _, _, session = key.rpartition("@")
    pid_text, _, _ = session.partition("-")
    if not pid_text.isdigit():
        return True
    pid = int(pid_text)
    if pid == os.getpid():
        return key not in _LIVE
    return not process_running(pid)


def orphans(store: RecoveryStore, relative: str) -> list[Recovery]:
    """The recoveries of points file ``relative`` whose sessions are gone, oldest first."""
    return [r for r in store.pending() if r.relative.startswith(f"{relative}@") and orphaned(r.relative)]


def points_recovery_pending(workspace: Workspace) -> bool:
    """True when the workspace holds an orphaned recovery of TEACH's points (to offer on start)."""
    store = points_store(workspace.folder)
    try:
        relative = store.relative_name(workspace.points_path)
    except (ValueError, OSError):
        return False
    return bool(orphans(store, relative))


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
    """The recovery file of TEACH's unsaved points, and the offer of orphaned ones."""

    points: PointsFile | None
    history: EditHistory
    _recovery_key: str | None
    _recovery_warned: bool

    if TYPE_CHECKING:              # provided by TeachScreen
        def say(self, text: str, severity: str = "information") -> None: ...
        def refresh_points(self, select: str | None = None) -> None: ...

    @property
    def points_store(self) -> RecoveryStore:
        return points_store(self.session.workspace.folder)

    def _points_relative(self) -> str | None:
        assert self.points is not None
        try:
            return self.points_store.relative_name(self.points.path)
        except (ValueError, OSError):
            return None

    def start_points_recovery(self) -> None:
        """This session's recovery key (call once the points are open); then offer the orphans."""
        relative = self._points_relative()
        self._recovery_key = session_key(relative) if relative is not None else None
        if self._recovery_key is not None:
            _LIVE.add(self._recovery_key)
        if relative is not None:
            self._offer(orphans(self.points_store, relative))

    def on_unmount(self) -> None:
        if self._recovery_key is not None:
            _LIVE.discard(self._recovery_key)      # what it holds now is an orphan to offer

    def points_changed(self, select: str | None = None) -> None:
        """Show the points and write (or remove) the recovery file: call after every change."""
        self.refresh_points(select=select)
        self.autosave_points()

    def autosave_points(self) -> None:
        """Write the unsaved book to this session's recovery file, or remove the file when
        nothing is unsaved."""
        if self.points is None or self._recovery_key is None:
            return
        store = self.points_store
        if not self.points.book.modified:
            store.discard(self._recovery_key)
            return
        try:
            store.save(self._recovery_key, points_to_json(self.points.book.as_dict()), self.points.stamp.sha256 or None)
        except (OSError, ScaraError, ValueError) as exc:
            if not self._recovery_warned:
                self._recovery_warned = True
                self.notify(f"cannot write TEACH's recovery file: {plain_reason(exc)}", severity="warning", timeout=8)
            return
        self._recovery_warned = False

    def _offer(self, pending: list[Recovery]) -> None:
        """Offer the first of ``pending`` back, then (after the answer) the others."""
        while pending and self.points is not None:
            recovery, pending = pending[0], pending[1:]
            recovered = self._recovered_points(recovery)
            if recovered is None:
                continue                                       # unreadable: left alone, said once
            if same_tables(recovered, self.points.book.baseline):
                self.points_store.discard(recovery.relative)   # nothing in it that the file lacks
                continue
            self._ask(recovery, recovered, pending)
            return

    def _ask(self, recovery: Recovery, recovered: dict[str, Point], pending: list[Recovery]) -> None:
        assert self.points is not None
        name = self.points.name
        changes = describe_changes(self.points.book.baseline, recovered)
        question = (f"Unsaved taught points for {name} from {recovery.describe_age()} were "
                    f"recovered ({len(recovered)} points):\n  {changes}\nTEACH was closed without saving them "
                    "(a crash, a kill, a lost connection, or quitting without saving).")
        if recovery.base_digest is not None and recovery.base_digest != self.points.stamp.sha256:
            question += "\nThe points file has changed since then."
        if pending:
            question += f"\n({len(pending)} more recovered set(s) of points follow.)"
        question += "\nRestore the recovered points?"

        def answered(yes: bool | None) -> None:
            if self.points is None:
                return
            if yes:
                book = self.points.book
                before = book.as_dict()
                merged = merge_points(book.baseline, before, recovered)
                book.replace_all(merged.points)
                self.history.clear()
                self.points_changed(select=first_difference(before, merged.points))   # ours written first ...
                self.points_store.discard(recovery.relative)                           # ... then theirs removed
                extra = f"; {len(merged.conflicts)} conflict(s) kept as NAME_theirs" if merged.conflicts else ""
                self.say(f"Restored {len(recovered)} recovered points ({changes}{extra}); Ctrl+S saves them.",
                         "warning")
            else:
                self.points_store.discard(recovery.relative)
                self.say("Discarded the recovered points.")
            self._offer(pending)

        self.app.push_screen(ConfirmScreen(escape(question), yes="Restore", no="Discard them"), answered)

    def _recovered_points(self, recovery: Recovery) -> dict[str, Point] | None:
        try:
            return points_from_json(recovery.text, str(recovery.path))
        except ScaraError as exc:
            self.notify(f"TEACH's recovery file cannot be read and was left alone: {plain_reason(exc)}",
                        severity="warning", timeout=10)
            return None
