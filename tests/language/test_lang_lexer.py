"""Lexer: token kinds, values, positions and its never-raising error reporting."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.language.lexer import tokenize
from scara_tui.language.tokens import Kind


def kinds(text):
    tokens, diags = tokenize(text)
    return [(t.kind, t.text) for t in tokens if t.kind not in (Kind.NEWLINE, Kind.EOF)], diags


def test_numbers_have_their_values():
    tokens, diags = tokenize("12 1.5 .5 2e3 1.5E-3 7.")
    assert not diags
    values = [t.value for t in tokens if t.kind is Kind.NUMBER]
    assert values == [12.0, 1.5, 0.5, 2000.0, 0.0015, 7.0]


def test_positions_are_one_based_line_and_column():
    tokens, _ = tokenize("MOVE P1\n  GO  P2")
    named = [(t.text, t.line, t.column) for t in tokens if t.kind is Kind.NAME]
    assert named == [("MOVE", 1, 1), ("P1", 1, 6), ("GO", 2, 3), ("P2", 2, 7)]


def test_comments_with_quote_or_semicolon_are_dropped():
    toks, diags = kinds("MOVE P1 ' go there\n; whole line\nHOME ; done")
    assert not diags
    assert [text for _, text in toks] == ["MOVE", "P1", "HOME"]


def test_string_with_doubled_quote():
    tokens, diags = tokenize('PRINT "say ""hi""" \'c')
    assert not diags
    strings = [t for t in tokens if t.kind is Kind.STRING]
    assert len(strings) == 1 and strings[0].value == 'say "hi"'


def test_comment_character_inside_string_is_text():
    tokens, diags = tokenize('PRINT "a;b\'c"')
    assert not diags
    assert [t.value for t in tokens if t.kind is Kind.STRING] == ["a;b'c"]


def test_unterminated_string_is_reported_at_its_quote():
    _, diags = tokenize('PRINT "oops')
    assert len(diags) == 1
    assert (diags[0].line, diags[0].column) == (1, 7)
    assert "closing double quote" in diags[0].message


def test_hand_suffix_versus_division():
    toks, diags = kinds("P1 /R  P2/L  A / R  A/RATE")
    assert not diags
    assert toks == [(Kind.NAME, "P1"), (Kind.HAND, "/R"), (Kind.NAME, "P2"), (Kind.HAND, "/L"),
                    (Kind.NAME, "A"), (Kind.OP, "/"), (Kind.NAME, "R"),
                    (Kind.NAME, "A"), (Kind.OP, "/"), (Kind.NAME, "RATE")]


def test_bad_characters_are_one_diagnostic_per_run_and_lexing_continues():
    toks, diags = kinds("MOVE €€€ P1 # x")
    assert [d.column for d in diags] == [6, 13]
    assert diags[0].length == 3
    assert (Kind.NAME, "P1") in toks
    assert "comments start with" in (diags[1].hint or "")


def test_malformed_number_is_one_error():
    _, diags = tokenize("X = 12abc + 1..2")
    assert [d.message for d in diags] == ["malformed number '12abc'", "malformed number '1..2'"]


def test_huge_number_literal_is_an_error_not_infinity():
    _, diags = tokenize("X = 1e999")
    assert len(diags) == 1 and "too large" in diags[0].message


def test_every_line_ends_with_newline_and_file_with_eof():
    tokens, _ = tokenize("A = 1\r\nB = 2\rC = 3")
    assert [t.line for t in tokens if t.kind is Kind.NEWLINE] == [1, 2, 3]
    assert tokens[-1].kind is Kind.EOF


@settings(max_examples=150, deadline=None)
@given(st.text(max_size=200))
def test_lexer_never_raises_and_tokens_cover_valid_positions(text):
    tokens, diags = tokenize(text)
    lines = text.splitlines()
    assert tokens[-1].kind is Kind.EOF
    for tok in tokens:
        if tok.kind in (Kind.NAME, Kind.NUMBER, Kind.OP, Kind.STRING, Kind.HAND, Kind.ERROR):
            assert lines[tok.line - 1][tok.column - 1:].startswith(tok.text)
    for d in diags:
        assert 1 <= d.line <= len(lines) and 1 <= d.column <= len(lines[d.line - 1])
