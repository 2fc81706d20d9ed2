"""EDIT's find bar and go-to-line: case-insensitive search that wraps, and Ctrl+L.

:class:`FindControls` is mixed into :class:`~scara_tui.tui.screens.editor.EditorScreen`; the
bar itself (``#edit-find``, a Label and an Input) is composed by the screen.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from textual.widgets import Input
from textual.widgets.text_area import Selection

from scara_tui.core.text import position_after
from scara_tui.tui.screens.dialogs import PromptScreen

if TYPE_CHECKING:
    from scara_tui.tui.screens.base import ScaraScreen
    from scara_tui.tui.widgets.program_editor import ProgramTextArea

    _Base = ScaraScreen
else:
    _Base = object


class FindControls(_Base):
    """Find (Ctrl+F), find next (Ctrl+G), close (Esc) and go to line (Ctrl+L)."""

    last_query: str

    if TYPE_CHECKING:              # provided by EditorScreen
        @property
        def text_area(self) -> ProgramTextArea: ...

    def action_find(self) -> None:
        bar = self.query_one("#edit-find")
        bar.remove_class("-hidden")
        field = self.query_one("#edit-find-input", Input)
        selected = self.text_area.selected_text
        if selected and "\n" not in selected:
            field.value = selected
        field.focus()

    def on_input_submitted(self, event: Input.Submitted) -> None:
        if event.input.id == "edit-find-input":
            event.stop()
            self.last_query = event.value
            self.find_next(self.last_query)

    def action_find_next(self) -> None:
        if not self.last_query:
            self.action_find()
            return
        self.find_next(self.last_query)

    def find_next(self, query: str) -> bool:
        """Select the next match of ``query`` (case-insensitive) after the cursor, wrapping."""
        if not query:
            return False
        area = self.text_area
        text = area.text
        lower = text.lower()
        needle = query.lower()
        row, column = area.selection.end
        offset = _offset_of(area.document.lines, area.document.newline, row, column)
        index = lower.find(needle, offset)
        wrapped = False
        if index < 0:
            index = lower.find(needle)
            wrapped = True
        if index < 0:
            self.notify(f"'{query}' not found", severity="warning")
            return False
        start = _location_of(text, index)
        end = _location_of(text, index + len(needle))
        area.selection = Selection(start, end)
        area.scroll_cursor_visible(center=True)
        if wrapped:
            self.notify("Search wrapped to the top")
        return True

    def action_close_panels(self) -> None:
        self.query_one("#edit-find").add_class("-hidden")
        self.text_area.focus()

    def action_goto_line(self) -> None:
        def answered(value: str | None) -> None:
            if value is None:
                return
            try:
                line = int(value)
            except ValueError:
                self.notify(f"'{value}' is not a line number", severity="error")
                return
            area = self.text_area
            row = max(0, min(line - 1, area.document.line_count - 1))
            area.move_cursor((row, 0), center=True)
            area.focus()

        self.app.push_screen(PromptScreen("Go to line:"), answered)


def _offset_of(lines: list[str], newline: str, row: int, column: int) -> int:
    """The index in ``newline.join(lines)`` (the text area's text) of 0-based (row, column)."""
    return sum(len(line) + len(newline) for line in lines[:row]) + column


def _location_of(text: str, offset: int) -> tuple[int, int]:
    """The 0-based (row, column) of ``text[offset]``, rows split as the language splits lines."""
    line, column = position_after(text[:offset])
    return line - 1, column - 1
