"""Turning program text into tokens.

The lexer never raises: a character or literal it cannot read becomes an ``ERROR`` token and a
:class:`~scara_tui.language.diagnostics.Diagnostic`, and lexing goes on, so the parser can
report every syntax error of a file in one pass.

Lexical rules
-------------
* Comments run from ``'`` or ``;`` to the end of the line (outside strings).
* Numbers: ``12``, ``1.5``, ``.5``, ``2e3``, ``1.5E-3``.
* Strings: double quotes on one line; ``""`` inside a string is one quote character.
* Names: a letter or ``_`` then letters, digits, ``_`` (ASCII); case-insensitive.
* Operators: ``+ - * / ^ ( ) , = :``.
* Hand: ``/L`` or ``/R`` written with no space (and not followed by a letter or digit) is the
  hand of a point; to divide by a variable called L or R write ``A / L``.
"""

from __future__ import annotations

from .diagnostics import Diagnostic
from .tokens import Kind, Token

_OPERATORS = set("+-*/^(),=:")
_COMMENT = ("'", ";")


def _is_name_start(ch: str) -> bool:
    return ch.isascii() and (ch.isalpha() or ch == "_")


def _is_name_char(ch: str) -> bool:
    return ch.isascii() and (ch.isalnum() or ch == "_")


def tokenize(text: str, file: str = "<program>") -> tuple[list[Token], list[Diagnostic]]:
    """Split ``text`` into tokens.

    Returns
    -------
    tokens : list of Token
        Every line's tokens followed by a NEWLINE token; the list ends with EOF.
    diagnostics : list of Diagnostic
        One per unreadable character run or literal.
    """
    tokens: list[Token] = []
    diags: list[Diagnostic] = []
    lines = text.splitlines()
    for line_no, line in enumerate(lines, start=1):
        _tokenize_line(line, line_no, file, tokens, diags)
        tokens.append(Token(Kind.NEWLINE, "", line_no, len(line) + 1))
    last = len(lines) + 1 if lines else 1
    tokens.append(Token(Kind.EOF, "", last, 1))
    return tokens, diags


def _tokenize_line(line: str, line_no: int, file: str, tokens: list[Token],
                   diags: list[Diagnostic]) -> None:
    i = 0
    n = len(line)
    while i < n:
        ch = line[i]
        col = i + 1
        if ch in " \t\f\v":
            i += 1
        elif ch in _COMMENT:
            return
        elif ch.isascii() and (ch.isdigit() or (ch == "." and i + 1 < n and line[i + 1].isascii()
                                                 and line[i + 1].isdigit())):
            i = _number(line, i, line_no, file, tokens, diags)
        elif _is_name_start(ch):
            j = i + 1
            while j < n and _is_name_char(line[j]):
                j += 1
            tokens.append(Token(Kind.NAME, line[i:j], line_no, col))
            i = j
        elif ch == '"':
            i = _string(line, i, line_no, file, tokens, diags)
        elif ch == "/" and i + 1 < n and line[i + 1].upper() in ("L", "R") and (
                i + 2 >= n or not _is_name_char(line[i + 2])):
            tokens.append(Token(Kind.HAND, line[i:i + 2], line_no, col,
                                "left" if line[i + 1].upper() == "L" else "right"))
            i += 2
        elif ch in _OPERATORS:
            tokens.append(Token(Kind.OP, ch, line_no, col))
            i += 1
        else:
            j = i + 1
            while j < n and not _starts_token(line[j]):
                j += 1
            bad = line[i:j]
            diags.append(Diagnostic(file, line_no, col, _bad_character_message(bad),
                                    _bad_character_hint(bad), length=j - i))
            tokens.append(Token(Kind.ERROR, bad, line_no, col))
            i = j


def _starts_token(ch: str) -> bool:
    return (ch in " \t" or ch in _COMMENT or ch in _OPERATORS or ch == '"'
            or (ch.isascii() and (ch.isalnum() or ch in "_.")))


def _bad_character_message(bad: str) -> str:
    first = bad[0]
    code = f"U+{ord(first):04X}"
    shown = first if first.isprintable() else code
    if len(bad) == 1:
        return f"unexpected character '{shown}' ({code})" if first.isprintable() else f"unexpected character {code}"
    return f"unexpected characters starting with '{shown}' ({code})" if first.isprintable() \
        else f"unexpected characters starting with {code}"


def _bad_character_hint(bad: str) -> str | None:
    hints = {"’": "use ' for comments", "“": 'use straight double quotes " for text',
             "”": 'use straight double quotes " for text', "#": "comments start with ' or ;",
             "×": "multiply with *", "÷": "divide with /", "−": "use the ASCII minus sign -",
             "[": "group with ( and )", "]": "group with ( and )", "{": "group with ( and )",
             "}": "group with ( and )", "<": "there are no comparisons in the language",
             ">": "there are no comparisons in the language"}
    return hints.get(bad[0])


def _number(line: str, i: int, line_no: int, file: str, tokens: list[Token],
            diags: list[Diagnostic]) -> int:
    n = len(line)
    start = i
    while i < n and line[i].isascii() and line[i].isdigit():
        i += 1
    if i < n and line[i] == ".":
        i += 1
        while i < n and line[i].isascii() and line[i].isdigit():
            i += 1
    if i < n and line[i] in "eE":
        j = i + 1
        if j < n and line[j] in "+-":
            j += 1
        if j < n and line[j].isascii() and line[j].isdigit():
            while j < n and line[j].isascii() and line[j].isdigit():
                j += 1
            i = j
    end = i
    while i < n and (_is_name_char(line[i]) or line[i] == "."):
        i += 1
    text = line[start:i]
    if i != end:
        diags.append(Diagnostic(file, line_no, start + 1, f"malformed number '{text}'",
                                "write numbers like 12, 1.5 or 2e3; names cannot start with a digit",
                                length=i - start))
        tokens.append(Token(Kind.ERROR, text, line_no, start + 1))
        return i
    value = float(text)
    if value == float("inf"):
        diags.append(Diagnostic(file, line_no, start + 1, f"number '{text}' is too large",
                                length=i - start))
        tokens.append(Token(Kind.ERROR, text, line_no, start + 1))
        return i
    tokens.append(Token(Kind.NUMBER, text, line_no, start + 1, value))
    return i


def _string(line: str, i: int, line_no: int, file: str, tokens: list[Token],
            diags: list[Diagnostic]) -> int:
    n = len(line)
    start = i
    i += 1
    chars: list[str] = []
    while i < n:
        if line[i] == '"':
            if i + 1 < n and line[i + 1] == '"':
                chars.append('"')
                i += 2
                continue
            tokens.append(Token(Kind.STRING, line[start:i + 1], line_no, start + 1, "".join(chars)))
            return i + 1
        chars.append(line[i])
        i += 1
    diags.append(Diagnostic(file, line_no, start + 1, "text has no closing double quote",
                            'end the text with " on the same line', length=n - start))
    tokens.append(Token(Kind.ERROR, line[start:], line_no, start + 1))
    return n
