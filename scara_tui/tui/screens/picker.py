"""A modal list to pick one entry from; the program and run pickers are two uses of it."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.screen import ModalScreen
from textual.widgets import Label, OptionList
from textual.widgets.option_list import Option


class PickerScreen(ModalScreen[Any]):
    """Pick one of ``labels``; dismisses with its index, -1 for the ``none_label`` entry, or None.

    Parameters
    ----------
    title : str
        The question above the list.
    labels : list of str
    current : int, optional
        The entry highlighted first.
    none_label : str, optional
        Adds a first entry that stands for "none of them" (dismisses with -1).
    empty_message : str
        Shown instead of the list when ``labels`` is empty.
    """

    DEFAULT_CSS = """
    PickerScreen { align: center middle; }
    PickerScreen > Vertical { width: 70; max-width: 100%; height: auto; max-height: 90%;
        border: thick $accent; background: $surface; padding: 0 1; }
    PickerScreen OptionList { height: auto; max-height: 16; border: none; }
    """
    BINDINGS = [Binding("escape", "cancel", "Cancel", id="picker.cancel")]

    def __init__(self, title: str, labels: list[str], current: int | None = None,
                 none_label: str | None = None, empty_message: str = "Nothing to choose from.") -> None:
        super().__init__()
        self.title_text = title
        self.labels = labels
        self.current = current
        self.none_label = none_label
        self.empty_message = empty_message

    def compose(self) -> ComposeResult:
        with Vertical():
            if not self.labels and self.none_label is None:
                yield Label(f"{self.empty_message} Esc to go back.")
                return
            yield Label(f"{self.title_text} (Enter picks, Esc cancels)")
            options = [Option(self.none_label, id="-1")] if self.none_label is not None else []
            options += [Option(label, id=str(i)) for i, label in enumerate(self.labels)]
            yield OptionList(*options)

    def on_mount(self) -> None:
        lists = self.query(OptionList)
        if not lists:
            return
        options = lists.first()
        options.focus()
        offset = 1 if self.none_label is not None else 0
        if self.current is not None and 0 <= self.current < len(self.labels):
            options.highlighted = self.current + offset
        elif offset:
            options.highlighted = 0

    def on_option_list_option_selected(self, event: OptionList.OptionSelected) -> None:
        self.dismiss(self.chosen(int(event.option.id or -1)))

    def chosen(self, index: int) -> Any:
        """What the screen dismisses with for entry ``index`` (-1: the "none" entry)."""
        return index

    def action_cancel(self) -> None:
        self.dismiss(None)


class ProgramPickerScreen(PickerScreen):
    """Pick a program from a list of paths; dismisses with the Path, or None."""

    def __init__(self, programs: list[Path], current: Path | None = None) -> None:
        super().__init__("Run which program?", [p.name for p in programs],
                         programs.index(current) if current in programs else None,
                         empty_message="The workspace holds no programs (*.prg).")
        self.programs = programs

    def chosen(self, index: int) -> Path:
        return self.programs[index]


class RunPickerScreen(PickerScreen):
    """Pick one of the session's runs (``names``, newest last); ``allow_none`` adds
    "(no comparison)", chosen as -1."""

    def __init__(self, title: str, names: list[str], current: int | None = None,
                 allow_none: bool = False) -> None:
        super().__init__(title, [f"#{i + 1}  {name}" for i, name in enumerate(names)], current,
                         "(no comparison)" if allow_none else None)
