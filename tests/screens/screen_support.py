"""Shared helpers for the screen tests (not a test module)."""

from __future__ import annotations

from pathlib import Path

from scara_tui.tui.app import ScaraApp
from scara_tui.tui.session import Session
from scara_tui.workspace.folder import Workspace

DEMO_PROGRAM = """' pick and place
SPEED 50
MOVE P1
GO XY(300, 100, 150, 0)
HOME
"""

POINTS = """format: scara-points/1
points:
  P1: {x: 350.0, y: 0.0, z: 200.0, roll: 0.0, hand: right}
"""


def make_workspace(folder: Path, program: str = DEMO_PROGRAM) -> Path:
    """A small workspace: demo.prg, other.prg, points.yaml and a results folder."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "demo.prg").write_text(program, encoding="utf-8")
    (folder / "other.prg").write_text("HOME\n", encoding="utf-8")
    (folder / "points.yaml").write_text(POINTS, encoding="utf-8")
    (folder / "results").mkdir(exist_ok=True)
    (folder / "results" / "run1.csv").write_text("t_s,x_mm\n0,1\n", encoding="utf-8")
    return folder


def make_app(folder: Path) -> ScaraApp:
    return ScaraApp(Session(Workspace(folder)))


def screen_text(app) -> str:
    """Everything the app's current screen shows, as plain text lines."""
    strips = app.screen._compositor.render_strips()  # noqa: SLF001
    return "\n".join(strip.text for strip in strips)


async def wait_until(pilot, predicate, timeout: float = 10.0) -> bool:
    """Pause until ``predicate()`` is true (or ``timeout`` seconds passed); returns its value."""
    import time

    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            return bool(predicate())
        await pilot.pause(0.05)
    return True
