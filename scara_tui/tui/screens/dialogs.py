"""Small modal dialogs shared by the screens.

Keys typed in a burst right after the key that opened a dialog (over SSH they arrive
together) reach its field in order: the app hands on each key only once the one before is
done, the dialog mounted and its field focused (:mod:`scara_tui.tui.key_order`).
"""

from __future__ import annotations

from collections.abc import Callable

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.screen import ModalScreen
from textual.widgets import Button, Input, Label


class ConfirmScreen(ModalScreen[bool]):
    """Ask a yes/no question; dismisses with True for yes."""

    DEFAULT_CSS = """
    ConfirmScreen { align: center middle; }
    ConfirmScreen > Vertical { width: 60; max-width: 90%; height: auto; border: thick $accent;
                               background: $surface; padding: 1 2; }
    ConfirmScreen Label { width: 100%; margin-bottom: 1; }
    ConfirmScreen Horizontal { height: auto; align-horizontal: right; }
    ConfirmScreen Button { margin-left: 2; }
    """
    BINDINGS = [
        Binding("y", "answer(True)", "Yes", id="dialog.yes"),
        Binding("n,escape", "answer(False)", "No", id="dialog.no"),
    ]

    def __init__(self, question: str, yes: str = "Yes", no: str = "No") -> None:
        super().__init__()
        self.question = question
        self.yes_label = yes
        self.no_label = no

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label(self.question, id="question")
            with Horizontal():
                yield Button(f"{self.yes_label} (y)", variant="primary", id="yes")
                yield Button(f"{self.no_label} (n)", id="no")

    def on_button_pressed(self, event: Button.Pressed) -> None:
        self.dismiss(event.button.id == "yes")

    def action_answer(self, value: bool) -> None:
        self.dismiss(value)


class PromptScreen(ModalScreen[str | None]):
    """Ask for one line of text; dismisses with the text, or None when cancelled."""

    DEFAULT_CSS = """
    PromptScreen { align: center middle; }
    PromptScreen > Vertical { width: 60; max-width: 90%; height: auto; border: thick $accent;
                              background: $surface; padding: 1 2; }
    PromptScreen Label { width: 100%; }
    PromptScreen #error { color: $error; height: auto; }
    """
    BINDINGS = [Binding("escape", "cancel", "Cancel", id="dialog.cancel")]

    AUTO_FOCUS = "#answer"

    def __init__(self, question: str, value: str = "", placeholder: str = "",
                 validate: Callable[[str], str | None] | None = None) -> None:
        """``validate(text)`` returns why the text cannot be accepted, or None; the dialog
        stays open showing the reason until the text is fixed or Escape cancels."""
        super().__init__()
        self.question = question
        self.value = value
        self.placeholder = placeholder
        self.validate = validate
        self.answer_input = Input(value=self.value, placeholder=self.placeholder, id="answer")
        self.answer_input.cursor_blink = False

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label(self.question)
            yield self.answer_input
            yield Label("", id="error")

    def on_mount(self) -> None:
        self.set_focus(self.answer_input)

    def on_input_submitted(self, event: Input.Submitted) -> None:
        text = event.value.strip()
        if not text:
            self.query_one("#error", Label).update("Please type a value, or press Escape to cancel.")
            return
        problem = self.validate(text) if self.validate is not None else None
        if problem:
            self.query_one("#error", Label).update(problem)
            return
        self.dismiss(text)

    def action_cancel(self) -> None:
        self.dismiss(None)
