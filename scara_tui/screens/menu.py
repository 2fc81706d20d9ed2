"""The main menu, in the spirit of the seed's DOS OLP: one entry per mode, a function key and a
letter each, and a summary of the robot and workspace."""

from __future__ import annotations

import math

from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.screen import Screen
from textual.widgets import Footer, Header, OptionList, Static
from textual.widgets.option_list import Option

#: (mode, function key, letter, title, description) — the order of the seed's menu.
MENU_ENTRIES = (
    ("view", "f2", "v", "VIEW", "wireframe, camera θ φ ρ D"),
    ("teach", "f3", "t", "TEACH", "jog the axes, record points"),
    ("program", "f4", "p", "PROGRAM", "run, animate, commands"),
    ("evaluate", "f5", "e", "EVALUATE", "joint and world plots"),
    ("files", "f6", "f", "FILES", "manage workspace files"),
    ("edit", "f7", "d", "EDIT", "edit a program"),
    ("quit", "f10", "q", "QUIT", "leave scara-tui"),
)


class MenuScreen(Screen):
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
        yield Footer()

    def _option(self, entry: tuple[str, str, str, str, str]) -> Option:
        mode, key, letter, title, description = entry
        label = Text.assemble((f"{key.upper():>4} ", "bold"), (f"{title:<9}", "bold"),
                              (f" {description}", "dim"))
        available = self.app.mode_available(mode) if hasattr(self.app, "mode_available") else True
        return Option(label, id=mode, disabled=not available)

    def on_mount(self) -> None:
        self.query_one(OptionList).focus()
        self.refresh_info()

    def on_screen_resume(self) -> None:
        self.refresh_info()

    def refresh_info(self) -> None:
        session = self.app.session  # type: ignore[attr-defined]
        robot = session.robot
        pose = robot.fk(session.q)
        program = session.program.name if session.program else "(none)"
        lines = [
            ("Robot", robot.name),
            ("Reach", f"{robot.inner_reach * 1000:.0f} – {robot.reach * 1000:.0f} mm"),
            ("Stroke", f"z {robot.z_range[0] * 1000:.0f} – {robot.z_range[1] * 1000:.0f} mm"),
            ("Workspace", str(session.workspace.folder)),
            ("Programs", str(len(session.workspace.programs()))),
            ("Program", program),
            ("Runs", str(len(session.runs))),
            ("Tool", f"X {pose[0] * 1000:.1f}  Y {pose[1] * 1000:.1f}  Z {pose[2] * 1000:.1f} mm"
                     f"  R {math.degrees(pose[3]):.1f}°  ({session.hand} hand)"),
        ]
        text = Text()
        for name, value in lines:
            text.append(f"{name:<10}", style="bold")
            text.append(f"{value}\n")
        text.append("\nArrows + Enter, a function key or the letter to choose;\n"
                    "Ctrl+P for every command.", style="dim")
        self.query_one("#menu-info", Static).update(text)

    def on_option_list_option_selected(self, event: OptionList.OptionSelected) -> None:
        if event.option.id:
            self.action_choose(event.option.id)

    def action_choose(self, mode: str) -> None:
        self.app.open_mode(mode)  # type: ignore[attr-defined]
