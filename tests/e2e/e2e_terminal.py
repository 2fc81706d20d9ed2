"""Driving a real terminal for the end-to-end tests: tmux (send-keys, capture-pane) and a
throwaway OpenSSH server on a loopback port. Not a test module."""

from __future__ import annotations

import os
import re
import shlex
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import pytest

from scara_tui.workspace.recovery import process_running

#: How long to wait for something to appear on the screen (s).
SCREEN_TIMEOUT = 20.0
EXIT_MARK = "[scara-tui e2e: command exited "

UTF8_ENV = {"LANG": "C.UTF-8", "LC_ALL": "C.UTF-8"}


def require_tool(name: str, *candidates: str) -> str:
    """The path of a tool, or skip the test saying why."""
    for candidate in (name, *candidates):
        found = shutil.which(candidate) or (candidate if os.path.isabs(candidate) and os.access(candidate, os.X_OK) else None)
        if found:
            return found
    pytest.skip(f"{name} is not installed (.ci/run installs it with apt-get: tmux, openssh-server, "
                f"openssh-client); this end-to-end test needs it")


def app_command(workspace: Path) -> list[str]:
    """The real application on ``workspace``, run by this test's interpreter."""
    return [sys.executable, "-m", "scara_tui", str(workspace)]


class Tmux:
    """One tmux session on a private server socket, 80 x 24 by default.

    Parameters
    ----------
    command : list of str
        What runs in the pane; when it ends the pane prints ``EXIT_MARK<code>]`` and stays.
    """

    def __init__(self, command: list[str], width: int = 80, height: int = 24,
                 env: dict[str, str] | None = None) -> None:
        self.tmux = require_tool("tmux")
        self._socket_folder = tempfile.mkdtemp(prefix="scara-e2e-")   # short: sockets have a length limit
        self.socket = os.path.join(self._socket_folder, "tmux")
        self.name = "e2e"
        self.env = {**os.environ, **UTF8_ENV, **(env or {})}
        self.env.pop("TMUX", None)
        # After the command (even one killed with the terminal still in the application's
        # alternate screen), restore the normal screen and line wrap, then print the status.
        shell_line = (f"{shlex.join(command)}; code=$?; printf '\\033[?1049l\\033[?7h\\033[0m\\n'; "
                      f"echo \"{EXIT_MARK}$code]\"; sleep 3600")
        self._run("new-session", "-d", "-s", self.name, "-x", str(width), "-y", str(height),
                  "sh", "-c", shell_line)
        self._run("set-option", "-t", self.name, "status", "off")

    def _run(self, *args: str, check: bool = True) -> subprocess.CompletedProcess:
        return subprocess.run([self.tmux, "-u", "-S", self.socket, *args], env=self.env, check=check,
                              capture_output=True, text=True, timeout=30)

    def keys(self, *keys: str) -> None:
        """Press keys by tmux name (``F2``, ``C-s``, ``Enter``, ``Escape``, ``Down``...)."""
        for key in keys:
            self._run("send-keys", "-t", self.name, key)

    def type(self, text: str) -> None:
        """Type literal text."""
        self._run("send-keys", "-t", self.name, "-l", text)

    def title(self) -> str:
        """The pane's title (what an escape sequence from the program could set)."""
        return self._run("display-message", "-p", "-t", self.name, "#{pane_title}").stdout.strip()

    def screen(self) -> str:
        """The pane's text now."""
        return self._run("capture-pane", "-p", "-t", self.name).stdout

    def wait_for(self, expected: str | re.Pattern[str] | Callable[[str], bool],
                 timeout: float = SCREEN_TIMEOUT, what: str | None = None) -> str:
        """Poll the screen until ``expected`` (text, regex or predicate) shows; returns the screen.

        Fails the test with the last screen when it does not show within ``timeout`` seconds.
        """
        if isinstance(expected, str):
            test = lambda screen: expected in screen  # noqa: E731
        elif isinstance(expected, re.Pattern):
            test = lambda screen: expected.search(screen) is not None  # noqa: E731
        else:
            test = expected
        deadline = time.monotonic() + timeout
        screen = ""
        while time.monotonic() < deadline:
            screen = self.screen()
            if test(screen):
                return screen
            time.sleep(0.1)
        pytest.fail(f"waited {timeout:.0f} s for {what or expected!r}; the screen shows:\n{screen}")

    def exit_code(self, timeout: float = SCREEN_TIMEOUT) -> int:
        """Wait for the pane's command to end; its exit status."""
        screen = self.wait_for(EXIT_MARK, timeout, "the command to end")
        return int(screen.split(EXIT_MARK, 1)[1].split("]", 1)[0])

    def kill(self) -> None:
        """End this test's tmux server (and what runs in it) and remove its socket."""
        self._run("kill-server", check=False)
        shutil.rmtree(self._socket_folder, ignore_errors=True)


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


