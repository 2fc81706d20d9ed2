"""Snapshot of the PROGRAM screen at 80x24 after a run, paused at a fixed time."""

from __future__ import annotations

from test_program_screen import make_app, open_program, pause_playback, run_and_wait


def test_program_screen_after_a_run_80x24(snap_compare, tmp_path):
    app = make_app(tmp_path)

    async def run_before(pilot) -> None:
        screen = await open_program(pilot)
        # a stopped wall clock: the animation moves only when seeked, so no DISPLAY is passed
        # (and logged) before the pause, however busy the machine is
        screen.clock = lambda: 1000.0
        await run_and_wait(pilot, screen)
        await pause_playback(pilot, screen)
        screen.seek(1.2)
        await pilot.pause()

    assert snap_compare(app, terminal_size=(80, 24), run_before=run_before)
