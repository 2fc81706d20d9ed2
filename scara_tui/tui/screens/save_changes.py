"""Ask what to do with unsaved changes: save, discard or cancel."""

from __future__ import annotations

from typing import Literal

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.screen import ModalScreen
from textual.widgets import Button, Label

from scara_tui.tui.textual_private import bind_on_instance

Answer = Literal["save", "discard", "cancel"]


class SaveChangesScreen(ModalScreen[str]):
    """Dismisses with ``"save"``, ``"discard"`` or ``"cancel"``.

    Parameters
    ----------
    question : str
        The question, naming the file and what happens next.
    other : str
        Label of the second answer (dismissed as ``"discard"``), e.g. "Leave unsaved".
    other_key : str
        Its key.
    """

    DEFAULT_CSS = """
    SaveChangesScreen { align: center middle; }
    SaveChangesScreen > Vertical { width: 64; max-width: 95%; height: auto; border: thick $warning;
                                   background: $surface; padding: 1 2; }
    SaveChangesScreen Label { width: 100%; margin-bottom: 1; }
    SaveChangesScreen Horizontal { height: auto; align-horizontal: right; }
    SaveChangesScreen Button { margin-left: 1; min-width: 10; }
    """
    BINDINGS = [
        Binding("s", "answer('save')", "Save", id="save_changes.save"),
        Binding("c,escape", "answer('cancel')", "Cancel", id="save_changes.cancel"),
    ]

    def __init__(self, question: str, other: str = "Discard", other_key: str = "d") -> None:
        super().__init__()
        self.question = question
        self.other = other
        self.other_key = other_key
        bind_on_instance(self, other_key, "answer('discard')", other, show=False)

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label(self.question, id="question")
            with Horizontal():
                yield Button("Save (s)", variant="primary", id="save")
                yield Button(f"{self.other} ({self.other_key})", variant="error", id="discard")
                yield Button("Cancel (c)", id="cancel")

    def on_button_pressed(self, event: Button.Pressed) -> None:
        self.dismiss(event.button.id or "cancel")

    def action_answer(self, value: str) -> None:
        self.dismiss(value)
