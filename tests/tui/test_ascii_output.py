"""The pure-ASCII interface: to_ascii keeps every line's width in cells and leaves nothing but
printable ASCII; set_ascii_output applies it to every line Textual writes (its own chrome too);
the Linux console and a VT100 get it without --ascii. (tests/e2e/test_e2e_ascii.py has the same
on every screen of the real application in tmux.)"""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st
from rich.cells import cell_len
from rich.console import Console
from rich.segment import Segment
from rich.style import Style
from textual.strip import Strip

from scara_tui.tui.ascii_text import ascii_char, terminal_needs_ascii, to_ascii
from scara_tui.tui.textual_private import set_ascii_output


def printable_ascii(text: str) -> bool:
    return all(" " <= c <= "~" for c in text)


@given(st.text(alphabet=st.characters(codec="utf-8", exclude_categories=("Cs",)), max_size=40))
def test_any_text_becomes_printable_ascii_of_the_same_width(text):
    out = to_ascii(text)
    assert printable_ascii(out)
    if printable_ascii(text):
        assert out == text
    for char in text:                                  # each character keeps its own width
        if char >= " ":
            assert len(ascii_char(char)) == cell_len(char)


@pytest.mark.parametrize(("glyph", "expected"), [
    ("╭", "+"), ("─", "-"), ("│", "|"), ("┼", "+"), ("╰", "+"), ("━", "-"), ("║", "|"),
    ("θ", "t"), ("φ", "p"), ("ρ", "r"), ("⭘", "O"), ("▆", "#"), ("▁", "_"), ("▏", "|"),
    ("·", "."), ("−", "-"), ("→", ">"), ("▶", ">"), ("é", "e"), ("²", "2"), ("⠀", " "),
    ("⣿", "#"), ("⠁", "."), ("漢", "??"), ("\u0301", ""),
])
def test_the_chrome_and_the_labels_have_look_alikes(glyph, expected):
    assert ascii_char(glyph) == expected


CHROME = [Segment("╭─ TOP ─╮", Style(bold=True)), Segment(" θ1 12.0° ▆▁ ⭘ ⣿⠁ "), Segment("é\x1b[2J漢")]


def test_ascii_output_writes_every_line_as_printable_ascii_with_its_styling():
    console = Console(color_system="truecolor", force_terminal=True)
    try:
        set_ascii_output(True)
        out = Strip(CHROME).render(console)
    finally:
        set_ascii_output(False)
    text = out.replace("\x1b[1m", "").replace("\x1b[0m", "")
    assert printable_ascii(text), text
    assert "+- TOP -+" in text and " t1 12.0o #_ O #. " in text and "e[2J??" in text
    assert "\x1b[1m" in out                             # the bold is still written
    assert cell_len(text) == Strip(CHROME).cell_length   # every cell where it was


def test_without_ascii_output_the_glyphs_are_written():
    console = Console(color_system="truecolor", force_terminal=True)
    set_ascii_output(False)
    out = Strip(CHROME).render(console)
    assert "╭─ TOP ─╮" in out and "θ1" in out and "\x1b[2J" not in out


@pytest.mark.parametrize(("term", "ascii_only"), [
    ("linux", True), ("vt100", True), ("vt220", True), ("VT100-am", True), ("linux-16color", True),
    ("xterm-256color", False), ("screen", False), ("tmux-256color", False), ("", False),
])
def test_the_linux_console_and_vt100_get_ascii_without_the_option(term, ascii_only):
    assert terminal_needs_ascii({"TERM": term}) is ascii_only
    assert terminal_needs_ascii({}) is False
