"""A connection dropped in the middle of teaching: the taught point, never saved, is offered
back when the user connects again (an OpenSSH server on a loopback port, ``ssh -t`` inside an
80 x 24 tmux, the client killed unannounced)."""

from __future__ import annotations

import json
import re

from e2e_flow import menu, press_until, record_point
from e2e_terminal import drop_connection, wait_for_file_text
from test_e2e_ssh import connect, server, workspace  # noqa: F401 - the fixtures are used by name

from scara_tui.teaching.points_file import points_from_json

LOST_POINT = "DROPPED"


def test_a_dropped_connection_mid_teach_offers_the_point_back(server, workspace, tmp_path):  # noqa: F811
    points_before = (workspace / "points.yaml").read_text()
    recovery_folder = workspace / ".scara-recovery"
    term, client_pid_file, app_pid_file = connect(server, workspace, tmp_path, "teach-drop")
    try:
        menu(term)
        term.keys("F3")
        term.wait_for(re.compile(r"θ1\s+-?\d+\.\d°"), what="the TEACH readout")
        press_until(term, "q", re.compile(r"θ1\+ 1°"), "a jog of θ1")
        record_point(term, LOST_POINT)
        term.wait_for("points.yaml *", what="the unsaved mark")
        term.keys("C-z")                                  # undo and redo over a real terminal
        term.wait_for(f"Undid record {LOST_POINT}", what="the record undone")
        term.keys("C-y")
        term.wait_for(f"Redid record {LOST_POINT}", what="the record redone")
        assert wait_for_file_text(recovery_folder, LOST_POINT), "no recovery file names the point"
        drop_connection(term, client_pid_file, app_pid_file)     # unannounced
    finally:
        term.kill()

    assert (workspace / "points.yaml").read_text() == points_before      # never saved
    (record_file,) = recovery_folder.glob("*.points-recovery")
    record = json.loads(record_file.read_text())
    assert record["file"].startswith("points.yaml@") and LOST_POINT in points_from_json(record["text"])

    term, _client, _app = connect(server, workspace, tmp_path, "teach-back")
    try:
        term.wait_for("Restore the recovered points?", what="the recovery offer on start")
        term.wait_for(f"new: {LOST_POINT}", what="the offer naming the point")
        term.keys("y")                                    # restore
        term.wait_for(re.compile(r"Restored \d+ recovered points"), what="the points restored")
        term.wait_for(re.compile(rf"│{LOST_POINT}\s"), what="the point in TEACH's list")
        term.wait_for("points.yaml *")
        term.keys("C-s")
        term.wait_for(re.compile(r"Saved \d+ points to points\.yaml"), what="the points saved")
        term.keys("F10")
        assert term.exit_code() == 0
    finally:
        term.kill()
    assert re.search(rf"^\s+{LOST_POINT}: \{{x: ", (workspace / "points.yaml").read_text(), re.MULTILINE)
    assert not recovery_folder.exists()
