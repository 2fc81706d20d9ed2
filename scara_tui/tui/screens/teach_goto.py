"""TEACH's typed target: a pose (x, y, z, roll, hand) or four joint values in one dialog.

The fields start with the current values (the robot's, or the point's being edited); Tab
moves between them, Enter takes them, Esc cancels. Plain Inputs: keys typed ahead or pasted
reach them in order through the app (:class:`~scara_tui.tui.key_order.OrderedKeysApp`).
What was typed is handed to ``resolve``
(from :mod:`scara_tui.teaching.targets`), which turns it into the result or raises a
:class:`~scara_tui.teaching.point_book.TeachError`; the dialog then stays open with the reason
under the fields, the fields at fault highlighted (a
:class:`~scara_tui.teaching.targets.TargetError` names them), until the values are fixed or
Esc cancels.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Generic, TypeVar

from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Grid, Vertical
from textual.screen import ModalScreen
from textual.widgets import Input, Label

from scara_tui.teaching.point_book import TeachError
from scara_tui.teaching.targets import TargetError

T = TypeVar("T")

#: The hand field's label, when the dialog has one.
HAND_FIELD = "hand"


class TargetScreen(ModalScreen[T | None], Generic[T]):
    """Type numbers into labelled fields; dismisses with ``resolve(texts)``, or None on Esc.

    Parameters
    ----------
    title : str
        The question, e.g. ``Go to the pose (world, mm and °):``.
    fields : sequence of (name, unit)
        The number fields, in order.
    values : sequence of str
        Their first text (one per field).
    resolve : callable (list of str) -> T
        What the typed texts mean (the hand's text last when there is a hand field); raises
        TeachError naming the field at fault.
    hand : str, optional
        The hand field's first text; None for no hand field (joint values).
    """

    DEFAULT_CSS = """
    TargetScreen { align: center middle; }
    TargetScreen > Vertical { width: 64; max-width: 100%; height: auto; border: thick $accent;
                              background: $surface; padding: 0 1; }
    TargetScreen Label { width: 100%; }
    TargetScreen Grid { grid-size: 5 2; grid-gutter: 0 1; height: 2; grid-columns: 1fr 1fr 1fr 1fr 1fr; }
    TargetScreen Grid Label { color: $text-muted; }
    TargetScreen Input.-bad { background: $error 30%; }
    TargetScreen #target-error { color: $error; height: auto; }
    TargetScreen #target-hint { color: $text-muted; }
    """
    BINDINGS = [Binding("escape", "cancel", "Cancel", id="dialog.cancel")]

    def __init__(self, title: str, fields: Sequence[tuple[str, str]], values: Sequence[str],
                 resolve: Callable[[list[str]], T], hand: str | None = None) -> None:
        super().__init__()
        self.title_text = title
        self.fields = [name for name, _ in fields] + ([HAND_FIELD] if hand is not None else [])
        self.units = [unit for _, unit in fields] + (["r/l"] if hand is not None else [])
        self.resolve = resolve
        first = [*values, *([hand] if hand is not None else [])]
        self.inputs = [Input(value=text, id=f"target-{i}", compact=True, classes="target-field")
                       for i, text in enumerate(first)]
        for field_input in self.inputs:
            field_input.cursor_blink = False

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label(Text(self.title_text), id="target-title")
            with Grid():
                for name, unit in zip(self.fields, self.units):
                    yield Label(Text(f"{name} [{unit}]" if unit else name))
                for _ in range(5 - len(self.fields)):
                    yield Label("")
                yield from self.inputs
            yield Label("", id="target-error")
            yield Label("Tab next field · Enter go · Esc cancel", id="target-hint")

    def on_mount(self) -> None:
        self.set_focus(self.inputs[0])

    def texts(self) -> list[str]:
        """What each field holds now, in order (the hand last)."""
        return [field_input.value for field_input in self.inputs]

    def on_input_submitted(self, event: Input.Submitted) -> None:
        event.stop()
        for field_input in self.inputs:
            field_input.remove_class("-bad")
        try:
            result = self.resolve(self.texts())
        except TeachError as exc:
            self.query_one("#target-error", Label).update(Text(str(exc)))
            self._mark_bad(exc.fields if isinstance(exc, TargetError) else ())
            return
        self.dismiss(result)

    def _mark_bad(self, fields: tuple[str, ...]) -> None:
        bad = [field_input for name, field_input in zip(self.fields, self.inputs) if name in fields]
        for field_input in bad:
            field_input.add_class("-bad")
        if bad:
            self.set_focus(bad[0])

    def action_cancel(self) -> None:
        self.dismiss(None)
