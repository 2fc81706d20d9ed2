"""``scara-tui check``: parse and plan without simulating, for editors and pre-commit hooks."""

from __future__ import annotations

import io
import json
from pathlib import Path

from scara_tui.cli import exitcodes
from scara_tui.cli.main import main
from scara_tui.cli.output import Output

ROOT = Path(__file__).resolve().parents[2]
PROGRAMS = ROOT / "programs"


def check(capsys, *args):
    code = main(["check", *map(str, args)])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_every_example_checks(capsys):
    examples = sorted(PROGRAMS.glob("*.prg"))
    code, out, err = check(capsys, *examples)
    assert code == exitcodes.OK, err
    assert out.count(": ok (") == len(examples)


def test_all_syntax_errors_of_several_files(capsys, tmp_path):
    bad = tmp_path / "bad.prg"
    bad.write_text("HOME\nGO P1 +\nSPEED\nMOVEE P1\n")
    good = tmp_path / "good.prg"
    good.write_text("HOME\n")
    code, out, err = check(capsys, good, bad)
    assert code == exitcodes.PROGRAM_ERROR
    assert f"{good}: ok" in out
    assert [f"{bad}:{n}:" in err for n in (2, 3, 4)] == [True, True, True]
    assert "3 errors" in err and "did you mean MOVE?" in err


def test_planning_error_without_simulation(capsys, tmp_path):
    path = tmp_path / "p.prg"
    path.write_text("HOME\nJUMP XY(350, 0, 200, 0) LIMZ 150\n")
    code, _, err = check(capsys, path)
    assert code == exitcodes.PROGRAM_ERROR and f"{path}:2:" in err and "LIMZ" in err


def test_json_output(capsys, tmp_path):
    bad = tmp_path / "bad.prg"
    bad.write_text("GOO P1\n")
    code, out, _ = check(capsys, "--json", PROGRAMS / "demo.prg", bad)
    assert code == exitcodes.PROGRAM_ERROR
    data = json.loads(out)
    assert data["schema"] == "scara-tui/check/2" and data["ok"] is False
    demo, broken = data["programs"]
    assert demo["ok"] is True and demo["motions"] > 0 and demo["cycle_time_s"] > 0
    (diag,) = broken["diagnostics"]
    assert (diag["line"], diag["column"], diag["hint"]) == (1, 1, "did you mean GO?")


def test_points_option_and_undefined_point(capsys, tmp_path):
    points = tmp_path / "other.yaml"
    points.write_text("points:\n  A1: {x: 350, y: 0, z: 200}\n")
    program = tmp_path / "p.prg"
    program.write_text("GO A1\nGO P1\n")
    code, _, err = check(capsys, program, "--points", points)
    assert code == exitcodes.PROGRAM_ERROR and f"{program}:2:4" in err and "'P1' is not defined" in err


def test_malformed_points_file_beside_the_program(capsys, tmp_path):
    (tmp_path / "points.yaml").write_text("points:\n  P1: {x: 1, y: 2\n")
    program = tmp_path / "p.prg"
    program.write_text("HOME\n")
    code, _, err = check(capsys, program)
    assert code == exitcodes.PROGRAM_ERROR and "points.yaml" in err and "line" in err


class _Tty(io.StringIO):
    def isatty(self):
        return True


def test_colour_only_on_a_terminal_and_never_with_no_color(monkeypatch):
    monkeypatch.delenv("NO_COLOR", raising=False)
    assert Output(_Tty()).colour is True
    assert Output(io.StringIO()).colour is False
    monkeypatch.setenv("NO_COLOR", "1")
    assert Output(_Tty()).colour is False
    monkeypatch.setenv("NO_COLOR", "")
    assert Output(_Tty()).colour is True


def test_progress_bar_only_on_a_terminal():
    from scara_tui.cli.output import Progress

    tty, pipe = _Tty(), io.StringIO()
    for stream in (tty, pipe):
        bar = Progress("simulating", stream)
        for fraction in (0.0, 0.25, 0.5, 1.0):
            bar(fraction)
        bar.close()
    assert pipe.getvalue() == ""
    shown = tty.getvalue()
    assert " 25%" in shown and "100%" in shown and shown.endswith("\r")


def test_a_thousand_term_expression_is_a_located_program_error(capsys, tmp_path):
    path = tmp_path / "long.prg"
    path.write_text("HOME\nA = 1" + "+1" * 1000 + "\n")
    code, _, err = check(capsys, path)
    assert code == exitcodes.PROGRAM_ERROR, err
    assert f"{path}:2:" in err and "operands" in err and "internal error" not in err
