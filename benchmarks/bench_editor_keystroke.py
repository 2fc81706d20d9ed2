"""EDIT on a long program: time from a keystroke to the next idle screen, against the same
keystroke in a ten-line program (the reference, measured in the same run).

Run by hand: ``.venv/bin/python benchmarks/bench_editor_keystroke.py``.
"""

from __future__ import annotations

import asyncio
import statistics
import tempfile
import time
from pathlib import Path

from scara_tui.tui.app import ScaraApp
from scara_tui.tui.session import Session
from scara_tui.tui.widgets.program_editor import ProgramTextArea
from scara_tui.workspace.folder import Workspace

KEYS = 20


def program(lines: int) -> str:
    return "".join(f"GO XY({i % 400}, 100, 150, 0) /R  ' point {i}\n" for i in range(lines))


async def per_key(text: str) -> float:
    with tempfile.TemporaryDirectory() as folder:
        (Path(folder) / "demo.prg").write_text(text, encoding="utf-8")
        app = ScaraApp(Session(Workspace(Path(folder))))
        async with app.run_test(size=(80, 24)) as pilot:
            await pilot.press("f7")
            await pilot.pause()
            area = app.screen.query_one(ProgramTextArea)
            area.focus()
            await pilot.pause()
            times = []
            for _ in range(KEYS):
                started = time.perf_counter()
                await pilot.press("x")
                await pilot.pause()
                times.append(time.perf_counter() - started)
            return statistics.median(times)


async def main() -> None:
    small = await per_key(program(10))
    large_text = program(30_000)
    large = await per_key(large_text)
    print(f"keystroke in a 10-line program:    {small * 1000:7.1f} ms (reference)")
    print(f"keystroke in a {len(large_text) / 1e6:.2f} MB program:   {large * 1000:7.1f} ms "
          f"({large / small:.1f}x the reference)")


if __name__ == "__main__":
    asyncio.run(main())
