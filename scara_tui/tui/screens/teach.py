"""TEACH (seed §6.1, Fig. 9): jog the robot axis by axis and record taught points.

A teach pendant on screen: a +/− button (and key) per axis in joint mode (θ1, θ2, d3, θ4) or
world mode (X, Y, Z, roll), a step size from 0.1 to 50 mm/°, the hand (elbow) switch, the live
readout with each joint's limits, and the taught points beside the wireframe. Like a teach
pendant it also goes to a typed pose or typed joint values (t, checked like a jog), and a
speed override (v: 10/25/50/100 %) sets how fast the robot moves to a point, a typed target
or the other hand. The logic lives in :mod:`scara_tui.teaching`; this screen wires it to the
session, the view and the keys. The edits of the points and their undo/redo are in
:mod:`scara_tui.tui.screens.teach_edits`, the recovery file of unsaved points in
:mod:`scara_tui.tui.screens.teach_recovery`, saving, reloading and merging the points file
in :mod:`scara_tui.tui.screens.teach_points_file`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np
from numpy.typing import NDArray
from rich.text import Text
from textual.app import ComposeResult, SystemCommand
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.screen import ModalScreen
from textual.widgets import Footer, Header, OptionList, Static

from scara_tui.engine import ScaraError
from scara_tui.teaching import (
    STEPS,
    JogMode,
    PointsFile,
    axis_names,
    interpolate_joints,
    jog,
    point_from_q,
    q_for_point,
    step_text,
    switch_hand,
)
from scara_tui.teaching.contact import contact_highlight
from scara_tui.teaching.history import EditHistory
from scara_tui.teaching.targets import (
    JOINT_FIELDS,
    POSE_FIELDS,
    TargetError,
    joint_field_texts,
    move_refusal,
    pose_field_texts,
    pose_goal,
    read_joints,
    read_point,
)
from scara_tui.tui.screens.base import ScaraScreen
from scara_tui.tui.screens.teach_edits import PointEditControls
from scara_tui.tui.screens.teach_goto import TargetScreen
from scara_tui.tui.screens.teach_points_file import PointsFileControls
from scara_tui.tui.screens.teach_recovery import PointsRecoveryControls
from scara_tui.tui.widgets.jog_panel import JOG_KEYS, JogPanel
from scara_tui.tui.widgets.point_list import PointList
from scara_tui.tui.widgets.readout import PoseReadout
from scara_tui.tui.widgets.robot_view import (
    make_view,
    session_workcell,
    show_points,
    show_robot,
    view_set_ascii,
)
from scara_tui.tui.widgets.view3d import WireframeView

#: Height of the message line under the jog panel; a longer warning is also shown in full as a toast.
MESSAGE_LINES = 2

#: Duration (s) of an animated move to a taught point, a typed target or the other hand at 100 %.
MOVE_DURATION = 0.5
_FRAME = 1.0 / 30.0
#: The speed override's settings (%), slow to full: a move at p % takes 100/p times as long.
SPEED_OVERRIDES = (10, 25, 50, 100)


def _jog_bindings() -> list[Binding]:
    bindings = []
    for axis, (plus, minus) in enumerate(JOG_KEYS):
        bindings.append(Binding(plus, f"jog({axis}, 1)", f"axis {axis + 1}+", show=False,
                                id=f"teach.jog_{axis + 1}_plus"))
        bindings.append(Binding(minus, f"jog({axis}, -1)", f"axis {axis + 1}−", show=False,
                                id=f"teach.jog_{axis + 1}_minus"))
    return bindings


class TeachScreen(PointEditControls, PointsRecoveryControls, PointsFileControls, ScaraScreen):
    """Jog, go to typed targets, record and manage taught points (their edits and undo:
    :class:`PointEditControls`; their recovery file: :class:`PointsRecoveryControls`; the
    points file: :class:`PointsFileControls`)."""

    CSS_PATH = "teach.tcss"
    BINDINGS = [
        *_jog_bindings(),
        Binding("m", "toggle_mode", "Joint/World", show=False, id="teach.mode"),
        *[Binding(str(i + 1), f"set_step({i})", "Step", show=False, key_display="1-5",
                  id=f"teach.step_{i + 1}") for i in range(len(STEPS))],
        Binding("h", "switch_hand", "Hand", id="teach.hand"),
        Binding("p", "record", "Record", id="teach.record"),
        Binding("g", "goto", "Go to", id="teach.goto"),
        Binding("t", "type_target", "Type pose", show=False, id="teach.type_target"),   # on the jog panel
        Binding("v", "speed", "Speed", show=False, id="teach.speed"),
        Binding("o", "overwrite", "Overwrite", id="teach.overwrite"),
        Binding("c", "edit_point", "Edit point", show=False, id="teach.edit_point"),
        Binding("n", "rename", "Rename", id="teach.rename"),
        Binding("x,delete", "delete", "Delete", key_display="x", id="teach.delete"),
        Binding("ctrl+z", "undo", "Undo", show=False, id="teach.undo"),
        Binding("ctrl+y", "redo", "Redo", show=False, id="teach.redo"),
        Binding("ctrl+s", "save", "Save", id="teach.save"),
        Binding("ctrl+r", "reload", "Reload", show=False, id="teach.reload"),
        Binding("escape", "stop", "Stop", show=False, id="teach.stop"),
    ]

    def __init__(self) -> None:
        super().__init__()
        self.mode: JogMode = "joint"
        self.step_index = 1
        self.points: PointsFile | None = None
        self.load_problem: str | None = None
        self._move: tuple[NDArray[np.float64], NDArray[np.float64], int, str] | None = None
        self._move_timer = None
        self.move_duration = MOVE_DURATION
        self._workcell_problem: str | None = None
        self._under_dialog = False
        self.speed_index = len(SPEED_OVERRIDES) - 1
        self.history = EditHistory()
        self._recovery_key: str | None = None
        self._recovery_warned = False

    # ------------------------------------------------------------------ layout
    def compose(self) -> ComposeResult:
        yield Header()
        with Horizontal(id="teach-body"):
            workcell, self._workcell_problem = session_workcell(self.session)
            yield make_view(self.session, id="teach-view", workcell=workcell)
            with Vertical(id="teach-panel"):
                yield JogPanel(id="teach-jog")
                yield PoseReadout(id="teach-readout")
                yield Static("", id="teach-message")
                yield PointList(id="teach-points")
        yield Footer()

    @property
    def step(self):  # type: ignore[no-untyped-def]
        return STEPS[self.step_index]

    @property
    def moving(self) -> bool:
        """True while an animated move is running."""
        return self._move is not None

    @property
    def speed_override(self) -> int:
        """The speed override (%) of TEACH's moves."""
        return SPEED_OVERRIDES[self.speed_index]

    def on_mount(self) -> None:
        self._open_points()
        self.set_focus(self.query_one(PointList))
        self.refresh_robot()
        self.refresh_points()
        self.start_points_recovery()       # before any key can change the book
        if self.load_problem:
            self.say(f"Could not read the points: {self.load_problem}", "error")
        elif self._workcell_problem:
            self.say(self._workcell_problem, "warning")
        else:
            self.say("Jog with the keys on the buttons; p records the pose as a point.")

    def _open_points(self) -> None:
        path = self.session.workspace.points_path
        try:
            self.points = PointsFile(path)
            self.load_problem = None
        except ScaraError as exc:
            self.points = PointsFile(path, load=False)
            self.load_problem = str(exc)
            self.say(f"Could not read the points: {exc}", "error")

    # ------------------------------------------------------------------ display
    def say(self, text: str, severity: str = "information") -> None:
        """Show a message in the panel (``information``, ``warning`` or ``error``)."""
        message = self.query_one("#teach-message", Static)
        message.update(Text(text, overflow="ellipsis"))
        message.tooltip = text or None
        fits = max(message.size.width, 1) * MESSAGE_LINES
        if len(text) > fits and severity != "information":
            self.notify(text, severity="warning" if severity == "warning" else "error", timeout=8)
        message.set_class(severity == "warning", "-warning")
        message.set_class(severity == "error", "-error")

    def refresh_robot(self) -> None:
        """Readout, jog labels and view from ``session.q``."""
        session = self.session
        self.query_one(JogPanel).show(self.mode, self.step, session.hand, self.speed_override)
        readout = self.query_one(PoseReadout)
        readout.show(session.robot, session.q, session.ascii_mode, session.cell.world)
        view = self.query_one("#teach-view", WireframeView)
        show_robot(view, session)
        view.set_highlight(contact_highlight(readout.contact))

    def refresh_points(self, select: str | None = None) -> None:
        assert self.points is not None
        point_list = self.query_one(PointList)
        point_list.show(self.points.book.items(), select)
        point_list.border_title = self.points_title()
        show_points(self.query_one("#teach-view", WireframeView), self.points.book.items())
        if not len(self.points.book):
            point_list.border_subtitle = "p records a point"

    def points_title(self) -> str:
        """``points.yaml`` with `` *`` while there are unsaved changes."""
        assert self.points is not None
        return self.points.name + (" *" if self.points.book.modified else "")

    def ascii_mode_changed(self, ascii_mode: bool) -> None:
        view_set_ascii(self.query_one("#teach-view", WireframeView), ascii_mode)
        self.refresh_robot()

    # ------------------------------------------------------------------ jogging
    def on_jog_panel_jog(self, message: JogPanel.Jog) -> None:
        self.action_jog(message.axis, message.direction)

    def on_jog_panel_command(self, message: JogPanel.Command) -> None:
        if message.name == "mode":
            self.action_toggle_mode()
        elif message.name == "step":
            self.action_set_step((self.step_index + 1) % len(STEPS))
        elif message.name == "hand":
            self.action_switch_hand()
        elif message.name == "speed":
            self.action_speed()
        elif message.name == "type":
            self.action_type_target()

    def action_jog(self, axis: int, direction: int) -> None:
        if self.moving:
            self.say("The robot is moving (Esc stops it).", "warning")
            return
        session = self.session
        result = jog(session.robot, session.q, self.mode, axis, direction, self.step, world=session.cell.world)
        if result.moved or result.contact:
            session.set_q(result.q)
            self.refresh_robot()
        if result.message:
            self.say(result.message, "warning")
        else:
            name = axis_names(self.mode)[axis]
            self.say(f"{name}{'+' if direction > 0 else '−'} {step_text(self.mode, axis, self.step)}")

    def action_toggle_mode(self) -> None:
        self.mode = "world" if self.mode == "joint" else "joint"
        self.refresh_robot()
        self.say("World mode: X, Y, Z, R move the tool along the world axes." if self.mode == "world"
                 else "Joint mode: each key moves one joint.")

    def action_set_step(self, index: int) -> None:
        self.step_index = max(0, min(len(STEPS) - 1, int(index)))
        self.refresh_robot()
        self.say(f"Step {self.step.label}")

    def action_speed(self) -> None:
        """Next speed override: 10, 25, 50, 100 %, then 10 % again (not while a move runs: its
        frames are counted at the speed it started with)."""
        if self.moving:
            self.say("The robot is moving (Esc stops it).", "warning")
            return
        self.speed_index = (self.speed_index + 1) % len(SPEED_OVERRIDES)
        self.refresh_robot()
        self.say(f"Speed override {self.speed_override} %: a move to a point or a typed target takes "
                 f"{self.move_duration * 100 / self.speed_override:g} s.")

    def action_switch_hand(self) -> None:
        if self.moving:
            return
        session = self.session
        result = switch_hand(session.robot, session.q)
        if not result.moved:
            self.say(result.message or "", "warning")
            return
        target = "left" if session.hand == "right" else "right"
        self.start_move(result.q, f"the {target} hand")

    # ------------------------------------------------------------------ animated moves
    @property
    def move_frames(self) -> int:
        """Frames (at 30 frames/s) a move takes: ``move_duration`` s at 100 %, longer at a lower override."""
        return max(1, math.ceil(self.move_duration * 100.0 / self.speed_override / _FRAME - 1e-9))

    def start_move(self, q_goal: NDArray[np.float64], label: str, checked: bool = False) -> bool:
        """Move the robot to ``q_goal`` in :attr:`move_frames` frames, without blocking.

        Progress counts frames, not wall time, so every frame of the move is shown even when
        the machine is busy. A move whose target is inside a body, or whose way there enters
        one, is refused saying so (unless the caller ``checked`` it); returns whether it started.
        """
        if not checked:
            refusal = move_refusal(self.session.cell.world, self.session.q, q_goal)
            if refusal:
                self.say(f"Not moving to {label}: {refusal}", "error")
                return False
        self.action_stop(quiet=True)
        self._move = (self.session.q.copy(), np.asarray(q_goal, dtype=float), 0, label)
        self._move_timer = self.set_interval(_FRAME, self._move_tick)
        self.say(f"Moving to {label} at {self.speed_override} %…")
        return True

    def _move_tick(self) -> None:
        if self._move is None:
            return
        q_start, q_goal, frame, label = self._move
        frame += 1
        self._move = (q_start, q_goal, frame, label)
        s = frame / self.move_frames
        if s < 1.0:
            self.session.set_q(interpolate_joints(q_start, q_goal, s))
            self.refresh_robot()
            return
        self.session.set_q(q_goal)
        self.action_stop(quiet=True)
        self.refresh_robot()
        self.say(f"At {label}.")

    def action_stop(self, quiet: bool = False) -> None:
        if self._move_timer is not None:
            self._move_timer.stop()
            self._move_timer = None
        was_moving = self._move is not None
        self._move = None
        if was_moving and not quiet:
            self.say("Stopped.", "warning")

    # ------------------------------------------------------------------ points
    def _selected(self) -> str | None:
        name = self.query_one(PointList).selected_name
        if name is None:
            self.say("No point selected: record one with p.", "warning")
        return name

    def on_option_list_option_selected(self, event: OptionList.OptionSelected) -> None:
        if isinstance(event.option_list, PointList):
            event.stop()
            self.action_goto()

    def on_option_list_option_highlighted(self, event: OptionList.OptionHighlighted) -> None:
        if isinstance(event.option_list, PointList) and event.option.id and self.points is not None:
            name = event.option.id
            if name in self.points.book:
                event.option_list.border_subtitle = f"{name}: {self.points.book[name].describe()}"

    def action_goto(self) -> None:
        name = self._selected()
        if name is None or self.points is None:
            return
        try:
            q_goal = q_for_point(self.session.robot, self.points.book[name], self.session.q)
        except ScaraError as exc:
            self.say(f"Cannot go to {name}: {exc}", "error")
            return
        self.start_move(q_goal, name)

    def action_type_target(self) -> None:
        """Type a pose (world mode) or joint values (joint mode) and go there, checked like a jog."""
        if self.moving:
            self.say("The robot is moving (Esc stops it).", "warning")
            return
        robot, q, world = self.session.robot, self.session.q.copy(), self.session.cell.world

        def free(q_goal: NDArray[np.float64]) -> NDArray[np.float64]:
            refusal = move_refusal(world, q, q_goal)
            if refusal:
                raise TargetError(refusal)
            return q_goal

        if self.mode == "joint":
            dialog = TargetScreen("Go to the typed joints (joint mode; m: world):", JOINT_FIELDS,
                                  joint_field_texts(q), lambda texts: free(read_joints(robot, texts)))
        else:
            here = point_from_q(robot, q)
            dialog = TargetScreen("Go to the typed pose (world mode; m: joints):", POSE_FIELDS,
                                  pose_field_texts(here),
                                  lambda texts: free(pose_goal(robot, read_point(texts[:4], texts[4]), q)),
                                  hand=here.hand or "")

        def typed(q_goal: NDArray[np.float64] | None) -> None:
            if q_goal is not None:
                self.start_move(q_goal, "the typed " + ("joints" if self.mode == "joint" else "pose"), checked=True)

        self.app.push_screen(dialog, typed)

    def on_screen_resume(self) -> None:
        if self.points is None:
            return
        self.refresh_robot()
        if self._under_dialog:            # back from one of our own dialogs, not from elsewhere
            self._under_dialog = False
            return
        self.check_disk()

    def on_screen_suspend(self) -> None:
        self._under_dialog = isinstance(self.app.screen, ModalScreen)
        if self._under_dialog:
            return
        self.action_stop(quiet=True)
        if self.points is not None and self.points.book.modified:
            self.app.notify(f"{self.points.name} has unsaved points (Ctrl+S in TEACH saves them).",
                            severity="warning")

    # ------------------------------------------------------------------ app hooks
    def unsaved_changes(self) -> list[str]:
        if self.points is not None and self.points.book.modified:
            return [f"TEACH: unsaved taught points in {self.points.name}"]
        return []

    def palette_commands(self) -> Iterable[SystemCommand]:
        yield SystemCommand("Teach: save points", "write the taught points to the points file", self.action_save)
        yield SystemCommand("Teach: reload points", "read the points file again", self.action_reload)
        yield SystemCommand("Teach: record point", "record the current pose", self.action_record)
        yield SystemCommand("Teach: go to a typed pose or joints", "type the target (t)", self.action_type_target)
        yield SystemCommand("Teach: edit the point's coordinates", "type x, y, z, roll, hand (c)",
                            self.action_edit_point)
        yield SystemCommand("Teach: undo", "undo the last edit of the points (Ctrl+Z)", self.action_undo)
        yield SystemCommand("Teach: redo", "redo the last undone edit (Ctrl+Y)", self.action_redo)
        yield SystemCommand("Teach: speed override", "10, 25, 50, 100 % (v)", self.action_speed)
        yield SystemCommand("Teach: joint/world jog", "switch the jog mode", self.action_toggle_mode)
        yield SystemCommand("Teach: switch hand", "same pose with the other elbow", self.action_switch_hand)
