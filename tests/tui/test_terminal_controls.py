"""Text from files cannot drive the terminal through Textual: the one wrapper of Textual's
output (textual_private.keep_text_from_driving_the_terminal) leaves control characters out of
every line, and keeps Textual's own styling. (tests/e2e has the same in a real tmux.)"""

from __future__ import annotations

import inspect

from rich.console import Console
from rich.segment import Segment
from rich.style import Style
from textual.strip import Strip

from scara_tui.tui.textual_private import keep_text_from_driving_the_terminal

HOSTILE = "a\x1b]2;PWNED\x07b\x1b[2Jc\x9b31md\u202ee"


def test_textual_still_writes_every_line_through_strip_render():
    from scara_tui.tui import textual_private

    parameters = list(inspect.signature(textual_private._plain_strip_render).parameters)
    assert parameters == ["self", "console"], (
        "Textual changed Strip.render(console), which keep_text_from_driving_the_terminal wraps: "
        f"now {parameters}")


def test_a_line_with_control_characters_reaches_the_terminal_without_them():
    keep_text_from_driving_the_terminal()
    keep_text_from_driving_the_terminal()            # once is enough; twice does not wrap twice
    console = Console(color_system="truecolor", force_terminal=True)
    strip = Strip([Segment(HOSTILE, Style(bold=True)), Segment(" plain")])
    out = strip.render(console)
    assert "\x07" not in out and "\x9b" not in out and "\u202e" not in out
    assert "\x1b]" not in out and "\x1b[2J" not in out
    assert "a]2;PWNEDb[2Jc31mde" in out and " plain" in out
    assert "\x1b[1m" in out                           # Textual's own bold is still written


def test_lines_without_controls_render_as_textual_renders_them():
    from scara_tui.tui import textual_private

    keep_text_from_driving_the_terminal()
    console = Console(color_system="truecolor", force_terminal=True)
    segments = [Segment("θ1 12.0° ", Style(color="red")), Segment("plain ⠿ text")]
    assert Strip(segments).render(console) == textual_private._plain_strip_render(Strip(segments), console)