class SshServer:
    """An OpenSSH server on 127.0.0.1 with a throwaway host key that lets this user in with a
    throwaway key; everything lives in ``folder``."""

    def __init__(self, folder: Path) -> None:
        self.sshd = require_tool("sshd", "/usr/sbin/sshd")
        self.ssh = require_tool("ssh")
        keygen = require_tool("ssh-keygen")
        self.folder = folder
        folder.mkdir(parents=True, exist_ok=True)
        self.host_key = folder / "host_ed25519"
        self.user_key = folder / "user_ed25519"
        for key in (self.host_key, self.user_key):
            subprocess.run([keygen, "-q", "-t", "ed25519", "-N", "", "-f", str(key)], check=True,
                           capture_output=True, timeout=30)
        (folder / "authorized_keys").write_text(Path(f"{self.user_key}.pub").read_text())
        self.user = _user_name()
        self.log = folder / "sshd.log"
        _privilege_separation_folder()
        # The port is picked free, then bound by sshd: something else may take it in between.
        # sshd then stops at once saying so, and it starts again on another port.
        for _attempt in range(5):
            self.port = free_port()
            self.process = self._start()
            if self._wait_until_listening():
                return
        pytest.fail(f"sshd found no free port in 5 attempts: {self.log.read_text()[-2000:]}")

    def _start(self) -> subprocess.Popen:
        config = self.folder / "sshd_config"
        config.write_text("\n".join([
            f"Port {self.port}", "ListenAddress 127.0.0.1", f"HostKey {self.host_key}",
            f"PidFile {self.folder / 'sshd.pid'}", f"AuthorizedKeysFile {self.folder / 'authorized_keys'}",
            "StrictModes no", "UsePAM no", "PubkeyAuthentication yes", "PasswordAuthentication no",
            "KbdInteractiveAuthentication no", "PermitRootLogin yes", "PrintMotd no", "PrintLastLog no",
            "AcceptEnv LANG LC_*", "ClientAliveInterval 0", "LogLevel VERBOSE", "",
        ]))
        with open(self.log, "w") as log:
            return subprocess.Popen([self.sshd, "-D", "-e", "-f", str(config)],
                                    stdout=subprocess.DEVNULL, stderr=log)

    def _wait_until_listening(self, timeout: float = 30.0) -> bool:
        """True once this sshd says it listens on its port (its own log, so another program
        on the port cannot pass for it); False when it stopped because the port was taken."""
        listening = f"Server listening on 127.0.0.1 port {self.port}"
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            log = self.log.read_text(errors="replace")
            if listening in log:
                return True
            if self.process.poll() is not None:
                log = self.log.read_text(errors="replace")
                if "Address already in use" in log:
                    return False
                pytest.fail(f"sshd stopped at once: {log[-2000:]}")
            time.sleep(0.05)
        pytest.fail(f"sshd did not listen on port {self.port} in {timeout:.0f} s: "
                    f"{self.log.read_text()[-2000:]}")

    def client_command(self, remote: list[str], pid_file: Path) -> list[str]:
        """``ssh -t`` running ``remote`` on this server; the client's pid is written to ``pid_file``."""
        ssh = [self.ssh, "-t", "-F", "/dev/null", "-i", str(self.user_key), "-p", str(self.port),
               "-o", "StrictHostKeyChecking=no", "-o", "UserKnownHostsFile=/dev/null",
               "-o", "IdentitiesOnly=yes", "-o", "BatchMode=yes", "-o", "LogLevel=ERROR",
               "-o", "ServerAliveInterval=0", f"{self.user}@127.0.0.1", shlex.join(remote)]
        return ["sh", "-c", f"echo $$ > {shlex.quote(str(pid_file))}; exec {shlex.join(ssh)}"]

    def stop(self) -> None:
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(timeout=10)


def _user_name() -> str:
    import pwd

    return pwd.getpwuid(os.getuid()).pw_name


def _privilege_separation_folder() -> None:
    """sshd (as root) refuses to start without its privilege separation folder /run/sshd,
    which the distribution's service unit normally creates; make it when it is missing."""
    folder = Path("/run/sshd")
    if os.getuid() != 0 or folder.is_dir():
        return
    try:
        folder.mkdir(mode=0o755, parents=True)
    except OSError as exc:
        pytest.skip(f"sshd needs {folder} and it cannot be created: {exc.strerror}")


def remote_app_command(workspace: Path, pid_file: Path) -> list[str]:
    """What the SSH session runs: the app with the environment it needs, its pid recorded."""
    python = sys.executable
    path = f"{Path(python).parent}:/usr/local/bin:/usr/bin:/bin"
    inner = (f"echo $$ > {shlex.quote(str(pid_file))}; cd {shlex.quote(str(workspace))}; "
             f"exec env PATH={shlex.quote(path)} LANG=C.UTF-8 LC_ALL=C.UTF-8 "
             f"TERM=\"${{TERM:-xterm-256color}}\" "
             f"{shlex.join([python, '-m', 'scara_tui', str(workspace)])}")
    return ["sh", "-c", inner]


def wait_gone(pid: int, timeout: float = SCREEN_TIMEOUT) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if not process_running(pid):
            return True
        time.sleep(0.1)
    return False


def wait_for_file_text(folder: Path, text: str, timeout: float = SCREEN_TIMEOUT) -> bool:
    """Wait until a file in ``folder`` contains ``text`` (an autosave, a recovery record)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        for path in folder.glob("*") if folder.is_dir() else ():
            try:
                if text in path.read_text(errors="replace"):
                    return True
            except OSError:
                pass
        time.sleep(0.05)
    return False


def read_pid(path: Path, timeout: float = SCREEN_TIMEOUT) -> int:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            text = path.read_text().strip()
        except OSError:
            text = ""
        if text:
            return int(text)
        time.sleep(0.05)
    pytest.fail(f"no pid written to {path}")


def drop_connection(term: Tmux, client_pid_file: Path, app_pid_file: Path) -> None:
    """Kill the ssh client unannounced (the connection drops); see the client gone from
    ``term`` and the remote application (its pid in ``app_pid_file``) end with it."""
    client, app = read_pid(client_pid_file), read_pid(app_pid_file)
    kill(client)
    term.wait_for(re.compile(r"command exited \d+"), what="the ssh client to be gone")
    if not wait_gone(app):
        pytest.fail("the remote application kept running after its connection dropped")


def kill(pid: int, sig: int = signal.SIGKILL) -> None:
    try:
        os.kill(pid, sig)
    except ProcessLookupError:
        pass
