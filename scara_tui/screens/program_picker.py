"""A modal list of the workspace's programs; dismisses with the chosen Path or None."""

from __future__ import annotations

from pathlib import Path

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.screen import ModalScreen
from textual.widgets import Label, OptionList
from textual.widgets.option_list import Option


class ProgramPickerScreen(ModalScreen[Path | None]):
    """Pick a program from a list of paths."""

    DEFAULT_CSS = """
    ProgramPickerScreen { align: center middle; }
    ProgramPickerScreen > Vertical { width: 50; max-width: 100%; height: auto; max-height: 90%;
        border: thick $accent; background: $surface; padding: 0 1; }
    ProgramPickerScreen OptionList { height: auto; max-height: 16; border: none; }
    """
    BINDINGS = [Binding("escape", "cancel", "Cancel", id="picker.cancel")]

    def __init__(self, programs: list[Path], current: Path | None = None) -> None:
        super().__init__()
        self.programs = programs
        self.current = current

    def compose(self) -> ComposeResult:
        with Vertical():
            if self.programs:
                yield Label("Run which program? (Enter picks, Esc cancels)")
                yield OptionList(*[Option(p.name, id=str(i)) for i, p in enumerate(self.programs)])
            else:
                yield Label("The workspace holds no programs (*.prg). Esc to go back.")

    def on_mount(self) -> None:
        if not self.programs:
            return
        options = self.query_one(OptionList)
        options.focus()
        if self.current in self.programs:
            options.highlighted = self.programs.index(self.current)

    def on_option_list_option_selected(self, event: OptionList.OptionSelected) -> None:
        self.dismiss(self.programs[int(event.option.id or 0)])

    def action_cancel(self) -> None:
        self.dismiss(None)
