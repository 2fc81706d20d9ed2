"""The Textual application: the seed's menu-driven OLP, one mode per menu entry.

Modes (Textual's ``MODES``) each own a stack of screens; the base screen of each lives in
``scara_tui/screens/<mode>.py``. State shared between modes is the :class:`Session`.
"""

from __future__ import annotations

import importlib
import os
from pathlib import Path
from typing import Iterable

from textual.app import App, SystemCommand
from textual.binding import Binding
from textual.screen import Screen

from scara_tui.engine import ScaraError
from scara_tui.tui.screens.dialogs import ConfirmScreen
from scara_tui.tui.screens.menu import MENU_ENTRIES, MenuScreen
from scara_tui.tui.session import Session
from scara_tui.tui.textual_private import mode_screens
from scara_tui.workspace.folder import Workspace

#: mode -> (module, class) of its base screen.
SCREEN_CLASSES = {
    "view": ("scara_tui.tui.screens.view", "ViewScreen"),
    "teach": ("scara_tui.tui.screens.teach", "TeachScreen"),
    "program": ("scara_tui.tui.screens.program", "ProgramScreen"),
    "evaluate": ("scara_tui.tui.screens.evaluate", "EvaluateScreen"),
    "files": ("scara_tui.tui.screens.files", "FilesScreen"),
    "edit": ("scara_tui.tui.screens.editor", "EditorScreen"),
}


def _screen_class(mode: str) -> type[Screen] | None:
    module_name, class_name = SCREEN_CLASSES[mode]
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name == module_name:
            return None
        raise
    return getattr(module, class_name, None)


class ScaraApp(App):
    """scara-tui's terminal application.

    Parameters
    ----------
    session : Session
        The workspace, robot and shared state.
    """

    TITLE = "scara-tui"
    CSS_PATH = "app.tcss"
    BINDINGS = [
        Binding("f1", "open_mode('menu')", "Menu", id="app.menu"),
        *[Binding(key, f"open_mode('{mode}')", title.title(), show=False, id=f"app.{mode}")
          for mode, key, _letter, title, _ in MENU_ENTRIES],
        Binding("ctrl+t", "toggle_ascii", "ASCII/Braille", show=False, id="app.ascii"),
    ]

    def __init__(self, session: Session, **kwargs) -> None:
        super().__init__(**kwargs)
        self.session = session
        modes = {"menu": MenuScreen}
        for mode in SCREEN_CLASSES:
            cls = _screen_class(mode)
            if cls is not None:
                modes[mode] = cls
        self._modes_available = modes
        for mode, cls in modes.items():
            self.add_mode(mode, cls)

    # ------------------------------------------------------------------ modes
    def mode_available(self, mode: str) -> bool:
        return mode == "quit" or mode in self._modes_available

    def on_mount(self) -> None:
        self.update_titles()
        try:
            keymap = self.session.workspace.keymap()
        except ScaraError as exc:
            self.notify(f"keymap not applied: {exc}", severity="error", timeout=10)
        else:
            if keymap:
                self.set_keymap(keymap)
        self.switch_mode("menu")
        if self.session.workspace.is_empty():
            self.push_screen(
                ConfirmScreen(f"The folder {self.session.workspace.folder} holds no programs yet.\n"
                              "Copy the bundled demo workspace (programs, points, workcell) here?",
                              yes="Copy the demo", no="Start empty"),
                self._demo_answered,
            )

    def _demo_answered(self, yes: bool | None) -> None:
        if not yes:
            return
        try:
            copied = self.session.workspace.install_demo()
        except ScaraError as exc:
            self.notify(str(exc), severity="error", timeout=8)
            return
        self.session.program = self.session.workspace.default_program()
        self.notify(f"Copied {len(copied)} demo files into {self.session.workspace.folder}.")
        self.update_titles()
        if isinstance(self.screen, MenuScreen):
            self.screen.refresh_info()

    def update_titles(self) -> None:
        """Header: robot, workspace and open program."""
        program = self.session.program.name if self.session.program else "no program"
        self.sub_title = f"{self.session.robot.name} · {self.session.workspace.name} · {program}"

    def action_open_mode(self, mode: str) -> None:
        self.open_mode(mode)

    def open_mode(self, mode: str) -> None:
        """Switch to a mode by name (``quit`` quits)."""
        if mode == "quit":
            self.action_request_quit()
            return
        if mode not in self._modes_available:
            self.notify(f"{mode.upper()} is not available in this build.", severity="warning")
            return
        if self.current_mode != mode:
            self.switch_mode(mode)

    def action_toggle_ascii(self) -> None:
        self.session.ascii_mode = not self.session.ascii_mode
        self.notify("ASCII drawing" if self.session.ascii_mode else "Braille drawing")
        for screen in self._mode_stack_screens():
            hook = getattr(screen, "on_ascii_changed", None)
            if hook is not None:
                hook(self.session.ascii_mode)

    # ------------------------------------------------------------------- quit
    def _mode_stack_screens(self) -> Iterable[Screen]:
        yield from mode_screens(self)

    def unsaved_changes(self) -> list[str]:
        """Descriptions of unsaved work on any screen (screens expose ``unsaved_changes()``)."""
        found: list[str] = []
        for screen in self._mode_stack_screens():
            hook = getattr(screen, "unsaved_changes", None)
            if hook is not None:
                found.extend(hook())
        return found

    def action_request_quit(self) -> None:
        unsaved = self.unsaved_changes()
        if not unsaved:
            self.exit()
            return
        listing = "\n".join(f"  • {item}" for item in unsaved)
        self.push_screen(ConfirmScreen(f"Unsaved changes:\n{listing}\nQuit and lose them?",
                                       yes="Quit without saving", no="Stay"),
                         lambda yes: self.exit() if yes else None)

    async def action_quit(self) -> None:
        self.action_request_quit()

    # ---------------------------------------------------------- command palette
    def get_system_commands(self, screen: Screen) -> Iterable[SystemCommand]:
        yield from super().get_system_commands(screen)
        for mode, key, _letter, title, description in MENU_ENTRIES:
            if self.mode_available(mode):
                yield SystemCommand(f"{title.title()} ({key.upper()})", description,
                                    lambda m=mode: self.open_mode(m))
        yield SystemCommand("Toggle ASCII / Braille drawing", "for terminals without Braille glyphs",
                            self.action_toggle_ascii)
        for command in getattr(screen, "palette_commands", lambda: [])():
            yield command


def run_app(folder: str | os.PathLike[str] = ".", ascii_mode: bool = False,
            robot_path: str | None = None) -> int:
    """Open the application on a workspace folder; returns the exit code."""
    import sys

    try:
        workspace = Workspace(Path(folder), Path(robot_path) if robot_path else None)
    except ScaraError as exc:
        print(f"scara-tui: {exc}", file=sys.stderr)
        return 2
    session = Session(workspace, ascii_mode=ascii_mode)
    app = ScaraApp(session)
    app.run()
    return app.return_code or 0
