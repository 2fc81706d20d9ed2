"""The real scara-tui in a real terminal (tmux, 80 x 24): menu, VIEW, TEACH, EDIT, PROGRAM,
EVALUATE, quit, and the files it left on disk."""

from __future__ import annotations

import pytest
from e2e_flow import make_workspace, menu, open_editor_at_the_end, whole_flow
from e2e_terminal import Tmux, app_command


@pytest.fixture
def workspace(tmp_path):
    return make_workspace(tmp_path)


def test_the_whole_flow_in_tmux_at_80x24(workspace):
    term = Tmux(app_command(workspace))
    try:
        whole_flow(term, workspace)
    finally:
        term.kill()


def test_quitting_with_unsaved_edits_asks_and_the_file_stays_as_saved(workspace):
    before = (workspace / "demo.prg").read_text()
    term = Tmux(app_command(workspace))
    try:
        menu(term)
        open_editor_at_the_end(term)
        term.type("UNSAVED ")
        term.wait_for("modified")
        term.keys("F10")
        term.wait_for("Unsaved changes", what="the quit guard")
        term.keys("n")                                   # stay
        term.wait_for("UNSAVED")
        term.keys("F10")
        term.wait_for("Unsaved changes")
        term.keys("y")                                   # quit without saving
        assert term.exit_code() == 0
    finally:
        term.kill()
    assert (workspace / "demo.prg").read_text() == before


def test_killed_mid_edit_the_work_comes_back_on_restart(workspace, tmp_path):
    """SIGTERM: the recovery is written at once and the app exits restoring the terminal;
    SIGKILL (a crash): the last autosave (every 2 s while dirty) survives."""
    import signal

    from e2e_terminal import kill, read_pid, wait_for_file_text, wait_gone

    saved = (workspace / "demo.prg").read_text()
    for sig, text in ((signal.SIGTERM, "DELAY 0.1 ' before SIGTERM"), (signal.SIGKILL, "DELAY 0.2 ' before SIGKILL")):
        pid_file = tmp_path / f"app-{sig}.pid"
        command = ["sh", "-c", f"echo $$ > {pid_file}; exec " + " ".join(app_command(workspace))]
        term = Tmux(command)
        try:
            menu(term)
            term.keys("F7")
            if "recovered" in term.wait_for(lambda s: "recovered" in s or "Ln 1," in s):
                term.keys("n")                              # drop the previous round's recovery
            open_editor_at_the_end(term)
            term.type(text)
            term.wait_for("modified")
            if sig == signal.SIGKILL:                       # the autosave (every 2 s) has it
                assert wait_for_file_text(workspace / ".scara-recovery", text), "no autosave"
            pid = read_pid(pid_file)
            kill(pid, sig)
            assert wait_gone(pid)
            code = term.exit_code()
            assert code == (143 if sig == signal.SIGTERM else 128 + signal.SIGKILL)  # sh: 128 + signal
            if sig == signal.SIGTERM:
                assert "\x1b" not in term.screen()          # terminal restored: a plain prompt line
        finally:
            term.kill()
        assert (workspace / "demo.prg").read_text() == saved

        term = Tmux(app_command(workspace))
        try:
            menu(term)
            term.keys("F7")
            term.wait_for("Restore the recovered text?", what="the recovery offer")
            term.keys("y")
            term.wait_for(text, what="the recovered line")
            term.keys("F10")
            term.wait_for("Unsaved changes")
            term.keys("y")                                  # quit without saving: still recoverable
            assert term.exit_code() == 0
        finally:
            term.kill()


def test_escape_sequences_in_files_do_not_drive_the_terminal(workspace):
    hostile = "\x1b]2;PWNED\x07\x1b]0;PWNED\x1b\\\x1b[2J"
    (workspace / "demo.prg").write_text(f"' {hostile}comment\nGO P1\nPRINT \"{hostile}done\"\nHOME\n",
                                        encoding="utf-8")
    (workspace / f"x{hostile[:6]}.prg").write_text("HOME\n", encoding="utf-8")
    term = Tmux(app_command(workspace))
    try:
        menu(term)
        before = term.title()
        term.keys("F7")                                  # EDIT shows the line
        term.wait_for("comment", what="the program in EDIT")
        term.keys("F6")                                  # FILES lists the name
        term.wait_for("demo.prg", what="FILES")
        term.keys("F4", "r")                             # PROGRAM runs it and logs the PRINT
        term.wait_for("done", what="the PRINT in PROGRAM's log")
        assert "PWNED" not in term.title() and term.title() == before
        assert "MAIN MENU" not in term.screen() and "done" in term.screen()   # nothing cleared it
    finally:
        term.kill()
