"""TEACH's edits of the taught points: record, overwrite, rename, delete, coordinates typed
into a point, and undo/redo of all of them (Ctrl+Z / Ctrl+Y, as in EDIT).

Every edit goes through :meth:`PointEditControls.edit_points`, which keeps it in the
:class:`~scara_tui.teaching.history.EditHistory` and then shows the points and writes the
recovery file (:meth:`points_changed`). :class:`PointEditControls` is mixed into
:class:`~scara_tui.tui.screens.teach.TeachScreen`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, TypeVar

from textual.markup import escape

from scara_tui.language.points import Point, point_name_problem
from scara_tui.teaching import PointsFile, TeachError, point_from_q
from scara_tui.teaching.contact import record_refusal
from scara_tui.teaching.history import EditHistory
from scara_tui.teaching.targets import POSE_FIELDS, TargetError, pose_field_texts, pose_goal, read_point
from scara_tui.tui.screens.dialogs import ConfirmScreen, PromptScreen
from scara_tui.tui.screens.teach_goto import TargetScreen

if TYPE_CHECKING:
    from scara_tui.tui.screens.base import ScaraScreen

    _Base = ScaraScreen
else:
    _Base = object

T = TypeVar("T")


def name_problem(name: str) -> str | None:
    """Why ``name`` cannot name a point, as the dialogs say it (None when it can)."""
    issue = point_name_problem(name)
    return f"{name!r} cannot name a point: {issue}" if issue else None


class PointEditControls(_Base):
    """Record (p), overwrite (o), rename (n), delete (x), edit coordinates (c), undo, redo."""

    points: PointsFile | None
    history: EditHistory

    if TYPE_CHECKING:              # provided by TeachScreen
        def say(self, text: str, severity: str = "information") -> None: ...
        def points_changed(self, select: str | None = None) -> None: ...
        def _selected(self) -> str | None: ...

    def edit_points(self, label: str, change: Callable[[], T], select: str | None = None) -> T | None:
        """Make one edit of the book (undoable as ``label``), then show and autosave it.

        A refused edit (TeachError) is said in the message line and changes nothing.
        """
        assert self.points is not None
        try:
            result = self.history.apply(self.points.book, label, change)
        except TeachError as exc:
            self.say(str(exc), "error")
            return None
        self.points_changed(select=result if isinstance(result, str) else select)
        return result

    # ------------------------------------------------------------------ record, overwrite
    def _refused_here(self) -> bool:
        """Say why the current pose cannot be recorded (a body inside another), if it cannot."""
        refusal = record_refusal(self.session.cell.world, self.session.q)
        if refusal:
            self.say(refusal, "error")
        return refusal is not None

    def action_record(self) -> None:
        assert self.points is not None
        if self._refused_here():
            return
        default = self.points.book.default_name()
        self.app.push_screen(PromptScreen("Record the current pose as point:", default,
                                          validate=name_problem), self._record_named)

    def _record_named(self, name: str | None) -> None:
        if not name or self.points is None:
            return
        book = self.points.book
        point = point_from_q(self.session.robot, self.session.q)
        existing = book.find(name)
        if existing is not None:
            self.app.push_screen(
                ConfirmScreen(escape(f"{existing} exists already:\n  {book[existing].describe()}\n"
                              f"Overwrite it with the current pose?\n  {point.describe()}"),
                              yes="Overwrite", no="Keep it"),
                lambda yes: self._record(existing, point, True) if yes else self.say(f"Kept {existing} as it was."))
            return
        self._record(name, point, False)

    def _record(self, name: str, point: Point, overwrite: bool) -> None:
        assert self.points is not None
        book = self.points.book
        stored = self.edit_points(f"{'overwrite' if overwrite else 'record'} {name}",
                                  lambda: book.record(name, point, overwrite=overwrite))
        if stored is not None:
            self.say(f"{'Overwrote' if overwrite else 'Recorded'} {stored} = {point.describe()} "
                     "(Ctrl+S saves, Ctrl+Z undoes)")

    def action_overwrite(self) -> None:
        name = self._selected()
        if name is None or self.points is None or self._refused_here():
            return
        point = point_from_q(self.session.robot, self.session.q)
        self.app.push_screen(
            ConfirmScreen(escape(f"Overwrite {name}\n  {self.points.book[name].describe()}\nwith the current pose\n"
                          f"  {point.describe()}?"), yes="Overwrite", no="Keep it"),
            lambda yes: self._record(name, point, True) if yes else self.say(f"Kept {name} as it was."))

    # ------------------------------------------------------------------ coordinates typed in
    def action_edit_point(self) -> None:
        """Type new coordinates (x, y, z, roll, hand) for the selected point."""
        name = self._selected()
        if name is None or self.points is None:
            return
        old = self.points.book[name]
        robot, q, world = self.session.robot, self.session.q, self.session.cell.world

        def resolve(texts: list[str]) -> Point:
            point = read_point(texts[:4], texts[4], note=old.note)
            refusal = record_refusal(world, pose_goal(robot, point, q))   # unreachable, or inside a body
            if refusal:
                raise TargetError(refusal)
            return point

        def typed(point: Point | None) -> None:
            if point is None or self.points is None:
                return
            if point == old:
                self.say(f"{name} is unchanged.")
                return
            book = self.points.book
            stored = self.edit_points(f"edit {name}", lambda: book.record(name, point, overwrite=True))
            if stored is not None:
                self.say(f"Edited {stored} = {point.describe()} (Ctrl+Z undoes)")

        self.app.push_screen(TargetScreen(f"Coordinates of {name} (world):", POSE_FIELDS, pose_field_texts(old),
                                          resolve, hand=old.hand or ""), typed)

    # ------------------------------------------------------------------ rename, delete
    def action_rename(self) -> None:
        name = self._selected()
        if name is None:
            return

        def renamed(new: str | None) -> None:
            if not new or new == name or self.points is None:
                return
            book = self.points.book
            stored = self.edit_points(f"rename {name} to {new}", lambda: book.rename(name, new))
            if stored is not None:
                self.say(f"Renamed {name} to {stored}.")

        def problem(new: str) -> str | None:
            issue = name_problem(new)
            if issue:
                return issue
            clash = self.points.book.find(new) if self.points is not None else None
            return f"a point named {clash} exists already" if clash not in (None, name) else None

        self.app.push_screen(PromptScreen(escape(f"Rename {name} to:"), name, validate=problem), renamed)

    def action_delete(self) -> None:
        name = self._selected()
        if name is None or self.points is None:
            return

        def confirmed(yes: bool | None) -> None:
            if not yes or self.points is None:
                return
            book = self.points.book
            if self.edit_points(f"delete {name}", lambda: book.delete(name)) is not None:
                self.say(f"Deleted {name} (Ctrl+Z brings it back).")

        self.app.push_screen(ConfirmScreen(escape(f"Delete point {name}?\n  {self.points.book[name].describe()}"),
                                           yes="Delete", no="Keep"), confirmed)

    # ------------------------------------------------------------------ undo, redo
    def action_undo(self) -> None:
        if self.points is None:
            return
        edit = self.history.undo(self.points.book)
        if edit is None:
            self.say("Nothing to undo.")
            return
        self.points_changed(select=first_difference(edit.after, edit.before))
        self.say(f"Undid {edit.label} (Ctrl+Y redoes).")

    def action_redo(self) -> None:
        if self.points is None:
            return
        edit = self.history.redo(self.points.book)
        if edit is None:
            self.say("Nothing to redo.")
            return
        self.points_changed(select=first_difference(edit.before, edit.after))
        self.say(f"Redid {edit.label}.")


def first_difference(old: dict[str, Point], new: dict[str, Point]) -> str | None:
    """A point of ``new`` that the change touched (to highlight it), or None."""
    for name, point in new.items():
        if old.get(name) != point:
            return name
    return None
