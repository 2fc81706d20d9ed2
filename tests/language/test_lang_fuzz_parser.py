"""Fuzzing the lexer and parser: random text, bytes and mutated programs only ever give a
program or a ProgramError whose diagnostics point inside the text."""

from __future__ import annotations

import re

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from scara_tui.language.diagnostics import ProgramError, format_diagnostics
from scara_tui.language.parser import parse, parse_collecting
from scara_tui.language.tokens import FUNCTIONS, STATEMENTS

SEED_PROGRAM = '''' seed program for mutations
POINTS "points.yaml"
SPEED 50 : ACCEL 40
P1 = XY(350, 0, 200, 0) /R
P2 = P1 + Z(20) - XY(10, 10, 0, 5)
PALLET 1, P1, P1 + X(60), P1 + Y(40), 4, 3
CP ON
MOVE P1, P2, HERE :Z(250)
FOR I = 1 TO 12 STEP 2
  JUMP PALLET(1, I) LIMZ 300
  PAYLOAD 0.5 * (I MOD 2), 0.001
  PRINT "place ", I, " at ", PALLET(1, I)
NEXT I
DELAY 0.25
DISPLAY
HOME
'''

_WORDS = list(STATEMENTS) + list(FUNCTIONS) + ["HERE", "TO", "STEP", "MOD", "ON", "OFF", "P1", "I"]
_PIECES = _WORDS + list("+-*/^(),=:'\";\n\t ") + ["/L", "/R", "1e999", "1.5", ".", "\x00", "é", "\r"]


def _check(text: str) -> None:
    program, diags = parse_collecting(text, "fuzz.prg")
    lines = re.split(r"\r\n|\r|\n", text)   # editors break lines at CR LF, CR and LF only
    lines = lines[:-1] if lines[-1] == "" else lines
    for d in diags:
        assert d.file == "fuzz.prg" and d.message
        if d.column > 0:
            assert 1 <= d.line <= max(1, len(lines) + 1)
            if d.line <= len(lines):
                assert d.column <= len(lines[d.line - 1]) + 1
    format_diagnostics(diags, text)
    try:
        parse(text, "fuzz.prg")
    except ProgramError as exc:
        assert exc.diagnostics and str(exc)
    else:
        assert not diags


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=300))
def test_random_text(text):
    _check(text)


@settings(max_examples=100, deadline=None)
@given(st.binary(max_size=300))
def test_random_bytes_decoded_leniently(data):
    _check(data.decode("utf-8", errors="replace"))
    _check(data.decode("latin-1"))


@settings(max_examples=200, deadline=None)
@given(st.lists(st.sampled_from(_PIECES), max_size=60))
def test_random_token_soup(pieces):
    _check(" ".join(pieces))
    _check("".join(pieces))


@st.composite
def mutated(draw):
    text = SEED_PROGRAM
    for _ in range(draw(st.integers(1, 6))):
        pos = draw(st.integers(0, len(text)))
        action = draw(st.sampled_from(["delete", "insert", "duplicate", "swap"]))
        if action == "delete":
            end = draw(st.integers(pos, min(len(text), pos + 12)))
            text = text[:pos] + text[end:]
        elif action == "insert":
            text = text[:pos] + draw(st.sampled_from(_PIECES)) + text[pos:]
        elif action == "duplicate":
            end = draw(st.integers(pos, min(len(text), pos + 40)))
            text = text[:pos] + text[pos:end] * 2 + text[end:]
        else:
            lines = text.splitlines()
            if len(lines) > 1:
                i = draw(st.integers(0, len(lines) - 2))
                lines[i], lines[i + 1] = lines[i + 1], lines[i]
                text = "\n".join(lines)
    return text


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated())
def test_mutated_programs(text):
    _check(text)


def test_seed_program_is_valid_except_the_colon_statement_separator():
    _, diags = parse_collecting(SEED_PROGRAM, "seed.prg")
    assert [d.line for d in diags] == [3]
