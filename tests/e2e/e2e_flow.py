"""The user's walk through the application, shared by the tmux and the SSH end-to-end tests.
Not a test module."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest
from e2e_terminal import Tmux

POINT = "E2E"
PROGRAM_LINE = f"GO {POINT}"


def make_workspace(parent: Path) -> Path:
    """A fresh copy of the repository's example workspace (programs/)."""
    source = Path(__file__).resolve().parents[2] / "programs"
    target = parent / "workspace"
    shutil.copytree(source, target)
    return target


def clear_field(term: Tmux) -> None:
    """Empty the focused one-line input (Home, then delete to the end)."""
    term.keys("Home", "C-k")


def press_until(term: Tmux, key: str, expected: re.Pattern[str], what: str, attempts: int = 5) -> str:
    """Press ``key`` until ``expected`` shows (the screen may still be settling after a switch)."""
    for _ in range(attempts - 1):
        term.keys(key)
        try:
            return term.wait_for(expected, timeout=2.0, what=what)
        except pytest.fail.Exception:
            continue
    term.keys(key)
    return term.wait_for(expected, what=what)


def fill_prompt(term: Tmux, text: str, attempts: int = 5) -> None:
    """Replace the text of the focused prompt field with ``text`` and see it there."""
    shown = re.compile(rf"▊\s+{re.escape(text)}\s+▎")
    for attempt in range(attempts):
        clear_field(term)
        term.type(text)
        try:
            term.wait_for(shown, timeout=2.0 if attempt < attempts - 1 else 10.0, what=f"{text!r} in the field")
            return
        except pytest.fail.Exception:
            if attempt == attempts - 1:
                raise


def menu(term: Tmux) -> None:
    term.wait_for("MAIN MENU", what="the main menu")


def view_camera_change(term: Tmux) -> None:
    term.keys("F2")
    term.wait_for("perspective", what="the VIEW screen")
    press_until(term, "t", re.compile(r"φ\s+90\.0"), "the top view (φ 90°)")
    term.wait_for("orthographic")


def record_point(term: Tmux, name: str) -> None:
    """In TEACH: p, the pose recorded as ``name`` (typed into the prompt), and the message it was."""
    term.keys("p")
    term.wait_for("Record the current pose as point", what="the record prompt")
    fill_prompt(term, name)
    term.keys("Enter")
    term.wait_for(f"Recorded {name}", what="the recorded point")


def teach_jog_and_record(term: Tmux) -> None:
    term.keys("F3")
    term.wait_for(re.compile(r"θ1\s+0\.0°"), what="the TEACH readout at home")
    press_until(term, "q", re.compile(r"θ1\s+[1-9]\.0°"), "θ1 jogged by 1° steps")
    record_point(term, POINT)
    term.keys("C-s")
    term.wait_for(re.compile(r"Saved \d+ points to points\.yaml"), what="the points saved")


def open_editor_at_the_end(term: Tmux) -> None:
    """EDIT on demo.prg with the cursor on its last (empty) line, ready for typing."""
    term.keys("F7")
    term.wait_for(re.compile(r"demo\.prg\s+\|\s+Ln \d+, Col \d+"), what="the editor on demo.prg")
    press_until(term, "C-End", re.compile(r"demo\.prg\s+\|\s+Ln (?!1,)\d+, Col 1\b"),
                "the cursor at the end")


def edit_program_and_save(term: Tmux) -> None:
    open_editor_at_the_end(term)
    term.type(PROGRAM_LINE)
    term.keys("Enter")
    term.wait_for(PROGRAM_LINE)
    term.wait_for("modified")
    term.keys("C-s")
    term.wait_for("Saved demo.prg", what="the program saved")


def program_run_and_play(term: Tmux) -> None:
    term.keys("F4")
    term.wait_for(PROGRAM_LINE, what="the PROGRAM listing with the new line")
    press_until(term, "r", re.compile(r"run demo\.prg|stored as "), "the run started")
    term.wait_for(re.compile(r"stored as demo\.prg #\d"), timeout=60, what="the run stored")
    term.keys("End")                                           # playback to the end ...
    term.wait_for(re.compile(r"(\d+\.\d\d)/\1s"), what="playback at the end")
    term.keys("Home", "space")                                 # ... then play from the start
    term.wait_for(re.compile(r"▶\s+[1-9]\d*\.\d\d/\d+\.\d\ds"), what="playback running")


def evaluate_plots(term: Tmux) -> None:
    term.keys("F5")
    term.wait_for("θ1 position [deg]", what="the joint plot")
    term.wait_for("t [s]")
    press_until(term, "w", re.compile("path from above"), "the world plots")
    term.wait_for("path deviation [mm]")


def quit_app(term: Tmux) -> None:
    term.keys("F10")
    assert term.exit_code() == 0


def check_files(workspace: Path) -> None:
    program = (workspace / "demo.prg").read_text()
    assert program.rstrip("\n").endswith(PROGRAM_LINE)
    points = (workspace / "points.yaml").read_text()
    assert re.search(rf"^\s+{POINT}: \{{x: .*hand: right", points, re.MULTILINE)
    assert not (workspace / ".scara-recovery").exists()       # every edit was saved cleanly


def whole_flow(term: Tmux, workspace: Path) -> None:
    menu(term)
    view_camera_change(term)
    teach_jog_and_record(term)
    edit_program_and_save(term)
    program_run_and_play(term)
    evaluate_plots(term)
    quit_app(term)
    check_files(workspace)
