"""The base of scara-tui's mode screens: the typed app and session, and the app's hooks.

Every mode's screen (MENU, VIEW, TEACH, PROGRAM, EVALUATE, FILES, EDIT) is a
:class:`ScaraScreen`. It reaches the application's state through :attr:`session` (typed),
follows the app's reactive ``ascii_mode`` and ``program`` (override :meth:`ascii_mode_changed`
and :meth:`program_changed`), and answers the app's questions: :meth:`unsaved_changes` for
the quit guard, :meth:`palette_commands` for the command palette, :meth:`file_moved` when
FILES renamed or deleted a file. F12 shows :meth:`full_texts` and the screen's recent
messages in full (:mod:`scara_tui.tui.screens.message_panel`).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

from textual.app import SystemCommand
from textual.binding import Binding
from textual.screen import Screen

from scara_tui.tui.screens.message_panel import FULL_TEXT_KEY, MessagePanel

if TYPE_CHECKING:
    from scara_tui.tui.app import ScaraApp
    from scara_tui.tui.session import Session


#: How many of a screen's messages (toasts) F12 shows again.
RECENT_MESSAGES = 20


class ScaraScreen(Screen):
    """A mode screen of :class:`~scara_tui.tui.app.ScaraApp`."""

    BINDINGS = [Binding(FULL_TEXT_KEY, "full_text", "Full text", show=False, id="app.full_text")]

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        #: The screen's recent messages, (severity, text), newest last.
        self.recent_messages: deque[tuple[str, str]] = deque(maxlen=RECENT_MESSAGES)

    def notify(self, message: str, **kwargs: Any) -> None:
        """A toast, also kept for F12 (a toast is cut to its box and vanishes)."""
        self.recent_messages.append((str(kwargs.get("severity", "information")), str(message)))
        super().notify(message, **kwargs)

    def full_texts(self) -> list[tuple[str, str]]:
        """(title, text) of what this screen shows cut short at 80 x 24, in full (none by default)."""
        return []

    def action_full_text(self) -> None:
        """F12: this screen's long texts and recent messages in full, in a scrolling panel."""
        recent = [(f"message ({severity})", text) for severity, text in reversed(self.recent_messages)]
        self.app.push_screen(MessagePanel([*self.full_texts(), *recent]))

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
