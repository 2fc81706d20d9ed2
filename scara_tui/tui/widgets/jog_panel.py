"""The teach pendant's jog keys: mode, step and hand, and a +/− button per axis.

The panel shows state and reports presses; the screen owns the robot. Buttons post
:class:`JogPanel.Jog` (axis, direction) and :class:`JogPanel.Command` ("mode", "step", "hand",
"speed" for the speed override, "type" to type a target).
"""

from __future__ import annotations

from textual.app import ComposeResult
from textual.containers import Grid, Horizontal
from textual.message import Message
from textual.widget import Widget
from textual.widgets import Button

from scara_tui.teaching import JogMode, StepSize, axis_names

#: Keys of the jog buttons: (plus, minus) per axis, like a pendant's paired keys.
JOG_KEYS = (("q", "a"), ("w", "s"), ("e", "d"), ("r", "f"))
MODE_KEY = "m"
HAND_KEY = "h"
STEP_KEYS = "1-5"
SPEED_KEY = "v"
TYPE_KEY = "t"


class JogPanel(Widget):
    """Mode, step and hand buttons, the speed override and typed target, over a 2 x 4 grid of jog buttons."""

    DEFAULT_CSS = """
    JogPanel { height: 4; width: 1fr; }
    JogPanel Horizontal { height: 1; }
    JogPanel #jog-state Button, JogPanel #jog-more Button { width: 1fr; min-width: 8; }
    JogPanel Grid { grid-size: 4 2; grid-gutter: 0 1; height: 2; }
    JogPanel Grid Button { width: 100%; min-width: 6; }
    """

    class Jog(Message):
        """A jog button was pressed: move ``axis`` (0-3) by one step in ``direction`` (±1)."""

        def __init__(self, axis: int, direction: int) -> None:
            super().__init__()
            self.axis = axis
            self.direction = direction

    class Command(Message):
        """One of the state buttons was pressed: ``"mode"``, ``"step"``, ``"hand"``, ``"speed"`` or ``"type"``."""

        def __init__(self, name: str) -> None:
            super().__init__()
            self.name = name

    def __init__(self, *, id: str | None = None, classes: str | None = None) -> None:
        super().__init__(id=id, classes=classes)
        self.mode: JogMode = "joint"

    def compose(self) -> ComposeResult:
        with Horizontal(id="jog-state"):
            yield Button("", id="jog-mode", compact=True)
            yield Button("", id="jog-step", compact=True)
            yield Button("", id="jog-hand", compact=True)
        with Horizontal(id="jog-more"):
            yield Button("", id="jog-speed", compact=True)
            yield Button(f"type a target ({TYPE_KEY})", id="jog-type", compact=True)
        with Grid():
            for sign, row in ((1, 0), (-1, 1)):
                for axis in range(4):
                    yield Button("", id=f"jog-{axis}-{'plus' if sign > 0 else 'minus'}",
                                 compact=True, variant="primary" if sign > 0 else "default")

    def show(self, mode: JogMode, step: StepSize, hand: str, speed: int = 100) -> None:
        """Update the labels for the current mode, step, hand and speed override (%)."""
        self.mode = mode
        self.query_one("#jog-speed", Button).label = f"speed {speed}% ({SPEED_KEY})"
        self.query_one("#jog-mode", Button).label = f"{mode.upper()} ({MODE_KEY})"
        self.query_one("#jog-step", Button).label = f"step {step.label} ({STEP_KEYS})"
        self.query_one("#jog-hand", Button).label = f"{hand} hand ({HAND_KEY})"
        names = axis_names(mode)
        for axis, (plus, minus) in enumerate(JOG_KEYS):
            self.query_one(f"#jog-{axis}-plus", Button).label = f"{names[axis]}+ {plus}"
            self.query_one(f"#jog-{axis}-minus", Button).label = f"{names[axis]}− {minus}"

    def on_button_pressed(self, event: Button.Pressed) -> None:
        event.stop()
        button_id = event.button.id or ""
        if button_id in ("jog-mode", "jog-step", "jog-hand", "jog-speed", "jog-type"):
            self.post_message(self.Command(button_id.removeprefix("jog-")))
            return
        _, axis, sign = button_id.split("-")
        self.post_message(self.Jog(int(axis), 1 if sign == "plus" else -1))
