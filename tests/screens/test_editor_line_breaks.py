"""Program lines are the language's (CR LF, CR, LF end them) everywhere the TUI shows lines.

``str.splitlines`` also breaks at form feed, NEL, U+2028 and more; the lexer does not. A form
feed inside a comment must not shift the editor's rows, highlights, marks, the listing or find.
"""

from __future__ import annotations

import pytest
from screen_support import make_app, make_workspace

from scara_tui.language.lexer import tokenize
from scara_tui.language.tokens import Kind
from scara_tui.runs.check import check_text
from scara_tui.tui.screens.editor import EditorScreen
from scara_tui.tui.widgets.highlight import KEYWORD, program_highlights
from scara_tui.tui.widgets.listing import ProgramListing

#: Each of these sits inside a comment; only CR LF, CR and LF end a line for the language.
ODD_BREAKS = ["\f", "\v", "\x1c", "\x1d", "\x1e", "\x85", "\u2028", "\u2029"]


def program_with(odd: str) -> str:
    return f"' first page{odd}second page\nSPEED 50\nMOVEE P1\nHOME\n"


def line_of(text: str, word: str) -> int:
    """The lexer's line of the first token spelled ``word``."""
    tokens, _diagnostics = tokenize(text)
    return next(t.line for t in tokens if t.kind is Kind.NAME and t.text == word)


@pytest.mark.parametrize("odd", ODD_BREAKS)
def test_check_highlight_and_listing_use_the_lexers_line_numbers(odd):
    text = program_with(odd)
    bad_line = line_of(text, "MOVEE")
    assert bad_line == 3
    assert [d.line for d in check_text(text, "demo.prg")] == [bad_line]
    highlights = program_highlights(text)
    home_row = line_of(text, "HOME") - 1
    assert any(name == KEYWORD for _s, _e, name in highlights[home_row])
    listing = ProgramListing(text)
    assert listing.line_count == 4
    assert listing.line_text(line_of(text, "HOME")) == "HOME"
    assert odd in listing.line_text(1)


@pytest.mark.parametrize("odd", ["\f", "\u2028"])
async def test_the_editor_keeps_the_character_and_marks_the_right_row(tmp_path, odd):
    text = program_with(odd)
    workspace = make_workspace(tmp_path / "ws", program=text)
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        await pilot.press("f7")
        await pilot.pause()
        editor = app.screen
        assert isinstance(editor, EditorScreen)
        area = editor.text_area
        assert area.text == text                          # not turned into a newline
        assert area.document.line_count == 5              # 4 lines and the empty one after
        assert area.document.get_line(line_of(text, "MOVEE") - 1) == "MOVEE P1"
        await pilot.press("f8")
        await app.workers.wait_for_complete()
        await pilot.pause()
        await pilot.pause()
        assert {m.line for m in area.marks} == {line_of(text, "MOVEE")}
        assert area.cursor_location[0] == line_of(text, "MOVEE") - 1   # jumped to the problem
        assert editor.find_next("home")
        assert area.selection.start == (line_of(text, "HOME") - 1, 0)
        area.move_cursor((0, len("' first page")))
        area.insert(f"x{odd}y")                           # typed or pasted: stays in its line
        assert area.document.line_count == 5
        assert area.text == text.replace(odd, f"x{odd}y{odd}", 1)
