"""A read-only, full-screen view of a workspace file (FILES' show)."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.screen import ModalScreen
from textual.widgets import Label

from scara_tui.tui.widgets.program_editor import ProgramTextArea


class FileViewerScreen(ModalScreen[None]):
    """Shows ``text`` (the content of ``name``) with the editor's highlighting; Esc closes."""

    DEFAULT_CSS = """
    FileViewerScreen { align: center middle; }
    FileViewerScreen > Vertical { width: 100%; height: 100%; border: thick $accent; background: $surface; }
    FileViewerScreen Label { width: 100%; padding: 0 1; background: $panel; }
    FileViewerScreen ProgramTextArea { height: 1fr; border: none; }
    """
    BINDINGS = [Binding("escape,q", "close", "Close", id="viewer.close")]

    def __init__(self, name: str, text: str) -> None:
        super().__init__()
        self.file_name = name
        self.text = text

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label(f"{self.file_name}  (read only; Esc or q closes)")
            yield ProgramTextArea(self.text, file_name=self.file_name, read_only=True,
                                  id="viewer-text")

    def on_mount(self) -> None:
        area = self.query_one(ProgramTextArea)
        area.cursor_blink = False
        area.focus()

    def action_close(self) -> None:
        self.dismiss(None)
