"""Speed of the robot language with big hostile input, as ratios against plain references.

Run by hand: ``python benchmarks/bench_language_hostile.py``. Prints figures; asserts nothing.
Each figure is the best of a few runs divided by the best time of a plain reference on the
same text (a bare ``yaml.load`` with libyaml's safe loader, a bare ``str.splitlines()``), so
the ratios mean the same on a slow or busy machine.

* ``scara-tui check`` of a program beside a legal 2 MB points file (26 000 points);
* a program of one 1 MB line that the lexer refuses character run by character run
  (``# # # ...``: 500 000 errors, 50 shown), or as one run (``####...``), or a legal comment;
* the message of the 50 (+1) diagnostics at the end of a 1 MB program of 20 000 lines.
"""

from __future__ import annotations

import contextlib
import io
import tempfile
from pathlib import Path

import yaml
from timing import best_of

from scara_tui.cli.main import main as cli_main
from scara_tui.engine import load_robot
from scara_tui.language import points as points_module
from scara_tui.language.diagnostics import ProgramError
from scara_tui.language.interpreter import Interpreter
from scara_tui.language.points import Point, save_points

LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)




def big_points_folder() -> Path:
    """A folder with a legal points file of 26 000 points (just under 2 MB) and a program."""
    folder = Path(tempfile.mkdtemp(prefix="bench-hostile-"))
    points = {f"P{i}": Point(250.0 + i % 200 + 0.125, -100.0 + i % 197, 150.0 + i % 97, float(i % 360 - 180),
                             "right" if i % 3 else None, f"n{i}" if i % 4 == 0 else "")
              for i in range(26_000)}
    save_points(folder / "points.yaml", points)
    (folder / "prog.prg").write_text("GO P1\nGO P25999\nPRINT CX(P12345)\n")
    return folder


def check_big_points() -> None:
    folder = big_points_folder()
    text = (folder / "points.yaml").read_text()
    reference = best_of(lambda: yaml.load(text, Loader=LOADER))
    quiet = io.StringIO()

    def check() -> None:
        with contextlib.redirect_stdout(quiet), contextlib.redirect_stderr(quiet):
            code = cli_main(["check", str(folder / "prog.prg")])
        assert code == 0, quiet.getvalue()[-500:]

    def first_check() -> None:   # as in a new process: no points file parsed before
        parsed = getattr(points_module, "_PARSED", None)
        if parsed is not None:
            parsed.clear()
        check()

    t = best_of(first_check)
    print(f"check beside a {len(text) / 1e6:.2f} MB points file (26 000 points): {t:.2f} s "
          f"= {t / reference:.2f} x yaml.load ({reference:.2f} s, {LOADER.__name__})")
    t = best_of(check)
    print(f"  ... checked again in the same process (file unchanged): {t:.2f} s = {t / reference:.2f} x yaml.load")


def one_long_line() -> None:
    robot = load_robot()
    for label, line in (("'''... (a legal comment)", "'" * 1_000_000),
                        ("####... (one refused run)", "#" * 1_000_000),
                        ("# # # ... (500 000 refused runs)", "# " * 500_000)):
        text = line + "\nHOME\n"
        reference = best_of(text.splitlines)

        def check(text: str = text) -> None:
            try:
                Interpreter(robot).check_program(text, "long.prg")
            except ProgramError as error:
                str(error)

        t = best_of(check, repeat=2)
        print(f"1 MB line {label:<34}: {t:.3f} s = {t / reference:,.0f} x str.splitlines() ({reference * 1e3:.2f} ms)")


def diagnostics_at_the_end() -> None:
    lines = ["A = 1 + 2 * 3 ' some words to make the line longer"] * 20_000 + ["GOO P1"] * 60
    text = "\n".join(lines) + "\n"
    reference = best_of(text.splitlines)
    try:
        Interpreter(load_robot()).check_program(text, "end.prg")
    except ProgramError as caught:
        error = caught
    t = best_of(lambda: ProgramError(error.diagnostics, text))   # formatting its message
    print(f"the message of {len(error.diagnostics)} diagnostics at the end of {len(text) / 1e6:.2f} MB, "
          f"{len(lines)} lines: {t * 1e3:.1f} ms = {t / reference:,.1f} x str.splitlines() ({reference * 1e3:.2f} ms)")


def main() -> None:
    check_big_points()
    one_long_line()
    diagnostics_at_the_end()


if __name__ == "__main__":
    main()
