"""A TextArea for robot programs: the language's highlighting and marks at diagnostics.

Textual highlights through tree-sitter, which has no grammar for the robot language; this
subclass fills the per-line highlight map (through the hook of
:class:`~scara_tui.tui.textual_private.DocumentHookTextArea`) from the language's own lexer
(:mod:`scara_tui.tui.widgets.highlight`), and adds the check's diagnostics as underlined
ranges.
"""

from __future__ import annotations

from dataclasses import dataclass

from rich.style import Style
from textual.binding import Binding
from textual.widgets import TextArea
from textual.widgets.text_area import (
    Document,
    EditResult,
    Highlight,
    Location,
    TextAreaTheme,
)

from scara_tui.core.text import split_lines
from scara_tui.tui.textual_private import DocumentHookTextArea
from scara_tui.tui.widgets.highlight import ERROR_TOKEN, highlights_for

ERROR_MARK = "scara.diagnostic.error"
WARNING_MARK = "scara.diagnostic.warning"
THEME_NAME = "scara"

#: Keys the plain TextArea takes that the application uses for its modes (F5-F7).
_APP_KEYS = {"f5", "f6", "f7"}


@dataclass(frozen=True)
class Mark:
    """A range to underline: 1-based line and column (0 = the whole line), length in characters."""

    line: int
    column: int
    length: int = 1
    severity: str = "error"


class _LanguageLines(str):
    """Text whose ``splitlines`` breaks only where the robot language does (CR LF, CR, LF)."""

    def splitlines(self, keepends: bool = False) -> list[str]:  # type: ignore[override]
        assert not keepends
        return split_lines(self)


class LanguageLinesDocument(Document):
    """A Textual document whose rows are the language's lines.

    Textual's :class:`~textual.document.Document` splits with ``str.splitlines``, which also
    breaks at form feed, NEL, U+2028 and others: rows would then disagree with the lexer's line
    numbers, and saving would turn such a character into a newline. Here only CR LF, CR and LF
    end a row (:func:`~scara_tui.core.text.split_lines`); other characters stay in
    the line.
    """

    def __init__(self, text: str) -> None:
        super().__init__(_LanguageLines(text))

    def replace_range(self, start: Location, end: Location, text: str) -> EditResult:
        return super().replace_range(start, end, _LanguageLines(text))


def _scara_theme() -> TextAreaTheme:
    base = TextAreaTheme.get_builtin_theme("css")
    assert base is not None
    styles = dict(base.syntax_styles)
    styles[ERROR_TOKEN] = Style(color="red", underline=True)
    styles[ERROR_MARK] = Style(color="red", bold=True, underline=True)
    styles[WARNING_MARK] = Style(color="yellow", underline=True)
    return TextAreaTheme(name=THEME_NAME, syntax_styles=styles)


class ProgramTextArea(DocumentHookTextArea, inherit_bindings=False):
    """The editor's text area.

    Parameters
    ----------
    text : str
        Initial text.
    file_name : str
        Chooses the highlighter (``.prg`` robot language, ``.yaml`` YAML, else none).
    **kwargs
        Passed to :class:`textual.widgets.TextArea`.
    """

    BINDINGS = [binding for binding in TextArea.BINDINGS
                if not (isinstance(binding, Binding) and binding.key in _APP_KEYS)] + [
        Binding("ctrl+home", "document_start", "Start of text", show=False),
        Binding("ctrl+end", "document_end", "End of text", show=False),
    ]

    _file_name: str = ""
    _marks: tuple[Mark, ...] = ()

    def __init__(self, text: str = "", *, file_name: str = "", **kwargs) -> None:
        self._file_name = file_name
        self._marks = ()
        kwargs.setdefault("show_line_numbers", True)
        kwargs.setdefault("soft_wrap", False)
        kwargs.setdefault("tab_behavior", "indent")
        super().__init__(text, **kwargs)
        self.register_theme(_scara_theme())
        self.theme = THEME_NAME
        self.indent_width = 2

    def plain_document(self, text: str) -> Document:
        return LanguageLinesDocument(text)

    # ------------------------------------------------------------ public API
    @property
    def file_name(self) -> str:
        return self._file_name

    def set_file(self, file_name: str, text: str) -> None:
        """Load ``text`` as the content of ``file_name`` (clears history and marks)."""
        self._file_name = file_name
        self._marks = ()
        self.load_text(text)

    def rename(self, file_name: str) -> None:
        """The buffer now belongs to ``file_name`` (keeps text, cursor and undo history)."""
        self._file_name = file_name
        self.rebuild_highlights()
        self.refresh()

    @property
    def marks(self) -> tuple[Mark, ...]:
        return self._marks

    def set_marks(self, marks: tuple[Mark, ...] | list[Mark]) -> None:
        """Underline these ranges (from the last check) until the next call."""
        self._marks = tuple(marks)
        self.rebuild_highlights()
        self.refresh()

    def action_document_start(self) -> None:
        self.move_cursor((0, 0))

    def action_document_end(self) -> None:
        self.move_cursor(self.document.end)

    # -------------------------------------------------------- highlighting
    def fill_highlights(self, highlights: dict[int, list[Highlight]]) -> None:
        text = self.document.text
        for row, spans in highlights_for(self._file_name, text).items():
            highlights[row].extend(spans)
        if self._marks:
            lines = split_lines(text) or [""]
            for mark in self._marks:
                row = mark.line - 1
                if not 0 <= row < len(lines):
                    continue
                line = lines[row]
                name = ERROR_MARK if mark.severity == "error" else WARNING_MARK
                if mark.column <= 0 or mark.column > len(line):
                    highlights[row].append((0, None, name))
                    continue
                start = len(line[:mark.column - 1].encode("utf-8"))
                end = len(line[:mark.column - 1 + max(1, mark.length)].encode("utf-8"))
                highlights[row].append((start, end, name))
