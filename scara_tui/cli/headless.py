"""What ``scara-tui run`` and ``scara-tui check`` share: reading a program and its robot and
points, the runaway-limit options, and terminal-aware output (colour only on a terminal,
never with ``NO_COLOR``)."""

from __future__ import annotations

import argparse
import os
import stat
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

from scara_tui.core.errors import RobotFileError, ScaraError
from scara_tui.core.fileio import UnreadableFile, read_bounded
from scara_tui.core.text import position_after
from scara_tui.engine import Robot, load_robot
from scara_tui.language.diagnostics import Diagnostic, ProgramError, format_diagnostic
from scara_tui.language.interpreter import Interpreter
from scara_tui.language.limits import Limits
from scara_tui.language.points import load_points

#: The robot file a workspace folder may hold (as the application looks for it).
ROBOT_FILE = "robot.yaml"
#: Largest program file read (bytes): a program is text a person writes.
MAX_PROGRAM_BYTES = 1_000_000


class ArgumentProblem(ScaraError):
    """A command-line value is wrong (exit code 2)."""


# ----------------------------------------------------------------- output
class Output:
    """Writes plain text, with ANSI colour only when the stream is a terminal and
    ``NO_COLOR`` is unset or empty."""

    _CODES = {"red": "31", "green": "32", "yellow": "33", "blue": "34", "bold": "1", "dim": "2"}

    def __init__(self, stream: TextIO | None = None) -> None:
        self.stream = stream if stream is not None else sys.stdout
        self.colour = _wants_colour(self.stream)

    def style(self, text: str, *styles: str) -> str:
        if not self.colour or not styles:
            return text
        codes = ";".join(self._CODES[s] for s in styles)
        return f"\x1b[{codes}m{text}\x1b[0m"

    def line(self, text: str = "", *styles: str) -> None:
        print(self.style(text, *styles), file=self.stream)

    def diagnostic(self, diag: Diagnostic, source: str | None) -> None:
        text = format_diagnostic(diag, source)
        if self.colour:
            head, _, rest = text.partition("\n")
            colour = "red" if diag.severity == "error" else "yellow"
            text = self.style(head, "bold", colour) + ("\n" + rest if rest else "")
        print(text, file=self.stream)


def _wants_colour(stream: TextIO) -> bool:
    if os.environ.get("NO_COLOR", ""):
        return False
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False


class Progress:
    """A one-line progress bar on a terminal stream (nothing when piped)."""

    def __init__(self, label: str, stream: TextIO | None = None, enabled: bool = True) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled and _is_tty(self.stream)
        self.label = label
        self._shown = -1

    def __call__(self, fraction: float) -> None:
        if not self.enabled:
            return
        percent = int(max(0.0, min(1.0, fraction)) * 100)
        if percent == self._shown:
            return
        self._shown = percent
        width = 30
        filled = percent * width // 100
        self.stream.write(f"\r{self.label} [{'#' * filled}{'.' * (width - filled)}] {percent:3d}%")
        self.stream.flush()

    def close(self) -> None:
        if self.enabled and self._shown >= 0:
            self.stream.write("\r" + " " * (len(self.label) + 40) + "\r")
            self.stream.flush()


def _is_tty(stream: TextIO) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False


# ---------------------------------------------------------------- options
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


# ---------------------------------------------------------------- loading
@dataclass
class LoadedProgram:
    """A program file read from disk with the interpreter set up for it."""

    path: Path
    name: str
    text: str
    robot: Robot
    interpreter: Interpreter
    robot_source: str
    points_source: str


def read_program(path: Path, name: str) -> str:
    """The program's text; a missing, binary or huge file, or one that is not a regular file
    (a device, a FIFO), is a ProgramError (at its first bad line when there is one)."""
    def fail(message: str, line: int = 0, column: int = 0, hint: str | None = None) -> ProgramError:
        return ProgramError([Diagnostic(name, line, column, message, hint)])

    try:
        data = read_bounded(path, MAX_PROGRAM_BYTES, "a program")
    except UnreadableFile as exc:
        raise fail(exc.message, hint=exc.hint) from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line, column = position_after(data[:exc.start].decode("utf-8"))
        raise fail("not a UTF-8 text file (byte 0x%02X)" % data[exc.start], line, column,
                   "save the program as UTF-8 text") from None
    return text[1:] if text.startswith("\ufeff") else text


def load_program(program: str, robot_file: str | None, points_file: str | None,
                 limits: Limits) -> LoadedProgram:
    """Read a program and set up an interpreter for it (robot, points, folder).

    Raises
    ------
    ScaraError
        ProgramError for the program, RobotFileError for the robot or points file.
    """
    path = Path(program)
    text = read_program(path, program)
    folder = path.resolve().parent
    if robot_file is not None:
        _require_regular_file(robot_file)
        robot = load_robot(robot_file)
        robot_source = robot_file
    elif (folder / ROBOT_FILE).exists():
        _require_regular_file(folder / ROBOT_FILE)
        robot = load_robot(folder / ROBOT_FILE)
        robot_source = str(path.parent / ROBOT_FILE) if str(path.parent) != "." else ROBOT_FILE
    else:
        robot = load_robot()
        robot_source = "bundled FARA"
    if points_file is not None:
        points = load_points(points_file)
        interp = Interpreter(robot, folder=folder, points=points, points_source=points_file, limits=limits)
        points_source = points_file
    else:
        interp = Interpreter(robot, folder=folder, limits=limits)
        default = folder / "points.yaml"
        if default.exists():
            # A malformed default points file is an error of this run, not a silent "no points".
            load_points(default)
            points_source = str(path.parent / "points.yaml") if str(path.parent) != "." else "points.yaml"
        else:
            points_source = "none"
    return LoadedProgram(path, program, text, robot, interp, robot_source, points_source)


def _require_regular_file(path: str | Path) -> None:
    """Refuse a robot file that is a device or a FIFO before the YAML loader reads it."""
    try:
        mode = os.stat(path).st_mode
    except OSError:
        return  # the loader reports a missing or unreadable file in its own words
    if not stat.S_ISREG(mode) and not stat.S_ISDIR(mode):
        raise RobotFileError(str(path), "", "is not a regular file (a device, a FIFO or a socket)")


def report_error(out: Output, exc: ScaraError) -> None:
    """Print a user-facing error: diagnostics with their source lines, or the message."""
    if isinstance(exc, ProgramError):
        for i, diag in enumerate(exc.diagnostics):
            if i:
                out.line()
            out.diagnostic(diag, exc.source)
        count = len(exc.diagnostics)
        if count > 1:
            out.line(f"{count} errors", "bold")
    else:
        out.line(f"error: {exc}", "bold", "red")


def report_internal(out: Output, exc: BaseException) -> None:
    """A bug: one plain message (a traceback only with SCARA_TUI_DEBUG set)."""
    if os.environ.get("SCARA_TUI_DEBUG"):
        import traceback

        traceback.print_exception(exc, file=out.stream)
    out.line(f"internal error: {type(exc).__name__}: {exc}", "bold", "red")
    out.line("this is a bug in scara-tui; please report it (set SCARA_TUI_DEBUG=1 for details)")
