"""Small modal dialogs shared by the screens.

Keys typed in a burst right after the key that opened a dialog (over SSH they arrive
together) can reach the dialog before its widgets are mounted: the prompt's Input is focused
while the dialog is built and keys that still reach the screen itself are handed to it.
"""

from __future__ import annotations

from collections.abc import Callable

from textual import events
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.screen import ModalScreen, Screen
from textual.widgets import Button, Input, Label

from scara_tui.tui.textual_private import (
    ForwardHookModalScreen,
    KeyHookInput,
    forward_event,
    run_key_bindings,
)

#: Set on the copy of a key handed on by :func:`keep_key_order` (so it is not handed on twice).
REROUTED = "scara_rerouted"


def _copy_key(event: events.Key) -> events.Key:
    copy = events.Key(event.key, event.character)
    setattr(copy, REROUTED, True)
    return copy


class OrderedInput(KeyHookInput):
    """An Input that runs its key bindings (Backspace, Enter, ...) when it takes the key.

    Textual runs bindings only once a key has bubbled up to the app, so in a burst
    (``Backspace Backspace P 1 Enter`` arriving together) the letters would be inserted before
    the Backspaces run. Here every key is applied in the order it was typed.
    """

    async def key_hook(self, event: events.Key) -> bool:
        if not event.is_printable and self.screen.focused is self:
            if await run_key_bindings(self.app, event.key):
                event.stop()
                event.prevent_default()
                return True
        return False


async def keep_key_order(screen: Screen, event: events.Key) -> None:
    """Handle a key reaching ``screen`` so that keys typed in a burst keep their order.

    The app routes every key of a burst to the widget focused when the burst arrived. A key
    that opened a dialog or moved the focus into a field has by then already sent the keys
    after it to the old widget; here they are handed on to where the focus is now, and the
    screen's bindings run as the key passes (not later in the app), in order.
    Call it from the screen's ``on_key``.
    """
    if getattr(event, REROUTED, False):
        return
    top = screen.app.screen
    if top is not screen:                    # a dialog opened after this key was routed here
        event.stop()
        event.prevent_default()
        forward_event(top.focused or top, _copy_key(event))
        return
    focused = screen.focused
    if isinstance(focused, OrderedInput):    # the focus moved into a field after routing
        event.stop()
        event.prevent_default()
        focused.post_message(_copy_key(event))
        return
    if await run_key_bindings(screen.app, event.key):
        event.stop()
        event.prevent_default()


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


class PromptScreen(ForwardHookModalScreen[str | None]):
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
        self.answer_input = OrderedInput(value=self.value, placeholder=self.placeholder, id="answer")
        self.answer_input.cursor_blink = False
        self._early_keys: list[events.Key] | None = []

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label(self.question)
            yield self.answer_input
            yield Label("", id="error")

    def on_mount(self) -> None:
        self.set_focus(self.answer_input)
        early, self._early_keys = self._early_keys, None
        for key in early or ():
            self.answer_input.post_message(key)

    def keep_forwarded(self, event: events.Event) -> bool:
        # Keys reach the screen itself while the dialog is being built (no widget focused
        # yet): keep them, in order, for the Input once it is mounted and focused.
        if isinstance(event, events.Key) and self._early_keys is not None:
            self._early_keys.append(_copy_key(event))
            return True
        return False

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
