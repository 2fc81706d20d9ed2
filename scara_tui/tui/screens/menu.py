"""The main menu, in the spirit of the seed's DOS OLP: one entry per mode, a function key and a
letter each, and a summary of the robot and workspace."""

from __future__ import annotations

import math
from pathlib import Path

from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.widgets import Footer, Header, OptionList, Static
from textual.widgets.option_list import Option

from scara_tui.core.units import fixed
from scara_tui.tui.screens.base import ScaraScreen
from scara_tui.tui.widgets.robot_view import make_view, session_workcell, show_robot
from scara_tui.tui.widgets.view3d import WireframeView
from scara_tui.workspace.folder import DEMO_PROGRAM

#: (mode, function key, letter, title, description) — the order of the seed's menu.
MENU_ENTRIES = (
    ("view", "f2", "v", "VIEW", "camera and wireframe"),
    ("teach", "f3", "t", "TEACH", "jog, record points"),
    ("program", "f4", "p", "PROGRAM", "run and animate"),
    ("evaluate", "f5", "e", "EVALUATE", "joint and world plots"),
    ("files", "f6", "f", "FILES", "workspace files"),
    ("edit", "f7", "d", "EDIT", "edit a program"),
    ("quit", "f10", "q", "QUIT", "leave scara-tui"),
)


class MenuScreen(ScaraScreen):
    """The main menu."""

    CSS_PATH = "menu.tcss"
    BINDINGS = [
        Binding(letter, f"choose('{mode}')", title.title(), show=False, id=f"menu.{mode}")
        for mode, _key, letter, title, _ in MENU_ENTRIES
    ]

    def compose(self) -> ComposeResult:
        yield Header()
        with Horizontal(id="menu-body"):
            with Vertical(id="menu-left"):
                yield Static("MAIN MENU", id="menu-title")
                yield OptionList(*[self._option(entry) for entry in MENU_ENTRIES], id="menu-options")
                yield Static(id="menu-info")
            workcell, _problem = session_workcell(self.session)
            yield make_view(self.session, id="menu-view", workcell=workcell)
        yield Footer()

    def _option(self, entry: tuple[str, str, str, str, str]) -> Option:
        mode, key, letter, title, description = entry
        label = Text.assemble((f"{key.upper():>3} ", "bold"), (f"{title:<9}", "bold"),
                              (f" {description}", "dim"))
        return Option(label, id=mode)

    def on_mount(self) -> None:
        self.query_one(OptionList).focus()
        self.refresh_info()

    def on_screen_resume(self) -> None:
        self.refresh_info()
        show_robot(self.query_one("#menu-view", WireframeView), self.session)

    def ascii_mode_changed(self, ascii_mode: bool) -> None:
        self.query_one("#menu-view", WireframeView).set_ascii(ascii_mode)

    def program_changed(self, program: Path | None) -> None:
        self.refresh_info()

    def refresh_info(self) -> None:
        session = self.session
        robot = session.robot
        pose = robot.fk(session.q)
        program = session.program.name if session.program else "(none)"
        lines = [
            ("Robot", robot.name),
            ("Reach", f"{robot.inner_reach * 1000:.0f}–{robot.reach * 1000:.0f} mm, "
                      f"z {robot.z_range[0] * 1000:.0f}–{robot.z_range[1] * 1000:.0f} mm"),
            ("Folder", display_folder(session.workspace.folder)),
            ("Program", f"{program} ({len(session.workspace.programs())} in folder, {len(session.runs)} runs)"),
            ("Tool", f"{fixed(pose[0] * 1000, 0)} {fixed(pose[1] * 1000, 0)} {fixed(pose[2] * 1000, 0)} mm "
                     f"{fixed(math.degrees(pose[3]), 0)}° {session.hand}"),
        ]
        text = Text(no_wrap=True, overflow="ellipsis")
        for name, value in lines:
            text.append(f"{name:<8}", style="bold")
            text.append(f"{value}\n")
        if session.program is None:
            hint = "F6: make a program"
        elif session.restored or session.runs or session.program.name != DEMO_PROGRAM:
            hint = f"F4, r: run {session.program.name}"
        else:
            hint = "F4, r: run the demo"
        text.append(f"{hint} · Ctrl+P: commands", style="dim")
        self.query_one("#menu-info", Static).update(text)

    def on_option_list_option_selected(self, event: OptionList.OptionSelected) -> None:
        if event.option.id:
            self.action_choose(event.option.id)

    def action_choose(self, mode: str) -> None:
        self.app.open_mode(mode)


def display_folder(folder: Path) -> str:
    """``folder`` for people: under the home directory as ``~/...``, else absolute."""
    try:
        home = Path.home()
        return str(Path("~") / folder.relative_to(home)) if folder != home else "~"
    except (RuntimeError, ValueError):
        return str(folder)
