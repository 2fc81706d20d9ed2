"""The base of scara-tui's mode screens: the typed app and session, and the app's hooks.

Every mode's screen (MENU, VIEW, TEACH, PROGRAM, EVALUATE, FILES, EDIT) is a
:class:`ScaraScreen`. It reaches the application's state through :attr:`session` (typed),
follows the app's reactive ``ascii_mode`` and ``program`` (override :meth:`ascii_mode_changed`
and :meth:`program_changed`), and answers the app's questions: :meth:`unsaved_changes` for
the quit guard, :meth:`palette_commands` for the command palette, :meth:`file_moved` when
FILES renamed or deleted a file.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING, cast

from textual.app import SystemCommand
from textual.screen import Screen

if TYPE_CHECKING:
    from scara_tui.tui.app import ScaraApp
    from scara_tui.tui.session import Session


class ScaraScreen(Screen):
    """A mode screen of :class:`~scara_tui.tui.app.ScaraApp`."""

    @property
    def app(self) -> ScaraApp:  # type: ignore[override]
        """The application, typed."""
        return cast("ScaraApp", super().app)

    @property
    def session(self) -> Session:
        """The application's shared state."""
        return self.app.session

    def on_mount(self) -> None:
        # runs after the subclass's on_mount (Textual calls the handler of every class)
        self.watch(self.app, "ascii_mode", self.ascii_mode_changed, init=False)
        self.watch(self.app, "program", self.program_changed, init=False)

    # ----------------------------------------------------------- the app's hooks
    def ascii_mode_changed(self, ascii_mode: bool) -> None:
        """ASCII drawing was switched on (True) or off: draw again."""

    def program_changed(self, program: Path | None) -> None:
        """The current program (``session.program``) is now ``program``."""

    def unsaved_changes(self) -> list[str]:
        """Descriptions of this screen's unsaved work, for the quit guard (none by default)."""
        return []

    def palette_commands(self) -> Iterable[SystemCommand]:
        """This screen's commands for the command palette (none by default)."""
        return ()

    def file_moved(self, old: Path, new: Path | None) -> None:
        """FILES renamed ``old`` to ``new`` (a file or a folder), or deleted it (``new`` None)."""
