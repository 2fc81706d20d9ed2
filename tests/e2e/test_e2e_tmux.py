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
