"""Located messages about a program: syntax errors, planning errors and warnings.

A :class:`Diagnostic` names a file, a 1-based line and column, says what is wrong in plain
words and may carry a hint ("did you mean MOVE?"). :func:`format_diagnostic` prints it the way
compilers do::

    demo.prg:3:1: error: unknown statement 'MOVEE'
        3 | MOVEE P1
          | ^^^^^
      hint: did you mean MOVE?

:class:`ProgramError` is the exception that carries one or more diagnostics; it derives from
:class:`scara_tui.engine.errors.ScaraError`, so every front end that shows ScaraError messages
shows these too.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from scara_tui.core.errors import ScaraError
from scara_tui.core.text import split_lines

#: Longest slice of a source line shown under a diagnostic (characters).
_MAX_SHOWN = 100


@dataclass(frozen=True)
class Diagnostic:
    """One located message.

    Attributes
    ----------
    file : str
        The program's name as the user gave it (``"<command>"`` for the command line).
    line, column : int
        1-based position of the fault; column 0 means "the whole line".
    message : str
        What is wrong, in plain words.
    hint : str or None
        What to do about it, when the interpreter can tell.
    severity : str
        ``"error"`` or ``"warning"``.
    length : int
        Number of characters to underline (at least 1).
    """

    file: str
    line: int
    column: int
    message: str
    hint: str | None = None
    severity: str = "error"
    length: int = 1

    def location(self) -> str:
        """``file:line:column`` (or ``file:line`` when the column is unknown)."""
        if self.column > 0:
            return f"{self.file}:{self.line}:{self.column}"
        return f"{self.file}:{self.line}" if self.line > 0 else self.file

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form (for ``scara-tui check --json`` and the run report)."""
        return {"file": self.file, "line": self.line, "column": self.column,
                "severity": self.severity, "message": self.message, "hint": self.hint}


def source_line(source: str | None, line: int) -> str | None:
    """Line ``line`` (1-based) of ``source`` without its line ending, or None."""
    if source is None or line < 1:
        return None
    lines = split_lines(source)
    return lines[line - 1] if line <= len(lines) else None


def format_diagnostic(diag: Diagnostic, source: str | None = None) -> str:
    """The diagnostic as text: location, message, the source line with a caret, the hint."""
    head = f"{diag.location()}: {diag.severity}: {diag.message}"
    parts = [head]
    text = source_line(source, diag.line)
    if text is not None:
        shown, caret_col = _window(_printable(text), diag.column)
        gutter = f"{diag.line:>5} | "
        parts.append(gutter + shown)
        if caret_col > 0:
            prefix = "".join("\t" if ch == "\t" else " " for ch in shown[:caret_col - 1])
            width = max(1, min(diag.length, len(shown) - caret_col + 1 if len(shown) >= caret_col else 1))
            parts.append(" " * (len(gutter) - 2) + "| " + prefix + "^" * width)
    if diag.hint:
        parts.append(f"  hint: {diag.hint}")
    return "\n".join(parts)


def format_diagnostics(diags: Iterable[Diagnostic], source: str | None = None) -> str:
    """Several diagnostics, separated by blank lines."""
    return "\n\n".join(format_diagnostic(d, source) for d in diags)


def _printable(text: str) -> str:
    """Replace control characters (other than tab) so a caret line stays aligned."""
    return "".join(ch if ch == "\t" or (ch.isprintable() and ch != "\x7f") else "\ufffd" for ch in text)


def _window(text: str, column: int) -> tuple[str, int]:
    """A slice of at most _MAX_SHOWN characters around ``column``, and the caret's new column."""
    if len(text) <= _MAX_SHOWN:
        return text, column
    start = 0 if column <= 0 else max(0, min(column - 1 - _MAX_SHOWN // 2, len(text) - _MAX_SHOWN))
    shown = text[start:start + _MAX_SHOWN]
    lead = "…" if start > 0 else ""
    tail = "…" if start + _MAX_SHOWN < len(text) else ""
    return lead + shown + tail, (column - start + len(lead)) if column > 0 else 0


def closest(word: str, candidates: Iterable[str], cutoff: float = 0.6) -> str | None:
    """The candidate most like ``word`` (case-insensitive), or None when none is close."""
    pool = {c.upper(): c for c in candidates}
    match = difflib.get_close_matches(word.upper(), list(pool), n=1, cutoff=cutoff)
    return pool[match[0]] if match else None


class ProgramError(ScaraError):
    """A program cannot be parsed, planned or run; carries the located diagnostics.

    ``str(error)`` is the full formatted text (with source lines and carets when the source
    is known).
    """

    def __init__(self, diagnostics: Sequence[Diagnostic], source: str | None = None) -> None:
        self.diagnostics = tuple(diagnostics)
        self.source = source
        super().__init__(format_diagnostics(self.diagnostics, source))

    @property
    def first(self) -> Diagnostic:
        """The first diagnostic (the one a one-line status bar shows)."""
        return self.diagnostics[0]


class Failure(Exception):
    """One diagnostic raised to stop parsing or compiling at it; whoever collects the
    diagnostics catches it (and raises :class:`ProgramError` with them)."""

    def __init__(self, diag: Diagnostic) -> None:
        super().__init__(diag.message)
        self.diag = diag
