"""Splitting text a person wrote (a program, a points file) into lines, and positions in it.

Lines end at CR LF, CR or LF only -- where every editor breaks them. Python's
``str.splitlines`` also breaks at form feed, vertical tab, the file/group/record separators,
NEL, U+2028 and U+2029, which editors show inside a line; :func:`split_lines` does not, so
line numbers in messages are the ones the editor shows.

Reading a file (regular files only, bounded) is :func:`scara_tui.core.fileio.read_bounded`.
"""

from __future__ import annotations

import re

__all__ = ["BYTE_ORDER_MARK", "escape_controls", "position_after", "split_lines", "without_byte_order_mark"]

#: What some editors write at the start of a UTF-8 file; it is not part of the text.
BYTE_ORDER_MARK = "\ufeff"

_LINE_BREAK = re.compile(r"\r\n|\r|\n")


def split_lines(text: str) -> list[str]:
    """The lines of ``text`` without their endings (CR LF, CR or LF).

    Like ``str.splitlines`` otherwise: ``""`` has no lines and a final line break does not
    start another line.
    """
    lines = _LINE_BREAK.split(text)
    if lines[-1] == "":
        lines.pop()
    return lines


def position_after(text: str) -> tuple[int, int]:
    """The 1-based (line, column) of the character that would follow ``text`` (columns count
    characters, as the lexer's do)."""
    breaks = list(_LINE_BREAK.finditer(text))
    start = breaks[-1].end() if breaks else 0
    return len(breaks) + 1, len(text) - start + 1


def without_byte_order_mark(text: str) -> str:
    """``text`` without a leading UTF-8 byte-order mark (U+FEFF), which editors do not show."""
    return text[1:] if text.startswith(BYTE_ORDER_MARK) else text


#: Characters a terminal acts on instead of showing: C0 controls but tab and line feed, DEL,
#: C1 controls, and the bidirectional overrides that reorder what is shown.
_CONTROL = re.compile("[\x00-\x08\x0b-\x1f\x7f-\x9f\u202a-\u202e\u2066-\u2069]")


def escape_controls(text: str) -> str:
    """``text`` with every character a terminal would act on shown as an escape (``\\x1b``,
    ``\\u202e``), so text from a file (a PRINT, a point or file name) cannot move the cursor,
    clear the screen or retitle the window. Tab and line feed stay."""
    return _CONTROL.sub(lambda m: f"\\x{ord(m.group()):02x}" if ord(m.group()) < 0x100
                        else f"\\u{ord(m.group()):04x}", text)
