"""The same walk through scara-tui over a real SSH connection (an OpenSSH server on a loopback
port with throwaway keys, ``ssh -t`` inside tmux), then a connection dropped in the middle of
an edit and the recovery offered when the user comes back."""

from __future__ import annotations

import json

import pytest
from e2e_flow import make_workspace, menu, open_editor_at_the_end, whole_flow
from e2e_terminal import SshServer, Tmux, drop_connection, remote_app_command

LOST_TEXT = "DELAY 0.25  ' typed just before the connection dropped"


@pytest.fixture
def server(tmp_path):
    ssh_server = SshServer(tmp_path / "sshd")
    yield ssh_server
    ssh_server.stop()


@pytest.fixture
def workspace(tmp_path):
    return make_workspace(tmp_path)


def connect(server: SshServer, workspace, tmp_path, name: str) -> tuple[Tmux, object, object]:
    """``ssh -t`` to the app in a fresh 80 x 24 tmux; returns (terminal, client pid file, app pid file)."""
    client_pid = tmp_path / f"{name}.ssh.pid"
    app_pid = tmp_path / f"{name}.app.pid"
    term = Tmux(server.client_command(remote_app_command(workspace, app_pid), client_pid))
    return term, client_pid, app_pid


def test_the_whole_flow_over_ssh(server, workspace, tmp_path):
    term, _client, _app = connect(server, workspace, tmp_path, "flow")
    try:
        whole_flow(term, workspace)
        assert term.exit_code() == 0                      # ssh passes the app's status on
    finally:
        term.kill()


def test_a_dropped_connection_mid_edit_is_recovered(server, workspace, tmp_path):
    saved = (workspace / "demo.prg").read_text()
    term, client_pid_file, app_pid_file = connect(server, workspace, tmp_path, "drop")
    try:
        menu(term)
        open_editor_at_the_end(term)
        term.type(LOST_TEXT)
        term.wait_for(LOST_TEXT, what="the typed line on the remote screen")
        term.wait_for("modified")
        drop_connection(term, client_pid_file, app_pid_file)     # unannounced
    finally:
        term.kill()

    assert (workspace / "demo.prg").read_text() == saved         # nothing half-written
    recovery_files = list((workspace / ".scara-recovery").glob("*.recovery"))
    assert len(recovery_files) == 1
    record = json.loads(recovery_files[0].read_text())
    assert record["file"] == "demo.prg" and LOST_TEXT in record["text"]

    term, _client, _app = connect(server, workspace, tmp_path, "back")
    try:
        menu(term)
        term.keys("F7")
        term.wait_for("Restore the recovered text?", what="the recovery offer")
        term.wait_for("Unsaved changes to demo.prg")
        term.keys("y")                                    # restore
        term.wait_for(LOST_TEXT, what="the recovered text in the editor")
        term.wait_for("modified")
        term.keys("C-s")
        term.wait_for("Saved demo.prg")
        term.keys("F10")
        assert term.exit_code() == 0
    finally:
        term.kill()
    assert LOST_TEXT in (workspace / "demo.prg").read_text()
    assert not (workspace / ".scara-recovery").exists()
