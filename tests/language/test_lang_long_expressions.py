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


# Postfixes build their nodes in a loop (no parser recursion) but the tree they build is as
# deep as any other nesting, and evaluating it recurses: they count toward the bound too.
_POSTFIX_NESTINGS = {
    "hands": (lambda n: "XY(300, 0, 200, 0)" + " /L" * n, lambda n: None),
    "alternating hands": (lambda n: "XY(300, 0, 200, 0)" + " /L /R" * (n // 2 + 1), lambda n: None),
    "coordinate replacements": (lambda n: "XY(300, 0, 200, 0)" + " :Z(1)" * n, lambda n: None),
    "coordinate replacements of HERE": (lambda n: "HERE" + " :U(CZ(HERE :Z(1) :X(2)))" * n, lambda n: None),
    "hands in parentheses": (lambda n: "(" * n + "XY(300, 0, 200, 0)" + " /L)" * n, lambda n: None),
    "point arithmetic in parentheses": (lambda n: "(" * n + "HERE" + " + X(1))" * n, lambda n: None),
    "negated points": (lambda n: "-" * n + "HERE", lambda n: None),
}


def run_point(text):
    """Execute ``R = text``: R (a point), or the ProgramError's first diagnostic."""
    interpreter = Interpreter(ROBOT)
    try:
        interpreter.execute_program(f"R = {text}\n", "t.prg")
    except ProgramError as error:
        return error.first
    return interpreter.points["R"]


@pytest.mark.parametrize("shape", sorted(_POSTFIX_NESTINGS))
def test_postfix_chains_of_any_length_are_evaluated_or_refused_at_the_bound(shape):
    make, _ = _POSTFIX_NESTINGS[shape]
    assert not isinstance(run_point(make(MAX_EXPRESSION_DEPTH // 4)), Diagnostic)
    d = run_point(make(1000))
    assert isinstance(d, Diagnostic) and d.line == 1 and d.column > 4
    assert "nested more than" in d.message or "operands" in d.message


def test_the_issues_thousand_hands_are_refused_at_the_hand_past_the_bound():
    d = run_point("XY(300, 0, 200, 0)" + " /L" * 1000)
    assert f"nested more than {MAX_EXPRESSION_DEPTH} deep" in d.message
    # XY(...) is one level and each hand one more: the hand that makes MAX + 1 is hand MAX - 1;
    # "R = XY(300, 0, 200, 0) /L /L ...": hand k (1-based) starts at column 24 + 3 (k - 1)
    assert d.column == 24 + 3 * (MAX_EXPRESSION_DEPTH - 2)
    assert run_point("XY(300, 0, 200, 0)" + " /L" * (MAX_EXPRESSION_DEPTH - 2)).hand == "left"


# Every construct that nests: wrappers around an inner expression, drawn at random and
# stacked to any depth. Whatever the mix, the result is a value or a located ProgramError.
_WRAPPERS = [
    "({})", "-{}", "+{}", "- ({})", "2^{}", "{}^1", "ABS({})", "SQRT({})", "MIN({}, 1)", "MAX(0, {})",
    "ATAN2({}, 1)", "XY({}, 0, 0, 0)", "CX({})", "CZ(XY(0, 0, {}, 0))", "{} /L", "{} /R", "{} :Z(1)",
    "XY(0, 0, 0, 0) :Z({})", "HERE :X({})", "{} + X(1)", "X(1) - {}", "{} * 2", "2 * {}", "{} / 1",
    "{} MOD 7", "DIST({}, HERE)", "PALLET(1, {})", "INT({})", "1 + {} * 2",
]


@settings(max_examples=120, deadline=None)
@given(st.lists(st.sampled_from(_WRAPPERS), min_size=1, max_size=40).flatmap(
    lambda kinds: st.tuples(st.just(kinds), st.integers(1, 3000 // len(kinds)))),
    st.sampled_from(["1", "HERE", "XY(300, 0, 200, 0)", "-0.5"]))
def test_any_mix_of_nesting_constructs_at_any_depth_gives_a_value_or_a_located_error(shape, core):
    kinds, repeat = shape
    text = core
    for wrapper in kinds * repeat:
        text = wrapper.format(text)
    interpreter = Interpreter(ROBOT)
    try:
        interpreter.check_program(f"R = {text}\n", "t.prg")
    except ProgramError as error:  # anything else (RecursionError) fails the test
        assert error.diagnostics
        for d in error.diagnostics:
            assert d.file == "t.prg" and d.line == 1 and 1 <= d.column <= len(text) + 4
