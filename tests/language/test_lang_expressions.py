"""Expression evaluation: arithmetic against a reference built alongside random trees,
point arithmetic, functions in degrees, and located errors."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.language.expressions import EvaluationError, evaluate
from scara_tui.language.parser import parse
from scara_tui.language.points import Point


class Env:
    def __init__(self, **values):
        self.values = {k.upper(): v for k, v in values.items()}

    def lookup(self, node):
        if node.key not in self.values:
            raise EvaluationError(node, f"undefined {node.name}")
        return self.values[node.key]

    def here(self, node):
        return Point(1.0, 2.0, 3.0, 4.0, "right")

    def pallet_point(self, node, number, column, row):
        return Point(float(number), float(column), float(row or 0), 0.0)


def value_of(text, **values):
    (stmt,) = parse(f"R = {text}").statements
    return evaluate(stmt.value, Env(**values))


def error_of(text, **values):
    with pytest.raises(EvaluationError) as info:
        value_of(text, **values)
    return info.value


def test_arithmetic_closed_forms():
    assert value_of("1 + 2 * 3") == 7
    assert value_of("(1 + 2) * 3") == 9
    assert value_of("2 ^ 3 ^ 2") == 512
    assert value_of("-2 ^ 2") == -4
    assert value_of("7 MOD 3") == 1 and value_of("-7 MOD 3") == -1
    assert value_of("10 / 4") == 2.5
    assert value_of("A * B - 1", a=3, b=4) == 11


def test_functions_use_degrees():
    assert value_of("SIN(30)") == pytest.approx(0.5)
    assert value_of("COS(60)") == pytest.approx(0.5)
    assert value_of("TAN(45)") == pytest.approx(1.0)
    assert value_of("ATAN2(1, 1)") == pytest.approx(45.0)
    assert value_of("ASIN(1)") == pytest.approx(90.0)
    assert value_of("ACOS(0)") == pytest.approx(90.0)
    assert value_of("SQRT(16) + ABS(-2)") == 6
    assert value_of("INT(-2.5)") == -3 and value_of("ROUND(-2.5)") == -3 and value_of("ROUND(2.4)") == 2
    assert value_of("MIN(3, 1, 2) + MAX(3, 1, 2)") == 4


def test_point_offsets_and_coordinates():
    p = Point(300.0, 0.0, 200.0, 10.0, "left")
    above = value_of("P + Z(20)", p=p)
    assert above == Point(300.0, 0.0, 220.0, 10.0, "left")
    assert value_of("P :Z(100)", p=p).z == 100.0
    assert value_of("P /R", p=p).hand == "right"
    mid = value_of("(P + Q) / 2", p=p, q=Point(100.0, 50.0, 0.0, 30.0))
    assert mid.coordinates() == (200.0, 25.0, 100.0, 20.0) and mid.hand == "left"
    assert value_of("CX(P) + CY(P) + CZ(P) + CU(P)", p=p) == 510.0
    assert value_of("DIST(P, P + XY(3, 4, 12, 90))", p=p) == pytest.approx(13.0)
    assert value_of("HERE").coordinates() == (1.0, 2.0, 3.0, 4.0)
    assert value_of("-(XY(1, 2, 3, 4))").coordinates() == (-1.0, -2.0, -3.0, -4.0)
    assert value_of("2 * U(45)").roll == 90.0


def test_hand_of_right_operand_is_used_when_left_has_none():
    assert value_of("Z(5) + P", p=Point(0, 0, 0, 0, "left")).hand == "left"


@pytest.mark.parametrize("text, fragment", [
    ("1 / 0", "division by zero"), ("1 MOD 0", "MOD by zero"), ("SQRT(-1)", "SQRT of a negative"),
    ("ASIN(2)", "from -1 to 1"), ("(-8) ^ 0.5", "fractional power"), ("0 ^ -1", "negative power"),
    ("10 ^ 400", "too large"), ("1e300 * 1e300", "too large"), ("TAN(90)", "infinite"),
    ("ATAN2(0, 0)", "no angle"), ("XY(1,2,3,4) + 1", "cannot add a point and a number"),
    ("XY(1,2,3,4) * XY(1,2,3,4)", "cannot multiply"), ("3 /R", "needs a point"),
    ("CX(3)", "must be a point"), ("SIN(XY(1,2,3,4))", "must be a number"),
    ("PALLET(0, 1)", "pallet number must be a whole number from 1 to 16"),
    ("PALLET(1, 1.5)", "whole number"), ("NOPE + 1", "undefined NOPE"),
])
def test_errors_are_located_and_plain(text, fragment):
    err = error_of(text)
    assert fragment in err.message
    assert err.node.line == 1 and err.node.column >= 5


# A random expression and its value, computed by a reference built alongside the text
# (exact rational-free float arithmetic in the same order; no eval).
def _leaf():
    return st.integers(-50, 50).map(lambda n: (str(n) if n >= 0 else f"({n})", float(n)))


def _combine(children):
    def build(op, a, b):
        (ta, va), (tb, vb) = a, b
        if op == "/" and vb == 0:
            op = "+"
        value = {"+": va + vb, "-": va - vb, "*": va * vb, "/": va / vb if vb else 0.0}[op]
        return (f"({ta} {op} {tb})", value)
    return st.builds(build, st.sampled_from("+-*/"), children, children)


@settings(max_examples=150, deadline=None)
@given(st.recursive(_leaf(), _combine, max_leaves=12))
def test_random_arithmetic_matches_reference(pair):
    text, expected = pair
    got = value_of(text)
    assert got == pytest.approx(expected, rel=1e-12, abs=1e-12)


@settings(max_examples=100, deadline=None)
@given(st.lists(st.floats(-1000, 1000), min_size=4, max_size=4),
       st.lists(st.floats(-1000, 1000), min_size=4, max_size=4))
def test_point_addition_then_subtraction_round_trips(a, b):
    p, q = Point(*a), Point(*b)
    back = value_of("(P + Q) - Q", p=p, q=q)
    assert back.coordinates() == pytest.approx(p.coordinates(), abs=1e-9)
