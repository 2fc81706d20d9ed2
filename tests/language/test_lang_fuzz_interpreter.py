"""Fuzzing the interpreter: random statements and mutated programs only ever give a plan or a
ProgramError (never another exception), and a failure leaves the interpreter unchanged."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from scara_tui.core.errors import RobotFileError
from scara_tui.engine import load_robot
from scara_tui.language.diagnostics import ProgramError
from scara_tui.language.interpreter import Interpreter
from scara_tui.language.limits import Limits
from scara_tui.language.points import Point, load_points_text, save_points
from scara_tui.language.tokens import FUNCTIONS, STATEMENTS

ROBOT = load_robot()
SMALL = Limits(max_statements=3000, max_moves=40, max_motion_time=60.0)

_numbers = st.one_of(st.integers(-1000, 1000).map(str), st.floats(-1e4, 1e4).map(lambda v: f"{v:.3f}"),
                     st.sampled_from(["0", "1e308", "-0.0", "1e-300", "360", "100", "50", "1e9"]))
_names = st.sampled_from(["P1", "P2", "A", "I", "HERE", "P1 + Z(20)", "PALLET(1, 2)", "NOPE"])


@st.composite
def _value(draw, depth=0):
    choice = draw(st.integers(0, 5 if depth < 2 else 1))
    if choice == 0:
        return draw(_numbers)
    if choice == 1:
        return draw(_names)
    if choice == 2:
        a, b = draw(_value(depth + 1)), draw(_value(depth + 1))
        return f"({a} {draw(st.sampled_from(['+', '-', '*', '/', 'MOD', '^']))} {b})"
    if choice == 3:
        args = ", ".join(draw(_value(depth + 1)) for _ in range(4))
        return f"XY({args}){draw(st.sampled_from(['', ' /L', ' /R']))}"
    if choice == 4:
        fn = draw(st.sampled_from(["SIN", "COS", "SQRT", "ABS", "INT", "X", "Y", "Z", "U", "CX", "CZ"]))
        return f"{fn}({draw(_value(depth + 1))})"
    return f"{draw(_value(depth + 1))} :{draw(st.sampled_from('XYZU'))}({draw(_value(depth + 1))})"


@st.composite
def _target(draw):
    """Mostly reachable points, so that many programs plan real motion."""
    choice = draw(st.integers(0, 4))
    if choice == 0:
        return draw(st.sampled_from(["P1", "P2", "HERE", "P1 /L", "PALLET(1, 2)", "Q1", "Q2 /L"]))
    if choice == 1:
        x, y = draw(st.integers(150, 600)), draw(st.integers(-450, 450))
        z, u = draw(st.integers(100, 370)), draw(st.integers(-400, 400))
        return f"XY({x}, {y}, {z}, {u}){draw(st.sampled_from(['', ' /L', ' /R']))}"
    if choice == 2:
        return f"P{draw(st.integers(1, 2))} + XY({draw(st.integers(-80, 80))}, {draw(st.integers(-80, 80))}, " \
               f"{draw(st.integers(-60, 60))}, {draw(st.integers(-90, 90))})"
    if choice == 3:
        return f"HERE + {draw(st.sampled_from('XYZU'))}({draw(st.integers(-100, 100))})"
    return draw(_value())


@st.composite
def _statement(draw, depth=0):
    v = draw(_target()) if draw(st.booleans()) else draw(_value())
    kind = draw(st.sampled_from(["assign", "move", "go", "jump", "home", "setting", "delay", "print",
                                 "display", "payload", "cp", "pallet", "points", "for"]))
    if kind == "assign":
        return f"{draw(st.sampled_from(['A', 'P1', 'P2', 'I']))} = {v}"
    if kind == "move":
        return "MOVE " + ", ".join([v] + [draw(_value()) for _ in range(draw(st.integers(0, 2)))])
    if kind == "go":
        return f"GO {v}"
    if kind == "jump":
        return f"JUMP {v}" + draw(st.sampled_from(["", f" LIMZ {draw(_value())}", " LIMZ AUTO"]))
    if kind == "home":
        return "HOME"
    if kind == "setting":
        value = draw(st.one_of(st.integers(-10, 400).map(str), st.just(v), st.just("AUTO")))
        return f"{draw(st.sampled_from(['SPEED', 'ACCEL', 'SPEEDS', 'ACCELS', 'LIMZ']))} {value}"
    if kind == "delay":
        return f"DELAY {draw(st.one_of(st.sampled_from(['0', '0.1', '-1', '1e9']), st.just(v)))}"
    if kind == "print":
        return f'PRINT "v=", {v}'
    if kind == "display":
        return "DISPLAY"
    if kind == "payload":
        return f"PAYLOAD {v}" + draw(st.sampled_from(["", f", {draw(_value())}"]))
    if kind == "cp":
        return draw(st.sampled_from(["CP ON", "CP OFF"]))
    if kind == "pallet":
        return f"PALLET 1, P1, P1 + X(40), P1 + Y(-40), {draw(_value())}, 3"
    if kind == "points":
        return draw(st.sampled_from(['POINTS "points.yaml"', 'POINTS "../x.yaml"', 'POINTS ""']))
    if depth > 0:
        return "HOME"
    return f"FOR I = 1 TO {draw(st.sampled_from(['3', '0', '-2', '1e9', 'A']))}\n  {draw(_statement(1))}\nNEXT I"


_PRELUDE = ("P1 = XY(350, 50, 200, 0)\nP2 = XY(300, -150, 180, 45)\nA = 2\nI = 1\n"
            "PALLET 1, P1, P1 + X(40), P1 + Y(-40), 2, 2\n")
_FOLDER = Path(tempfile.mkdtemp(prefix="scara-fuzz-"))
save_points(_FOLDER / "points.yaml", {"Q1": Point(400, 0, 150, 0, "right"), "Q2": Point(250, 250, 300, 10)})


def _run_checked(text: str) -> None:
    interp = Interpreter(ROBOT, limits=SMALL, folder=_FOLDER)
    interp.execute_line("B = 1")
    before = (interp.q.copy(), dict(interp.variables))
    try:
        plan = interp.execute_program(text, "fuzz.prg")
    except ProgramError as exc:
        assert exc.diagnostics and str(exc)
        for d in exc.diagnostics:
            assert d.message and d.line >= 0
        assert np.array_equal(interp.q, before[0]) and interp.variables == before[1]
    else:
        assert plan.duration >= 0.0 and np.all(np.isfinite(plan.q_end))
        assert plan.statements <= SMALL.max_statements and plan.motions <= SMALL.max_moves


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(_statement(), min_size=1, max_size=8))
def test_random_statement_sequences(statements):
    _run_checked(_PRELUDE + "\n".join(statements))


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.text(max_size=120))
def test_random_text_through_the_interpreter(text):
    _run_checked(text)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(_statement(), min_size=1, max_size=4))
def test_command_lines_fail_cleanly_and_keep_the_state(lines):
    interp = Interpreter(ROBOT, limits=SMALL)
    interp.execute_line(_PRELUDE)
    for line in lines:
        q, variables, points = interp.q.copy(), dict(interp.variables), dict(interp.points)
        try:
            interp.execute_line(line)
        except ProgramError:
            assert np.array_equal(interp.q, q) and interp.variables == variables and interp.points == points


@settings(max_examples=150, deadline=None)
@given(st.text(alphabet=st.sampled_from(list("points:formatxyzrollhand {}[],-:.0123456789\n\t'\"&*!|>#")), max_size=200))
def test_points_loader_only_raises_located_file_errors(text):
    try:
        load_points_text(text, "fuzz.yaml")
    except RobotFileError as exc:
        assert str(exc).startswith("fuzz.yaml")


# ------------------------------------------------------------------------------------------
# Mutation fuzzing of real programs: the example programs, the parser fuzzer's seed and the
# language reference's examples, mutated line by line and character by character (deleted,
# duplicated, swapped lines; keywords, huge numbers, deep nesting, control characters, NUL,
# U+2028, CR; hostile POINTS names), through the whole check_program and execute_program.

_ROOT = Path(__file__).resolve().parents[2]


def _seed_programs() -> list[str]:
    import ast
    import re

    parser_fuzz = ast.parse((_ROOT / "tests" / "language" / "test_lang_fuzz_parser.py").read_text(encoding="utf-8"))
    (seed_program,) = [ast.literal_eval(node.value) for node in parser_fuzz.body if isinstance(node, ast.Assign)
                       and any(getattr(t, "id", None) == "SEED_PROGRAM" for t in node.targets)]
    seeds = [path.read_text(encoding="utf-8") for path in sorted((_ROOT / "programs").glob("*.prg"))]
    doc = (_ROOT / "docs" / "language.md").read_text(encoding="utf-8")
    seeds += re.findall(r"```prg\n(.*?)```", doc, flags=re.DOTALL)
    return [*seeds, seed_program, _PRELUDE + "GO P1\nMOVE P2, P1 + Z(20)\nJUMP PALLET(1, 3)\n"]


_SEEDS = _seed_programs()
_HOSTILE_FOLDER = Path(tempfile.mkdtemp(prefix="scara-mutate-"))
(_HOSTILE_FOLDER / "points.yaml").write_text((_ROOT / "programs" / "points.yaml").read_text(encoding="utf-8"))
save_points(_HOSTILE_FOLDER / "cell2.yaml", {"Q1": Point(400, 0, 150, 0, "right")})
(_HOSTILE_FOLDER / "sub").mkdir()
(_HOSTILE_FOLDER / "bad.yaml").write_text("points:\n  P1: {x: 1.0e+300, y: 0.0, z: 0.0}\n")
os.symlink(_HOSTILE_FOLDER / "loop", _HOSTILE_FOLDER / "loop")
os.symlink("/etc/passwd", _HOSTILE_FOLDER / "out.yaml")
if hasattr(os, "mkfifo"):
    os.mkfifo(_HOSTILE_FOLDER / "fifo.yaml")

_KEYWORDS = [*STATEMENTS, *FUNCTIONS, "HERE", "TO", "STEP", "MOD", "ON", "OFF", "LIMZ", "AUTO"]
_TOKENS = _KEYWORDS + list("+-*/^(),=:'\";") + ["/L", "/R", "P1", "PICK", "I", "NOPE", "HERE :Z(1)", '""']
_HUGE = ["1e308", "1e309", "-1e308", "9" * 400, "1e-320", "0.0000001", "-0", "4294967296", "1e15", "360000"]
_CONTROL = ["\x00", "\x1b[2J", "\u2028", "\u2029", "\r", "\r\n", "\x0b", "\x0c", "\x85", "\ufeff", "\t", "\x7f",
            "\u202e", "\ud800", "é", "\U0001f600"]
_POINTS_NAMES = ["cell2.yaml", "points.yaml", "a\x00b", "loop", "out.yaml", "../x.yaml", "/etc/passwd",
                 "a" * 300, "sub", "fifo.yaml", "bad.yaml", "", "sub/../points.yaml", "./cell2.yaml"]


def _nest(draw, inner: str) -> str:
    depth = draw(st.sampled_from([1, 5, 59, 60, 61, 200, 2000]))
    shape = draw(st.sampled_from(["(", "-", "ABS(", "XY(", "/L", ":Z(1)", "1^", "+", "CX(XY("]))
    if shape == "(":
        return "(" * depth + inner + ")" * depth
    if shape == "ABS(":
        return "ABS(" * depth + inner + ")" * depth
    if shape == "XY(":
        return "XY(" * depth + inner + ", 0, 0, 0)" * depth
    if shape == "CX(XY(":
        return "CX(XY(" * depth + inner + ", 0, 0, 0))" * depth
    if shape in ("/L", ":Z(1)"):
        return inner + f" {shape}" * depth
    return shape * depth + inner


@st.composite
def _mutated_program(draw):
    lines = draw(st.sampled_from(_SEEDS)).split("\n")
    for _ in range(draw(st.integers(1, 8))):
        action = draw(st.sampled_from(["delete", "duplicate", "swap", "token", "keyword", "huge", "nest",
                                       "control", "points", "truncate", "long"]))
        i = draw(st.integers(0, max(0, len(lines) - 1)))
        line = lines[i] if lines else ""
        col = draw(st.integers(0, len(line)))
        if action == "delete" and lines:
            del lines[i]
        elif action == "duplicate" and lines:
            lines[i:i + 1] = [line] * draw(st.integers(2, 4))
        elif action == "swap" and len(lines) > 1:
            j = draw(st.integers(0, len(lines) - 1))
            lines[i], lines[j] = lines[j], lines[i]
        elif action in ("token", "keyword", "huge", "control"):
            pool = {"token": _TOKENS, "keyword": _KEYWORDS, "huge": _HUGE, "control": _CONTROL}[action]
            piece = draw(st.sampled_from(pool))
            sep = draw(st.sampled_from(["", " "]))
            lines[i:i + 1] = [line[:col] + sep + piece + sep + line[col:]]
        elif action == "nest":
            lines[i:i + 1] = [line[:col] + _nest(draw, draw(st.sampled_from(["1", "HERE", "P1", "I"]))) + line[col:]]
        elif action == "points":
            lines.insert(i, f'POINTS "{draw(st.sampled_from(_POINTS_NAMES))}"')
        elif action == "truncate":
            lines[i:] = [line[:col]]
        elif action == "long":
            lines.insert(i, "A = 1" + " + 1" * draw(st.sampled_from([10, 255, 300])) + " ' " + "x" * 5000)
    return draw(st.sampled_from(["\n", "\r\n", "\r"])).join(lines)


def _check_and_execute(text: str) -> None:
    """check_program and execute_program of ``text`` agree, and fail only with ProgramError."""
    outcomes = []
    for run in ("check_program", "execute_program"):
        interp = Interpreter(ROBOT, limits=SMALL, folder=_HOSTILE_FOLDER)
        try:
            plan = getattr(interp, run)(text, "mutant.prg")
        except ProgramError as exc:  # any other exception fails the test
            assert exc.diagnostics and str(exc)
            for d in exc.diagnostics:
                assert d.file == "mutant.prg" and d.message and d.line >= 0 and d.column >= 0
            outcomes.append(("error", exc.first.line, exc.first.message))
        else:
            assert plan.duration >= 0.0 and np.all(np.isfinite(plan.q_end))
            outcomes.append(("plan", plan.statements, plan.motions))
    assert outcomes[0] == outcomes[1]


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_mutated_program())
def test_mutated_real_programs_only_ever_give_a_plan_or_a_program_error(text):
    _check_and_execute(text)


@pytest.mark.parametrize("index", range(len(_SEEDS)))
def test_the_unmutated_seeds_compile_in_the_hostile_folder(index):
    _check_and_execute(_SEEDS[index])
