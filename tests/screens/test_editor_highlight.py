"""The editor's highlighting (from the language's lexer) and its check of YAML and programs."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.core.text import split_lines
from scara_tui.language.tokens import FUNCTIONS, STATEMENTS
from scara_tui.runs.check import check_text, locate_yaml_key
from scara_tui.tui.widgets.highlight import (
    COMMENT,
    FUNCTION,
    HAND,
    KEYWORD,
    NUMBER,
    STRING,
    program_highlights,
    yaml_highlights,
)


def spans_by_name(text: str, row: int = 0) -> dict[str, list[str]]:
    """Highlighted substrings of one row, grouped by style name."""
    line = text.splitlines()[row].encode("utf-8")
    found: dict[str, list[str]] = {}
    for start, end, name in program_highlights(text).get(row, []):
        found.setdefault(name, []).append(line[start:end].decode("utf-8"))
    return found


def test_each_statement_keyword_is_highlighted_in_any_case():
    for word in STATEMENTS:
        for written in (word, word.lower(), word.title()):
            assert spans_by_name(f"{written} 1")[KEYWORD] == [written]


def test_functions_only_before_a_parenthesis():
    found = spans_by_name("A = SIN(30) + X")
    assert found[FUNCTION] == ["SIN"]
    assert all(name in FUNCTIONS for name in found[FUNCTION])


def test_numbers_strings_hands_and_comments():
    text = 'PRINT "a ; b", 1.5e3  \' note ; here'
    found = spans_by_name(text)
    assert found[STRING] == ['"a ; b"']
    assert found[NUMBER] == ["1.5e3"]
    start, end, name = [s for s in program_highlights(text)[0] if s[2] == COMMENT][0]
    assert end is None and text.encode()[start:].decode() == "' note ; here"
    assert spans_by_name("MOVE P1/L")[HAND] == ["/L"]


def test_offsets_are_utf8_bytes():
    text = 'PRINT "θ1 – ok", 2'
    found = spans_by_name(text)
    assert found[STRING] == ['"θ1 – ok"'] and found[NUMBER] == ["2"]


@settings(max_examples=150, deadline=None)
@given(st.text(alphabet=st.characters(blacklist_categories=("Cs",)), max_size=200))
def test_highlights_never_fail_and_stay_inside_their_lines(text):
    lines = split_lines(text)
    for row, spans in program_highlights(text).items():
        assert 0 <= row < len(lines)
        size = len(lines[row].encode("utf-8"))
        for start, end, _name in spans:
            assert 0 <= start <= size
            assert end is None or start <= end <= size
    for row, spans in yaml_highlights(text).items():
        size = len(lines[row].encode("utf-8"))
        assert all(0 <= s <= size and (e is None or s <= e <= size) for s, e, _ in spans)


def test_yaml_keys_numbers_and_comments():
    text = "links:  # masses\n  link1: {mass_kg: 9.0, com_mm: 150}\n"
    first = {name for _s, _e, name in yaml_highlights(text)[0]}
    assert {"yaml.field", COMMENT} <= first
    second = text.splitlines()[1].encode()
    names = {second[s:e].decode(): n for s, e, n in yaml_highlights(text)[1]}
    assert names["link1"] == "yaml.field" and names["mass_kg"] == "yaml.field"
    assert names["9.0"] == NUMBER and names["150"] == NUMBER


def test_check_reports_every_syntax_error_with_its_line():
    diagnostics = check_text("MOVE P1\nMOVEE P2\nSPEED\nHOME\n", "a.prg")
    assert [d.line for d in diagnostics] == [2, 3]
    assert all(d.severity == "error" for d in diagnostics)


def test_check_places_a_yaml_key_error_at_the_key():
    text = "format: scara-points/1\npoints:\n  P1: {x: 1, y: 2, z: 3}\n  P2: {x: 1, y: nope, z: 3}\n"
    [diag] = check_text(text, "points.yaml")
    assert diag.line == 4


def test_check_places_a_yaml_syntax_error():
    [diag] = check_text("points:\n  P1: {x: 1\n", "points.yaml")
    assert diag.line >= 2


def test_locate_yaml_key_follows_the_path():
    text = "a:\n  x: 1\nb:\n  x: 2\n  y: {z: 3}\n"
    assert locate_yaml_key(text, "b.x") == (4, 3)
    assert locate_yaml_key(text, "b.y.z") == (5, 7)
    assert locate_yaml_key(text, "a.x") == (2, 3)


def test_unknown_kinds_are_not_checked():
    assert check_text("anything ((", "notes.txt") == []
