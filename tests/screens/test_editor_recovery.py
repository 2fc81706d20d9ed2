"""Recovery files and atomic saves: what survives a kill, a SIGHUP or a SIGTERM."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time

from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.workspace.recovery import Autosaver, RecoveryStore, text_digest


@settings(max_examples=60, deadline=None)
@given(name=st.from_regex(r"[a-z][a-z0-9_%/]{0,12}\.prg", fullmatch=True),
       text=st.text(max_size=300))
def test_store_round_trip(tmp_path_factory, name, text):
    store = RecoveryStore(tmp_path_factory.mktemp("ws"))
    store.save(name, text, text_digest("base"))
    recovery = store.load(name)
    assert recovery is not None
    assert (recovery.relative, recovery.text, recovery.base_digest) == (name, text, text_digest("base"))
    assert [r.relative for r in store.pending()] == [name]
    store.discard(name)
    assert store.load(name) is None and store.pending() == []


def test_different_files_get_different_recovery_files(tmp_path):
    store = RecoveryStore(tmp_path)
    names = ["a.prg", "sub/a.prg", "sub%2Fa.prg", "a.prg.recovery"]
    paths = {store.path_for(n) for n in names}
    assert len(paths) == len(names)
    assert all(p.parent == store.folder for p in paths)


def test_a_corrupt_recovery_file_is_ignored(tmp_path):
    store = RecoveryStore(tmp_path)
    store.folder.mkdir()
    store.path_for("a.prg").write_text("{not json")
    assert store.load("a.prg") is None and store.pending() == []


def test_autosaver_writes_only_when_dirty_and_changed(tmp_path):
    store = RecoveryStore(tmp_path)
    state = {"text": "A", "dirty": False}
    saver = Autosaver(store, lambda: "x.prg", lambda: state["text"], lambda: state["dirty"], lambda: None)
    assert not saver.maybe_save() and store.load("x.prg") is None
    state["dirty"] = True
    assert saver.maybe_save() and store.load("x.prg").text == "A"
    assert not saver.maybe_save()                  # unchanged since the last autosave
    state["text"] = "AB"
    assert saver.maybe_save() and store.load("x.prg").text == "AB"
    assert saver.flush()                           # forced
    saver.forget()
    assert store.load("x.prg") is None


_CHILD = textwrap.dedent("""
    import sys, time
    from pathlib import Path
    from scara_tui.workspace.recovery import Autosaver, RecoveryStore, install_signal_handlers, register_flusher
    store = RecoveryStore(Path(sys.argv[1]))
    text = {"value": "first"}
    saver = Autosaver(store, lambda: "demo.prg", lambda: text["value"], lambda: True, lambda: None)
    saver.maybe_save()
    text["value"] = "typed after the last autosave"
    register_flusher(saver.flush)
    install_signal_handlers(on_terminate=lambda: (print("terminate requested", flush=True), sys.exit(0)))
    print("ready", flush=True)
    time.sleep(30)
""")


def _start_child(folder):
    child = subprocess.Popen([sys.executable, "-c", _CHILD, str(folder)], stdout=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "ready"
    return child


def test_sighup_flushes_the_latest_text_and_ends_the_process(tmp_path):
    child = _start_child(tmp_path)
    child.send_signal(signal.SIGHUP)
    assert child.wait(timeout=20) == -signal.SIGHUP
    assert RecoveryStore(tmp_path).load("demo.prg").text == "typed after the last autosave"


def test_sigterm_flushes_then_asks_the_application_to_exit(tmp_path):
    child = _start_child(tmp_path)
    child.send_signal(signal.SIGTERM)
    out, _ = child.communicate(timeout=20)
    assert "terminate requested" in out and child.returncode == 0
    assert RecoveryStore(tmp_path).load("demo.prg").text == "typed after the last autosave"


_WRITER = textwrap.dedent("""
    import sys
    from scara_tui.core.fileio import atomic_write_text
    path = sys.argv[1]
    n = 0
    print("ready", flush=True)
    while True:
        n += 1
        atomic_write_text(path, (f"version {n}\\n" * 20000) + "END\\n")
""")


def test_killing_a_process_during_saves_never_leaves_a_truncated_file(tmp_path):
    target = tmp_path / "demo.prg"
    target.write_text("version 0\n" * 20000 + "END\n")
    for delay in (0.05, 0.13, 0.21, 0.34):
        writer = subprocess.Popen([sys.executable, "-c", _WRITER, str(target)],
                                  stdout=subprocess.PIPE, text=True)
        assert writer.stdout.readline().strip() == "ready"
        time.sleep(delay)
        os.kill(writer.pid, signal.SIGKILL)
        writer.wait(timeout=20)
        text = target.read_text()
        lines = text.splitlines()
        assert lines[-1] == "END" and len(lines) == 20001
        assert len(set(lines[:-1])) == 1           # one whole version, never a mix
