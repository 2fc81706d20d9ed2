"""A keystroke in a long program re-lexes the line it changed, not the whole file (the editor
took seconds per keystroke on a 1.2 MB program)."""

from __future__ import annotations

import scara_tui.tui.widgets.highlight as highlight
from scara_tui.core.text import split_lines


def test_an_edit_relexes_only_the_changed_line(monkeypatch):
    lexed: list[str] = []
    real = highlight.tokenize

    def counting(line):
        lexed.append(line)
        return real(line)

    monkeypatch.setattr(highlight, "tokenize", counting)
    highlight._line_highlights.cache_clear()
    text = "".join(f"GO XY({i}, 100, 150, 0) /R  ' point {i}\n" for i in range(3000))
    first = highlight.program_highlights(text)
    assert len(lexed) == 3000
    lexed.clear()
    edited = text.replace("' point 1500\n", "' point 1500 moved\n")
    second = highlight.program_highlights(edited)
    assert lexed == ["GO XY(1500, 100, 150, 0) /R  ' point 1500 moved"]
    assert {row: list(spans) for row, spans in second.items()} == {
        row: list(spans) for row, spans in first.items()}          # a comment changed: same colours


def test_cached_highlights_equal_a_fresh_lexer_pass():
    text = "SPEED 50\nGO P1 /L ' c\nMOVE XY(1, 2, 3, 4), P2\nPRINT \"x\"\n"
    highlight._line_highlights.cache_clear()
    fresh = {row: list(spans) for row, spans in highlight.program_highlights(text).items()}
    again = {row: list(spans) for row, spans in highlight.program_highlights(text).items()}
    assert fresh == again
    assert set(fresh) == {i for i, line in enumerate(split_lines(text)) if line.strip()}
