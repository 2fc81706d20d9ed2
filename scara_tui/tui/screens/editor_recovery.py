"""EDIT's recovery: autosave of unsaved work, its offer back, and a clean exit on SIGTERM.

While the buffer is dirty it is written every :data:`~scara_tui.workspace.recovery.AUTOSAVE_SECONDS`
(and on SIGHUP/SIGTERM) to a recovery file, which is offered back the next time the file is
opened and removed after a clean save (:mod:`scara_tui.workspace.recovery` does the files).
:class:`RecoveryControls` is mixed into :class:`~scara_tui.tui.screens.editor.EditorScreen`.
"""

from __future__ import annotations

import asyncio
from typing import TYPE_CHECKING

from scara_tui.core.text import split_lines
from scara_tui.tui.screens.dialogs import ConfirmScreen
from scara_tui.workspace.files import plain_reason
from scara_tui.workspace.recovery import (
    AUTOSAVE_SECONDS,
    Autosaver,
    RecoveryStore,
    install_signal_handlers,
    register_flusher,
    uninstall_signal_handlers,
    unregister_flusher,
)

if TYPE_CHECKING:
    from scara_tui.tui.screens.base import ScaraScreen
    from scara_tui.tui.widgets.program_editor import ProgramTextArea

    _Base = ScaraScreen
else:
    _Base = object


class RecoveryControls(_Base):
    """The recovery file of the editor's buffer."""

    relative: str | None
    saved_text: str
    base_digest: str | None
    _store: RecoveryStore | None
    _autosaver: Autosaver | None
    _autosave_warned: bool

    if TYPE_CHECKING:              # provided by EditorScreen
        @property
        def text_area(self) -> ProgramTextArea: ...
        @property
        def dirty(self) -> bool: ...
        def _update_status(self) -> None: ...

    def _start_recovery(self) -> None:
        """Open the workspace's recovery store, autosave every few seconds, flush on signals."""
        self._store = RecoveryStore(self.session.workspace.folder)
        self._autosaver = Autosaver(self._store, lambda: self.relative, lambda: self.text_area.text,
                                    lambda: self.dirty, lambda: self.base_digest)
        register_flusher(self._autosaver.flush)
        install_signal_handlers(on_terminate=self._terminate_requested)
        self.set_interval(AUTOSAVE_SECONDS, self._autosave)

    def _tell_other_recoveries(self) -> None:
        assert self._store is not None
        others = [r.relative for r in self._store.pending() if r.relative != self.relative]
        if others:
            self.notify(f"Unsaved work was recovered for {', '.join(others)}: open it here "
                        "(FILES, F6, marks it with !) to restore it.", severity="warning", timeout=12)

    def on_unmount(self) -> None:
        if self._autosaver is not None:
            self._autosaver.flush()
            unregister_flusher(self._autosaver.flush)
        uninstall_signal_handlers()

    def _terminate_requested(self) -> None:
        """SIGTERM (after the recovery flush): exit cleanly so the terminal is restored."""
        try:
            loop = asyncio.get_running_loop()
        except RuntimeError:
            raise SystemExit(143) from None
        loop.call_soon_threadsafe(lambda: self.app.exit(return_code=143))

    def _offer_recovery(self) -> None:
        if self._store is None or self.relative is None:
            return
        recovery = self._store.load(self.relative)
        if recovery is None:
            return
        if recovery.text == self.saved_text:
            self._store.discard(self.relative)
            return
        changed = (recovery.base_digest is not None and recovery.base_digest != self.base_digest)
        lines = len(split_lines(recovery.text))
        question = (f"Unsaved changes to {self.relative} from {recovery.describe_age()} were "
                    f"recovered ({lines} lines): the editor was closed without saving them "
                    "(a crash, a kill, a lost connection, or quitting without saving).")
        if changed:
            question += "\nThe file on disk has changed since then."
        question += "\nRestore the recovered text?"

        def answered(yes: bool | None) -> None:
            if yes:
                area = self.text_area
                area.replace(recovery.text, (0, 0), area.document.end)
                area.move_cursor((0, 0))
                self.notify(f"Restored the recovered text of {self.relative}; "
                            "Ctrl+S saves it, Ctrl+Z returns to the file's text.")
            else:
                self._store.discard(recovery.relative)  # type: ignore[union-attr]
            self._update_status()

        self.app.push_screen(ConfirmScreen(question, yes="Restore", no="Discard it"), answered)

    def _autosave(self) -> None:
        if self._autosaver is None:
            return
        self._autosaver.maybe_save()
        if self._autosaver.last_error is not None and not self._autosave_warned:
            self._autosave_warned = True
            self.notify(f"cannot write the recovery file: {plain_reason(self._autosaver.last_error)}",
                        severity="warning", timeout=8)
