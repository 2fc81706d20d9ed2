"""Pure-ASCII output: every character the terminal gets is printable ASCII (32-126).

With ``--ascii``, or on a terminal that cannot show more (:func:`terminal_needs_ascii`: the
Linux console, a VT100), the application draws its wireframes with ASCII and every line
Textual writes passes through :func:`to_ascii` (installed by
:func:`scara_tui.tui.textual_private.set_ascii_output`): box drawing, block elements,
Braille, Greek letters, arrows and punctuation become ASCII look-alikes *of the same width in
cells*, so Textual's layout (borders, scrollbars, the footer, toasts, the header icon) stays
as it is.
"""

from __future__ import annotations

import os
import unicodedata
from collections.abc import Mapping
from functools import lru_cache

from rich.cells import cell_len

#: Terminal types (``TERM`` before any ``-variant``) that get the ASCII interface by default.
ASCII_TERMINALS = frozenset({"linux", "vt52", "vt100", "vt102", "vt220", "vt320", "ansi", "cons25", "dumb"})

#: Characters whose ASCII look-alike is not their decomposition.
_LOOK_ALIKES: dict[str, str] = {
    # Greek letters (joint and camera names: θ1, φ, ρ)
    "α": "a", "β": "b", "γ": "g", "δ": "d", "ε": "e", "η": "n", "θ": "t", "λ": "l", "μ": "u",
    "µ": "u", "π": "p", "ρ": "r", "σ": "s", "τ": "t", "φ": "p", "χ": "x", "ψ": "y", "ω": "w",
    "Δ": "D", "Θ": "T", "Σ": "S", "Φ": "P", "Ω": "W",
    # punctuation and signs
    "·": ".", "•": "*", "∙": ".", "…": ".", "—": "-", "–": "-", "‒": "-", "―": "-", "−": "-",
    "‐": "-", "‑": "-", "‘": "'", "’": "'", "‚": ",", "“": '"', "”": '"', "„": '"', "«": "<",
    "»": ">", "‹": "<", "›": ">", "×": "x", "÷": "/", "±": "+", "°": "o", "≤": "<", "≥": ">",
    "≠": "#", "≈": "~", "∞": "8", "√": "V", "∑": "S", "∆": "D", "§": "S", "¶": "P", "¦": "|",
    "\u00a0": " ", "\u2007": " ", "\u2009": " ", "\u202f": " ",
    # arrows, triangles and marks (the footer, the timeline, the listing's cursor)
    "←": "<", "→": ">", "↑": "^", "↓": "v", "↔": "-", "↕": "|", "⇐": "<", "⇒": ">", "⇄": "-",
    "↵": "<", "⏎": "<", "⇥": ">", "⌫": "<",
    "▲": "^", "△": "^", "▴": "^", "▵": "^", "▼": "v", "▽": "v", "▾": "v", "▿": "v",
    "▶": ">", "▷": ">", "▸": ">", "▹": ">", "►": ">", "◀": "<", "◁": "<", "◂": "<", "◃": "<", "◄": "<",
    "●": "*", "◉": "*", "○": "o", "◯": "O", "⭘": "O", "◆": "*", "◇": "o", "■": "#", "□": "o",
    "▪": "#", "▫": "o", "★": "*", "☆": "*", "✓": "v", "✔": "v", "✗": "x", "✘": "x", "✕": "x",
    "✖": "x", "⏸": "|", "⏵": ">", "⏹": "#", "⏺": "*", "⚠": "!", "ℹ": "i",
}


def _box_drawing(name: str) -> str | None:
    """U+2500..U+257F by name: lines are - or |, everything that joins lines is +."""
    if "DIAGONAL" in name:
        return "\\" if "LEFT TO LOWER RIGHT" in name else ("/" if "RIGHT TO LOWER LEFT" in name else "X")
    horizontal = "HORIZONTAL" in name or "LEFT" in name or "RIGHT" in name
    vertical = "VERTICAL" in name or "UP" in name or "DOWN" in name
    if "ARC" in name or "CROSS" in name or (horizontal and vertical):
        return "+"
    if horizontal:
        return "-"
    if vertical:
        return "|"
    return "+"


def _block(char: str) -> str:
    """Block elements (U+2580..U+259F): scrollbar thumbs, bars, shades."""
    if char in "▏▎▍▌▐▕":
        return "|"
    if char in "▁▂":
        return "_"
    if char in "░":
        return ":"
    return "#"


def _braille(char: str) -> str:
    """A Braille cell (U+2800..U+28FF) by how many of its 8 dots are set."""
    dots = bin(ord(char) - 0x2800).count("1")
    return " " if dots == 0 else "." if dots <= 2 else ":" if dots <= 5 else "#"


@lru_cache(maxsize=4096)
def ascii_char(char: str) -> str:
    """The ASCII stand-in for one character: as many printable ASCII characters as it is wide
    in cells (none for a zero-width character, ``?`` for what has no look-alike)."""
    if " " <= char <= "~":
        return char
    width = cell_len(char)
    if width == 0:
        return ""
    code = ord(char)
    if char in _LOOK_ALIKES:
        found = _LOOK_ALIKES[char]
    elif 0x2500 <= code <= 0x257F:
        found = _box_drawing(unicodedata.name(char, ""))
    elif 0x2580 <= code <= 0x259F:
        found = _block(char)
    elif 0x2800 <= code <= 0x28FF:
        found = _braille(char)
    else:
        decomposed = unicodedata.normalize("NFKD", char)
        found = "".join(c for c in decomposed if " " <= c <= "~")
    if not found:
        found = "?"
    return (found * width)[:width] if len(found) != width else found


def to_ascii(text: str) -> str:
    """``text`` with every character replaced by :func:`ascii_char`: printable ASCII of the
    same width in cells (controls other than printable ASCII become nothing)."""
    if text.isascii() and text.isprintable():
        return text
    return "".join(ascii_char(c) for c in text)


def terminal_needs_ascii(environ: Mapping[str, str] = os.environ) -> bool:
    """True on a terminal that shows ASCII only: ``TERM`` is one of :data:`ASCII_TERMINALS`
    (``linux``, ``vt100``, ``vt220``..., with or without a ``-variant`` suffix)."""
    term = environ.get("TERM", "").strip().lower()
    return term.split("-", 1)[0] in ASCII_TERMINALS if term else False
