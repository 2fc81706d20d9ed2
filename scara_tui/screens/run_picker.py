"""A modal list of the session's runs; dismisses with the chosen index, -1 for "none", or None."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.screen import ModalScreen
from textual.widgets import Label, OptionList
from textual.widgets.option_list import Option


class RunPickerScreen(ModalScreen[int | None]):
    """Pick one of ``names`` (newest last); ``allow_none`` adds a first "no comparison" entry."""

    DEFAULT_CSS = """
    RunPickerScreen { align: center middle; }
    RunPickerScreen > Vertical { width: 70; max-width: 100%; height: auto; max-height: 90%;
        border: thick $accent; background: $surface; padding: 0 1; }
    RunPickerScreen OptionList { height: auto; max-height: 16; border: none; }
    """
    BINDINGS = [Binding("escape", "cancel", "Cancel", id="run_picker.cancel")]

    def __init__(self, title: str, names: list[str], current: int | None = None,
                 allow_none: bool = False) -> None:
        super().__init__()
        self.title_text = title
        self.names = names
        self.current = current
        self.allow_none = allow_none

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label(f"{self.title_text} (Enter picks, Esc cancels)")
            options = [Option("(no comparison)", id="-1")] if self.allow_none else []
            options += [Option(f"#{i + 1}  {name}", id=str(i)) for i, name in enumerate(self.names)]
            yield OptionList(*options)

    def on_mount(self) -> None:
        options = self.query_one(OptionList)
        options.focus()
        offset = 1 if self.allow_none else 0
        if self.current is not None and 0 <= self.current < len(self.names):
            options.highlighted = self.current + offset
        elif self.allow_none:
            options.highlighted = 0

    def on_option_list_option_selected(self, event: OptionList.OptionSelected) -> None:
        self.dismiss(int(event.option.id or -1))

    def action_cancel(self) -> None:
        self.dismiss(None)
