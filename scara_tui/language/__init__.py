"""The robot programming language: lexer, parser, expressions, points file, interpreter.

Free of Textual and Rich; the TUI, the command line and the headless commands all use it.

Quick use::

    from scara_tui.language import parse, ProgramError, load_points
    program = parse(text, "demo.prg")          # raises ProgramError with every syntax error

The interpreter (:class:`scara_tui.language.interpreter.Interpreter`) compiles programs to
motion plans (:class:`scara_tui.language.plan.Plan`) with the engine's planners; the compiler
behind it is :mod:`scara_tui.language.compiler`, the state it keeps between command lines
:mod:`scara_tui.language.state`.
"""

from scara_tui.language.diagnostics import Diagnostic, ProgramError, format_diagnostic, format_diagnostics
from scara_tui.language.parser import parse, parse_collecting
from scara_tui.language.points import Point, load_points, load_points_text, points_to_text, save_points

__all__ = [
    "Diagnostic", "Point", "ProgramError", "format_diagnostic", "format_diagnostics",
    "load_points", "load_points_text", "parse", "parse_collecting", "points_to_text",
    "save_points",
]
