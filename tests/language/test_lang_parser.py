"""Parser: every statement's tree, precedence, and syntax errors a person can act on."""

from __future__ import annotations

import pytest

from scara_tui.language import ast
from scara_tui.language.diagnostics import ProgramError, format_diagnostic
from scara_tui.language.parser import MAX_DIAGNOSTICS, parse, parse_collecting


def one(text):
    program = parse(text, "t.prg")
    assert len(program.statements) == 1
    return program.statements[0]


def errors(text):
    _, diags = parse_collecting(text, "t.prg")
    return diags


def test_move_with_via_points():
    st = one("MOVE P1, P2 + Z(20), HERE")
    assert isinstance(st, ast.Move)
    assert [type(t).__name__ for t in st.targets] == ["Name", "Binary", "Here"]


def test_go_jump_home_display():
    assert isinstance(one("GO P1"), ast.Go)
    jump = one("JUMP P1 LIMZ 300")
    assert isinstance(jump, ast.Jump) and isinstance(jump.limz, ast.Number) and jump.limz.value == 300
    assert one("JUMP P1").limz is None
    assert isinstance(one("HOME"), ast.Home)
    assert isinstance(one("DISPLAY"), ast.Display)


@pytest.mark.parametrize("word", ["SPEED", "ACCEL", "SPEEDS", "ACCELS", "LIMZ"])
def test_settings(word):
    st = one(f"{word.lower()} 50")
    assert isinstance(st, ast.Setting) and st.setting == word and st.value.value == 50


def test_delay_print_payload_cp_points_pallet():
    assert isinstance(one("DELAY 0.5"), ast.Delay)
    pr = one('PRINT "n = ", N, 2 * N')
    assert isinstance(pr, ast.Print) and [type(i).__name__ for i in pr.items] == ["Text", "Name", "Binary"]
    assert one("PRINT").items == ()
    pay = one("PAYLOAD 1.5, 0.002")
    assert isinstance(pay, ast.Payload) and pay.izz is not None
    assert one("PAYLOAD 0").izz is None
    assert one("CP ON").on is True and one("cp off").on is False
    assert one('POINTS "cell2.yaml"').path == "cell2.yaml"
    pal = one("PALLET 1, P1, P2, P3, 4, 3")
    assert isinstance(pal, ast.PalletDef) and pal.rows.value == 3


def test_keywords_are_case_insensitive_and_names_keep_their_spelling():
    st = one("mOvE pick")
    assert isinstance(st, ast.Move) and st.targets[0].name == "pick" and st.targets[0].key == "PICK"


def test_for_next_nests_and_keeps_bodies():
    program = parse("FOR I = 1 TO 3\n FOR J = 1 TO 2 STEP 1\n  GO P1\n NEXT J\n HOME\nNEXT I\nDISPLAY")
    outer, display = program.statements
    assert isinstance(outer, ast.For) and isinstance(display, ast.Display)
    inner, home = outer.body
    assert isinstance(inner, ast.For) and inner.var == "J" and isinstance(inner.step, ast.Number)
    assert isinstance(inner.body[0], ast.Go) and isinstance(home, ast.Home)


def test_precedence_and_associativity():
    st = one("A = 1 + 2 * 3 ^ 2 ^ 2 - -4 MOD 3")
    # 1 + (2 * (3 ^ (2 ^ 2))) - ((-4) MOD 3)
    add = st.value
    assert add.op == "-" and add.right.op == "MOD" and isinstance(add.right.left, ast.Unary)
    plus = add.left
    assert plus.op == "+" and plus.right.op == "*"
    power = plus.right.right
    assert power.op == "^" and power.right.op == "^"


def test_unary_minus_binds_looser_than_power():
    st = one("A = -2 ^ 2")
    assert isinstance(st.value, ast.Unary) and st.value.operand.op == "^"


