"""The program's message log: PRINT output, DISPLAY marks, warnings and errors with their line.

Entries keep their text in :attr:`LogPane.entries` (``(kind, text)``) so tests and the screen can
ask what was logged without reading the rendered lines.
"""

from __future__ import annotations

from rich.text import Text
from textual.widgets import RichLog

#: kind -> (prefix, style). Styles are plain Rich names so NO_COLOR still leaves the prefixes.
KINDS = {
    "info": ("", ""),
    "print": ("", "bold"),
    "display": ("DISPLAY ", "cyan"),
    "event": ("! ", "yellow"),
    "warning": ("warning: ", "yellow"),
    "error": ("error: ", "bold red"),
    "command": ("> ", "dim"),
}


class LogPane(RichLog):
    """A RichLog with kinds of messages.

    Parameters
    ----------
    limit : int
        Most entries kept (older ones scroll away).
    """

    DEFAULT_CSS = """
    LogPane { background: $surface; scrollbar-size-vertical: 1; }
    """

    def __init__(self, *, limit: int = 1000, name: str | None = None, id: str | None = None,
                 classes: str | None = None) -> None:
        super().__init__(max_lines=limit, wrap=True, markup=False, highlight=False,
                         auto_scroll=True, min_width=16, name=name, id=id, classes=classes)
        self.limit = limit
        self.entries: list[tuple[str, str]] = []

    def add(self, kind: str, text: str, line: object = None) -> None:
        """Log ``text`` as ``kind`` (a key of KINDS), prefixed with ``line N:`` when given."""
        prefix, style = KINDS.get(kind, ("", ""))
        where = f"line {line}: " if line is not None else ""
        message = f"{prefix}{where}{text}"
        self.entries.append((kind, message))
        del self.entries[:-self.limit]
        self.write(Text(message, style=style))

    def reset(self) -> None:
        """Forget every entry."""
        self.entries.clear()
        self.clear()

    def full_text(self, last: int = 30) -> str:
        """The ``last`` entries, one a line, oldest first (for F12's full-text panel)."""
        return "\n".join(text for _kind, text in self.entries[-last:])

    def texts(self, kind: str | None = None) -> list[str]:
        """Logged texts (of one kind, or all)."""
        return [text for k, text in self.entries if kind is None or k == kind]
