"""The collision kernel is compiled in the background when the app starts (once per process), so
the first clearance a screen shows does not wait for numba on the UI thread."""

from __future__ import annotations

from scara_tui.engine.collision import kernel
from scara_tui.tui import session_cell
from scara_tui.tui.app import ScaraApp
from scara_tui.tui.session import Session
from scara_tui.workspace.folder import Workspace


async def test_starting_the_app_warms_the_collision_kernel_once_in_a_daemon_thread(tmp_path):
    (tmp_path / "demo.prg").write_text("HOME\n", encoding="utf-8")
    app = ScaraApp(Session(Workspace(tmp_path)))
    async with app.run_test(size=(80, 24)):
        thread = session_cell.start_kernel_warm_up()
        assert thread.daemon and thread.name == "collision-kernel-warm-up"
    thread.join()
    assert kernel.evaluate.signatures, "the kernel was neither compiled nor loaded from the cache"
    assert session_cell.start_kernel_warm_up() is thread          # once per process


def test_a_failing_warm_up_is_quiet(monkeypatch):
    calls = []

    def broken() -> float:
        calls.append("warm-up")
        raise RuntimeError("no compiler")

    monkeypatch.setattr(session_cell, "warm_up", broken)
    assert session_cell._warm_up_quietly() is None and calls == ["warm-up"]   # tried, did not raise