def test_hand_and_set_coordinate_postfix():
    st = one("P = XY(300, 0, 200, 0) /L :Z(150)")
    assert isinstance(st.value, ast.SetCoordinate) and st.value.axis == "Z"
    assert isinstance(st.value.operand, ast.WithHand) and st.value.operand.hand == "left"


def test_unknown_statement_suggests_the_closest_keyword():
    (d,) = errors("MOVEE P1")
    assert d.message == "unknown statement 'MOVEE'" and d.hint == "did you mean MOVE?"
    text = format_diagnostic(d, "MOVEE P1")
    assert text.splitlines() == ["t.prg:1:1: error: unknown statement 'MOVEE'",
                                 "    1 | MOVEE P1", "      | ^^^^^", "  hint: did you mean MOVE?"]


def test_caret_sits_under_the_fault_with_tabs():
    source = "\tGO P1 +"
    (d,) = errors(source)
    lines = format_diagnostic(d, source).splitlines()
    code_line, caret_line = lines[1], lines[2]
    gutter = code_line.index("|") + 2
    assert caret_line[gutter:] == "\t" + " " * 7 + "^"
    assert (d.line, d.column) == (1, 9)


def test_all_errors_of_a_file_are_reported_in_one_pass():
    text = "GOO P1\nMOVE P1\nSPEED\nJUMP P1 LIMZZ 3\nX = (1 + 2\nHOME\nY = SQR(4)\n"
    diags = errors(text)
    assert [d.line for d in diags] == [1, 3, 4, 5, 7]
    assert diags[0].hint == "did you mean GO?"
    assert diags[2].hint == "did you mean LIMZ?"
    assert diags[4].hint == "did you mean SQRT?"
    with pytest.raises(ProgramError) as info:
        parse(text, "t.prg")
    assert len(info.value.diagnostics) == 5
    assert "t.prg:5:11" in str(info.value)


def test_wrong_argument_count_names_the_signature():
    (d,) = errors("P = XY(1, 2, 3)")
    assert "XY takes 4 argument(s), got 3" in d.message and "XY(x, y, z, u)" in d.hint


def test_loop_errors():
    assert "has no matching NEXT" in errors("FOR I = 1 TO 3\nHOME")[0].message
    assert "NEXT without a FOR" in errors("HOME\nNEXT")[0].message
    (d,) = errors("FOR I = 1 TO 2\nNEXT K")
    assert "does not match FOR I" in d.message and (d.line, d.column) == (2, 6)
    assert "expected TO" in errors("FOR I = 1 T 3\nNEXT")[0].message


def test_broken_for_header_does_not_cascade_into_its_next():
    diags = errors("FOR = 1 TO 3\n HOME\nNEXT\n")
    assert len(diags) == 1 and diags[0].line == 1


def test_reserved_words_cannot_be_assigned():
    (d,) = errors("HERE = 3")
    assert "reserved word" in d.message
    (d,) = errors("SPEED = 3")
    assert "reserved word" in d.message


def test_function_names_are_free_as_variables():
    program = parse("X = 3\nMAX = X + X(2) :Z(1)")
    assert len(program.statements) == 2


def test_text_outside_print_is_refused():
    assert "only allowed in PRINT and POINTS" in errors('A = "x"')[0].message


def test_trailing_tokens_are_reported():
    (d,) = errors("HOME P1")
    assert "after the end of the statement" in d.message and d.column == 6


def test_too_deep_expression_is_an_error_not_a_crash():
    diags = errors("A = " + "(" * 5000 + "1" + ")" * 5000)
    assert len(diags) == 1 and "nested" in diags[0].message


def test_diagnostics_are_capped_for_garbage():
    text = "\n".join("@@" for _ in range(500))
    diags = errors(text)
    assert len(diags) == MAX_DIAGNOSTICS + 1 and "more error" in diags[-1].message


def test_line_numbers_are_not_statements():
    (d,) = errors("10 MOVE P1")
    assert "line numbers" in d.hint
