"""A modal question for a file that changed on disk: merge, reload, overwrite, or cancel."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.screen import ModalScreen
from textual.widgets import Button, Label


class MergeChoiceScreen(ModalScreen[str]):
    """The points file changed on disk: merge, reload, overwrite, or decide later.

    Dismisses with ``"merge"``, ``"reload"``, ``"overwrite"`` or ``"cancel"``.
    """

    DEFAULT_CSS = """
    MergeChoiceScreen { align: center middle; }
    MergeChoiceScreen > Vertical { width: 70; max-width: 95%; height: auto; border: thick $warning;
                                   background: $surface; padding: 1 2; }
    MergeChoiceScreen Label { width: 100%; margin-bottom: 1; }
    MergeChoiceScreen Horizontal { height: auto; }
    MergeChoiceScreen Button { margin-right: 1; }
    """
    BINDINGS = [
        Binding("m", "choose('merge')", "Merge", id="teach.merge.merge"),
        Binding("r", "choose('reload')", "Reload", id="teach.merge.reload"),
        Binding("o", "choose('overwrite')", "Overwrite", id="teach.merge.overwrite"),
        Binding("escape", "choose('cancel')", "Cancel", id="teach.merge.cancel"),
    ]

    def __init__(self, question: str, overwrite: bool = True) -> None:
        super().__init__()
        self.question = question
        self.allow_overwrite = overwrite

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label(self.question, id="question")
            with Horizontal():
                yield Button("Merge (m)", variant="primary", id="merge", compact=True)
                yield Button("Reload (r)", id="reload", compact=True)
                if self.allow_overwrite:
                    yield Button("Overwrite (o)", variant="error", id="overwrite", compact=True)
                yield Button("Cancel (Esc)", id="cancel", compact=True)

    def on_button_pressed(self, event: Button.Pressed) -> None:
        self.dismiss(event.button.id or "cancel")

    def action_choose(self, choice: str) -> None:
        if choice == "overwrite" and not self.allow_overwrite:
            return
        self.dismiss(choice)
