"""Big input: a 1 MB program or line, and a 2 MB points file, are handled in time linear in
their size -- checked by behaviour (how often the text is split or parsed, where a diagnostic
lands), never by wall time. Figures: benchmarks/bench_language_hostile.py."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.core.text import position_after, split_lines
from scara_tui.language import diagnostics
from scara_tui.language.diagnostics import Diagnostic, ProgramError, SourceLines, format_diagnostic
from scara_tui.language.parser import MAX_DIAGNOSTICS, parse, parse_collecting


def test_a_diagnostic_at_the_end_of_a_1_mb_program_has_the_right_line_and_column():
    body = "A = 1 + 2 ' a comment to make the line longer\r\n" * 22_000   # about 1 MB, CR LF
    text = body + "HOME\n   GOO P1"
    assert len(text) > 1_000_000
    with pytest.raises(ProgramError) as caught:
        parse(text, "big.prg")
    (d,) = caught.value.diagnostics
    assert (d.line, d.column) == (22_002, 4)
    lines = str(caught.value).splitlines()
    assert lines[0] == "big.prg:22002:4: error: unknown statement 'GOO'"
    assert lines[1] == "22002 |    GOO P1" and lines[2] == "      |    ^^^"


def test_a_program_error_splits_its_source_into_lines_once_for_all_its_diagnostics(monkeypatch):
    calls = []
    real = diagnostics.line_starts
    monkeypatch.setattr(diagnostics, "line_starts", lambda text: calls.append(len(text)) or real(text))
    text = "\n".join("@@ x" for _ in range(300))
    with pytest.raises(ProgramError) as caught:
        parse(text, "t.prg")
    assert len(caught.value.diagnostics) == MAX_DIAGNOSTICS + 1
    str(caught.value)
    assert calls == [len(text)]


def test_formatting_one_diagnostic_at_a_time_reuses_the_line_table_of_the_same_source(monkeypatch):
    calls = []
    real = diagnostics.line_starts
    monkeypatch.setattr(diagnostics, "line_starts", lambda text: calls.append(1) or real(text))
    text = "GOO\n" * 1000
    _, diags = parse_collecting(text, "t.prg")
    shown = [format_diagnostic(d, text) for d in diags]
    assert len(calls) == 1 and shown[-1].splitlines()[1] == "   50 | GOO"


def test_a_1_mb_line_of_refused_characters_is_reported_with_the_right_count_and_columns():
    text = "# " * 500_000 + "\nHOME\n"
    with pytest.raises(ProgramError) as caught:
        parse(text, "t.prg")
    shown = caught.value.diagnostics
    assert len(shown) == MAX_DIAGNOSTICS + 1
    assert [d.column for d in shown[:3]] == [1, 3, 5] and shown[MAX_DIAGNOSTICS - 1].column == 99
    assert shown[-1].message == f"{500_000 - MAX_DIAGNOSTICS} more error(s) not shown"
    text_shown = str(caught.value)
    # the source line is shown as a window around the caret, never the whole megabyte
    assert len(text_shown) < 50_000
    assert "    1 | # # #" in text_shown


def test_a_window_of_a_long_line_escapes_only_what_it_shows():
    line = "\x01" * 10 + "x" * 1_000_000 + "\x02"
    d = Diagnostic("t.prg", 1, 1_000_011, "the end")
    shown = format_diagnostic(d, line).splitlines()[1]
    assert shown.endswith("x\ufffd") and len(shown) < 120


@pytest.mark.parametrize("text", ["", "a", "a\n", "a\n\n", "\n", "a\r\nb\rc\nd", "a\x0bb\u2028c\r\n\r\n", "\r\r\n\n"])
def test_source_lines_are_the_editors_lines(text):
    table = SourceLines(text)
    expected = split_lines(text)
    assert len(table) == len(expected)
    assert [table.line(n) for n in range(1, len(expected) + 1)] == expected
    assert table.line(0) is None and table.line(len(expected) + 1) is None


@settings(max_examples=200, deadline=None)
@given(st.text(alphabet=st.sampled_from(list("ab \r\n\x0b\u2028")), max_size=40))
def test_the_position_of_an_offset_is_the_line_and_column_an_editor_shows(text):
    table = SourceLines(text)
    assert [table.line(n) for n in range(1, len(table) + 1)] == split_lines(text)
    for offset in range(len(text) + 1):
        if text[offset - 1:offset + 1] == "\r\n":
            continue  # between CR and LF: not a position a token starts at
        assert table.position(offset) == position_after(text[:offset])


def _unbounded_reference(text):
    """The diagnostics parse_collecting would give if the lexer built every one of them."""
    from scara_tui.language.lexer import tokenize
    from scara_tui.language.parser import _Parser

    tokens, lex_diags = tokenize(text, "t.prg")
    parser = _Parser(tokens, "t.prg", lex_diags)
    parser.program()
    diags = sorted(parser.diags, key=lambda d: (d.line, d.column))
    return diags[:MAX_DIAGNOSTICS], len(diags)


@settings(max_examples=150, deadline=None)
@given(st.lists(st.sampled_from(["#", "# ", "@@", "1x", "1e999", '"open', "GOO", "HOME", "FOR I = 1 TO 2",
                                 "NEXT", "\n", "\n", " ", "A = (", "'c", "\x00", "é", "MOVE P1 #", ".", ". .5", "#.#", "\t", "\u2028"]),
                max_size=400))
def test_the_bounded_lexer_shows_the_same_first_diagnostics_and_the_same_count(pieces):
    text = "".join(pieces)
    shown, total = _unbounded_reference(text)
    _, diags = parse_collecting(text, "t.prg")
    if total <= MAX_DIAGNOSTICS:
        assert diags == shown
    else:
        assert diags[:MAX_DIAGNOSTICS] == shown
        assert diags[-1].message == f"{total - MAX_DIAGNOSTICS} more error(s) not shown"
