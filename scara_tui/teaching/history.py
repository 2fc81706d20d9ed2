"""Undo and redo of the edits to a :class:`~scara_tui.teaching.point_book.PointBook`.

Every edit TEACH makes to its book (record, overwrite, rename, delete, typed coordinates) goes
through :meth:`EditHistory.apply`, which keeps the table before and after it. Points are
immutable, so a table is a cheap shallow copy. Undo puts the table back as it was before the
edit, redo as it was after; neither touches the book's baseline, so the book still knows
whether it differs from the file (undoing every edit since a save leaves nothing unsaved).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TypeVar

from scara_tui.language.points import Point
from scara_tui.teaching.point_book import PointBook, same_tables

T = TypeVar("T")

#: Edits kept for undo; older ones are forgotten.
MAX_UNDO = 200


@dataclass(frozen=True)
class Edit:
    """One edit of the book: what it was called and the table before and after it."""

    label: str
    before: dict[str, Point]
    after: dict[str, Point]


class EditHistory:
    """The undo and redo stacks of one point book.

    Parameters
    ----------
    limit : int
        The most edits kept for undo (default :data:`MAX_UNDO`).
    """

    def __init__(self, limit: int = MAX_UNDO) -> None:
        self.limit = max(1, int(limit))
        self._undo: list[Edit] = []
        self._redo: list[Edit] = []

    @property
    def can_undo(self) -> bool:
        return bool(self._undo)

    @property
    def can_redo(self) -> bool:
        return bool(self._redo)

    def apply(self, book: PointBook, label: str, change: Callable[[], T]) -> T:
        """Run ``change()`` (an edit of ``book``) and remember it for undo; returns its result.

        An edit that raises, or leaves the table as it was, is not remembered. A new edit
        forgets what could be redone.
        """
        before = book.as_dict()
        result = change()
        after = book.as_dict()
        if not same_tables(before, after):
            self._undo.append(Edit(label, before, after))
            del self._undo[:-self.limit]
            self._redo.clear()
        return result

    def undo(self, book: PointBook) -> Edit | None:
        """Put the book back as it was before the last edit; that edit, or None when there is none."""
        if not self._undo:
            return None
        edit = self._undo.pop()
        book.replace_all(edit.before)
        self._redo.append(edit)
        return edit

    def redo(self, book: PointBook) -> Edit | None:
        """Make the last undone edit again; that edit, or None when there is none."""
        if not self._redo:
            return None
        edit = self._redo.pop()
        book.replace_all(edit.after)
        self._undo.append(edit)
        return edit

    def clear(self) -> None:
        """Forget every edit (the book's content was replaced from outside: reload, merge)."""
        self._undo.clear()
        self._redo.clear()
