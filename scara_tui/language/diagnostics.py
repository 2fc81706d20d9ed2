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
import re
from bisect import bisect_right
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from scara_tui.core.errors import ScaraError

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


#: Where lines end: CR LF, CR or LF only, as :func:`scara_tui.core.text.split_lines` splits.
_LINE_BREAK = re.compile(r"\r\n|\r|\n")


def line_starts(text: str) -> list[int]:
    """The offset of the start of every line of ``text``: 0, then the offset after each line
    break (CR LF, CR or LF). A final line break starts an empty last entry."""
    return [0, *(m.end() for m in _LINE_BREAK.finditer(text))]


class SourceLines:
    """A text's lines found once: line ``n`` and the (line, column) of an offset in O(log n).

    The lines are those of :func:`scara_tui.core.text.split_lines` (the editor's), so a
    diagnostic's line is the line an editor shows; ``len()`` is their number.
    """

    def __init__(self, text: str) -> None:
        self.text = text
        self.starts = line_starts(text)
        # A final line break (or an empty text) does not start another line.
        self.count = len(self.starts) - 1 if self.starts[-1] == len(text) else len(self.starts)

    def __len__(self) -> int:
        return self.count

    def line(self, number: int) -> str | None:
        """Line ``number`` (1-based) without its line ending, or None past either end."""
        if not 1 <= number <= self.count:
            return None
        start = self.starts[number - 1]
        if number == len(self.starts):  # the last line, with no line break after it
            return self.text[start:]
        end = self.starts[number]       # the next line's start, after this line's break
        end -= 2 if end - 2 >= start and self.text.startswith("\r\n", end - 2) else 1
        return self.text[start:end]

    def position(self, offset: int) -> tuple[int, int]:
        """The 1-based (line, column) of the character at ``offset`` (columns count characters)."""
        index = bisect_right(self.starts, offset) - 1
        return index + 1, offset - self.starts[index] + 1


_last_lines: SourceLines | None = None


def source_lines(source: str) -> SourceLines:
    """The :class:`SourceLines` of ``source``, reused while the same text is asked about (so
    formatting one diagnostic after another does not split the text again)."""
    global _last_lines
    last = _last_lines
    if last is not None and last.text is source:
        return last
    last = _last_lines = SourceLines(source)
    return last


def source_line(source: str | SourceLines | None, line: int) -> str | None:
    """Line ``line`` (1-based) of ``source`` without its line ending, or None."""
    if source is None or line < 1:
        return None
    return (source if isinstance(source, SourceLines) else source_lines(source)).line(line)


def format_diagnostic(diag: Diagnostic, source: str | SourceLines | None = None) -> str:
    """The diagnostic as text: location, message, the source line with a caret, the hint.

    ``source`` is the program's text (or its :class:`SourceLines`); only a window of at most
    100 characters of a long line is shown and escaped.
    """
    head = f"{diag.location()}: {diag.severity}: {diag.message}"
    parts = [head]
    text = source_line(source, diag.line)
    if text is not None:
        shown, caret_col = _window(text, diag.column)
        shown = _printable(shown)
        gutter = f"{diag.line:>5} | "
        parts.append(gutter + shown)
        if caret_col > 0:
            prefix = "".join("\t" if ch == "\t" else " " for ch in shown[:caret_col - 1])
            width = max(1, min(diag.length, len(shown) - caret_col + 1 if len(shown) >= caret_col else 1))
            parts.append(" " * (len(gutter) - 2) + "| " + prefix + "^" * width)
    if diag.hint:
        parts.append(f"  hint: {diag.hint}")
    return "\n".join(parts)


def format_diagnostics(diags: Iterable[Diagnostic], source: str | SourceLines | None = None) -> str:
    """Several diagnostics, separated by blank lines (the source split into lines once)."""
    lines = SourceLines(source) if isinstance(source, str) else source
    return "\n\n".join(format_diagnostic(d, lines) for d in diags)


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
