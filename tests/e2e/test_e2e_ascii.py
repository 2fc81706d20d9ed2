"""A pure-ASCII interface in a real terminal (tmux, 80 x 24): with ``--ascii``, and on the
Linux console or a VT100 (``TERM=linux``, ``TERM=vt100``) without it, every cell of every
screen is printable ASCII (32-126), Textual's own chrome included (borders, scrollbars, the
footer, the header icon, toasts, the command palette)."""

from __future__ import annotations

import re

import pytest
from e2e_flow import make_workspace, menu, press_until
from e2e_terminal import SCREEN_TIMEOUT, Tmux, app_command


@pytest.fixture
def workspace(tmp_path):
    return make_workspace(tmp_path)


def not_ascii(screen: str) -> list[str]:
    """Each cell of ``screen`` that is not printable ASCII, as 'row:col U+XXXX'."""
    found = []
    for row, line in enumerate(screen.split("\n")):
        for col, char in enumerate(line):
            if not " " <= char <= "~":
                found.append(f"{row}:{col} U+{ord(char):04X} {char!r}")
    return found


def assert_ascii(term: Tmux, where: str) -> str:
    screen = term.screen()
    bad = not_ascii(screen)
    assert not bad, f"{where}: {len(bad)} cells are not printable ASCII ({', '.join(bad[:12])}):\n{screen}"
    return screen


def visit(term: Tmux, key: str, where: str, shows, what: str, timeout: float = SCREEN_TIMEOUT) -> None:
    """Press ``key``, wait until ``shows`` (text or regex) is on the screen, check it is ASCII."""
    term.keys(key)
    term.wait_for(shows, timeout=timeout, what=what)
    assert_ascii(term, where)


def walk_every_screen(term: Tmux) -> None:
    """Menu, VIEW (one and four views), TEACH, PROGRAM (a run, playing), EVALUATE (joints, world,
    summary, an export's toast), FILES, EDIT and the command palette: each screen checked."""
    menu(term)
    assert_ascii(term, "the menu")
    visit(term, "F2", "VIEW", "perspective", what="the VIEW screen")
    press_until(term, "v", re.compile(r"TOP.*FRONT", re.S), "the four views")
    assert_ascii(term, "VIEW, four views")
    visit(term, "F3", "TEACH", re.compile(r"t1\s+0\.0"), what="the TEACH readout at home, t1 for theta1")
    term.keys("F4")
    term.wait_for("GO", what="the PROGRAM listing")
    press_until(term, "r", re.compile(r"run demo\.prg"), "the run started")
    term.wait_for(re.compile(r"stored as .*#\d"), timeout=90, what="the run stored")
    assert_ascii(term, "PROGRAM, a run stored")
    visit(term, "End", "PROGRAM, the timeline at the end", re.compile(r"(\d+\.\d\d)/\1s"), what="playback at the end")
    visit(term, "F5", "EVALUATE, joints", "theta1 position [deg]", what="the joint plot")
    press_until(term, "w", re.compile("path from above"), "the world plots")
    assert_ascii(term, "EVALUATE, world")
    press_until(term, "s", re.compile("cycle time", re.I), "the summary")
    assert_ascii(term, "EVALUATE, summary")
    visit(term, "x", "EVALUATE, a toast", "Exported", timeout=60, what="the export's toast")
    visit(term, "F6", "FILES", "demo.prg", what="FILES")
    visit(term, "F7", "EDIT", re.compile(r"Ln \d+, Col \d+"), what="EDIT")
    visit(term, "C-p", "the command palette", "Search for commands", what="the command palette")
    term.keys("Escape")


@pytest.mark.parametrize("how", ["--ascii", "TERM=linux", "TERM=vt100"])
def test_every_screen_is_printable_ascii(workspace, how):
    if how == "--ascii":
        command = [*app_command(workspace), "--ascii"]
    else:
        command = ["env", how, *app_command(workspace)]
    term = Tmux(command)
    try:
        walk_every_screen(term)
        term.keys("F10")
        assert term.exit_code() == 0
    finally:
        term.kill()


def test_without_ascii_a_utf8_terminal_keeps_its_drawing(workspace):
    """The check above can fail: on a UTF-8 xterm the same screens hold box drawing and Braille."""
    term = Tmux(["env", "TERM=xterm-256color", *app_command(workspace)])
    try:
        menu(term)
        term.keys("F2")
        screen = term.wait_for("perspective", what="the VIEW screen")
        assert not_ascii(screen)
        term.keys("F10")
        assert term.exit_code() == 0
    finally:
        term.kill()
