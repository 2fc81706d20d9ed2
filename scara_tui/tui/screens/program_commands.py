"""PROGRAM's command line: one statement at a time, run like a program, errors shown in place.

A statement (``MOVE P1``, ``SPEED 50``, ``P9 = P1 + XY(0, 0, 30, 0)``) runs in a thread worker
on the screen's :class:`~scara_tui.runs.runner.Runner`, so it continues from the state the
last program or command left. The worker posts messages (:mod:`scara_tui.tui.messages`); a
failed line stays in the command line, selected, with its diagnostic above it.
:class:`CommandLineControls` is mixed into :class:`~scara_tui.tui.screens.program.ProgramScreen`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING

import numpy as np
from rich.text import Text
from textual import work
from textual.actions import SkipAction
from textual.widgets import Static

from scara_tui.core.errors import ScaraError
from scara_tui.engine.control import ControllerConfig
from scara_tui.language.diagnostics import ProgramError, format_diagnostic
from scara_tui.runs import runner as program_run
from scara_tui.tui.messages import CommandFinished, RunCancelled, RunFailed
from scara_tui.tui.widgets.command_line import CommandLine, History
from scara_tui.tui.widgets.program_stage import ProgramStage

if TYPE_CHECKING:
    from scara_tui.tui.screens.program_playback import PlaybackControls

    _Base = PlaybackControls
else:
    _Base = object


class CommandLineControls(_Base):
    """The command line of PROGRAM: submit, complete, show errors, apply the outcome."""

    history: History
    _failed_line: str | None
    _run: int

    if TYPE_CHECKING:              # provided by ProgramScreen
        @property
        def runner(self) -> program_run.Runner: ...
        @property
        def controller(self) -> ControllerConfig: ...
        def _start(self, kind: str) -> None: ...
        def _finish(self) -> None: ...
        def _progress_poster(self, run: int) -> Callable[[float], None]: ...
        def _cancelled(self) -> bool: ...
        def _log_messages(self, messages: Iterable[program_run.Message]) -> None: ...
        def _record_name(self, outcome: program_run.RunOutcome) -> str: ...

    def action_focus_command(self) -> None:
        command_line = self.query_one(CommandLine)
        if command_line.has_focus:
            raise SkipAction()          # ':' and 'i' are typed into the command line
        self.set_focus(command_line)    # at once, not call_later

    def on_input_submitted(self, event: CommandLine.Submitted) -> None:
        if event.input.id != "program-command":
            return
        line = event.value.strip()
        command_line = self.query_one(CommandLine)
        if not line:
            return
        if self.running:
            self._show_diagnostic(Text("A run is in progress: wait or press Esc to cancel it."))
            return
        self.history.add(line)
        command_line.value = ""
        self._clear_diagnostic()
        self._log("command", line)
        self._start("command")
        self._command_worker(self.runner, self._run, line, np.array(self.session.q), self.controller)

    def on_command_line_completion_options(self, event: CommandLine.CompletionOptions) -> None:
        hint = self.query_one("#program-hint", Static)
        if len(event.options) > 1:
            hint.update("  ".join(event.options[:20]))
            hint.add_class("-shown")
        elif not event.options:
            hint.update("no completion")
            hint.add_class("-shown")
        else:
            hint.remove_class("-shown")

    @work(thread=True, exclusive=True, group="program-run", exit_on_error=False)
    def _command_worker(self, runner: program_run.Runner, run: int, line: str, q0: np.ndarray,
                        controller: ControllerConfig) -> None:
        """Execute a command line (in a thread); posts progress and the outcome (no DOM access)."""
        try:
            outcome = runner.execute(line, q0, controller, progress=self._progress_poster(run),
                                     cancel=self._cancelled)
        except program_run.RunCancelled:
            self.post_message(RunCancelled(run))
        except Exception as exc:  # noqa: BLE001 - ProgramError, ScaraError or a bug: shown, never a traceback
            self.post_message(RunFailed(run, exc, line))
        else:
            self.post_message(CommandFinished(run, line, outcome))

    def _command_failed(self, exc: Exception, line: str) -> None:
        self._finish()
        if isinstance(exc, ProgramError):
            text = "\n".join(format_diagnostic(d, line) for d in exc.diagnostics)
            self._log("error", exc.first.message)
        elif isinstance(exc, ScaraError):
            text = str(exc)
            self._log("error", text)
        else:
            text = f"internal error: {type(exc).__name__}: {exc}"
            self._log("error", text)
        self._show_diagnostic(Text(text))
        command_line = self.query_one(CommandLine)
        self._failed_line = line
        command_line.value = line
        command_line.select_all()       # kept for editing; typing replaces it (arrows edit it)
        command_line.focus()

    def on_input_changed(self, event: CommandLine.Changed) -> None:
        if event.input.id != "program-command":
            return
        if self._failed_line is not None and event.value != self._failed_line:
            self._failed_line = None
            self._clear_diagnostic()    # the error was about the old text

    def _command_finished(self, outcome: program_run.CommandOutcome) -> None:
        self._finish()
        if outcome.replay:              # the line alone moves nothing: its "before any motion" is not news
            self._log_messages(m for m in outcome.messages if m.kind != "warning")
        else:
            self._log_messages(outcome.messages)
        if outcome.run is not None:
            run = outcome.run
            self.session.add_run(run.record(self._record_name(run)), kind="command")
            if run.final_q is not None:
                self.session.set_q(run.final_q)
            self.show_outcome(run, play=True)
        elif outcome.replay:
            self._display_motion_so_far()
        elif outcome.final_q is not None:
            self.session.set_q(outcome.final_q)
            self.query_one(ProgramStage).show_q(self.session.q)
        self._update_status()

    def _display_motion_so_far(self) -> None:
        """DISPLAY typed at the command line: the animation of the last motion again, from its
        start (the session's last run when this screen has shown none yet)."""
        if self.playback is None and self.session.runs:
            self.show_record(self.session.runs[-1], play=False)
        if self.playback is None:
            self._log("info", "DISPLAY: nothing has moved yet in this session (r runs the program)")
            return
        self._log("info", "DISPLAY: the motion so far, from its start")
        self.playback.seek(self.playback.start)
        self.playback.stopped_at = None
        self._play()

    def _show_diagnostic(self, text: Text) -> None:
        box = self.query_one("#program-diagnostic", Static)
        box.update(text)
        box.add_class("-shown")

    def _clear_diagnostic(self) -> None:
        self.query_one("#program-diagnostic", Static).remove_class("-shown")
        self.query_one("#program-hint", Static).remove_class("-shown")
