"""Terminal-aware output of the headless commands: colour only on a terminal and never with
``NO_COLOR``, a progress bar only on a terminal, and errors shown as located diagnostics
(a traceback only with ``SCARA_TUI_DEBUG``)."""

from __future__ import annotations

import os
import re
import sys
from collections.abc import Callable
from typing import TextIO

from scara_tui.cli import exitcodes
from scara_tui.core.errors import ScaraError
from scara_tui.core.text import escape_controls
from scara_tui.language.diagnostics import Diagnostic, ProgramError, format_diagnostic


class Output:
    """Writes plain text, with ANSI colour only when the stream is a terminal and
    ``NO_COLOR`` is unset or empty."""

    _CODES = {"red": "31", "green": "32", "yellow": "33", "blue": "34", "bold": "1", "dim": "2"}

    def __init__(self, stream: TextIO | None = None) -> None:
        self.stream = stream if stream is not None else sys.stdout
        self.colour = _wants_colour(self.stream)

    def style(self, text: str, *styles: str) -> str:
        if not self.colour or not styles:
            return text
        codes = ";".join(self._CODES[s] for s in styles)
        return f"\x1b[{codes}m{text}\x1b[0m"

    def line(self, text: str = "", *styles: str) -> None:
        """Print ``text``: control characters from files are shown escaped, only the colours
        this class makes reach the terminal."""
        print(self._safe(self.style(text, *styles)), file=self.stream)

    def diagnostic(self, diag: Diagnostic, source: str | None) -> None:
        text = format_diagnostic(diag, source)
        if self.colour:
            head, _, rest = text.partition("\n")
            colour = "red" if diag.severity == "error" else "yellow"
            text = self.style(head, "bold", colour) + ("\n" + rest if rest else "")
        print(self._safe(text), file=self.stream)

    def _safe(self, text: str) -> str:
        if not self.colour:
            return escape_controls(text)
        return "".join(part if self._SGR.fullmatch(part) else escape_controls(part)
                       for part in self._SGR_SPLIT.split(text))

    #: The colour sequences :meth:`style` writes; any other escape sequence is shown escaped.
    _SGR = re.compile(r"\x1b\[(?:[0-9]+;)*[0-9]+m")
    _SGR_SPLIT = re.compile(r"(\x1b\[(?:[0-9]+;)*[0-9]+m)")


def _wants_colour(stream: TextIO) -> bool:
    if os.environ.get("NO_COLOR", ""):
        return False
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False


class Progress:
    """A one-line progress bar on a terminal stream (nothing when piped)."""

    def __init__(self, label: str, stream: TextIO | None = None, enabled: bool = True) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled and _is_tty(self.stream)
        self.label = label
        self._shown = -1

    def __call__(self, fraction: float) -> None:
        if not self.enabled:
            return
        percent = int(max(0.0, min(1.0, fraction)) * 100)
        if percent == self._shown:
            return
        self._shown = percent
        width = 30
        filled = percent * width // 100
        self.stream.write(f"\r{self.label} [{'#' * filled}{'.' * (width - filled)}] {percent:3d}%")
        self.stream.flush()

    def close(self) -> None:
        if self.enabled and self._shown >= 0:
            self.stream.write("\r" + " " * (len(self.label) + 40) + "\r")
            self.stream.flush()


def _is_tty(stream: TextIO) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False


def report_error(out: Output, exc: ScaraError) -> None:
    """Print a user-facing error: diagnostics with their source lines, or the message."""
    if isinstance(exc, ProgramError):
        for i, diag in enumerate(exc.diagnostics):
            if i:
                out.line()
            out.diagnostic(diag, exc.source)
        count = len(exc.diagnostics)
        if count > 1:
            out.line(f"{count} errors", "bold")
    else:
        out.line(f"error: {exc}", "bold", "red")


def report_internal(out: Output, exc: BaseException) -> None:
    """A bug: one plain message (a traceback only with SCARA_TUI_DEBUG set)."""
    if os.environ.get("SCARA_TUI_DEBUG"):
        import traceback

        traceback.print_exception(exc, file=out.stream)
    out.line(f"internal error: {type(exc).__name__}: {exc}", "bold", "red")
    out.line("this is a bug in scara-tui; please report it (set SCARA_TUI_DEBUG=1 for details)")


def guarded(body: Callable[[Output, Output], int]) -> int:
    """Run a command's ``body(out, err)`` and return its exit code: a user's error
    (:class:`ScaraError`) is shown located and gives 2, anything else is a bug: one plain
    message and 3."""
    out, err = Output(sys.stdout), Output(sys.stderr)
    try:
        return body(out, err)
    except ScaraError as exc:
        report_error(err, exc)
        return exitcodes.PROGRAM_ERROR
    except BrokenPipeError:
        raise  # the reader went away: the entry point ends quietly
    except Exception as exc:  # noqa: BLE001 - a bug: one plain message, never a traceback
        report_internal(err, exc)
        return exitcodes.INTERNAL_ERROR
