"""VIEW (seed §2, Fig. 4): the wireframe robot, a virtual camera and its θ, φ, ρ, D.

The view fills the screen; under it the camera's four numbers can be read and typed (θ, φ in
degrees, ρ in mm, D the zoom), one row of toggles switches the optional parts, and the keys
of the view move the camera (arrows orbit and raise the eye, +/- zoom, PgUp/PgDn dolly; the
mouse drags and wheels). Presets give the top, front, side and perspective views, and a
four-view layout shows all four at once.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

from rich.text import Text
from textual import on
from textual.app import ComposeResult, SystemCommand
from textual.binding import Binding
from textual.containers import Grid, Horizontal
from textual.widgets import Button, Footer, Header, Input, Label, Static

from scara_tui.core.units import fixed
from scara_tui.graphics import Camera, CameraError, Overlays, preset
from scara_tui.teaching.contact import contact_highlight, pose_contact
from scara_tui.tui.screens.base import ScaraScreen
from scara_tui.tui.widgets.robot_view import (
    make_view,
    session_workcell,
    show_last_run,
    show_robot,
    view_set_ascii,
)
from scara_tui.tui.widgets.view3d import WireframeView

#: The four views of the four-view layout, in grid order, with their titles.
QUAD_VIEWS = (("top", "TOP"), ("front", "FRONT"), ("side", "SIDE"), ("persp", "PERSPECTIVE"))


@dataclass(frozen=True)
class CameraField:
    """One editable camera number: its id, symbol, unit and how to read it off a Camera."""

    key: str
    symbol: str
    unit: str

    def value(self, camera: Camera) -> float:
        human = camera.human()
        return float(human[{"theta": "theta_deg", "phi": "phi_deg", "rho": "rho_mm", "D": "D"}[self.key]])

    def text(self, camera: Camera) -> str:
        value = self.value(camera)
        return fixed(value, 2 if self.key == "D" else 1 if self.key != "rho" else 0)


FIELDS = (CameraField("theta", "θ", "°"), CameraField("phi", "φ", "°"),
          CameraField("rho", "ρ", "mm"), CameraField("D", "D", ""))

#: (overlay flag, label, key) of the toggle row.
TOGGLES = (("grid", "grid", "g"), ("workcell", "workcell", "c"), ("workspace", "envelope", "w"),
           ("trace", "trace", "r"), ("joint_axes", "joint axes", "j"))


def parse_camera(texts: dict[str, str], base: Camera) -> Camera:
    """The camera the typed numbers describe (θ, φ in degrees, ρ in mm, D).

    Raises
    ------
    CameraError
        Naming the field and what is wrong with it.
    """
    values: dict[str, float] = {}
    for field in FIELDS:
        raw = texts.get(field.key, "").strip()
        try:
            value = float(raw)
        except ValueError:
            raise CameraError(f"{field.symbol}: {raw!r} is not a number") from None
        if not math.isfinite(value):
            raise CameraError(f"{field.symbol}: {raw!r} is not a finite number")
        values[field.key] = value
    return Camera.from_human(values["theta"], values["phi"], values["rho"], values["D"], base=base)


class ViewScreen(ScaraScreen):
    """The 3-D view with the camera's numbers, presets, four views and overlay toggles."""

    CSS_PATH = "view.tcss"
    BINDINGS = [
        Binding("t", "preset('top')", "Top", id="view.top"),
        Binding("f", "preset('front')", "Front", id="view.front"),
        Binding("s", "preset('side')", "Side", id="view.side"),
        Binding("p", "preset('persp')", "Persp", id="view.persp"),
        Binding("v", "toggle_quad", "4 views", id="view.quad"),
        Binding("e", "edit_camera", "Edit θφρD", id="view.edit"),
        *[Binding(key, f"toggle('{flag}')", label, show=False, id=f"view.toggle_{flag}")
          for flag, label, key in TOGGLES],
        Binding("tab", "cycle(1)", "Next view", show=False, id="view.next"),
        Binding("shift+tab", "cycle(-1)", "Previous view", show=False, id="view.previous"),
        Binding("escape", "leave_fields", "Back to view", show=False, id="view.escape"),
    ]

    def __init__(self) -> None:
        super().__init__()
        self.overlays = Overlays(joint_axes=False, workspace=False)
        self.quad = False
        self._active_id = "view-main"

    # ------------------------------------------------------------------ layout
    def compose(self) -> ComposeResult:
        session = self.session
        workcell, self._workcell_problem = session_workcell(session)
        yield Header()
        yield make_view(session, id="view-main", workcell=workcell)
        with Grid(id="view-quad"):
            for name, title in QUAD_VIEWS:
                view = make_view(session, id=f"view-{name}", workcell=workcell,
                                 camera=preset(name), classes="quad-view")
                view.border_title = title
                yield view
        with Horizontal(id="view-camera"):
            for field in FIELDS:
                yield Label(f"{field.symbol}", classes="field-label")
                field_input = Input(id=f"cam-{field.key}", compact=True, classes="cam-field")
                field_input.cursor_blink = False
                yield field_input
                yield Label(field.unit, classes="field-unit")
            yield Label("", id="view-projection")
        with Horizontal(id="view-toggles"):
            for flag, label, key in TOGGLES:
                yield Button("", id=f"toggle-{flag}", compact=True, classes="toggle")
        yield Static("", id="view-message")
        yield Footer()

    def on_mount(self) -> None:
        for button in self.query(".toggle").results(Button):
            button.can_focus = False
        self.query_one("#view-quad").display = False
        self._apply_overlays()
        self.set_focus(self.active_view)
        self._show_camera(self.active_view.camera)
        if self._workcell_problem:
            self.say(self._workcell_problem, "warning")
        else:
            self.say("←→ orbit  ↑↓ raise eye  +/- zoom  PgUp/PgDn dolly  e types the numbers")
        self.refresh_robot()

    # ------------------------------------------------------------------ views
    @property
    def views(self) -> list[WireframeView]:
        return list(self.query(WireframeView).results(WireframeView))

    @property
    def active_view(self) -> WireframeView:
        """The view the camera numbers belong to (the main view, or the chosen one of four)."""
        return self.query_one(f"#{self._active_id}", WireframeView)

    def refresh_robot(self) -> None:
        """Every view at ``session.q``, the bodies in contact there highlighted (and said)."""
        contact = pose_contact(self.session.cell.world, self.session.q)
        for view in self.views:
            show_robot(view, self.session)
            view.set_highlight(contact_highlight(contact))
        if contact.inside:
            self.say(f"In contact: {contact.describe()}", "error")

    def on_screen_resume(self) -> None:
        self.refresh_robot()
        if self.overlays.trace:
            for view in self.views:
                show_last_run(view, self.session)

    def ascii_mode_changed(self, ascii_mode: bool) -> None:
        for view in self.views:
            view_set_ascii(view, ascii_mode)
        self._apply_overlays()

    def on_descendant_focus(self, event) -> None:  # type: ignore[no-untyped-def]
        widget = event.widget
        if isinstance(widget, WireframeView) and widget.id != self._active_id:
            self._set_active(widget.id or "view-main")

    def _set_active(self, view_id: str) -> None:
        for view in self.views:
            view.set_class(view.id == view_id and self.quad, "-active")
        self._active_id = view_id
        self._show_camera(self.active_view.camera)

    @on(WireframeView.CameraChanged)
    def _camera_changed(self, event: WireframeView.CameraChanged) -> None:
        if event.view.id == self._active_id:
            self._show_camera(event.camera)

    def _show_camera(self, camera: Camera, all_fields: bool = False) -> None:
        """Write the camera's numbers into the fields (except one being typed in)."""
        focused = self.focused
        for field in FIELDS:
            field_input = self.query_one(f"#cam-{field.key}", Input)
            if field_input is focused and not all_fields:
                continue
            field_input.value = field.text(camera)
            field_input.remove_class("-bad")
        title = dict(QUAD_VIEWS).get(self._active_id.removeprefix("view-"), "")
        where = f"{title} · " if self.quad and title else ""
        projection = "persp." if camera.projection == "perspective" and where else camera.projection
        self.query_one("#view-projection", Label).update(f"{where}{projection}")

    # ------------------------------------------------------------------ typed numbers
    @on(Input.Submitted, ".cam-field")
    def _submitted(self, event: Input.Submitted) -> None:
        if self.apply_fields():
            self.set_focus(self.active_view)

    @on(Input.Changed, ".cam-field")
    def _changed(self, event: Input.Changed) -> None:
        event.input.remove_class("-bad")

    def field_texts(self) -> dict[str, str]:
        return {f.key: self.query_one(f"#cam-{f.key}", Input).value for f in FIELDS}

    def apply_fields(self) -> bool:
        """Apply the typed θ, φ, ρ, D to the active view; on a bad value say why, in place."""
        try:
            camera = parse_camera(self.field_texts(), self.active_view.camera)
        except CameraError as exc:
            message = str(exc).removeprefix("camera: ")
            bad = next((f for f in FIELDS if message.startswith(f.symbol)), None)
            if bad is not None:
                self.query_one(f"#cam-{bad.key}", Input).add_class("-bad")
            self.say(f"Not applied: {message}", "error")
            return False
        self.active_view.set_camera(camera)
        self.say(f"Camera: {camera.describe()}")
        return True

    def action_edit_camera(self) -> None:
        self.set_focus(self.query_one("#cam-theta", Input))

    def action_cycle(self, step: int) -> None:
        """Tab/Shift+Tab: the next field while typing numbers, else the next of the four views."""
        field_ids = [f"cam-{f.key}" for f in FIELDS]
        focused = self.focused
        if isinstance(focused, Input) and focused.id in field_ids:
            index = (field_ids.index(focused.id) + step) % len(field_ids)
            self.set_focus(self.query_one(f"#{field_ids[index]}", Input))
            return
        if not self.quad:
            return
        ids = [f"view-{name}" for name, _ in QUAD_VIEWS]
        index = (ids.index(self._active_id) + step) % len(ids) if self._active_id in ids else 0
        self._set_active(ids[index])
        self.set_focus(self.active_view)

    def action_leave_fields(self) -> None:
        """Esc: back to the view, the fields showing the camera again."""
        discarded = self._fields_differ()
        self.set_focus(self.active_view)
        self._show_camera(self.active_view.camera, all_fields=True)
        self.say("Typed values discarded." if discarded else "")

    def _fields_differ(self) -> bool:
        camera = self.active_view.camera
        return any(self.query_one(f"#cam-{f.key}", Input).value != f.text(camera) for f in FIELDS)

    # ------------------------------------------------------------------ presets, layout
    def action_preset(self, name: str) -> None:
        self.active_view.set_preset(name)
        self.say(f"{name if name != 'persp' else 'perspective'} view")

    def action_toggle_quad(self) -> None:
        self.quad = not self.quad
        self.query_one("#view-main").display = not self.quad
        self.query_one("#view-quad").display = self.quad
        self._set_active("view-persp" if self.quad else "view-main")
        self.set_focus(self.active_view)
        self.say("Four views: Tab, Shift+Tab or a click chooses one; the numbers follow it."
                 if self.quad else "One view.")

    # ------------------------------------------------------------------ toggles
    def action_toggle(self, flag: str) -> None:
        from dataclasses import replace

        self.overlays = replace(self.overlays, **{flag: not getattr(self.overlays, flag)})
        self._apply_overlays()
        label = dict((f, lab) for f, lab, _ in TOGGLES)[flag]
        state = "on" if getattr(self.overlays, flag) else "off"
        note = ""
        if flag == "trace" and self.overlays.trace and self.session.last_run is None:
            note = " (no simulated run yet: run a program in PROGRAM, F4)"
        self.say(f"{label} {state}{note}")

    @on(Button.Pressed, ".toggle")
    def _toggle_pressed(self, event: Button.Pressed) -> None:
        self.action_toggle((event.button.id or "").removeprefix("toggle-"))

    def _apply_overlays(self) -> None:
        for view in self.views:
            view.set_overlays(self.overlays, axes=self.overlays.grid)
            if self.overlays.trace:
                show_last_run(view, self.session)
        ascii_mode = self.session.ascii_mode
        for flag, label, key in TOGGLES:
            on_ = getattr(self.overlays, flag)
            box = ("[x]" if on_ else "[ ]") if ascii_mode else ("■" if on_ else "□")
            button = self.query_one(f"#toggle-{flag}", Button)
            button.label = Text(f"{box} {label} {key}")
            button.set_class(on_, "-on")

    # ------------------------------------------------------------------ messages
    def say(self, text: str, severity: str = "information") -> None:
        message = self.query_one("#view-message", Static)
        message.update(Text(text))
        message.set_class(severity == "warning", "-warning")
        message.set_class(severity == "error", "-error")

    def palette_commands(self) -> Iterable[SystemCommand]:
        for name, title in QUAD_VIEWS:
            yield SystemCommand(f"View: {title.lower()}", f"the {title.lower()} preset",
                                lambda n=name: self.action_preset(n))
        yield SystemCommand("View: four views", "top, front, side and perspective at once", self.action_toggle_quad)
        for flag, label, _key in TOGGLES:
            yield SystemCommand(f"View: toggle {label}", f"show or hide the {label}",
                                lambda f=flag: self.action_toggle(f))
