"""``scara-tui check`` / ``run`` read only regular files, and only up to a bound: a device,
a FIFO or a folder given as the program, the points or the robot file is refused with a
plain message (exit 2) instead of eating memory or waiting forever."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from scara_tui.cli import exitcodes
from scara_tui.language.diagnostics import ProgramError
from scara_tui.runs.inputs import MAX_PROGRAM_BYTES, read_program

ROOT = Path(__file__).resolve().parents[2]
needs_fifo = pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs on this system")
needs_dev_zero = pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero")


def scara(*args, cwd=None):
    """The command in a child process: a hang ends in TimeoutExpired, a memory blow-up in
    the address-space limit, neither takes the test run down."""
    prelude = ("import resource, sys; "
               "resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30)); "
               "from scara_tui.cli.main import main; sys.exit(main(sys.argv[1:]))")
    proc = subprocess.run([sys.executable, "-c", prelude, *map(str, args)], capture_output=True,
                          text=True, timeout=60, cwd=cwd, env=dict(os.environ, NO_COLOR="1"))
    return proc.returncode, proc.stdout, proc.stderr


@needs_dev_zero
@pytest.mark.parametrize("command", ["check", "run"])
def test_a_device_as_the_program_is_refused(command):
    code, _, err = scara(command, "/dev/zero")
    assert code == exitcodes.PROGRAM_ERROR, err
    assert "/dev/zero" in err and "is not a regular file" in err and "internal error" not in err


@needs_fifo
def test_a_fifo_as_the_program_is_refused_without_waiting_for_a_writer(tmp_path):
    fifo = tmp_path / "prog.prg"
    os.mkfifo(fifo)
    code, _, err = scara("check", fifo)
    assert code == exitcodes.PROGRAM_ERROR and "is not a regular file" in err


@needs_dev_zero
def test_a_device_as_the_points_or_robot_file_is_refused(tmp_path):
    program = tmp_path / "p.prg"
    program.write_text("HOME\n")
    for option in ("--points", "--robot"):
        code, _, err = scara("check", program, option, "/dev/zero")
        assert code == exitcodes.PROGRAM_ERROR, (option, err)
        assert "/dev/zero" in err and "is not a regular file" in err


@needs_fifo
def test_a_fifo_named_by_a_points_statement_is_a_located_error(tmp_path):
    os.mkfifo(tmp_path / "cell.yaml")
    program = tmp_path / "p.prg"
    program.write_text('HOME\nPOINTS "cell.yaml"\n')
    code, _, err = scara("check", program)
    assert code == exitcodes.PROGRAM_ERROR and f"{program}:2:" in err and "is not a regular file" in err


@needs_fifo
def test_a_fifo_as_the_default_points_file_is_refused(tmp_path):
    os.mkfifo(tmp_path / "points.yaml")
    program = tmp_path / "p.prg"
    program.write_text("HOME\n")
    code, _, err = scara("check", program)
    assert code == exitcodes.PROGRAM_ERROR and "points.yaml" in err and "is not a regular file" in err


def test_a_folder_is_still_called_a_folder(tmp_path):
    with pytest.raises(ProgramError) as info:
        read_program(tmp_path, "somewhere")
    assert "is a folder" in info.value.first.message


def test_the_program_bound_is_inclusive_and_named_when_crossed(tmp_path):
    path = tmp_path / "big.prg"
    line = "' a comment line of some length to fill the file\n"
    body = line * (MAX_PROGRAM_BYTES // len(line))
    body += "'" * (MAX_PROGRAM_BYTES - len(body))
    path.write_text(body)
    assert len(read_program(path, "big.prg")) == MAX_PROGRAM_BYTES
    path.write_text(body + "'")
    with pytest.raises(ProgramError) as info:
        read_program(path, "big.prg")
    assert f"{MAX_PROGRAM_BYTES} bytes" in info.value.first.message


def test_a_symbolic_link_to_a_program_is_followed(tmp_path):
    target = tmp_path / "real.prg"
    target.write_text("HOME\n")
    link = tmp_path / "link.prg"
    link.symlink_to(target)
    assert read_program(link, "link.prg") == "HOME\n"


def test_the_documented_bounds_are_the_code_s():
    from scara_tui.language.points import MAX_POINTS_BYTES

    doc = (ROOT / "docs" / "headless.md").read_text(encoding="utf-8")
    for bound in (MAX_PROGRAM_BYTES, MAX_POINTS_BYTES):
        assert f"at most {bound:,} bytes".replace(",", " ") in doc


def test_a_utf8_error_is_located_as_the_lexer_counts_lines_and_columns(tmp_path):
    path = tmp_path / "mac.prg"
    path.write_bytes("HOME\rHOME\r\nA = 1 ' é".encode() + b"\xff\n")
    with pytest.raises(ProgramError) as info:
        read_program(path, "mac.prg")
    d = info.value.first
    assert (d.line, d.column) == (3, len("A = 1 ' é") + 1) and "UTF-8" in d.message
