"""``scara-tui check PROGRAM...``: parse and plan programs without simulating them.

For editors and pre-commit hooks: every syntax error of each file in one pass, then the first
planning error (unreachable point, singular path, undefined point, runaway loop...). Exit code
0 when every program is fine, 2 when one is not (see :mod:`scara_tui.cli.exitcodes`).
``--json`` prints one JSON document (schema ``scara-tui/check/1``) instead of text.
"""

from __future__ import annotations

import argparse

from scara_tui.cli import exitcodes
from scara_tui.cli.options import add_input_options, limits_from
from scara_tui.cli.output import Output, guarded, report_error
from scara_tui.core.errors import ScaraError
from scara_tui.core.json_text import json_text
from scara_tui.language.diagnostics import Diagnostic, ProgramError
from scara_tui.language.limits import Limits
from scara_tui.language.plan import Plan
from scara_tui.runs.inputs import load_program

HELP = "parse and plan robot programs without simulating (for editors and pre-commit hooks)"
SCHEMA = "scara-tui/check/1"


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("programs", nargs="+", metavar="PROGRAM", help="program file(s) (.prg)")
    parser.add_argument("--json", action="store_true", help="print the result as JSON (schema scara-tui/check/1)")
    parser.add_argument("-q", "--quiet", action="store_true", help="print nothing for programs that pass")
    add_input_options(parser)


def execute(args: argparse.Namespace) -> int:
    return guarded(lambda out, err: _check(args, out, err))


def _check(args: argparse.Namespace, out: Output, err: Output) -> int:
    limits = limits_from(args)
    results = []
    code = exitcodes.OK
    for program in args.programs:
        result, error, plan = _check_one(program, args, limits)
        results.append(result)
        if not result["ok"]:
            code = exitcodes.PROGRAM_ERROR
        if not args.json:
            _print_text(out, err, result, error, plan, args.quiet)
    if args.json:
        out.stream.write(json_text({"schema": SCHEMA, "ok": code == exitcodes.OK, "programs": results}))
    return code


def _check_one(program: str, args: argparse.Namespace, limits: Limits
               ) -> tuple[dict[str, object], ScaraError | None, Plan | None]:
    result: dict[str, object] = {"file": program, "ok": False, "diagnostics": [], "warnings": [],
                                 "statements": None, "motions": None, "cycle_time_s": None}
    try:
        loaded = load_program(program, args.robot, args.points, limits, workcell_file=args.workcell,
                              use_workcell=not args.no_workcell)
        plan = loaded.interpreter.check_program(loaded.text, program)
    except ProgramError as exc:
        result["diagnostics"] = [d.to_dict() for d in exc.diagnostics]
        return result, exc, None
    except ScaraError as exc:
        result["diagnostics"] = [Diagnostic(program, 0, 0, str(exc)).to_dict()]
        return result, exc, None
    result.update(ok=True, statements=plan.statements, motions=plan.motions,
                  cycle_time_s=round(plan.duration, 6),
                  warnings=[w.to_dict() for w in plan.warnings])
    return result, None, plan


def _print_text(out: Output, err: Output, result: dict[str, object], error: ScaraError | None,
                plan: Plan | None, quiet: bool) -> None:
    if error is not None:
        report_error(err, error)  # type: ignore[arg-type]
        return
    assert plan is not None
    for warning in plan.warnings:
        err.diagnostic(warning, plan.source)
    if not quiet:
        out.line(f"{result['file']}: " + out.style("ok", "green", "bold")
                 + f" ({result['statements']} statements, {result['motions']} motions, "
                   f"planned cycle time {float(result['cycle_time_s']):.3f} s)")

