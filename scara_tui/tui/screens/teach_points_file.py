"""TEACH's points file: save (asking before replacing an unreadable file), reload, and merge
when someone else changed the file on disk; nothing is lost (conflicting points are kept as
``NAME_theirs``). :class:`PointsFileControls` is mixed into
:class:`~scara_tui.tui.screens.teach.TeachScreen`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from textual.markup import escape

from scara_tui.engine import ScaraError
from scara_tui.teaching import MergeResult, PointsChangedOnDisk, PointsFile
from scara_tui.teaching.history import EditHistory
from scara_tui.tui.screens.dialogs import ConfirmScreen
from scara_tui.tui.screens.merge_choice import MergeChoiceScreen

if TYPE_CHECKING:
    from scara_tui.tui.screens.base import ScaraScreen

    _Base = ScaraScreen
else:
    _Base = object


class PointsFileControls(_Base):
    """Save (Ctrl+S), reload (Ctrl+R) and merge the taught points with the file on disk."""

    points: PointsFile | None
    load_problem: str | None
    history: EditHistory

    if TYPE_CHECKING:              # provided by TeachScreen
        def say(self, text: str, severity: str = "information") -> None: ...
        def points_changed(self, select: str | None = None) -> None: ...
        def _open_points(self) -> None: ...

    def action_save(self) -> None:
        if self.points is None:
            return
        if self.load_problem:
            self.app.push_screen(
                ConfirmScreen(escape(f"{self.points.name} could not be read:\n{self.load_problem}\n"
                              "Replace it with the points shown here?"), yes="Replace", no="Cancel"),
                lambda yes: self._save(force=True) if yes else None)
            return
        self._save()

    def _save(self, force: bool = False) -> None:
        assert self.points is not None
        try:
            self.points.save(force=force)
        except PointsChangedOnDisk as exc:
            self.app.push_screen(
                MergeChoiceScreen(escape(f"{exc}.\nMerge their points with yours (nothing is lost; "
                                  "conflicting points are kept as NAME_theirs), reload theirs "
                                  "and drop your changes, or overwrite theirs?")),
                self._after_save_choice)
            return
        except ScaraError as exc:
            self.say(str(exc), "error")
            return
        self.load_problem = None
        self.points_changed()
        self.say(f"Saved {len(self.points.book)} points to {self.points.name}.")

    def _after_save_choice(self, choice: str | None) -> None:
        if choice == "merge":
            result = self._merge()
            if result is not None:
                self._save()
                self.say(f"Merged and saved: {result.summary()}", "warning" if result.conflicts else "information")
        elif choice == "reload":
            self._reload()
        elif choice == "overwrite":
            self._save(force=True)
        else:
            self.say("Not saved.", "warning")

    def _merge(self) -> MergeResult | None:
        assert self.points is not None
        try:
            result = self.points.merge()
        except ScaraError as exc:
            self.say(f"Cannot merge: {exc}", "error")
            return None
        self.history.clear()          # the table now holds the file's points too
        self.points_changed()
        return result

    def action_reload(self) -> None:
        if self.points is not None and self.points.book.modified:
            self.app.push_screen(ConfirmScreen(escape(f"Reload {self.points.name} and drop your unsaved changes?"),
                                               yes="Reload", no="Keep mine"),
                                 lambda yes: self._reload() if yes else None)
            return
        self._reload()

    def _reload(self) -> None:
        self._open_points()
        self.history.clear()
        self.points_changed()
        if self.load_problem is None:
            self.say(f"Reloaded {len(self.points.book) if self.points else 0} points.")

    def check_disk(self) -> None:
        """Notice a points file changed by someone else: reload it, or offer to merge."""
        assert self.points is not None
        try:
            changed = self.points.changed_on_disk()
        except ScaraError as exc:
            self.say(str(exc), "error")
            return
        if not changed:
            return
        if not self.points.book.modified:
            self._reload()
            self.say(f"{self.points.name} changed on disk; reloaded it.", "warning")
            return

        def chosen(choice: str | None) -> None:
            if choice == "merge":
                result = self._merge()
                if result is not None:
                    self.say(f"Merged (not saved yet): {result.summary()}",
                             "warning" if result.conflicts else "information")
            elif choice == "reload":
                self._reload()
            else:
                self.say(f"{self.points.name} changed on disk; saving will ask again.", "warning")  # type: ignore[union-attr]

        self.app.push_screen(
            MergeChoiceScreen(escape(f"{self.points.name} changed on disk while you have unsaved points.\n"
                              "Merge the file's points with yours, or reload and drop yours?"),
                              overwrite=False), chosen)
