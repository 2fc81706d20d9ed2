"""The PROGRAM screen's command line: an Input with history (up/down) and Tab completion.

The history and the completion are plain classes/functions (no Textual) so they can be tested
on their own; :class:`CommandLine` wires them to the keys.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

from textual.binding import Binding
from textual.message import Message
from textual.widgets import Input

_WORD_CHARS = re.compile(r"[A-Za-z0-9_]")


class History:
    """Entered commands, newest last, with a browsing cursor.

    Parameters
    ----------
    limit : int
        Most entries kept.
    """

    def __init__(self, entries: Iterable[str] = (), limit: int = 200) -> None:
        self.limit = limit
        self.entries: list[str] = []
        for entry in entries:
            self.add(entry)
        self._cursor = len(self.entries)
        self._draft = ""

    def add(self, line: str) -> None:
        """Remember ``line`` (blank lines and a repeat of the last entry are not stored)."""
        line = line.strip()
        if line and (not self.entries or self.entries[-1] != line):
            self.entries.append(line)
            del self.entries[:-self.limit]
        self._cursor = len(self.entries)
        self._draft = ""

    def previous(self, current: str) -> str:
        """The entry before the cursor (the oldest stays); ``current`` is kept as the draft."""
        if self._cursor == len(self.entries):
            self._draft = current
        if self._cursor > 0:
            self._cursor -= 1
        return self.entries[self._cursor] if self.entries else current

    def next(self) -> str:
        """The entry after the cursor, or the draft typed before browsing."""
        if self._cursor < len(self.entries):
            self._cursor += 1
        return self.entries[self._cursor] if self._cursor < len(self.entries) else self._draft


@dataclass(frozen=True)
class Completion:
    """Result of completing the word before the cursor.

    Attributes
    ----------
    text : str
        The new line.
    cursor : int
        The new cursor position.
    options : tuple of str
        Every candidate that matched (several: the user has to type more).
    """

    text: str
    cursor: int
    options: tuple[str, ...]


def complete(text: str, cursor: int, candidates: Iterable[str]) -> Completion:
    """Complete the word that ends at ``cursor`` from ``candidates`` (case-insensitive).

    A unique match replaces the word (and adds a space at the end of the line); several matches extend the word to
    their longest common prefix; none leaves the line as it is. Keywords (all upper case) are
    written in upper case, other names as they were defined.
    """
    cursor = max(0, min(cursor, len(text)))
    start = word_start(text, cursor)
    word = text[start:cursor]
    if not word:
        return Completion(text, cursor, ())
    seen: dict[str, str] = {}
    for candidate in candidates:
        if candidate.upper().startswith(word.upper()):
            seen.setdefault(candidate.upper(), candidate)
    options = tuple(sorted(seen.values(), key=str.upper))
    if not options:
        return Completion(text, cursor, ())
    if len(options) == 1:
        replacement = options[0]
        after = text[cursor:]
        if not after:
            replacement += " "
        new = text[:start] + replacement + after
        return Completion(new, start + len(replacement), options)
    prefix = _common_prefix([o.upper() for o in options])
    if len(prefix) <= len(word):
        return Completion(text, cursor, options)
    shown = prefix if word.upper() == word else prefix.lower()
    new = text[:start] + shown + text[cursor:]
    return Completion(new, start + len(shown), options)


def word_start(text: str, cursor: int) -> int:
    """Index where the word (letters, digits, ``_``) ending at ``cursor`` starts."""
    start = max(0, min(cursor, len(text)))
    while start > 0 and _WORD_CHARS.match(text[start - 1]):
        start -= 1
    return start


def _common_prefix(words: Sequence[str]) -> str:
    first, last = min(words), max(words)
    n = 0
    while n < min(len(first), len(last)) and first[n] == last[n]:
        n += 1
    return first[:n]


class CommandLine(Input):
    """A one-line Input for statements of the robot language.

    Parameters
    ----------
    candidates : callable(text_before_word) returning an iterable of str
        Words Tab may complete to (keywords, the current point names), asked at each Tab with
        the line's text before the word being completed.
    history : History, optional
        Shared history (default: a new one).

    Messages
    --------
    CommandLine.CompletionOptions
        Posted after Tab with the matching words (for a hint line).
    """

    BINDINGS = [
        Binding("up", "history_previous", "Previous command", show=False, id="program.history_up"),
        Binding("down", "history_next", "Next command", show=False, id="program.history_down"),
        Binding("tab", "complete", "Complete", show=False, priority=True, id="program.complete"),
    ]

    class CompletionOptions(Message):
        """Tab found these words (empty: nothing matched)."""

        def __init__(self, options: tuple[str, ...]) -> None:
            super().__init__()
            self.options = options

    def __init__(self, candidates: Callable[[str], Iterable[str]], history: History | None = None,
                 **kwargs) -> None:
        super().__init__(**kwargs)
        self.cursor_blink = False
        self._candidates = candidates
        self.history = history if history is not None else History()

    def action_history_previous(self) -> None:
        self.value = self.history.previous(self.value)
        self.cursor_position = len(self.value)

    def action_history_next(self) -> None:
        self.value = self.history.next()
        self.cursor_position = len(self.value)

    def action_complete(self) -> None:
        if not self.has_focus:
            self.screen.focus_next()
            return
        before = word_start(self.value, self.cursor_position)
        result = complete(self.value, self.cursor_position, self._candidates(self.value[:before]))
        if result.text != self.value:
            self.value = result.text
        self.cursor_position = result.cursor
        self.post_message(self.CompletionOptions(result.options))
