"""Long and deep expressions: a chain of operators, nested parentheses, unary signs, powers or
function calls of any length is either evaluated correctly or refused with a located error
naming the bound -- never an internal RecursionError."""

from __future__ import annotations

import math
import operator

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.engine import load_robot
from scara_tui.language.diagnostics import Diagnostic, ProgramError
from scara_tui.language.interpreter import Interpreter
from scara_tui.language.parser import MAX_EXPRESSION_DEPTH, MAX_EXPRESSION_OPERANDS

ROBOT = load_robot()
_OPS = {"+": operator.add, "-": operator.sub, "*": operator.mul, "/": operator.truediv,
        "MOD": math.fmod}


def run(text):
    """Execute ``R = text`` (then HOME): R's value, or the ProgramError's first diagnostic."""
    interpreter = Interpreter(ROBOT)
    try:
        interpreter.execute_program(f"R = {text}\nHOME\n", "t.prg")
    except ProgramError as error:
        return error.first
    return interpreter.variables["R"]


def reference(first, rest):
    """Value of ``first op1 x1 op2 x2 ...``: * / MOD before + -, each level left to right."""
    terms, signs = [first], []
    for op, x in rest:
        if op in "+-":
            terms.append(x)
            signs.append(op)
        else:
            terms[-1] = _OPS[op](terms[-1], x)
    total = terms[0]
    for op, term in zip(signs, terms[1:]):
        total = _OPS[op](total, term)
    return total


@settings(max_examples=60, deadline=None)
@given(first=st.integers(1, 9), rest=st.integers(0, 1500).flatmap(lambda n: st.lists(
    st.tuples(st.sampled_from(sorted(_OPS)), st.integers(1, 9)), min_size=n, max_size=n)))
def test_a_chain_of_any_length_is_evaluated_or_refused_at_its_bound(first, rest):
    text = f"{first}" + "".join(f" {op} {x}" for op, x in rest)
    result = run(text)
    operands = 1 + len(rest)
    if operands <= MAX_EXPRESSION_OPERANDS:
        assert result == reference(float(first), [(op, float(x)) for op, x in rest])
    else:
        assert result.line == 1 and result.column > 4
        assert str(MAX_EXPRESSION_OPERANDS) in result.message and "operands" in result.message
        assert result.hint and "variable" in result.hint


def test_the_reviewers_thousand_term_sum_is_refused_at_the_first_operand_past_the_bound():
    d = run("1" + "+1" * 1000)
    assert d.line == 1 and str(MAX_EXPRESSION_OPERANDS) in d.message
    # "R = 1+1+1...": operand k (1-based) starts at column 5 + 2 (k - 1)
    assert d.column == 5 + 2 * MAX_EXPRESSION_OPERANDS
    assert run("1" + "+1" * (MAX_EXPRESSION_OPERANDS - 1)) == MAX_EXPRESSION_OPERANDS


def test_operands_in_parentheses_and_function_arguments_count_too():
    half = MAX_EXPRESSION_OPERANDS // 2 + 1
    inner = "+".join(["1"] * half)
    d = run(f"({inner}) - MAX({inner}, 0)")
    assert isinstance(d, Diagnostic) and "operands" in d.message
    assert run(f"({inner}) - 1") == half - 1


_NESTINGS = {
    "parentheses": (lambda n: "(" * n + "1" + ")" * n, lambda n: 1.0),
    "unary minus": (lambda n: "- " * n + "1", lambda n: (-1.0) ** n),
    "alternating signs and parentheses": (lambda n: "-(" * n + "1" + ")" * n, lambda n: (-1.0) ** n),
    "powers": (lambda n: "1^" * n + "2", lambda n: 1.0),
    "function calls": (lambda n: "ABS(" * n + "-1" + ")" * n, lambda n: 1.0),
    "point coordinates": (lambda n: "CX(XY(" * n + "1" + ", 0, 0, 0))" * n, lambda n: 1.0),
}


@pytest.mark.parametrize("shape", sorted(_NESTINGS))
@settings(max_examples=25, deadline=None)
@given(depth=st.integers(1, 3000))
def test_nesting_of_any_depth_is_evaluated_or_refused_at_its_bound(shape, depth):
    make, expected = _NESTINGS[shape]
    result = run(make(depth))
    if not isinstance(result, Diagnostic):
        assert result == expected(depth)
    else:
        assert result.line == 1 and f"nested more than {MAX_EXPRESSION_DEPTH} deep" in result.message


@pytest.mark.parametrize("shape", sorted(_NESTINGS))
def test_shallow_nesting_evaluates_and_deep_nesting_is_refused(shape):
    make, expected = _NESTINGS[shape]
    assert run(make(MAX_EXPRESSION_DEPTH // 4)) == expected(MAX_EXPRESSION_DEPTH // 4)
    d = run(make(5000))
    assert isinstance(d, Diagnostic) and "nested more than" in d.message
