"""A modal panel for the computed-torque controller's settings (seed Fig. 8) and model error.

Dismisses with the new ``ControllerConfig``, or None when cancelled. While it is open, what is
typed into it is unsaved work: every change is handed to ``on_draft`` (the app keeps it in the
workspace state file, so a dropped connection loses nothing), and ``None`` when it closes; a
``draft`` given back fills the panel as it was.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.content import Content
from textual.screen import ModalScreen
from textual.widgets import Button, Checkbox, Input, Label

from scara_tui.core.errors import ScaraError
from scara_tui.engine.control import ControllerConfig
from scara_tui.tui.textual_private import FaceCheckbox

#: (field, label) of the switches.
SWITCHES = (
    ("payload_known", "Payload known to the controller"),
    ("compensate_inertia", "Inertia compensation H(q) (block 1)"),
    ("compensate_bias", "Coriolis / centrifugal h(q, q') (block 2)"),
    ("compensate_gravity", "Gravity G(q) (block 3)"),
    ("saturate", "Saturate at the actuator limits"),
)
#: (field, label, unit) of the numbers.
NUMBERS = (
    ("bandwidth", "Bandwidth ω", "rad/s"),
    ("mass_error_pct", "Model mass error", "%"),
    ("inertia_error_pct", "Model inertia error", "%"),
)


def parse_settings(values: dict[str, str], switches: dict[str, bool],
                   base: ControllerConfig) -> ControllerConfig:
    """A ControllerConfig from the panel's texts and switches (per-joint gains kept from ``base``).

    Raises
    ------
    ScaraError
        With the field's label when a number is missing, not a number or out of range.
    """
    numbers: dict[str, float] = {}
    for field, label, unit in NUMBERS:
        text = values.get(field, "").strip().rstrip("%").strip()
        try:
            number = float(text)
        except ValueError:
            raise ScaraError(f"{label}: '{values.get(field, '')}' is not a number of {unit}") from None
        if not math.isfinite(number):
            raise ScaraError(f"{label}: must be a finite number of {unit}")
        numbers[field] = number
    return ControllerConfig(
        bandwidth=numbers["bandwidth"], kp=base.kp, kv=base.kv,
        mass_error_pct=numbers["mass_error_pct"], inertia_error_pct=numbers["inertia_error_pct"],
        **{field: bool(switches[field]) for field, _ in SWITCHES},
    )


class TextCheckbox(FaceCheckbox):
    """A checkbox whose state reads as text, ``[x]`` or ``[ ]`` (readable without colour)."""

    DEFAULT_CSS = """
    TextCheckbox > .toggle--button { color: $foreground; background: $surface; }
    TextCheckbox.-on > .toggle--button { color: $text-success; background: $surface; text-style: bold; }
    """

    def button_face(self) -> Content:
        return Content.styled("[x]" if self.value else "[ ]", self.get_visual_style("toggle--button"))


class ControllerSettingsScreen(ModalScreen[ControllerConfig | None]):
    """Edit the controller settings used by the next runs."""

    DEFAULT_CSS = """
    ControllerSettingsScreen { align: center middle; }
    ControllerSettingsScreen > Vertical { width: 56; max-width: 100%; height: auto; max-height: 100%;
        border: thick $accent; background: $surface; padding: 0 1; }
    ControllerSettingsScreen #settings-title { text-style: bold; }
    ControllerSettingsScreen .number-row { height: 1; }
    ControllerSettingsScreen .number-row Label { width: 22; padding-left: 1; }
    ControllerSettingsScreen .number-row Input { width: 12; }
    ControllerSettingsScreen .unit { width: 8; padding-left: 1; }
    ControllerSettingsScreen #settings-error { color: $error; width: 100%; height: auto; }
    ControllerSettingsScreen #settings-buttons { height: auto; align-horizontal: right; margin-top: 1; }
    ControllerSettingsScreen Button { margin-left: 1; }
    """
    BINDINGS = [
        Binding("escape", "cancel", "Cancel", id="controller.cancel"),
        Binding("ctrl+s", "apply", "Apply", id="controller.apply"),
        Binding("ctrl+r", "ideal", "Ideal controller", id="controller.ideal"),
    ]

    def __init__(self, config: ControllerConfig, draft: dict[str, Any] | None = None,
                 on_draft: Callable[[dict[str, Any] | None], None] | None = None) -> None:
        super().__init__()
        self.config = config
        self.on_draft = on_draft
        self._values = {field: f"{getattr(config, field):g}" for field, _, _ in NUMBERS}
        self._switches = {field: bool(getattr(config, field)) for field, _ in SWITCHES}
        if draft is not None:
            self._values.update({k: v for k, v in draft.get("values", {}).items()
                                 if k in self._values and isinstance(v, str)})
            self._switches.update({k: v for k, v in draft.get("switches", {}).items()
                                   if k in self._switches and isinstance(v, bool)})

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label("Controller (computed torque, seed Fig. 8)", id="settings-title")
            for field, label in SWITCHES:
                yield TextCheckbox(label, self._switches[field], id=f"sw-{field}", compact=True)
            for field, label, unit in NUMBERS:
                with Horizontal(classes="number-row"):
                    yield Label(label)
                    yield Input(self._values[field], id=f"num-{field}", compact=True)
                    yield Label(unit, classes="unit")
            yield Label("", id="settings-error")
            with Horizontal(id="settings-buttons"):
                yield Button("Ideal ^R", id="ideal", compact=True)
                yield Button("Cancel Esc", id="cancel", compact=True)
                yield Button("Apply ^S", variant="primary", id="apply", compact=True)

    def on_mount(self) -> None:
        for box in self.query(Input):
            box.cursor_blink = False
        self.query_one(Checkbox).focus()

    def contents(self) -> dict[str, Any]:
        """What the panel holds now: ``{"values": {field: text}, "switches": {field: bool}}``."""
        return {"values": {field: self.query_one(f"#num-{field}", Input).value for field, _, _ in NUMBERS},
                "switches": {field: self.query_one(f"#sw-{field}", Checkbox).value for field, _ in SWITCHES}}

    def _read(self) -> ControllerConfig:
        contents = self.contents()
        return parse_settings(contents["values"], contents["switches"], self.config)

    def _changed(self) -> None:
        if self.on_draft is None or not self.is_mounted:
            return
        contents = self.contents()
        original = {"values": {field: f"{getattr(self.config, field):g}" for field, _, _ in NUMBERS},
                    "switches": {field: bool(getattr(self.config, field)) for field, _ in SWITCHES}}
        self.on_draft(None if contents == original else contents)

    def on_input_changed(self, event: Input.Changed) -> None:
        self._changed()

    def on_checkbox_changed(self, event: Checkbox.Changed) -> None:
        self._changed()

    def _close(self, config: ControllerConfig | None) -> None:
        if self.on_draft is not None:
            self.on_draft(None)         # applied or cancelled: nothing left unsaved
        self.dismiss(config)

    def action_apply(self) -> None:
        try:
            config = self._read()
        except ScaraError as exc:
            self.query_one("#settings-error", Label).update(str(exc))
            return
        self._close(config)

    def action_cancel(self) -> None:
        self._close(None)

    def action_ideal(self) -> None:
        ideal = ControllerConfig()
        for field, _ in SWITCHES:
            self.query_one(f"#sw-{field}", Checkbox).value = getattr(ideal, field)
        for field, _, _ in NUMBERS:
            self.query_one(f"#num-{field}", Input).value = f"{getattr(ideal, field):g}"

    def on_input_submitted(self, event: Input.Submitted) -> None:
        self.action_apply()

    def on_button_pressed(self, event: Button.Pressed) -> None:
        {"apply": self.action_apply, "cancel": self.action_cancel,
         "ideal": self.action_ideal}[event.button.id or "cancel"]()
