"""Options ``scara-tui run`` and ``check`` share: the input files and the runaway bounds, and
the error for a wrong command-line value (exit code 2)."""

from __future__ import annotations

import argparse

from scara_tui.core.errors import ScaraError
from scara_tui.language.limits import Limits


class ArgumentProblem(ScaraError):
    """A command-line value is wrong (exit code 2)."""


def add_input_options(parser: argparse.ArgumentParser) -> None:
    """--robot, --points and the runaway limits."""
    parser.add_argument("--robot", metavar="FILE",
                        help="robot file (default: robot.yaml beside the program, else the bundled FARA)")
    parser.add_argument("--points", metavar="FILE",
                        help="points file (default: points.yaml beside the program)")
    limits = parser.add_argument_group("runaway bounds (a program crossing one is refused)")
    defaults = Limits()
    limits.add_argument("--max-statements", type=int, metavar="N", default=defaults.max_statements,
                        help=f"statements executed, loop iterations counted (default {defaults.max_statements})")
    limits.add_argument("--max-moves", type=int, metavar="N", default=defaults.max_moves,
                        help=f"motions planned (default {defaults.max_moves})")
    limits.add_argument("--max-motion-time", type=float, metavar="S", default=defaults.max_motion_time,
                        help=f"seconds of planned motion (default {defaults.max_motion_time:g})")
    limits.add_argument("--max-steps", type=int, metavar="N", default=defaults.max_steps,
                        help=f"simulation steps, motion time / dt (default {defaults.max_steps})")


def limits_from(args: argparse.Namespace) -> Limits:
    try:
        return Limits(max_statements=args.max_statements, max_moves=args.max_moves,
                      max_motion_time=args.max_motion_time, max_steps=args.max_steps)
    except ValueError as exc:
        raise ArgumentProblem(f"runaway bound: {exc}") from None
