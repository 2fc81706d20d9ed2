"""``scara-tui render``: options, colour, and located errors with exit code 2."""

from __future__ import annotations

from pathlib import Path

import pytest

from scara_tui.cli import exitcodes
from scara_tui.cli.main import main

GOLDEN = Path(__file__).parent / "golden"


def test_prints_the_golden_frame_through_the_entry_point(capsys, monkeypatch):
    monkeypatch.delenv("NO_COLOR", raising=False)
    assert main(["render", "--view", "top", "--pose", "400,-250,150,30", "--ascii"]) == exitcodes.OK
    out = capsys.readouterr().out
    assert "\x1b[" not in out            # stdout is not a terminal here: plain text
    assert out == (GOLDEN / "pose_top_ascii.txt").read_text(encoding="utf-8")


def test_colour_on_request_and_plain_text_otherwise(capsys):
    assert main(["render", "--size", "40x12", "--color"]) == exitcodes.OK
    coloured = capsys.readouterr().out
    assert "\x1b[97m" in coloured and "\x1b[0m" in coloured          # the robot layer's colour
    assert main(["render", "--size", "40x12", "--no-color"]) == exitcodes.OK
    plain = capsys.readouterr().out
    import re
    assert re.sub(r"\x1b\[[0-9;]*m", "", coloured) == plain


def test_size_joint_values_and_no_workcell(capsys):
    assert main(["render", "--size", "33x7", "--q=-30,45,100,0", "--workcell", "none", "--no-grid"]) == 0
    lines = capsys.readouterr().out.rstrip("\n").split("\n")
    assert len(lines) == 7 and {len(s) for s in lines} == {33}


@pytest.mark.parametrize("argv, words", [
    (["--size", "80by24"], "--size must look like 80x24"),
    (["--size", "0x10"], "1..1000"),
    (["--q", "1,2,3"], "--q expects 4"),
    (["--q", "1,2,x,4"], "--q expects 4 numbers"),
    (["--pose", "900,0,100,0"], "beyond the outer reach"),
    (["--D", "0"], "--D must be within [0.05, 200], got 0"),
    (["--D", "1e308"], "--D must be within [0.05, 200], got 1e+308"),
    (["--rho", "-5"], "--rho must be within [50, 100000] mm, got -5"),
    (["--phi", "95"], "--phi must be within [-90, 90] degrees"),
    (["--theta", "1e308"], "--theta must be within [-3600, 3600] degrees"),
    (["--highlight", "gripper"], "no part called 'gripper'"),
    (["--workcell", "/no/such/cell.yaml"], "file not found"),
    (["--robot", "/no/such/robot.yaml"], "file not found"),
    (["--cell-aspect", "0"], "--cell-aspect"),
])
def test_mistakes_exit_2_with_a_message_and_no_traceback(argv, words, capsys):
    assert main(["render", *argv]) == exitcodes.PROGRAM_ERROR
    captured = capsys.readouterr()
    assert words in captured.err and "Traceback" not in captured.err and "Warning" not in captured.err
    assert captured.out == ""


def test_joints_outside_their_limits_are_drawn_with_a_note(capsys):
    assert main(["render", "--size", "20x6", "--q", "0,170,300,0"]) == exitcodes.OK
    err = capsys.readouterr().err
    assert "θ2 = 170° is outside its limits -145..145°" in err
    assert "d3 = 300 mm is outside its limits 0..250 mm" in err
