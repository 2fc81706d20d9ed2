"""Frames per second the PROGRAM screen's animation reaches (playback timer -> view, listing,
timeline), headless, at 80x24 and 200x60.

Run by hand: ``/work/venv/bin/python benchmarks/bench_program_playback.py``. The target is the
timer's 25 frames/s; the playback time follows the wall clock whatever the frame rate.
"""

from __future__ import annotations

import asyncio
import tempfile
import time
from pathlib import Path

from scara_tui.language.points import Point, save_points
from scara_tui.tui.app import ScaraApp
from scara_tui.tui.session import Session
from scara_tui.workspace.folder import Workspace

PROGRAM = """SPEED 60
GO P1
MOVE P2
JUMP P3
HOME
"""


async def measure(size: tuple[int, int]) -> tuple[float, float, float]:
    folder = Path(tempfile.mkdtemp())
    (folder / "demo.prg").write_text(PROGRAM)
    save_points(folder / "points.yaml", {"P1": Point(350, 0, 150, 0), "P2": Point(300, 200, 150, 45),
                                         "P3": Point(250, -250, 120, -30)})
    app = ScaraApp(Session(Workspace(folder)))
    async with app.run_test(size=size) as pilot:
        await pilot.press("f4")
        await pilot.pause()
        screen = app.screen
        await pilot.press("r")
        await app.workers.wait_for_complete()
        await pilot.pause()
        screen._pause()
        pb = screen.playback
        pb.set_speed(1.0)
        shown = 0
        original = screen._show_frame

        def counting() -> None:
            nonlocal shown
            shown += 1
            original()

        screen._show_frame = counting
        pb.seek(0.0)
        start = time.perf_counter()
        screen._play()
        while pb.playing:
            await asyncio.sleep(0.01)
        wall = time.perf_counter() - start
        return shown / wall, pb.duration, wall


def main() -> None:
    for size in ((80, 24), (200, 60)):
        fps, duration, wall = asyncio.run(measure(size))
        print(f"{size[0]}x{size[1]}: {fps:.1f} frames/s while playing a {duration:.2f} s run at 1x "
              f"(took {wall:.2f} s of wall time; target 25 frames/s)")


if __name__ == "__main__":
    main()
